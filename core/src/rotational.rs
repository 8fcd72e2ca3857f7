//! Exact discrete AAG webs on surfaces of revolution, built without optimization.
//!
//! Node `(i, j)` sits at angle `θ = θ₀ + (i − j)·δ` on profile level `k = i + j`, at radius
//! `ρ(z_k)`. Its four A-neighbours lie on levels `k ± 1` at angles `θ ± δ`, two by two
//! symmetric to the node's meridian plane, so they are coplanar; the star is planar exactly
//! when the node lies on the line through the two chord midpoints `(ρ_{k±1} cos δ, z_{k±1})` of
//! the meridian half-plane. That is one scalar equation for `z_{k+1}` given `z_{k−1}, z_k`,
//! solved here by bracketing and bisection to full double precision. The anti-diagonals
//! (`i − j` constant) are meridians: planar, hence geodesic by symmetry.

use serde::{Deserialize, Serialize};

use crate::error::WebError;
use crate::web::{Closure, Crop, CropPlane, Families, Family, Role, Vec3, Web, keep_on_quads};

/// A meridian profile `ρ(z)` (metres). Only the negatively curved part (`ρ'' > 0`) carries
/// real asymptotic directions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// `ρ = r_min + c·|z − z_waist|^p` with `p > 1`; `p = 2` is the quadratic funnel. With
    /// `p > 2` the surface turns cylindrical towards the waist and the A-lines turn vertical.
    Funnel {
        radius_min_m: f64,
        z_waist_m: f64,
        coefficient: f64,
        exponent: f64,
    },
    /// `ρ = a·cosh((z − z_waist)/a)`: the minimal surface of revolution.
    Catenoid { waist_radius_m: f64, z_waist_m: f64 },
    /// `ρ = a·√(1 + ((z − z_waist)/c)²)`: the hyperboloid of one sheet.
    Hyperboloid {
        waist_radius_m: f64,
        z_waist_m: f64,
        c_m: f64,
    },
}

impl Profile {
    /// Radius, first and second derivative with respect to z at height `z` (metres).
    pub fn eval(&self, z: f64) -> (f64, f64, f64) {
        match *self {
            Profile::Funnel {
                radius_min_m,
                z_waist_m,
                coefficient,
                exponent,
            } => {
                let t = z - z_waist_m;
                let a = t.abs();
                let s = t.signum();
                (
                    radius_min_m + coefficient * a.powf(exponent),
                    coefficient * exponent * a.powf(exponent - 1.0) * s,
                    coefficient * exponent * (exponent - 1.0) * a.powf(exponent - 2.0),
                )
            }
            Profile::Catenoid {
                waist_radius_m: a,
                z_waist_m,
            } => {
                let t = (z - z_waist_m) / a;
                (a * t.cosh(), t.sinh(), t.cosh() / a)
            }
            Profile::Hyperboloid {
                waist_radius_m: a,
                z_waist_m,
                c_m: c,
            } => {
                let t = (z - z_waist_m) / c;
                let w = (1.0 + t * t).sqrt();
                (a * w, a * t / (c * w), a / (c * c * w * w * w))
            }
        }
    }

    fn validate(&self) -> Result<(), WebError> {
        let bad = |m: &str| Err(WebError::Generator(m.to_string()));
        match *self {
            Profile::Funnel {
                radius_min_m,
                coefficient,
                exponent,
                z_waist_m,
            } => {
                if !(radius_min_m > 0.0
                    && coefficient > 0.0
                    && exponent > 1.0
                    && z_waist_m.is_finite())
                {
                    return bad("funnel needs radius_min_m > 0, coefficient > 0 and exponent > 1");
                }
            }
            Profile::Catenoid {
                waist_radius_m,
                z_waist_m,
            } => {
                if !(waist_radius_m > 0.0 && z_waist_m.is_finite()) {
                    return bad("catenoid needs waist_radius_m > 0");
                }
            }
            Profile::Hyperboloid {
                waist_radius_m,
                c_m,
                z_waist_m,
            } => {
                if !(waist_radius_m > 0.0 && c_m > 0.0 && z_waist_m.is_finite()) {
                    return bad("hyperboloid needs waist_radius_m > 0 and c_m > 0");
                }
            }
        }
        Ok(())
    }
}

