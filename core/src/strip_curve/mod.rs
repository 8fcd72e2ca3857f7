//! Strip curves (paper §3.4): each A or G polyline of a web becomes a C3 quintic spline that
//! passes through its nodes, whose osculating plane at every node is tangent to the web (A) or
//! contains the web normal (G), and that follows the refined polyline in the least-squares sense
//! with a fairness term.
//!
//! The spline is a degree-5 B-spline with double interior knots (quintic Bézier pieces joined
//! C3): at every node and, by default, at the in-between point of every node span (see
//! [`StripCurveOptions::split_spans`]). It is parameterised by chord length in metres through
//! the refined polyline. The node condition is imposed about the tangent (see
//! [`normal_across`]): `c″ · d = 0` with `d` built from the normal and the tangent of the
//! previous pass, which converges in a few passes to the exact condition.

// Numeric kernels here index several arrays in step; index loops read better than zips.
#![allow(clippy::needless_range_loop)]

mod kkt;

use crate::bspline::{BSpline, gauss_legendre3_points};

const FAIR_ORDER: usize = 3;
use crate::error::WebError;
use crate::web::{Role, Vec3};

/// Options of the fit.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct StripCurveOptions {
    /// Weight of `∫|c‴|²` against the squared distances to the in-between points, scaled by
    /// the mean knot spacing to the fifth so it does not depend on units (default 1e-3).
    pub fairness: f64,
    /// Largest angle (degrees) between the osculating plane at a node and its target plane
    /// (default 0.001°: the contract asks 0.01°).
    pub osculating_tol_deg: f64,
    /// Passes of the G tangent update at most (default 12).
    pub max_passes: usize,
    /// Put a double knot inside every node span as well (default true). With knots at the
    /// nodes only, the C3 conditions leave about one free scalar per node once the nodes and
    /// both osculating conditions are imposed, and the normal part of the third derivative
    /// on either side of a node is then fixed by positions and normals alone: discrete normals
    /// (off the smooth ones by ~0.1°) make the fit ring, with torsion oscillating by several
    /// 1/m. The extra knot gives each span its own normal freedom and removes the ringing; the
    /// nodes stay segment ends and the spline stays a degree-5 B-spline with double knots.
    pub split_spans: bool,
}

impl Default for StripCurveOptions {
    fn default() -> Self {
        StripCurveOptions {
            fairness: 1e-3,
            osculating_tol_deg: 1e-3,
            max_passes: 12,
            split_spans: true,
        }
    }
}

/// A fitted strip curve.
#[derive(Debug, Clone, PartialEq)]
pub struct StripCurve {
    pub spline: BSpline,
    /// Parameter of every node (the interior knots and the ends).
    pub node_params: Vec<f64>,
    /// Parameter of the in-between point of every node span (the middle of the span where a
    /// span has none): where mid-grid features sit.
    pub mid_params: Vec<f64>,
    pub role: Role,
    /// Largest osculating-plane error at the nodes (degrees).
    pub osculating_error_deg: f64,
}

/// The web normal made perpendicular to the curve tangent `t`.
///
/// A discrete web normal is the normal of a plane through neighbouring nodes; for a smooth
/// curve through those nodes that chord plane is rotated against the osculating plane about
/// the principal normal by about κτh²/6 (h the node spacing), so it does not contain the
/// curve's tangent: ~0.2° on the roof. No curve can then have the discrete normal as binormal,
/// and insisting on it makes the fit ring. The osculating-plane condition is therefore the
/// roll about the tangent: for A the binormal is this projected normal, for G the osculating
/// plane contains it (for G both forms are the same condition, since the binormal is
/// perpendicular to the tangent).
pub fn normal_across(normal: &Vec3, t: &Vec3) -> Vec3 {
    let n = normal.normalize();
    let t = t.normalize();
    (n - t * n.dot(&t)).normalize()
}

/// The direction `d` of the linear node condition `c″ · d = 0` for a tangent estimate `t`:
/// the projected normal (A: the principal normal lies in the tangent plane) or `n × t` (G: the
/// principal normal lies in the plane of the normal and the tangent).
fn plane_row_direction(normal: &Vec3, t: &Vec3, role: Role) -> Vec3 {
    let np = normal_across(normal, t);
    match role {
        Role::A => np,
        Role::G => np.cross(&t.normalize()),
    }
}

