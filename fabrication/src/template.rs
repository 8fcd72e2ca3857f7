//! Scenario templates (TOML): the web to generate, and the materials, sections, hardware,
//! stock, nesting and output options that fabrication needs.
//!
//! Every table rejects unknown keys (the message names the key and its line), arrays must
//! have exactly their number of items, and [`Template::validate`] (in `validate.rs`) checks
//! every value against its documented range and the cross-references, naming the key path.

mod panels;
mod saddle;
mod validate;
mod validate_info;
mod validate_lamellas;
mod web;

pub use panels::{CLIP_BELOW_DEG, Panels};
pub use saddle::SaddleSpec;

pub use web::{
    DEFAULT_MAX_RESIDUAL, FileWeb, RawWeb, RotationalWeb, Units, UpAxis, WebKind, WebSpec,
};

use std::collections::BTreeMap;

use serde::Deserialize;

/// A project resolved: its web source and its construction system's tables (from the project
/// file itself or the built-in system it names, see [`crate::system`]).
#[derive(Debug, Clone)]
pub struct Template {
    pub scenario: ScenarioInfo,
    pub web: WebSpec,
    /// The construction system's name, title and the web types it builds.
    pub system: crate::system::SystemInfo,
    pub materials: BTreeMap<String, Material>,
    pub sections: BTreeMap<String, Section>,
    pub lamellas: Lamellas,
    pub hardware: Hardware,
    pub stock: Stock,
    pub nesting: Nesting,
    pub output: Output,
    /// Glass panels between geodesic mullions (facade only).
    pub panels: Option<Panels>,
    /// The node joint of segmented A beams (facade only; see `fabricate::joint`).
    pub joint: Option<JointSpec>,
    /// The saddle joining lying G slats to single standing A slats (single-lamella system;
    /// see `fabricate::single`).
    pub saddle: Option<SaddleSpec>,
    /// The engineering specification: subject (`steel`, `bolts`, …) → item → text, from
    /// the construction system with the project's own entries over it (see
    /// [`Specification`]).
    pub specification: Specification,
}

/// What the shop and the engineer need to know beyond the geometry: grades, execution class,
/// coating, bolt tightening, welding, products. Subject → item → text, printed in that
/// (sorted) order in `schedules/specification.csv` and on the book's Specification page.
/// Which items a template must have depends on what it builds (see its validation).
pub type Specification = BTreeMap<String, BTreeMap<String, String>>;

/// Name and ID prefix of the scenario.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioInfo {
    /// Short name, as used on the command line (`bamboo-roof`).
    pub name: String,
    pub title: String,
    /// First letter(s) of every part ID (`R` in `R-A1-017-T-s2`).
    pub id_prefix: String,
    #[serde(default)]
    pub description: String,
    /// Revision of the drawings (title blocks of the book, the sheets' INFO layer and SVG
    /// titles; default `A`).
    #[serde(default = "first_revision")]
    pub revision: String,
    /// Issue date of the drawings, `YYYY-MM-DD`, from the project (never the clock, so a
    /// rebuild gives the same files); absent prints as "not dated".
    #[serde(default)]
    pub date: Option<String>,
    /// Status of the drawings (default `preliminary`; e.g. `for review`, `for fabrication`).
    #[serde(default = "preliminary")]
    pub status: String,
}

fn first_revision() -> String {
    "A".into()
}

fn preliminary() -> String {
    "preliminary".into()
}

impl ScenarioInfo {
    /// The title-block line of drawing `number`: project, drawing number, revision, date,
    /// status.
    pub fn title_block(&self, number: &str) -> String {
        format!(
            "{} | drawing {number} | revision {} | {} | {}",
            self.title,
            self.revision,
            self.date.as_deref().unwrap_or("not dated"),
            self.status
        )
    }
}

