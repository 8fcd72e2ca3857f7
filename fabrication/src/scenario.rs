//! Built-in scenarios and the step from a template to its web.

use std::path::Path;

use lamella_core::optimize::{Edits, OptimizeOptions, OptimizeReport, optimize};
use lamella_core::rotational::{RotationalOptions, rotational_aag, square_polygon};
use lamella_core::{Crop, CropPlane, Web};

use crate::FabricationError;
use crate::template::{RotationalWeb, Template};

/// The scenario project files shipped inside the binary, by name: each names its built-in
/// construction system (see [`BUILTIN`] for the text with the system written out).
pub const SCENARIO_FILES: [(&str, &str); 2] = [
    (
        "bamboo-roof",
        include_str!("../../templates/bamboo-roof.toml"),
    ),
    (
        "steel-glass-facade",
        include_str!("../../templates/steel-glass-facade.toml"),
    ),
];

/// The built-in scenarios as whole projects, by name: the project file with the `[system]`
/// table that names its construction system replaced by that system's file. This is the
/// text a build hashes into its manifest, so a change of the system changes the hash.
pub static BUILTIN: std::sync::LazyLock<Vec<(&'static str, String)>> =
    std::sync::LazyLock::new(|| {
        SCENARIO_FILES
            .iter()
            .map(|(name, text)| (*name, expand_system(name, text)))
            .collect()
    });

/// `text` with its closing `[system] name = "…"` table replaced by the named system's text.
fn expand_system(scenario: &str, text: &str) -> String {
    let at = text
        .rfind("[system]\nname = \"")
        .unwrap_or_else(|| panic!("built-in scenario `{scenario}` names no system"));
    let name = text[at..]
        .split('"')
        .nth(1)
        .unwrap_or_else(|| panic!("built-in scenario `{scenario}`: unreadable system name"));
    let system = crate::system::builtin_system_text(name)
        .unwrap_or_else(|| panic!("built-in scenario `{scenario}`: no built-in system `{name}`"));
    format!("{}{system}", &text[..at])
}

/// Template text and where it came from, for `SCENARIO` names or `FILE.toml` paths.
pub fn template_text(arg: &str) -> Result<(String, String), FabricationError> {
    if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == arg) {
        return Ok((text.clone(), format!("built-in scenario `{name}`")));
    }
    let path = Path::new(arg);
    if path.extension().and_then(|e| e.to_str()) == Some("toml") {
        let bytes = lamella_core::load::read_input(path)?;
        let origin = path.display().to_string();
        let text = lamella_core::load::toml_text(&bytes, &origin)
            .map_err(|message| FabricationError::Document { message })?;
        return Ok((text, origin));
    }
    Err(FabricationError::UnknownScenario {
        arg: arg.to_string(),
        available: BUILTIN
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// Reads and validates a template.
pub fn load_template(arg: &str) -> Result<Template, FabricationError> {
    let (text, origin) = template_text(arg)?;
    parse_project(&text, &origin, &project_dir(arg))
}

/// The folder a project's relative paths start from: the project file's, or the working
/// folder for a built-in scenario.
pub fn project_dir(arg: &str) -> std::path::PathBuf {
    if BUILTIN.iter().any(|(n, _)| *n == arg) {
        return std::path::PathBuf::new();
    }
    Path::new(arg)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

/// Parses and validates template text; `origin` names it in messages. A web file's path is
/// taken relative to the working folder.
pub fn parse_template(text: &str, origin: &str) -> Result<Template, FabricationError> {
    parse_project(text, origin, Path::new(""))
}

/// Parses and validates a project's text, its web file's path relative to `dir`.
pub fn parse_project(text: &str, origin: &str, dir: &Path) -> Result<Template, FabricationError> {
    let mut t = crate::system::resolve(text).map_err(|e| e.within(origin))?;
    if let Some(f) = t.web.file_mut() {
        f.base_dir = dir.to_path_buf();
    }
    t.validate()
        .map_err(|e| FabricationError::key(e.key, e.message).within(origin))?;
    Ok(t)
}

/// The web a project describes: the rotational web (optimized with the project's edit when it
/// has one), or the user's web file, converted, checked and gated (see [`crate::userweb`]).
pub fn web_from_template(t: &Template) -> Result<ScenarioWeb, FabricationError> {
    if let Some(f) = t.web.file() {
        let u = crate::userweb::load_user_web(f, &t.system)?;
        check_node_budget(
            &format!("web `{}`", f.path().display()),
            u.web.vertex_count(),
        )?;
        return Ok(ScenarioWeb {
            web: u.web,
            optimized: None,
            notes: u.notes,
            source_sha256: Some(u.source_sha256),
        });
    }
    let w = web_grown(t, 0.0)?;
    t.system.check_accepts(lamella_core::WebType::Aag)?;
    Ok(w)
}

/// The same rotational web with its plan square grown by `grow_m` metres on every side and
/// its top level raised as much: the surface beyond the square's edges, where the A lamellas
/// are continued to the plan edge. `None` without a square crop or with a design edit (an
/// edited web has no surroundings to speak of).
pub fn surround_from_template(t: &Template, grow_m: f64) -> Result<Option<Web>, FabricationError> {
    let Some(r) = t.web.rotational() else {
        return Ok(None);
    };
    if r.edit.is_some() || r.crop.as_ref().is_none_or(|c| c.square.is_none()) {
        return Ok(None);
    }
    Ok(Some(web_grown(t, grow_m)?.web))
}

fn web_grown(t: &Template, grow_m: f64) -> Result<ScenarioWeb, FabricationError> {
    let Some(RotationalWeb {
        profile,
        angle_step_deg,
        angle_range_deg,
        z_range_m,
        first_step_m,
        crop,
        edit,
    }) = t.web.rotational()
    else {
        return Err(FabricationError::NotGenerated {
            scenario: t.scenario.name.clone(),
        });
    };
    let mut c = Crop::default();
    if let Some(spec) = crop {
        if let Some(sq) = &spec.square {
            let min = sq.min_xy_m.map(|x| x - grow_m);
            c.polygon_xy = square_polygon(min, sq.size_m + 2.0 * grow_m);
        }
        for p in &spec.planes {
            let len = p.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
            c.planes.push(CropPlane {
                point: p.point_m,
                normal: p.normal.map(|x| x / len),
                label: p.label.clone(),
            });
        }
    }
    let opts = RotationalOptions {
        profile: *profile,
        angle_step_deg: *angle_step_deg,
        angle_range_deg: *angle_range_deg,
        z_range_m: [z_range_m[0], z_range_m[1] + grow_m],
        first_step_m: *first_step_m,
        crop: c,
    };
    let web = rotational_aag(&opts).map_err(|source| FabricationError::WebIn {
        context: format!("scenario `{}`", t.scenario.name),
        source,
    })?;
    if grow_m == 0.0 {
        check_node_budget(
            &format!("scenario `{}`", t.scenario.name),
            web.vertex_count(),
        )?;
    }
    let Some(edit) = edit else {
        return Ok(ScenarioWeb {
            web,
            optimized: None,
            notes: Vec::new(),
            source_sha256: None,
        });
    };
    let edits = edit.resolve(&web, std::path::Path::new(".")).map_err(|e| {
        FabricationError::Edit(e.under("web.edit."))
            .within(format!("scenario `{}`", t.scenario.name))
    })?;
    let (out, report) = optimize(&web, &edits, &OptimizeOptions::default()).map_err(|source| {
        FabricationError::WebIn {
            context: format!("scenario `{}`", t.scenario.name),
            source,
        }
    })?;
    Ok(ScenarioWeb {
        web: out,
        optimized: Some((edits, report)),
        notes: Vec::new(),
        source_sha256: None,
    })
}

/// Most nodes a scenario web may have for `web`, `refine`, `strips` and `build` (and a web
/// file for `strips`): a build's time and memory grow about linearly with its nodes, and
/// this keeps the largest builds within about half a minute and a few GB on two cores
/// (`lamella bench` measures them; the README lists the figures).
pub const MAX_BUILD_NODES: usize = 8_000;

/// `Ok` when `nodes` is within [`MAX_BUILD_NODES`], else bad input naming `what`.
pub fn check_node_budget(what: &str, nodes: usize) -> Result<(), FabricationError> {
    if nodes <= MAX_BUILD_NODES {
        return Ok(());
    }
    Err(lamella_core::WebError::TooLarge {
        what: what.to_string(),
        count: nodes,
        limit: MAX_BUILD_NODES,
        unit: "nodes",
        why: "the build's budget, about half a minute and a few GB on two cores; use a \
              coarser grid (a larger angle_step_deg) or a smaller range"
            .into(),
    }
    .into())
}

/// A scenario's web, with the optimization that made it when the template has an edit.
#[derive(Debug, Clone)]
pub struct ScenarioWeb {
    pub web: Web,
    pub optimized: Option<(Edits, OptimizeReport)>,
    /// What reading a user's web did to it (detected families, polishing), for the build's
    /// notes.
    pub notes: Vec<String>,
    /// SHA-256 of a user's web file as read (`None` for a generated web).
    pub source_sha256: Option<String>,
}
