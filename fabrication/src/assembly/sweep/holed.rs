//! Triangles of drilled faces for the mesh readers (glTF): a planar piece with its holes cut
//! out, and the bores' walls. The B-rep writers read the exact circles from the faces; a
//! mesh has only triangles, so each rim becomes a polygon of [`RIM_SEGMENTS`] sides.

use super::push;
use crate::assembly::{Circle, MeshPart};
use lamella_core::Vec3;

/// Sides of the polygon a hole's rim is drawn as: a 9 mm hole's polygon then lies within
/// 0.15 mm of its circle.
pub const RIM_SEGMENTS: usize = 12;

/// The rim's vertices: `RIM_SEGMENTS` points anticlockwise about the axis from `ref_dir`.
fn rim_points(c: &Circle) -> Vec<Vec3> {
    let (o, ax, r) = (
        Vec3::from(c.centre),
        Vec3::from(c.axis),
        Vec3::from(c.ref_dir),
    );
    let b = ax.cross(&r);
    (0..RIM_SEGMENTS)
        .map(|k| {
            let phi = std::f64::consts::TAU * k as f64 / RIM_SEGMENTS as f64;
            o + (r * phi.cos() + b * phi.sin()) * c.radius_m
        })
        .collect()
}

/// The planar quad `q` (corners in order: two across the piece at its start, two at its end,
/// `[a, b, c, e]` with a–e and b–c along it) with the holes whose rims are `rims` cut out,
/// as triangles of new vertices with normal `n`. The quad is split, along it or across it,
/// between neighbouring holes until each part holds one rim (a beam's holes may sit side by
/// side across it), and each part is fanned from its rim out to its edges: the part is convex
/// and holds the rim's centre, so every ray from the centre meets its outline once.
pub fn holed_quad(mesh: &mut MeshPart, q: [Vec3; 4], n: Vec3, rims: &[Circle]) {
    match rims {
        [] => {
            let ids: Vec<u32> = q.iter().map(|&p| push(mesh, p, n)).collect();
            mesh.indices
                .extend_from_slice(&[ids[0], ids[1], ids[2], ids[0], ids[2], ids[3]]);
        }
        [one] => fan(mesh, q, n, one),
        _ => match split(q, rims) {
            Some((halves, parts)) => {
                for (h, r) in halves.into_iter().zip(parts) {
                    holed_quad(mesh, h, n, &r);
                }
            }
            // Rims that overlap each other: no line runs between them (not met on our
            // parts); each is fanned in the whole quad, which draws the quad more than once.
            None => rims.iter().for_each(|r| fan(mesh, q, n, r)),
        },
    }
}

/// Two quads of `q` and the rims in each: the cut, along or across, between two neighbouring
/// rims that leaves both (and all others) the most room, if any line clears them all.
#[allow(clippy::type_complexity)]
fn split(q: [Vec3; 4], rims: &[Circle]) -> Option<([[Vec3; 4]; 2], [Vec<Circle>; 2])> {
    let [a, b, c, e] = q;
    // Lines through the quad's middle: along it (start to end) and across it.
    let axes = [
        ((a + b) * 0.5, (e + c) * 0.5),
        ((a + e) * 0.5, (b + c) * 0.5),
    ];
    let mut best: Option<(f64, usize, f64)> = None;
    for (k, (m0, m1)) in axes.iter().enumerate() {
        let len = (m1 - m0).norm().max(1e-15);
        let at = |r: &Circle| (Vec3::from(r.centre) - m0).dot(&(m1 - m0)) / (len * len);
        let mut fs: Vec<(f64, f64)> = rims.iter().map(|r| (at(r), r.radius_m / len)).collect();
        fs.sort_by(|x, y| x.0.total_cmp(&y.0));
        for w in fs.windows(2) {
            let mid = 0.5 * (w[0].0 + w[1].0);
            let room = fs
                .iter()
                .map(|(f, r)| ((f - mid).abs() - r) * len)
                .fold(f64::INFINITY, f64::min);
            if room > 0.0 && best.is_none_or(|(b, _, _)| room > b) {
                best = Some((room, k, mid));
            }
        }
    }
    let (_, k, f) = best?;
    let halves = match k {
        0 => [
            [a, b, b + (c - b) * f, a + (e - a) * f],
            [a + (e - a) * f, b + (c - b) * f, c, e],
        ],
        _ => [
            [a, a + (b - a) * f, e + (c - e) * f, e],
            [a + (b - a) * f, b, c, e + (c - e) * f],
        ],
    };
    let (m0, m1) = axes[k];
    let len2 = (m1 - m0).norm_squared().max(1e-30);
    let mut parts = [Vec::new(), Vec::new()];
    for r in rims {
        let side = (Vec3::from(r.centre) - m0).dot(&(m1 - m0)) / len2 > f;
        parts[usize::from(side)].push(*r);
    }
    Some((halves, parts))
}

