//! Screws and glue of the blocks and splice plates. A block fills the gap between twin slats:
//! glued on both faces, screwed through one slat and the block into the far slat. A splice
//! plate laps the butt joint of one slat on one face: glued on that face, screwed through the
//! plate into the slat. A schedule that lists the blocks without their screws leaves the shop
//! to guess; these lines are counted from the parts, not estimated.

use serde::Deserialize;

use crate::FabricationError;
use crate::hardware::{HardwareLine, spare};
use crate::parts::{Part, PartKind};

mod profile;
pub use profile::*;

/// `[hardware.fixings]`: the screw and glue of the blocks and splice plates.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fixings {
    /// The block screw's designation (`Wood screw DIN 7997 - 4 x 20 - A2`).
    pub screw: String,
    /// Its length (mm): through one slat and the block, into the far slat with cover left.
    pub screw_length_mm: f64,
    /// The splice plate's screw and its length (mm): through the plate into the slat it laps,
    /// with cover left at the slat's far face.
    pub splice_screw: String,
    pub splice_screw_length_mm: f64,
    /// Screws per block and per splice plate.
    pub screws_per_block: u32,
    pub screws_per_splice_plate: u32,
    /// The adhesive's designation and how much of it a glued face takes (g/m²).
    pub glue: String,
    pub glue_g_per_m2: f64,
}

/// The hardware item of the seal along the joints across the panel ends (metres).
pub const WEATHER_SEAL: &str = "weather seal (m)";

/// `[panels.glazing]`: what seats the glass between mullion and press strip.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Glazing {
    /// The gasket's designation; it runs along both mullion edges of a panel on both faces
    /// (the glass is clamped on its two mullions only).
    pub gasket: String,
    /// The seal of the joints across the panel ends, between the mullions, where nothing
    /// carries the glass (a wet silicone seal on a backer rod, say); counted in metres of
    /// joint, each shared joint once. Without it the package says those joints are open.
    #[serde(default)]
    pub weather_seal: Option<String>,
    /// The setting block's designation and how many carry each panel.
    pub setting_block: String,
    pub setting_blocks_per_panel: u32,
    /// The gasket's compressed thickness (mm, default 0): the glass sits this far off the
    /// mullion's outer face, and the press strip this far off the glass.
    #[serde(default)]
    pub gasket_thickness_mm: f64,
    /// The screws that clamp the press strips: through the press strip and the gap between
    /// the glass edges into the mullion's screw port.
    #[serde(default)]
    pub press_strip_screw: Option<PressScrew>,
    /// The glass carriers on the mullions the setting blocks stand on.
    #[serde(default)]
    pub carriers: Option<crate::panels::seats::CarrierSpec>,
}

/// `[panels.glazing.press_strip_screw]`: a press strip's screws.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressScrew {
    /// The screw's designation (standard, thread, length, material).
    pub designation: String,
    /// Thread diameter and length (mm).
    pub diameter_mm: f64,
    pub length_mm: f64,
    /// Largest distance between screws along a press strip (mm); the end screws sit
    /// [`PRESS_SCREW_END_MM`] from the strip's ends.
    pub spacing_mm: f64,
    /// The press strip's hole (mm, default the medium clearance of ISO 273 for the
    /// diameter, d + 0.6 mm for M6).
    #[serde(default)]
    pub hole_diameter_mm: Option<f64>,
    /// The tap drill of the thread in the mullion (mm, default the thread's diameter less
    /// its coarse pitch, 5.0 for M6).
    #[serde(default)]
    pub tap_drill_mm: Option<f64>,
}

/// Distance of a press strip's end screws from its ends (mm).
pub const PRESS_SCREW_END_MM: f64 = 50.0;
/// Thread a press strip screw keeps in the mullion's screw port, as a multiple of its
/// diameter.
pub const PRESS_SCREW_ENGAGEMENT: f64 = 1.5;

