//! How true a strip curve is between its nodes (issue 15, item 5): what a flat slat cannot
//! follow, and where the curve leaves the web's own points.
//!
//! A straight, flat slat bends about its weak axis and twists, but it cannot bend in its own
//! plane. The node conditions make the curve's bending in that plane vanish at the nodes
//! only; between them the fit is free to bend sideways. Two figures say how far it does:
//!
//! * the **in-plane curvature**: the curvature vector's component along the slat's width
//!   direction in the web's frame (the web normal across the tangent for a standing A slat,
//!   the normal × tangent for a lying G slat, with the node normals interpolated as the
//!   strip model takes them). Integrated twice over a node span it gives the **in-plane
//!   bow**, the curve's sideways departure in the slat's plane from the chord between the
//!   two nodes: how far a slat would have to be forced across its own plane, or how far off
//!   the model is where the slat is not (κ·L²/8 for a constant curvature κ over length L);
//! * the **in-between deviation**: the distance from each in-between point of the web (the
//!   refined polyline's vertex between two nodes, where a mid-grid feature such as the
//!   crossing of a shifted geodesic sits) to the curve's point at that feature's parameter,
//!   which is where the hole is drilled.

use crate::strip_curve::StripCurve;
use crate::web::{Role, Vec3};

use super::{LamellaLine, StripOptions, StripWarning, WarningKind};

/// Samples per node span for the in-plane curvature: a node span is two quintic pieces,
/// whose curvature changes sign at most a few times within one.
const SAMPLES_PER_NODE_SPAN: usize = 32;

/// The figures of one strip curve between its nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Fidelity {
    /// Largest in-plane curvature along the curve (1/m), at parameter `in_plane_at`, whose
    /// nearest node is `in_plane_node`.
    pub in_plane_curvature_per_m: f64,
    pub in_plane_at: f64,
    pub in_plane_node: String,
    /// Largest in-plane bow over one node span (metres, see [`sideways_bow`]), and the nodes
    /// at either end of that span.
    pub in_plane_bow_m: f64,
    pub bow_span: (String, String),
    /// Largest distance (metres) from an in-between point to the curve's point at its
    /// parameter, and that point's ID (`None` for a line without in-between points).
    pub between_deviation_m: f64,
    pub between_point: Option<String>,
    /// How many in-between points were compared.
    pub between_compared: usize,
}

/// The web normal at `t` as the strip model takes it: the two nodes' normals of the span,
/// interpolated linearly in the parameter, unit length.
pub fn web_normal_at(curve: &StripCurve, line: &LamellaLine, t: f64) -> Vec3 {
    web_normal_in_span(curve, line, node_span(curve, t), t).normalize()
}

/// The node span `k` (between nodes `k` and `k + 1`) holding `t`, right limits at nodes.
pub fn node_span(curve: &StripCurve, t: f64) -> usize {
    let u = &curve.node_params;
    u.partition_point(|&x| x <= t).clamp(1, u.len() - 1) - 1
}

/// [`web_normal_at`] for a `t` already known to lie in node span `k`, not yet of unit length:
/// the sampling loops know their span (the search was a tenth of the strips' time), and a
/// frame's sign needs no unit normal.
/// A line with face normals (an edge band laid on the web) blends those: the slat's face is
/// square to them, and its frame and in-plane measures follow the face.
pub(crate) fn web_normal_in_span(curve: &StripCurve, line: &LamellaLine, k: usize, t: f64) -> Vec3 {
    let u = &curve.node_params;
    let w = ((t - u[k]) / (u[k + 1] - u[k])).clamp(0.0, 1.0);
    line.face_normal(k) * (1.0 - w) + line.face_normal(k + 1) * w
}

/// The signed in-plane curvature (1/m) at `t` (right limit at a knot); 0 where the curve
/// has no speed.
pub fn in_plane_curvature(curve: &StripCurve, line: &LamellaLine, t: f64) -> f64 {
    let d = curve.spline.derivs(t, false);
    in_plane_from(&d, web_normal_at(curve, line, t), line.role)
}

