//! The faces of a swept box section, solid or hollow: the long faces as ruled bands between
//! the straight pieces, the pieces' faces as planes carrying the holes' rims, the bores, and
//! the two ends (a ring of four planes on a hollow section).

use super::{Hole3, Section, push, push_quad};
use crate::assembly::{Circle, Face, MeshPart};
use lamella_core::Vec3;

/// The point of a section at `l` across the strip and `e` across the slat: the corners span
/// a parallelogram (the end shear moves them along the slat in proportion to `l` only), so
/// the point is their affine combination and lies in the section's plane.
fn at(sec: &Section, lam: [f64; 2], h: f64, l: f64, e: f64) -> Vec3 {
    let c = &sec.corners;
    c[0] + (c[1] - c[0]) * ((l - lam[0]) / (lam[1] - lam[0]))
        + (c[3] - c[0]) * ((e + h) / (2.0 * h))
}

/// One ring of corners round the section (outer or inner), each section's four in the
/// order of [`Section::corners`].
struct Ring<'a> {
    corners: &'a [[Vec3; 4]],
    /// Faces of the chamber: their material lies outside the ring.
    inward: bool,
    /// Offsets into a hole's rims of the circles in the faces at e = −h and e = +h of this
    /// ring (sides 0 and 2).
    rim_offsets: [usize; 2],
}

/// Builds the faces of the swept solid into `mesh` (see the module docs). `piece_holes`
/// lists the holes of each straight piece, `pieces` their slat-distance ranges; `d` is the
/// section's offset along the slat plane's normal, `h` its half thickness, `wall` the wall of
/// a hollow section.
#[allow(clippy::too_many_arguments)]
pub(super) fn faces(
    mesh: &mut MeshPart,
    sections: &[Section],
    piece_holes: &[Vec<usize>],
    pieces: &[(f64, f64)],
    holes: &[Hole3],
    lam: [f64; 2],
    d: f64,
    h: f64,
    wall: Option<f64>,
) {
    // The faces each hole passes, across the slat from e = −h: both faces of each wall of a
    // hollow section, the two faces of a solid one. A bore runs between each pair.
    let levels: Vec<f64> = match wall {
        Some(w) => vec![-h, -h + w, h - w, h],
        None => vec![-h, h],
    };
    let mut rims = vec![0usize; holes.len()];
    for (k, sec) in sections.iter().enumerate() {
        let (Some(pi), Some(next)) = (sec.hole_start, sections.get(k + 1)) else {
            continue;
        };
        for &hi in &piece_holes[pi] {
            let hh = holes[hi];
            debug_assert!(
                wall.is_some() || hh.radius_m == hh.radius_plus_m,
                "a stepped hole through a solid section"
            );
            // The piece is straight along its start section's tangent.
            let along = if piece_holes[pi].len() == 1 {
                (next.centre - sec.centre) * 0.5
            } else {
                sec.t * (hh.s_m - pieces[pi].0)
            };
            let mid = sec.centre + along + sec.dir * hh.lambda_m + sec.across * d;
            rims[hi] = mesh.circles.len();
            for &e in &levels {
                let c = mid + sec.across * e;
                mesh.circles.push(Circle {
                    centre: [c.x, c.y, c.z],
                    axis: [sec.across.x, sec.across.y, sec.across.z],
                    ref_dir: [sec.t.x, sec.t.y, sec.t.z],
                    radius_m: if e < 0.0 {
                        hh.radius_m
                    } else {
                        hh.radius_plus_m
                    },
                });
            }
            for pair in 0..levels.len() / 2 {
                let r = [rims[hi] + 2 * pair, rims[hi] + 2 * pair + 1];
                mesh.faces.push(Face::Bore { rims: r });
                let (c0, c1) = (mesh.circles[r[0]], mesh.circles[r[1]]);
                super::holed::bore_wall(mesh, [&c0, &c1]);
            }
        }
    }
    let outer: Vec<[Vec3; 4]> = sections.iter().map(|s| s.corners).collect();
    let mut rings = vec![Ring {
        corners: &outer,
        inward: false,
        rim_offsets: [0, levels.len() - 1],
    }];
    let inner: Vec<[Vec3; 4]> = match wall {
        Some(w) => sections
            .iter()
            .map(|s| {
                let (a, b) = (lam[0] + w, lam[1] - w);
                [
                    at(s, lam, h, a, w - h),
                    at(s, lam, h, b, w - h),
                    at(s, lam, h, b, h - w),
                    at(s, lam, h, a, h - w),
                ]
            })
            .collect(),
        None => Vec::new(),
    };
    if wall.is_some() {
        rings.push(Ring {
            corners: &inner,
            inward: true,
            rim_offsets: [1, 2],
        });
    }
    for ring in &rings {
        long_faces(mesh, sections, ring, piece_holes, &rims);
    }
    for (end, sign) in [(0usize, -1.0), (sections.len() - 1, 1.0)] {
        let nrm = sections[end].t * sign;
        let o: Vec<u32> = outer[end].iter().map(|v| push(mesh, *v, nrm)).collect();
        if inner.is_empty() {
            push_quad(mesh, [o[0], o[1], o[2], o[3]]);
            mesh.faces.push(Face::Polygon {
                outer: o,
                holes: Vec::new(),
            });
            continue;
        }
        // A ring: four planar trapezoids between the outer and the inner corners.
        let i: Vec<u32> = inner[end].iter().map(|v| push(mesh, *v, nrm)).collect();
        for k in 0..4 {
            let q = [o[k], o[(k + 1) % 4], i[(k + 1) % 4], i[k]];
            push_quad(mesh, q);
            mesh.faces.push(Face::Polygon {
                outer: q.to_vec(),
                holes: Vec::new(),
            });
        }
    }
}

