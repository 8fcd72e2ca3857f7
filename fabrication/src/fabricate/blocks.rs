//! Where the coupling blocks of a double lamella go, and how long each is cut.
//!
//! At every joint the bolt runs in the twin gap between two blocks, one either side of it.
//! Where two joints lie close (a node and the mid-grid point half an edge away), full-length
//! blocks from both would overlap, so the blocks between them are shortened to share the
//! space, keeping `block_clearance_mm` apart, cut down to a multiple of [`BLOCK_STEP_MM`];
//! where even that leaves less than [`MIN_BLOCK_MM`] each, one filler block runs from bolt to
//! bolt (whole millimetres). Lengths are cut down, so every block fits its mark on both twins.
//!
//! A block's end is cut square to the slat, while the bolt runs along the web normal at the
//! joint. Where that normal leans along the slat (the discrete normal is not square to the
//! curve, most at the web's corners), the shank comes nearer to one block's end across the
//! slat's width; that block starts further from the joint, as far as the 3D axis needs at
//! the block's own end (see [`bolt_setbacks_mm`]), so no block end cuts into a shank.

use std::collections::BTreeMap;

use lamella_core::strips::Strip;

use crate::assembly::sweep::{arc_table, hole_centre};
use crate::slats::{Feature, Slat};
use crate::template::ALamellas;

/// Shortest block cut for one side of a joint (mm): a shorter one is hard to place and glue,
/// so the space between two such joints gets one filler block instead.
pub const MIN_BLOCK_MM: f64 = 20.0;

/// Shortened blocks are cut down to a multiple of this (mm), so that a lamella needs a few
/// block lengths rather than one per millimetre.
pub const BLOCK_STEP_MM: f64 = 5.0;

/// One coupling block between the twins of a double lamella.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockPlace {
    /// The first twin's slat ID (the block lies between it and its twin).
    pub slat: String,
    /// Its twin's slat ID.
    pub twin: String,
    /// The joint the block starts at (the node or mid-grid point ID), and the joint it runs
    /// to when it is a filler between two joints.
    pub node: String,
    pub to_node: Option<String>,
    /// Which way it runs from the joint: -1 towards the slat's start, +1 towards its end.
    pub side: i8,
    /// Cut length (mm, whole millimetres).
    pub length_mm: f64,
    /// Block part ID (one part per length).
    pub part: String,
    /// Where it lies along the first twin (mm from the slat datum), start < end.
    pub s_mm: [f64; 2],
    /// Where it lies along the second twin (mm from that slat's datum), start < end: the
    /// same distance from the same joint, but the twins' joints sit at other arc lengths
    /// (their node spacings differ by the geodesic curvature). None without a twin or where
    /// the twin lacks the joint.
    pub twin_s_mm: Option<[f64; 2]>,
    /// From the joint's bolt axis to the block's near end along the slat (mm): half the twin
    /// gap, plus what a leaning bolt takes (see [`bolt_setbacks_mm`]).
    pub near_mm: f64,
}

