//! Strips and slats of both scenarios and the real AAG web, checked against geometry: nodes
//! interpolated, C3 at every knot, osculating planes at the nodes, boundaries within their
//! tolerance on dense samples, feature positions against an independent arc-length
//! integration, and the twin-slat spacing law of a double lamella.

mod common;

use lamella_core::Vec3;
use lamella_core::strip_curve::osculating_error_deg;
use lamella_core::strips::{StripModel, StripOptions};
use lamella_fabrication::pipeline::{StripSet, strip_web, strips_and_slats};
use lamella_fabrication::scenario::load_template;

fn scenario(name: &str) -> StripSet {
    let t = load_template(name).expect("template");
    let web = strip_web(&t).expect("web");
    strips_and_slats(&web, Some(&t), &StripOptions::default()).expect("strips")
}

fn real_aag() -> StripSet {
    let dir = common::webs_dir();
    let path = dir.join("propagation-aag-42x36.obj");
    let web = lamella_core::load::load_web(&path, lamella_core::load::TypeRequest::Auto)
        .expect("loads")
        .web;
    strips_and_slats(&web.into(), None, &StripOptions::default()).expect("strips")
}

/// Nodes ≤ 1e-9 m, relative C3 jumps ≤ 1e-6, osculating planes ≤ 0.01°.
fn check_curves(set: &StripSet) {
    for s in &set.strips {
        let c = &s.curve;
        for (k, (&u, p)) in c.node_params.iter().zip(&s.line.nodes).enumerate() {
            let d = (c.spline.point(u) - p.position).norm();
            assert!(d <= 1e-9, "{} node {k} missed by {d:e} m", s.id);
            let e = osculating_error_deg(&c.spline, u, &p.normal, s.line.role);
            assert!(e <= 0.01, "{} node {}: osculating plane {e}°", s.id, p.id);
        }
        let bp = c.spline.breakpoints();
        for &u in &bp[1..bp.len() - 1] {
            let l = c.spline.derivs(u, true);
            let r = c.spline.derivs(u, false);
            for k in 1..4 {
                let scale = l[k].norm().max(r[k].norm()).max(1e-9);
                let jump = (l[k] - r[k]).norm() / scale;
                assert!(
                    jump <= 1e-6,
                    "{}: derivative {k} jumps {jump:e} at {u}",
                    s.id
                );
            }
        }
        assert_eq!(c.spline.degree(), 5);
    }
}

/// Every boundary within its tolerance (0.01 mm) at 200 samples per knot span, against the
/// exact boundary `c + λ·ruling` of the strip's model.
fn check_boundaries(set: &StripSet) {
    let tol = StripOptions::default().boundary_tol_m;
    let mut worst: f64 = 0.0;
    for s in &set.strips {
        let bp = s.curve.spline.breakpoints();
        for w in bp.windows(2) {
            for q in 0..200 {
                let t = w[0] + (w[1] - w[0]) * (q as f64 + 0.5) / 200.0;
                let f = s.side_frame(t).expect("frame");
                let dir = match s.model {
                    StripModel::Developable => f.ruling,
                    StripModel::Twisted => f.width_dir,
                };
                for b in &s.boundaries {
                    let exact = f.point + dir * b.offset_m;
                    let d = (b.spline.point(t) - exact).norm();
                    worst = worst.max(d);
                    assert!(
                        d <= tol,
                        "{}: boundary {} off by {d:e} m at {t}",
                        s.id,
                        b.offset_m
                    );
                }
            }
        }
    }
    eprintln!(
        "worst boundary deviation on 200 samples per span: {:.5} mm",
        worst * 1e3
    );
}

/// The slat's reference curve `c + d·a` at `t` (the strip's own plane normal `a`).
fn slat_point(set: &StripSet, strip: &str, d: f64, t: f64) -> Vec3 {
    let s = set.strips.iter().find(|s| s.id == strip).expect("strip");
    let f = s.side_frame(t).expect("frame");
    // A twisted strip's slats are measured along their mid-width line.
    let lam = match s.model {
        StripModel::Developable => 0.0,
        StripModel::Twisted => s.spec.mid_offset_m(),
    };
    f.point + f.across * d + f.width_dir * lam
}

