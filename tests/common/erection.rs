//! The erection documents read back against the strips they were made from: `nodes.csv`
//! against the node points of `strips.json`, `erection.csv` against its strips, and the
//! book's key plan and elevations against the lamella IDs (poppler's `pdftotext`).

#![allow(dead_code)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::outputs::csv;

/// Every node point of every strip in `strips.json` (nodes and mid-grid points): where it
/// should be (mm: the mean of the standing strips' points, their nodes and their mid-grid
/// points on the curve, where the A slats are drilled; else of all strips' nodes, since lying
/// strips may run on levels off the web) and the strips through it.
fn strip_points(out: &Path) -> BTreeMap<String, ([f64; 3], BTreeSet<String>)> {
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("strips.json")).expect("strips.json"))
            .expect("json");
    // Per ID: sums and counts over A strips and over all, and the strips through it.
    type Acc = ([f64; 3], f64, [f64; 3], f64, BTreeSet<String>);
    let mut acc: BTreeMap<String, Acc> = BTreeMap::new();
    for s in doc["strips"].as_array().expect("strips") {
        let sid = s["id"].as_str().expect("id").to_string();
        let standing = s["family"] == "A";
        let nodes = s["nodes"].as_array().expect("nodes");
        let mids = s["mids"].as_array().cloned().unwrap_or_default();
        for (k, n) in nodes.iter().chain(&mids).enumerate() {
            let p = n["p"].as_array().expect("p");
            let mm = [0, 1, 2].map(|i| p[i].as_f64().expect("coordinate") * 1e3);
            let e = acc
                .entry(n["id"].as_str().expect("node id").to_string())
                .or_insert(([0.0; 3], 0.0, [0.0; 3], 0.0, BTreeSet::new()));
            e.4.insert(sid.clone());
            // A lying strip's mid points are not where anything is drilled.
            if k >= nodes.len() && !standing {
                continue;
            }
            for (i, v) in mm.iter().enumerate() {
                if standing {
                    e.0[i] += v;
                }
                e.2[i] += v;
            }
            e.1 += f64::from(u8::from(standing));
            e.3 += 1.0;
        }
    }
    acc.into_iter()
        .map(|(id, (a, na, all, n, through))| {
            let p = if na > 0.0 {
                a.map(|v| v / na)
            } else {
                all.map(|v| v / n.max(1.0))
            };
            (id, (p, through))
        })
        .collect()
}

/// Reads `nodes.csv`, `erection.csv` and the book; returns how many nodes were compared.
pub fn check_erection(out: &Path) -> usize {
    let header = std::fs::read_to_string(out.join("schedules/nodes.csv")).expect("nodes.csv");
    assert_eq!(
        header.lines().next(),
        Some("id,x_mm,y_mm,z_mm,lamellas"),
        "nodes.csv header"
    );
    let points = strip_points(out);
    let rows = csv(out, "nodes.csv");
    let joined = points.values().filter(|(_, s)| s.len() >= 2).count();
    assert_eq!(rows.len(), joined, "one row per point two strips share");
    let mut worst: f64 = 0.0;
    for r in &rows {
        let (p, through) = points
            .get(&r["id"])
            .unwrap_or_else(|| panic!("{} is no node of any strip", r["id"]));
        let got: BTreeSet<String> = r["lamellas"].split(' ').map(String::from).collect();
        assert_eq!(&got, through, "lamellas through {}", r["id"]);
        let xyz = ["x_mm", "y_mm", "z_mm"].map(|k| r[k].parse::<f64>().expect("coordinate"));
        worst = worst.max((0..3).map(|i| (xyz[i] - p[i]).abs()).fold(0.0, f64::max));
    }
    // To the 0.05 mm of one decimal.
    assert!(worst < 0.051, "nodes.csv off strips.json by {worst} mm");
    // Every strip goes up in some stage, and no stage names a lamella that is not a strip.
    let strips: BTreeSet<String> = points.values().flat_map(|(_, s)| s.clone()).collect();
    let staged: BTreeSet<String> = csv(out, "erection.csv")
        .into_iter()
        .map(|r| r["lamella"].clone())
        .filter(|l| !l.is_empty())
        .collect();
    assert_eq!(staged, strips, "erection.csv lamellas");
    // Double lamellas (those with blocks) are glued in jigs, and only they have any.
    let blocks = csv(out, "blocks_spacers.csv")
        .iter()
        .any(|r| r["kind"] == "block");
    match blocks {
        true => assert!(check_jigs(out) > 0, "no jig point compared"),
        false => assert!(
            !out.join("schedules/jigs.csv").exists(),
            "jigs without twins"
        ),
    }
    // The key plan and each elevation name every lamella.
    let pages = super::outputs::pdf_pages(&out.join("book.pdf"), true);
    let page = |title: &str| {
        pages
            .iter()
            .find(|p| p.trim_start().starts_with(title))
            .unwrap_or_else(|| panic!("the book has no {title} page"))
            .clone()
    };
    for title in ["Key plan", "Elevations"] {
        let p = page(title);
        let missing: Vec<&String> = strips.iter().filter(|s| !p.contains(s.as_str())).collect();
        assert!(missing.is_empty(), "{title} lacks {missing:?}");
    }
    rows.len()
}

