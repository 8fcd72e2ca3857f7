//! The roof's bolts against the slats they clamp, measured on the swept meshes.

use super::*;
use crate::assembly::Face;
use lamella_core::Vec3;

/// The bounding box of a mesh's positions (lowest, highest corner).
fn bounds(m: &MeshPart) -> [Vec3; 2] {
    let mut b = [Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)];
    for q in &m.positions {
        b[0] = b[0].inf(&Vec3::from(*q));
        b[1] = b[1].sup(&Vec3::from(*q));
    }
    b
}

/// Where the line `o + d·u` crosses triangle `(a, b, c)`: its `u`, if it does.
fn crossing(o: Vec3, d: Vec3, [a, b, c]: [Vec3; 3]) -> Option<f64> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(&e2);
    let det = e1.dot(&p);
    if det.abs() < 1e-18 {
        return None;
    }
    let s = o - a;
    let v = s.dot(&p) / det;
    let q = s.cross(&e1);
    let w = d.dot(&q) / det;
    (v >= 0.0 && w >= 0.0 && v + w <= 1.0).then(|| e2.dot(&q) / det)
}

/// Where the line `o + d·u` crosses the plane of triangle `v`, if the triangle faces along
/// the line (within 60°).
fn plane_crossing(o: Vec3, d: Vec3, v: [Vec3; 3]) -> Option<f64> {
    let nrm = (v[1] - v[0]).cross(&(v[2] - v[0]));
    let nrm = nrm / nrm.norm().max(1e-30);
    let c = nrm.dot(&d);
    (c.abs() > 0.5).then(|| nrm.dot(&(v[0] - o)) / c)
}

