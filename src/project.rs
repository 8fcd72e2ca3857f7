//! What `lamella build` builds: a built-in scenario, a project file, or a web file with a
//! built-in construction system given on the command line (`--web FILE --system NAME`), which
//! is written out as the project it stands for, so that the manifest hashes one text whichever
//! way the build was asked for.

use std::path::{Path, PathBuf};

use lamella_fabrication::template::Template;

use crate::error::CliError;

/// A project ready to build: its text (hashed into the manifest), where it came from, the
/// resolved template and the files it reads (never to be replaced by the output).
#[derive(Debug, Clone)]
pub struct Project {
    pub text: String,
    pub origin: String,
    pub template: Template,
    pub inputs: Vec<PathBuf>,
}

/// The project of a scenario name or project file.
pub fn load(arg: &str) -> Result<Project, CliError> {
    let (text, origin) = lamella_fabrication::scenario::template_text(arg)?;
    let dir = lamella_fabrication::scenario::project_dir(arg);
    let template = lamella_fabrication::scenario::parse_project(&text, &origin, &dir)?;
    let mut inputs = Vec::new();
    if Path::new(arg).is_file() {
        inputs.push(PathBuf::from(arg));
    }
    if let Some(f) = template.web.file() {
        inputs.push(f.path());
    }
    Ok(Project {
        text,
        origin,
        template,
        inputs,
    })
}

/// The `--web` options of `lamella build`.
#[derive(Debug, Clone, Default)]
pub struct WebFlags {
    pub web: PathBuf,
    pub system: String,
    pub units: Option<String>,
    pub families: Option<String>,
    pub scale: Option<f64>,
    pub up: Option<String>,
    pub max_residual: Option<f64>,
    pub polish: bool,
}

/// A TOML basic string (JSON's escapes are TOML's).
fn quoted(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// The project `--web FILE --system NAME …` stands for, as TOML.
pub fn web_project_text(f: &WebFlags) -> Result<String, CliError> {
    let stem = f
        .web
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("web")
        .to_string();
    let path = f.web.to_str().ok_or_else(|| {
        CliError::Input(format!("--web {}: the path is not UTF-8", f.web.display()))
    })?;
    let mut t = String::new();
    t.push_str("[project]\n");
    t.push_str(&format!("name = {}\n", quoted(&stem)));
    t.push_str(&format!("title = {}\n", quoted(&stem)));
    t.push_str("id_prefix = \"W\"\n\n[web]\n");
    t.push_str(&format!("file = {}\n", quoted(path)));
    if let Some(u) = &f.units {
        t.push_str(&format!("units = {}\n", quoted(u)));
    }
    if let Some(s) = f.scale {
        t.push_str(&format!("scale = {s:e}\n"));
    }
    if let Some(u) = &f.up {
        t.push_str(&format!("up = {}\n", quoted(u)));
    }
    if let Some(x) = f.max_residual {
        t.push_str(&format!("max_residual = {x:e}\n"));
    }
    if f.polish {
        t.push_str("polish = true\n");
    }
    if let Some(fams) = &f.families {
        let roles = lamella_core::load::parse_families(fams)
            .map_err(|e| CliError::Input(format!("--families: {e}")))?;
        let pairs: Vec<String> = lamella_core::Family::ALL
            .into_iter()
            .filter_map(|fam| {
                roles
                    .get(fam)
                    .map(|r| format!("{} = \"{}\"", fam.name(), r.name()))
            })
            .collect();
        t.push_str(&format!("families = {{ {} }}\n", pairs.join(", ")));
    }
    t.push_str(&format!("\n[system]\nname = {}\n", quoted(&f.system)));
    Ok(t)
}

/// The project of `--web FILE --system NAME …`.
pub fn from_web_flags(f: &WebFlags) -> Result<Project, CliError> {
    let text = web_project_text(f)?;
    let origin = format!("--web {}", f.web.display());
    let template = lamella_fabrication::scenario::parse_project(&text, &origin, Path::new(""))?;
    Ok(Project {
        text,
        origin,
        template,
        inputs: vec![f.web.clone()],
    })
}
