//! The frame of a strip at a parameter: the curve's Frenet frame with its signs fixed by
//! the web, and the width direction of the twisted model.

use super::fidelity::{node_span, web_normal_in_span};
use super::{LamellaLine, StripModel};
use crate::families::Role;
use crate::strip_curve::{StripCurve, frame_from};
use crate::web::Vec3;

/// The frame of a strip at one parameter, with signs fixed by the web (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideFrame {
    pub point: Vec3,
    /// Unit tangent.
    pub t: Vec3,
    /// Unit normal of the slat's plane (± principal normal).
    pub across: Vec3,
    /// Unit direction across the strip (± binormal), towards the positive side.
    pub width_dir: Vec3,
    pub kappa: f64,
    pub tau: f64,
    /// Ruling scaled to unit component along `width_dir`: `width_dir + (±τ/κ)·t`.
    pub ruling: Vec3,
}

impl SideFrame {
    /// Angle between the developable's ruling and the binormal (degrees): `atan |τ/κ|`, 90°
    /// where the curve is straight.
    pub fn ruling_angle_deg(&self) -> f64 {
        if self.kappa == 0.0 {
            90.0
        } else {
            self.ruling_ratio().atan().to_degrees()
        }
    }

    /// `|τ/κ|`, which grows with [`Self::ruling_angle_deg`] (infinite where straight).
    pub(super) fn ruling_ratio(&self) -> f64 {
        if self.kappa == 0.0 {
            f64::INFINITY
        } else {
            (self.tau / self.kappa).abs()
        }
    }
}

pub(super) fn side_frame(
    curve: &StripCurve,
    line: &LamellaLine,
    t: f64,
    model: StripModel,
) -> Option<SideFrame> {
    let span = (node_span(curve, t), curve.spline.span(t, false));
    side_frame_in(curve, line, t, span, model)
}

/// [`side_frame`] at a `t` known to lie in node span `k` and knot span `s`.
pub(super) fn side_frame_in(
    curve: &StripCurve,
    line: &LamellaLine,
    t: f64,
    (k, s): (usize, usize),
    model: StripModel,
) -> Option<SideFrame> {
    let n = web_normal_in_span(curve, line, k, t);
    let d = curve.spline.derivs_in(s, t);
    let f = frame_from(&d);
    if model == StripModel::Twisted || f.is_none() {
        let n = n.normalize();
        // A straight piece: no Frenet frame; the web normal fixes the strip's plane.
        let d1 = d[1];
        if !(d1.norm() > 0.0) {
            return None;
        }
        let tt = d1.normalize();
        let np = (n - tt * n.dot(&tt)).normalize();
        let width_dir = match line.role {
            Role::A => np,
            Role::G => np.cross(&tt),
        };
        return Some(SideFrame {
            point: d[0],
            t: tt,
            across: width_dir.cross(&tt),
            width_dir,
            kappa: f.map_or(0.0, |f| f.kappa),
            tau: f.map_or(0.0, |f| f.tau),
            ruling: width_dir,
        });
    }
    let f = f?;
    let positive = match line.role {
        Role::A => n,
        Role::G => n.cross(&f.t),
    };
    let s = if f.b.dot(&positive) < 0.0 { -1.0 } else { 1.0 };
    let ratio = s * f.tau / f.kappa;
    Some(SideFrame {
        point: f.point,
        t: f.t,
        across: f.n * s,
        width_dir: f.b * s,
        kappa: f.kappa,
        tau: f.tau,
        ruling: f.b * s + f.t * ratio,
    })
}

/// The width direction of the twisted model from an already computed frame (see
/// [`side_frame`]): the web normal across the tangent (A) or the web normal × tangent (G).
pub(super) fn twisted_width_dir(
    curve: &StripCurve,
    line: &LamellaLine,
    f: &SideFrame,
    t: f64,
    (span_start, k): (f64, usize),
) -> Vec3 {
    // At a span start the web normal is the right limit, as in the frame sampling; knot
    // span ends are inside node span `k` or at its end, where both spans give that node's.
    // The blend of unit node normals needs no normalizing: only its part across the
    // tangent is used, and that is normalized.
    let n = web_normal_in_span(curve, line, k, t.max(span_start));
    let np = (n - f.t * n.dot(&f.t)).normalize();
    match line.role {
        Role::A => np,
        Role::G => np.cross(&f.t),
    }
}