/// A crop of the generated web.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CropSpec {
    /// A square in plan: lower-left corner and side (metres).
    #[serde(default)]
    pub square: Option<SquareCrop>,
    /// Half-spaces `normal · (p − point) ≤ 0` that keep the web (metres).
    #[serde(default)]
    pub planes: Vec<PlaneSpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SquareCrop {
    #[serde(deserialize_with = "exact")]
    pub min_xy_m: [f64; 2],
    pub size_m: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    #[serde(deserialize_with = "exact")]
    pub point_m: [f64; 3],
    #[serde(deserialize_with = "exact")]
    pub normal: [f64; 3],
    #[serde(default)]
    pub label: String,
}

/// What a material kind implies for fabrication (grain, cutting process).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialKind {
    /// Grain along the slat: parts rotate only 0°/180° on the board.
    LaminatedBamboo,
    Timber,
    Steel,
    Aluminium,
    Glass,
}

impl MaterialKind {
    /// Whether parts must keep their grain along the board (0°/180° only).
    pub fn is_grained(self) -> bool {
        matches!(self, MaterialKind::LaminatedBamboo | MaterialKind::Timber)
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub name: String,
    pub kind: MaterialKind,
    pub density_kg_m3: f64,
    /// Young's modulus (GPa), needed for bending checks.
    #[serde(default)]
    pub youngs_modulus_gpa: Option<f64>,
    /// Shear modulus (GPa) for the twist of a slat; omitted: E / 2.6 for a metal, no shear
    /// figure for a grained material.
    #[serde(default)]
    pub shear_modulus_gpa: Option<f64>,
    /// Poisson's ratio, for the plate bending and twist of glass panels; omitted: 0.2, the
    /// value EN 572-1 gives for soda-lime silicate glass.
    #[serde(default)]
    pub poissons_ratio: Option<f64>,
    /// Stress (MPa) a slat may take from being bent onto its strip; above it the build warns,
    /// naming the slat (see `feasibility`). Omitted: the stresses are reported, not judged.
    #[serde(default)]
    pub strength_mpa: Option<f64>,
}

/// A rectangular cross-section cut from a material.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    pub material: String,
    pub width_mm: f64,
    pub thickness_mm: f64,
    /// The wall (mm) of a hollow rectangular profile (the facade's mullions); omitted: solid.
    #[serde(default)]
    pub wall_mm: Option<f64>,
}

impl Section {
    /// The share of the section's bounding rectangle that is material: 1 for a solid one,
    /// the walls' share for a hollow profile.
    pub fn solid_fraction(&self) -> f64 {
        match self.wall_mm {
            Some(a) if self.width_mm * self.thickness_mm > 0.0 => {
                let inner =
                    (self.width_mm - 2.0 * a).max(0.0) * (self.thickness_mm - 2.0 * a).max(0.0);
                1.0 - inner / (self.width_mm * self.thickness_mm)
            }
            _ => 1.0,
        }
    }
}

/// How the lamellas of each role are built.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lamellas {
    pub a: ALamellas,
    pub g: GLamellas,
}

