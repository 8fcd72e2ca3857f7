//! `schedules/bolts.csv`: which bolt each node and mid-grid point of a double-lamella system
//! takes, by the name the 3D models give it, with the stack it clamps (millimetres) and what
//! that stack is, from under the head to the nut, by part ID.

use serde_json::{Value, json};

use crate::csv::table;
use crate::fmt_fixed;
use lamella_fabrication::fabricate::stacks::BoltRow;

const HEADER: [&str; 13] = [
    "bolt",
    "point",
    "kind",
    "designation",
    "length_mm",
    "grip_mm",
    "gap_mm",
    "head_on",
    "clamps",
    "washers",
    "head_tilt_deg",
    "nut_tilt_deg",
    "taper_washers",
];

/// Between the layers of `clamps`, head side first.
const LAYER_SEP: &str = " / ";

fn cells(r: &BoltRow) -> Vec<String> {
    vec![
        r.bolt.clone(),
        r.point.clone(),
        r.kind.to_string(),
        r.designation.clone(),
        fmt_fixed(r.length_mm, 1),
        fmt_fixed(r.grip_mm, 1),
        fmt_fixed(r.gap_mm, 1),
        r.head_on().to_string(),
        r.clamps.join(LAYER_SEP),
        r.washers.to_string(),
        fmt_fixed(r.tilt_deg[0], 1),
        fmt_fixed(r.tilt_deg[1], 1),
        tapers(r),
    ]
}

/// The taper washers of a bolt, `head: …` and `nut: …` joined by `; `, empty for none.
fn tapers(r: &BoltRow) -> String {
    ["head", "nut"]
        .iter()
        .zip(&r.tapers)
        .filter_map(|(end, w)| Some(format!("{end}: {}", w.as_ref()?)))
        .collect::<Vec<_>>()
        .join("; ")
}

/// One row per bolt, sorted by point.
pub fn bolts_csv(rows: &[BoltRow]) -> Vec<u8> {
    let rows: Vec<Vec<String>> = rows.iter().map(cells).collect();
    table(&HEADER, &rows).into_bytes()
}

/// The same rows for `schedules.json`, numbers as numbers.
pub fn bolts_json(rows: &[BoltRow]) -> Value {
    rows.iter()
        .map(|r| {
            json!({
                "bolt": r.bolt, "point": r.point, "kind": r.kind,
                "designation": r.designation, "length_mm": r.length_mm,
                "grip_mm": r.grip_mm, "gap_mm": r.gap_mm, "head_on": r.head_on(),
                "clamps": r.clamps, "washers": r.washers,
                "head_tilt_deg": r.tilt_deg[0], "nut_tilt_deg": r.tilt_deg[1],
                "taper_washers": {"head": r.tapers[0], "nut": r.tapers[1]},
            })
        })
        .collect()
}
