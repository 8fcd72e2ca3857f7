//! Guided projection (paper §3.3): a regularised Gauss–Newton method that moves a web onto the
//! constraint manifold of its type while soft terms (fairness, design edits) steer it.
//!
//! Each iteration linearises every row around the current variables `X_c` and solves
//! `(Σ w gᵀg + ε I) δ = −Σ w c g` — the normal equations of
//! `Σ C² + ω₁ Σ K² + Σ w_e E² + ε |X − X_c|²`. The pattern of that matrix never changes, so the
//! symbolic Cholesky analysis is done once. Positions are scaled by the mean edge length, so
//! weights and tolerances are relative to it.

mod boundary;
mod edits;
mod guard;
mod normal;
mod options;
mod pick;
mod problem;
mod rows;
mod step;

use std::time::Instant;

use crate::error::WebError;
use crate::residual::residuals;
use crate::web::Web;

use normal::NormalSystem;
use problem::Problem;
use rows::Class;
use step::{Damping, MU_MAX, PhaseWeights, RHO_REJECT, merit, predicted_decrease, pull_energy};

/// Rejected steps in one iteration after which the gain-ratio control gives up.
const MAX_REJECTED: usize = 10;
/// Constraint max (relative) at which a web whose steps no longer gain counts as done.
const STALLED_DONE: f64 = 1e-9;
/// Iterations without a new best after which the polishing of an overdetermined web stops,
/// once its best is at most [`FLOOR_DONE`] (relative).
const FLOOR_ITERATIONS: usize = 8;
const FLOOR_DONE: f64 = 1e-10;
/// Smallest damping of a polishing step on an overdetermined web: below it the factorization
/// of a normal matrix with rigid-motion null directions is left to round-off.
const MIN_POLISH_DAMPING: f64 = 1e-24;

/// Why a step was not taken.
enum Rejected {
    Fold(String),
    NoDecrease(f64),
}

pub use boundary::{MIN_PLANE_NODES, ON_PLANE_REL, boundary_planes, bounding_box_diagonal};
pub use edits::{CurveGlide, Edits, Handle, KeepLength, NodeAngle, PlaneGlide, SurfaceProximity};
pub use options::{AggRows, IterationInfo, OptimizeOptions, OptimizeReport};
pub use pick::{
    Candidate, FamilyChoice, TRIAL_AWAY_EDGES, TRIAL_CANDIDATES, TRIAL_CONVERGED, TRIAL_ITERATIONS,
    Trial, pick_families,
};

/// Most vertices [`optimize`] takes (a refined web counts all its vertices): a 20,534-vertex
/// web takes 3.2 s per iteration on two cores.
pub const MAX_OPTIMIZE_VERTICES: usize = 20_000;

