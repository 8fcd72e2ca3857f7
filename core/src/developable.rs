//! AGG webs on folded developable surfaces (paper §2.3): a planar 3-web of straight lines,
//! folded along one of its families, which become the rulings.
//!
//! Node `(i, j)` lies in the plane at `H(i·a + j·b)`, with `H` the projective map
//! `q ↦ q / (1 + p·q)`. A projective map keeps lines straight, so the u-lines, the v-lines
//! and the diagonals (`i + j` constant) stay straight; with `p ≠ 0` each family runs through a
//! common point, and the web folds into a cone instead of a cylinder. The sheet is then folded
//! along every inner diagonal by its own angle, a rigid motion of the part beyond it.
//!
//! Why the result is exact: at a node on a fold line, its u- and v-neighbours with larger
//! `i + j` lie on one side and the others on the other side, each pair collinear with the node
//! before folding. A rotation about the fold line then keeps the angle within each side and
//! changes the two angles across the fold by the same amount, so opposite angles stay equal
//! (eq. 9). The common bisector of both geodesic pairs is orthogonal to the fold line, i.e. to
//! the diagonal polyline through the node, which is therefore asymptotic (eq. 12).
//!
//! A fold of zero leaves the geodesics straight and their bisector undefined, so every fold
//! must turn. These webs are the non-cylindrical starting points of the AGG corpus.

use crate::error::WebError;
use crate::web::{Closure, Families, Family, Role, Vec3, Web};

/// Parameters of a folded developable AGG web (metres, degrees).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DevelopableAggOptions {
    pub rows: usize,
    pub cols: usize,
    /// Step `a` of the planar grid along u (metres).
    pub u_step_m: [f64; 2],
    /// Step `b` of the planar grid along v (metres).
    pub v_step_m: [f64; 2],
    /// Perspective `p` of the projective map (1/m): zero for a generalised cylinder, otherwise
    /// the rulings meet in a cone's apex. `1 + p·q` must stay above 0.05 on the grid.
    pub perspective_per_m: [f64; 2],
    /// Fold angle at each inner diagonal `i + j = 1 ..= rows + cols − 3`, in order (degrees,
    /// none zero): how sharply the sheet turns there.
    pub folds_deg: Vec<f64>,
}

impl DevelopableAggOptions {
    /// A `rows × cols` web with the given planar steps, perspective and one fold angle for
    /// every inner diagonal.
    pub fn new(
        rows: usize,
        cols: usize,
        u_step_m: [f64; 2],
        v_step_m: [f64; 2],
        perspective_per_m: [f64; 2],
        fold_deg: f64,
    ) -> Self {
        DevelopableAggOptions {
            rows,
            cols,
            u_step_m,
            v_step_m,
            perspective_per_m,
            folds_deg: vec![fold_deg; (rows + cols).saturating_sub(3)],
        }
    }

    /// Number of inner diagonals, i.e. the length [`Self::folds_deg`] must have.
    pub fn fold_count(&self) -> usize {
        (self.rows + self.cols).saturating_sub(3)
    }
}

/// A rigid motion `x ↦ m·x + t`.
#[derive(Clone, Copy)]
struct Motion {
    m: [[f64; 3]; 3],
    t: Vec3,
}

impl Motion {
    fn identity() -> Motion {
        Motion {
            m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            t: Vec3::zeros(),
        }
    }

    fn apply(&self, x: Vec3) -> Vec3 {
        let r = |k: usize| self.m[k][0] * x.x + self.m[k][1] * x.y + self.m[k][2] * x.z;
        Vec3::new(r(0), r(1), r(2)) + self.t
    }

    /// Rotation by `angle` (radians) about the line through `c` along the unit vector `d`.
    fn about_line(c: Vec3, d: Vec3, angle: f64) -> Motion {
        let (s, co) = angle.sin_cos();
        let k = [d.x, d.y, d.z];
        let mut m = [[0.0; 3]; 3];
        let cross = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        for (r, row) in m.iter_mut().enumerate() {
            for (q, v) in row.iter_mut().enumerate() {
                let id = if r == q { 1.0 } else { 0.0 };
                *v = co * id + s * cross[r][q] + (1.0 - co) * k[r] * k[q];
            }
        }
        let rot = Motion {
            m,
            t: Vec3::zeros(),
        };
        Motion {
            m,
            t: c - rot.apply(c),
        }
    }

