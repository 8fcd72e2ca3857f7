//! End cuts of a web nobody cropped: a user's web has no crop planes, so each strip ends at
//! its boundary vertices on the plane through the web's boundary there and the surface normal,
//! unless a plane the project gives (`[[web.boundary]]`) lies within reach of that end.

use std::collections::BTreeMap;

use lamella_core::strips::{LamellaLine, LinePoint};
use lamella_core::{CropPlane, Vec3, Web};

use crate::FabricationError;

/// Boundary edges walked each way from an end vertex for the boundary's direction there: a
/// web re-indexed onto its A-net has staircase boundaries (an edge along u, one along v, and
/// again; two edges of each after the 2 × 2 refinement), whose direction only shows over a
/// few edges.
const WALK_EDGES: usize = 4;

/// Grid neighbours of `v` joined to it by a boundary edge: an edge with a quad on one side
/// only.
fn boundary_neighbours(web: &Web, (i, j): (usize, usize)) -> Vec<(usize, usize)> {
    let quad = |a: i64, b: i64| -> bool {
        web.offset(i, j, a, b)
            .is_some_and(|(p, q)| web.quad_corners(p, q).is_some())
    };
    let mut out = Vec::new();
    // An edge along i from v has the quads (v, v + i, v + j, …) and (v − j, …) beside it.
    for (di, dj) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
        let Some((a, b)) = web
            .offset(i, j, di, dj)
            .filter(|&(a, b)| web.position(a, b).is_some())
        else {
            continue;
        };
        let (lo_i, lo_j) = (di.min(0), dj.min(0));
        let sides = if di != 0 {
            [quad(lo_i, 0), quad(lo_i, -1)]
        } else {
            [quad(0, lo_j), quad(-1, lo_j)]
        };
        if sides[0] != sides[1] {
            out.push((a, b));
        }
    }
    out
}

/// The point [`WALK_EDGES`] boundary edges from `v` along the boundary, leaving through `first`
/// (fewer where the walk meets a vertex with other than two boundary edges).
fn walk(web: &Web, v: (usize, usize), first: (usize, usize)) -> Option<Vec3> {
    let (mut prev, mut cur) = (v, first);
    for _ in 1..WALK_EDGES {
        let nb = boundary_neighbours(web, cur);
        let next = match nb.as_slice() {
            [a, b] if *a == prev => *b,
            [a, b] if *b == prev => *a,
            _ => break,
        };
        if next == v {
            break;
        }
        (prev, cur) = (cur, next);
    }
    web.position(cur.0, cur.1)
}

/// The plane through the web's boundary at end point `end` (its tangent there and the
/// surface normal), its normal pointing away from `inner` (the line's next point inwards).
/// `None` when the end is not on the boundary or the boundary has no direction there.
fn boundary_plane(web: &Web, end: &LinePoint, inner: &Vec3) -> Option<CropPlane> {
    let nb = boundary_neighbours(web, end.vertex);
    let tangent = match nb.as_slice() {
        [q] => walk(web, end.vertex, *q)? - end.position,
        [q1, q2] => walk(web, end.vertex, *q2)? - walk(web, end.vertex, *q1)?,
        _ => return None,
    };
    let mut m = tangent.cross(&end.normal);
    if !(m.norm() > 1e-12) {
        return None;
    }
    m = m.normalize();
    if m.dot(&(end.position - inner)) < 0.0 {
        m = -m;
    }
    Some(CropPlane {
        point: [end.position.x, end.position.y, end.position.z],
        normal: [m.x, m.y, m.z],
        label: format!("web boundary at {}", end.id),
    })
}

/// Distance (metres) from `p` to plane `pl`.
fn distance(pl: &CropPlane, p: &Vec3) -> f64 {
    let n = Vec3::from(pl.normal).normalize();
    (p - Vec3::from(pl.point)).dot(&n).abs()
}

/// The planes each line's slats end on, by strip ID: the nearest plane of `planes` (the
/// web's crop, the project's boundary planes among them) within `reach_m` of an end, else
/// the web boundary's plane there. Every project plane (`user`) must be taken by at least one
/// strip end, or the project is refused naming it (it cuts nothing: wrong place or normal).
pub fn end_planes(
    web: &Web,
    lines: &[(LamellaLine, String)],
    planes: &[CropPlane],
    user: &[CropPlane],
    reach_m: f64,
) -> Result<BTreeMap<String, Vec<CropPlane>>, FabricationError> {
    let mut used = vec![false; user.len()];
    let mut out = BTreeMap::new();
    for (line, id) in lines {
        let nodes = &line.nodes;
        if nodes.len() < 2 {
            continue;
        }
        let tips = [
            (&nodes[0], nodes[1].position),
            (&nodes[nodes.len() - 1], nodes[nodes.len() - 2].position),
        ];
        let mut ends = Vec::new();
        for (end, inner) in tips {
            let near = planes
                .iter()
                .map(|pl| (pl, distance(pl, &end.position)))
                .filter(|(_, d)| *d <= reach_m)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match near {
                Some((pl, _)) => {
                    if let Some(k) = user.iter().position(|u| u == pl) {
                        used[k] = true;
                    }
                    ends.push(pl.clone());
                }
                None => ends.extend(boundary_plane(web, end, &inner)),
            }
        }
        out.insert(id.clone(), ends);
    }
    if let Some(k) = used.iter().position(|u| !u) {
        return Err(FabricationError::UnusedBoundary {
            index: k,
            label: user[k].label.clone(),
            reach_mm: reach_m * 1e3,
        });
    }
    Ok(out)
}
