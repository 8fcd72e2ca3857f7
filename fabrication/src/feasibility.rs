//! Can each slat be bent onto its strip? The stresses of forcing a straight, flat slat through
//! its node axes, measured along the whole slat (not only at the nodes), before anything is cut.
//!
//! The slat's plane is the one the node axes fix: it holds the curve's tangent and the web
//! normal (a standing A slat) or is normal to the web normal (a lying G slat); between nodes the
//! node axes turn evenly with arc length. Along the curve, with `t` the tangent,
//! `w` the width direction in the slat's plane and `a = w × t` the plane's normal:
//!
//! * weak-axis bending: curvature `κ_w = t′ · a`, stress `E · h/2 · κ_w` (h the thickness);
//! * twist: the plane's rotation about the curve `θ′ = w′ · a` (the geodesic torsion of the
//!   node-axis frame, not the Frenet torsion, which blows up where an A curve inflects), with
//!   the shear `G · h · θ′` and the edge stress of a wide twisted strip `E · θ′² · b² / 12`
//!   (b the width: the edges are stretched along the longer helices);
//! * in-plane (strong-axis) curvature `κ_s = t′ · w`, which a flat slat cannot follow: its
//!   stress `E · b/2 · κ_s` says how far the strip curve is from one a real slat takes.
//!
//! A compact bar (narrower than [`COMPACT_RATIO`] × its depth: the facade's 60 × 50 mm
//! mullions) is bent in the shop about its weak axis to the radius the cut list gives, so
//! its weak-axis figure is the forming, not a stress it keeps; what is sprung on site is its
//! in-plane bending (which a bar, unlike a flat slat, does follow) and its twist, and its
//! von Mises stress is of those. A hollow one twists as a closed tube, with the shear
//! `G · θ′ · 2A_m / p` (A_m the area and p the perimeter inside the wall's mid-line) and no
//! edge stress.
//!
//! Units: metres and 1/m along the curve, MPa for stresses, mm in the schedule.

use lamella_core::Vec3;
use lamella_core::strips::Strip;

use crate::pipeline::{COMPACT_RATIO, StripSet};
use crate::slats::Slat;
use crate::template::{MaterialKind, Template};

/// Curvatures and twist rates (1/m) below this are the central differences' rounding, not the
/// slat's shape: a new maximum moves the reported place only by more than this.
const NOISE_PER_M: f64 = 1e-6;

/// Samples along a slat: enough to see a node span's curvature several times over.
const SAMPLES_PER_SPAN: usize = 24;

/// The bending figures of one slat.
#[derive(Debug, Clone, PartialEq)]
pub struct SlatStress {
    pub slat: String,
    pub material: String,
    /// Weak-axis bending: largest curvature (1/m), where (mm along the slat), stress (MPa).
    pub weak_curvature_per_m: f64,
    pub weak_at_mm: f64,
    pub bending_mpa: f64,
    /// Largest twist rate (rad/m), where, and the shear and edge stresses it gives (MPa; shear
    /// `None` without a shear modulus for a grained material).
    pub twist_per_m: f64,
    pub twist_at_mm: f64,
    pub shear_mpa: Option<f64>,
    pub edge_mpa: f64,
    /// Largest bending plus edge stress and its von Mises combination with the shear (MPa).
    pub combined_mpa: f64,
    pub von_mises_mpa: f64,
    /// Largest in-plane curvature (1/m) and the strong-axis stress following it would take.
    pub in_plane_curvature_per_m: f64,
    pub in_plane_mpa: f64,
    /// The material's strength (MPa), when the system gives one.
    pub strength_mpa: Option<f64>,
    /// A compact bar, shop-bent about its weak axis: `bending_mpa` is what that forming
    /// would take sprung, and `combined_mpa` and `von_mises_mpa` are of the in-plane bending
    /// and twist sprung on site (a bar follows its curve in its plane).
    pub bar: bool,
}

/// How a slat's section carries bending and twist.
#[derive(Debug, Clone, Copy)]
enum Shape {
    /// A flat strip: bends about its weak axis only.
    Strip,
    /// A compact bar, solid or with walls this thick (mm).
    Bar { wall_mm: Option<f64> },
}

impl SlatStress {
    /// Von Mises stress over strength (`None` without a strength).
    pub fn utilisation(&self) -> Option<f64> {
        self.strength_mpa.map(|s| self.von_mises_mpa / s)
    }
}

