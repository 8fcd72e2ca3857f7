//! Planes the input's boundary already lies on, kept as gliding planes so that projecting a
//! web onto its constraints does not lift a base off its slab (issue 17: a zero-offset handle
//! on the exact roof web lifted the base 65 mm off z = 0).
//!
//! Candidates are the planes the web records in its crop (half-spaces and end planes) and the
//! axis-aligned planes x, y or z = const through boundary vertices. A candidate is kept when at
//! least [`MIN_PLANE_NODES`] boundary vertices lie on it within [`ON_PLANE_REL`] of the
//! bounding-box diagonal, connected to each other through grid neighbours (so that three
//! vertices of a staircase boundary at one height on different sides do not make a plane) and
//! not all on one line.

use crate::web::{Vec3, Web};

use super::edits::PlaneGlide;

/// Fewest connected boundary vertices that make a plane worth keeping.
pub const MIN_PLANE_NODES: usize = 3;

/// Distance (relative to the bounding-box diagonal) within which a vertex counts as on a plane:
/// generated webs sit on their planes to ~1e-15, printed ones (6 digits) print a plane
/// coordinate identically, while 0.1 % noise of a mean edge is ~1e-5 of the diagonal.
pub const ON_PLANE_REL: f64 = 1e-9;

/// Length of the bounding-box diagonal of the web's vertices (metres).
pub fn bounding_box_diagonal(web: &Web) -> f64 {
    let mut lo = Vec3::repeat(f64::INFINITY);
    let mut hi = Vec3::repeat(f64::NEG_INFINITY);
    for (_, _, p) in web.vertices() {
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    if lo.x.is_finite() {
        (hi - lo).norm()
    } else {
        0.0
    }
}

/// Vertices with fewer than four quads around them (for a closed direction the wrap counts).
fn boundary_nodes(web: &Web) -> Vec<(usize, usize)> {
    web.vertices()
        .filter(|&(i, j, _)| {
            let mut quads = 0;
            for (di, dj) in [(0, 0), (-1, 0), (0, -1), (-1, -1)] {
                if let Some((a, b)) = web.offset(i, j, di, dj) {
                    quads += usize::from(web.quad_corners(a, b).is_some());
                }
            }
            quads < 4
        })
        .map(|(i, j, _)| (i, j))
        .collect()
}

/// The boundary planes of `web`, each with its boundary vertices, labelled for reports.
pub fn boundary_planes(web: &Web) -> Vec<PlaneGlide> {
    let diag = bounding_box_diagonal(web);
    let tol = ON_PLANE_REL * diag.max(1.0);
    let nodes = boundary_nodes(web);
    let pos = |n: (usize, usize)| web.position(n.0, n.1).unwrap_or_else(Vec3::zeros);
    let mut candidates: Vec<(Vec3, Vec3, String)> = Vec::new();
    let crop = web.crop();
    for (k, pl) in crop.planes.iter().chain(&crop.boundaries).enumerate() {
        let label = if pl.label.is_empty() {
            format!("crop plane {k}")
        } else {
            pl.label.clone()
        };
        candidates.push((Vec3::from(pl.point), Vec3::from(pl.normal), label));
    }
    for axis in 0..3 {
        let mut values: Vec<f64> = nodes.iter().map(|&n| pos(n)[axis]).collect();
        values.sort_by(f64::total_cmp);
        values.dedup_by(|a, b| (*a - *b).abs() <= tol);
        for v in values {
            let mut nrm = Vec3::zeros();
            nrm[axis] = 1.0;
            let name = ["x", "y", "z"][axis];
            candidates.push((nrm * v, nrm, format!("{name} = {v:.6} m")));
        }
    }
    let mut out: Vec<PlaneGlide> = Vec::new();
    for (point, normal, label) in candidates {
        let len = normal.norm();
        if !(len > 0.0 && len.is_finite()) {
            continue;
        }
        let n = normal / len;
        let on: Vec<(usize, usize)> = nodes
            .iter()
            .copied()
            .filter(|&q| n.dot(&(pos(q) - point)).abs() <= tol)
            .collect();
        for group in connected_groups(&on) {
            let pts: Vec<Vec3> = group.iter().map(|&q| pos(q)).collect();
            let same = out
                .iter()
                .any(|o| o.nodes == group && o.normal.cross(&n).norm() < 1e-9);
            if group.len() >= MIN_PLANE_NODES && !collinear(&pts) && !same {
                out.push(PlaneGlide {
                    nodes: group,
                    point_m: point,
                    normal: n,
                    label: format!("boundary on {label}"),
                });
            }
        }
    }
    out
}

/// Splits `nodes` into groups connected through grid neighbours (8-neighbourhood).
fn connected_groups(nodes: &[(usize, usize)]) -> Vec<Vec<(usize, usize)>> {
    let mut seen = vec![false; nodes.len()];
    let mut groups = Vec::new();
    for start in 0..nodes.len() {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut stack = vec![start];
        let mut group = Vec::new();
        while let Some(k) = stack.pop() {
            group.push(nodes[k]);
            for (m, &q) in nodes.iter().enumerate() {
                let (a, b) = nodes[k];
                if !seen[m] && a.abs_diff(q.0) <= 1 && b.abs_diff(q.1) <= 1 {
                    seen[m] = true;
                    stack.push(m);
                }
            }
        }
        group.sort_unstable();
        groups.push(group);
    }
    groups
}

/// Whether the points lie on one line (relative to their extent).
fn collinear(pts: &[Vec3]) -> bool {
    let Some(&a) = pts.first() else { return true };
    let Some(&b) = pts
        .iter()
        .max_by(|p, q| (*p - a).norm().total_cmp(&(*q - a).norm()))
    else {
        return true;
    };
    let d = b - a;
    let len = d.norm();
    if len == 0.0 {
        return true;
    }
    pts.iter()
        .all(|p| (p - a).cross(&d).norm() / len <= 1e-6 * len)
}
