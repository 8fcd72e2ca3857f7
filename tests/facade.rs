//! `lamella build steel-glass-facade`, read back by the third-party readers (ezdxf, rsvg,
//! qpdf/pdftoppm, the Khronos glTF validator, OpenCASCADE, which also checks the node joints'
//! holes and clashes in the STEP assembly), with the counts of beams, node joints, mullions and
//! panels derived here from the web topology, and bad joint values refused.

mod common;
use common::outputs::*;
use common::*;

use lamella_core::Family;

#[test]
fn facade_build_counts_match_the_topology() {
    let out = shared_build("steel-glass-facade");
    let t = lamella_fabrication::scenario::load_template("steel-glass-facade").expect("template");
    let web = lamella_fabrication::pipeline::strip_web(&t)
        .expect("web")
        .web;
    let any = |_: usize, _: usize| true;
    let mut nodes = 0;
    let mut segments = 0;
    // Segments per A family, in the order of the web's A families (A1, A2).
    let a_fams = web.families().with_role(lamella_core::Role::A);
    let mut family_segments = [0u32; 2];
    let mut panels = 0;
    for (i, j, _) in web.vertices() {
        let u = run_len(&web, i, j, Family::U, &any) >= 3;
        let v = run_len(&web, i, j, Family::V, &any) >= 3;
        nodes += (u && v) as u32;
        // A segment starts at every vertex of an A lamella that has a successor on it.
        for (fam, on) in [(Family::U, u), (Family::V, v)] {
            let (di, dj) = fam.step();
            if on
                && web
                    .offset(i, j, di, dj)
                    .and_then(|(a, b)| web.position(a, b))
                    .is_some()
            {
                segments += 1;
                family_segments[usize::from(a_fams[0] != fam)] += 1;
            }
        }
        let g = web.families().with_role(lamella_core::Role::G)[0];
        let (gi, gj) = g.step();
        let corner = |di: i64, dj: i64| {
            web.offset(i, j, di, dj)
                .and_then(|(a, b)| web.position(a, b))
                .is_some()
        };
        panels += (corner(gi, gj) && corner(1, 0) && corner(gi + 1, gj)) as u32;
    }
    eprintln!("facade topology: {nodes} nodes, {segments} A segments, {panels} panels");
    assert_eq!(hardware_count(&out, "node bolt"), nodes);
    assert_eq!(
        part_quantity(&out, "parts.csv", |r| r["kind"] == "beam strip"),
        2 * segments
    );
    // The node joint: three ears, two sleeves and a mullion seat per node; each segment has
    // two ends, each end two webs (upper and lower), two packers and two joint bolts.
    let ends = [2 * family_segments[0], 2 * family_segments[1]];
    let qty = |id: &str| part_quantity(&out, "blocks_spacers.csv", |r| r["id"] == id);
    assert_eq!(qty("F-JNT-EAR"), 3 * nodes);
    assert_eq!(qty("F-JNT-SLV"), 2 * nodes);
    assert_eq!(qty("F-JNT-SEAT"), nodes);
    assert_eq!(
        qty("F-JNT-W") + qty("F-JNT-WU") + qty("F-JNT-WM"),
        2 * (ends[0] + ends[1])
    );
    assert_eq!(qty("F-JNT-PK"), 2 * (ends[0] + ends[1]));
    assert_eq!(hardware_count(&out, "joint bolt"), 2 * (ends[0] + ends[1]));
    // Each beam strip: two joint holes at each end.
    for r in csv(&out, "parts.csv")
        .iter()
        .filter(|r| r["kind"] == "beam strip")
    {
        let holes: u32 = r["hole_count"].parse().expect("holes");
        assert!(holes >= 4, "{}: {holes} holes", r["id"]);
    }
    assert_eq!(csv(&out, "panels.csv").len() as u32, panels);
    // Mullions: one hole at every node of every G line (each vertex lies on one), none nearer
    // a piece's end than 1.2 hole diameters, every piece within the 6 m bar.
    let g = web.families().with_role(lamella_core::Role::G)[0];
    let g_nodes = web
        .vertices()
        .filter(|&(i, j, _)| run_len(&web, i, j, g, &any) >= 2)
        .count();
    let mut mullion_holes = 0;
    for r in csv(&out, "cutlist.csv")
        .iter()
        .filter(|r| r["kind"] == "mullion")
    {
        let len: f64 = r["length_mm"].parse().expect("length");
        assert!(len <= 6000.0, "{}: {len} mm", r["id"]);
        // Each hole's diameter beside its position: Ø20 for the M16 node bolts (oversize:
        // they lean across the square-drilled profile), Ø5.0 for the press strip screws' M6
        // threads.
        let diameters: Vec<&str> = r["hole_diameters_mm"].split_whitespace().collect();
        assert_eq!(
            diameters.len(),
            r["holes_at_mm"].split_whitespace().count(),
            "{}",
            r["id"]
        );
        assert!(
            diameters.iter().all(|d| *d == "20.0" || *d == "5.0"),
            "{}: {diameters:?}",
            r["id"]
        );
        for (x, _) in r["holes_at_mm"]
            .split_whitespace()
            .zip(&diameters)
            .filter(|(_, d)| **d == "20.0")
        {
            let x: f64 = x.parse().expect("hole");
            assert!(
                x >= 1.2 * 18.0 && x <= len - 1.2 * 18.0,
                "{}: hole at {x} of {len} mm",
                r["id"]
            );
            mullion_holes += 1;
        }
    }
    assert_eq!(mullion_holes, g_nodes);
    // Cold bending of the laminated panels: each 6 mm ply bends on its own. Bent as a plate
    // to the mullions' radius it takes E·(t/2)/((1 − ν²)·R) (E = 70 GPa, ν = 0.2); the
    // panel's twist adds to that, and the discrete radius at the corners may read a little
    // high: within −3 %…+15 % of it, and within the 20 MPa limit.
    let nodes: std::collections::HashMap<String, [f64; 3]> = csv(&out, "nodes.csv")
        .into_iter()
        .map(|r| {
            let c = |k: &str| r[k].parse::<f64>().expect("coordinate");
            (r["id"].clone(), [c("x_mm"), c("y_mm"), c("z_mm")])
        })
        .collect();
    let mut judged = 0;
    for r in csv(&out, "panels.csv") {
        let radius: f64 = r["bend_radius_m"].parse().expect("radius");
        let stress: f64 = r["bend_stress_mpa"].parse().expect("stress");
        let plate = 70e3 * 0.5 * 6e-3 / ((1.0 - 0.04) * radius);
        assert!(
            stress >= 0.97 * plate && stress <= 1.15 * plate,
            "{}: {stress} MPa, bent to R = {radius} m alone {plate:.2}",
            r["id"]
        );
        assert_eq!(r["bend_ok"], "yes", "{}: {stress} MPa", r["id"]);
        // The warp: the fourth corner's distance from the plane of the other three, on the
        // web's nodes; the glass lies 148 mm off the web, on a slightly smaller warp.
        let c: Vec<[f64; 3]> = r["corners"]
            .split_whitespace()
            .map(|id| nodes[id])
            .collect();
        let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let (u, v, w) = (sub(c[3], c[0]), sub(c[1], c[0]), sub(c[2], c[0]));
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let web_warp = (n[0] * w[0] + n[1] * w[1] + n[2] * w[2]).abs()
            / (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let warp: f64 = r["warp_mm"].parse().expect("warp");
        assert!(
            warp <= web_warp + 1.0 && warp >= 0.97 * web_warp,
            "{}: warp {warp} mm, on the web's nodes {web_warp:.1} mm",
            r["id"]
        );
        let seat: f64 = r["seat_angle_deg"].parse().expect("seat angle");
        assert!(seat > 0.0 && seat < 10.0, "{}: seat {seat}°", r["id"]);
        judged += 1;
    }
    assert!(judged >= 140, "{judged} panels judged");
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn facade_cut_files_pass_ezdxf_and_shapely() {
    check_cut_files(&shared_build("steel-glass-facade"), 15.0);
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn facade_documents_pass_rsvg_qpdf_and_poppler() {
    check_documents(&shared_build("steel-glass-facade"));
    let n = common::title::check_title_blocks(
        &shared_build("steel-glass-facade"),
        "A",
        "2026-12-23",
        "preliminary",
    );
    assert!(n > 100, "{n} title blocks");
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn facade_gltf_passes_the_khronos_validator() {
    check_gltf(&shared_build("steel-glass-facade"), "F");
}

#[test]
#[ignore = "needs the validators that scripts/test.sh installs"]
fn facade_step_reads_in_opencascade_and_its_joints_fit() {
    let out = shared_build("steel-glass-facade");
    let r = check_step(&out);
    // Hardware repeats at every node: each kind's solid is written once and placed at every
    // node, so the file keeps under 60 MB. What must be written one by one are the parts
    // whose shape is their own: beam strips, mullion pieces, glass panels.
    let quantity = |file: &str, kinds: &[&str]| -> u64 {
        csv(&out, file)
            .iter()
            .filter(|r| kinds.contains(&r["kind"].as_str()))
            .map(|r| r["quantity"].parse::<u64>().expect("quantity"))
            .sum()
    };
    let own_shape = quantity("parts.csv", &["beam strip"])
        + quantity("cutlist.csv", &["mullion", "press strip"])
        + csv(&out, "panels.csv").len() as u64;
    let written = r["written_solids"].as_u64().expect("written_solids");
    let placed = r["solids"].as_u64().expect("solids");
    assert!(
        placed > 5 * written,
        "{written} solids written for {placed} placed"
    );
    assert!(
        written < own_shape + 40,
        "{written} written, {own_shape} parts of their own shape"
    );
    // Every joint piece and bar spacer is placed under a name saying where it is.
    let joint_pieces = quantity("parts.csv", &["joint plate", "packer"])
        + quantity("cutlist.csv", &["sleeve", "spacer"]);
    assert_eq!(r["placed_at"].as_u64(), Some(joint_pieces), "{r}");
    // The mullions are tubes, each wall drilled at every node bolt (the bolt's hole in one,
    // the crush sleeve's bore in the other) with a sleeve in it; each piece's volume is its
    // walls' less those holes (check_step.py, within 0.1 %).
    let bolts = u64::from(hardware_count(&out, "node bolt"));
    assert_eq!(
        r["hollow_mullions_checked"].as_u64(),
        Some(quantity("cutlist.csv", &["mullion"])),
        "{r}"
    );
    assert_eq!(r["mullion_bores"].as_u64(), Some(2 * bolts), "{r}");
    assert_eq!(r["crush_sleeves"].as_u64(), Some(bolts), "{r}");
    let size = std::fs::metadata(out.join("model/assembly.step"))
        .expect("step")
        .len();
    assert!(size < 60_000_000, "assembly.step is {size} bytes");
}

#[test]
fn bad_facade_joint_values_are_refused_and_nothing_is_written() {
    let base = lamella_fabrication::scenario::template_text("steel-glass-facade")
        .expect("built-in scenario")
        .0;
    let joint_start = base.find("[joint]").expect("joint table");
    let joint_end = joint_start + base[joint_start..].find("\n\n").expect("table end");
    let without_joint = format!("{}{}", &base[..joint_start], &base[joint_end..]);
    let cases = [
        (
            base.replace("length_mm = 280.0", "length_mm = 160.0"),
            "too short",
        ),
        (
            base.replace("ear_length_mm = 220.0", "ear_length_mm = 260.0"),
            "past the beam ends",
        ),
        (
            base.replace("web_thickness_mm = 30.0", "web_thickness_mm = 45.0"),
            "does not fit the beams' 40 mm twin gap",
        ),
        (
            base.replace("hole_offset_mm = 45.0", "hole_offset_mm = 70.0"),
            "joint.hole_offset_mm",
        ),
        (
            base.replace(
                "thread = \"M16\", length_mm = 80.0",
                "thread = \"M12\", length_mm = 80.0",
            ),
            "differs from the node bolt",
        ),
        (without_joint, "need a [joint] table"),
        (
            base.replace("profile_wall_mm = 4.0", "profile_wall_mm = 25.0"),
            "lamellas.g.crush_sleeve.profile_wall_mm",
        ),
        (
            base.replace("inner_diameter_mm = 20.0", "inner_diameter_mm = 16.0"),
            "lamellas.g.crush_sleeve.inner_diameter_mm",
        ),
        // The bolts lean up to ~2.1° across the 50 mm mullions, drilled square: a Ø18 hole
        // or sleeve bore leaves the M16 shank less than 0.25 mm at the walls.
        (
            base.replace(
                "node_hole_diameter_mm = 20.0",
                "node_hole_diameter_mm = 18.0",
            ),
            "Ø18 mm bore (lamellas.g.node_hole_diameter_mm)",
        ),
        (
            base.replace("inner_diameter_mm = 20.0", "inner_diameter_mm = 18.0"),
            "Ø18 mm bore (lamellas.g.crush_sleeve.inner_diameter_mm)",
        ),
        (
            base.replace("poissons_ratio = 0.2", "poissons_ratio = 0.5"),
            "materials.glass.poissons_ratio",
        ),
        (
            base.replace(
                "setting_blocks_per_panel = 3",
                "setting_blocks_per_panel = 2",
            ),
            "on carriers a panel stands on 3 blocks",
        ),
        (
            base.replace(
                "max_block_pressure_mpa = 2.0",
                "max_block_pressure_mpa = 0.0",
            ),
            "panels.glazing.carriers.max_block_pressure_mpa",
        ),
    ];
    for (text, fragment) in cases {
        assert_ne!(text, base, "{fragment}: the case changes nothing");
        refuse_template(&text, fragment);
    }
}

/// Every hole of a beam strip and every spacer bore has a bolt through it: two beam-strip
/// holes per joint bolt and per spacer bolt (one in each strip of the beam), one bore per
/// spacer bolt, the same number of spacer holes in both strips of every beam segment; and
/// every bolt clamps its grip.
#[test]
fn facade_holes_have_fasteners_and_every_bolt_clamps() {
    let out = shared_build("steel-glass-facade");
    let geometry: serde_json::Value = serde_json::from_slice(
        &std::fs::read(out.join("schedules/schedules.json")).expect("schedules.json"),
    )
    .expect("json");
    let mut by_feature: std::collections::BTreeMap<(String, String), u64> = Default::default();
    // Spacer holes per beam segment and strip (`...-C1-s03` and `...-C2-s03`).
    let mut per_strip: std::collections::BTreeMap<(String, String), u64> = Default::default();
    for g in geometry["part_geometry"].as_array().expect("geometry") {
        let kind = g["kind"].as_str().expect("kind").to_string();
        let q = g["quantity"].as_u64().expect("quantity");
        for h in g["holes"].as_array().expect("holes") {
            let f = h["feature"].as_str().expect("feature").to_string();
            *by_feature.entry((kind.clone(), f.clone())).or_default() += q;
            if kind == "beam strip" && f == "spacer" {
                let id = g["id"].as_str().expect("id");
                let segment = id.replace("-C1-", "-C-").replace("-C2-", "-C-");
                let strip = if id.contains("-C1-") { "C1" } else { "C2" };
                *per_strip.entry((segment, strip.into())).or_default() += 1;
            }
        }
    }
    let count = |k: &str, f: &str| by_feature.get(&(k.into(), f.into())).copied().unwrap_or(0);
    let joint_bolts = u64::from(hardware_count(&out, "joint bolt"));
    let spacer_bolts = u64::from(hardware_count(&out, "spacer bolt"));
    assert!(joint_bolts > 0 && spacer_bolts > 0);
    assert_eq!(count("beam strip", "joint"), 2 * joint_bolts);
    assert_eq!(count("beam strip", "spacer"), 2 * spacer_bolts);
    assert_eq!(count("spacer", "spacer bolt"), spacer_bolts);
    let segments: std::collections::BTreeSet<&String> = per_strip.keys().map(|k| &k.0).collect();
    for s in &segments {
        let n = |strip: &str| per_strip.get(&((*s).clone(), strip.into())).copied();
        assert_eq!(
            n("C1"),
            n("C2"),
            "{s}: spacer holes differ between its strips"
        );
    }
    assert!(segments.len() > 100, "{} segments", segments.len());
    // Every node bolt through a hollow mullion clamps a crush sleeve, one per mullion hole
    // (the cut list): in through a bore in the outer wall, standing on the inner one, 50 mm
    // less one 4 mm wall long.
    let mullion_holes = |d: &str| -> u64 {
        csv(&out, "cutlist.csv")
            .iter()
            .filter(|r| r["kind"] == "mullion")
            .map(|r| {
                r["quantity"].parse::<u64>().expect("quantity")
                    * r["hole_diameters_mm"]
                        .split_whitespace()
                        .filter(|v| *v == d)
                        .count() as u64
            })
            .sum()
    };
    // The press strip screws' threads, tapped Ø5.0 for M6 in the mullion.
    assert_eq!(
        mullion_holes("5.0"),
        u64::from(hardware_count(&out, "press strip screw"))
    );
    // Each hole's work in the cut list, one per hole: a node hole Ø20 in the inner wall and
    // bored for the 25 mm sleeve (0.5 mm play) in the outer wall, a screw hole tapped M6.
    let (mut bored, mut tapped) = (0u64, 0u64);
    for r in csv(&out, "cutlist.csv")
        .iter()
        .filter(|r| r["kind"] == "mullion")
    {
        let d: Vec<&str> = r["hole_diameters_mm"].split_whitespace().collect();
        let work: Vec<&str> = r["hole_work"].split("; ").collect();
        assert_eq!(d.len(), work.len(), "{}", r["id"]);
        let q = r["quantity"].parse::<u64>().expect("quantity");
        for (d, w) in d.iter().zip(&work) {
            match *d {
                "20.0" => {
                    assert_eq!(*w, "Ø20 inner wall, Ø25.5 outer wall (crush sleeve)");
                    bored += q;
                }
                "5.0" => {
                    assert_eq!(*w, "Ø5 outer wall only, tapped M6");
                    tapped += q;
                }
                other => panic!("{}: a Ø{other} hole in a mullion", r["id"]),
            }
        }
    }
    assert_eq!(tapped, u64::from(hardware_count(&out, "press strip screw")));
    let mullion_holes = mullion_holes("20.0");
    assert_eq!(bored, mullion_holes);
    let node_bolts = u64::from(hardware_count(&out, "node bolt"));
    assert!(node_bolts > 100);
    assert_eq!(mullion_holes, node_bolts);
    assert_eq!(
        u64::from(hardware_count(&out, "mullion crush sleeve")),
        node_bolts
    );
    let sleeve = csv(&out, "hardware.csv")
        .into_iter()
        .find(|r| r["item"] == "mullion crush sleeve")
        .expect("sleeve line");
    assert!(
        sleeve["designation"].contains(", 47 mm long, through a Ø25.5 mm bore")
            && sleeve["designation"].contains("1 mm proud of the outer face"),
        "{}",
        sleeve["designation"]
    );
    // Node, joint and spacer bolts.
    assert_eq!(common::shop::bolts_clamp(&out, 2.0), 3);
    // Their shear planes, from the system's stack (mm, washer 3): the node bolt through the
    // crush sleeve's 1 mm stand-proud and the mullion (50), the seat (5), the ears (20) and the node sleeves (70) between them, with
    // a plane at the mullion's and the seat's inner faces and at every ear face on a sleeve;
    // a joint bolt through strip (5), packer (5), web (30), packer, strip, a plane at every
    // face between; a spacer bolt through strip, spacer (40), strip.
    use common::shop::Stack;
    let stacks = [
        Stack {
            item: "node bolt",
            layers_mm: &[3.0, 51.0, 5.0, 20.0, 70.0, 20.0, 70.0, 20.0],
            plane_after: &[1, 2, 3, 4, 5, 6],
        },
        Stack {
            item: "joint bolt",
            layers_mm: &[3.0, 5.0, 5.0, 30.0, 5.0, 5.0],
            plane_after: &[1, 2, 3, 4],
        },
        Stack {
            item: "spacer bolt",
            layers_mm: &[3.0, 5.0, 40.0, 5.0],
            plane_after: &[1, 2],
        },
    ];
    assert_eq!(common::shop::shear_planes_stated(&out, &stacks), 3);
    let sheets = std::fs::read_dir(out.join("sheets"))
        .expect("sheets")
        .count()
        / 2;
    assert_eq!(common::shop::sheet_lists_match(&out), sheets);
}

/// The press strips are screwed down: every screw hole of a press strip has a thread
/// tapped in the mullion under it (its Ø5.0 holes at the same place of the line, the two
/// cut at different butts: see `tests/splices.rs`) and the other way round, one screw each in
/// hardware.csv; along each line the screws are at most 300 mm apart and from its ends, at
/// least 50 mm from every piece end of either, clear of the node bolts' heads under them (the
/// mullion's Ø20 holes: a Ø30 washer and 10 mm for the screw's head and a driver); and the
/// screw is long enough for the 6 mm strip, the 5 + 12 + 5 mm glazing and 1.5 × 6 mm in the
/// mullion.
#[test]
fn facade_press_strips_are_screwed_down() {
    let out = shared_build("steel-glass-facade");
    let t = lamella_fabrication::scenario::load_template("steel-glass-facade").expect("template");
    let gap = t.lamellas.g.splice.as_ref().map_or(0.0, |s| s.gap_mm);
    let lines = common::shop::profile_lines(&out, gap);
    let (mut holes, mut judged, mut worst_map) = (0u64, 0, 0.0f64);
    for (line, pieces) in &lines {
        let on = |kind: &str, d: f64| -> Vec<f64> {
            pieces
                .iter()
                .filter(|p| p.kind == kind)
                .flat_map(|p| p.holes.iter().filter(|h| h.1 == d).map(|h| h.0))
                .collect()
        };
        let (screws, threads, nodes) = (
            on("press strip", 6.6),
            on("mullion", 5.0),
            on("mullion", 20.0),
        );
        assert!(!screws.is_empty(), "{line}: no screw");
        assert!(
            !nodes.is_empty(),
            "{line}: no node hole to keep the screws from"
        );
        assert_eq!(screws.len(), threads.len(), "{line}: screws and threads");
        // The strip is cut to its own line, 50 mm off the mullion's centre line, so its
        // lengths differ from the mullion's by the bend (a few tenths of a per cent): from
        // the two lines' ends (the same places of the strip), a thread's place maps onto the
        // strip's line to within the bend's change along the line.
        let end_of = |kind: &str| {
            pieces
                .iter()
                .filter(|p| p.kind == kind)
                .map(|p| p.start_mm + p.length_mm)
                .fold(0.0, f64::max)
        };
        let (end_m, end) = (end_of("mullion"), end_of("press strip"));
        let ratio = end / end_m;
        assert!(
            (ratio - 1.0).abs() < 0.01,
            "{line}: lines {end_m} and {end} mm"
        );
        for (a, b) in screws.iter().zip(&threads) {
            let off = a - b * ratio;
            worst_map = worst_map.max(off.abs());
            assert!(
                off.abs() < 1.5,
                "{line}: screw at {a}, thread at {b} (x {ratio:.5})"
            );
        }
        let mut along = vec![0.0];
        along.extend(&screws);
        along.push(end);
        for w in along.windows(2) {
            assert!(
                w[1] - w[0] <= 300.0 + 1e-6,
                "{line}: {:.1} mm between screws at {:.1}",
                w[1] - w[0],
                w[0]
            );
        }
        // Each on its own line: the screw holes on the strip's, the threads on the mullion's.
        for (xs, kind) in [(&screws, "press strip"), (&threads, "mullion")] {
            for x in xs {
                for p in pieces
                    .iter()
                    .filter(|p| p.kind == kind && *x > p.start_mm && *x < p.start_mm + p.length_mm)
                {
                    let off = (x - p.start_mm).min(p.start_mm + p.length_mm - x);
                    assert!(
                        off >= 50.0 - 0.2,
                        "{line}: a hole {off:.1} mm from a {kind} end"
                    );
                }
            }
        }
        for x in &threads {
            for n in &nodes {
                assert!(
                    (x - n).abs() >= 15.0 + 10.0 - 0.2,
                    "{line}: screw at {x} over the node bolt at {n}"
                );
            }
        }
        holes += screws.len() as u64;
        judged += 1;
    }
    assert!(judged > 30, "{judged} mullion lines");
    eprintln!("{holes} screws over their threads, within {worst_map:.2} mm of the lines' map");
    assert_eq!(holes, u64::from(hardware_count(&out, "press strip screw")));
    let screw = csv(&out, "hardware.csv")
        .into_iter()
        .find(|r| r["item"] == "press strip screw")
        .expect("screw line");
    let length: f64 = screw["length_mm"].parse().expect("length");
    assert!(length >= 6.0 + 22.0 + 9.0, "{length} mm screw");
}