/// Runs guided projection on `web` (its families must be set) with optional design edits.
pub fn optimize(
    web: &Web,
    edits: &Edits,
    opts: &OptimizeOptions,
) -> Result<(Web, OptimizeReport), WebError> {
    if web.vertex_count() > MAX_OPTIMIZE_VERTICES {
        return Err(WebError::TooLarge {
            what: "the web to optimize".into(),
            count: web.vertex_count(),
            limit: MAX_OPTIMIZE_VERTICES,
            unit: "vertices",
            why: "about 3 s per iteration at the limit on two cores, up to 50 iterations".into(),
        });
    }
    let families = web.families();
    let initial = residuals(web, &families)?;
    let start = Instant::now();
    let kept = if opts.keep_boundary_planes {
        boundary_planes(web)
    } else {
        Vec::new()
    };
    let mut problem = if kept.is_empty() {
        Problem::build(web, edits, opts.agg_rows)?
    } else {
        let mut with_planes = edits.clone();
        with_planes.planes.extend(kept.iter().cloned());
        Problem::build(web, &with_planes, opts.agg_rows)?
    };
    let vv = problem.vertex_vars;
    let near = opts.stay_near_input;
    // The vertices the regularisation pulls towards when staying near the input.
    let mut anchor: Vec<f64> = if near {
        problem.fair_displacement();
        problem.x[..vv].to_vec()
    } else {
        Vec::new()
    };
    let row_vars: Vec<&[u32]> = problem.rows.iter().map(|r| r.vars.as_slice()).collect();
    let mut system = NormalSystem::new(problem.x.len(), &row_vars)?;
    let n = problem.x.len();

    let mut rhs = vec![0.0; n];
    let mut diag = vec![0.0; n];
    let mut grad = vec![0.0; problem.rows.iter().map(|r| r.vars.len()).max().unwrap_or(0)];
    let mut history = Vec::new();
    let has_edits = !edits.is_empty();
    let mut phase_it = 0usize;
    // 0 = design, 1 = settle (edits off), 2 = polish (all soft terms off).
    let mut phase = 0u8;
    let mut last = problem.constraint_max();
    if !has_edits && last <= opts.polish_only_below {
        phase = 2;
    }
    let mut prev = f64::INFINITY;
    let mut factorizations = 0usize;
    let mut refactor_at: Option<usize> = None;
    // The ε of the last factorization, which a chord step's pull towards the anchor must use.
    let mut factored_eps = opts.epsilon;
    // Whether the pull towards the anchor has been let go for the last polishing steps.
    let mut released = false;
    // The best anchored polishing iterate: (constraint max, variables).
    let mut best = (f64::INFINITY, Vec::new());
    // The gain-ratio control takes over at the first rejected step: until then the ε schedule
    // runs as before, which keeps every web it handled without a fold where it was (the
    // published propagation web's noisy and clean copies land 0.73 noise apart with it,
    // 3.2 with the gain ratio from the start).
    let tr_allowed = opts.trust_region;
    let mut tr = false;
    // Webs without A stars (AGG, G-nets) are overdetermined, and near their exact webs the
    // normal matrix is nearly singular along a valley of almost exact ones: with the damping
    // at a fixed 1e-12 the residual crept at ~0.1 % per iteration near 1e-11. Polishing
    // damps them with the squared residual instead (the Levenberg–Marquardt parameter of
    // Yamashita and Fukushima, which keeps Gauss–Newton's rate at such points), never more
    // than the fixed floor.
    let overdetermined = families.with_role(crate::web::Role::A).len() < 2;
    let polish_floor = |last: f64| {
        if overdetermined {
            opts.polish_epsilon
                .min((last * last).max(MIN_POLISH_DAMPING))
        } else {
            opts.polish_epsilon
        }
    };
    // The best free polishing iterate of an overdetermined web: (constraint max, variables,
    // iteration). Near its least-squares floor the residual swings (2e-12, 1e-11, ... and
    // 1e-9 at the last iteration of a bumped prism), so the best one is returned.
    let mut polished = (f64::INFINITY, Vec::new(), 0usize);
    let mut damping = Damping { mu: opts.epsilon };
    let mut rhs0 = vec![0.0; n];
    let metric = problem.metric();
    let mut stop = false;
    for it in 0..opts.max_iterations {
        let t0 = Instant::now();
        let ramp_done = !has_edits || it >= opts.handle_ramp_iterations;
        let stalled = last > 0.9 * prev;
        if phase == 0
            && ramp_done
            && (last <= opts.switch_residual || stalled || phase_it >= opts.design_iterations)
        {
            phase = if has_edits { 1 } else { 2 };
            phase_it = 0;
            if near && has_edits {
                // The edits have done their part: from here on, the exact web nearest the
                // edited one.
                anchor.copy_from_slice(&problem.x[..vv]);
                problem.fair_displacement();
            }
        } else if phase == 1 && phase_it >= opts.settle_iterations {
            phase = 2;
            phase_it = 0;
        }
        // The gain-ratio path stops a little below the tolerance: the residual report
        // measures the same conditions in its own form and came out at 1.0–1.7e-12 on four
        // steep funnels that stopped at 1e-12 here.
        let stop_at = if tr {
            0.25 * opts.tolerance
        } else {
            opts.tolerance
        };
        if phase == 2 && last <= stop_at && phase_it > 0 {
            break;
        }
        // Near the manifold the pull is released: each anchored step slides the web along the
        // manifold towards the anchor and so re-creates second-order violations (the residual
        // then falls only ~1.3x per iteration and stalls near 3e-11 on the 6-digit propagation
        // web), while free Gauss–Newton steps from there move O(residual) only.
        // Far from the constraints the full pull back along them can be too nonlinear: once
        // anchored polishing has climbed tenfold above its best residual (the 21 x 21 A-net as
        // AAG went from 2e-5 to 7e-3 and stayed there), the best iterate is polished free. A
        // smaller rise is left alone: the 6-digit propagation web rises 1.6x, then converges.
        if near && !released && phase == 2 {
            if last < best.0 {
                best = (last, problem.x.clone());
            } else if last > 10.0 * best.0 {
                problem.x.clone_from(&best.1);
                last = best.0;
                released = true;
            }
        }
        if phase == 2 && (last <= opts.near_release || (last < 1e-6 && last > 0.5 * prev)) {
            released = true;
        }
        let pull = if near && !released {
            anchor.as_slice()
        } else {
            &[]
        };
        let (fair, edit_on, close) = match phase {
            0 if has_edits => (opts.fairness_with_edits, true, opts.closeness),
            0 => (opts.fairness, false, 0.0),
            1 => (opts.fairness, false, 0.0),
            _ => (0.0, false, 0.0),
        };
        let ramp = ((it + 1) as f64 / opts.handle_ramp_iterations.max(1) as f64).min(1.0);
        problem.set_handle_ramp(ramp);
        problem.update_targets();
        let mut eps = if phase == 2 {
            (opts.epsilon * 0.1f64.powi(phase_it as i32 + 1)).max(polish_floor(last))
        } else {
            opts.epsilon
        };
        let weights = PhaseWeights {
            fair,
            edits: edit_on,
            prox: if phase < 2 { opts.proximity } else { 0.0 },
        };
        // With the gain ratio, ε of the schedule only weighs the pull towards the anchor and
        // the damping μ is its own; μ never falls below ε's design value while designing.
        let floor = if phase == 2 {
            polish_floor(last)
        } else {
            opts.epsilon
        };
        damping.mu = damping.mu.max(floor);
        let mut rejected = 0usize;
        // While polishing converges fast, every other step reuses the last factorization
        // (a chord step): only the right-hand side is assembled and one solve is done.
        let mut reuse = opts.reuse_factorization
            && phase == 2
            && refactor_at.is_some_and(|k| it == k + 1)
            && last < 0.5 * prev;
        loop {
            if reuse {
                rhs.fill(0.0);
                for row in problem.rows.iter().filter(|r| r.class == Class::Hard) {
                    let g = &mut grad[..row.vars.len()];
                    let c = row.eval(&problem.x, g);
                    for (k, &v) in row.vars.iter().enumerate() {
                        rhs[v as usize] -= row.weight * c * g[k];
                    }
                }
                pull_to_anchor(&mut rhs, factored_eps, &problem.x, pull);
                system.solve(&mut rhs);
                let before = problem.x.clone();
                // Keep a chord step only if it at least halves the constraints; else redo the
                // iteration with a fresh factorization.
                if problem.try_step(&rhs, opts.fold_limit_deg).is_none()
                    && problem.constraint_max() <= 0.5 * last
                {
                    break;
                }
                problem.x = before;
                reuse = false;
                continue;
            }
            // With the gain ratio, μ damps towards the current iterate (more where edges are
            // shorter than the mean, see `Problem::metric`) and ε of the schedule still weighs
            // the pull, so it fades while polishing whatever μ does: a pull held at μ stalled
            // the published propagation web at 2.7e-4, a compromise between the pull and the
            // constraints.
            let (damp, pull_w) = if tr {
                (damping.mu, if pull.is_empty() { 0.0 } else { eps })
            } else {
                (eps, eps)
            };
            if tr {
                for (k, d) in diag.iter_mut().enumerate() {
                    *d = damp * metric[k].max(1.0);
                    if k < vv {
                        *d = d.max(pull_w) + close;
                    }
                }
            } else {
                diag.fill(damp);
                for d in &mut diag[..problem.vertex_vars] {
                    *d += close;
                }
            }
            system.reset(&diag);
            rhs.fill(0.0);
            let mut m0 = 0.0;
            for (r, row) in problem.rows.iter().enumerate() {
                let w = weights.of(row);
                if w == 0.0 {
                    continue;
                }
                let g = &mut grad[..row.vars.len()];
                let c = row.eval(&problem.x, g);
                m0 += w * c * c;
                system.add_row(r, w, g);
                for (k, &v) in row.vars.iter().enumerate() {
                    rhs[v as usize] -= w * c * g[k];
                }
            }
            pull_to_anchor(&mut rhs, pull_w, &problem.x, pull);
            factored_eps = pull_w;
            if let Err(e) = system.factorize() {
                // Too small a regularisation for a rank-deficient system: retry with more.
                if tr && damping.mu < MU_MAX {
                    damping.mu *= 1e3;
                    continue;
                }
                if !tr && eps < opts.epsilon {
                    eps = (eps * 1e3).min(opts.epsilon);
                    continue;
                }
                return Err(e);
            }
            factorizations += 1;
            refactor_at = Some(it);
            if !tr {
                system.solve(&mut rhs);
                let fold = problem.try_step(&rhs, opts.fold_limit_deg);
                match fold {
                    None => break,
                    Some(_) if tr_allowed => {
                        rejected += 1;
                        tr = true;
                        damping.mu = (10.0 * eps).max(floor);
                    }
                    Some(what) => {
                        rejected += 1;
                        eps *= 10.0;
                        if rejected > 6 {
                            return Err(WebError::Optimize(format!(
                                "optimization stopped at iteration {it}: every step folds the \
                                 web ({what})"
                            )));
                        }
                    }
                }
                continue;
            }
            rhs0.copy_from_slice(&rhs);
            system.solve(&mut rhs);
            let new: Vec<f64> = problem.x.iter().zip(&rhs).map(|(a, d)| a + d).collect();
            let why = match problem.check_step(&new, opts.fold_limit_deg) {
                Some(what) => Rejected::Fold(what),
                None => {
                    m0 += pull_energy(&problem.x, pull_w, pull);
                    let m1 = merit(&problem, &new, &weights, pull_w, pull, &mut grad);
                    let pred = predicted_decrease(&rhs0, &rhs, &diag, pull_w, vv);
                    let rho = if pred > 0.0 {
                        (m0 - m1) / pred
                    } else if m1 <= m0 {
                        1.0
                    } else {
                        -1.0
                    };
                    if rho >= RHO_REJECT || problem.constraint_max_at(&new) <= opts.tolerance {
                        problem.x = new;
                        damping.accepted(rho, floor);
                        break;
                    }
                    Rejected::NoDecrease(rho)
                }
            };
            rejected += 1;
            damping.rejected();
            if damping.mu > MU_MAX || rejected > MAX_REJECTED {
                match why {
                    Rejected::Fold(what) => {
                        return Err(WebError::Optimize(format!(
                            "optimization stopped at iteration {it}: every step folds the web \
                             ({what})"
                        )));
                    }
                    // At the least-squares floor of an overdetermined system no step gains:
                    // the web is done.
                    Rejected::NoDecrease(_) if last <= STALLED_DONE => {
                        stop = true;
                        break;
                    }
                    Rejected::NoDecrease(rho) => {
                        return Err(WebError::Optimize(format!(
                            "optimization stopped at iteration {it}: no step reduces the \
                             residual any more (stalled at {last:.2e} of the mean edge; gain \
                             ratio {rho:.2e} at damping {:.1e}): the web is too far from any \
                             exact web of its type near it",
                            damping.mu
                        )));
                    }
                }
            }
        }
        prev = last;
        last = problem.constraint_max();
        phase_it += 1;
        if overdetermined && phase == 2 && released {
            if last < polished.0 {
                polished = (last, problem.x.clone(), it);
            } else if it >= polished.2 + FLOOR_ITERATIONS && polished.0 <= FLOOR_DONE {
                stop = true;
            }
        }
        history.push(IterationInfo {
            constraint_max: last,
            seconds: t0.elapsed().as_secs_f64(),
            fairness: fair,
            edits: edit_on,
            rejected,
            refactored: refactor_at == Some(it),
        });
        if stop {
            break;
        }
    }
    if polished.0 < last {
        problem.x = polished.1;
    }
    let out = problem.web_from_x(web)?;
    let fin = residuals(&out, &families)?;
    let moves: Vec<f64> = web
        .vertices()
        .filter_map(|(i, j, p)| out.position(i, j).map(|q| (q - p).norm()))
        .collect();
    let max_move_m = moves.iter().copied().fold(0.0, f64::max);
    let rms_move_m = (moves.iter().map(|d| d * d).sum::<f64>() / moves.len().max(1) as f64).sqrt();
    let total = start.elapsed().as_secs_f64();
    let iterations = history.len();
    let report = OptimizeReport {
        iterations,
        residual_initial: initial.max_residual(),
        residual_final: fin.max_residual(),
        seconds_per_iteration: if iterations > 0 {
            history.iter().map(|h| h.seconds).sum::<f64>() / iterations as f64
        } else {
            0.0
        },
        seconds_total: total,
        variables: n,
        nonzeros: system.nonzeros(),
        max_turning_angle_deg: fin.max_turning_deg(),
        max_move_m,
        rms_move_m,
        mean_edge_m: web.mean_edge_length(),
        bbox_diagonal_m: bounding_box_diagonal(web),
        max_turning_angle_initial_deg: initial.max_turning_deg(),
        boundary_planes: kept
            .iter()
            .map(|p| (p.label.clone(), p.nodes.len()))
            .collect(),
        stayed_near_input: near,
        factorizations,
        history,
    };
    Ok((out, report))
}

/// Adds the pull `−ε (x − anchor)` of the regularisation towards the anchor to the vertex
/// entries of the right-hand side (nothing when not staying near the input: the anchor is
/// empty and `ε |X − X_c|²` pulls towards the current iterate, which adds nothing). The
/// self-closeness ω₂ of a design phase with edits stays a pull towards the current iterate:
/// towards the input as well, it held a handle of weight 1 to 60 % of its offset and made a
/// sharp bump (turning angle 14° → 46° on the roof web, 0.3 m up at N006-006).
fn pull_to_anchor(rhs: &mut [f64], eps: f64, x: &[f64], anchor: &[f64]) {
    for (k, &a) in anchor.iter().enumerate() {
        rhs[k] -= eps * (x[k] - a);
    }
}
