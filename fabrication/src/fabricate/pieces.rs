//! Building blocks of the parts: slat and block parts, labels, splits, board lengths.

use crate::parts::{Grain, Mark, Part, PartKind, rectangle, slat_blank};
use crate::slats::Slat;

use crate::FabricationError;
use crate::pipeline::StripSet;
use crate::template::Template;

/// Clearance of an engraved label from the cut edge, every hole and every marked line (mm):
/// engraving nearer the edge is lost to the kerf and the edge's break-out, and text over a
/// mark reads as neither.
pub const LABEL_CLEARANCE_MM: f64 = 5.0;

/// The clearance on a part too small for [`LABEL_CLEARANCE_MM`] (mm).
const SMALL_PART_CLEARANCE_MM: f64 = 1.0;

/// Whether the segment `a`–`b` meets the box `[x0, y0, x1, y1]` (Liang–Barsky clipping).
fn segment_meets_box(a: [f64; 2], b: [f64; 2], bx: [f64; 4]) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-d[0], a[0] - bx[0]),
        (d[0], bx[2] - a[0]),
        (-d[1], a[1] - bx[1]),
        (d[1], bx[3] - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    t0 <= t1
}

/// Engraves the part's ID where it stays on the part, off its holes and off its marked lines:
/// the first place from the left, along the mid-height line (then at a quarter and an eighth
/// from either edge), where the text box with `LABEL_CLEARANCE_MM` all round lies inside the
/// outline and clear of every hole and line; as high as `height` allows, shrinking to a
/// quarter of it on small parts, and with `SMALL_PART_CLEARANCE_MM` where even that does not
/// fit. (Engraving over a drill hole or a block mark, or past the blank onto its neighbour,
/// is a wrong label.)
pub(super) fn label(part: &mut Part, height: f64) {
    let b = part.bbox();
    let text = part.id.clone();
    let inside = |x: f64, y: f64| point_in_outline(&part.outline, x, y);
    let fits = |x: f64, y: f64, h: f64, c: f64| {
        let w = crate::font::text_width(&text, h);
        let (x0, y0, x1, y1) = (x - c, y - c, x + w + c, y + h + c);
        let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
        corners.iter().all(|&(px, py)| inside(px, py))
            // A notch (a half-lap slot) may reach into the box between its corners.
            && part
                .outline
                .iter()
                .all(|v| !(v.x_mm > x0 && v.x_mm < x1 && v.y_mm > y0 && v.y_mm < y1))
            && part.holes.iter().all(|hl| {
                // Distance from the hole's centre to the box.
                let dx = (x0 - hl.x_mm).max(0.0).max(hl.x_mm - x1);
                let dy = (y0 - hl.y_mm).max(0.0).max(hl.y_mm - y1);
                dx.hypot(dy) > 0.5 * hl.diameter_mm
            })
            && part.marks.iter().all(|m| match m {
                Mark::Line { a, b } => !segment_meets_box(*a, *b, [x0, y0, x1, y1]),
                // Another engraved text (a block's ID between its marks): boxes apart.
                Mark::Text {
                    at,
                    height_mm,
                    text,
                } => {
                    let w = crate::font::text_width(text, *height_mm);
                    at[0] + w < x0 || at[0] > x1 || at[1] + height_mm < y0 || at[1] > y1
                }
                Mark::Note { .. } | Mark::Joint { .. } => true,
            })
    };
    for c in [LABEL_CLEARANCE_MM, SMALL_PART_CLEARANCE_MM] {
        let mut h = height.min(0.5 * (b[3] - b[1]));
        while h >= 0.25 * height {
            for frac in [0.5, 0.25, 0.75, 0.125, 0.875] {
                let y = b[1] + frac * (b[3] - b[1]) - 0.5 * h;
                let mut x = b[0] + c;
                while x < b[2] {
                    if fits(x, y, h, c) {
                        part.marks.push(Mark::Text {
                            at: [x, y],
                            height_mm: h,
                            text,
                        });
                        return;
                    }
                    x += 1.0;
                }
            }
            h *= 0.8;
        }
    }
    // No free place (not met on the built-in scenarios): the ID at the left, centred.
    let h = height.min(0.5 * (b[3] - b[1]));
    part.marks.push(Mark::Text {
        at: [b[0] + h, b[1] + 0.5 * (b[3] - b[1] - h)],
        height_mm: h,
        text,
    });
}

