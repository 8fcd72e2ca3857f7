//! What `lamella optimize` prints: the per-iteration table or one JSON object, and how far the
//! web moved — relative to the mean edge and to the bounding-box diagonal, with the change of
//! the largest turning angle — so that a tiny residual on a web that is no longer the
//! designer's cannot pass unnoticed (issue 17).

use std::path::Path;

use lamella::error::CliError;
use lamella_core::load::{TypeRequest, load_web, read_web_file};
use lamella_core::optimize::{OptimizeOptions, OptimizeReport, pick_families};
use lamella_core::{Web, WebError};

/// The web to optimize with its families settled, and, when `--type` asked for a type the file
/// does not declare, which assignment was picked and why (see [`pick_families`]).
pub fn start_web(
    path: &Path,
    request: TypeRequest,
    opts: &OptimizeOptions,
) -> Result<(Web, Option<String>), CliError> {
    let at = |e: WebError| match e {
        e @ WebError::Io { .. } => e.into(),
        e => CliError::Input(format!("{}: {e}", path.display())),
    };
    match request {
        TypeRequest::Type(t) => {
            let (web, _) = read_web_file(path).map_err(at)?;
            if web.web_type() == Some(t) {
                return Ok((web, None));
            }
            let choice = pick_families(&web, t, opts).map_err(at)?;
            Ok((web.with_families(choice.families), Some(choice.reason)))
        }
        r => Ok((load_web(path, r).map_err(at)?.web, None)),
    }
}

/// The moves of one run in the units a reader compares them with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Moves {
    /// Largest and RMS vertex displacement in mean edges of the input.
    pub max_edges: f64,
    pub rms_edges: f64,
    /// The same relative to the input's bounding-box diagonal.
    pub max_diag: f64,
    pub rms_diag: f64,
    /// Largest turning angle after minus before (degrees).
    pub turning_change_deg: f64,
}

impl Moves {
    pub fn of(rep: &OptimizeReport) -> Moves {
        let per = |d: f64, unit: f64| if unit > 0.0 { d / unit } else { 0.0 };
        Moves {
            max_edges: per(rep.max_move_m, rep.mean_edge_m),
            rms_edges: per(rep.rms_move_m, rep.mean_edge_m),
            max_diag: per(rep.max_move_m, rep.bbox_diagonal_m),
            rms_diag: per(rep.rms_move_m, rep.bbox_diagonal_m),
            turning_change_deg: rep.max_turning_angle_deg - rep.max_turning_angle_initial_deg,
        }
    }
}

/// The JSON summary: the fields of earlier versions unchanged, the moves and the family choice
/// added.
pub fn json(rep: &OptimizeReport, web: &Web, choice: Option<&str>) -> serde_json::Value {
    let m = Moves::of(rep);
    let families: serde_json::Map<String, serde_json::Value> = web
        .families()
        .assigned()
        .into_iter()
        .map(|(f, r)| (f.name().to_string(), serde_json::json!(r.name())))
        .collect();
    serde_json::json!({
        "iterations": rep.iterations,
        "residual_initial": rep.residual_initial,
        "residual_final": rep.residual_final,
        "seconds_per_iteration": rep.seconds_per_iteration,
        "seconds_total": rep.seconds_total,
        "variables": rep.variables,
        "nonzeros": rep.nonzeros,
        "factorizations": rep.factorizations,
        "max_turning_angle_deg": rep.max_turning_angle_deg,
        "max_move_m": rep.max_move_m,
        "web_type": web.web_type().map(|t| t.name()),
        "history": rep.history.iter().map(|h| serde_json::json!({
            "constraint_max": h.constraint_max,
            "seconds": h.seconds,
            "fairness": h.fairness,
            "edits": h.edits,
            "rejected_steps": h.rejected,
        })).collect::<Vec<_>>(),
        "rms_move_m": rep.rms_move_m,
        "max_move_edges": m.max_edges,
        "rms_move_edges": m.rms_edges,
        "max_move_bbox": m.max_diag,
        "rms_move_bbox": m.rms_diag,
        "mean_edge_m": rep.mean_edge_m,
        "bbox_diagonal_m": rep.bbox_diagonal_m,
        "max_turning_angle_initial_deg": rep.max_turning_angle_initial_deg,
        "max_turning_angle_change_deg": m.turning_change_deg,
        "near_input": rep.stayed_near_input,
        "boundary_planes": rep.boundary_planes.iter().map(|(label, n)| serde_json::json!({
            "label": label,
            "nodes": n,
        })).collect::<Vec<_>>(),
        "families": families,
        "family_choice": choice,
    })
}

/// The per-iteration table and the closing lines.
pub fn print_text(rep: &OptimizeReport, choice: Option<&str>, output: &std::path::Path) {
    if let Some(c) = choice {
        lamella::outln!("families: {c}");
    }
    lamella::outln!("iter  constraint max  fairness  rejected  time");
    for (k, h) in rep.history.iter().enumerate() {
        lamella::outln!(
            "{:>4}  {:>14.3e}  {:>8.1e}  {:>8}  {:.2} ms",
            k + 1,
            h.constraint_max,
            h.fairness,
            h.rejected,
            h.seconds * 1e3
        );
    }
    let m = Moves::of(rep);
    for (label, n) in &rep.boundary_planes {
        lamella::outln!("kept {n} vertices on their plane: {label}");
    }
    lamella::outln!(
        "moved max {:.4e} m ({:.3e} mean edges, {:.3e} of the bounding-box diagonal), rms \
         {:.4e} m ({:.3e} mean edges, {:.3e} of the diagonal); largest turning angle {:.2} -> \
         {:.2} deg ({:+.2}){}",
        rep.max_move_m,
        m.max_edges,
        m.max_diag,
        rep.rms_move_m,
        m.rms_edges,
        m.rms_diag,
        rep.max_turning_angle_initial_deg,
        rep.max_turning_angle_deg,
        m.turning_change_deg,
        if rep.stayed_near_input {
            ""
        } else {
            " (--free: not held near the input)"
        }
    );
    lamella::outln!(
        "{} variables, {} nonzeros; residual {:.3e} -> {:.3e} in {} iterations ({:.2} ms \
         per iteration); largest move {:.4} m; max turning angle {:.1} deg -> {}",
        rep.variables,
        rep.nonzeros,
        rep.residual_initial,
        rep.residual_final,
        rep.iterations,
        rep.seconds_per_iteration * 1e3,
        rep.max_move_m,
        rep.max_turning_angle_deg,
        output.display()
    );
}

/// The thresholds of `--max-residual` and `--max-move` (mean edges): exit 1 when exceeded (the
/// web has been written: the caller inspects what failed).
pub fn check_limits(
    rep: &OptimizeReport,
    max_residual: Option<f64>,
    max_move_edges: Option<f64>,
) -> Result<(), CliError> {
    let mut failed = Vec::new();
    if let Some(x) = max_residual {
        if !(rep.residual_final <= x) {
            failed.push(format!(
                "final residual {:.3e} exceeds --max-residual {x:.3e}",
                rep.residual_final
            ));
        }
    }
    if let Some(x) = max_move_edges {
        let m = Moves::of(rep);
        if !(m.max_edges <= x) {
            failed.push(format!(
                "largest move {:.4e} m = {:.3e} mean edges exceeds --max-move {x} mean edges",
                rep.max_move_m, m.max_edges
            ));
        }
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::Failed(failed.join("; ")))
    }
}
