//! A glass panel bent onto its two mullions, and its development.
//!
//! The panel is cold-bent onto the mullions it spans, so its edges there follow the mullions'
//! curves on the glass mid-plane, not the chords between the nodes (a mullion span bows tens
//! of millimetres off its chord). The bent panel is the surface the `shape` module gives
//! between the two lifted mullion spans, sampled on a grid. No flat sheet fits a twisted
//! panel without some in-plane strain: the flat panel is the grid laid flat with every grid
//! edge as near its length on the surface as the plane allows (weighted least squares, the
//! mullion sides held to their lengths), and that strain is reported.
//! (Unfolding a strip of triangles instead keeps each facet exact but folds the glass by ~6°
//! at every facet edge, which overstates its area by ~0.14 %.)

use crate::pipeline::StripSet;
use lamella_core::Vec3;
use lamella_core::strips::Strip;

/// Grid steps along each mullion edge of a panel (a 2.3 m span in 144 mm steps: on a 15 m
/// radius each step's chord is 0.2 mm off the arc).
pub(crate) const FACETS_PER_EDGE: usize = 16;

/// Grid steps across a panel, from one mullion to the other.
pub(crate) const STEPS_ACROSS: usize = 6;

/// Weight of the grid edges along the two mullion sides against the others in the
/// flattening's least squares.
const SIDE_WEIGHT: f64 = 1e3;

/// Gauss–Newton steps of the flattening at most, and the largest move (mm) of a step below
/// which it stops.
const FLATTEN_ITERATIONS: usize = 20;
const FLATTEN_STOP_MM: f64 = 1e-9;

/// Third vertex of a triangle with base from (0,0) to (d,0), sides `ra`, `rb`, on the side
/// `sign` (±1) of the base.
pub(crate) fn apex(d: f64, ra: f64, rb: f64, sign: f64) -> [f64; 2] {
    let x = (ra * ra - rb * rb + d * d) / (2.0 * d);
    let y = (ra * ra - x * x).max(0.0).sqrt();
    [x, sign * y]
}

/// Points on the glass mid-plane over G strip `strip` from node `k0` to node `k1` (adjacent),
/// `FACETS_PER_EDGE + 1` of them at equal steps of the curve parameter: the strip's point
/// moved `lift_m` off it along the slat plane's normal, on the web normal's side; each with
/// that normal (the mullion's outer face's).
fn lifted_span(strip: &Strip, k0: usize, k1: usize, lift_m: f64) -> Option<Vec<(Vec3, Vec3)>> {
    let u = &strip.curve.node_params;
    let (t0, t1) = (*u.get(k0)?, *u.get(k1)?);
    let up = strip.line.nodes.get(k0)?.normal;
    (0..=FACETS_PER_EDGE)
        .map(|q| {
            // Just inside the span at its ends, so the frame is the span's own.
            let s = (q as f64 / FACETS_PER_EDGE as f64).clamp(1e-9, 1.0 - 1e-9);
            let f = strip.side_frame(t0 + (t1 - t0) * s)?;
            let side = if f.across.dot(&up) >= 0.0 { 1.0 } else { -1.0 };
            Some((f.point + f.across * (side * lift_m), f.across * side))
        })
        .collect()
}

/// The lifted mullion span from grid vertex `a` to its neighbour `b` along a G strip of
/// `set` with the mullion face's normals, and the strip's ID, or `None` when no G strip has
/// them as consecutive nodes.
pub(crate) fn mullion_span(
    set: &StripSet,
    a: (usize, usize),
    b: (usize, usize),
    lift_m: f64,
) -> Option<(&str, Vec<(Vec3, Vec3)>)> {
    set.strips
        .iter()
        .filter(|s| s.line.role == lamella_core::Role::G)
        .find_map(|s| {
            let nodes = &s.line.nodes;
            let k0 = nodes.iter().position(|p| p.vertex == a)?;
            let k1 = [k0.checked_sub(1), Some(k0 + 1)]
                .into_iter()
                .flatten()
                .find(|&k| nodes.get(k).is_some_and(|p| p.vertex == b))?;
            Some((s.id.as_str(), lifted_span(s, k0, k1, lift_m)?))
        })
}

/// A bent panel sampled on a grid: `rows` stations along the mullions (from the first
/// corner's edge), `cols` points across each (from the first mullion), row by row, in space
/// (metres) and laid flat (mm).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BentPanel {
    pub cols: usize,
    pub grid_m: Vec<Vec3>,
    pub flat_mm: Vec<[f64; 2]>,
    /// The largest relative change of a grid edge's length between surface and flat sheet.
    pub max_strain: f64,
}

