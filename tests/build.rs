//! `lamella build` of the bamboo roof (the facade is in `facade.rs`), read back by the
//! third-party readers: ezdxf (audit, units, closed outlines, margins, overlaps with shapely,
//! holes inside parts and at the slat feature positions), rsvg-convert for every SVG, qpdf and
//! pdftoppm for the book; schedule counts against counts derived here from the web topology;
//! bad templates refused with nothing written; byte-identical rebuilds; a killed build leaves no folder. The readers are
//! in `common::outputs`.

mod common;
use common::outputs::*;
use common::*;

use std::process::Command;

use lamella_core::{Family, VertexTag};

/// Nodes and mid-grid connections of the roof, from its refined topology: a node lies on an
/// A lamella of each family (≥ 3 nodes); a mid-grid connection is an A-edge midpoint on an A
/// lamella and on a shifted G lamella (≥ 3 vertices).
fn roof_topology() -> (u32, u32, u32, u32) {
    let t = lamella_fabrication::scenario::load_template("bamboo-roof").expect("template");
    let web = lamella_fabrication::scenario::web_from_template(&t)
        .expect("web")
        .web;
    // Nodes on the base plane (z = 0), where the edge lamella runs.
    let base = web
        .vertices()
        .filter(|&(i, j, p)| {
            p.z.abs() < 1e-9
                && run_len(&web, i, j, Family::U, &|_, _| true) >= 3
                && run_len(&web, i, j, Family::V, &|_, _| true) >= 3
        })
        .count() as u32;
    let r = lamella_core::refine::subdivide(&web, true).expect("refined");
    let is_node = |i: usize, j: usize| matches!(r.tag(i, j), Some(VertexTag::Node { .. }));
    let any = |_: usize, _: usize| true;
    let (mut nodes, mut mids, mut a_features) = (0, 0, 0);
    for (i, j, _) in r.vertices() {
        match r.tag(i, j) {
            Some(VertexTag::Node { .. }) => {
                let u = run_len(&r, i, j, Family::U, &is_node) >= 3;
                let v = run_len(&r, i, j, Family::V, &is_node) >= 3;
                if u && v {
                    nodes += 1;
                }
                a_features += u as u32 + v as u32;
            }
            Some(VertexTag::MidU { .. } | VertexTag::MidV { .. }) => {
                let fam = if matches!(r.tag(i, j), Some(VertexTag::MidU { .. })) {
                    Family::U
                } else {
                    Family::V
                };
                // The midpoint itself plus at least three nodes.
                let on_a = run_len(&r, i, j, fam, &is_node) > 3;
                let on_g = run_len(&r, i, j, Family::Anti, &any) >= 3;
                if on_a && on_g {
                    mids += 1;
                    a_features += 1;
                }
            }
            _ => {}
        }
    }
    (nodes, mids, a_features, base)
}

