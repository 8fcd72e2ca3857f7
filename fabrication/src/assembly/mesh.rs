//! The neutral assembly model: triangle meshes and B-rep faces of parts, grouped per family.
//!
//! The domain builds it (slat sweeps, plates, bolts); the glTF and STEP writers turn it into
//! bytes without knowing how it was made. Metres, Z up.

use serde_json::Value;

/// The material class of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Finish {
    AFamily,
    GFamily,
    Hardware,
    Glass,
}

impl Finish {
    /// Every finish, in the order writers list their materials.
    pub const ALL: [Finish; 4] = [
        Finish::AFamily,
        Finish::GFamily,
        Finish::Hardware,
        Finish::Glass,
    ];
}

/// A circle of a solid's B-rep (metres): the rim of a drilled hole, running anticlockwise
/// about `axis` from `centre + radius_m·ref_dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    pub centre: [f64; 3],
    /// Unit axis.
    pub axis: [f64; 3],
    /// Unit direction perpendicular to the axis.
    pub ref_dir: [f64; 3],
    pub radius_m: f64,
}

/// A face of a solid for the B-rep writers (vertex indices into the mesh positions, circle
/// indices into its circles).
#[derive(Debug, Clone, PartialEq)]
pub enum Face {
    /// A planar polygon, with drilled holes (circles in its plane) as inner bounds.
    Polygon { outer: Vec<u32>, holes: Vec<usize> },
    /// A ruled band between two rows of vertices of equal length (at least 2): bilinear
    /// between consecutive rungs `left[i]`–`right[i]`, as a swept face is between its
    /// sections. Written as one degree-1 B-spline surface instead of two triangles per rung.
    Band { left: Vec<u32>, right: Vec<u32> },
    /// The cylindrical wall of a hole between two circles on one axis (the first at the start
    /// of the axis), facing the axis.
    Bore { rims: [usize; 2] },
    /// The outside of a cylinder (a bolt's shank) between two circles on one axis (the first
    /// at the start of the axis).
    Shaft { rims: [usize; 2] },
    /// A flat disc bounded by one circle, facing along its axis (`outward_along_axis`) or
    /// against it: the end of a shank; with `hole` (a smaller circle on the same axis and
    /// plane) a ring, the end of a tube.
    Disc {
        rim: usize,
        hole: Option<usize>,
        outward_along_axis: bool,
    },
}

/// A triangle mesh of one part (metres, Z up as the web; the file turns it).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshPart {
    pub name: String,
    pub finish: Finish,
    /// Vertex positions (metres, full precision: the B-rep writers use them as they are;
    /// glTF stores them as f32).
    pub positions: Vec<[f64; 3]>,
    /// Unit normals, one per position.
    pub normals: Vec<[f32; 3]>,
    pub indices: Vec<u32>,
    /// The solid's faces (planar polygons with holes, ruled bands) when the triangles do not
    /// say it all; empty means the triangles are the faces. Used by STEP, not glTF.
    pub faces: Vec<Face>,
    /// The circles the faces refer to.
    pub circles: Vec<Circle>,
    pub extras: Value,
}

/// A group of parts (a family).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub name: String,
    pub parts: Vec<MeshPart>,
}
