//! Strip curves against closed forms: a helix on a cylinder, meridians and asymptotic lines of
//! an exact rotational web.

mod common;
use common::profile_webs;

use lamella_core::residual::star_normal;
use lamella_core::strip_curve::{
    InBetween, StripCurve, StripCurveOptions, fit_strip_curve, frame, osculating_error_deg,
};
use lamella_core::{Family, Role, Vec3, Web};

/// Relative jump of the first three derivatives across every interior knot.
fn worst_derivative_jump(c: &StripCurve) -> f64 {
    let mut worst: f64 = 0.0;
    for &u in &c.node_params[1..c.node_params.len() - 1] {
        let l = c.spline.derivs(u, true);
        let r = c.spline.derivs(u, false);
        for k in 1..4 {
            let scale = l[k].norm().max(r[k].norm()).max(1e-9);
            worst = worst.max((l[k] - r[k]).norm() / scale);
        }
    }
    worst
}

fn check_common(c: &StripCurve, nodes: &[Vec3], normals: &[Vec3], role: Role) {
    for (k, (&u, p)) in c.node_params.iter().zip(nodes).enumerate() {
        let d = (c.spline.point(u) - p).norm();
        assert!(d <= 1e-9, "node {k} missed by {d:e} m");
        let e = osculating_error_deg(&c.spline, u, &normals[k], role);
        assert!(e <= 0.01, "node {k}: osculating plane off by {e} deg");
    }
    let jump = worst_derivative_jump(c);
    assert!(jump <= 1e-6, "C3 broken: relative jump {jump:e}");
    assert_eq!(c.spline.degree(), 5);
}

#[test]
fn helix_on_a_cylinder_is_a_geodesic_with_known_curvatures() {
    let (r, h) = (2.0f64, 0.7f64); // radius and rise per radian
    let ts: Vec<f64> = (0..12).map(|k| 0.35 * k as f64).collect();
    let nodes: Vec<Vec3> = ts
        .iter()
        .map(|&t| Vec3::new(r * t.cos(), r * t.sin(), h * t))
        .collect();
    let normals: Vec<Vec3> = ts
        .iter()
        .map(|&t| Vec3::new(t.cos(), t.sin(), 0.0))
        .collect();
    // The refined polyline gives a point between every two nodes, as a 2 x 2 refinement does.
    let between: Vec<InBetween> = ts
        .windows(2)
        .enumerate()
        .map(|(k, w)| {
            let t = 0.5 * (w[0] + w[1]);
            InBetween {
                span: k,
                point: Vec3::new(r * t.cos(), r * t.sin(), h * t),
            }
        })
        .collect();
    let c = fit_strip_curve(
        &nodes,
        &normals,
        Role::G,
        &between,
        &StripCurveOptions::default(),
    )
    .expect("fits");
    check_common(&c, &nodes, &normals, Role::G);
    let (kappa, tau) = (r / (r * r + h * h), h / (r * r + h * h));
    let (a, b) = c.spline.domain();
    let mut worst_k: f64 = 0.0;
    let mut worst_t: f64 = 0.0;
    let mut worst_rule: f64 = 0.0;
    let mut inner_k: f64 = 0.0;
    let (u1, un) = (c.node_params[1], c.node_params[c.node_params.len() - 2]);
    for s in 1..200 {
        let u = a + (b - a) * s as f64 / 200.0;
        let f = frame(&c.spline, u).expect("curved");
        if u > u1 && u < un {
            inner_k = inner_k.max((f.kappa - kappa).abs() / kappa);
        }
        worst_k = worst_k.max((f.kappa - kappa).abs() / kappa);
        worst_t = worst_t.max((f.tau - tau).abs() / tau);
        // The rectifying developable of a helix is its cylinder: rulings along the axis.
        worst_rule = worst_rule.max(f.darboux().normalize().cross(&Vec3::z()).norm());
    }
    eprintln!(
        "helix: kappa {worst_k:.2e} (inner spans {inner_k:.2e}), tau {worst_t:.2e}, ruling \
         {worst_rule:.2e}"
    );
    // Measured with the default options and one in-between point per span: kappa 1.0e-2
    // (1.8e-3 away from the two end spans), tau 7.2e-3, ruling 3.6e-3 rad. The fit follows its data, not
    // the helix formula: torsion, a third-derivative quantity, is the least determined.
    assert!(worst_k < 1.5e-2 && inner_k < 2.5e-3, "curvature");
    assert!(worst_t < 2e-2, "torsion");
    assert!(worst_rule < 1e-2, "ruling direction");
    // Development: the helix unrolls to a straight line of length sqrt(r² + h²)·Δt.
    let len = c.spline.arc_length(a, b);
    let exact = (r * r + h * h).sqrt() * ts[ts.len() - 1];
    assert!((len - exact).abs() / exact < 1e-5, "{len} vs {exact}");
}

