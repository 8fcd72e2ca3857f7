//! The PDF book (A3 landscape): a summary, the schedules, one page per sheet drawn to scale
//! with part labels, the key plan, elevations and erection sequence, a drawing of every glass
//! panel, and slat drawings with the ordinate of every hole and mark from the slat start.

use crate::fmt_fixed;
use crate::pdf::{A3_LANDSCAPE_MM, DocInfo, Font, Page, document};
use lamella_fabrication::nest::{Placed, Sheet};
use lamella_fabrication::parts::{Mark, Part, PartKind};

use lamella_fabrication::fabricate::Fabrication;
use lamella_fabrication::template::{ScenarioInfo, Template};

pub(crate) const RED: [f64; 3] = [0.85, 0.0, 0.0];
pub(crate) const BLUE: [f64; 3] = [0.0, 0.0, 0.85];
pub(crate) const BLACK: [f64; 3] = [0.0, 0.0, 0.0];
pub(crate) const GREY: [f64; 3] = [0.5, 0.5, 0.5];

pub(crate) fn header(pg: &mut Page, title: &str, sub: &str) {
    pg.text([15.0, 280.0], 7.0, Font::Sans, title);
    pg.text([15.0, 272.0], 3.5, Font::Sans, sub);
    pg.pen(GREY, 0.2);
    pg.line([15.0, 268.0], [405.0, 268.0]);
}

/// The title block along the foot of every page, under a rule at 10.5 mm (page content stays
/// above it): project, drawing number (`R-B007` for page 7 of the roof's book), revision,
/// date and status from the project, and the page of the total.
fn title_blocks(pages: &mut [Page], s: &ScenarioInfo) {
    let total = pages.len();
    for (k, pg) in pages.iter_mut().enumerate() {
        let n = k + 1;
        let line = format!(
            "{} | page {n} of {total}",
            s.title_block(&format!("{}-B{n:03}", s.id_prefix))
        );
        pg.pen(GREY, 0.2);
        pg.line([15.0, 10.5], [405.0, 10.5]);
        pg.text([15.0, 6.0], 2.8, Font::Sans, &line);
    }
}

/// Rows of fixed-width text, as many pages as needed.
pub(crate) fn text_pages(
    pages: &mut Vec<Page>,
    title: &str,
    sub: &str,
    lines: &[String],
    size_mm: f64,
) {
    let per_page = ((250.0 / (size_mm * 1.35)) as usize).max(1);
    for (k, chunk) in lines.chunks(per_page).enumerate() {
        let mut pg = Page::new();
        let t = if k == 0 {
            title.to_string()
        } else {
            format!("{title} (continued)")
        };
        header(&mut pg, &t, sub);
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

/// `lines` broken at spaces so that none is longer than `width` characters; a continued line
/// is indented by four spaces under its first (a word longer than the line is left whole).
pub(crate) fn wrap_lines(lines: &[String], width: usize) -> Vec<String> {
    let mut out = Vec::new();
    for l in lines {
        if l.chars().count() <= width {
            out.push(l.clone());
            continue;
        }
        let mut cur = String::new();
        for word in l.split(' ') {
            // Nothing but the indent yet: the word starts the line.
            let fresh = cur.trim().is_empty();
            if fresh && word.is_empty() {
                cur.push(' ');
                continue;
            }
            if !fresh && cur.chars().count() + 1 + word.chars().count() > width {
                out.push(std::mem::replace(&mut cur, "    ".to_string()));
            } else if !fresh {
                cur.push(' ');
            }
            cur.push_str(word);
        }
        out.push(cur);
    }
    out
}

/// Characters of a schedule's line across the page (2.6 mm monospaced text, 0.6 of its height
/// a character, over the 390 mm between the margins, with room to spare).
const TABLE_CHARS: usize = 240;

fn csv_lines(csv: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(csv);
    let rows: Vec<Vec<String>> = text.lines().map(crate::csv::record).collect();
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let mut widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .map(|r| r.get(c).map_or(0, |s| s.chars().count()))
                .max()
                .unwrap_or(0)
                .min(40)
        })
        .collect();
    // Narrow the widest columns until the table fits the page's width.
    let total = |w: &[usize]| w.iter().sum::<usize>() + 2 * w.len().saturating_sub(1);
    while total(&widths) > TABLE_CHARS {
        let Some(k) = (0..cols)
            .filter(|&k| widths[k] > 10)
            .max_by_key(|&k| widths[k])
        else {
            break;
        };
        widths[k] -= 1;
    }
    // A cell wider than its column runs on in the lines below, never cut off: a bolt's
    // designation or the layers it clamps must be read whole.
    let mut out = Vec::new();
    for r in &rows {
        let cells: Vec<Vec<String>> = r.iter().zip(&widths).map(|(s, &w)| wrap(s, w)).collect();
        let n = cells.iter().map(Vec::len).max().unwrap_or(1);
        for k in 0..n {
            let line = cells
                .iter()
                .zip(&widths)
                .map(|(c, &w)| format!("{:<w$}", c.get(k).map_or("", String::as_str)))
                .collect::<Vec<_>>()
                .join("  ");
            out.push(line.trim_end().to_string());
        }
    }
    out
}

