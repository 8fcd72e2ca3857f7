//! The cylindrical AGG web (paper Fig. 9): rulings plus two families of helices, which unroll to
//! three families of parallel lines.
//!
//! Node `(i, j)` unrolls to `i·a + j·b` with `a = (α, β)` and `b = (α, −β)` (arc length around
//! the cylinder, height): the u- and v-lines are helices (geodesics) and the diagonals
//! (`i + j` constant, step `a − b = (0, 2β)`) are the rulings (asymptotic). A half-turn about the
//! surface normal maps every vertex star onto itself, so opposite angles are equal exactly and
//! the bisector is the surface normal, orthogonal to the ruling.

use crate::error::WebError;
use crate::web::{Closure, Families, Family, Role, Vec3, Web};

/// Parameters of a cylindrical AGG web (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderAggOptions {
    pub radius_m: f64,
    /// Arc length around the cylinder per grid step (α).
    pub arc_step_m: f64,
    /// Height change per grid step (β): the helices climb ±β per step.
    pub height_step_m: f64,
    pub rows: usize,
    pub cols: usize,
}

/// Generates the web with u, v geodesic and the diagonals (rulings) asymptotic.
pub fn cylinder_agg(o: &CylinderAggOptions) -> Result<Web, WebError> {
    let finite = [o.radius_m, o.arc_step_m, o.height_step_m];
    if finite.iter().any(|v| !(v.is_finite() && *v > 0.0)) || o.rows < 3 || o.cols < 3 {
        return Err(WebError::Generator(
            "cylinder needs positive radius and steps and at least 3 x 3 nodes".into(),
        ));
    }
    let around = (o.rows + o.cols) as f64 * o.arc_step_m / o.radius_m;
    if around >= std::f64::consts::TAU {
        return Err(WebError::Generator(format!(
            "the web wraps {:.0} degrees around the cylinder; keep it under 360",
            around.to_degrees()
        )));
    }
    let mut verts = Vec::with_capacity(o.rows * o.cols);
    for i in 0..o.rows {
        for j in 0..o.cols {
            let s = (i + j) as f64 * o.arc_step_m;
            let z = (i as f64 - j as f64) * o.height_step_m;
            let t = s / o.radius_m;
            verts.push((
                i,
                j,
                Vec3::new(o.radius_m * t.cos(), o.radius_m * t.sin(), z),
            ));
        }
    }
    Ok(
        Web::try_new(o.rows, o.cols, Closure::None, verts)?.with_families(Families::from_pairs(&[
            (Family::U, Role::G),
            (Family::V, Role::G),
            (Family::Diag, Role::A),
        ])),
    )
}
