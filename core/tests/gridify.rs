//! Grid recovery from OBJ faces: any face order, winding and corner order, staircase
//! boundaries, holes and cylinder closure give back the same grid.

use std::collections::BTreeSet;

mod common;
use common::Lcg;

use lamella_core::gridify::grid_from_mesh;
use lamella_core::obj::{parse_obj, to_obj};
use lamella_core::rotational::{Profile, RotationalOptions, rotational_aag, square_polygon};
use lamella_core::{Closure, Crop, Family, Vec3, Web};

/// The cropped roof-like web: its boundary is a staircase.
fn staircase_web() -> Web {
    rotational_aag(&RotationalOptions {
        profile: Profile::Funnel {
            radius_min_m: 1.2,
            z_waist_m: -0.3,
            coefficient: 0.183,
            exponent: 3.0,
        },
        angle_step_deg: 7.5,
        angle_range_deg: [0.0, 90.0],
        z_range_m: [0.0, 2.8],
        first_step_m: None,
        crop: Crop {
            polygon_xy: square_polygon([0.0, 0.0], 4.0),
            ..Crop::default()
        },
    })
    .expect("web")
}

/// Grid edges as unordered pairs of exact positions: invariant under grid symmetries.
fn edge_set(web: &Web) -> BTreeSet<[[u64; 3]; 2]> {
    let key = |p: Vec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut out = BTreeSet::new();
    for (i, j, p) in web.vertices() {
        for f in [Family::U, Family::V] {
            if let Some(q) = web.neighbour(i, j, f, 1) {
                let (a, b) = (key(p), key(q));
                out.insert(if a < b { [a, b] } else { [b, a] });
            }
        }
    }
    out
}

/// Rewrites an OBJ with shuffled faces, every other face reversed and corners rotated.
fn scramble(obj: &str, seed: u64) -> String {
    let mut rng = Lcg(seed);
    let (verts, faces): (Vec<&str>, Vec<&str>) = obj
        .lines()
        .filter(|l| l.starts_with("v ") || l.starts_with("f "))
        .partition(|l| l.starts_with("v "));
    let mut faces: Vec<Vec<&str>> = faces
        .iter()
        .map(|f| f.split_whitespace().skip(1).collect())
        .collect();
    for k in (1..faces.len()).rev() {
        faces.swap(k, rng.index() % (k + 1));
    }
    let mut out = verts.join("\n");
    out.push('\n');
    for (k, f) in faces.iter_mut().enumerate() {
        if k % 2 == 1 {
            f.reverse();
        }
        f.rotate_left(rng.index() % 4);
        out.push_str(&format!("f {}\n", f.join(" ")));
    }
    out
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config {
        cases: 48,
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    })]

    /// Any shuffle of the faces, with any corner rotation and every other face reversed, gives
    /// back the same grid edges (positions compared bit for bit).
    #[test]
    fn any_scramble_recovers_the_grid(seed in proptest::prelude::any::<u64>()) {
        let web = staircase_web();
        let text = scramble(&to_obj(&web), seed);
        let g = grid_from_mesh(&parse_obj(&text).expect("parses")).expect("grid");
        proptest::prop_assert_eq!(g.web.vertex_count(), web.vertex_count());
        proptest::prop_assert!(edge_set(&g.web) == edge_set(&web), "grid edges differ");
    }
}

#[test]
fn staircase_grid_survives_any_face_order_and_winding() {
    let web = staircase_web();
    let reference = edge_set(&web);
    for seed in 1..6 {
        let text = scramble(&to_obj(&web), seed);
        let g = grid_from_mesh(&parse_obj(&text).expect("parses")).expect("grid");
        assert_eq!(g.web.vertex_count(), web.vertex_count());
        assert_eq!(
            edge_set(&g.web),
            reference,
            "seed {seed}: grid edges differ"
        );
        assert_eq!(g.web.closure(), Closure::None);
        // The file is row-major, so the canonical orientation gives back the same grid.
        assert_eq!((g.web.rows(), g.web.cols()), (web.rows(), web.cols()));
        for (i, j, p) in web.vertices() {
            assert_eq!(g.web.position(i, j), Some(p), "vertex ({i},{j}) moved");
        }
    }
}

#[test]
fn a_hole_inside_the_grid_is_kept_as_missing_vertices() {
    let verts = (0..6)
        .flat_map(|i| (0..6).map(move |j| (i, j)))
        .filter(|&(i, j)| (i, j) != (2, 3))
        .map(|(i, j)| (i, j, Vec3::new(i as f64, j as f64, 0.05 * (i * j) as f64)));
    let web = Web::try_new(6, 6, Closure::None, verts).expect("grid with a hole");
    let g = grid_from_mesh(&parse_obj(&to_obj(&web)).expect("parses")).expect("grid");
    assert_eq!(g.web.vertex_count(), 35);
    assert_eq!(edge_set(&g.web), edge_set(&web));
    assert_eq!(g.web.position(2, 3), None);
}

#[test]
fn a_cylinder_closes_in_one_direction() {
    // 24 vertices around, 7 along the axis; helical offset per ring row.
    let (n, m) = (24usize, 7usize);
    let mut text = String::new();
    for a in 0..m {
        for k in 0..n {
            let t = (k as f64 + 0.3 * a as f64) * std::f64::consts::TAU / n as f64;
            text.push_str(&format!(
                "v {} {} {}\n",
                2.0 * t.cos(),
                2.0 * t.sin(),
                a as f64
            ));
        }
    }
    for a in 0..m - 1 {
        for k in 0..n {
            let id = |a: usize, k: usize| a * n + (k % n) + 1;
            text.push_str(&format!(
                "f {} {} {} {}\n",
                id(a, k),
                id(a, k + 1),
                id(a + 1, k + 1),
                id(a + 1, k)
            ));
        }
    }
    let g = grid_from_mesh(&parse_obj(&scramble(&text, 7)).expect("parses")).expect("grid");
    assert_eq!(g.web.vertex_count(), n * m);
    assert_eq!(g.web.closure(), Closure::J);
    assert_eq!((g.web.rows(), g.web.cols()), (m, n));
    let rings = g.web.polylines(Family::V);
    assert_eq!(rings.len(), m);
    assert!(rings.iter().all(|r| r.len() == n));
    // Every vertex of a ring has both neighbours, across the seam too.
    for (i, j, _) in g.web.vertices() {
        assert!(g.web.neighbour(i, j, Family::V, 1).is_some());
        assert!(g.web.neighbour(i, j, Family::V, -1).is_some());
    }
}
