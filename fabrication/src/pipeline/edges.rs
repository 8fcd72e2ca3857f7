//! Edge lamellas: bands along boundary planes through the A nodes on them (the bottom edge)
//! or through the A lamella ends continued to a plan edge (the top edge of a square crop).
//!
//! A top band along a far side of the square runs on past its first and last lamella ends to
//! the neighbouring sides: where the next side carries a band too, the two meet in a mitre
//! on the corner's bisector plane; otherwise (a side plane between modules) the band ends on
//! that side's plane. The end points are on the roof's section by the band's plane, taken from
//! the surrounding web: its A curves cross the plane beyond the square as well, and the point
//! where the section meets the neighbouring plane is interpolated from the four crossings
//! nearest to it (cubic in the distance to that plane, so it lies on both planes exactly).

use std::collections::BTreeMap;

use crate::slats::crop_planes;
use lamella_core::strip_curve::StripCurveOptions;
use lamella_core::strips::{
    FeatureKind, LamellaLine, LinePoint, Strip, StripOptions, StripSpec, build_strip, edge_line,
};
use lamella_core::{CropPlane, Role, Vec3, Web};

use super::{EDGE_PLANES, ON_PLANE_M, Surround};
use crate::FabricationError;
use crate::template::Template;
use lamella_core::strips::extend::{a_curve, plane_crossing, signed};

/// Whether a crop plane is one of the vertical planes through a plan polygon's edges.
pub(super) fn is_plan_edge(pl: &CropPlane) -> bool {
    pl.label.starts_with("plan edge")
}

/// Farthest (metres) a band end may be extrapolated past the last crossing of the section
/// with the band's plane when no crossing lies beyond the neighbouring plane.
const MAX_EXTRAPOLATION_M: f64 = 0.25;

/// Closest (metres) a featureless section point may come to a lamella end on the band: nearer
/// ones would make a needlessly short curve span.
const MIN_POINT_GAP_M: f64 = 0.05;

/// The edge lines of a web and what goes with them.
#[derive(Debug, Default)]
pub(super) struct EdgeLines {
    /// Lines with their IDs (`<prefix>-E-001`, …).
    pub lines: Vec<(LamellaLine, String)>,
    /// Edges asked for that got no lamella, and band ends not run on, with why.
    pub missing: Vec<String>,
    /// The planes a band that runs on to its neighbouring boundaries ends on, by strip ID.
    pub end_planes: BTreeMap<String, Vec<CropPlane>>,
}

/// The template's edge lamellas (`lamellas.g.edge_lamellas`: the first that many edges of
/// [`EDGE_PLANES`]). The bottom edge runs along the `bottom` boundary plane through the web
/// nodes on it; the top edge along the `top` plane through its nodes, or (a square crop in
/// plan) along each plan edge through the A lamella ends continued to it, one lamella per edge
/// of the square, run on to the neighbouring edges when a surrounding web is given. A lamella
/// needs at least three points on its plane.
pub(super) fn edge_lines(
    web: &Web,
    t: Option<&Template>,
    lines: &[(LamellaLine, String)],
    top: Option<(&Surround, &StripCurveOptions)>,
) -> EdgeLines {
    let mut out = EdgeLines::default();
    let Some(t) = t else { return out };
    let Some(g) = web.families().with_role(Role::G).first().copied() else {
        return out;
    };
    let a_points = |pl: &CropPlane, kind: FeatureKind| -> Vec<Vec3> {
        lines
            .iter()
            .filter(|(l, _)| l.role == Role::A)
            .flat_map(|(l, _)| &l.nodes)
            .filter(|p| p.feature == Some(kind) && signed(pl, &p.position).abs() <= ON_PLANE_M)
            .map(|p| p.position)
            .collect()
    };
    let plan_edges: Vec<CropPlane> = crop_planes(web.crop())
        .into_iter()
        .filter(is_plan_edge)
        .collect();
    // Which plan edges carry a band (enough lamella ends): their shared corners are mitred.
    let banded: Vec<bool> = plan_edges
        .iter()
        .map(|pl| {
            a_points(pl, FeatureKind::Edge).len() >= lamella_core::strips::lines::MIN_LINE_NODES
        })
        .collect();
    for label in EDGE_PLANES.iter().take(t.lamellas.g.edge_lamellas as usize) {
        let mut planes: Vec<(CropPlane, FeatureKind, Option<usize>)> = web
            .crop()
            .boundaries
            .iter()
            .filter(|p| p.label == *label)
            .map(|p| (p.clone(), FeatureKind::Node, None))
            .collect();
        if *label == "top" {
            planes.extend(
                plan_edges
                    .iter()
                    .enumerate()
                    .map(|(k, p)| (p.clone(), FeatureKind::Edge, Some(k))),
            );
        }
        let before = out.lines.len();
        let no_planes = planes.is_empty();
        for (pl, kind, edge) in planes {
            let id = format!("{}-E-{:03}", t.scenario.id_prefix, out.lines.len() + 1);
            let (extra, ends, short) = match (edge, top) {
                (Some(k), Some((s, curve))) if banded[k] => {
                    run_on(&plan_edges, &banded, k, &a_points(&pl, kind), s, curve)
                }
                _ => Default::default(),
            };
            if let Some(line) = edge_line(
                lines.iter().map(|(l, _)| l),
                &pl,
                ON_PLANE_M,
                g,
                out.lines.len(),
                &[kind],
                &extra,
            ) {
                if !ends.is_empty() {
                    out.end_planes.insert(id.clone(), ends);
                }
                for b in short {
                    out.missing.push(format!(
                        "edge lamella {id}: its end towards {b} stays at the last lamella end \
                         (neither the surrounding web's section within {:.2} m of that plane \
                         nor the web's boundary on it gives a point to end on)",
                        MAX_EXTRAPOLATION_M
                    ));
                }
                out.lines.push((line, id));
            }
        }
        if out.lines.len() == before && no_planes {
            // A user's web has no generator planes: say what would give it an edge lamella.
            out.missing.push(format!(
                "edge lamella along the {label} edge not built: the web has no boundary plane \
                 labelled `{label}` (give one as [[web.boundary]] with label = \"{label}\"); \
                 the outermost lamellas of each family form its edge"
            ));
        } else if out.lines.len() == before {
            out.missing.push(format!(
                "edge lamella along the {label} edge not built: fewer than three web nodes or \
                 lamella ends lie on any of its planes"
            ));
        }
    }
    out
}