/// The in-plane curvature from the curve's derivatives `d` at a point and the web normal
/// `n` there.
fn in_plane_from(d: &[Vec3; 4], n: Vec3, role: Role) -> f64 {
    let speed2 = d[1].norm_squared();
    if !(speed2 > 0.0) {
        return 0.0;
    }
    let tt = d[1] / speed2.sqrt();
    // The curvature vector: the second derivative's part across the tangent, over speed².
    let kv = (d[2] - tt * d[2].dot(&tt)) / speed2;
    let Some(np) = (n - tt * n.dot(&tt)).try_normalize(1e-12) else {
        return 0.0;
    };
    let width = match role {
        Role::A => np,
        Role::G => np.cross(&tt),
    };
    kv.dot(&width)
}

/// Measures `curve` (fitted to `line`) between its nodes.
pub fn measure(curve: &StripCurve, line: &LamellaLine) -> Fidelity {
    let mut worst = (0.0f64, curve.spline.domain().0);
    let mut bow = (0.0f64, 0usize);
    let u = &curve.node_params;
    for k in 0..u.len().saturating_sub(1) {
        let (a, b) = (u[k], u[k + 1]);
        // Arc length and signed in-plane curvature along the span.
        let mut s_m = Vec::with_capacity(SAMPLES_PER_NODE_SPAN + 1);
        let mut kappa = Vec::with_capacity(SAMPLES_PER_NODE_SPAN + 1);
        let mut last: Option<Vec3> = None;
        let mut s_now = 0.0;
        for q in 0..=SAMPLES_PER_NODE_SPAN {
            // Just inside the span at its ends, so the samples are the span's own.
            let e = 1e-9 * (b - a);
            let t = (a + (b - a) * q as f64 / SAMPLES_PER_NODE_SPAN as f64).clamp(a + e, b - e);
            let d = curve.spline.derivs(t, false);
            let p = d[0];
            if let Some(l) = last {
                s_now += (p - l).norm();
            }
            last = Some(p);
            let kv = in_plane_from(
                &d,
                web_normal_in_span(curve, line, k, t).normalize(),
                line.role,
            );
            if kv.abs() > worst.0 {
                worst = (kv.abs(), t);
            }
            s_m.push(s_now);
            kappa.push(kv);
        }
        let d = sideways_bow(&s_m, &kappa);
        if d > bow.0 {
            bow = (d, k);
        }
    }
    let bow_span = match (line.nodes.get(bow.1), line.nodes.get(bow.1 + 1)) {
        (Some(a), Some(b)) => (a.id.clone(), b.id.clone()),
        _ => (String::new(), String::new()),
    };
    let mut between = (0.0f64, None::<String>);
    let mut compared = 0;
    for (k, p) in line.between.iter().enumerate() {
        let (Some(p), Some(&u)) = (p, curve.mid_params.get(k)) else {
            continue;
        };
        compared += 1;
        let d = (curve.spline.point(u) - p.position).norm();
        if d > between.0 || between.1.is_none() {
            between = (d, Some(p.id.clone()));
        }
    }
    Fidelity {
        in_plane_curvature_per_m: worst.0,
        in_plane_at: worst.1,
        in_plane_node: nearest_node(curve, line, worst.1),
        in_plane_bow_m: bow.0,
        bow_span,
        between_deviation_m: between.0,
        between_point: between.1,
        between_compared: compared,
    }
}

