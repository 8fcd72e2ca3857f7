//! The flat outline of a glass panel: inset from the mullion axes, sharp corners clipped,
//! corners cut back off the node bolts, and its edges and corners as the order list gives
//! them (all in mm, in the panel's flat frame; outlines counter-clockwise).

/// Cuts the outline `q` back, square to the corner's bisector, wherever it comes nearer
/// than `keep` (mm) to a node point: `nodes` holds each corner's node (on the mullion axes)
/// with a grid point along either edge from it. The cut lies `keep` from the node, or
/// further where that would leave an edge shorter than `min_edge` (a chip-prone sliver).
/// Returns how many corners it cut.
pub(super) fn keep_off_nodes(
    q: &mut Vec<[f64; 2]>,
    nodes: &[([f64; 2], [f64; 2], [f64; 2])],
    keep: f64,
    min_edge: f64,
) -> usize {
    if !(keep > 0.0) {
        return 0;
    }
    let unit = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy);
        [dx / l, dy / l]
    };
    let mut cuts = 0;
    for &(nd, along1, along2) in nodes {
        let (u, v) = (unit(nd, along1), unit(nd, along2));
        let b = unit([0.0, 0.0], [u[0] + v[0], u[1] + v[1]]);
        if !(b[0].is_finite() && b[1].is_finite()) {
            continue;
        }
        let reach = |p: &[f64; 2]| (p[0] - nd[0]) * b[0] + (p[1] - nd[1]) * b[1];
        let near = q
            .iter()
            .map(|p| (p[0] - nd[0]).hypot(p[1] - nd[1]))
            .fold(f64::INFINITY, f64::min);
        if near >= keep {
            continue;
        }
        // The corner's half angle, from its edges; the cut chord at depth D past the corner
        // vertex is 2·D·tan(θ/2).
        let half = 0.5 * (u[0] * v[0] + u[1] * v[1]).clamp(-1.0, 1.0).acos();
        let corner = q.iter().map(reach).fold(f64::INFINITY, f64::min);
        let at = keep.max(corner + 0.5 * min_edge / half.tan().max(1e-9));
        let n = q.len();
        let mut out = Vec::with_capacity(n + 2);
        for k in 0..n {
            let (a, c) = (q[k], q[(k + 1) % n]);
            let (ra, rc) = (reach(&a) - at, reach(&c) - at);
            if ra >= 0.0 {
                out.push(a);
            }
            if (ra >= 0.0) != (rc >= 0.0) {
                let w = ra / (ra - rc);
                out.push([a[0] + (c[0] - a[0]) * w, a[1] + (c[1] - a[1]) * w]);
            }
        }
        if out.len() >= 3 {
            *q = out;
            cuts += 1;
        }
    }
    cuts
}

/// Twice the signed area (mm²) of polygon `q`: positive when counter-clockwise.
pub(crate) fn twice_signed_area(q: &[[f64; 2]]) -> f64 {
    let n = q.len();
    (0..n)
        .map(|k| q[k][0] * q[(k + 1) % n][1] - q[(k + 1) % n][0] * q[k][1])
        .sum()
}

/// Turning angle (degrees) above which an outline vertex is a corner of the panel.
pub const CORNER_TURN_DEG: f64 = 3.0;

/// How far (degrees) polygon `q` turns at vertex `i`.
fn turn_deg(q: &[[f64; 2]], i: usize) -> f64 {
    let n = q.len();
    let (a, b, c) = (q[(i + n - 1) % n], q[i], q[(i + 1) % n]);
    let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
    (u[0] * v[1] - u[1] * v[0])
        .atan2(u[0] * v[0] + u[1] * v[1])
        .abs()
        .to_degrees()
}

/// Which vertices of outline `q` are its corners: where it turns by more than
/// `CORNER_TURN_DEG` (a developed mullion edge bows through many vertices that are not).
pub fn corner_indices(q: &[[f64; 2]]) -> Vec<usize> {
    (0..q.len())
        .filter(|&k| turn_deg(q, k) > CORNER_TURN_DEG)
        .collect()
}

/// The edges (mm) of outline `q` between its corners and the interior angle at each corner
/// (degrees), from the first corner in outline order.
pub(super) fn edges_and_corners(q: &[[f64; 2]]) -> (Vec<f64>, Vec<f64>) {
    let n = q.len();
    let turn = |k: usize| turn_deg(q, k);
    let corners = corner_indices(q);
    let edges = (0..corners.len())
        .map(|i| {
            let (from, to) = (corners[i], corners[(i + 1) % corners.len()]);
            let mut l = 0.0;
            let mut k = from;
            loop {
                let (a, b) = (q[k], q[(k + 1) % n]);
                l += (b[0] - a[0]).hypot(b[1] - a[1]);
                k = (k + 1) % n;
                if k == to {
                    break;
                }
            }
            l
        })
        .collect();
    let angles = corners.iter().map(|&k| 180.0 - turn(k)).collect();
    (edges, angles)
}

/// The smallest interior angle (degrees) of a polygon given by its vertices in order.
pub(super) fn min_corner_deg(q: &[[f64; 2]]) -> f64 {
    let n = q.len();
    (0..n)
        .map(|k| {
            let (p, a, b) = (q[(k + n - 1) % n], q[k], q[(k + 1) % n]);
            let (u, v) = ([p[0] - a[0], p[1] - a[1]], [b[0] - a[0], b[1] - a[1]]);
            let cos = (u[0] * v[0] + u[1] * v[1]) / (u[0].hypot(u[1]) * v[0].hypot(v[1]));
            cos.clamp(-1.0, 1.0).acos().to_degrees()
        })
        .fold(180.0, f64::min)
}

