//! What cold bending does to a glass panel: the stress of its bent shape, bending and twist
//! together, and how far the panel is warped out of a plane.
//!
//! A flat plate forced into a surface with principal curvatures κ1, κ2 carries at its faces
//! the bending stresses `E/(1−ν²)·(t/2)·(κ1 + ν·κ2)` and `E/(1−ν²)·(t/2)·(κ2 + ν·κ1)`. A
//! panel bent only along its mullions (κ2 = 0) takes the first; a panel twisted by a corner
//! moved out of the plane is a saddle (κ2 ≈ −κ1), whose faces take `E·t·κ/(2·(1+ν))`. Both
//! come from the same curvatures, so the check takes the bent panel's surface itself rather
//! than the mullions' radius: a panel warped by a corner can fail at a radius that passes.

use lamella_core::Vec3;

/// The cold-bending figures of one bent panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ColdBend {
    /// The largest principal stress (MPa, in absolute value) at a face of the glass.
    pub stress_mpa: f64,
    /// The largest principal curvature (1/m, absolute) of the bent surface.
    pub kappa_per_m: f64,
    /// The distance (mm) of the panel's fourth corner from the plane through the other three:
    /// its warp, which a flat sheet takes by twisting.
    pub warp_mm: f64,
}

/// The figures of the panel sampled as `grid_m` (metres, row by row along the mullions,
/// `cols` points across each row): curvatures by central differences on the grid at every
/// point of the rows inside its ends (the stencils need a row either side), with Young's
/// modulus `e_mpa`, Poisson's ratio `nu` and the bending thickness `t_mm` (one ply's for a
/// laminated panel). `None` for fewer than three rows or two columns, or a degenerate grid.
pub(crate) fn cold_bend(
    grid_m: &[Vec3],
    cols: usize,
    e_mpa: f64,
    nu: f64,
    t_mm: f64,
) -> Option<ColdBend> {
    if cols < 2 || grid_m.len() % cols != 0 || grid_m.len() / cols < 3 {
        return None;
    }
    let rows = grid_m.len() / cols;
    let at = |k: usize, j: usize| grid_m[k * cols + j];
    // Differences across, central inside and one-sided at the two mullions.
    let across = |k: usize, j: usize| -> (Vec3, Vec3) {
        let (lo, hi) = (j.saturating_sub(1), (j + 1).min(cols - 1));
        let first = (at(k, hi) - at(k, lo)) / (hi - lo) as f64;
        let jc = j.clamp(1, cols.saturating_sub(2).max(1));
        let second = if cols >= 3 {
            at(k, jc + 1) - at(k, jc) * 2.0 + at(k, jc - 1)
        } else {
            Vec3::zeros()
        };
        (first, second)
    };
    let (mut stress, mut kappa): (f64, f64) = (0.0, 0.0);
    for k in 1..rows - 1 {
        for j in 0..cols {
            let s_s = (at(k + 1, j) - at(k - 1, j)) * 0.5;
            let s_ss = at(k + 1, j) - at(k, j) * 2.0 + at(k - 1, j);
            let (s_v, s_vv) = across(k, j);
            let s_sv = (across(k + 1, j).0 - across(k - 1, j).0) * 0.5;
            let n = s_s.cross(&s_v);
            let area = n.norm();
            if !(area > 0.0) {
                return None;
            }
            let n = n / area;
            let (e, f, g) = (s_s.dot(&s_s), s_s.dot(&s_v), s_v.dot(&s_v));
            let (l, m, nn) = (s_ss.dot(&n), s_sv.dot(&n), s_vv.dot(&n));
            let det = e * g - f * f;
            let gauss = (l * nn - m * m) / det;
            let mean = (e * nn - 2.0 * f * m + g * l) / (2.0 * det);
            let root = (mean * mean - gauss).max(0.0).sqrt();
            let (k1, k2) = (mean + root, mean - root);
            let c = e_mpa / (1.0 - nu * nu) * 0.5 * t_mm * 1e-3;
            stress = stress
                .max((c * (k1 + nu * k2)).abs())
                .max((c * (k2 + nu * k1)).abs());
            kappa = kappa.max(k1.abs()).max(k2.abs());
        }
    }
    let (a, b, c, d) = (
        at(0, 0),
        at(0, cols - 1),
        at(rows - 1, 0),
        at(rows - 1, cols - 1),
    );
    let normal = (b - a).cross(&(c - a));
    let warp_mm = (normal.norm() > 0.0).then(|| (d - a).dot(&normal.normalize()).abs() * 1e3)?;
    (stress.is_finite() && kappa.is_finite()).then_some(ColdBend {
        stress_mpa: stress,
        kappa_per_m: kappa,
        warp_mm,
    })
}

