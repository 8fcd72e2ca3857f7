//! Re-indexing a web so that two chosen families become its grid directions u and v.
//!
//! A web of three families (u, v and a diagonal) can be indexed by any two of them: the steps
//! of two distinct families among (1, 0), (0, 1), (1, −1), (1, 1) have determinant ±1, so
//! every vertex has integer coordinates in their basis and the third family's step becomes a
//! diagonal. The 2 × 2 refinement needs the A-net on u and v; a user's AAG web may carry it on
//! u and a diagonal (the propagation webs do).

use crate::error::WebError;
use crate::web::{Closure, Families, Family, Web};

/// Coordinates of `(i, j)` in the basis of steps `a` and `b` (determinant ±1).
fn solve(a: (i64, i64), b: (i64, i64), (i, j): (i64, i64)) -> (i64, i64) {
    let det = a.0 * b.1 - a.1 * b.0;
    ((i * b.1 - j * b.0) * det, (a.0 * j - a.1 * i) * det)
}

/// The family whose step is `s` or `−s`.
fn family_of(s: (i64, i64)) -> Option<Family> {
    Family::ALL.into_iter().find(|f| {
        let t = f.step();
        t == s || t == (-s.0, -s.1)
    })
}

/// `web` indexed so that family `a` runs along u and `b` along v; the other families follow,
/// with the number of vertices dropped because no quad of the new grid holds them (a corner of
/// the old grid can lie in none). The positions are the same points; node IDs change with the
/// indices. A web closed around (a cylinder) is refused: its seam would not stay a grid line.
pub fn regrid(web: &Web, a: Family, b: Family) -> Result<(Web, usize), WebError> {
    if (a, b) == (Family::U, Family::V) {
        return Ok((web.clone(), 0));
    }
    if web.closure() != Closure::None {
        return Err(WebError::Grid(format!(
            "a closed web cannot be re-indexed onto its {} and {} families",
            a.name(),
            b.name()
        )));
    }
    let (sa, sb) = (a.step(), b.step());
    if sa.0 * sb.1 - sa.1 * sb.0 == 0 {
        return Err(WebError::Grid(format!(
            "families {} and {} are parallel",
            a.name(),
            b.name()
        )));
    }
    let coords: Vec<((i64, i64), crate::web::Vec3)> = web
        .vertices()
        .map(|(i, j, p)| (solve(sa, sb, (i as i64, j as i64)), p))
        .collect();
    let have: std::collections::HashSet<(i64, i64)> = coords.iter().map(|c| c.0).collect();
    let in_quad = |(p, q): (i64, i64)| {
        [(0, 0), (-1, 0), (0, -1), (-1, -1)].iter().any(|(dp, dq)| {
            [(0, 0), (1, 0), (0, 1), (1, 1)]
                .iter()
                .all(|(a, b)| have.contains(&(p + dp + a, q + dq + b)))
        })
    };
    let before = coords.len();
    let coords: Vec<_> = coords.into_iter().filter(|c| in_quad(c.0)).collect();
    let dropped = before - coords.len();
    let min_p = coords.iter().map(|c| c.0.0).min().unwrap_or(0);
    let min_q = coords.iter().map(|c| c.0.1).min().unwrap_or(0);
    let max_p = coords.iter().map(|c| c.0.0).max().unwrap_or(0);
    let max_q = coords.iter().map(|c| c.0.1).max().unwrap_or(0);
    let (rows, cols) = ((max_p - min_p + 1) as usize, (max_q - min_q + 1) as usize);
    let out = Web::try_new(
        rows,
        cols,
        Closure::None,
        coords
            .into_iter()
            .map(|((p, q), x)| ((p - min_p) as usize, (q - min_q) as usize, x)),
    )?;
    let old = web.families();
    let mut fams = Families::none();
    for f in Family::ALL {
        if let Some(role) = old.get(f) {
            let s = solve(sa, sb, f.step());
            let g = family_of(s).ok_or_else(|| {
                WebError::Grid(format!(
                    "family {} has no grid direction on the {} and {} families",
                    f.name(),
                    a.name(),
                    b.name()
                ))
            })?;
            fams.set(g, Some(role));
        }
    }
    Ok((
        out.with_families(fams).with_crop(web.crop().clone()),
        dropped,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::web::{Role, Vec3};

    /// A small planar grid: every vertex keeps its position and every family its lines.
    #[test]
    fn the_a_net_on_u_and_anti_becomes_u_and_v() {
        let (rows, cols) = (5, 4);
        let pos = |i: usize, j: usize| Vec3::new(i as f64, j as f64, 0.1 * (i * j) as f64);
        let web = Web::try_new(
            rows,
            cols,
            Closure::None,
            (0..rows).flat_map(|i| (0..cols).map(move |j| (i, j, pos(i, j)))),
        )
        .expect("grid")
        .with_families(Families::from_pairs(&[
            (Family::U, Role::A),
            (Family::Anti, Role::A),
            (Family::V, Role::G),
        ]));
        let (out, dropped) = regrid(&web, Family::U, Family::Anti).expect("regrid");
        // Two corners of the 5 × 4 grid lie in no quad of u and anti.
        assert_eq!(dropped, 2);
        assert_eq!(out.vertex_count() + dropped, web.vertex_count());
        let f = out.families();
        assert_eq!(f.get(Family::U), Some(Role::A));
        assert_eq!(f.get(Family::V), Some(Role::A));
        assert_eq!(
            [Family::Diag, Family::Anti]
                .iter()
                .filter(|g| f.get(**g) == Some(Role::G))
                .count(),
            1
        );
        // The old u-lines are the new u-lines: consecutive points one unit apart in x.
        let mut checked = 0;
        for (i, j, p) in out.vertices() {
            if let Some(q) = out.position(i + 1, j) {
                assert!(((q - p) - Vec3::new(1.0, 0.0, (q - p).z)).norm() < 1e-12);
                checked += 1;
            }
        }
        assert!(checked >= 12, "{checked} u-edges compared");
    }
}
