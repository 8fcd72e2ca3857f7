//! The title blocks of a build: every page of the book and every nested sheet (DXF INFO layer,
//! SVG description) names the project, its drawing number, revision, date and status as the
//! project file gives them, and every SVG stroke keeps one screen pixel at any zoom.

use std::path::Path;

/// Checks the title blocks of the build in `out` against the project's `[scenario]` values
/// `revision`, `date` (or "not dated") and `status`; returns how many were compared.
pub fn check_title_blocks(out: &Path, revision: &str, date: &str, status: &str) -> usize {
    let tail = format!("| revision {revision} | {date} | {status}");
    let pages: Vec<String> = super::outputs::pdf_pages(&out.join("book.pdf"), false)
        .into_iter()
        .filter(|p| !p.trim().is_empty())
        .collect();
    let total = pages.len();
    assert!(total > 3, "a book of {total} pages");
    let mut compared = 0;
    for (k, p) in pages.iter().enumerate() {
        let n = k + 1;
        let flat = p.split_whitespace().collect::<Vec<_>>().join(" ");
        let want = format!("{tail} | page {n} of {total}");
        assert!(flat.contains(&want), "page {n} lacks `{want}`");
        assert!(
            flat.contains(&format!("-B{n:03} | revision")),
            "page {n} lacks its drawing number"
        );
        compared += 1;
    }
    let mut sheets = 0;
    for e in std::fs::read_dir(out.join("sheets")).expect("sheets") {
        let p = e.expect("entry").path();
        let id = p
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("")
            .to_string();
        let body = std::fs::read_to_string(&p).expect("sheet text");
        match p.extension().and_then(|e| e.to_str()) {
            Some("dxf") => {
                let block = format!("| drawing {id} {tail}");
                assert!(body.contains(&block), "{id}.dxf lacks `{block}`");
            }
            Some("svg") => {
                assert!(
                    body.contains(&format!("| drawing {id} {tail}</desc>")),
                    "{id}.svg desc"
                );
                let strokes = body.matches("stroke=\"").count();
                let fixed = body.matches("vector-effect=\"non-scaling-stroke\"").count();
                assert!(
                    strokes > 0 && fixed == strokes,
                    "{id}.svg: {fixed} of {strokes} strokes"
                );
            }
            _ => continue,
        }
        sheets += 1;
    }
    assert!(sheets >= 2, "{sheets} sheet files");
    compared + sheets
}
