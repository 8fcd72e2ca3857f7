//! `web.json`, Lamella's own web file (format `lamella-web`, version 1).
//!
//! ```json
//! {"format":"lamella-web","version":1,"units":"m",
//!  "families":{"u":"A","v":"A","anti":"G"},
//!  "grid":{"rows":30,"cols":16,"closure":"none"},
//!  "crop":{"planes":[...],"polygon_xy":[...]},
//!  "vertices":[{"i":0,"j":0,"p":[x,y,z]}, ...]}
//! ```
//!
//! `format`, `version`, `units`, `families` and `vertices` are required; `grid` (size and
//! closure) and `crop` are optional, and readers ignore fields they do not know. Absent
//! families are omitted or `null`. Vertices are written in row-major order; numbers use the
//! shortest representation that reads back to the same `f64`, so files are reproducible.

use serde::{Deserialize, Serialize};

use crate::error::WebError;
use crate::web::{
    Closure, Crop, Families, Family, Refinement, Role, Vec3, VertexTag, Web, check_position,
    check_vertex_count, node_id,
};

/// The `format` tag of a web file.
pub const FORMAT: &str = "lamella-web";
/// The version this build reads and writes.
pub const VERSION: u32 = 1;

#[derive(Serialize, Deserialize, Default)]
struct FamiliesJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    u: Option<Role>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    v: Option<Role>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    diag: Option<Role>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    anti: Option<Role>,
}

#[derive(Serialize, Deserialize)]
struct GridJson {
    rows: usize,
    cols: usize,
    #[serde(default)]
    closure: Closure,
}

#[derive(Serialize, Deserialize)]
struct VertexJson {
    i: i64,
    j: i64,
    p: [f64; 3],
    /// Refined webs: `node`, `mid_u`, `mid_v` or `face`, and the original node it comes from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tag: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    source: Option<String>,
}

#[derive(Serialize, Deserialize)]
struct WebJson {
    format: String,
    version: u32,
    units: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    web_type: Option<String>,
    families: FamiliesJson,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    grid: Option<GridJson>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    crop: Option<Crop>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    refinement: Option<Refinement>,
    vertices: Vec<VertexJson>,
}

/// Serialises a web to `web.json` text (pretty-printed, trailing newline).
pub fn to_json(web: &Web) -> String {
    let f = web.families();
    let doc = WebJson {
        format: FORMAT.into(),
        version: VERSION,
        units: "m".into(),
        web_type: web.web_type().map(|t| t.name().to_string()),
        families: FamiliesJson {
            u: f.get(Family::U),
            v: f.get(Family::V),
            diag: f.get(Family::Diag),
            anti: f.get(Family::Anti),
        },
        grid: Some(GridJson {
            rows: web.rows(),
            cols: web.cols(),
            closure: web.closure(),
        }),
        crop: (!web.crop().is_empty()).then(|| web.crop().clone()),
        refinement: web.refinement(),
        vertices: web
            .vertices()
            .map(|(i, j, p)| {
                let tag = web.tag(i, j);
                VertexJson {
                    i: i as i64,
                    j: j as i64,
                    p: [p.x, p.y, p.z],
                    tag: tag.map(|t| t.kind().to_string()),
                    source: tag.map(|t| node_id(t.source().0, t.source().1)),
                }
            })
            .collect(),
    };
    // Serialising plain structs of finite numbers cannot fail.
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
    s.push('\n');
    s
}

