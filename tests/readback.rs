//! Plain `cargo test` reads a build's DXF and glTF back with readers of its own, so that the
//! cut files and the model are checked even where the third-party validators are not installed.

mod common;
use common::outputs::*;

use std::collections::BTreeMap;

use dxf::entities::EntityType;

/// Every part DXF of the roof: R2000, millimetres, one closed outline on `CUT_OUTER`, and as
/// many circles on `DRILL_D*` layers as the schedule gives the part holes.
#[test]
fn roof_part_dxf_files_read_back_with_their_holes() {
    let out = shared_build("bamboo-roof");
    let geometry: serde_json::Value = serde_json::from_slice(
        &std::fs::read(out.join("schedules/schedules.json")).expect("schedules.json"),
    )
    .expect("json");
    let holes: BTreeMap<String, usize> = geometry["part_geometry"]
        .as_array()
        .expect("part_geometry")
        .iter()
        .map(|g| {
            let n = g["holes"].as_array().map_or(0, Vec::len);
            (g["id"].as_str().expect("id").to_string(), n)
        })
        .collect();
    let (mut files, mut circles) = (0, 0);
    for e in std::fs::read_dir(out.join("parts")).expect("parts") {
        let path = e.expect("entry").path();
        let id = path
            .file_stem()
            .and_then(|s| s.to_str())
            .expect("name")
            .to_string();
        let d = dxf::Drawing::load_file(&path).expect("DXF reads");
        assert_eq!(d.header.version, dxf::enums::AcadVersion::R2000, "{id}");
        assert_eq!(
            d.header.default_drawing_units,
            dxf::enums::Units::Millimeters,
            "{id}"
        );
        let mut outer = 0;
        let mut drilled = 0;
        for ent in d.entities() {
            match &ent.specific {
                EntityType::LwPolyline(p) if ent.common.layer == "CUT_OUTER" => {
                    assert!(p.is_closed(), "{id}: open outline");
                    assert!(p.vertices.len() >= 3, "{id}");
                    outer += 1;
                }
                EntityType::Circle(c) => {
                    assert!(
                        ent.common.layer.starts_with("DRILL_D"),
                        "{id}: {}",
                        ent.common.layer
                    );
                    let d_mm: f64 = ent.common.layer["DRILL_D".len()..]
                        .parse()
                        .expect("diameter");
                    assert!((2.0 * c.radius - d_mm).abs() < 1e-3, "{id}: layer {d_mm}");
                    drilled += 1;
                }
                _ => {}
            }
        }
        assert_eq!(outer, 1, "{id}: outlines");
        assert_eq!(Some(&drilled), holes.get(&id), "{id}: holes");
        files += 1;
        circles += drilled;
    }
    assert!(files >= 90 && circles > 0, "{files} files, {circles} holes");
}

/// The GLB container of the roof model: header, JSON and BIN chunks, every accessor inside
/// its buffer view and every view inside the buffer, and one named mesh node per slat.
#[test]
fn roof_glb_reads_back_as_a_consistent_container() {
    let out = shared_build("bamboo-roof");
    let bytes = std::fs::read(out.join("model/assembly.glb")).expect("glb");
    let u32_at = |k: usize| u32::from_le_bytes(bytes[k..k + 4].try_into().expect("4 bytes"));
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2, "version");
    assert_eq!(u32_at(8) as usize, bytes.len(), "declared length");
    let json_len = u32_at(12) as usize;
    assert_eq!(&bytes[16..20], b"JSON");
    let json: serde_json::Value = serde_json::from_slice(&bytes[20..20 + json_len]).expect("json");
    let bin_at = 20 + json_len;
    let bin_len = u32_at(bin_at) as usize;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_at + 8 + bin_len, bytes.len());
    // The BIN chunk is the buffer padded to 4 bytes.
    let buffer = json["buffers"][0]["byteLength"]
        .as_u64()
        .expect("buffer length") as usize;
    assert!(
        buffer <= bin_len && bin_len - buffer < 4,
        "buffer {buffer}, chunk {bin_len}"
    );
    let views = json["bufferViews"].as_array().expect("views");
    for v in views {
        let end = v["byteOffset"].as_u64().unwrap_or(0) + v["byteLength"].as_u64().expect("len");
        assert!(
            end as usize <= bin_len,
            "a buffer view runs past the buffer"
        );
    }
    let size = |t: &str| match t {
        "SCALAR" => 1,
        "VEC3" => 3,
        other => panic!("accessor type {other}"),
    };
    for a in json["accessors"].as_array().expect("accessors") {
        let v = &views[a["bufferView"].as_u64().expect("view") as usize];
        let need =
            a["count"].as_u64().expect("count") * size(a["type"].as_str().expect("type")) * 4;
        assert!(
            need <= v["byteLength"].as_u64().expect("len"),
            "accessor past its view"
        );
    }
    let names: Vec<&str> = json["nodes"]
        .as_array()
        .expect("nodes")
        .iter()
        .filter(|n| n.get("mesh").is_some())
        .map(|n| n["name"].as_str().expect("mesh nodes are named"))
        .collect();
    let slats = csv(&out, "parts.csv")
        .into_iter()
        .filter(|r| r["kind"] == "slat")
        .map(|r| r["id"].clone())
        .collect::<Vec<_>>();
    assert!(!slats.is_empty());
    for s in &slats {
        assert!(names.contains(&s.as_str()), "{s} has no mesh node");
    }
}