/// The node axis at `t`: the web normals of the span's two nodes, turned into each other at a
/// constant rate per arc length (a slat twists evenly between two bolts; interpolating by the
/// curve parameter instead put a 17 % peak into the twist of a helix, whose rate is constant).
fn node_axis(strip: &Strip, t: f64) -> Vec3 {
    let u = &strip.curve.node_params;
    let k = u.partition_point(|&x| x <= t).clamp(1, u.len() - 1) - 1;
    // The share of the span's arc length up to `t`, from the chords either side of it: a span
    // between two nodes bends little, so the chords sum to its arc length within a fraction of
    // a per cent, and the weight is exact at both nodes.
    let c = &strip.curve.spline;
    let p = c.point(t.clamp(u[k], u[k + 1]));
    let (before, after) = ((p - c.point(u[k])).norm(), (c.point(u[k + 1]) - p).norm());
    let w = if before + after > 0.0 {
        before / (before + after)
    } else {
        0.0
    };
    // A band laid on the web turns with its face normals, not its curve's plane normals.
    let line = &strip.line;
    let (a, b) = (
        line.face_normal(k).normalize(),
        line.face_normal(k + 1).normalize(),
    );
    let angle = a.dot(&b).clamp(-1.0, 1.0).acos();
    if angle < 1e-9 {
        return (a * (1.0 - w) + b * w).normalize();
    }
    // Spherical interpolation: equal angles for equal arc lengths.
    ((a * ((1.0 - w) * angle).sin() + b * (w * angle).sin()) / angle.sin()).normalize()
}

/// Tangent, width direction and plane normal of the slat at `t`, and the curve's speed.
fn frame(strip: &Strip, t: f64) -> Option<(Vec3, Vec3, Vec3, f64)> {
    let d = strip.curve.spline.derivs(t, false);
    let speed = d[1].norm();
    if !(speed > 0.0) {
        return None;
    }
    let tt = d[1] / speed;
    let n = node_axis(strip, t);
    let np = (n - tt * n.dot(&tt)).try_normalize(1e-12)?;
    let w = if strip.line.role == lamella_core::Role::A {
        np
    } else {
        np.cross(&tt)
    };
    Some((tt, w, w.cross(&tt), speed))
}

/// The figures of `slat` (on `strip`), with `e_mpa` and `g_mpa` the material's moduli.
fn measure(
    strip: &Strip,
    slat: &Slat,
    shape: Shape,
    e_mpa: f64,
    g_mpa: Option<f64>,
) -> Option<SlatStress> {
    let (t0, t1) = (slat.t_start, slat.t_end);
    // The node spans this slat covers (one for a facade segment, all for a roof slat).
    let spans = strip
        .curve
        .node_params
        .windows(2)
        .filter(|w| w[1] > t0 && w[0] < t1)
        .count()
        .max(1);
    let n = SAMPLES_PER_SPAN * spans;
    let (h, b) = (slat.thickness_mm * 1e-3, slat.width_mm * 1e-3);
    let mut out = SlatStress {
        slat: slat.id.clone(),
        material: String::new(),
        weak_curvature_per_m: 0.0,
        weak_at_mm: 0.0,
        bending_mpa: 0.0,
        twist_per_m: 0.0,
        twist_at_mm: 0.0,
        shear_mpa: None,
        edge_mpa: 0.0,
        combined_mpa: 0.0,
        von_mises_mpa: 0.0,
        in_plane_curvature_per_m: 0.0,
        in_plane_mpa: 0.0,
        strength_mpa: None,
        bar: matches!(shape, Shape::Bar { .. }),
    };
    // The twist's shear per rad/m (MPa·m per MPa of G): the wall's thickness for a thin
    // strip or a solid bar (conservative), 2A_m/p for a closed tube.
    let shear_arm_m = match shape {
        Shape::Bar { wall_mm: Some(w) } => {
            let (bm, hm) = (b - w * 1e-3, h - w * 1e-3);
            2.0 * bm * hm / (2.0 * (bm + hm))
        }
        _ => h,
    };
    let (mut s_m, mut last) = (0.0, None::<(f64, Vec3)>);
    for k in 0..=n {
        let t = t0 + (t1 - t0) * k as f64 / n as f64;
        // Central differences over a small parameter step, inside the slat.
        let dt = 1e-4 * (t1 - t0) / spans as f64;
        let (ta, tb) = ((t - dt).max(t0), (t + dt).min(t1));
        let (Some((t_a, w_a, _, _)), Some((t_b, w_b, _, _)), Some((_, w, a, speed))) =
            (frame(strip, ta), frame(strip, tb), frame(strip, t))
        else {
            continue;
        };
        let p = strip.curve.spline.point(t);
        if let Some((_, q)) = last {
            s_m += (p - q).norm();
        }
        last = Some((t, p));
        let ds = speed * (tb - ta);
        if !(ds > 0.0) {
            continue;
        }
        let dtan = (t_b - t_a) / ds;
        let dw = (w_b - w_a) / ds;
        let (kw, ks, tw) = (dtan.dot(&a).abs(), dtan.dot(&w).abs(), dw.dot(&a).abs());
        let at_mm = s_m * 1e3;
        // A place is reported only for a maximum above the differences' rounding: on a slat
        // without twist every sample is noise, and the noise's largest would move between
        // builds that differ in the last digits.
        if kw > out.weak_curvature_per_m {
            if kw > out.weak_curvature_per_m + NOISE_PER_M {
                out.weak_at_mm = at_mm;
            }
            out.weak_curvature_per_m = kw;
        }
        if tw > out.twist_per_m {
            if tw > out.twist_per_m + NOISE_PER_M {
                out.twist_at_mm = at_mm;
            }
            out.twist_per_m = tw;
        }
        out.in_plane_curvature_per_m = out.in_plane_curvature_per_m.max(ks);
        let bending = e_mpa * 0.5 * h * kw;
        let shear = g_mpa.map(|g| g * shear_arm_m * tw);
        let (edge, combined) = match shape {
            Shape::Strip => {
                let edge = e_mpa * tw * tw * b * b / 12.0;
                (edge, bending + edge)
            }
            Shape::Bar { .. } => (0.0, e_mpa * 0.5 * b * ks),
        };
        let vm = (combined * combined + 3.0 * shear.unwrap_or(0.0).powi(2)).sqrt();
        out.bending_mpa = out.bending_mpa.max(bending);
        out.edge_mpa = out.edge_mpa.max(edge);
        out.shear_mpa = match (out.shear_mpa, shear) {
            (Some(x), Some(y)) => Some(x.max(y)),
            (x, y) => x.or(y),
        };
        out.combined_mpa = out.combined_mpa.max(combined);
        out.von_mises_mpa = out.von_mises_mpa.max(vm);
    }
    out.in_plane_mpa = e_mpa * 0.5 * b * out.in_plane_curvature_per_m;
    out.weak_curvature_per_m.is_finite().then_some(out)
}

