//! Detection of which grid families carry which property, from residuals.
//!
//! Real webs follow different conventions (one published AAG web has geodesic rows and an
//! asymptotic diagonal), so every assignment of roles to the four families that forms a known
//! web type is measured, and the richest type whose every residual RMS stays below
//! [`DETECT_RMS_TOL`] wins; among equally rich ones the lowest score.

use crate::error::WebError;
use crate::residual::{ResidualReport, residuals};
use crate::web::{Families, Family, Role, Web, WebType};

/// Largest RMS residual (relative to the mean edge) an assignment may have to count as a fit.
///
/// Webs printed with 6 digits sit at ~1e-4…1e-3, wrong assignments at ~1e-1: 1e-2 separates
/// them with an order of magnitude on each side.
pub const DETECT_RMS_TOL: f64 = 1e-2;

/// The outcome of family detection.
#[derive(Debug, Clone)]
pub struct Detection {
    pub families: Families,
    pub web_type: WebType,
    /// Largest residual RMS of the chosen assignment.
    pub score: f64,
    /// Whether the score is below [`DETECT_RMS_TOL`].
    pub confident: bool,
    pub report: ResidualReport,
    /// The best assignment of another web type or family set, with its score.
    pub runner_up: Option<(Families, f64)>,
}

/// Every family assignment that forms `web_type`, in a fixed order.
pub fn assignments(web_type: WebType) -> Vec<Families> {
    let choices = [None, Some(Role::A), Some(Role::G)];
    let mut out = Vec::new();
    for code in 0..81usize {
        let mut f = Families::none();
        let mut c = code;
        for fam in Family::ALL {
            f.set(fam, choices[c % 3]);
            c /= 3;
        }
        if f.web_type() == Some(web_type) {
            out.push(f);
        }
    }
    out
}

/// Measures every candidate assignment of the given types (all known types when `only` is
/// `None`) and picks the best. Assignments without any measurable vertex for one of their
/// residuals (a grid too thin for that family) are skipped.
pub fn detect(web: &Web, only: Option<WebType>) -> Result<Detection, WebError> {
    let types: Vec<WebType> = match only {
        Some(t) => vec![t],
        None => WebType::ALL.to_vec(),
    };
    let mut scored: Vec<(Families, WebType, f64, ResidualReport)> = Vec::new();
    for t in types {
        for fams in assignments(t) {
            let report = residuals(web, &fams)?;
            if report.residuals.iter().any(|r| r.stat.count == 0) {
                continue;
            }
            let score = report.max_rms();
            if score.is_finite() {
                scored.push((fams, t, score, report));
            }
        }
    }
    let family_count = |f: &Families| f.assigned().len();
    // Accepted fits first, richer first, then lower score; stable in the enumeration order.
    scored.sort_by(|a, b| {
        let ok_a = a.2 <= DETECT_RMS_TOL;
        let ok_b = b.2 <= DETECT_RMS_TOL;
        ok_b.cmp(&ok_a)
            .then_with(|| {
                if ok_a && ok_b {
                    family_count(&b.0).cmp(&family_count(&a.0))
                } else {
                    std::cmp::Ordering::Equal
                }
            })
            .then_with(|| a.2.total_cmp(&b.2))
    });
    let mut it = scored.into_iter();
    let Some((families, web_type, score, report)) = it.next() else {
        return Err(WebError::Families(
            "no family assignment can be measured on this grid (too few vertices)".into(),
        ));
    };
    let runner_up = it.next().map(|c| (c.0, c.2));
    Ok(Detection {
        families,
        web_type,
        score,
        confident: score <= DETECT_RMS_TOL,
        report,
        runner_up,
    })
}
