//! B-spline approximation of strip boundaries (which are not rational, paper §3.4).
//!
//! A boundary `b(t) = c(t) + λ·r̂(t)` is as smooth as the ruling, which involves the third
//! derivative of the centre curve: it is continuous at the centre curve's knots but its
//! derivative is not. So the approximation is a cubic B-spline with a triple knot (C0) at every
//! breakpoint of the centre curve, passing through `b` there, and single knots inserted inside
//! a span (uniformly, doubling) until the span meets the tolerance. Spans are fitted
//! independently by least squares on samples of `b`, since the triple knots decouple them. The
//! boundaries of one strip share their knot vector, so the strip surface is the exact ruled
//! B-spline surface on their control points.

use nalgebra::{DMatrix, Matrix3xX};

use crate::bspline::BSpline;
use crate::web::Vec3;

/// Result of approximating one boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct Approximation {
    pub spline: BSpline,
    /// Largest distance between the spline and the exact boundary at equal parameters over
    /// the fit samples (metres); an upper bound of the geometric distance there.
    pub max_deviation_m: f64,
    /// Whether every span met the tolerance within the knot budget.
    pub within_tolerance: bool,
}

/// Samples of the exact boundary on one span `[a, b]` of the centre curve: parameters and
/// points, the span ends included.
#[derive(Debug, Clone)]
pub struct SpanSamples {
    pub a: f64,
    pub b: f64,
    pub t: Vec<f64>,
    pub p: Vec<Vec3>,
}

/// Interior knots per span at most (a span is ~0.1–0.3 m: 63 knots is a knot every few mm).
const MAX_INTERIOR_KNOTS: usize = 63;