/// Reads `jigs.csv` against `slats.json` and `slat_stresses.csv`: one set-out per double A
/// lamella, a point at each joint of its first twin (the slat with the negative offset, on
/// the jig's −y side), starting at the origin and ending on the x axis; between two points
/// the chord is no longer than the arc the twins' reference runs, and no shorter than a
/// curve of the slats' largest weak-axis curvature allows. Returns the points compared.
pub fn check_jigs(out: &Path) -> usize {
    let header = std::fs::read_to_string(out.join("schedules/jigs.csv")).expect("jigs.csv");
    assert_eq!(
        header.lines().next(),
        Some("lamella,point,s_mm,x_mm,y_mm"),
        "jigs.csv header"
    );
    let slats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("slats.json")).expect("slats.json"))
            .expect("slats.json");
    let slats = slats["slats"].as_array().expect("slats");
    let kappa: BTreeMap<String, f64> = csv(out, "slat_stresses.csv")
        .into_iter()
        .map(|r| {
            let k = r["weak_curvature_1_per_m"]
                .parse::<f64>()
                .expect("curvature");
            (r["slat"].clone(), k)
        })
        .collect();
    let mut by_lamella: BTreeMap<String, Vec<(String, [f64; 3])>> = BTreeMap::new();
    for r in csv(out, "jigs.csv") {
        let v = ["s_mm", "x_mm", "y_mm"].map(|k| r[k].parse::<f64>().expect("number"));
        by_lamella
            .entry(r["lamella"].clone())
            .or_default()
            .push((r["point"].clone(), v));
    }
    let doubled: BTreeSet<String> = slats
        .iter()
        .filter(|s| s["id"].as_str().is_some_and(|id| id.contains("-A")))
        .filter(|s| s["offset_mm"].as_f64().is_some_and(|d| d != 0.0))
        .map(|s| s["strip"].as_str().expect("strip").to_string())
        .collect();
    assert_eq!(
        by_lamella.keys().cloned().collect::<BTreeSet<_>>(),
        doubled,
        "one jig per double A lamella"
    );
    let blanks = blank_ends(out);
    let (mut compared, mut blanks_checked) = (0, 0);
    for (lamella, points) in &by_lamella {
        let twins: Vec<&serde_json::Value> = slats
            .iter()
            .filter(|s| s["strip"].as_str() == Some(lamella.as_str()))
            .collect();
        let first = twins
            .iter()
            .find(|s| s["offset_mm"].as_f64().is_some_and(|d| d < 0.0))
            .unwrap_or_else(|| panic!("{lamella}: no first twin"));
        let joints: Vec<&str> = first["features"]
            .as_array()
            .expect("features")
            .iter()
            .map(|f| f["node"].as_str().expect("node"))
            .collect();
        let named: Vec<&str> = points
            .iter()
            .map(|(p, _)| p.as_str())
            .filter(|p| !["start", "end", "station", "blank_start", "blank_end"].contains(p))
            .collect();
        assert_eq!(named, joints, "{lamella}: jig points");
        let k_max = twins
            .iter()
            .filter_map(|s| kappa.get(s["id"].as_str()?))
            .fold(0.0_f64, |a, &b| a.max(b));
        assert!(
            k_max > 0.0,
            "{lamella}: no weak-axis curvature in slat_stresses.csv"
        );
        blanks_checked += check_blank_points(lamella, points, first, &blanks, k_max);
        let curve: Vec<&(String, [f64; 3])> = points
            .iter()
            .filter(|(p, _)| !p.starts_with("blank_"))
            .collect();
        let (first_p, last_p) = (curve[0].1, curve[curve.len() - 1].1);
        assert!(
            first_p.iter().all(|v| v.abs() < 0.051),
            "{lamella} starts at {first_p:?}"
        );
        assert!(
            last_p[2].abs() < 0.051,
            "{lamella} ends off the x axis: {last_p:?}"
        );
        // Stations keep the set-out within 150 mm (a little more to the nearest 2 mm sample).
        for w in points.windows(2) {
            assert!(
                w[1].1[0] - w[0].1[0] < 152.0,
                "{lamella}: {} mm without a point",
                w[1].1[0] - w[0].1[0]
            );
            let (a, b) = (w[0].1, w[1].1);
            let arc = b[0] - a[0];
            let chord = (b[1] - a[1]).hypot(b[2] - a[2]);
            // Rounding to 0.1 mm: the two distances within 0.1 mm, the two points within
            // 0.071 mm each.
            assert!(
                chord <= arc + 0.25,
                "{lamella} {}: chord {chord} > arc {arc}",
                w[1].0
            );
            let short = (arc * 1e-3).powi(3) * k_max * k_max / 24.0 * 1e3;
            assert!(
                arc - chord <= short * 1.05 + 0.25,
                "{lamella} {}: chord {chord} mm, arc {arc} mm: more curved than {k_max} 1/m",
                w[1].0
            );
            compared += 1;
        }
    }
    assert!(blanks_checked > 0, "no blank end past a jig's curve");
    compared
}

