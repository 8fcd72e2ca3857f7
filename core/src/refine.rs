//! 2 × 2 refinement of an AAG web (paper §3.4) and the shifted geodesics of the bamboo roof.
//!
//! Refined vertex `(2i, 2j)` is node `(i, j)`; `(2i + 1, 2j)` and `(2i, 2j + 1)` are the
//! midpoints of its u- and v-edges; `(2i + 1, 2j + 1)` is the centre of its quad. The original A
//! polylines are the refined lines of even index; they stay asymptotic when every refined vertex
//! on them has a planar star with the crossing refined line, so stars are required everywhere
//! but at face centres. The refined anti-diagonals (or diagonals) of odd index `I − J` pass
//! through A-edge midpoints only: these are the shifted geodesics. Optimizing the refined web
//! (see [`crate::optimize`]) makes both exact.

use crate::error::WebError;
use crate::web::{Family, Refinement, Role, Vec3, VertexTag, Web};

/// Subdivides `web` bilinearly and tags every refined vertex.
///
/// The web must have A roles on u and v (the A-net the refinement keeps) and its G family on a
/// diagonal direction; an AAG web with its A-net on other families is first re-indexed so
/// (see [`with_a_net_on_uv`]). With `shifted_geodesics`, the G constraint moves to the refined
/// diagonals through the A-edge midpoints; otherwise it stays on the lines through the nodes.
pub fn subdivide(web: &Web, shifted_geodesics: bool) -> Result<Web, WebError> {
    let f = web.families();
    if f.get(Family::U) != Some(Role::A) || f.get(Family::V) != Some(Role::A) {
        if f.with_role(Role::A).len() == 2 {
            return subdivide(&with_a_net_on_uv(web)?, shifted_geodesics);
        }
        return Err(WebError::Families(format!(
            "refinement keeps an A-net on u and v; this web is {}",
            f.describe()
        )));
    }
    let g = f.with_role(Role::G);
    if g.len() != 1 || !matches!(g[0], Family::Diag | Family::Anti) {
        return Err(WebError::Families(format!(
            "refinement needs one geodesic diagonal family; this web is {}",
            f.describe()
        )));
    }
    let (rows, cols) = (web.rows(), web.cols());
    let (rr, rc) = (2 * rows - 1, 2 * cols - 1);
    let mut verts = Vec::new();
    let mut tags = vec![None; rr * rc];
    let mut put = |ri: usize, rj: usize, p: Vec3, t: VertexTag, verts: &mut Vec<_>| {
        verts.push((ri, rj, p));
        tags[ri * rc + rj] = Some(t);
    };
    for (i, j, p) in web.vertices() {
        put(2 * i, 2 * j, p, VertexTag::Node { i, j }, &mut verts);
        if let Some(q) = web.position(i + 1, j) {
            put(
                2 * i + 1,
                2 * j,
                0.5 * (p + q),
                VertexTag::MidU { i, j },
                &mut verts,
            );
        }
        if let Some(q) = web.position(i, j + 1) {
            put(
                2 * i,
                2 * j + 1,
                0.5 * (p + q),
                VertexTag::MidV { i, j },
                &mut verts,
            );
        }
        if let Some(c) = web.quad(i, j) {
            let centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
            put(
                2 * i + 1,
                2 * j + 1,
                centre,
                VertexTag::Face { i, j },
                &mut verts,
            );
        }
    }
    if web.closure() != crate::web::Closure::None {
        return Err(WebError::Grid(
            "refinement of closed (cylindrical) webs is not supported".into(),
        ));
    }
    let refined = Web::try_new(rr, rc, web.closure(), verts)?
        .with_families(f)
        .with_crop(web.crop().clone());
    refined.with_refinement(Refinement { shifted_geodesics }, tags)
}

