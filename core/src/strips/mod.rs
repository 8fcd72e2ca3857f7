//! Strips (paper §2.2, §3.4): the rectifying developable of every lamella's strip curve, its
//! rulings, its two long boundaries as B-splines, and quality warnings.
//!
//! A strip of width `w` along curve `c` is swept by the rulings `r = τ·e1 + κ·e3`. Scaled so
//! that its component across the strip is one, `r̂ = e3 + (τ/κ)·e1`, the point `c + λ·r̂` lies
//! at distance `λ` from `c` in the development. A strip therefore spans `λ ∈ [λ0, λ0 + w]`:
//! centred (`[−w/2, w/2]`), or on the positive or negative side of the web with a clearance
//! (a level above or below). The positive side is the web normal for A strips (standing) and
//! `n × t` for G strips (lying). The Frenet binormal flips at inflections; the sign is taken
//! from the web normal, so the side is the same along the whole strip.

pub mod boundary;
pub mod extend;
pub mod fidelity;
mod frame;
pub mod lines;

use crate::bspline::BSpline;
use crate::error::WebError;
use crate::families::Role;
use crate::strip_curve::{StripCurve, StripCurveOptions, fit_strip_curve};
use crate::web::Vec3;

use fidelity::{Fidelity, nearest_node, node_span};

pub use frame::SideFrame;
use frame::{side_frame, side_frame_in, twisted_width_dir};
pub use lines::{FeatureKind, LamellaLine, LinePoint, edge_line, lamella_lines, web_normals};

/// Where a strip lies across its curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// Centred on the curve.
    Centred,
    /// On the positive side (towards the web normal for A strips), from the clearance on.
    Positive,
    /// On the negative side.
    Negative,
}

/// Size and placement of one strip (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripSpec {
    pub width_m: f64,
    pub placement: Placement,
    /// Distance from the curve to the near edge for a non-centred strip (half the level
    /// spacer of a two-level structure); ignored when centred.
    pub clearance_m: f64,
}

impl StripSpec {
    /// Offsets `λ` (metres, across the developed strip) of the two long boundaries.
    pub fn boundary_offsets_m(&self) -> [f64; 2] {
        let (w, c) = (self.width_m, self.clearance_m);
        match self.placement {
            Placement::Centred => [-0.5 * w, 0.5 * w],
            Placement::Positive => [c, c + w],
            Placement::Negative => [-c, -c - w],
        }
    }

    /// Offset of the strip's mid line.
    pub fn mid_offset_m(&self) -> f64 {
        let [a, b] = self.boundary_offsets_m();
        0.5 * (a + b)
    }
}

/// Options of strip building, with their defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct StripOptions {
    pub curve: StripCurveOptions,
    /// Boundary approximation tolerance (default 1e-5 m = 0.01 mm).
    pub boundary_tol_m: f64,
    /// Boundary samples per knot span of the centre curve (default 32; the fit aims at half
    /// the tolerance so the boundary holds it between the samples too).
    pub samples_per_span: usize,
    /// Ruling angle to the binormal above which the slat warps (warning, default 60°).
    pub warp_warn_deg: f64,
    /// Ruling angle above which the strip is modelled twisted instead of developable (default
    /// 75°: the far boundary of the developable would run 3.7 widths along the curve).
    pub max_ruling_deg: f64,
    /// Curvature below which the ruling is ill-defined (warning, default 0.02 1/m: radius 50 m).
    pub flat_curvature_per_m: f64,
    /// Angle between a G lamella and an asymptotic direction below which its rulings approach
    /// the tangent (warning, default 20°).
    pub near_asymptotic_deg: f64,
    /// In-plane bow over a node span (see [`fidelity`]) above which a strip is warned about
    /// (default 1e-3 m: beyond a millimetre the slat must be forced across its own plane, or
    /// the model is that far from where the slat goes).
    pub max_in_plane_bow_m: f64,
    /// Distance from an in-between point to the curve above which a strip is warned about
    /// (default 1e-3 m: the hole for a mid-grid feature would sit 1 mm off the web's point).
    pub max_between_deviation_m: f64,
}

impl Default for StripOptions {
    fn default() -> Self {
        StripOptions {
            curve: StripCurveOptions::default(),
            boundary_tol_m: 1e-5,
            samples_per_span: 32,
            warp_warn_deg: 60.0,
            max_ruling_deg: 75.0,
            flat_curvature_per_m: 0.02,
            near_asymptotic_deg: 20.0,
            max_in_plane_bow_m: 1e-3,
            max_between_deviation_m: 1e-3,
        }
    }
}