/// A lamella ends continued to the roof's plan edges, from the coarse grids alone: the same
/// web generated on a larger square shares the roof's nodes, so the vertex after an A
/// lamella's end there lies past the 4 m square's far edges (x or y beyond 4 m) exactly when
/// the lamella is continued to that edge (a vertex still inside means it ends on a side).
fn roof_edge_ends() -> u32 {
    let text = lamella_fabrication::scenario::template_text("bamboo-roof")
        .expect("text")
        .0;
    let t = lamella_fabrication::scenario::parse_template(&text, "roof").expect("template");
    let small = lamella_fabrication::scenario::web_from_template(&t)
        .expect("web")
        .web;
    let grown = text
        .replace("size_m = 4.0", "size_m = 6.0")
        .replace("z_range_m = [0.0, 2.8]", "z_range_m = [0.0, 3.6]");
    assert_ne!(
        grown, text,
        "the template's square and range changed: update this test"
    );
    let tb = lamella_fabrication::scenario::parse_template(&grown, "grown").expect("grown");
    let big = lamella_fabrication::scenario::web_from_template(&tb)
        .expect("web")
        .web;
    let (i0, j0, p0) = small.vertices().next().expect("a vertex");
    let (bi, bj, _) = big
        .vertices()
        .find(|(_, _, q)| (q - p0).norm() < 1e-9)
        .expect("shared node");
    let (oi, oj) = (bi as i64 - i0 as i64, bj as i64 - j0 as i64);
    let mut ends = 0;
    for (i, j, _) in small.vertices() {
        for fam in [Family::U, Family::V] {
            if run_len(&small, i, j, fam, &|_, _| true) < 3 {
                continue;
            }
            let (di, dj) = fam.step();
            for dir in [1i64, -1] {
                // An end of the lamella: no vertex after it in this direction.
                if small
                    .offset(i, j, di * dir, dj * dir)
                    .and_then(|(a, b)| small.position(a, b))
                    .is_some()
                {
                    continue;
                }
                let next = big
                    .offset(
                        (i as i64 + oi) as usize,
                        (j as i64 + oj) as usize,
                        di * dir,
                        dj * dir,
                    )
                    .and_then(|(a, b)| big.position(a, b));
                if next.is_some_and(|q| q.x > 4.0 + 1e-9 || q.y > 4.0 + 1e-9) {
                    ends += 1;
                }
            }
        }
    }
    ends
}