/// How much further than half the twin gap the blocks either side of each joint must start
/// (mm; towards the slat's start, towards its end), for joints on `slat` (a first twin) of
/// `strip`. The bolt runs through its point `P` along its normal `n` (`axes`, as the 3D model
/// places the bolts, see `stacks::bolt_axes`); a block's
/// end is the plane square to the strip's tangent at the block's own end, where the 3D model
/// builds it (the first twin's arc length, on the gap's mid-surface). Across the strip's width
/// the axis comes nearest that plane at one edge (and the shank, of half the gap's radius,
/// meets the face a little past it where the axis leans); the block starts out as far as
/// keeps the axis half the gap (`half_gap_mm`) from the plane everywhere on its face. A joint whose
/// point or frame is not found gets none.
pub fn bolt_setbacks_mm(
    strip: &Strip,
    slat: &Slat,
    joints: &[&Feature],
    axes: &super::stacks::Axes,
    half_gap_mm: f64,
) -> Vec<[f64; 2]> {
    let lam = strip.spec.boundary_offsets_m();
    let table = arc_table(strip, slat);
    joints
        .iter()
        .map(|f| {
            let Some(p) = axes.get(f.node.as_str()) else {
                return [0.0, 0.0];
            };
            let n = p.normal.normalize();
            // Nearest distance (mm) of the axis to the end plane of a block whose end lies
            // `near` mm from the joint on side `sg`, over the strip's width.
            let clear = |sg: f64, near: f64| -> Option<f64> {
                let s_m = (f.s_mm + sg * near) * 1e-3;
                let (c, fr) = hole_centre(strip, &table, s_m, 0.0, 0.0)?;
                let up = n.dot(&fr.width_dir);
                if !(up.abs() > 1e-6) {
                    return None;
                }
                // The shank reaches past the axis by its radius, across the strip's width
                // by up to r·sin(lean): the block's face meets it that far beyond its edges.
                let reach = half_gap_mm * 1e-3 * (1.0 - up * up).max(0.0).sqrt();
                let (lo, hi) = (lam[0].min(lam[1]) - reach, lam[0].max(lam[1]) + reach);
                [lo, hi]
                    .iter()
                    .map(|&l| {
                        let x = p.position + n * ((l - (p.position - c).dot(&fr.width_dir)) / up);
                        -(x - c).dot(&fr.t) * sg * 1e3
                    })
                    .reduce(f64::min)
            };
            let setback = |sg: f64| {
                let mut near = half_gap_mm;
                for _ in 0..SETBACK_STEPS {
                    let Some(c) = clear(sg, near) else {
                        return 0.0;
                    };
                    if c >= half_gap_mm {
                        break;
                    }
                    // The distance grows one for one with the setback, less the end plane's
                    // turn: a step a hair longer than the shortfall converges in one or two.
                    near += half_gap_mm - c + SETBACK_MARGIN_MM;
                }
                near - half_gap_mm
            };
            [setback(-1.0), setback(1.0)]
        })
        .collect()
}

/// Newton-like steps at most for one setback (one or two are taken).
const SETBACK_STEPS: usize = 8;

/// What each setback step adds past the shortfall (mm), so that the block end lands on the
/// safe side of half the gap rather than a rounding short of it.
const SETBACK_MARGIN_MM: f64 = 1e-4;

/// The block part ID for blocks of `length_mm`.
pub fn block_id(prefix: &str, length_mm: f64) -> String {
    format!("{prefix}-BLK-{:03}", length_mm.round() as u32)
}

