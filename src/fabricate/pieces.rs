//! Building blocks of the parts: slat and block parts, labels, splits, board lengths.

use lamella_fabrication::parts::{Grain, Mark, Part, PartKind, rectangle, slat_blank};
use lamella_fabrication::slats::Slat;

use crate::template::Template;

pub(super) fn label(part: &mut Part, height: f64) {
    let b = part.bbox();
    let h = height.min(0.5 * (b[3] - b[1]));
    part.marks.push(Mark::Text {
        at: [
            b[0] + 0.5 * (b[2] - b[0]).min(3.0 * h).max(h),
            b[1] + 0.5 * (b[3] - b[1] - h),
        ],
        height_mm: h,
        text: part.id.clone(),
    });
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
