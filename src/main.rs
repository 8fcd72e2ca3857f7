//! `lamella`: from asymptotic–geodesic gridshell webs to everything a workshop needs.
//!
//! Exit codes: 0 ok, 1 a check failed or warnings were denied, 2 bad input or usage, 3 I/O or
//! environment, 130/143 interrupted by SIGINT/SIGTERM.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use lamella::error::CliError;
use lamella::{check, output, scenario};
use lamella_core::load::{LoadedWeb, TypeRequest, load_web, parse_families};
use lamella_core::{WebError, WebType, webjson};

mod optimize_report;

#[derive(Parser, Debug)]
#[command(
    name = "lamella",
    version,
    about = "Asymptotic-geodesic gridshell webs to strips, cut sheets and assembly models",
    long_about = "Lamella reads and generates AAG, AGG and AGAG gridshell webs, measures their \
                  constraint residuals and turns them into fabrication data.\n\nExit codes: 0 ok, \
                  1 a check failed or warnings were denied, 2 bad input or usage, 3 I/O or \
                  environment (a full disk, no permission), 130/143 interrupted by \
                  SIGINT/SIGTERM (the partial output is removed)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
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
    /// The whole pipeline of a scenario: strips, parts, schedules, nested cut sheets (DXF,
    /// SVG), the PDF book and a manifest, in one output folder written atomically.
    Build(BuildArgs),
    /// Measure the optimizer on reference webs (seconds per iteration, iterations, total).
    Bench(BenchArgs),
}

#[derive(Args, Debug)]
struct BuildArgs {
    /// A built-in scenario name or a template file (.toml).
    scenario: String,
    /// Output folder: new, empty, or an earlier Lamella output (replaced as a whole when the
    /// build succeeds).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    #[command(flatten)]
    force: ForceArg,
    /// Only these outputs (comma separated): json, csv, dxf, svg, pdf, glb, step. The manifest is always
    /// written.
    #[arg(long, value_delimiter = ',', value_name = "KINDS")]
    only: Vec<String>,
    /// Exit with code 1 when the build has warnings (the files are still written).
    #[arg(long)]
    deny_warnings: bool,
    /// No progress lines on standard error.
    #[arg(long)]
    quiet: bool,
}

#[derive(Args, Debug)]
struct StripsArgs {
    /// The web (web.json, OBJ) or a scenario name / template (its sections and levels apply).
    web: String,
    #[command(flatten)]
    types: TypeArgs,
    /// Output folder for strips.json, slats.json and manifest.json: new, empty, or an earlier
    /// Lamella output (replaced as a whole).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    #[command(flatten)]
    force: ForceArg,
}

