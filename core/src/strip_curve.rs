//! Strip curves (paper §3.4): each A or G polyline of a web becomes a C3 quintic spline that
//! passes through its nodes, whose osculating plane at every node is tangent to the web (A) or
//! contains the web normal (G), and that follows the refined polyline in the least-squares sense
//! with a fairness term.
//!
//! The spline is a degree-5 B-spline with double interior knots at the nodes (exactly the
//! quintic Bézier segments joined C3), parameterised by chord length in metres. All conditions
//! are linear in the control points except the G condition `det(c′, c″, n) = 0`; it is solved
//! as `(n × t)·c″ = 0` with the tangent `t` of the previous pass, which converges in a few
//! passes (t then is the tangent of the result, and the condition is exact).

// Numeric kernels here index several arrays in step; index loops read better than zips.
#![allow(clippy::needless_range_loop)]

use faer::Mat;
use faer::linalg::solvers::Solve;

use crate::bspline::{BSpline, gauss_legendre};
use crate::error::WebError;
use crate::web::{Role, Vec3};

/// Options of the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripCurveOptions {
    /// Weight of `∫|c‴|²` against the squared distances to the in-between points, scaled by
    /// the mean node spacing to the fifth so it does not depend on units (default 1e-4).
    pub fairness: f64,
    /// Largest angle (degrees) between the osculating plane at a node and its target plane
    /// (default 0.001°: the contract asks 0.01°).
    pub osculating_tol_deg: f64,
    /// Passes of the G tangent update at most (default 12).
    pub max_passes: usize,
}

impl Default for StripCurveOptions {
    fn default() -> Self {
        StripCurveOptions {
            fairness: 1e-4,
            osculating_tol_deg: 1e-3,
            max_passes: 12,
        }
    }
}

/// A fitted strip curve.
#[derive(Debug, Clone, PartialEq)]
pub struct StripCurve {
    pub spline: BSpline,
    /// Parameter of every node (the interior knots and the ends).
    pub node_params: Vec<f64>,
    pub role: Role,
    /// Largest osculating-plane error at the nodes (degrees).
    pub osculating_error_deg: f64,
}

/// Angle (degrees) between the osculating plane at parameter `u` and its target: tangent to
/// the web (A) or containing the normal (G). 0 where the curve is straight (no plane).
pub fn osculating_error_deg(spline: &BSpline, u: f64, normal: &Vec3, role: Role) -> f64 {
    let d = spline.derivs(u, false);
    let b = d[1].cross(&d[2]);
    let bn = b.norm();
    if bn <= 1e-14 * d[1].norm_squared() * d[1].norm().max(1e-300) {
        return 0.0;
    }
    let b = b / bn;
    let n = normal.normalize();
    let s = match role {
        Role::A => b.cross(&n).norm(),
        Role::G => b.dot(&n).abs(),
    };
    s.clamp(0.0, 1.0).asin().to_degrees()
}

