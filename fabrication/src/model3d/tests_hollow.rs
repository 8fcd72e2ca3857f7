//! The hollow mullions in 3D against their section and their node holes, measured on the
//! model's own triangles and circles.

use super::tests::{drilled_volume, mesh_volume, mullion_hole, mullion_line};
use super::*;
use lamella_core::Vec3;

/// Every mullion piece of the facade is a tube: its triangles (the glTF mesh, undrilled)
/// enclose the walls' area times the piece's length (60 × 50 × 4: 816 mm²), within 5e-4
/// (the sweep's chords; where sections next to a hole's straight piece are dropped, longer).
/// At each node hole the B-rep has four circles on one axis, at the faces of both walls
/// (±25 and ±21 mm across the profile from the mid-plane point where the bolt crosses it):
/// the Ø25.5 crush-sleeve bore in the outer wall (the glass side), the Ø20 bolt hole in the
/// inner one. One crush sleeve stands in each, from the inner wall's inside to the outer face.
#[test]
fn hollow_mullions_are_tubes_drilled_wall_by_wall() {
    let (t, set, fab) = super::tests::built("steel-glass-facade");
    let groups = assembly(&t, &set, &fab);
    let meshes: std::collections::BTreeMap<&str, &MeshPart> = groups
        .iter()
        .flat_map(|g| &g.parts)
        .map(|m| (m.name.as_str(), m))
        .collect();
    let sec = &t.sections[&t.lamellas.g.section];
    let wall = sec.wall_mm.expect("hollow");
    let (w, d) = (sec.width_mm, sec.thickness_mm);
    let area_mm2 = w * d - (w - 2.0 * wall) * (d - 2.0 * wall);
    assert!((area_mm2 - 816.0).abs() < 1e-9);
    let outer = mullion::outer_sign(&t);
    // The bolt's hole (Ø20) in the inner wall, the sleeve's bore (Ø25.5) in the outer.
    let r_hole = 0.5 * t.lamellas.g.node_hole_diameter_mm.expect("mullion hole");
    let sleeve = t.lamellas.g.crush_sleeve.as_ref().expect("crush sleeve");
    // The system's stand-proud, as the system file states it.
    let sleeve_proud_mm = 1.0;
    assert_eq!(sleeve.proud_mm, sleeve_proud_mm);
    let r_bore = 0.5 * (sleeve.outer_diameter_mm + crate::fixings::SLEEVE_BORE_PLAY_MM);
    assert_eq!((r_hole, r_bore), (10.0, 12.75));
    let (mut pieces, mut holes, mut worst_vol) = (0, 0, 0.0f64);
    for p in fab.parts.iter().filter(|p| p.kind == PartKind::Mullion) {
        let m = meshes[p.id.as_str()];
        let nominal = area_mm2 * p.length_mm * 1e-9 - drilled_volume(m);
        let rel = (mesh_volume(m) - nominal).abs() / nominal;
        worst_vol = worst_vol.max(rel);
        assert!(rel < 5e-4, "{}: volume off by {rel:e}", p.id);
        let (slat, strip, table) = mullion_line(&set, p);
        for h in p
            .holes
            .iter()
            .filter(|h| h.feature != crate::fixings::PRESS_SCREW_TAPPED)
        {
            let (c, f) = mullion_hole(strip, &table, slat, p, h);
            // The circles on this hole's axis, by their place across the profile (mm).
            let mut at: Vec<(f64, f64)> = m
                .circles
                .iter()
                .filter_map(|ci| {
                    let v = Vec3::from(ci.centre) - c;
                    let e = v.dot(&f.across);
                    ((v - f.across * e).norm() < 1e-6).then_some((e * 1e3, ci.radius_m * 1e3))
                })
                .collect();
            at.sort_by(|a, b| a.0.total_cmp(&b.0));
            let want: Vec<(f64, f64)> = [-0.5 * d, wall - 0.5 * d, 0.5 * d - wall, 0.5 * d]
                .iter()
                .map(|&e| (e, if e * outer > 0.0 { r_bore } else { r_hole }))
                .collect();
            assert_eq!(at.len(), 4, "{} {}: circles {at:?}", p.id, h.feature);
            for (a, b) in at.iter().zip(&want) {
                assert!(
                    (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-9,
                    "{} {}: circles {at:?}, want {want:?}",
                    p.id,
                    h.feature
                );
            }
            // Its crush sleeve: the tube's circles span the inner wall's inside to its
            // stand-proud past the outer face, on the same axis.
            let sleeve = meshes[format!("F-B-{}-CS", h.feature).as_str()];
            let mut span: Vec<f64> = sleeve
                .circles
                .iter()
                .map(|ci| (Vec3::from(ci.centre) - c).dot(&f.across) * 1e3)
                .collect();
            span.sort_by(f64::total_cmp);
            let proud = sleeve_proud_mm;
            let (lo, hi) = if outer > 0.0 {
                (wall - 0.5 * d, 0.5 * d + proud)
            } else {
                (-0.5 * d - proud, 0.5 * d - wall)
            };
            assert!(
                (span[0] - lo).abs() < 1e-6 && (span[span.len() - 1] - hi).abs() < 1e-6,
                "{}: sleeve spans {span:?}, want {lo}..{hi}",
                h.feature
            );
            holes += 1;
        }
        pieces += 1;
    }
    assert_eq!(holes, 200, "node holes in the mullions");
    assert!(pieces > 50, "{pieces} mullion pieces");
    eprintln!("{pieces} mullion pieces, {holes} node holes, worst volume {worst_vol:e}");
}
