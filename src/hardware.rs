//! Hardware of a scenario: the bolts at nodes and mid-grid connections, a nut and the
//! template's washers on each, with the spare allowance (percent, rounded up).

use crate::template::Hardware;

/// A hardware line of the schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct HardwareLine {
    pub item: String,
    pub designation: String,
    pub count: u32,
    pub spare: u32,
}

fn spare(count: u32, percent: f64) -> u32 {
    (count as f64 * percent / 100.0).ceil() as u32
}

/// The hardware lines for `nodes` node bolts and `mids` mid-grid bolts.
pub fn hardware_lines(hw: &Hardware, nodes: u32, mids: u32) -> Vec<HardwareLine> {
    let sp = hw.spare_percent;
    let mut out = Vec::new();
    let mut bolts = 0;
    for (item, bolt, n) in [
        ("node bolt", Some(&hw.node_bolt), nodes),
        ("mid-grid bolt", hw.mid_bolt.as_ref(), mids),
    ] {
        if let (Some(b), true) = (bolt, n > 0) {
            out.push(HardwareLine {
                item: item.into(),
                designation: b.designation(),
                count: n,
                spare: spare(n, sp),
            });
            bolts += n;
        }
    }
    let washers = bolts * hw.washers_per_bolt;
    for (item, designation, n) in [
        ("nut", format!("Hexagon nut {}", hw.nut), bolts),
        ("washer", format!("Plain washer {}", hw.washer), washers),
    ] {
        out.push(HardwareLine {
            item: item.into(),
            designation,
            count: n,
            spare: spare(n, sp),
        });
    }
    out
}