/// Arc length of the slat curve from `a` to `b` by polylines of 400 and 800 chords per knot
/// span with Richardson extrapolation: independent of the Gauss–Legendre code under test.
fn polyline_length(set: &StripSet, strip: &str, d: f64, a: f64, b: f64) -> f64 {
    let s = set.strips.iter().find(|s| s.id == strip).expect("strip");
    let mut cuts = vec![a];
    cuts.extend(
        s.curve
            .spline
            .breakpoints()
            .into_iter()
            .filter(|&k| k > a && k < b),
    );
    cuts.push(b);
    let chords = |n: usize| -> f64 {
        let mut total = 0.0;
        for w in cuts.windows(2) {
            // Stay a hair inside the span so the frame is the span's own at both ends.
            let (lo, hi) = (w[0] + 1e-12, w[1] - 1e-12);
            let mut prev = slat_point(set, strip, d, lo);
            for k in 1..=n {
                let p = slat_point(set, strip, d, lo + (hi - lo) * k as f64 / n as f64);
                total += (p - prev).norm();
                prev = p;
            }
        }
        total
    };
    let (l1, l2) = (chords(400), chords(800));
    l2 + (l2 - l1) / 3.0
}

fn check_features(set: &StripSet, max_slats: usize) {
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for slat in set
        .slats
        .iter()
        .filter(|s| !s.features.is_empty())
        .take(max_slats)
    {
        let d = slat.offset_mm * 1e-3;
        for f in slat.features.iter().step_by(3) {
            let s = 1e3 * polyline_length(set, &slat.strip, d, slat.t_start, f.t);
            worst = worst.max((s - f.s_mm).abs());
            assert!(
                (s - f.s_mm).abs() <= 1e-3,
                "{} {}: s = {} mm, independent {s} mm",
                slat.id,
                f.id,
                f.s_mm
            );
            checked += 1;
        }
        let l = 1e3 * polyline_length(set, &slat.strip, d, slat.t_start, slat.t_end);
        assert!((l - slat.length_mm).abs() <= 1e-3, "{}: length", slat.id);
    }
    assert!(checked >= 5, "{checked} features checked");
    eprintln!("{checked} features, worst {worst:.2e} mm");
}

#[test]
fn bamboo_roof_strips_hold_every_tolerance() {
    let set = scenario("bamboo-roof");
    check_curves(&set);
    check_boundaries(&set);
    check_features(&set, 12);
    // 12 + 12 A lamellas, double, and the G lamellas (every one of at least three nodes).
    let a = set.strips.iter().filter(|s| s.id.contains("-A")).count();
    assert_eq!(a, 24);
    assert_eq!(
        set.slats.len(),
        2 * a + set.strips.len() - a,
        "two slats per A strip, one per G strip"
    );
    // Mid-grid features sit on the A slats where the shifted G lamellas cross.
    let mids = set
        .slats
        .iter()
        .flat_map(|s| &s.features)
        .filter(|f| f.kind.name() == "mid")
        .count();
    assert!(mids > 0, "mid-grid features");
}

#[test]
fn facade_strips_hold_every_tolerance_and_segment_at_nodes() {
    let set = scenario("steel-glass-facade");
    check_curves(&set);
    check_boundaries(&set);
    check_features(&set, 20);
    for slat in set.slats.iter().filter(|s| s.id.contains("-A")) {
        assert!(slat.id.contains("-s"), "{} is a segment", slat.id);
        assert_eq!(slat.features.len(), 2, "{}: a node at each end", slat.id);
        assert!(slat.features[0].s_mm.abs() < 1e-9);
        assert!((slat.features[1].s_mm - slat.length_mm).abs() < 1e-6);
    }
}

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn real_aag_web_strips_hold_every_tolerance() {
    let set = real_aag();
    check_curves(&set);
    check_boundaries(&set);
    check_features(&set, 6);
}

