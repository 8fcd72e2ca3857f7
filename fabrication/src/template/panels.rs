//! `[panels]`: the glass a system glazes between its mullions, and what its order says.

use serde::Deserialize;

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
    /// What the glass order says of the plies, the interlayer (laminated panels) and the
    /// edges.
    #[serde(default = "heat_strengthened")]
    pub heat_treatment: String,
    #[serde(default)]
    pub interlayer: Option<String>,
    /// The interlayer's thickness (mm) of a laminated panel: with it, `thickness_mm` must be
    /// the plies and the interlayers between them (2 × 6 mm + 1.52 mm = 13.52 mm), so the
    /// glazing stack, the press strips' height and the screws are sized on the real glass.
    #[serde(default)]
    pub interlayer_mm: Option<f64>,
    #[serde(default = "arrissed")]
    pub edge_work: String,
    /// Corners sharper than [`CLIP_BELOW_DEG`] are cut off by a short edge this long (mm,
    /// default 10; 0 leaves them sharp and only flags them): a sharp corner of toughened or
    /// heat-strengthened glass chips and breaks from there.
    #[serde(default = "corner_clip")]
    pub corner_clip_mm: f64,
    /// Gaskets and setting blocks of the glazing, counted from the panels.
    #[serde(default)]
    pub glazing: Option<crate::fixings::Glazing>,
}

/// Glass corners sharper than this (degrees) are clipped (see [`Panels::corner_clip_mm`]).
pub const CLIP_BELOW_DEG: f64 = 25.0;

fn corner_clip() -> f64 {
    10.0
}

fn heat_strengthened() -> String {
    "heat-strengthened, EN 1863".into()
}

fn arrissed() -> String {
    "ground arrissed edges".into()
}
