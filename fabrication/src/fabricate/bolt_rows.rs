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
    /// Whether the head is at the stack's +normal end: a mid-grid bolt's head bears on its
    /// lying slat, whichever side of the A lamella that lies (so the shear plane between
    /// them is on the plain shank); a node bolt's is below.
    pub head_up: bool,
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
    /// Whether a slat (by ID) stands (an A slat).
    pub standing: &'a dyn Fn(&str) -> bool,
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
            let head_up = mid && lying_above(&own, names.standing);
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
            if head_up {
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
                head_up,
            })
        })
        .collect()
}

/// How deep (metres) a lying slat and a standing one at the same bolt share its axis: the
/// lying slat should rest on the standing lamella's edge, not pass through its depth.
fn overlap_m(passes: &[Pass], standing: &dyn Fn(&str) -> bool) -> f64 {
    let of = |up: bool| -> Vec<[f64; 2]> {
        passes
            .iter()
            .filter(|p| p.slat.as_ref().is_some_and(|(id, _)| standing(id) == up))
            .map(|p| p.along_m)
            .collect()
    };
    let (lying, stand) = (of(false), of(true));
    let mut most = 0.0_f64;
    for l in &lying {
        for a in &stand {
            most = most.max(l[1].min(a[1]) - l[0].max(a[0]));
        }
    }
    most
}

/// Lying and standing slats sharing more than this of a bolt's axis clash (metres): beyond
/// what the slats' flex takes up as the bolt is tightened.
const CLASH_M: f64 = 1e-3;

/// Whether the lying slats' middle along the bolt lies above (+normal) the standing ones'.
fn lying_above(passes: &[&Pass], standing: &dyn Fn(&str) -> bool) -> bool {
    let mean = |up: bool| {
        let v: Vec<f64> = passes
            .iter()
            .filter_map(|p| p.slat.as_ref().map(|(id, _)| (id, p)))
            .filter(|(id, _)| standing(id) == up)
            .map(|(_, p)| 0.5 * (p.along_m[0] + p.along_m[1]))
            .collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    matches!((mean(false), mean(true)), (Some(l), Some(a)) if l > a)
}

/// The bolt schedule of a build: [`bolt_rows`] for the stacks `sized` holds, naming each
/// layer by the part of `parts` it is cut as, and the level spacer at every node of `nodes`
/// but the edge nodes (where an edge lamella takes its place).
/// A mid-grid joint whose lying slat passes into its A lamella's depth along the bolt (the
/// two curves miss each other there) is warned about in `warnings`.
pub(crate) fn schedule(
    t: &Template,
    set: &StripSet,
    parts: &[Part],
    sized: &super::stacks::Sized,
    (nodes, mids, edge_nodes): (&BTreeSet<String>, &BTreeSet<String>, &BTreeSet<String>),
    warnings: &mut Vec<String>,
) -> Vec<BoltRow> {
    let prefix = &t.scenario.id_prefix;
    let passes = match sized.stacks.is_empty() {
        true => Default::default(),
        false => super::stacks::bolt_passes(t, set, nodes, mids),
    };
    let standing = |id: &str| set.slats.iter().any(|s| s.id == id && s.role.is_a());
    let clashes: Vec<(&String, f64)> = passes
        .iter()
        .filter(|(id, _)| mids.contains(*id))
        .map(|(id, p)| (id, overlap_m(p, &standing)))
        .filter(|(_, d)| *d > CLASH_M)
        .collect();
    if let Some((id, d)) = clashes.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1)) {
        warnings.push(format!(
            "{} mid-grid joints where the lying slat passes into its A lamella's depth along \
             the bolt (up to {:.1} mm at {id}: the web's curves miss each other there): the \
             slats clash, and the slat needs a notch or the web another polish; where it \
             lies wholly within that depth, the bolt's head bears on the A lamella \
             (bolts.csv: head_on)",
            clashes.len(),
            d * 1e3
        ));
    }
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
            standing: &standing,
        },
    )
}
