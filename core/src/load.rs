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
/// Reads at most [`MAX_INPUT_BYTES`] of `path`. The size the file system reports is not enough:
/// a device (`/dev/zero`), a pipe or a growing file reports 0 and would be read without end,
/// so the read itself stops one byte past the limit and refuses.
pub fn read_input(path: &Path) -> Result<Vec<u8>, WebError> {
    use std::io::Read;
    let io = |source| WebError::Io {
        path: path.display().to_string(),
        source,
    };
    let too_big = |what: String| {
        WebError::Grid(format!(
            "{} {what}: more than the {MAX_INPUT_BYTES} bytes an input file may have",
            path.display()
        ))
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if meta.len() > MAX_INPUT_BYTES {
        return Err(too_big(format!("is {} bytes", meta.len())));
    }
    if meta.is_dir() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "is a folder, not a file",
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_big("goes on past the limit".into()));
    }
    Ok(bytes)
}

/// TOML text from file bytes: UTF-8 (refused with the line of the first bad byte), a byte order
/// mark skipped, and CR LF or lone CR line ends read as LF (TOML itself refuses a lone CR, which
/// old Mac exports still write).
pub fn toml_text(bytes: &[u8], origin: &str) -> Result<String, String> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        format!("{origin}: line {line}: invalid UTF-8 (a TOML file must be UTF-8 text)")
    })?;
    Ok(text.replace("\r\n", "\n").replace('\r', "\n"))
}

pub fn read_web_file(path: &Path) -> Result<(Web, Vec<String>), WebError> {
    web_from_bytes(&read_input(path)?, path)
}

/// A web from the bytes of the file at `path` (its extension says how to read them), for a
/// caller that needs the bytes too (to hash the very bytes it built from).
pub fn web_from_bytes(bytes: &[u8], path: &Path) -> Result<(Web, Vec<String>), WebError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("obj") => {
            let mesh = parse_obj_bytes(bytes)?;
            let g = grid_from_mesh(&mesh)?;
            Ok((g.web, g.warnings))
        }
        Some("json") => Ok((from_json(utf8_text(bytes)?)?, Vec::new())),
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
