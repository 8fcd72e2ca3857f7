//! Wavefront OBJ reading: vertices and quad faces, nothing else, with errors that name the line.
//!
//! The grid itself is recovered from the faces by [`crate::gridify`].

use std::fmt::Write as _;

use crate::error::WebError;
use crate::web::{MAX_WEB_VERTICES, Vec3, Web, check_position, check_vertex_count};

/// A parsed OBJ mesh: positions (metres, as written) and quad faces as 0-based vertex indices.
#[derive(Debug, Clone, Default)]
pub struct ObjMesh {
    /// Vertex positions in file order.
    pub positions: Vec<Vec3>,
    /// 1-based file line of each vertex, for messages.
    pub vertex_lines: Vec<usize>,
    /// Quad faces (0-based vertex indices) in file order.
    pub faces: Vec<[usize; 4]>,
    /// 1-based file line of each face, for messages.
    pub face_lines: Vec<usize>,
}

impl ObjMesh {
    /// Human name of a vertex for messages: its 1-based OBJ index and line.
    pub fn vertex_name(&self, v: usize) -> String {
        match self.vertex_lines.get(v) {
            Some(line) => format!("vertex {} (line {line})", v + 1),
            None => format!("vertex {}", v + 1),
        }
    }

    /// Human name of a face for messages: its line.
    pub fn face_name(&self, f: usize) -> String {
        match self.face_lines.get(f) {
            Some(line) => format!("face at line {line}"),
            None => format!("face {}", f + 1),
        }
    }
}

/// Parses OBJ text. Accepts `v` (3 coordinates, optionally a weight or an RGB colour), `f` with
/// `a`, `a/b`, `a//c`, `a/b/c` references (negative = relative), and ignores normals, texture
/// coordinates, groups, objects, smoothing and materials. Everything else is an error: a web
/// file with lines or free-form curves in it is not what the user meant to send.
pub fn parse_obj(text: &str) -> Result<ObjMesh, WebError> {
    parse_obj_bytes(text.as_bytes())
}

/// [`parse_obj`] on the bytes of a file: a UTF-8 byte order mark is skipped, lines end with
/// LF, CR LF or a lone CR, and comments (`#` to the end of the line) may hold any bytes
/// (a Latin-1 `ü` from an old exporter); the rest of a line must be UTF-8.
pub fn parse_obj_bytes(bytes: &[u8]) -> Result<ObjMesh, WebError> {
    parse(bytes, None)
}

/// A triangulated OBJ surface (a reference surface for the optimizer's proximity edits):
/// vertices and faces of any arity, fanned into triangles (metres, as written).
pub fn parse_obj_triangles(bytes: &[u8]) -> Result<Vec<[Vec3; 3]>, WebError> {
    let mut polygons = Vec::new();
    let mesh = parse(bytes, Some(&mut polygons))?;
    let p = &mesh.positions;
    Ok(polygons
        .iter()
        .flat_map(|f| (1..f.len() - 1).map(move |w| [p[f[0]], p[f[w]], p[f[w + 1]]]))
        .collect())
}

/// The reader behind both: with `polygons`, faces of any arity go there (a surface);
/// without, only quads are accepted and go to `mesh.faces` (a web).
fn parse(bytes: &[u8], mut polygons: Option<&mut Vec<Vec<usize>>>) -> Result<ObjMesh, WebError> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let mut mesh = ObjMesh::default();
    for (k, raw) in split_lines(bytes).enumerate() {
        let line = k + 1;
        let content = raw.split(|&b| b == b'#').next().unwrap_or(&[]);
        let content = std::str::from_utf8(content).map_err(|e| {
            let col = e.valid_up_to() + 1;
            let byte = content.get(e.valid_up_to()).copied().unwrap_or(0);
            syntax(
                line,
                format!(
                    "invalid utf-8 (byte 0x{byte:02x} at column {col}); outside comments an \
                     OBJ web must be UTF-8 text"
                ),
            )
        })?;
        let content = content.trim();
        if content.is_empty() {
            continue;
        }
        let mut tokens = content.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let rest: Vec<&str> = tokens.collect();
        match keyword {
            "v" => {
                if !matches!(rest.len(), 3 | 4 | 6 | 7) {
                    return Err(syntax(
                        line,
                        format!(
                            "vertex has {} numbers, expected 3 coordinates (and optionally a \
                             weight or an RGB colour)",
                            rest.len()
                        ),
                    ));
                }
                let mut c = [0.0; 7];
                for (slot, tok) in c.iter_mut().zip(&rest) {
                    *slot = tok
                        .parse::<f64>()
                        .map_err(|_| syntax(line, format!("`{tok}` is not a number")))?;
                }
                let p = Vec3::new(c[0], c[1], c[2]);
                check_position(&p, || {
                    format!("vertex {} (line {line})", mesh.positions.len() + 1)
                })?;
                if mesh.positions.len() == MAX_WEB_VERTICES {
                    let total = mesh.positions.len() + 1 + count_vertex_lines(bytes, k + 1);
                    check_vertex_count("the OBJ file", total)?;
                }
                mesh.positions.push(p);
                mesh.vertex_lines.push(line);
            }
            "f" => {
                let n = mesh.positions.len();
                let refs = rest
                    .iter()
                    .map(|tok| vertex_ref(tok, n, line))
                    .collect::<Result<Vec<_>, _>>()?;
                if let Some(polys) = polygons.as_deref_mut() {
                    if refs.len() < 3 {
                        return Err(syntax(line, format!("face with {} vertices", refs.len())));
                    }
                    if let Some(&bad) = refs.iter().find(|&&v| v >= n) {
                        return Err(syntax(
                            line,
                            format!("face refers to vertex {} before it is defined", bad + 1),
                        ));
                    }
                    polys.push(refs);
                    mesh.face_lines.push(line);
                    continue;
                }
                let face: [usize; 4] = match refs.len() {
                    4 => [refs[0], refs[1], refs[2], refs[3]],
                    3 => return Err(syntax(line, "triangle face; a web is made of quads only")),
                    m if m < 3 => {
                        return Err(syntax(line, format!("face with {m} vertices")));
                    }
                    m => {
                        return Err(syntax(
                            line,
                            format!("{m}-gon face; a web is made of quads only"),
                        ));
                    }
                };
                mesh.faces.push(face);
                mesh.face_lines.push(line);
            }
            "vn" | "vt" | "vp" | "o" | "g" | "s" | "usemtl" | "mtllib" => {}
            "l" | "p" | "curv" | "curv2" | "surf" | "cstype" => {
                return Err(syntax(
                    line,
                    format!("`{keyword}` elements are not supported in a web mesh"),
                ));
            }
            other => {
                return Err(syntax(line, format!("unknown OBJ keyword `{other}`")));
            }
        }
    }
    // Positive references may point forward in some writers; check them all at the end.
    let n = mesh.positions.len();
    for (f, face) in mesh.faces.iter().enumerate() {
        if let Some(&bad) = face.iter().find(|&&v| v >= n) {
            return Err(syntax(
                mesh.face_lines[f],
                format!(
                    "face refers to vertex {} but the file has {n} vertices",
                    bad + 1
                ),
            ));
        }
    }
    if mesh.face_lines.is_empty() {
        return Err(WebError::ObjTopology("the file has no faces".into()));
    }
    Ok(mesh)
}

