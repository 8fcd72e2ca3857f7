//! AGG webs from a cylinder (paper Fig. 9): exact by construction, and edited so the rulings
//! curve while the web stays AGG.

use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_core::optimize::{Edits, Handle, OptimizeOptions, optimize};
use lamella_core::residual::{ResidualKind, residuals};
use lamella_core::{Family, Vec3, Web};
mod common;

fn cylinder() -> Web {
    cylinder_agg(&CylinderAggOptions {
        radius_m: 3.0,
        arc_step_m: 0.25,
        height_step_m: 0.3,
        rows: 12,
        cols: 12,
    })
    .expect("web")
}

/// Largest distance of a ruling's inner vertices from the chord of its ends, over its length.
fn ruling_bow(web: &Web) -> f64 {
    let mut worst: f64 = 0.0;
    for line in web.polylines(Family::Diag) {
        if line.len() < 5 {
            continue;
        }
        let p: Vec<Vec3> = line
            .iter()
            .filter_map(|&(i, j)| web.position(i, j))
            .collect();
        let (a, b) = (p[0], p[p.len() - 1]);
        let d = (b - a).normalize();
        for q in &p {
            let off = (q - a) - d * (q - a).dot(&d);
            worst = worst.max(off.norm() / (b - a).norm());
        }
    }
    worst
}

#[test]
fn cylindrical_agg_web_is_exact() {
    let web = cylinder();
    let r = residuals(&web, &web.families()).expect("report");
    let e = r.kind(ResidualKind::EqualAngles).expect("G-net");
    let a = r.kind(ResidualKind::Asymptotic).expect("rulings");
    assert!(e.max <= 1e-12 && a.max <= 1e-12, "{:e} {:e}", e.max, a.max);
    assert!(e.count > 100 && a.count > 100);
    assert!(ruling_bow(&web) < 1e-12, "rulings are straight");
}

#[test]
fn edited_cylinder_curves_its_rulings_and_stays_agg() {
    let web = cylinder();
    let (i, j) = (6, 6);
    let p = web.position(i, j).expect("centre");
    let outward = Vec3::new(p.x, p.y, 0.0).normalize();
    let edits = Edits {
        handles: vec![Handle {
            node: (i, j),
            target_m: p + outward * 0.3,
            weight: 1.0,
        }],
        ..Edits::default()
    };
    // With the bisector-normal rows and the damping floor at the squared residual this
    // converges like Gauss–Newton: 1.2e-14 in 21 iterations, where the equal-angle rows
    // crept to 3.3e-9 in 200 (their web bowed its rulings 2.2e-3, ours 8.0e-4 of their length,
    // with the handle 0.213 m out instead of 0.195 m).
    let opts = OptimizeOptions::default();
    let (out, rep) = optimize(&web, &edits, &opts).expect("optimizes");
    let r = residuals(&out, &out.families()).expect("report");
    eprintln!(
        "edited cylinder: {} iterations, residual {:.2e}, ruling bow {:.3e}, move {:.3} m",
        rep.iterations,
        r.max_residual(),
        ruling_bow(&out),
        rep.max_move_m
    );
    assert!(r.max_residual() <= 1e-12, "residual {:e}", r.max_residual());
    assert!(rep.iterations <= 30, "{} iterations", rep.iterations);
    assert!(r.max_turning_deg() < 120.0);
    assert!(ruling_bow(&out) > 5e-4, "the rulings stayed straight");
}

/// A cylindrical AGG web with 1 % noise (seeded) of the mean edge converges back to ≤ 1e-12.
/// The AGG system is overdetermined (four conditions per vertex, three unknowns), and near its
/// exact webs the normal matrix is nearly singular along a valley of almost exact ones: a fixed
/// damping floor of 1e-12 left it creeping at ~0.1 % per iteration near 1e-11 (this web used
/// its 50 iterations up). With the floor at the squared residual it takes 14.
#[test]
fn noisy_cylindrical_agg_web_converges_back() {
    let exact = cylinder_agg(&CylinderAggOptions {
        radius_m: 5.0,
        arc_step_m: 0.3,
        height_step_m: 0.3,
        rows: 20,
        cols: 20,
    })
    .expect("web");
    let noisy = common::with_noise(&exact, 0.01, 7);
    let before = residuals(&noisy, &noisy.families()).expect("report");
    assert!(before.max_residual() > 1e-3, "the noise did something");
    let (out, rep) =
        optimize(&noisy, &Edits::default(), &OptimizeOptions::default()).expect("optimizes");
    let after = residuals(&out, &out.families()).expect("report");
    eprintln!(
        "{} iterations, {:.2e} -> {:.2e}",
        rep.iterations,
        rep.residual_initial,
        after.max_residual()
    );
    assert!(
        after.max_residual() <= 1e-12 && rep.iterations <= 25,
        "residual {:e} after {} iterations",
        after.max_residual(),
        rep.iterations
    );
    assert!(after.max_turning_deg() < 120.0, "folded");
}
