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
