//! Non-rational B-spline curves in 3D: evaluation with derivatives, knot spans, and Gauss–
//! Legendre arc length. The strip curves are degree 5 with double interior knots (C3), which is
//! exactly the NURBS form CAD reads; the strip boundaries use the same type.

// Numeric kernels here index several arrays in step; index loops read better than zips.
#![allow(clippy::needless_range_loop)]

use crate::web::Vec3;

/// A clamped B-spline curve (positions in metres).
#[derive(Debug, Clone)]
pub struct BSpline {
    degree: usize,
    knots: Vec<f64>,
    ctrl: Vec<Vec3>,
    /// Per knot span `s` (indexed by the span's knot index; empty spans left zero): the
    /// span's polynomial as Taylor coefficients `c⁽ʲ⁾(m) / j!` about the span's middle `m`.
    /// Evaluating a piece by Horner costs a fraction of the de Boor basis recursion, and the
    /// strips evaluate their curves a few hundred thousand times. Made on the first
    /// evaluation: many curves (a fit's trial passes, boundaries written as control points)
    /// are evaluated a few times or never.
    pieces: std::sync::OnceLock<Vec<Piece>>,
    /// Whether evaluations build and use `pieces` (curves up to degree 5 made by
    /// [`Self::try_new`]).
    fast: bool,
}

/// Curves are equal when their degree, knots and control points are: the pieces follow.
impl PartialEq for BSpline {
    fn eq(&self, other: &Self) -> bool {
        self.degree == other.degree && self.knots == other.knots && self.ctrl == other.ctrl
    }
}

/// One polynomial piece of a curve: its expansion point and Taylor coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    mid: f64,
    coef: [Vec3; 6],
}

/// Nodes and weights of 16-point Gauss–Legendre quadrature on [−1, 1], to full double
/// precision; exact for polynomials of degree 31, so the arc length of a quintic span (whose
/// speed is the square root of a degree-8 polynomial) is integrated far below a micrometre.
const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_8, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

impl BSpline {
    /// Builds a curve; the knot vector must be non-decreasing with
    /// `knots.len() == ctrl.len() + degree + 1`.
    pub fn try_new(degree: usize, knots: Vec<f64>, ctrl: Vec<Vec3>) -> Result<Self, String> {
        let mut curve = BSpline::try_basis(degree, knots, ctrl)?;
        curve.fast = degree <= 5;
        Ok(curve)
    }

    /// A curve for its basis alone ([`Self::basis_row`], [`Self::span`]): checked like
    /// [`Self::try_new`] but without the polynomial pieces, which a system's assembly does
    /// not evaluate. Other evaluations fall back to the basis recursion.
    pub(crate) fn try_basis(
        degree: usize,
        knots: Vec<f64>,
        ctrl: Vec<Vec3>,
    ) -> Result<Self, String> {
        if degree == 0 || ctrl.len() <= degree {
            return Err(format!(
                "a degree-{degree} curve needs more than {degree} control points, got {}",
                ctrl.len()
            ));
        }
        if knots.len() != ctrl.len() + degree + 1 {
            return Err(format!(
                "{} knots for {} control points of degree {degree}",
                knots.len(),
                ctrl.len()
            ));
        }
        if knots.windows(2).any(|w| !(w[1] >= w[0])) || knots.iter().any(|k| !k.is_finite()) {
            return Err("knots must be finite and non-decreasing".into());
        }
        Ok(BSpline {
            degree,
            knots,
            ctrl,
            pieces: std::sync::OnceLock::new(),
            fast: false,
        })
    }

    /// The same curve evaluated by its polynomial pieces (as made by [`Self::try_new`]):
    /// for a curve built with [`Self::try_basis`] that turns out to be kept.
    pub(crate) fn into_fast(mut self) -> Self {
        self.fast = self.degree <= 5;
        self
    }

