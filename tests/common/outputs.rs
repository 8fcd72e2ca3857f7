//! Readers of a `lamella build` folder for the integration tests: the schedules as rows, the
//! cut files through ezdxf/shapely, the model through the Khronos validator and OCCT, the
//! documents through rsvg-convert, qpdf and pdftoppm; and grid runs for topology counts.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use lamella_core::{Family, Web};

use super::*;

pub fn build(scenario: &str, out: &Path) {
    build_with(scenario, out, &[]);
}

/// `lamella build scenario -o out --quiet` with `extra` arguments; asserts success.
pub fn build_with(scenario: &str, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "build",
        scenario,
        "-o",
        out.to_str().expect("utf8"),
        "--quiet",
    ];
    args.extend(extra);
    let o = lamella(&args);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

/// One build of `scenario` per test binary, shared by its tests: made on first use in the
/// target's test folder (replacing the previous run's build there) and kept for later runs
/// to replace, so that no test leaves a copy in the system's temporary folder.
pub fn shared_build(scenario: &str) -> std::path::PathBuf {
    static BUILDS: std::sync::Mutex<BTreeMap<String, std::path::PathBuf>> =
        std::sync::Mutex::new(BTreeMap::new());
    let mut builds = BUILDS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(p) = builds.get(scenario) {
        return p.clone();
    }
    let exe = std::env::current_exe().expect("test binary");
    let stem = exe
        .file_stem()
        .and_then(|s| s.to_str())
        .expect("test binary name");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{stem}-{scenario}"));
    build_with(scenario, &out, &["--force"]);
    builds.insert(scenario.to_string(), out.clone());
    out
}

/// The fields of one CSV record (RFC 4180 quoting; no line breaks inside fields here).
pub fn csv_fields(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                out.last_mut().expect("field").push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(String::new()),
            (c, _) => out.last_mut().expect("field").push(c),
        }
    }
    out
}

pub fn csv(out: &Path, name: &str) -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(out.join("schedules").join(name)).expect("csv");
    let mut lines = text.lines();
    let header = csv_fields(lines.next().expect("header"));
    lines
        .map(|l| {
            let fields = csv_fields(l);
            assert_eq!(fields.len(), header.len(), "{name}: `{l}`");
            header.iter().cloned().zip(fields).collect()
        })
        .collect()
}

pub fn hardware_count(out: &Path, item: &str) -> u32 {
    // A kind of bolt may come in several lengths, a line each.
    csv(out, "hardware.csv")
        .iter()
        .filter(|r| r["item"] == item)
        .map(|r| r["count"].parse::<u32>().expect("count"))
        .sum()
}

pub fn part_quantity(
    out: &Path,
    file: &str,
    pred: impl Fn(&BTreeMap<String, String>) -> bool,
) -> u32 {
    csv(out, file)
        .iter()
        .filter(|r| pred(r))
        .map(|r| r["quantity"].parse::<u32>().expect("qty"))
        .sum()
}

/// Runs the ezdxf/shapely checks of `tests/validators/check_cutfiles.py`.
pub fn check_cut_files(out: &Path, margin_mm: f64) {
    let py = validator_python();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/validators/check_cutfiles.py");
    let o = Command::new(py)
        .arg(script)
        .arg(out)
        .arg(margin_mm.to_string())
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "cut files rejected: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).expect("report");
    eprintln!("cut files: {r}");
    // The checks ran on what they claim: holes compared, and a label on every part file.
    let n = |k: &str| r[k].as_u64().unwrap_or(0);
    assert!(n("holes_checked") > 0, "no hole was compared: {r}");
    assert!(n("part_files") > 0 && n("sheets") > 0, "{r}");
    // Every outline, on every part file and sheet, names its part in XDATA.
    assert_eq!(
        n("outlines_named"),
        n("part_files") + n("parts_on_sheets"),
        "named outlines: {r}"
    );
    // Glass panels carry a sticker, not an engraving (counted apart, never engraved).
    assert_eq!(
        n("labels_checked") + n("glass_unmarked"),
        n("part_files"),
        "labels checked: {r}"
    );
    // Glass panels are scheduled in panels.csv, not parts.csv.
    let glass = csv(out, "panels.csv").len() as u64;
    assert_eq!(n("glass_unmarked"), glass, "glass part files: {r}");
    // ... and ordered made to size, one drawing each: none is nested on a sheet.
    assert_eq!(n("glass_ids_on_sheets"), 0, "glass nested on sheets: {r}");
    if glass > 0 {
        let order = csv(out, "glass_order.csv");
        assert_eq!(order.len() as u64, glass, "every panel ordered");
        for o in &order {
            let dxf = out.join("parts").join(format!("{}.dxf", o["id"]));
            assert!(dxf.is_file(), "{}: no drawing to order it by", o["id"]);
        }
        let bought = csv(out, "materials.csv");
        let row = bought
            .iter()
            .find(|m| m["stock"] == "ordered panels")
            .expect("glass bought as ordered panels");
        assert_eq!(row["count"], glass.to_string(), "{row:?}");
    }
    // Labels 5 mm clear of edges, holes and marks on all but the smallest parts.
    assert_eq!(
        n("labels_5mm_clear") + n("labels_small_parts"),
        n("labels_checked"),
        "{r}"
    );
    assert!(n("labels_5mm_clear") > n("labels_small_parts"), "{r}");
    // Besides its ID, a double lamella's slat carries the block part ID between the marks of
    // every block on it (on both twins), where the block is long enough for the text: every
    // block of 50 mm or more.
    let blocks = if out.join("schedules/blocks.csv").exists() {
        csv(out, "blocks.csv")
    } else {
        Vec::new()
    };
    let len = |b: &std::collections::BTreeMap<String, String>| {
        b["to_mm"].parse::<f64>().expect("to") - b["from_mm"].parse::<f64>().expect("from")
    };
    let long = blocks.iter().filter(|b| len(b) >= 49.95).count() as u64;
    let texts = n("engraved_texts") - n("labels_checked");
    assert!(
        texts >= 2 * long && texts <= 2 * blocks.len() as u64,
        "{texts} block IDs engraved for {} blocks ({long} of 50 mm or more): {r}",
        blocks.len()
    );
}

