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
//! Cold bending (the `coldbend` module): the stress of the bent panel's curvatures, its bend
//! along the mullions and its twist together, as a plate, against the template's limit, with
//! t the ply thickness of a laminated panel (its plies bend on their own) or the panel's. The
//! mullions' radius at the corners (turning angle over edge length of the G polylines) is
//! reported beside it.

mod bent;
mod coldbend;
pub mod edges;
mod outline;
pub mod seats;
mod shape;
#[cfg(test)]
mod tests;

use crate::parts::{Grain, Part, PartKind, Vertex, polygon_area};
use lamella_core::{Role, Vec3};

use crate::FabricationError;
use crate::pipeline::StripSet;
use crate::template::{Panels, Template};
pub(crate) use outline::twice_signed_area;
pub use outline::{CORNER_TURN_DEG, corner_indices};
use outline::{clip_corners, edges_and_corners, inset, keep_off_nodes, min_corner_deg};

/// What the panel schedule reports about one panel.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelInfo {
    pub id: String,
    pub corners: [String; 4],
    pub width_mm: f64,
    pub height_mm: f64,
    pub area_m2: f64,
    pub mass_kg: f64,
    /// The G strips (mullions) along the panel's two sides: corners 0 → 1 and 3 → 2 (empty
    /// where a side has no strip).
    pub mullions: [String; 2],
    /// The mullions' smallest radius (m) at the panel's corners.
    pub bend_radius_m: f64,
    /// How far (mm) the bent panel's fourth corner lies off the plane of the other three.
    pub warp_mm: f64,
    /// The largest principal stress (MPa) at a face of a ply from the bent panel's shape,
    /// bending and twist together (see `coldbend`), and whether it is within the limit.
    pub bend_stress_mpa: f64,
    pub bend_ok: bool,
    /// The largest angle (degrees) between the bent panel and its mullions' outer faces
    /// along its two sides: the glass takes its own shape between the mullions, so its
    /// gaskets seat it at up to this slant (0 where a side has no mullion strip).
    pub seat_angle_deg: f64,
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
    /// How the panel stands on its setting blocks (see `seats`), where the glazing has
    /// carriers and the blocks can carry it.
    pub seating: Option<seats::Seating>,
}