    /// The Taylor coefficients of every non-empty span about its middle (see `pieces`).
    fn taylor_pieces(&self) -> Vec<Piece> {
        let p = self.degree;
        let empty = Piece {
            mid: 0.0,
            coef: [Vec3::zeros(); 6],
        };
        let mut out = vec![empty; self.knots.len()];
        for s in p..self.ctrl.len() {
            let (a, b) = (self.knots[s], self.knots[s + 1]);
            if !(b > a) {
                continue;
            }
            let mid = 0.5 * (a + b);
            let d = self.basis_derivs(s, mid, p);
            let mut fact = 1.0;
            for j in 0..=p {
                if j > 0 {
                    fact *= j as f64;
                }
                let mut c = Vec3::zeros();
                for r in 0..=p {
                    c += self.ctrl[s - p + r] * d[j][r];
                }
                out[s].coef[j] = c / fact;
            }
            out[s].mid = mid;
        }
        out
    }

    pub fn degree(&self) -> usize {
        self.degree
    }

    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    pub fn control_points(&self) -> &[Vec3] {
        &self.ctrl
    }

    /// Parameter range `[start, end]`.
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.ctrl.len()])
    }

    /// The distinct knot values inside and at the ends of the domain: span boundaries.
    pub fn breakpoints(&self) -> Vec<f64> {
        let (a, b) = self.domain();
        let mut out: Vec<f64> = Vec::new();
        for &k in &self.knots {
            if k >= a && k <= b && out.last().is_none_or(|&l| k > l) {
                out.push(k);
            }
        }
        out
    }

    /// Index of the knot span containing `u`; with `left`, a knot value belongs to the span
    /// that ends there (left limits).
    pub fn span(&self, u: f64, left: bool) -> usize {
        let n = self.ctrl.len() - 1;
        let p = self.degree;
        let (a, b) = self.domain();
        if u >= b {
            // The last non-empty span.
            let mut s = n;
            while s > p && self.knots[s] >= self.knots[s + 1] {
                s -= 1;
            }
            return s;
        }
        if u <= a {
            let mut s = p;
            while s < n && self.knots[s + 1] <= self.knots[s] {
                s += 1;
            }
            return s;
        }
        // Largest s with knots[s] <= u (or < u for left limits), knots[s] < knots[s+1].
        let mut lo = p;
        let mut hi = n + 1;
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            let below = if left {
                self.knots[mid] < u
            } else {
                self.knots[mid] <= u
            };
            if below {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Basis functions of span `s` at `u` and their derivatives up to order `nd` (≤ 5):
    /// `out[k][r]` is the k-th derivative of basis function `s − p + r`.
    fn basis_derivs(&self, s: usize, u: f64, nd: usize) -> [[f64; 6]; 6] {
        let p = self.degree.min(5);
        let k = &self.knots;
        let mut ndu = [[0.0f64; 6]; 6];
        let mut left = [0.0f64; 6];
        let mut right = [0.0f64; 6];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = u - k[s + 1 - j];
            right[j] = k[s + j] - u;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }
        let mut ders = [[0.0f64; 6]; 6];
        for j in 0..=p {
            ders[0][j] = ndu[j][p];
        }
        let mut a = [[0.0f64; 6]; 2];
        for r in 0..=p {
            let (mut s1, mut s2) = (0usize, 1usize);
            a[0][0] = 1.0;
            for kk in 1..=nd.min(p) {
                let mut d = 0.0;
                let rk = r as isize - kk as isize;
                let pk = p - kk;
                if r >= kk {
                    a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                    d = a[s2][0] * ndu[rk as usize][pk];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if (r as isize - 1) <= pk as isize {
                    kk - 1
                } else {
                    p - r
                };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                    d += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                    d += a[s2][kk] * ndu[r][pk];
                }
                ders[kk][r] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        let mut f = p as f64;
        for (kk, row) in ders.iter_mut().enumerate().take(nd.min(p) + 1).skip(1) {
            for d in row.iter_mut().take(p + 1) {
                *d *= f;
            }
            f *= (p - kk) as f64;
        }
        ders
    }

    /// Position and derivatives up to order 3 at `u`; `left` takes left limits at knots.
    pub fn derivs(&self, u: f64, left: bool) -> [Vec3; 4] {
        self.derivs_in(self.span(u, left), u)
    }

    /// [`Self::derivs`] in knot span `s` (from [`Self::span`]), for loops that sample one
    /// span many times.
    pub(crate) fn derivs_in(&self, s: usize, u: f64) -> [Vec3; 4] {
        if !self.fast {
            return self.derivs_de_boor(s, u);
        }
        let Piece { mid, coef } = &self.pieces.get_or_init(|| self.taylor_pieces())[s];
        let h = u - mid;
        // Horner's scheme carrying the first three derivatives along (synthetic division):
        // after the loop d[k] holds c⁽ᵏ⁾(u) / k!.
        let mut d = [
            coef[self.degree],
            Vec3::zeros(),
            Vec3::zeros(),
            Vec3::zeros(),
        ];
        for j in (0..self.degree).rev() {
            d[3] = d[3] * h + d[2];
            d[2] = d[2] * h + d[1];
            d[1] = d[1] * h + d[0];
            d[0] = d[0] * h + coef[j];
        }
        [d[0], d[1], d[2] * 2.0, d[3] * 6.0]
    }

    /// `derivs` by the basis recursion (curves above degree 5 and the tests' reference).
    fn derivs_de_boor(&self, s: usize, u: f64) -> [Vec3; 4] {
        let d = self.basis_derivs(s, u, 3);
        let mut out = [Vec3::zeros(); 4];
        for (k, o) in out.iter_mut().enumerate() {
            for r in 0..=self.degree {
                *o += self.ctrl[s - self.degree + r] * d[k][r];
            }
        }
        out
    }

    /// Position at `u`.
    pub fn point(&self, u: f64) -> Vec3 {
        self.derivs(u, false)[0]
    }

    /// The coefficients of control points `s − p ..= s` in the k-th derivative at `u`, for
    /// building linear systems; returns the first index and the row of coefficients.
    pub fn basis_row(&self, u: f64, order: usize, left: bool) -> (usize, Vec<f64>) {
        let (first, row) = self.basis_row_array(u, order, left);
        (first, row[..=self.degree.min(5)].to_vec())
    }

    /// [`Self::basis_row`] without an allocation, for curves up to degree 5 (entries past
    /// the degree are zero); a system's assembly asks for a few hundred rows per curve.
    pub(crate) fn basis_row_array(&self, u: f64, order: usize, left: bool) -> (usize, [f64; 6]) {
        let s = self.span(u, left);
        let d = self.basis_derivs(s, u, order);
        (s - self.degree, d[order])
    }

    /// Arc length from `a` to `b` (metres): 16-point Gauss–Legendre on every knot span, halved
    /// until the halves agree with the whole. One rule per span is exact only while the speed
    /// is nearly polynomial; where it swings (a short span bending sharply, a curve that stops
    /// and turns back) a single rule was off by up to 0.2 %.
    pub fn arc_length(&self, a: f64, b: f64) -> f64 {
        // An empty interval: `b <= a` alone recursed without end on `a == b` (and on NaN).
        if !(b != a) {
            return 0.0;
        }
        if b < a {
            return -self.arc_length(b, a);
        }
        let mut cuts = vec![a];
        cuts.extend(self.breakpoints().into_iter().filter(|&k| k > a && k < b));
        cuts.push(b);
        let speed = |u: f64| self.derivs(u, false)[1].norm();
        cuts.windows(2)
            .map(|w| adaptive_gauss(w[0], w[1], gauss_legendre(w[0], w[1], speed), &speed, 0))
            .sum()
    }

    /// Parameter at arc length `s` from the domain start (Newton on the arc length, bracketed).
    pub fn param_at_length(&self, s: f64) -> f64 {
        let (a, b) = self.domain();
        let total = self.arc_length(a, b);
        let target = s.clamp(0.0, total);
        let (mut lo, mut hi) = (a, b);
        let mut u = a + (b - a) * target / total.max(1e-300);
        let mut last = f64::INFINITY;
        for _ in 0..200 {
            let f = self.arc_length(a, u) - target;
            if f.abs() < 1e-13 * total.max(1.0) {
                break;
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let speed = self.derivs(u, false)[1].norm();
            let next = u - f / speed.max(1e-300);
            // Newton while it at least halves the error; where the speed at `u` overstates
            // the speed ahead its steps crawl, and bisection takes over.
            u = if next > lo && next < hi && f.abs() < 0.5 * last {
                next
            } else {
                0.5 * (lo + hi)
            };
            last = f.abs();
        }
        u
    }
}

/// `whole` (the 16-point rule on [a, b]) refined by halving until the two halves agree with it
/// to 1e-14 relative, at most 12 levels deep.
fn adaptive_gauss(a: f64, b: f64, whole: f64, f: &impl Fn(f64) -> f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (left, right) = (gauss_legendre(a, m, f), gauss_legendre(m, b, f));
    let halves = left + right;
    if depth >= 12 || (halves - whole).abs() <= 1e-14 * halves.abs().max(1e-300) {
        return halves;
    }
    adaptive_gauss(a, m, left, f, depth + 1) + adaptive_gauss(m, b, right, f, depth + 1)
}

/// The 3 Gauss–Legendre points of [a, b] with their weights: exact for polynomials up to
/// degree 5, such as the product of two third derivatives of quintic basis functions.
pub fn gauss_legendre3_points(a: f64, b: f64) -> [(f64, f64); 3] {
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    let x = (0.6f64).sqrt();
    [
        (m - h * x, h * 5.0 / 9.0),
        (m, h * 8.0 / 9.0),
        (m + h * x, h * 5.0 / 9.0),
    ]
}

/// 16-point Gauss–Legendre quadrature of `f` over [a, b].
pub fn gauss_legendre(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    GL16.iter()
        .map(|&(x, w)| w * (f(m - h * x) + f(m + h * x)))
        .sum::<f64>()
        * h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic Bézier as a B-spline: value and derivatives against the Bernstein form.
    #[test]
    fn bezier_derivatives_match_closed_form() {
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(3.0, 2.0, 1.0),
            Vec3::new(4.0, 0.0, 2.0),
        ];
        let c = BSpline::try_new(3, vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0], p.to_vec())
            .expect("curve");
        let t: f64 = 0.3;
        let s = 1.0 - t;
        let pos =
            p[0] * s.powi(3) + p[1] * 3.0 * s * s * t + p[2] * 3.0 * s * t * t + p[3] * t.powi(3);
        let d1 =
            ((p[1] - p[0]) * s * s + (p[2] - p[1]) * 2.0 * s * t + (p[3] - p[2]) * t * t) * 3.0;
        let d3 = (p[3] - p[2] * 3.0 + p[1] * 3.0 - p[0]) * 6.0;
        let d = c.derivs(t, false);
        assert!((d[0] - pos).norm() < 1e-14);
        assert!((d[1] - d1).norm() < 1e-13);
        assert!((d[3] - d3).norm() < 1e-12);
    }

    #[test]
    fn arc_length_of_a_straight_line_and_its_inverse() {
        let c = BSpline::try_new(
            2,
            vec![0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0],
            vec![
                Vec3::zeros(),
                Vec3::new(0.2, 0.0, 0.0),
                Vec3::new(1.5, 0.0, 0.0),
                Vec3::new(3.0, 0.0, 0.0),
            ],
        )
        .expect("curve");
        assert!((c.arc_length(0.0, 1.0) - 3.0).abs() < 1e-13);
        let u = c.param_at_length(1.7);
        assert!((c.point(u).x - 1.7).abs() < 1e-12);
    }
}
