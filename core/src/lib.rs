//! Geometry core of Lamella: the web model, its import from OBJ and `web.json`, the residuals of
//! the discrete asymptotic/geodesic constraints, family detection and exact generators.
//!
//! Units: metres for every position and length; degrees only in user-facing options.

pub mod banded;
pub mod bspline;
pub mod crop;
pub mod cylinder;
pub mod detect;
pub mod error;
pub mod families;
pub mod gridify;
pub mod load;
pub mod obj;
pub mod optimize;
pub mod refine;
pub mod residual;
pub mod revolution;
pub mod rotational;
pub mod strip_curve;
pub mod strips;
pub mod tags;
pub mod web;
pub mod webjson;

pub use error::WebError;
pub use web::{
    Closure, Crop, CropPlane, Families, Family, Refinement, Role, Vec3, VertexTag, Web, WebType,
    node_id,
};
