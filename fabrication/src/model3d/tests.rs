//! Tests of the 3D model against geometry: volumes, end cuts, bolts.

use super::*;
use crate::assembly::Face;
use lamella_core::Vec3;

/// A built-in scenario's template, its strips and slats, and its parts.
pub(super) fn built(
    name: &str,
) -> (
    crate::template::Template,
    crate::pipeline::StripSet,
    crate::fabricate::Fabrication,
) {
    let t = crate::scenario::load_template(name).expect("template");
    let web = crate::pipeline::strip_web(&t).expect("web");
    let set =
        crate::pipeline::strips_and_slats(&web, Some(&t), &Default::default()).expect("strips");
    let fab = crate::fabricate::fabricate(&t, &set).expect("parts");
    (t, set, fab)
}

/// The G slat and strip a mullion piece (`<strip>-mNN`) is cut from, and the slat's arc
/// length table.
pub(super) fn mullion_line<'a>(
    set: &'a crate::pipeline::StripSet,
    p: &Part,
) -> (&'a Slat, &'a Strip, crate::assembly::sweep::ArcTable) {
    let strip_id = p.id.rsplit_once("-m").expect("piece").0;
    let slat = set
        .slats
        .iter()
        .find(|s| s.strip == strip_id)
        .expect("slat");
    let strip = set.strips.iter().find(|s| s.id == strip_id).expect("strip");
    let table = arc_table(strip, slat);
    (slat, strip, table)
}

/// Where hole `h` of mullion piece `p` (on `slat` of `strip`, `table` its arc lengths) sits
/// on the mullion's mid-plane in 3D, with the strip's frame there.
pub(super) fn mullion_hole(
    strip: &Strip,
    table: &crate::assembly::sweep::ArcTable,
    slat: &Slat,
    p: &Part,
    h: &crate::parts::Hole,
) -> (Vec3, lamella_core::strips::SideFrame) {
    hole_centre(
        strip,
        table,
        (h.x_mm - p.datum_x_mm) * 1e-3,
        (h.y_mm - 0.5 * p.width_mm) * 1e-3,
        slat.offset_mm * 1e-3,
    )
    .expect("frame")
}

/// Signed volume (m³) of a closed triangle mesh, about its first vertex (so the digits of
/// positions far from the origin are not lost).
pub(super) fn mesh_volume(m: &MeshPart) -> f64 {
    let o = Vec3::from(m.positions[0]);
    let p = |i: u32| Vec3::from(m.positions[i as usize]) - o;
    m.indices
        .chunks(3)
        .map(|t| p(t[0]).dot(&p(t[1]).cross(&p(t[2]))) / 6.0)
        .sum()
}

/// What the drilled mesh `m` lacks of its undrilled solid (m³): each bore of its B-rep, a
/// polygon of `RIM_SEGMENTS` sides of the bore's radius, as deep as its rims are apart.
pub(super) fn drilled_volume(m: &MeshPart) -> f64 {
    let n = crate::assembly::sweep::RIM_SEGMENTS as f64;
    m.faces
        .iter()
        .filter_map(|f| match f {
            crate::assembly::Face::Bore { rims } => {
                let (a, b) = (m.circles[rims[0]], m.circles[rims[1]]);
                let depth = (Vec3::from(b.centre) - Vec3::from(a.centre)).norm();
                let r = a.radius_m;
                Some(0.5 * n * r * r * (std::f64::consts::TAU / n).sin() * depth)
            }
            _ => None,
        })
        .sum()
}