/// Whether `(x, y)` lies inside the outline's polygon (its vertices; arcs taken as chords).
fn point_in_outline(outline: &[crate::parts::Vertex], x: f64, y: f64) -> bool {
    let n = outline.len();
    let mut inside = false;
    for k in 0..n {
        let (a, b) = (&outline[k], &outline[(k + 1) % n]);
        if (a.y_mm > y) != (b.y_mm > y) {
            let t = (y - a.y_mm) / (b.y_mm - a.y_mm);
            if x < a.x_mm + t * (b.x_mm - a.x_mm) {
                inside = !inside;
            }
        }
    }
    inside
}

pub(super) fn family_of(strip: &str) -> String {
    strip.split('-').nth(1).unwrap_or("X").to_string()
}

/// Longest usable board length for a material and thickness (mm).
pub(super) fn usable_length(t: &Template, material: &str, thickness: f64) -> Option<f64> {
    t.stock
        .boards
        .iter()
        .filter(|b| b.material == material && (b.thickness_mm - thickness).abs() < 1e-9)
        .map(|b| b.length_mm - 2.0 * t.nesting.sheet_margin_mm)
        .fold(None, |m: Option<f64>, l| Some(m.map_or(l, |m| m.max(l))))
}

/// A slat part from a flat slat (datum at its first feature).
#[allow(clippy::too_many_arguments)]
pub(super) fn slat_part(
    id: String,
    slat: &Slat,
    material: &str,
    overhang: f64,
    length: f64,
    cuts: [f64; 2],
    kind: PartKind,
    grain: Grain,
) -> Part {
    let (outline, datum) = slat_blank(length, slat.width_mm, overhang, cuts);
    Part {
        id,
        kind,
        family: family_of(&slat.strip),
        level: slat.level.clone(),
        material: material.to_string(),
        thickness_mm: slat.thickness_mm,
        outline,
        holes: Vec::new(),
        marks: Vec::new(),
        grain,
        quantity: 1,
        source: slat.id.clone(),
        datum_x_mm: datum,
        length_mm: length + 2.0 * overhang,
        width_mm: slat.width_mm,
        end_cuts_deg: cuts,
        span_s_mm: None,
        nested: true,
    }
}

/// Overhang (mm) of `slat` beyond its first and last feature: `base` along the axis; for a
/// slat with an end hole of diameter `end_hole_mm`, the hole keeps the clear distance of a
/// square end at right angles to an angled cut (the overhang along the axis grows by
/// 1 / cos θ), and the cut's far corner stays two hole widths beyond the hole's centre: the 3D
/// model's straight piece around the hole (its radius and 3 mm) must end inside the cut, the
/// ruling's lean included. A slat end with no feature (an edge lamella cut on a neighbouring
/// boundary) ends where its strip does.
pub(super) fn end_overhang(slat: &Slat, base: f64, end_hole_mm: Option<f64>) -> [f64; 2] {
    let bare = |s_mm: f64| slat.features.iter().all(|f| (f.s_mm - s_mm).abs() > 1e-3);
    let reach = |k: usize| {
        let ang = slat.end_cuts[k].angle_deg.to_radians();
        match end_hole_mm {
            Some(d) if ang.cos() > 0.0 => {
                (base / ang.cos()).max(0.5 * slat.width_mm * ang.tan().abs() + 2.0 * d)
            }
            _ => base,
        }
    };
    [
        if bare(0.0) { 0.0 } else { reach(0) },
        if bare(slat.length_mm) { 0.0 } else { reach(1) },
    ]
}

/// [`end_overhang`] of a double A slat whose end blocks run `base` mm past its end joints:
/// a slanted end cut comes nearer a block, which spans the slat's width, by half the width
/// times the cut's tangent at one edge, so that end reaches that much further.
pub(super) fn block_end_overhang(slat: &Slat, base: f64) -> [f64; 2] {
    let mut out = end_overhang(slat, base, None);
    for (k, o) in out.iter_mut().enumerate() {
        if *o > 0.0 {
            *o += 0.5 * slat.width_mm * slat.end_cuts[k].angle_deg.to_radians().tan().abs();
        }
    }
    out
}