/// Angle (degrees) between the osculating plane at parameter `u` and its target, about the
/// tangent (see [`normal_across`]): tangent to the web (A) or containing the normal (G).
/// 0 where the curve is straight (no osculating plane).
pub fn osculating_error_deg(spline: &BSpline, u: f64, normal: &Vec3, role: Role) -> f64 {
    let d = spline.derivs(u, false);
    let b = d[1].cross(&d[2]);
    let bn = b.norm();
    if bn <= 1e-14 * d[1].norm_squared() * d[1].norm().max(1e-300) {
        return 0.0;
    }
    let b = b / bn;
    let n = normal_across(normal, &d[1]);
    let s = match role {
        Role::A => b.cross(&n).norm(),
        Role::G => b.dot(&n).abs(),
    };
    s.clamp(0.0, 1.0).asin().to_degrees()
}

/// Angle (degrees) between the curve's tangent at `u` and the tangent plane of the discrete
/// `normal`: the discrepancy between the discrete web and any smooth curve through its nodes
/// (reported, not constrained).
pub fn tangent_tilt_deg(spline: &BSpline, u: f64, normal: &Vec3) -> f64 {
    let t = spline.derivs(u, false)[1].normalize();
    t.dot(&normal.normalize())
        .abs()
        .clamp(0.0, 1.0)
        .asin()
        .to_degrees()
}

/// A vertex of the refined polyline between two nodes, fitted in the least-squares sense.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InBetween {
    /// The node span it lies in: between nodes `span` and `span + 1`.
    pub span: usize,
    /// Position (metres).
    pub point: Vec3,
}