/// Twin slats of a double lamella: their spacing differs by `Δd·∫κ_g ds`, with κ_g the
/// curvature of the strip curve towards the slat's plane normal (the in-surface normal of an
/// A strip), within 1 %.
#[test]
fn twin_slats_differ_by_the_geodesic_curvature_integral() {
    let set = scenario("bamboo-roof");
    let mut tested = 0;
    for s in set.strips.iter().filter(|s| s.id.contains("-A")) {
        let twins: Vec<_> = set.slats.iter().filter(|x| x.strip == s.id).collect();
        assert_eq!(twins.len(), 2, "{}", s.id);
        let (a, b) = (twins[0], twins[1]);
        let dd = (b.offset_mm - a.offset_mm) * 1e-3;
        // ∫κ_g ds = ∫ (c″ · a) / |c′|² · |c′| dt, by the midpoint rule on 400 points per span.
        let bp = s.curve.spline.breakpoints();
        let mut ikg = 0.0;
        for w in bp.windows(2) {
            let n = 400;
            let h = (w[1] - w[0]) / n as f64;
            for q in 0..n {
                let t = w[0] + h * (q as f64 + 0.5);
                let d = s.curve.spline.derivs(t, false);
                let f = s.side_frame(t).expect("frame");
                ikg += d[2].dot(&f.across) / d[1].norm() * h;
            }
        }
        let expected = -dd * ikg * 1e3;
        let got = b.length_mm - a.length_mm;
        if expected.abs() < 0.05 {
            continue; // too straight for a relative comparison
        }
        assert!(
            ((got - expected) / expected).abs() <= 0.01,
            "{}: twins differ by {got} mm, expected {expected} mm",
            s.id
        );
        tested += 1;
    }
    assert!(tested >= 10, "{tested} lamellas compared");
}

#[test]
fn strips_command_writes_both_contract_files() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("strips");
    let o = common::lamella(&["strips", "bamboo-roof", "-o", out.to_str().expect("utf8")]);
    assert_eq!(common::code(&o), 0, "{}", common::stderr(&o));
    let strips: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("strips.json")).expect("strips.json"))
            .expect("json");
    let slats: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("slats.json")).expect("slats.json"))
            .expect("json");
    let s0 = &strips["strips"][0];
    for key in [
        "id",
        "family",
        "width_mm",
        "centre",
        "boundaries",
        "nodes",
        "warnings",
    ] {
        assert!(!s0[key].is_null(), "strips.json: {key}");
    }
    assert_eq!(s0["centre"]["degree"], 5);
    assert!(s0["centre"]["knots"].is_array() && s0["centre"]["control_points"].is_array());
    assert!(
        s0["boundaries"][0]["max_deviation_mm"]
            .as_f64()
            .expect("dev")
            <= 0.01
    );
    let n0 = &s0["nodes"][0];
    assert!(n0["id"].as_str().expect("id").starts_with('N'));
    assert!(n0["t"].is_f64() && n0["p"].as_array().expect("p").len() == 3);
    let l0 = &slats["slats"][0];
    for key in [
        "id",
        "strip",
        "offset_mm",
        "t_start",
        "length_mm",
        "width_mm",
        "thickness_mm",
        "end_cuts",
        "features",
    ] {
        assert!(!l0[key].is_null(), "slats.json: {key}");
    }
    let f0 = &l0["features"][0];
    for key in ["id", "kind", "node", "t", "s_mm"] {
        assert!(!f0[key].is_null(), "feature: {key}");
    }
    // Deterministic: a second run writes the same bytes.
    let out2 = dir.path().join("again");
    let o = common::lamella(&["strips", "bamboo-roof", "-o", out2.to_str().expect("utf8")]);
    assert_eq!(common::code(&o), 0);
    for f in ["strips.json", "slats.json"] {
        assert_eq!(
            std::fs::read(out.join(f)).expect("a"),
            std::fs::read(out2.join(f)).expect("b"),
            "{f} differs between runs"
        );
    }
}

