//! Distance of a point set from the nearest surface of revolution with a vertical axis.
//!
//! Used to tell whether an optimized web is still rotational. The profile is a least-squares
//! polynomial `ρ(z)` of degree [`PROFILE_DEGREE`] in normalised height; the axis position
//! `(x, y)` is found by a shrinking pattern search on the RMS of the radial residuals. The axis is
//! kept vertical: the webs here stand on horizontal slabs, and a tilted axis would not be a
//! meaningful "rotational" alternative for them.

use nalgebra::{DMatrix, DVector};

use crate::web::Vec3;

/// Degree of the profile polynomial: smooth profiles over a web's height fit to well below a
/// millimetre (a rotational facade web: ~1e-5 m).
pub const PROFILE_DEGREE: usize = 6;

/// The fitted surface of revolution and the distance of the points from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RevolutionFit {
    /// Axis position in plan (metres).
    pub axis_xy_m: [f64; 2],
    /// Largest and RMS radial distance of the points from the surface (metres).
    pub max_deviation_m: f64,
    pub rms_deviation_m: f64,
}

/// Residuals of the best profile for a given axis.
fn profile_residuals(points: &[Vec3], cx: f64, cy: f64, zmid: f64, zhalf: f64) -> Vec<f64> {
    let cols = PROFILE_DEGREE + 1;
    let n = points.len();
    let mut a = DMatrix::<f64>::zeros(n, cols);
    let mut b = DVector::<f64>::zeros(n);
    for (r, p) in points.iter().enumerate() {
        let t = (p.z - zmid) / zhalf;
        let mut pow = 1.0;
        for c in 0..cols {
            a[(r, c)] = pow;
            pow *= t;
        }
        b[r] = (p.x - cx).hypot(p.y - cy);
    }
    let Ok(coef) = a.clone().svd(true, true).solve(&b, 1e-12) else {
        return vec![f64::INFINITY; n];
    };
    (a * coef - b).iter().copied().collect()
}

/// Fits the surface and measures the distance of `points` from it.
pub fn fit_revolution(points: &[Vec3]) -> RevolutionFit {
    if points.len() <= PROFILE_DEGREE + 1 {
        return RevolutionFit {
            axis_xy_m: [0.0, 0.0],
            max_deviation_m: 0.0,
            rms_deviation_m: 0.0,
        };
    }
    let (zmin, zmax) = points
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.z), b.max(p.z)));
    let zmid = 0.5 * (zmin + zmax);
    let zhalf = (0.5 * (zmax - zmin)).max(1e-9);
    let rms = |cx: f64, cy: f64| {
        let r = profile_residuals(points, cx, cy, zmid, zhalf);
        (r.iter().map(|v| v * v).sum::<f64>() / r.len() as f64).sqrt()
    };
    let n = points.len() as f64;
    let (mut cx, mut cy) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x / n, y + p.y / n));
    let extent = points
        .iter()
        .map(|p| (p.x - cx).hypot(p.y - cy))
        .fold(0.0, f64::max)
        .max(1e-9);
    let mut best = rms(cx, cy);
    let mut step = extent;
    while step > 1e-7 * extent {
        let mut moved = false;
        for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            let v = rms(cx + dx * step, cy + dy * step);
            if v < best {
                best = v;
                cx += dx * step;
                cy += dy * step;
                moved = true;
                break;
            }
        }
        if !moved {
            step *= 0.5;
        }
    }
    let r = profile_residuals(points, cx, cy, zmid, zhalf);
    RevolutionFit {
        axis_xy_m: [cx, cy],
        max_deviation_m: r.iter().map(|v| v.abs()).fold(0.0, f64::max),
        rms_deviation_m: best,
    }
}
