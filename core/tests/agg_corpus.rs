//! AGG corpus (issue 17, section 3): exact AGG webs that are not circular cylinders, from the
//! folded developables of `lamella_core::developable`, together with cylinders, each with
//! seeded noise of 0.1 %, 1 % and 3 % of its mean edge and projected back as `lamella
//! optimize` does; and handle edits that pull a node off each surface, so that the rulings
//! curve and the web leaves the developables.
//!
//! A noisy case succeeds when the residual report (its own measure, not the optimizer's rows)
//! is at most 1e-10 of the mean edge and no vertex moved more than three times the noise
//! amplitude; its output is then also measured in the paper's own form (eqs. 9, 10, 12),
//! computed here from the vertices. An edit succeeds when it converges to 1e-10 without a fold
//! and the handle gets at least a quarter of its offset. Both ways of writing the G-net
//! conditions are run; the counts of cases and of successes are asserted, so a corpus that
//! silently shrinks fails too.

use lamella_core::cylinder::{CylinderAggOptions, cylinder_agg};
use lamella_core::developable::{DevelopableAggOptions, developable_agg};
use lamella_core::optimize::{AggRows, Edits, Handle, OptimizeOptions, optimize, pick_families};
use lamella_core::residual::{bisector_normal, residuals};
use lamella_core::{Families, Family, Role, Vec3, Web, WebType};
mod common;
use common::with_noise;

/// Residual (relative to the mean edge) a case must reach.
const TOLERANCE: f64 = 1e-10;
/// Largest allowed move, in noise amplitudes.
const MOVE_FACTOR: f64 = 3.0;
const LEVELS: [f64; 3] = [0.001, 0.01, 0.03];
const SEEDS: [u64; 3] = [1, 2, 3];
/// Share of its offset an edit's handle must get. A single handle of weight 1 against the
/// fairness of the design phase gets 31–82 % of it on this corpus, less on the larger webs
/// whatever the rows, so the share only checks that the edit was followed at all.
const MIN_SHARE: f64 = 0.25;

fn developable(
    size: (usize, usize),
    steps: ([f64; 2], [f64; 2]),
    perspective: [f64; 2],
    fold: impl Fn(f64) -> f64,
) -> Web {
    let mut o = DevelopableAggOptions::new(size.0, size.1, steps.0, steps.1, perspective, 1.0);
    let n = o.fold_count();
    o.folds_deg = (0..n).map(|k| fold(k as f64 / (n - 1) as f64)).collect();
    developable_agg(&o).expect("developable web")
}

fn cylinder(radius_m: f64, arc: f64, height: f64, n: usize) -> Web {
    cylinder_agg(&CylinderAggOptions {
        radius_m,
        arc_step_m: arc,
        height_step_m: height,
        rows: n,
        cols: n,
    })
    .expect("cylinder")
}

/// The corpus: nine folded developables (generalised cylinders, cones, an inflection, skewed
/// grids) and four circular cylinders, 100–780 vertices.
fn corpus() -> Vec<(&'static str, Web)> {
    use std::f64::consts::PI;
    let square = ([0.3, 0.3], [0.3, -0.3]);
    let skew = ([0.32, 0.18], [0.22, -0.31]);
    vec![
        ("prism", developable((14, 14), square, [0.0; 2], |_| 4.0)),
        (
            "elliptic cylinder",
            developable((14, 14), square, [0.0; 2], |t| 2.0 + 6.0 * (PI * t).sin()),
        ),
        (
            "S-shaped cylinder (inflection)",
            developable((14, 14), square, [0.0; 2], |t| 5.0 * (PI * t).cos() + 0.4),
        ),
        ("cone", developable((14, 14), square, [0.08, 0.0], |_| 5.0)),
        (
            "steep cone",
            developable((14, 14), square, [0.15, 0.05], |_| 5.0),
        ),
        (
            "cone, varying folds",
            developable((20, 16), square, [0.05, 0.03], |t| 2.0 + 4.0 * t),
        ),
        (
            "skewed grid",
            developable((14, 16), skew, [0.0; 2], |t| 3.0 + 2.0 * (9.0 * t).cos()),
        ),
        (
            "skewed cone",
            developable((16, 14), skew, [0.05, -0.04], |t| {
                3.0 + 2.0 * (6.0 * t).sin()
            }),
        ),
        (
            "large cone",
            developable((28, 28), ([0.2, 0.2], [0.2, -0.2]), [0.03, 0.0], |t| {
                1.5 + 2.0 * t
            }),
        ),
        ("cylinder r = 3 m", cylinder(3.0, 0.25, 0.3, 10)),
        ("cylinder r = 5 m", cylinder(5.0, 0.3, 0.3, 16)),
        ("cylinder r = 8 m, steep", cylinder(8.0, 0.2, 0.45, 20)),
        ("cylinder r = 12 m", cylinder(12.0, 0.35, 0.3, 24)),
    ]
}

