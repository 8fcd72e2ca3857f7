//! Glass panels of the facade: one between every two neighbouring geodesic mullions per node
//! span, developed flat and checked for cold bending.
//!
//! Between the G polylines through `P` and `P + (1, 0)` (grid indices), the panel over the
//! span from `P` to `P + g` (g the G step) has the corners `P`, `P + g`, `P + g + (1, 0)`,
//! `P + (1, 0)`. It is bent onto the two mullion spans on the glass mid-plane and developed
//! by unfolding a strip of triangles between them (the `bent` module), so the flat panel has
//! the mullions' arc lengths; the developed outline (its mullion edges bow by a few
//! millimetres in the flat) is then inset by the template's edge clearance.
//!
//! Cold bending: the panel is bent along its mullions to their curvature κ (turning angle over
//! edge length of the G polylines at its corners); the bending stress is `E·(t/2)·κ`, against
//! the template's limit, with t the ply thickness of a laminated panel (its plies bend on
//! their own) or the panel's.

mod bent;
#[cfg(test)]
mod tests;

use crate::parts::{Grain, Part, PartKind, Vertex, polygon_area};
use lamella_core::{Role, Vec3};

use crate::FabricationError;
use crate::pipeline::StripSet;
use crate::template::{Panels, Template};

/// What the panel schedule reports about one panel.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelInfo {
    pub id: String,
    pub corners: [String; 4],
    pub width_mm: f64,
    pub height_mm: f64,
    pub area_m2: f64,
    pub mass_kg: f64,
    pub bend_radius_m: f64,
    pub bend_stress_mpa: f64,
    pub bend_ok: bool,
    /// The sharpest corner of the panel before its corners are clipped (degrees): corners
    /// under 25° chip when toughened; the glazier needs it to quote.
    pub min_corner_deg: f64,
    /// How many corners the cut outline clips (see `Panels::corner_clip_mm`).
    pub clipped_corners: usize,
    /// How many corners are cut back to keep the glass clear of the node bolts' washers
    /// (see `fabricate::joint::glass_keep_mm`).
    pub node_cuts: usize,
    /// The cut outline's edges (mm) between its corners (where it turns by more than
    /// `CORNER_TURN_DEG`; a developed mullion edge is one edge through its many points, a
    /// corner clip one of its own), in outline order from the first corner, and the interior
    /// angle (degrees) at each corner before them: what the glazier checks a panel against.
    pub edge_lengths_mm: Vec<f64>,
    pub corner_angles_deg: Vec<f64>,
    /// Where the sticker label goes (mm, in the panel's DXF frame): glass is not engraved.
    pub sticker_at_mm: [f64; 2],
    /// The bent panel on its mid-plane (metres) sampled on a grid of `grid_cols` points across
    /// (from the mullion through corners 0 and 1 to the one through 3 and 2) by rows along
    /// the mullions (from the edge at corners 0 and 3), and where the development lays each
    /// grid point in the DXF frame (mm): the 3D model maps the cut outline back onto it.
    pub grid_cols: usize,
    pub grid_m: Vec<Vec3>,
    pub grid_flat_mm: Vec<[f64; 2]>,
    /// The largest in-plane strain of the development (relative change of a grid edge's
    /// length between the bent surface and the flat sheet): the twist the glass takes by
    /// stretching rather than bending.
    pub in_plane_strain: f64,
    /// The largest departure (mm) of a developed mullion edge from the straight line between
    /// its corners: the cut outline follows the development, so its long edges are this
    /// slightly curved (a shape cut, not a trapezoid).
    pub edge_bow_mm: f64,
}

impl PanelInfo {
    /// Lengths (mm) of the developed grid's polyline `j` (a column) or row `k`.
    fn grid_line_mm(&self, pts: impl Iterator<Item = [f64; 2]>) -> f64 {
        let pts: Vec<[f64; 2]> = pts.collect();
        pts.windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum()
    }

    /// The developed lengths (mm) of the panel's two mullion edges between the node axes
    /// (corners 0 → 1 and 3 → 2).
    pub fn side_lengths_mm(&self) -> [f64; 2] {
        let c = self.grid_cols.max(1);
        let col =
            |j: usize| self.grid_line_mm(self.grid_flat_mm.iter().skip(j).step_by(c).copied());
        [col(0), col(c - 1)]
    }

