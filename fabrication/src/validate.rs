//! Invariant checks of the part and sheet models: what a writer receives can be cut as drawn.
//!
//! [`Part::validate`] and [`validate_sheet`] run behind `debug_assert!`-style checks in
//! [`crate::nest::nest`], where parts enter the nesting and sheets are made, so every debug
//! build and test run checks every part of both scenarios; tests call them directly too.

use thiserror::Error;

use crate::nest::{NestOptions, Sheet};
use crate::parts::{Mark, Part, Vertex, distance_to_outline, point_in_polygon, polygon_area};

/// Slack for the comparisons below (mm): the generators place things exactly, the writers round
/// to micrometres.
const SLACK_MM: f64 = 1e-6;

/// A broken invariant, naming the part or sheet.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Defect {
    #[error("part {part}: {message}")]
    Part { part: String, message: String },
    #[error("sheet {sheet}: {message}")]
    Sheet { sheet: String, message: String },
}

fn part_defect(p: &Part, message: String) -> Defect {
    Defect::Part {
        part: p.id.clone(),
        message,
    }
}

/// Whether segments `ab` and `cd` share a point (touching counts).
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    segment_distance(a, b, c, d) <= SLACK_MM
}

/// Distance from `p` to the segment `ab`.
pub fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a[0] + t * dx - p[0]).hypot(a[1] + t * dy - p[1])
}

/// Shortest distance between segments `ab` and `cd` (0 when they cross).
fn segment_distance(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let orient = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

fn edges(outline: &[[f64; 2]]) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
    let n = outline.len();
    (0..n).map(move |k| (outline[k], outline[(k + 1) % n]))
}

fn xy(v: &Vertex) -> [f64; 2] {
    [v.x_mm, v.y_mm]
}

