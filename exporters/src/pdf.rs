//! A small PDF writer for the fabrication book: pages of lines, circles and text in the two
//! standard fonts every reader has (Helvetica, Courier: not embedded). Coordinates are in
//! millimetres from the lower left of the page. No dates or IDs are written, so the same book
//! gives the same bytes.

use std::fmt::Write;

use crate::fmt_fixed;

/// Millimetres to PDF points.
const PT_PER_MM: f64 = 72.0 / 25.4;

/// A3 landscape (mm).
pub const A3_LANDSCAPE_MM: (f64, f64) = (420.0, 297.0);

/// Which standard font text is set in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Font {
    /// Proportional, for headings.
    Sans,
    /// Fixed width, for tables (the fonts carry no metrics here, so columns are counted).
    Mono,
}

/// One page being drawn.
#[derive(Debug, Clone, Default)]
pub struct Page {
    ops: String,
}

fn p(v: f64) -> String {
    fmt_fixed(v * PT_PER_MM, 3)
}

fn escape(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '(' | ')' | '\\' => {
                out.push('\\');
                out.push(c);
            }
            c if c.is_ascii() && !c.is_ascii_control() => out.push(c),
            // Outside WinAnsi's ASCII part: a neutral stand-in keeps the stream valid.
            'Ø' => out.push_str("\\330"),
            '°' => out.push_str("\\260"),
            '×' => out.push('x'),
            _ => out.push('?'),
        }
    }
    out
}

impl Page {
    pub fn new() -> Self {
        Page::default()
    }

    /// Stroke colour (0–1) and line width (mm) for what follows.
    pub fn pen(&mut self, rgb: [f64; 3], width_mm: f64) {
        let _ = writeln!(
            self.ops,
            "{} {} {} RG {} w",
            fmt_fixed(rgb[0], 3),
            fmt_fixed(rgb[1], 3),
            fmt_fixed(rgb[2], 3),
            p(width_mm)
        );
    }

    /// An open (or closed) polyline.
    pub fn polyline(&mut self, pts: &[[f64; 2]], closed: bool) {
        if pts.len() < 2 {
            return;
        }
        let _ = write!(self.ops, "{} {} m", p(pts[0][0]), p(pts[0][1]));
        for q in &pts[1..] {
            let _ = write!(self.ops, " {} {} l", p(q[0]), p(q[1]));
        }
        self.ops.push_str(if closed { " s\n" } else { " S\n" });
    }

    pub fn line(&mut self, a: [f64; 2], b: [f64; 2]) {
        self.polyline(&[a, b], false);
    }

    /// A circle by four Bézier quarters.
    pub fn circle(&mut self, c: [f64; 2], r: f64) {
        let k = 0.552_284_749_8 * r;
        let (x, y) = (c[0], c[1]);
        let _ = writeln!(
            self.ops,
            "{} {} m {} {} {} {} {} {} c {} {} {} {} {} {} c {} {} {} {} {} {} c {} {} {} {} {} {} c s",
            p(x + r),
            p(y),
            p(x + r),
            p(y + k),
            p(x + k),
            p(y + r),
            p(x),
            p(y + r),
            p(x - k),
            p(y + r),
            p(x - r),
            p(y + k),
            p(x - r),
            p(y),
            p(x - r),
            p(y - k),
            p(x - k),
            p(y - r),
            p(x),
            p(y - r),
            p(x + k),
            p(y - r),
            p(x + r),
            p(y - k),
            p(x + r),
            p(y)
        );
    }

    /// Text with its baseline start at `at` (mm), `size_mm` high.
    pub fn text(&mut self, at: [f64; 2], size_mm: f64, font: Font, s: &str) {
        let f = match font {
            Font::Sans => "F1",
            Font::Mono => "F2",
        };
        let _ = writeln!(
            self.ops,
            "BT /{f} {} Tf {} {} Td ({}) Tj ET",
            p(size_mm),
            p(at[0]),
            p(at[1]),
            escape(s)
        );
    }
}

