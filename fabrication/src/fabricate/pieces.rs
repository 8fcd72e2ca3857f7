//! Building blocks of the parts: slat and block parts, labels, splits, board lengths.

use crate::parts::{Grain, Mark, Part, PartKind, rectangle, slat_blank};
use crate::slats::Slat;

use crate::template::Template;

/// Clearance of an engraved label from the outline and from every hole (mm).
const LABEL_CLEARANCE_MM: f64 = 1.0;

/// Engraves the part's ID where it stays on the part and off its holes: the first place from
/// the left, along the mid-height line (then at a quarter and an eighth from either edge), where the
/// text box with `LABEL_CLEARANCE_MM` all round lies inside the outline and clear of every
/// hole; as high as `height` allows, shrinking to a quarter of it on small parts. (Engraving
/// over a drill hole, or past the blank onto its neighbour, is scrap or a wrong label.)
pub(super) fn label(part: &mut Part, height: f64) {
    let b = part.bbox();
    let text = part.id.clone();
    let c = LABEL_CLEARANCE_MM;
    let inside = |x: f64, y: f64| point_in_outline(&part.outline, x, y);
    let fits = |x: f64, y: f64, h: f64| {
        let w = crate::font::text_width(&text, h);
        let (x0, y0, x1, y1) = (x - c, y - c, x + w + c, y + h + c);
        let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
        corners.iter().all(|&(px, py)| inside(px, py))
            && part.holes.iter().all(|hl| {
                // Distance from the hole's centre to the box.
                let dx = (x0 - hl.x_mm).max(0.0).max(hl.x_mm - x1);
                let dy = (y0 - hl.y_mm).max(0.0).max(hl.y_mm - y1);
                dx.hypot(dy) > 0.5 * hl.diameter_mm
            })
    };
    let mut h = height.min(0.5 * (b[3] - b[1]));
    while h >= 0.25 * height {
        for frac in [0.5, 0.25, 0.75, 0.125, 0.875] {
            let y = b[1] + frac * (b[3] - b[1]) - 0.5 * h;
            let mut x = b[0] + c;
            while x < b[2] {
                if fits(x, y, h) {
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

/// Splits a slat (datum to datum plus the overhang at its start and end) into pieces no longer than
/// `usable` mm, cutting midway between two features: the positions along the slat (from the
/// first feature) where it is cut.
pub(super) fn split_points(
    slat: &Slat,
    overhang: [f64; 2],
    usable: f64,
    splice: f64,
) -> Option<Vec<f64>> {
    let total = slat.length_mm + overhang[0] + overhang[1];
    if total <= usable {
        return Some(Vec::new());
    }
    let s: Vec<f64> = slat.features.iter().map(|f| f.s_mm).collect();
    let mut cuts = Vec::new();
    let mut start = -overhang[0];
    loop {
        if slat.length_mm + overhang[1] - start <= usable {
            return Some(cuts);
        }
        // The last feature gap whose midpoint keeps the piece within the board.
        let limit = start + usable - 0.5 * splice;
        let cut = s
            .windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .filter(|&m| m > start + 0.5 * splice && m <= limit)
            .fold(None, |_, m| Some(m))?;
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
