//! Design edits as written in an edit file (`lamella optimize --edit FILE`) or in a template's
//! `[web.edit]` table, and their resolution against a web.
//!
//! ```toml
//! [[handle]]            # a node pulled to a target (soft, weight relative to the constraints)
//! near_m = [7.0, 0.0, 6.0]      # the node nearest this point ... or: node = "N005-007"
//! offset_m = [0.8, 0.0, 0.0]    # target = node + offset ... or: target_m = [x, y, z]
//! weight = 1.0
//!
//! [[plane]]             # nodes that glide on a plane (hard)
//! label = "bottom slab"
//! normal = [0.0, 0.0, -1.0]
//! select = "outermost"          # through the lowest node, with the nodes on it
//! # or: point_m = [0, 0, 0] with select = "on_plane" and/or nodes = ["N000-003", ...]
//!
//! [[curve]]             # nodes gliding on a polyline (hard)
//! nodes = ["N000-004", "N000-005"]
//! points_m = [[1, 0, 0], [1, 1, 0], [0, 2, 0]]
//!
//! [[surface]]           # nodes kept near a reference mesh (proximity, 0.1 then off)
//! obj = "reference.obj"
//!
//! [[keep_length]]       # the polyline of `family` through `node` keeps its length
//! family = "u"
//! node = "N004-006"
//!
//! [node_angle]          # the A-net's node angle (soft)
//! degrees = 90.0
//! weight = 0.1
//! ```

use serde::Deserialize;

use std::path::Path;

use thiserror::Error;

use crate::error::WebError;
use crate::optimize::{
    CurveGlide, Edits, Handle, KeepLength, NodeAngle, PlaneGlide, SurfaceProximity,
};
use crate::{Family, Vec3, Web, node_id};

/// Why an edit file, or a template's `[web.edit]` table, cannot be used. Every variant names
/// the entry at fault by its key path (`handle[0]`, `plane[1] \`slab\``, `node_angle.weight`).
#[derive(Debug, Error)]
pub enum EditError {
    /// Not an edit document: TOML syntax, an unknown key, a value of the wrong type.
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// An entry whose values cannot be used together or against this web.
    #[error("{key}: {message}")]
    Entry { key: String, message: String },
    /// A point that is not finite or lies outside the coordinate range of a web; the source
    /// names the key.
    #[error("{source}")]
    Position {
        key: String,
        #[source]
        source: Box<WebError>,
    },
    /// The reference surface of a `[[surface]]` entry cannot be read.
    #[error("{key}: {source}")]
    SurfaceRead {
        key: String,
        #[source]
        source: Box<WebError>,
    },
    /// The reference surface of a `[[surface]]` entry is not an OBJ mesh.
    #[error("{key}: {path}: {source}")]
    SurfaceMesh {
        key: String,
        path: String,
        #[source]
        source: Box<WebError>,
    },
}

impl EditError {
    /// The key path of the entry at fault (`None` for a document that does not parse).
    pub fn key(&self) -> Option<&str> {
        match self {
            EditError::Parse { .. } => None,
            EditError::Entry { key, .. }
            | EditError::Position { key, .. }
            | EditError::SurfaceRead { key, .. }
            | EditError::SurfaceMesh { key, .. } => Some(key),
        }
    }

    /// The same error with its key path below `prefix` (`web.edit.` inside a template).
    pub fn under(self, prefix: &str) -> EditError {
        let up = |key: String| format!("{prefix}{key}");
        match self {
            EditError::Parse { .. } => self,
            EditError::Entry { key, message } => EditError::Entry {
                key: up(key),
                message,
            },
            EditError::Position { key, source } => {
                let source = Box::new(match *source {
                    WebError::NonFinite(at) => WebError::NonFinite(up(at)),
                    WebError::CoordinateRange { at, value, limit } => WebError::CoordinateRange {
                        at: up(at),
                        value,
                        limit,
                    },
                    other => other,
                });
                EditError::Position {
                    key: up(key),
                    source,
                }
            }
            EditError::SurfaceRead { key, source } => EditError::SurfaceRead {
                key: up(key),
                source,
            },
            EditError::SurfaceMesh { key, path, source } => EditError::SurfaceMesh {
                key: up(key),
                path,
                source,
            },
        }
    }
}

fn entry(key: &str, message: String) -> EditError {
    EditError::Entry {
        key: key.to_string(),
        message,
    }
}

/// Distance (metres) within which a node counts as lying on a plane for `select = "on_plane"`.
pub const ON_PLANE_TOL_M: f64 = 1e-6;

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EditSpec {
    #[serde(default)]
    pub handle: Vec<HandleSpec>,
    #[serde(default)]
    pub plane: Vec<PlaneSpec>,
    #[serde(default)]
    pub curve: Vec<CurveSpec>,
    #[serde(default)]
    pub surface: Vec<SurfaceSpec>,
    #[serde(default)]
    pub keep_length: Vec<KeepLengthSpec>,
    #[serde(default)]
    pub node_angle: Option<NodeAngleSpec>,
}