/// Writes the pages as one PDF document of `size_mm` pages.
/// What a PDF reader shows of the document (its Info dictionary). No dates: the same build
/// gives the same bytes.
#[derive(Debug, Clone, Default)]
pub struct DocInfo {
    pub title: String,
    pub subject: String,
    pub keywords: String,
}

pub fn document(pages: &[Page], size_mm: (f64, f64), info: &DocInfo) -> Vec<u8> {
    let mut objects: Vec<String> = Vec::new();
    let n_pages = pages.len();
    // 1 catalog, 2 pages, 3 and 4 fonts, then page and content objects in pairs.
    objects.push("<< /Type /Catalog /Pages 2 0 R >>".into());
    let kids: Vec<String> = (0..n_pages).map(|k| format!("{} 0 R", 5 + 2 * k)).collect();
    objects.push(format!(
        "<< /Type /Pages /Count {n_pages} /Kids [{}] >>",
        kids.join(" ")
    ));
    objects.push(
        "<< /Type /Font /Subtype /Type1 /BaseFont /Helvetica /Encoding /WinAnsiEncoding >>".into(),
    );
    objects.push(
        "<< /Type /Font /Subtype /Type1 /BaseFont /Courier /Encoding /WinAnsiEncoding >>".into(),
    );
    for (k, page) in pages.iter().enumerate() {
        objects.push(format!(
            "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {} {}] /Resources << /Font << /F1 3 0 \
             R /F2 4 0 R >> >> /Contents {} 0 R >>",
            p(size_mm.0),
            p(size_mm.1),
            6 + 2 * k
        ));
        objects.push(format!(
            "<< /Length {} >>\nstream\n{}endstream",
            page.ops.len(),
            page.ops
        ));
    }
    objects.push(format!(
        "<< /Title ({}) /Subject ({}) /Keywords ({}) /Creator (Lamella {}) /Producer (Lamella) >>",
        escape(&info.title),
        escape(&info.subject),
        escape(&info.keywords),
        env!("CARGO_PKG_VERSION")
    ));
    let info_id = objects.len();
    let mut out = b"%PDF-1.4\n%\xE2\xE3\xCF\xD3\n".to_vec();
    let mut offsets = Vec::new();
    for (k, o) in objects.iter().enumerate() {
        offsets.push(out.len());
        out.extend_from_slice(format!("{} 0 obj\n{o}\nendobj\n", k + 1).as_bytes());
    }
    let xref = out.len();
    let mut x = format!("xref\n0 {}\n0000000000 65535 f \n", objects.len() + 1);
    for off in offsets {
        let _ = writeln!(x, "{off:010} 00000 n ");
    }
    let _ = write!(
        x,
        "trailer\n<< /Size {} /Root 1 0 R /Info {info_id} 0 R >>\nstartxref\n{xref}\n%%EOF\n",
        objects.len() + 1
    );
    out.extend_from_slice(x.as_bytes());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xref_offsets_point_at_objects() {
        let mut pg = Page::new();
        pg.pen([1.0, 0.0, 0.0], 0.2);
        pg.line([10.0, 10.0], [100.0, 10.0]);
        pg.text([10.0, 20.0], 5.0, Font::Sans, "Lamella (test) Ø9");
        let doc = document(&[pg], A3_LANDSCAPE_MM, &DocInfo::default());
        let find = |needle: &[u8]| {
            doc.windows(needle.len())
                .rposition(|w| w == needle)
                .expect("found")
        };
        let tail = &doc[find(b"startxref\n") + 10..];
        let start: usize = std::str::from_utf8(tail)
            .ok()
            .and_then(|s| s.lines().next())
            .and_then(|s| s.parse().ok())
            .expect("startxref");
        assert!(doc[start..].starts_with(b"xref"));
        let entry = std::str::from_utf8(&doc[start..])
            .ok()
            .and_then(|s| s.lines().nth(3))
            .expect("entry")
            .to_string();
        let off: usize = entry[..10].parse().expect("offset");
        assert!(doc[off..].starts_with(b"1 0 obj"));
    }
}
