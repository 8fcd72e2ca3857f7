//! Guided projection: noisy exact webs converge back, real webs polish, fold guard.

use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::residual::residuals;
use lamella_core::rotational::{Profile, RotationalOptions, rotational_aag};
use lamella_core::{Crop, Vec3, Web};

struct Lcg(u64);
impl Lcg {
    /// Uniform in [−1, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Moves every vertex by a seeded random vector of length ≤ `fraction` of the mean edge.
fn with_noise(web: &Web, fraction: f64, seed: u64) -> Web {
    let mut rng = Lcg(seed);
    let amp = fraction * web.mean_edge_length();
    let moved: Vec<Vec3> = web
        .vertices()
        .map(|(_, _, p)| {
            let d = Vec3::new(rng.next(), rng.next(), rng.next());
            p + d * (amp / 3f64.sqrt())
        })
        .collect();
    web.with_vertex_positions(&moved).expect("noisy web")
}

fn rotational(profile: Profile, step: f64, range: [f64; 2], z: [f64; 2]) -> Web {
    rotational_aag(&RotationalOptions {
        profile,
        angle_step_deg: step,
        angle_range_deg: range,
        z_range_m: z,
        first_step_m: None,
        crop: Crop::default(),
    })
    .expect("web")
}

fn profiles() -> Vec<(&'static str, Web)> {
    vec![
        (
            "quadratic funnel",
            rotational(
                Profile::Funnel {
                    radius_min_m: 1.0,
                    z_waist_m: 0.0,
                    coefficient: 0.5,
                    exponent: 2.0,
                },
                8.0,
                [0.0, 120.0],
                [0.0, 3.0],
            ),
        ),
        (
            "catenoid",
            rotational(
                Profile::Catenoid {
                    waist_radius_m: 2.0,
                    z_waist_m: 1.0,
                },
                10.0,
                [0.0, 180.0],
                [-1.0, 3.0],
            ),
        ),
        (
            "hyperboloid",
            rotational(
                Profile::Hyperboloid {
                    waist_radius_m: 5.0,
                    z_waist_m: 4.0,
                    c_m: 6.0,
                },
                6.0,
                [-120.0, 120.0],
                [0.0, 8.0],
            ),
        ),
    ]
}

#[test]
fn noisy_rotational_webs_converge_back() {
    for (name, exact) in profiles() {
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
    let (_, web) = profiles().remove(0);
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
        planes: Vec::new(),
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