/// The ends of the slats cut along a crop plane run parallel to it in 3D: the line across
/// the end face at mid-thickness keeps one distance to the plane (the end node's own
/// distance, within the 0.6 m reach of the end-cut rule, plus the slat's overhang beyond
/// it), so the solid's ends follow the blank's end cuts in angle and sign. (A saw cut square to the board cannot be flush across the thickness
/// where the plane meets the slat obliquely.) A square or mirrored end would tilt by
/// `w·tan α` (> 2 mm at the 3° the test requires).
#[test]
fn slat_ends_run_parallel_to_their_crop_planes() {
    let (t, set, fab) = built("bamboo-roof");
    // The crop planes, and the mitres where two edge lamellas meet at a corner.
    let mut planes = crate::slats::crop_planes(set.web.crop());
    planes.extend(set.end_planes.values().flatten().cloned());
    let (mut checked, mut steep, mut worst) = (0, 0, 0.0f64);
    for m in assembly(&t, &set, &fab).iter().flat_map(|g| &g.parts) {
        let Some(p) = fab
            .parts
            .iter()
            .find(|p| p.id == m.name && p.kind == PartKind::Slat)
        else {
            continue;
        };
        let slat = set.slats.iter().find(|s| s.id == p.source).expect("slat");
        // End caps: the four-cornered faces without holes; corners ordered [λ0, −h],
        // [λ1, −h], [λ1, h], [λ0, h] as the sweep writes them.
        let caps: Vec<[Vec3; 4]> = m
            .faces
            .iter()
            .filter_map(|f| match f {
                Face::Polygon { outer, holes } if outer.len() == 4 && holes.is_empty() => {
                    let c = |k: usize| Vec3::from(m.positions[outer[k] as usize]);
                    Some([c(0), c(1), c(2), c(3)])
                }
                _ => None,
            })
            .collect();
        for (k, cut) in slat.end_cuts.iter().enumerate() {
            // Pieces of a split slat keep the slat's cut only at the slat's own ends.
            if p.end_cuts_deg[k] != cut.angle_deg || cut.angle_deg == 0.0 {
                continue;
            }
            // The cap nearest the plane, and how much its mid-thickness line tilts.
            let (near, tilt) = planes
                .iter()
                .filter(|pl| pl.label == cut.along)
                .flat_map(|pl| {
                    let (o, n) = (Vec3::from(pl.point), Vec3::from(pl.normal).normalize());
                    caps.iter().map(move |c| {
                        let dist = |x: Vec3| (x - o).dot(&n);
                        let (a, b) = ((c[0] + c[3]) * 0.5, (c[1] + c[2]) * 0.5);
                        (dist(a).abs().min(dist(b).abs()), (dist(a) - dist(b)).abs())
                    })
                })
                .fold((f64::INFINITY, 0.0), |x, y| if y.0 < x.0 { y } else { x });
            assert!(
                near < 0.6,
                "{} {}: no end face near its plane ({:.3} m)",
                p.id,
                cut.end,
                near
            );
            assert!(
                tilt < 1e-3,
                "{} {}: end tilts {:.2} mm against its plane",
                p.id,
                cut.end,
                tilt * 1e3
            );
            worst = worst.max(tilt);
            checked += 1;
            steep += (cut.angle_deg.abs() > 3.0) as usize;
        }
    }
    eprintln!(
        "{checked} cut ends parallel to their planes, worst tilt {:.3} mm",
        worst * 1e3
    );
    assert!(
        checked > 20 && steep > 5,
        "{checked} ends checked, {steep} steeper than 3°"
    );
}