/// The roof's A lamellas that stop inside the square's far sides are continued to them: the
/// lamella ends on the plan edge's plane (its last feature, an `edge` point at the slat's end),
/// and the continued span stays on the surrounding web's own curve for that line (the same
/// surface, refined and made exact in one piece) within 1 mm: the two fits differ only by the
/// cropped line's end conditions.
#[test]
fn roof_a_lamellas_reach_the_plan_edges_along_the_surrounding_surface() {
    use lamella_core::Role;
    use lamella_core::strip_curve::fit_strip_curve;
    use lamella_core::strips::FeatureKind;
    let t = load_template("bamboo-roof").expect("template");
    let sw = strip_web(&t).expect("web");
    let set = strips_and_slats(&sw, Some(&t), &StripOptions::default()).expect("strips");
    let s = sw
        .surround
        .as_ref()
        .expect("a surrounding web for a square crop");
    let mut continued = 0;
    let mut worst: f64 = 0.0;
    for strip in set.strips.iter().filter(|x| x.line.role == Role::A) {
        let nodes = &strip.line.nodes;
        let Some(end) = nodes
            .last()
            .filter(|p| p.feature == Some(FeatureKind::Edge))
        else {
            assert!(
                nodes.iter().all(|p| p.feature != Some(FeatureKind::Edge)),
                "{}: an edge point that is not an end",
                strip.id
            );
            continue;
        };
        continued += 1;
        // On the far side x = 4 m or y = 4 m.
        let off = (end.position.x - 4.0)
            .abs()
            .min((end.position.y - 4.0).abs());
        assert!(off < 1e-9, "{}: end {off:e} m off the plan edge", strip.id);
        for slat in set.slats.iter().filter(|x| x.strip == strip.id) {
            let f = slat.features.last().expect("features");
            assert_eq!(f.kind, FeatureKind::Edge, "{}", slat.id);
            assert!((f.s_mm - slat.length_mm).abs() < 1e-6, "{}", slat.id);
            assert!(
                slat.end_cuts[1].along.starts_with("plan edge"),
                "{}",
                slat.id
            );
        }
        // The same line in the surrounding web and its own curve.
        let last = &nodes[nodes.len() - 2];
        let v = (
            (last.vertex.0 as i64 + s.offset.0) as usize,
            (last.vertex.1 as i64 + s.offset.1) as usize,
        );
        let line = s
            .lines()
            .iter()
            .find(|l| l.family == strip.line.family && l.nodes.iter().any(|p| p.vertex == v))
            .expect("the line in the surrounding web");
        let pos: Vec<Vec3> = line.nodes.iter().map(|p| p.position).collect();
        let nrm: Vec<Vec3> = line.nodes.iter().map(|p| p.normal).collect();
        let c = fit_strip_curve(&pos, &nrm, Role::A, &line.in_between(), &Default::default())
            .expect("curve");
        let (a, b) = c.spline.domain();
        let n = 4_000;
        let at = |k: usize| a + (b - a) * k as f64 / n as f64;
        let dense: Vec<Vec3> = (0..=n).map(|k| c.spline.point(at(k))).collect();
        let u = &strip.curve.node_params;
        let (t0, t1) = (u[u.len() - 2], u[u.len() - 1]);
        for k in 0..=50 {
            let p = strip.curve.spline.point(t0 + (t1 - t0) * k as f64 / 50.0);
            // Nearest sample, then the closest point by ternary search around it.
            let k = (0..=n)
                .min_by(|&x, &y| (dense[x] - p).norm().total_cmp(&(dense[y] - p).norm()))
                .expect("samples");
            let (mut lo, mut hi) = (at(k.saturating_sub(1)), at((k + 1).min(n)));
            let dist = |t: f64| (c.spline.point(t) - p).norm();
            for _ in 0..100 {
                let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                if dist(m1) < dist(m2) {
                    hi = m2;
                } else {
                    lo = m1;
                }
            }
            worst = worst.max(dist(0.5 * (lo + hi)));
        }
    }
    eprintln!(
        "{continued} lamellas continued, worst distance to the surrounding curve {worst:e} m"
    );
    assert!(continued >= 6, "{continued} continued lamellas");
    assert!(
        worst < 1e-3,
        "continued span {worst:e} m off the surrounding curve"
    );
}
