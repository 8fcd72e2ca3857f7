//! Property tests of the nesting on random convex parts (slat blanks with slanted ends):
//! every copy is placed exactly once, inside the sheet's margins, and no two placed outlines
//! come closer than the part gap. Checked here by separating axes on the placed polygons,
//! not by the nesting's own validator.

use lamella_fabrication::nest::{NestOptions, SheetType, nest};
use lamella_fabrication::parts::{Grain, Part, PartKind, Vertex};
use proptest::prelude::*;

/// A blank `l × w` whose ends lean by `lean_mm` (a parallelogram, counter-clockwise).
fn blank(k: usize, l: f64, w: f64, lean_mm: f64, quantity: u32) -> Part {
    let id = format!("P-{k:02}");
    let s = (-lean_mm).max(0.0);
    let outline = vec![
        Vertex::new(s, 0.0),
        Vertex::new(s + l, 0.0),
        Vertex::new(s + l + lean_mm, w),
        Vertex::new(s + lean_mm, w),
    ];
    Part {
        id: id.clone(),
        kind: PartKind::Slat,
        family: "A1".into(),
        level: String::new(),
        material: "bamboo".into(),
        thickness_mm: 8.0,
        outline,
        holes: Vec::new(),
        marks: Vec::new(),
        grain: Grain::AlongX,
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

/// The distance between two convex polygons: 0 where they overlap (some edge normal of
/// either separates them, else they overlap), else the least distance from a vertex of one
/// to an edge of the other.
fn gap(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    let mut separated = false;
    for poly in [a, b] {
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let (nx, ny) = (q.1 - p.1, p.0 - q.0);
            let proj = |s: &[(f64, f64)]| {
                s.iter()
                    .map(|v| v.0 * nx + v.1 * ny)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                        (lo.min(x), hi.max(x))
                    })
            };
            let (a0, a1) = proj(a);
            let (b0, b1) = proj(b);
            separated |= b0 > a1 || a0 > b1;
        }
    }
    if !separated {
        return 0.0;
    }
    let to_segment = |v: (f64, f64), p: (f64, f64), q: (f64, f64)| {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((v.0 - p.0) * dx + (v.1 - p.1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (v.0 - p.0 - t * dx).hypot(v.1 - p.1 - t * dy)
    };
    let mut best = f64::INFINITY;
    for (u, w) in [(a, b), (b, a)] {
        for &v in u {
            for k in 0..w.len() {
                best = best.min(to_segment(v, w[k], w[(k + 1) % w.len()]));
            }
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_copy_is_placed_once_inside_the_margins_and_apart(
        dims in prop::collection::vec(
            (100.0f64..2400.0, 30.0f64..300.0, -60.0f64..60.0, 1u32..4), 1..14)
    ) {
        let parts: Vec<Part> = dims
            .iter()
            .enumerate()
            .map(|(k, &(l, w, lean, q))| blank(k, l, w, lean, q))
            .collect();
        let stock = [SheetType {
            material: "bamboo".into(),
            thickness_mm: 8.0,
            length_mm: 2500.0,
            width_mm: 1250.0,
        }];
        let o = NestOptions::default();
        let sheets = nest(&parts, &stock, &o, "T").expect("every blank fits the sheet");
        let mut copies = vec![0u32; parts.len()];
        let mut judged_pairs = 0usize;
        for s in &sheets {
            let polys: Vec<Vec<(f64, f64)>> = s
                .placed
                .iter()
                .map(|pl| {
                    parts[pl.part]
                        .outline
                        .iter()
                        .map(|v| pl.apply(v.x_mm, v.y_mm))
                        .collect()
                })
                .collect();
            for (pl, poly) in s.placed.iter().zip(&polys) {
                copies[pl.part] += 1;
                for &(x, y) in poly {
                    let m = o.sheet_margin_mm - 1e-6;
                    prop_assert!(x >= m && x <= s.stock.length_mm - m, "{} x {x}", s.id);
                    prop_assert!(y >= m && y <= s.stock.width_mm - m, "{} y {y}", s.id);
                }
            }
            for a in 0..polys.len() {
                for b in a + 1..polys.len() {
                    let g = gap(&polys[a], &polys[b]);
                    prop_assert!(g >= o.part_gap_mm - 1e-6, "{}: gap {g} mm", s.id);
                    judged_pairs += 1;
                }
            }
        }
        for (p, n) in parts.iter().zip(&copies) {
            prop_assert_eq!(*n, p.quantity, "{}", p.id);
        }
        // Pairs judged on every sheet with two parts or more.
        let want: usize = sheets.iter().map(|s| s.placed.len() * s.placed.len().saturating_sub(1) / 2).sum();
        prop_assert_eq!(judged_pairs, want);
    }
}

#[test]
fn the_gap_of_two_squares_is_their_distance() {
    let sq = |x: f64| vec![(x, 0.0), (x + 1.0, 0.0), (x + 1.0, 1.0), (x, 1.0)];
    assert!((gap(&sq(0.0), &sq(3.0)) - 2.0).abs() < 1e-12);
    assert_eq!(gap(&sq(0.0), &sq(0.5)), 0.0);
}
