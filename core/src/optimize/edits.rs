//! Design edits (paper §3.3): what a designer asks of the optimizer besides the web
//! constraints, and the closest-point queries that keep gliding and proximity targets current.

use crate::web::{Family, Vec3};

/// A vertex pulled towards a target (metres), gradually over the first iterations.
#[derive(Debug, Clone, PartialEq)]
pub struct Handle {
    pub node: (usize, usize),
    pub target_m: Vec3,
    /// Weight relative to the hard constraints (1 = as strong).
    pub weight: f64,
}

/// Vertices that must stay on a plane (hard constraint).
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneGlide {
    pub nodes: Vec<(usize, usize)>,
    pub point_m: Vec3,
    pub normal: Vec3,
    /// What the plane is (`"bottom slab"`), for reports.
    pub label: String,
}

/// Vertices that glide on a polyline (metres): each is held to its closest point, found anew
/// every iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveGlide {
    pub nodes: Vec<(usize, usize)>,
    pub points_m: Vec<Vec3>,
    pub weight: f64,
}

/// Vertices kept near a triangle mesh (metres): each is held to the tangent plane at its closest
/// point, found anew every iteration, with the proximity weight ω₃ (off for polishing).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceProximity {
    /// The nodes concerned; empty = every vertex.
    pub nodes: Vec<(usize, usize)>,
    pub triangles: Vec<[Vec3; 3]>,
}

/// The polyline of `family` through `node` keeps its total length (lamellas slide in their
/// joints but do not stretch).
#[derive(Debug, Clone, PartialEq)]
pub struct KeepLength {
    pub family: Family,
    pub node: (usize, usize),
    pub weight: f64,
}

/// The angle between the two A polylines at every node (paper Fig. 16), soft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeAngle {
    pub degrees: f64,
    pub weight: f64,
}

/// Design edits: soft handles and node angles, hard planes, curves and lengths, proximity.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Edits {
    pub handles: Vec<Handle>,
    pub planes: Vec<PlaneGlide>,
    pub curves: Vec<CurveGlide>,
    pub surfaces: Vec<SurfaceProximity>,
    pub lengths: Vec<KeepLength>,
    pub node_angle: Option<NodeAngle>,
}

impl Edits {
    /// Whether there is anything that pulls the web (planes, curves and lengths alone only
    /// constrain it).
    pub fn is_empty(&self) -> bool {
        self.handles.is_empty() && self.surfaces.is_empty() && self.node_angle.is_none()
    }
}

/// Closest point of a polyline to `p`.
pub(crate) fn closest_on_polyline(pts: &[Vec3], p: &Vec3) -> Vec3 {
    let mut best = pts[0];
    let mut best_d = f64::INFINITY;
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let ab = b - a;
        let t = ((p - a).dot(&ab) / ab.norm_squared().max(1e-300)).clamp(0.0, 1.0);
        let q = a + ab * t;
        let d = (q - p).norm_squared();
        if d < best_d {
            best_d = d;
            best = q;
        }
    }
    best
}

/// Closest point of a triangle mesh to `p`, with the unit normal of that triangle.
pub(crate) fn closest_on_triangles(tris: &[[Vec3; 3]], p: &Vec3) -> (Vec3, Vec3) {
    let mut best = (tris[0][0], Vec3::z());
    let mut best_d = f64::INFINITY;
    for t in tris {
        let q = closest_on_triangle(t, p);
        let d = (q - p).norm_squared();
        if d < best_d {
            let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
            best_d = d;
            best = (q, n / n.norm().max(1e-300));
        }
    }
    best
}

/// Closest point of one triangle: the projection if it falls inside, else the nearest edge
/// point.
fn closest_on_triangle(t: &[Vec3; 3], p: &Vec3) -> Vec3 {
    let (a, b, c) = (t[0], t[1], t[2]);
    let n = (b - a).cross(&(c - a));
    let nn = n.norm_squared();
    if nn > 0.0 {
        let q = p - n * ((p - a).dot(&n) / nn);
        let inside = [(a, b), (b, c), (c, a)]
            .iter()
            .all(|(u, v)| (v - u).cross(&(q - u)).dot(&n) >= 0.0);
        if inside {
            return q;
        }
    }
    closest_on_polyline(&[a, b, c, a], p)
}