/// Length (mm) of a polyline given by its points.
fn polyline_mm(pts: impl Iterator<Item = [f64; 2]>) -> f64 {
    let pts: Vec<[f64; 2]> = pts.collect();
    pts.windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

impl PanelInfo {
    /// The developed lengths (mm) of the panel's two mullion edges between the node axes
    /// (corners 0 → 1 and 3 → 2).
    pub fn side_lengths_mm(&self) -> [f64; 2] {
        let c = self.grid_cols.max(1);
        let col = |j: usize| polyline_mm(self.grid_flat_mm.iter().skip(j).step_by(c).copied());
        [col(0), col(c - 1)]
    }

    /// The developed lengths (mm) of the panel's two ends between the node axes (corners
    /// 0 → 3 and 1 → 2): the joints across, between the mullions.
    pub fn end_lengths_mm(&self) -> [f64; 2] {
        let c = self.grid_cols.max(1);
        let rows = self.grid_flat_mm.len() / c;
        let row = |k: usize| polyline_mm(self.grid_flat_mm[k * c..(k + 1) * c].iter().copied());
        [row(0), row(rows.saturating_sub(1))]
    }

    /// The corner nodes of the two ends, in the order of [`Self::end_lengths_mm`].
    pub fn end_edges(&self) -> [(String, String); 2] {
        let c = &self.corners;
        [(c[0].clone(), c[3].clone()), (c[1].clone(), c[2].clone())]
    }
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
    axes: &std::collections::BTreeMap<&str, (Vec3, Vec3)>,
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
    let nu = mat.poissons_ratio.unwrap_or(0.2);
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
        let (Some((va, pa)), Some((vc, pc)), Some((vb, pb)), Some((vd, pd))) =
            (at(0, 0), at(gi, gj), at(1, 0), at(gi + 1, gj))
        else {
            continue;
        };
        let id = format!("{}-P{:03}", t.scenario.id_prefix, infos.len() + 1);
        // The panel bent onto its two mullions (A to C and B to D); the chords between the
        // lifted nodes where a mullion span is not among the strips.
        let spans =
            bent::mullion_span(set, va, vc, lift_m).zip(bent::mullion_span(set, vb, vd, lift_m));
        let faces: Option<[Vec<Vec3>; 2]> = spans
            .as_ref()
            .map(|(a, b)| [&a.1, &b.1].map(|e| e.iter().map(|q| q.1).collect()));
        let mullions = spans.as_ref().map_or_else(Default::default, |(a, b)| {
            [a.0.to_string(), b.0.to_string()]
        });
        let (e1, e2) = match spans.map(|(a, b)| (a.1, b.1)) {
            Some((a, b)) => (
                a.into_iter().map(|q| q.0).collect(),
                b.into_iter().map(|q| q.0).collect(),
            ),
            None => {
                let line = |p: Vec3, q: Vec3| -> Vec<Vec3> {
                    (0..=bent::FACETS_PER_EDGE)
                        .map(|k| p + (q - p) * (k as f64 / bent::FACETS_PER_EDGE as f64))
                        .collect()
                };
                (line(pa, pc), line(pb, pd))
            }
        };
        let Some(mut panel) = bent::bend(&e1, &e2) else {
            warnings.push(format!("panel {id}: degenerate corners; left out"));
            continue;
        };
        // Every panel is drawn as seen from outside (from the mullions' outer side): where
        // the development lays it the other way up, it is mirrored.
        if let Some(f) = &faces {
            let (g, fl, c) = (&panel.grid_m, &panel.flat_mm, panel.cols);
            let up = (g[1] - g[0]).cross(&(g[c] - g[0])).dot(&f[0][0]);
            let flat = (fl[1][0] - fl[0][0]) * (fl[c][1] - fl[0][1])
                - (fl[1][1] - fl[0][1]) * (fl[c][0] - fl[0][0]);
            if up * flat < 0.0 {
                for p in &mut panel.flat_mm {
                    p[0] = -p[0];
                }
            }
        }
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
        if outline::twice_signed_area(&poly) < 0.0 {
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
        // The node bolts stand on their hinge axes, which lean up to a few degrees off the
        // web normal the grid's corners are lifted along: at the glass that is millimetres.
        // Each axis's nearest point to its corner, taken into the flat through the grid's
        // two edges from the corner.
        let g = &panel.grid_m;
        let on_axis = |node: (usize, usize), k: usize, ka: usize, kb: usize| -> [f64; 2] {
            let Some(&(p, axis)) = axes.get(lamella_core::node_id(node.0, node.1).as_str()) else {
                return f[k];
            };
            let Some(a) = axis.try_normalize(1e-12) else {
                return f[k];
            };
            let d = (p + a * (g[k] - p).dot(&a) - g[k]) * 1e3;
            let (ea, eb) = (g[ka] - g[k], g[kb] - g[k]);
            let (aa, ab, bb) = (ea.dot(&ea), ea.dot(&eb), eb.dot(&eb));
            let det = aa * bb - ab * ab;
            if !(det > 0.0) {
                return f[k];
            }
            let (da, db) = (d.dot(&ea) * 1e-3, d.dot(&eb) * 1e-3);
            let (x, y) = ((da * bb - db * ab) / det, (db * aa - da * ab) / det);
            [
                f[k][0] + x * (f[ka][0] - f[k][0]) + y * (f[kb][0] - f[k][0]),
                f[k][1] + x * (f[ka][1] - f[k][1]) + y * (f[kb][1] - f[k][1]),
            ]
        };
        let node_corners = [
            (va, 0, cols, 1),
            (vb, cols - 1, 2 * cols - 1, cols - 2),
            (vc, last + 1 - cols, last + 1 - 2 * cols, last + 2 - cols),
            (vd, last, last - cols, last - 1),
        ]
        .map(|(v, k, ka, kb)| (on_axis(v, k, ka, kb), f[ka], f[kb]));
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
        let Some(cold) = coldbend::cold_bend(&panel.grid_m, cols, e_mpa, nu, bending_mm) else {
            warnings.push(format!("panel {id}: degenerate bent surface; left out"));
            continue;
        };
        let seat = faces.map_or(0.0, |f| coldbend::seat_angle_deg(&panel.grid_m, cols, &f));
        let stress = cold.stress_mpa;
        let ok = stress <= spec.max_bending_stress_mpa;
        if !ok {
            warnings.push(format!(
                "panel {id}: cold bending (mullion radius {:.1} m, a corner {:.0} mm out of \
                 plane) stresses the glass to {stress:.1} MPa (limit {} MPa)",
                1.0 / kappa,
                cold.warp_mm,
                spec.max_bending_stress_mpa
            ));
        }
        let corners = [(0, 0), (gi, gj), (gi + 1, gj), (1, 0)].map(|(di, dj)| {
            web.offset(i, j, di, dj)
                .map_or_else(String::new, |(a, b)| lamella_core::node_id(a, b))
        });
        let info = PanelInfo {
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
            mullions,
            warp_mm: cold.warp_mm,
            seat_angle_deg: seat,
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
            seating: None,
        };
        let marks = edge_notes(&info, &q);
        infos.push(info);
        let part = Part {
            id: id.clone(),
            kind: PartKind::GlassPanel,
            family: "glass".into(),
            level: String::new(),
            material: spec.material.clone(),
            thickness_mm: spec.thickness_mm,
            outline,
            holes: Vec::new(),
            marks,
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

/// Height (mm) of the notes naming a glass panel's edges in its DXF, how far inside the edge
/// their baseline runs, and the shortest edge (mm) that gets one.
const EDGE_NOTE_MM: f64 = 25.0;
const EDGE_NOTE_INSET_MM: f64 = 15.0;
const EDGE_NOTE_MIN_EDGE_MM: f64 = 400.0;

/// Notes on a panel's DXF (`INFO`, not cut) naming each long edge, along it just inside: the
/// mullion that clamps it or an end joint. Corner cuts and short edges are left to the
/// drawing; a note longer than its edge is left out.
fn edge_notes(info: &PanelInfo, q: &[[f64; 2]]) -> Vec<crate::parts::Mark> {
    edges::panel_edges(q, info)
        .into_iter()
        .filter(|e| e.length_mm >= EDGE_NOTE_MIN_EDGE_MM)
        .filter_map(|e| {
            let text = match e.role {
                edges::EdgeRole::Mullion(s) => match info.mullions.get(s) {
                    Some(m) if !m.is_empty() => format!("clamped on mullion {m}"),
                    _ => "clamped on its mullion".to_string(),
                },
                edges::EdgeRole::End => "end joint, sealed".to_string(),
                edges::EdgeRole::Cut => return None,
            };
            let (a, b) = (e.run[0], e.run[e.run.len() - 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l = dx.hypot(dy);
            let wide = 0.6 * EDGE_NOTE_MM * text.chars().count() as f64;
            if !(l > wide) {
                return None;
            }
            // The outline runs counter-clockwise: the inside is to the left of the edge.
            let (t, left) = ([dx / l, dy / l], [-dy / l, dx / l]);
            // Upright: read left to right, the inside then above or below the baseline.
            let (t, up) = if t[0] < -1e-9 || (t[0].abs() <= 1e-9 && t[1] < 0.0) {
                ([-t[0], -t[1]], -1.0)
            } else {
                (t, 1.0)
            };
            // The baseline EDGE_NOTE_INSET_MM inside; letters grow away from the edge.
            let off = if up > 0.0 {
                EDGE_NOTE_INSET_MM
            } else {
                EDGE_NOTE_INSET_MM + EDGE_NOTE_MM
            };
            Some(crate::parts::Mark::Note {
                at: [
                    e.mid[0] + left[0] * off - 0.5 * wide * t[0],
                    e.mid[1] + left[1] * off - 0.5 * wide * t[1],
                ],
                height_mm: EDGE_NOTE_MM,
                angle_deg: t[1].atan2(t[0]).to_degrees(),
                text,
            })
        })
        .collect()
}
