//! The error type of the core crate.

use thiserror::Error;

/// A reader's message with Rust's type names put in words: serde says `expected u32` or
/// `integer as i128`, a user should read "a whole number ≥ 0".
pub fn plain_types(message: &str) -> String {
    let mut m = message.replace(" as i128", "").replace(" as u128", "");
    for (rust, words) in [
        ("usize", "a whole number ≥ 0"),
        ("u64", "a whole number ≥ 0"),
        ("u32", "a whole number ≥ 0"),
        ("u16", "a whole number ≥ 0"),
        ("u8", "a whole number ≥ 0"),
        ("i64", "a whole number"),
        ("i32", "a whole number"),
        ("f64", "a number"),
        ("f32", "a number"),
    ] {
        m = m.replace(&format!("expected {rust}"), &format!("expected {words}"));
        m = m.replace(&format!("expected `{rust}`"), &format!("expected {words}"));
    }
    m
}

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
    /// A coordinate farther than [`crate::web::MAX_COORD_M`] from the origin: squared lengths
    /// and normals of such a web overflow or lose every digit.
    #[error(
        "coordinate {value:e} at {at} is outside the ±{limit:e} m range a web may span \
         (positions are in metres; larger values overflow the residuals)"
    )]
    CoordinateRange { at: String, value: f64, limit: f64 },
    /// A quantity computed from the web (mean edge, normal, residual, turning angle) that came
    /// out NaN or infinite: never reported as a pass.
    #[error(
        "{quantity} is not finite ({value}){}",
        .at.as_ref().map_or(String::new(), |a| format!(" at {a}"))
    )]
    NonFiniteResult {
        quantity: String,
        value: f64,
        at: Option<String>,
    },
    /// A web or scenario larger than what Lamella processes in its stated time budget.
    #[error("{what} has {count} {unit}, more than the limit of {limit} {unit} ({why})")]
    TooLarge {
        what: String,
        count: usize,
        limit: usize,
        unit: &'static str,
        why: String,
    },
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
    /// Guided projection failed or its edits cannot be set up (a sentence, never solver
    /// internals).
    #[error("optimizer: {0}")]
    Optimize(String),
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
