//! The error type of the core crate.

use thiserror::Error;

/// Everything that can go wrong reading, building or checking a web. Every message names the
/// place (file line, face, vertex, key) so a user can fix the input.
#[derive(Debug, Error)]
pub enum WebError {
    /// An OBJ file that cannot be parsed (line number and reason).
    #[error("OBJ line {line}: {message}")]
    ObjSyntax { line: usize, message: String },
    /// An OBJ mesh whose faces do not form a regular quad grid.
    #[error("OBJ mesh is not a regular quad grid: {0}")]
    ObjTopology(String),
    /// A web.json document that does not follow the format.
    #[error("web.json: {0}")]
    Json(String),
    /// A coordinate that is NaN or infinite.
    #[error("non-finite coordinate at {0}")]
    NonFinite(String),
    /// Grid indices, duplicates, isolated vertices or disconnected pieces.
    #[error("invalid grid: {0}")]
    Grid(String),
    /// A family assignment that makes no known web type, or does not match the requested one.
    #[error("family assignment: {0}")]
    Families(String),
    /// The web type cannot be turned into slats.
    #[error("{web_type} web refused for fabrication: {reason}")]
    NotFabricable { web_type: String, reason: String },
    /// Generator parameters that do not describe a valid surface or web.
    #[error("generator: {0}")]
    Generator(String),
    /// A strip that cannot be built (degenerate ruling, too few nodes), named by its ID.
    #[error("strip {strip}: {message}")]
    Strip { strip: String, message: String },
    /// Reading or writing a file.
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}
