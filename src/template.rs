//! Scenario templates (TOML): the web to generate, and the materials, sections, hardware,
//! stock, nesting and output options that fabrication needs.
//!
//! Every table rejects unknown keys (the message names the key and its line), and
//! [`Template::validate`] checks values and cross-references, naming the key path.

use std::collections::BTreeMap;

use serde::Deserialize;

use lamella_core::rotational::Profile;

/// A whole scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Template {
    pub scenario: ScenarioInfo,
    pub web: WebSpec,
    pub materials: BTreeMap<String, Material>,
    pub sections: BTreeMap<String, Section>,
    pub lamellas: Lamellas,
    pub hardware: Hardware,
    pub stock: Stock,
    #[serde(default)]
    pub nesting: Nesting,
    #[serde(default)]
    pub output: Output,
    /// Glass panels between geodesic mullions (facade only).
    #[serde(default)]
    pub panels: Option<Panels>,
    /// The node joint of segmented A beams (facade only; see `fabricate::joint`).
    #[serde(default)]
    pub joint: Option<JointSpec>,
}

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
}

/// The generators a template can use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WebKind {
    /// An exact rotational AAG web.
    Rotational,
}

/// How the web is made. A plain table (not an internally tagged enum) so that parse errors
/// keep the key and line they belong to.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WebSpec {
    pub kind: WebKind,
    /// Meridian profile, one sub-table: `[web.profile.funnel]`, `.catenoid` or `.hyperboloid`.
    pub profile: Profile,
    /// Angular step between a node and its A-neighbours (degrees).
    pub angle_step_deg: f64,
    /// First and last meridian angle (degrees, counter-clockwise from +x).
    pub angle_range_deg: [f64; 2],
    /// Lowest and highest level height (metres).
    pub z_range_m: [f64; 2],
    /// Height of the first level step; omitted = the smooth asymptotic slope.
    #[serde(default)]
    pub first_step_m: Option<f64>,
    #[serde(default)]
    pub crop: Option<CropSpec>,
    /// A design edit: the generated web is then optimized with it (handles, gliding planes).
    #[serde(default)]
    pub edit: Option<crate::edit::EditSpec>,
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
    pub min_xy_m: [f64; 2],
    pub size_m: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    pub point_m: [f64; 3],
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
}

/// A rectangular cross-section cut from a material.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    pub material: String,
    pub width_mm: f64,
    pub thickness_mm: f64,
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
    /// Spacer between the two levels at each node (section; its thickness is the gap).
    #[serde(default)]
    pub level_spacer_section: Option<String>,
    /// Regular spacer interval along a double lamella (mm; 0 = only at joints).
    #[serde(default)]
    pub spacer_interval_mm: f64,
    /// Split every lamella into segments at its nodes (steel beams).
    #[serde(default)]
    pub segment_at_nodes: bool,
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

/// Nesting options. Defaults: 6 mm between parts, 10 mm sheet margin, no kerf, 5 s.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Nesting {
    pub part_gap_mm: f64,
    pub sheet_margin_mm: f64,
    /// Kerf compensation (mm); 0 = nominal geometry, as cut files are by default.
    pub kerf_mm: f64,
    pub time_limit_s: f64,
}

impl Default for Nesting {
    fn default() -> Self {
        Nesting {
            part_gap_mm: 6.0,
            sheet_margin_mm: 10.0,
            kerf_mm: 0.0,
            time_limit_s: 5.0,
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

/// Cold-bent glass panels between neighbouring geodesic mullions.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Panels {
    pub material: String,
    pub thickness_mm: f64,
    /// Thickness of one ply of a laminated panel (mm; omitted = monolithic). Cold bending is
    /// permanent and the interlayer creeps under it, so the plies are taken to bend about
    /// their own mid-planes without shear coupling: the bending stress uses the ply's
    /// half-thickness, not the panel's.
    #[serde(default)]
    pub ply_thickness_mm: Option<f64>,
    /// Largest bending stress allowed by cold bending (MPa): sets the smallest radius.
    pub max_bending_stress_mpa: f64,
    /// Clearance from the panel edge to the mullion axis (mm).
    pub edge_clearance_mm: f64,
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
        let seat = self.joint.as_ref().map_or(0.0, |j| j.seat_thickness_mm);
        let base = 0.5 * depth + seat;
        Some([base, base + g])
    }

    /// Parses TOML text; unknown keys and wrong types are errors that name the key.
    pub fn from_toml(text: &str) -> Result<Template, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }

