//! Screws and glue for the fillers between twin slats: every block and every splice plate of
//! a double lamella is glued on both faces and screwed through one slat into the filler and
//! on into the far slat. A schedule that lists the blocks without their screws leaves the shop
//! to guess; these lines are counted from the parts, not estimated.

use serde::Deserialize;

use crate::FabricationError;
use crate::hardware::{HardwareLine, spare};
use crate::parts::{Part, PartKind};

/// `[hardware.fixings]`: the screw and glue of the blocks and splice plates.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fixings {
    /// The screw's designation (`Wood screw DIN 7997 - 4 x 20 - A2`).
    pub screw: String,
    /// Its length (mm): through one slat and the filler, into the far slat with cover left.
    pub screw_length_mm: f64,
    /// Screws per block and per splice plate.
    pub screws_per_block: u32,
    pub screws_per_splice_plate: u32,
    /// The adhesive's designation and how much of it a glued face takes (g/m²).
    pub glue: String,
    pub glue_g_per_m2: f64,
}

/// Cover (mm) a screw leaves at the far slat's outer face.
pub const SCREW_COVER_MM: f64 = 2.0;

impl Fixings {
    /// `Ok` when the screw reaches into the far slat of a twin pair (`slat_mm` thick each,
    /// `gap_mm` apart) and stops [`SCREW_COVER_MM`] short of its outer face.
    pub fn check_screw(&self, slat_mm: f64, gap_mm: f64) -> Result<(), FabricationError> {
        let (least, most) = (slat_mm + gap_mm, 2.0 * slat_mm + gap_mm - SCREW_COVER_MM);
        let l = self.screw_length_mm;
        if l > least && l <= most {
            return Ok(());
        }
        Err(FabricationError::key(
            "hardware.fixings.screw_length_mm",
            format!(
                "{l} mm: a screw through a {slat_mm} mm slat and the {gap_mm} mm filler must be \
                 longer than {least} mm to reach the far slat and at most {most} mm to stay \
                 {SCREW_COVER_MM} mm inside it"
            ),
        ))
    }

    /// The schedule lines for the blocks and splice plates among `parts` (quantities
    /// included): screws of each, and the glue for both faces of every filler, in grams
    /// rounded up. Kinds with no parts are left out.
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
        let face_m2: f64 = parts
            .iter()
            .filter(|p| matches!(p.kind, PartKind::Block | PartKind::SplicePlate))
            .map(|p| 2.0 * p.area_mm2() * 1e-6 * f64::from(p.quantity))
            .sum();
        let mut out = Vec::new();
        for (item, fillers, per) in [
            ("block screw", blocks, self.screws_per_block),
            ("splice screw", plates, self.screws_per_splice_plate),
        ] {
            let n = fillers.checked_mul(per).ok_or_else(|| overflow(item))?;
            if n == 0 {
                continue;
            }
            out.push(HardwareLine {
                item: item.into(),
                designation: self.screw.clone(),
                count: n,
                spare: spare(n, spare_percent)?,
                length_mm: Some(self.screw_length_mm),
                grip_mm: None,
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
                    "{}, {} g/m² on both faces of every filler",
                    self.glue, self.glue_g_per_m2
                ),
                count: g,
                spare: spare(g, spare_percent)?,
                length_mm: None,
                grip_mm: None,
            });
        }
        Ok(out)
    }
}
