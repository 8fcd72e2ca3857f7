//! The `[web]` table of a project: where the web comes from. Either the rotational generator
//! (`kind = "rotational"`, the shipped scenarios) or a file the user brings (`file = ...`, an
//! OBJ mesh or a `web.json`), with the units, axes and placement needed to read it as metres.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::Deserialize;

use lamella_core::rotational::Profile;

use super::{CropSpec, PlaneSpec, exact_opt};

/// The generators a project can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WebKind {
    /// An exact rotational AAG web.
    Rotational,
    /// A web read from a file (`web.file`).
    File,
}

/// Where the web of a project comes from.
#[derive(Debug, Clone, Deserialize)]
#[serde(try_from = "RawWeb")]
pub enum WebSpec {
    Rotational(RotationalWeb),
    File(FileWeb),
}

impl WebSpec {
    /// The generator's settings, for a rotational web.
    pub fn rotational(&self) -> Option<&RotationalWeb> {
        match self {
            WebSpec::Rotational(r) => Some(r),
            WebSpec::File(_) => None,
        }
    }

    pub fn rotational_mut(&mut self) -> Option<&mut RotationalWeb> {
        match self {
            WebSpec::Rotational(r) => Some(r),
            WebSpec::File(_) => None,
        }
    }

    /// The file source, for a user's web.
    pub fn file(&self) -> Option<&FileWeb> {
        match self {
            WebSpec::File(f) => Some(f),
            WebSpec::Rotational(_) => None,
        }
    }

    pub fn file_mut(&mut self) -> Option<&mut FileWeb> {
        match self {
            WebSpec::File(f) => Some(f),
            WebSpec::Rotational(_) => None,
        }
    }
}

/// The exact rotational AAG web of a meridian profile.
#[derive(Debug, Clone)]
pub struct RotationalWeb {
    /// Meridian profile, one sub-table: `[web.profile.funnel]`, `.catenoid` or `.hyperboloid`.
    pub profile: Profile,
    /// Angular step between a node and its A-neighbours (degrees).
    pub angle_step_deg: f64,
    /// First and last meridian angle (degrees, counter-clockwise from +x).
    pub angle_range_deg: [f64; 2],
    /// Lowest and highest level height (metres).
    pub z_range_m: [f64; 2],
    /// Height of the first level step; omitted = the smooth asymptotic slope.
    pub first_step_m: Option<f64>,
    pub crop: Option<CropSpec>,
    /// A design edit: the generated web is then optimized with it (handles, gliding planes).
    pub edit: Option<lamella_core::edit::EditSpec>,
}

/// Length unit of a web file's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum Units {
    #[serde(rename = "m")]
    Metre,
    #[serde(rename = "cm")]
    Centimetre,
    #[serde(rename = "mm")]
    Millimetre,
    #[serde(rename = "in")]
    Inch,
}

impl Units {
    /// `v` in this unit as metres. Millimetres and centimetres divide by 1000 and 100 (one
    /// correctly rounded step), so a web written in mm reads back to the same doubles as the
    /// same decimals written in metres, where multiplying by the inexact 0.001 would not.
    pub fn to_metres(self, v: f64) -> f64 {
        match self {
            Units::Metre => v,
            Units::Centimetre => v / 100.0,
            Units::Millimetre => v / 1000.0,
            Units::Inch => v * 0.0254,
        }
    }

    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            Units::Metre => 1.0,
            Units::Centimetre => 0.01,
            Units::Millimetre => 0.001,
            Units::Inch => 0.0254,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Units::Metre => "m",
            Units::Centimetre => "cm",
            Units::Millimetre => "mm",
            Units::Inch => "in",
        }
    }

    /// The unit named `s` (`m`, `cm`, `mm`, `in`).
    pub fn parse(s: &str) -> Option<Units> {
        [
            Units::Metre,
            Units::Centimetre,
            Units::Millimetre,
            Units::Inch,
        ]
        .into_iter()
        .find(|u| u.name() == s)
    }
}

/// Which axis of the file points up. Rhino's OBJ export with "map Z to Y" writes a point
/// (x, y, z) as (x, z, −y); `y` reads it back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UpAxis {
    #[default]
    Z,
    Y,
}

/// A web the user brings: an OBJ mesh or a `web.json`.
#[derive(Debug, Clone)]
pub struct FileWeb {
    /// The path as written in the project (relative to the project file's folder).
    pub file: String,
    /// The folder relative paths start from: the project file's (set when it is read).
    pub base_dir: PathBuf,
    /// Unit of the file's coordinates. Required for OBJ, which has none; a `web.json` is in
    /// metres.
    pub units: Option<Units>,
    /// Family roles (`u`, `v`, `diag`, `anti` → `A`/`G`); omitted = the file's own (web.json) or
    /// the best fit of the types the construction system takes.
    pub families: Option<BTreeMap<String, String>>,
    /// Uniform scale applied after the units (default 1).
    pub scale: f64,
    pub up: UpAxis,
    /// Where the file's origin goes (metres), added after units, scale and axes.
    pub origin_m: [f64; 3],
    /// Largest constraint residual (relative to the mean edge) the build accepts (default
    /// 1e-6): strips of a web far from exact do not close on their nodes.
    pub max_residual: f64,
    /// Polish the web first: the optimizer's nearest exact web, with the largest move reported.
    pub polish: bool,
    /// Planes the web's edges must end on (a slab, a wall); the normal points out of the web.
    pub boundary: Vec<PlaneSpec>,
}