/// Where an A family sits relative to the web surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    Bottom,
    Top,
    Centred,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ALamellas {
    /// Section of one slat.
    pub section: String,
    /// Level of the first and second A family (`bottom`/`top` on two levels, `centred` for one
    /// level where both families meet).
    #[serde(deserialize_with = "exact")]
    pub levels: [Level; 2],
    /// Two slats per lamella, coupled by blocks or spacers.
    pub double: bool,
    /// Clear gap between the two slats of a double lamella (mm).
    #[serde(default)]
    pub twin_gap_mm: f64,
    /// Section the coupling blocks are cut from, and the length of one block (mm).
    #[serde(default)]
    pub block_section: Option<String>,
    #[serde(default)]
    pub block_length_mm: f64,
    /// Clear space kept between the blocks of neighbouring joints (mm, default 2): where
    /// full-length blocks would not keep it, they are cut shorter (see `fabricate::blocks`).
    #[serde(default = "default_block_clearance")]
    pub block_clearance_mm: f64,
    /// Spacer between the two levels at each node (section; its thickness is the gap).
    #[serde(default)]
    pub level_spacer_section: Option<String>,
    /// Regular spacer interval along a double lamella (mm; 0 = only at joints).
    #[serde(default)]
    pub spacer_interval_mm: f64,
    /// Split every lamella into segments at its nodes (steel beams).
    #[serde(default)]
    pub segment_at_nodes: bool,
    /// Single lamellas of the two A families cross in one level, each slotted over half its
    /// width at the node (the first family from its outer edge, the second from its inner).
    #[serde(default)]
    pub half_lap: bool,
    /// How a bolt fits where it runs between the twins of a double lamella, between two of
    /// their blocks: with the clearance of `hardware.hole_diameter_mm` (the default), or tight,
    /// the gap locating the bolt (the bamboo roof's 8 × 8 mm gaps for M8).
    #[serde(default)]
    pub bolt_fit: BoltFit,
}

fn default_block_clearance() -> f64 {
    2.0
}

/// See [`ALamellas::bolt_fit`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BoltFit {
    #[default]
    Clearance,
    Tight,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GLamellas {
    pub section: String,
    /// G lamellas run through the midpoints of A edges instead of the nodes.
    #[serde(default)]
    pub shifted: bool,
    /// Extra G lamellas along the top and bottom edges.
    #[serde(default)]
    pub edge_lamellas: u32,
    /// Outer press strip section over the G lamella (facade), if any.
    #[serde(default)]
    pub press_strip_section: Option<String>,
    /// G lamellas lie on the outer face of a centred A level (facade mullions, resting on the
    /// node joints) instead of on the web surface between the A levels.
    #[serde(default)]
    pub on_outer_face: bool,
    /// A tube inside a hollow G profile around each bolt through it, so that the bolt clamps
    /// the tube and not the profile's walls (facade mullions).
    #[serde(default)]
    pub crush_sleeve: Option<crate::fixings::CrushSleeve>,
    /// Diameter (mm) of the node bolts' holes in a G profile whose pieces are drilled square
    /// to it (facade mullions), where the bolt leans against the profile's normal: default
    /// `hardware.hole_diameter_mm`. Fabrication refuses a node whose leaning shank would not
    /// clear the hole (and the crush sleeve's bore) across the profile's depth.
    #[serde(default)]
    pub node_hole_diameter_mm: Option<f64>,
    /// How the pieces a G profile is cut into are joined, where it is cut from bars
    /// (facade mullions); omitted: butted midway between nodes with no connector listed.
    #[serde(default)]
    pub splice: Option<crate::fixings::ProfileSplice>,
}

/// The hinged node joint of segmented double A beams, in millimetres: three steel elements
/// stacked on the node axis and pinned by the node bolt (one per A family at the ends of the
/// stack, the other family's in the middle). Each element is a lying ear plate, drilled for the
/// node bolt, with a standing web plate welded under it for every beam end of its family; the
/// webs enter the beams' twin gaps, packers fill the rest of the gap, and joint bolts through
/// the beam strips, packers and web make the beam end rigid. See `fabricate::joint`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    pub material: String,
    /// Web plate thickness; `(twin gap − web) / 2` is the packer either side (0: none).
    pub web_thickness_mm: f64,
    pub ear_thickness_mm: f64,
    /// Ear plate length along its family and width across; it must stay clear of the beam
    /// ends (`JOINT_CLEARANCE_MM` from the node).
    pub ear_length_mm: f64,
    pub ear_width_mm: f64,
    /// How far a web reaches from the node axis.
    pub web_reach_mm: f64,
    /// Height of the two joint holes of a beam end above and below the beam's mid-depth.
    pub hole_offset_mm: f64,
    /// Clearance between the elements and between an element and a beam end.
    pub clearance_mm: f64,
    /// Square seat plate on the top ear under a mullion resting on the joint (0: none): the
    /// hinge axis is up to ~1° off the web normal the mullion follows, so a mullion lying
    /// on the 220 mm ear would dig into it by ~2 mm at the ear's ends.
    #[serde(default)]
    pub seat_thickness_mm: f64,
    /// Bolt through a beam end's two strips, packers and web (one per joint hole).
    pub bolt: Bolt,
}

