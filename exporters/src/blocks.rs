//! The block schedule of double lamellas: every coupling block, the twins it lies between,
//! the joint it sits at and where along the lamella (`schedules/blocks.csv` and the `blocks`
//! table of `schedules.json`). Millimetres along each twin from its own datum (its first
//! feature, as in `slats.json`): the twins' joints lie at other arc lengths, so the second
//! twin's marks are not the first's figures.

use serde_json::{Value, json};

use crate::csv::table;
use crate::fmt_fixed;
use lamella_fabrication::fabricate::blocks::BlockPlace;

const HEADER: [&str; 10] = [
    "block",
    "slat",
    "twin",
    "joint",
    "to_joint",
    "side",
    "from_mm",
    "to_mm",
    "twin_from_mm",
    "twin_to_mm",
];

fn rows(blocks: &[BlockPlace]) -> Vec<Vec<String>> {
    blocks
        .iter()
        .map(|b| {
            vec![
                b.part.clone(),
                b.slat.clone(),
                b.twin.clone(),
                b.node.clone(),
                b.to_node.clone().unwrap_or_default(),
                if b.side < 0 { "start" } else { "end" }.into(),
                fmt_fixed(b.s_mm[0], 1),
                fmt_fixed(b.s_mm[1], 1),
                b.twin_s_mm.map_or(String::new(), |s| fmt_fixed(s[0], 1)),
                b.twin_s_mm.map_or(String::new(), |s| fmt_fixed(s[1], 1)),
            ]
        })
        .collect()
}

/// `schedules/blocks.csv`: one row per block, lamella by lamella along each.
pub fn blocks_csv(blocks: &[BlockPlace]) -> Vec<u8> {
    table(&HEADER, &rows(blocks)).into_bytes()
}

/// The `blocks` table of `schedules.json`: the same rows, `side` towards the slat's `start`
/// or `end`, lengths as numbers.
pub fn blocks_json(blocks: &[BlockPlace]) -> Value {
    Value::Array(
        blocks
            .iter()
            .map(|b| {
                json!({
                    "block": b.part, "slat": b.slat, "twin": b.twin, "joint": b.node,
                    "to_joint": b.to_node, "side": if b.side < 0 { "start" } else { "end" },
                    "length_mm": b.length_mm, "from_mm": b.s_mm[0], "to_mm": b.s_mm[1],
                    "twin_from_mm": b.twin_s_mm.map(|s| s[0]),
                    "twin_to_mm": b.twin_s_mm.map(|s| s[1]),
                })
            })
            .collect(),
    )
}
