//! `lamella optimize` and the optimized facade scenario.

mod common;
use common::*;

use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::residual::residuals;
use lamella_core::revolution::fit_revolution;
use lamella_core::{Families, Family, Role, Vec3};
use lamella_fabrication::scenario::{load_template, web_from_template};

fn points(web: &lamella_core::Web) -> Vec<Vec3> {
    web.vertices().map(|(_, _, p)| p).collect()
}

#[test]
fn facade_web_is_exact_on_its_planes_and_no_longer_rotational() {
    let t = load_template("steel-glass-facade").expect("template");
    let made = web_from_template(&t).expect("web");
    let (edits, rep) = made
        .optimized
        .as_ref()
        .expect("the facade template has an edit");
    let web = &made.web;
    let r = residuals(web, &web.families()).expect("report");
    assert!(r.max_residual() <= 1e-10, "residual {:e}", r.max_residual());
    assert!(r.max_turning_deg() < 120.0);
    assert_eq!(edits.planes.len(), 4, "two slabs and two side walls");
    for pl in &edits.planes {
        assert!(
            pl.nodes.len() >= 3,
            "{}: {} nodes",
            pl.label,
            pl.nodes.len()
        );
        for &(i, j) in &pl.nodes {
            let p = web.position(i, j).expect("node");
            let d = pl.normal.dot(&(p - pl.point_m));
            assert!(
                d.abs() <= 1e-9,
                "{} node ({i},{j}) off by {d:e} m",
                pl.label
            );
        }
    }
    // The measure itself: the rotational start is rotational, the result is not.
    let before = fit_revolution(&points(&initial_facade_web()));
    assert!(
        before.max_deviation_m < 1e-3,
        "start deviates {}",
        before.max_deviation_m
    );
    let after = fit_revolution(&points(web));
    eprintln!(
        "facade: {} iterations, max move {:.3} m, deviation from revolution {:.3} m (rms {:.3})",
        rep.iterations, rep.max_move_m, after.max_deviation_m, after.rms_deviation_m
    );
    assert!(
        after.max_deviation_m >= 0.1,
        "deviation {}",
        after.max_deviation_m
    );
}

/// The facade's rotational start, generated without its edit.
fn initial_facade_web() -> lamella_core::Web {
    let mut t = load_template("steel-glass-facade").expect("template");
    t.web.rotational_mut().expect("a rotational web").edit = None;
    web_from_template(&t).expect("web").web
}

#[test]
fn optimize_cli_reports_the_contract_fields() {
    let dir = tempfile::tempdir().expect("temp");
    let start = dir.path().join("start.json");
    std::fs::write(
        &start,
        lamella_core::webjson::to_json(&noisy(&initial_facade_web())),
    )
    .expect("write");
    let out = dir.path().join("out/web.json");
    let o = lamella(&[
        "optimize",
        start.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
        "--json",
        "--max-residual",
        "1e-10",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    for key in [
        "iterations",
        "residual_initial",
        "residual_final",
        "seconds_per_iteration",
        "variables",
        "nonzeros",
        "max_turning_angle_deg",
    ] {
        assert!(j[key].is_number(), "{key} missing in {j}");
    }
    assert!(j["residual_final"].as_f64().expect("f64") <= 1e-10);
    assert!(j["residual_initial"].as_f64().expect("f64") > 1e-4);
    let check = lamella(&[
        "check",
        out.to_str().expect("utf-8"),
        "--max-residual",
        "1e-10",
    ]);
    assert_eq!(code(&check), 0, "{}", stderr(&check));
    // Text mode prints one line per iteration.
    let o = lamella(&[
        "optimize",
        start.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code(&o), 0);
    let iterations = j["iterations"].as_u64().expect("count") as usize;
    let text = stdout(&o);
    let rows = text
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<usize>().is_ok())
                && !l.contains("variables")
        })
        .count();
    assert_eq!(rows, iterations, "{text}");
    assert!(text.contains("moved max"), "the moves are reported: {text}");
}

fn noisy(web: &lamella_core::Web) -> lamella_core::Web {
    let amp = 0.01 * web.mean_edge_length();
    let moved: Vec<Vec3> = web
        .vertices()
        .map(|(i, j, p)| {
            let s = ((i * 31 + j * 17) % 13) as f64 / 13.0 - 0.5;
            p + Vec3::new(s, -0.7 * s, 0.4 * s) * amp
        })
        .collect();
    web.with_vertex_positions(&moved).expect("moved")
}

#[test]
fn bad_edits_are_refused() {
    let dir = tempfile::tempdir().expect("temp");
    let start = dir.path().join("start.json");
    std::fs::write(
        &start,
        lamella_core::webjson::to_json(&initial_facade_web()),
    )
    .expect("write");
    for (text, fragment) in [
        (
            "[[handle]]\nnode = \"N999-999\"\noffset_m = [0, 0, 1]\n",
            "no node N999-999",
        ),
        (
            "[[handle]]\nnode = \"X1\"\noffset_m = [0, 0, 1]\n",
            "not a node ID",
        ),
        ("[[handle]]\nnear_m = [0, 0, 0]\n", "target_m"),
        (
            "[[plane]]\nnormal = [0, 0, 0]\nselect = \"outermost\"\n",
            "non-zero normal",
        ),
        ("[[lever]]\n", "lever"),
    ] {
        let edit = dir.path().join("edit.toml");
        std::fs::write(&edit, text).expect("write");
        let out = dir.path().join("o/web.json");
        assert_refused(
            &[
                "optimize",
                start.to_str().expect("utf-8"),
                "--edit",
                edit.to_str().expect("utf-8"),
                "-o",
                out.to_str().expect("utf-8"),
            ],
            dir.path(),
            fragment,
        );
    }
}

#[test]
fn an_agag_attempt_reports_its_residual_honestly() {
    let t = load_template("bamboo-roof").expect("template");
    let web = web_from_template(&t).expect("web").web;
    let agag = Families::from_pairs(&[
        (Family::U, Role::A),
        (Family::V, Role::A),
        (Family::Diag, Role::G),
        (Family::Anti, Role::G),
    ]);
    let web = web.with_families(agag);
    match optimize(&web, &Edits::default(), &OptimizeOptions::default()) {
        Ok((out, rep)) => {
            let (stars, measured) = common::agag_defects(&out);
            eprintln!(
                "AGAG attempt: reported {:e}, measured {measured:e} at {stars} stars after {} \
                 iterations",
                rep.residual_final, rep.iterations
            );
            assert!(stars > 20, "{stars} stars measured");
            // The report uses best-fit normals, the measurement here the star's diagonal
            // cross product: the two agree in order of magnitude, and a report of a converged
            // web cannot hide a star that is not planar.
            assert!(
                measured <= 10.0 * rep.residual_final + 1e-12,
                "reported {:e}, measured {measured:e}",
                rep.residual_final
            );
        }
        Err(e) => assert!(e.to_string().contains("fold"), "unexpected failure: {e}"),
    }
}