impl PressScrew {
    /// The clearance hole in the press strip (mm).
    pub fn hole_mm(&self) -> f64 {
        self.hole_diameter_mm.unwrap_or(self.diameter_mm + 0.6)
    }

    /// The tap drill (mm) of the thread the screw takes in the mullion.
    pub fn tap_drill_mm(&self) -> Result<f64, FabricationError> {
        if let Some(d) = self.tap_drill_mm {
            return Ok(d);
        }
        // ISO 261 coarse pitches.
        const COARSE: [(f64, f64); 7] = [
            (3.0, 0.5),
            (4.0, 0.7),
            (5.0, 0.8),
            (6.0, 1.0),
            (8.0, 1.25),
            (10.0, 1.5),
            (12.0, 1.75),
        ];
        COARSE
            .iter()
            .find(|(d, _)| (d - self.diameter_mm).abs() < 1e-9)
            .map(|(d, p)| d - p)
            .ok_or_else(|| {
                FabricationError::key(
                    "panels.glazing.press_strip_screw.tap_drill_mm",
                    format!(
                        "state the tap drill for a {} mm thread (M3-M12 are known)",
                        self.diameter_mm
                    ),
                )
            })
    }

    /// `Ok` when the screw passes the press strip (`press_mm`) and the glazing under it
    /// (`stack_mm`: gaskets and glass) and keeps [`PRESS_SCREW_ENGAGEMENT`] diameters of thread
    /// in the mullion.
    pub fn check_length(&self, press_mm: f64, stack_mm: f64) -> Result<(), FabricationError> {
        let need = press_mm + stack_mm + PRESS_SCREW_ENGAGEMENT * self.diameter_mm;
        if self.length_mm >= need {
            return Ok(());
        }
        Err(FabricationError::key(
            "panels.glazing.press_strip_screw.length_mm",
            format!(
                "{} mm: through the {press_mm} mm press strip and {stack_mm} mm of gaskets and \
                 glass it must keep {PRESS_SCREW_ENGAGEMENT} x its diameter in the mullion: at \
                 least {need} mm",
                self.length_mm
            ),
        ))
    }

    /// Places along a press strip `len_mm` long (mm from its start): evenly, at most
    /// `spacing_mm` apart, the end ones [`PRESS_SCREW_END_MM`] in, and none nearer than
    /// `keep_mm` to a node bolt at `nodes_mm` (moved off it, away from the node).
    pub fn places(&self, len_mm: f64, nodes_mm: &[f64], keep_mm: f64) -> Vec<f64> {
        let (a, b) = (PRESS_SCREW_END_MM, len_mm - PRESS_SCREW_END_MM);
        if !(b > a) || !(self.spacing_mm > 0.0) {
            return vec![0.5 * len_mm];
        }
        // A screw moved off a node lengthens one gap by up to `keep_mm`: plan them that much
        // closer so no gap passes the spacing.
        let plan = (self.spacing_mm - keep_mm).max(0.5 * self.spacing_mm);
        let gaps = ((b - a) / plan).ceil().max(1.0) as usize;
        (0..=gaps)
            .map(|k| {
                let mut x = a + (b - a) * k as f64 / gaps as f64;
                for &n in nodes_mm {
                    if (x - n).abs() < keep_mm {
                        let away = if x >= n { 1.0 } else { -1.0 };
                        let moved = n + away * keep_mm;
                        // Stay on the strip: the other side of the node if need be.
                        x = if moved > a && moved < b {
                            moved
                        } else {
                            n - away * keep_mm
                        };
                    }
                }
                x
            })
            .collect()
    }
}

