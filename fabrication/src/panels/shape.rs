//! The shape a glass panel takes between its two mullions.
//!
//! Clamped along two edges and free at its ends, a plate bent and twisted onto two curves
//! takes, to first order, the surface ruled by straight lines square to both edges: for two
//! straight skew edges that is the saddle `z = c·x·y` of plate theory (every bending moment
//! and edge force of a free end vanishes on it). Joining the two edges' points at the same
//! fraction of their spans instead would, on a panel whose ends run at a slant to its
//! mullions (the facade's rhombi, 30–60° off square), bow the glass across by tens of
//! millimetres it has no reason to take, and bend it across as much as along.
//!
//! So each panel's grid keeps its rows from corner to corner (the ends are cut lines, and the
//! development lays the grid flat), but every inner point of a row is moved onto the ruled
//! surface whose rulings are square to the two edges' mean direction.

use lamella_core::Vec3;

/// A C² curve through points at the parameters 0, 1, 2, … (a clamped cubic spline per
/// coordinate, its end slopes from the cubic through the last four points), continued past
/// its ends by the parabola of its end value, slope and second derivative.
pub(crate) struct Spline {
    p: Vec<Vec3>,
    /// Second derivatives at the points.
    m: Vec<Vec3>,
    /// First derivatives at the two ends.
    d: [Vec3; 2],
}

impl Spline {
    /// The spline through `p` (at least four points), or `None`.
    pub(crate) fn through(p: &[Vec3]) -> Option<Spline> {
        let n = p.len();
        if n < 4 {
            return None;
        }
        let d0 = (p[1] * 18.0 - p[0] * 11.0 - p[2] * 9.0 + p[3] * 2.0) / 6.0;
        let d1 = (p[n - 1] * 11.0 - p[n - 2] * 18.0 + p[n - 3] * 9.0 - p[n - 4] * 2.0) / 6.0;
        // Tridiagonal system for the second derivatives (unit steps), solved by elimination.
        let mut diag = vec![4.0; n];
        let mut rhs: Vec<Vec3> = (0..n)
            .map(|i| match i {
                0 => (p[1] - p[0] - d0) * 6.0,
                i if i == n - 1 => (d1 - (p[n - 1] - p[n - 2])) * 6.0,
                i => (p[i + 1] - p[i] * 2.0 + p[i - 1]) * 6.0,
            })
            .collect();
        diag[0] = 2.0;
        diag[n - 1] = 2.0;
        for i in 1..n {
            let w = 1.0 / diag[i - 1];
            diag[i] -= w;
            let prev = rhs[i - 1];
            rhs[i] -= prev * w;
        }
        let mut m = vec![Vec3::zeros(); n];
        m[n - 1] = rhs[n - 1] / diag[n - 1];
        for i in (0..n - 1).rev() {
            m[i] = (rhs[i] - m[i + 1]) / diag[i];
        }
        Some(Spline {
            p: p.to_vec(),
            m,
            d: [d0, d1],
        })
    }

    /// The point and the first derivative at parameter `s`.
    pub(crate) fn eval(&self, s: f64) -> (Vec3, Vec3) {
        let last = (self.p.len() - 1) as f64;
        if s < 0.0 {
            let (p, d, m) = (self.p[0], self.d[0], self.m[0]);
            return (p + d * s + m * (0.5 * s * s), d + m * s);
        }
        if s > last {
            let k = self.p.len() - 1;
            let (p, d, m, e) = (self.p[k], self.d[1], self.m[k], s - last);
            return (p + d * e + m * (0.5 * e * e), d + m * e);
        }
        let i = (s.floor() as usize).min(self.p.len() - 2);
        let t = s - i as f64;
        let (a, b) = (1.0 - t, t);
        let (p0, p1, m0, m1) = (self.p[i], self.p[i + 1], self.m[i], self.m[i + 1]);
        let pos = p0 * a + p1 * b + (m0 * (a * a * a - a) + m1 * (b * b * b - b)) / 6.0;
        let der = p1 - p0 + (m1 * (3.0 * b * b - 1.0) - m0 * (3.0 * a * a - 1.0)) / 6.0;
        (pos, der)
    }
}

/// Newton steps of the ruling and projection solves at most, and their tolerance in the
/// parameter (points of a 17-point span: 1e-10 of a step is far below a micrometre).
const SOLVE_STEPS: usize = 30;
const SOLVE_TOL: f64 = 1e-10;

/// A root of `f` near `x0` by the secant method, `None` if it does not settle.
fn secant(f: impl Fn(f64) -> Option<f64>, x0: f64) -> Option<f64> {
    let (mut a, mut b) = (x0, x0 + 1e-3);
    let (mut fa, mut fb) = (f(a)?, f(b)?);
    for _ in 0..SOLVE_STEPS {
        if fb == 0.0 || (b - a).abs() < SOLVE_TOL {
            return Some(b);
        }
        let den = fb - fa;
        if den == 0.0 {
            return None;
        }
        let c = b - fb * (b - a) / den;
        (a, fa) = (b, fb);
        b = c;
        fb = f(b)?;
    }
    ((b - a).abs() < 1e3 * SOLVE_TOL).then_some(b)
}

/// The two edges of a panel and its rulings square to their mean direction.
pub(crate) struct Between {
    a: Spline,
    b: Spline,
}

