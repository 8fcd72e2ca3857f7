//! Guided projection: noisy exact webs converge back, real webs polish, fold guard.

use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::residual::residuals;
mod common;
use common::{profile_webs, with_noise};

#[test]
fn noisy_rotational_webs_converge_back() {
    for (name, exact) in profile_webs() {
        let noisy = with_noise(&exact, 0.01, 42);
        let before = residuals(&noisy, &noisy.families()).expect("report");
        assert!(
            before.max_residual() > 1e-4,
            "{name}: the noise did something"
        );
        let (out, rep) = optimize(&noisy, &Edits::default(), &OptimizeOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let after = residuals(&out, &out.families()).expect("report");
        eprintln!(
            "{name}: {} vertices, {} variables, {} nnz, {} iterations, {:.2e} -> {:.2e}, {:.2} ms/it",
            out.vertex_count(),
            rep.variables,
            rep.nonzeros,
            rep.iterations,
            rep.residual_initial,
            rep.residual_final,
            rep.seconds_per_iteration * 1e3
        );
        assert!(rep.iterations <= 50);
        assert!(
            after.max_residual() <= 1e-10,
            "{name}: residual {:e}",
            after.max_residual()
        );
        assert_eq!(after.max_residual(), rep.residual_final);
        assert!(after.max_turning_deg() < 120.0, "{name}: folded");
    }
}

#[test]
fn a_handle_that_would_fold_the_web_is_stopped() {
    let (_, web) = profile_webs().remove(0);
    // Drag an interior node four edges across its own u-line: the line would fold back.
    let (i, j) = web
        .vertices()
        .map(|(i, j, _)| (i, j))
        .find(|&(i, j)| {
            i > 3 && j > 3 && web.quad(i, j).is_some() && web.quad(i - 1, j - 1).is_some()
        })
        .expect("interior node");
    let p = web.position(i, j).expect("present");
    let prev = web.position(i - 1, j).expect("u neighbour");
    let target = p + (prev - p) * 4.0;
    let edits = Edits {
        handles: vec![lamella_core::optimize::Handle {
            node: (i, j),
            target_m: target,
            weight: 50.0,
        }],
        ..Edits::default()
    };
    match optimize(&web, &edits, &OptimizeOptions::default()) {
        Err(e) => assert!(e.to_string().contains("folds"), "{e}"),
        Ok((out, rep)) => {
            let r = residuals(&out, &out.families()).expect("report");
            assert!(
                r.max_turning_deg() < 120.0,
                "folded: {}",
                r.max_turning_deg()
            );
            assert!(
                rep.history.iter().any(|h| h.rejected > 0),
                "the guard never had to act: the test does not test it"
            );
        }
    }
}
