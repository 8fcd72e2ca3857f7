//! The refined roof web: shifted geodesics through the A-edge midpoints made exact.

use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::refine::subdivide;
use lamella_core::residual::{ResidualKind, residuals};
use lamella_core::{Family, VertexTag, Web};
use lamella_fabrication::scenario::{load_template, web_from_template};

fn roof() -> Web {
    web_from_template(&load_template("bamboo-roof").expect("template"))
        .expect("web")
        .web
}

#[test]
fn refined_roof_has_exact_shifted_geodesics() {
    let web = roof();
    let refined = subdivide(&web, true).expect("refined");
    let (out, rep) =
        optimize(&refined, &Edits::default(), &OptimizeOptions::default()).expect("optimizes");
    eprintln!(
        "refined roof: {} vertices, {} iterations, {:.2e} -> {:.2e}, largest move {:.4} m",
        out.vertex_count(),
        rep.iterations,
        rep.residual_initial,
        rep.residual_final,
        rep.max_move_m
    );
    let r = residuals(&out, &out.families()).expect("report");
    let star = r.kind(ResidualKind::PlanarStar).expect("stars");
    let geo = r.kind(ResidualKind::Geodesic).expect("geodesics");
    assert!(star.max <= 1e-10, "original A polylines: {:e}", star.max);
    assert!(geo.max <= 1e-10, "shifted geodesics: {:e}", geo.max);
    assert!(r.max_turning_deg() < 120.0);
    // Every original node and every A-edge midpoint is recorded, and the G constraint sits on
    // the midpoints only.
    let mut nodes = 0;
    let mut mids = 0;
    for (i, j, _) in out.vertices() {
        match out.tag(i, j) {
            Some(VertexTag::Node { .. }) => nodes += 1,
            Some(VertexTag::MidU { .. } | VertexTag::MidV { .. }) => {
                mids += 1;
                assert!(out.geodesic_required(i, j));
            }
            Some(VertexTag::Face { .. }) => assert!(!out.star_required(i, j)),
            None => panic!("untagged vertex ({i},{j})"),
        }
    }
    let a_edges: usize = [Family::U, Family::V]
        .iter()
        .map(|&f| {
            web.polylines(f)
                .iter()
                .map(|l| l.len().saturating_sub(1))
                .sum::<usize>()
        })
        .sum();
    assert_eq!(nodes, web.vertex_count());
    assert_eq!(mids, a_edges);
    assert_eq!(
        geo.count,
        out.vertices()
            .filter(|&(i, j, _)| {
                out.geodesic_required(i, j)
                    && out.neighbour(i, j, Family::Anti, 1).is_some()
                    && out.neighbour(i, j, Family::Anti, -1).is_some()
                    && out.star_required(i, j)
                    && [Family::U, Family::V].iter().all(|&f| {
                        out.neighbour(i, j, f, 1).is_some() && out.neighbour(i, j, f, -1).is_some()
                    })
            })
            .count()
    );
    // The web.json round trip keeps the tags.
    let text = lamella_core::webjson::to_json(&out);
    let back = lamella_core::webjson::from_json(&text).expect("reads back");
    assert!(
        lamella_core::webjson::to_json(&back) == text,
        "web.json does not round-trip"
    );
    assert_eq!(back.refinement(), out.refinement());
    for (i, j, p) in out.vertices() {
        assert_eq!(back.position(i, j), Some(p));
        assert_eq!(back.tag(i, j), out.tag(i, j));
    }
}

#[test]
fn refine_command_writes_a_web_that_checks_exact() {
    let dir = tempfile::tempdir().expect("temp");
    let out = dir.path().join("refined.json");
    let bin = env!("CARGO_BIN_EXE_lamella");
    let o = std::process::Command::new(bin)
        .args(["refine", "bamboo-roof", "-o", out.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = std::process::Command::new(bin)
        .args([
            "check",
            out.to_str().expect("utf-8"),
            "--json",
            "--max-residual",
            "1e-10",
        ])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(j["refinement"]["shifted_geodesics"], true);
    assert_eq!(j["web_type"], "AAG");
}

/// The web the roof's strips come from: refined, made exact again (shifted geodesics), with the
/// base nodes kept on the base plane, where the edge lamella and the column are.
#[test]
fn the_refined_roof_web_is_exact_and_keeps_its_base_on_the_plane() {
    let t = lamella_fabrication::scenario::load_template("bamboo-roof").expect("template");
    let web = lamella_fabrication::pipeline::strip_web(&t)
        .expect("web")
        .web;
    let r = lamella_core::residual::residuals(&web, &web.families()).expect("report");
    assert!(r.max_residual() <= 1e-10, "residual {:e}", r.max_residual());
    let before = lamella_fabrication::scenario::web_from_template(&t)
        .expect("web")
        .web;
    let mut on_base = 0;
    for (i, j, p) in before.vertices() {
        if p.z.abs() < 1e-9 {
            // The refined grid doubles the indices of the original vertices.
            let q = web.position(2 * i, 2 * j).expect("kept");
            assert!(
                q.z.abs() < 1e-9,
                "base vertex ({i}, {j}) left the plane: z = {}",
                q.z
            );
            on_base += 1;
        }
    }
    assert!(on_base >= 5, "{on_base} base vertices");
}
