//! Sweeping a slat's box section along its strip, with the drilled holes built into the solid.
//!
//! Sections are placed where the slat needs them (every 50 mm, or sooner where the section
//! turns by 1 mm at a corner). Around every hole the slat is modelled as a straight piece: the
//! two sections that bound it are the hole's own section moved along the tangent, so its faces
//! there are exact planes, the hole is a polygonal loop in the two faces it passes through and
//! its wall is made of planar quads. The mesh (for glTF) keeps those faces whole; the polygon
//! faces (for STEP) carry the holes.

use lamella_core::Vec3;
use lamella_core::strips::{Strip, StripModel};
use lamella_exporters::gltf::{Face, MeshPart};
use lamella_fabrication::slats::{Slat, slat_arc_length};

/// Sweep samples per metre of slat (one every 50 mm: the chord error on a 3 m radius is
/// 0.1 mm, on the 16 m radius of the facade mullions 0.02 mm).
const SAMPLES_PER_M: f64 = 20.0;

/// Largest corner displacement (mm) of a section relative to the previous kept one beyond a
/// translation: bounds how far a triangulated twisted face strays from the slat surface.
const TWIST_STEP_MM: f64 = 1.0;

/// Sides of the polygon a hole is modelled by.
const HOLE_SIDES: usize = 16;

/// A hole through the slat: at slat distance `s_m`, `lambda_m` across the strip, radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hole3 {
    pub s_m: f64,
    pub lambda_m: f64,
    pub radius_m: f64,
}

/// Arc length table of a slat: `(t, s_m)` pairs from `t_start`.
pub fn arc_table(strip: &Strip, slat: &Slat) -> Vec<(f64, f64)> {
    // One interval per 5 cm of slat: Gauss–Legendre on each is exact to far below a micrometre.
    let n = ((slat.length_mm * 1e-3 * 20.0).ceil() as usize).max(8);
    let d = slat.offset_mm * 1e-3;
    let mut out = vec![(slat.t_start, 0.0)];
    let mut s = 0.0;
    for k in 1..=n {
        let a = slat.t_start + (slat.t_end - slat.t_start) * (k - 1) as f64 / n as f64;
        let b = slat.t_start + (slat.t_end - slat.t_start) * k as f64 / n as f64;
        s += slat_arc_length(strip, d, a, b);
        out.push((b, s));
    }
    out
}

/// Centre-curve parameter at slat distance `s` (metres), or the end it lies beyond and how far.
fn t_at(table: &[(f64, f64)], s: f64) -> (f64, f64) {
    let last = table[table.len() - 1];
    if s <= 0.0 {
        return (table[0].0, s);
    }
    if s >= last.1 {
        return (last.0, s - last.1);
    }
    let k = table
        .partition_point(|e| e.1 <= s)
        .clamp(1, table.len() - 1);
    let (a, b) = (table[k - 1], table[k]);
    if !(b.1 > a.1) {
        return (a.0, 0.0);
    }
    (a.0 + (b.0 - a.0) * (s - a.1) / (b.1 - a.1), 0.0)
}

/// One section: its corners (`[λ0, −h]`, `[λ1, −h]`, `[λ1, h]`, `[λ0, h]`), the tangent, the
/// strip directions, and the hole whose straight piece starts here.
#[derive(Clone, Copy)]
struct Section {
    corners: [Vec3; 4],
    t: Vec3,
    dir: Vec3,
    across: Vec3,
    centre: Vec3,
    hole_start: Option<usize>,
}

#[allow(clippy::too_many_arguments)]
fn section(
    strip: &Strip,
    table: &[(f64, f64)],
    s: f64,
    shift: f64,
    lam: [f64; 2],
    d: f64,
    h: f64,
) -> Option<Section> {
    let (t, beyond) = t_at(table, s);
    let f = strip.side_frame(t)?;
    let dir = match strip.model {
        StripModel::Developable => f.ruling,
        StripModel::Twisted => f.width_dir,
    };
    let c = f.point + f.t * (beyond + shift);
    let corner = |l: f64, e: f64| c + dir * l + f.across * (d + e);
    Some(Section {
        corners: [
            corner(lam[0], -h),
            corner(lam[1], -h),
            corner(lam[1], h),
            corner(lam[0], h),
        ],
        t: f.t,
        dir,
        across: f.across,
        centre: c,
        hole_start: None,
    })
}

