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
pub mod edit;
pub mod erection;
pub mod fabricate;
pub mod feasibility;
pub mod font;
pub mod hardware;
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

use lamella_core::{Web, WebError, WebType};
use thiserror::Error;

/// Errors of the fabrication layer.
#[derive(Debug, Error)]
pub enum FabricationError {
    /// The web cannot be fabricated (wrong type, bad geometry).
    #[error(transparent)]
    Web(#[from] WebError),
    /// A part that cannot be made as specified, named by its ID.
    #[error("part {part}: {message}")]
    Part { part: String, message: String },
    /// A template, construction system, edit file or value that cannot be built; the message
    /// names the key path, node, strip or part at fault.
    #[error("{0}")]
    Spec(String),
    /// A construction system name that is not built in.
    #[error("unknown construction system `{name}` (built in: {available})")]
    UnknownSystem { name: String, available: String },
    /// The web's type is not one the construction system builds.
    #[error("construction system `{system}` does not build {web_type} webs (it builds {accepted})")]
    WebTypeNotAccepted {
        system: String,
        web_type: String,
        accepted: String,
    },
    /// A user's web too far from exact for its strips to close on their nodes.
    #[error(
        "web `{file}`: largest {kind} residual {measured:.3e} (at {at}) is above `web.max_residual` \
         = {limit:e} of the mean edge: run `lamella optimize {file} -o web.json` and build that, \
         or polish it first (`polish = true` in [web], `--polish` with `--web`)"
    )]
    ResidualAboveGate {
        file: String,
        kind: String,
        measured: f64,
        at: String,
        limit: f64,
    },
}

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
