//! Which grid families take which role when a web type is asked for (`optimize --type AAG`).
//!
//! Residuals alone pick badly when the input is far from the type: on the 21 × 21 A-net,
//! `u = A, v = G, diag = A` has the lowest residual RMS as AAG but its projection folds the web,
//! while `u = A, v = A, diag = G` converges (issue 17). So every assignment of the type is
//! measured, the closest ones are tried with a short projection, and the one that converges
//! with the smallest move wins; the choice says why.

use crate::detect::assignments;
use crate::error::WebError;
use crate::residual::residuals;
use crate::web::{Families, Web, WebType};

use super::{Edits, OptimizeOptions, optimize};

/// Candidates tried with a trial projection, best residual first: all twelve assignments of
/// AAG or AGG (on the A-net the four that converge as AAG have the worst residual RMS).
pub const TRIAL_CANDIDATES: usize = 12;
/// Iterations of a trial projection.
pub const TRIAL_ITERATIONS: usize = 20;
/// Residual (relative to the mean edge) under which a trial counts as converged.
pub const TRIAL_CONVERGED: f64 = 1e-9;
/// Move (mean edges) beyond which a trial that did not converge counts as leading away from
/// the input rather than towards a web of the type near it. The G-net cylinder as AGG, whose
/// diagonals are far from asymptotic, wandered 8.8 mean edges in its trial and was still at
/// 1.9e-3; the A-net's converging AAG trial moved 0.70.
pub const TRIAL_AWAY_EDGES: f64 = 1.0;

/// How one assignment fared.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub families: Families,
    /// Largest residual RMS at the input (relative to the mean edge), as detection measures.
    pub score: f64,
    /// The trial projection, when this candidate was among the closest.
    pub trial: Option<Trial>,
}

/// A trial projection's outcome.
#[derive(Debug, Clone, PartialEq)]
pub enum Trial {
    /// Reached `residual` in `iterations`, moving a vertex at most `max_move_edges` mean edges.
    Ran {
        residual: f64,
        iterations: usize,
        max_move_edges: f64,
    },
    /// The optimizer stopped (a fold, a failed factorization).
    Failed(String),
}

impl Trial {
    fn converged(&self) -> bool {
        matches!(self, Trial::Ran { residual, .. } if *residual <= TRIAL_CONVERGED)
    }

    fn describe(&self) -> String {
        match self {
            Trial::Ran {
                residual,
                iterations,
                max_move_edges,
            } => format!(
                "trial reached {residual:.1e} in {iterations} iterations, moving {max_move_edges:.3} \
                 mean edges"
            ),
            Trial::Failed(e) => format!("trial failed: {e}"),
        }
    }
}

/// The chosen assignment, every candidate ranked, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyChoice {
    pub families: Families,
    pub reason: String,
    /// Best first.
    pub candidates: Vec<Candidate>,
}

/// Ranks every assignment of `web_type` for `web` (see the module doc); `opts` are the options
/// of the real run (trials use them with [`TRIAL_ITERATIONS`] iterations at most).
pub fn pick_families(
    web: &Web,
    web_type: WebType,
    opts: &OptimizeOptions,
) -> Result<FamilyChoice, WebError> {
    let mut cands: Vec<Candidate> = Vec::new();
    for families in assignments(web_type) {
        let report = residuals(web, &families)?;
        if report.residuals.iter().any(|r| r.stat.count == 0) {
            continue;
        }
        let score = report.max_rms();
        if score.is_finite() {
            cands.push(Candidate {
                families,
                score,
                trial: None,
            });
        }
    }
    if cands.is_empty() {
        return Err(WebError::Families(format!(
            "no {} assignment can be measured on this grid (too few vertices)",
            web_type.name()
        )));
    }
    cands.sort_by(|a, b| a.score.total_cmp(&b.score));
    let trial_opts = OptimizeOptions {
        max_iterations: TRIAL_ITERATIONS.min(opts.max_iterations),
        ..opts.clone()
    };
    for c in cands.iter_mut().take(TRIAL_CANDIDATES) {
        let w = web.clone().with_families(c.families);
        c.trial = Some(match optimize(&w, &Edits::default(), &trial_opts) {
            Ok((_, rep)) => Trial::Ran {
                residual: rep.residual_final,
                iterations: rep.iterations,
                max_move_edges: rep.max_move_m / rep.mean_edge_m.max(f64::MIN_POSITIVE),
            },
            Err(e) => Trial::Failed(e.to_string()),
        });
    }
    // Converged trials first, smallest move first; then the other trials by residual reached;
    // untried candidates last, by score.
    let key = |c: &Candidate| -> (u8, f64) {
        match &c.trial {
            Some(t @ Trial::Ran { max_move_edges, .. })
                if t.converged() && *max_move_edges <= TRIAL_AWAY_EDGES =>
            {
                (0, *max_move_edges)
            }
            Some(Trial::Ran {
                residual,
                max_move_edges,
                ..
            }) if *max_move_edges <= TRIAL_AWAY_EDGES => (1, *residual),
            Some(t @ Trial::Ran { max_move_edges, .. }) if t.converged() => (2, *max_move_edges),
            Some(Trial::Ran { residual, .. }) => (3, *residual),
            Some(Trial::Failed(_)) => (4, c.score),
            None => (5, c.score),
        }
    };
    cands.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(a.score.total_cmp(&b.score))
    });
    let best = &cands[0];
    let trial = |c: &Candidate| c.trial.as_ref().map_or("not tried".into(), Trial::describe);
    if key(best).0 >= 3 {
        // No trial came near a web of the type: refuse rather than hand back a web that
        // wandered away or folded.
        let tried: Vec<String> = cands
            .iter()
            .filter(|c| c.trial.is_some())
            .map(|c| format!("{} ({})", c.families.describe(), trial(c)))
            .collect();
        return Err(WebError::Families(format!(
            "no {} family assignment reaches an exact web near the input (a trial must \
             converge, or stay within {TRIAL_AWAY_EDGES} mean edge of the input); tried: {}",
            web_type.name(),
            tried.join("; ")
        )));
    }
    let mut reason = format!(
        "{} (residual RMS {:.2e} at the input; {})",
        best.families.describe(),
        best.score,
        trial(best)
    );
    if let Some(next) = cands.get(1) {
        reason.push_str(&format!(
            "; next {} (RMS {:.2e}; {})",
            next.families.describe(),
            next.score,
            trial(next)
        ));
    }
    Ok(FamilyChoice {
        families: best.families,
        reason,
        candidates: cands,
    })
}