    /// The developed lengths (mm) of the panel's two ends between the node axes (corners
    /// 0 → 3 and 1 → 2): the joints across, between the mullions.
    pub fn end_lengths_mm(&self) -> [f64; 2] {
        let c = self.grid_cols.max(1);
        let rows = self.grid_flat_mm.len() / c;
        let row =
            |k: usize| self.grid_line_mm(self.grid_flat_mm[k * c..(k + 1) * c].iter().copied());
        [row(0), row(rows.saturating_sub(1))]
    }

    /// The corner nodes of the two ends, in the order of [`Self::end_lengths_mm`].
    pub fn end_edges(&self) -> [(String, String); 2] {
        let c = &self.corners;
        [(c[0].clone(), c[3].clone()), (c[1].clone(), c[2].clone())]
    }
}

/// Cuts the outline `q` back, square to the corner's bisector, wherever it comes nearer
/// than `keep` (mm) to a node point: `nodes` holds each corner's node (on the mullion axes)
/// with a grid point along either edge from it. The cut lies `keep` from the node, or
/// further where that would leave an edge shorter than `min_edge` (a chip-prone sliver).
/// Returns how many corners it cut.
fn keep_off_nodes(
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

/// Turning angle (degrees) above which an outline vertex is a corner of the panel.
pub const CORNER_TURN_DEG: f64 = 3.0;

/// The edges (mm) of outline `q` between its corners and the interior angle at each corner
/// (degrees), from the first corner in outline order.
fn edges_and_corners(q: &[[f64; 2]]) -> (Vec<f64>, Vec<f64>) {
    let n = q.len();
    let turn = |k: usize| {
        let (a, b, c) = (q[(k + n - 1) % n], q[k], q[(k + 1) % n]);
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
        (u[0] * v[1] - u[1] * v[0])
            .atan2(u[0] * v[0] + u[1] * v[1])
            .abs()
            .to_degrees()
    };
    let corners: Vec<usize> = (0..n).filter(|&k| turn(k) > CORNER_TURN_DEG).collect();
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
fn min_corner_deg(q: &[[f64; 2]]) -> f64 {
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
fn clip_corners(q: &mut Vec<[f64; 2]>, clip_mm: f64) -> usize {
    const STRAIGHT_DEG: f64 = 2.0;
    if !(clip_mm > 0.0) {
        return 0;
    }
    let turn_deg = |q: &[[f64; 2]], i: usize| {
        let n = q.len();
        let (a, b, c) = (q[(i + n - 1) % n], q[i], q[(i + 1) % n]);
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
        (u[0] * v[1] - u[1] * v[0])
            .atan2(u[0] * v[0] + u[1] * v[1])
            .abs()
            .to_degrees()
    };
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
fn inset(p: &[[f64; 2]], d: f64) -> Option<Vec<[f64; 2]>> {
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
            let area: f64 = (0..n)
                .map(|k| out[k][0] * out[(k + 1) % n][1] - out[(k + 1) % n][0] * out[k][1])
                .sum();
            return (area > 0.0).then_some(out);
        };
        let turn = |i: usize| {
            let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
            let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
            (u[0] * v[1] - u[1] * v[0])
                .atan2(u[0] * v[0] + u[1] * v[1])
                .abs()
        };
        let drop = if turn(k) <= turn((k + 1) % n) {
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

fn turning_curvature(prev: Option<Vec3>, p: Vec3, next: Option<Vec3>) -> f64 {
    let (Some(a), Some(b)) = (prev, next) else {
        return 0.0;
    };
    let (u, v) = (p - a, b - p);
    let ang = u.angle(&v);
    ang / (0.5 * (u.norm() + v.norm()))
}

/// The glass panels of the facade, as nested parts and schedule lines.
pub fn glass_panels(
    t: &Template,
    spec: &Panels,
    set: &StripSet,
    warnings: &mut Vec<String>,
) -> Result<(Vec<Part>, Vec<PanelInfo>), FabricationError> {
    let web = &set.web;
    let g = web.families().with_role(Role::G);
    let Some(&gf) = g.first() else {
        return Ok((Vec::new(), Vec::new()));
    };
    let (gi, gj) = gf.step();
    let mat = t.materials.get(&spec.material).ok_or_else(|| {
        FabricationError::key("panels.material", format!("`{}` is unknown", spec.material))
    })?;
    let e_mpa = mat.youngs_modulus_gpa.unwrap_or(70.0) * 1e3;
    let mut parts = Vec::new();
    let mut infos = Vec::new();
    // The glass lies on its gasket on the mullions, off the web: its size is that of the
    // mid-plane there, not of the web (they differ by the lift over the bending radius).
    let lift_m = t.glass_mid_mm() * 1e-3;
    let normals = lamella_core::strips::web_normals(web);
    let lifted = |a: usize, b: usize| -> Option<Vec3> {
        let p = web.position(a, b)?;
        if lift_m == 0.0 {
            return Some(p);
        }
        let n = normals.get(a * web.cols() + b).copied().flatten()?;
        Some(p + n.normalize() * lift_m)
    };
    for (i, j, _) in web.vertices() {
        let at = |di: i64, dj: i64| {
            web.offset(i, j, di, dj)
                .and_then(|(a, b)| lifted(a, b).map(|p| ((a, b), p)))
        };
        let (Some((_, pa)), Some((_, pc)), Some((_, pb)), Some((_, pd))) =
            (at(0, 0), at(gi, gj), at(1, 0), at(gi + 1, gj))
        else {
            continue;
        };
        let id = format!("{}-P{:03}", t.scenario.id_prefix, infos.len() + 1);
        // The panel bent onto its two mullions (A to C and B to D); the chords between the
        // lifted nodes where a mullion span is not among the strips.
        let vertex = |di: i64, dj: i64| web.offset(i, j, di, dj);
        let spans = vertex(0, 0)
            .zip(vertex(gi, gj))
            .and_then(|(a, c)| bent::mullion_span(set, a, c, lift_m))
            .zip(
                vertex(1, 0)
                    .zip(vertex(gi + 1, gj))
                    .and_then(|(b, d)| bent::mullion_span(set, b, d, lift_m)),
            );
        let (e1, e2) = spans.unwrap_or_else(|| {
            let line = |p: Vec3, q: Vec3| -> Vec<Vec3> {
                (0..=bent::FACETS_PER_EDGE)
                    .map(|k| p + (q - p) * (k as f64 / bent::FACETS_PER_EDGE as f64))
                    .collect()
            };
            (line(pa, pc), line(pb, pd))
        });
        let Some(mut panel) = bent::bend(&e1, &e2) else {
            warnings.push(format!("panel {id}: degenerate corners; left out"));
            continue;
        };
        // The outline: the developed mullion edges (A to C, then D back to B), which bow
        // slightly in the flat, so the glass follows its mullions at the edge clearance.
        let cols = panel.cols;
        let side = |j: usize| -> Vec<[f64; 2]> {
            panel
                .flat_mm
                .iter()
                .skip(j)
                .step_by(cols)
                .copied()
                .collect()
        };
        let (s1, s2) = (side(0), side(cols - 1));
        let edge_bow = bent::bow_mm(&s1).max(bent::bow_mm(&s2));
        let mut poly = s1;
        poly.extend(s2.iter().rev());
        let area0: f64 = (0..poly.len())
            .map(|k| {
                let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        if area0 < 0.0 {
            poly.reverse();
        }
        let Some(mut q) = inset(&poly, spec.edge_clearance_mm) else {
            warnings.push(format!(
                "panel {id}: too small for its edge clearance; left out"
            ));
            continue;
        };
        // Glass may turn freely: lay the panel at the edge direction with the smallest
        // bounding box (for a convex polygon one of its edges gives the minimum).
        let best = (0..q.len())
            .map(|k| {
                let (a, b) = (q[k], q[(k + 1) % q.len()]);
                let ang = (b[1] - a[1]).atan2(b[0] - a[0]);
                let (c, s) = (ang.cos(), ang.sin());
                let r: Vec<[f64; 2]> = q
                    .iter()
                    .map(|p| [p[0] * c + p[1] * s, -p[0] * s + p[1] * c])
                    .collect();
                let ext = |i: usize| {
                    let lo = r.iter().map(|p| p[i]).fold(f64::INFINITY, f64::min);
                    let hi = r.iter().map(|p| p[i]).fold(f64::NEG_INFINITY, f64::max);
                    hi - lo
                };
                (ext(0) * ext(1), r, (c, s))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, r, (c, s))) = best {
            q = r;
            for p in &mut panel.flat_mm {
                *p = [p[0] * c + p[1] * s, -p[0] * s + p[1] * c];
            }
        }
        let sharpest = min_corner_deg(&q);
        let clipped = clip_corners(&mut q, spec.corner_clip_mm);
        // Clear of the node bolts' washers at the corners (obtuse corners come within
        // clearance / sin(θ/2) of the node axis, 16.9 mm at 142°).
        let keep = crate::fabricate::joint::glass_keep_mm(t);
        let cols = panel.cols;
        let last = panel.flat_mm.len() - 1;
        let f = &panel.flat_mm;
        let node_corners = [
            (f[0], f[cols], f[1]),
            (f[cols - 1], f[2 * cols - 1], f[cols - 2]),
            (
                f[last + 1 - cols],
                f[last + 1 - 2 * cols],
                f[last + 2 - cols],
            ),
            (f[last], f[last - cols], f[last - 1]),
        ];
        let node_cuts = keep_off_nodes(&mut q, &node_corners, keep, spec.corner_clip_mm);
        let (edges, angles) = edges_and_corners(&q);
        let minx = q.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let miny = q.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        for p in q.iter_mut().chain(panel.flat_mm.iter_mut()) {
            p[0] -= minx;
            p[1] -= miny;
        }
        let outline: Vec<Vertex> = q.iter().map(|p| Vertex::new(p[0], p[1])).collect();
        let area = polygon_area(&outline);
        let (w, h) = (
            q.iter().map(|p| p[0]).fold(0.0, f64::max),
            q.iter().map(|p| p[1]).fold(0.0, f64::max),
        );
        // Curvature of the two mullions at the panel's corners.
        let gpos = |a: (usize, usize), s: i64| {
            web.offset(a.0, a.1, gi * s, gj * s)
                .and_then(|(x, y)| lifted(x, y))
        };
        let mut kappa: f64 = 0.0;
        for (di, dj) in [(0, 0), (gi, gj), (1, 0), (gi + 1, gj)] {
            if let Some((v, p)) = at(di, dj) {
                kappa = kappa.max(turning_curvature(gpos(v, -1), p, gpos(v, 1)));
            }
        }
        let bending_mm = spec.ply_thickness_mm.unwrap_or(spec.thickness_mm);
        let stress = e_mpa * 0.5 * bending_mm * 1e-3 * kappa;
        let ok = stress <= spec.max_bending_stress_mpa;
        if !ok {
            warnings.push(format!(
                "panel {id}: cold bending to radius {:.1} m stresses the glass to {stress:.1} MPa \
                 (limit {} MPa)",
                1.0 / kappa,
                spec.max_bending_stress_mpa
            ));
        }
        let corners = [(0, 0), (gi, gj), (gi + 1, gj), (1, 0)].map(|(di, dj)| {
            web.offset(i, j, di, dj)
                .map_or_else(String::new, |(a, b)| lamella_core::node_id(a, b))
        });
        infos.push(PanelInfo {
            id: id.clone(),
            corners,
            width_mm: w,
            height_mm: h,
            area_m2: area * 1e-6,
            mass_kg: area * 1e-6 * spec.thickness_mm * 1e-3 * mat.density_kg_m3,
            bend_radius_m: if kappa > 0.0 {
                1.0 / kappa
            } else {
                f64::INFINITY
            },
            bend_stress_mpa: stress,
            bend_ok: ok,
            min_corner_deg: sharpest,
            clipped_corners: clipped,
            node_cuts,
            grid_cols: panel.cols,
            grid_m: panel.grid_m,
            grid_flat_mm: panel.flat_mm,
            edge_bow_mm: edge_bow,
            in_plane_strain: panel.max_strain,
            edge_lengths_mm: edges,
            corner_angles_deg: angles,
            sticker_at_mm: {
                let k = q.len() as f64;
                [
                    q.iter().map(|p| p[0]).sum::<f64>() / k,
                    q.iter().map(|p| p[1]).sum::<f64>() / k,
                ]
            },
        });
        let part = Part {
            id: id.clone(),
            kind: PartKind::GlassPanel,
            family: "glass".into(),
            level: String::new(),
            material: spec.material.clone(),
            thickness_mm: spec.thickness_mm,
            outline,
            holes: Vec::new(),
            marks: Vec::new(),
            grain: Grain::Free,
            quantity: 1,
            source: lamella_core::node_id(i, j),
            datum_x_mm: 0.0,
            length_mm: w,
            width_mm: h,
            end_cuts_deg: [0.0, 0.0],
            span_s_mm: None,
            // Ordered, not cut here: heat-strengthened glass cannot be cut after its
            // treatment, so the glazier makes each panel to its own drawing (the panel's DXF
            // and schedules/glass_order.csv) and nests its float sheets itself.
            nested: false,
        };
        // No engraving: a mark on glass is a flaw it breaks from; its ID goes on a sticker
        // (schedules/glass_labels.csv).
        parts.push(part);
    }
    Ok((parts, infos))
}
