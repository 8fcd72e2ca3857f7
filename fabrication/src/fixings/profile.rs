//! What a hollow G profile (the facade's mullions) takes besides its bolts: the spigots at
//! its butt joints and the crush sleeves its node bolts clamp.

use serde::Deserialize;

use super::PRESS_SCREW_TAPPED;
use crate::FabricationError;
use crate::hardware::{HardwareLine, spare};
use crate::parts::{Part, PartKind};

/// `[lamellas.g.splice]`: the butt joints of a hollow G profile cut from bars (the facade's
/// mullions), each joined by a spigot in the profile's chamber.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileSplice {
    /// The spigot's designation (what it is, how it is fixed): one at every butt.
    pub spigot: String,
    /// Its length (mm), half in either piece: the press strip screws into the profile's
    /// wall stay out of it (half its length and 10 mm from the butt), so they neither hit
    /// it nor pin the piece meant to slide on it.
    pub spigot_length_mm: f64,
    /// The rivets fixing the spigot in one piece (drilled on assembly), and how many.
    pub rivet: String,
    pub rivets: u32,
    /// The open joint (mm) between the two pieces' ends, for the profile's movement; the
    /// press strips over the profile butt at the same places with the same joint, so the
    /// whole stack can move there.
    pub gap_mm: f64,
    /// Where a butt falls in its node span: the fraction of the span after the node before
    /// it (0.5: midway, where a mullion continuous over its nodes bends most; about 0.2:
    /// near where its bending changes sign).
    pub at_fraction: f64,
}

impl ProfileSplice {
    /// How far (mm) a press strip screw keeps from a butt's middle: out of the spigot.
    pub fn screw_keep_mm(&self) -> f64 {
        0.5 * self.spigot_length_mm + 10.0
    }
}

/// `[lamellas.g.crush_sleeve]`: the tube a bolt through a hollow G profile passes in.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrushSleeve {
    /// The tube's designation (material, diameter, wall).
    pub designation: String,
    /// Its outer and inner diameters (mm).
    pub outer_diameter_mm: f64,
    pub inner_diameter_mm: f64,
    /// The hollow profile's wall thickness (mm). The sleeve goes in through a bore in the
    /// outer wall (its outer diameter + `SLEEVE_BORE_PLAY_MM`) and stands on the inner wall.
    pub profile_wall_mm: f64,
    /// How far (mm) the sleeve stands proud of the outer face (default 1): the washer then
    /// bears on the sleeve alone, not on the outer wall's rim round the bore, and the bolt
    /// clamps the sleeve and the inner wall only. The sleeve is the profile's depth less one
    /// wall, plus this, long.
    #[serde(default = "default_proud_mm")]
    pub proud_mm: f64,
}

fn default_proud_mm() -> f64 {
    1.0
}

/// Diametral play (mm) of a crush sleeve in the bore of the profile's outer wall.
pub const SLEEVE_BORE_PLAY_MM: f64 = 0.5;

impl CrushSleeve {
    /// The sleeve's length (mm) in a profile `depth_mm` deep, after checking that it fits
    /// the profile (`width_mm` wide) and passes a bolt of diameter `bolt_mm`.
    pub fn length_mm(
        &self,
        depth_mm: f64,
        width_mm: f64,
        bolt_mm: f64,
    ) -> Result<f64, FabricationError> {
        let key = |k: &str| format!("lamellas.g.crush_sleeve.{k}");
        let length = depth_mm - self.profile_wall_mm + self.proud_mm;
        if !(0.0..=5.0).contains(&self.proud_mm) {
            return Err(FabricationError::key(
                key("proud_mm"),
                format!(
                    "{} mm is outside 0–5 mm (the washer must bear on the sleeve, the head \
                     stay under the press strip)",
                    self.proud_mm
                ),
            ));
        }
        if !(self.profile_wall_mm > 0.0 && depth_mm - 2.0 * self.profile_wall_mm > 0.0) {
            return Err(FabricationError::key(
                key("profile_wall_mm"),
                format!(
                    "{} mm walls leave no room in a {depth_mm} mm profile",
                    self.profile_wall_mm
                ),
            ));
        }
        if !(self.outer_diameter_mm <= width_mm - 2.0 * self.profile_wall_mm) {
            return Err(FabricationError::key(
                key("outer_diameter_mm"),
                format!(
                    "{} mm does not fit between the walls of a {width_mm} mm profile",
                    self.outer_diameter_mm
                ),
            ));
        }
        if !(self.inner_diameter_mm >= bolt_mm + 0.5
            && self.inner_diameter_mm < self.outer_diameter_mm)
        {
            return Err(FabricationError::key(
                key("inner_diameter_mm"),
                format!(
                    "{} mm must pass the M{bolt_mm} bolt (at least {} mm) and be less than the \
                     outer diameter",
                    self.inner_diameter_mm,
                    bolt_mm + 0.5
                ),
            ));
        }
        Ok(length)
    }
}