impl Part {
    /// Checks that the part can be cut as drawn: a closed, simple, counter-clockwise outline of
    /// finite points; holes of positive diameter inside it and clear of each other; marked
    /// lines and engraved text on the part.
    pub fn validate(&self) -> Result<(), Defect> {
        let o = &self.outline;
        if o.len() < 3 {
            return Err(part_defect(self, format!("outline of {} points", o.len())));
        }
        if let Some(k) = o
            .iter()
            .position(|v| !(v.x_mm.is_finite() && v.y_mm.is_finite() && v.bulge.is_finite()))
        {
            return Err(part_defect(
                self,
                format!("outline point {k} is not finite"),
            ));
        }
        let area = polygon_area(o);
        if !(area > 0.0) {
            return Err(part_defect(
                self,
                format!("outline area {area} mm² (must be positive, counter-clockwise)"),
            ));
        }
        let pts: Vec<[f64; 2]> = o.iter().map(xy).collect();
        let n = pts.len();
        for i in 0..n {
            for j in i + 2..n {
                if i == 0 && j == n - 1 {
                    continue; // the closing edge meets the first one at vertex 0
                }
                let (a, b) = (pts[i], pts[(i + 1) % n]);
                let (c, d) = (pts[j], pts[(j + 1) % n]);
                if segments_meet(a, b, c, d) {
                    return Err(part_defect(
                        self,
                        format!("outline edges {i} and {j} meet: the outline is not simple"),
                    ));
                }
            }
        }
        for h in &self.holes {
            let r = 0.5 * h.diameter_mm;
            if !(h.x_mm.is_finite() && h.y_mm.is_finite() && r > 0.0 && r.is_finite()) {
                return Err(part_defect(
                    self,
                    format!("hole {} is not a real circle", h.id),
                ));
            }
            if !point_in_polygon(o, h.x_mm, h.y_mm)
                || distance_to_outline(o, h.x_mm, h.y_mm) < r - SLACK_MM
            {
                return Err(part_defect(
                    self,
                    format!(
                        "hole {} (Ø{} mm at {:.3}, {:.3}) is not inside the outline",
                        h.id, h.diameter_mm, h.x_mm, h.y_mm
                    ),
                ));
            }
        }
        for (k, a) in self.holes.iter().enumerate() {
            for b in &self.holes[k + 1..] {
                let d = (a.x_mm - b.x_mm).hypot(a.y_mm - b.y_mm);
                if d < 0.5 * (a.diameter_mm + b.diameter_mm) - SLACK_MM {
                    return Err(part_defect(
                        self,
                        format!("holes {} and {} overlap ({d:.3} mm apart)", a.id, b.id),
                    ));
                }
            }
        }
        for m in &self.marks {
            // A marked line runs on the part (edge to edge at most): off it, it cannot be
            // engraved, and a block marked there would overhang the slat's end.
            if let Mark::Line { a, b } = m {
                let on = |p: &[f64; 2]| {
                    point_in_polygon(o, p[0], p[1]) || distance_to_outline(o, p[0], p[1]) < SLACK_MM
                };
                if !(on(a) && on(b)) {
                    return Err(part_defect(
                        self,
                        format!(
                            "marked line ({:.2}, {:.2})–({:.2}, {:.2}) runs off the part",
                            a[0], a[1], b[0], b[1]
                        ),
                    ));
                }
            }
            if let Mark::Joint { x_mm, id } = m {
                let b = self.bbox();
                if !(*x_mm >= b[0] && *x_mm <= b[2]) {
                    return Err(part_defect(
                        self,
                        format!("joint {id} at x {x_mm:.2} mm lies off the part"),
                    ));
                }
            }
            if let Mark::Text {
                at,
                height_mm,
                text,
            } = m
            {
                if !(*height_mm > 0.0) || !point_in_polygon(o, at[0], at[1]) {
                    return Err(part_defect(
                        self,
                        format!(
                            "text `{text}` at ({:.2}, {:.2}) is not on the part",
                            at[0], at[1]
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Checks a nested sheet: every part inside the margin, and any two parts at least the part gap
/// (plus kerf) apart, measured between their outlines.
pub fn validate_sheet(sheet: &Sheet, parts: &[Part], o: &NestOptions) -> Result<(), Defect> {
    let fail = |message: String| Defect::Sheet {
        sheet: sheet.id.clone(),
        message,
    };
    let m = o.sheet_margin_mm;
    let (lx, ly) = (sheet.stock.length_mm - m, sheet.stock.width_mm - m);
    let mut placed: Vec<(String, Vec<[f64; 2]>, [f64; 4])> = Vec::new();
    for pl in &sheet.placed {
        let part = parts
            .get(pl.part)
            .ok_or_else(|| fail(format!("placement of part index {}", pl.part)))?;
        let pts: Vec<[f64; 2]> = part
            .outline
            .iter()
            .map(|v| {
                let (x, y) = pl.apply(v.x_mm, v.y_mm);
                [x, y]
            })
            .collect();
        let mut b = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for p in &pts {
            b = [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ];
        }
        if b[0] < m - SLACK_MM
            || b[1] < m - SLACK_MM
            || b[2] > lx + SLACK_MM
            || b[3] > ly + SLACK_MM
        {
            return Err(fail(format!(
                "{} (copy {}) leaves the {m} mm margin: [{:.2}, {:.2}, {:.2}, {:.2}]",
                part.id, pl.copy, b[0], b[1], b[2], b[3]
            )));
        }
        placed.push((format!("{} (copy {})", part.id, pl.copy), pts, b));
    }
    let gap = o.part_gap_mm + o.kerf_mm;
    placed.sort_by(|a, b| a.2[0].total_cmp(&b.2[0]));
    for (k, (name_a, pa, ba)) in placed.iter().enumerate() {
        for (name_b, pb, bb) in &placed[k + 1..] {
            if bb[0] > ba[2] + gap {
                break;
            }
            if bb[1] > ba[3] + gap || ba[1] > bb[3] + gap {
                continue;
            }
            let mut d = f64::INFINITY;
            for (a0, a1) in edges(pa) {
                for (b0, b1) in edges(pb) {
                    d = d.min(segment_distance(a0, a1, b0, b1));
                }
            }
            let to_v = |p: &[[f64; 2]], q: &[f64; 2]| {
                let vs: Vec<Vertex> = p.iter().map(|v| Vertex::new(v[0], v[1])).collect();
                point_in_polygon(&vs, q[0], q[1])
            };
            if to_v(pa, &pb[0]) || to_v(pb, &pa[0]) {
                d = 0.0;
            }
            if d < gap - 1e-3 {
                return Err(fail(format!(
                    "{name_a} and {name_b} are {d:.3} mm apart (gap {gap} mm)"
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parts::{Grain, Hole, PartKind, rectangle};

    fn plate(outline: Vec<Vertex>, holes: Vec<(f64, f64, f64)>) -> Part {
        Part {
            id: "T-1".into(),
            kind: PartKind::Spacer,
            family: "hardware".into(),
            level: String::new(),
            material: "steel".into(),
            thickness_mm: 5.0,
            outline,
            holes: holes
                .into_iter()
                .enumerate()
                .map(|(k, (x, y, d))| Hole {
                    id: format!("T-1-H{k:02}"),
                    x_mm: x,
                    y_mm: y,
                    diameter_mm: d,
                    feature: "node".into(),
                })
                .collect(),
            marks: Vec::new(),
            grain: Grain::Free,
            quantity: 1,
            source: String::new(),
            datum_x_mm: 0.0,
            length_mm: 100.0,
            width_mm: 50.0,
            end_cuts_deg: [0.0, 0.0],
            span_s_mm: None,
            nested: true,
        }
    }

    #[test]
    fn a_sound_plate_passes_and_each_defect_is_named() {
        assert_eq!(
            plate(rectangle(100.0, 50.0), vec![(20.0, 25.0, 9.0)]).validate(),
            Ok(())
        );
        let cases = [
            (
                plate(rectangle(100.0, 50.0), vec![(2.0, 25.0, 9.0)]),
                "not inside",
            ),
            (
                plate(
                    rectangle(100.0, 50.0),
                    vec![(20.0, 25.0, 9.0), (25.0, 25.0, 9.0)],
                ),
                "overlap",
            ),
            (
                plate(rectangle(100.0, 50.0).into_iter().rev().collect(), vec![]),
                "area",
            ),
            (
                plate(
                    vec![
                        Vertex::new(0.0, 0.0),
                        Vertex::new(10.0, 10.0),
                        Vertex::new(10.0, 0.0),
                        Vertex::new(0.0, 10.0),
                    ],
                    vec![],
                ),
                "area",
            ),
            (
                plate(rectangle(100.0, 50.0), vec![(20.0, 25.0, 0.0)]),
                "real circle",
            ),
            (
                {
                    let mut p = plate(rectangle(100.0, 50.0), vec![]);
                    p.marks.push(Mark::Line {
                        a: [90.0, 0.0],
                        b: [110.0, 50.0],
                    });
                    p
                },
                "runs off",
            ),
        ];
        let mut judged = 0;
        for (p, fragment) in cases {
            let e = p.validate().expect_err(fragment).to_string();
            assert!(e.contains(fragment) && e.contains("T-1"), "{fragment}: {e}");
            judged += 1;
        }
        assert_eq!(judged, 6);
    }

    #[test]
    fn sheets_with_parts_too_close_or_off_the_margin_are_refused() {
        use crate::nest::{Placed, SheetType};
        let parts = vec![plate(rectangle(100.0, 50.0), vec![])];
        let at = |copy: u32, dx_mm: f64, dy_mm: f64| Placed {
            part: 0,
            copy,
            rotation_deg: 0,
            dx_mm,
            dy_mm,
        };
        let sheet = |placed: Vec<Placed>| Sheet {
            id: "S01".into(),
            stock: SheetType {
                material: "steel".into(),
                thickness_mm: 5.0,
                length_mm: 1000.0,
                width_mm: 500.0,
            },
            placed,
            utilization: 0.0,
        };
        let o = NestOptions::default();
        let good = sheet(vec![at(0, 10.0, 10.0), at(1, 116.0, 10.0)]);
        assert_eq!(validate_sheet(&good, &parts, &o), Ok(()));
        let cases = [
            (sheet(vec![at(0, 10.0, 10.0), at(1, 115.0, 10.0)]), "apart"),
            (sheet(vec![at(0, 10.0, 10.0), at(1, 50.0, 20.0)]), "apart"),
            (sheet(vec![at(0, 5.0, 10.0)]), "margin"),
            (sheet(vec![at(0, 895.0, 10.0)]), "margin"),
        ];
        let mut judged = 0;
        for (s, fragment) in cases {
            let e = validate_sheet(&s, &parts, &o)
                .expect_err(fragment)
                .to_string();
            assert!(e.contains(fragment) && e.contains("S01"), "{fragment}: {e}");
            judged += 1;
        }
        assert_eq!(judged, 4);
    }

    #[test]
    fn a_self_crossing_outline_is_not_simple() {
        // A bow tie with a positive net area: the area test alone would pass it.
        let p = plate(
            vec![
                Vertex::new(0.0, 0.0),
                Vertex::new(30.0, 0.0),
                Vertex::new(30.0, 10.0),
                Vertex::new(20.0, -5.0),
                Vertex::new(0.0, 10.0),
            ],
            vec![],
        );
        assert!(polygon_area(&p.outline) > 0.0);
        let e = p.validate().expect_err("bow tie").to_string();
        assert!(e.contains("not simple"), "{e}");
    }
}