/// The roof's coupling blocks, placed from the schedules alone, fit between their marks on
/// both twins with the system's clearance (the 8 mm bolt gap, 2 mm between neighbouring
/// joints' blocks), and every bolt clamps its grip.
#[test]
fn roof_blocks_fit_their_marks_and_every_bolt_clamps() {
    let out = shared_build("bamboo-roof");
    let blocks = csv(&out, "blocks.csv").len();
    // Both ends of every block, on both twins.
    assert_eq!(
        common::shop::blocks_fit_marks(&out, 8.0, 2.0),
        4 * blocks,
        "block ends found among the marks"
    );
    // Node bolts and mid-grid bolts (the edge bands lie square to theirs: no taper
    // washers, no longer bolts for them).
    assert_eq!(common::shop::bolts_clamp(&out, 2.0), 2);
    // Every sheet lists its parts, as parts.csv says.
    let sheets = std::fs::read_dir(out.join("sheets"))
        .expect("sheets")
        .count()
        / 2;
    assert_eq!(common::shop::sheet_lists_match(&out), sheets);
}

/// The roof's bolts state their shear planes against the thread in hardware.csv, from the
/// system's stack (mm, ISO 7089 washer 1.6): a node bolt through the bottom A lamella (80),
/// the level spacer (8) and the top A lamella, a plane at each spacer face; a mid-grid bolt
/// through the G slat (8) and its A lamella, a plane between them.
#[test]
fn roof_bolts_state_their_shear_planes() {
    let out = shared_build("bamboo-roof");
    use common::shop::Stack;
    let stacks = [
        Stack {
            item: "node bolt",
            layers_mm: &[1.6, 80.0, 8.0, 80.0],
            plane_after: &[1, 2],
        },
        Stack {
            item: "mid-grid bolt",
            layers_mm: &[1.6, 8.0, 80.0],
            plane_after: &[1],
        },
    ];
    assert_eq!(common::shop::shear_planes_stated(&out, &stacks), 2);
}

/// The roof's edge lamellas as the schedules give them: the base ring passes the nodes in the
/// level spacers' place, so it goes in with family A2 (the stage that sets the spacers); the
/// top bands, bolted to the A lamella ends, after. The top bands lie on the web, so their
/// stress row carries the twist and the edgewise curvature of that (a band square to its
/// plan-edge plane has neither).
#[test]
fn roof_edge_lamellas_go_in_where_they_sit_and_state_their_twist() {
    let out = shared_build("bamboo-roof");
    let stages = csv(&out, "erection.csv");
    let stage_of = |id: &str| -> Vec<String> {
        let mut s: Vec<String> = (stages.iter().filter(|r| r["lamella"] == id))
            .map(|r| r["stage"].clone())
            .collect();
        s.dedup();
        s
    };
    // An A lamella is laminated first, then set: its last stage is the one it is set in.
    let a2 = stage_of("R-A2-001");
    let a2_set = a2.last().expect("A2 set").clone();
    assert_eq!(stage_of("R-E-001"), std::slice::from_ref(&a2_set));
    let a2_stage: u32 = a2_set.parse().expect("stage");
    for band in ["R-E-002", "R-E-003"] {
        let s = stage_of(band);
        assert_eq!(s.len(), 1, "{band}");
        assert!(
            s[0].parse::<u32>().expect("stage") > a2_stage,
            "{band} in {s:?}"
        );
    }
    let stresses = csv(&out, "slat_stresses.csv");
    let row = |id: &str| {
        stresses
            .iter()
            .find(|r| r["slat"] == id)
            .unwrap_or_else(|| panic!("no {id}"))
    };
    let num = |r: &BTreeMap<String, String>, k: &str| -> f64 { r[k].parse().expect(k) };
    for band in ["R-E-002-C", "R-E-003-C"] {
        let r = row(band);
        assert!(num(r, "twist_rad_per_m") > 0.1, "{band}: {r:?}");
        let k = num(r, "in_plane_curvature_1_per_m");
        assert!(k > 0.01 && k < 0.03, "{band}: {r:?}");
    }
    assert_eq!(num(row("R-E-001-C"), "in_plane_curvature_1_per_m"), 0.0);
}