/// Fits the strip curve through `nodes` (metres) with unit web `normals` at them. `between`
/// holds points to follow: `(segment k, point)` lies between nodes k and k + 1 (the refined
/// polyline's in-between vertices, fitted at the middle of the segment's parameter range).
pub fn fit_strip_curve(
    nodes: &[Vec3],
    normals: &[Vec3],
    role: Role,
    between: &[InBetween],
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
    // Node parameters by chord length through the in-between points (the refined polyline),
    // and one extra double knot inside every node span (see `StripCurveOptions::split_spans`).
    let mut mid_pt: Vec<Option<Vec3>> = vec![None; n_seg];
    for b in between {
        if b.span >= n_seg {
            return Err(WebError::Generator(format!(
                "in-between point of span {} on a curve of {n_seg} spans",
                b.span
            )));
        }
        mid_pt[b.span] = Some(b.point);
    }
    let mut u = vec![0.0];
    let mut u_mid = Vec::with_capacity(n_seg);
    for k in 0..n_seg {
        let (a, b) = (nodes[k], nodes[k + 1]);
        let (h1, h2) = match mid_pt[k] {
            Some(m) => ((m - a).norm(), (b - m).norm()),
            None => {
                let h = 0.5 * (b - a).norm();
                (h, h)
            }
        };
        if !(h1 > 1e-9 && h2 > 1e-9) {
            return Err(WebError::Generator(format!(
                "nodes {k} and {} of the strip curve coincide with each other or with their in-between point",
                k + 1
            )));
        }
        let u0 = u[k];
        u_mid.push(u0 + h1);
        u.push(u0 + h1 + h2);
    }
    let p = 5;
    let mut knots = vec![0.0; p + 1];
    for k in 0..n_seg {
        if opts.split_spans {
            knots.extend([u_mid[k], u_mid[k]]);
        }
        if k + 1 < n_seg {
            knots.extend([u[k + 1], u[k + 1]]);
        }
    }
    knots.extend(vec![u[n_seg]; p + 1]);
    let m = knots.len() - p - 1;
    let normals: Vec<Vec3> = normals.iter().map(|v| v.normalize()).collect();
    // Tangent estimates for the node conditions (chords to the neighbours, then the tangent of
    // the previous pass).
    let mut tangents: Vec<Vec3> = (0..nodes.len())
        .map(|k| (nodes[(k + 1).min(n_seg)] - nodes[k.saturating_sub(1)]).normalize())
        .collect();
    // A template spline to evaluate basis rows (control points are irrelevant for the basis).
    let basis = BSpline::try_basis(p, knots.clone(), vec![Vec3::zeros(); m])
        .map_err(WebError::Generator)?;
    let hbar = u[n_seg] / (n_seg * if opts.split_spans { 2 } else { 1 }) as f64;
    let lambda = opts.fairness * hbar.powi(2 * FAIR_ORDER as i32 - 1);
    // Quadratic objective in the 3m unknowns (x, y, z per control point are coupled by
    // the normal conditions; the objective itself is separable per coordinate), kept as one
    // m × m band: control points interact only within one basis support, |a − b| ≤ p.
    let mut q1 = vec![[0.0f64; 6]; m];
    let mut rhs = vec![0.0; 3 * m];
    let mut add = |i: usize, j: usize, v: f64| {
        if j >= i {
            q1[i][j - i] += v;
        }
    };
    for b in between {
        let (um, pt) = (u_mid[b.span], b.point);
        let (first, row) = basis.basis_row_array(um, 0, false);
        let row = &row[..=p];
        for (a, &ba) in row.iter().enumerate() {
            for (b, &bb) in row.iter().enumerate() {
                add(first + a, first + b, ba * bb);
            }
            for d in 0..3 {
                rhs[3 * (first + a) + d] += ba * pt[d];
            }
        }
    }
    for w in basis.breakpoints().windows(2) {
        // ∫ over the span of |c‴|²: the integrand is a polynomial of degree 2(p − 3), which
        // the 3-point rule integrates exactly.
        let (a0, a1) = (w[0], w[1]);
        let mid = 0.5 * (a0 + a1);
        let first = basis.span(mid, false) - p;
        let mut block = [[0.0; 6]; 6];
        for (t, w) in gauss_legendre3_points(a0, a1) {
            let (f, r) = basis.basis_row_array(t, FAIR_ORDER, false);
            debug_assert_eq!(f, first);
            for a in 0..=p {
                for b in 0..=p {
                    block[a][b] += w * r[a] * r[b];
                }
            }
        }
        for a in 0..=p {
            for b in 0..=p {
                add(first + a, first + b, lambda * block[a][b]);
            }
        }
    }
    let singular = || {
        WebError::Generator(
            "the strip-curve system is singular (degenerate nodes or normals)".into(),
        )
    };
    let rows = kkt::NodeRows {
        m,
        p,
        q1: &q1,
        rhs: &rhs,
        pos: (0..=n_seg)
            .map(|k| basis.basis_row_array(u[k], 0, k == n_seg))
            .collect(),
        second: (0..=n_seg)
            .map(|k| basis.basis_row_array(u[k], 2, k == n_seg))
            .collect(),
        nodes,
    };
    // Below four nodes the fairness alone may leave a direction of one coordinate free (a
    // quadratic through two or three nodes), which only the plane rows fix.
    let reduced = (nodes.len() >= 4)
        .then(|| kkt::Reduced::new(&rows))
        .flatten();
    let mut result = None;
    let mut err = f64::INFINITY;
    for _pass in 0..opts.max_passes.max(1) {
        let dirs: Vec<Vec3> = (0..=n_seg)
            .map(|k| plane_row_direction(&normals[k], &tangents[k], role))
            .collect();
        let ctrl = match reduced.as_ref().and_then(|r| r.solve(&rows, &dirs)) {
            Some(ctrl) => ctrl,
            None => kkt::solve_full(&rows, &dirs).ok_or_else(singular)?,
        };
        if ctrl.iter().any(|c| !c.iter().all(|v| v.is_finite())) {
            return Err(singular());
        }
        // A trial pass is evaluated at its nodes only: the basis recursion, no pieces.
        let spline = BSpline::try_basis(p, knots.clone(), ctrl).map_err(WebError::Generator)?;
        err = u
            .iter()
            .zip(&normals)
            .map(|(&uk, nrm)| osculating_error_deg(&spline, uk, nrm, role))
            .fold(0.0, f64::max);
        for (k, &uk) in u.iter().enumerate() {
            let d1 = spline.derivs(uk, k == n_seg)[1];
            if d1.norm() > 0.0 {
                tangents[k] = d1.normalize();
            }
        }
        result = Some(spline);
        if err <= opts.osculating_tol_deg {
            break;
        }
    }
    let spline = result
        .ok_or_else(|| WebError::Generator("no pass ran".into()))?
        .into_fast();
    Ok(StripCurve {
        spline,
        node_params: u,
        mid_params: u_mid,
        role,
        osculating_error_deg: err,
    })
}

/// Frenet frame and curvatures of a curve at one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// The curve point (metres).
    pub point: Vec3,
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
    frame_from(&spline.derivs(u, false))
}

/// The frame from a curve's position and first three derivatives at a point.
pub(crate) fn frame_from(d: &[Vec3; 4]) -> Option<Frame> {
    let speed = d[1].norm();
    let c = d[1].cross(&d[2]);
    let cn = c.norm();
    if speed <= 0.0 || cn <= 1e-14 * speed.powi(2) {
        return None;
    }
    let t = d[1] * speed.recip();
    let b = c * cn.recip();
    Some(Frame {
        point: d[0],
        t,
        n: b.cross(&t),
        b,
        kappa: cn / (speed * speed * speed),
        tau: c.dot(&d[3]) / (cn * cn),
        speed,
    })
}