/// Nodes gliding on a polyline (hard, closest point recomputed every iteration).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveSpec {
    pub nodes: Vec<String>,
    #[serde(deserialize_with = "crate::serde_exact::exact_vec")]
    pub points_m: Vec<[f64; 3]>,
    #[serde(default = "one")]
    pub weight: f64,
}

/// Nodes kept near a reference surface given as an OBJ triangle or quad mesh (metres), path
/// relative to the edit file; proximity weight 0.1 while designing, off for polishing.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    pub obj: String,
    /// The nodes concerned; omitted = every vertex.
    #[serde(default)]
    pub nodes: Vec<String>,
}

/// The polyline of a family through a node keeps its total length.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeepLengthSpec {
    pub family: String,
    pub node: String,
    #[serde(default = "one")]
    pub weight: f64,
}

/// The angle between the two A polylines at every node (soft, e.g. 90° with weight 0.1).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeAngleSpec {
    pub degrees: f64,
    #[serde(default = "tenth")]
    pub weight: f64,
}

fn tenth() -> f64 {
    0.1
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandleSpec {
    #[serde(default)]
    pub node: Option<String>,
    #[serde(default, deserialize_with = "crate::serde_exact::exact_opt")]
    pub near_m: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "crate::serde_exact::exact_opt")]
    pub target_m: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "crate::serde_exact::exact_opt")]
    pub offset_m: Option<[f64; 3]>,
    #[serde(default = "one")]
    pub weight: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Select {
    /// The nodes lying on the plane (within [`ON_PLANE_TOL_M`]) before the optimization.
    OnPlane,
    /// The plane with the given normal through the node farthest along it (`point_m` is not
    /// given): the bottom level for a downward normal, a boundary meridian for a side normal.
    Outermost,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    #[serde(default)]
    pub label: String,
    #[serde(default, deserialize_with = "crate::serde_exact::exact_opt")]
    pub point_m: Option<[f64; 3]>,
    #[serde(deserialize_with = "crate::serde_exact::exact")]
    pub normal: [f64; 3],
    #[serde(default)]
    pub select: Option<Select>,
    #[serde(default)]
    pub nodes: Vec<String>,
}

