//! The weights of a phase and the gain-ratio control of the damping (Levenberg–Marquardt).
//!
//! A step `δ` solves `(A + D) δ = −b`, where `A = Σ w gᵀg + ε_a I_v` and `b = Σ w c g +
//! ε_a (x − x_a)` come from the merit `m(x) = Σ w c(x)² + ε_a |x_v − x_a|²` of the phase (rows
//! at their phase weights, the pull `ε_a` towards the anchor `x_a` when staying near the input)
//! and `D` is the damping `μ |δ|²` plus the self-closeness ω₂ of the vertices. The linear model
//! predicts the decrease `b·(−δ) + δᵀDδ`; the step is kept when the merit really falls by a fair
//! part `ρ` of that, and μ shrinks after good steps and grows after poor or rejected ones. So a
//! step is as long as the linearisation is trustworthy, instead of a fixed schedule of ε that
//! let a steep funnel with 1 % noise jump five noise amplitudes away and fold (issue 17).

use super::problem::Problem;
use super::rows::{Class, Row};

/// Gain ratio below which a step is rejected (and retried with ten times the damping).
pub(crate) const RHO_REJECT: f64 = 1e-3;
/// Gain ratio above which the damping shrinks tenfold after the step.
pub(crate) const RHO_GOOD: f64 = 0.75;
/// Gain ratio below which the damping grows after an accepted step.
pub(crate) const RHO_POOR: f64 = 0.25;
/// Largest damping μ (relative units): beyond it no step is worth trying.
pub(crate) const MU_MAX: f64 = 1e8;

/// Row weights of one phase of the schedule.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PhaseWeights {
    /// Fairness ω₁.
    pub fair: f64,
    /// Whether design edits (handles, node angles) act.
    pub edits: bool,
    /// Proximity ω₃ to reference surfaces.
    pub prox: f64,
}

impl PhaseWeights {
    /// The weight of `row` in this phase (0: the row is left out).
    pub(crate) fn of(&self, row: &Row) -> f64 {
        row.weight
            * match row.class {
                Class::Hard => 1.0,
                Class::Fair => self.fair,
                Class::Edit if self.edits => 1.0,
                Class::Edit => 0.0,
                Class::Prox => self.prox,
            }
    }
}

/// The merit `m(x)` of the phase (see the module doc); `anchor` is empty when nothing pulls.
pub(crate) fn merit(
    problem: &Problem,
    x: &[f64],
    w: &PhaseWeights,
    pull: f64,
    anchor: &[f64],
    grad: &mut [f64],
) -> f64 {
    let mut m = 0.0;
    for row in &problem.rows {
        let wr = w.of(row);
        if wr == 0.0 {
            continue;
        }
        let c = row.eval(x, &mut grad[..row.vars.len()]);
        m += wr * c * c;
    }
    m + pull_energy(x, pull, anchor)
}

/// `ε_a |x_v − x_a|²` over the anchored variables.
pub(crate) fn pull_energy(x: &[f64], pull: f64, anchor: &[f64]) -> f64 {
    if pull == 0.0 {
        return 0.0;
    }
    pull * anchor
        .iter()
        .zip(x)
        .map(|(a, v)| (v - a) * (v - a))
        .sum::<f64>()
}

/// The decrease of the linear model for the step `delta` solved from right-hand side `rhs`
/// (`−b`) with the diagonal `diag`, of which the pull `pull` on the first `vertex_vars`
/// variables belongs to the model and the rest is damping: `−b·δ + Σ damp δ²`.
pub(crate) fn predicted_decrease(
    rhs: &[f64],
    delta: &[f64],
    diag: &[f64],
    pull: f64,
    vertex_vars: usize,
) -> f64 {
    (0..rhs.len())
        .map(|k| {
            let damp = if k < vertex_vars {
                diag[k] - pull
            } else {
                diag[k]
            };
            rhs[k] * delta[k] + damp * delta[k] * delta[k]
        })
        .sum()
}

/// The Levenberg–Marquardt damping μ and its update by the gain ratio.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Damping {
    pub mu: f64,
}

impl Damping {
    /// After an accepted step of gain ratio `rho`: shrink tenfold when the model was good,
    /// grow fourfold when it was poor, never below `floor`.
    pub(crate) fn accepted(&mut self, rho: f64, floor: f64) {
        if rho > RHO_GOOD {
            self.mu *= 0.1;
        } else if rho < RHO_POOR {
            self.mu *= 4.0;
        }
        self.mu = self.mu.max(floor);
    }

    /// After a rejected step: ten times the damping.
    pub(crate) fn rejected(&mut self) {
        self.mu *= 10.0;
    }
}
