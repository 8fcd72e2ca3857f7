//! The bolt schedule of a double-lamella system (`schedules/bolts.csv`): which bolt each node
//! and mid-grid point takes and what it clamps, from head to nut, by part ID.

use std::collections::{BTreeMap, BTreeSet};

use super::stacks::{Pass, Stack};
use crate::parts::{Part, PartKind};
use crate::pipeline::StripSet;
use crate::template::Template;

/// One node or mid-grid bolt of a double-lamella system, for the schedule that says which
/// point takes which bolt: its 3D model name, its point, its kind, the bolt it takes (the
/// system's, or one of its own length) and the stack it clamps.
#[derive(Debug, Clone, PartialEq)]
pub struct BoltRow {
    /// The bolt's name in the 3D models (`R-B-N000-004`).
    pub bolt: String,
    pub point: String,
    /// `node` or `mid-grid`.
    pub kind: &'static str,
    pub designation: String,
    pub length_mm: f64,
    /// The stack along the bolt's axis, rounded up to 0.1 mm.
    pub grip_mm: f64,
    /// The widest gap between two slats along the bolt (mm; 0 where they bear).
    pub gap_mm: f64,
    /// What the bolt clamps, from under its head to its nut: one entry per layer, the part
    /// IDs of a layer (the twins either side of the bolt) joined by `+`.
    pub clamps: Vec<String>,
    /// Washers on the bolt: one under the head, one under the nut.
    pub washers: u32,
}

impl BoltRow {
    /// What the head's washer bears on: the first layer.
    pub fn head_on(&self) -> &str {
        self.clamps.first().map_or("", String::as_str)
    }
}

/// Layers whose stretches along the bolt agree this closely (metres) are one layer: the
/// twins either side of it.
const SAME_LAYER_M: f64 = 2e-3;

/// How [`bolt_rows`] names what a bolt clamps and which way it points.
pub(crate) struct Naming<'a> {
    /// The part a slat's feature lies on (the slat ID and its distance along it, mm).
    pub part_of: &'a dyn Fn(&str, f64) -> Option<String>,
    /// The level spacer's part at a node (none where an edge lamella takes its place).
    pub spacer: &'a dyn Fn(&str) -> Option<String>,
    /// Whether a point's bolt has its head at the +normal end of its stack.
    pub head_up: &'a dyn Fn(&str) -> bool,
}

/// The bolts of `stacks` (by point), each with the system's bolt of its kind (`node`, or
/// `mid` at `mids`) or the length `lengths` gives it; `prefix` is the project's ID prefix.
/// `passes` says what each bolt passes, `names` how to name it.
pub(crate) fn bolt_rows(
    t: &Template,
    prefix: &str,
    (stacks, passes): (&BTreeMap<String, Stack>, &BTreeMap<String, Vec<Pass>>),
    (lengths, mids): (&BTreeMap<String, f64>, &BTreeSet<String>),
    names: &Naming,
) -> Vec<BoltRow> {
    stacks
        .iter()
        .filter_map(|(id, st)| {
            let mid = mids.contains(id);
            let system = match mid {
                true => t.hardware.mid_bolt.as_ref()?,
                false => &t.hardware.node_bolt,
            };
            let bolt = crate::template::Bolt {
                length_mm: lengths.get(id).copied().unwrap_or(system.length_mm),
                ..system.clone()
            };
            let mut layers: Vec<(f64, Vec<String>)> = Vec::new();
            let mut own: Vec<&Pass> = passes.get(id).map(|p| p.iter().collect())?;
            own.sort_by(|a, b| a.along_m[0].total_cmp(&b.along_m[0]));
            for p in own {
                let name = match &p.slat {
                    Some((slat, s_mm)) => {
                        (names.part_of)(slat, *s_mm).unwrap_or_else(|| slat.clone())
                    }
                    None => match (names.spacer)(id) {
                        Some(s) => s,
                        None => continue,
                    },
                };
                let mid_m = 0.5 * (p.along_m[0] + p.along_m[1]);
                match layers.last_mut() {
                    Some((m, names)) if (mid_m - *m).abs() < SAME_LAYER_M => names.push(name),
                    _ => layers.push((mid_m, vec![name])),
                }
            }
            if (names.head_up)(id) {
                layers.reverse();
            }
            Some(BoltRow {
                bolt: format!("{prefix}-B-{id}"),
                point: id.clone(),
                kind: if mid { "mid-grid" } else { "node" },
                designation: bolt.designation(),
                length_mm: bolt.length_mm,
                grip_mm: st.grip_mm(),
                gap_mm: (st.gap_m * 1e4).round() / 10.0,
                clamps: layers.into_iter().map(|(_, n)| n.join("+")).collect(),
                washers: t.hardware.washers_per_bolt,
            })
        })
        .collect()
}

/// The bolt schedule of a build: [`bolt_rows`] for the stacks `sized` holds, naming each
/// layer by the part of `parts` it is cut as, and the level spacer at every node of `nodes`
/// but the edge nodes (where an edge lamella takes its place).
pub(crate) fn schedule(
    t: &Template,
    set: &StripSet,
    parts: &[Part],
    sized: &super::stacks::Sized,
    (nodes, mids, edge_nodes): (&BTreeSet<String>, &BTreeSet<String>, &BTreeSet<String>),
) -> Vec<BoltRow> {
    let prefix = &t.scenario.id_prefix;
    let passes = match sized.stacks.is_empty() {
        true => Default::default(),
        false => super::stacks::bolt_passes(t, set, nodes, mids),
    };
    let part_of = |slat: &str, s_mm: f64| {
        parts
            .iter()
            .find(|p| p.source == slat && p.span_s_mm.is_some_and(|[a, b]| s_mm >= a && s_mm <= b))
            .map(|p| p.id.clone())
    };
    let spacer_id = format!("{prefix}-SPC");
    let has_spacer = parts
        .iter()
        .any(|p| p.kind == PartKind::Spacer && p.id == spacer_id);
    let spacer = |id: &str| (has_spacer && !edge_nodes.contains(id)).then(|| spacer_id.clone());
    bolt_rows(
        t,
        prefix,
        (&sized.stacks, &passes),
        (&sized.lengths, mids),
        &Naming {
            part_of: &part_of,
            spacer: &spacer,
            head_up: &|id: &str| super::stacks::head_up(set, id, mids),
        },
    )
}