/// Every mid-grid bolt of the roof runs through the G slat and the whole height of the
/// one A lamella it joins: along the node axis its shank covers the lamella's width range
/// at that point (on the bottom or the top level) and both faces of the G slat, and starts
/// at one of them, under the head's washer (1 mm allowed for the A strip's axis against the
/// G line's normal).
#[test]
fn mid_grid_bolts_run_through_their_lamella() {
    let (t, set, fab) = built("bamboo-roof");
    let groups = assembly(&t, &set, &fab);
    let bolt = t.hardware.mid_bolt.as_ref().expect("mid bolt");
    let g_half = 0.5 * t.sections[&t.lamellas.g.section].thickness_mm * 1e-3;
    let mut checked = 0;
    for id in &fab.mid_points {
        let m = groups
            .iter()
            .flat_map(|g| &g.parts)
            .find(|m| m.name == format!("R-B-{id}"))
            .expect("a bolt at every mid-grid point");
        // The shank: the circles of the bolt's own radius (head, washers and nut are wider),
        // from under the head washer to the tip.
        let shank: Vec<Vec3> = m
            .circles
            .iter()
            .filter(|c| (c.radius_m - 0.5 * bolt.diameter_mm() * 1e-3).abs() < 1e-9)
            .map(|c| Vec3::from(c.centre))
            .collect();
        assert!(shank.len() >= 2, "bolt at {id} has no shank");
        // The A strip through the point, and where its lamella spans along the axis.
        let (strip, f) = set
            .slats
            .iter()
            .filter(|s| s.role.is_a())
            .find_map(|s| {
                let f = s.features.iter().find(|f| f.node == *id)?;
                Some((set.strips.iter().find(|x| x.id == s.strip)?, f))
            })
            .expect("an A lamella through the point");
        let frame = strip.side_frame(f.t).expect("frame");
        let axis = frame.width_dir;
        let along: Vec<f64> = shank.iter().map(|c| (c - frame.point).dot(&axis)).collect();
        let lo = along.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = along.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lam = strip.spec.boundary_offsets_m();
        for need in [lam[0], lam[1], g_half, -g_half] {
            assert!(
                need >= lo - 1e-3 && need <= hi + 1e-3,
                "bolt at {id} spans {:.1}..{:.1} mm, misses {:.1} mm",
                lo * 1e3,
                hi * 1e3,
                need * 1e3
            );
        }
        // Its head washer bears on the G slat's far face (within the 1 mm above).
        let near_face = [lo, hi]
            .map(|e| (e.abs() - g_half).abs())
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!(
            near_face < 1e-3,
            "bolt at {id}: shank ends {:.1}, {:.1} mm",
            lo * 1e3,
            hi * 1e3
        );
        checked += 1;
    }
    assert!(checked > 100, "{checked} mid-grid bolts");
}

/// Every slat and beam strip mesh encloses its flat blank's length × width × thickness less
/// its holes (each drawn as a polygon of `RIM_SEGMENTS` sides through the thickness) within
/// 0.1 %: the glTF mesh is drilled as the flat part is, and the sweep neither folds near
/// holes nor loses volume on warped facets. (Undrilled, the roof's G slats were 0.2–0.3 %
/// over.)
#[test]
fn slat_meshes_hold_the_blank_volume() {
    for name in ["bamboo-roof", "steel-glass-facade"] {
        let t = crate::scenario::load_template(name).expect("template");
        let web = crate::pipeline::strip_web(&t).expect("web");
        let set =
            crate::pipeline::strips_and_slats(&web, Some(&t), &Default::default()).expect("strips");
        let fab = crate::fabricate::fabricate(&t, &set).expect("parts");
        let mut checked = 0;
        for m in assembly(&t, &set, &fab).iter().flat_map(|g| &g.parts) {
            let Some(p) = fab.parts.iter().find(|p| p.id == m.name) else {
                continue;
            };
            if !matches!(p.kind, PartKind::Slat | PartKind::BeamStrip) {
                continue;
            }
            let n = crate::assembly::sweep::RIM_SEGMENTS as f64;
            let polygon = |d: f64| 0.5 * n * (0.5 * d).powi(2) * (std::f64::consts::TAU / n).sin();
            let drilled: f64 = p.holes.iter().map(|h| polygon(h.diameter_mm)).sum();
            let blank = (p.length_mm * p.width_mm - drilled) * p.thickness_mm * 1e-9;
            let rel = mesh_volume(m) / blank - 1.0;
            assert!(rel.abs() < 1e-3, "{name} {}: volume off by {rel:+.5}", p.id);
            checked += 1;
        }
        assert!(checked > 50, "{name}: only {checked} slats checked");
    }
}

