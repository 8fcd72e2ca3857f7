//! Erection documents: `schedules/nodes.csv` (every node's position and the lamellas through
//! it), `schedules/erection.csv` (the assembly stages with their lamellas in order), their
//! tables in `schedules.json`, and the book's key plan, elevations and sequence pages.
//! Millimetres, in the web's own axes (z up).

use serde_json::{Value, json};

use crate::book::{header, text_pages, wrap_lines};
use crate::csv::table;
use crate::fmt_fixed;
use crate::pdf::{Font, Page};
use lamella_fabrication::erection::{Erection, LamellaPath};

const NODE_HEADER: [&str; 5] = ["id", "x_mm", "y_mm", "z_mm", "lamellas"];
const STAGE_HEADER: [&str; 6] = ["stage", "action", "order", "lamella", "family", "level"];
const JIG_HEADER: [&str; 5] = ["lamella", "point", "s_mm", "x_mm", "y_mm"];

/// `schedules/nodes.csv`: one row per node, lamellas separated by spaces.
pub fn nodes_csv(e: &Erection) -> Vec<u8> {
    let rows: Vec<Vec<String>> = e
        .nodes
        .iter()
        .map(|n| {
            let p = n.position_m * 1e3;
            vec![
                n.id.clone(),
                fmt_fixed(p.x, 1),
                fmt_fixed(p.y, 1),
                fmt_fixed(p.z, 1),
                n.lamellas.join(" "),
            ]
        })
        .collect();
    table(&NODE_HEADER, &rows).into_bytes()
}

fn path<'a>(e: &'a Erection, id: &str) -> Option<&'a LamellaPath> {
    e.lamellas.iter().find(|l| l.id == id)
}

