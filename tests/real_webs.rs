//! The four published webs in `../shared/webs`: grid recovery, family detection and residuals.

mod common;
use common::*;

use lamella_core::detect::{DETECT_RMS_TOL, assignments};
use lamella_core::load::{TypeRequest, load_web};
use lamella_core::residual::{ResidualKind, residuals};
use lamella_core::{Closure, Family, Role, Vec3, WebType};

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn propagation_aag_is_an_aag_web_with_geodesic_rows() {
    let dir = webs_dir();
    let loaded =
        load_web(&dir.join("propagation-aag-42x36.obj"), TypeRequest::Auto).expect("imports");
    let web = &loaded.web;
    assert_eq!((web.rows(), web.cols()), (42, 36));
    assert_eq!(web.vertex_count(), 1512);
    assert_eq!(web.closure(), Closure::None);
    assert_eq!(web.web_type(), Some(WebType::Aag));
    let f = web.families();
    // Rows (j varies) are geodesic; columns and one diagonal are asymptotic.
    assert_eq!(f.get(Family::V), Some(Role::G));
    assert_eq!(f.get(Family::U), Some(Role::A));
    assert_eq!(f.with_role(Role::A).len(), 2);
    assert!(f.get(Family::Diag) == Some(Role::A) || f.get(Family::Anti) == Some(Role::A));
    let r = residuals(web, &f).expect("report");
    let star = r.kind(ResidualKind::PlanarStar).expect("planar star");
    let geo = r.kind(ResidualKind::Geodesic).expect("geodesic");
    // The accuracy the file was printed to (6 digits): ~1e-4…1e-3 of the mean edge.
    for (name, s) in [("planar star", star), ("geodesic", geo)] {
        assert!(s.max < 2e-3 && s.max > 1e-6, "{name} max {:e}", s.max);
        assert!(s.rms < 5e-4, "{name} rms {:e}", s.rms);
    }
    assert!(r.max_turning_deg() < 120.0);
    // Every other assignment of three or four families is off by two orders of magnitude.
    for t in [WebType::Aag, WebType::Agg, WebType::Agag, WebType::Ggg] {
        for other in assignments(t) {
            if other == f {
                continue;
            }
            let rep = residuals(web, &other).expect("report");
            assert!(
                rep.max_rms() > DETECT_RMS_TOL,
                "{} fits too: rms {:e}",
                other.describe(),
                rep.max_rms()
            );
        }
    }
}

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn propagation_ggg_is_detected_and_refused_for_fabrication() {
    let dir = webs_dir();
    let path = dir.join("propagation-ggg-42x36.obj");
    let loaded = load_web(&path, TypeRequest::Auto).expect("imports");
    assert_eq!(loaded.web.web_type(), Some(WebType::Ggg));
    assert_eq!(loaded.web.families().with_role(Role::G).len(), 3);
    let d = loaded.detection.expect("detected");
    assert!(d.confident && d.score < 1e-3, "score {:e}", d.score);
    let o = lamella(&["check", path.to_str().expect("utf-8"), "--json"]);
    assert_eq!(code(&o), 1, "a GGG web fails the fabrication check");
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json report");
    assert_eq!(json["web_type"], "GGG");
    assert_eq!(json["fabricable"], false);
    assert!(
        stderr(&o).contains("GGG web refused for fabrication"),
        "{}",
        stderr(&o)
    );
}

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn dos_anet_is_an_a_net() {
    let dir = webs_dir();
    let loaded = load_web(&dir.join("dos-anet-21x21.obj"), TypeRequest::Auto).expect("imports");
    let web = &loaded.web;
    assert_eq!((web.rows(), web.cols(), web.vertex_count()), (21, 21, 441));
    assert_eq!(web.web_type(), Some(WebType::ANet));
    assert_eq!(
        web.families().with_role(Role::A),
        vec![Family::U, Family::V]
    );
    let r = residuals(web, &web.families()).expect("report");
    let s = r.kind(ResidualKind::PlanarStar).expect("planar star");
    assert!(s.max < 1e-6, "planar star {:e}", s.max);
}

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn dos_gnet_is_a_g_net_closed_in_one_direction() {
    let dir = webs_dir();
    let loaded =
        load_web(&dir.join("dos-gnet-21x80-cylinder.obj"), TypeRequest::Auto).expect("imports");
    let web = &loaded.web;
    assert_eq!(web.vertex_count(), 1680);
    assert_ne!(web.closure(), Closure::None);
    let (closed, open) = match web.closure() {
        Closure::I => (web.rows(), web.cols()),
        _ => (web.cols(), web.rows()),
    };
    assert_eq!((closed, open), (80, 21));
    assert_eq!(web.web_type(), Some(WebType::GNet));
    assert_eq!(
        web.families().with_role(Role::G),
        vec![Family::U, Family::V]
    );
    let r = residuals(web, &web.families()).expect("report");
    let s = r.kind(ResidualKind::EqualAngles).expect("equal angles");
    assert!(s.max < 1e-5, "equal angles {:e}", s.max);
    // The closure makes every u-line a ring of 80 vertices.
    let rings = web.polylines(Family::U);
    assert!(rings.iter().all(|l| l.len() == 80), "rings of 80");
}

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn import_writes_a_web_json_that_checks_the_same() {
    let dir = webs_dir();
    let src = dir.join("propagation-aag-42x36.obj");
    let tmp = tempfile::tempdir().expect("temp");
    let out = tmp.path().join("aag.json");
    let o = lamella(&[
        "import",
        src.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let a = lamella(&["check", src.to_str().expect("utf-8"), "--json"]);
    let b = lamella(&["check", out.to_str().expect("utf-8"), "--json"]);
    assert_eq!(code(&a), 0, "{}", stderr(&a));
    assert_eq!(code(&b), 0, "{}", stderr(&b));
    let ja: serde_json::Value = serde_json::from_str(&stdout(&a)).expect("json");
    let jb: serde_json::Value = serde_json::from_str(&stdout(&b)).expect("json");
    for key in [
        "vertices",
        "grid",
        "web_type",
        "families",
        "residuals",
        "mean_edge_m",
    ] {
        assert_eq!(ja[key], jb[key], "{key} differs after the round trip");
    }
}

#[test]
#[ignore = "needs the real webs of ../shared/webs (LAMELLA_WEBS_DIR)"]
fn propagation_aag_polishes_to_1e_10() {
    use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
    let dir = webs_dir();
    let loaded =
        load_web(&dir.join("propagation-aag-42x36.obj"), TypeRequest::Auto).expect("imports");
    let web = &loaded.web;
    let (out, rep) =
        optimize(web, &Edits::default(), &OptimizeOptions::default()).expect("polishes");
    let after = residuals(&out, &out.families()).expect("report");
    assert!(
        after.max_residual() <= 1e-10,
        "residual {:e}",
        after.max_residual()
    );
    assert!(rep.iterations <= 20, "{} iterations", rep.iterations);
    assert!(after.max_turning_deg() < 120.0);
    // Movement against the bounding-box diagonal. Two rings inside the boundary the polish
    // stays below 1e-3 of the diagonal; the outer rings of the published file are less exact
    // (a corner u-line turns 72 degrees) and move up to ~2e-3 (see the optimizer issue).
    let (mut lo, mut hi) = (Vec3::repeat(f64::MAX), Vec3::repeat(f64::MIN));
    for (_, _, p) in web.vertices() {
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    let diag = (hi - lo).norm();
    let (mut inner, mut all) = (0.0f64, 0.0f64);
    for (i, j, p) in web.vertices() {
        let d = (out.position(i, j).expect("kept") - p).norm();
        all = all.max(d);
        if i >= 2 && j >= 2 && i + 2 < web.rows() && j + 2 < web.cols() {
            inner = inner.max(d);
        }
    }
    eprintln!(
        "moves: inner {:.2e}, all {:.2e} of the diagonal",
        inner / diag,
        all / diag
    );
    assert!(
        inner <= 1e-3 * diag,
        "inner move {:.2e} of the diagonal",
        inner / diag
    );
    assert!(
        all <= 2.5e-3 * diag,
        "boundary move {:.2e} of the diagonal",
        all / diag
    );
}