/// The largest angle (degrees) between the panel `grid_m` (`cols` points a row) and the
/// face normals `faces` at its two sides' points (first and last column, one normal a row):
/// the panel's normal there from the grid's steps along the side and to the next column.
pub(crate) fn seat_angle_deg(grid_m: &[Vec3], cols: usize, faces: &[Vec<Vec3>; 2]) -> f64 {
    let rows = grid_m.len() / cols.max(1);
    if cols < 2 || rows < 2 {
        return 0.0;
    }
    let at = |k: usize, j: usize| grid_m[k * cols + j];
    let mut worst = 0.0f64;
    for (side, (j, jn)) in [(0, 1), (cols - 1, cols - 2)].into_iter().enumerate() {
        for k in 0..rows {
            let (lo, hi) = (k.saturating_sub(1), (k + 1).min(rows - 1));
            let n = (at(hi, j) - at(lo, j)).cross(&(at(k, jn) - at(k, j)));
            let (Some(n), Some(f)) = (n.try_normalize(1e-15), faces[side].get(k)) else {
                continue;
            };
            let c = n.dot(f).abs() / f.norm();
            worst = worst.max(c.min(1.0).acos());
        }
    }
    worst.to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 17 rows of 7 points on `f(x, y)` over `a` × `b` metres (rows along y).
    fn grid(a: f64, b: f64, f: impl Fn(f64, f64) -> Vec3) -> Vec<Vec3> {
        (0..17)
            .flat_map(|k| (0..7).map(move |j| (k, j)))
            .map(|(k, j)| f(b * j as f64 / 6.0, a * k as f64 / 16.0))
            .collect()
    }

    const E: f64 = 70e3;
    const NU: f64 = 0.2;

    /// A plate twisted by lifting one corner by w: the saddle z = w·x·y/(a·b), whose faces
    /// carry E·t·w/(2·(1+ν)·a·b) where the slope is nil (plate theory's corner-loaded plate);
    /// its fourth corner is w out of the plane of the others.
    #[test]
    fn a_twisted_plate_takes_the_saddles_stress() {
        let (a, b, w) = (3.4, 0.9, 0.2);
        let pts = grid(a, b, |x, y| Vec3::new(x, y, w * x * y / (a * b)));
        let got = cold_bend(&pts, 7, E, NU, 6.0).expect("bent");
        let expected = E * 6e-3 * w / (2.0 * (1.0 + NU) * a * b);
        assert!(
            (got.stress_mpa - expected).abs() < 1e-3 * expected,
            "{} MPa, expected {expected}",
            got.stress_mpa
        );
        assert!((got.kappa_per_m - w / (a * b)).abs() < 1e-3 * w / (a * b));
        // The corner (b, a, w) against the plane z = 0 through the other three: w, at the
        // slope of that plane (none here).
        assert!((got.warp_mm - 200.0).abs() < 1e-9, "{}", got.warp_mm);
    }

    /// A plate bent along y onto a cylinder of radius R: plane-strain bending,
    /// E·t/(2·(1−ν²)·R), and no warp (the four corners lie in one plane).
    #[test]
    fn a_cylindrical_plate_takes_plate_bending() {
        let (a, b, r) = (2.0, 0.9, 15.0);
        let pts = grid(a, b, |x, y| {
            let phi = y / r;
            Vec3::new(x, r * phi.sin(), r * (1.0 - phi.cos()))
        });
        let got = cold_bend(&pts, 7, E, NU, 6.0).expect("bent");
        let expected = E * 3e-3 / ((1.0 - NU * NU) * r);
        assert!(
            (got.stress_mpa - expected).abs() < 1e-4 * expected,
            "{} MPa, expected {expected}",
            got.stress_mpa
        );
        assert!(got.warp_mm < 1e-9, "{}", got.warp_mm);
    }

    /// A flat panel carries nothing; a grid of one row across is refused.
    #[test]
    fn flat_and_degenerate_panels() {
        let pts = grid(2.0, 1.0, |x, y| Vec3::new(x, y, 0.0));
        let got = cold_bend(&pts, 7, E, NU, 6.0).expect("flat");
        assert!(got.stress_mpa < 1e-9 && got.warp_mm < 1e-9);
        assert!(cold_bend(&pts[..14], 7, E, NU, 6.0).is_none());
        assert!(cold_bend(&pts, 5, E, NU, 6.0).is_none());
    }
}