/// Where the section of the surrounding web by plan edge `k` crosses the A curves: one point
/// per crossing of a surrounding A line's strip curve with the plane.
fn section_points(s: &Surround, pl: &CropPlane, curve: &StripCurveOptions) -> Vec<Vec3> {
    let mut out = Vec::new();
    for line in s.lines().iter().filter(|l| l.role == Role::A) {
        let d: Vec<f64> = line.nodes.iter().map(|p| signed(pl, &p.position)).collect();
        if !d.windows(2).any(|w| (w[0] < 0.0) != (w[1] < 0.0)) {
            continue;
        }
        let Ok(c) = a_curve(line, curve) else {
            continue;
        };
        for (k, w) in d.windows(2).enumerate() {
            if (w[0] < 0.0) == (w[1] < 0.0) {
                continue;
            }
            if let Some(t) = plane_crossing(&c, pl, c.node_params[k], c.node_params[k + 1]) {
                out.push(c.spline.point(t));
            }
        }
    }
    out
}

/// The featureless points that carry the band along plan edge `k` on past its lamella ends
/// `ends` to the neighbouring plan edges, the planes it then ends on (the neighbour's, or the
/// corner's bisector where the neighbour has a band too), and the neighbours it could not be
/// carried to safely (no section point near that plane and no web boundary on it): there it
/// ends at its last lamella end.
fn run_on(
    plan_edges: &[CropPlane],
    banded: &[bool],
    k: usize,
    ends: &[Vec3],
    s: &Surround,
    curve: &StripCurveOptions,
) -> (Vec<LinePoint>, Vec<CropPlane>, Vec<String>) {
    let n = plan_edges.len();
    let own = &plan_edges[k];
    let section = section_points(s, own, curve);
    let mut extra = Vec::new();
    let mut planes = Vec::new();
    let mut short = Vec::new();
    for nb in [(k + n - 1) % n, (k + 1) % n] {
        let b = &plan_edges[nb];
        // Section points by their distance to the neighbouring plane (negative inside).
        let last = ends
            .iter()
            .map(|p| signed(b, p))
            .fold(f64::NEG_INFINITY, f64::max);
        // The lamella ends, and the section points that are not one of them again.
        let mut pts: Vec<(f64, Vec3)> = ends
            .iter()
            .chain(
                section
                    .iter()
                    .filter(|p| ends.iter().all(|e| (*p - e).norm() > MIN_POINT_GAP_M)),
            )
            .map(|p| (signed(b, p), *p))
            .collect();
        pts.sort_by(|x, y| x.0.abs().total_cmp(&y.0.abs()));
        pts.truncate(4);
        let beyond = pts.iter().any(|q| q.0 >= 0.0);
        let end = if pts.len() < 2 || !beyond && pts[0].0.abs() > MAX_EXTRAPOLATION_M {
            boundary_point(&s.web, own, b)
        } else {
            lagrange_at_zero(&pts)
        };
        let Some(end) = end else {
            short.push(b.label.clone());
            continue;
        };
        // Section points between the last lamella end and the new end shape the band there.
        for p in &section {
            let d = signed(b, p);
            if d > last + MIN_POINT_GAP_M
                && d < -MIN_POINT_GAP_M
                && ends.iter().all(|e| (p - e).norm() > MIN_POINT_GAP_M)
            {
                extra.push(point(*p, format!("{}~{}", own.label, b.label)));
            }
        }
        extra.push(point(end, format!("{}|{}", own.label, b.label)));
        planes.push(if banded[nb] {
            // The corner's bisector: normal along the difference of the two outward normals.
            let m = (Vec3::from(own.normal) - Vec3::from(b.normal)).normalize();
            CropPlane {
                point: [end.x, end.y, end.z],
                normal: [m.x, m.y, m.z],
                label: format!("mitre {} / {}", own.label, b.label),
            }
        } else {
            b.clone()
        });
    }
    (extra, planes, short)
}