/// A bolt, written in schedules as `Hexagon head bolt ISO 4014 - M8 x 200 - 8.8`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bolt {
    pub standard: String,
    pub thread: String,
    pub length_mm: f64,
    pub grade: String,
}

impl Bolt {
    /// The schedule designation.
    pub fn designation(&self) -> String {
        format!(
            "Hexagon head bolt {} - {} x {} - {}",
            self.standard, self.thread, self.length_mm, self.grade
        )
    }

    /// Nominal shank diameter (mm) from the metric thread name (`M8` → 8; 8 if unreadable).
    pub fn diameter_mm(&self) -> f64 {
        self.thread
            .trim_start_matches(['M', 'm'])
            .parse()
            .unwrap_or(8.0)
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hardware {
    /// Bolt through every A–A node.
    pub node_bolt: Bolt,
    /// Bolt at G–A connections off the nodes (shifted geodesics).
    #[serde(default)]
    pub mid_bolt: Option<Bolt>,
    /// Bolt through a beam's two strips and the bored spacer between them, at every spacer
    /// hole (segmented beams with `lamellas.a.spacer_interval_mm`).
    #[serde(default)]
    pub spacer_bolt: Option<Bolt>,
    /// Nut and washer standards (`ISO 4032`, `ISO 7089`).
    pub nut: String,
    pub washer: String,
    /// Washers per bolt.
    #[serde(default = "default_two")]
    pub washers_per_bolt: u32,
    /// Clearance hole diameter (mm): Ø9 is ISO 273 medium for M8.
    pub hole_diameter_mm: f64,
    /// Spare allowance on hardware counts (percent, rounded up).
    #[serde(default)]
    pub spare_percent: f64,
    /// Screws and glue of the blocks and splice plates between twin slats.
    #[serde(default)]
    pub fixings: Option<crate::fixings::Fixings>,
}

fn default_two() -> u32 {
    2
}

/// Boards or bars that slats are cut from.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Board {
    pub material: String,
    pub thickness_mm: f64,
    pub width_mm: f64,
    pub length_mm: f64,
    /// How many are available (`None` = as many as needed).
    #[serde(default)]
    pub count: Option<u32>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stock {
    pub boards: Vec<Board>,
    /// Slats longer than every board may be split between features with a splice.
    #[serde(default)]
    pub allow_splice: bool,
    /// Overlap of a splice (mm).
    #[serde(default)]
    pub splice_length_mm: f64,
}

/// Nesting options. Defaults: 6 mm between parts, 10 mm sheet margin, no kerf.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Nesting {
    pub part_gap_mm: f64,
    pub sheet_margin_mm: f64,
    /// Kerf compensation (mm); 0 = nominal geometry, as cut files are by default.
    pub kerf_mm: f64,
    /// Removed: nesting is deterministic and was never timed (the key was parsed and ignored).
    /// Kept only to refuse old templates with a message saying so.
    pub time_limit_s: Option<toml::Value>,
}

impl Default for Nesting {
    fn default() -> Self {
        Nesting {
            part_gap_mm: 6.0,
            sheet_margin_mm: 10.0,
            kerf_mm: 0.0,
            time_limit_s: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum DxfVersion {
    R2000,
    R12,
}

/// Output options. Defaults: DXF R2000, 5 mm engraved labels, 0.01 mm boundary tolerance.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    pub dxf_version: DxfVersion,
    pub label_height_mm: f64,
    /// Tolerance of NURBS strip boundaries at fabrication scale (mm).
    pub boundary_tolerance_mm: f64,
    /// Tessellation tolerance of glTF meshes (mm).
    pub mesh_tolerance_mm: f64,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            dxf_version: DxfVersion::R2000,
            label_height_mm: 5.0,
            boundary_tolerance_mm: 0.01,
            mesh_tolerance_mm: 0.5,
        }
    }
}

/// An invalid template value, with the key path.
#[derive(Debug, Clone, PartialEq)]
pub struct TemplateIssue {
    pub key: String,
    pub message: String,
}

impl std::fmt::Display for TemplateIssue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "`{}`: {}", self.key, self.message)
    }
}

