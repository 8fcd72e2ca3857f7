//! A lamellas continued from a square crop's staircase of nodes to the square's plan edges.
//!
//! A square in plan cuts a rotational web between its nodes, so the last node of an A line
//! lies up to a grid span inside the square's edge and the roof edge would be ragged. The
//! surrounding web (the same surface grown past the square and made exact the same way, by the
//! fabrication pipeline's `strip_web`) carries every A line on; where the line's C3 strip curve in that web
//! meets the vertical plane of a plan edge, the lamella ends, and that point becomes the
//! line's last node with feature [`FeatureKind::Edge`]: an A lamella end bolted to the edge
//! lamella that runs along the plan edge.

use crate::strip_curve::{StripCurve, StripCurveOptions, fit_strip_curve};
use crate::strips::{FeatureKind, LamellaLine, LinePoint};
use crate::{CropPlane, Role, Vec3, VertexTag, Web};

/// How far (metres) a vertex may lie past a plan edge and still count as inside: the
/// generators place vertices to rounding.
const INSIDE_TOL_M: f64 = 1e-9;

/// Shortest continuation (metres) worth a node of its own: a line that already ends this
/// close to a plan edge keeps its end (the end cut then follows the edge).
const MIN_CONTINUATION_M: f64 = 0.02;

/// Bisection steps for the crossing parameter: 60 halvings of a span of about 1 take it to
/// rounding.
const BISECTION_STEPS: usize = 60;

/// The web around a cropped web, with the grid offset from the cropped web's indices to its
/// own (`surround index = index + offset`).
#[derive(Debug, Clone)]
pub struct Surround {
    pub web: Web,
    pub offset: (i64, i64),
    /// Its lamella lines (taken once: every continuation and band end looks along them).
    lines: Vec<LamellaLine>,
}

impl Surround {
    pub fn new(web: Web, offset: (i64, i64)) -> Self {
        Surround {
            lines: crate::strips::lamella_lines(&web),
            web,
            offset,
        }
    }

    /// The lamella lines of the surrounding web.
    pub fn lines(&self) -> &[LamellaLine] {
        &self.lines
    }
}

/// Continues the A lines of `lines` (taken from the cropped web) that end short of a plan
/// edge in `plan_edges`, at either end; returns a note for every line that could not be
/// continued although its end lies inside the square.
pub fn continue_to_plan_edges(
    lines: &mut [LamellaLine],
    surround: &Surround,
    plan_edges: &[CropPlane],
    curve: &StripCurveOptions,
) -> Vec<String> {
    let mut notes = Vec::new();
    for line in lines.iter_mut().filter(|l| l.role == Role::A) {
        for reversed in [false, true] {
            if reversed {
                reverse(line);
            }
            if let Err(Some(why)) = continue_end(line, surround, plan_edges, curve) {
                let end = line.nodes.last().map_or("", |p| p.id.as_str());
                notes.push(format!("A line through {end}: {why}"));
            }
            if reversed {
                reverse(line);
            }
        }
    }
    notes
}

fn reverse(line: &mut LamellaLine) {
    line.nodes.reverse();
    line.between.reverse();
}

/// Distance (metres) of `p` from `pl`, positive on the side its normal points to.
pub fn signed(pl: &CropPlane, p: &Vec3) -> f64 {
    (p - Vec3::from(pl.point)).dot(&Vec3::from(pl.normal))
}

/// The C3 strip curve of an A line (of the surrounding web).
pub fn a_curve(
    line: &LamellaLine,
    curve: &StripCurveOptions,
) -> Result<StripCurve, crate::WebError> {
    let pos: Vec<Vec3> = line.nodes.iter().map(|n| n.position).collect();
    let nrm: Vec<Vec3> = line.nodes.iter().map(|n| n.normal).collect();
    fit_strip_curve(&pos, &nrm, Role::A, &line.in_between(), curve)
}