fn options(rows: AggRows) -> OptimizeOptions {
    let mut o = OptimizeOptions::near_input();
    o.agg_rows = rows;
    o
}

/// The AGG conditions as the paper writes them, computed here from the vertices alone: equal
/// opposite angles (eq. 9) of the u/v star, and the diagonal's edges orthogonal to the
/// normal `g₁ + g₃` of the u polyline (eqs. 10, 12), relative to the mean edge. Stars whose u
/// polyline turns by less than ~1° (`|g₁ + g₃| < 0.02`) are not judged: their bisector is too
/// short to give a normal. Returns the largest value and the number of stars judged.
fn paper_residual(web: &Web) -> (f64, usize) {
    let l = web.mean_edge_length();
    let (mut worst, mut judged) = (0.0f64, 0);
    for (i, j, v) in web.vertices() {
        let nb = |f: Family, d: i64| web.neighbour(i, j, f, d);
        let (Some(a), Some(b), Some(c), Some(d)) = (
            nb(Family::U, 1),
            nb(Family::V, 1),
            nb(Family::U, -1),
            nb(Family::V, -1),
        ) else {
            continue;
        };
        let g = [a, b, c, d].map(|q| (q - v).normalize());
        worst = worst
            .max((g[0].dot(&g[1]) - g[2].dot(&g[3])).abs())
            .max((g[1].dot(&g[2]) - g[3].dot(&g[0])).abs());
        let bis = g[0] + g[2];
        let (Some(p), Some(q)) = (nb(Family::Diag, 1), nb(Family::Diag, -1)) else {
            continue;
        };
        if bis.norm() < 0.02 {
            continue;
        }
        let n = bis.normalize();
        worst = worst
            .max((n.dot(&(p - v)) / l).abs())
            .max((n.dot(&(q - v)) / l).abs());
        judged += 1;
    }
    (worst, judged)
}

/// Successes per noise level, the number of cases per level, and the stars the paper's form
/// judged on the successes.
fn noisy_runs(rows: AggRows) -> ([usize; 3], usize, usize) {
    let mut ok = [0; 3];
    let (mut cases, mut stars) = (0, 0);
    for (name, web) in corpus() {
        let exact = residuals(&web, &web.families()).expect("report");
        assert!(exact.max_residual() <= 1e-12, "{name} is exact");
        for (k, &level) in LEVELS.iter().enumerate() {
            for &seed in &SEEDS {
                if k == 0 {
                    cases += 1;
                }
                let noisy = with_noise(&web, level, seed);
                let amp = level * web.mean_edge_length();
                let what = format!("{name}, {} % noise, seed {seed}", 100.0 * level);
                match optimize(&noisy, &Edits::default(), &options(rows)) {
                    Ok((out, rep)) => {
                        let res = residuals(&out, &out.families()).expect("report");
                        let (paper, judged) = paper_residual(&out);
                        let good = res.max_residual() <= TOLERANCE
                            && rep.max_move_m <= MOVE_FACTOR * amp
                            && res.max_turning_deg() < 120.0;
                        if good {
                            ok[k] += 1;
                            // The paper's own form agrees: at most the report's bound over
                            // the shortest bisector judged.
                            assert!(paper <= TOLERANCE / 0.02, "{what}: eq. 9/12 {paper:e}");
                            stars += judged;
                        } else {
                            eprintln!(
                                "{rows:?} {what}: {} iterations, {:.1e}, moved {:.2} x noise",
                                rep.iterations,
                                res.max_residual(),
                                rep.max_move_m / amp
                            );
                        }
                    }
                    Err(e) => eprintln!("{rows:?} {what}: {e}"),
                }
            }
        }
    }
    (ok, cases, stars)
}