#[derive(Args, Debug)]
struct ForceArg {
    /// Replace the output even when it is not an earlier Lamella output (a folder is replaced
    /// with everything in it). Never replaces the command's own input.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Debug)]
struct RefineArgs {
    /// The web (web.json, OBJ) or a scenario name / template whose web is refined.
    web: String,
    #[command(flatten)]
    types: TypeArgs,
    /// Keep the geodesics on the lines through the nodes instead of shifting them.
    #[arg(long)]
    through_nodes: bool,
    /// Where to write the refined web.json.
    #[arg(short, long, value_name = "web.json")]
    output: PathBuf,
    #[command(flatten)]
    force: ForceArg,
}

#[derive(Args, Debug)]
struct BenchArgs {
    /// Folder of the real webs (default: $LAMELLA_WEBS_DIR or ../shared/webs).
    #[arg(long, value_name = "DIR")]
    webs: Option<PathBuf>,
    /// Repetitions of each case; the fastest is reported.
    #[arg(long, default_value_t = 3)]
    repeat: usize,
}

#[derive(Args, Debug)]
struct OptimizeArgs {
    /// The web: an OBJ quad mesh or a web.json file.
    web: PathBuf,
    #[command(flatten)]
    types: TypeArgs,
    /// Iterations at most.
    #[arg(long, default_value_t = 50)]
    iterations: usize,
    /// Design edits (TOML: handles, gliding planes); see the README.
    #[arg(long, value_name = "FILE")]
    edit: Option<PathBuf>,
    /// Where to write the optimized web.json.
    #[arg(short, long, value_name = "web.json")]
    output: PathBuf,
    #[command(flatten)]
    force: ForceArg,
    /// Print one JSON summary instead of the per-iteration table.
    #[arg(long)]
    json: bool,
    /// Fail (exit 1) when the final residual exceeds this value (relative to the mean edge).
    #[arg(long, value_name = "X")]
    max_residual: Option<f64>,
    /// Fail (exit 1) when a vertex moves more than X mean edges (the web is still written).
    #[arg(long, value_name = "X")]
    max_move: Option<f64>,
    /// Do not hold the web near the input (the paper's plain guided projection: it may drift
    /// along the constraints).
    #[arg(long)]
    free: bool,
    /// Let boundary vertices leave the planes they lie on.
    #[arg(long)]
    free_boundary: bool,
}

#[derive(Args, Debug)]
struct TypeArgs {
    /// Web type: `auto` detects the families from residuals; AAG, AGG, AGAG (or GGG, A-net,
    /// G-net) picks the best-fitting assignment of that type.
    #[arg(
        long = "type",
        default_value = "auto",
        value_name = "auto|AAG|AGG|AGAG"
    )]
    web_type: String,
    /// Explicit family roles, e.g. `u=A,diag=A,v=G` (families u, v, diag, anti).
    #[arg(long, value_name = "ASSIGNMENT")]
    families: Option<String>,
}

impl TypeArgs {
    fn request(&self) -> Result<TypeRequest, CliError> {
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
struct CheckArgs {
    /// The web: an OBJ quad mesh or a web.json file.
    web: PathBuf,
    #[command(flatten)]
    types: TypeArgs,
    /// Print one JSON object instead of a text report.
    #[arg(long)]
    json: bool,
    /// Fail (exit 1) when any residual maximum exceeds this value (relative to the mean edge).
    #[arg(long, value_name = "X")]
    max_residual: Option<f64>,
}

#[derive(Args, Debug)]
struct ImportArgs {
    /// The mesh: an OBJ quad mesh (or a web.json file).
    web: PathBuf,
    #[command(flatten)]
    types: TypeArgs,
    /// Where to write web.json.
    #[arg(short, long, value_name = "web.json")]
    output: PathBuf,
    #[command(flatten)]
    force: ForceArg,
}

#[derive(Args, Debug)]
struct WebArgs {
    /// A built-in scenario (`bamboo-roof`, `steel-glass-facade`) or a template .toml file.
    scenario: String,
    /// Where to write web.json.
    #[arg(short, long, value_name = "web.json")]
    output: PathBuf,
    #[command(flatten)]
    force: ForceArg,
}

fn main() -> ExitCode {
    output::install_signal_cleanup();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to standard output (exit 0, or 3 when it cannot be written),
            // usage errors to standard error (exit 2).
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                output::emit_raw(&e.render().to_string());
                return ExitCode::from(if output::stdout_failed() { 3 } else { 0 });
            }
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let result = match cli.command {
        Command::Check(a) => run_check(a),
        Command::Import(a) => run_import(a),
        Command::Web(a) => run_web(a),
        Command::Optimize(a) => run_optimize(a),
        Command::Bench(a) => lamella::bench::run(a.webs, a.repeat),
        Command::Refine(a) => run_refine(a),
        Command::Strips(a) => run_strips(a),
        Command::Build(a) => run_build(a),
    };
    match result {
        Ok(()) if output::stdout_failed() => ExitCode::from(3),
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            output::say(&format!("lamella: {e}"));
            ExitCode::from(e.exit_code())
        }
    }
}