/// `s` in lines of at most `w` characters, broken at spaces where it can be.
fn wrap(s: &str, w: usize) -> Vec<String> {
    let w = w.max(1);
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in s.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let have = cur.chars().count();
            let gap = usize::from(have > 0);
            if have + gap + word.len() <= w {
                if gap == 1 {
                    cur.push(' ');
                }
                cur.extend(word.iter());
                break;
            }
            if have > 0 {
                lines.push(std::mem::take(&mut cur));
                continue;
            }
            // A word longer than the column: cut it.
            let rest = word.split_off(w);
            lines.push(word.into_iter().collect());
            word = rest;
        }
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

fn sheet_page(pg: &mut Page, sheet: &Sheet, parts: &[Part]) -> Result<(), crate::ExportError> {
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
        let part = crate::placed_part(sheet, parts, p)?;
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
    // The parts on the sheet with their copies, under the drawing (as on its DXF INFO layer).
    let list: Vec<String> = sheet
        .part_counts()
        .into_iter()
        .map(|(k, n)| format!("{} x {n}", parts.get(k).map_or("?", |p| p.id.as_str())))
        .collect();
    let size = 2.2;
    let mut lines = wrap_lines(
        &[format!("Parts on this sheet: {}", list.join(", "))],
        (390.0 / (0.6 * size)) as usize,
    );
    if lines.len() > 5 {
        lines.truncate(4);
        lines.push("    ... the rest in schedules/parts.csv (column sheets)".into());
    }
    for (k, l) in lines.iter().enumerate() {
        pg.text([15.0, 23.0 - 2.8 * k as f64], size, Font::Mono, l);
    }
    Ok(())
}

/// The smallest standard drawing scale (1:n) at which `len_mm` fits `room_mm`.
pub(crate) fn standard_scale(len_mm: f64, room_mm: f64) -> f64 {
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
            Mark::Text { .. } | Mark::Note { .. } | Mark::Joint { .. } => None,
        })
        .collect();
    pg.pen(BLUE, 0.1);
    for x in &lines {
        let p = tr(*x, 0.0);
        pg.line([p[0], y0], [p[0], y0 + h]);
    }
    // The joints (a bolt between twins, no hole) and the holes are dimensioned.
    let mut ordinates: Vec<f64> = part
        .marks
        .iter()
        .filter_map(|m| match m {
            Mark::Joint { x_mm, .. } => Some(*x_mm),
            _ => None,
        })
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
) -> Result<Vec<u8>, crate::ExportError> {
    let mut pages = Vec::new();
    let sub = format!("{} ({})", t.scenario.title, t.scenario.name);
    // Monospaced at 4 mm (0.6 em a character) across the 390 mm between the margins.
    let summary = wrap_lines(summary, (390.0 / (0.6 * 4.0)) as usize);
    text_pages(&mut pages, "Summary", &sub, &summary, 4.0);
    if !t.specification.is_empty() {
        let lines = crate::schedules::specification_lines(&t.specification);
        let lines = wrap_lines(&lines, (390.0 / (0.6 * 3.2)) as usize);
        text_pages(&mut pages, "Specification", &sub, &lines, 3.2);
    }
    // The erection schedule is printed whole as the sequence page, the specification above.
    let printed = |n: &str| {
        n.ends_with(".csv") && !n.ends_with("erection.csv") && !n.ends_with("specification.csv")
    };
    for (name, bytes) in schedules.iter().filter(|(n, _)| printed(n)) {
        let lines = csv_lines(bytes);
        if lines.len() <= 1 {
            continue;
        }
        text_pages(&mut pages, &format!("Schedule {name}"), &sub, &lines, 2.6);
    }
    for s in sheets {
        let mut pg = Page::new();
        header(&mut pg, &format!("Sheet {}", s.id), &sub);
        sheet_page(&mut pg, s, &fab.parts)?;
        pages.push(pg);
    }
    if let Some(jr) = &fab.joint {
        let mut pg = Page::new();
        header(&mut pg, "Node joint", &sub);
        crate::joint_page::joint_page(&mut pg, t, jr);
        pages.push(pg);
    }
    crate::erection::erection_pages(&mut pages, &sub, &fab.erection);
    if let Some(spec) = t.panels.as_ref().filter(|_| !fab.panels.is_empty()) {
        crate::glass_pages::glass_pages(&mut pages, &sub, spec, &fab.panels, &fab.parts);
    }
    let slats: Vec<&Part> = fab
        .parts
        .iter()
        .filter(|p| matches!(p.kind, PartKind::Slat | PartKind::BeamStrip))
        .collect();
    for chunk in slats.chunks(6) {
        let mut pg = Page::new();
        header(&mut pg, "Slat drawings", &sub);
        for (k, p) in chunk.iter().enumerate() {
            slat_drawing(&mut pg, p, 258.0 - 40.0 * k as f64);
        }
        pages.push(pg);
    }
    let info = DocInfo {
        title: format!("{}: fabrication book", t.scenario.title),
        subject: format!(
            "{} ({}), construction system {}",
            t.scenario.title, t.scenario.name, t.system.title
        ),
        keywords: format!("{} gridshell fabrication Lamella", t.scenario.id_prefix),
    };
    title_blocks(&mut pages, &t.scenario);
    Ok(document(&pages, A3_LANDSCAPE_MM, &info))
}

#[cfg(test)]
mod wrap_tests {
    #[test]
    fn long_lines_break_at_spaces_and_short_ones_stay() {
        let lines = ["  12 x", "aaa bbb ccc ddd", "  ab  cd ef"].map(String::from);
        let w = super::wrap_lines(&lines, 8);
        let want = [
            "  12 x", "aaa bbb", "    ccc", "    ddd", "  ab  cd", "    ef",
        ];
        assert_eq!(w, want.map(String::from));
    }
}