/// The Khronos validator on `model/assembly.glb`: no errors, no warnings, no unused objects,
/// and every mesh node named by a part ID of the schedules (or a bolt `<prefix>-B-<node>`);
/// every slat is there.
pub fn check_gltf(out: &Path, prefix: &str) {
    let nm = validator_node_modules();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/validators/validate_gltf.js");
    let o = Command::new("node")
        .env("NODE_PATH", &nm)
        .arg(script)
        .arg(out.join("model/assembly.glb"))
        .output()
        .expect("node runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).expect("report");
    assert_eq!(r["errors"], 0, "glTF errors: {}", r["messages"]);
    assert_eq!(r["warnings"], 0, "glTF warnings: {}", r["messages"]);
    // An unused object (a material no part wears) is only an info to the validator, but a
    // viewer lists it as if the model had such parts.
    assert_eq!(r["unused"], serde_json::json!([]), "unused glTF objects");
    let mut ids: std::collections::BTreeSet<String> = Default::default();
    for f in [
        "parts.csv",
        "blocks_spacers.csv",
        "cutlist.csv",
        "panels.csv",
    ] {
        ids.extend(csv(out, f).into_iter().map(|r| r["id"].clone()));
    }
    let names: Vec<String> = r["mesh_nodes"]
        .as_array()
        .expect("names")
        .iter()
        .map(|v| v.as_str().expect("name").to_string())
        .collect();
    // Bolts: `<prefix>-B-<node>…`, or a spacer bolt `<prefix>-B-<beam strip>-SP<k>` named by
    // the beam strip (without its prefix) it is modelled from.
    let spacer_bolt_of = |n: &str| {
        let rest = n.strip_prefix(&format!("{prefix}-B-"))?;
        let (strip, k) = rest.rsplit_once("-SP")?;
        k.parse::<u32>().ok()?;
        Some(format!("{prefix}-{strip}"))
    };
    for n in &names {
        assert!(
            ids.contains(n)
                || n.starts_with(&format!("{prefix}-B-N"))
                || spacer_bolt_of(n).is_some_and(|b| ids.contains(&b)),
            "mesh node {n} is not a part ID"
        );
    }
    for r in csv(out, "parts.csv")
        .iter()
        .filter(|r| r["kind"] == "slat" || r["kind"] == "beam strip")
    {
        assert!(names.contains(&r["id"]), "{} has no mesh", r["id"]);
    }
}

/// OpenCASCADE (XDE) on `model/assembly.step`: every solid valid, one per schedule piece named
/// with its ID (their number is the manifest's part count) and the bolts besides, coloured; slat volumes against length × width × thickness
/// minus their holes (which are built into the solids), within the 0.1 % the 3D hand-off asks
/// (measured 0.043 % on the roof: the twisted A slats, whose blanks are measured along their
/// mid-width line).
pub fn check_step(out: &Path) -> serde_json::Value {
    let py = validator_python();
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
            .expect("json");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/validators/check_step.py");
    let o = Command::new(py)
        .arg(script)
        .arg(out)
        .arg("1e-3")
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "STEP rejected: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).expect("report");
    eprintln!("STEP: {r}");
    assert!(
        r["slats_checked"].as_u64().unwrap_or(0) > 0,
        "no slat volume judged: {r}"
    );
    if m["node_joint"].is_object() {
        // Joint holes judged on their bolts, and clash pairs actually judged.
        assert!(r["joint_holes_on_bolts"].as_u64().unwrap_or(0) > 0, "{r}");
        assert!(r["clash_pairs_checked"].as_u64().unwrap_or(0) > 0, "{r}");
        // At every node joint, not a sample: one per node bolt.
        assert_eq!(
            r["clash_nodes"].as_u64(),
            Some(u64::from(hardware_count(out, "node bolt"))),
            "{r}"
        );
    }
    // Every coupling block judged against the shank of at least the bolt of its own joint.
    let block_pieces: u64 = csv(out, "blocks_spacers.csv")
        .iter()
        .filter(|r| r["kind"] == "block")
        .map(|r| r["quantity"].parse::<u64>().expect("quantity"))
        .sum();
    if block_pieces > 0 {
        assert!(
            r["block_shank_pairs"].as_u64().unwrap_or(0) >= block_pieces,
            "{block_pieces} blocks, not all judged against a bolt: {r}"
        );
    }
    // Every placed block's volume against its cuboid (within the slats' limit).
    assert_eq!(
        r["blocks_volume_checked"].as_u64(),
        Some(block_pieces),
        "blocks judged by volume: {r}"
    );
    // Every plate and tube a bolt passes (joint plates, packers, sleeves) is bored in 3D as
    // its flat part or cut-list entry is, each bore on a bolt.
    let bored_pieces: u64 = ["parts.csv", "cutlist.csv"]
        .iter()
        .flat_map(|f| csv(out, f))
        .filter(|r| ["joint plate", "packer", "sleeve"].contains(&r["kind"].as_str()))
        .filter(|r| {
            r.get("hole_count").is_some_and(|n| n != "0")
                || r.get("section_mm").is_some_and(|s| s.contains("bore"))
        })
        .map(|r| r["quantity"].parse::<u64>().expect("quantity"))
        .sum();
    assert_eq!(
        r["bored_plates_checked"].as_u64().unwrap_or(0),
        bored_pieces,
        "{r}"
    );
    // Every spacer on a node axis (blocks_spacers.csv) is bored on its bolt's axis.
    let bar_cut: std::collections::BTreeSet<String> = csv(out, "cutlist.csv")
        .into_iter()
        .map(|r| r["id"].clone())
        .collect();
    let node_spacers: u64 = csv(out, "blocks_spacers.csv")
        .iter()
        .filter(|r| r["kind"] == "spacer" && !bar_cut.contains(&r["id"]))
        .map(|r| r["quantity"].parse::<u64>().expect("quantity"))
        .sum();
    assert_eq!(
        r["node_spacers_on_bolts"].as_u64().unwrap_or(0),
        node_spacers,
        "{r}"
    );
    // Both strips of a beam are drilled for each spacer bolt, and the STEP check found a
    // spacer bolt through each of those holes.
    let hw = std::fs::read_to_string(out.join("schedules/hardware.csv")).expect("hardware.csv");
    let spacer_bolts: u64 = hw
        .lines()
        .filter(|l| l.starts_with("spacer bolt,"))
        .filter_map(|l| l.split(',').nth(2)?.parse::<u64>().ok())
        .sum();
    assert_eq!(
        r["spacer_holes_on_spacer_bolts"].as_u64().unwrap_or(0),
        2 * spacer_bolts,
        "{r}"
    );
    // strips.step: the centre curve and both boundaries of every strip, and its surface.
    let strips = m["counts"]["strips"].as_u64().expect("strips");
    let script = "import sys\n\
                  from OCP.STEPControl import STEPControl_Reader\n\
                  from OCP.TopExp import TopExp_Explorer\n\
                  from OCP.TopAbs import TopAbs_EDGE\n\
                  from OCP.IFSelect import IFSelect_RetDone\n\
                  r = STEPControl_Reader()\n\
                  assert r.ReadFile(sys.argv[1]) == IFSelect_RetDone\n\
                  r.TransferRoots()\n\
                  from OCP.TopAbs import TopAbs_FACE\n\
                  from OCP.BRepCheck import BRepCheck_Analyzer\n\
                  s = r.OneShape()\n\
                  assert BRepCheck_Analyzer(s).IsValid()\n\
                  def count(kind):\n\
                  \x20   e = TopExp_Explorer(s, kind)\n\
                  \x20   n = 0\n\
                  \x20   while e.More():\n\
                  \x20       n += 1\n\
                  \x20       e.Next()\n\
                  \x20   return n\n\
                  print(count(TopAbs_FACE), count(TopAbs_EDGE))\n";
    let py = validator_python();
    let o = Command::new(py)
        .args(["-c", script])
        .arg(out.join("model/strips.step"))
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "strips.step: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let counts: Vec<u64> = String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .map(|v| v.parse().expect("count"))
        .collect();
    // One ruled surface per strip; its three curves plus the surface's own four edges.
    assert_eq!(counts[0], strips, "strips.step surfaces");
    assert_eq!(counts[1], 7 * strips, "strips.step edges");
    r
}

pub fn check_documents(out: &Path) {
    let mut svgs = 0;
    for e in std::fs::read_dir(out.join("sheets")).expect("sheets") {
        let p = e.expect("entry").path();
        if p.extension().and_then(|e| e.to_str()) == Some("svg") {
            let png = out.join("check.png");
            // A small raster: at its default 90 dpi a 3 m sheet is a 10000-pixel image.
            let o = Command::new("rsvg-convert")
                .args(["-w", "600", "--keep-aspect-ratio"])
                .arg(&p)
                .arg("-o")
                .arg(&png)
                .output()
                .expect("rsvg-convert runs");
            assert!(
                o.status.success(),
                "{}: {}",
                p.display(),
                String::from_utf8_lossy(&o.stderr)
            );
            svgs += 1;
        }
    }
    assert!(svgs > 0);
    let book = out.join("book.pdf");
    let o = Command::new("qpdf")
        .arg("--check")
        .arg(&book)
        .output()
        .expect("qpdf runs");
    assert!(
        o.status.success(),
        "qpdf: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    let o = Command::new("pdftoppm")
        .args(["-r", "30", "-png", "-f", "1", "-l", "3"])
        .arg(&book)
        .arg(out.join("page"))
        .output()
        .expect("pdftoppm runs");
    assert!(
        o.status.success(),
        "pdftoppm: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(super::erection::check_erection(out) > 0, "no node compared");
    // The book says what it is to a PDF reader (poppler's pdfinfo).
    let o = Command::new("pdfinfo")
        .arg(&book)
        .output()
        .expect("pdfinfo runs");
    let info = String::from_utf8_lossy(&o.stdout);
    let field = |k: &str| {
        info.lines()
            .find_map(|l| l.strip_prefix(k).map(|v| v.trim().to_string()))
            .unwrap_or_default()
    };
    assert!(field("Title:").ends_with(": fabrication book"), "{info}");
    assert!(field("Creator:").starts_with("Lamella "), "{info}");
    assert!(field("Subject:").contains("construction system"), "{info}");
}

/// Runs of present vertices along `family` through `(i, j)` (the vertex included).
pub fn run_len(
    web: &Web,
    i: usize,
    j: usize,
    family: Family,
    keep: &dyn Fn(usize, usize) -> bool,
) -> usize {
    let (di, dj) = family.step();
    let mut n = 1;
    for dir in [1i64, -1] {
        let (mut a, mut b) = (i, j);
        while let Some((x, y)) = web.offset(a, b, di * dir, dj * dir) {
            if web.position(x, y).is_none() {
                break;
            }
            if keep(x, y) {
                n += 1;
            }
            (a, b) = (x, y);
        }
    }
    n
}

/// Asserts that two build manifests list the same files with the same SHA-256 (the manifests
/// themselves aside) and returns how many files were compared; the web files they were built
/// from must differ, or the comparison would prove nothing.
pub fn assert_same_packages(a: &serde_json::Value, b: &serde_json::Value) -> usize {
    let files = |m: &serde_json::Value| -> Vec<(String, String)> {
        m["files"]
            .as_array()
            .expect("files")
            .iter()
            .map(|f| (f["path"].to_string(), f["sha256"].to_string()))
            .collect()
    };
    let (fa, fb) = (files(a), files(b));
    let differ: Vec<&(String, String)> = fa.iter().filter(|f| !fb.contains(f)).collect();
    assert!(
        differ.is_empty(),
        "{} of {} files differ, first {:?}",
        differ.len(),
        fa.len(),
        differ.first()
    );
    assert_eq!(fa.len(), fb.len());
    assert_ne!(a["web_file"]["sha256"], b["web_file"]["sha256"]);
    fa.len()
}

/// The pages of the PDF `pdf` as poppler's `pdftotext` reads them (`-layout` keeps the columns
/// where they stand), split at its form feeds; the last piece after the final feed included.
pub fn pdf_pages(pdf: &Path, layout: bool) -> Vec<String> {
    let mut cmd = Command::new("pdftotext");
    if layout {
        cmd.arg("-layout");
    }
    let o = cmd.arg(pdf).arg("-").output().expect("pdftotext runs");
    assert!(o.status.success(), "pdftotext failed");
    String::from_utf8_lossy(&o.stdout)
        .split('\u{c}')
        .map(str::to_string)
        .collect()
}
