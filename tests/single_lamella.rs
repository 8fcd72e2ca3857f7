//! The single-lamella construction system (issue 15): standing A slats interlocked by half-lap
//! slots, lying G slats on welded saddles. AGG webs (the cylinder generator's, and a noisy cone
//! that `lamella optimize` makes exact), an AAG web
//! (the roof's) and an AGAG web (a saddle optimized by `lamella optimize`) become packages
//! whose fasteners follow from their lamellas alone.

mod common;

use std::path::{Path, PathBuf};

use common::outputs::{check_cut_files, check_documents, check_gltf, check_step};
use common::saddles::audit;
use common::{code, lamella, stderr};
use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_core::developable::{DevelopableAggOptions, developable_agg};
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

/// Vertices per side of the AGAG test web.
const AGAG_N: usize = 15;

/// An AGAG web, made as a user would make one: the rulings of the saddle z = 0.05·x·y (1/m)
/// on a 15 × 15 grid of 0.5 m steps are an exact A-net whose diagonals are nearly geodesic;
/// `lamella optimize` makes both diagonal families geodesic. Returns the web.json path.
fn agag_web(dir: &Path) -> PathBuf {
    let c = (AGAG_N as f64 - 1.0) / 2.0;
    let mut obj = String::from("# saddle z = 0.05 x y, metres\n");
    for j in 0..AGAG_N {
        for i in 0..AGAG_N {
            let (x, y) = (0.5 * (i as f64 - c), 0.5 * (j as f64 - c));
            obj.push_str(&format!("v {x} {y} {}\n", 0.05 * x * y));
        }
    }
    for j in 0..AGAG_N - 1 {
        for i in 0..AGAG_N - 1 {
            let a = j * AGAG_N + i + 1;
            obj.push_str(&format!(
                "f {a} {} {} {}\n",
                a + 1,
                a + AGAG_N + 1,
                a + AGAG_N
            ));
        }
    }
    let src = dir.join("saddle.obj");
    std::fs::write(&src, obj).expect("write obj");
    let web = dir.join("agag.json");
    let o = lamella(&[
        "optimize",
        src.to_str().expect("utf8"),
        "--families",
        "u=A,v=A,diag=G,anti=G",
        "--iterations",
        "150",
        "--max-move",
        "0.2",
        "-o",
        web.to_str().expect("utf8"),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    web
}

/// Saddles and G–G bolts an AGG web of `rows × cols` nodes gets, from its grid alone: the
/// rulings are the lines i + j = k; those of fewer than three nodes make no lamella, so their
/// nodes have two G slats and no A slat (a bolt through both); every other node a saddle.
fn agg_counts(rows: usize, cols: usize) -> (usize, usize) {
    let ruling_len = |k: usize| (0..rows).filter(|&i| k >= i && k - i < cols).count();
    let bare: usize = (0..rows + cols - 1)
        .filter(|&k| ruling_len(k) < 3)
        .map(ruling_len)
        .sum();
    (rows * cols - bare, bare)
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
    // k = 0, 1 and their mirror images: 6 nodes without an A slat.
    let (saddles, bare) = agg_counts(ROWS, ROWS);
    assert_eq!(bare, 6);
    assert_eq!(a.saddles, saddles, "saddles");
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
fn an_agag_web_stacks_its_two_geodesic_families_on_every_saddle() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = agag_web(dir.path());
    let w = lamella_core::webjson::from_json(&std::fs::read_to_string(&web).expect("read"))
        .expect("web");
    let (stars, defect) = common::agag_defects(&w);
    assert_eq!(stars, (AGAG_N - 2) * (AGAG_N - 2));
    assert!(defect < 1e-7, "AGAG defect {defect:e} of the mean edge");
    let out = dir.path().join("o");
    build(&web, &out, Some("json,csv"));
    let a = audit(&out);
    // From the grid: every vertex is on one u and one v line (both A slats, 15 nodes each),
    // and on the diagonal i − j = k and the anti-diagonal i + j = k; a diagonal of fewer
    // than three nodes makes no slat. Every vertex therefore carries a saddle, and its G
    // slats are the diagonals through it of three nodes or more.
    let n = AGAG_N as i64;
    let diag_len = |k: i64| n - k.abs();
    let mut g_at_nodes = 0u64;
    for i in 0..n {
        for j in 0..n {
            g_at_nodes +=
                u64::from(diag_len(i - j) >= 3) + u64::from(diag_len(i + j - (n - 1)) >= 3);
        }
    }
    assert_eq!(a.saddles, AGAG_N * AGAG_N, "saddles");
    assert_eq!(a.g_g_bolts, 0, "no node without an A slat");
    let slats = json(&out, "slats.json");
    let slats = slats["slats"].as_array().expect("slats");
    let g_slats: Vec<_> = slats
        .iter()
        .filter(|s| {
            !s["id"]
                .as_str()
                .expect("id")
                .split('-')
                .nth(1)
                .expect("family")
                .starts_with('A')
        })
        .collect();
    assert_eq!(slats.len() - g_slats.len(), 2 * AGAG_N, "A slats");
    assert_eq!(g_slats.len() as i64, 2 * (2 * n - 1 - 4), "G slats");
    let g_features: usize = g_slats
        .iter()
        .map(|s| s["features"].as_array().expect("features").len())
        .sum();
    assert_eq!(g_features as u64, g_at_nodes, "G slats through the nodes");
    // The two A families cross near square on this saddle: a slot pair at every node, the
    // boundary's included, none too flat.
    let sched = json(&out, "schedules/schedules.json");
    assert_eq!(
        sched["saddles"]["too_flat"].as_array().map(Vec::len),
        Some(0)
    );
    let slots = sched["saddles"]["slots"].as_array().expect("slots").len();
    assert_eq!(slots, 2 * AGAG_N * AGAG_N, "two slots per A–A crossing");
}

#[test]
#[ignore = "needs the validators (ezdxf, OCCT, the Khronos validator) that scripts/test.sh installs"]
fn the_agag_package_passes_the_readers() {
    let dir = tempfile::tempdir().expect("tmp");
    let web = agag_web(dir.path());
    let out = dir.path().join("o");
    build(&web, &out, None);
    audit(&out);
    check_cut_files(&out, 10.0);
    check_documents(&out);
    check_gltf(&out, "W");
    check_step(&out);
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

/// An AGG web that is not a cylinder, as a user would bring one: a cone folded from a planar
/// web of lines (12 × 9 nodes, 0.35 m steps), its vertices moved by up to 1 % of the mean
/// edge as a 6-digit export would, then `lamella optimize` (near the input) and the
/// single-lamella build. The optimized web is exact, stays within the noise, and every node
/// gets the fastener its lamellas call for.
#[test]
#[ignore = "needs the validators (ezdxf, shapely) that scripts/test.sh installs"]
fn a_noisy_agg_cone_is_optimized_and_built() {
    let (rows, cols) = (12, 9);
    let mut o =
        DevelopableAggOptions::new(rows, cols, [0.35, 0.35], [0.35, -0.35], [0.06, 0.02], 1.0);
    o.folds_deg = (0..o.fold_count()).map(|k| 3.0 + 0.25 * k as f64).collect();
    let exact = developable_agg(&o).expect("cone");
    let amp = 0.01 * exact.mean_edge_length();
    let moved: Vec<lamella_core::Vec3> = exact
        .vertices()
        .map(|(i, j, p)| {
            let s = |k: usize| (((i * 31 + j * 17 + k * 7) % 13) as f64 / 6.0 - 1.0) * amp / 1.8;
            p + lamella_core::Vec3::new(s(0), s(1), s(2))
        })
        .collect();
    let noisy = exact.with_vertex_positions(&moved).expect("noisy");
    let dir = tempfile::tempdir().expect("tmp");
    let src = dir.path().join("cone.json");
    std::fs::write(&src, to_json(&noisy)).expect("write");
    let web = dir.path().join("cone-opt.json");
    let opt = lamella(&[
        "optimize",
        src.to_str().expect("utf8"),
        "--max-residual",
        "1e-10",
        "--max-move",
        "0.03",
        "-o",
        web.to_str().expect("utf8"),
    ]);
    assert_eq!(code(&opt), 0, "{}", stderr(&opt));
    let back = lamella_core::webjson::from_json(&std::fs::read_to_string(&web).expect("read"))
        .expect("web.json");
    let worst = exact
        .vertices()
        .map(|(i, j, p)| (back.position(i, j).expect("vertex") - p).norm())
        .fold(0.0, f64::max);
    assert!(
        worst <= 2.0 * amp,
        "moved {worst} m from the exact cone (noise {amp} m)"
    );
    let out = dir.path().join("o");
    build(&web, &out, Some("json,csv,dxf"));
    let a = audit(&out);
    let (saddles, bare) = agg_counts(rows, cols);
    assert_eq!(a.saddles, saddles, "saddles");
    assert_eq!(a.g_g_bolts, bare, "G–G bolts");
    check_cut_files(&out, 10.0);
}
