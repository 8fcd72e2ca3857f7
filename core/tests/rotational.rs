//! Exact rotational AAG webs: residuals at rounding level for several profiles, checked both by
//! the residual report and by independent geometric tests (coplanarity determinants, meridian
//! planes, crop containment).

use lamella_core::residual::{ResidualKind, residuals};
mod common;
use common::profiles;

use lamella_core::rotational::{Profile, RotationalOptions, rotational_aag, square_polygon};
use lamella_core::{Crop, Family, Vec3, Web};

/// Tolerance of the exact webs: double-precision rounding, far below any fabrication concern.
const EXACT_TOL: f64 = 1e-12;

/// Smallest singular value of the centred 5-point star over its size: 0 for coplanar points.
fn star_flatness(web: &Web, i: usize, j: usize) -> Option<f64> {
    let v = web.position(i, j)?;
    let mut e = Vec::new();
    for f in [Family::U, Family::V] {
        for d in [1, -1] {
            e.push(web.neighbour(i, j, f, d)? - v);
        }
    }
    // Volume of the tetrahedron of three edges, for each triple, over the edge length cubed.
    let l = e.iter().map(|x| x.norm()).sum::<f64>() / 4.0;
    let mut worst: f64 = 0.0;
    for (a, b, c) in [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)] {
        worst = worst.max(e[a].dot(&e[b].cross(&e[c])).abs() / l.powi(3));
    }
    Some(worst)
}

#[test]
fn rotational_webs_are_exact_for_every_profile() {
    for (name, opts) in profiles() {
        let web = rotational_aag(&opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            web.vertex_count() > 50,
            "{name}: only {} vertices",
            web.vertex_count()
        );
        let r = residuals(&web, &web.families()).expect("report");
        let p = r.kind(ResidualKind::PlanarStar).expect("planar star");
        let g = r.kind(ResidualKind::Geodesic).expect("geodesic");
        assert!(p.count > 100 && g.count > 20, "{name}: too few stars");
        assert!(p.max <= EXACT_TOL, "{name}: planar star {:e}", p.max);
        assert!(g.max <= EXACT_TOL, "{name}: geodesic {:e}", g.max);
        // Independent check: coplanarity determinants of every full star.
        let mut stars = 0;
        for (i, j, _) in web.vertices() {
            if let Some(f) = star_flatness(&web, i, j) {
                stars += 1;
                assert!(f <= EXACT_TOL, "{name}: star ({i},{j}) flatness {f:e}");
            }
        }
        assert!(stars > 25, "{name}: {stars} stars");
        // Meridians: every anti-diagonal polyline lies in a vertical plane through the axis.
        for line in web.polylines(Family::Anti) {
            let pts: Vec<Vec3> = line
                .iter()
                .filter_map(|&(i, j)| web.position(i, j))
                .collect();
            let t = pts[0].y.atan2(pts[0].x);
            for q in &pts {
                let off = q.y * t.cos() - q.x * t.sin();
                assert!(
                    off.abs() < 1e-12,
                    "{name}: meridian point off its plane by {off:e}"
                );
            }
        }
    }
}

#[test]
fn square_crop_keeps_nodes_inside_and_records_the_crop() {
    let mut opts = profiles().remove(1).1;
    opts.angle_range_deg = [0.0, 90.0];
    opts.z_range_m = [0.0, 2.8];
    opts.crop.polygon_xy = square_polygon([0.0, 0.0], 3.5);
    let web = rotational_aag(&opts).expect("web");
    let full = rotational_aag(&RotationalOptions {
        crop: Crop::default(),
        ..opts.clone()
    })
    .expect("uncropped web");
    assert!(
        web.vertex_count() < full.vertex_count(),
        "the crop cut nothing"
    );
    for (_, _, p) in web.vertices() {
        assert!(p.x <= 3.5 + 1e-9 && p.y <= 3.5 + 1e-9 && p.x >= -1e-9 && p.y >= -1e-9);
    }
    assert_eq!(web.crop().polygon_xy.len(), 4);
    assert!(web.crop().boundaries.iter().any(|b| b.label == "bottom"));
    let r = residuals(&web, &web.families()).expect("report");
    assert!(r.max_residual() <= EXACT_TOL);
}

#[test]
fn generator_refuses_positive_curvature_and_bad_ranges() {
    let mut opts = profiles().remove(0).1;
    opts.angle_step_deg = 0.0;
    assert!(rotational_aag(&opts).is_err());
    opts.angle_step_deg = 8.0;
    opts.z_range_m = [2.0, 1.0];
    assert!(rotational_aag(&opts).is_err());
    // A funnel with exponent ≤ 1 is not negatively curved.
    opts.z_range_m = [0.0, 3.0];
    opts.profile = Profile::Funnel {
        radius_min_m: 1.0,
        z_waist_m: 0.0,
        coefficient: 0.5,
        exponent: 0.5,
    };
    let e = rotational_aag(&opts).expect_err("not a funnel");
    assert!(e.to_string().contains("exponent"), "{e}");
}
