//! Design edits: curves, reference surfaces, kept lengths and node angles.

mod common;
use common::profile_webs;

use lamella_core::optimize::{
    CurveGlide, Edits, Handle, KeepLength, NodeAngle, OptimizeOptions, SurfaceProximity, optimize,
};
use lamella_core::residual::residuals;
use lamella_core::{Family, Vec3, Web};

fn funnel() -> Web {
    profile_webs().remove(0).1
}

fn dist_to_polyline(pts: &[Vec3], p: &Vec3) -> f64 {
    pts.windows(2)
        .map(|w| {
            let ab = w[1] - w[0];
            let t = ((p - w[0]).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
            (w[0] + ab * t - p).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

fn polyline_length(web: &Web, line: &[(usize, usize)]) -> f64 {
    line.windows(2)
        .map(|w| {
            (web.position(w[1].0, w[1].1).expect("p") - web.position(w[0].0, w[0].1).expect("p"))
                .norm()
        })
        .sum()
}

/// A node well inside the web.
fn interior(web: &Web) -> (usize, usize) {
    let mut best = (0, 0);
    let mut score = 0;
    for (i, j, _) in web.vertices() {
        let s = (0..4)
            .filter(|&r| {
                let (di, dj) = [(2, 0), (0, 2), (-2, 0), (0, -2)][r];
                web.offset(i, j, di, dj)
                    .is_some_and(|(a, b)| web.position(a, b).is_some())
            })
            .count()
            + usize::from(web.quad(i, j).is_some());
        if s > score {
            score = s;
            best = (i, j);
        }
    }
    best
}

#[test]
fn bottom_nodes_glide_onto_a_wider_circle() {
    let web = funnel();
    let zmin = web.vertices().map(|v| v.2.z).fold(f64::MAX, f64::min);
    let bottom: Vec<(usize, usize)> = web
        .vertices()
        .filter(|v| (v.2.z - zmin).abs() < 1e-9)
        .map(|v| (v.0, v.1))
        .collect();
    let r0 = web
        .position(bottom[0].0, bottom[0].1)
        .expect("p")
        .xy()
        .norm();
    let circle: Vec<Vec3> = (0..=400)
        .map(|k| {
            let t = k as f64 / 400.0 * 2.2;
            Vec3::new(1.05 * r0 * t.cos(), 1.05 * r0 * t.sin(), zmin)
        })
        .collect();
    let edits = Edits {
        curves: vec![CurveGlide {
            nodes: bottom.clone(),
            points_m: circle.clone(),
            weight: 1.0,
        }],
        ..Edits::default()
    };
    let (out, _) = optimize(&web, &edits, &OptimizeOptions::default()).expect("optimizes");
    let r = residuals(&out, &out.families()).expect("report");
    assert!(r.max_residual() <= 1e-10, "residual {:e}", r.max_residual());
    for (i, j) in bottom {
        let d = dist_to_polyline(&circle, &out.position(i, j).expect("p"));
        assert!(d <= 1e-9, "node ({i},{j}) is {d:e} m off the curve");
    }
}

#[test]
fn a_kept_length_survives_a_handle() {
    let web = funnel();
    let node = interior(&web);
    let line = web
        .polylines(Family::U)
        .into_iter()
        .find(|l| l.contains(&node))
        .expect("u line");
    let before = polyline_length(&web, &line);
    let p = web.position(node.0, node.1).expect("p");
    let edits = Edits {
        handles: vec![Handle {
            node,
            target_m: p + Vec3::new(0.0, 0.0, 0.15),
            weight: 1.0,
        }],
        lengths: vec![KeepLength {
            family: Family::U,
            node,
            weight: 1.0,
        }],
        ..Edits::default()
    };
    let (out, rep) = optimize(&web, &edits, &OptimizeOptions::default()).expect("optimizes");
    let r = residuals(&out, &out.families()).expect("report");
    assert!(r.max_residual() <= 1e-10, "residual {:e}", r.max_residual());
    assert!(rep.max_move_m > 0.02, "the handle did nothing");
    let after = polyline_length(&out, &line);
    assert!(
        (after - before).abs() <= 1e-9 * before,
        "length {before} -> {after}"
    );
}

fn mean_node_angle_error(web: &Web, degrees: f64) -> f64 {
    let mut sum = 0.0;
    let mut n = 0;
    for (i, j, _) in web.vertices() {
        let q = |f, d| web.neighbour(i, j, f, d);
        let (Some(a), Some(b), Some(c), Some(d)) = (
            q(Family::U, 1),
            q(Family::U, -1),
            q(Family::V, 1),
            q(Family::V, -1),
        ) else {
            continue;
        };
        let ang = (a - b).angle(&(c - d)).to_degrees();
        sum += (ang - degrees).abs();
        n += 1;
    }
    sum / n as f64
}

#[test]
fn node_angles_move_towards_ninety_degrees() {
    let web = funnel();
    let edits = Edits {
        node_angle: Some(NodeAngle {
            degrees: 90.0,
            weight: 0.1,
        }),
        ..Edits::default()
    };
    let before = mean_node_angle_error(&web, 90.0);
    let (out, _) = optimize(&web, &edits, &OptimizeOptions::default()).expect("optimizes");
    let r = residuals(&out, &out.families()).expect("report");
    assert!(r.max_residual() <= 1e-10, "residual {:e}", r.max_residual());
    let after = mean_node_angle_error(&out, 90.0);
    eprintln!("node angle error {before:.3} -> {after:.3} deg");
    assert!(after < 0.8 * before, "{before} -> {after}");
}

#[test]
fn proximity_keeps_the_web_near_its_reference_surface() {
    let web = funnel();
    let mut tris = Vec::new();
    for i in 0..web.rows() {
        for j in 0..web.cols() {
            if let Some(q) = web.quad(i, j) {
                tris.push([q[0], q[1], q[2]]);
                tris.push([q[0], q[2], q[3]]);
            }
        }
    }
    let node = interior(&web);
    let p = web.position(node.0, node.1).expect("p");
    let handle = Handle {
        node,
        target_m: p + Vec3::new(0.0, 0.0, 0.2),
        weight: 1.0,
    };
    let far = |out: &Web| {
        out.vertices()
            .map(|(_, _, q)| {
                tris.iter()
                    .map(|t| {
                        let n = (t[1] - t[0]).cross(&(t[2] - t[0])).normalize();
                        // Distance to the nearest triangle's plane, among triangles near q.
                        if (t[0] - q).norm() < 1.0 {
                            (q - t[0]).dot(&n).abs()
                        } else {
                            f64::INFINITY
                        }
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .sum::<f64>()
    };
    let free = Edits {
        handles: vec![handle.clone()],
        ..Edits::default()
    };
    let near = Edits {
        handles: vec![handle],
        surfaces: vec![SurfaceProximity {
            nodes: Vec::new(),
            triangles: tris.clone(),
        }],
        ..Edits::default()
    };
    let (a, _) = optimize(&web, &free, &OptimizeOptions::default()).expect("free");
    let (b, _) = optimize(&web, &near, &OptimizeOptions::default()).expect("near");
    let rb = residuals(&b, &b.families()).expect("report");
    assert!(
        rb.max_residual() <= 1e-10,
        "residual {:e}",
        rb.max_residual()
    );
    eprintln!(
        "summed distance from the reference: free {:.4}, with proximity {:.4}",
        far(&a),
        far(&b)
    );
    assert!(far(&b) < 0.7 * far(&a));
}