/// Each slat's blank ends (mm from its datum, by slat ID), from `part_geometry`'s datums
/// and `parts.csv`'s blank lengths over all its pieces.
fn blank_ends(out: &Path) -> BTreeMap<String, [f64; 2]> {
    super::shop::slat_pieces(out)
        .into_iter()
        .map(|(slat, pieces)| {
            let lo = pieces.iter().map(|p| -p.1).fold(f64::INFINITY, f64::min);
            let hi = pieces
                .iter()
                .map(|p| p.2 - p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            (slat, [lo, hi])
        })
        .collect()
}

/// A jig whose first twin's blank runs on more than a millimetre past its curve's first or
/// last point carries the set-out on to the blank's end, straight along the curve's end
/// tangent: a `blank_start`/`blank_end` point as far along as the blank reaches past the
/// nearest joint (within the 0.1 mm printing), on the line through the last two points.
/// Returns the blank points checked.
fn check_blank_points(
    lamella: &str,
    points: &[(String, [f64; 3])],
    first: &serde_json::Value,
    blanks: &BTreeMap<String, [f64; 2]>,
    k_max: f64,
) -> usize {
    let id = first["id"].as_str().expect("id");
    let b = blanks[id];
    let features = first["features"].as_array().expect("features");
    let s_of = |f: &serde_json::Value| f["s_mm"].as_f64().expect("s_mm");
    let row = |node: &str| {
        points
            .iter()
            .position(|(p, _)| p == node)
            .unwrap_or_else(|| panic!("{lamella}: no {node}"))
    };
    let (f0, f1) = (&features[0], &features[features.len() - 1]);
    let node = |f: &serde_json::Value| f["node"].as_str().expect("node").to_string();
    let ends = [
        (
            "blank_start",
            points[row(&node(f0))].1[0] - (s_of(f0) - b[0]),
            0,
        ),
        (
            "blank_end",
            points[row(&node(f1))].1[0] + (b[1] - s_of(f1)),
            points.len() - 1,
        ),
    ];
    let mut checked = 0;
    for (name, want, k) in ends {
        let curve_end = points
            .iter()
            .filter(|(p, _)| !p.starts_with("blank_"))
            .map(|(_, v)| v[0])
            .fold(
                if k == 0 {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                },
                |a, v| {
                    if k == 0 { a.min(v) } else { a.max(v) }
                },
            );
        let past = if k == 0 {
            curve_end - want
        } else {
            want - curve_end
        };
        let at = points.iter().position(|(p, _)| p == name);
        if past < 1.0 {
            assert!(
                at.is_none() || past > 0.4,
                "{lamella}: {name} where the blank ends on the curve"
            );
            continue;
        }
        let at =
            at.unwrap_or_else(|| panic!("{lamella}: the blank runs {past:.1} mm past the jig"));
        assert_eq!(at, k, "{lamella}: {name} is not the jig's end row");
        let p = points[at].1;
        assert!(
            (p[0] - want).abs() < 0.15,
            "{lamella}: {name} at {} mm, the blank ends at {want:.2}",
            p[0]
        );
        // On the tangent: straight on from the two curve points beside it.
        let (q, r) = match k {
            0 => (points[1].1, points[2].1),
            _ => (points[at - 1].1, points[at - 2].1),
        };
        let (u, v) = ([q[1] - r[1], q[2] - r[2]], [p[1] - q[1], p[2] - q[2]]);
        let cross = (u[0] * v[1] - u[1] * v[0]) / u[0].hypot(u[1]);
        // The chord q–r turns from the end tangent by up to half the curve's turn over it.
        let off = k_max * 1e-3 * u[0].hypot(u[1]) / 2.0 * v[0].hypot(v[1]);
        assert!(
            cross.abs() < off * 1.05 + 0.3,
            "{lamella}: {name} {cross:.2} mm off the end tangent"
        );
        assert!(
            ((p[0] - q[0]).abs() - v[0].hypot(v[1])).abs() < 0.25,
            "{lamella}: {name} not straight on"
        );
        checked += 1;
    }
    checked
}
