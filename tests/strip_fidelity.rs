//! Issue 15, item 5: strip curves measured between their nodes. The reported in-plane bow is
//! checked against a second, purely geometric measurement (curve points against the chord
//! of each node span, along the slat's width direction), the facade mullions against the
//! figure measured independently for the issue (7.9 mm), and the warnings against the bound.

use lamella_core::strips::Strip;
use lamella_core::strips::fidelity::web_normal_at;
use lamella_core::strips::{StripModel, StripOptions, WarningKind, build_strip};
use lamella_core::{Role, Vec3};
use lamella_fabrication::pipeline::{strip_web, strips_and_slats};
use lamella_fabrication::scenario::load_template;

/// Points along each node span per sample of the geometric measurement.
const POINTS_PER_SPAN: usize = 200;

/// The largest distance (metres) of the curve from the chord of a node span, measured along
/// the width direction of a slat lying on that chord, and the span's first node index.
fn chord_departure(s: &Strip) -> (f64, usize) {
    let c = &s.curve;
    let u = &c.node_params;
    let mut best = (0.0f64, 0usize);
    for k in 0..u.len() - 1 {
        let (p0, p1) = (c.spline.point(u[k]), c.spline.point(u[k + 1]));
        let chord: Vec3 = (p1 - p0).normalize();
        for q in 0..=POINTS_PER_SPAN {
            let t = u[k] + (u[k + 1] - u[k]) * q as f64 / POINTS_PER_SPAN as f64;
            let n = web_normal_at(c, &s.line, t);
            let across = (n - chord * n.dot(&chord)).normalize();
            let width = match s.line.role {
                Role::A => across,
                Role::G => across.cross(&chord),
            };
            let d = (c.spline.point(t) - p0).dot(&width).abs();
            if d > best.0 {
                best = (d, k);
            }
        }
    }
    best
}

/// The largest in-plane bow of any node span (metres), from the curve's points alone: the
/// curvature vector from three points 1 mm apart, along the width direction, integrated
/// twice over the span by arc length with zero departure at both nodes.
fn bow_by_points(s: &Strip) -> f64 {
    let c = &s.curve.spline;
    let u = &s.curve.node_params;
    let mut worst: f64 = 0.0;
    for k in 0..u.len() - 1 {
        let n = 400;
        let (mut len, mut slope, mut dev) = (0.0, 0.0, 0.0);
        let mut rows: Vec<(f64, f64)> = Vec::new();
        let mut last: Option<(Vec3, f64)> = None;
        for q in 0..=n {
            let t = u[k] + (u[k + 1] - u[k]) * q as f64 / n as f64;
            let h = 1e-3 / c.derivs(t, false)[1].norm();
            let (a, b, d) = (c.point(t - h), c.point(t), c.point(t + h));
            let (e1, e2) = (b - a, d - b);
            let kv = (e2.normalize() - e1.normalize()) / (0.5 * (e1.norm() + e2.norm()));
            let tt = (d - a).normalize();
            let nrm = web_normal_at(&s.curve, &s.line, t);
            let across = (nrm - tt * nrm.dot(&tt)).normalize();
            let width = match s.line.role {
                Role::A => across,
                Role::G => across.cross(&tt),
            };
            let kappa = kv.dot(&width);
            if let Some((p, k0)) = last {
                let ds = (b - p).norm();
                let new_slope = slope + 0.5 * ds * (kappa + k0);
                dev += 0.5 * ds * (slope + new_slope);
                slope = new_slope;
                len += ds;
            }
            rows.push((len, dev));
            last = Some((b, kappa));
        }
        let end = rows.last().map_or(0.0, |r| r.1);
        for (l, d) in &rows {
            worst = worst.max((d - end * l / len).abs());
        }
    }
    worst
}

fn strips(scenario: &str) -> lamella_fabrication::pipeline::StripSet {
    let t = load_template(scenario).expect("template");
    strips_and_slats(
        &strip_web(&t).expect("web"),
        Some(&t),
        &StripOptions::default(),
    )
    .expect("strips")
}

