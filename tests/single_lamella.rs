//! The single-lamella construction system (issue 15): standing A slats interlocked by half-lap
//! slots, lying G slats on welded saddles. An AGG web (the cylinder generator's) and an AAG
//! web (the roof's) become packages whose fasteners follow from their lamellas alone.

mod common;

use std::path::{Path, PathBuf};

use common::outputs::{check_cut_files, check_documents, check_gltf, check_step};
use common::saddles::audit;
use common::{code, lamella, stderr};
use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_core::webjson::to_json;

const ROWS: usize = 8;

/// An 8 × 8 AGG web on a cylinder of 5 m radius, 0.4 m steps, as web.json in `dir`.
fn agg_web(dir: &Path) -> PathBuf {
    let web = cylinder_agg(&CylinderAggOptions {
        radius_m: 5.0,
        arc_step_m: 0.4,
        height_step_m: 0.4,
        rows: ROWS,
        cols: ROWS,
    })
    .expect("cylinder");
    let p = dir.join("agg.json");
    std::fs::write(&p, to_json(&web)).expect("write");
    p
}

fn build(web: &Path, out: &Path, only: Option<&str>) {
    let mut args = vec![
        "build",
        "--web",
        web.to_str().expect("utf8"),
        "--system",
        "single-lamella",
        "-o",
        out.to_str().expect("utf8"),
        "--quiet",
    ];
    if let Some(o) = only {
        args.extend(["--only", o]);
    }
    let o = lamella(&args);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

fn json(out: &Path, name: &str) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join(name)).expect(name)).expect("json")
}

#[test]
fn an_agg_web_gets_a_saddle_wherever_its_asymptotic_and_geodesic_slats_meet() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = agg_web(dir.path());
    let out = dir.path().join("o");
    build(&web, &out, Some("json,csv"));
    let a = audit(&out);
    // From the grid: the rulings are the lines i + j = k; those of fewer than three nodes
    // (k = 0, 1 and their mirror images) make no lamella, so their 6 nodes have two G slats
    // and no A slat: a bolt through both. Every other node carries a saddle.
    let ruling_len = |k: usize| (0..ROWS).filter(|&i| k >= i && k - i < ROWS).count();
    let bare: usize = (0..2 * ROWS - 1)
        .filter(|&k| ruling_len(k) < 3)
        .map(ruling_len)
        .sum();
    assert_eq!(bare, 6);
    assert_eq!(a.saddles, ROWS * ROWS - bare, "saddles");
    assert_eq!(a.g_g_bolts, bare, "G–G bolts");
    assert!(a.holes > 0);
    // One A family: no half-lap slots, and every saddle is a plain one.
    let s = json(&out, "schedules/schedules.json");
    assert_eq!(s["saddles"]["slots"].as_array().map(Vec::len), Some(0));
    let types = s["saddles"]["types"].as_array().expect("types");
    assert_eq!(types.len(), 1);
    assert!(types[0]["crossing_deg"].is_null());
}

#[test]
fn an_aag_web_interlocks_its_asymptotic_slats_in_half_laps() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = dir.path().join("roof.json");
    let o = lamella(&["web", "bamboo-roof", "-o", web.to_str().expect("utf8")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = dir.path().join("o");
    build(&web, &out, Some("json,csv"));
    let a = audit(&out);
    // Every node two A slats cross (from slats.json) has one slot in each, from opposite
    // edges, each at least as wide as the other slat is thick across the crossing.
    let slats = json(&out, "slats.json");
    let mut a_at: std::collections::BTreeMap<String, usize> = Default::default();
    for s in slats["slats"].as_array().expect("slats") {
        if !s["id"].as_str().expect("id").contains("-A") {
            continue;
        }
        for f in s["features"].as_array().expect("features") {
            *a_at
                .entry(f["node"].as_str().expect("node").into())
                .or_default() += 1;
        }
    }
    let sched = json(&out, "schedules/schedules.json");
    let table = &sched["saddles"];
    let flat = table["too_flat"].as_array().expect("too_flat").len();
    let crossings = a_at.values().filter(|&&n| n == 2).count() - flat;
    let slots = table["slots"].as_array().expect("slots");
    assert_eq!(slots.len(), 2 * crossings, "two slots per A–A crossing");
    let mut by_node: std::collections::BTreeMap<&str, Vec<&serde_json::Value>> = Default::default();
    for s in slots {
        by_node
            .entry(s["node"].as_str().expect("node"))
            .or_default()
            .push(s);
    }
    for (node, pair) in &by_node {
        assert_eq!(pair.len(), 2, "{node}");
        assert_ne!(
            pair[0]["from_outer_edge"], pair[1]["from_outer_edge"],
            "{node}"
        );
        for s in pair {
            assert!(s["width_mm"].as_f64().expect("width") >= 8.0, "{node}: {s}");
        }
    }
    assert!(a.saddles > 0 && !by_node.is_empty());
}

#[test]
#[ignore = "needs the validators (ezdxf, OCCT, the Khronos validator) that scripts/test.sh installs"]
fn the_agg_package_passes_the_readers() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = agg_web(dir.path());
    let out = dir.path().join("o");
    build(&web, &out, None);
    audit(&out);
    check_cut_files(&out, 10.0);
    check_documents(&out);
    // A project without revision, date or status: the defaults, and no clock date.
    assert!(common::title::check_title_blocks(&out, "A", "not dated", "preliminary") > 3);
    check_gltf(&out, "W");
    check_step(&out);
}
