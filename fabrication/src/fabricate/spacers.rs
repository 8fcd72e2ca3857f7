//! The level spacers of a double-lamella system: squares on the node axes between the two A
//! levels, in the layer the lying (G and edge) slats pass through.
//!
//! The lying slats pass beside the nodes (the geodesics are shifted by half a grid), so a
//! spacer as wide as the A section (80 mm) reaches into them with its corners. Each spacer is
//! turned with its sides along the lying slat passing nearest, and all are cut to one square
//! that keeps a clearance from every lying slat's edge at every node.

use std::collections::BTreeMap;

use lamella_core::Vec3;
use lamella_core::strips::{LinePoint, Strip};

use crate::pipeline::StripSet;

/// Clearance from a spacer's side to the nearest lying slat's edge (mm).
pub const CLEARANCE_MM: f64 = 2.0;

/// Spacer sides are cut to a multiple of this (mm).
const STEP_MM: f64 = 5.0;

/// The least side of a spacer (mm): it must bear on the edges of both A levels' twins where
/// they cross under it. Where a lying slat passes nearer a node than that leaves room for,
/// the build warns.
pub const MIN_SIDE_MM: f64 = 40.0;

/// Samples per strip of the coarse search for its point nearest a node.
const SAMPLES: usize = 400;

/// A lying slat passing one node's axis: the unit direction it runs in there (square to the
/// axis) and how far its nearer edge lies from the axis across that direction (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passing {
    pub along: Vec3,
    pub edge_m: f64,
}

/// Lying slats whose edge passes further from a node's axis than this (metres) cannot reach
/// its spacer.
const REACH_M: f64 = 0.1;

/// For each node of `nodes`, the lying slats of `set` passing its axis within [`REACH_M`],
/// nearest first, measured in the plane square to the axis: the strip's centre curve less
/// half its slats' width. A strip that passes through the node itself (an edge lamella at
/// its own node) is left out.
pub fn lying_near(set: &StripSet, nodes: &[&LinePoint]) -> BTreeMap<String, Vec<Passing>> {
    let lying: Vec<(&Strip, f64)> = set
        .strips
        .iter()
        .filter(|s| s.line.role == lamella_core::Role::G)
        .filter_map(|s| {
            let w = set.slats.iter().find(|sl| sl.strip == s.id)?.width_mm * 1e-3;
            Some((s, 0.5 * w))
        })
        .collect();
    let mut out = BTreeMap::new();
    for p in nodes {
        let n = p.normal.normalize();
        let across = |q: Vec3| {
            let r = q - p.position;
            r - n * r.dot(&n)
        };
        let mut near: Vec<Passing> = Vec::new();
        for (s, half) in &lying {
            if s.line.nodes.iter().any(|q| q.id == p.id) {
                continue;
            }
            let c = &s.curve.spline;
            let u = &s.curve.node_params;
            let (t0, t1) = (u[0], u[u.len() - 1]);
            let at = |k: usize| t0 + (t1 - t0) * k as f64 / SAMPLES as f64;
            let k = (0..=SAMPLES)
                .min_by(|&a, &b| {
                    across(c.point(at(a)))
                        .norm()
                        .total_cmp(&across(c.point(at(b))).norm())
                })
                .unwrap_or(0);
            // Golden-section search in the bracket around the nearest sample.
            let (mut lo, mut hi) = (at(k.saturating_sub(1)), at((k + 1).min(SAMPLES)));
            for _ in 0..60 {
                let (m1, m2) = (lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo));
                if across(c.point(m1)).norm() < across(c.point(m2)).norm() {
                    hi = m2;
                } else {
                    lo = m1;
                }
            }
            let t = 0.5 * (lo + hi);
            let d = across(c.point(t)).norm();
            let tan = c.derivs(t, false)[1];
            let Some(along) = (tan - n * tan.dot(&n)).try_normalize(1e-12) else {
                continue;
            };
            let edge_m = d - half;
            if edge_m < REACH_M {
                near.push(Passing { along, edge_m });
            }
        }
        near.sort_by(|a, b| a.edge_m.total_cmp(&b.edge_m));
        out.insert(p.id.clone(), near);
    }
    out
}

/// How far a square of side 1 with sides along `along` reaches across `other`'s direction
/// from its centre.
fn reach(along: Vec3, other: Vec3) -> f64 {
    let c = along.dot(&other).abs().min(1.0);
    0.5 * (c + (1.0 - c * c).sqrt())
}