/// The blocks of one double lamella, given its first twin, the second twin, and the first's
/// joint features in slat order. The space between two joints is the smaller of the two
/// twins' (their node spacings differ by the geodesic curvature), so the blocks fit both.
/// Joints too close for any block between them are pushed to `too_close` (the caller warns).
/// `setbacks` holds each joint's [`bolt_setbacks_mm`] (none when shorter than `joints`).
pub fn plan(
    prefix: &str,
    slat: &Slat,
    twin: Option<&Slat>,
    joints: &[&Feature],
    setbacks: &[[f64; 2]],
    a: &ALamellas,
    too_close: &mut Vec<String>,
) -> Vec<BlockPlace> {
    let on_twin: BTreeMap<&str, f64> = twin
        .map(|t| {
            t.features
                .iter()
                .map(|f| (f.node.as_str(), f.s_mm))
                .collect()
        })
        .unwrap_or_default();
    let spacing = |f0: &Feature, f1: &Feature| {
        let own = f1.s_mm - f0.s_mm;
        match (on_twin.get(f0.node.as_str()), on_twin.get(f1.node.as_str())) {
            (Some(a), Some(b)) => own.min(b - a),
            _ => own,
        }
    };
    let twin = twin.map_or(String::new(), |t| t.id.clone());
    let g = a.twin_gap_mm;
    let l = a.block_length_mm;
    let c = a.block_clearance_mm;
    let mut out = Vec::new();
    let near = |k: usize, side: i8| {
        let extra = setbacks.get(k).map_or(0.0, |b| b[usize::from(side > 0)]);
        0.5 * g + extra
    };
    let mut push = |k: usize, to: Option<&Feature>, side: i8, len: f64| {
        let f = joints[k];
        let near_mm = near(k, side);
        let along = |at: f64| {
            let s0 = at + f64::from(side) * near_mm;
            let s1 = s0 + f64::from(side) * len;
            [s0.min(s1), s0.max(s1)]
        };
        out.push(BlockPlace {
            slat: slat.id.clone(),
            twin: twin.clone(),
            node: f.node.clone(),
            to_node: to.map(|t| t.node.clone()),
            side,
            length_mm: len,
            part: block_id(prefix, len),
            s_mm: along(f.s_mm),
            twin_s_mm: on_twin.get(f.node.as_str()).map(|&at| along(at)),
            near_mm,
        });
    };
    if joints.is_empty() {
        return out;
    }
    push(0, None, -1, l);
    for k in 0..joints.len() - 1 {
        let (f0, f1) = (joints[k], joints[k + 1]);
        let free = spacing(f0, f1) - near(k, 1) - near(k + 1, -1);
        if free >= 2.0 * l + c {
            push(k, None, 1, l);
            push(k + 1, None, -1, l);
            continue;
        }
        let half = ((free - c) / 2.0 / BLOCK_STEP_MM).floor() * BLOCK_STEP_MM;
        if half >= MIN_BLOCK_MM {
            push(k, None, 1, half);
            push(k + 1, None, -1, half);
            continue;
        }
        let filler = (free - c).floor();
        if filler >= 1.0 {
            push(k, Some(f1), 1, filler);
        } else {
            too_close.push(format!("{} {}–{}", slat.id, f0.node, f1.node));
        }
    }
    push(joints.len() - 1, None, 1, l);
    debug_assert!(check(&out, g, c).is_ok(), "{:?}", check(&out, g, c));
    out
}

/// Checks a lamella's blocks: each clear of every bolt gap it does not border and at least
/// `clearance_mm` from the next block. `Err` names the first block that does not fit.
pub fn check(blocks: &[BlockPlace], gap_mm: f64, clearance_mm: f64) -> Result<(), String> {
    let mut sorted: Vec<&BlockPlace> = blocks.iter().collect();
    sorted.sort_by(|a, b| a.s_mm[0].total_cmp(&b.s_mm[0]));
    for w in sorted.windows(2) {
        let apart = w[1].s_mm[0] - w[0].s_mm[1];
        // Two blocks either side of one bolt keep the gap; others the clearance.
        let need = if w[0].node == w[1].node {
            gap_mm
        } else {
            clearance_mm
        };
        if apart < need - 1e-6 {
            return Err(format!(
                "blocks {} at {} and {} at {} on {} are {apart:.2} mm apart, need {need} mm",
                w[0].part, w[0].node, w[1].part, w[1].node, w[0].slat
            ));
        }
    }
    Ok(())
}

/// Block places by (strip, level, joint node, side) as (distance of the near end from the
/// joint, length) in mm, from the plans of the first twins, so that both twins of a lamella
/// are marked for the same blocks.
pub type Marks = BTreeMap<(String, String, String, i8), (f64, f64)>;

/// The [`Marks`] of `blocks` (whose first twins are looked up in `slats`).
pub fn marks(blocks: &[BlockPlace], slats: &[Slat]) -> Marks {
    keyed(blocks, slats, |b| (b.near_mm, b.length_mm))
}

/// The block part ID of every block place, under the keys of [`Marks`].
pub fn part_ids(
    blocks: &[BlockPlace],
    slats: &[Slat],
) -> BTreeMap<(String, String, String, i8), String> {
    keyed(blocks, slats, |b| b.part.clone())
}