/// Lines of `bytes`, ended by LF, CR LF or a lone CR (without the ending).
fn split_lines(bytes: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut rest = bytes;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let end = rest
            .iter()
            .position(|&b| b == b'\n' || b == b'\r')
            .unwrap_or(rest.len());
        let line = &rest[..end];
        let skip = match rest.get(end..end + 2) {
            Some(b"\r\n") => 2,
            _ if end < rest.len() => 1,
            _ => 0,
        };
        rest = &rest[end + skip..];
        Some(line)
    })
}

/// Vertex lines (`v ...`) after the first `skip` lines, for the size message.
fn count_vertex_lines(bytes: &[u8], skip: usize) -> usize {
    split_lines(bytes)
        .skip(skip)
        .filter(|l| {
            let t = l.trim_ascii_start();
            t.starts_with(b"v ") || t.starts_with(b"v\t")
        })
        .count()
}

fn syntax(line: usize, message: impl Into<String>) -> WebError {
    WebError::ObjSyntax {
        line,
        message: message.into(),
    }
}

/// Resolves one face reference (`a`, `a/b`, `a//c`, `a/b/c`) to a 0-based vertex index.
/// `defined` is the number of vertices read so far (for negative, relative references).
fn vertex_ref(tok: &str, defined: usize, line: usize) -> Result<usize, WebError> {
    let first = tok.split('/').next().unwrap_or("");
    let idx: i64 = first
        .parse()
        .map_err(|_| syntax(line, format!("`{tok}` is not a vertex reference")))?;
    if idx > 0 {
        Ok((idx - 1) as usize)
    } else if idx < 0 {
        let back = idx.unsigned_abs() as usize;
        defined.checked_sub(back).ok_or_else(|| {
            syntax(
                line,
                format!("relative reference {idx} reaches before the first vertex"),
            )
        })
    } else {
        Err(syntax(line, "vertex reference 0 (OBJ indices start at 1)"))
    }
}

/// Writes a web as OBJ (metres): present vertices in row-major order, one quad per complete
/// grid cell, wound counter-clockwise in (i, j). Numbers use the shortest exact representation.
pub fn to_obj(web: &Web) -> String {
    let mut index = vec![0usize; web.rows() * web.cols()];
    let mut out = format!(
        "# lamella web: {} x {} grid, {} vertices, families {}\n",
        web.rows(),
        web.cols(),
        web.vertex_count(),
        web.families().describe()
    );
    for (k, (i, j, p)) in web.vertices().enumerate() {
        index[i * web.cols() + j] = k + 1;
        let _ = writeln!(out, "v {:?} {:?} {:?}", p.x, p.y, p.z);
    }
    for i in 0..web.rows() {
        for j in 0..web.cols() {
            let Some(c) = web.quad_corners(i, j) else {
                continue;
            };
            let ids = c.map(|(a, b)| index[a * web.cols() + b]);
            let _ = writeln!(out, "f {} {} {} {}", ids[0], ids[1], ids[2], ids[3]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_references_of_every_form() {
        let m =
            parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\nvn 0 0 1\nf 1/1/1 2//1 -2 4/2\n")
                .expect("valid");
        assert_eq!(m.faces, vec![[0, 1, 2, 3]]);
        assert_eq!(m.face_lines, vec![6]);
    }

    #[test]
    fn names_the_line_of_bad_input() {
        let e = parse_obj("v 0 0 0\nv 1 0 x\n").expect_err("bad number");
        assert!(e.to_string().contains("line 2"), "{e}");
        let e = parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n").expect_err("triangle");
        assert!(e.to_string().contains("line 4"), "{e}");
        let e = parse_obj("v nan 0 0\n").expect_err("nan");
        assert!(e.to_string().contains("line 1"), "{e}");
    }
}