fn star_normals(web: &Web, line: &[(usize, usize)]) -> Option<Vec<Vec3>> {
    line.iter()
        .map(|&(i, j)| {
            let v = web.position(i, j)?;
            let e = [
                web.neighbour(i, j, Family::U, 1)? - v,
                web.neighbour(i, j, Family::V, 1)? - v,
                web.neighbour(i, j, Family::U, -1)? - v,
                web.neighbour(i, j, Family::V, -1)? - v,
            ];
            Some(star_normal(&e))
        })
        .collect()
}

/// The inner parts of a family's polylines (every node with a full star), as nodes and
/// star normals, for lines of at least four nodes.
fn inner_lines(web: &Web, family: Family) -> Vec<(Vec<Vec3>, Vec<Vec3>)> {
    let mut out = Vec::new();
    for line in web.polylines(family) {
        let inner: Vec<(usize, usize)> = line
            .iter()
            .copied()
            .filter(|&(i, j)| star_normals(web, &[(i, j)]).is_some())
            .collect();
        if inner.len() < 4 {
            continue;
        }
        let nodes = inner
            .iter()
            .filter_map(|&(i, j)| web.position(i, j))
            .collect();
        let normals = star_normals(web, &inner).expect("stars");
        out.push((nodes, normals));
    }
    out
}

#[test]
fn meridians_are_planar_with_the_binormal_as_ruling() {
    let (_, web) = profile_webs().remove(1);
    let mut tested = 0;
    for (nodes, normals) in inner_lines(&web, Family::Anti) {
        let c = fit_strip_curve(
            &nodes,
            &normals,
            Role::G,
            &[],
            &StripCurveOptions::default(),
        )
        .expect("fits");
        check_common(&c, &nodes, &normals, Role::G);
        let plane = (nodes[1] - nodes[0]).cross(&Vec3::z()).normalize();
        let (a, b) = c.spline.domain();
        for s in 0..=100 {
            let u = a + (b - a) * s as f64 / 100.0;
            let f = frame(&c.spline, u).expect("curved");
            assert!(
                f.tau.abs() <= 1e-6 * f.kappa,
                "torsion {} vs kappa {}",
                f.tau,
                f.kappa
            );
            assert!(
                f.darboux().normalize().cross(&f.b).norm() < 1e-6,
                "ruling is the binormal"
            );
            assert!(
                (c.spline.point(u) - nodes[0]).dot(&plane).abs() < 1e-9,
                "planar"
            );
        }
        tested += 1;
    }
    assert!(tested >= 3, "{tested} meridians tested");
}

#[test]
fn asymptotic_lines_have_tangent_osculating_planes() {
    let (_, web) = profile_webs().remove(0);
    let mut tested = 0;
    for (nodes, normals) in inner_lines(&web, Family::U) {
        let c = fit_strip_curve(
            &nodes,
            &normals,
            Role::A,
            &[],
            &StripCurveOptions::default(),
        )
        .expect("fits");
        check_common(&c, &nodes, &normals, Role::A);
        tested += 1;
    }
    assert!(tested >= 3);
}