/// Where `slat`, with `overhang` (mm) beyond its first and last feature, is cut into pieces
/// that fit the longest `mat` board (splice positions from its datum, empty when it fits),
/// with a warning for every end planned on a plane that was too steep to cut along.
pub(super) fn cut_plan(
    t: &Template,
    set: &StripSet,
    slat: &Slat,
    mat: &str,
    overhang: [f64; 2],
    warnings: &mut Vec<String>,
) -> Result<Vec<f64>, FabricationError> {
    let usable =
        usable_length(t, mat, slat.thickness_mm).ok_or_else(|| FabricationError::Part {
            part: slat.id.clone(),
            message: format!("no {mat} stock {} mm thick", slat.thickness_mm),
        })?;
    // End cuts lengthen the blank beyond its axis length by up to width·|tan θ|.
    let lean = slat.width_mm
        * slat
            .end_cuts
            .iter()
            .map(|c| c.angle_deg.to_radians().tan().abs())
            .fold(0.0, f64::max);
    let usable = usable - lean;
    // Ends planned on a plane (the web's boundary, an edge lamella's neighbour) that could
    // not be cut along it.
    let planned = set.end_planes.get(&slat.strip);
    for c in &slat.end_cuts {
        let Some((plane, deg)) = &c.too_steep else {
            continue;
        };
        if planned.is_some_and(|ps| ps.iter().any(|p| &p.label == plane)) {
            let deg = *deg;
            warnings.push(format!(
                "slat {}: its {} end meets the plane it ends on at {deg:.1}° from square, \
                 too steep to cut along (more than {}°): it is cut square, and its corners \
                 miss the plane by up to {:.0} mm",
                slat.id,
                c.end,
                crate::slats::MAX_END_CUT_DEG,
                0.5 * slat.width_mm * deg.to_radians().tan().abs()
            ));
        }
    }
    let total = slat.length_mm + overhang[0] + overhang[1];
    if t.stock.allow_splice {
        // The second slat of a double lamella is cut a splice plate's length earlier than the
        // first, so the two butt joints of one lamella do not fall at the same station.
        let stagger = if slat.role.twin == Some(1) {
            t.stock.splice_length_mm
        } else {
            0.0
        };
        split_points(
            slat,
            overhang,
            usable,
            t.stock.splice_length_mm,
            stagger,
            0.5,
        )
        .ok_or_else(|| FabricationError::Part {
            part: slat.id.clone(),
            message: format!(
                "{:.0} mm cannot be split between its features into pieces of at \
                 most {usable:.0} mm",
                total
            ),
        })
    } else if total > usable {
        Err(FabricationError::Part {
            part: slat.id.clone(),
            message: format!(
                "{:.0} mm is longer than every {mat} board ({usable:.0} mm usable) \
             and the template forbids splices",
                total
            ),
        })
    } else {
        Ok(Vec::new())
    }
}

/// The pieces of `slat` between `cuts` (see [`cut_plan`]), with `overhang` beyond its end
/// features: blanks with their datum and span set, the slat's end cuts at its two ends and
/// square ends at the splices, `-p1`, `-p2`, ... after the slat ID when there are several.
pub(super) fn slat_pieces(
    slat: &Slat,
    mat: &str,
    grain: Grain,
    overhang: [f64; 2],
    cuts: &[f64],
) -> Vec<Part> {
    let mut bounds = vec![-overhang[0]];
    bounds.extend(cuts.iter().copied());
    bounds.push(slat.length_mm + overhang[1]);
    let n_pieces = bounds.len() - 1;
    (0..n_pieces)
        .map(|k| {
            let (s0, s1) = (bounds[k], bounds[k + 1]);
            let id = if n_pieces > 1 {
                format!("{}-p{}", slat.id, k + 1)
            } else {
                slat.id.clone()
            };
            let end_cuts = [
                if k == 0 {
                    slat.end_cuts[0].angle_deg
                } else {
                    0.0
                },
                if k + 1 == n_pieces {
                    slat.end_cuts[1].angle_deg
                } else {
                    0.0
                },
            ];
            let mut p = slat_part(id, slat, mat, 0.0, s1 - s0, end_cuts, PartKind::Slat, grain);
            // slat_blank puts x = 0 of the piece at its start (axis): the slat datum is at
            // x = −s0 from there.
            p.datum_x_mm -= s0;
            p.span_s_mm = Some([s0, s1]);
            p
        })
        .collect()
}

