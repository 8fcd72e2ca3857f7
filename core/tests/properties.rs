//! Property tests of the geometry kernels: B-spline derivatives against finite differences of
//! the curve itself, arc length against fine polylines and its inverse, and web.json round
//! trips of perturbed webs. Each property states its tolerance.

mod common;

use proptest::prelude::*;
use proptest::test_runner::Config;

use lamella_core::Vec3;
use lamella_core::bspline::BSpline;
use lamella_core::webjson::{from_json, to_json};

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

/// A clamped B-spline of degree 3 or 5 with 6–12 control points and random interior knots
/// (some doubled, as the strip curves have). Each control point steps 0.2–1.5 m along x and at
/// most ±0.5 m across, so the derivative's control points all point forward and the speed
/// varies by a bounded factor along a span, as on a strip curve. Outside that the 16-point
/// Gauss–Legendre rule per span loses digits: 0.2 % where a curve stops and turns back (|c′|
/// kinks), 4e-4 where a short span bends sharply.
fn spline() -> impl Strategy<Value = BSpline> {
    (prop_oneof![Just(3usize), Just(5usize)], 6usize..13)
        .prop_flat_map(|(p, n)| {
            (
                Just(p),
                prop::collection::vec(0.05f64..0.95, n - p - 1),
                prop::collection::vec((0.2f64..1.5, -0.5f64..0.5, -0.5f64..0.5), n),
                any::<bool>(),
            )
        })
        .prop_map(|(p, mut inner, pts, double)| {
            inner.sort_by(f64::total_cmp);
            if double && inner.len() >= 2 {
                inner[1] = inner[0];
            }
            let mut knots = vec![0.0; p + 1];
            knots.extend(inner);
            knots.extend(vec![1.0; p + 1]);
            let mut at = Vec3::zeros();
            let ctrl = pts
                .into_iter()
                .map(|(dx, dy, dz)| {
                    at += Vec3::new(dx, dy, dz);
                    at
                })
                .collect();
            BSpline::try_new(p, knots, ctrl).expect("valid spline")
        })
}

/// The interior of the knot span holding `f` of the domain, away from the knots (where the
/// higher derivatives jump) by a margin.
fn inside_a_span(c: &BSpline, f: f64) -> Option<f64> {
    let bp = c.breakpoints();
    let u = f.clamp(0.0, 1.0);
    let k = bp.windows(2).find(|w| w[0] <= u && u <= w[1])?;
    let (a, b) = (k[0], k[1]);
    (b - a > 1e-3).then(|| a + (b - a) * (0.25 + 0.5 * ((u - a) / (b - a))))
}