/// Every block and splice plate of the roof has its screws and glue on the hardware schedule:
/// counted here from parts.csv (quantities × the system's 4 and 8 screws; 250 g/m² on both
/// faces of a block and one of a splice plate, each the length × width of its part row) and
/// compared with hardware.csv, spares included.
#[test]
fn roof_fillers_have_their_screws_and_glue() {
    let out = shared_build("bamboo-roof");
    let parts = csv(&out, "parts.csv");
    let hardware = csv(&out, "hardware.csv");
    let qty = |kind: &str| -> u32 {
        parts
            .iter()
            .filter(|r| r["kind"] == kind)
            .map(|r| r["quantity"].parse::<u32>().expect("quantity"))
            .sum()
    };
    let (blocks, plates) = (qty("block"), qty("splice plate"));
    assert!(
        blocks > 500 && plates > 0,
        "{blocks} blocks, {plates} splice plates"
    );
    let face_m2: f64 = parts
        .iter()
        .filter(|r| r["kind"] == "block" || r["kind"] == "splice plate")
        .map(|r| {
            let f = |k: &str| r[k].parse::<f64>().expect("number");
            // Both faces of a block, the lapping face of a splice plate.
            let faces = if r["kind"] == "block" { 2.0 } else { 1.0 };
            faces * f("length_mm") * f("width_mm") * 1e-6 * f("quantity")
        })
        .sum();
    let line = |item: &str| {
        hardware
            .iter()
            .find(|r| r["item"] == item)
            .unwrap_or_else(|| panic!("hardware.csv has no {item}"))
    };
    let spare = |n: u32| (n * 5).div_ceil(100);
    // A block screw goes through an 8 mm slat and the 8 mm block into the far 8 mm slat, 2 mm
    // short of its outer face (16 < l <= 22 mm); a splice screw through the 8 mm plate at
    // least half into the 8 mm slat it laps, 2 mm short of its far face (12 <= l <= 14 mm).
    for (item, n, (lo, hi), size) in [
        ("block screw", 4 * blocks, (16.001, 22.0), "4 x 20"),
        ("splice screw", 8 * plates, (12.0, 14.0), "4 x 14"),
    ] {
        let r = line(item);
        assert_eq!(r["count"], n.to_string(), "{item}");
        assert_eq!(r["total"], (n + spare(n)).to_string(), "{item} total");
        let l: f64 = r["length_mm"].parse().expect("length");
        assert!(l >= lo && l <= hi, "{item}: {l} mm");
        assert!(
            r["designation"].contains(size),
            "{item}: {}",
            r["designation"]
        );
    }
    // The part rows give lengths to 0.1 mm (0.1 % of a 50 mm block): the grams agree to 0.2 %.
    let glue: f64 = line("glue (g)")["count"].parse().expect("grams");
    let want = face_m2 * 250.0;
    assert!(
        (glue - want).abs() <= 1.0 + 2e-3 * want,
        "{glue} g for {face_m2} m²"
    );
}

/// masses.csv adds up parts.csv: per material, Σ quantity and Σ quantity × the piece mass
/// (parts.csv's three decimals, so within a gram a piece), and a total row of both.
#[test]
fn roof_masses_add_up_the_parts() {
    let out = shared_build("bamboo-roof");
    let mut want: std::collections::BTreeMap<String, (u64, f64)> = Default::default();
    for r in csv(&out, "parts.csv") {
        let q: u64 = r["quantity"].parse().expect("quantity");
        let kg: f64 = r["mass_kg"].parse().expect("mass");
        let e = want.entry(r["material"].clone()).or_default();
        e.0 += q;
        e.1 += q as f64 * kg;
    }
    let rows = csv(&out, "masses.csv");
    assert_eq!(
        rows.len(),
        want.len() + 1,
        "one row per material and the total"
    );
    let (mut pieces, mut total) = (0, 0.0);
    for (m, (q, kg)) in &want {
        let r = rows
            .iter()
            .find(|r| &r["material"] == m)
            .expect("material row");
        assert_eq!(r["pieces"], q.to_string(), "{m}");
        let got: f64 = r["mass_kg"].parse().expect("mass");
        assert!(
            (got - kg).abs() <= 0.05 + 5e-4 * *q as f64,
            "{m}: {got} vs {kg}"
        );
        pieces += q;
        total += kg;
    }
    let t = rows.last().expect("total");
    assert_eq!(
        (t["material"].as_str(), t["pieces"].clone()),
        ("total cut parts", pieces.to_string())
    );
    let got: f64 = t["mass_kg"].parse().expect("mass");
    assert!(
        (got - total).abs() <= 0.05 + 5e-4 * pieces as f64,
        "{got} vs {total}"
    );
    assert!(total > 100.0, "a roof of {total} kg");
}
