//! Robustness sweep (issue 17, section 4): exact rotational AAG webs of thirteen profiles, each
//! with seeded noise of 0.1 %, 1 % and 3 % of its mean edge, projected back with the options
//! `lamella optimize` runs (the exact web nearest the input).
//!
//! Up to 1 % noise every case must converge to a residual ≤ 1e-12 (relative to the mean edge)
//! with no vertex moving more than three times the noise amplitude. At 3 % a case may also stop,
//! but only with an error that says why: no panic, no non-finite vertex, and no "converged"
//! web that moved more than three times the noise (a silent distortion). The counts of cases
//! and successes are asserted, so a sweep that silently runs fewer cases fails too.

use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::residual::residuals;
use lamella_core::rotational::{Profile, RotationalOptions, rotational_aag};
use lamella_core::{Crop, Web};
mod common;
use common::with_noise;

/// Residual (relative to the mean edge) a case must reach to count as converged.
const TOLERANCE: f64 = 1e-12;
/// Largest allowed move, in units of the noise amplitude (fraction × mean edge).
const MOVE_FACTOR: f64 = 3.0;
/// Noise levels (fractions of the mean edge) and whether every case must converge at them.
const LEVELS: [(f64, bool); 3] = [(0.001, true), (0.01, true), (0.03, false)];

fn funnel(radius_min_m: f64, coefficient: f64, exponent: f64) -> Profile {
    Profile::Funnel {
        radius_min_m,
        z_waist_m: 0.0,
        coefficient,
        exponent,
    }
}

fn case(profile: Profile, step_deg: f64, span_deg: f64, z: [f64; 2]) -> RotationalOptions {
    RotationalOptions {
        profile,
        angle_step_deg: step_deg,
        angle_range_deg: [0.0, span_deg],
        z_range_m: z,
        first_step_m: None,
        crop: Crop::default(),
    }
}

/// The thirteen profiles: small webs (60–180 vertices) so the sweep runs in debug builds.
fn sweep_profiles() -> Vec<(&'static str, RotationalOptions)> {
    let catenoid = |a: f64| Profile::Catenoid {
        waist_radius_m: a,
        z_waist_m: 0.0,
    };
    let hyperboloid = |a: f64, c: f64| Profile::Hyperboloid {
        waist_radius_m: a,
        z_waist_m: 0.0,
        c_m: c,
    };
    vec![
        (
            "quadratic funnel",
            case(funnel(1.0, 0.5, 2.0), 8.0, 100.0, [0.0, 2.5]),
        ),
        (
            "steep funnel",
            case(funnel(0.4, 3.0, 2.0), 8.0, 100.0, [0.0, 1.2]),
        ),
        (
            "steep funnel, narrow end",
            case(funnel(0.15, 4.0, 2.0), 10.0, 120.0, [0.0, 0.9]),
        ),
        // Edges at the narrow end 1/23 of the mean, so 1 % noise is 23 % of them: with the
        // fixed ε schedule two of three seeds stopped with a fold or an edge collapsed.
        (
            "steep funnel, 80:1 radii",
            case(funnel(0.2, 6.0, 2.0), 10.0, 120.0, [0.0, 2.0]),
        ),
        (
            "steep funnel, 300:1 radii",
            case(funnel(0.05, 3.0, 2.0), 10.0, 120.0, [0.0, 2.0]),
        ),
        (
            "flat funnel",
            case(funnel(3.0, 0.08, 2.0), 4.0, 48.0, [0.0, 4.0]),
        ),
        (
            "cubic funnel",
            case(funnel(1.2, 0.2, 3.0), 6.0, 84.0, [0.3, 2.5]),
        ),
        (
            "funnel p = 1.5",
            case(funnel(0.8, 0.6, 1.5), 8.0, 96.0, [0.2, 3.0]),
        ),
        ("catenoid", case(catenoid(2.0), 10.0, 160.0, [-2.0, 2.0])),
        (
            "catenoid, narrow neck",
            case(catenoid(0.3), 12.0, 180.0, [-0.6, 0.6]),
        ),
        (
            "hyperboloid",
            case(hyperboloid(5.0, 6.0), 5.0, 90.0, [-4.0, 4.0]),
        ),
        (
            "hyperboloid, narrow neck",
            case(hyperboloid(0.4, 0.5), 12.0, 180.0, [-1.0, 1.0]),
        ),
        (
            "hyperboloid, steep",
            case(hyperboloid(2.0, 0.7), 8.0, 120.0, [-1.5, 1.5]),
        ),
    ]
}