/// Splits a slat (datum to datum plus the overhang at its start and end) into pieces no longer than
/// `usable` mm, cutting between two features at the fraction `at` of their gap from the first
/// (0.5: midway): the positions along the slat (from the first feature) where it is cut.
/// Each cut is the last one the board allows; with `stagger`, at least that far before the
/// unstaggered cut where the features allow it (a twin slat's butts away from its twin's).
pub(super) fn split_points(
    slat: &Slat,
    overhang: [f64; 2],
    usable: f64,
    splice: f64,
    stagger: f64,
    at: f64,
) -> Option<Vec<f64>> {
    let total = slat.length_mm + overhang[0] + overhang[1];
    if total <= usable {
        return Some(Vec::new());
    }
    let s: Vec<f64> = slat.features.iter().map(|f| f.s_mm).collect();
    // Where the unstaggered cuts fall (the twin's, whose features sit at nearly the same
    // places): each staggered cut stays `stagger` before its counterpart.
    let plain = if stagger > 0.0 {
        split_points(slat, overhang, usable, splice, 0.0, at)
    } else {
        None
    };
    let mut cuts: Vec<f64> = Vec::new();
    let mut start = -overhang[0];
    loop {
        if slat.length_mm + overhang[1] - start <= usable {
            return Some(cuts);
        }
        // The last feature gap whose midpoint keeps the piece within the board.
        let limit = start + usable - 0.5 * splice;
        let last_within = |limit: f64| {
            s.windows(2)
                .map(|w| w[0] + at * (w[1] - w[0]))
                .filter(|&m| m > start + 0.5 * splice && m <= limit)
                .fold(None, |_, m| Some(m))
        };
        let staggered = plain
            .as_ref()
            .and_then(|p| p.get(cuts.len()))
            .map_or(limit - stagger, |&c| (c - stagger).min(limit));
        let cut = last_within(staggered).or_else(|| last_within(limit))?;
        cuts.push(cut);
        start = cut;
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn block_part(
    id: String,
    kind: PartKind,
    material: &str,
    thickness: f64,
    l: f64,
    w: f64,
    quantity: u32,
    grain: Grain,
) -> Part {
    Part {
        id: id.clone(),
        kind,
        family: "hardware".into(),
        level: String::new(),
        material: material.to_string(),
        thickness_mm: thickness,
        outline: rectangle(l, w),
        holes: Vec::new(),
        marks: Vec::new(),
        grain,
        quantity,
        source: id,
        datum_x_mm: 0.0,
        length_mm: l,
        width_mm: w,
        end_cuts_deg: [0.0, 0.0],
        span_s_mm: None,
        nested: true,
    }
}

/// The splice plate of a template's A section: as long as `stock.splice_length_mm`, one per
/// split of a slat, labelled.
pub(super) fn splice_part(
    t: &Template,
    a_sec: &crate::template::Section,
    count: u32,
    grain: Grain,
) -> Part {
    let mut p = block_part(
        format!("{}-SPL", t.scenario.id_prefix),
        PartKind::SplicePlate,
        &a_sec.material,
        a_sec.thickness_mm,
        t.stock.splice_length_mm,
        a_sec.width_mm,
        count,
        grain,
    );
    label(&mut p, t.output.label_height_mm);
    p
}

/// Hole diameter (mm, rounded up to 0.5 mm, at least `hole_d`) that lets the bolts through
/// edge slat `slat` where they cross it off square (their `axes`), and the largest tilt
/// (degrees).
/// A bolt follows its A lamella's node axis (the web normal), while a band standing square
/// to its boundary plane has the plane curve's principal normal as its face normal: a bolt
/// of diameter d tilted by θ through a board of thickness h needs d / cos θ + h · tan θ,
/// plus the clearance of a square hole.
pub(super) fn edge_hole_mm(
    set: &StripSet,
    slat: &crate::slats::Slat,
    axes: &super::stacks::Axes,
    hole_d: f64,
    t: &Template,
) -> (f64, f64) {
    let Some(strip) = set.strips.iter().find(|s| s.id == slat.strip) else {
        return (hole_d, 0.0);
    };
    let bolt_d = t
        .hardware
        .mid_bolt
        .as_ref()
        .unwrap_or(&t.hardware.node_bolt)
        .diameter_mm();
    let mut tilt: f64 = 0.0;
    for f in &slat.features {
        if let (Some(a), Some(frame)) = (axes.get(&f.node), strip.side_frame(f.t)) {
            let c = a.normal.normalize().dot(&frame.across).abs().min(1.0);
            tilt = tilt.max(c.acos());
        }
    }
    let deg = tilt.to_degrees();
    let d = super::bolt_rows::leaning_hole_mm(bolt_d, hole_d, slat.thickness_mm, deg);
    (d, deg)
}
