//! Residuals against hand-computed cases on a 3 x 3 grid whose centre is the only full star.

use lamella_core::residual::{ResidualKind, residuals, turning};
use lamella_core::{Closure, Families, Family, Role, Vec3, Web};

/// A 3 x 3 grid at p(i, j) = (i − 1, j − 1, 0) with some vertices moved.
fn grid(moves: &[((usize, usize), Vec3)]) -> Web {
    let verts = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| {
            let p = moves
                .iter()
                .find(|(k, _)| *k == (i, j))
                .map_or(Vec3::new(i as f64 - 1.0, j as f64 - 1.0, 0.0), |(_, p)| *p);
            (i, j, p)
        });
    Web::try_new(3, 3, Closure::None, verts).expect("valid grid")
}

fn aag() -> Families {
    Families::from_pairs(&[
        (Family::U, Role::A),
        (Family::V, Role::A),
        (Family::Anti, Role::G),
    ])
}

fn agg() -> Families {
    Families::from_pairs(&[
        (Family::U, Role::G),
        (Family::V, Role::G),
        (Family::Diag, Role::A),
    ])
}

/// Mean edge length by listing the 12 edges by hand.
fn mean_edge(web: &Web) -> f64 {
    let mut sum = 0.0;
    for a in 0..3 {
        for b in 0..2 {
            let p = |i, j| web.position(i, j).expect("present");
            sum += (p(a, b + 1) - p(a, b)).norm() + (p(b + 1, a) - p(b, a)).norm();
        }
    }
    sum / 12.0
}

#[test]
fn flat_unit_grid_has_zero_residuals_and_unit_edges() {
    let web = grid(&[]);
    let r = residuals(&web, &aag()).expect("report");
    assert_eq!(r.mean_edge_m, 1.0);
    assert_eq!(r.max_residual(), 0.0);
    assert_eq!(r.kind(ResidualKind::PlanarStar).expect("applies").count, 4);
    assert_eq!(r.kind(ResidualKind::Geodesic).expect("applies").count, 1);
    assert!(r.kind(ResidualKind::EqualAngles).is_none());
    assert!(r.kind(ResidualKind::Asymptotic).is_none());
}

#[test]
fn lifted_v_neighbours_give_planar_star_h_over_l() {
    // Both v-neighbours of the centre lifted by h: the best normal stays z, n·e = 0, h, 0, h.
    let h = 0.1;
    let web = grid(&[
        ((1, 0), Vec3::new(0.0, -1.0, h)),
        ((1, 2), Vec3::new(0.0, 1.0, h)),
    ]);
    let l = (6.0 + 6.0 * (1.0f64 + h * h).sqrt()) / 12.0;
    assert!((mean_edge(&web) - l).abs() < 1e-15);
    let r = residuals(&web, &aag()).expect("report");
    assert!((r.mean_edge_m - l).abs() < 1e-15);
    let s = r.kind(ResidualKind::PlanarStar).expect("applies");
    assert!((s.max - h / l).abs() < 1e-14, "max {} vs {}", s.max, h / l);
    assert!((s.rms - h / (2f64.sqrt() * l)).abs() < 1e-14);
    assert_eq!(s.worst, Some((1, 1)));
}

#[test]
fn skewed_anti_diagonal_gives_geodesic_s_over_l_squared() {
    // Flat star (n = z); moving (0, 0) to (−1, −1 + s, 0) makes m = e_a × e_c = (0, 0, s).
    let s = 0.05;
    let web = grid(&[((0, 0), Vec3::new(-1.0, -1.0 + s, 0.0))]);
    let l = mean_edge(&web);
    let r = residuals(&web, &aag()).expect("report");
    let g = r.kind(ResidualKind::Geodesic).expect("applies");
    assert!(
        (g.max - s / (l * l)).abs() < 1e-14,
        "{} vs {}",
        g.max,
        s / (l * l)
    );
    assert_eq!(r.kind(ResidualKind::PlanarStar).expect("applies").max, 0.0);
}

#[test]
fn rotated_edge_gives_equal_angles_sin_alpha() {
    // g1 = +x, g2 = +y, g3 = −x, g4 = (sin α, −cos α): both equations give ±sin α.
    let alpha: f64 = 0.2;
    let web = grid(&[((1, 0), Vec3::new(alpha.sin(), -alpha.cos(), 0.0))]);
    let r = residuals(&web, &agg()).expect("report");
    let e = r.kind(ResidualKind::EqualAngles).expect("applies");
    assert!((e.max - alpha.sin()).abs() < 1e-15);
    assert!((e.rms - alpha.sin()).abs() < 1e-15);
    assert_eq!(e.count, 2);
}

#[test]
fn lifted_diagonal_gives_asymptotic_t_over_l() {
    // G-net normal of a flat star is z; diagonal neighbours (2, 0) and (0, 2) lifted by t.
    let t = 0.03;
    let web = grid(&[
        ((2, 0), Vec3::new(1.0, -1.0, t)),
        ((0, 2), Vec3::new(-1.0, 1.0, t)),
    ]);
    let l = mean_edge(&web);
    let r = residuals(&web, &agg()).expect("report");
    let a = r.kind(ResidualKind::Asymptotic).expect("applies");
    assert!((a.max - t / l).abs() < 1e-15, "{} vs {}", a.max, t / l);
    assert_eq!(a.count, 2);
    assert_eq!(r.kind(ResidualKind::EqualAngles).expect("applies").max, 0.0);
}

#[test]
fn turning_angle_of_a_kink() {
    // u-line through the centre: (−1,0,0) → (0,0,0) → (1, 0, tan 30°·1): 30° turn.
    let web = grid(&[((2, 1), Vec3::new(1.0, 0.0, 30f64.to_radians().tan()))]);
    let t = turning(&web, Family::U);
    assert!((t.max_deg - 30.0).abs() < 1e-12, "{}", t.max_deg);
    assert_eq!(t.worst, Some((1, 1)));
}

#[test]
fn unknown_role_combinations_are_refused() {
    let web = grid(&[]);
    let one = Families::from_pairs(&[(Family::U, Role::A), (Family::V, Role::G)]);
    let e = residuals(&web, &one).expect_err("not a web type");
    assert!(e.to_string().contains("u=A v=G"), "{e}");
}
