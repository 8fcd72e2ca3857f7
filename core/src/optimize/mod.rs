//! Guided projection (paper §3.3): a regularised Gauss–Newton method that moves a web onto the
//! constraint manifold of its type while soft terms (fairness, design edits) steer it.
//!
//! Each iteration linearises every row around the current variables `X_c` and solves
//! `(Σ w gᵀg + ε I) δ = −Σ w c g` — the normal equations of
//! `Σ C² + ω₁ Σ K² + Σ w_e E² + ε |X − X_c|²`. The pattern of that matrix never changes, so the
//! symbolic Cholesky analysis is done once. Positions are scaled by the mean edge length, so
//! weights and tolerances are relative to it.

mod edits;
mod normal;
mod problem;
mod rows;

use std::time::Instant;

use crate::error::WebError;
use crate::residual::{FOLD_TURNING_LIMIT_DEG, residuals};
use crate::web::Web;

use normal::NormalSystem;
use problem::Problem;
use rows::Class;

pub use edits::{CurveGlide, Edits, Handle, KeepLength, NodeAngle, PlaneGlide, SurfaceProximity};

/// Options of the optimizer. The defaults follow §3.3 of the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeOptions {
    /// Iterations at most (default 50).
    pub max_iterations: usize,
    /// Regularisation ε of `ε |X − X_c|²` (default 1e-3): makes the singular `JᵀJ` positive
    /// definite and keeps steps short.
    pub epsilon: f64,
    /// Fairness weight ω₁ of the design phase (default 5e-4; 5e-3 when edits are given).
    pub fairness: f64,
    /// Fairness weight with design edits (default 5e-3).
    pub fairness_with_edits: f64,
    /// Self-closeness weight ω₂ on vertices while edits are active (default 0.01).
    pub closeness: f64,
    /// Proximity weight ω₃ to reference surfaces, off for polishing (default 0.1).
    pub proximity: f64,
    /// Largest hard-constraint value (relative) below which the design phase ends and soft
    /// terms are switched off (default 1e-6).
    pub switch_residual: f64,
    /// Iterations after which the design phase ends in any case (default 25). It also ends
    /// when the residual stops falling (less than 10 % per iteration): fairness then holds it.
    pub design_iterations: usize,
    /// Iterations with fairness 5e-4 and no edits after the design phase (default 2).
    pub settle_iterations: usize,
    /// Residual (relative to the mean edge) at which polishing stops (default 1e-12).
    pub tolerance: f64,
    /// Regularisation of the polishing phase (default 1e-12): ε shrinks tenfold per polishing
    /// iteration down to this value. With ε = 1e-3 the last digits come at ~17 % per
    /// iteration (measured on a noisy rotational web), and the overdetermined AGG system
    /// stalls near 1e-6 with ε = 1e-6 and creeps from 1e-8 at ~1 % per iteration with 1e-9
    /// (a 1089-vertex cylinder from 1 % noise: 3.4e-9 after 50 iterations, 7.9e-13 after 21
    /// with 1e-12); near the manifold the steps are tiny, so the smaller ε costs no stability
    /// and gives Gauss–Newton convergence. A factorization that fails at so small an ε (a
    /// rank-deficient normal matrix) is redone with ε a thousand times larger.
    pub polish_epsilon: f64,
    /// Without edits, a web whose hard constraints are all below this value at the start is
    /// only polished (no fairness phase), so it moves as little as possible (default 2e-3:
    /// webs printed with six digits sit at 1e-4…1e-3).
    pub polish_only_below: f64,
    /// Reuse the last factorization on every other polishing step while the residual falls
    /// at least twofold per step (default true).
    pub reuse_factorization: bool,
    /// Iterations over which a handle moves from its start to its target (default 10).
    pub handle_ramp_iterations: usize,
    /// Turning angle that counts as a fold (degrees, default 120).
    pub fold_limit_deg: f64,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            max_iterations: 50,
            epsilon: 1e-3,
            fairness: 5e-4,
            fairness_with_edits: 5e-3,
            closeness: 0.01,
            proximity: 0.1,
            switch_residual: 1e-6,
            design_iterations: 25,
            settle_iterations: 2,
            tolerance: 1e-12,
            polish_epsilon: 1e-12,
            polish_only_below: 2e-3,
            reuse_factorization: true,
            handle_ramp_iterations: 10,
            fold_limit_deg: FOLD_TURNING_LIMIT_DEG,
        }
    }
}

