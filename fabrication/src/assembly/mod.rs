//! The assembly model every 3D writer reads, and the kernels that make its solids.
//!
//! [`MeshPart`]s (triangles, with B-rep faces where triangles do not say it all) grouped per
//! family into [`Group`]s; [`sweep`] builds a slat's solid along its strip with the holes in
//! it, [`solids`] the prisms, cuboids and bolt shanks of plates and hardware. Metres, Z up.

mod mesh;
pub mod solids;
pub mod sweep;

pub use mesh::{Circle, Face, Finish, Group, MeshPart};