impl Between {
    pub(crate) fn new(e1: &[Vec3], e2: &[Vec3]) -> Option<Between> {
        Some(Between {
            a: Spline::through(e1)?,
            b: Spline::through(e2)?,
        })
    }

    /// The ruling from edge 1 at parameter `s`: its two ends and the mean unit tangent it is
    /// square to.
    fn ruling(&self, s: f64) -> Option<(Vec3, Vec3, Vec3)> {
        let (pa, da) = self.a.eval(s);
        let ta = da.try_normalize(1e-15)?;
        let square = |r: f64| -> Option<f64> {
            let (pb, db) = self.b.eval(r);
            Some((pb - pa).dot(&(ta + db.try_normalize(1e-15)?)))
        };
        let r = secant(square, s)?;
        let (pb, db) = self.b.eval(r);
        let mean = (ta + db.try_normalize(1e-15)?).try_normalize(1e-15)?;
        Some((pa, pb, mean))
    }

    /// `q` moved onto the ruled surface: onto the ruling whose normal plane holds it, at the
    /// foot of `q` on that ruling.
    pub(crate) fn onto(&self, q: Vec3, s0: f64) -> Option<Vec3> {
        let off = |s: f64| -> Option<f64> {
            let (pa, _, mean) = self.ruling(s)?;
            Some((q - pa).dot(&mean))
        };
        let s = secant(off, s0)?;
        let (pa, pb, _) = self.ruling(s)?;
        let r = pb - pa;
        let l2 = r.norm_squared();
        (l2 > 0.0).then(|| pa + r * ((q - pa).dot(&r) / l2))
    }
}

/// The panel's grid between edges `e1` and `e2` (as many points each, at equal steps of their
/// spans): row k from `e1[k]` to `e2[k]` in `cols` points, its inner points on the surface
/// ruled square to the edges. `None` where a solve fails.
pub(crate) fn grid(e1: &[Vec3], e2: &[Vec3], cols: usize) -> Option<Vec<Vec3>> {
    let rows = e1.len();
    if rows != e2.len() || cols < 2 {
        return None;
    }
    let between = Between::new(e1, e2)?;
    let mut out = Vec::with_capacity(rows * cols);
    for k in 0..rows {
        let (p, q) = (e1[k], e2[k]);
        for j in 0..cols {
            let v = j as f64 / (cols - 1) as f64;
            out.push(match j {
                0 => p,
                j if j == cols - 1 => q,
                _ => between.onto(p + (q - p) * v, k as f64)?,
            });
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spline reproduces a cubic exactly, inside and (by its end parabola, for a
    /// parabola) past its ends.
    #[test]
    fn the_spline_is_exact_on_cubics_and_parabolas() {
        let f = |s: f64| Vec3::new(s, 0.3 * s * s - 0.01 * s * s * s, 1.0 - 0.2 * s);
        let pts: Vec<Vec3> = (0..9).map(|k| f(k as f64)).collect();
        let sp = Spline::through(&pts).expect("spline");
        for s in [0.0, 0.3, 2.5, 7.9, 8.0] {
            assert!((sp.eval(s).0 - f(s)).norm() < 1e-12, "at {s}");
        }
        let g = |s: f64| Vec3::new(s, 0.3 * s * s, 0.0);
        let pts: Vec<Vec3> = (0..9).map(|k| g(k as f64)).collect();
        let sp = Spline::through(&pts).expect("spline");
        for s in [-2.0, -0.5, 8.5, 11.0] {
            assert!((sp.eval(s).0 - g(s)).norm() < 1e-12, "at {s}");
            assert!((sp.eval(s).1 - Vec3::new(1.0, 0.6 * s, 0.0)).norm() < 1e-12);
        }
    }

    /// Two skew straight edges of a rhombus (ends at 40° to square): the grid lies on the
    /// saddle z = c·x·y, which straight rows between points at equal fractions of the two
    /// edges leave by about a centimetre in the middle.
    #[test]
    fn a_skewed_panel_lies_on_the_saddle() {
        let (len, wid, c) = (3.0, 0.9, 0.06);
        let shift = wid * 40f64.to_radians().tan();
        let z = |x: f64, y: f64| c * x * y;
        let e1: Vec<Vec3> = (0..17)
            .map(|k| {
                let y = len * k as f64 / 16.0;
                Vec3::new(0.0, y, z(0.0, y))
            })
            .collect();
        let e2: Vec<Vec3> = (0..17)
            .map(|k| {
                let y = shift + len * k as f64 / 16.0;
                Vec3::new(wid, y, z(wid, y))
            })
            .collect();
        let g = grid(&e1, &e2, 7).expect("grid");
        let off = g
            .iter()
            .map(|p| (p.z - z(p.x, p.y)).abs())
            .fold(0.0, f64::max);
        // Rulings square to the mean of two tangents that differ by the twist: on the
        // saddle to within its slope squared.
        assert!(off < 2e-4, "off the saddle by {off} m");
        let mid = (e1[8] + e2[8]) * 0.5;
        assert!((mid.z - z(mid.x, mid.y)).abs() > 0.005);
        // Every row still runs from edge to edge.
        assert_eq!(g[0], e1[0]);
        assert_eq!(g[16 * 7 + 6], e2[16]);
    }
}
