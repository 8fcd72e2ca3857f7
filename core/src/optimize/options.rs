//! Options and reports of the optimizer.

use crate::residual::FOLD_TURNING_LIMIT_DEG;

/// Options of the optimizer. The defaults follow §3.3 of the paper and are what the scenario
/// pipelines (refinement, the facade edit) were made with; [`OptimizeOptions::near_input`] is
/// what `lamella optimize` runs: the exact web nearest the input.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct OptimizeOptions {
    /// Stay near the input (default false; true in [`OptimizeOptions::near_input`]): the
    /// regularisation `ε |X − X_c|²` of the vertices and the self-closeness ω₂ pull towards the
    /// input (after a design phase with edits: towards the edited web) instead of the previous
    /// iterate, and fairness acts on the displacement from it. The fixed point then satisfies
    /// the constraints with `X − X₀` normal to the constraint manifold: the nearest exact web
    /// (to first order). Without it the iterates drift along the manifold — a G-net with 1 %
    /// noise moved 1.9 m, two mean edges (issue 17).
    pub stay_near_input: bool,
    /// Hold boundary vertices that lie on a plane at the start on it (default false; true in
    /// [`OptimizeOptions::near_input`]); see [`super::boundary_planes`].
    pub keep_boundary_planes: bool,
    /// Residual (relative) below which the pull towards the input is released for the last
    /// polishing steps (default 1e-8): from there free steps move O(1e-8) mean edges.
    pub near_release: f64,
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
    /// iteration (measured on a noisy rotational web); near the manifold the steps are tiny,
    /// so the small ε costs no stability and gives Gauss–Newton convergence. On webs without
    /// A stars (AGG, G-nets) the floor is the squared residual when that is smaller: their
    /// system is overdetermined and nearly singular along almost exact webs, where a floor of
    /// 1e-12 crept near 1e-11. A factorization that fails at so small an ε (a rank-deficient
    /// normal matrix) is redone with ε a thousand times larger.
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
    /// Control the damping by the gain ratio (Levenberg–Marquardt; default false, true in
    /// [`OptimizeOptions::near_input`]) once the ε schedule has had a step rejected: a step is
    /// then kept when the merit of the phase falls by at least a thousandth of what its
    /// linear model predicts, and the damping μ (≥ ε while designing, ≥ the polishing floor
    /// while polishing, more where edges are shorter than the mean) shrinks tenfold after good
    /// steps and grows after poor or rejected ones; ε of the schedule then only weighs the
    /// pull towards the input. Off, only folds make ε grow: the free projection of the
    /// scenario pipelines, whose builds stay byte for byte as they were.
    pub trust_region: bool,
    /// How the G-net conditions of AGG webs and G-nets are written (default
    /// [`AggRows::BisectorNormal`], which converges on the AGG corpus where the equal-angle
    /// rows creep, stall or drift; the README has the comparison).
    pub agg_rows: AggRows,
}

/// The two ways of writing an AGG web's conditions at a vertex: four conditions on the
/// vertices either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum AggRows {
    /// Equal opposite angles of the G star (eq. 9), and the A neighbours orthogonal to the
    /// bisector normal computed from the G edges (eqs. 10, 12). No auxiliary variables.
    EqualAngle,
    /// An auxiliary unit normal per vertex that bisects both G pairs (equal angles with each
    /// pair's edges, and in its osculating plane) and is orthogonal to the A edges: three more
    /// variables and seven rows per vertex instead of four.
    BisectorNormal,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            stay_near_input: false,
            keep_boundary_planes: false,
            near_release: 1e-8,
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
            trust_region: false,
            agg_rows: AggRows::BisectorNormal,
        }
    }
}

impl OptimizeOptions {
    /// The defaults with closeness to the input and boundary planes kept: the exact web
    /// nearest the input unless an edit asks otherwise.
    pub fn near_input() -> Self {
        OptimizeOptions {
            stay_near_input: true,
            keep_boundary_planes: true,
            trust_region: true,
            ..OptimizeOptions::default()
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
    /// Root mean square of the vertex displacements (metres).
    pub rms_move_m: f64,
    /// Mean edge length of the input (metres): the unit of the relative moves and residuals.
    pub mean_edge_m: f64,
    /// Bounding-box diagonal of the input (metres).
    pub bbox_diagonal_m: f64,
    /// Largest turning angle of the input along its families (degrees).
    pub max_turning_angle_initial_deg: f64,
    /// Boundary planes held (label, vertices on it), when [`OptimizeOptions::keep_boundary_planes`].
    pub boundary_planes: Vec<(String, usize)>,
    /// Whether the run stayed near the input ([`OptimizeOptions::stay_near_input`]).
    pub stayed_near_input: bool,
    /// Numeric factorizations done (fewer than iterations when factors were reused).
    pub factorizations: usize,
    pub history: Vec<IterationInfo>,
}