/// Pulls the middle node along the surface normal by `offset` mean edges.
fn edit_run(web: &Web, offset: f64, rows: AggRows) -> Result<(f64, f64), String> {
    let (i, j) = (web.rows() / 2, web.cols() / 2);
    let p = web.position(i, j).expect("middle node");
    let e = [
        (Family::U, 1),
        (Family::V, 1),
        (Family::U, -1),
        (Family::V, -1),
    ]
    .map(|(f, d)| web.neighbour(i, j, f, d).expect("full star") - p);
    let n = bisector_normal(&e);
    let edits = Edits {
        handles: vec![Handle {
            node: (i, j),
            target_m: p + n * (offset * web.mean_edge_length()),
            weight: 1.0,
        }],
        ..Edits::default()
    };
    let (out, _) = optimize(web, &edits, &options(rows)).map_err(|e| e.to_string())?;
    let res = residuals(&out, &out.families()).map_err(|e| e.to_string())?;
    if res.max_turning_deg() >= 120.0 {
        return Err("folded".into());
    }
    let reached = (out.position(i, j).expect("node") - p).dot(&n) / web.mean_edge_length();
    Ok((res.max_residual(), reached / offset))
}

fn edit_runs(rows: AggRows) -> (usize, usize) {
    let (mut ok, mut cases) = (0, 0);
    for (name, web) in corpus() {
        for offset in [0.3, -1.0] {
            cases += 1;
            match edit_run(&web, offset, rows) {
                Ok((res, share)) if res <= TOLERANCE && share >= MIN_SHARE => ok += 1,
                Ok((res, share)) => eprintln!(
                    "{rows:?} {name}, pull {offset}: residual {res:.1e}, handle got {:.0} %",
                    100.0 * share
                ),
                Err(e) => eprintln!("{rows:?} {name}, pull {offset}: {e}"),
            }
        }
    }
    (ok, cases)
}

#[test]
fn folded_developables_are_exact_agg_webs() {
    let webs = corpus();
    assert_eq!(webs.len(), 13);
    for (name, web) in &webs {
        let r = residuals(web, &web.families()).expect("report");
        assert!(r.max_residual() <= 1e-12, "{name}: {:e}", r.max_residual());
        assert!(r.residuals.iter().all(|k| k.stat.count > 50), "{name}");
    }
}

#[test]
fn noisy_agg_corpus_converges_near_the_input() {
    let (bn, cases, stars) = noisy_runs(AggRows::BisectorNormal);
    let (ea, _, _) = noisy_runs(AggRows::EqualAngle);
    eprintln!("{cases} webs per level; bisector normal {bn:?}, equal angles {ea:?}");
    assert_eq!(cases, 39);
    assert_eq!(bn[0], cases, "0.1 % noise");
    assert_eq!(bn[1], cases, "1 % noise");
    assert!(bn[2] >= cases - 2, "3 % noise: {}", bn[2]);
    // Of the 117 outputs, all but the flat 8 m cylinder's have stars the paper's form judges.
    assert!(stars > 10_000, "{stars} stars judged in the paper's form");
}