/// One convex quad `part` around one rim, fanned (see [`holed_quad`]).
fn fan(mesh: &mut MeshPart, part: [Vec3; 4], n: Vec3, rim: &Circle) {
    let o = Vec3::from(rim.centre);
    let (u, v) = {
        let r = Vec3::from(rim.ref_dir);
        (r, Vec3::from(rim.axis).cross(&r))
    };
    let angle = |p: Vec3| {
        let d = p - o;
        d.dot(&v).atan2(d.dot(&u)).rem_euclid(std::f64::consts::TAU)
    };
    // Where the ray from the centre at angle `phi` leaves the quad (on one of its edges).
    let exit = |phi: f64| -> Vec3 {
        let dir = u * phi.cos() + v * phi.sin();
        let mut best = None;
        for k in 0..4 {
            let (p, q) = (part[k], part[(k + 1) % 4]);
            // o + t·dir = p + s·(q − p), solved in the plane (u, v).
            let (ex, ey) = ((q - p).dot(&u), (q - p).dot(&v));
            let (dx, dy) = (dir.dot(&u), dir.dot(&v));
            let (wx, wy) = ((p - o).dot(&u), (p - o).dot(&v));
            let det = dx * (-ey) - dy * (-ex);
            if det.abs() < 1e-18 {
                continue;
            }
            let t = (wx * (-ey) - wy * (-ex)) / det;
            let s = (dx * wy - dy * wx) / det;
            if t > 0.0 && (-1e-9..=1.0 + 1e-9).contains(&s) {
                let s = s.clamp(0.0, 1.0);
                if best.is_none_or(|(bt, _)| t < bt) {
                    best = Some((t, p + (q - p) * s));
                }
            }
        }
        best.map_or(o, |(_, x)| x)
    };
    let ring = rim_points(rim);
    let phis: Vec<f64> = (0..=RIM_SEGMENTS)
        .map(|k| std::f64::consts::TAU * k as f64 / RIM_SEGMENTS as f64)
        .collect();
    let corners: Vec<(f64, Vec3)> = part.iter().map(|&p| (angle(p), p)).collect();
    let rim_ids: Vec<u32> = ring.iter().map(|&p| push(mesh, p, n)).collect();
    let mut out_ids: Vec<u32> = phis[..RIM_SEGMENTS]
        .iter()
        .map(|&phi| push(mesh, exit(phi), n))
        .collect();
    out_ids.push(out_ids[0]);
    for k in 0..RIM_SEGMENTS {
        let (p0, p1) = (phis[k], phis[k + 1]);
        let mut between: Vec<&(f64, Vec3)> =
            corners.iter().filter(|(a, _)| *a > p0 && *a < p1).collect();
        between.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut pts = vec![out_ids[k]];
        pts.extend(between.iter().map(|(_, p)| push(mesh, *p, n)));
        pts.push(out_ids[k + 1]);
        let c0 = rim_ids[k];
        let c1 = rim_ids[(k + 1) % RIM_SEGMENTS];
        for w in pts.windows(2) {
            mesh.indices.extend_from_slice(&[c0, w[0], w[1]]);
        }
        mesh.indices.extend_from_slice(&[c0, out_ids[k + 1], c1]);
    }
}

/// The wall of a bore between its two rims (on one axis), as triangles whose normals face the
/// axis (out of the material).
pub fn bore_wall(mesh: &mut MeshPart, rims: [&Circle; 2]) {
    let (p, q) = (rim_points(rims[0]), rim_points(rims[1]));
    let axis = Vec3::from(rims[0].axis);
    let o = Vec3::from(rims[0].centre);
    let inward = |x: Vec3| {
        let d = x - o;
        -(d - axis * d.dot(&axis)).normalize()
    };
    let ip: Vec<u32> = p.iter().map(|&x| push(mesh, x, inward(x))).collect();
    let iq: Vec<u32> = q.iter().map(|&x| push(mesh, x, inward(x))).collect();
    for k in 0..RIM_SEGMENTS {
        let j = (k + 1) % RIM_SEGMENTS;
        mesh.indices
            .extend_from_slice(&[ip[k], ip[j], iq[j], ip[k], iq[j], iq[k]]);
    }
}