#[test]
fn in_plane_bows_agree_with_the_chord_departure_and_are_warned_above_the_bound() {
    let limit_m = StripOptions::default().max_in_plane_bow_m;
    let mut judged = 0;
    let mut warned = 0;
    let mut between_compared = 0;
    let mut twisted = 0;
    let mut compact_strips = 0;
    for scenario in ["bamboo-roof", "steel-glass-facade"] {
        let set = strips(scenario);
        for s in &set.strips {
            // A compact bar (the facade's 60 x 50 mm mullions) bends about either axis alike:
            // its bow is measured, not warned about.
            let compact = set.slats.iter().filter(|l| l.strip == s.id).all(|l| {
                l.width_mm < lamella_fabrication::pipeline::COMPACT_RATIO * l.thickness_mm
            });
            let f = &s.fidelity;
            let by_points = bow_by_points(s);
            assert!(
                (by_points - f.in_plane_bow_m).abs() <= 0.05 * by_points + 2e-5,
                "{}: bow {:.3} mm reported, {:.3} mm from the curve's points",
                s.id,
                f.in_plane_bow_m * 1e3,
                by_points * 1e3
            );
            let (geo, _) = chord_departure(s);
            // The chord measure holds the width direction fixed over the span, the reported
            // bow lets it turn with the node normals: they agree closely where a span turns
            // little, within about a quarter where the facade's beams turn most.
            let tol = 0.3 * geo.max(f.in_plane_bow_m) + 1e-4;
            assert!(
                (geo - f.in_plane_bow_m).abs() <= tol,
                "{}: bow {:.3} mm reported, {:.3} mm from the chord",
                s.id,
                f.in_plane_bow_m * 1e3,
                geo * 1e3
            );
            judged += 1;
            // A twisted strip's rulings follow the web normal: a near-zero curvature leaves
            // nothing ill-defined, so nothing is warned about (44 such facade warnings before).
            if s.model == StripModel::Twisted {
                assert!(
                    s.warnings.iter().all(|w| w.kind != WarningKind::Flat),
                    "{}: {:?}",
                    s.id,
                    s.warnings
                );
                twisted += 1;
            }
            let warning = s.warnings.iter().find(|w| w.kind == WarningKind::InPlane);
            compact_strips += usize::from(compact);
            assert_eq!(
                warning.is_some(),
                f.in_plane_bow_m > limit_m && !compact,
                "{}: bow {} m against the {limit_m} m bound",
                s.id,
                f.in_plane_bow_m
            );
            if let Some(w) = warning {
                assert!(
                    w.message.contains(&f.bow_span.0) && w.message.contains(&f.bow_span.1),
                    "{}: {}",
                    s.id,
                    w.message
                );
                warned += 1;
            }
            // Every in-between point is compared, and the reported distance is the curve's
            // point at the feature's parameter: at least the distance to the nearest of
            // dense samples of the curve.
            let present = s.line.between.iter().flatten().count();
            assert_eq!(f.between_compared, present, "{}", s.id);
            between_compared += present;
            for (k, p) in s.line.between.iter().enumerate() {
                let Some(p) = p else { continue };
                let (a, b) = (s.curve.node_params[k], s.curve.node_params[k + 1]);
                let dist = |t: f64| (s.curve.spline.point(t) - p.position).norm();
                let h = (b - a) / POINTS_PER_SPAN as f64;
                let best = (0..=POINTS_PER_SPAN)
                    .map(|q| a + h * q as f64)
                    .min_by(|x, y| dist(*x).total_cmp(&dist(*y)))
                    .expect("samples");
                // Golden-section search about the best sample for the true nearest point.
                let (mut lo, mut hi) = ((best - h).max(a), (best + h).min(b));
                for _ in 0..60 {
                    let (m1, m2) = (lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo));
                    if dist(m1) < dist(m2) {
                        hi = m2;
                    } else {
                        lo = m1;
                    }
                }
                let nearest = dist(0.5 * (lo + hi));
                assert!(f.between_deviation_m + 1e-6 >= nearest, "{}", s.id);
            }
            if s.id == "F-G-003" || s.id == "F-G-037" {
                // Measured for the issue, independently of this code: 7.9 mm.
                assert!(
                    (f.in_plane_bow_m - 7.9e-3).abs() <= 0.2e-3,
                    "{}: {} m",
                    s.id,
                    f.in_plane_bow_m
                );
            }
        }
    }
    assert_eq!(judged, 39 + 81, "every strip of both scenarios judged");
    assert!(warned >= 10, "{warned} strips warned");
    assert!(twisted >= 60, "{twisted} twisted strips judged");
    assert!(
        compact_strips >= 30,
        "{compact_strips} mullion strips judged"
    );
    assert!(
        between_compared > 100,
        "{between_compared} in-between points"
    );
}

/// On a cylinder helix lying slats (geodesics) have no in-plane curvature at all, and the
/// web's in-between points lie on the helix: both figures vanish up to the fit's accuracy.
#[test]
fn helices_on_a_cylinder_are_true_between_nodes() {
    use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
    let web = cylinder_agg(&CylinderAggOptions {
        radius_m: 5.0,
        arc_step_m: 0.4,
        height_step_m: 0.4,
        rows: 10,
        cols: 10,
    })
    .expect("cylinder");
    let t = load_template("bamboo-roof").expect("template");
    let set = strips_and_slats(
        &lamella_fabrication::pipeline::StripWeb::from(web),
        Some(&t),
        &StripOptions::default(),
    )
    .expect("strips");
    let mut helices = 0;
    for s in set.strips.iter().filter(|s| s.line.role == Role::G) {
        // The exact cylinder normals: the web's own are one-sided at its boundary.
        let mut line = s.line.clone();
        for p in &mut line.nodes {
            let exact = Vec3::new(p.position.x, p.position.y, 0.0).normalize();
            p.normal = exact * exact.dot(&p.normal).signum();
        }
        let s = &build_strip(&s.id, &line, &s.spec, &StripOptions::default()).expect("strip");
        let (geo, _) = chord_departure(s);
        assert!(
            s.fidelity.in_plane_bow_m < 0.05e-3,
            "{}: {:?}",
            s.id,
            s.fidelity
        );
        assert!(geo < 0.05e-3, "{}: {geo}", s.id);
        helices += 1;
    }
    assert!(helices >= 8, "{helices} helices");
}