/// Every node and mid-grid bolt's stack (`Fabrication::bolt_stacks`, from the strips' frames)
/// is where its axis leaves the slats of the swept model: lines parallel to the axis through
/// the A twins' mid-planes, and the axis through the lying slats, cross the outermost faces
/// within 0.15 mm of the stack's ends (the sweep's 0.1 mm chord tolerance, and the twins'
/// offset from the axis); the bolt solid's washers lie on those ends.
#[test]
fn bolt_stacks_meet_the_swept_slats() {
    let (t, set, fab) = super::tests::built("bamboo-roof");
    let groups = assembly(&t, &set, &fab);
    let slats: Vec<(&MeshPart, [Vec3; 2])> = groups
        .iter()
        .flat_map(|g| &g.parts)
        .filter(|m| m.finish == Finish::AFamily || m.finish == Finish::GFamily)
        .map(|m| {
            let mut b = [Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)];
            for q in &m.positions {
                b[0] = b[0].inf(&Vec3::from(*q));
                b[1] = b[1].sup(&Vec3::from(*q));
            }
            (m, b)
        })
        .collect();
    let a_half = 0.5 * t.sections[&t.lamellas.a.section].thickness_mm * 1e-3;
    let offset = 0.5 * t.lamellas.a.twin_gap_mm * 1e-3 + a_half;
    let reach = 0.15;
    let axes = crate::fabricate::stacks::bolt_axes(&set, &fab.mid_points);
    let (mut judged, mut worst, mut longest) = (0, 0.0f64, 0.0f64);
    for (id, st) in &fab.bolt_stacks {
        // The axis the stack is measured along (the web's point and normal, turned into the
        // A lamella at a mid-grid point), and the across direction of each A lamella through
        // it (their twins lie either side of the axis along it).
        let p = axes
            .get(id.as_str())
            .unwrap_or_else(|| panic!("no axis at {id}"));
        let mut acrosses = Vec::new();
        for s in set.slats.iter().filter(|s| s.role.is_a()) {
            let Some(f) = s.features.iter().find(|f| &f.node == id) else {
                continue;
            };
            let strip = set.strips.iter().find(|x| x.id == s.strip).expect("strip");
            acrosses.push(strip.side_frame(f.t).expect("frame").across);
        }
        assert!(!acrosses.is_empty(), "no A lamella through {id}");
        let n = p.normal.normalize();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        // The standing A twins along lines through their mid-planes; the lying slats (G, the
        // edge lamella) on the axis itself, since their faces tilt off the axis away from it:
        // there the mesh is drilled, so the axis meets the planes of the face triangles round
        // the hole (those facing along the axis, not the bore's wall).
        let lines = acrosses
            .iter()
            .flat_map(|a| [(a * -offset, true), (a * offset, true)])
            .chain([(Vec3::zeros(), false)]);
        for (shift, standing) in lines {
            let o = p.position + shift;
            for (m, b) in &slats {
                if (m.finish == Finish::AFamily) != standing {
                    continue;
                }
                let near = (0..3).all(|k| o[k] > b[0][k] - reach && o[k] < b[1][k] + reach);
                if !near {
                    continue;
                }
                for tri in m.indices.chunks(3) {
                    let v = [0, 1, 2].map(|k| Vec3::from(m.positions[tri[k] as usize]));
                    if (v[0] - o).norm() > reach {
                        continue;
                    }
                    // A face triangle round the hole reaches its rim (the edge lamellas'
                    // Ø12 holes at most, so within 12 mm of the axis).
                    let off = |q: &Vec3| ((q - o) - n * (q - o).dot(&n)).norm();
                    let hit = match standing {
                        true => crossing(o, n, v),
                        false if v.iter().any(|q| off(q) < 0.012) => plane_crossing(o, n, v),
                        false => None,
                    };
                    if let Some(u) = hit.filter(|u| u.abs() < reach) {
                        lo = lo.min(u);
                        hi = hi.max(u);
                    }
                }
            }
        }
        assert!(lo < hi, "bolt at {id}: no slat crossed");
        let miss = (lo - st.from_m).abs().max((hi - st.to_m).abs());
        assert!(
            miss < 1.5e-4,
            "bolt at {id}: stack {:.3}..{:.3} mm, the slats {:.3}..{:.3} mm",
            st.from_m * 1e3,
            st.to_m * 1e3,
            lo * 1e3,
            hi * 1e3
        );
        // The bolt solid's washers lie on the stack's two ends, outside it.
        let bolt = groups
            .iter()
            .flat_map(|g| &g.parts)
            .find(|m| m.name == format!("R-B-{id}"))
            .unwrap_or_else(|| panic!("no bolt at {id}"));
        let washer = crate::hardware::nut_and_washer(8.0).expect("M8");
        let w = washer.washer_thickness_mm * 1e-3;
        let faces: Vec<f64> = bolt
            .circles
            .iter()
            .filter(|c| (c.radius_m - 0.5e-3 * washer.washer_outer_mm).abs() < 1e-9)
            .map(|c| (Vec3::from(c.centre) - p.position).dot(&n))
            .collect();
        for want in [st.from_m - w, st.from_m, st.to_m, st.to_m + w] {
            assert!(
                faces.iter().any(|u| (u - want).abs() < 1e-7),
                "bolt at {id}: no washer face at {:.3} mm ({faces:?})",
                want * 1e3
            );
        }
        worst = worst.max(miss);
        longest = longest.max(st.grip_m());
        judged += 1;
    }
    let points = (fab.node_count + fab.mid_count) as usize;
    assert_eq!(judged, points, "stacks judged");
    // The schedule's grips cover the longest stack.
    let grip = |item: &str| {
        fab.hardware
            .iter()
            .find(|h| h.item == item)
            .and_then(|h| h.grip_mm)
            .expect("grip")
    };
    assert!(grip("node bolt").max(grip("mid-grid bolt")) >= longest * 1e3);
    eprintln!(
        "{judged} bolt stacks within {:.3} mm of the swept slats, the longest {:.2} mm",
        worst * 1e3,
        longest * 1e3
    );
}