/// The template file behind a scenario argument, when it is a file (not a built-in name).
fn input_file(arg: &str) -> Vec<&std::path::Path> {
    let p = std::path::Path::new(arg);
    if p.is_file() { vec![p] } else { Vec::new() }
}

/// Loads a web file; errors name the file.
fn load(path: &std::path::Path, request: TypeRequest) -> Result<LoadedWeb, CliError> {
    load_web(path, request).map_err(|e| match e {
        e @ WebError::Io { .. } => e.into(),
        e => CliError::Input(format!("{}: {e}", path.display())),
    })
}

fn run_check(a: CheckArgs) -> Result<(), CliError> {
    if let Some(x) = a.max_residual {
        if !(x.is_finite() && x >= 0.0) {
            return Err(CliError::Input(format!(
                "--max-residual {x} must be a non-negative number"
            )));
        }
    }
    let request = a.types.request()?;
    let loaded = load(&a.web, request)?;
    let outcome = check::check(&loaded, a.max_residual)?;
    if a.json {
        lamella::outln!("{}", outcome.json);
    } else {
        lamella::output::emit_raw(&outcome.text);
    }
    match outcome.failures.is_empty() {
        true => Ok(()),
        false => Err(CliError::Failed(outcome.failures.join("; "))),
    }
}

fn run_import(a: ImportArgs) -> Result<(), CliError> {
    let request = a.types.request()?;
    let target = output::FileTarget::prepare(&a.output, a.force.force, &[&a.web])?;
    let loaded = load(&a.web, request)?;
    for w in &loaded.warnings {
        output::say(&format!("warning: {w}"));
    }
    if let Some(d) = &loaded.detection {
        if !d.confident {
            return Err(CliError::Failed(format!(
                "no web type fits {} (best: {} with residual RMS {:.3e}); give --type or \
                 --families",
                a.web.display(),
                d.families.describe(),
                d.score
            )));
        }
    }
    target.write(webjson::to_json(&loaded.web).as_bytes())?;
    let t = loaded.web.web_type().map_or("untyped", |t| t.name());
    lamella::outln!(
        "{}: {} vertices, {} x {} grid, {} ({}) -> {}",
        a.web.display(),
        loaded.web.vertex_count(),
        loaded.web.rows(),
        loaded.web.cols(),
        t,
        loaded.web.families().describe(),
        a.output.display()
    );
    Ok(())
}

fn run_web(a: WebArgs) -> Result<(), CliError> {
    let target = output::FileTarget::prepare(&a.output, a.force.force, &input_file(&a.scenario))?;
    let template = scenario::load_template(&a.scenario)?;
    let made = scenario::web_from_template(&template)?;
    let web = made.web;
    if let Some((edits, rep)) = &made.optimized {
        let pts: Vec<_> = web.vertices().map(|(_, _, p)| p).collect();
        let fit = lamella_core::revolution::fit_revolution(&pts);
        lamella::outln!(
            "optimized with {} handles and {} gliding planes: {} iterations, residual {:.2e} -> \
             {:.2e}, largest move {:.3} m, deviation from the nearest surface of revolution \
             {:.3} m",
            edits.handles.len(),
            edits.planes.len(),
            rep.iterations,
            rep.residual_initial,
            rep.residual_final,
            rep.max_move_m,
            fit.max_deviation_m
        );
    }
    target.write(webjson::to_json(&web).as_bytes())?;
    let fam_count = |f| web.polylines(f).iter().filter(|l| l.len() >= 2).count();
    lamella::outln!(
        "{}: {} vertices on a {} x {} grid, lamellas u {} / v {} / anti {}, mean edge {:.3} m -> {}",
        template.scenario.name,
        web.vertex_count(),
        web.rows(),
        web.cols(),
        fam_count(lamella_core::Family::U),
        fam_count(lamella_core::Family::V),
        fam_count(lamella_core::Family::Anti),
        web.mean_edge_length(),
        a.output.display()
    );
    Ok(())
}