fn keyed<T>(
    blocks: &[BlockPlace],
    slats: &[Slat],
    value: impl Fn(&BlockPlace) -> T,
) -> BTreeMap<(String, String, String, i8), T> {
    let by_id: BTreeMap<&str, &Slat> = slats.iter().map(|s| (s.id.as_str(), s)).collect();
    blocks
        .iter()
        .filter_map(|b| {
            let s = by_id.get(b.slat.as_str())?;
            Some((
                (s.strip.clone(), s.level.clone(), b.node.clone(), b.side),
                value(b),
            ))
        })
        .collect()
}

/// Clear space kept between a block's engraved ID and the block's mark lines (mm), as for
/// every engraved label.
const MARK_TEXT_CLEARANCE_MM: f64 = 5.0;

/// Smallest engraved block ID (mm of text height); a block too short for it gets none.
const MIN_MARK_TEXT_MM: f64 = 2.5;

/// The engraved block part ID `block` centred between a block's mark lines (centre `mid_mm`
/// along the slat, `len_mm` long, on a slat `width_mm` wide), so that the assembler can
/// tell the block types apart at the bench: at most `height_mm` high and kept
/// [`MARK_TEXT_CLEARANCE_MM`] inside the lines. `None` for a block too short for it.
pub fn mark_text(
    block: &str,
    mid_mm: f64,
    len_mm: f64,
    width_mm: f64,
    height_mm: f64,
) -> Option<crate::parts::Mark> {
    if block.is_empty() {
        return None;
    }
    let per_mm = crate::font::text_width(block, 1.0);
    let room = len_mm - 2.0 * MARK_TEXT_CLEARANCE_MM;
    let h = height_mm
        .min(room / per_mm)
        .min(width_mm - 2.0 * MARK_TEXT_CLEARANCE_MM);
    if !(h >= MIN_MARK_TEXT_MM) {
        return None;
    }
    Some(crate::parts::Mark::Text {
        at: [mid_mm - 0.5 * per_mm * h, 0.5 * (width_mm - h)],
        height_mm: h,
        text: block.to_string(),
    })
}

/// What the build notes of the blocks: how the bolts fit between them, the block lengths in
/// use, and how the blocks are screwed (which twin the screws go in from, and how far they
/// reach into the other one; `slat_mm` the twins' thickness). None without blocks.
pub fn notes(t: &crate::template::Template, blocks: &[BlockPlace], slat_mm: f64) -> Vec<String> {
    let mut notes = Vec::new();
    if blocks.is_empty() {
        return notes;
    }
    let a = &t.lamellas.a;
    let fit = match a.bolt_fit {
        crate::template::BoltFit::Tight => "a tight fit by design: the gap locates the bolt",
        crate::template::BoltFit::Clearance => "with clearance",
    };
    notes.push(format!(
        "the {} bolts run in {} x {} mm gaps between the twin slats and their blocks, {fit}",
        t.hardware.node_bolt.thread, a.twin_gap_mm, a.twin_gap_mm
    ));
    let lengths: std::collections::BTreeSet<u32> =
        blocks.iter().map(|b| b.length_mm.round() as u32).collect();
    if lengths.len() > 1 {
        notes.push(format!(
            "coupling blocks are cut to {} mm where neighbouring joints leave no room for two \
             {} mm blocks and {} mm between them (schedules/blocks.csv)",
            lengths
                .iter()
                .map(|l| l.to_string())
                .collect::<Vec<_>>()
                .join("/"),
            a.block_length_mm,
            a.block_clearance_mm
        ));
    }
    notes.push(
        "each block's part ID is engraved between its two marks on both twins, where the \
         block is long enough for the text"
            .into(),
    );
    if let Some(fx) = &t.hardware.fixings {
        let bite = fx.screw_length_mm - slat_mm - a.twin_gap_mm;
        notes.push(format!(
            "blocks are glued on both faces and held by {} screws each ({}), driven from the \
             outer face of the first twin (-B1, -T1) through it and the block, {bite:.0} mm \
             into the second twin and {:.0} mm short of its outer face",
            fx.screws_per_block,
            fx.screw,
            slat_mm - bite
        ));
    }
    notes
}