    /// `self ∘ other`: first `other`, then `self`.
    fn then_before(&self, other: &Motion) -> Motion {
        let mut m = [[0.0; 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            for (q, v) in row.iter_mut().enumerate() {
                *v = (0..3).map(|k| self.m[r][k] * other.m[k][q]).sum();
            }
        }
        Motion {
            m,
            t: self.apply(other.t),
        }
    }
}

/// Generates the web with u and v geodesic and the diagonals (the fold lines) asymptotic.
pub fn developable_agg(o: &DevelopableAggOptions) -> Result<Web, WebError> {
    let bad = |msg: String| Err(WebError::Generator(msg));
    let numbers = o
        .u_step_m
        .iter()
        .chain(&o.v_step_m)
        .chain(&o.perspective_per_m)
        .chain(&o.folds_deg);
    if numbers.clone().any(|v| !v.is_finite()) {
        return bad("developable web: every step, perspective and fold must be finite".into());
    }
    if o.rows < 3 || o.cols < 3 {
        return bad("developable web: needs at least 3 x 3 nodes".into());
    }
    if o.folds_deg.len() != o.fold_count() {
        return bad(format!(
            "developable web: {} fold angles given, the {} x {} grid has {} inner diagonals",
            o.folds_deg.len(),
            o.rows,
            o.cols,
            o.fold_count()
        ));
    }
    if let Some(k) = o.folds_deg.iter().position(|f| f.abs() < 1e-6) {
        return bad(format!(
            "developable web: fold {} (diagonal i + j = {}) is zero; a flat geodesic pair has \
             no normal",
            k,
            k + 1
        ));
    }
    let (a, b, p) = (o.u_step_m, o.v_step_m, o.perspective_per_m);
    let cross = a[0] * b[1] - a[1] * b[0];
    if cross.abs() < 1e-12 * (a[0].hypot(a[1]) * b[0].hypot(b[1])).max(1e-300) {
        return bad("developable web: the u and v steps are parallel".into());
    }
    // Planar position of grid coordinates (s, t), which need not be integers.
    let planar = |s: f64, t: f64| -> Result<Vec3, WebError> {
        let q = [s * a[0] + t * b[0], s * a[1] + t * b[1]];
        let w = 1.0 + p[0] * q[0] + p[1] * q[1];
        if w < 0.05 {
            return Err(WebError::Generator(format!(
                "developable web: the perspective sends grid point ({s}, {t}) to infinity \
                 (1 + p·q = {w:.3})"
            )));
        }
        Ok(Vec3::new(q[0] / w, q[1] / w, 0.0))
    };
    let mut motion = Motion::identity();
    let mut verts = Vec::with_capacity(o.rows * o.cols);
    for k in 0..o.rows + o.cols - 1 {
        for i in 0..o.rows {
            let Some(j) = k.checked_sub(i).filter(|&j| j < o.cols) else {
                continue;
            };
            verts.push((i, j, motion.apply(planar(i as f64, j as f64)?)));
        }
        if let Some(&fold) = k.checked_sub(1).and_then(|f| o.folds_deg.get(f)) {
            // The fold line i + j = k, through two of its grid points (inside the grid or not).
            let c = planar(0.0, k as f64)?;
            let d = planar(1.0, k as f64 - 1.0)? - c;
            let fold_here = Motion::about_line(c, d.normalize(), fold.to_radians());
            motion = motion.then_before(&fold_here);
        }
    }
    let web =
        Web::try_new(o.rows, o.cols, Closure::None, verts)?.with_families(Families::from_pairs(&[
            (Family::U, Role::G),
            (Family::V, Role::G),
            (Family::Diag, Role::A),
        ]));
    Ok(web)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> DevelopableAggOptions {
        DevelopableAggOptions::new(6, 5, [0.3, 0.3], [0.3, -0.3], [0.0, 0.0], 4.0)
    }

    #[test]
    fn bad_input_is_refused_naming_what() {
        let msg = |o: &DevelopableAggOptions| developable_agg(o).expect_err("refused").to_string();
        let mut o = base();
        o.folds_deg.pop();
        assert!(msg(&o).contains("7 fold angles given"), "{}", msg(&o));
        let mut o = base();
        o.folds_deg[3] = 0.0;
        assert!(msg(&o).contains("i + j = 4) is zero"), "{}", msg(&o));
        let mut o = base();
        o.v_step_m = [0.6, 0.6];
        assert!(msg(&o).contains("parallel"), "{}", msg(&o));
        let mut o = base();
        o.perspective_per_m = [-0.5, 0.0];
        assert!(msg(&o).contains("to infinity"), "{}", msg(&o));
        let mut o = base();
        o.u_step_m[0] = f64::NAN;
        assert!(msg(&o).contains("finite"), "{}", msg(&o));
    }

    /// Folding by +θ at one line and −θ at the next leaves the strip beyond the second
    /// parallel to the start: lifted, not turned.
    #[test]
    fn opposite_folds_cancel_in_direction() {
        let mut o = DevelopableAggOptions::new(3, 3, [0.3, 0.3], [0.3, -0.3], [0.0, 0.0], 1.0);
        o.folds_deg = vec![10.0, -10.0, 10.0];
        let web = developable_agg(&o).expect("web");
        let z = |i, j| web.position(i, j).expect("node").z;
        assert!(z(0, 0).abs() < 1e-15 && z(1, 0).abs() < 1e-15 && z(0, 1).abs() < 1e-15);
        // Diagonal 2 is lifted by the +10° fold at diagonal 1; diagonal 3, past the −10° fold
        // at diagonal 2, lies at the same height: that strip is level again.
        assert!(
            z(2, 0).abs() > 1e-3,
            "the sheet was lifted by the first fold"
        );
        for (i, j) in [(1, 1), (0, 2), (2, 1), (1, 2)] {
            assert!((z(i, j) - z(2, 0)).abs() < 1e-12, "({i}, {j})");
        }
    }
}