/// Parses and validates `web.json` text.
/// A UTF-8 byte order mark before the document is skipped.
pub fn from_json(text: &str) -> Result<Web, WebError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let doc: WebJson = serde_json::from_str(text)
        .map_err(|e| WebError::Json(crate::error::plain_types(&e.to_string())))?;
    check_vertex_count("the web", doc.vertices.len())?;
    if doc.format != FORMAT {
        return Err(WebError::Json(format!(
            "`format` is `{}`, expected `{FORMAT}`",
            doc.format
        )));
    }
    if doc.version != VERSION {
        return Err(WebError::Json(format!(
            "`version` {} is not supported (this Lamella reads version {VERSION})",
            doc.version
        )));
    }
    if doc.units != "m" {
        return Err(WebError::Json(format!(
            "`units` is `{}`; web files are in metres (`m`)",
            doc.units
        )));
    }
    let mut rows = 0usize;
    let mut cols = 0usize;
    let mut verts = Vec::with_capacity(doc.vertices.len());
    for (k, v) in doc.vertices.iter().enumerate() {
        if v.i < 0 || v.j < 0 {
            return Err(WebError::Json(format!(
                "vertices[{k}] has negative grid index ({}, {})",
                v.i, v.j
            )));
        }
        let (i, j) = (v.i as usize, v.j as usize);
        rows = rows.max(i + 1);
        cols = cols.max(j + 1);
        let p = Vec3::new(v.p[0], v.p[1], v.p[2]);
        check_position(&p, || format!("vertices[{k}] ({})", node_id(i, j)))?;
        verts.push((i, j, p));
    }
    let closure = match &doc.grid {
        Some(g) => {
            if g.rows < rows || g.cols < cols {
                return Err(WebError::Json(format!(
                    "`grid` says {} x {} but vertices reach row {} and column {}",
                    g.rows,
                    g.cols,
                    rows.saturating_sub(1),
                    cols.saturating_sub(1)
                )));
            }
            rows = g.rows;
            cols = g.cols;
            g.closure
        }
        None => Closure::None,
    };
    let families = Families::from_pairs(
        &[
            (Family::U, doc.families.u),
            (Family::V, doc.families.v),
            (Family::Diag, doc.families.diag),
            (Family::Anti, doc.families.anti),
        ]
        .into_iter()
        .filter_map(|(f, r)| r.map(|r| (f, r)))
        .collect::<Vec<_>>(),
    );
    if !families.assigned().is_empty() && families.web_type().is_none() {
        return Err(WebError::Families(format!(
            "`families` {} is not a known web type",
            families.describe()
        )));
    }
    let web = Web::try_new(rows, cols, closure, verts)?.with_families(families);
    let web = match doc.crop {
        Some(c) => {
            check_crop(&c)?;
            web.with_crop(c)
        }
        None => web,
    };
    let Some(refinement) = doc.refinement else {
        return Ok(web);
    };
    let mut tags = vec![None; rows * cols];
    for (k, v) in doc.vertices.iter().enumerate() {
        let (Some(kind), Some(src)) = (&v.tag, &v.source) else {
            return Err(WebError::Json(format!(
                "vertices[{k}]: a refined web needs `tag` and `source` on every vertex"
            )));
        };
        let parsed = parse_node_id(src).and_then(|(i, j)| VertexTag::parse(kind, i, j));
        let Some(tag) = parsed else {
            return Err(WebError::Json(format!(
                "vertices[{k}]: tag `{kind}` / source `{src}` not understood"
            )));
        };
        tags[v.i as usize * cols + v.j as usize] = Some(tag);
    }
    web.with_refinement(refinement, tags)
}

/// Crop planes need a point within the coordinate range and a finite, non-zero normal; plan
/// polygon corners within the range.
fn check_crop(c: &Crop) -> Result<(), WebError> {
    for (list, planes) in [("planes", &c.planes), ("boundaries", &c.boundaries)] {
        for (k, pl) in planes.iter().enumerate() {
            let at = || format!("crop.{list}[{k}].point");
            check_position(&Vec3::from(pl.point), at)?;
            let n = Vec3::from(pl.normal);
            if !(n.norm().is_finite() && n.norm() > 0.0) {
                return Err(WebError::Json(format!(
                    "crop.{list}[{k}].normal must be a finite, non-zero vector"
                )));
            }
        }
    }
    for (k, xy) in c.polygon_xy.iter().enumerate() {
        check_position(&Vec3::new(xy[0], xy[1], 0.0), || {
            format!("crop.polygon_xy[{k}]")
        })?;
    }
    Ok(())
}

/// Parses `N017-042` into `(17, 42)`.
pub fn parse_node_id(s: &str) -> Option<(usize, usize)> {
    let (a, b) = s.strip_prefix('N')?.split_once('-')?;
    Some((a.parse().ok()?, b.parse().ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Web {
        let v = (0..3).flat_map(|i| {
            (0..3).map(move |j| (i, j, Vec3::new(i as f64, j as f64, 0.1 * (i * j) as f64)))
        });
        Web::try_new(3, 3, Closure::None, v)
            .expect("grid")
            .with_families(Families::from_pairs(&[
                (Family::U, Role::A),
                (Family::V, Role::A),
                (Family::Anti, Role::G),
            ]))
    }

    #[test]
    fn round_trips_exactly() {
        // Digits that the default (fast) float parser of serde_json gets wrong by one ulp.
        let moved: Vec<Vec3> = square()
            .vertices()
            .map(|(_, _, p)| p * 1.1516032254756465 + Vec3::repeat(0.026037803814081526))
            .collect();
        let web = square().with_vertex_positions(&moved).expect("moved");
        let text = to_json(&web);
        let back = from_json(&text).expect("reads back");
        assert_eq!(back, web);
        assert_eq!(to_json(&back), text);
    }

    #[test]
    fn accepts_the_minimal_contract_and_extra_fields() {
        let text = r#"{"format":"lamella-web","version":1,"units":"m","extra":1,
            "families":{"u":"A","v":"A","anti":"G","diag":null},
            "vertices":[{"i":0,"j":0,"p":[0,0,0]},{"i":1,"j":0,"p":[1,0,0]},
                        {"i":1,"j":1,"p":[1,1,0]},{"i":0,"j":1,"p":[0,1,0]}]}"#;
        let web = from_json(text).expect("minimal file");
        assert_eq!(web.vertex_count(), 4);
        assert_eq!(web.families().get(Family::Anti), Some(Role::G));
    }

    #[test]
    fn rejects_wrong_tags() {
        let text = to_json(&square());
        let bad = text.replace("\"version\": 1", "\"version\": 7");
        assert!(
            from_json(&bad)
                .expect_err("v7")
                .to_string()
                .contains("version")
        );
        let bad = text.replace("lamella-web", "other");
        assert!(
            from_json(&bad)
                .expect_err("fmt")
                .to_string()
                .contains("format")
        );
    }
}