#[test]
fn bamboo_roof_build_counts_match_the_topology_and_repeat_byte_for_byte() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = shared_build("bamboo-roof");
    for f in [
        "strips.json",
        "slats.json",
        "book.pdf",
        "manifest.json",
        "schedules/parts.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let (nodes, grid_mids, grid_a_features, base) = roof_topology();
    let edge_ends = roof_edge_ends();
    eprintln!(
        "topology: {nodes} nodes ({base} on the base plane), {grid_mids} mid-grid connections, \
         {grid_a_features} A joints, {edge_ends} A lamella ends on the plan edges"
    );
    assert!(edge_ends >= 6, "{edge_ends} lamella ends on the top edge");
    // Each A lamella end on a plan edge is joined to the top edge lamella like a mid-grid
    // point: a pair of blocks on the lamella and a half-length bolt.
    let (mids, a_features) = (grid_mids + edge_ends, grid_a_features + edge_ends);
    assert!(nodes > 50 && mids > 50);
    assert_eq!(hardware_count(&out, "node bolt"), nodes);
    assert_eq!(hardware_count(&out, "mid-grid bolt"), mids);
    assert_eq!(hardware_count(&out, "nut"), nodes + mids);
    assert_eq!(hardware_count(&out, "washer"), 2 * (nodes + mids));
    assert_eq!(
        common::bolts::check_bolt_schedule(&out),
        (nodes + mids) as usize
    );
    assert_eq!(
        part_quantity(&out, "blocks_spacers.csv", |r| r["kind"] == "spacer"),
        nodes - base,
        "a level spacer at every node but those the edge lamella takes"
    );
    // The bottom edge lamella: bolted at every base node, its strip the upright cylinder over
    // the base ring (the rectifying developable of a plane curve: rulings along the plane
    // normal), centred on the base plane.
    let edge: Vec<_> = csv(&out, "parts.csv")
        .into_iter()
        .filter(|r| r["family"] == "E")
        .collect();
    // Holes of an edge lamella over its pieces (a 4 m top band is spliced).
    let holes = |id: &str| -> u32 {
        let rows: Vec<_> = edge
            .iter()
            .filter(|r| r["id"] == id || r["id"].starts_with(&format!("{id}-p")))
            .collect();
        assert!(!rows.is_empty(), "{id} missing");
        rows.iter()
            .map(|r| r["hole_count"].parse::<u32>().expect("count"))
            .sum()
    };
    assert!(
        edge.iter().all(|r| ["R-E-001", "R-E-002", "R-E-003"]
            .iter()
            .any(|e| r["id"].starts_with(e))),
        "the bottom edge lamella and one along each far side of the square"
    );
    assert_eq!(holes("R-E-001-C"), base);
    assert_eq!(holes("R-E-002-C") + holes("R-E-003-C"), edge_ends);
    let strips: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("strips.json")).expect("strips"))
            .expect("json");
    let e = strips["strips"]
        .as_array()
        .expect("strips")
        .iter()
        .find(|s| s["id"] == "R-E-001")
        .expect("edge strip");
    assert!(e["max_ruling_angle_deg"].as_f64().expect("angle") < 1e-3);
    for (k, b) in e["boundaries"]
        .as_array()
        .expect("boundaries")
        .iter()
        .enumerate()
    {
        for cp in b["control_points"].as_array().expect("points") {
            let z = cp[2].as_f64().expect("z");
            assert!((z.abs() - 0.04).abs() < 1e-6, "boundary {k} at z = {z}");
        }
    }
    for cp in e["centre"]["control_points"].as_array().expect("points") {
        assert!(
            cp[2].as_f64().expect("z").abs() < 1e-9,
            "edge curve leaves the base plane"
        );
    }
    // The top edge lamellas: each the band over the roof's section by one far side of the
    // square (x = 4 m or y = 4 m), its curve in that plane, laid on the web: its width square
    // to the web normals, which lean 9.5–16° out of the plane, so its boundaries lie 40 mm
    // from the curve but nearer the plane by that roll (a band square to the plane has them
    // at 40 mm from it everywhere).
    for id in ["R-E-002", "R-E-003"] {
        let e = strips["strips"]
            .as_array()
            .expect("strips")
            .iter()
            .find(|s| s["id"] == id)
            .expect("top edge strip");
        let coord = |cp: &serde_json::Value, k: usize| cp[k].as_f64().expect("coordinate");
        let centre = e["centre"]["control_points"].as_array().expect("points");
        let axis = if centre.iter().all(|cp| (coord(cp, 0) - 4.0).abs() < 1e-6) {
            0
        } else {
            1
        };
        for cp in centre {
            assert!(
                (coord(cp, axis) - 4.0).abs() < 1e-6,
                "{id}: centre curve leaves its plan edge"
            );
        }
        let mut nearest = f64::INFINITY;
        for b in e["boundaries"].as_array().expect("boundaries") {
            for cp in b["control_points"].as_array().expect("points") {
                let off = (coord(cp, axis) - 4.0).abs();
                assert!(
                    off > 0.04 * 17f64.to_radians().cos() && off < 0.04 + 1e-5,
                    "{id}: boundary {off} m off the plane"
                );
                nearest = nearest.min(off);
            }
        }
        let roll = (nearest / 0.04).min(1.0).acos().to_degrees();
        assert!(
            roll > 9.0,
            "{id}: rolled only {roll:.1}° off square to its plane"
        );
        // It runs the whole side: from the side plane between modules to the square's corner,
        // where it meets the other band in a mitre.
        let other = 1 - axis;
        let ends = [&centre[0], &centre[centre.len() - 1]];
        let mut along: Vec<f64> = ends.iter().map(|cp| coord(cp, other)).collect();
        along.sort_by(f64::total_cmp);
        assert!(
            along[0].abs() < 1e-9,
            "{id}: starts {} m off the side plane",
            along[0]
        );
        assert!(
            (along[1] - 4.0).abs() < 1e-9,
            "{id}: ends {} m off the corner",
            along[1]
        );
    }
    let slats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("slats.json")).expect("slats"))
            .expect("json");
    for id in ["R-E-002-C", "R-E-003-C"] {
        let s = slats["slats"]
            .as_array()
            .expect("slats")
            .iter()
            .find(|s| s["id"] == id)
            .expect("top band slat");
        let cuts = s["end_cuts"].as_array().expect("cuts");
        let mitre = cuts
            .iter()
            .find(|c| c["along"].as_str().expect("along").starts_with("mitre"))
            .expect("a mitred end");
        let angle = mitre["angle_deg"].as_f64().expect("angle").abs();
        assert!((40.0..50.0).contains(&angle), "{id}: mitre at {angle}°");
        assert!(
            cuts.iter()
                .any(|c| c["along"] == "plan edge 1" || c["along"] == "plan edge 4"),
            "{id}: no end on the side plane"
        );
    }
    // Two blocks per joint of a double lamella: every node on each of its two A lamellas and
    // every mid-grid point on its A lamella.
    assert_eq!(
        part_quantity(&out, "blocks_spacers.csv", |r| r["kind"] == "block"),
        2 * a_features
    );
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).expect("manifest"))
            .expect("json");
    assert_eq!(m["counts"]["nodes"], nodes);
    // Every warning is in warnings.txt (the book lists only the first ones).
    let warnings = std::fs::read_to_string(out.join("warnings.txt")).expect("warnings.txt");
    assert_eq!(
        warnings.lines().count() as u64,
        m["counts"]["warnings"].as_u64().expect("count").max(1)
    );
    // The base ring stands square to its plane, off the node axes (widened holes, and a
    // warning saying why); the top bands lie square to their bolts and need neither.
    assert!(
        warnings.contains("edge lamella R-E-001-C: its bolts run")
            && warnings.contains("edge lamella R-E-001 stands square to its boundary plane"),
        "{warnings}"
    );
    assert!(!warnings.contains("edge lamella R-E-002"), "{warnings}");
    // The designed twist of the standing A slats is a note, not a warning; a G strip's is a
    // warning.
    let notes = std::fs::read_to_string(out.join("notes.txt")).expect("notes.txt");
    assert!(
        !warnings
            .lines()
            .any(|l| l.starts_with("strip R-A") && l.contains("from the binormal")),
        "{warnings}"
    );
    assert!(warnings.contains("strip R-G-002: "), "{warnings}");
    let twisted = notes.lines().filter(|l| l.starts_with("strip R-A")).count();
    assert!(twisted > 20, "{notes}");
    assert!(notes.contains("the standing A slats twist"), "{notes}");
    assert_eq!(
        notes.lines().count() as u64,
        m["counts"]["notes"].as_u64().expect("notes")
    );
    for f in m["files"].as_array().expect("files") {
        let p = out.join(f["path"].as_str().expect("path"));
        assert_eq!(
            std::fs::metadata(&p).expect("listed file").len(),
            f["bytes"].as_u64().expect("bytes")
        );
    }
    // A second build gives the same bytes.
    let again = dir.path().join("again");
    build("bamboo-roof", &again);
    for f in m["files"].as_array().expect("files") {
        let rel = f["path"].as_str().expect("path");
        assert_eq!(
            std::fs::read(out.join(rel)).expect("a"),
            std::fs::read(again.join(rel)).expect("b"),
            "{rel} differs between builds"
        );
    }
}