/// The largest sideways departure from the chord (metres) of a curve with in-plane
/// curvature `kappa` (1/m) at arc lengths `s_m`: the solution of δ″ = κ with δ = 0 at both
/// ends, by the trapezoidal rule twice.
pub fn sideways_bow(s_m: &[f64], kappa: &[f64]) -> f64 {
    let n = s_m.len().min(kappa.len());
    if n < 2 {
        return 0.0;
    }
    let (mut slope, mut delta) = (vec![0.0; n], vec![0.0; n]);
    for i in 1..n {
        let h = s_m[i] - s_m[i - 1];
        slope[i] = slope[i - 1] + 0.5 * h * (kappa[i] + kappa[i - 1]);
        delta[i] = delta[i - 1] + 0.5 * h * (slope[i] + slope[i - 1]);
    }
    let len = s_m[n - 1] - s_m[0];
    if !(len > 0.0) {
        return 0.0;
    }
    (0..n)
        .map(|i| (delta[i] - delta[n - 1] * (s_m[i] - s_m[0]) / len).abs())
        .fold(0.0, f64::max)
}

/// The ID of the node nearest to parameter `t`.
pub fn nearest_node(curve: &StripCurve, line: &LamellaLine, t: f64) -> String {
    let k = curve
        .node_params
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - t).abs().total_cmp(&(b.1 - t).abs()))
        .map_or(0, |(k, _)| k);
    line.nodes[k].id.clone()
}

/// Warnings for a curve that bends in the slat's plane or leaves an in-between point beyond
/// the limits of `opts`.
pub fn warnings(curve: &StripCurve, f: &Fidelity, opts: &StripOptions) -> Vec<StripWarning> {
    let (a, b) = curve.spline.domain();
    let mut out = Vec::new();
    if f.in_plane_bow_m > opts.max_in_plane_bow_m {
        out.push(StripWarning {
            kind: WarningKind::InPlane,
            t_start: a,
            t_end: b,
            worst: f.in_plane_bow_m,
            message: format!(
                "bows {:.1} mm in the slat's own plane between nodes {} and {} (limit {} mm; \
                 up to {:.3} 1/m near node {}): a flat slat will not follow the curve there",
                f.in_plane_bow_m * 1e3,
                f.bow_span.0,
                f.bow_span.1,
                opts.max_in_plane_bow_m * 1e3,
                f.in_plane_curvature_per_m,
                f.in_plane_node
            ),
        });
    }
    if let Some(id) = &f.between_point {
        if f.between_deviation_m > opts.max_between_deviation_m {
            out.push(StripWarning {
                kind: WarningKind::Between,
                t_start: a,
                t_end: b,
                worst: f.between_deviation_m,
                message: format!(
                    "passes {:.2} mm off the web's in-between point {id} where its feature \
                     is drilled (limit {} mm)",
                    f.between_deviation_m * 1e3,
                    opts.max_between_deviation_m * 1e3
                ),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::sideways_bow;

    fn samples(len: f64, n: usize, kappa: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let s: Vec<f64> = (0..=n).map(|i| len * i as f64 / n as f64).collect();
        let k = s.iter().map(|&x| kappa(x)).collect();
        (s, k)
    }

    /// A constant curvature κ over L departs κ·L²/8 from its chord at mid-span.
    #[test]
    fn constant_curvature_bows_by_the_sagitta() {
        let (s, k) = samples(0.3, 64, |_| 0.4);
        let exact = 0.4 * 0.3 * 0.3 / 8.0;
        assert!(
            (sideways_bow(&s, &k) - exact).abs() <= 1e-9,
            "{}",
            sideways_bow(&s, &k)
        );
    }

    /// κ = A·sin(2πs/L) gives δ = −A·(L/2π)²·sin(2πs/L): a bow of A·L²/4π², with the sign
    /// of the curvature kept (an S-curve departs less than its largest curvature says).
    #[test]
    fn an_s_curve_bows_as_its_closed_form() {
        let (a, len) = (0.6, 0.25);
        let tau = std::f64::consts::TAU;
        let (s, k) = samples(len, 400, |x| a * (tau * x / len).sin());
        let exact = a * len * len / (tau * tau);
        let got = sideways_bow(&s, &k);
        assert!((got - exact).abs() <= 1e-3 * exact, "{got} against {exact}");
    }
}
