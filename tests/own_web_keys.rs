//! Issue 15: keys of a user's project that change what is built, each seen in the package:
//! a placement (`origin_m`), a boundary plane that ends strips and carries an edge lamella
//! (and the warning for the one that is not given), and a slat stress over the material's
//! strength named as a warning that `--deny-warnings` turns into exit 1; a polished web says
//! how far it moved.

mod common;

use std::path::Path;

use common::outputs::csv;
use common::{code, lamella, stderr};

/// The roof's exact web without its crop, as a user would bring it, in `dir`.
fn uncropped_roof(dir: &Path) -> std::path::PathBuf {
    let full = dir.join("roof.json");
    let o = lamella(&["web", "bamboo-roof", "-o", full.to_str().expect("utf8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&full).expect("read")).expect("json");
    json.as_object_mut().expect("object").remove("crop");
    let web = dir.join("unc.json");
    std::fs::write(&web, serde_json::to_string(&json).expect("json")).expect("write");
    web
}

fn project(dir: &Path, name: &str, extra_web: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(
        &p,
        format!(
            "[project]\nname = \"p\"\ntitle = \"p\"\nid_prefix = \"P\"\n\n[web]\n\
             file = \"unc.json\"\n{extra_web}\n\
             [[web.boundary]]\npoint_m = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, -1.0]\n\
             label = \"bottom\"\n\n[system]\nname = \"bamboo-double-lamella\"\n"
        ),
    )
    .expect("write");
    p
}

fn build(project: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "build",
        project.to_str().expect("utf8"),
        "-o",
        out.to_str().expect("utf8"),
        "--only",
        "json,csv",
        "--quiet",
    ];
    args.extend(extra);
    lamella(&args)
}

/// `origin_m` moves every node by exactly that (nodes.csv, mm) and, along the bottom plane,
/// changes no part; the
/// `bottom` plane at z = 0 ends the strips there (their end cuts name it) and carries an
/// edge lamella, while the missing `top` plane is a warning saying what is not built.
#[test]
fn origin_and_boundary_planes_show_in_the_package() {
    let dir = tempfile::tempdir().expect("tmp");
    uncropped_roof(dir.path());
    let (here, moved) = (dir.path().join("a"), dir.path().join("b"));
    let o = build(&project(dir.path(), "a.toml", ""), &here, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = build(
        &project(dir.path(), "b.toml", "origin_m = [10.0, -2.0, 0.0]"),
        &moved,
        &[],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (a, b) = (csv(&here, "nodes.csv"), csv(&moved, "nodes.csv"));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 100, "{} nodes", a.len());
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p["id"], q["id"]);
        for (k, d) in [("x_mm", 10_000.0), ("y_mm", -2_000.0), ("z_mm", 0.0)] {
            let (u, v): (f64, f64) = (p[k].parse().expect("mm"), q[k].parse().expect("mm"));
            assert!((v - u - d).abs() < 0.11, "{} {k}: {u} -> {v}", p["id"]);
        }
    }
    // Moved along the bottom plane (z = 0), the web's parts stay what they were.
    let parts_of =
        |o: &Path| std::fs::read_to_string(o.join("schedules/parts.csv")).expect("parts");
    assert!(
        parts_of(&here) == parts_of(&moved),
        "the parts changed when the web moved along its bottom plane"
    );
    let slats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(here.join("slats.json")).expect("slats"))
            .expect("json");
    let on_bottom = slats["slats"]
        .as_array()
        .expect("slats")
        .iter()
        .flat_map(|s| s["end_cuts"].as_array().expect("cuts"))
        .filter(|c| c["along"] == "bottom")
        .count();
    assert!(on_bottom > 20, "{on_bottom} ends cut on the bottom plane");
    let parts = csv(&here, "parts.csv");
    assert!(
        parts.iter().any(|r| r["id"].starts_with("P-E-001")),
        "no edge lamella along the bottom plane"
    );
    let warnings = std::fs::read_to_string(here.join("warnings.txt")).expect("warnings");
    assert!(
        warnings.contains("edge lamella along the top edge not built"),
        "{warnings}"
    );
}

/// A bamboo strength of 30 MPa (the roof's slats take ~38 MPa von Mises): each slat over it
/// is a warning naming it, its stress and where it peaks; `--deny-warnings` exits 1.
#[test]
fn a_slat_over_its_strength_is_named_and_denied() {
    let (text, _) =
        lamella_fabrication::scenario::template_text("bamboo-roof").expect("built-in scenario");
    assert!(text.contains("strength_mpa = 80.0"));
    let weak = text.replace("strength_mpa = 80.0", "strength_mpa = 30.0");
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("weak.toml");
    std::fs::write(&file, weak).expect("write");
    let out = dir.path().join("o");
    let o = build(&file, &out, &[]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let warnings = std::fs::read_to_string(out.join("warnings.txt")).expect("warnings");
    let over: Vec<&str> = warnings
        .lines()
        .filter(|l| l.starts_with("slat R-") && l.contains("von Mises"))
        .collect();
    assert!(over.len() > 10, "{warnings}");
    for l in &over {
        assert!(l.contains("MPa") && l.contains(" at "), "{l}");
    }
    let denied = build(&file, &dir.path().join("d"), &["--deny-warnings"]);
    assert_eq!(code(&denied), 1, "{}", stderr(&denied));
}

/// `[web] polish = true` takes a web above the residual gate (the roof web with one node 5 mm
/// off) to the gate and says by how much it moved the nodes, on the book's summary page.
#[test]
#[ignore = "needs pdftotext (poppler-utils), which scripts/test.sh installs"]
fn a_polished_web_reports_how_far_it_moved() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = uncropped_roof(dir.path());
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&web).expect("read")).expect("json");
    let exact = lamella_core::webjson::from_json(&json.to_string()).expect("web");
    let mut pos: Vec<lamella_core::Vec3> = exact.vertices().map(|v| v.2).collect();
    pos[40].z += 0.005;
    let rough = exact.with_vertex_positions(&pos).expect("moved");
    json = serde_json::from_str(&lamella_core::webjson::to_json(&rough)).expect("json");
    std::fs::write(&web, json.to_string()).expect("write");
    let refused = build(
        &project(dir.path(), "a.toml", ""),
        &dir.path().join("a"),
        &[],
    );
    assert_eq!(code(&refused), 2, "{}", stderr(&refused));
    let out = dir.path().join("b");
    let o = lamella(&[
        "build",
        project(dir.path(), "b.toml", "polish = true")
            .to_str()
            .expect("utf8"),
        "-o",
        out.to_str().expect("utf8"),
        "--only",
        "pdf",
        "--quiet",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let pages = common::outputs::pdf_pages(&out.join("book.pdf"), false);
    let flat = pages[0].split_whitespace().collect::<Vec<_>>().join(" ");
    let at = flat
        .find("polished from residual")
        .unwrap_or_else(|| panic!("no polish note: {flat}"));
    let note = &flat[at..(at + 160).min(flat.len())];
    // The largest move is about the 5 mm the node was pulled off, spread over its neighbours.
    let moved: f64 = note
        .split("largest move ")
        .nth(1)
        .and_then(|r| r.split(" mm").next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no largest move in `{note}`"));
    assert!((0.5..=6.0).contains(&moved), "{note}");
}
