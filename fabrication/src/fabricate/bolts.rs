//! The bolt lines of the hardware schedule: each kind of bolt with its count, its grip and,
//! for the facade's steel joints, where its shear planes fall.

use super::JointReport;
use crate::FabricationError;
use crate::hardware::{BoltUse, HardwareLine, hardware_lines, nut_and_washer};
use crate::template::Template;

/// How many bolts of each kind the structure takes.
pub(super) struct Counts {
    pub node: u32,
    pub mid: u32,
    pub joint: u32,
    pub spacer: u32,
}

/// What each kind of bolt clamps (mm, washers excluded).
pub(super) struct Grips {
    pub node: f64,
    pub mid: f64,
    pub joint: f64,
    pub spacer: f64,
}

/// The hardware lines of the bolts, their nuts and washers. A spacer bolt's shear planes are
/// the spacer's faces against the two strips of a segmented beam; the node and joint bolts'
/// come from the node joint.
pub(super) fn bolt_lines(
    t: &Template,
    joint: Option<&JointReport>,
    n: &Counts,
    g: &Grips,
) -> Result<Vec<HardwareLine>, FabricationError> {
    let no_planes: [Vec<f64>; 2] = Default::default();
    let planes = joint.map_or(&no_planes, |jr| &jr.shear_planes_mm);
    let a = &t.lamellas.a;
    let strip = t.sections.get(&a.section).map_or(0.0, |s| s.thickness_mm);
    let spacer_planes = match &t.hardware.spacer_bolt {
        Some(b) if a.segment_at_nodes => {
            let washer = nut_and_washer(b.diameter_mm()).map_or(0.0, |f| f.washer_thickness_mm);
            vec![washer + strip, washer + strip + a.twin_gap_mm]
        }
        _ => Vec::new(),
    };
    let mut uses = vec![BoltUse {
        item: "node bolt",
        bolt: &t.hardware.node_bolt,
        count: n.node,
        grip_mm: g.node,
        shear_planes_mm: &planes[0],
    }];
    if let Some(b) = &t.hardware.mid_bolt {
        uses.push(BoltUse {
            item: "mid-grid bolt",
            bolt: b,
            count: n.mid,
            grip_mm: g.mid,
            shear_planes_mm: &[],
        });
    }
    if let Some(j) = &t.joint {
        uses.push(BoltUse {
            item: "joint bolt",
            bolt: &j.bolt,
            count: n.joint,
            grip_mm: g.joint,
            shear_planes_mm: &planes[1],
        });
    }
    if let Some(b) = &t.hardware.spacer_bolt {
        uses.push(BoltUse {
            item: "spacer bolt",
            bolt: b,
            count: n.spacer,
            grip_mm: g.spacer,
            shear_planes_mm: &spacer_planes,
        });
    }
    hardware_lines(&t.hardware, &uses)
}
