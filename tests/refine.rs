//! The refined roof web: shifted geodesics through the A-edge midpoints made exact.

use lamella::scenario::{load_template, web_from_template};
use lamella_core::optimize::{Edits, OptimizeOptions, optimize};
use lamella_core::refine::subdivide;
use lamella_core::residual::{ResidualKind, residuals};
use lamella_core::{Family, VertexTag, Web};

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