impl EditSpec {
    /// Parses an edit file.
    /// A UTF-8 byte order mark before the text is skipped.
    pub fn from_toml(text: &str, origin: &str) -> Result<EditSpec, EditError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        toml::from_str(text).map_err(|e| EditError::Parse {
            origin: origin.to_string(),
            message: crate::error::plain_types(&e.to_string()),
        })
    }

    /// Resolves node names and selections against `web`; surface files are read relative to
    /// `base` (the edit file's folder).
    pub fn resolve(&self, web: &Web, base: &Path) -> Result<Edits, EditError> {
        let mut edits = Edits::default();
        for (k, h) in self.handle.iter().enumerate() {
            let key = format!("handle[{k}]");
            let node = match (&h.node, h.near_m) {
                (Some(name), None) => parse_node(web, name, &key)?,
                (None, Some(p)) => nearest(web, Vec3::from(p)),
                _ => {
                    return Err(entry(
                        &key,
                        "give exactly one of `node` and `near_m`".into(),
                    ));
                }
            };
            let p = web.position(node.0, node.1).unwrap_or_else(Vec3::zeros);
            let target = match (h.target_m, h.offset_m) {
                (Some(t), None) => Vec3::from(t),
                (None, Some(d)) => p + Vec3::from(d),
                _ => {
                    return Err(entry(
                        &key,
                        "give exactly one of `target_m` and `offset_m`".into(),
                    ));
                }
            };
            if let Some(p) = h.near_m {
                in_range(&format!("{key}.near_m"), &p)?;
            }
            let what = if h.target_m.is_some() {
                "target_m"
            } else {
                "offset_m"
            };
            in_range(&format!("{key}.{what}"), &[target.x, target.y, target.z])?;
            weight(&format!("{key}.weight"), h.weight)?;
            edits.handles.push(Handle {
                node,
                target_m: target,
                weight: h.weight,
            });
        }
        for (k, pl) in self.plane.iter().enumerate() {
            let key = format!("plane[{k}] `{}`", pl.label);
            let n = Vec3::from(pl.normal);
            if !(n.norm() > 0.0 && n.norm().is_finite()) {
                return Err(entry(&key, "needs a non-zero normal".into()));
            }
            let unit = n.normalize();
            let point = match (pl.point_m, pl.select) {
                (None, Some(Select::Outermost)) => web
                    .vertices()
                    .map(|(_, _, p)| p)
                    .max_by(|a, b| unit.dot(a).total_cmp(&unit.dot(b)))
                    .unwrap_or_else(Vec3::zeros),
                (Some(p), Some(Select::OnPlane) | None) => Vec3::from(p),
                _ => {
                    return Err(entry(
                        &key,
                        "give `point_m` (with select = \"on_plane\" or nodes), or select = \
                         \"outermost\" without it"
                            .into(),
                    ));
                }
            };
            in_range(&format!("{key}: point_m"), &[point.x, point.y, point.z])?;
            let mut nodes = Vec::new();
            if pl.select.is_some() {
                nodes.extend(
                    web.vertices()
                        .filter(|(_, _, p)| (unit.dot(&(p - point))).abs() <= ON_PLANE_TOL_M)
                        .map(|(i, j, _)| (i, j)),
                );
            }
            nodes.extend(parse_nodes(web, &pl.nodes, &key)?);
            if nodes.is_empty() {
                return Err(entry(
                    &key,
                    format!("selects no node (no node lies on it within {ON_PLANE_TOL_M} m)"),
                ));
            }
            edits.planes.push(PlaneGlide {
                nodes,
                point_m: point,
                normal: unit,
                label: pl.label.clone(),
            });
        }
        for (k, c) in self.curve.iter().enumerate() {
            let key = format!("curve[{k}]");
            let nodes = parse_nodes(web, &c.nodes, &key)?;
            let pts: Vec<Vec3> = c.points_m.iter().map(|p| Vec3::from(*p)).collect();
            if pts.len() < 2 {
                return Err(entry(&key, "needs at least two points".into()));
            }
            for (m, p) in c.points_m.iter().enumerate() {
                in_range(&format!("{key}.points_m[{m}]"), p)?;
            }
            weight(&format!("{key}.weight"), c.weight)?;
            edits.curves.push(CurveGlide {
                nodes,
                points_m: pts,
                weight: c.weight,
            });
        }
        for (k, sf) in self.surface.iter().enumerate() {
            let key = format!("surface[{k}]");
            let path = base.join(&sf.obj);
            let bytes =
                crate::load::read_input(&path).map_err(|source| EditError::SurfaceRead {
                    key: key.clone(),
                    source: Box::new(source),
                })?;
            let triangles = crate::obj::parse_obj_triangles(&bytes).map_err(|source| {
                EditError::SurfaceMesh {
                    key: key.clone(),
                    path: path.display().to_string(),
                    source: Box::new(source),
                }
            })?;
            let nodes = parse_nodes(web, &sf.nodes, &key)?;
            edits.surfaces.push(SurfaceProximity { nodes, triangles });
        }
        for (k, kl) in self.keep_length.iter().enumerate() {
            let key = format!("keep_length[{k}]");
            let family = Family::parse(&kl.family).ok_or_else(|| {
                entry(
                    &key,
                    format!("unknown family `{}` (u, v, diag, anti)", kl.family),
                )
            })?;
            weight(&format!("{key}.weight"), kl.weight)?;
            edits.lengths.push(KeepLength {
                family,
                node: parse_node(web, &kl.node, &key)?,
                weight: kl.weight,
            });
        }
        if let Some(na) = &self.node_angle {
            if !(na.degrees > 0.0 && na.degrees < 180.0) {
                return Err(entry(
                    "node_angle.degrees",
                    format!("{} must lie strictly between 0 and 180", na.degrees),
                ));
            }
            weight("node_angle.weight", na.weight)?;
            edits.node_angle = Some(NodeAngle {
                degrees: na.degrees,
                weight: na.weight,
            });
        }
        Ok(edits)
    }
}

/// Largest weight of an edit, relative to the hard constraints (weight 1): beyond it the
/// normal equations lose the constraints' digits.
pub const MAX_EDIT_WEIGHT: f64 = 1e3;

/// `Ok` for a weight in (0, [`MAX_EDIT_WEIGHT`]], else an error naming `key`.
fn weight(key: &str, w: f64) -> Result<(), EditError> {
    if w > 0.0 && w <= MAX_EDIT_WEIGHT {
        return Ok(());
    }
    Err(entry(
        key,
        format!("{w} must be positive and at most {MAX_EDIT_WEIGHT:e}"),
    ))
}

/// `Ok` for a point whose coordinates are finite and within the web's coordinate range.
fn in_range(key: &str, p: &[f64; 3]) -> Result<(), EditError> {
    crate::web::check_position(&Vec3::from(*p), || key.to_string()).map_err(|source| {
        EditError::Position {
            key: key.to_string(),
            source: Box::new(source),
        }
    })
}

fn nearest(web: &Web, p: Vec3) -> (usize, usize) {
    web.vertices()
        .min_by(|a, b| (a.2 - p).norm().total_cmp(&(b.2 - p).norm()))
        .map_or((0, 0), |(i, j, _)| (i, j))
}

/// Parses a list of node IDs.
fn parse_nodes(web: &Web, names: &[String], key: &str) -> Result<Vec<(usize, usize)>, EditError> {
    names.iter().map(|n| parse_node(web, n, key)).collect()
}

/// Parses `N005-007` and checks the web has that node.
fn parse_node(web: &Web, name: &str, key: &str) -> Result<(usize, usize), EditError> {
    let (i, j) = crate::webjson::parse_node_id(name)
        .ok_or_else(|| entry(key, format!("`{name}` is not a node ID like N005-007")))?;
    if web.position(i, j).is_none() {
        return Err(entry(key, format!("the web has no node {}", node_id(i, j))));
    }
    Ok((i, j))
}
