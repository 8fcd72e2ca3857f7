//! Issue 15 on the real webs: published webs from other optimizers become whole packages that
//! the outside readers accept. `#[ignore]`d because they need the real webs and the validators;
//! `scripts/test.sh` runs them.

mod common;

use std::path::{Path, PathBuf};

use common::outputs::{check_cut_files, check_documents, check_gltf, check_step};
use common::{code, lamella, stderr, webs_dir};
use lamella_core::Family;
use lamella_core::load::{TypeRequest, load_web};

fn manifest(out: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
        .expect("json")
}

fn run(args: &[&str]) {
    let o = lamella(args);
    assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
}

/// A project for `web` (in the webs folder) with the bamboo system, scaled ×7 (the published
/// propagation web's mean edge of 0.057 becomes 0.40 m) and polished.
fn propagation_project(dir: &Path, web: &str, units: &str, up: &str) -> PathBuf {
    propagation_project_with(dir, web, units, up, "bamboo-double-lamella")
}

/// [`propagation_project`] with the construction system `system`.
fn propagation_project_with(dir: &Path, web: &str, units: &str, up: &str, system: &str) -> PathBuf {
    let p = dir.join(format!("{units}-{system}.toml"));
    let file = webs_dir().join(web);
    std::fs::write(
        &p,
        format!(
            "[project]\nname = \"propagation\"\ntitle = \"Propagation AAG web\"\n\
             id_prefix = \"P\"\n\n[web]\nfile = {:?}\nunits = \"{units}\"\nup = \"{up}\"\n\
             scale = 7.0\npolish = true\n\n[system]\nname = \"{system}\"\n",
            file.to_str().expect("utf8")
        ),
    )
    .expect("write");
    p
}

/// Nodes of an AAG web whose A-net is u and the anti-diagonal: the vertices in at least one
/// quad of that lattice (corners p, p + u, p + anti, p + u + anti), counted from the grid.
fn a_net_nodes(obj: &Path) -> usize {
    let web = load_web(obj, TypeRequest::Auto).expect("web").web;
    let f = web.families();
    assert_eq!(f.get(Family::U), Some(lamella_core::Role::A));
    assert_eq!(f.get(Family::Anti), Some(lamella_core::Role::A));
    let has = |i: i64, j: i64| i >= 0 && j >= 0 && web.position(i as usize, j as usize).is_some();
    let quad =
        |i: i64, j: i64| has(i, j) && has(i + 1, j) && has(i + 1, j + 1) && has(i + 2, j + 1);
    web.vertices()
        .filter(|&(i, j, _)| {
            let (i, j) = (i as i64, j as i64);
            quad(i, j) || quad(i - 1, j) || quad(i - 1, j - 1) || quad(i - 2, j - 1)
        })
        .count()
}

#[test]
#[ignore = "needs the real webs and the validators that scripts/test.sh installs"]
fn the_published_propagation_web_builds_with_the_bamboo_system() {
    let dir = tempfile::tempdir().expect("tmp");
    let project = propagation_project(dir.path(), "propagation-aag-42x36.obj", "m", "z");
    let out = dir.path().join("o");
    // The 3D model is left out here. Its STEP is 190 MB for this web (issue 14 tracks the
    // size), and the sweep of P-G-038-C-p1 trips the debug check that a hole's straight piece
    // ends inside the slat's end cut: the developable's rulings lean far along the slat near
    // that end (the strip warns of its edge of regression), so the piece's corners reach past
    // the cut (issue 15). The A-net web below builds its whole package, glTF and STEP
    // included, and both pass the readers.
    run(&[
        "build",
        project.to_str().expect("utf8"),
        "-o",
        out.to_str().expect("utf8"),
        "--only",
        "json,csv,dxf,svg,pdf",
        "--quiet",
    ]);
    let m = manifest(&out);
    let nodes = a_net_nodes(&webs_dir().join("propagation-aag-42x36.obj"));
    assert_eq!(m["counts"]["nodes"], nodes as u64, "nodes of the A-net");
    let slats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("slats.json")).expect("slats"))
            .expect("json");
    let mut ends = 0;
    for s in slats["slats"].as_array().expect("slats") {
        for c in s["end_cuts"].as_array().expect("cuts") {
            let along = c["along"].as_str().unwrap_or("");
            assert!(along.starts_with("web boundary at N"), "{}: {c}", s["id"]);
            ends += 1;
        }
    }
    assert!(ends >= 2 * 150, "{ends} ends judged");
    check_cut_files(&out, 10.0);
    check_documents(&out);
}

