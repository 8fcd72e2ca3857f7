//! How a web was cut from its surface: half-spaces, boundary planes and a plan polygon, carried
//! with the web so strips can place their end cuts.

use serde::{Deserialize, Serialize};

use crate::web::Vec3;

/// A half-space `normal · (p − point) ≤ 0` that keeps the web (metres, unit normal).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CropPlane {
    pub point: [f64; 3],
    pub normal: [f64; 3],
    /// What the plane stands for (`"bottom slab"`, `"side"`): carried to reports.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub label: String,
}

/// How the web was cut from its surface; travels with the web so strips can place end cuts.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Crop {
    /// Half-spaces that keep the web (tested by [`Crop::contains`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub planes: Vec<CropPlane>,
    /// Planes the web ends on that are not a convex cut (the side planes of a 240° range, the
    /// level planes of a generator): recorded for end cuts, never tested as half-spaces. The
    /// normal points out of the web where it meets the plane.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boundaries: Vec<CropPlane>,
    /// A counter-clockwise polygon in plan (x, y in metres) that keeps the web.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygon_xy: Vec<[f64; 2]>,
}

impl Crop {
    pub fn is_empty(&self) -> bool {
        self.planes.is_empty() && self.boundaries.is_empty() && self.polygon_xy.is_empty()
    }

    /// Whether `p` lies inside every half-space and the plan polygon, with slack `tol_m` metres.
    pub fn contains(&self, p: &Vec3, tol_m: f64) -> bool {
        let planes_ok = self.planes.iter().all(|pl| {
            let d = (p.x - pl.point[0]) * pl.normal[0]
                + (p.y - pl.point[1]) * pl.normal[1]
                + (p.z - pl.point[2]) * pl.normal[2];
            d <= tol_m
        });
        planes_ok && (self.polygon_xy.is_empty() || polygon_contains(&self.polygon_xy, p, tol_m))
    }
}

/// Point in a convex or concave counter-clockwise polygon, with slack: inside, or within `tol`
/// of an edge.
fn polygon_contains(poly: &[[f64; 2]], p: &Vec3, tol: f64) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut near_edge = false;
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        if (a[1] > p.y) != (b[1] > p.y) {
            let x = a[0] + (p.y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if x > p.x {
                inside = !inside;
            }
        }
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len2 = ex * ex + ey * ey;
        if len2 > 0.0 {
            let t = (((p.x - a[0]) * ex + (p.y - a[1]) * ey) / len2).clamp(0.0, 1.0);
            let (dx, dy) = (a[0] + t * ex - p.x, a[1] + t * ey - p.y);
            near_edge |= dx * dx + dy * dy <= tol * tol;
        }
    }
    inside || near_edge
}
