//! A glass panel in 3D: its cut outline (the DXF) mapped back onto the two web triangles it
//! was developed from, so the solid in the model is the panel the glazier makes.
//!
//! The development unfolds triangles (0, 3, 1) and (3, 2, 1) of the panel's corners about
//! their shared edge 3–1 (see `panels`): every outline point lies in one of them in the flat
//! frame and goes to the same barycentric place of its 3D triangle. The outline is split on
//! the fold line, each half is a convex polygon on its facet, and the plate is thickened
//! along each facet's normal, mitred on the fold (the offset there lies on both facets'
//! offset planes), so its volume is the outline's area times the thickness.

use crate::assembly::sweep::{orient_outward, push_quad};
use crate::assembly::{Finish, MeshPart};
use crate::panels::PanelInfo;
use crate::parts::Part;
use lamella_core::Vec3;

/// Signed area of the flat triangle (a, b, c), twice over.
fn cross2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The point of 3D triangle `tri` at the barycentric place of `p` in flat triangle `flat`.
fn map_point(p: [f64; 2], flat: [[f64; 2]; 3], tri: [Vec3; 3]) -> Vec3 {
    let whole = cross2(flat[0], flat[1], flat[2]);
    let l1 = cross2(flat[0], p, flat[2]) / whole;
    let l2 = cross2(flat[0], flat[1], p) / whole;
    tri[0] * (1.0 - l1 - l2) + tri[1] * l1 + tri[2] * l2
}

/// The closed plate of panel `info` with cut outline `part.outline` (mm, DXF frame), or
/// `None` when the panel's corners are degenerate.
pub fn glass_mesh(info: &PanelInfo, part: &Part, mut m: MeshPart) -> Option<MeshPart> {
    let f = info.flat_corners_mm;
    let c = info.corners_m;
    // Facet 1 holds corner 0, facet 2 corner 2; both share the fold from corner 3 to 1.
    let (flat1, tri1) = ([f[0], f[3], f[1]], [c[0], c[3], c[1]]);
    let (flat2, tri2) = ([f[3], f[2], f[1]], [c[3], c[2], c[1]]);
    let orient = cross2(flat1[0], flat1[1], flat1[2]).signum();
    let normal = |t: [Vec3; 3]| ((t[1] - t[0]).cross(&(t[2] - t[0])) * orient).try_normalize(1e-15);
    let (n1, n2) = (normal(tri1)?, normal(tri2)?);
    // Which side of the fold line a flat point is on: facet 1's side is corner 0's.
    let side = |p: [f64; 2]| cross2(f[3], f[1], p) * cross2(f[3], f[1], f[0]).signum();
    let outline: Vec<[f64; 2]> = part.outline.iter().map(|v| [v.x_mm, v.y_mm]).collect();
    let n = outline.len();
    if n < 3 {
        return None;
    }
    // The outline with its two crossings of the fold inserted; each point tagged with its
    // facet (0 on the fold itself).
    let mut ring: Vec<([f64; 2], i8)> = Vec::with_capacity(n + 2);
    let tag = |s: f64| {
        if s.abs() < 1e-9 {
            0
        } else if s > 0.0 {
            1
        } else {
            2
        }
    };
    for k in 0..n {
        let (a, b) = (outline[k], outline[(k + 1) % n]);
        let (sa, sb) = (side(a), side(b));
        ring.push((a, tag(sa)));
        if tag(sa) != 0 && tag(sb) != 0 && tag(sa) != tag(sb) {
            let w = sa / (sa - sb);
            ring.push(([a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w], 0));
        }
    }
    let h = 0.5 * part.thickness_mm * 1e-3;
    let mitre = (n1 + n2) * (h / (1.0 + n1.dot(&n2)));
    let place = |p: [f64; 2], facet: i8| -> (Vec3, Vec3) {
        match facet {
            2 => (map_point(p, flat2, tri2), n2 * h),
            1 => (map_point(p, flat1, tri1), n1 * h),
            _ => (map_point(p, flat1, tri1), mitre),
        }
    };
    // Top and bottom: each facet's half of the ring (the fold points belong to both), as a
    // fan of its convex polygon.
    for facet in [1i8, 2] {
        let half: Vec<(Vec3, Vec3)> = ring
            .iter()
            .filter(|(_, t)| *t == facet || *t == 0)
            .map(|&(p, t)| place(p, if t == 0 { 0 } else { facet }))
            .collect();
        if half.len() < 3 {
            continue;
        }
        let nf = if facet == 1 { n1 } else { n2 };
        for s in [-1.0, 1.0] {
            let base = m.positions.len() as u32;
            for (p, off) in &half {
                let q = p + off * s;
                m.positions.push([q.x, q.y, q.z]);
                let nn = nf * s;
                m.normals.push([nn.x as f32, nn.y as f32, nn.z as f32]);
            }
            for k in 1..half.len() as u32 - 1 {
                m.indices.extend_from_slice(&[base, base + k, base + k + 1]);
            }
        }
    }
    // The edges: a quad per ring segment between the bottom and top faces.
    let centre = c.iter().fold(Vec3::zeros(), |acc, p| acc + p) / 4.0;
    for k in 0..ring.len() {
        let (a, ta) = ring[k];
        let (b, tb) = ring[(k + 1) % ring.len()];
        let facet = if ta != 0 { ta } else { tb.max(1) };
        let (pa, oa) = place(a, if ta == 0 { 0 } else { facet });
        let (pb, ob) = place(b, if tb == 0 { 0 } else { facet });
        let out = ((pa + pb) * 0.5 - centre).normalize();
        let base = m.positions.len() as u32;
        for v in [pa - oa, pb - ob, pb + ob, pa + oa] {
            m.positions.push([v.x, v.y, v.z]);
            m.normals.push([out.x as f32, out.y as f32, out.z as f32]);
        }
        push_quad(&mut m, [base, base + 1, base + 2, base + 3]);
    }
    orient_outward(&mut m);
    m.finish = Finish::Glass;
    Some(m)
}