/// The facade's glass in 3D is the panel the glazier makes and leaves the nodes free: every
/// plate encloses its DXF outline's area × the glass thickness within 0.3 % (the panels are
/// twisted as well as bent, and the ruled model between the mullions is not developable: the
/// flat sheet keeps the mullion sides' lengths and takes the rest in the least-squares sense,
/// so the bent area falls short of it by ~0.1 % typically and 0.22 % on the acute, clipped
/// panels), every point of
/// it (vertices and edge midpoints) stays at least the washer radius + 5 mm less 1 mm off the node
/// axes at its corners (the web normal through the lifted node), and plates of panels that
/// share a web edge stay at least 20 mm apart (twice the 16 mm clearance, less the bend).
#[test]
fn glass_plates_are_their_cut_outlines_clear_of_the_nodes() {
    let (t, set, fab) = built("steel-glass-facade");
    // Off the node bolts' axes by the washer's radius and its clearance (corners cut back),
    // less 1 mm for the axis's lean over the glass's thickness and the mesh's chords.
    let keep = crate::fabricate::joint::glass_keep_mm(&t) * 1e-3;
    assert!(keep > 0.019, "keep {keep}");
    let bolt_axes: std::collections::HashMap<&str, (Vec3, Vec3)> = fab
        .joint
        .iter()
        .flat_map(|jr| &jr.joints)
        .map(|j| (j.node.as_str(), (j.position, j.axis)))
        .collect();
    let groups = assembly(&t, &set, &fab);
    let plates: std::collections::HashMap<&str, &MeshPart> = groups
        .iter()
        .flat_map(|g| &g.parts)
        .filter(|m| m.finish == Finish::Glass)
        .map(|m| (m.name.as_str(), m))
        .collect();
    // The plate's points: vertices and the midpoints of its triangles' edges.
    let points = |m: &MeshPart| -> Vec<Vec3> {
        let p = |i: u32| Vec3::from(m.positions[i as usize]);
        let mut out: Vec<Vec3> = m.positions.iter().map(|&q| Vec3::from(q)).collect();
        for t in m.indices.chunks(3) {
            for k in 0..3 {
                out.push((p(t[k]) + p(t[(k + 1) % 3])) * 0.5);
            }
        }
        out
    };
    let (mut judged, mut axes, mut worst_axis) = (0, 0, f64::INFINITY);
    let (mut worst_volume, mut worst_strain): (f64, f64) = (0.0, 0.0);
    for info in &fab.panels {
        let part = fab.parts.iter().find(|p| p.id == info.id).expect("part");
        let m = plates.get(info.id.as_str()).expect("plate");
        let area = crate::parts::polygon_area(&part.outline) * 1e-6;
        let rel = mesh_volume(m).abs() / (area * part.thickness_mm * 1e-3) - 1.0;
        assert!(rel.abs() < 3e-3, "{}: volume off by {rel:+.5}", info.id);
        assert!(
            info.in_plane_strain < 2e-3,
            "{}: strain {}",
            info.id,
            info.in_plane_strain
        );
        worst_strain = worst_strain.max(info.in_plane_strain);
        worst_volume = worst_volume.max(rel.abs());
        judged += 1;
        let pts = points(m);
        for id in &info.corners {
            // The node bolt's own axis (its hinge axis, leaning off the web normal).
            let (c, n) = bolt_axes[id.as_str()];
            let n = n.normalize();
            let d = pts
                .iter()
                .map(|q| ((q - c) - n * (q - c).dot(&n)).norm())
                .fold(f64::INFINITY, f64::min);
            worst_axis = worst_axis.min(d);
            assert!(
                d > keep - 1e-3,
                "{}: {:.1} mm from the axis at node {id}",
                info.id,
                d * 1e3
            );
            axes += 1;
        }
    }
    assert!(
        judged > 100 && axes == 4 * judged,
        "{judged} plates, {axes} axes"
    );
    // Neighbours: panels sharing two corner nodes.
    let mut pairs = 0;
    let mut worst_gap = f64::INFINITY;
    for (k, a) in fab.panels.iter().enumerate() {
        for b in &fab.panels[k + 1..] {
            let shared = a.corners.iter().filter(|c| b.corners.contains(c)).count();
            if shared < 2 {
                continue;
            }
            let (pa, pb) = (points(plates[a.id.as_str()]), points(plates[b.id.as_str()]));
            let gap = pa
                .iter()
                .flat_map(|p| pb.iter().map(move |q| (p - q).norm()))
                .fold(f64::INFINITY, f64::min);
            worst_gap = worst_gap.min(gap);
            assert!(
                gap > 0.020,
                "{} and {}: {:.1} mm apart",
                a.id,
                b.id,
                gap * 1e3
            );
            pairs += 1;
        }
    }
    assert!(pairs > 100, "{pairs} neighbouring pairs");
    eprintln!(
        "{judged} plates (volume within {:.3} %, flat sheets strained up to {worst_strain:.1e}), \
         {axes} node axes (nearest {:.1} mm), {pairs} neighbours (nearest {:.1} mm)",
        worst_volume * 100.0,
        worst_axis * 1e3,
        worst_gap * 1e3
    );
}