impl Glazing {
    /// The gasket (metres, rounded up to whole metres: both faces of both mullion edges of
    /// every panel), weather seal (metres of the joints across the panel ends, each once) and
    /// setting block lines; none without glass. Lengths are the developed panels' edges
    /// between the node axes (`panels`).
    pub fn lines(
        &self,
        parts: &[Part],
        panels: &[crate::panels::PanelInfo],
        spare_percent: f64,
    ) -> Result<Vec<HardwareLine>, FabricationError> {
        let glass: Vec<&Part> = parts
            .iter()
            .filter(|p| p.kind == PartKind::GlassPanel)
            .collect();
        if glass.is_empty() {
            return Ok(Vec::new());
        }
        let edge_mm: f64 = panels
            .iter()
            .map(|p| p.side_lengths_mm().iter().sum::<f64>())
            .sum();
        // The joints across the ends: a joint between two panels is one seal.
        let mut joints: std::collections::BTreeMap<(String, String), f64> = Default::default();
        for p in panels {
            for (ends, l) in p.end_edges().into_iter().zip(p.end_lengths_mm()) {
                let key = if ends.0 <= ends.1 {
                    ends
                } else {
                    (ends.1, ends.0)
                };
                joints.insert(key, l);
            }
        }
        let seal_m = (joints.values().sum::<f64>() * 1e-3).ceil();
        let overflow = |what: &str| FabricationError::CountOverflow { what: what.into() };
        let metres = (2.0 * edge_mm * 1e-3).ceil();
        if !(metres < f64::from(u32::MAX)) {
            return Err(overflow("gasket"));
        }
        let metres = metres as u32;
        let panes = glass
            .iter()
            .try_fold(0u32, |n, p| n.checked_add(p.quantity))
            .ok_or_else(|| overflow("panel"))?;
        let blocks = panes
            .checked_mul(self.setting_blocks_per_panel)
            .ok_or_else(|| overflow("setting block"))?;
        let line = |item: &str,
                    designation: String,
                    count: u32|
         -> Result<HardwareLine, FabricationError> {
            Ok(HardwareLine {
                item: item.into(),
                designation,
                count,
                spare: spare(count, spare_percent)?,
                length_mm: None,
                grip_mm: None,
                shear: None,
            })
        };
        let mut out = vec![
            line(
                "glazing gasket (m)",
                format!(
                    "{}, both faces of both mullion edges of every panel",
                    self.gasket
                ),
                metres,
            )?,
            line("setting block", self.setting_block.clone(), blocks)?,
        ];
        if let Some(seal) = &self.weather_seal {
            if !(seal_m < f64::from(u32::MAX)) {
                return Err(overflow("weather seal"));
            }
            out.push(line(
                WEATHER_SEAL,
                format!("{seal}, the joints across the panel ends between the mullions"),
                seal_m as u32,
            )?);
        }
        if let Some(screw) = &self.press_strip_screw {
            let count = parts
                .iter()
                .filter(|p| p.kind == PartKind::PressStrip)
                .map(|p| {
                    let n = p.holes.iter().filter(|h| h.feature == PRESS_SCREW).count();
                    u32::try_from(n).ok()?.checked_mul(p.quantity)
                })
                .try_fold(0u32, |acc, n| acc.checked_add(n?))
                .ok_or_else(|| overflow("press strip screw"))?;
            let mut l = line("press strip screw", screw.designation.clone(), count)?;
            l.length_mm = Some(screw.length_mm);
            out.push(l);
        }
        Ok(out)
    }
}

/// The feature name of a press strip's screw holes.
pub const PRESS_SCREW: &str = "press strip screw";
/// The feature name of the tapped holes in a mullion that take the press strip's screws.
pub const PRESS_SCREW_TAPPED: &str = "press strip screw thread";

/// Cover (mm) a screw leaves at the far slat's outer face.
pub const SCREW_COVER_MM: f64 = 2.0;

impl Fixings {
    /// `Ok` when the block screw reaches into the far slat of a twin pair (`slat_mm` thick
    /// each, `gap_mm` apart) and stops [`SCREW_COVER_MM`] short of its outer face.
    pub fn check_screw(&self, slat_mm: f64, gap_mm: f64) -> Result<(), FabricationError> {
        let (least, most) = (slat_mm + gap_mm, 2.0 * slat_mm + gap_mm - SCREW_COVER_MM);
        let l = self.screw_length_mm;
        if l > least && l <= most {
            return Ok(());
        }
        Err(FabricationError::key(
            "hardware.fixings.screw_length_mm",
            format!(
                "{l} mm: a screw through a {slat_mm} mm slat and the {gap_mm} mm block must be \
                 longer than {least} mm to reach the far slat and at most {most} mm to stay \
                 {SCREW_COVER_MM} mm inside it"
            ),
        ))
    }

