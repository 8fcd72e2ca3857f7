//! Geometry core of Lamella: the web model, its import from OBJ and `web.json`, the residuals of
//! the discrete asymptotic/geodesic constraints, family detection, exact generators, the
//! guided-projection optimizer, and the strips (C3 strip curves, rulings, boundaries).
//!
//! The pipeline through this crate: a web is read ([`load::load_web`], [`webjson`], [`obj`]) or
//! generated ([`rotational`], [`cylinder`], [`developable`]); [`residual::residuals`] measures it
//! against its family roles; [`optimize`] projects it onto them; [`refine`] subdivides it;
//! [`strips`] builds a strip along every lamella line. Slats, parts and files are made downstream, in
//! `lamella-fabrication` and `lamella-exporters`.
//!
//! Units: metres for every position and length; degrees only in user-facing options.
//!
//! ```
//! use lamella_core::residual::residuals;
//! use lamella_core::rotational::{Profile, RotationalOptions, rotational_aag};
//!
//! // An exact AAG web on a catenoid: planar vertex stars to rounding error.
//! let web = rotational_aag(&RotationalOptions {
//!     profile: Profile::Catenoid { waist_radius_m: 3.0, z_waist_m: 0.0 },
//!     angle_step_deg: 10.0,
//!     angle_range_deg: [0.0, 90.0],
//!     z_range_m: [-1.5, 1.5],
//!     first_step_m: None,
//!     crop: Default::default(),
//! })?;
//! let report = residuals(&web, &web.families())?;
//! assert!(report.max_residual() < 1e-10);
//! // web.json round trip: the same doubles come back.
//! let text = lamella_core::webjson::to_json(&web);
//! assert_eq!(lamella_core::webjson::to_json(&lamella_core::webjson::from_json(&text)?), text);
//! # Ok::<(), lamella_core::WebError>(())
//! ```

pub mod banded;
pub mod bspline;
pub mod crop;
pub mod cylinder;
pub mod detect;
pub mod developable;
pub mod edit;
pub mod error;
pub mod families;
pub mod gridify;
pub mod load;
pub mod obj;
pub mod optimize;
pub mod refine;
pub mod regrid;
pub mod residual;
pub mod revolution;
pub mod rotational;
pub mod serde_exact;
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