/// The unit direction across the strip in the face plane, perpendicular to the tangent.
fn in_plane(sec: &Section) -> Vec3 {
    (sec.dir - sec.t * sec.dir.dot(&sec.t)).normalize()
}

fn push(mesh: &mut MeshPart, v: Vec3, n: Vec3) -> u32 {
    mesh.positions.push([v.x as f32, v.y as f32, v.z as f32]);
    mesh.normals.push([n.x as f32, n.y as f32, n.z as f32]);
    (mesh.positions.len() - 1) as u32
}

/// Two triangles of a quad.
pub fn push_quad(mesh: &mut MeshPart, q: [u32; 4]) {
    mesh.indices
        .extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
}

/// Flips every triangle whose winding disagrees with its vertices' normals.
pub fn orient_outward(mesh: &mut MeshPart) {
    for tri in mesh.indices.chunks_mut(3) {
        let p = |i: u32| Vec3::from(mesh.positions[i as usize].map(f64::from));
        let n = Vec3::from(mesh.normals[tri[0] as usize].map(f64::from));
        let w = (p(tri[1]) - p(tri[0])).cross(&(p(tri[2]) - p(tri[0])));
        if w.dot(&n) < 0.0 {
            tri.swap(1, 2);
        }
    }
}

/// Sweeps a box section along `strip` from slat distance `s0` to `s1` (metres) with `holes`
/// through its faces at `e = ±thickness/2`.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    strip: &Strip,
    table: &[(f64, f64)],
    s0: f64,
    s1: f64,
    lam: [f64; 2],
    d: f64,
    thickness: f64,
    holes: &[Hole3],
    mesh: &mut MeshPart,
) {
    let h = 0.5 * thickness;
    // The straight pieces around the holes, as slat-distance intervals.
    let pieces: Vec<(f64, f64)> = holes
        .iter()
        .map(|hh| {
            let a = hh.radius_m + 0.003;
            (hh.s_m - a, hh.s_m + a)
        })
        .collect();
    let inside = |s: f64| pieces.iter().any(|&(a, b)| s > a - 1e-6 && s < b + 1e-6);
    let n = (((s1 - s0) * 200.0).ceil() as usize).max(1);
    let mut cand: Vec<(f64, Section)> = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let s = s0 + (s1 - s0) * k as f64 / n as f64;
        if inside(s) {
            continue;
        }
        if let Some(sec) = section(strip, table, s, 0.0, lam, d, h) {
            cand.push((s, sec));
        }
    }
    for (k, (hh, &(a, b))) in holes.iter().zip(&pieces).enumerate() {
        // Both ends of the straight piece from the hole's own section.
        if let (Some(mut p0), Some(p1)) = (
            section(strip, table, hh.s_m, a - hh.s_m, lam, d, h),
            section(strip, table, hh.s_m, b - hh.s_m, lam, d, h),
        ) {
            p0.hole_start = Some(k);
            cand.push((a, p0));
            cand.push((b, p1));
        }
    }
    cand.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut sections: Vec<Section> = Vec::new();
    let step = 1.0 / SAMPLES_PER_M;
    for (k, (_, c)) in cand.iter().enumerate() {
        let keep = match sections.last() {
            None => true,
            Some(last) => {
                let along = (c.centre - last.centre).norm();
                let shift = c.corners[0] - last.corners[0];
                let turn = (0..4)
                    .map(|q| (c.corners[q] - last.corners[q] - shift).norm())
                    .fold(0.0, f64::max);
                k + 1 == cand.len()
                    || c.hole_start.is_some()
                    || last.hole_start.is_some()
                    || along >= step - 1e-9
                    || turn >= TWIST_STEP_MM * 1e-3
                    || cand.get(k + 1).is_some_and(|n| n.1.hole_start.is_some())
            }
        };
        if keep {
            sections.push(*c);
        }
    }
    if sections.len() < 2 {
        return;
    }
    let with_faces = !holes.is_empty();
    // Four long faces, each with its own vertices (sharp edges), normals from the section.
    for side in 0..4 {
        let base = mesh.positions.len() as u32;
        for sec in &sections {
            let (p, q) = (sec.corners[side], sec.corners[(side + 1) % 4]);
            let centre = (sec.corners[0] + sec.corners[1] + sec.corners[2] + sec.corners[3]) * 0.25;
            let out = (p + q) * 0.5 - centre;
            let edge = q - p;
            let nrm = (out - edge * (out.dot(&edge) / edge.norm_squared().max(1e-30))).normalize();
            push(mesh, p, nrm);
            push(mesh, q, nrm);
        }
        for k in 0..sections.len() - 1 {
            let k32 = k as u32;
            let (a, b, c, e) = (
                base + 2 * k32,
                base + 2 * k32 + 1,
                base + 2 * k32 + 3,
                base + 2 * k32 + 2,
            );
            let hole = sections[k].hole_start.filter(|_| side == 0 || side == 2);
            // Alternate the diagonal so the triangles' strays from the twisted face cancel.
            let quad = if k % 2 == 0 {
                [a, b, c, e]
            } else {
                [b, c, e, a]
            };
            push_quad(mesh, quad);
            if !with_faces {
                continue;
            }
            match hole {
                None if sections[k].hole_start.is_some() => mesh.faces.push(Face {
                    outer: vec![a, b, c, e],
                    holes: Vec::new(),
                }),
                None => {
                    mesh.faces.push(Face {
                        outer: vec![quad[0], quad[1], quad[2]],
                        holes: Vec::new(),
                    });
                    mesh.faces.push(Face {
                        outer: vec![quad[0], quad[2], quad[3]],
                        holes: Vec::new(),
                    });
                }
                Some(hi) => {
                    let sec = &sections[k];
                    let e_off = if side == 0 { -h } else { h };
                    let hh = holes[hi];
                    let centre = (sec.centre + sections[k + 1].centre) * 0.5
                        + sec.dir * hh.lambda_m
                        + sec.across * (d + e_off);
                    let nrm = sec.across * e_off.signum();
                    let ring: Vec<u32> = (0..HOLE_SIDES)
                        .map(|q| {
                            let ang = std::f64::consts::TAU * q as f64 / HOLE_SIDES as f64;
                            let p = centre
                                + (sec.t * ang.cos() + in_plane(sec) * ang.sin()) * hh.radius_m;
                            push(mesh, p, nrm)
                        })
                        .collect();
                    mesh.faces.push(Face {
                        outer: vec![a, b, c, e],
                        holes: vec![ring],
                    });
                }
            }
        }
    }
    for (end, sign) in [(0usize, -1.0), (sections.len() - 1, 1.0)] {
        let sec = &sections[end];
        let nrm = sec.t * sign;
        let q: Vec<u32> = sec.corners.iter().map(|v| push(mesh, *v, nrm)).collect();
        push_quad(mesh, [q[0], q[1], q[2], q[3]]);
        if with_faces {
            mesh.faces.push(Face {
                outer: q,
                holes: Vec::new(),
            });
        }
    }
    // Hole walls: quads between the two rings (STEP only; the glTF mesh stays unholed).
    if with_faces {
        for (k, sec) in sections.iter().enumerate() {
            let Some(hi) = sec.hole_start else { continue };
            let Some(next) = sections.get(k + 1) else {
                continue;
            };
            let hh = holes[hi];
            let mid = (sec.centre + next.centre) * 0.5 + sec.dir * hh.lambda_m + sec.across * d;
            let ring = |e: f64, q: usize| {
                let ang = std::f64::consts::TAU * q as f64 / HOLE_SIDES as f64;
                mid + sec.across * e + (sec.t * ang.cos() + in_plane(sec) * ang.sin()) * hh.radius_m
            };
            for q in 0..HOLE_SIDES {
                let (q2, ang) = (
                    (q + 1) % HOLE_SIDES,
                    std::f64::consts::TAU * (q as f64 + 0.5) / HOLE_SIDES as f64,
                );
                // The wall faces the hole's axis.
                let inward = -(sec.t * ang.cos() + in_plane(sec) * ang.sin());
                let v: Vec<u32> = [ring(-h, q), ring(-h, q2), ring(h, q2), ring(h, q)]
                    .iter()
                    .map(|p| push(mesh, *p, inward))
                    .collect();
                mesh.faces.push(Face {
                    outer: v,
                    holes: Vec::new(),
                });
            }
        }
    }
    orient_outward(mesh);
}
