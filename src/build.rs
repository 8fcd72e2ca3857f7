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
use lamella_exporters::fmt_fixed;
use lamella_exporters::svg::sheet_svg;
use lamella_fabrication::nest::{NestOptions, Sheet, SheetType, nest};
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
/// Warnings other than the strips' listed on the book's summary page (all of them go to
/// `warnings.txt`; the strips' are grouped by kind).
const BOOK_WARNINGS: usize = 40;

/// Nests the fabrication's sheet parts on the template's boards with its gap, margin and kerf.
pub fn nest_parts(t: &Template, fab: &Fabrication) -> Result<Vec<Sheet>, CliError> {
    let stock: Vec<SheetType> = t
        .stock
        .boards
        .iter()
        .map(|b| SheetType {
            material: b.material.clone(),
            thickness_mm: b.thickness_mm,
            length_mm: b.length_mm,
            width_mm: b.width_mm,
        })
        .collect();
    let nest_opts = NestOptions::new(
        t.nesting.part_gap_mm,
        t.nesting.sheet_margin_mm,
        t.nesting.kerf_mm,
    );
    Ok(nest(&fab.parts, &stock, &nest_opts, &t.scenario.id_prefix)?)
}

/// Utilization of `sheets` (Σ nested part area / Σ sheet area) and how close their count comes
/// to its lower bound: Σ over stock types of ⌈Σ part area / sheet area⌉ sheets, as a share of
/// the sheet area used.
pub fn utilization_and_bound(fab: &Fabrication, sheets: &[Sheet]) -> (f64, f64) {
    let part_area: f64 = fab
        .parts
        .iter()
        .filter(|p| p.nested)
        .map(|p| p.area_mm2() * p.quantity as f64)
        .sum();
    let sheet_area: f64 = sheets.iter().map(Sheet::area_mm2).sum();
    let mut bound_area = 0.0;
    let mut seen: Vec<String> = Vec::new();
    for s in sheets {
        let key = format!("{}|{}", s.stock.material, s.stock.thickness_mm);
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let area: f64 = fab
            .parts
            .iter()
            .filter(|p| {
                p.nested
                    && p.material == s.stock.material
                    && (p.thickness_mm - s.stock.thickness_mm).abs() < 1e-9
            })
            .map(|p| p.area_mm2() * p.quantity as f64)
            .sum();
        let one = s.area_mm2();
        bound_area += (area / one).ceil() * one;
    }
    (
        part_area / sheet_area.max(1e-9),
        bound_area / sheet_area.max(1e-9),
    )
}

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
    let sheets = nest_parts(&t, &fab)?;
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
    let schedules = lamella_exporters::schedules::schedules(&t, &fab, &sheets);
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
                sheet_dxf(s, &fab.parts, version),
            )
        };
        for (name, bytes) in parallel_map(&sheets, named) {
            files.insert(name, bytes.map_err(export)?);
        }
        let nested: Vec<&lamella_fabrication::parts::Part> =
            fab.parts.iter().filter(|p| p.nested).collect();
        let named = |p: &&lamella_fabrication::parts::Part| {
            (format!("parts/{}.dxf", p.id), part_dxf(p, version))
        };
        for (name, bytes) in parallel_map(&nested, named) {
            files.insert(name, bytes.map_err(export)?);
        }
    }
    if want("svg") {
        let named = |s: &Sheet| (format!("sheets/{}.svg", s.id), sheet_svg(s, &fab.parts));
        for (name, text) in parallel_map(&sheets, named) {
            files.insert(name, text.into_bytes());
        }
    }
    let (utilization, lower_bound_ratio) = utilization_and_bound(&fab, &sheets);
    let mut warnings = fab.warnings.clone();
    let stresses = lamella_fabrication::feasibility::slat_stresses(&t, &set);
    warnings.extend(lamella_fabrication::feasibility::stress_warnings(&stresses));
    if want("csv") {
        files.insert(
            "schedules/slat_stresses.csv".into(),
            lamella_exporters::schedules::stress_csv(&stresses),
        );
    }
    let others = warnings.len();
    let strip_messages = lamella_fabrication::report::strip_messages(&set);
    warnings.extend(strip_messages.warnings.iter().cloned());
    // The system's notes go to notes.txt; how the web was read (naming its file) only to the
    // book, so that the same web in other units gives the same files.
    let system_notes: Vec<String> = (fab.notes.iter().cloned())
        .chain(strip_messages.note.clone())
        .collect();
    let notes: Vec<String> = (set.web_notes.iter().chain(&system_notes).cloned()).collect();
    let worst_boundary_mm = set
        .strips
        .iter()
        .flat_map(|s| s.boundaries.iter().map(|b| b.max_deviation_m * 1e3))
        .fold(0.0, f64::max);
    let parts: u32 = fab.parts.iter().map(|p| p.quantity).sum();
    let summary = vec![
        format!("Scenario: {} ({})", t.scenario.title, t.scenario.name),
        format!(
            "Construction system: {} ({})",
            t.system.title, t.system.name
        ),
        format!("Web: {}", web_line(&t, &set)),
        format!("Strips: {}, slats: {}", set.strips.len(), set.slats.len()),
        format!(
            "Nodes: {}, mid-grid connections: {}",
            fab.node_count, fab.mid_count
        ),
        format!("Parts: {} types, {} pieces", fab.parts.len(), parts),
        format!(
            "Sheets: {}, utilization {} % (sheet-count lower bound reached to {} %)",
            sheets.len(),
            fmt_fixed(100.0 * utilization, 1),
            fmt_fixed(100.0 * lower_bound_ratio, 1)
        ),
        format!(
            "Worst strip boundary deviation: {} mm",
            fmt_fixed(worst_boundary_mm, 4)
        ),
        format!("Warnings: {}", warnings.len()),
        String::new(),
        "Hardware:".into(),
    ]
    .into_iter()
    .chain(fab.hardware.iter().map(|h| {
        format!(
            "  {} x {}  (+{} spare)  {}",
            h.count, h.item, h.spare, h.designation
        )
    }))
    .chain(fab.joint.iter().flat_map(joint_summary))
    .chain(fab.single.iter().flat_map(|r| r.summary_lines()))
    .chain(std::iter::once(String::new()))
    .chain(lamella_fabrication::report::book_lines(
        &notes,
        &warnings[..others],
        &strip_messages,
        BOOK_WARNINGS,
    ))
    .collect::<Vec<_>>();
    // Every warning, one per line: the book's summary page only has room for the first ones.
    let mut wtext: String = warnings.iter().map(|w| format!("{w}\n")).collect();
    if wtext.is_empty() {
        wtext.push_str("(no warnings)\n");
    }
    files.insert("warnings.txt".into(), wtext.into_bytes());
    let ntext = lamella_fabrication::report::notes_text(&system_notes, &strip_messages);
    files.insert("notes.txt".into(), ntext.into_bytes());
    if want("pdf") {
        files.insert(
            "book.pdf".into(),
            lamella_exporters::book::book(&t, &fab, &sheets, &schedules, &summary),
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
            files.insert("model/assembly.glb".into(), bytes);
        }
        if let Some(text) = step {
            files.insert("model/assembly.step".into(), text.into_bytes());
        }
    }
    if want("step") {
        // Exact NURBS: centre curve and both boundaries of every strip.
        let mut curves = Vec::new();
        for s in &set.strips {
            let as_curve = |n: String, b: &lamella_core::bspline::BSpline| {
                lamella_exporters::step::NamedCurve {
                    name: n,
                    degree: b.degree(),
                    knots: b.knots().to_vec(),
                    control_points: b.control_points().iter().map(|p| [p.x, p.y, p.z]).collect(),
                }
            };
            curves.push(as_curve(format!("{} centre", s.id), &s.curve.spline));
            for (k, b) in s.boundaries.iter().enumerate() {
                curves.push(as_curve(format!("{} boundary {}", s.id, k + 1), &b.spline));
            }
        }
        // The strip surfaces: ruled between the two boundaries, which share their knots.
        let surfaces: Vec<lamella_exporters::step::NamedSurface> = set
            .strips
            .iter()
            .filter(|s| s.boundaries.len() == 2)
            .filter(|s| s.boundaries[0].spline.knots() == s.boundaries[1].spline.knots())
            .map(|s| lamella_exporters::step::NamedSurface {
                name: format!("{} surface", s.id),
                degree: s.boundaries[0].spline.degree(),
                knots: s.boundaries[0].spline.knots().to_vec(),
                rows: [0, 1].map(|k| {
                    s.boundaries[k]
                        .spline
                        .control_points()
                        .iter()
                        .map(|p| [p.x, p.y, p.z])
                        .collect()
                }),
            })
            .collect();
        files.insert(
            "model/strips.step".into(),
            lamella_exporters::step::strips_step(&t.scenario.name, &curves, &surfaces).into_bytes(),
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
        warnings,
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

/// The summary's description of the web: where it came from and its size.
fn web_line(t: &Template, set: &StripSet) -> String {
    let n = set.web.vertex_count();
    match t.web.file() {
        Some(f) => format!(
            "{} from {} ({n} vertices in the strip web{})",
            set.web
                .web_type()
                .map_or("untyped", lamella_core::WebType::name),
            f.file,
            if set.web.refinement().is_some() {
                ", refined 2 × 2"
            } else {
                ""
            }
        ),
        None => format!("{n} vertices"),
    }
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

/// The node joint's summary lines for the book: what it is made of, how the beams meet it.
fn joint_summary(j: &lamella_fabrication::fabricate::JointReport) -> Vec<String> {
    let (l, f) = (&j.layout, &j.fit);
    let mm = |v: f64| fmt_fixed(v, 2);
    vec![
        String::new(),
        "Node joint (the same at every node; for the engineer's review):".into(),
        format!(
            "  3 ears {} x {} mm on the node bolt; webs {} mm thick from {} to {} mm off the \
             axis; packers {} mm",
            mm(l.ear_length_mm),
            mm(l.ear_width_mm),
            mm(l.web_thickness_mm),
            mm(l.web_inner_mm),
            mm(l.web_reach_mm),
            mm(l.packer_mm)
        ),
        format!(
            "  joint holes {} mm from the node, {} mm above and below mid-depth; smallest \
             intersection angle {} deg",
            mm(l.hole_from_axis_mm),
            mm(l.hole_offset_mm),
            fmt_fixed(l.smallest_angle_deg, 1)
        ),
        format!(
            "  {} beam holes placed on their web holes' axes (within {} mm), moved up to {} mm \
             from nominal ({})",
            f.holes_placed,
            fmt_fixed(f.max_misfit_mm, 4),
            mm(f.max_hole_move_mm),
            f.worst_hole_move
        ),
        format!(
            "  beam strips sprung into line up to {} mm at their joint holes ({})",
            mm(f.max_side_shift_mm),
            f.worst_side_shift
        ),
    ]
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