    /// `Ok` when the splice screw bites into the slat (`slat_mm`) through the plate
    /// (`plate_mm`) by at least half the slat and stops [`SCREW_COVER_MM`] short of its far
    /// face.
    pub fn check_splice_screw(&self, plate_mm: f64, slat_mm: f64) -> Result<(), FabricationError> {
        let (least, most) = (
            plate_mm + 0.5 * slat_mm,
            plate_mm + slat_mm - SCREW_COVER_MM,
        );
        let l = self.splice_screw_length_mm;
        if l >= least && l <= most {
            return Ok(());
        }
        Err(FabricationError::key(
            "hardware.fixings.splice_screw_length_mm",
            format!(
                "{l} mm: a screw through a {plate_mm} mm splice plate into a {slat_mm} mm slat \
                 must be {least}–{most} mm long (half the slat's thickness of bite, \
                 {SCREW_COVER_MM} mm of cover at its far face)"
            ),
        ))
    }

    /// The schedule lines for the blocks and splice plates among `parts` (quantities
    /// included): screws of each, and the glue for both faces of every block and the lapping
    /// face of every splice plate, in grams rounded up. Kinds with no parts are left out.
    pub fn lines(
        &self,
        parts: &[Part],
        spare_percent: f64,
    ) -> Result<Vec<HardwareLine>, FabricationError> {
        let overflow = |what: &str| FabricationError::CountOverflow { what: what.into() };
        let count = |kind: PartKind| -> Result<u32, FabricationError> {
            parts
                .iter()
                .filter(|p| p.kind == kind)
                .try_fold(0u32, |n, p| {
                    n.checked_add(p.quantity).ok_or_else(|| overflow("filler"))
                })
        };
        let (blocks, plates) = (count(PartKind::Block)?, count(PartKind::SplicePlate)?);
        let faces = |p: &Part| match p.kind {
            PartKind::Block => 2.0,
            PartKind::SplicePlate => 1.0,
            _ => 0.0,
        };
        let face_m2: f64 = parts
            .iter()
            .map(|p| faces(p) * p.area_mm2() * 1e-6 * f64::from(p.quantity))
            .sum();
        let mut out = Vec::new();
        for (item, fillers, per, screw, length) in [
            (
                "block screw",
                blocks,
                self.screws_per_block,
                &self.screw,
                self.screw_length_mm,
            ),
            (
                "splice screw",
                plates,
                self.screws_per_splice_plate,
                &self.splice_screw,
                self.splice_screw_length_mm,
            ),
        ] {
            let n = fillers.checked_mul(per).ok_or_else(|| overflow(item))?;
            if n == 0 {
                continue;
            }
            out.push(HardwareLine {
                item: item.into(),
                designation: screw.clone(),
                count: n,
                spare: spare(n, spare_percent)?,
                length_mm: Some(length),
                grip_mm: None,
                shear: None,
            });
        }
        if face_m2 > 0.0 {
            let grams = (face_m2 * self.glue_g_per_m2).ceil();
            if !(grams < f64::from(u32::MAX)) {
                return Err(overflow("glue"));
            }
            let g = grams as u32;
            out.push(HardwareLine {
                item: "glue (g)".into(),
                designation: format!(
                    "{}, {} g/m² on both faces of every block and one of every splice plate",
                    self.glue, self.glue_g_per_m2
                ),
                count: g,
                spare: spare(g, spare_percent)?,
                length_mm: None,
                grip_mm: None,
                shear: None,
            });
        }
        Ok(out)
    }
}