fn run_optimize(a: OptimizeArgs) -> Result<(), CliError> {
    use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
    if a.iterations == 0 {
        return Err(CliError::Input("--iterations must be at least 1".into()));
    }
    if a.max_move.is_some_and(|x| !(x >= 0.0)) {
        return Err(CliError::Input("--max-move must be a number >= 0".into()));
    }
    let request = a.types.request()?;
    let mut inputs = vec![a.web.as_path()];
    inputs.extend(a.edit.as_deref());
    let target = output::FileTarget::prepare(&a.output, a.force.force, &inputs)?;
    let base = if a.free {
        OptimizeOptions::default()
    } else {
        OptimizeOptions::near_input()
    };
    let opts = OptimizeOptions {
        max_iterations: a.iterations,
        keep_boundary_planes: base.keep_boundary_planes && !a.free_boundary,
        ..base
    };
    let (start, choice) = optimize_report::start_web(&a.web, request, &opts)?;
    let edits = match &a.edit {
        None => Edits::default(),
        Some(path) => {
            let origin = path.display().to_string();
            let bytes = lamella_core::load::read_input(path)?;
            let text = lamella_core::load::toml_text(&bytes, &origin).map_err(CliError::Input)?;
            let base = path.parent().unwrap_or(std::path::Path::new("."));
            lamella::edit::EditSpec::from_toml(&text, &origin)?.resolve(&start, base)?
        }
    };
    let (web, rep) = optimize(&start, &edits, &opts).map_err(|e| {
        let picked = choice.as_ref().map(|c| format!(" (families picked: {c})"));
        CliError::Input(format!(
            "{}: {e}{}",
            a.web.display(),
            picked.unwrap_or_default()
        ))
    })?;
    target.write(webjson::to_json(&web).as_bytes())?;
    if a.json {
        lamella::outln!("{}", optimize_report::json(&rep, &web, choice.as_deref()));
    } else {
        optimize_report::print_text(&rep, choice.as_deref(), &a.output);
    }
    optimize_report::check_limits(&rep, a.max_residual, a.max_move)
}

fn run_refine(a: RefineArgs) -> Result<(), CliError> {
    use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
    let path = std::path::Path::new(&a.web);
    let target = output::FileTarget::prepare(&a.output, a.force.force, &input_file(&a.web))?;
    let web = if path.is_file() && path.extension().and_then(|e| e.to_str()) != Some("toml") {
        load(path, a.types.request()?)?.web
    } else {
        let t = scenario::load_template(&a.web)?;
        if t.lamellas.g.shifted && !a.through_nodes {
            // The web the scenario's strips come from (boundary glides, surrounding web).
            let start = std::time::Instant::now();
            let coarse = scenario::web_from_template(&t)?.web;
            let out = lamella::pipeline::strip_web(&t)?.web;
            let before = lamella_core::residual::residuals(&coarse, &coarse.families())?;
            let after = lamella_core::residual::residuals(&out, &out.families())?;
            target.write(webjson::to_json(&out).as_bytes())?;
            lamella::outln!(
                "{}: {} -> {} vertices (geodesics shifted to the A-edge midpoints, as the \
                 build refines it), residual {:.3e} -> {:.3e} in {:.2} s -> {}",
                a.web,
                coarse.vertex_count(),
                out.vertex_count(),
                before.max_residual(),
                after.max_residual(),
                start.elapsed().as_secs_f64(),
                a.output.display()
            );
            return Ok(());
        }
        scenario::web_from_template(&t)?.web
    };
    let refined = lamella_core::refine::subdivide(&web, !a.through_nodes)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.web)))?;
    let (out, rep) = optimize(&refined, &Edits::default(), &OptimizeOptions::default())
        .map_err(|e| CliError::Input(format!("{}: {e}", a.web)))?;
    target.write(webjson::to_json(&out).as_bytes())?;
    lamella::outln!(
        "{}: {} -> {} vertices (geodesics {}), residual {:.3e} -> {:.3e} in {} iterations, \
         largest move {:.4} m -> {}",
        a.web,
        web.vertex_count(),
        out.vertex_count(),
        if a.through_nodes {
            "through the nodes"
        } else {
            "shifted to the A-edge midpoints"
        },
        rep.residual_initial,
        rep.residual_final,
        rep.iterations,
        rep.max_move_m,
        a.output.display()
    );
    Ok(())
}