/// Cubic B-spline basis values on the clamped uniform knot vector of one span with `n_int`
/// interior knots, at `t` in `[a, b]`: returns the first control index and four values.
fn cubic_basis(knots: &[f64], t: f64) -> (usize, [f64; 4]) {
    let p = 3;
    let n = knots.len() - p - 1;
    let mut s = p;
    while s + 1 < n && knots[s + 1] <= t {
        s += 1;
    }
    let mut nb = [0.0f64; 4];
    nb[0] = 1.0;
    let mut left = [0.0f64; 4];
    let mut right = [0.0f64; 4];
    for j in 1..=p {
        left[j] = t - knots[s + 1 - j];
        right[j] = knots[s + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = nb[r] / (right[r + 1] + left[j - r]);
            nb[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        nb[j] = saved;
    }
    (s - p, nb)
}

fn span_knots(a: f64, b: f64, n_int: usize) -> Vec<f64> {
    let mut k = vec![a; 4];
    for q in 1..=n_int {
        k.push(a + (b - a) * q as f64 / (n_int + 1) as f64);
    }
    k.extend([b; 4]);
    k
}

/// Least-squares cubic on one span through both end samples; control points and the largest
/// sample deviation.
fn fit_span(s: &SpanSamples, n_int: usize) -> (Vec<Vec3>, f64) {
    let knots = span_knots(s.a, s.b, n_int);
    let nc = n_int + 4;
    let first = s.p[0];
    let last = s.p[s.p.len() - 1];
    let free = nc - 2;
    let mut ata = DMatrix::<f64>::zeros(free, free);
    let mut atb = Matrix3xX::<f64>::zeros(free);
    for (&t, p) in s.t.iter().zip(&s.p) {
        let (f, nb) = cubic_basis(&knots, t);
        let mut r = *p;
        for (q, &v) in nb.iter().enumerate() {
            let idx = f + q;
            if idx == 0 {
                r -= first * v;
            } else if idx == nc - 1 {
                r -= last * v;
            }
        }
        for (q1, &v1) in nb.iter().enumerate() {
            let i1 = f + q1;
            if i1 == 0 || i1 == nc - 1 {
                continue;
            }
            for (q2, &v2) in nb.iter().enumerate() {
                let i2 = f + q2;
                if i2 == 0 || i2 == nc - 1 {
                    continue;
                }
                ata[(i1 - 1, i2 - 1)] += v1 * v2;
            }
            let mut col = atb.column_mut(i1 - 1);
            col += r * v1;
        }
    }
    let mut ctrl = vec![first];
    match ata.clone().cholesky() {
        Some(ch) => {
            let x = ch.solve(&atb.transpose());
            for r in 0..free {
                ctrl.push(Vec3::new(x[(r, 0)], x[(r, 1)], x[(r, 2)]));
            }
        }
        None => {
            // Too few samples for the knots: linear interpolation keeps the result finite.
            for r in 0..free {
                let w = (r + 1) as f64 / (free + 1) as f64;
                ctrl.push(first * (1.0 - w) + last * w);
            }
        }
    }
    ctrl.push(last);
    let mut dev: f64 = 0.0;
    for (&t, p) in s.t.iter().zip(&s.p) {
        let (f, nb) = cubic_basis(&knots, t);
        let mut q = Vec3::zeros();
        for (k, &v) in nb.iter().enumerate() {
            q += ctrl[f + k] * v;
        }
        dev = dev.max((q - p).norm());
    }
    (ctrl, dev)
}

/// Approximates the boundaries of one strip, sampled span by span, within `tol_m` (metres),
/// with one shared knot vector (each span gets
/// as many knots as its most demanding boundary), so that the strip surface between them is
/// an exact ruled B-spline surface on their control points.
pub fn approximate_together(
    boundaries: &[Vec<SpanSamples>],
    tol_m: f64,
) -> Result<Vec<Approximation>, String> {
    let Some(first) = boundaries.first() else {
        return Err("no boundary to approximate".into());
    };
    let (Some(head), Some(tail)) = (first.first(), first.last()) else {
        return Err("a boundary needs at least one span".into());
    };
    let nb = boundaries.len();
    if boundaries.iter().any(|b| b.len() != first.len()) {
        return Err("boundaries of one strip must share their spans".into());
    }
    let mut knots = vec![head.a; 4];
    let mut ctrl: Vec<Vec<Vec3>> = vec![Vec::new(); nb];
    let mut max_dev = vec![0.0f64; nb];
    let mut within = vec![true; nb];
    for k in 0..first.len() {
        for b in boundaries {
            let s = &b[k];
            if s.t.len() < 2 || s.t.len() != s.p.len() || !(s.b > s.a) {
                return Err(format!("span {k} of the boundary has no samples"));
            }
        }
        let samples = first[k].t.len();
        let mut n_int = 0;
        let mut fits: Vec<(Vec<Vec3>, f64)> =
            boundaries.iter().map(|b| fit_span(&b[k], n_int)).collect();
        while fits.iter().any(|f| f.1 > tol_m)
            && n_int < MAX_INTERIOR_KNOTS
            && 2 * (2 * n_int + 5) <= samples
        {
            n_int = 2 * n_int + 1;
            fits = boundaries.iter().map(|b| fit_span(&b[k], n_int)).collect();
        }
        let s = &first[k];
        for q in 1..=n_int {
            knots.push(s.a + (s.b - s.a) * q as f64 / (n_int + 1) as f64);
        }
        if k + 1 < first.len() {
            knots.extend([s.b; 3]);
        }
        for (i, (c, dev)) in fits.into_iter().enumerate() {
            within[i] &= dev <= tol_m;
            max_dev[i] = max_dev[i].max(dev);
            if ctrl[i].is_empty() {
                ctrl[i].extend(c);
            } else {
                // The first control point is the previous span's last (both are b(s.a)).
                ctrl[i].extend(c.into_iter().skip(1));
            }
        }
    }
    knots.extend([tail.b; 4]);
    ctrl.into_iter()
        .zip(max_dev.into_iter().zip(within))
        .map(|(c, (dev, ok))| {
            Ok(Approximation {
                spline: BSpline::try_new(3, knots.clone(), c)?,
                max_deviation_m: dev,
                within_tolerance: ok,
            })
        })
        .collect()
}