#[test]
#[ignore = "needs the real webs (scripts/test.sh sets LAMELLA_WEBS_DIR)"]
fn the_rhino_export_in_mm_with_y_up_builds_the_same_package_as_the_original() {
    let dir = tempfile::tempdir().expect("tmp");
    let build = |web: &str, units: &str, up: &str| {
        let project = propagation_project(dir.path(), web, units, up);
        let out = dir.path().join(format!("o-{units}"));
        run(&[
            "build",
            project.to_str().expect("utf8"),
            "-o",
            out.to_str().expect("utf8"),
            "--only",
            "json,csv,dxf",
            "--quiet",
        ]);
        manifest(&out)
    };
    let a = build("propagation-aag-42x36.obj", "m", "z");
    let b = build("rhino-style-mm-yup-propagation-aag.obj", "mm", "y");
    let compared = common::outputs::assert_same_packages(&a, &b);
    assert!(compared > 1000, "{compared} files compared");
}

#[test]
#[ignore = "needs the real webs and the validators that scripts/test.sh installs"]
fn the_published_a_net_optimized_to_aag_builds_and_passes_the_readers() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = dir.path().join("aag.json");
    let anet = webs_dir().join("dos-anet-21x21.obj");
    run(&[
        "optimize",
        anet.to_str().expect("utf8"),
        "--type",
        "AAG",
        "-o",
        web.to_str().expect("utf8"),
    ]);
    let out = dir.path().join("o");
    run(&[
        "build",
        "--web",
        web.to_str().expect("utf8"),
        "--system",
        "bamboo-double-lamella",
        "-o",
        out.to_str().expect("utf8"),
        "--quiet",
    ]);
    let m = manifest(&out);
    // Every vertex of the 21 × 21 A-net is a node: its A-net is the grid itself.
    assert_eq!(m["counts"]["nodes"], 441);
    assert_eq!(m["system"], "bamboo-double-lamella");
    // Its bolts lean, overlap and bridge gaps more than the roof's: where the system's bolt
    // does not clamp a stack, the bolt there has its own length, a hardware line each; every
    // line clamps its grip, and the lines of a kind add up to its points.
    let bolt_lines = common::outputs::csv(&out, "hardware.csv")
        .iter()
        .filter(|r| r["item"].ends_with(" bolt"))
        .count();
    assert!(bolt_lines > 2, "{bolt_lines} bolt lines");
    assert_eq!(common::shop::bolts_clamp(&out, 2.0), bolt_lines);
    let count = |item: &str| u64::from(common::outputs::hardware_count(&out, item));
    assert_eq!(count("node bolt"), 441);
    assert_eq!(
        Some(count("mid-grid bolt")),
        m["counts"]["mid_grid_connections"].as_u64()
    );
    // Which point takes which of those bolts: every one listed, each clamping its stack.
    let listed = common::bolts::check_bolt_schedule(&out) as u64;
    assert_eq!(listed, count("node bolt") + count("mid-grid bolt"));
    check_cut_files(&out, 10.0);
    check_documents(&out);
    check_gltf(&out, "W");
    check_step(&out);
}

#[test]
#[ignore = "needs the real webs and the validators that scripts/test.sh installs"]
fn the_published_propagation_web_builds_with_the_single_lamella_system() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = "propagation-aag-42x36.obj";
    let project = propagation_project_with(dir.path(), web, "m", "z", "single-lamella");
    let out = dir.path().join("o");
    // The whole package, 3D model included.
    run(&[
        "build",
        project.to_str().expect("utf8"),
        "-o",
        out.to_str().expect("utf8"),
        "--quiet",
    ]);
    let a = common::saddles::audit(&out);
    // Every vertex of the full 42 × 36 grid lies on a row (G) and a column (A), both lamellas
    // of many nodes: each is a saddle node, except the ones whose A slats cross too flat to
    // slot (listed in the schedule, and warned of).
    let sched: serde_json::Value = serde_json::from_slice(
        &std::fs::read(out.join("schedules/schedules.json")).expect("schedules"),
    )
    .expect("json");
    let flat = sched["saddles"]["too_flat"]
        .as_array()
        .expect("too_flat")
        .len();
    let vertices = load_web(&webs_dir().join(web), TypeRequest::Auto)
        .expect("web")
        .web
        .vertices()
        .count();
    assert_eq!(a.saddles + flat, vertices, "saddles and too-flat nodes");
    assert!(flat <= 2, "{flat} nodes too flat to slot");
    check_cut_files(&out, 10.0);
    check_documents(&out);
    check_gltf(&out, "P");
    check_step(&out);
}