/// `schedules/erection.csv`: one row per lamella in the order it goes in, stage by stage; a
/// stage that adds no lamella has one row without one.
pub fn erection_csv(e: &Erection) -> Vec<u8> {
    let mut rows = Vec::new();
    for (k, s) in e.stages.iter().enumerate() {
        let stage = (k + 1).to_string();
        if s.lamellas.is_empty() {
            rows.push(vec![
                stage.clone(),
                s.action.clone(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
            ]);
        }
        for (n, id) in s.lamellas.iter().enumerate() {
            let (family, level) = path(e, id).map_or((String::new(), String::new()), |p| {
                (p.family.clone(), p.level.clone())
            });
            rows.push(vec![
                stage.clone(),
                s.action.clone(),
                (n + 1).to_string(),
                id.clone(),
                family,
                level,
            ]);
        }
    }
    table(&STAGE_HEADER, &rows).into_bytes()
}

/// `schedules/jigs.csv`: the set-out of each double A lamella's laminating jig, a row per
/// joint (and per end that is no joint), in the jig's plane: x along the chord from the
/// lamella's start to its end, y square to it.
pub fn jigs_csv(e: &Erection) -> Vec<u8> {
    let rows: Vec<Vec<String>> = e
        .jigs
        .iter()
        .map(|j| {
            vec![
                j.lamella.clone(),
                j.point.clone(),
                fmt_fixed(j.s_mm, 1),
                fmt_fixed(j.x_mm, 1),
                fmt_fixed(j.y_mm, 1),
            ]
        })
        .collect();
    table(&JIG_HEADER, &rows).into_bytes()
}

/// The erection files: `nodes.csv`, `erection.csv` and, for double lamellas, `jigs.csv`.
pub fn erection_files(e: &Erection) -> Vec<(String, Vec<u8>)> {
    let mut out = vec![
        ("schedules/nodes.csv".to_string(), nodes_csv(e)),
        ("schedules/erection.csv".to_string(), erection_csv(e)),
    ];
    if !e.jigs.is_empty() {
        out.push(("schedules/jigs.csv".to_string(), jigs_csv(e)));
    }
    out
}

/// The `jigs` table of `schedules.json` (empty without double lamellas).
pub fn jigs_json(e: &Erection) -> Value {
    e.jigs
        .iter()
        .map(|j| {
            json!({"lamella": j.lamella, "point": j.point, "s_mm": j.s_mm, "x_mm": j.x_mm,
                   "y_mm": j.y_mm})
        })
        .collect()
}

/// The `nodes` and `erection` tables of `schedules.json`.
pub fn erection_json(e: &Erection) -> (Value, Value) {
    let nodes = e
        .nodes
        .iter()
        .map(|n| {
            let p = n.position_m * 1e3;
            json!({"id": n.id, "x_mm": p.x, "y_mm": p.y, "z_mm": p.z, "lamellas": n.lamellas})
        })
        .collect();
    let stages = e
        .stages
        .iter()
        .enumerate()
        .map(|(k, s)| json!({"stage": k + 1, "action": s.action, "lamellas": s.lamellas}))
        .collect();
    (Value::Array(nodes), Value::Array(stages))
}

/// Drawing scale 1:n: the smallest of 1, 2, 2.5 and 5 times a power of ten at which `len_mm`
/// fits `room_mm`.
fn scale_for(len_mm: f64, room_mm: f64) -> f64 {
    let need = (len_mm / room_mm).max(1e-9);
    let decade = 10f64.powf(need.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&s| s >= need * (1.0 - 1e-12))
        .unwrap_or(10.0 * decade)
        .max(1.0)
}

/// Height of the lamella IDs on the drawings (mm on the page).
const LABEL_MM: f64 = 1.8;

fn colour(family: &str) -> [f64; 3] {
    match family {
        "A1" => [0.0, 0.0, 0.85],
        "A2" => [0.0, 0.55, 0.55],
        "G" => [0.85, 0.0, 0.0],
        _ => [0.0, 0.0, 0.0],
    }
}

/// One view of every lamella: `axes` picks the two coordinates drawn (0 = x, 1 = y, 2 = z),
/// inside the box `[x0, y0, x1, y1]` on the page (mm), with each lamella's ID at one end.
fn view(pg: &mut Page, e: &Erection, axes: [usize; 2], area: [f64; 4], title: &str) {
    let pts = e.lamellas.iter().flat_map(|l| &l.points_m);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pts {
        for k in 0..2 {
            lo[k] = lo[k].min(p[axes[k]] * 1e3);
            hi[k] = hi[k].max(p[axes[k]] * 1e3);
        }
    }
    if !(lo[0] <= hi[0]) {
        return;
    }
    let (w, h) = (area[2] - area[0], area[3] - area[1] - 12.0);
    let n = scale_for(hi[0] - lo[0], w).max(scale_for(hi[1] - lo[1], h));
    let mid = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let centre = [0.5 * (area[0] + area[2]), area[1] + 0.5 * h];
    let at = |p: &lamella_core::Vec3| {
        [
            centre[0] + (p[axes[0]] * 1e3 - mid[0]) / n,
            centre[1] + (p[axes[1]] * 1e3 - mid[1]) / n,
        ]
    };
    let names = ["x", "y", "z"];
    pg.pen([0.0, 0.0, 0.0], 0.2);
    pg.text(
        [area[0], area[3] - 5.0],
        3.5,
        Font::Sans,
        &format!(
            "{title}, 1:{n} ({} to the right, {} up; millimetres in nodes.csv)",
            names[axes[0]], names[axes[1]]
        ),
    );
    let mut placed: Vec<[f64; 4]> = Vec::new();
    let ends: Vec<[f64; 2]> = e
        .lamellas
        .iter()
        .filter(|l| l.points_m.len() >= 2)
        .flat_map(|l| [at(&l.points_m[0]), at(&l.points_m[l.points_m.len() - 1])])
        .collect();
    for l in &e.lamellas {
        let line: Vec<[f64; 2]> = l.points_m.iter().map(at).collect();
        if line.len() < 2 {
            continue;
        }
        pg.pen(colour(&l.family), 0.25);
        pg.polyline(&line, false);
        // The label at the first of the line's ends, quarter points and middle where it
        // does not cover a label already placed (lines of two families often end together).
        let w = 0.6 * LABEL_MM * l.id.len() as f64;
        let n = line.len() - 1;
        // The end where fewer lines end first: where many start together there is no room.
        let crowd = |k: usize| {
            ends.iter()
                .filter(|q| (q[0] - line[k][0]).hypot(q[1] - line[k][1]) < 6.0)
                .count()
        };
        let (far, near) = if crowd(n) < crowd(0) { (n, 0) } else { (0, n) };
        let spots = [far, near, n / 4, 3 * n / 4, n / 2];
        let boxes_at = |k: usize| {
            let p = line[k];
            [
                p[0] + 0.6,
                p[1] + 0.6,
                p[0] + 0.6 + w,
                p[1] + 0.6 + LABEL_MM,
            ]
        };
        let free = |b: &[f64; 4]| {
            placed
                .iter()
                .all(|q: &[f64; 4]| b[2] < q[0] || q[2] < b[0] || b[3] < q[1] || q[3] < b[1])
        };
        let b = spots
            .iter()
            .map(|&k| boxes_at(k))
            .find(|b| free(b))
            .unwrap_or_else(|| boxes_at(n / 2));
        pg.text([b[0], b[1]], LABEL_MM, Font::Sans, &l.id);
        placed.push(b);
    }
    pg.pen([0.0, 0.0, 0.0], 0.15);
    for node in &e.nodes {
        pg.circle(at(&node.position_m), 0.35);
    }
}

/// The key plan, the two elevations and the assembly sequence, appended to `pages`.
pub fn erection_pages(pages: &mut Vec<Page>, sub: &str, e: &Erection) {
    if e.lamellas.is_empty() {
        return;
    }
    let legend = "A1 blue, A2 teal, G red, edge lamellas black, each ID beside the end of its \
                  line where fewer lines end (else the other end, a quarter point or the middle); dots are the nodes of nodes.csv";
    let mut pg = Page::new();
    header(&mut pg, "Key plan", sub);
    view(&mut pg, e, [0, 1], [15.0, 18.0, 405.0, 264.0], "Plan");
    pg.text([15.0, 12.0], 3.0, Font::Sans, legend);
    pages.push(pg);
    let mut pg = Page::new();
    header(&mut pg, "Elevations", sub);
    view(
        &mut pg,
        e,
        [0, 2],
        [15.0, 18.0, 205.0, 264.0],
        "Elevation from -y",
    );
    view(
        &mut pg,
        e,
        [1, 2],
        [215.0, 18.0, 405.0, 264.0],
        "Elevation from +x",
    );
    pg.text([15.0, 12.0], 3.0, Font::Sans, legend);
    pages.push(pg);
    let mut lines = Vec::new();
    for (k, s) in e.stages.iter().enumerate() {
        lines.push(format!("{}. {}", k + 1, s.action));
        if !s.lamellas.is_empty() {
            lines.push(format!("   in this order: {}", s.lamellas.join(" ")));
        }
        lines.push(String::new());
    }
    let lines = wrap_lines(&lines, (390.0 / (0.6 * 3.5)) as usize);
    text_pages(pages, "Erection sequence", sub, &lines, 3.5);
}

#[cfg(test)]
mod tests {
    #[test]
    fn scales_are_one_two_two_and_a_half_or_five_in_a_decade() {
        assert_eq!(super::scale_for(8000.0, 390.0), 25.0);
        assert_eq!(super::scale_for(20000.0, 390.0), 100.0);
        assert_eq!(super::scale_for(3900.0, 390.0), 10.0);
        assert_eq!(super::scale_for(100.0, 390.0), 1.0);
    }
}
