//! SVG cut sheets (DESIGN §3): `width`/`height` in mm with a viewBox in mm (one user unit is
//! one millimetre), `fill="none"`, hairline strokes, red `#FF0000` cuts, blue `#0000FF` marks
//! and engraving, black `#000000` drills, no transforms on parts (coordinates are placed).
//! SVG's y axis points down: sheet y is flipped so the sheet origin stays at the lower left.

use std::fmt::Write;

use lamella_fabrication::nest::{Placed, Sheet};
use lamella_fabrication::parts::{Mark, Part};
use lamella_fabrication::template::ScenarioInfo;

use crate::fmt_fixed;
use crate::font::text_polylines;

const CUT: &str = "#FF0000";
const MARK: &str = "#0000FF";
const DRILL: &str = "#000000";
const SHEET: &str = "#888888";

fn n(v: f64) -> String {
    fmt_fixed(v, 3)
}

/// `text` with the XML special characters escaped.
fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The SVG of one nested sheet, its title block in `<desc>`; refused when it places a part
/// `parts` does not have. Strokes are one screen pixel whatever the zoom
/// (`non-scaling-stroke`): a tenth of a millimetre vanished in previews.
pub fn sheet_svg(
    sheet: &Sheet,
    parts: &[Part],
    project: &ScenarioInfo,
) -> Result<String, crate::ExportError> {
    let (l, w) = (sheet.stock.length_mm, sheet.stock.width_mm);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
         width=\"{}mm\" height=\"{}mm\" viewBox=\"0 0 {} {}\">",
        n(l),
        n(w),
        n(l),
        n(w)
    );
    let _ = writeln!(s, "<title>{}</title>", sheet.id);
    let _ = writeln!(s, "<desc>{}</desc>", xml(&project.title_block(&sheet.id)));
    let fy = |y: f64| w - y;
    let _ = writeln!(
        s,
        "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{SHEET}\" \
         stroke-width=\"1\" vector-effect=\"non-scaling-stroke\"/>",
        n(l),
        n(w)
    );
    for p in &sheet.placed {
        let part = crate::placed_part(sheet, parts, p)?;
        let at = |x: f64, y: f64| {
            let (a, b) = Placed::apply(p, x, y);
            (a, fy(b))
        };
        let _ = writeln!(s, "<g id=\"{}-{}\">", part.id, p.copy + 1);
        for h in &part.holes {
            let (x, y) = at(h.x_mm, h.y_mm);
            let _ = writeln!(
                s,
                "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" stroke=\"{DRILL}\" \
                 stroke-width=\"1\" vector-effect=\"non-scaling-stroke\"/>",
                n(x),
                n(y),
                n(0.5 * h.diameter_mm)
            );
        }
        for m in &part.marks {
            let strokes: Vec<Vec<[f64; 2]>> = match m {
                Mark::Line { a, b } => vec![vec![*a, *b]],
                Mark::Text {
                    at,
                    height_mm,
                    text,
                } => text_polylines(text, at[0], at[1], *height_mm),
                // Notes are for the shop's reading, not the machine: not in the cut view.
                Mark::Note { .. } | Mark::Joint { .. } => Vec::new(),
            };
            for st in strokes {
                let pts: Vec<String> = st
                    .iter()
                    .map(|q| {
                        let (x, y) = at(q[0], q[1]);
                        format!("{},{}", n(x), n(y))
                    })
                    .collect();
                let _ = writeln!(
                    s,
                    "<polyline points=\"{}\" fill=\"none\" stroke=\"{MARK}\" stroke-width=\"1\" vector-effect=\"non-scaling-stroke\"/>",
                    pts.join(" ")
                );
            }
        }
        let pts: Vec<String> = part
            .outline
            .iter()
            .map(|v| {
                let (x, y) = at(v.x_mm, v.y_mm);
                format!("{},{}", n(x), n(y))
            })
            .collect();
        let _ = writeln!(
            s,
            "<polygon points=\"{}\" fill=\"none\" stroke=\"{CUT}\" stroke-width=\"1\" vector-effect=\"non-scaling-stroke\"/>\n</g>",
            pts.join(" ")
        );
    }
    s.push_str("</svg>\n");
    Ok(s)
}