/// Parameters of a rotational AAG web. Angles in degrees at this edge, metres otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct RotationalOptions {
    pub profile: Profile,
    /// Angular step δ between a node and its A-neighbours (degrees).
    pub angle_step_deg: f64,
    /// First and last meridian angle (degrees, counter-clockwise from +x).
    pub angle_range_deg: [f64; 2],
    /// Height of the first level and the highest level allowed (metres).
    pub z_range_m: [f64; 2],
    /// Height step from the first to the second level; `None` takes the smooth asymptotic
    /// slope `δ·√(ρ/ρ'')` (the free parameter of the discrete solution).
    pub first_step_m: Option<f64>,
    /// Extra crop (plan polygon, planes) applied to the nodes and recorded on the web.
    pub crop: Crop,
}

/// Slack (metres) when testing nodes against crop planes and ranges: nodes exactly on a
/// boundary stay.
pub const CROP_TOL_M: f64 = 1e-9;

/// Levels `z_k` of the discrete web, from `z_range_m[0]` up to `z_range_m[1]`.
pub fn levels(opts: &RotationalOptions) -> Result<Vec<f64>, WebError> {
    opts.profile.validate()?;
    let delta = opts.angle_step_deg.to_radians();
    if !(delta > 0.0 && delta < std::f64::consts::FRAC_PI_2) {
        return Err(WebError::Generator(format!(
            "angle_step_deg {} must lie in (0, 90)",
            opts.angle_step_deg
        )));
    }
    let [z0, z_end] = opts.z_range_m;
    if !(z0.is_finite() && z_end.is_finite() && z_end > z0) {
        return Err(WebError::Generator(format!(
            "z_range_m [{z0}, {z_end}] must be increasing"
        )));
    }
    let slope_step = |z: f64| -> Result<f64, WebError> {
        let (r, _, r2) = opts.profile.eval(z);
        if !(r2 > 0.0) {
            return Err(WebError::Generator(format!(
                "the profile is not negatively curved at z = {z:.4} m (rho'' = {r2:.3e}): no \
                 asymptotic directions there"
            )));
        }
        Ok(delta * (r / r2).sqrt())
    };
    let h = match opts.first_step_m {
        Some(h) if h > 0.0 => h,
        Some(h) => {
            return Err(WebError::Generator(format!(
                "first_step_m {h} must be positive"
            )));
        }
        None => {
            let h0 = slope_step(z0)?;
            slope_step(z0 + 0.5 * h0)?
        }
    };
    let mut z = vec![z0, z0 + h];
    let cos_d = delta.cos();
    const MAX_LEVELS: usize = 100_000;
    while z[z.len() - 1] < z_end && z.len() < MAX_LEVELS {
        let (zm, zk) = (z[z.len() - 2], z[z.len() - 1]);
        let (rm, _, _) = opts.profile.eval(zm);
        let (rk, _, _) = opts.profile.eval(zk);
        // Collinearity of the two chord midpoints with the node in the meridian half-plane.
        let f = |zn: f64| {
            let (rn, _, _) = opts.profile.eval(zn);
            (rn * cos_d - rk) * (zm - zk) - (rm * cos_d - rk) * (zn - zk)
        };
        let step = zk - zm;
        let mut lo = zk;
        let f_lo = f(lo);
        let mut hi = None;
        for s in 1..=800 {
            let t = zk + step * s as f64 / 8.0;
            if f(t).signum() != f_lo.signum() {
                hi = Some(t);
                break;
            }
            lo = t;
        }
        let Some(mut hi) = hi else {
            return Err(WebError::Generator(format!(
                "no planar-star level above z = {zk:.4} m: the profile does not stay negatively \
                 curved"
            )));
        };
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if f(mid).signum() == f_lo.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let zn = if f(lo).abs() <= f(hi).abs() { lo } else { hi };
        if zn > z_end + CROP_TOL_M {
            break;
        }
        z.push(zn);
    }
    if z[z.len() - 1] > z_end + CROP_TOL_M {
        z.pop();
    }
    Ok(z)
}

