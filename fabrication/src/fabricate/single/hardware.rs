//! Hardware of the single-lamella system: a stud with one washer and a nut on every saddle,
//! two cross bolts through its flanges and the slat, a bolt through two G slats crossing off
//! every A slat; each checked for its grip.

use crate::FabricationError;
use crate::hardware::{HardwareLine, check_bolt_length, spare};
use crate::template::{SaddleSpec, Section, Template};

use super::SingleReport;

/// Washers on a stud: one under its nut (the stud is welded to the cap).
const STUD_WASHERS: u32 = 1;

/// The hardware lines, after checking that every stud and bolt is long enough for its grip.
pub(super) fn lines(
    t: &Template,
    sd: &SaddleSpec,
    r: &SingleReport,
    g_families: usize,
    g: &Section,
    a: &Section,
) -> Result<Vec<HardwareLine>, FabricationError> {
    let hw = &t.hardware;
    let w = hw.washers_per_bolt;
    let saddles = r.saddles.len() as u32;
    let gg = r.gg_bolts.len() as u32;
    // The stud takes every G level above the cap (a spacer fills an empty lower one).
    let stud_grip = g_families as f64 * g.thickness_mm;
    let cross_grip = a.thickness_mm + 2.0 * (sd.clearance_mm + sd.plate_thickness_mm);
    let gg_grip = 2.0 * g.thickness_mm;
    if saddles > 0 {
        check_bolt_length("saddle.stud.length_mm", &sd.stud, stud_grip, STUD_WASHERS)?;
        check_bolt_length("saddle.cross_bolt.length_mm", &sd.cross_bolt, cross_grip, w)?;
    }
    if gg > 0 {
        check_bolt_length("hardware.node_bolt.length_mm", &hw.node_bolt, gg_grip, w)?;
    }
    let overflow = || FabricationError::CountOverflow {
        what: "hardware".into(),
    };
    let cross = saddles.checked_mul(2).ok_or_else(overflow)?;
    let bolts = cross.checked_add(gg).ok_or_else(overflow)?;
    let nuts = bolts.checked_add(saddles).ok_or_else(overflow)?;
    let washers = bolts
        .checked_mul(w)
        .and_then(|n| n.checked_add(saddles * STUD_WASHERS))
        .ok_or_else(overflow)?;
    let mut out = Vec::new();
    let sized = |b: &crate::template::Bolt, grip: f64| (Some(b.length_mm), Some(grip));
    for (item, designation, n, (length_mm, grip_mm)) in [
        (
            "saddle stud",
            sd.stud_designation(),
            saddles,
            sized(&sd.stud, stud_grip),
        ),
        (
            "cross bolt",
            sd.cross_bolt.designation(),
            cross,
            sized(&sd.cross_bolt, cross_grip),
        ),
        (
            "node bolt",
            hw.node_bolt.designation(),
            gg,
            sized(&hw.node_bolt, gg_grip),
        ),
        ("nut", format!("Hexagon nut {}", hw.nut), nuts, (None, None)),
        (
            "washer",
            format!("Plain washer {}", hw.washer),
            washers,
            (None, None),
        ),
    ] {
        if n > 0 {
            out.push(HardwareLine {
                item: item.into(),
                designation,
                count: n,
                spare: spare(n, hw.spare_percent)?,
                length_mm,
                grip_mm,
                shear: None,
            });
        }
    }
    Ok(out)
}