/// The distance from `q` to triangle `(a, b, c)`.
fn to_triangle(q: Vec3, [a, b, c]: [Vec3; 3]) -> f64 {
    let (ab, ac) = (b - a, c - a);
    let n = ab.cross(&ac);
    let nn = n.norm_squared();
    if nn < 1e-30 {
        return f64::INFINITY;
    }
    // The foot in the plane, if it falls inside; else the nearest of the three edges.
    let foot = q - n * ((q - a).dot(&n) / nn);
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|&(p, r)| (r - p).cross(&(foot - p)).dot(&n) >= 0.0);
    if inside {
        return (q - foot).norm();
    }
    [(a, b), (b, c), (c, a)]
        .iter()
        .map(|&(p, r)| {
            let e = r - p;
            let s = ((q - p).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
            (q - (p + e * s)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The faces of a swept solid as the B-rep writers take them, in triangles: each quad of a
/// ruled band split 8 × 8 on its bilinear surface (its two mesh triangles stray from that
/// surface by a quarter of its warp, 0.3 mm on the roof's twisted slats), each planar face
/// without holes as a fan; a face with holes (a bore's way through) is left out.
fn surface_triangles(m: &MeshPart) -> Vec<[Vec3; 3]> {
    let p = |i: u32| Vec3::from(m.positions[i as usize]);
    let mut out = Vec::new();
    for f in &m.faces {
        match f {
            Face::Band { left, right } => {
                for k in 0..left.len() - 1 {
                    let [a, b, c, e] = [p(left[k]), p(right[k]), p(right[k + 1]), p(left[k + 1])];
                    let at = |u: f64, v: f64| {
                        (a * (1.0 - v) + b * v) * (1.0 - u) + (e * (1.0 - v) + c * v) * u
                    };
                    let n = 8;
                    for i in 0..n {
                        for j in 0..n {
                            let (u0, u1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
                            let (v0, v1) = (j as f64 / n as f64, (j + 1) as f64 / n as f64);
                            out.push([at(u0, v0), at(u0, v1), at(u1, v1)]);
                            out.push([at(u0, v0), at(u1, v1), at(u1, v0)]);
                        }
                    }
                }
            }
            Face::Polygon { outer, holes } if holes.is_empty() => {
                for k in 1..outer.len() - 1 {
                    out.push([p(outer[0]), p(outer[k]), p(outer[k + 1])]);
                }
            }
            _ => {}
        }
    }
    out
}

/// A node or mid-grid bolt of the double lamellas fills the gap between the twins (an M8 in
/// 8 mm, a tight fit): its shank, as the 3D model places it, stays out of the twin slats'
/// swept solids along its whole length, within 0.12 mm (the sweep's 0.1 mm chord tolerance
/// on the twins' curved faces). The review found mid-grid shanks up to 2 mm into a twin where
/// the bolt ran along the web normal, which leans out of the lamella's plane between nodes.
#[test]
fn bolts_run_in_the_gap_between_the_twins() {
    let (t, set, fab) = super::tests::built("bamboo-roof");
    let groups = assembly(&t, &set, &fab);
    let slat_ids: std::collections::BTreeSet<&str> = fab
        .parts
        .iter()
        .filter(|p| p.kind == PartKind::Slat && p.family.starts_with('A'))
        .map(|p| p.id.as_str())
        .collect();
    let parts: Vec<&MeshPart> = groups.iter().flat_map(|g| &g.parts).collect();
    let twins: Vec<(&MeshPart, [Vec3; 2])> = parts
        .iter()
        .filter(|m| slat_ids.contains(m.name.as_str()))
        .map(|m| (*m, bounds(m)))
        .collect();
    let r = 4e-3;
    let (mut judged, mut worst, mut at) = (0, f64::NEG_INFINITY, String::new());
    for id in fab.bolt_stacks.keys() {
        let bolt = parts
            .iter()
            .find(|m| m.name == format!("R-B-{id}"))
            .unwrap_or_else(|| panic!("no bolt at {id}"));
        // The shank: from its first to its last circle of the thread's radius.
        let shank: Vec<&crate::assembly::Circle> = bolt
            .circles
            .iter()
            .filter(|c| (c.radius_m - r).abs() < 1e-9)
            .collect();
        let d = Vec3::from(shank[0].axis);
        let o = Vec3::from(shank[0].centre);
        let us: Vec<f64> = shank
            .iter()
            .map(|c| (Vec3::from(c.centre) - o).dot(&d))
            .collect();
        let (u0, u1) = us
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &u| {
                (a.min(u), b.max(u))
            });
        let samples: Vec<Vec3> = (0..=((u1 - u0) / 5e-4).ceil() as usize)
            .map(|k| o + d * (u0 + (u1 - u0).min(k as f64 * 5e-4)))
            .collect();
        let (lo, hi) = samples.iter().fold(
            (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
            |(a, b), q| (a.inf(q), b.sup(q)),
        );
        for (m, b) in &twins {
            if (0..3).any(|k| b[0][k] > hi[k] + r || b[1][k] < lo[k] - r) {
                continue;
            }
            for v in surface_triangles(m) {
                let near = (0..3).all(|k| {
                    v.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min) < hi[k] + r
                        && v.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max) > lo[k] - r
                });
                if !near {
                    continue;
                }
                for q in &samples {
                    let depth = r - to_triangle(*q, v);
                    if depth > worst {
                        worst = depth;
                        at = format!("{id} into {}", m.name);
                    }
                }
            }
        }
        judged += 1;
    }
    assert_eq!(
        judged,
        (fab.node_count + fab.mid_count) as usize,
        "bolts judged"
    );
    eprintln!("{judged} bolts: deepest {:.3} mm ({at})", worst * 1e3);
    assert!(worst < 1.2e-4, "a shank {:.3} mm deep: {at}", worst * 1e3);
    // The G slats are drilled where their mid-grid bolts run: the bores of their solids (Ø9)
    // are centred on the axis of the nearest bolt as the model places it. (The edge
    // lamellas' holes are wider, for bolts that lean through them.)
    let bores: Vec<Vec3> = parts
        .iter()
        .filter(|m| m.name.starts_with("R-G-"))
        .flat_map(|m| &m.circles)
        .filter(|c| (c.radius_m - 4.5e-3).abs() < 1e-9)
        .map(|c| Vec3::from(c.centre))
        .collect();
    let (mut holed, mut most) = (0, 0.0_f64);
    for id in &fab.mid_points {
        let bolt = parts
            .iter()
            .find(|m| m.name == format!("R-B-{id}"))
            .unwrap_or_else(|| panic!("no bolt at {id}"));
        let c = bolt.circles[0];
        let (o, d) = (Vec3::from(c.centre), Vec3::from(c.axis));
        let off = |q: &Vec3| (q - o - d * (q - o).dot(&d)).norm();
        // A bore's two rims: its centre halfway, on the slat's mid-surface (the bore runs
        // square to the slat, the bolt along the A lamella's section line, a degree or two
        // apart).
        let rims: Vec<&Vec3> = bores.iter().filter(|q| off(q) < 5e-3).collect();
        if !rims.is_empty() {
            assert_eq!(rims.len(), 2, "one bore at {id}");
            holed += 1;
            most = most.max(off(&((rims[0] + rims[1]) / 2.0)));
        }
    }
    let on_g: std::collections::BTreeSet<&str> = set
        .slats
        .iter()
        .filter(|s| s.role.role == lamella_core::Role::G && !s.role.edge)
        .flat_map(|s| s.features.iter().map(|f| f.node.as_str()))
        .filter(|n| fab.mid_points.contains(*n))
        .collect();
    assert_eq!(holed, on_g.len(), "mid-grid bolts with a bore");
    assert!(holed > 150, "{holed} mid-grid bolts through G slats");
    eprintln!("mid-grid bolts up to {:.4} mm off their bores", most * 1e3);
    assert!(most < 0.01e-3, "a bore {:.3} mm off its bolt", most * 1e3);
}

/// No level spacer reaches into a lying slat: no corner of any spacer's solid lies inside a G
/// or edge slat's closed mesh (ray parity along a skew direction). The review found G slat
/// edges up to 8.9 mm into the 80 mm spacers, which were turned any way about the bolt.
#[test]
fn level_spacers_clear_the_lying_slats() {
    let (t, set, fab) = super::tests::built("bamboo-roof");
    let groups = assembly(&t, &set, &fab);
    let parts: Vec<&MeshPart> = groups.iter().flat_map(|g| &g.parts).collect();
    let lying: Vec<(&MeshPart, [Vec3; 2])> = parts
        .iter()
        .filter(|m| m.name.starts_with("R-G-") || m.name.starts_with("R-E-"))
        .map(|m| (*m, bounds(m)))
        .collect();
    let ray = Vec3::new(0.5773, 0.6132, 0.5392).normalize();
    let (mut spacers, mut inside) = (0, Vec::new());
    for sp in parts.iter().filter(|m| m.name == "R-SPC") {
        spacers += 1;
        // The spacer's points brought onto its mid-plane (the lying slats share its layer,
        // their faces on its faces), a hair towards its middle.
        let pts: Vec<Vec3> = sp.positions.iter().map(|q| Vec3::from(*q)).collect();
        let c = pts.iter().sum::<Vec3>() / pts.len() as f64;
        let at = sp.extras["at"].as_str().expect("node");
        let n = set
            .strips
            .iter()
            .flat_map(|s| &s.line.nodes)
            .find(|p| p.id == at)
            .expect("node point")
            .normal
            .normalize();
        let probes: Vec<Vec3> = pts
            .iter()
            .map(|q| c + ((q - c) - n * (q - c).dot(&n)) * 0.999)
            .collect();
        for q in probes {
            for (m, b) in &lying {
                if (0..3).any(|k| q[k] < b[0][k] - 1e-3 || q[k] > b[1][k] + 1e-3) {
                    continue;
                }
                let p = |i: u32| Vec3::from(m.positions[i as usize]);
                let hits = m
                    .indices
                    .chunks(3)
                    .filter_map(|c| crossing(q, ray, [p(c[0]), p(c[1]), p(c[2])]))
                    .filter(|&u| u > 0.0)
                    .count();
                if hits % 2 == 1 {
                    inside.push(format!("{} into {}", sp.extras["at"], m.name));
                }
            }
        }
    }
    assert_eq!(spacers, 92, "spacers judged");
    inside.dedup();
    assert!(
        inside.is_empty(),
        "{} spacer corners in lying slats: {inside:?}",
        inside.len()
    );
}

/// Where a bolt's head or nut bears on a lying slat, the schedule's tilt of that face
/// (`BoltRow::tilt_deg`, from the strips' frames) is the angle between the bolt's axis and
/// the axis of the slat's bore as the swept solid has it (square to the slat), within 0.2°;
/// and a face has a taper washer exactly where it is more than 3° off square. The top edge
/// bands lie on the web, square to the bolts (they stood square to their plan-edge planes,
/// 9.5–16° off the bolts and rolled into the A edges under them); the bottom ring, which
/// laid on the web would bow past the strips' bound, stands square to its plane, and a
/// warning says so.
#[test]
fn bolt_end_tilts_match_the_model_and_top_edge_bands_lie_square() {
    let (t, set, fab) = super::tests::built("bamboo-roof");
    let groups = assembly(&t, &set, &fab);
    let parts: Vec<&MeshPart> = groups.iter().flat_map(|g| &g.parts).collect();
    let (mut judged, mut tapered, mut steepest) = (0, 0, 0.0_f64);
    for row in &fab.bolts {
        let bolt = parts
            .iter()
            .find(|m| m.name == row.bolt)
            .unwrap_or_else(|| panic!("no {}", row.bolt));
        let c = bolt.circles[0];
        let (o, d) = (Vec3::from(c.centre), Vec3::from(c.axis));
        for (end, layer) in [(0, row.clamps.first()), (1, row.clamps.last())] {
            let Some(layer) = layer else { continue };
            let Some(slat) = parts.iter().find(|m| {
                &m.name == layer && (m.name.starts_with("R-G-") || m.name.starts_with("R-E-"))
            }) else {
                continue;
            };
            let off = |q: Vec3| (q - o - d * (q - o).dot(&d)).norm();
            let bore = slat
                .circles
                .iter()
                .filter(|b| off(Vec3::from(b.centre)) < 8e-3)
                .min_by(|a, b| off(Vec3::from(a.centre)).total_cmp(&off(Vec3::from(b.centre))))
                .unwrap_or_else(|| panic!("{}: no bore in {layer}", row.bolt));
            let angle = Vec3::from(bore.axis)
                .dot(&d)
                .abs()
                .min(1.0)
                .acos()
                .to_degrees();
            assert!(
                (angle - row.tilt_deg[end]).abs() < 0.2,
                "{} on {layer}: {angle:.2}° in the model, {:.2}° in the schedule",
                row.bolt,
                row.tilt_deg[end]
            );
            assert_eq!(
                row.tapers[end].is_some(),
                angle > crate::fabricate::bolt_rows::SQUARE_DEG,
                "{} on {layer} at {angle:.1}°: {:?}",
                row.bolt,
                row.tapers[end]
            );
            tapered += usize::from(row.tapers[end].is_some());
            steepest = steepest.max(angle);
            judged += 1;
        }
    }
    eprintln!("{judged} bolt ends on lying slats, {tapered} tapered, steepest {steepest:.1}°");
    assert!(judged > 150, "{judged} bolt ends judged");
    assert!(
        tapered == 0 && steepest < crate::fabricate::bolt_rows::SQUARE_DEG,
        "{tapered} tapered, {steepest}°"
    );
    let model = |id: &str| set.strips.iter().find(|s| s.id == id).map(|s| s.model);
    use lamella_core::strips::StripModel::{Developable, Twisted};
    assert_eq!(model("R-E-001"), Some(Developable));
    assert_eq!(
        (model("R-E-002"), model("R-E-003")),
        (Some(Twisted), Some(Twisted))
    );
    let note = fab
        .warnings
        .iter()
        .filter(|w| w.contains("R-E-001 stands square"));
    assert_eq!(note.count(), 1, "{:?}", fab.warnings);
}