proptest! {
    #![proptest_config(config(256))]

    /// First and second derivatives match central differences of the position and of the
    /// first derivative: relative error ≤ 1e-5 of the derivative's scale.
    #[test]
    fn derivatives_match_finite_differences(c in spline(), f in 0.0f64..1.0) {
        let Some(u) = inside_a_span(&c, f) else { return Ok(()) };
        let h = 1e-6;
        let d = c.derivs(u, false);
        let fd1 = (c.point(u + h) - c.point(u - h)) / (2.0 * h);
        let fd2 = (c.derivs(u + h, false)[1] - c.derivs(u - h, false)[1]) / (2.0 * h);
        let scale1 = d[1].norm().max(1.0);
        let scale2 = d[2].norm().max(1.0);
        prop_assert!((fd1 - d[1]).norm() <= 1e-5 * scale1, "c' off by {}", (fd1 - d[1]).norm());
        prop_assert!((fd2 - d[2]).norm() <= 1e-5 * scale2, "c'' off by {}", (fd2 - d[2]).norm());
    }

    /// The evaluation by per-span Taylor coefficients equals the basis-function sum of the
    /// control points (the de Boor recursion behind `basis_row`) for position and the first
    /// three derivatives, anywhere in the domain and with left limits at the knots: within
    /// 1e-9 of each derivative's scale. The third derivative also matches a central difference
    /// of the second (1e-5).
    #[test]
    fn taylor_evaluation_matches_the_basis_sum(c in spline(), f in 0.0f64..1.0, at_knot in any::<bool>()) {
        let bp = c.breakpoints();
        let u = if at_knot { bp[((f * bp.len() as f64) as usize).min(bp.len() - 1)] } else { f };
        let left = at_knot && u > 0.0;
        let d = c.derivs(u, left);
        for (k, dk) in d.iter().enumerate() {
            let (first, row) = c.basis_row(u, k, left);
            let sum = row.iter().enumerate().fold(Vec3::zeros(), |acc, (r, &b)| {
                acc + c.control_points()[first + r] * b
            });
            let scale = sum.norm().max(1.0);
            prop_assert!((sum - dk).norm() <= 1e-9 * scale, "order {k} at {u}: {dk:?} vs {sum:?}");
        }
        if let Some(u) = inside_a_span(&c, f) {
            let h = 1e-5;
            let fd3 = (c.derivs(u + h, false)[2] - c.derivs(u - h, false)[2]) / (2.0 * h);
            let d3 = c.derivs(u, false)[3];
            let off = (fd3 - d3).norm();
            prop_assert!(off <= 1e-5 * d3.norm().max(1.0), "third derivative off by {off}");
        }
    }

    /// Arc length agrees with a 20,000-segment polyline (which is shorter by O(κ²h²)), adds up
    /// over a split, and `param_at_length` inverts it.
    #[test]
    fn arc_length_is_the_polyline_limit_and_inverts(c in spline(), split in 0.1f64..0.9) {
        let n = 20_000;
        let poly: f64 = (0..n)
            .map(|k| (c.point((k + 1) as f64 / n as f64) - c.point(k as f64 / n as f64)).norm())
            .sum();
        let total = c.arc_length(0.0, 1.0);
        // Chords are never longer than the arc (up to the rounding of 20,000 terms).
        prop_assert!(poly <= total * (1.0 + 1e-10), "polyline {poly} longer than arc {total}");
        prop_assert!((total - poly) <= 1e-6 * total.max(1.0), "{total} vs polyline {poly}");
        let parts = c.arc_length(0.0, split) + c.arc_length(split, 1.0);
        prop_assert!((parts - total).abs() <= 1e-9 * total.max(1.0));
        let s = split * total;
        let u = c.param_at_length(s);
        let back = c.arc_length(0.0, u);
        prop_assert!((back - s).abs() <= 1e-9 * total.max(1.0), "s {s} -> u {u} -> {back}");
    }

    /// A perturbed exact web written as web.json reads back to the very same doubles, and
    /// writing it again gives the same bytes.
    #[test]
    fn web_json_round_trips_bit_for_bit(k in 0usize..4, noise in 0.0f64..0.05, seed in any::<u64>()) {
        let (_, web) = common::profile_webs().swap_remove(k);
        let web = common::with_noise(&web, noise, seed);
        let text = to_json(&web);
        let back = from_json(&text).expect("reads back");
        prop_assert_eq!(back.vertex_count(), web.vertex_count());
        for (i, j, p) in web.vertices() {
            let q = back.position(i, j).expect("same vertex");
            prop_assert!(
                p.x.to_bits() == q.x.to_bits() && p.y.to_bits() == q.y.to_bits()
                    && p.z.to_bits() == q.z.to_bits(),
                "vertex ({}, {}) changed", i, j
            );
        }
        prop_assert_eq!(to_json(&back), text);
    }

    /// Any folded developable is an exact AGG web (equal opposite angles, diagonals
    /// asymptotic against the tangent normal) to 1e-12 of the mean edge, and its strips
    /// between fold lines stay congruent to the plane: every u- and v-edge keeps its planar
    /// length (checked against the planar grid computed here, without the generator).
    #[test]
    fn folded_developables_are_exact(
        rows in 4usize..12,
        cols in 4usize..12,
        a in (0.15f64..0.5, -0.3f64..0.3),
        b in (-0.3f64..0.3, -0.5f64..-0.15),
        p in (-0.06f64..0.06, -0.06f64..0.06),
        folds in prop::collection::vec(prop_oneof![-12.0f64..-0.5, 0.5f64..12.0], 21),
    ) {
        use lamella_core::developable::{DevelopableAggOptions, developable_agg};
        use lamella_core::residual::residuals;
        let mut o = DevelopableAggOptions::new(rows, cols, [a.0, a.1], [b.0, b.1], [p.0, p.1], 1.0);
        o.folds_deg = folds[..o.fold_count()].to_vec();
        let planar = |i: usize, j: usize| {
            let q = [i as f64 * a.0 + j as f64 * b.0, i as f64 * a.1 + j as f64 * b.1];
            let w = 1.0 + p.0 * q[0] + p.1 * q[1];
            Vec3::new(q[0] / w, q[1] / w, 0.0)
        };
        // Skip grids the perspective sends to infinity (the generator refuses them).
        let far = (0..rows).any(|i| (0..cols).any(|j| {
            let q = [i as f64 * a.0 + j as f64 * b.0, i as f64 * a.1 + j as f64 * b.1];
            1.0 + p.0 * q[0] + p.1 * q[1] < 0.05
        }));
        prop_assume!(!far);
        let web = developable_agg(&o).expect("web");
        let r = residuals(&web, &web.families()).expect("report");
        prop_assert!(r.max_residual() <= 1e-12, "residual {:e}", r.max_residual());
        for (i, j, x) in web.vertices() {
            for (di, dj) in [(1, 0), (0, 1)] {
                if let Some(y) = web.position(i + di, j + dj) {
                    let flat = (planar(i + di, j + dj) - planar(i, j)).norm();
                    prop_assert!(((y - x).norm() - flat).abs() <= 1e-12 * flat.max(1.0));
                }
            }
        }
    }
}