/// The grid's edges (index pairs): along, across and both diagonals of every cell.
fn grid_edges(rows: usize, cols: usize) -> Vec<(usize, usize)> {
    let at = |k: usize, j: usize| k * cols + j;
    let mut e = Vec::with_capacity(4 * rows * cols);
    for k in 0..rows {
        for j in 0..cols {
            if j + 1 < cols {
                e.push((at(k, j), at(k, j + 1)));
            }
            if k + 1 < rows {
                e.push((at(k, j), at(k + 1, j)));
                if j + 1 < cols {
                    e.push((at(k, j), at(k + 1, j + 1)));
                    e.push((at(k, j + 1), at(k + 1, j)));
                }
            }
        }
    }
    e
}

/// The panel between mullion spans `e1` and `e2` (as many points each, in step), with
/// `STEPS_ACROSS` steps between them, laid flat.
pub(crate) fn bend(e1: &[Vec3], e2: &[Vec3]) -> Option<BentPanel> {
    let rows = e1.len();
    if rows < 2 || e2.len() != rows {
        return None;
    }
    let cols = STEPS_ACROSS + 1;
    let grid_m = super::shape::grid(e1, e2, cols)?;
    // First guess: the two edges as the strip between them unfolds, straight across.
    let strip = unfold(&zigzag(e1, e2))?;
    let mut flat: Vec<[f64; 2]> = (0..rows)
        .flat_map(|k| {
            let (a, b) = (strip[2 * k], strip[2 * k + 1]);
            (0..cols).map(move |j| {
                let w = j as f64 / (cols - 1) as f64;
                [a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w]
            })
        })
        .collect();
    let edges: Vec<(usize, usize, f64)> = grid_edges(rows, cols)
        .into_iter()
        .map(|(a, b)| (a, b, (grid_m[a] - grid_m[b]).norm() * 1e3))
        .collect();
    if edges.iter().any(|e| !(e.2 > 0.0)) {
        return None;
    }
    // Gauss–Newton on the edges' length errors, each weighted by 1/length (the energy of bars
    // of one section): the normal equations are banded in the grid's row-major order. The
    // three rigid motions leave every residual alone, so a tiny damping keeps the system
    // regular without moving the solution.
    let nv = flat.len();
    for _ in 0..FLATTEN_ITERATIONS {
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(16 * edges.len() + 2 * nv);
        let mut rhs = vec![0.0; 2 * nv];
        for &(a, b, l) in &edges {
            let (dx, dy) = (flat[b][0] - flat[a][0], flat[b][1] - flat[a][1]);
            let d = dx.hypot(dy);
            if !(d > 0.0) {
                return None;
            }
            // The sides along the mullions keep their lengths: the glass edge must fit its
            // support; the twist's strain goes into the panel's inside.
            let on_side = |v: usize| v % cols == 0 || v % cols == cols - 1;
            let side = on_side(a) && on_side(b) && a % cols == b % cols;
            let w = if side { SIDE_WEIGHT } else { 1.0 } / l;
            let (u, r) = ([dx / d, dy / d], d - l);
            // Row of the residual: −u at a, +u at b.
            let idx = [2 * a, 2 * a + 1, 2 * b, 2 * b + 1];
            let g = [-u[0], -u[1], u[0], u[1]];
            for p in 0..4 {
                rhs[idx[p]] -= w * g[p] * r;
                for q in 0..4 {
                    entries.push((idx[p], idx[q], w * g[p] * g[q]));
                }
            }
        }
        for i in 0..2 * nv {
            entries.push((i, i, 1e-9));
        }
        let step = lamella_core::banded::solve_banded(2 * nv, &entries, &rhs)?;
        let mut moved: f64 = 0.0;
        for (v, p) in flat.iter_mut().enumerate() {
            p[0] += step[2 * v];
            p[1] += step[2 * v + 1];
            moved = moved.max(step[2 * v].hypot(step[2 * v + 1]));
        }
        if moved < FLATTEN_STOP_MM {
            break;
        }
    }
    let max_strain = edges
        .iter()
        .map(|&(a, b, l)| {
            let d = (flat[b][0] - flat[a][0]).hypot(flat[b][1] - flat[a][1]);
            (d - l).abs() / l
        })
        .fold(0.0, f64::max);
    flat.iter()
        .all(|p| p[0].is_finite() && p[1].is_finite())
        .then_some(BentPanel {
            cols,
            grid_m,
            flat_mm: flat,
            max_strain,
        })
}

