//! Helpers shared by the core integration tests: reference rotational webs and a seeded
//! generator.
#![allow(dead_code)]

use lamella_core::rotational::{Profile, RotationalOptions, rotational_aag};
use lamella_core::{Crop, Vec3, Web};

/// A small deterministic generator, so shuffles and noise are reproducible without a
/// dependency.
pub struct Lcg(pub u64);

impl Lcg {
    fn step(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }

    /// A non-negative integer.
    pub fn index(&mut self) -> usize {
        (self.step() >> 33) as usize
    }

    /// Uniform in [−1, 1).
    pub fn signed(&mut self) -> f64 {
        ((self.step() >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Moves every vertex by a seeded random vector of length ≤ `fraction` of the mean edge.
pub fn with_noise(web: &Web, fraction: f64, seed: u64) -> Web {
    let mut rng = Lcg(seed);
    let amp = fraction * web.mean_edge_length();
    let moved: Vec<Vec3> = web
        .vertices()
        .map(|(_, _, p)| {
            let d = Vec3::new(rng.signed(), rng.signed(), rng.signed());
            p + d * (amp / 3f64.sqrt())
        })
        .collect();
    web.with_vertex_positions(&moved).expect("noisy web")
}

/// The reference profiles as generated webs.
pub fn profile_webs() -> Vec<(&'static str, Web)> {
    profiles()
        .into_iter()
        .map(|(n, o)| (n, rotational_aag(&o).expect("web")))
        .collect()
}

pub fn options(profile: Profile, step: f64, range: [f64; 2], z: [f64; 2]) -> RotationalOptions {
    RotationalOptions {
        profile,
        angle_step_deg: step,
        angle_range_deg: range,
        z_range_m: z,
        first_step_m: None,
        crop: Crop::default(),
    }
}

pub fn profiles() -> Vec<(&'static str, RotationalOptions)> {
    vec![
        (
            "quadratic funnel",
            options(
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
            "cubic funnel",
            options(
                Profile::Funnel {
                    radius_min_m: 1.2,
                    z_waist_m: -0.3,
                    coefficient: 0.2,
                    exponent: 3.0,
                },
                6.0,
                [10.0, 100.0],
                [0.0, 2.5],
            ),
        ),
        (
            "catenoid",
            options(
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
            options(
                Profile::Hyperboloid {
                    waist_radius_m: 5.0,
                    z_waist_m: 4.0,
                    c_m: 6.0,
                },
                5.0,
                [-120.0, 120.0],
                [0.0, 8.0],
            ),
        ),
    ]
}