#[test]
fn edited_agg_corpus_converges() {
    let (bn, cases) = edit_runs(AggRows::BisectorNormal);
    let (ea, _) = edit_runs(AggRows::EqualAngle);
    eprintln!("{cases} edits; bisector normal {bn}, equal angles {ea}");
    assert_eq!(cases, 26);
    assert!(bn >= cases - 2, "{bn} of {cases}");
}

/// A web of the corpus with a smooth bump of `amp` mean edges along z, projected to an exact
/// G-net (u and v geodesic): its diagonals are then no longer asymptotic.
fn bumped_g_net(web: &Web, amp: f64) -> Result<Web, String> {
    let (ci, cj) = (web.rows() as f64 / 2.0, web.cols() as f64 / 2.0);
    let l = web.mean_edge_length();
    let moved: Vec<Vec3> = web
        .vertices()
        .map(|(i, j, p)| {
            let r2 =
                ((i as f64 - ci).powi(2) + (j as f64 - cj).powi(2)) / (0.1 * (ci * ci + cj * cj));
            p + Vec3::new(0.0, 0.0, amp * l * (-r2).exp())
        })
        .collect();
    let g = Families::from_pairs(&[(Family::U, Role::G), (Family::V, Role::G)]);
    let bumped = web
        .with_vertex_positions(&moved)
        .map_err(|e| e.to_string())?
        .with_families(g);
    let (gnet, _) = optimize(&bumped, &Edits::default(), &OptimizeOptions::near_input())
        .map_err(|e| e.to_string())?;
    let res = residuals(&gnet, &gnet.families()).map_err(|e| e.to_string())?;
    if res.max_residual() > TOLERANCE {
        return Err(format!(
            "G-net projection reached {:.1e}",
            res.max_residual()
        ));
    }
    Ok(gnet)
}

/// The paper's "less safe" start (§3.3): a G-net whose diagonals are to become asymptotic.
/// `optimize --type AGG` picks the families and projects; a success converges to 1e-10
/// without a fold, no vertex moving more than one mean edge from the G-net.
#[test]
fn bumped_g_nets_optimize_to_agg() {
    let (mut ok, mut cases, mut far_before, mut kept) = (0, 0, 0, 0);
    for (name, web) in corpus() {
        for amp in [0.3, 1.0] {
            cases += 1;
            let gnet = bumped_g_net(&web, amp).unwrap_or_else(|e| panic!("{name}: {e}"));
            let before = residuals(&gnet, &web.families())
                .expect("report")
                .max_residual();
            if before > 1e-3 {
                far_before += 1;
            }
            let opts = OptimizeOptions::near_input();
            let outcome = pick_families(&gnet, WebType::Agg, &opts)
                .map_err(|e| e.to_string())
                .and_then(|c| {
                    let w = gnet.clone().with_families(c.families);
                    let (out, rep) =
                        optimize(&w, &Edits::default(), &opts).map_err(|e| e.to_string())?;
                    let res = residuals(&out, &out.families()).map_err(|e| e.to_string())?;
                    Ok((c.families.describe(), res, rep.max_move_m / rep.mean_edge_m))
                });
            if let Ok((f, _, _)) = &outcome {
                if f.contains("u=G v=G") {
                    kept += 1;
                }
            }
            match outcome {
                Ok((_, res, moved))
                    if res.max_residual() <= TOLERANCE
                        && moved <= 1.0
                        && res.max_turning_deg() < 120.0 =>
                {
                    ok += 1
                }
                Ok((f, res, moved)) => eprintln!(
                    "{name}, bump {amp}: {f} reached {:.1e}, moved {moved:.2} mean edges",
                    res.max_residual()
                ),
                Err(e) => eprintln!("{name}, bump {amp}: {e}"),
            }
        }
    }
    eprintln!("{ok} of {cases} bumped G-nets became AGG webs; {kept} kept u = G, v = G");
    assert_eq!(cases, 26);
    // The bumps did take the webs away from AGG (residual as AGG of the original families).
    assert_eq!(far_before, cases);
    assert!(ok >= 12, "{ok} of {cases}");
}
