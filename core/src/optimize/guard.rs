//! The fold guard: a step is refused when it folds a polyline, collapses an edge or flips a
//! face that the web had not folded, collapsed or flipped before.

use crate::web::Vec3;

use super::problem::{COLLAPSE_FRACTION, Problem};

impl Problem {
    /// Applies `delta` unless it folds a polyline beyond `limit_deg` or flips a quad; returns
    /// what it would have folded otherwise (and leaves `x` unchanged).
    pub(crate) fn try_step(&mut self, delta: &[f64], limit_deg: f64) -> Option<String> {
        let new: Vec<f64> = self.x.iter().zip(delta).map(|(a, d)| a + d).collect();
        let fold = self.check_step(&new, limit_deg);
        if fold.is_none() {
            self.x = new;
        }
        fold
    }

    /// What moving from the current variables to `new` would fold (see [`Problem::try_step`]).
    pub(crate) fn check_step(&self, new: &[f64], limit_deg: f64) -> Option<String> {
        if new.iter().any(|v| !v.is_finite()) {
            return Some("non-finite step".into());
        }
        let p = |x: &[f64], b: u32| {
            let b = b as usize;
            Vec3::new(x[b], x[b + 1], x[b + 2])
        };
        let limit = limit_deg.to_radians().cos();
        for line in &self.lines {
            for w in line.windows(3) {
                let (a, b) = (p(new, w[1]) - p(new, w[0]), p(new, w[2]) - p(new, w[1]));
                let c = a.dot(&b) / (a.norm() * b.norm());
                if c < limit {
                    let was = {
                        let (a0, b0) = (
                            p(&self.x, w[1]) - p(&self.x, w[0]),
                            p(&self.x, w[2]) - p(&self.x, w[1]),
                        );
                        a0.dot(&b0) / (a0.norm() * b0.norm())
                    };
                    // A fold the input already had is not the step's doing.
                    if was >= limit {
                        return Some(format!(
                            "turning angle {:.1} deg at {}",
                            c.clamp(-1.0, 1.0).acos().to_degrees(),
                            self.name(w[1])
                        ));
                    }
                }
            }
        }
        for &(a, b, len) in &self.edges {
            let now = (p(new, b) - p(new, a)).norm();
            if now < COLLAPSE_FRACTION * len && now < (p(&self.x, b) - p(&self.x, a)).norm() {
                return Some(format!(
                    "edge {}–{} shrinks to {:.1} % of its length",
                    self.name(a),
                    self.name(b),
                    100.0 * now / len
                ));
            }
        }
        for q in &self.quads {
            let n_old =
                (p(&self.x, q[2]) - p(&self.x, q[0])).cross(&(p(&self.x, q[3]) - p(&self.x, q[1])));
            let n_new = (p(new, q[2]) - p(new, q[0])).cross(&(p(new, q[3]) - p(new, q[1])));
            if n_old.dot(&n_new) <= 0.0 {
                return Some(format!("face flip at quad of {}", self.name(q[0])));
            }
        }
        None
    }
}