#[test]
fn bad_template_values_are_refused_and_nothing_is_written() {
    let base = lamella_fabrication::scenario::template_text("bamboo-roof")
        .expect("built-in scenario")
        .0;
    let cases = [
        (
            "[sections.slat]\nmaterial = \"bamboo\"\nwidth_mm = 80.0",
            "[sections.slat]\nmaterial = \"bamboo\"\nwidth_mm = -80.0",
            "width_mm",
        ),
        (
            "[sections.slat]\nmaterial = \"bamboo\"",
            "[sections.slat]\nmaterial = \"unobtainium\"",
            "unobtainium",
        ),
        (
            "length_mm = 4000.0",
            "length_mm = 1000.0",
            "longer than every bamboo board",
        ),
        (
            "thread = \"M8\", length_mm = 100.0",
            "thread = \"M8\", length_mm = 90.0",
            "`hardware.mid_bolt.length_mm`: a M8 × 90 mm bolt is too short: it clamps 88.0 mm",
        ),
        (
            "thread = \"M8\", length_mm = 180.0",
            "thread = \"M8\", length_mm = 200.0",
            "`hardware.node_bolt.length_mm`: the ISO 4014 M8 × 200 mm bolt cannot clamp: its plain \
             shank is 172.0 mm, longer than the 171.2 mm it clamps",
        ),
        (
            "bolt_fit = \"tight\"",
            "bolt_fit = \"clearance\"",
            "lamellas.a.twin_gap_mm",
        ),
        (
            "standard = \"ISO 4014\", thread = \"M8\", length_mm = 100.0",
            "standard = \"ASME B18.2.1\", thread = \"M8\", length_mm = 100.0",
            "hardware.mid_bolt.standard",
        ),
        (
            "mesh_tolerance_mm = 0.5",
            "mesh_tolerance_mm = 0.5\n\n[panels]\nmaterial = \"bamboo\"\nthickness_mm = 8.0\n\
             ply_thickness_mm = 9.0\nmax_bending_stress_mpa = 20.0\nedge_clearance_mm = 5.0\n",
            "panels.ply_thickness_mm",
        ),
    ];
    for (from, to, fragment) in cases {
        assert!(base.contains(from), "{from}");
        let mut text = base.replace(from, to);
        if fragment.starts_with("longer") {
            text = text
                .replace("length_mm = 2440.0", "length_mm = 1000.0")
                .replace("allow_splice = true", "allow_splice = false");
        }
        refuse_template(&text, fragment);
    }
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn bamboo_roof_cut_files_pass_ezdxf_and_shapely() {
    check_cut_files(&shared_build("bamboo-roof"), 10.0);
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn bamboo_roof_documents_pass_rsvg_qpdf_and_poppler() {
    check_documents(&shared_build("bamboo-roof"));
    // Every book page, sheet DXF and SVG: the template's revision and date, default status.
    let n = common::title::check_title_blocks(
        &shared_build("bamboo-roof"),
        "A",
        "2026-12-23",
        "preliminary",
    );
    assert!(n > 10, "{n} title blocks");
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn bamboo_roof_gltf_passes_the_khronos_validator() {
    check_gltf(&shared_build("bamboo-roof"), "R");
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn bamboo_roof_step_reads_in_opencascade() {
    check_step(&shared_build("bamboo-roof"));
}

/// R12 on request: POLYLINE outlines (R12 has no LWPOLYLINE), still audited clean by ezdxf,
/// each naming its part in LAMELLA XDATA.
#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn r12_cut_files_on_request() {
    let py = validator_python();
    let base = lamella_fabrication::scenario::template_text("bamboo-roof")
        .expect("built-in scenario")
        .0;
    assert!(base.contains("dxf_version = \"R2000\""));
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("r12.toml");
    std::fs::write(
        &file,
        base.replace("dxf_version = \"R2000\"", "dxf_version = \"R12\""),
    )
    .expect("write");
    let out = dir.path().join("o");
    let o = lamella(&[
        "build",
        file.to_str().expect("utf8"),
        "-o",
        out.to_str().expect("utf8"),
        "--only",
        "dxf",
        "--quiet",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let script = "import ezdxf, glob, sys\n\
                  files = sorted(glob.glob(sys.argv[1] + '/*/*.dxf'))\n\
                  assert files\n\
                  for f in files:\n\
                  \x20   d = ezdxf.readfile(f)\n\
                  \x20   assert d.dxfversion == 'AC1009', f\n\
                  \x20   a = d.audit()\n\
                  \x20   assert not a.errors, (f, [e.message for e in a.errors[:2]])\n\
                  \x20   outer = d.modelspace().query('POLYLINE[layer==\"CUT_OUTER\"]')\n\
                  \x20   assert len(outer) > 0 and all(p.is_closed for p in outer), f\n\
                  \x20   names = [p.get_xdata('LAMELLA')[0].value for p in outer]\n\
                  \x20   assert all(names), f\n\
                  print(len(files))\n";
    let o = Command::new(py)
        .args(["-c", script])
        .arg(&out)
        .output()
        .expect("python runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