/// The strip of triangles between edges `e1` and `e2` (as many points each), zig-zag.
pub(crate) fn zigzag(e1: &[Vec3], e2: &[Vec3]) -> Vec<Vec3> {
    e1.iter().zip(e2).flat_map(|(&p, &q)| [p, q]).collect()
}

/// Unfolds the triangle strip `v` (metres; triangles `v[j], v[j+1], v[j+2]`) into the plane
/// (mm): `v[0]` at the origin, `v[1]` on +x, every next vertex on the far side of the edge it
/// shares with the previous triangle. `None` for a degenerate facet.
pub(crate) fn unfold(v: &[Vec3]) -> Option<Vec<[f64; 2]>> {
    if v.len() < 3 {
        return None;
    }
    let d01 = (v[1] - v[0]).norm() * 1e3;
    if !(d01 > 0.0) {
        return None;
    }
    let mut f = vec![[0.0, 0.0], [d01, 0.0]];
    for j in 2..v.len() {
        let (a, b) = (f[j - 2], f[j - 1]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let l = ex.hypot(ey);
        if !(l > 0.0) {
            return None;
        }
        // The previous triangle's third vertex is on one side of the shared edge a–b; the
        // new vertex goes to the other (the first triangle's to the left, +y).
        let sign = if j == 2 {
            1.0
        } else {
            let c = f[j - 3];
            -(ex * (c[1] - a[1]) - ey * (c[0] - a[0])).signum()
        };
        let r = apex(
            l,
            (v[j] - v[j - 2]).norm() * 1e3,
            (v[j] - v[j - 1]).norm() * 1e3,
            sign,
        );
        let (ux, uy) = (ex / l, ey / l);
        f.push([a[0] + r[0] * ux - r[1] * uy, a[1] + r[0] * uy + r[1] * ux]);
    }
    f.iter()
        .all(|p| p[0].is_finite() && p[1].is_finite())
        .then_some(f)
}

/// Largest distance (mm) of the points `pts` from the straight line between the first and
/// the last: how far a developed mullion edge bows.
pub(crate) fn bow_mm(pts: &[[f64; 2]]) -> f64 {
    let (Some(a), Some(b)) = (pts.first(), pts.last()) else {
        return 0.0;
    };
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let l = ex.hypot(ey);
    if !(l > 0.0) {
        return 0.0;
    }
    pts.iter()
        .map(|p| ((p[0] - a[0]) * ey - (p[1] - a[1]) * ex).abs() / l)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A strip of triangles on a cylinder of radius 2 m (around z): unfolded, its points lie
    /// at their arc lengths around the cylinder and their heights, up to the facets' chords.
    #[test]
    fn a_strip_on_a_cylinder_unrolls_to_its_arc_lengths() {
        let r = 2.0;
        let k = 16;
        let on = |phi: f64, z: f64| Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let e1: Vec<Vec3> = (0..=k)
            .map(|q| on(0.5 * q as f64 / k as f64, 0.0))
            .collect();
        let e2: Vec<Vec3> = (0..=k)
            .map(|q| on(0.5 * q as f64 / k as f64, 1.0))
            .collect();
        let flat = unfold(&zigzag(&e1, &e2)).expect("unfolds");
        // The chord of each 0.03125 rad facet is 2r sin(φ/2): the strip's developed length.
        let chord = 2.0 * r * (0.25 / k as f64).sin() * k as f64 * 1e3;
        let end1 = flat[2 * k];
        let end2 = flat[2 * k + 1];
        assert!((end1[0].hypot(end1[1]) - chord).abs() < 1e-9, "{end1:?}");
        assert!((end2[0] - 1000.0).abs() < 1e-9 && (end2[1] - chord).abs() < 1e-9);
        let side = |first: usize| -> Vec<[f64; 2]> {
            flat.iter().skip(first).step_by(2).copied().collect()
        };
        assert!(bow_mm(&side(0)) < 1e-9 && bow_mm(&side(1)) < 1e-9);
        // Laid flat on a grid, the cylinder's strip keeps its lengths (it is developable).
        let panel = bend(&e1, &e2).expect("bends");
        assert!(panel.max_strain < 1e-6, "strain {}", panel.max_strain);
        let corner = panel.flat_mm[panel.flat_mm.len() - 1];
        let first = panel.flat_mm[0];
        let d = (corner[0] - first[0]).hypot(corner[1] - first[1]);
        assert!((d - 1000.0f64.hypot(chord)).abs() < 0.01, "diagonal {d}");
        // The arc is 1000 mm; the facet chords fall short by r·φ³/24 per facet.
        assert!((1000.0 - chord) < 0.05 && 1000.0 - chord > 0.0);
    }
}