/// `web` re-indexed so that its two A families run along u and v, and its G family along a
/// diagonal: a web whose A-net is on v and a diagonal (the published propagation web's) is
/// sheared, `(i, j) ↦ (i + j, i)` there, so the refinement can keep it. The grid steps of the
/// two A families must form a unimodular pair (any two of u, v and one diagonal do; the two
/// diagonals do not). Vertices on no quad of the new grid (corners the A-net's parallelograms
/// miss) are left out. Positions and the crop are unchanged; node IDs follow the new grid.
pub fn with_a_net_on_uv(web: &Web) -> Result<Web, WebError> {
    let f = web.families();
    let (a, g) = (f.with_role(Role::A), f.with_role(Role::G));
    if a.len() != 2 || g.len() != 1 {
        return Err(WebError::Families(format!(
            "an AAG web has two A families and one G family; this web is {}",
            f.describe()
        )));
    }
    if web.closure() != crate::web::Closure::None {
        return Err(WebError::Grid(
            "re-indexing a closed (cylindrical) web is not supported".into(),
        ));
    }
    let (s1, s2) = (a[0].step(), a[1].step());
    let det = s1.0 * s2.1 - s1.1 * s2.0;
    if det.abs() != 1 {
        return Err(WebError::Families(format!(
            "the A families {} and {} do not span the grid one step at a time",
            a[0].name(),
            a[1].name()
        )));
    }
    // The inverse of the matrix with columns s1, s2: A-net steps become unit steps.
    let map = |i: i64, j: i64| ((s2.1 * i - s2.0 * j) * det, (s1.0 * j - s1.1 * i) * det);
    let gs = g[0].step();
    let g_new = match map(gs.0, gs.1) {
        (1, 1) | (-1, -1) => Family::Anti,
        (1, -1) | (-1, 1) => Family::Diag,
        other => {
            return Err(WebError::Families(format!(
                "the G family {} does not become a diagonal of the A-net (step {other:?})",
                g[0].name()
            )));
        }
    };
    let moved: Vec<(i64, i64, Vec3)> = web
        .vertices()
        .map(|(i, j, p)| {
            let (x, y) = map(i as i64, j as i64);
            (x, y, p)
        })
        .collect();
    let (x0, y0) = moved
        .iter()
        .fold((i64::MAX, i64::MAX), |m, v| (m.0.min(v.0), m.1.min(v.1)));
    let shifted: Vec<(usize, usize, Vec3)> = moved
        .iter()
        .map(|&(x, y, p)| ((x - x0) as usize, (y - y0) as usize, p))
        .collect();
    let span = |k: fn(&(usize, usize, Vec3)) -> usize| shifted.iter().map(k).max().unwrap_or(0) + 1;
    let kept = crate::web::keep_on_quads(span(|v| v.0), span(|v| v.1), shifted);
    let rows = kept.iter().map(|v| v.0).max().unwrap_or(0) + 1;
    let cols = kept.iter().map(|v| v.1).max().unwrap_or(0) + 1;
    Ok(Web::try_new(rows, cols, crate::web::Closure::None, kept)?
        .with_families(crate::web::Families::from_pairs(&[
            (Family::U, Role::A),
            (Family::V, Role::A),
            (g_new, Role::G),
        ]))
        .with_crop(web.crop().clone()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::web::{Closure, Families};

    #[test]
    fn tags_and_positions_of_a_single_quad() {
        let v = [(0, 0), (1, 0), (1, 1), (0, 1)]
            .map(|(i, j)| (i, j, Vec3::new(i as f64, j as f64, (i * j) as f64)));
        let web = Web::try_new(2, 2, Closure::None, v)
            .expect("quad")
            .with_families(Families::from_pairs(&[
                (Family::U, Role::A),
                (Family::V, Role::A),
                (Family::Anti, Role::G),
            ]));
        let r = subdivide(&web, true).expect("refined");
        assert_eq!((r.rows(), r.cols(), r.vertex_count()), (3, 3, 9));
        assert_eq!(r.tag(1, 1), Some(VertexTag::Face { i: 0, j: 0 }));
        assert_eq!(r.tag(1, 0), Some(VertexTag::MidU { i: 0, j: 0 }));
        assert_eq!(r.position(1, 1), Some(Vec3::new(0.5, 0.5, 0.25)));
        assert!(!r.star_required(1, 1));
        assert!(r.geodesic_required(0, 1) && !r.geodesic_required(0, 0));
    }

    /// An A-net on v and the diagonal (the propagation web's convention) comes out on u and
    /// v: every kept vertex is where the shear `(i, j) ↦ (i + j, i)` puts it, its new u- and
    /// v-neighbours are its old v- and diagonal neighbours, and only vertices on no
    /// parallelogram of the A-net are left out (checked against the old grid here).
    #[test]
    fn an_a_net_on_v_and_the_diagonal_is_sheared_onto_u_and_v() {
        let (rows, cols) = (5usize, 4usize);
        let pos = |i: usize, j: usize| Vec3::new(i as f64, j as f64, 0.1 * (i * j) as f64);
        let verts = (0..rows).flat_map(|i| (0..cols).map(move |j| (i, j, pos(i, j))));
        let web = Web::try_new(rows, cols, Closure::None, verts)
            .expect("grid")
            .with_families(Families::from_pairs(&[
                (Family::U, Role::G),
                (Family::V, Role::A),
                (Family::Diag, Role::A),
            ]));
        let r = with_a_net_on_uv(&web).expect("re-indexed");
        let f = r.families();
        assert_eq!(f.get(Family::U), Some(Role::A));
        assert_eq!(f.get(Family::V), Some(Role::A));
        assert_eq!(f.get(Family::Anti), Some(Role::G));
        // Old vertex (i, j) lies on a parallelogram (v, v + V, v + U, v + U − V) of the A-net
        // when one of the four it can be a corner of is inside the old grid.
        let inside = |i: i64, j: i64| i >= 0 && j >= 0 && i < rows as i64 && j < cols as i64;
        let corner_of = |i: i64, j: i64, di: i64, dj: i64| {
            let (bi, bj) = (i - di, j - dj);
            [(0, 0), (0, 1), (1, 0), (1, -1)]
                .iter()
                .all(|(a, b)| inside(bi + a, bj + b))
        };
        let mut expected = 0;
        for i in 0..rows as i64 {
            for j in 0..cols as i64 {
                if [(0, 0), (0, 1), (1, 0), (1, -1)]
                    .iter()
                    .any(|&(di, dj)| corner_of(i, j, di, dj))
                {
                    expected += 1;
                    // Shifted by the smallest i + j (0) and the smallest i (0) kept.
                    let (a, b) = ((i + j) as usize, i as usize);
                    assert_eq!(r.position(a, b), Some(pos(i as usize, j as usize)));
                }
            }
        }
        assert_eq!(r.vertex_count(), expected);
        assert!(expected < rows * cols, "the corners are left out");
        // A new u-step is an old v-step; a new v-step an old diagonal step.
        let (a, b) = (3usize, 1usize);
        let (i, j) = (b, a - b);
        assert_eq!(r.position(a + 1, b), Some(pos(i, j + 1)));
        assert_eq!(r.position(a, b + 1), Some(pos(i + 1, j - 1)));
    }
}
