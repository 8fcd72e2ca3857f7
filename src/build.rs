//! `lamella build`: the whole pipeline a template describes, written as one output folder.
//!
//! web → (refine) → strips and slats → parts → nesting → schedules → cut files → book →
//! manifest. Everything is produced in memory first; [`crate::output::FolderTarget`] writes it
//! beside the target and swaps it in at the end, so an interrupted or failed build leaves the
//! earlier folder as it was.

use std::collections::BTreeMap;
use std::io::Write;

use lamella_core::strips::StripOptions;
use lamella_exporters::dxf_out::{DxfVersion, part_dxf, sheet_dxf};
use lamella_exporters::svg::sheet_svg;
use lamella_fabrication::nest::Sheet;
use serde_json::json;
use sha2::{Digest, Sha256};

use crate::error::CliError;
use lamella_fabrication::fabricate::{Fabrication, fabricate};
use lamella_fabrication::pipeline::{StripSet, strip_web, strips_and_slats};
use lamella_fabrication::template::{self, Template};

/// Output groups `--only` can select.
pub const OUTPUT_KINDS: [&str; 7] = ["json", "csv", "dxf", "svg", "pdf", "glb", "step"];

/// What a build produced, for the closing summary.
#[derive(Debug, Clone)]
pub struct BuildReport {
    pub files: Vec<(String, usize)>,
    pub strips: usize,
    pub slats: usize,
    pub part_types: usize,
    pub parts: u32,
    pub sheets: usize,
    pub utilization: f64,
    pub lower_bound_ratio: f64,
    pub worst_boundary_mm: f64,
    pub warnings: Vec<String>,
}