/// The figures of every slat bent onto its strip, in slat order (the facade's mullions as
/// the bars their pieces are bent from). Slats of a material without a Young's modulus are
/// left out: there is nothing to compute them with.
pub fn slat_stresses(t: &Template, set: &StripSet) -> Vec<SlatStress> {
    let mut out = Vec::new();
    for slat in &set.slats {
        let is_a = slat.role.is_a();
        let section = if is_a {
            &t.lamellas.a.section
        } else {
            &t.lamellas.g.section
        };
        let Some(sec) = t.sections.get(section) else {
            continue;
        };
        let mat_name = sec.material.clone();
        let shape = if slat.width_mm < COMPACT_RATIO * slat.thickness_mm {
            Shape::Bar {
                wall_mm: sec.wall_mm,
            }
        } else {
            Shape::Strip
        };
        let Some(m) = t.materials.get(&mat_name) else {
            continue;
        };
        let Some(e_gpa) = m.youngs_modulus_gpa else {
            continue;
        };
        // An isotropic metal's shear modulus follows from E (ν = 0.3); a grained one's does not.
        let g_gpa = m.shear_modulus_gpa.or(match m.kind {
            MaterialKind::Steel | MaterialKind::Aluminium => Some(e_gpa / 2.6),
            _ => None,
        });
        let Some(strip) = set.strips.iter().find(|s| s.id == slat.strip) else {
            continue;
        };
        if let Some(mut s) = measure(strip, slat, shape, e_gpa * 1e3, g_gpa.map(|g| g * 1e3)) {
            s.material = mat_name.clone();
            s.strength_mpa = m.strength_mpa;
            out.push(s);
        }
    }
    out
}

/// Warnings for the slats over their material's strength: one line per slat, naming the worst
/// place (mm from the slat's start). The in-plane figure is not part of the von Mises stress:
/// a real slat does not follow a curve that bends in its own plane, so the figure says how
/// far the strip curve is from the slat rather than what the slat carries. Where it is over
/// the strength on a strip whose bow in its plane stayed under the strips' bound (and so got
/// no warning of its own), the slat is named with it here.
pub fn stress_warnings(stresses: &[SlatStress], set: &StripSet) -> Vec<String> {
    let mut out = Vec::new();
    for s in stresses {
        let Some(limit) = s.strength_mpa else {
            continue;
        };
        let strip = set
            .slats
            .iter()
            .find(|x| x.id == s.slat)
            .and_then(|slat| set.strips.iter().find(|st| st.id == slat.strip));
        let bow_warned = strip.is_none_or(|st| {
            st.warnings
                .iter()
                .any(|w| w.kind == lamella_core::strips::WarningKind::InPlane)
        });
        if s.in_plane_mpa > limit && !bow_warned && !s.bar {
            let bow_mm = strip.map_or(0.0, |st| st.fidelity.in_plane_bow_m * 1e3);
            out.push(format!(
                "slat {}: its strip curve bends {:.3} 1/m in the slat's own plane, {:.0} MPa \
                 about the strong axis were the slat to follow it (over the {limit:.0} MPa of \
                 {}); it bows {bow_mm:.2} mm there, under the strips' bound, but the slat will \
                 not follow it and sits up to about that far off the modelled curve",
                s.slat, s.in_plane_curvature_per_m, s.in_plane_mpa, s.material
            ));
        }
        if s.von_mises_mpa > limit {
            out.push(format!(
                "slat {}: bending it onto its strip takes {:.0} MPa (von Mises; weak-axis \
                 bending {:.0} MPa at {:.0} mm, twist {:.2} rad/m at {:.0} mm), over the \
                 {limit:.0} MPa of {}",
                s.slat,
                s.von_mises_mpa,
                s.bending_mpa,
                s.weak_at_mm,
                s.twist_per_m,
                s.twist_at_mm,
                s.material
            ));
        }
    }
    out
}
