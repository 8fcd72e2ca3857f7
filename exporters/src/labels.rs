//! Placing short labels on a drawing so that none lies over another: each label tries its
//! wanted place first, then places stepped away from it, and takes the first whose box is
//! clear of every label placed before it (the wanted place when none is).

use crate::pdf::{Font, Page};

/// Advance of a character as a fraction of the font size: the monospaced font's, and a
/// generous mean for the proportional one (digits and capitals of Helvetica are 0.56–0.72).
const MONO_ADVANCE: f64 = 0.6;
const SANS_ADVANCE: f64 = 0.62;
/// Clear space (mm) kept between two labels' boxes.
const GAP_MM: f64 = 0.4;

/// The labels placed so far on one drawing, as boxes `[x0, y0, x1, y1]` (mm on the page).
#[derive(Default)]
pub(crate) struct Labels {
    boxes: Vec<[f64; 4]>,
}

/// The box of `text` set at `at` (its baseline's start) in `size_mm`: descenders down to a
/// quarter of the size, capitals up to three quarters.
fn text_box(at: [f64; 2], size_mm: f64, font: Font, text: &str) -> [f64; 4] {
    let advance = match font {
        Font::Mono => MONO_ADVANCE,
        Font::Sans => SANS_ADVANCE,
    };
    let w = advance * size_mm * text.chars().count() as f64;
    [
        at[0],
        at[1] - 0.25 * size_mm,
        at[0] + w,
        at[1] + 0.75 * size_mm,
    ]
}

fn clear(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[2] + GAP_MM <= b[0] || b[2] + GAP_MM <= a[0] || a[3] + GAP_MM <= b[1] || b[3] + GAP_MM <= a[1]
}

impl Labels {
    /// Keeps a box free that is not a label (a mark the labels must not cover).
    pub fn reserve(&mut self, b: [f64; 4]) {
        self.boxes.push(b);
    }

    /// Sets `text` at `at` or, when that overlaps a label already placed, at the first clear
    /// one of the places a line, two, three and four lines up or down, then beside it (level,
    /// a line or two up or down). Returns where it went.
    pub fn place(
        &mut self,
        pg: &mut Page,
        at: [f64; 2],
        size_mm: f64,
        font: Font,
        text: &str,
    ) -> [f64; 2] {
        let step = size_mm + 2.0 * GAP_MM;
        let side = text_box([0.0, 0.0], size_mm, font, text)[2] + 2.0 * GAP_MM;
        let mut tries = vec![[0.0, 0.0]];
        for k in 1..=4 {
            let d = step * k as f64;
            tries.extend([[0.0, d], [0.0, -d]]);
        }
        for x in [side, -side] {
            for k in 0..=2 {
                let d = step * k as f64;
                tries.extend([[x, d], [x, -d]]);
            }
        }
        let chosen = tries
            .iter()
            .map(|o| [at[0] + o[0], at[1] + o[1]])
            .find(|p| {
                let b = text_box(*p, size_mm, font, text);
                self.boxes.iter().all(|o| clear(&b, o))
            })
            .unwrap_or(at);
        self.boxes.push(text_box(chosen, size_mm, font, text));
        pg.text(chosen, size_mm, font, text);
        chosen
    }

    /// Whether any two boxes placed overlap (for tests).
    #[cfg(test)]
    pub fn any_overlap(&self) -> bool {
        (0..self.boxes.len())
            .any(|i| (i + 1..self.boxes.len()).any(|j| !clear(&self.boxes[i], &self.boxes[j])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ten labels wanted at one place all find their own.
    #[test]
    fn crowded_labels_move_apart() {
        let mut pg = Page::new();
        let mut l = Labels::default();
        for k in 0..10 {
            l.place(
                &mut pg,
                [50.0, 50.0],
                2.0,
                Font::Mono,
                &format!("label {k}"),
            );
        }
        assert_eq!(l.boxes.len(), 10);
        assert!(!l.any_overlap());
    }
}
