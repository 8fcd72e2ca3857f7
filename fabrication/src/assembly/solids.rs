//! Simple solids of the assembly: prisms (bolts, level spacers), round shanks as B-rep
//! cylinders, drilled boxes (joint plates). Metres.

use super::{Circle, Face, MeshPart};
use lamella_core::Vec3;

use super::sweep::{orient_outward, push_quad};

/// A unit vector square to the unit vector `a` (the start of a prism's ring and of a shank's
/// circles, so both begin at the same place).
pub(crate) fn perpendicular(a: Vec3) -> Vec3 {
    let helper = if a.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    a.cross(&helper).normalize()
}

/// A prism of `sides` sides around `axis` through `c` (a bolt), radius and length in metres.
pub fn prism(c: Vec3, axis: Vec3, radius: f64, length: f64, sides: usize, mesh: &mut MeshPart) {
    let a = axis.normalize();
    let u = perpendicular(a);
    let v = a.cross(&u);
    let ring = |k: usize| {
        let ang = std::f64::consts::TAU * k as f64 / sides as f64;
        (u * ang.cos() + v * ang.sin(), ang)
    };
    let base = mesh.positions.len() as u32;
    for k in 0..sides {
        let (r, _) = ring(k);
        for e in [-0.5, 0.5] {
            let p = c + r * radius + a * (e * length);
            mesh.positions.push([p.x, p.y, p.z]);
            mesh.normals.push([r.x as f32, r.y as f32, r.z as f32]);
        }
    }
    for k in 0..sides as u32 {
        let j = (k + 1) % sides as u32;
        push_quad(
            mesh,
            [
                base + 2 * k,
                base + 2 * j,
                base + 2 * j + 1,
                base + 2 * k + 1,
            ],
        );
    }
    for e in [-0.5f64, 0.5] {
        let cb = mesh.positions.len() as u32;
        let n = a * e.signum();
        for k in 0..sides {
            let (r, _) = ring(k);
            let p = c + r * radius + a * (e * length);
            mesh.positions.push([p.x, p.y, p.z]);
            mesh.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
        for k in 1..sides as u32 - 1 {
            mesh.indices.extend_from_slice(&[cb, cb + k, cb + k + 1]);
        }
    }
    orient_outward(mesh);
}

/// The circles of radius `radius` (metres) at both ends of a cylinder of `length` centred at
/// `c` along `axis`, starting where the prism's ring starts; their indices, start end first.
fn end_circles(c: Vec3, axis: Vec3, radius: f64, length: f64, mesh: &mut MeshPart) -> [usize; 2] {
    let a = axis.normalize();
    let u = perpendicular(a);
    let first = mesh.circles.len();
    for e in [-0.5, 0.5] {
        let centre = c + a * (e * length);
        mesh.circles.push(Circle {
            centre: [centre.x, centre.y, centre.z],
            axis: [a.x, a.y, a.z],
            ref_dir: [u.x, u.y, u.z],
            radius_m: radius,
        });
    }
    [first, first + 1]
}

/// A solid of revolution about `axis` from `start` (metres): coaxial cylinders one after the
/// other, each `(radius, length)`, neighbours of different radius (a bolt with its head,
/// washers and nut). The mesh has a 12-sided prism per cylinder; the B-rep a cylinder face per
/// cylinder, a ring where the radius steps and a disc at each end.
pub fn revolved(start: Vec3, axis: Vec3, segments: &[(f64, f64)], mesh: &mut MeshPart) {
    let a = axis.normalize();
    let mut along = 0.0;
    let mut rims: Vec<[usize; 2]> = Vec::with_capacity(segments.len());
    for &(r, len) in segments {
        let c = start + a * (along + 0.5 * len);
        prism(c, a, r, len, 12, mesh);
        let ends = end_circles(c, a, r, len, mesh);
        mesh.faces.push(Face::Shaft { rims: ends });
        rims.push(ends);
        along += len;
    }
    let (Some(first), Some(last)) = (rims.first().copied(), rims.last().copied()) else {
        return;
    };
    mesh.faces.push(Face::Disc {
        rim: first[0],
        hole: None,
        outward_along_axis: false,
    });
    for (k, w) in rims.windows(2).enumerate() {
        let (r0, r1) = (segments[k].0, segments[k + 1].0);
        debug_assert!(
            (r0 - r1).abs() > 1e-9,
            "neighbouring cylinders of one radius"
        );
        // The step's ring faces away from the larger cylinder.
        mesh.faces.push(if r0 > r1 {
            Face::Disc {
                rim: w[0][1],
                hole: Some(w[1][0]),
                outward_along_axis: true,
            }
        } else {
            Face::Disc {
                rim: w[1][0],
                hole: Some(w[0][1]),
                outward_along_axis: false,
            }
        });
    }
    mesh.faces.push(Face::Disc {
        rim: last[1],
        hole: None,
        outward_along_axis: true,
    });
}

/// A tube (a sleeve on a bolt) of outer and inner radius and length centred at `c` along
/// `axis` (metres): a prism mesh, and in the B-rep a cylinder outside, a bore inside and a
/// ring at each end.
pub fn tube(c: Vec3, axis: Vec3, outer_m: f64, inner_m: f64, length: f64, mesh: &mut MeshPart) {
    prism(c, axis, outer_m, length, 12, mesh);
    let outer = end_circles(c, axis, outer_m, length, mesh);
    let inner = end_circles(c, axis, inner_m, length, mesh);
    mesh.faces.push(Face::Shaft { rims: outer });
    mesh.faces.push(Face::Bore { rims: inner });
    for k in 0..2 {
        mesh.faces.push(Face::Disc {
            rim: outer[k],
            hole: Some(inner[k]),
            outward_along_axis: k == 1,
        });
    }
}

/// A box centred at `c` with unit axes `ax` and half sizes `half` (metres), drilled along the
/// third axis through its centre when `hole_radius` is positive.
pub fn cuboid(c: Vec3, ax: [Vec3; 3], half: [f64; 3], hole_radius: f64, mesh: &mut MeshPart) {
    let holes: &[[f64; 2]] = if hole_radius > 0.0 {
        &[[0.0, 0.0]]
    } else {
        &[]
    };
    drilled_box(c, ax, half, holes, hole_radius, mesh);
}

/// A box as [`cuboid`], drilled along its third axis at each of `holes` (offsets from the
/// centre along the first two axes, metres), every hole of radius `hole_radius`.
pub fn drilled_box(
    c: Vec3,
    ax: [Vec3; 3],
    half: [f64; 3],
    holes: &[[f64; 2]],
    hole_radius: f64,
    mesh: &mut MeshPart,
) {
    let corner = |i: usize, j: usize, k: usize| {
        let sign = |b: usize| if b == 0 { -1.0 } else { 1.0 };
        c + ax[0] * (sign(i) * half[0]) + ax[1] * (sign(j) * half[1]) + ax[2] * (sign(k) * half[2])
    };
    // Per face k = 0 (−ax[2]) and k = 1 (+ax[2]): the rims of every hole on it.
    let mut rims: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
    for h in holes {
        let mut pair = [0usize; 2];
        for (q, e) in [-1.0, 1.0].into_iter().enumerate() {
            let centre = c + ax[0] * h[0] + ax[1] * h[1] + ax[2] * (e * half[2]);
            pair[q] = mesh.circles.len();
            rims[q].push(pair[q]);
            mesh.circles.push(Circle {
                centre: [centre.x, centre.y, centre.z],
                axis: [ax[2].x, ax[2].y, ax[2].z],
                ref_dir: [ax[0].x, ax[0].y, ax[0].z],
                radius_m: hole_radius,
            });
        }
        mesh.faces.push(Face::Bore { rims: pair });
        let (c0, c1) = (mesh.circles[pair[0]], mesh.circles[pair[1]]);
        super::sweep::bore_wall(mesh, [&c0, &c1]);
    }
    // Each face: its corners (i, j, k bits), outward normal and the rim it carries.
    type BoxFace = ([(usize, usize, usize); 4], Vec3, Vec<usize>);
    let faces: [BoxFace; 6] = [
        (
            [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)],
            -ax[2],
            rims[0].clone(),
        ),
        (
            [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
            ax[2],
            rims[1].clone(),
        ),
        (
            [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)],
            -ax[1],
            Vec::new(),
        ),
        (
            [(0, 1, 0), (1, 1, 0), (1, 1, 1), (0, 1, 1)],
            ax[1],
            Vec::new(),
        ),
        (
            [(0, 0, 0), (0, 1, 0), (0, 1, 1), (0, 0, 1)],
            -ax[0],
            Vec::new(),
        ),
        (
            [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)],
            ax[0],
            Vec::new(),
        ),
    ];
    for (corners, n, on_face) in faces {
        let base = mesh.positions.len() as u32;
        for (i, j, k) in corners {
            let p = corner(i, j, k);
            mesh.positions.push([p.x, p.y, p.z]);
            mesh.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
        let q = [base, base + 1, base + 2, base + 3];
        if on_face.is_empty() {
            push_quad(mesh, q);
        } else {
            let drilled: Vec<Circle> = on_face.iter().map(|&r| mesh.circles[r]).collect();
            let at = |(i, j, k)| corner(i, j, k);
            super::sweep::holed_quad(mesh, corners.map(at), n, &drilled);
        }
        mesh.faces.push(Face::Polygon {
            outer: q.to_vec(),
            holes: on_face,
        });
    }
    orient_outward(mesh);
}
