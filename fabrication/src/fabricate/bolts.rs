//! The bolt lines of the hardware schedule: each kind of bolt with its count, its grip and,
//! for the facade's steel joints, where its shear planes fall.

use std::collections::BTreeMap;

use super::JointReport;
use super::stacks::Stack;
use crate::FabricationError;
use crate::hardware::{BoltUse, HardwareLine, hardware_lines, nut_and_washer};
use crate::template::{Bolt, Template};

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

/// The node and mid-grid bolts longer than the system's: their lengths by point ID, the
/// stacks they clamp, and which points are mid-grid connections.
pub(super) struct Longer<'a> {
    pub lengths: &'a BTreeMap<String, f64>,
    pub stacks: &'a BTreeMap<String, Stack>,
    pub mids: &'a std::collections::BTreeSet<String>,
}

/// The hardware lines of the bolts, their nuts and washers. A spacer bolt's shear planes are
/// the spacer's faces against the two strips of a segmented beam; the node and joint bolts'
/// come from the node joint, or from the two levels of double lamellas.
pub(super) fn bolt_lines(
    t: &Template,
    joint: Option<&JointReport>,
    n: &Counts,
    g: &Grips,
    longer: &Longer,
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
    // Two levels of double lamellas (the roof's): a node bolt's planes are the level spacer's
    // faces against the two A lamellas, a mid-grid bolt's the G slat's face against its A
    // lamella (its head on the G slat).
    let washer =
        nut_and_washer(t.hardware.node_bolt.diameter_mm()).map_or(0.0, |f| f.washer_thickness_mm);
    let thickness = |s: &Option<String>| {
        s.as_ref()
            .and_then(|s| t.sections.get(s))
            .map_or(0.0, |s| s.thickness_mm)
    };
    let width = t.sections.get(&a.section).map_or(0.0, |s| s.width_mm);
    let levels = joint.is_none() && a.double && !a.segment_at_nodes;
    let node_planes = match levels {
        true => vec![
            washer + width,
            washer + width + thickness(&a.level_spacer_section),
        ],
        false => planes[0].clone(),
    };
    let mid_planes = match (levels, &t.hardware.mid_bolt) {
        (true, Some(b)) => {
            let w = nut_and_washer(b.diameter_mm()).map_or(0.0, |f| f.washer_thickness_mm);
            vec![w + thickness(&Some(t.lamellas.g.section.clone()))]
        }
        _ => Vec::new(),
    };
    // The longer bolts where a stack needs them, by kind and length: how many, the longest
    // stack each length clamps.
    let mut long: BTreeMap<(bool, u64), (Bolt, u32, f64)> = BTreeMap::new();
    for (id, &l) in longer.lengths {
        let mid = longer.mids.contains(id);
        let base = match (mid, &t.hardware.mid_bolt) {
            (true, Some(b)) => b,
            _ => &t.hardware.node_bolt,
        };
        let e = long.entry((mid, l.to_bits())).or_insert((
            Bolt {
                length_mm: l,
                ..base.clone()
            },
            0,
            0.0,
        ));
        e.1 += 1;
        e.2 = e.2.max(longer.stacks.get(id).map_or(0.0, Stack::clamp_mm));
    }
    let fewer = |mid: bool, total: u32| {
        let k = long
            .iter()
            .filter(|(key, _)| key.0 == mid)
            .map(|(_, v)| v.1)
            .sum::<u32>();
        total.saturating_sub(k)
    };
    let mut uses = vec![BoltUse {
        item: "node bolt",
        bolt: &t.hardware.node_bolt,
        count: fewer(false, n.node),
        grip_mm: g.node,
        shear_planes_mm: &node_planes,
    }];
    // A bolt of its own length keeps the planes that fall inside its stack (not the face its
    // far washer bears on, where a one-lamella stack ends on the level spacer).
    let inside = |planes: &[f64], grip: f64| -> Vec<f64> {
        planes
            .iter()
            .copied()
            .filter(|&x| x < grip + washer - 0.5)
            .collect()
    };
    let long_planes: Vec<Vec<f64>> = long
        .iter()
        .map(|(k, v)| inside(if k.0 { &mid_planes } else { &node_planes }, v.2))
        .collect();
    let long_uses = |mid: bool| {
        long.iter()
            .zip(&long_planes)
            .filter(move |((k, _), _)| k.0 == mid)
            .map(move |((_, (b, count, grip)), planes)| BoltUse {
                item: if mid { "mid-grid bolt" } else { "node bolt" },
                bolt: b,
                count: *count,
                grip_mm: *grip,
                shear_planes_mm: planes,
            })
    };
    uses.extend(long_uses(false));
    if let Some(b) = &t.hardware.mid_bolt {
        uses.push(BoltUse {
            item: "mid-grid bolt",
            bolt: b,
            count: fewer(true, n.mid),
            grip_mm: g.mid,
            shear_planes_mm: &mid_planes,
        });
        uses.extend(long_uses(true));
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