impl Template {
    /// Heights (mm, along the web normal from the web surface) of the G lamellas' inner and
    /// outer faces when they rest on the outer face of a centred A level
    /// (`lamellas.g.on_outer_face`): above half the A depth and the joint's seat plate.
    pub fn g_outer_faces_mm(&self) -> Option<[f64; 2]> {
        if !self.lamellas.g.on_outer_face {
            return None;
        }
        let depth = self.sections.get(&self.lamellas.a.section)?.width_mm;
        let g = self.sections.get(&self.lamellas.g.section)?.thickness_mm;
        let seat = match (&self.joint, &self.saddle) {
            (Some(j), _) => j.seat_thickness_mm,
            (None, Some(s)) => s.plate_thickness_mm,
            (None, None) => 0.0,
        };
        let base = 0.5 * depth + seat;
        Some([base, base + g])
    }

    /// How far (mm) the node bolt's washer sits above the G profile's outer face: the crush
    /// sleeve's stand-proud, 0 without one.
    pub fn sleeve_proud_mm(&self) -> f64 {
        self.lamellas
            .g
            .crush_sleeve
            .as_ref()
            .map_or(0.0, |s| s.proud_mm)
    }

    /// The press strip's section over the G lamellas, if the system has one.
    pub fn press_strip(&self) -> Option<&Section> {
        self.lamellas
            .g
            .press_strip_section
            .as_ref()
            .and_then(|s| self.sections.get(s))
    }

    /// The glazing's gasket thickness (mm; 0 without panels or a stated gasket).
    pub fn gasket_mm(&self) -> f64 {
        self.panels
            .as_ref()
            .and_then(|p| p.glazing.as_ref())
            .map_or(0.0, |g| g.gasket_thickness_mm)
    }

    /// Height (mm, along the web normal) of the glass panels' mid-plane: on its gasket on the
    /// mullions' outer faces where they lie on the joints, else on the web.
    pub fn glass_mid_mm(&self) -> f64 {
        let Some(p) = &self.panels else {
            return 0.0;
        };
        self.g_outer_faces_mm()
            .map_or(0.0, |f| f[1] + self.gasket_mm() + 0.5 * p.thickness_mm)
    }

    /// Height (mm) of the press strips' mid-plane above the mullions' axes: over the mullion's
    /// outer half, the gasket, the glass and the gasket on the glass.
    pub fn press_strip_above_mullion_mm(&self, press_thickness_mm: f64) -> f64 {
        let mullion = self
            .sections
            .get(&self.lamellas.g.section)
            .map_or(0.0, |s| s.thickness_mm);
        let glass = self.panels.as_ref().map_or(0.0, |g| g.thickness_mm);
        0.5 * mullion + 2.0 * self.gasket_mm() + glass + 0.5 * press_thickness_mm
    }

    /// Parses a project's TOML text, with the built-in system it names; unknown keys and wrong
    /// types are errors that name the key. A UTF-8 byte order mark before the text is skipped.
    /// A web file's path is taken relative to the working folder (see
    /// [`crate::scenario::parse_template`] for a project file's own folder).
    pub fn from_toml(text: &str) -> Result<Template, crate::FabricationError> {
        crate::system::resolve(text)
    }
}

pub(crate) use lamella_core::serde_exact::{exact, exact_opt};