/// Fits the strip curve through `nodes` (metres) with unit web `normals` at them. `between`
/// holds points to follow: `(segment k, point)` lies between nodes k and k + 1 (the refined
/// polyline's in-between vertices, fitted at the middle of the segment's parameter range).
pub fn fit_strip_curve(
    nodes: &[Vec3],
    normals: &[Vec3],
    role: Role,
    between: &[(usize, Vec3)],
    opts: &StripCurveOptions,
) -> Result<StripCurve, WebError> {
    let n_seg = nodes.len().saturating_sub(1);
    if n_seg == 0 || normals.len() != nodes.len() {
        return Err(WebError::Generator(format!(
            "a strip curve needs at least two nodes with a normal each ({} nodes, {} normals)",
            nodes.len(),
            normals.len()
        )));
    }
    let mut u = vec![0.0];
    for w in nodes.windows(2) {
        let h = (w[1] - w[0]).norm();
        if !(h > 1e-9) {
            return Err(WebError::Generator("two consecutive nodes coincide".into()));
        }
        u.push(u[u.len() - 1] + h);
    }
    let p = 5;
    let mut knots = vec![0.0; p + 1];
    for &uk in &u[1..n_seg] {
        knots.extend([uk, uk]);
    }
    knots.extend(vec![u[n_seg]; p + 1]);
    let m = knots.len() - p - 1;
    let normals: Vec<Vec3> = normals.iter().map(|v| v.normalize()).collect();
    // Tangent estimates for the G condition: the polygon, projected into the tangent plane.
    let mut tangents: Vec<Vec3> = (0..nodes.len())
        .map(|k| {
            let a = nodes[k.saturating_sub(1)];
            let b = nodes[(k + 1).min(n_seg)];
            let t = b - a;
            (t - normals[k] * t.dot(&normals[k])).normalize()
        })
        .collect();
    // A template spline to evaluate basis rows (control points are irrelevant for the basis).
    let basis =
        BSpline::try_new(p, knots.clone(), vec![Vec3::zeros(); m]).map_err(WebError::Generator)?;
    let hbar = u[n_seg] / n_seg as f64;
    let lambda = opts.fairness * hbar.powi(5);
    // Quadratic objective in the 3m unknowns (x, y, z per control point are coupled by
    // the normal conditions; the objective itself is separable per coordinate).
    let nx = 3 * m;
    let mut q = Mat::<f64>::zeros(nx, nx);
    let mut rhs = vec![0.0; nx];
    for &(k, pt) in between {
        if k >= n_seg {
            return Err(WebError::Generator(format!(
                "in-between point of segment {k} on a curve of {n_seg} segments"
            )));
        }
        let um = 0.5 * (u[k] + u[k + 1]);
        let (first, row) = basis.basis_row(um, 0, false);
        for (a, &ba) in row.iter().enumerate() {
            for (b, &bb) in row.iter().enumerate() {
                for d in 0..3 {
                    q[(3 * (first + a) + d, 3 * (first + b) + d)] += ba * bb;
                }
            }
            for d in 0..3 {
                rhs[3 * (first + a) + d] += ba * pt[d];
            }
        }
    }
    for w in u.windows(2) {
        // ∫ over the span of |c‴|², by Gauss–Legendre on the (polynomial) integrand's rows.
        let (a0, a1) = (w[0], w[1]);
        let mid = 0.5 * (a0 + a1);
        let (first, _) = basis.basis_row(mid, 3, false);
        let mut block = vec![vec![0.0; p + 1]; p + 1];
        for a in 0..=p {
            for b in 0..=p {
                block[a][b] = gauss_legendre(a0, a1, |t| {
                    let (f, r) = basis.basis_row(t, 3, false);
                    debug_assert_eq!(f, first);
                    r[a] * r[b]
                });
            }
        }
        for a in 0..=p {
            for b in 0..=p {
                for d in 0..3 {
                    q[(3 * (first + a) + d, 3 * (first + b) + d)] += lambda * block[a][b];
                }
            }
        }
    }
    let mut result = None;
    let mut err = f64::INFINITY;
    for _pass in 0..opts.max_passes.max(1) {
        // Constraint rows: interpolation (3 per node) and two plane conditions per node.
        let mut crow: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
        for (k, &uk) in u.iter().enumerate() {
            let left = k == n_seg;
            let (f0, r0) = basis.basis_row(uk, 0, left);
            for d in 0..3 {
                crow.push((
                    r0.iter()
                        .enumerate()
                        .map(|(a, &v)| (3 * (f0 + a) + d, v))
                        .collect(),
                    nodes[k][d],
                ));
            }
            let nrm = normals[k];
            let (f1, r1) = basis.basis_row(uk, 1, left);
            let (f2, r2) = basis.basis_row(uk, 2, left);
            let dir = |f: usize, r: &[f64], v: Vec3| -> Vec<(usize, f64)> {
                let mut out = Vec::new();
                for (a, &c) in r.iter().enumerate() {
                    for d in 0..3 {
                        out.push((3 * (f + a) + d, c * v[d]));
                    }
                }
                out
            };
            crow.push((dir(f1, &r1, nrm), 0.0));
            let second = match role {
                Role::A => nrm,
                Role::G => nrm.cross(&tangents[k]),
            };
            crow.push((dir(f2, &r2, second), 0.0));
        }
        let nc = crow.len();
        let size = nx + nc;
        let mut kkt = Mat::<f64>::zeros(size, size);
        let mut b = Mat::<f64>::zeros(size, 1);
        for i in 0..nx {
            for j in 0..nx {
                kkt[(i, j)] = q[(i, j)];
            }
            kkt[(i, i)] += 1e-12;
            b[(i, 0)] = rhs[i];
        }
        for (c, (row, val)) in crow.iter().enumerate() {
            for &(i, v) in row {
                kkt[(nx + c, i)] += v;
                kkt[(i, nx + c)] += v;
            }
            b[(nx + c, 0)] = *val;
        }
        let lu = kkt.full_piv_lu();
        lu.solve_in_place(&mut b);
        let ctrl: Vec<Vec3> = (0..m)
            .map(|i| Vec3::new(b[(3 * i, 0)], b[(3 * i + 1, 0)], b[(3 * i + 2, 0)]))
            .collect();
        if ctrl.iter().any(|c| !c.iter().all(|v| v.is_finite())) {
            return Err(WebError::Generator(
                "the strip-curve system is singular (degenerate nodes or normals)".into(),
            ));
        }
        let spline = BSpline::try_new(p, knots.clone(), ctrl).map_err(WebError::Generator)?;
        err = u
            .iter()
            .zip(&normals)
            .map(|(&uk, nrm)| osculating_error_deg(&spline, uk, nrm, role))
            .fold(0.0, f64::max);
        for (k, &uk) in u.iter().enumerate() {
            let d1 = spline.derivs(uk, k == n_seg)[1];
            let t = d1 - normals[k] * d1.dot(&normals[k]);
            if t.norm() > 0.0 {
                tangents[k] = t.normalize();
            }
        }
        result = Some(spline);
        if role == Role::A || err <= opts.osculating_tol_deg {
            break;
        }
    }
    let spline = result.ok_or_else(|| WebError::Generator("no pass ran".into()))?;
    Ok(StripCurve {
        spline,
        node_params: u,
        role,
        osculating_error_deg: err,
    })
}

