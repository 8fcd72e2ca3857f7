//! The PDF book (A3 landscape): a summary, the schedules, one page per sheet drawn to scale
//! with part labels, the key plan, elevations and erection sequence, and slat drawings with the ordinate of every hole and mark from the slat
//! start.

use crate::fmt_fixed;
use crate::pdf::{A3_LANDSCAPE_MM, DocInfo, Font, Page, document};
use lamella_fabrication::nest::{Placed, Sheet};
use lamella_fabrication::parts::{Mark, Part, PartKind};

use lamella_fabrication::fabricate::Fabrication;
use lamella_fabrication::template::{ScenarioInfo, Template};

const RED: [f64; 3] = [0.85, 0.0, 0.0];
const BLUE: [f64; 3] = [0.0, 0.0, 0.85];
const BLACK: [f64; 3] = [0.0, 0.0, 0.0];
const GREY: [f64; 3] = [0.5, 0.5, 0.5];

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

fn csv_lines(csv: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(csv);
    let rows: Vec<Vec<String>> = text.lines().map(crate::csv::record).collect();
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

/// Scale of the node joint drawing (1 : `JOINT_SCALE`).
const JOINT_SCALE: f64 = 3.0;

/// The node joint drawn to scale: each family's elements in that family's plane (the ears,
/// the webs welded to them, sleeves, seat and mullion on the node axis, the beam strips' ends
/// and the joint holes), with the figures the welder and the fitter need.
fn joint_page(pg: &mut Page, t: &Template, jr: &lamella_fabrication::fabricate::JointReport) {
    let l = &jr.layout;
    let k = 1.0 / JOINT_SCALE;
    let clear = lamella_fabrication::fabricate::JOINT_CLEARANCE_MM;
    let mullion = t.g_outer_faces_mm();
    for (view, origin) in [(0usize, [105.0, 150.0]), (1, [305.0, 150.0])] {
        let at = |s: f64, z: f64| [origin[0] + s * k, origin[1] + z * k];
        let rect = |pg: &mut Page, s: [f64; 2], z: [f64; 2]| {
            pg.polyline(
                &[
                    at(s[0], z[0]),
                    at(s[1], z[0]),
                    at(s[1], z[1]),
                    at(s[0], z[1]),
                ],
                true,
            );
        };
        let title = if view == 0 {
            "First A family: top and bottom elements"
        } else {
            "Second A family: middle element"
        };
        pg.text([origin[0] - 95.0, 245.0], 4.0, Font::Sans, title);
        // Beam strips beyond the clearance, both sides (grey), and the packers.
        pg.pen(GREY, 0.2);
        let h = 0.5 * l.beam_depth_mm;
        for sign in [-1.0, 1.0] {
            let s = [sign * clear, sign * (l.web_reach_mm + 40.0)];
            rect(pg, [s[0].min(s[1]), s[0].max(s[1])], [-h, h]);
        }
        if let Some(f) = mullion {
            rect(
                pg,
                [-l.web_reach_mm - 40.0, l.web_reach_mm + 40.0],
                [f[0], f[1]],
            );
            pg.text(
                at(l.web_reach_mm - 30.0, f[1] + 4.0),
                2.5,
                Font::Sans,
                "mullion",
            );
            rect(pg, [-20.0, 20.0], [h, f[0]]);
        }
        // Ears and webs of this family (red: cut parts).
        pg.pen(RED, 0.35);
        let (ears, webs): (Vec<usize>, [f64; 2]) = if view == 0 {
            (vec![0, 2], l.upper_web_z_mm)
        } else {
            (vec![1], l.middle_web_z_mm)
        };
        for e in &ears {
            let z = l.ear_z_mm[*e];
            rect(pg, [-0.5 * l.ear_length_mm, 0.5 * l.ear_length_mm], z);
        }
        for zz in [webs, [-webs[1], -webs[0]]] {
            for sign in [-1.0f64, 1.0] {
                let s = [sign * l.web_inner_mm, sign * l.web_reach_mm];
                rect(pg, [s[0].min(s[1]), s[0].max(s[1])], zz);
            }
        }
        // The other family's ear(s), sleeves and the node bolt on the axis (grey).
        pg.pen(GREY, 0.2);
        for e in 0..3 {
            if !ears.contains(&e) {
                let z = l.ear_z_mm[e];
                rect(pg, [-0.5 * l.ear_width_mm, 0.5 * l.ear_width_mm], z);
            }
        }
        for s in 0..2 {
            let z = [l.ear_z_mm[s + 1][1], l.ear_z_mm[s][0]];
            rect(pg, [-0.5 * l.sleeve_outer_mm, 0.5 * l.sleeve_outer_mm], z);
        }
        pg.pen(BLACK, 0.25);
        let top = mullion.map_or(h, |f| f[1]);
        pg.line(at(0.0, -h - 25.0), at(0.0, top + 15.0));
        for sign in [-1.0, 1.0] {
            for z in [-l.hole_offset_mm, l.hole_offset_mm] {
                let r = 0.5 * t.hardware.hole_diameter_mm;
                pg.circle(at(sign * l.hole_from_axis_mm, z), r * k);
            }
        }
        // Figures.
        let f = |v: f64| fmt_fixed(v, 0);
        pg.text(
            at(-l.web_reach_mm, -h - 18.0),
            2.5,
            Font::Sans,
            &format!(
                "webs {}-{} mm from the axis; joint holes {} mm out, +/-{} mm; beam ends at {} mm",
                f(l.web_inner_mm),
                f(l.web_reach_mm),
                f(l.hole_from_axis_mm),
                f(l.hole_offset_mm),
                f(clear)
            ),
        );
    }
    glazing_section(pg, t);
    let lines = [
        format!(
            "Scale 1:{JOINT_SCALE}. Red: the element's cut parts in its family's plane (ears {} x {} x {} mm, webs {} mm thick).",
            fmt_fixed(l.ear_length_mm, 0),
            fmt_fixed(l.ear_width_mm, 0),
            fmt_fixed(l.ear_z_mm[0][1] - l.ear_z_mm[0][0], 0),
            fmt_fixed(l.web_thickness_mm, 0)
        ),
        "Grey: beam strips (two per beam, the webs between them with a packer either side), the other family's ear(s),".into(),
        "sleeves, the seat and the mullion. Black: the node bolt's axis and the joint holes.".into(),
        "Weld every web to its ear's face along the marked lines (both sides), square to the ear; the same three".into(),
        format!(
            "elements at every node. Smallest angle between the families {} deg (at {}); packers {} mm.",
            fmt_fixed(l.smallest_angle_deg, 1),
            l.smallest_angle_node,
            fmt_fixed(l.packer_mm, 1)
        ),
        format!(
            "Beam joint holes placed on the web holes' axes ({} holes); beam strips sprung up to {} mm into line ({}).",
            jr.fit.holes_placed,
            fmt_fixed(jr.fit.max_side_shift_mm, 1),
            jr.fit.worst_side_shift
        ),
    ];
    for (r, line) in lines.iter().enumerate() {
        pg.text([15.0, 60.0 - 6.0 * r as f64], 3.2, Font::Sans, line);
    }
}

/// Scale of the glazing section beside the node joint (1 : `GLAZING_SCALE`).
const GLAZING_SCALE: f64 = 2.0;

/// The glazing over a mullion at a node, in section across the mullion: the mullion, the
/// node bolt's head and washer on it, the gaskets and glass either side of the gap between
/// the glass edges, the press strip over them and its screw (drawn beside the node: the
/// screws stay clear of the heads).
fn glazing_section(pg: &mut Page, t: &Template) {
    let (Some(f), Some(p)) = (t.g_outer_faces_mm(), &t.panels) else {
        return;
    };
    let Some(press) = t
        .lamellas
        .g
        .press_strip_section
        .as_ref()
        .and_then(|s| t.sections.get(s))
    else {
        return;
    };
    let mullion_w = t
        .sections
        .get(&t.lamellas.g.section)
        .map_or(0.0, |s| s.width_mm);
    let (k, origin) = (1.0 / GLAZING_SCALE, [350.0, 66.0]);
    let at = |x: f64, z: f64| [origin[0] + x * k, origin[1] + (z - f[0]) * k];
    let rect = |pg: &mut Page, x: [f64; 2], z: [f64; 2]| {
        pg.polyline(
            &[
                at(x[0], z[0]),
                at(x[1], z[0]),
                at(x[1], z[1]),
                at(x[0], z[1]),
            ],
            true,
        );
    };
    let g = t.gasket_mm();
    let (c, glass) = (p.edge_clearance_mm, p.thickness_mm);
    let reach = 0.5 * mullion_w + 25.0;
    pg.pen(GREY, 0.2);
    rect(pg, [-0.5 * mullion_w, 0.5 * mullion_w], [f[0], f[1]]);
    pg.pen(BLUE, 0.25);
    for sign in [-1.0f64, 1.0] {
        let x = [sign * c, sign * reach];
        let x = [x[0].min(x[1]), x[0].max(x[1])];
        rect(pg, x, [f[1] + g, f[1] + g + glass]);
        if g > 0.0 {
            let gx = [sign * c, sign * (c + 12.0)];
            let gx = [gx[0].min(gx[1]), gx[0].max(gx[1])];
            rect(pg, gx, [f[1], f[1] + g]);
            rect(pg, gx, [f[1] + g + glass, f[1] + 2.0 * g + glass]);
        }
    }
    let top = f[1] + 2.0 * g + glass;
    pg.pen(GREY, 0.2);
    rect(
        pg,
        [-0.5 * press.width_mm, 0.5 * press.width_mm],
        [top, top + press.thickness_mm],
    );
    let head = lamella_fabrication::hardware::nut_and_washer(t.hardware.node_bolt.diameter_mm());
    pg.pen(BLACK, 0.25);
    if let Some(h) = head {
        let r = 0.5 * h.washer_outer_mm;
        rect(pg, [-r, r], [f[1], f[1] + h.washer_thickness_mm]);
        let hr = 0.75 * t.hardware.node_bolt.diameter_mm();
        rect(
            pg,
            [-hr, hr],
            [
                f[1] + h.washer_thickness_mm,
                f[1] + h.washer_thickness_mm + h.head_height_mm,
            ],
        );
    }
    pg.line(at(0.0, f[0] - 5.0), at(0.0, top + press.thickness_mm + 5.0));
    for (x, z, label) in [
        (reach + 3.0, f[1] + g + 0.5 * glass - 1.0, "glass"),
        (
            0.5 * press.width_mm + 3.0,
            top + 0.5 * press.thickness_mm - 1.0,
            "press strip",
        ),
        (0.5 * mullion_w + 3.0, f[1] + 2.0, "gasket"),
        (0.5 * mullion_w + 3.0, 0.5 * (f[0] + f[1]), "mullion"),
    ] {
        pg.text(at(x, z), 2.0, Font::Sans, label);
    }
    let screw = p
        .glazing
        .as_ref()
        .and_then(|g| g.press_strip_screw.as_ref());
    let mut notes = vec![
        format!("Glazing over a mullion at a node, in section, 1:{GLAZING_SCALE}:"),
        format!(
            "glass {} mm on {} mm gaskets both faces, its edges {} mm off the node axis;",
            fmt_fixed(glass, 0),
            fmt_fixed(g, 0),
            fmt_fixed(c, 0)
        ),
        format!(
            "the node bolt's head on its washer under the {} x {} mm press strip.",
            fmt_fixed(press.width_mm, 0),
            fmt_fixed(press.thickness_mm, 0)
        ),
    ];
    if let Some(s) = screw {
        notes.push(format!(
            "Press strip screws {}, at most {} mm apart,",
            s.designation,
            fmt_fixed(s.spacing_mm, 0)
        ));
        notes.push("through the gap between the glass edges, clear of the node bolts.".into());
    }
    for (r, line) in notes.iter().enumerate() {
        pg.text([245.0, 58.0 - 4.0 * r as f64], 2.5, Font::Sans, line);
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
        joint_page(&mut pg, t, jr);
        pages.push(pg);
    }
    crate::erection::erection_pages(&mut pages, &sub, &fab.erection);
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
