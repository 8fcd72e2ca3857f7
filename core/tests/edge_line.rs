//! The edge line along a boundary plane: which nodes, in which order, with which normals.

use lamella_core::strips::{FeatureKind, LamellaLine, LinePoint, edge_line};
use lamella_core::{CropPlane, Family, Role, Vec3};

fn point(id: &str, p: Vec3) -> LinePoint {
    LinePoint {
        vertex: (0, 0),
        id: id.into(),
        position: p,
        normal: Vec3::z(),
        feature: Some(FeatureKind::Node),
        asymptotic_dirs: Vec::new(),
    }
}

/// Nodes of a 240° arc of radius 2 m on z = 0, handed over shuffled among A lines together
/// with nodes above the plane: the edge line takes the arc's nodes only, in arc order, each
/// normal towards the arc's centre, and runs so the band's positive side points into the web
/// (up, against the plane's outward normal −z).
#[test]
fn a_240_degree_base_arc_is_taken_in_order_with_inward_normals() {
    let n = 17;
    let arc: Vec<Vec3> = (0..n)
        .map(|k| {
            let a = (-120.0 + 240.0 * k as f64 / (n - 1) as f64).to_radians();
            Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 0.0)
        })
        .collect();
    // Two A lines: even arc nodes on one, odd on the other, each with nodes above the plane.
    let mut lines = Vec::new();
    for parity in 0..2 {
        let mut nodes: Vec<LinePoint> = arc
            .iter()
            .enumerate()
            .filter(|(k, _)| k % 2 == parity)
            .map(|(k, p)| point(&format!("N{k:03}"), *p))
            .collect();
        nodes.reverse();
        nodes.push(point(&format!("U{parity}"), Vec3::new(0.0, 0.0, 0.5)));
        lines.push(LamellaLine {
            family: if parity == 0 { Family::U } else { Family::V },
            role: Role::A,
            index: 0,
            between: vec![None; nodes.len() - 1],
            nodes,
            face_normals: Vec::new(),
        });
    }
    let e = edge_line(
        &lines,
        &CropPlane {
            point: [0.0; 3],
            normal: [0.0, 0.0, -1.0],
            label: String::new(),
        },
        1e-9,
        Family::Anti,
        0,
        &[FeatureKind::Node],
        &[],
    )
    .expect("an edge line");
    assert_eq!(e.role, Role::G);
    assert_eq!(e.nodes.len(), n);
    let ids: Vec<&str> = e.nodes.iter().map(|p| p.id.as_str()).collect();
    let forward: Vec<String> = (0..n).map(|k| format!("N{k:03}")).collect();
    let backward: Vec<String> = forward.iter().rev().cloned().collect();
    assert!(ids == forward || ids == backward, "order {ids:?}");
    for (k, p) in e.nodes.iter().enumerate() {
        let inward = (-p.position).normalize();
        assert!(
            p.normal.dot(&inward) > 0.99,
            "node {k}: normal {:?}",
            p.normal
        );
    }
    let t = e.nodes[1].position - e.nodes[0].position;
    assert!(
        e.nodes[0].normal.cross(&t).dot(&Vec3::z()) > 0.0,
        "band points out of the web"
    );
    // Fewer than three nodes on a plane make no edge line.
    assert!(
        edge_line(
            &lines,
            &CropPlane {
                point: [0.0, 0.0, 0.5],
                normal: [0.0, 0.0, 1.0],
                label: String::new(),
            },
            1e-9,
            Family::Anti,
            0,
            &[FeatureKind::Node],
            &[]
        )
        .is_none()
    );
}