/// Everything of a build, in memory.
#[derive(Debug)]
pub struct Built {
    pub template: Template,
    pub set: StripSet,
    pub fab: Fabrication,
    pub sheets: Vec<Sheet>,
    pub files: BTreeMap<String, Vec<u8>>,
    pub report: BuildReport,
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Build progress on stderr: a bar on a terminal, one line per stage otherwise (logs, CI),
/// nothing when quiet.
enum Progress {
    Quiet,
    Lines,
    Bar(indicatif::ProgressBar),
}

impl Progress {
    fn new(quiet: bool, stages: u64) -> Self {
        use std::io::IsTerminal;
        if quiet {
            return Progress::Quiet;
        }
        if !std::io::stderr().is_terminal() {
            return Progress::Lines;
        }
        let bar = indicatif::ProgressBar::new(stages);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("lamella build [{bar:24}] {pos}/{len} {msg}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        Progress::Bar(bar)
    }

    /// Starts stage `what` (the previous one is done).
    fn stage(&self, what: &str) {
        match self {
            Progress::Quiet => {}
            Progress::Lines => {
                let mut e = std::io::stderr().lock();
                let _ = writeln!(e, "lamella build: {what}");
            }
            Progress::Bar(b) => {
                if !b.message().is_empty() {
                    b.inc(1);
                }
                b.set_message(what.to_string());
            }
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Progress::Bar(b) = self {
            b.finish_and_clear();
        }
    }
}

/// Checks the `--only` kinds.
pub fn check_only(only: &[String]) -> Result<(), CliError> {
    for o in only {
        if !OUTPUT_KINDS.contains(&o.as_str()) {
            return Err(CliError::Input(format!(
                "--only: unknown output `{o}` (expected {})",
                OUTPUT_KINDS.join(", ")
            )));
        }
    }
    Ok(())
}

/// Runs the pipeline for the template `arg` (built-in name or .toml file).
pub fn build(arg: &str, only: &[String], quiet: bool) -> Result<Built, CliError> {
    check_only(only)?;
    // One read: the manifest hashes the very text that was parsed.
    let p = crate::project::load(arg)?;
    build_template(&p.origin, &p.text, p.template, only, quiet)
}

/// Runs the pipeline for an already loaded template (`text` is hashed into the manifest).
pub fn build_template(
    name: &str,
    text: &str,
    t: Template,
    only: &[String],
    quiet: bool,
) -> Result<Built, CliError> {
    let want = |k: &str| only.is_empty() || only.iter().any(|o| o == k);
    let model = want("glb") || want("step");
    let progress = Progress::new(quiet, if model { 6 } else { 5 });
    progress.stage("web");
    let web = strip_web(&t)?;
    progress.stage("strips and slats");
    let set = strips_and_slats(&web, Some(&t), &StripOptions::default())
        .map_err(|e| CliError::Input(format!("{name}: {e}")))?;
    progress.stage("parts");
    let fab = fabricate(&t, &set)?;
    progress.stage("nesting");
    let sheets = lamella_fabrication::nest::nest_for(&t, &fab.parts)?;
    progress.stage("files");
    let mut files: BTreeMap<String, Vec<u8>> = BTreeMap::new();
    if want("json") {
        files.insert(
            "strips.json".into(),
            lamella_exporters::stripjson::strips_json(&set).into_bytes(),
        );
        files.insert(
            "slats.json".into(),
            lamella_exporters::stripjson::slats_json(&set).into_bytes(),
        );
    }
    let mut schedules = lamella_exporters::schedules::schedules(&t, &fab, &sheets);
    // The stress of bending and twisting each slat onto its strip: a schedule like the others,
    // so the book prints it too.
    let stresses = lamella_fabrication::feasibility::slat_stresses(&t, &set);
    schedules.push((
        "schedules/slat_stresses.csv".into(),
        lamella_exporters::schedules::stress_csv(&stresses),
    ));
    for (n, b) in &schedules {
        let is_json = n.ends_with(".json");
        if (is_json && want("json")) || (!is_json && want("csv")) {
            files.insert(n.clone(), b.clone());
        }
    }
    let version = match t.output.dxf_version {
        template::DxfVersion::R12 => DxfVersion::R12,
        template::DxfVersion::R2000 => DxfVersion::R2000,
    };
    let export = |e: lamella_exporters::ExportError| CliError::Failed(e.to_string());
    // Cut files are independent of each other: written on the machine's cores.
    use lamella_fabrication::pipeline::parallel_map;
    if want("dxf") {
        let named = |s: &Sheet| {
            (
                format!("sheets/{}.dxf", s.id),
                sheet_dxf(s, &fab.parts, &t.scenario, version),
            )
        };
        for (name, bytes) in parallel_map(&sheets, named) {
            files.insert(name, bytes.map_err(export)?);
        }
        // A drawing per nested part, and per glass panel: glass is ordered made to size.
        let nested: Vec<&lamella_fabrication::parts::Part> = fab
            .parts
            .iter()
            .filter(|p| p.nested || p.kind == lamella_fabrication::parts::PartKind::GlassPanel)
            .collect();
        let named = |p: &&lamella_fabrication::parts::Part| {
            (format!("parts/{}.dxf", p.id), part_dxf(p, version))
        };
        for (name, bytes) in parallel_map(&nested, named) {
            files.insert(name, bytes.map_err(export)?);
        }
    }
    if want("svg") {
        let named = |s: &Sheet| {
            (
                format!("sheets/{}.svg", s.id),
                sheet_svg(s, &fab.parts, &t.scenario),
            )
        };
        for (name, text) in parallel_map(&sheets, named) {
            files.insert(name, text.map_err(export)?.into_bytes());
        }
    }
    let (utilization, lower_bound_ratio) =
        lamella_fabrication::nest::utilization_and_bound(&fab.parts, &sheets);
    let found = lamella_fabrication::report::findings(
        &set,
        &fab.warnings,
        &fab.notes,
        lamella_fabrication::feasibility::stress_warnings(&stresses, &set),
    );
    let summary = lamella_exporters::summary::summary_lines(
        &t,
        &set,
        &fab,
        &sheets,
        &found,
        (utilization, lower_bound_ratio),
    );
    let parts: u32 = fab.parts.iter().map(|p| p.quantity).sum();
    let (warnings, system_notes, strip_messages, worst_boundary_mm) = (
        &found.warnings,
        &found.system_notes,
        &found.strips,
        found.worst_boundary_mm,
    );
    // Every warning, one per line: the book's summary page only has room for the first ones.
    let mut wtext: String = warnings.iter().map(|w| format!("{w}\n")).collect();
    if wtext.is_empty() {
        wtext.push_str("(no warnings)\n");
    }
    files.insert("warnings.txt".into(), wtext.into_bytes());
    let ntext = lamella_fabrication::report::notes_text(system_notes, strip_messages);
    files.insert("notes.txt".into(), ntext.into_bytes());
    if want("pdf") {
        files.insert(
            "book.pdf".into(),
            lamella_exporters::book::book(&t, &fab, &sheets, &schedules, &summary)
                .map_err(export)?,
        );
    }
    let (mut model_solids, mut hardware_solids) = (0, 0);
    if model {
        progress.stage("3D model");
        let groups = lamella_fabrication::model3d::assembly(&t, &set, &fab);
        model_solids = groups.iter().map(|g| g.parts.len()).sum::<usize>();
        // Solids that are not schedule parts: the bolts.
        let ids: std::collections::BTreeSet<&str> =
            fab.parts.iter().map(|p| p.id.as_str()).collect();
        hardware_solids = groups
            .iter()
            .flat_map(|g| &g.parts)
            .filter(|m| !ids.contains(m.name.as_str()))
            .count();
        // The two writers read the same model: the STEP file on a second core meanwhile.
        let (glb, step) = std::thread::scope(|scope| {
            let step = want("step")
                .then(|| scope.spawn(|| lamella_exporters::step::step(&t.scenario.name, &groups)));
            let glb = want("glb").then(|| lamella_exporters::gltf::glb(&t.scenario.name, &groups));
            let step = step.map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
            (glb, step)
        });
        if let Some(bytes) = glb {
            files.insert("model/assembly.glb".into(), bytes.map_err(export)?);
        }
        if let Some(text) = step {
            files.insert(
                "model/assembly.step".into(),
                text.map_err(export)?.into_bytes(),
            );
        }
    }
    if want("step") {
        files.insert(
            "model/strips.step".into(),
            lamella_exporters::step::strip_set_step(&t.scenario.name, &set).into_bytes(),
        );
    }
    let listed = file_list(&files);
    let manifest = json!({
        "format": crate::output::MANIFEST_FORMAT,
        "version": 1,
        "lamella_version": env!("CARGO_PKG_VERSION"),
        "scenario": t.scenario.name,
        "system": t.system.name,
        "template_sha256": sha256_hex(text.as_bytes()),
        "web_file": web_file_json(&t, &set),
        "units": {"web": "m", "fabrication": "mm"},
        "counts": {
            "strips": set.strips.len(),
            "slats": set.slats.len(),
            "part_types": fab.parts.len(),
            "parts": parts,
            "sheets": sheets.len(),
            "nodes": fab.node_count,
            "mid_grid_connections": fab.mid_count,
            "model_solids": model_solids,
            "model_hardware_solids": hardware_solids,
            "warnings": warnings.len(),
            "notes": system_notes.len() + strip_messages.designed.len(),
        },
        "utilization": (utilization * 1e6).round() / 1e6,
        "node_joint": fab.joint.as_ref().map(joint_json),
        "files": listed,
    });
    let mut mtext = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    mtext.push('\n');
    files.insert("manifest.json".into(), mtext.into_bytes());
    let report = BuildReport {
        files: files.iter().map(|(p, b)| (p.clone(), b.len())).collect(),
        strips: set.strips.len(),
        slats: set.slats.len(),
        part_types: fab.parts.len(),
        parts,
        sheets: sheets.len(),
        utilization,
        lower_bound_ratio,
        worst_boundary_mm,
        warnings: warnings.clone(),
    };
    Ok(Built {
        template: t,
        set,
        fab,
        sheets,
        files,
        report,
    })
}

/// The manifest's record of a user's web file: its path as the project gives it and the
/// SHA-256 of the bytes the build read (`null` for a generated web).
fn web_file_json(t: &Template, set: &StripSet) -> serde_json::Value {
    let Some(f) = t.web.file() else {
        return serde_json::Value::Null;
    };
    json!({
        "path": f.file,
        "sha256": set.web_source_sha256,
        "units": f.units.map_or("m", |u| u.name()),
        "scale": f.scale,
    })
}

/// The manifest's list of files: path, SHA-256 and size of each.
fn file_list(files: &BTreeMap<String, Vec<u8>>) -> Vec<serde_json::Value> {
    files
        .iter()
        .map(|(p, b)| json!({"path": p, "sha256": sha256_hex(b), "bytes": b.len()}))
        .collect()
}

/// Adds `manifest.json` to the files of a smaller output folder (`strips`): the command, its
/// source and every file's hash. It marks the folder as a Lamella output that a later run may
/// replace.
pub fn add_manifest(files: &mut BTreeMap<String, Vec<u8>>, command: &str, source: &str) {
    let listed = file_list(files);
    let manifest = json!({
        "format": crate::output::MANIFEST_FORMAT,
        "version": 1,
        "lamella_version": env!("CARGO_PKG_VERSION"),
        "command": command,
        "source": source,
        "files": listed,
    });
    let mut text = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    text.push('\n');
    files.insert("manifest.json".into(), text.into_bytes());
}

/// The node joint's layout and fit for the manifest (mm, degrees), six decimals.
fn joint_json(j: &lamella_fabrication::fabricate::JointReport) -> serde_json::Value {
    let r = |v: f64| (v * 1e6).round() / 1e6;
    let (l, f) = (&j.layout, &j.fit);
    json!({
        "nodes": j.joints.len(),
        "beam_ends": j.joints.iter().map(|n| n.ends.len()).sum::<usize>(),
        "smallest_line_angle_deg": r(l.smallest_angle_deg),
        "smallest_line_angle_node": l.smallest_angle_node,
        "web_inner_mm": r(l.web_inner_mm),
        "web_reach_mm": r(l.web_reach_mm),
        "packer_mm": r(l.packer_mm),
        "holes_placed": f.holes_placed,
        "max_hole_misfit_mm": r(f.max_misfit_mm),
        "allowed_hole_misfit_mm": r(f.allowed_misfit_mm),
        "max_hole_move_mm": r(f.max_hole_move_mm),
        "worst_hole_move": f.worst_hole_move,
        "max_side_shift_mm": r(f.max_side_shift_mm),
        "worst_side_shift": f.worst_side_shift,
    })
}