/// Generates the web: u and v families asymptotic, anti-diagonals (meridians) geodesic.
pub fn rotational_aag(opts: &RotationalOptions) -> Result<Web, WebError> {
    let z = levels(opts)?;
    let delta = opts.angle_step_deg.to_radians();
    let [a0, a1] = opts.angle_range_deg;
    if !(a0.is_finite() && a1.is_finite() && a1 > a0 && a1 - a0 <= 360.0) {
        return Err(WebError::Generator(format!(
            "angle_range_deg [{a0}, {a1}] must be increasing and span at most 360"
        )));
    }
    let meridians = ((a1 - a0) / opts.angle_step_deg + 1e-9).floor() as usize;
    if z.len() < 3 || meridians < 2 {
        return Err(WebError::Generator(format!(
            "the ranges give {} levels and {} meridians; a web needs at least 3 and 3",
            z.len(),
            meridians + 1
        )));
    }
    let j0 = meridians.div_ceil(2);
    let rows = (z.len() - 1 + meridians) / 2 + 1;
    let cols = (z.len() - 1) / 2 + j0 + 1;
    let mut verts = Vec::new();
    for (k, &zk) in z.iter().enumerate() {
        let (r, _, _) = opts.profile.eval(zk);
        for m in (0..=meridians).filter(|m| (k + m) % 2 == 0) {
            let theta = a0.to_radians() + m as f64 * delta;
            let p = Vec3::new(r * theta.cos(), r * theta.sin(), zk);
            if !opts.crop.contains(&p, CROP_TOL_M) {
                continue;
            }
            let i = (k + m) / 2;
            let j = (k + j0 * 2 - m) / 2;
            verts.push((i, j, p));
        }
    }
    let verts = keep_on_quads(rows, cols, verts);
    // Trim the grid to the nodes the crop kept, so no empty rows or columns remain.
    let i0 = verts.iter().map(|v| v.0).min().unwrap_or(0);
    let j0 = verts.iter().map(|v| v.1).min().unwrap_or(0);
    let rows = verts.iter().map(|v| v.0 + 1 - i0).max().unwrap_or(0);
    let cols = verts.iter().map(|v| v.1 + 1 - j0).max().unwrap_or(0);
    let verts = verts.into_iter().map(|(i, j, p)| (i - i0, j - j0, p));
    let mut crop = opts.crop.clone();
    crop.boundaries.extend(range_planes(opts, &z));
    let web = Web::try_new(rows, cols, Closure::None, verts)?;
    Ok(web.with_crop(crop).with_families(Families::from_pairs(&[
        (Family::U, Role::A),
        (Family::V, Role::A),
        (Family::Anti, Role::G),
    ])))
}

/// The planes of the generator's own ranges: two meridian half-planes and two level planes.
fn range_planes(opts: &RotationalOptions, z: &[f64]) -> Vec<CropPlane> {
    let [a0, a1] = opts.angle_range_deg.map(f64::to_radians);
    let mut out = Vec::new();
    if a1 - a0 < std::f64::consts::TAU - 1e-12 {
        // Outward normals of the two side planes through the axis.
        out.push(CropPlane {
            point: [0.0; 3],
            normal: [a0.sin(), -a0.cos(), 0.0],
            label: "side start".into(),
        });
        out.push(CropPlane {
            point: [0.0; 3],
            normal: [-a1.sin(), a1.cos(), 0.0],
            label: "side end".into(),
        });
    }
    out.push(CropPlane {
        point: [0.0, 0.0, z[0]],
        normal: [0.0, 0.0, -1.0],
        label: "bottom".into(),
    });
    out.push(CropPlane {
        point: [0.0, 0.0, opts.z_range_m[1]],
        normal: [0.0, 0.0, 1.0],
        label: "top".into(),
    });
    out
}

/// A square in plan as a counter-clockwise crop polygon.
pub fn square_polygon(min_xy_m: [f64; 2], size_m: f64) -> Vec<[f64; 2]> {
    let [x, y] = min_xy_m;
    vec![
        [x, y],
        [x + size_m, y],
        [x + size_m, y + size_m],
        [x, y + size_m],
    ]
}
