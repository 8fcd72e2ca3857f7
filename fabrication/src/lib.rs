//! Fabrication layer of Lamella: construction systems (templates), the strip pipeline, slats,
//! parts, hardware, glass panels, nesting and the 3D assembly model.
//!
//! The pipeline through this crate: a [`template::Template`] (built in, see [`scenario`], or a
//! TOML file) gives the web and the construction system; [`pipeline::strip_web`] makes the web
//! the strips come from and [`pipeline::strips_and_slats`] the strips and unrolled slats;
//! [`fabricate::fabricate`] turns them into parts, hardware and panels; [`nest::nest`] puts the
//! sheet parts on boards; [`model3d`] builds the [`assembly`] model. `lamella-exporters` writes
//! all of it as files.
//!
//! Units: millimetres in every part field named `_mm`, metres where the geometry core is used.
//!
//! ```
//! use lamella_fabrication::{fabricate, nest, pipeline, scenario};
//!
//! let t = scenario::load_template("bamboo-roof")?;
//! let web = pipeline::strip_web(&t)?;
//! let set = pipeline::strips_and_slats(&web, Some(&t), &Default::default())?;
//! let fab = fabricate::fabricate(&t, &set)?;
//! assert!(fab.parts.iter().all(|p| p.validate().is_ok()));
//! let boards: Vec<nest::SheetType> = t
//!     .stock
//!     .boards
//!     .iter()
//!     .map(|b| nest::SheetType {
//!         material: b.material.clone(),
//!         thickness_mm: b.thickness_mm,
//!         length_mm: b.length_mm,
//!         width_mm: b.width_mm,
//!     })
//!     .collect();
//! let sheets = nest::nest(&fab.parts, &boards, &Default::default(), "R")?;
//! assert!(!sheets.is_empty());
//! # Ok::<(), lamella_fabrication::FabricationError>(())
//! ```

pub mod assembly;
pub mod erection;
mod error;
pub mod fabricate;
pub mod feasibility;
pub mod fixings;
pub mod font;
pub mod hardware;
pub mod jigs;
pub mod model3d;
pub mod nest;
pub mod panels;
pub mod parts;
pub mod pipeline;
pub mod report;
pub mod scenario;
pub mod slats;
pub mod slide;
pub mod system;
pub mod template;
pub mod userweb;
pub mod validate;

pub use error::{BoltError, FabricationError};
use lamella_core::{Web, WebError, WebType};

/// Refuses webs Lamella does not turn into slats, with the reason in words.
pub fn ensure_fabricable(web: &Web) -> Result<WebType, FabricationError> {
    let Some(t) = web.web_type() else {
        return Err(WebError::NotFabricable {
            web_type: "untyped".into(),
            reason: "no family roles are assigned; run `lamella check` to detect them".into(),
        }
        .into());
    };
    if t.is_fabricable() {
        return Ok(t);
    }
    let reason = match t {
        WebType::Ggg => {
            "a GGG web has only lying (geodesic) slats: nothing stands up to carry bending, and \
             Lamella fabricates AAG, AGG and AGAG webs"
        }
        WebType::ANet | WebType::GNet => {
            "a net of two families is not triangulated; add a diagonal family (AAG, AGG or AGAG)"
        }
        _ => "unsupported web type",
    };
    Err(WebError::NotFabricable {
        web_type: t.name().into(),
        reason: reason.into(),
    }
    .into())
}
