//! `schedules/bolts.csv`: which bolt each node and mid-grid point of a double-lamella system
//! takes, by the name the 3D models give it, with the stack it clamps (millimetres) and what
//! that stack is, from under the head to the nut, by part ID.

use serde_json::{Value, json};

use crate::csv::table;
use crate::fmt_fixed;
use lamella_fabrication::fabricate::stacks::BoltRow;

const HEADER: [&str; 10] = [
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
    ]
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
            })
        })
        .collect()
}
