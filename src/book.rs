//! The PDF book (A3 landscape): a summary, the schedules, one page per sheet drawn to scale
//! with part labels, and slat drawings with the ordinate of every hole and mark from the slat
//! start.

use lamella_exporters::fmt_fixed;
use lamella_exporters::pdf::{A3_LANDSCAPE_MM, Font, Page, document};
use lamella_fabrication::nest::{Placed, Sheet};
use lamella_fabrication::parts::{Mark, Part, PartKind};

use crate::fabricate::Fabrication;
use crate::template::Template;

const RED: [f64; 3] = [0.85, 0.0, 0.0];
const BLUE: [f64; 3] = [0.0, 0.0, 0.85];
const BLACK: [f64; 3] = [0.0, 0.0, 0.0];
const GREY: [f64; 3] = [0.5, 0.5, 0.5];

fn header(pg: &mut Page, title: &str, sub: &str, n: usize) {
    pg.text([15.0, 280.0], 7.0, Font::Sans, title);
    pg.text([15.0, 272.0], 3.5, Font::Sans, sub);
    pg.text([395.0, 10.0], 3.0, Font::Sans, &format!("page {n}"));
    pg.pen(GREY, 0.2);
    pg.line([15.0, 268.0], [405.0, 268.0]);
}

/// Rows of fixed-width text, as many pages as needed.
fn text_pages(pages: &mut Vec<Page>, title: &str, sub: &str, lines: &[String], size_mm: f64) {
    let per_page = ((250.0 / (size_mm * 1.35)) as usize).max(1);
    for (k, chunk) in lines.chunks(per_page).enumerate() {
        let mut pg = Page::new();
        let t = if k == 0 {
            title.to_string()
        } else {
            format!("{title} (continued)")
        };
        header(&mut pg, &t, sub, pages.len() + 1);
        for (r, l) in chunk.iter().enumerate() {
            pg.text(
                [15.0, 260.0 - r as f64 * size_mm * 1.35],
                size_mm,
                Font::Mono,
                l,
            );
        }
        pages.push(pg);
    }
}

fn csv_lines(csv: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(csv);
    let rows: Vec<Vec<String>> = text
        .lines()
        .map(|l| {
            l.split(',')
                .map(|c| c.trim_matches('"').to_string())
                .collect()
        })
        .collect();
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .map(|r| r.get(c).map_or(0, |s| s.chars().count()))
                .max()
                .unwrap_or(0)
                .min(40)
        })
        .collect();
    rows.iter()
        .map(|r| {
            r.iter()
                .zip(&widths)
                .map(|(s, &w)| format!("{:<w$}", s.chars().take(w).collect::<String>()))
                .collect::<Vec<_>>()
                .join("  ")
        })
        .collect()
}