fn run_strips(a: StripsArgs) -> Result<(), CliError> {
    use lamella::pipeline::{strip_web, strips_and_slats};
    use lamella_core::strips::StripOptions;
    let start = std::time::Instant::now();
    let path = std::path::Path::new(&a.web);
    let target = output::FolderTarget::prepare(&a.output, a.force.force, &input_file(&a.web))?;
    let (web, template) =
        if path.is_file() && path.extension().and_then(|e| e.to_str()) != Some("toml") {
            (load(path, a.types.request()?)?.web.into(), None)
        } else {
            let t = scenario::load_template(&a.web)?;
            (strip_web(&t)?, Some(t))
        };
    let web_s = start.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    let set = strips_and_slats(&web, template.as_ref(), &StripOptions::default())
        .map_err(|e| CliError::Input(format!("{}: {e}", a.web)))?;
    let strips_s = t1.elapsed().as_secs_f64();
    let mut files = std::collections::BTreeMap::new();
    files.insert(
        "strips.json".to_string(),
        lamella::stripjson::strips_json(&set).into_bytes(),
    );
    files.insert(
        "slats.json".to_string(),
        lamella::stripjson::slats_json(&set).into_bytes(),
    );
    lamella::build::add_manifest(&mut files, "strips", &a.web);
    target.write(&files)?;
    let worst_dev = set
        .strips
        .iter()
        .flat_map(|s| s.boundaries.iter().map(|b| b.max_deviation_m))
        .fold(0.0, f64::max);
    let warnings: usize = set.strips.iter().map(|s| s.warnings.len()).sum();
    lamella::outln!(
        "{}: {} strips, {} slats from {} vertices; worst boundary deviation {:.5} mm; {} \
         warnings; web {:.2} s, strips and slats {:.3} s -> {}",
        a.web,
        set.strips.len(),
        set.slats.len(),
        web.web.vertex_count(),
        worst_dev * 1e3,
        warnings,
        web_s,
        strips_s,
        a.output.display()
    );
    Ok(())
}

fn run_build(a: BuildArgs) -> Result<(), CliError> {
    let start = std::time::Instant::now();
    let target = output::FolderTarget::prepare(&a.output, a.force.force, &input_file(&a.scenario))?;
    let built = lamella::build::build(&a.scenario, &a.only, a.quiet)?;
    target.write(&built.files)?;
    let r = &built.report;
    lamella::outln!(
        "{}: {} strips, {} slats, {} part types ({} pieces), {} sheets at {:.1} % utilization \
         ({:.1} % of the sheet-count bound), worst boundary deviation {:.4} mm, {} warnings, {} \
         files in {:.2} s -> {}",
        a.scenario,
        r.strips,
        r.slats,
        r.part_types,
        r.parts,
        r.sheets,
        100.0 * r.utilization,
        100.0 * r.lower_bound_ratio,
        r.worst_boundary_mm,
        r.warnings.len(),
        r.files.len(),
        start.elapsed().as_secs_f64(),
        a.output.display()
    );
    if a.deny_warnings && !r.warnings.is_empty() {
        return Err(CliError::Failed(format!(
            "{} warnings (--deny-warnings); the first: {}",
            r.warnings.len(),
            r.warnings[0]
        )));
    }
    Ok(())
}