/// The four long faces of one ring, each with its own vertices (sharp edges) and normals
/// from the section: ruled bands between the straight pieces, the pieces as planar faces
/// carrying the rims of their holes (on the faces across the slat, sides 0 and 2).
fn long_faces(
    mesh: &mut MeshPart,
    sections: &[Section],
    ring: &Ring,
    piece_holes: &[Vec<usize>],
    rims: &[usize],
) {
    for side in 0..4 {
        let base = mesh.positions.len() as u32;
        for c in ring.corners {
            let (p, q) = (c[side], c[(side + 1) % 4]);
            let centre = (c[0] + c[1] + c[2] + c[3]) * 0.25;
            let out = (p + q) * 0.5 - centre;
            let edge = q - p;
            let mut nrm =
                (out - edge * (out.dot(&edge) / edge.norm_squared().max(1e-30))).normalize();
            if ring.inward {
                nrm = -nrm;
            }
            push(mesh, p, nrm);
            push(mesh, q, nrm);
        }
        let band = |k0: usize, k1: usize| Face::Band {
            left: (k0..=k1).map(|k| base + 2 * k as u32).collect(),
            right: (k0..=k1).map(|k| base + 2 * k as u32 + 1).collect(),
        };
        let mut run_start = 0usize;
        for (k, sec) in sections[..sections.len() - 1].iter().enumerate() {
            let k32 = k as u32;
            let (a, b, c, e) = (
                base + 2 * k32,
                base + 2 * k32 + 1,
                base + 2 * k32 + 3,
                base + 2 * k32 + 2,
            );
            // Opposite faces take parallel diagonals, so where a facet is warped the two faces
            // stray the same way and the volume stays; alternating along the slat keeps the
            // facets from leaning one way.
            let quad = if (k + side / 2) % 2 == 0 {
                [a, b, c, e]
            } else {
                [b, c, e, a]
            };
            let drilled: Vec<Circle> = match (sec.hole_start, side) {
                (Some(pi), 0 | 2) => piece_holes[pi]
                    .iter()
                    .map(|&hi| mesh.circles[rims[hi] + ring.rim_offsets[side / 2]])
                    .collect(),
                _ => Vec::new(),
            };
            if drilled.is_empty() {
                push_quad(mesh, quad);
            } else {
                let p = |i: u32| Vec3::from(mesh.positions[i as usize]);
                let nrm = Vec3::from(mesh.normals[a as usize].map(f64::from));
                super::holed::holed_quad(mesh, [p(a), p(b), p(c), p(e)], nrm, &drilled);
            }
            let Some(pi) = sec.hole_start else {
                continue;
            };
            if k > run_start {
                mesh.faces.push(band(run_start, k));
            }
            run_start = k + 1;
            let holes = match side {
                0 | 2 => piece_holes[pi]
                    .iter()
                    .map(|&hi| rims[hi] + ring.rim_offsets[side / 2])
                    .collect(),
                _ => Vec::new(),
            };
            mesh.faces.push(Face::Polygon {
                outer: vec![a, b, c, e],
                holes,
            });
        }
        if sections.len() - 1 > run_start {
            mesh.faces.push(band(run_start, sections.len() - 1));
        }
    }
}