fn sheet_page(pg: &mut Page, sheet: &Sheet, parts: &[Part]) {
    let (l, w) = (sheet.stock.length_mm, sheet.stock.width_mm);
    // Whole-number scale that fits the drawing area of 390 × 230 mm.
    let scale = ((l / 390.0).max(w / 230.0)).ceil().max(1.0);
    let (ox, oy) = (15.0, 25.0);
    let tr = |x: f64, y: f64| [ox + x / scale, oy + y / scale];
    pg.text(
        [15.0, 258.0],
        3.5,
        Font::Sans,
        &format!(
            "{} {} x {} mm, {} mm {}: {} parts, utilization {} %, scale 1:{}",
            sheet.id,
            fmt_fixed(l, 0),
            fmt_fixed(w, 0),
            fmt_fixed(sheet.stock.thickness_mm, 1),
            sheet.stock.material,
            sheet.placed.len(),
            fmt_fixed(100.0 * sheet.utilization, 1),
            scale
        ),
    );
    pg.pen(GREY, 0.2);
    pg.polyline(&[tr(0.0, 0.0), tr(l, 0.0), tr(l, w), tr(0.0, w)], true);
    for p in &sheet.placed {
        let Some(part) = parts.get(p.part) else {
            continue;
        };
        let at = |x: f64, y: f64| {
            let (a, b) = Placed::apply(p, x, y);
            tr(a, b)
        };
        pg.pen(RED, 0.15);
        let pts: Vec<[f64; 2]> = part.outline.iter().map(|v| at(v.x_mm, v.y_mm)).collect();
        pg.polyline(&pts, true);
        pg.pen(BLACK, 0.1);
        for h in &part.holes {
            pg.circle(at(h.x_mm, h.y_mm), (0.5 * h.diameter_mm / scale).max(0.2));
        }
        // Label at the part's centre, sized to the drawn part.
        let b = part.bbox();
        let c = at(0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
        // Helvetica averages ~0.55 of the size per character.
        let (dw, dh) = ((b[2] - b[0]) / scale, (b[3] - b[1]) / scale);
        let size = (0.6 * dh)
            .min(0.9 * dw / (0.55 * part.id.len() as f64))
            .min(3.0);
        if size >= 0.8 {
            let half = 0.275 * size * part.id.len() as f64;
            pg.text(
                [c[0] - half, c[1] - 0.35 * size],
                size,
                Font::Sans,
                &part.id,
            );
        }
    }
}

/// The smallest standard drawing scale (1:n) at which `len_mm` fits `room_mm`.
fn standard_scale(len_mm: f64, room_mm: f64) -> f64 {
    let need = len_mm / room_mm;
    [1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0]
        .into_iter()
        .find(|&s| s >= need)
        .unwrap_or(need.ceil())
}

/// One slat drawn along the page at a standard scale (the width drawn 10 mm high, not to
/// scale), with the ordinate from the slat start of every hole and of every joint (the middle
/// of its block marks).
fn slat_drawing(pg: &mut Page, part: &Part, top: f64) {
    let b = part.bbox();
    let len = b[2] - b[0];
    let scale = standard_scale(len, 380.0);
    let (ox, h) = (20.0, 10.0);
    let y0 = top - 8.0 - h;
    pg.text(
        [ox, top],
        3.2,
        Font::Sans,
        &format!(
            "{}  {} x {} x {} mm, blank {} mm, scale 1:{} along the slat (ordinates in mm from \
             the slat start)",
            part.id,
            fmt_fixed(part.length_mm, 1),
            fmt_fixed(part.width_mm, 0),
            fmt_fixed(part.thickness_mm, 0),
            fmt_fixed(len, 1),
            fmt_fixed(scale, 1)
        ),
    );
    let tr = |x: f64, y: f64| [ox + (x - b[0]) / scale, y0 + (y - b[1]) / part.width_mm * h];
    pg.pen(RED, 0.2);
    let pts: Vec<[f64; 2]> = part.outline.iter().map(|v| tr(v.x_mm, v.y_mm)).collect();
    pg.polyline(&pts, true);
    let lines: Vec<f64> = part
        .marks
        .iter()
        .filter_map(|m| match m {
            Mark::Line { a, .. } => Some(a[0]),
            Mark::Text { .. } => None,
        })
        .collect();
    pg.pen(BLUE, 0.1);
    for x in &lines {
        let p = tr(*x, 0.0);
        pg.line([p[0], y0], [p[0], y0 + h]);
    }
    // Block marks come in fours per joint (block, gap, gap, block): the joint is the middle.
    let mut ordinates: Vec<f64> = lines
        .chunks(4)
        .filter(|c| c.len() == 4)
        .map(|c| 0.5 * (c[1] + c[2]))
        .collect();
    pg.pen(BLACK, 0.1);
    for hole in &part.holes {
        pg.circle(tr(hole.x_mm, hole.y_mm), 0.6);
        ordinates.push(hole.x_mm);
    }
    ordinates.sort_by(f64::total_cmp);
    for (k, x) in ordinates.iter().enumerate() {
        let p = tr(*x, 0.0);
        pg.line([p[0], y0 - 1.5], [p[0], y0]);
        // Stagger the ordinate texts on three rows so neighbours do not overprint.
        let row = (k % 3) as f64;
        pg.text(
            [p[0] - 2.0, y0 - 4.0 - 2.8 * row],
            2.2,
            Font::Mono,
            &fmt_fixed(*x - b[0], 1),
        );
    }
}

/// The book as PDF bytes. `schedules` are the CSV files (name, bytes).
pub fn book(
    t: &Template,
    fab: &Fabrication,
    sheets: &[Sheet],
    schedules: &[(String, Vec<u8>)],
    summary: &[String],
) -> Vec<u8> {
    let mut pages = Vec::new();
    let sub = format!("{} ({})", t.scenario.title, t.scenario.name);
    text_pages(&mut pages, "Summary", &sub, summary, 4.0);
    for (name, bytes) in schedules.iter().filter(|(n, _)| n.ends_with(".csv")) {
        let lines = csv_lines(bytes);
        if lines.len() <= 1 {
            continue;
        }
        text_pages(&mut pages, &format!("Schedule {name}"), &sub, &lines, 2.6);
    }
    for s in sheets {
        let mut pg = Page::new();
        header(&mut pg, &format!("Sheet {}", s.id), &sub, pages.len() + 1);
        sheet_page(&mut pg, s, &fab.parts);
        pages.push(pg);
    }
    let slats: Vec<&Part> = fab
        .parts
        .iter()
        .filter(|p| matches!(p.kind, PartKind::Slat | PartKind::BeamStrip))
        .collect();
    for chunk in slats.chunks(6) {
        let mut pg = Page::new();
        header(&mut pg, "Slat drawings", &sub, pages.len() + 1);
        for (k, p) in chunk.iter().enumerate() {
            slat_drawing(&mut pg, p, 258.0 - 40.0 * k as f64);
        }
        pages.push(pg);
    }
    document(&pages, A3_LANDSCAPE_MM)
}
