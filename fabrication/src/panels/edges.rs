//! What each edge of a glass panel's cut outline is: clamped on a mullion, an end joint
//! across the panel (sealed, over a beam), or a short cut at a corner (a clip or a cut back
//! for a node bolt). The glazier edge-works and sets the panel by it; the book draws it and
//! the panel's DXF names it.

use super::{PanelInfo, corner_indices};
use crate::validate::point_segment_distance;

/// Edges shorter than this (mm) between two corners are corner cuts.
pub const CUT_EDGE_MAX_MM: f64 = 60.0;

/// The role of one outline edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeRole {
    /// Clamped on the mullion of the panel's side 0 or 1 (`PanelInfo::mullions`).
    Mullion(usize),
    /// An end joint across the panel.
    End,
    /// A short cut at a corner.
    Cut,
}

/// One edge of the outline between two corners (outline indices `from` → `to`).
#[derive(Debug, Clone, PartialEq)]
pub struct PanelEdge {
    pub from: usize,
    pub to: usize,
    /// Its outline points from corner to corner (mm).
    pub run: Vec<[f64; 2]>,
    pub length_mm: f64,
    /// The point of the run halfway by count (the chord's middle for a straight edge).
    pub mid: [f64; 2],
    pub role: EdgeRole,
}

/// Distance from `p` to the polyline `line` (in `p`'s units).
pub(crate) fn to_polyline(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    line.windows(2)
        .map(|w| point_segment_distance(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// The edges of outline `q` (mm, the panel's flat frame) between its corners, each with its
/// role: by its length, then by which of the panel's developed grid lines (its two mullion
/// sides, its two ends) its middle lies nearest.
pub fn panel_edges(q: &[[f64; 2]], info: &PanelInfo) -> Vec<PanelEdge> {
    let n = q.len();
    let corners = corner_indices(q);
    if n < 3 || corners.is_empty() {
        return Vec::new();
    }
    let cols = info.grid_cols.max(1);
    let f = &info.grid_flat_mm;
    let rows = f.len() / cols;
    let col = |j: usize| -> Vec<[f64; 2]> { (0..rows).map(|k| f[k * cols + j]).collect() };
    let row = |k: usize| -> Vec<[f64; 2]> { (0..cols).map(|j| f[k * cols + j]).collect() };
    let lines = [col(0), col(cols - 1), row(0), row(rows.saturating_sub(1))];
    let mut out = Vec::with_capacity(corners.len());
    for (i, &from) in corners.iter().enumerate() {
        let to = corners[(i + 1) % corners.len()];
        let mut run = vec![q[from]];
        let mut k = from;
        while k != to {
            k = (k + 1) % n;
            run.push(q[k]);
        }
        let length_mm: f64 = run
            .windows(2)
            .map(|s| (s[1][0] - s[0][0]).hypot(s[1][1] - s[0][1]))
            .sum();
        let mid = if run.len() == 2 {
            [0.5 * (run[0][0] + run[1][0]), 0.5 * (run[0][1] + run[1][1])]
        } else {
            run[run.len() / 2]
        };
        let near = |l: &[[f64; 2]]| to_polyline(mid, l);
        let role = if length_mm < CUT_EDGE_MAX_MM {
            EdgeRole::Cut
        } else if near(&lines[0]).min(near(&lines[1])) < near(&lines[2]).min(near(&lines[3])) {
            EdgeRole::Mullion(usize::from(near(&lines[1]) < near(&lines[0])))
        } else {
            EdgeRole::End
        };
        out.push(PanelEdge {
            from,
            to,
            run,
            length_mm,
            mid,
            role,
        });
    }
    out
}