/// Cuts every corner of polygon `q` (convex, mm) sharper than `CLIP_BELOW_DEG` back by a
/// short edge `clip_mm` long, square to the corner's bisector; returns how many it cut. The
/// cut reaches at most 40 % along either edge of the corner; a near-straight vertex (turning
/// under `STRAIGHT_DEG`, as along a developed mullion) too near the corner for that is
/// dropped first, so the cut keeps its length.
pub(super) fn clip_corners(q: &mut Vec<[f64; 2]>, clip_mm: f64) -> usize {
    const STRAIGHT_DEG: f64 = 2.0;
    if !(clip_mm > 0.0) {
        return 0;
    }
    let corner = |q: &[[f64; 2]], k: usize| {
        let n = q.len();
        let (p, a, b) = (q[(k + n - 1) % n], q[k], q[(k + 1) % n]);
        let (u, v) = ([p[0] - a[0], p[1] - a[1]], [b[0] - a[0], b[1] - a[1]]);
        let (lu, lv) = (u[0].hypot(u[1]), v[0].hypot(v[1]));
        let cos = ((u[0] * v[0] + u[1] * v[1]) / (lu * lv)).clamp(-1.0, 1.0);
        (u, v, lu, lv, cos.acos())
    };
    // Clear the near-straight vertices that crowd a sharp corner.
    let mut k = 0;
    while k < q.len() && q.len() > 3 {
        let (_, _, lu, lv, angle) = corner(q, k);
        let sharp = angle.to_degrees() < crate::template::CLIP_BELOW_DEG && lu > 0.0 && lv > 0.0;
        let d = 0.5 * clip_mm / (0.5 * angle).sin();
        let n = q.len();
        let (before, after) = ((k + n - 1) % n, (k + 1) % n);
        if sharp && d > 0.4 * lu && turn_deg(q, before) < STRAIGHT_DEG {
            q.remove(before);
            k = k.saturating_sub(1);
        } else if sharp && d > 0.4 * lv && turn_deg(q, after) < STRAIGHT_DEG {
            q.remove(after);
            if after < k {
                k -= 1;
            }
        } else {
            k += 1;
        }
    }
    let n = q.len();
    let mut out = Vec::with_capacity(n + 4);
    let mut clipped = 0;
    for k in 0..n {
        let a = q[k];
        let (u, v, lu, lv, angle) = corner(q, k);
        if angle.to_degrees() >= crate::template::CLIP_BELOW_DEG || !(lu > 0.0 && lv > 0.0) {
            out.push(a);
            continue;
        }
        // Both cut points at the same distance from the corner: the short edge between them
        // is `clip_mm` long when that distance is clip / (2 sin(angle / 2)).
        let d = (0.5 * clip_mm / (0.5 * angle).sin()).min(0.4 * lu.min(lv));
        out.push([a[0] + u[0] / lu * d, a[1] + u[1] / lu * d]);
        out.push([a[0] + v[0] / lv * d, a[1] + v[1] / lv * d]);
        clipped += 1;
    }
    *q = out;
    clipped
}

/// Insets a counter-clockwise polygon by `d` (mm): every edge moved `d` inwards, each vertex
/// on the mitre of its two edges (so near-straight runs of vertices, as along a developed
/// mullion, stay put across). Next to a sharp corner the inset corner moves `d / tan(θ/2)`
/// along its edges, past a short edge's far end: such an edge would fold back, so the
/// straighter of its two vertices is dropped (it lies on a near-straight run) and the inset
/// taken again. `None` if it collapses.
pub(super) fn inset(p: &[[f64; 2]], d: f64) -> Option<Vec<[f64; 2]>> {
    let mut p = p.to_vec();
    loop {
        let n = p.len();
        if n < 3 {
            return None;
        }
        let out = mitre_inset(&p, d)?;
        // An edge folds back when its inset runs against the original.
        let folded = (0..n).find(|&k| {
            let (a, b) = (p[k], p[(k + 1) % n]);
            let (qa, qb) = (out[k], out[(k + 1) % n]);
            (b[0] - a[0]) * (qb[0] - qa[0]) + (b[1] - a[1]) * (qb[1] - qa[1]) <= 0.0
        });
        let Some(k) = folded else {
            return (twice_signed_area(&out) > 0.0).then_some(out);
        };
        let drop = if turn_deg(&p, k) <= turn_deg(&p, (k + 1) % n) {
            k
        } else {
            (k + 1) % n
        };
        p.remove(drop);
    }
}

/// Every vertex of `p` moved onto the mitre of its edges moved `d` inwards.
fn mitre_inset(p: &[[f64; 2]], d: f64) -> Option<Vec<[f64; 2]>> {
    let n = p.len();
    let inward = |k: usize| -> Option<[f64; 2]> {
        let (a, b) = (p[k], p[(k + 1) % n]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy);
        (l > 0.0).then(|| [-dy / l, dx / l])
    };
    let normals: Vec<[f64; 2]> = (0..n).map(inward).collect::<Option<_>>()?;
    (0..n)
        .map(|k| {
            let (n1, n2) = (normals[(k + n - 1) % n], normals[k]);
            let c = 1.0 + n1[0] * n2[0] + n1[1] * n2[1];
            (c >= 1e-6).then(|| {
                [
                    p[k][0] + (n1[0] + n2[0]) * d / c,
                    p[k][1] + (n1[1] + n2[1]) * d / c,
                ]
            })
        })
        .collect()
}