/// How one noisy web fared.
#[derive(Debug)]
enum Outcome {
    /// Reached the tolerance: iterations, final residual, largest move over the noise.
    Converged(usize, f64, f64),
    /// Used the iterations up above the tolerance, staying near the input and unfolded: the
    /// report says so (and `--max-residual` turns it into an exit code).
    Unfinished(usize, f64, f64),
    /// Moved more than [`MOVE_FACTOR`] times the noise, or folded: a silent distortion.
    Distorted(usize, f64, f64),
    /// Stopped with this error.
    Stopped(String),
}

fn run(web: &Web, fraction: f64, seed: u64) -> Outcome {
    let noisy = with_noise(web, fraction, seed);
    let amp = fraction * web.mean_edge_length();
    match optimize(&noisy, &Edits::default(), &OptimizeOptions::near_input()) {
        Err(e) => Outcome::Stopped(e.to_string()),
        Ok((out, rep)) => {
            assert!(
                out.vertices()
                    .all(|(_, _, p)| p.iter().all(|c| c.is_finite())),
                "non-finite vertex"
            );
            let r = residuals(&out, &out.families()).expect("report");
            assert_eq!(r.max_residual(), rep.residual_final);
            let cell = (rep.iterations, r.max_residual(), rep.max_move_m / amp);
            if cell.2 > MOVE_FACTOR || r.max_turning_deg() >= 120.0 {
                Outcome::Distorted(cell.0, cell.1, cell.2)
            } else if cell.1 <= TOLERANCE {
                Outcome::Converged(cell.0, cell.1, cell.2)
            } else {
                Outcome::Unfinished(cell.0, cell.1, cell.2)
            }
        }
    }
}

#[test]
fn noisy_rotational_webs_converge_near_the_input() {
    let profiles = sweep_profiles();
    let mut runs = 0;
    let mut converged = [0usize; 3];
    let mut table = String::new();
    let mut failures = Vec::new();
    for (k, (name, opts)) in profiles.iter().enumerate() {
        let web = rotational_aag(opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = residuals(&web, &web.families()).expect("report");
        assert!(r.max_residual() <= 1e-12, "{name}: not exact");
        let mut cells = Vec::new();
        for (l, &(fraction, must)) in LEVELS.iter().enumerate() {
            runs += 1;
            let out = run(&web, fraction, 1000 + 10 * k as u64 + l as u64);
            cells.push(match &out {
                Outcome::Converged(it, res, ratio) => {
                    converged[l] += 1;
                    format!("{it} it, {res:.0e}, {ratio:.2}")
                }
                Outcome::Unfinished(it, res, ratio) => {
                    format!("unfinished: {it} it, {res:.0e}, {ratio:.2}")
                }
                Outcome::Distorted(it, res, ratio) => {
                    format!("DISTORTED {it} it, {res:.0e}, {ratio:.2}")
                }
                Outcome::Stopped(e) => format!("stopped: {e}"),
            });
            let what = format!("{name}, {} % noise", fraction * 100.0);
            match &out {
                Outcome::Converged(..) => {}
                Outcome::Unfinished(..) if !must => {}
                Outcome::Stopped(e) if !must && e.contains("optimization stopped") => {}
                _ => failures.push(format!("{what}: {out:?}")),
            }
        }
        table.push_str(&format!(
            "| {name} | {} | {} |\n",
            web.vertex_count(),
            cells.join(" | ")
        ));
    }
    eprintln!(
        "| profile | vertices | 0.1 % | 1 % | 3 % |\n| --- | --- | --- | --- | --- |\n{table}"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(profiles.len(), 13);
    assert_eq!(runs, 39);
    assert_eq!(converged[0], 13, "0.1 % noise");
    assert_eq!(converged[1], 13, "1 % noise");
    assert!(converged[2] >= 11, "3 % noise: {} of 13", converged[2]);
}