/// Frenet frame and curvatures of a curve at one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Unit tangent, principal normal and binormal.
    pub t: Vec3,
    pub n: Vec3,
    pub b: Vec3,
    /// Curvature κ and torsion τ (1/m).
    pub kappa: f64,
    pub tau: f64,
    /// |c′| (metres per unit parameter).
    pub speed: f64,
}

impl Frame {
    /// The Darboux vector `r = τ·t + κ·b`: the ruling of the rectifying developable.
    pub fn darboux(&self) -> Vec3 {
        self.t * self.tau + self.b * self.kappa
    }

    /// Far boundary offset of a strip of width `w` (metres): `w / (r·b) · r`.
    pub fn far_offset(&self, w: f64) -> Option<Vec3> {
        let r = self.darboux();
        let rb = r.dot(&self.b);
        (rb.abs() > 1e-12).then(|| r * (w / rb))
    }
}

/// The frame at `u` (right limits at knots); `None` where the curve is straight.
pub fn frame(spline: &BSpline, u: f64) -> Option<Frame> {
    let d = spline.derivs(u, false);
    let speed = d[1].norm();
    let c = d[1].cross(&d[2]);
    let cn = c.norm();
    if speed <= 0.0 || cn <= 1e-14 * speed.powi(2) {
        return None;
    }
    let t = d[1] / speed;
    let b = c / cn;
    Some(Frame {
        t,
        n: b.cross(&t),
        b,
        kappa: cn / speed.powi(3),
        tau: c.dot(&d[3]) / (cn * cn),
        speed,
    })
}