/// The crush sleeves of `parts`: one in a hollow G profile (section `g_sec`) at every bolt
/// through it (the mullions' holes), when the system has them.
pub fn crush_sleeves(
    t: &crate::template::Template,
    g_sec: &crate::template::Section,
    parts: &[Part],
) -> Result<Option<HardwareLine>, FabricationError> {
    let Some(sleeve) = &t.lamellas.g.crush_sleeve else {
        return Ok(None);
    };
    let length = sleeve.length_mm(
        g_sec.thickness_mm,
        g_sec.width_mm,
        t.hardware.node_bolt.diameter_mm(),
    )?;
    let count = parts
        .iter()
        .filter(|p| p.kind == PartKind::Mullion)
        .map(|p| {
            let n = p
                .holes
                .iter()
                .filter(|h| h.feature != PRESS_SCREW_TAPPED)
                .count();
            u32::try_from(n).ok()?.checked_mul(p.quantity)
        })
        .try_fold(0u32, |acc, n| acc.checked_add(n?))
        .ok_or_else(|| FabricationError::CountOverflow {
            what: "crush sleeve".into(),
        })?;
    let r = (length * 10.0).round() / 10.0;
    let bore = sleeve.outer_diameter_mm + SLEEVE_BORE_PLAY_MM;
    Ok(Some(HardwareLine {
        item: "mullion crush sleeve".into(),
        designation: format!(
            "{}, {r} mm long, through a Ø{bore} mm bore in the mullion's outer wall onto its \
             inner wall, {} mm proud of the outer face under the washer",
            sleeve.designation, sleeve.proud_mm
        ),
        count,
        spare: spare(count, t.hardware.spare_percent)?,
        // The length column is a bolt's; the sleeve's is in its designation.
        length_mm: None,
        grip_mm: None,
        shear: None,
    }))
}

/// The spigots of `parts`' G profile butts (`lamellas.g.splice`): one where a mullion piece
/// starts at a butt rather than at its line's start, and their rivets.
pub fn profile_splices(
    t: &crate::template::Template,
    parts: &[Part],
) -> Result<Vec<HardwareLine>, FabricationError> {
    let Some(splice) = &t.lamellas.g.splice else {
        return Ok(Vec::new());
    };
    let start = -crate::fabricate::G_OVERHANG_MM + 1e-6;
    let count = parts
        .iter()
        .filter(|p| p.kind == PartKind::Mullion)
        .filter(|p| p.span_s_mm.is_some_and(|s| s[0] > start))
        .try_fold(0u32, |acc, p| acc.checked_add(p.quantity))
        .ok_or_else(|| FabricationError::CountOverflow {
            what: "mullion spigot".into(),
        })?;
    if count == 0 {
        return Ok(Vec::new());
    }
    let rivets =
        count
            .checked_mul(splice.rivets)
            .ok_or_else(|| FabricationError::CountOverflow {
                what: "spigot rivet".into(),
            })?;
    Ok(vec![
        HardwareLine {
            item: "mullion spigot".into(),
            designation: format!(
                "{}, {} mm long, at a butt with a {} mm open joint",
                splice.spigot, splice.spigot_length_mm, splice.gap_mm
            ),
            count,
            spare: spare(count, t.hardware.spare_percent)?,
            length_mm: None,
            grip_mm: None,
            shear: None,
        },
        HardwareLine {
            item: "spigot rivet".into(),
            designation: format!(
                "{}, {} per spigot in its fixed piece, drilled on assembly",
                splice.rivet, splice.rivets
            ),
            count: rivets,
            spare: spare(rivets, t.hardware.spare_percent)?,
            length_mm: None,
            grip_mm: None,
            shear: None,
        },
    ])
}

/// What the shop does at hole `h` of part `p`, in words for the cut list: a hollow G
/// profile's node hole is drilled in its inner wall and bored wider in its outer wall for
/// the crush sleeve, its press strip screw holes are drilled in the outer wall only and
/// tapped; every other hole goes through the part.
pub fn hole_work(t: &crate::template::Template, p: &Part, h: &crate::parts::Hole) -> String {
    let fmt = |v: f64| {
        let r = (v * 10.0).round() / 10.0;
        format!("{r}")
    };
    let hollow = p.kind == PartKind::Mullion
        && t.sections
            .get(&t.lamellas.g.section)
            .is_some_and(|s| s.wall_mm.is_some());
    if !hollow {
        return format!("Ø{} through", fmt(h.diameter_mm));
    }
    if h.feature == PRESS_SCREW_TAPPED {
        let thread = t
            .panels
            .as_ref()
            .and_then(|g| g.glazing.as_ref())
            .and_then(|g| g.press_strip_screw.as_ref())
            .map_or(String::new(), |s| {
                format!(", tapped M{}", fmt(s.diameter_mm))
            });
        return format!("Ø{} outer wall only{thread}", fmt(h.diameter_mm));
    }
    match &t.lamellas.g.crush_sleeve {
        Some(s) => format!(
            "Ø{} inner wall, Ø{} outer wall (crush sleeve)",
            fmt(h.diameter_mm),
            fmt(s.outer_diameter_mm + SLEEVE_BORE_PLAY_MM)
        ),
        None => format!("Ø{} both walls", fmt(h.diameter_mm)),
    }
}