/// Every mullion hole at a node sits where that node's bolt crosses the mullion: its centre
/// on the mullion's mid-plane in the assembly (from the hole's place along and across the
/// bar) lies within 0.05 mm of the hinge axis through the node, at all 200 nodes. (At the
/// web node's own place they were up to 5 mm off: the mullion lies ~130 mm off the web and
/// the axis leans up to ~2.3° from the web normal.)
#[test]
fn mullion_holes_lie_on_the_node_bolt_axes() {
    let (_, set, fab) = built("steel-glass-facade");
    let joints = &fab.joint.as_ref().expect("joint").joints;
    let (mut judged, mut worst) = (0, 0.0f64);
    for p in fab.parts.iter().filter(|p| p.kind == PartKind::Mullion) {
        let (slat, strip, table) = mullion_line(&set, p);
        for h in p.holes.iter().filter(|h| h.diameter_mm > 10.0) {
            let j = joints.iter().find(|j| j.node == h.feature).expect("joint");
            let (c, _) = mullion_hole(strip, &table, slat, p, h);
            let v = c - j.position;
            let off = (v - j.axis * v.dot(&j.axis)).norm();
            worst = worst.max(off);
            assert!(
                off < 5e-5,
                "{} {}: {:.3} mm off the axis",
                p.id,
                h.feature,
                off * 1e3
            );
            judged += 1;
        }
    }
    assert_eq!(judged, 200, "mullion node holes");
    eprintln!(
        "{judged} mullion holes, worst {:.4} mm off their axes",
        worst * 1e3
    );
}

