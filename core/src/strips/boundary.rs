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
    // The interior knots are uniform: the span follows from `t` directly.
    let (a, b) = (knots[p], knots[n]);
    let pieces = n - p;
    let q = ((t - a) / (b - a) * pieces as f64).floor();
    let s = p + if q > 0.0 {
        (q as usize).min(pieces - 1)
    } else {
        0
    };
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

/// The Cholesky factor of a symmetric positive definite matrix of half-bandwidth 3 given by
/// its upper band (`upper[i][k] = A(i, i + k)`): `low[i][k] = L(i, i − k)`; `None` when the
/// matrix is not positive definite to working precision.
fn band_cholesky(upper: &[[f64; 4]]) -> Option<Vec<[f64; 4]>> {
    let n = upper.len();
    let mut low = vec![[0.0f64; 4]; n];
    for i in 0..n {
        for j in i.saturating_sub(3)..=i {
            let mut sum = upper[j][i - j];
            for k in i.saturating_sub(3)..j {
                sum -= low[i][i - k] * low[j][j - k];
            }
            if i == j {
                if !(sum > 0.0) {
                    return None;
                }
                low[i][0] = sum.sqrt();
            } else {
                low[i][i - j] = sum / low[j][0];
            }
        }
    }
    Some(low)
}

/// Solves `L Lᵀ x = b` with a factor from [`band_cholesky`]; `None` if the result is not
/// finite.
fn band_cholesky_solve(low: &[[f64; 4]], b: &[Vec3]) -> Option<Vec<Vec3>> {
    let n = low.len();
    let mut x = b.to_vec();
    for i in 0..n {
        for k in i.saturating_sub(3)..i {
            let v = x[k] * low[i][i - k];
            x[i] -= v;
        }
        x[i] /= low[i][0];
    }
    for i in (0..n).rev() {
        for k in i + 1..(i + 4).min(n) {
            let v = x[k] * low[k][k - i];
            x[i] -= v;
        }
        x[i] /= low[i][0];
    }
    x.iter()
        .all(|v| v.iter().all(|c| c.is_finite()))
        .then_some(x)
}

/// Least-squares cubics with `n_int` interior knots on one span, each through its own end
/// samples: control points and the largest sample deviation, per entry of `spans`. Spans
/// sampled at the same parameters (the boundaries of one strip are) share one basis
/// evaluation and one factorization of the normal equations.
///
/// With `give_up_above`, the fits stop after the first whose deviation exceeds it (a knot
/// count that is going to be refined needs no more).
fn fit_spans(
    spans: &[&SpanSamples],
    n_int: usize,
    give_up_above: Option<f64>,
) -> Vec<(Vec<Vec3>, f64)> {
    let Some(head) = spans.first() else {
        return Vec::new();
    };
    if spans
        .iter()
        .any(|s| s.t != head.t || s.a != head.a || s.b != head.b)
    {
        let mut out = Vec::new();
        for s in spans {
            out.extend(fit_spans(&[*s], n_int, None));
            if give_up_above.is_some_and(|tol| out[out.len() - 1].1 > tol) {
                break;
            }
        }
        return out;
    }
    let knots = span_knots(head.a, head.b, n_int);
    let nc = n_int + 4;
    let free = nc - 2;
    let bases: Vec<(usize, [f64; 4])> = head.t.iter().map(|&t| cubic_basis(&knots, t)).collect();
    // The normal equations: a cubic's control points interact only within four of each other.
    let mut ata = vec![[0.0f64; 4]; free];
    for &(f, nb) in &bases {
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
                if i2 >= i1 {
                    ata[i1 - 1][i2 - i1] += v1 * v2;
                }
            }
        }
    }
    let factor = band_cholesky(&ata);
    let mut out = Vec::with_capacity(spans.len());
    for s in spans {
        let fit = {
            let first = s.p[0];
            let last = s.p[s.p.len() - 1];
            let mut atb = vec![Vec3::zeros(); free];
            for (&(f, nb), p) in bases.iter().zip(&s.p) {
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
                    if i1 != 0 && i1 != nc - 1 {
                        atb[i1 - 1] += r * v1;
                    }
                }
            }
            let mut ctrl = vec![first];
            match factor.as_deref().and_then(|l| band_cholesky_solve(l, &atb)) {
                Some(x) => ctrl.extend(x),
                None => {
                    // Too few samples for the knots: linear interpolation keeps it finite.
                    for r in 0..free {
                        let w = (r + 1) as f64 / (free + 1) as f64;
                        ctrl.push(first * (1.0 - w) + last * w);
                    }
                }
            }
            ctrl.push(last);
            let mut dev: f64 = 0.0;
            for (&(f, nb), p) in bases.iter().zip(&s.p) {
                let mut q = Vec3::zeros();
                for (k, &v) in nb.iter().enumerate() {
                    q += ctrl[f + k] * v;
                }
                dev = dev.max((q - p).norm());
            }
            (ctrl, dev)
        };
        let give_up = give_up_above.is_some_and(|tol| fit.1 > tol);
        out.push(fit);
        if give_up {
            break;
        }
    }
    out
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
        let spans: Vec<&SpanSamples> = boundaries.iter().map(|b| &b[k]).collect();
        // Interior knots double (0, 1, 3, 7, ...) until every boundary meets the tolerance
        // or the budget is spent; only the last count's fits need every boundary.
        let refinable = |n_int: usize| n_int < MAX_INTERIOR_KNOTS && 2 * (2 * n_int + 5) <= samples;
        let mut n_int = 0;
        let fits = loop {
            let last = !refinable(n_int);
            let fits = fit_spans(&spans, n_int, (!last).then_some(tol_m));
            if last || (fits.len() == nb && fits.iter().all(|f| f.1 <= tol_m)) {
                break fits;
            }
            n_int = 2 * n_int + 1;
        };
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
