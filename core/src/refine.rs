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
/// diagonal direction. With `shifted_geodesics`, the G constraint moves to the refined
/// diagonals through the A-edge midpoints; otherwise it stays on the lines through the nodes.
pub fn subdivide(web: &Web, shifted_geodesics: bool) -> Result<Web, WebError> {
    let f = web.families();
    if f.get(Family::U) != Some(Role::A) || f.get(Family::V) != Some(Role::A) {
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
}