/// The parameter in `[a, b]` where curve `c` crosses `pl`, when `c(a)` and `c(b)` lie on
/// opposite sides of it (bisection to rounding).
pub fn plane_crossing(c: &StripCurve, pl: &CropPlane, a: f64, b: f64) -> Option<f64> {
    let f = |t: f64| signed(pl, &c.spline.point(t));
    let neg_a = f(a) < 0.0;
    if neg_a == (f(b) < 0.0) {
        return None;
    }
    let (mut lo, mut hi) = (a, b);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == neg_a {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Continues the line at its last node. `Err(None)`: nothing to continue (the line ends on
/// another boundary or on the plan edge already); `Err(Some(why))`: it should have been.
fn continue_end(
    line: &mut LamellaLine,
    s: &Surround,
    plan_edges: &[CropPlane],
    curve: &StripCurveOptions,
) -> Result<(), Option<String>> {
    let m = line.nodes.len();
    let (p, q) = (&line.nodes[m - 1], &line.nodes[m - 2]);
    let step = (
        (p.vertex.0 as i64 - q.vertex.0 as i64).signum(),
        (p.vertex.1 as i64 - q.vertex.1 as i64).signum(),
    );
    let start = (
        p.vertex.0 as i64 + s.offset.0,
        p.vertex.1 as i64 + s.offset.1,
    );
    let at = |v: (i64, i64)| -> Option<Vec3> {
        let (i, j) = (usize::try_from(v.0).ok()?, usize::try_from(v.1).ok()?);
        s.web.position(i, j)
    };
    // Walk the surrounding grid on from the end until a vertex lies past a plan edge; another
    // node inside the square first means the line ends on some other boundary.
    let mut prev = start;
    let mut prev_pos = at(start).ok_or(None)?;
    let plane = loop {
        let next = (prev.0 + step.0, prev.1 + step.1);
        let pos = at(next).ok_or(None)?;
        let crossed = plan_edges
            .iter()
            .filter(|pl| signed(pl, &pos) > INSIDE_TOL_M)
            .map(|pl| {
                let (a, b) = (signed(pl, &prev_pos), signed(pl, &pos));
                (pl, a / (a - b))
            })
            .min_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((pl, _)) = crossed {
            break pl;
        }
        let (i, j) = (next.0 as usize, next.1 as usize);
        if matches!(s.web.tag(i, j), None | Some(VertexTag::Node { .. })) {
            return Err(None);
        }
        (prev, prev_pos) = (next, pos);
    };
    if signed(plane, &p.position).abs() < MIN_CONTINUATION_M {
        return Err(None);
    }
    // The same line in the surrounding web, and its node after `start` in walking direction.
    let start_u = (start.0 as usize, start.1 as usize);
    let (sl, k) = s
        .lines
        .iter()
        .filter(|l| l.family == line.family)
        .find_map(|l| {
            let k = l.nodes.iter().position(|n| n.vertex == start_u)?;
            Some((l, k))
        })
        .ok_or_else(|| Some("not found in the surrounding web".to_string()))?;
    let ahead = |n: &LinePoint| {
        let d = (n.vertex.0 as i64 - start.0, n.vertex.1 as i64 - start.1);
        d.0 * step.0 + d.1 * step.1 > 0
    };
    let (k1, span) = if sl.nodes.get(k + 1).is_some_and(ahead) {
        (k + 1, k)
    } else if k > 0 && ahead(&sl.nodes[k - 1]) {
        (k - 1, k - 1)
    } else {
        return Err(Some("the surrounding web ends before the plan edge".into()));
    };
    let c = a_curve(sl, curve).map_err(|e| Some(format!("surrounding curve: {e}")))?;
    let (ta, tb) = (c.node_params[k], c.node_params[k1]);
    // The end node lies inside the square (see above), so a crossing leaves it.
    let t = plane_crossing(&c, plane, ta, tb).ok_or_else(|| {
        Some(format!(
            "its curve does not cross the {} plane in the last span",
            plane.label
        ))
    })?;
    let w = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
    let normal = (sl.nodes[k].normal * (1.0 - w) + sl.nodes[k1].normal * w).normalize();
    // The A-edge midpoint of that span, when it lies before the crossing, shapes the curve
    // (no feature: no lamella of the cropped web passes it).
    let mid = sl.between.get(span).cloned().flatten().filter(|_| {
        let tm = c.mid_params[span];
        (tm - ta) / (tb - ta) < w
    });
    let vertex = p.vertex;
    let id = format!("{}-{}e", p.id, line.family.name());
    line.between.push(mid.map(|b| LinePoint {
        vertex,
        feature: None,
        ..b
    }));
    line.nodes.push(LinePoint {
        vertex,
        id,
        position: c.spline.point(t),
        normal,
        feature: Some(FeatureKind::Edge),
        asymptotic_dirs: Vec::new(),
    });
    debug_assert!(signed(plane, &line.nodes[m].position).abs() < 1e-9);
    Ok(())
}
