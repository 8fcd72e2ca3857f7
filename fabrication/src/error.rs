//! The errors of the fabrication layer: each variant names what is at fault (a key path, a
//! part, a node, a file) in its fields, and an error met inside a named context keeps the
//! inner error as its `source`, so a caller can walk the chain or match on the cause.

use lamella_core::WebError;
use lamella_core::edit::EditError;
use thiserror::Error;

/// Errors of the fabrication layer.
#[derive(Debug, Error)]
pub enum FabricationError {
    /// The web cannot be fabricated (wrong type, bad geometry).
    #[error(transparent)]
    Web(#[from] WebError),
    /// A web error met while making a named thing: a scenario's web, its refinement, a
    /// polish.
    #[error("{context}: {source}")]
    WebIn {
        context: String,
        #[source]
        source: WebError,
    },
    /// An error inside a named file or scenario (`roof.toml`, ``scenario `bamboo-roof` ``).
    #[error("{origin}: {source}")]
    In {
        origin: String,
        #[source]
        source: Box<FabricationError>,
    },
    /// A project, template or construction-system document that is not one: TOML syntax, an
    /// unknown key or a wrong type (the message names the key), a missing table.
    #[error("{message}")]
    Document { message: String },
    /// A key whose value cannot be built; `key` is its path (`joint.ear_thickness_mm`).
    #[error("`{key}`: {message}")]
    Key { key: String, message: String },
    /// A part that cannot be made as specified, named by its ID.
    #[error("part {part}: {message}")]
    Part { part: String, message: String },
    /// A node at which the construction cannot be made.
    #[error("node {node}: {message}")]
    Node { node: String, message: String },
    /// A section name no `[sections]` entry defines.
    #[error("unknown section `{section}`")]
    UnknownSection { section: String },
    /// A scenario argument that names neither a built-in scenario nor a TOML file.
    #[error("`{arg}` is neither a built-in scenario ({available}) nor a .toml file")]
    UnknownScenario { arg: String, available: String },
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
    /// A user's web that polishing did not bring below the residual gate.
    #[error(
        "web `{file}`: polishing reached a residual of {reached:.3e}, still above \
         `web.max_residual` = {limit:e}"
    )]
    PolishShort {
        file: String,
        reached: f64,
        limit: f64,
    },
    /// A user's web with a fold no slat can follow.
    #[error(
        "web `{file}` is folded: family {family} turns {turn_deg:.1}° at {at} (more than \
         {limit_deg}°); no slat can follow it"
    )]
    Folded {
        file: String,
        family: String,
        turn_deg: f64,
        at: String,
        limit_deg: f64,
    },
    /// A user-given boundary plane that no strip end lies near.
    #[error(
        "`web.boundary[{index}]` (`{label}`) ends no strip: no strip end lies within \
         {reach_mm:.0} mm of it; check its point and normal"
    )]
    UnusedBoundary {
        index: usize,
        label: String,
        reach_mm: f64,
    },
    /// A scenario whose web is read from a file was asked for its generated web.
    #[error("scenario `{scenario}`: the web is read from a file, not generated")]
    NotGenerated { scenario: String },
    /// Shifted geodesics are placed between two A families.
    #[error("shifted geodesics need two A families; this web has {found}")]
    NeedsTwoAFamilies { found: usize },
    /// No polyline of the web has two nodes.
    #[error("the web has no lamella line of two or more nodes")]
    NoLamellaLines,
    /// A count of the hardware schedule beyond `u32`.
    #[error("the {what} count overflows the schedule")]
    CountOverflow { what: String },
    /// An edit (a template's `[web.edit]`) that cannot be used.
    #[error(transparent)]
    Edit(#[from] EditError),
    /// A bolt that cannot be fitted or cannot clamp (boxed: its figures make it the largest).
    #[error(transparent)]
    Bolt(Box<BoltError>),
}

impl From<BoltError> for FabricationError {
    fn from(e: BoltError) -> Self {
        FabricationError::Bolt(Box::new(e))
    }
}

impl FabricationError {
    /// `self` as the source of an error inside `origin` (a file or a scenario).
    pub fn within(self, origin: impl Into<String>) -> FabricationError {
        FabricationError::In {
            origin: origin.into(),
            source: Box::new(self),
        }
    }

    /// A key whose value cannot be built.
    pub fn key(key: impl Into<String>, message: impl Into<String>) -> FabricationError {
        FabricationError::Key {
            key: key.into(),
            message: message.into(),
        }
    }
}

/// A bolt of the hardware schedule that cannot be used at its joint; `key` names the template
/// key it comes from (`hardware.node_bolt`).
#[derive(Debug, Error)]
pub enum BoltError {
    /// No ISO 4032 nut / ISO 7089 washer sizes for the thread.
    #[error("`{key}`: no nut and washer table for {thread}")]
    NoNutTable { key: String, thread: String },
    /// A bolt standard whose thread lengths Lamella does not know.
    #[error(
        "`{key}`: `{standard}` is not a bolt standard Lamella knows the thread length of ({known})"
    )]
    UnknownStandard {
        key: String,
        standard: String,
        known: String,
    },
    /// Too short to take the grip, the washers, the nut and a pitch beyond it.
    #[error(
        "`{key}`: a {thread} × {length_mm} mm bolt is too short: it clamps {grip_mm:.1} mm and \
         needs {need_mm:.1} mm with {washers} washers, the nut and a thread pitch past it{advice}"
    )]
    TooShort {
        key: String,
        thread: String,
        length_mm: f64,
        grip_mm: f64,
        need_mm: f64,
        washers: u32,
        /// ` (ISO 4017 × 90 mm would fit)` or empty.
        advice: String,
    },
    /// The plain shank is longer than the clamp: the nut runs out of thread before it bears.
    #[error(
        "`{key}`: the {standard} {thread} × {length_mm} mm bolt cannot clamp: its plain shank is \
         {shank_mm:.1} mm, longer than the {clamp_mm:.1} mm it clamps with {washers} washers, so \
         the nut runs out of thread before it bears{advice}"
    )]
    CannotClamp {
        key: String,
        standard: String,
        thread: String,
        length_mm: f64,
        shank_mm: f64,
        clamp_mm: f64,
        washers: u32,
        advice: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A template value out of range comes back as the key at fault inside the file that
    /// holds it: a caller can match the chain instead of reading the message.
    #[test]
    fn a_bad_key_is_a_key_error_inside_its_file() {
        let (text, _) = crate::scenario::template_text("bamboo-roof").expect("built in");
        let bad = text.replace("twin_gap_mm = 8.0", "twin_gap_mm = -3.0");
        assert_ne!(bad, text, "the template has the key this test breaks");
        let e = crate::scenario::parse_template(&bad, "roof.toml").expect_err("refused");
        let FabricationError::In { origin, source } = &e else {
            panic!("not inside its file: {e:?}");
        };
        assert_eq!(origin, "roof.toml");
        assert!(
            matches!(source.as_ref(), FabricationError::Key { key, .. } if key == "lamellas.a.twin_gap_mm"),
            "{source:?}"
        );
        assert!(std::error::Error::source(&e).is_some());
        assert!(
            e.to_string()
                .starts_with("roof.toml: `lamellas.a.twin_gap_mm`: "),
            "{e}"
        );
    }
}