/// Default of [`FileWeb::max_residual`].
pub const DEFAULT_MAX_RESIDUAL: f64 = 1e-6;

impl FileWeb {
    /// The file's path on disk.
    pub fn path(&self) -> PathBuf {
        self.base_dir.join(&self.file)
    }
}

/// The `[web]` table as written: every key of both sources, sorted out by [`TryFrom`]. A
/// plain table (not an internally tagged enum) so that parse errors keep their key and line.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWeb {
    #[serde(default)]
    kind: Option<WebKind>,
    #[serde(default)]
    profile: Option<Profile>,
    #[serde(default)]
    angle_step_deg: Option<f64>,
    #[serde(default, deserialize_with = "exact_opt")]
    angle_range_deg: Option<[f64; 2]>,
    #[serde(default, deserialize_with = "exact_opt")]
    z_range_m: Option<[f64; 2]>,
    #[serde(default)]
    first_step_m: Option<f64>,
    #[serde(default)]
    crop: Option<CropSpec>,
    #[serde(default)]
    edit: Option<lamella_core::edit::EditSpec>,
    #[serde(default)]
    file: Option<String>,
    #[serde(default)]
    units: Option<Units>,
    #[serde(default)]
    families: Option<BTreeMap<String, String>>,
    #[serde(default)]
    scale: Option<f64>,
    #[serde(default)]
    up: Option<UpAxis>,
    #[serde(default, deserialize_with = "exact_opt")]
    origin_m: Option<[f64; 3]>,
    #[serde(default)]
    max_residual: Option<f64>,
    #[serde(default)]
    polish: Option<bool>,
    #[serde(default)]
    boundary: Vec<PlaneSpec>,
}

impl TryFrom<RawWeb> for WebSpec {
    type Error = String;

    fn try_from(r: RawWeb) -> Result<Self, String> {
        let kind = r.kind.unwrap_or(if r.file.is_some() {
            WebKind::File
        } else {
            WebKind::Rotational
        });
        let present = |keys: &[(&str, bool)]| -> Vec<String> {
            keys.iter()
                .filter(|(_, p)| *p)
                .map(|(k, _)| format!("`web.{k}`"))
                .collect()
        };
        match kind {
            WebKind::Rotational => {
                let stray = present(&[
                    ("file", r.file.is_some()),
                    ("units", r.units.is_some()),
                    ("families", r.families.is_some()),
                    ("scale", r.scale.is_some()),
                    ("up", r.up.is_some()),
                    ("origin_m", r.origin_m.is_some()),
                    ("max_residual", r.max_residual.is_some()),
                    ("polish", r.polish.is_some()),
                    ("boundary", !r.boundary.is_empty()),
                ]);
                if !stray.is_empty() {
                    return Err(format!(
                        "{} belong to a web read from a file, not to `kind = \"rotational\"`",
                        stray.join(", ")
                    ));
                }
                let need = |what: &str| format!("a rotational web needs `web.{what}`");
                Ok(WebSpec::Rotational(RotationalWeb {
                    profile: r.profile.ok_or_else(|| need("profile"))?,
                    angle_step_deg: r.angle_step_deg.ok_or_else(|| need("angle_step_deg"))?,
                    angle_range_deg: r.angle_range_deg.ok_or_else(|| need("angle_range_deg"))?,
                    z_range_m: r.z_range_m.ok_or_else(|| need("z_range_m"))?,
                    first_step_m: r.first_step_m,
                    crop: r.crop,
                    edit: r.edit,
                }))
            }
            WebKind::File => {
                let stray = present(&[
                    ("profile", r.profile.is_some()),
                    ("angle_step_deg", r.angle_step_deg.is_some()),
                    ("angle_range_deg", r.angle_range_deg.is_some()),
                    ("z_range_m", r.z_range_m.is_some()),
                    ("first_step_m", r.first_step_m.is_some()),
                    ("crop", r.crop.is_some()),
                    ("edit", r.edit.is_some()),
                ]);
                if !stray.is_empty() {
                    return Err(format!(
                        "{} belong to the rotational generator, not to a web read from a file \
                         (optimize the web with `lamella optimize --edit` first)",
                        stray.join(", ")
                    ));
                }
                Ok(WebSpec::File(FileWeb {
                    file: r
                        .file
                        .ok_or("a web read from a file needs `web.file` (an .obj or .json path)")?,
                    base_dir: PathBuf::new(),
                    units: r.units,
                    families: r.families,
                    scale: r.scale.unwrap_or(1.0),
                    up: r.up.unwrap_or_default(),
                    origin_m: r.origin_m.unwrap_or([0.0; 3]),
                    max_residual: r.max_residual.unwrap_or(DEFAULT_MAX_RESIDUAL),
                    polish: r.polish.unwrap_or(false),
                    boundary: r.boundary,
                }))
            }
        }
    }
}
