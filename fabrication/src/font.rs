//! A single-stroke font for engraved labels: every glyph is a few polylines on a 4 × 6 grid,
//! so a laser or router marks text as lines (cut files carry no fonts).

/// Glyph strokes: polylines separated by `;`, points `x,y` separated by spaces.
fn glyph(c: char) -> &'static str {
    match c {
        '0' => "0,0 4,0 4,6 0,6 0,0; 0,0 4,6",
        '1' => "1,5 2,6 2,0; 1,0 3,0",
        '2' => "0,5 1,6 3,6 4,5 4,4 0,0 4,0",
        '3' => "0,6 4,6 2,4 4,2 4,1 3,0 1,0 0,1",
        '4' => "3,0 3,6 0,2 4,2",
        '5' => "4,6 0,6 0,3 3,3 4,2 4,1 3,0 0,0",
        '6' => "4,6 1,6 0,5 0,1 1,0 3,0 4,1 4,2 3,3 0,3",
        '7' => "0,6 4,6 1,0",
        '8' => "1,3 0,4 0,5 1,6 3,6 4,5 4,4 3,3 1,3 0,2 0,1 1,0 3,0 4,1 4,2 3,3",
        '9' => "0,0 3,0 4,1 4,5 3,6 1,6 0,5 0,4 1,3 4,3",
        'A' => "0,0 0,4 2,6 4,4 4,0; 0,3 4,3",
        'B' => "0,0 0,6 3,6 4,5 4,4 3,3 0,3; 3,3 4,2 4,1 3,0 0,0",
        'C' => "4,6 0,6 0,0 4,0",
        'D' => "0,0 0,6 2,6 4,4 4,2 2,0 0,0",
        'E' => "4,6 0,6 0,0 4,0; 0,3 3,3",
        'F' => "4,6 0,6 0,0; 0,3 3,3",
        'G' => "4,5 4,6 0,6 0,0 4,0 4,3 2,3",
        'H' => "0,0 0,6; 4,0 4,6; 0,3 4,3",
        'I' => "1,6 3,6; 2,6 2,0; 1,0 3,0",
        'J' => "4,6 4,1 3,0 1,0 0,1",
        'K' => "0,0 0,6; 4,6 0,3 4,0",
        'L' => "0,6 0,0 4,0",
        'M' => "0,0 0,6 2,3 4,6 4,0",
        'N' => "0,0 0,6 4,0 4,6",
        'O' => "0,0 4,0 4,6 0,6 0,0",
        'P' => "0,0 0,6 4,6 4,3 0,3",
        // Lower case as the IDs use it (pieces `-p1`, segments `-s01`, mullions `-m01`), on
        // the capital's grid with a 4-unit x-height and no descender, so the label's box holds.
        'm' => "0,0 0,4; 0,3 1,4 2,3 2,0; 2,3 3,4 4,3 4,0",
        'p' => "0,0 0,4 3,4 4,3 4,2 3,1 0,1",
        's' => "4,4 1,4 0,3 1,2 3,2 4,1 3,0 0,0",
        'Q' => "0,0 4,0 4,6 0,6 0,0; 2,2 4,0",
        'R' => "0,0 0,6 4,6 4,3 0,3 4,0",
        'S' => "4,6 0,6 0,3 4,3 4,0 0,0",
        'T' => "0,6 4,6; 2,6 2,0",
        'U' => "0,6 0,0 4,0 4,6",
        'V' => "0,6 2,0 4,6",
        'W' => "0,6 1,0 2,3 3,0 4,6",
        'X' => "0,0 4,6; 0,6 4,0",
        'Y' => "0,6 2,3 4,6; 2,3 2,0",
        'Z' => "0,6 4,6 0,0 4,0",
        '-' => "1,3 3,3",
        '_' => "0,0 4,0",
        '.' => "2,0 2,1",
        ':' => "2,1 2,2; 2,4 2,5",
        '/' => "0,0 4,6",
        '+' => "0,3 4,3; 2,1 2,5",
        '=' => "0,2 4,2; 0,4 4,4",
        '(' => "3,6 2,5 2,1 3,0",
        ')' => "1,6 2,5 2,1 1,0",
        '%' => "0,0 4,6; 0,6 1,6 1,5 0,5 0,6; 3,1 4,1 4,0 3,0 3,1",
        'x' => "1,1 3,3; 1,3 3,1",
        _ => "",
    }
}

/// Advance per character in grid units (glyph width 4 plus spacing).
const ADVANCE: f64 = 5.5;

/// The polylines of `text` with its lower left at `(x, y)` and capital height `height`
/// (same units as the coordinates). Lower-case letters are drawn as capitals but for those
/// the IDs use (`m`, `p`, `s`, `x`), so the engraving reads as the schedules do; characters
/// the font lacks leave a space.
pub fn text_polylines(text: &str, x: f64, y: f64, height: f64) -> Vec<Vec<[f64; 2]>> {
    let s = height / 6.0;
    let mut out = Vec::new();
    for (k, c) in text.chars().enumerate() {
        let c = if matches!(c, 'x' | 'm' | 'p' | 's') {
            c
        } else {
            c.to_ascii_uppercase()
        };
        let ox = x + k as f64 * ADVANCE * s;
        for stroke in glyph(c).split(';') {
            let pts: Vec<[f64; 2]> = stroke
                .split_whitespace()
                .filter_map(|p| {
                    let (a, b) = p.split_once(',')?;
                    Some([
                        ox + a.parse::<f64>().ok()? * s,
                        y + b.parse::<f64>().ok()? * s,
                    ])
                })
                .collect();
            if pts.len() >= 2 {
                out.push(pts);
            }
        }
    }
    out
}

/// Width of `text` at `height`.
pub fn text_width(text: &str, height: f64) -> f64 {
    let n = text.chars().count() as f64;
    if n == 0.0 {
        0.0
    } else {
        ((n - 1.0) * ADVANCE + 4.0) * height / 6.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_id_character_has_strokes() {
        for c in "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ-".chars() {
            assert!(
                !text_polylines(&c.to_string(), 0.0, 0.0, 6.0).is_empty(),
                "{c}"
            );
        }
        let w = text_width("R-A1-017", 6.0);
        assert!((w - (7.0 * 5.5 + 4.0)).abs() < 1e-12);
    }

    #[test]
    fn the_lower_case_of_ids_is_engraved_as_written_inside_the_capital_box() {
        for c in ['m', 'p', 's', 'x'] {
            let lower = text_polylines(&c.to_string(), 0.0, 0.0, 6.0);
            let upper = text_polylines(&c.to_ascii_uppercase().to_string(), 0.0, 0.0, 6.0);
            assert_ne!(lower, upper, "{c} is drawn as its capital");
            for p in lower.iter().flatten() {
                assert!(
                    (0.0..=4.0).contains(&p[0]) && (0.0..=6.0).contains(&p[1]),
                    "{c}"
                );
            }
        }
    }
}
