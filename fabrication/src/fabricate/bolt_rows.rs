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
    /// How far the faces under the head's and under the nut's washer lie off square to the
    /// bolt (degrees): the worst of the slats reaching furthest that way (see [`end_tilts`]).
    pub tilt_deg: [f64; 2],
    /// The taper washer each of those faces needs (see [`taper_washer`]), head side first.
    pub tapers: [Option<String>; 2],
    /// The packers in the gaps the bolt spans between two layers (also among `clamps`, by
    /// ID, where they lie).
    pub packers: Vec<Packer>,
}

/// A packer in a gap along a bolt.
#[derive(Debug, Clone, PartialEq)]
pub struct Packer {
    /// See [`packer_id`].
    pub id: String,
    /// Its thickness at the bolt (mm, see [`packer_mm`]).
    pub thick_mm: f64,
    /// The angle its faces make (whole degrees), where the faces either side of the gap
    /// lie more than [`SQUARE_DEG`] apart: a tapered packer, its slope across the gap's.
    pub taper_deg: Option<f64>,
    /// How far the bolt leans off square through it (degrees).
    pub lean_deg: f64,
}

/// One layer of what a bolt clamps: the parts side by side at one stretch of its axis (the
/// twins either side of it, or one part).
struct Layer {
    /// The middle and extent of the stretch (metres along the axis).
    mid_m: f64,
    along_m: [f64; 2],
    names: Vec<String>,
    /// The worst tilt of its faces off square to the bolt (degrees).
    tilt_deg: f64,
    /// The unit normal of its first part's faces.
    face: lamella_core::Vec3,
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
            let mut layers: Vec<Layer> = Vec::new();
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
                    Some(l) if (mid_m - l.mid_m).abs() < SAME_LAYER_M => {
                        l.names.push(name);
                        l.tilt_deg = l.tilt_deg.max(p.tilt_deg);
                        l.along_m = [
                            l.along_m[0].min(p.along_m[0]),
                            l.along_m[1].max(p.along_m[1]),
                        ];
                    }
                    _ => layers.push(Layer {
                        mid_m,
                        names: vec![name],
                        tilt_deg: p.tilt_deg,
                        along_m: p.along_m,
                        face: p.face,
                    }),
                }
            }
            // A gap the nut would not close gets a packer in it (its name as a layer).
            let mut packed: Vec<Layer> = Vec::with_capacity(layers.len() + 1);
            let mut packers = Vec::new();
            for l in layers {
                if let Some(prev) = packed.last() {
                    let thick_mm = packer_mm(l.along_m[0] - prev.along_m[1]);
                    if thick_mm > 0.0 {
                        // The bolt leans through it as far as off either face it lies
                        // between; faces more than square apart make it a tapered one.
                        let lean_deg = prev.tilt_deg.max(l.tilt_deg);
                        let wedge = prev.face.dot(&l.face).abs().min(1.0).acos().to_degrees();
                        let taper_deg = (wedge > SQUARE_DEG).then(|| wedge.round());
                        let pk = Packer {
                            id: packer_id(prefix, thick_mm, taper_deg),
                            thick_mm,
                            taper_deg,
                            lean_deg,
                        };
                        packed.push(Layer {
                            mid_m: l.along_m[0],
                            names: vec![pk.id.clone()],
                            tilt_deg: 0.0,
                            along_m: l.along_m,
                            face: l.face,
                        });
                        packers.push(pk);
                    }
                }
                packed.push(l);
            }
            let mut layers = packed;
            if head_up {
                layers.reverse();
            }
            let ends = end_tilts(passes.get(id).map_or(&[][..], |p| p.as_slice()));
            let tilt_deg = if head_up { [ends[1], ends[0]] } else { ends };
            Some(BoltRow {
                bolt: format!("{prefix}-B-{id}"),
                point: id.clone(),
                kind: if mid { "mid-grid" } else { "node" },
                designation: bolt.designation(),
                length_mm: bolt.length_mm,
                grip_mm: st.grip_mm(),
                gap_mm: (st.gap_m * 1e4).round() / 10.0,
                clamps: layers.into_iter().map(|l| l.names.join("+")).collect(),
                packers,
                washers: t.hardware.washers_per_bolt,
                head_up,
                tilt_deg,
                tapers: tilt_deg.map(|a| taper_washer(a, &bolt.thread, bolt.diameter_mm())),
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
    (set, axes): (&StripSet, &super::stacks::Axes),
    parts: &[Part],
    sized: &super::stacks::Sized,
    (nodes, mids, edge_nodes): (&BTreeSet<String>, &BTreeSet<String>, &BTreeSet<String>),
    warnings: &mut Vec<String>,
) -> Vec<BoltRow> {
    let prefix = &t.scenario.id_prefix;
    let passes = match sized.stacks.is_empty() {
        true => Default::default(),
        false => super::stacks::bolt_passes(t, set, axes, nodes, mids),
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

/// The packer for a gap of `gap_m` between two layers along a bolt (mm, in
/// [`PACKER_STEP_MM`] steps rounded down, so that it never forces the layers apart; what is
/// left, under a step, closes as the nut is tightened, the slats flexing that much between
/// joints): 0 for a gap under 1 mm, which needs none.
pub fn packer_mm(gap_m: f64) -> f64 {
    let mm = ((gap_m * 1e3 + 1e-6) / PACKER_STEP_MM).floor() * PACKER_STEP_MM;
    if mm >= 1.0 { mm } else { 0.0 }
}

/// Packers come in steps of this thickness (mm), as shims do.
pub const PACKER_STEP_MM: f64 = 0.5;

/// The packer part ID of thickness `mm` at the bolt: `{prefix}-PK-{mm:.1}`, or for a tapered
/// one `{prefix}-PK-{mm:.1}-T{deg}`.
pub fn packer_id(prefix: &str, mm: f64, taper_deg: Option<f64>) -> String {
    match taper_deg {
        Some(d) => format!("{prefix}-PK-{mm:.1}-T{d:.0}"),
        None => format!("{prefix}-PK-{mm:.1}"),
    }
}

/// The hole (mm, to 0.5 mm, at least `hole_mm`) a bolt of diameter `d_mm` leaning `lean_deg`
/// off square needs through a part `thick_mm` thick (a packer, an edge lamella), with a
/// square hole's clearance: d / cos θ + h · tan θ.
/// A lean that takes no more than a tenth of the square hole's clearance keeps that hole.
pub(super) fn leaning_hole_mm(d_mm: f64, hole_mm: f64, thick_mm: f64, lean_deg: f64) -> f64 {
    let a = lean_deg.to_radians();
    let clearance = hole_mm - d_mm;
    let need = d_mm / a.cos() + thick_mm * a.tan() + clearance;
    if need <= hole_mm + 0.1 * clearance {
        return hole_mm;
    }
    (((need - 1e-9) * 2.0).ceil() / 2.0).max(hole_mm)
}

/// Side of a square packer (mm): two and a half washer diameters, to 5 mm, so that the
/// washer's load spreads over the slats on either side.
fn packer_side_mm(washer_outer_mm: f64) -> f64 {
    (2.5 * washer_outer_mm / 5.0).ceil() * 5.0
}

/// The hardware lines of the packers `rows` place, one per thickness (`Packer … mm` with its
/// ID, its side and one hole for all of them: the bolt hole `hole_mm`, wider where a bolt
/// leans through a thick packer), in ID order.
pub(crate) fn packer_lines(
    rows: &[BoltRow],
    bolt_d_mm: f64,
    hole_mm: f64,
    spare_percent: f64,
) -> Result<Vec<crate::hardware::HardwareLine>, crate::FabricationError> {
    let side = crate::hardware::nut_and_washer(bolt_d_mm)
        .map_or(40.0, |w| packer_side_mm(w.washer_outer_mm));
    let mut count: BTreeMap<&str, (u32, &Packer)> = BTreeMap::new();
    let mut hole = hole_mm;
    for pk in rows.iter().flat_map(|r| &r.packers) {
        count.entry(pk.id.as_str()).or_insert((0, pk)).0 += 1;
        let thickest = pk.thick_mm
            + pk.taper_deg
                .map_or(0.0, |d| 0.5 * side * d.to_radians().tan());
        hole = hole.max(leaning_hole_mm(bolt_d_mm, hole_mm, thickest, pk.lean_deg));
    }
    count
        .into_iter()
        .map(|(id, (n, pk))| {
            let mm = pk.thick_mm;
            let what = match pk.taper_deg {
                None => format!("packer {side:.0} x {side:.0} x {mm:.1} mm"),
                Some(d) => {
                    let rise = 0.5 * side * d.to_radians().tan();
                    format!(
                        "tapered packer {side:.0} x {side:.0} x {mm:.1} mm at the bolt, faces \
                         {d:.0}° apart ({:.1} to {:.1} mm across)",
                        (mm - rise).max(0.0),
                        mm + rise
                    )
                }
            };
            counted(
                "packer",
                format!("{id}: {what}, hole {hole} mm, hardwood or HDPE"),
                n,
                spare_percent,
            )
        })
        .collect()
}

/// A hardware line of `n` pieces of `item` without length or grip, with `spare_percent`
/// spares.
fn counted(
    item: &str,
    designation: String,
    n: u32,
    spare_percent: f64,
) -> Result<crate::hardware::HardwareLine, crate::FabricationError> {
    Ok(crate::hardware::HardwareLine {
        item: item.into(),
        designation,
        count: n,
        spare: crate::hardware::spare(n, spare_percent)?,
        length_mm: None,
        grip_mm: None,
        shear: None,
    })
}

/// How far a bearing face may lie off square to its bolt before a taper washer is needed
/// (degrees): the usual limit of steelwork specifications, taken for timber too, since a
/// flat washer on a sloping face bears on one edge and bends the bolt as it is tightened.
pub const SQUARE_DEG: f64 = 3.0;

/// Standard square taper washers: (designation, slope in percent).
const TAPERS: [(&str, f64); 2] = [("DIN 434", 8.0), ("DIN 435", 14.0)];

/// The slope (degrees) of the washer that squares a face `tilt_deg` off square: none up to
/// [`SQUARE_DEG`]; a standard slope of [`TAPERS`] that leaves the face within that of
/// square (its index), else the angle to the whole degree (a cut wedge).
fn taper_slope(tilt_deg: f64) -> Option<(Option<usize>, f64)> {
    if !(tilt_deg > SQUARE_DEG) {
        return None;
    }
    let slope = |pct: f64| (pct * 1e-2).atan().to_degrees();
    let best = (0..TAPERS.len())
        .map(|k| (k, (tilt_deg - slope(TAPERS[k].1)).abs()))
        .filter(|c| c.1 <= SQUARE_DEG)
        .min_by(|a, b| a.1.total_cmp(&b.1));
    Some(match best {
        Some((k, _)) => (Some(k), slope(TAPERS[k].1)),
        None => (None, tilt_deg.round()),
    })
}

/// A taper washer's side (mm) for a bolt of diameter `d_mm`: 22 mm for M8, as DIN 434/435.
fn taper_side_mm(d_mm: f64) -> f64 {
    2.75 * d_mm
}

/// A taper washer's thickness at its thin edge (mm) for a bolt of diameter `d_mm`.
fn taper_thin_mm(d_mm: f64) -> f64 {
    0.375 * d_mm
}

/// How thick the taper washer a face `tilt_deg` off square takes is at the bolt (mm): its
/// thin edge and half its side up its slope; 0 where the face needs none. The bolt must be
/// that much longer.
pub fn taper_thickness_mm(tilt_deg: f64, d_mm: f64) -> f64 {
    taper_slope(tilt_deg).map_or(0.0, |(_, a)| {
        taper_thin_mm(d_mm) + 0.5 * taper_side_mm(d_mm) * a.to_radians().tan()
    })
}

/// The taper washer that squares a face `tilt_deg` off square to a bolt of `thread`
/// (diameter `d_mm`): the standard one of [`taper_slope`], else a steel wedge washer cut to
/// the angle, with its size, hole and thickness at the bolt. It lies between the part and
/// the plain washer, its thick end where the face falls away from the head or nut.
pub fn taper_washer(tilt_deg: f64, thread: &str, d_mm: f64) -> Option<String> {
    let (std, angle) = taper_slope(tilt_deg)?;
    let at_bolt = taper_thickness_mm(tilt_deg, d_mm);
    Some(match std {
        Some(k) => format!(
            "Taper washer {} for {thread} ({:.0} %, {at_bolt:.1} mm at the bolt)",
            TAPERS[k].0, TAPERS[k].1
        ),
        None => format!(
            "Wedge washer for {thread}, steel {side:.0} x {side:.0} mm, hole {hole:.0} mm, \
             {thin:.0} mm at its thin edge, cut to {angle:.0}° ({at_bolt:.1} mm at the bolt)",
            side = taper_side_mm(d_mm),
            hole = d_mm + 1.0,
            thin = taper_thin_mm(d_mm),
        ),
    })
}

/// How far the faces at either end of a bolt's stack (`passes`, along its axis) lie off
/// square to it (degrees; the lower end first): the worst of the slats reaching furthest
/// that way, within half a millimetre (a lying slat inside a standing lamella's depth is not
/// the face the head or nut bears on).
pub(crate) fn end_tilts(passes: &[Pass]) -> [f64; 2] {
    let slats: Vec<&Pass> = passes.iter().filter(|p| p.slat.is_some()).collect();
    let lo = slats
        .iter()
        .map(|p| p.along_m[0])
        .fold(f64::INFINITY, f64::min);
    let hi = slats
        .iter()
        .map(|p| p.along_m[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let worst = |at: &dyn Fn(&Pass) -> bool| {
        slats
            .iter()
            .filter(|p| at(p))
            .map(|p| p.tilt_deg)
            .fold(0.0, f64::max)
    };
    [
        worst(&|p| p.along_m[0] <= lo + END_FACE_M),
        worst(&|p| p.along_m[1] >= hi - END_FACE_M),
    ]
}

/// Slats whose ends along a bolt lie this close to the stack's end (metres) present the
/// face its washer bears on.
const END_FACE_M: f64 = 0.5e-3;

/// The hardware lines of the taper washers `rows` call for, one per designation with its
/// count and `spare_percent` spares, in designation order.
pub(crate) fn taper_lines(
    rows: &[BoltRow],
    spare_percent: f64,
) -> Result<Vec<crate::hardware::HardwareLine>, crate::FabricationError> {
    let mut count: BTreeMap<&str, u32> = BTreeMap::new();
    for d in rows.iter().flat_map(|r| r.tapers.iter().flatten()) {
        *count.entry(d.as_str()).or_default() += 1;
    }
    count
        .into_iter()
        .map(|(d, n)| counted("taper washer", d.to_string(), n, spare_percent))
        .collect()
}

#[cfg(test)]
#[path = "bolt_rows_tests.rs"]
mod tests;