/// The glass lies on its gaskets on the mullions all along them, not only at the nodes (a flat
/// plate on the node chords floated up to 58 mm over the bowed mullions mid-span and ran into
/// the press strips): every glass vertex over a mullion (within its half-width across) is
/// between the gasket thickness and gasket + glass thickness above the mullion's outer face
/// (1 mm slack: the glass leans up to ~1.5° on the gasket across the mullion's width), with
/// the outer face taken from the mullion slat's own offset and section.
#[test]
fn glass_lies_on_its_gaskets_along_the_mullions() {
    let (t, set, fab) = built("steel-glass-facade");
    let groups = assembly(&t, &set, &fab);
    let mullion = t
        .sections
        .get(&t.lamellas.g.section)
        .expect("mullion section");
    let panels = t.panels.as_ref().expect("panels");
    let gasket = t.gasket_mm();
    // Dense samples of a G strip's frame, 10 mm apart: (point, tangent, outward normal,
    // the mullion axis's height along it), metres.
    let samples = |s: &lamella_core::strips::Strip| -> Vec<(Vec3, Vec3, Vec3, f64)> {
        let slat = set
            .slats
            .iter()
            .find(|l| l.strip == s.id)
            .expect("mullion slat");
        let (a, b) = s.curve.spline.domain();
        let n = ((b - a) / 0.01).ceil() as usize;
        (0..=n)
            .map(|q| {
                let u = a + (b - a) * q as f64 / n as f64;
                let f = s.side_frame(u.clamp(a + 1e-9, b - 1e-9)).expect("frame");
                let k = s.curve.node_params.partition_point(|&p| p <= u);
                let up = s.line.nodes[k.clamp(1, s.line.nodes.len()) - 1].normal;
                let sign = if f.across.dot(&up) >= 0.0 { 1.0 } else { -1.0 };
                (f.point, f.t, f.across * sign, slat.offset_mm * 1e-3 * sign)
            })
            .collect()
    };
    let plates: std::collections::HashMap<&str, &MeshPart> = groups
        .iter()
        .flat_map(|g| &g.parts)
        .filter(|m| m.finish == Finish::Glass)
        .map(|m| (m.name.as_str(), m))
        .collect();
    let (mut over, mut panels_seen, mut low, mut high) = (0usize, 0usize, f64::INFINITY, 0.0f64);
    let mut steepest = 0.0f64;
    for info in &fab.panels {
        let m = plates[info.id.as_str()];
        // The panel's two mullions: the G strips through two of its corners.
        let near: Vec<(Vec3, Vec3, Vec3, f64)> = set
            .strips
            .iter()
            .filter(|s| s.line.role == lamella_core::Role::G)
            .filter(|s| {
                let on = |c: &String| s.line.nodes.iter().any(|p| &p.id == c);
                info.corners.iter().filter(|c| on(c)).count() == 2
            })
            .flat_map(samples)
            .collect();
        // How steeply the glass meets its mullions' faces: the bent panel's normal along its
        // two sides (from the grid, independent of the plate's mesh) against the mullion's.
        let (g, cols) = (&info.grid_m, info.grid_cols);
        let rows = g.len() / cols;
        let mut tilt = 0.0f64;
        for (j, jn) in [(0, 1), (cols - 1, cols - 2)] {
            for k in 0..rows {
                let p = g[k * cols + j];
                let (lo, hi) = (k.saturating_sub(1), (k + 1).min(rows - 1));
                let n = (g[hi * cols + j] - g[lo * cols + j])
                    .cross(&(g[k * cols + jn] - p))
                    .normalize();
                let up = near
                    .iter()
                    .min_by(|x, y| (x.0 - p).norm().total_cmp(&(y.0 - p).norm()))
                    .expect("a mullion sample")
                    .2;
                tilt = tilt.max(n.dot(&up).abs().min(1.0).acos());
            }
        }
        steepest = steepest.max(tilt);
        // The schedule's figure, from the spans' own frames, is the same slant.
        assert!(
            (info.seat_angle_deg - tilt.to_degrees()).abs() < 0.05,
            "{}: seat angle {:.3}°, measured {:.3}°",
            info.id,
            info.seat_angle_deg,
            tilt.to_degrees()
        );
        let mut here = 0;
        for q in &m.positions {
            let v = Vec3::from(*q);
            let Some((p, tan, up, axis)) = near.iter().min_by(|x, y| {
                (x.0 - v)
                    .norm_squared()
                    .total_cmp(&(y.0 - v).norm_squared())
            }) else {
                continue;
            };
            let d = v - p;
            let height = d.dot(up);
            let across = (d - tan * d.dot(tan) - up * height).norm();
            if across * 1e3 > 0.5 * mullion.width_mm || d.dot(tan).abs() > 0.006 {
                continue;
            }
            let gap = (height - axis) * 1e3 - 0.5 * mullion.thickness_mm;
            low = low.min(gap);
            high = high.max(gap);
            // On the gasket at the mullion's line, and off it across by the panel's tilt
            // (0.3 mm for the chords of the mesh).
            let slack = across * 1e3 * tilt.tan() + 0.3;
            assert!(
                gap > gasket - slack && gap < gasket + panels.thickness_mm + slack,
                "{}: a vertex {gap:.2} mm above the mullion's outer face ({:.1} mm across, \
                 the glass {:.2}° off the face)",
                m.name,
                across * 1e3,
                tilt.to_degrees()
            );
            // Never down on the mullion: at least 2 mm of gasket left where the slant is
            // worst (the skewed panels' corners press it to about 2.5 mm: the glazier's
            // gasket must take that, or the mullion's face be slanted there).
            assert!(gap > 2.0, "{}: gasket at {gap:.2} mm", m.name);
            here += 1;
        }
        over += here;
        panels_seen += usize::from(here > 0);
    }
    assert!(
        panels_seen >= 140 && over > 10_000,
        "{panels_seen} panels, {over} vertices"
    );
    eprintln!(
        "{over} glass vertices over the mullions of {panels_seen} panels, {low:.2}–{high:.2} mm \
         above, the glass up to {:.2}° off the mullions' faces",
        steepest.to_degrees()
    );
}
