//! The command line: every subcommand's arguments, as clap parses them.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use lamella::error::CliError;
use lamella_core::WebType;
use lamella_core::load::{TypeRequest, parse_families};

#[derive(Parser, Debug)]
#[command(
    name = "lamella",
    version,
    about = "Asymptotic-geodesic gridshell webs to strips, cut sheets and assembly models",
    long_about = "Lamella reads and generates AAG, AGG and AGAG gridshell webs, measures their \
                  constraint residuals and turns them into fabrication data.\n\nExit codes: 0 ok, \
                  1 a check failed or warnings were denied, 2 bad input or usage, 3 I/O or \
                  environment (a full disk, no permission), 129/130/143 interrupted by \
                  SIGHUP/SIGINT/SIGTERM (the partial output is removed, the previous one \
                  kept)."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Measure a web: grid, detected families, residuals of every constraint, turning angles.
    Check(CheckArgs),
    /// Convert an OBJ mesh (or web.json) to web.json with its families settled.
    Import(ImportArgs),
    /// Generate the web of a scenario (built-in name or template file) as web.json.
    Web(WebArgs),
    /// Project a web onto its constraints by guided projection, with optional design edits.
    Optimize(OptimizeArgs),
    /// Refine a web 2 x 2 and optimize it: shifted geodesics through A-edge midpoints (default)
    /// or geodesics through the nodes (`--through-nodes`).
    Refine(RefineArgs),
    /// Strip curves, strips and unrolled slats of a web or scenario: DIR/strips.json and
    /// DIR/slats.json.
    Strips(StripsArgs),
    /// The whole pipeline of a scenario, a project, or a web file with a construction system:
    /// strips, parts, schedules, nested cut sheets (DXF, SVG), the PDF book, 3D models and a
    /// manifest, in one output folder written atomically.
    Build(BuildArgs),
    /// List the built-in construction systems and the web types each builds.
    Systems(SystemsArgs),
    /// Measure the optimizer on reference webs (seconds per iteration, iterations, total).
    Bench(BenchArgs),
}

#[derive(Args, Debug)]
pub struct BuildArgs {
    /// A built-in scenario name or a project file (.toml); omitted with `--web`.
    #[arg(required_unless_present = "web")]
    pub scenario: Option<String>,
    /// Build this web (an OBJ mesh or web.json) with the built-in construction system
    /// `--system`, instead of a scenario or project.
    #[arg(
        long,
        value_name = "FILE",
        conflicts_with = "scenario",
        requires = "system"
    )]
    pub web: Option<PathBuf>,
    /// The construction system for `--web` (`lamella systems` lists them).
    #[arg(long, value_name = "NAME", requires = "web")]
    pub system: Option<String>,
    /// Unit of the `--web` file's coordinates: m, cm, mm or in (required for OBJ).
    #[arg(long, value_name = "UNIT", requires = "web")]
    pub units: Option<String>,
    /// Family roles of the `--web` file, e.g. `u=A,v=G,anti=A` (default: the file's own, or
    /// detected).
    #[arg(long, value_name = "ROLES", requires = "web")]
    pub families: Option<String>,
    /// Uniform scale of the `--web` file after its units (default 1).
    #[arg(long, value_name = "FACTOR", requires = "web")]
    pub scale: Option<f64>,
    /// The `--web` file's up axis: z (default) or y (Rhino's "map Z to Y" export).
    #[arg(long, value_name = "AXIS", requires = "web")]
    pub up: Option<String>,
    /// Largest residual of the `--web` file (relative to its mean edge) the build accepts
    /// (default 1e-6).
    #[arg(long, value_name = "X", requires = "web")]
    pub max_residual: Option<f64>,
    /// Polish the `--web` file to the nearest exact web first when it is above the gate.
    #[arg(long, requires = "web")]
    pub polish: bool,
    /// Output folder: new, empty, or an earlier Lamella output (replaced as a whole when the
    /// build succeeds).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
    /// Only these outputs (comma separated): json, csv, dxf, svg, pdf, glb, step. The manifest is always
    /// written.
    #[arg(long, value_delimiter = ',', value_name = "KINDS")]
    pub only: Vec<String>,
    /// Exit with code 1 when the build has warnings (the files are still written).
    #[arg(long)]
    pub deny_warnings: bool,
    /// No progress lines on standard error.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct SystemsArgs {
    /// JSON on standard output: `[{"name", "title", "web_types"}]`.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct StripsArgs {
    /// The web (web.json, OBJ) or a scenario name / template (its sections and levels apply).
    pub web: String,
    #[command(flatten)]
    pub types: TypeArgs,
    /// Output folder for strips.json, slats.json and manifest.json: new, empty, or an earlier
    /// Lamella output (replaced as a whole).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
}