/// The largest side (mm) a square spacer at each node may have, turned along its nearest
/// lying slat, to clear every lying slat there by [`CLEARANCE_MM`].
fn fits_mm(near: &BTreeMap<String, Vec<Passing>>) -> BTreeMap<&str, f64> {
    near.iter()
        .filter_map(|(id, ps)| {
            let along = ps.first()?.along;
            let f = ps
                .iter()
                .map(|p| (p.edge_m * 1e3 - CLEARANCE_MM) / reach(along, p.along))
                .fold(f64::INFINITY, f64::min);
            Some((id.as_str(), f))
        })
        .collect()
}

/// The side of the square spacer (mm): the section's width where that clears every lying
/// slat at every node, else the largest multiple of [`STEP_MM`] that does, but at least
/// [`MIN_SIDE_MM`].
pub fn side_mm(width_mm: f64, near: &BTreeMap<String, Vec<Passing>>) -> f64 {
    let fits = fits_mm(near).into_values().fold(f64::INFINITY, f64::min);
    match fits >= width_mm {
        true => width_mm,
        false => ((fits / STEP_MM).floor() * STEP_MM).max(MIN_SIDE_MM),
    }
}

/// The level spacers at the nodes `ids` of `set` but the edge nodes `edge`: their side (mm,
/// from the section's `width_mm`), per node the direction their sides run in (along the
/// nearest lying slat; none where no lying slat passes near), and a warning naming the nodes
/// where the side still reaches a lying slat.
pub fn plan(
    set: &StripSet,
    ids: &std::collections::BTreeSet<String>,
    edge: &std::collections::BTreeSet<String>,
    width_mm: f64,
) -> (f64, BTreeMap<String, [f64; 3]>, Option<String>) {
    let mut points: BTreeMap<&str, &LinePoint> = BTreeMap::new();
    for s in set
        .strips
        .iter()
        .filter(|s| s.line.role == lamella_core::Role::A)
    {
        for p in &s.line.nodes {
            if ids.contains(&p.id) && !edge.contains(&p.id) {
                points.entry(p.id.as_str()).or_insert(p);
            }
        }
    }
    let nodes: Vec<&LinePoint> = points.into_values().collect();
    let near = lying_near(set, &nodes);
    let along = near
        .iter()
        .filter_map(|(id, ps)| Some((id.clone(), ps.first()?.along.into())))
        .collect();
    let side = side_mm(width_mm, &near);
    let fits = fits_mm(&near);
    let short: Vec<(&str, f64)> = fits.into_iter().filter(|(_, f)| *f < side).collect();
    let warning = short
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, f)| {
            format!(
                "{} nodes where a lying slat passes too near for the {side:.0} mm level spacer \
                 (at {id} a spacer clearing it by {CLEARANCE_MM} mm could be {:.1} mm): the \
                 spacer reaches into the slat there and needs a notch",
                short.len(),
                f.max(0.0)
            )
        });
    (side, along, warning)
}

/// The level spacer part of `t`'s system (cut from section `ss`, bored `hole_d` for the node
/// bolt, labelled `label_h` high), one at every node of `nodes` but the edge nodes, and the
/// direction of its sides at each (see [`plan`]), and the warning where it reaches a lying
/// slat.
pub(super) fn part(
    t: &crate::template::Template,
    set: &StripSet,
    ss: &crate::template::Section,
    (nodes, edge): (
        &std::collections::BTreeSet<String>,
        &std::collections::BTreeSet<String>,
    ),
    (hole_d, label_h): (f64, f64),
) -> (
    crate::parts::Part,
    BTreeMap<String, [f64; 3]>,
    Option<String>,
) {
    let (side, along, warning) = plan(set, nodes, edge, ss.width_mm);
    let grained = t
        .materials
        .get(&ss.material)
        .is_some_and(|m| m.kind.is_grained());
    let mut p = super::pieces::block_part(
        format!("{}-SPC", t.scenario.id_prefix),
        crate::parts::PartKind::Spacer,
        &ss.material,
        ss.thickness_mm,
        side,
        side,
        nodes.iter().filter(|n| !edge.contains(*n)).count() as u32,
        match grained {
            true => crate::parts::Grain::AlongX,
            false => crate::parts::Grain::Free,
        },
    );
    p.holes.push(crate::parts::Hole {
        id: format!("{}-H01", p.id),
        x_mm: 0.5 * side,
        y_mm: 0.5 * side,
        diameter_mm: hole_d,
        feature: "node".into(),
    });
    super::pieces::label(&mut p, label_h);
    (p, along, warning)
}
