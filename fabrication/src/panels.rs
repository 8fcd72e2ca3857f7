//! Glass panels of the facade: one between every two neighbouring geodesic mullions per node
//! span, developed flat and checked for cold bending.
//!
//! Between the G polylines through `P` and `P + (1, 0)` (grid indices), the panel over the
//! span from `P` to `P + g` (g the G step) has the corners `P`, `P + g`, `P + g + (1, 0)`,
//! `P + (1, 0)`: two web triangles sharing the edge `P + (1, 0)`–`P + g`. Unfolding both
//! triangles into one plane about that edge is an isometry of each triangle, so the flat
//! trapezoid has the true edge lengths of the mullion axes. It is then inset by the template's
//! edge clearance.
//!
//! Cold bending: the panel is bent along its mullions to their curvature κ (turning angle over
//! edge length of the G polylines at its corners); the bending stress is `E·(t/2)·κ`, against
//! the template's limit, with t the ply thickness of a laminated panel (its plies bend on
//! their own) or the panel's.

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
    /// Where the sticker label goes (mm, in the panel's DXF frame): glass is not engraved.
    pub sticker_at_mm: [f64; 2],
    /// The panel's four corners (in the order of `corners`) on its mid-plane in space
    /// (metres: the web nodes lifted along the web normal to the glass), and where the
    /// development puts them in the DXF frame (mm). The flat panel is the two triangles
    /// (corners 0, 3, 1) and (3, 2, 1) unfolded about their shared edge: the 3D model maps its
    /// outline back onto them.
    pub corners_m: [Vec3; 4],
    pub flat_corners_mm: [[f64; 2]; 4],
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
/// cut reaches at most 40 % along either edge of the corner.
fn clip_corners(q: &mut Vec<[f64; 2]>, clip_mm: f64) -> usize {
    if !(clip_mm > 0.0) {
        return 0;
    }
    let n = q.len();
    let mut out = Vec::with_capacity(n + 4);
    let mut clipped = 0;
    for k in 0..n {
        let (p, a, b) = (q[(k + n - 1) % n], q[k], q[(k + 1) % n]);
        let (u, v) = ([p[0] - a[0], p[1] - a[1]], [b[0] - a[0], b[1] - a[1]]);
        let (lu, lv) = (u[0].hypot(u[1]), v[0].hypot(v[1]));
        let cos = ((u[0] * v[0] + u[1] * v[1]) / (lu * lv)).clamp(-1.0, 1.0);
        let angle = cos.acos();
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

/// Third vertex of a triangle with base from (0,0) to (d,0), sides `ra`, `rb`, on the side
/// `sign` (±1) of the base.
fn apex(d: f64, ra: f64, rb: f64, sign: f64) -> [f64; 2] {
    let x = (ra * ra - rb * rb + d * d) / (2.0 * d);
    let y = (ra * ra - x * x).max(0.0).sqrt();
    [x, sign * y]
}

/// Insets a convex counter-clockwise polygon by `d` (mm); `None` if it collapses.
fn inset(p: &[[f64; 2]], d: f64) -> Option<Vec<[f64; 2]>> {
    let n = p.len();
    let lines: Vec<([f64; 2], [f64; 2])> = (0..n)
        .map(|k| {
            let (a, b) = (p[k], p[(k + 1) % n]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l = (dx * dx + dy * dy).sqrt();
            let (nx, ny) = (-dy / l, dx / l); // inward for CCW
            ([a[0] + nx * d, a[1] + ny * d], [dx, dy])
        })
        .collect();
    let mut out = Vec::new();
    for k in 0..n {
        let (p1, d1) = lines[(k + n - 1) % n];
        let (p2, d2) = lines[k];
        let det = d1[0] * d2[1] - d1[1] * d2[0];
        if det.abs() < 1e-12 {
            return None;
        }
        let t = ((p2[0] - p1[0]) * d2[1] - (p2[1] - p1[1]) * d2[0]) / det;
        out.push([p1[0] + d1[0] * t, p1[1] + d1[1] * t]);
    }
    let area: f64 = (0..n)
        .map(|k| out[k][0] * out[(k + 1) % n][1] - out[(k + 1) % n][0] * out[k][1])
        .sum();
    (area > 0.0).then_some(out)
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
        // Unfold: A = P at the origin, C = P + g along x, B = P + (1, 0) below, D beyond BC.
        let d_ac = (pc - pa).norm() * 1e3;
        let b2 = apex(d_ac, (pb - pa).norm() * 1e3, (pb - pc).norm() * 1e3, -1.0);
        // D from B and C: rotate into the frame of BC.
        let c2 = [d_ac, 0.0];
        let (ex, ey) = (c2[0] - b2[0], c2[1] - b2[1]);
        let l_bc = (ex * ex + ey * ey).sqrt();
        // A's side of the line BC; D goes to the other side.
        let side_a = (ex * (0.0 - b2[1]) - ey * (0.0 - b2[0])).signum();
        let dl = apex(
            l_bc,
            (pd - pb).norm() * 1e3,
            (pd - pc).norm() * 1e3,
            -side_a,
        );
        let (ux, uy) = (ex / l_bc, ey / l_bc);
        let d2 = [
            b2[0] + dl[0] * ux - dl[1] * uy,
            b2[1] + dl[0] * uy + dl[1] * ux,
        ];
        // Counter-clockwise: B, D, C, A (D lies on the far side of BC from A).
        let mut flat_corners = [[0.0, 0.0], c2, d2, b2];
        let mut poly = vec![b2, d2, c2, [0.0, 0.0]];
        let area0: f64 = (0..4)
            .map(|k| poly[k][0] * poly[(k + 1) % 4][1] - poly[(k + 1) % 4][0] * poly[k][1])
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
            for p in &mut flat_corners {
                *p = [p[0] * c + p[1] * s, -p[0] * s + p[1] * c];
            }
        }
        let sharpest = min_corner_deg(&q);
        let clipped = clip_corners(&mut q, spec.corner_clip_mm);
        let minx = q.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
        let miny = q.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        for p in q.iter_mut().chain(flat_corners.iter_mut()) {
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
            corners_m: [pa, pc, pd, pb],
            flat_corners_mm: flat_corners,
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