/// Where the web's boundary on plane `b` (its vertices glided onto it, e.g. a side plane
/// between modules) meets plane `own`: interpolated from the four boundary vertices nearest to
/// `own`, which must straddle it. `None` when `b` carries too few vertices there.
fn boundary_point(web: &Web, own: &CropPlane, b: &CropPlane) -> Option<Vec3> {
    let mut pts: Vec<(f64, Vec3)> = web
        .vertices()
        .filter(|(_, _, p)| signed(b, p).abs() <= ON_PLANE_M)
        .map(|(_, _, p)| (signed(own, &p), p))
        .collect();
    pts.sort_by(|x, y| x.0.abs().total_cmp(&y.0.abs()));
    pts.truncate(4);
    let straddles = pts.iter().any(|q| q.0 >= 0.0) && pts.iter().any(|q| q.0 < 0.0);
    if pts.len() < 2 || !straddles {
        return None;
    }
    lagrange_at_zero(&pts)
}

/// The point at distance 0 of the cubic (or lower) through `pts` (distance, point), if the
/// distances are distinct.
fn lagrange_at_zero(pts: &[(f64, Vec3)]) -> Option<Vec3> {
    let mut p = Vec3::zeros();
    for (i, (di, pi)) in pts.iter().enumerate() {
        let mut w = 1.0;
        for (j, (dj, _)) in pts.iter().enumerate() {
            if i != j {
                let den = di - dj;
                if den.abs() < 1e-9 {
                    return None;
                }
                w *= -dj / den;
            }
        }
        p += pi * w;
    }
    Some(p)
}

fn point(position: Vec3, id: String) -> LinePoint {
    LinePoint {
        vertex: (0, 0),
        id,
        position,
        normal: Vec3::z(),
        feature: None,
        asymptotic_dirs: Vec::new(),
    }
}

/// The strip of `line`: an edge band (a line with face normals) lies on the web, square to
/// its node axes, unless it would then bow in its own plane between nodes beyond the strips'
/// bound (a flat band will not follow that): it then stands square to its boundary plane,
/// and the note returned says so, with how far the A edges it bears on lie off its face.
pub(super) fn edge_band(
    id: &str,
    line: &LamellaLine,
    spec: &StripSpec,
    opts: &StripOptions,
) -> Result<(Strip, Option<String>), FabricationError> {
    let laid = build_strip(id, line, spec, opts)?;
    let bow = laid.fidelity.in_plane_bow_m;
    if !line.laid() || bow <= opts.max_in_plane_bow_m {
        return Ok((laid, None));
    }
    let square = LamellaLine {
        face_normals: Vec::new(),
        ..line.clone()
    };
    let strip = build_strip(id, &square, spec, opts)?;
    // The roll of the band's face against the web normal at its nodes.
    let roll = |k: usize| -> Option<f64> {
        let f = strip.side_frame(*strip.curve.node_params.get(k)?)?;
        let c = line.face_normals.get(k)?.dot(&f.across).abs().min(1.0);
        Some(c.acos().to_degrees())
    };
    let rolls: Vec<f64> = (0..line.nodes.len()).filter_map(roll).collect();
    let (lo, hi) = rolls
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &r| (a.min(r), b.max(r)));
    let note = format!(
        "edge lamella {id} stands square to its boundary plane, its faces {lo:.1}–{hi:.1}° off \
         square to the node axes and to the A edges it bears on: the A edges meet it along a \
         line, and tightened it twists that far at each node to bear flat (the bolt lengths \
         assume it does) unless wedge packers are fitted (then each bolt's grip grows by their \
         thickness); laid on the web it would bow {:.1} mm in its own plane between nodes {} \
         and {} (limit {:.1} mm)",
        bow * 1e3,
        laid.fidelity.bow_span.0,
        laid.fidelity.bow_span.1,
        opts.max_in_plane_bow_m * 1e3
    );
    Ok((strip, Some(note)))
}