/// A long boundary of a strip.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// Offset across the developed strip (metres).
    pub offset_m: f64,
    pub spline: BSpline,
    /// Largest deviation from the exact boundary over the fit samples (metres).
    pub max_deviation_m: f64,
    pub within_tolerance: bool,
}

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WarningKind {
    /// Ruling angle to the binormal above the warping limit.
    Warping,
    /// Curvature near zero: the ruling is ill-defined.
    Flat,
    /// A G strip close to an asymptotic direction.
    NearAsymptotic,
    /// A boundary that did not meet its tolerance.
    Tolerance,
    /// The curve bends in the slat's own plane between nodes more than a flat slat follows.
    InPlane,
    /// The curve passes an in-between point of the web too far off.
    Between,
}

impl WarningKind {
    pub fn name(self) -> &'static str {
        match self {
            WarningKind::Warping => "warping",
            WarningKind::Flat => "flat",
            WarningKind::NearAsymptotic => "near_asymptotic",
            WarningKind::Tolerance => "tolerance",
            WarningKind::InPlane => "in_plane",
            WarningKind::Between => "between",
        }
    }
}

/// A quality warning on a parameter range of a strip.
#[derive(Debug, Clone, PartialEq)]
pub struct StripWarning {
    pub kind: WarningKind,
    pub t_start: f64,
    pub t_end: f64,
    /// The worst value in the range (degrees for angles, 1/m for curvature, metres for
    /// deviations).
    pub worst: f64,
    pub message: String,
}

/// How a strip's surface is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StripModel {
    /// The rectifying developable: rulings along the Darboux vector.
    Developable,
    /// Rulings along the binormal (a slat twisted about its curve, as a slat forced through
    /// the node axes is): used where the developable's rulings come too close to the tangent.
    /// Still unrolls to a straight strip; the surface is not exactly developable.
    Twisted,
}

impl StripModel {
    pub fn name(self) -> &'static str {
        match self {
            StripModel::Developable => "developable",
            StripModel::Twisted => "twisted",
        }
    }
}

/// A built strip.
#[derive(Debug, Clone, PartialEq)]
pub struct Strip {
    pub id: String,
    pub line: LamellaLine,
    pub curve: StripCurve,
    pub spec: StripSpec,
    pub model: StripModel,
    /// Largest angle between the Darboux ruling and the binormal (degrees).
    pub max_ruling_angle_deg: f64,
    pub boundaries: Vec<Boundary>,
    /// How true the curve is between its nodes.
    pub fidelity: Fidelity,
    pub warnings: Vec<StripWarning>,
}

impl Strip {
    /// The frame of the strip's model at `t` (right limits at knots); `None` only where the
    /// curve has zero speed.
    pub fn side_frame(&self, t: f64) -> Option<SideFrame> {
        side_frame(&self.curve, &self.line, t, self.model)
    }
}

/// Collects the flagged samples of one kind into a single warning per strip: the flagged
/// range (first to last flagged sample), the worst value and the flagged share.
struct RunCollector {
    kind: WarningKind,
    first: Option<f64>,
    last: f64,
    worst: f64,
    flagged: usize,
    total: usize,
}

impl RunCollector {
    fn new(kind: WarningKind) -> Self {
        RunCollector {
            kind,
            first: None,
            last: 0.0,
            worst: 0.0,
            flagged: 0,
            total: 0,
        }
    }

    fn push(&mut self, t: f64, flagged: Option<f64>, worse: fn(f64, f64) -> f64) {
        self.total += 1;
        let Some(v) = flagged else { return };
        self.flagged += 1;
        self.last = t;
        self.worst = match self.first {
            None => v,
            Some(_) => worse(self.worst, v),
        };
        self.first.get_or_insert(t);
    }

    fn finish(self) -> Option<StripWarning> {
        let first = self.first?;
        let share = 100.0 * self.flagged as f64 / self.total.max(1) as f64;
        let v = self.worst;
        let message = match self.kind {
            WarningKind::Warping => {
                format!(
                    "ruling up to {v:.1}° from the binormal on {share:.0} % of the strip: the slat warps"
                )
            }
            WarningKind::Flat => format!(
                "curvature down to {v:.4} 1/m on {share:.0} % of the strip: the ruling is ill-defined"
            ),
            WarningKind::NearAsymptotic => format!(
                "down to {v:.1}° from an asymptotic direction at {} node(s): the ruling approaches the tangent",
                self.flagged
            ),
            WarningKind::Tolerance | WarningKind::InPlane | WarningKind::Between => String::new(),
        };
        Some(StripWarning {
            kind: self.kind,
            t_start: first,
            t_end: self.last,
            worst: v,
            message,
        })
    }
}

