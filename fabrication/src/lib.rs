//! Fabrication layer of Lamella: parts, unrolling, features, numbering, schedules and nesting.
//!
//! Units: millimetres in every part field named `_mm`, metres where the geometry core is used.

pub mod assembly;
pub mod nest;
pub mod parts;
pub mod slats;
pub mod slide;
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
