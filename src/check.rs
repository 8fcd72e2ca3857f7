//! `lamella check`: the residual report of a web as text or one JSON object.

use serde_json::{Map, Value, json};

use lamella_core::detect::DETECT_RMS_TOL;
use lamella_core::load::LoadedWeb;
use lamella_core::residual::{FOLD_TURNING_LIMIT_DEG, ResidualKind, Stat, residuals};
use lamella_core::{Closure, Families, node_id};
use lamella_fabrication::ensure_fabricable;

use crate::error::CliError;

/// A finished check: what to print, and the thresholds that failed.
#[derive(Debug)]
pub struct CheckOutcome {
    pub json: String,
    pub text: String,
    pub failures: Vec<String>,
}

fn families_json(f: &Families) -> Value {
    let mut m = Map::new();
    for (fam, role) in f.assigned() {
        m.insert(fam.name().into(), Value::from(role.name()));
    }
    Value::Object(m)
}

fn stat_json(s: &Stat) -> Value {
    json!({
        "max": s.max,
        "rms": s.rms,
        "count": s.count,
        "worst": s.worst.map(|(i, j)| node_id(i, j)),
    })
}

/// Measures the loaded web and applies the thresholds: `max_residual` on every residual
/// maximum, the fold limit on turning angles, a confident detection and a fabricable type.
pub fn check(loaded: &LoadedWeb, max_residual: Option<f64>) -> Result<CheckOutcome, CliError> {
    let web = &loaded.web;
    let families = web.families();
    let web_type = web
        .web_type()
        .ok_or_else(|| CliError::Input("the web has no family roles".into()))?;
    let report = residuals(web, &families)?;
    let mut failures = Vec::new();
    let mut res = Map::new();
    for kind in ResidualKind::ALL {
        let Some(s) = report.kind(kind) else { continue };
        let mut v = stat_json(&s);
        let parts: Vec<Value> = report
            .residuals
            .iter()
            .filter(|r| r.kind == kind)
            .map(|r| {
                let mut p = stat_json(&r.stat);
                p["families"] = r.families.iter().map(|f| f.name()).collect();
                p
            })
            .collect();
        v["by_family"] = Value::Array(parts);
        res.insert(kind.key().into(), v);
        if let Some(x) = max_residual {
            if !(s.max <= x) {
                failures.push(format!(
                    "{} residual {:.3e} exceeds --max-residual {x:.3e} (worst {})",
                    kind.key(),
                    s.max,
                    s.worst.map_or("-".into(), |(i, j)| node_id(i, j))
                ));
            }
        }
    }
    let max_turn = report.max_turning_deg();
    if max_turn > FOLD_TURNING_LIMIT_DEG {
        let t = report
            .turning
            .iter()
            .max_by(|a, b| a.max_deg.total_cmp(&b.max_deg));
        failures.push(format!(
            "the web is folded: turning angle {max_turn:.1} deg > {FOLD_TURNING_LIMIT_DEG} deg \
             along {} at {}",
            t.map_or("-", |t| t.family.name()),
            t.and_then(|t| t.worst)
                .map_or("-".into(), |(i, j)| node_id(i, j))
        ));
    }
    let fabricable = ensure_fabricable(web);
    if let Err(e) = &fabricable {
        failures.push(e.to_string());
    }
    let detection = loaded.detection.as_ref().map(|d| {
        json!({
            "score": d.score,
            "tolerance": DETECT_RMS_TOL,
            "confident": d.confident,
            "runner_up": d.runner_up.as_ref().map(|(f, s)| json!({
                "families": families_json(f),
                "web_type": f.web_type().map(|t| t.name()),
                "score": s,
            })),
        })
    });
    if let Some(d) = &loaded.detection {
        if !d.confident {
            failures.push(format!(
                "no web type fits: best assignment {} has residual RMS {:.3e} > {DETECT_RMS_TOL}",
                d.families.describe(),
                d.score
            ));
        }
    }
    let mut turning = Map::new();
    for t in &report.turning {
        turning.insert(t.family.name().into(), Value::from(t.max_deg));
    }
    let closure = match web.closure() {
        Closure::None => Value::Null,
        Closure::I => Value::from("i"),
        Closure::J => Value::from("j"),
    };
    let doc = json!({
        "vertices": web.vertex_count(),
        "grid": {"rows": web.rows(), "cols": web.cols(), "closed": closure},
        "web_type": web_type.name(),
        "families": families_json(&families),
        "residuals": Value::Object(res),
        "max_turning_angle_deg": max_turn,
        "turning_angle_deg": Value::Object(turning),
        "mean_edge_m": report.mean_edge_m,
        "fabricable": fabricable.is_ok(),
        "refinement": web.refinement().map(|r| json!({"shifted_geodesics": r.shifted_geodesics})),
        "detection": detection,
        "warnings": loaded.warnings,
        "failures": failures,
    });
    let mut text = format!(
        "{} vertices, {} x {} grid{}, {} web ({}), mean edge {:.4} m\n",
        web.vertex_count(),
        web.rows(),
        web.cols(),
        match web.closure() {
            Closure::None => "",
            Closure::I => ", closed in i",
            Closure::J => ", closed in j",
        },
        web_type.name(),
        families.describe(),
        report.mean_edge_m
    );
    if let Some(d) = &loaded.detection {
        text.push_str(&format!(
            "  detected from residuals: score {:.3e} (tolerance {DETECT_RMS_TOL:e}){}\n",
            d.score,
            d.runner_up.as_ref().map_or(String::new(), |(f, s)| format!(
                ", next best {} at {s:.3e}",
                f.describe()
            ))
        ));
    }
    text.push_str(&report.describe());
    for w in &loaded.warnings {
        text.push_str(&format!("warning: {w}\n"));
    }
    for f in &failures {
        text.push_str(&format!("FAILED: {f}\n"));
    }
    Ok(CheckOutcome {
        json: serde_json::to_string(&doc).unwrap_or_default(),
        text,
        failures,
    })
}