/// Where the developable's rulings cross each other inside the strip's width, if they do:
/// between two consecutive frames the boundary point `point + λ·ruling` moves backwards along
/// the tangent for some offset λ of the strip (the edge of regression lies inside the strip,
/// and a slat swept along those rulings would fold onto itself).
fn ruling_fold(frames: &[(usize, f64, SideFrame)], offsets: &[f64]) -> Option<f64> {
    frames.windows(2).find_map(|w| {
        let ((s0, t0, f0), (s1, t1, f1)) = (&w[0], &w[1]);
        // The last sample of a span and the first of the next sit a few 1e-9 of the span
        // apart on either side of the knot: there rounding in the ruling outweighs the step
        // (spurious folds on the straight-ruled top edge bands). A real fold spans many samples.
        if s0 != s1 || (f1.point - f0.point).norm() <= 1e-12 {
            return None;
        }
        offsets
            .iter()
            .any(|&lam| {
                let d = (f1.point + f1.ruling * lam) - (f0.point + f0.ruling * lam);
                d.dot(&f0.t) <= 0.0
            })
            .then_some(0.5 * (t0 + t1))
    })
}

/// Builds the strip of one lamella line.
pub fn build_strip(
    id: &str,
    line: &LamellaLine,
    spec: &StripSpec,
    opts: &StripOptions,
) -> Result<Strip, WebError> {
    let err = |message: String| WebError::Strip {
        strip: id.to_string(),
        message,
    };
    if !(spec.width_m > 0.0) || !(spec.clearance_m >= 0.0) {
        return Err(err(format!(
            "width {} m and clearance {} m must be positive",
            spec.width_m, spec.clearance_m
        )));
    }
    let nodes: Vec<Vec3> = line.nodes.iter().map(|p| p.position).collect();
    let normals: Vec<Vec3> = line.nodes.iter().map(|p| p.normal).collect();
    let curve = fit_strip_curve(&nodes, &normals, line.role, &line.in_between(), &opts.curve)
        .map_err(|e| err(e.to_string()))?;
    let offsets = spec.boundary_offsets_m();
    let n = opts.samples_per_span.max(8);
    let mut frames: Vec<(usize, f64, SideFrame)> =
        Vec::with_capacity(curve.spline.breakpoints().len() * (n + 1));
    let mut max_angle: f64 = 0.0;
    let mut max_ratio = f64::NEG_INFINITY;
    let mut node_of_span = Vec::new();
    // Below this |τ/κ| the ruling is at least a degree inside the warping limit.
    let warp_ratio = if opts.warp_warn_deg > 1.0 && opts.warp_warn_deg < 90.0 {
        (opts.warp_warn_deg - 1.0).to_radians().tan()
    } else {
        0.0
    };
    let mut warp = RunCollector::new(WarningKind::Warping);
    let mut flat = RunCollector::new(WarningKind::Flat);
    for (span_index, w) in curve.spline.breakpoints().windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        // Nodes sit on breakpoints, so a knot span lies inside one node span.
        let span = (
            node_span(&curve, 0.5 * (a + b)),
            curve.spline.span(0.5 * (a + b), false),
        );
        node_of_span.push(span.0);
        for q in 0..=n {
            // Sample just inside the span at its ends, so the frame is the span's own.
            let e = 1e-9 * (b - a);
            let t = (a + (b - a) * q as f64 / n as f64).clamp(a + e, b - e);
            let Some(f) = side_frame_in(&curve, line, t, span, StripModel::Developable) else {
                return Err(err(format!(
                    "the curve stops (zero speed) at t = {t:.4} m near node {}",
                    nearest_node(&curve, line, t)
                )));
            };
            // The angle grows with |τ/κ|: its arc tangent is taken only for a new largest
            // ratio or one near the warping limit.
            let ratio = f.ruling_ratio();
            if ratio > max_ratio {
                max_ratio = ratio;
                max_angle = max_angle.max(f.ruling_angle_deg());
            }
            let angle = (ratio >= warp_ratio).then(|| f.ruling_angle_deg());
            warp.push(t, angle.filter(|&a| a > opts.warp_warn_deg), f64::max);
            flat.push(
                t,
                (f.kappa < opts.flat_curvature_per_m).then_some(f.kappa),
                f64::min,
            );
            frames.push((span_index, a + (b - a) * q as f64 / n as f64, f));
        }
    }
    let fold = ruling_fold(&frames, &offsets);
    // A band laid on the web (face normals given) turns about its curve with them: its
    // width runs square to them, which is the twisted model's.
    let laid = line.laid();
    let model = if laid || max_angle > opts.max_ruling_deg || fold.is_some() {
        StripModel::Twisted
    } else {
        StripModel::Developable
    };
    let breaks = curve.spline.breakpoints();
    let mut samples: Vec<Vec<boundary::SpanSamples>> = offsets
        .iter()
        .map(|_| {
            breaks
                .windows(2)
                .map(|w| boundary::SpanSamples {
                    a: w[0],
                    b: w[1],
                    t: Vec::with_capacity(n + 1),
                    p: Vec::with_capacity(n + 1),
                })
                .collect()
        })
        .collect();
    for (span, t, f) in &frames {
        let dir = match model {
            StripModel::Developable => f.ruling,
            StripModel::Twisted => {
                twisted_width_dir(&curve, line, f, *t, (breaks[*span], node_of_span[*span]))
            }
        };
        for (all, &lam) in samples.iter_mut().zip(&offsets) {
            all[*span].t.push(*t);
            all[*span].p.push(f.point + dir * lam);
        }
    }
    // A curvature near zero leaves the developable's rulings ill-defined; a twisted strip's
    // run along the web normal whatever the curvature, so it is not warned about.
    let flat = (model == StripModel::Developable)
        .then(|| flat.finish())
        .flatten();
    let mut warnings: Vec<StripWarning> = [warp.finish(), flat].into_iter().flatten().collect();
    let twisted_why = match fold {
        _ if laid => None,
        Some(t) if max_angle <= opts.max_ruling_deg => Some(format!(
            "the developable's rulings cross within the strip's width near node {} (its edge \
             of regression enters the slat)",
            nearest_node(&curve, line, t)
        )),
        _ => (model == StripModel::Twisted).then(|| {
            format!(
                "rulings up to {max_angle:.1}° from the binormal (limit {:.0}°)",
                opts.max_ruling_deg
            )
        }),
    };
    if let Some(why) = twisted_why {
        let (a, b) = curve.spline.domain();
        warnings.push(StripWarning {
            kind: WarningKind::Warping,
            t_start: a,
            t_end: b,
            worst: max_angle,
            message: format!("{why}: modelled as a twisted slat with rulings along the binormal"),
        });
    }
    if line.role == Role::G {
        warnings.extend(near_asymptotic(&curve, line, opts.near_asymptotic_deg));
    }
    let fidelity = fidelity::measure(&curve, line);
    warnings.extend(fidelity::warnings(&curve, &fidelity, opts));
    let fits = boundary::approximate_together(&samples, 0.5 * opts.boundary_tol_m).map_err(err)?;
    let mut boundaries = Vec::new();
    for (fit, &lam) in fits.into_iter().zip(&offsets) {
        if !fit.within_tolerance {
            warnings.push(StripWarning {
                kind: WarningKind::Tolerance,
                t_start: curve.spline.domain().0,
                t_end: curve.spline.domain().1,
                worst: fit.max_deviation_m,
                message: format!(
                    "boundary at {:.1} mm deviates {:.4} mm (tolerance {:.4} mm)",
                    lam * 1e3,
                    fit.max_deviation_m * 1e3,
                    opts.boundary_tol_m * 1e3
                ),
            });
        }
        boundaries.push(Boundary {
            offset_m: lam,
            spline: fit.spline,
            max_deviation_m: fit.max_deviation_m,
            within_tolerance: fit.within_tolerance,
        });
    }
    Ok(Strip {
        id: id.to_string(),
        line: line.clone(),
        curve,
        spec: *spec,
        model,
        max_ruling_angle_deg: max_angle,
        boundaries,
        fidelity,
        warnings,
    })
}

/// G strips whose tangent at a node comes within `limit_deg` of an asymptotic direction (an A
/// polyline through the same vertex): there the normal curvature, and with it the ruling's
/// component across the strip, vanishes.
fn near_asymptotic(curve: &StripCurve, line: &LamellaLine, limit_deg: f64) -> Option<StripWarning> {
    let mut col = RunCollector::new(WarningKind::NearAsymptotic);
    for (k, &t) in curve.node_params.iter().enumerate() {
        let tangent = curve.spline.derivs(t, k + 1 == curve.node_params.len())[1].normalize();
        let ang = line.nodes[k]
            .asymptotic_dirs
            .iter()
            .map(|d| {
                tangent
                    .dot(&d.normalize())
                    .abs()
                    .clamp(0.0, 1.0)
                    .acos()
                    .to_degrees()
            })
            .fold(f64::INFINITY, f64::min);
        col.push(t, (ang < limit_deg).then_some(ang), f64::min);
    }
    col.finish()
}