#[derive(Args, Debug)]
pub struct ForceArg {
    /// Replace the output even when it is not an earlier Lamella output (a folder is replaced
    /// with everything in it). Never replaces the command's own input.
    #[arg(long)]
    pub force: bool,
}

#[derive(Args, Debug)]
pub struct RefineArgs {
    /// The web (web.json, OBJ) or a scenario name / template whose web is refined.
    pub web: String,
    #[command(flatten)]
    pub types: TypeArgs,
    /// Keep the geodesics on the lines through the nodes instead of shifting them.
    #[arg(long)]
    pub through_nodes: bool,
    /// Where to write the refined web.json.
    #[arg(short, long, value_name = "web.json")]
    pub output: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Folder of the real webs (default: $LAMELLA_WEBS_DIR or ../shared/webs).
    #[arg(long, value_name = "DIR")]
    pub webs: Option<PathBuf>,
    /// Repetitions of each case; the fastest is reported.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
}

#[derive(Args, Debug)]
pub struct OptimizeArgs {
    /// The web: an OBJ quad mesh or a web.json file.
    pub web: PathBuf,
    #[command(flatten)]
    pub types: TypeArgs,
    /// Iterations at most.
    #[arg(long, default_value_t = 50)]
    pub iterations: usize,
    /// Design edits (TOML: handles, gliding planes); see the README.
    #[arg(long, value_name = "FILE")]
    pub edit: Option<PathBuf>,
    /// Where to write the optimized web.json.
    #[arg(short, long, value_name = "web.json")]
    pub output: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
    /// Print one JSON summary instead of the per-iteration table.
    #[arg(long)]
    pub json: bool,
    /// Fail (exit 1) when the final residual exceeds this value (relative to the mean edge).
    #[arg(long, value_name = "X")]
    pub max_residual: Option<f64>,
    /// Fail (exit 1) when a vertex moves more than X mean edges (the web is still written).
    #[arg(long, value_name = "X")]
    pub max_move: Option<f64>,
    /// Do not hold the web near the input (the paper's plain guided projection: it may drift
    /// along the constraints).
    #[arg(long)]
    pub free: bool,
    /// Let boundary vertices leave the planes they lie on.
    #[arg(long)]
    pub free_boundary: bool,
}

#[derive(Args, Debug)]
pub struct TypeArgs {
    /// Web type: `auto` detects the families from residuals; AAG, AGG, AGAG (or GGG, A-net,
    /// G-net) picks the best-fitting assignment of that type.
    #[arg(
        long = "type",
        default_value = "auto",
        value_name = "auto|AAG|AGG|AGAG"
    )]
    pub web_type: String,
    /// Explicit family roles, e.g. `u=A,diag=A,v=G` (families u, v, diag, anti).
    #[arg(long, value_name = "ASSIGNMENT")]
    pub families: Option<String>,
}

impl TypeArgs {
    pub fn request(&self) -> Result<TypeRequest, CliError> {
        let wanted = if self.web_type.eq_ignore_ascii_case("auto") {
            None
        } else {
            Some(WebType::parse(&self.web_type).ok_or_else(|| {
                CliError::Input(format!(
                    "unknown web type `{}` (expected auto, AAG, AGG, AGAG, GGG, A-net, G-net)",
                    self.web_type
                ))
            })?)
        };
        match (&self.families, wanted) {
            (Some(text), t) => {
                let f = parse_families(text)?;
                if let (Some(t), Some(ft)) = (t, f.web_type()) {
                    if t != ft {
                        return Err(CliError::Input(format!(
                            "--families {text} makes a {} web, not {}",
                            ft.name(),
                            t.name()
                        )));
                    }
                }
                Ok(TypeRequest::Explicit(f))
            }
            (None, Some(t)) => Ok(TypeRequest::Type(t)),
            (None, None) => Ok(TypeRequest::Auto),
        }
    }
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The web: an OBJ quad mesh or a web.json file.
    pub web: PathBuf,
    #[command(flatten)]
    pub types: TypeArgs,
    /// Print one JSON object instead of a text report.
    #[arg(long)]
    pub json: bool,
    /// Fail (exit 1) when any residual maximum exceeds this value (relative to the mean edge).
    #[arg(long, value_name = "X")]
    pub max_residual: Option<f64>,
}

#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The mesh: an OBJ quad mesh (or a web.json file).
    pub web: PathBuf,
    #[command(flatten)]
    pub types: TypeArgs,
    /// Where to write web.json.
    #[arg(short, long, value_name = "web.json")]
    pub output: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
}

#[derive(Args, Debug)]
pub struct WebArgs {
    /// A built-in scenario (`bamboo-roof`, `steel-glass-facade`) or a template .toml file.
    pub scenario: String,
    /// Where to write web.json.
    #[arg(short, long, value_name = "web.json")]
    pub output: PathBuf,
    #[command(flatten)]
    pub force: ForceArg,
}
