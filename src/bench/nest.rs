//! The nesting table of `lamella bench`: the strip-packing reference instance and both
//! scenarios' nests, with utilization and time (measured, not asserted).
//!
//! Reference instance (the issue's): 45 slats of 80 mm with lengths drawn evenly from
//! 0.6–4 m (fixed seed) in a 1220 mm wide strip; the strip-packing density is Σ part area /
//! (strip width × used length). Our nester fills sheets of a given length, so the used length
//! is found by bisection on the sheet length (the shortest on which one sheet takes every
//! slat), to 1 mm. Run with no gap and no margin (the reference's setting) and with the roof
//! template's 6 mm gap and 10 mm margin.

use lamella_fabrication::nest::{NestOptions, Sheet, SheetType, nest};
use lamella_fabrication::parts::{Grain, Part, PartKind, rectangle};

use crate::error::CliError;

/// Strip width of the reference instance (mm).
const STRIP_WIDTH_MM: f64 = 1220.0;

/// The reference slats: `n` parts of 80 mm × 600–4000 mm (xorshift, fixed seed).
fn reference_slats(n: usize) -> Vec<Part> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|k| {
            let l = (600.0 + 3400.0 * next()).round();
            let id = format!("REF-{:02}", k + 1);
            Part {
                id: id.clone(),
                kind: PartKind::Slat,
                family: "A1".into(),
                level: String::new(),
                material: "bamboo".into(),
                thickness_mm: 8.0,
                outline: rectangle(l, 80.0),
                holes: Vec::new(),
                marks: Vec::new(),
                grain: Grain::AlongX,
                quantity: 1,
                source: id,
                datum_x_mm: 0.0,
                length_mm: l,
                width_mm: 80.0,
                end_cuts_deg: [0.0, 0.0],
                span_s_mm: None,
                nested: true,
            }
        })
        .collect()
}

/// Largest x any placed outline reaches on `sheet` (mm).
fn used_length_mm(parts: &[Part], sheet: &Sheet) -> f64 {
    sheet
        .placed
        .iter()
        .flat_map(|p| {
            parts[p.part]
                .outline
                .iter()
                .map(move |v| p.apply(v.x_mm, v.y_mm).0)
        })
        .fold(0.0, f64::max)
}

/// The shortest strip (to 1 mm) on which one sheet takes every part, and that nest.
fn strip_pack(parts: &[Part], o: &NestOptions) -> Result<(f64, Sheet), CliError> {
    let total: f64 = parts.iter().map(|p| p.length_mm).sum::<f64>() + 2.0 * o.sheet_margin_mm;
    let longest = parts.iter().map(|p| p.length_mm).fold(0.0, f64::max);
    let one = |len: f64| -> Result<Option<Sheet>, CliError> {
        let stock = [SheetType {
            material: "bamboo".into(),
            thickness_mm: 8.0,
            length_mm: len,
            width_mm: STRIP_WIDTH_MM,
        }];
        let mut sheets = nest(parts, &stock, o, "REF")?;
        Ok((sheets.len() == 1).then(|| sheets.remove(0)))
    };
    let (mut lo, mut hi) = (longest + 2.0 * o.sheet_margin_mm, total.max(longest) + 1.0);
    let mut best = one(hi)?.ok_or_else(|| CliError::Input("reference slats do not fit".into()))?;
    while hi - lo > 1.0 {
        let mid = 0.5 * (lo + hi);
        match one(mid)? {
            Some(s) => {
                hi = mid;
                best = s;
            }
            None => lo = mid,
        }
    }
    Ok((used_length_mm(parts, &best), best))
}

/// Prints the nesting table.
pub fn nest_table(repeat: usize) -> Result<(), CliError> {
    crate::outln!("");
    crate::outln!(
        "{:<34} {:>6} {:>10} {:>10} {:>8} {:>9}",
        "nesting",
        "parts",
        "used",
        "bound",
        "util %",
        "ms"
    );
    let parts = reference_slats(45);
    let area: f64 = parts.iter().map(Part::area_mm2).sum();
    for (label, o) in [
        (
            "reference 45 slats, no gap",
            NestOptions::new(0.0, 0.0, 0.0),
        ),
        ("reference 45 slats, 6 mm gap", NestOptions::default()),
    ] {
        let mut best = f64::INFINITY;
        let mut used = 0.0;
        for _ in 0..repeat.max(1) {
            let start = std::time::Instant::now();
            let (u, _) = strip_pack(&parts, &o)?;
            best = best.min(start.elapsed().as_secs_f64());
            used = u;
        }
        // The strip's bound: Σ area / width, the shortest length any packing could have.
        crate::outln!(
            "{:<34} {:>6} {:>10} {:>10} {:>8.1} {:>9.1}",
            label,
            parts.len(),
            format!("{used:.0} mm"),
            format!("{:.0} mm", area / STRIP_WIDTH_MM),
            100.0 * area / (STRIP_WIDTH_MM * used),
            best * 1e3
        );
    }
    for name in ["bamboo-roof", "steel-glass-facade"] {
        let t = lamella_fabrication::scenario::load_template(name)?;
        let web = lamella_fabrication::pipeline::strip_web(&t)?;
        let set =
            lamella_fabrication::pipeline::strips_and_slats(&web, Some(&t), &Default::default())?;
        let fab = lamella_fabrication::fabricate::fabricate(&t, &set)?;
        let mut best = f64::INFINITY;
        let mut sheets = Vec::new();
        for _ in 0..repeat.max(1) {
            let start = std::time::Instant::now();
            sheets = lamella_fabrication::nest::nest_for(&t, &fab.parts)?;
            best = best.min(start.elapsed().as_secs_f64());
        }
        let pieces: u32 = sheets.iter().map(|s| s.placed.len() as u32).sum();
        let (utilization, bound) =
            lamella_fabrication::nest::utilization_and_bound(&fab.parts, &sheets);
        crate::outln!(
            "{:<34} {:>6} {:>10} {:>10} {:>8.1} {:>9.1}",
            name,
            pieces,
            format!("{} sheets", sheets.len()),
            format!("{:.1} %", 100.0 * bound),
            100.0 * utilization,
            best * 1e3
        );
    }
    Ok(())
}
