//! Reading a web from disk (OBJ or `web.json`) and settling its family roles.

use std::path::Path;

use crate::detect::{Detection, detect};
use crate::error::WebError;
use crate::gridify::grid_from_mesh;
use crate::obj::parse_obj_bytes;
use crate::web::{Families, Family, Role, Web, WebType};
use crate::webjson::from_json;

/// Largest input file read (bytes): a web of a million vertices fits in far less.
pub const MAX_INPUT_BYTES: u64 = 512 * 1024 * 1024;

/// How the family roles of a web are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TypeRequest {
    /// The roles in the file if it has them, else the best fit of every known type.
    #[default]
    Auto,
    /// The best-fitting assignment of this type (the file's own if it is of this type).
    Type(WebType),
    /// Exactly these roles.
    Explicit(Families),
}

/// A web read from a file, with what reading it noted.
#[derive(Debug, Clone)]
pub struct LoadedWeb {
    /// The web with its family roles settled.
    pub web: Web,
    /// The detection that chose the roles, when they were detected.
    pub detection: Option<Detection>,
    pub warnings: Vec<String>,
}

/// Reads an OBJ (`.obj`) or `web.json` (`.json`) file; families are as the file says (none for
/// OBJ).
pub fn read_web_file(path: &Path) -> Result<(Web, Vec<String>), WebError> {
    let io = |source| WebError::Io {
        path: path.display().to_string(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.len() > MAX_INPUT_BYTES {
        return Err(WebError::Grid(format!(
            "{} is {} bytes, more than the {MAX_INPUT_BYTES} bytes a web file may have",
            path.display(),
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("obj") => {
            let mesh = parse_obj_bytes(&bytes)?;
            let g = grid_from_mesh(&mesh)?;
            Ok((g.web, g.warnings))
        }
        Some("json") => Ok((from_json(utf8_text(&bytes)?)?, Vec::new())),
        _ => Err(WebError::Io {
            path: path.display().to_string(),
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "unknown file kind: expected a .obj mesh or a .json web file",
            ),
        }),
    }
}

/// The text of a UTF-8 file; an error names the line and column of the first byte that is not
/// UTF-8.
fn utf8_text(bytes: &[u8]) -> Result<&str, WebError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = good.len() - good.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1) + 1;
        WebError::Json(format!(
            "invalid utf-8 at line {line} column {col}: a web file is UTF-8 text"
        ))
    })
}

/// Reads a web file and settles its families according to `request`.
pub fn load_web(path: &Path, request: TypeRequest) -> Result<LoadedWeb, WebError> {
    let (web, warnings) = read_web_file(path)?;
    let (web, detection) = settle_families(web, request)?;
    Ok(LoadedWeb {
        web,
        detection,
        warnings,
    })
}

/// Applies a [`TypeRequest`] to a web.
pub fn settle_families(
    web: Web,
    request: TypeRequest,
) -> Result<(Web, Option<Detection>), WebError> {
    let declared = web.web_type();
    match request {
        TypeRequest::Auto if declared.is_some() => Ok((web, None)),
        TypeRequest::Type(t) if declared == Some(t) => Ok((web, None)),
        TypeRequest::Auto => {
            let d = detect(&web, None)?;
            Ok((web.with_families(d.families), Some(d)))
        }
        TypeRequest::Type(t) => {
            let d = detect(&web, Some(t))?;
            Ok((web.with_families(d.families), Some(d)))
        }
        TypeRequest::Explicit(f) => {
            if f.web_type().is_none() {
                return Err(WebError::Families(format!(
                    "`{}` is not a known web type",
                    f.describe()
                )));
            }
            Ok((web.with_families(f), None))
        }
    }
}

/// Parses an explicit assignment such as `u=A,diag=A,v=G`.
pub fn parse_families(text: &str) -> Result<Families, WebError> {
    let mut f = Families::none();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((name, role)) = part.split_once('=') else {
            return Err(WebError::Families(format!(
                "`{part}` should look like `u=A` (families u, v, diag, anti; roles A, G)"
            )));
        };
        let fam = Family::parse(name.trim()).ok_or_else(|| {
            WebError::Families(format!(
                "unknown family `{}` (expected u, v, diag or anti)",
                name.trim()
            ))
        })?;
        let role = match role.trim() {
            "A" | "a" => Role::A,
            "G" | "g" => Role::G,
            other => {
                return Err(WebError::Families(format!(
                    "unknown role `{other}` for family {name} (expected A or G)"
                )));
            }
        };
        if f.get(fam).is_some() {
            return Err(WebError::Families(format!("family `{name}` given twice")));
        }
        f.set(fam, Some(role));
    }
    Ok(f)
}