    /// Checks values and cross-references; the first problem found, with its key path.
    pub fn validate(&self) -> Result<(), TemplateIssue> {
        let issue = |key: &str, message: String| TemplateIssue {
            key: key.to_string(),
            message,
        };
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(issue(key, format!("{v} must be a positive number")))
            }
        };
        let non_negative = |key: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(issue(key, format!("{v} must be zero or positive")))
            }
        };
        if self.scenario.id_prefix.is_empty()
            || !self
                .scenario
                .id_prefix
                .chars()
                .all(|c| c.is_ascii_uppercase())
        {
            return Err(issue(
                "scenario.id_prefix",
                "must be one or more capital letters A-Z".into(),
            ));
        }
        for (name, m) in &self.materials {
            positive(&format!("materials.{name}.density_kg_m3"), m.density_kg_m3)?;
            if let Some(e) = m.youngs_modulus_gpa {
                positive(&format!("materials.{name}.youngs_modulus_gpa"), e)?;
            }
        }
        let material = |key: &str, name: &str| known(key, name, "material", &self.materials);
        for (name, s) in &self.sections {
            material(&format!("sections.{name}.material"), &s.material)?;
            positive(&format!("sections.{name}.width_mm"), s.width_mm)?;
            positive(&format!("sections.{name}.thickness_mm"), s.thickness_mm)?;
        }
        let section = |key: &str, name: &str| known(key, name, "section", &self.sections);
        let a = &self.lamellas.a;
        section("lamellas.a.section", &a.section)?;
        non_negative("lamellas.a.twin_gap_mm", a.twin_gap_mm)?;
        non_negative("lamellas.a.block_length_mm", a.block_length_mm)?;
        non_negative("lamellas.a.spacer_interval_mm", a.spacer_interval_mm)?;
        if a.double {
            positive("lamellas.a.twin_gap_mm", a.twin_gap_mm)?;
        }
        if let Some(b) = &a.block_section {
            section("lamellas.a.block_section", b)?;
            positive("lamellas.a.block_length_mm", a.block_length_mm)?;
        }
        if let Some(s) = &a.level_spacer_section {
            section("lamellas.a.level_spacer_section", s)?;
        }
        section("lamellas.g.section", &self.lamellas.g.section)?;
        if let Some(s) = &self.lamellas.g.press_strip_section {
            section("lamellas.g.press_strip_section", s)?;
        }
        let h = &self.hardware;
        positive("hardware.node_bolt.length_mm", h.node_bolt.length_mm)?;
        if let Some(b) = &h.mid_bolt {
            positive("hardware.mid_bolt.length_mm", b.length_mm)?;
        }
        if self.lamellas.g.shifted && h.mid_bolt.is_none() {
            return Err(issue(
                "hardware.mid_bolt",
                "shifted G lamellas connect off the nodes and need a mid_bolt".into(),
            ));
        }
        positive("hardware.hole_diameter_mm", h.hole_diameter_mm)?;
        non_negative("hardware.spare_percent", h.spare_percent)?;
        if self.stock.boards.is_empty() {
            return Err(issue("stock.boards", "at least one board is needed".into()));
        }
        for (k, b) in self.stock.boards.iter().enumerate() {
            let key = |f: &str| format!("stock.boards[{k}].{f}");
            material(&key("material"), &b.material)?;
            positive(&key("thickness_mm"), b.thickness_mm)?;
            positive(&key("width_mm"), b.width_mm)?;
            positive(&key("length_mm"), b.length_mm)?;
        }
        non_negative("stock.splice_length_mm", self.stock.splice_length_mm)?;
        let n = &self.nesting;
        non_negative("nesting.part_gap_mm", n.part_gap_mm)?;
        non_negative("nesting.sheet_margin_mm", n.sheet_margin_mm)?;
        non_negative("nesting.kerf_mm", n.kerf_mm)?;
        positive("nesting.time_limit_s", n.time_limit_s)?;
        let o = &self.output;
        positive("output.label_height_mm", o.label_height_mm)?;
        positive("output.boundary_tolerance_mm", o.boundary_tolerance_mm)?;
        positive("output.mesh_tolerance_mm", o.mesh_tolerance_mm)?;
        if let Some(p) = &self.panels {
            material("panels.material", &p.material)?;
            positive("panels.thickness_mm", p.thickness_mm)?;
            positive("panels.max_bending_stress_mpa", p.max_bending_stress_mpa)?;
            if let Some(ply) = p.ply_thickness_mm {
                positive("panels.ply_thickness_mm", ply)?;
                if ply > p.thickness_mm {
                    return Err(issue(
                        "panels.ply_thickness_mm",
                        format!("{ply} is thicker than the panel ({} mm)", p.thickness_mm),
                    ));
                }
            }
            non_negative("panels.edge_clearance_mm", p.edge_clearance_mm)?;
        }
        if self.lamellas.g.on_outer_face && a.levels != [Level::Centred; 2] {
            return Err(issue(
                "lamellas.g.on_outer_face",
                "needs the A families in one centred level (lamellas.a.levels)".into(),
            ));
        }
        if a.segment_at_nodes && self.joint.is_none() {
            return Err(issue(
                "joint",
                "beams segmented at the nodes need a [joint] table (how they are joined)".into(),
            ));
        }
        if let Some(j) = &self.joint {
            if j.bolt.thread != h.node_bolt.thread {
                return Err(issue(
                    "joint.bolt.thread",
                    format!(
                        "{} differs from the node bolt's {}: the schedule has one nut and \
                         washer for both",
                        j.bolt.thread, h.node_bolt.thread
                    ),
                ));
            }
            material("joint.material", &j.material)?;
            for (k, v) in [
                ("web_thickness_mm", j.web_thickness_mm),
                ("ear_thickness_mm", j.ear_thickness_mm),
                ("ear_length_mm", j.ear_length_mm),
                ("ear_width_mm", j.ear_width_mm),
                ("web_reach_mm", j.web_reach_mm),
                ("hole_offset_mm", j.hole_offset_mm),
                ("bolt.length_mm", j.bolt.length_mm),
            ] {
                positive(&format!("joint.{k}"), v)?;
            }
            non_negative("joint.clearance_mm", j.clearance_mm)?;
            non_negative("joint.seat_thickness_mm", j.seat_thickness_mm)?;
            if !self.lamellas.a.segment_at_nodes || !self.lamellas.a.double {
                return Err(issue(
                    "joint",
                    "joins double A beams segmented at the nodes (lamellas.a.double and \
                     segment_at_nodes)"
                        .into(),
                ));
            }
        }
        let WebSpec {
            angle_step_deg,
            crop,
            ..
        } = &self.web;
        positive("web.angle_step_deg", *angle_step_deg)?;
        if let Some(sq) = crop.as_ref().and_then(|c| c.square.as_ref()) {
            positive("web.crop.square.size_m", sq.size_m)?;
        }
        for (k, p) in crop.iter().flat_map(|c| c.planes.iter()).enumerate() {
            let len = p.normal.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(len.is_finite() && len > 0.0) || p.point_m.iter().any(|x| !x.is_finite()) {
                return Err(issue(
                    &format!("web.crop.planes[{k}]"),
                    "needs a finite point and a non-zero normal".into(),
                ));
            }
        }
        Ok(())
    }
}

/// `Ok` if `name` is a key of `defined`, else an issue at `key` listing what is defined.
fn known<T>(
    key: &str,
    name: &str,
    what: &str,
    defined: &BTreeMap<String, T>,
) -> Result<(), TemplateIssue> {
    if defined.contains_key(name) {
        return Ok(());
    }
    Err(TemplateIssue {
        key: key.to_string(),
        message: format!(
            "unknown {what} `{name}` (defined: {})",
            defined.keys().cloned().collect::<Vec<_>>().join(", ")
        ),
    })
}