/// One iteration as it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationInfo {
    /// Largest hard-constraint value after the step (relative to the mean edge).
    pub constraint_max: f64,
    pub seconds: f64,
    /// Fairness weight used.
    pub fairness: f64,
    /// Whether edits were active.
    pub edits: bool,
    /// Steps rejected by the fold guard before this one was accepted.
    pub rejected: usize,
    /// Whether the normal matrix was factorized (false: the previous factor was reused).
    pub refactored: bool,
}

/// What an optimization did.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeReport {
    pub iterations: usize,
    /// Largest residual of the residual report before and after (relative to the mean edge).
    pub residual_initial: f64,
    pub residual_final: f64,
    pub seconds_per_iteration: f64,
    pub seconds_total: f64,
    /// Scalar unknowns and stored entries of the lower triangle of the normal matrix.
    pub variables: usize,
    pub nonzeros: usize,
    pub max_turning_angle_deg: f64,
    /// Largest vertex displacement (metres).
    pub max_move_m: f64,
    /// Numeric factorizations done (fewer than iterations when factors were reused).
    pub factorizations: usize,
    pub history: Vec<IterationInfo>,
}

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
    let mut problem = Problem::build(web, edits)?;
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
        } else if phase == 1 && phase_it >= opts.settle_iterations {
            phase = 2;
            phase_it = 0;
        }
        if phase == 2 && last <= opts.tolerance && phase_it > 0 {
            break;
        }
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
            (opts.epsilon * 0.1f64.powi(phase_it as i32 + 1)).max(opts.polish_epsilon)
        } else {
            opts.epsilon
        };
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
            diag.fill(eps);
            for d in &mut diag[..problem.vertex_vars] {
                *d += close;
            }
            system.reset(&diag);
            rhs.fill(0.0);
            for (r, row) in problem.rows.iter().enumerate() {
                let w = row.weight
                    * match row.class {
                        Class::Hard => 1.0,
                        Class::Fair => fair,
                        Class::Edit if edit_on => 1.0,
                        Class::Edit => 0.0,
                        Class::Prox if phase < 2 => opts.proximity,
                        Class::Prox => 0.0,
                    };
                if w == 0.0 {
                    continue;
                }
                let g = &mut grad[..row.vars.len()];
                let c = row.eval(&problem.x, g);
                system.add_row(r, w, g);
                for (k, &v) in row.vars.iter().enumerate() {
                    rhs[v as usize] -= w * c * g[k];
                }
            }
            if let Err(e) = system.factorize() {
                // Too small a regularisation for a rank-deficient system: retry with more.
                if eps < opts.epsilon {
                    eps = (eps * 1e3).min(opts.epsilon);
                    continue;
                }
                return Err(e);
            }
            factorizations += 1;
            refactor_at = Some(it);
            system.solve(&mut rhs);
            let fold = problem.try_step(&rhs, opts.fold_limit_deg);
            match fold {
                None => break,
                Some(what) => {
                    rejected += 1;
                    eps *= 10.0;
                    if rejected > 6 {
                        return Err(WebError::Optimize(format!(
                            "optimization stopped at iteration {it}: every step folds the web \
                             ({what})"
                        )));
                    }
                }
            }
        }
        prev = last;
        last = problem.constraint_max();
        phase_it += 1;
        history.push(IterationInfo {
            constraint_max: last,
            seconds: t0.elapsed().as_secs_f64(),
            fairness: fair,
            edits: edit_on,
            rejected,
            refactored: refactor_at == Some(it),
        });
    }
    let out = problem.web_from_x(web)?;
    let fin = residuals(&out, &families)?;
    let max_move_m = web
        .vertices()
        .filter_map(|(i, j, p)| out.position(i, j).map(|q| (q - p).norm()))
        .fold(0.0, f64::max);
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
        factorizations,
        history,
    };
    Ok((out, report))
}
