//! The facade's geodesic mullions and press strips: cut-list pieces from aluminium bars.

use std::collections::BTreeMap;

use crate::parts::{Grain, Hole, Part, PartKind, rectangle};
use crate::slats::{Slat, slat_arc_length};
use lamella_core::Vec3;
use lamella_core::strips::Strip;

use super::pieces::{slat_part, split_points, usable_length};
use super::{G_OVERHANG_MM, joint};
use crate::FabricationError;
use crate::template::{Section, Template};

/// Where the node bolt at a feature of mullion slat `slat` crosses it: the shift along the
/// slat (mm, from the feature's place at the web node) and the place across its width (mm
/// from its centre line). The bolt runs on the node's hinge axis `axis` through `node` (up
/// to a few degrees off the web normal), and the mullion lies well off the web (on the
/// joints), so the crossing is up to several millimetres from the web node's place: found
/// by Newton on the curve parameter until the axis meets the mullion's mid-plane on the
/// section square to its centre line there.
fn node_bolt_crossing(
    strip: &Strip,
    slat: &Slat,
    t_node: f64,
    (node, axis): (Vec3, Vec3),
) -> Option<(f64, f64)> {
    let d = slat.offset_mm * 1e-3;
    let at = |t: f64| -> Option<(Vec3, f64, f64)> {
        let f = strip.side_frame(t)?;
        let centre = f.point + f.across * d;
        let along_axis = axis.dot(&f.across);
        if along_axis.abs() < 1e-6 {
            return None;
        }
        let q = node + axis * ((centre - node).dot(&f.across) / along_axis);
        Some((
            centre,
            (q - centre).dot(&f.t),
            (q - centre).dot(&f.width_dir),
        ))
    };
    let mut t = t_node;
    for _ in 0..30 {
        let (c0, e, _) = at(t)?;
        if e.abs() < 1e-10 {
            break;
        }
        // Metres of the mullion's centre line per unit parameter, by a short difference.
        let h = 1e-6 * (1.0 + t.abs());
        let (c1, _, _) = at(t + h)?;
        let speed = (c1 - c0).norm() / h;
        if !(speed > 0.0) {
            return None;
        }
        t += e / speed;
    }
    let (_, e, across) = at(t)?;
    (e.abs() < 1e-8).then(|| (1e3 * slat_arc_length(strip, d, t_node, t), 1e3 * across))
}

/// Where a line of pieces cut at `cuts` (butt centres, mm along the slat) with an open
/// joint of `gap` runs from and to: each piece's `[start, end]`, from the overhang before
/// the first node to the one after the last.
fn spans(slat: &Slat, cuts: &[f64], gap: f64) -> Vec<[f64; 2]> {
    let mut ends = vec![-G_OVERHANG_MM];
    for &c in cuts {
        ends.push(c - 0.5 * gap);
        ends.push(c + 0.5 * gap);
    }
    ends.push(slat.length_mm + G_OVERHANG_MM);
    ends.chunks(2).map(|w| [w[0], w[1]]).collect()
}

/// The mullion pieces of G slat `slat` (section `g_sec`, holes of diameter `hole_d` at its
/// nodes, where the node bolts of `axes` (node ID → node and hinge axis) cross it) and the
/// press strips over them, pushed onto `parts`.
///
/// Both are cut from bars as long as the bar allows. With `lamellas.g.splice` the mullion's
/// butts fall at its fraction of a node span (near where the mullion's bending changes sign)
/// with the open joint between the ends, and the press strips' butts midway, away from
/// them; without it both butt midway. The press strip screws are planned along the whole
/// line, clear of the node bolts' heads and of every butt of either, and each piece takes
/// those on it (the mullion tapped, the strip drilled).
pub(super) fn mullion_pieces(
    t: &Template,
    (slat, strip): (&Slat, Option<&Strip>),
    g_sec: &Section,
    hole_d: f64,
    axes: &BTreeMap<&str, (Vec3, Vec3)>,
    parts: &mut Vec<Part>,
) -> Result<(), FabricationError> {
    let usable = usable_length(t, &g_sec.material, g_sec.thickness_mm).ok_or_else(|| {
        FabricationError::Part {
            part: slat.id.clone(),
            message: format!("no {} bar {} mm thick", g_sec.material, g_sec.thickness_mm),
        }
    })?;
    let splice = t.lamellas.g.splice.as_ref();
    let (gap, at) = splice.map_or((0.0, 0.5), |s| (s.gap_mm, s.at_fraction));
    let split = |at: f64| {
        split_points(slat, [G_OVERHANG_MM; 2], usable, gap, 0.0, at).ok_or_else(|| {
            FabricationError::Part {
                part: slat.id.clone(),
                message: format!(
                    "{:.0} mm cannot be cut between its nodes into {} bars of {usable:.0} mm",
                    slat.length_mm + 2.0 * G_OVERHANG_MM,
                    g_sec.material
                ),
            }
        })
    };
    let cuts = split(at)?;
    // Press strips come in the mullion's bar length.
    let press_cuts = split(0.5)?;
    // Every node the line passes: where its bolt crosses the mullion (mm along the slat and
    // across from the centre line).
    let nodes: Vec<(f64, f64, &str)> = slat
        .features
        .iter()
        .map(|f| {
            let (ds, dy) = strip
                .zip(axes.get(f.node.as_str()))
                .and_then(|(st, &a)| node_bolt_crossing(st, slat, f.t, a))
                .unwrap_or((0.0, 0.0));
            (f.s_mm + ds, dy, f.node.as_str())
        })
        .collect();
    // The press strip's screws go into threads tapped in the mullion at the same places.
    let screw = t
        .panels
        .as_ref()
        .and_then(|g| g.glazing.as_ref())
        .and_then(|g| g.press_strip_screw.as_ref())
        .filter(|_| t.lamellas.g.press_strip_section.is_some());
    let screws_s: Vec<f64> = match screw {
        Some(sc) => {
            let mut butts: Vec<f64> = cuts.iter().chain(&press_cuts).copied().collect();
            butts.sort_by(f64::total_cmp);
            butts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
            let keep = joint::node_head_keep_mm(t);
            spans(slat, &butts, gap)
                .into_iter()
                .flat_map(|[a, b]| {
                    let here: Vec<f64> = nodes.iter().map(|n| n.0 - a).collect();
                    sc.places(b - a, &here, keep)
                        .into_iter()
                        .map(move |x| x + a)
                })
                .collect()
        }
        None => Vec::new(),
    };
    let number = |p: &mut Part| {
        p.holes.sort_by(|a, b| a.x_mm.total_cmp(&b.x_mm));
        let id = p.id.clone();
        for (k, h) in p.holes.iter_mut().enumerate() {
            h.id = format!("{id}-H{:02}", k + 1);
        }
    };
    let piece = |id: String, [s0, s1]: [f64; 2]| {
        let mut m = slat_part(
            id,
            slat,
            &g_sec.material,
            0.0,
            s1 - s0,
            [0.0, 0.0],
            PartKind::Mullion,
            Grain::Free,
        );
        m.nested = false;
        m.thickness_mm = g_sec.thickness_mm;
        m.datum_x_mm = -s0;
        m.span_s_mm = Some([s0, s1]);
        m
    };
    let on = |x: f64, [s0, s1]: [f64; 2]| x > s0 && x < s1;
    for (k, span) in spans(slat, &cuts, gap).into_iter().enumerate() {
        let mut m = piece(format!("{}-m{:02}", slat.strip, k + 1), span);
        for &(x, dy, node) in nodes.iter().filter(|n| on(n.0, span)) {
            m.holes.push(Hole {
                id: String::new(),
                x_mm: x - span[0],
                y_mm: 0.5 * slat.width_mm + dy,
                diameter_mm: hole_d,
                feature: node.to_string(),
            });
        }
        if let Some(sc) = screw {
            let tap = sc.tap_drill_mm()?;
            for &x in screws_s.iter().filter(|&&x| on(x, span)) {
                m.holes.push(Hole {
                    id: String::new(),
                    x_mm: x - span[0],
                    y_mm: 0.5 * slat.width_mm,
                    diameter_mm: tap,
                    feature: crate::fixings::PRESS_SCREW_TAPPED.into(),
                });
            }
        }
        number(&mut m);
        parts.push(m);
    }
    let Some(ps) = &t.lamellas.g.press_strip_section else {
        return Ok(());
    };
    let ps = t
        .sections
        .get(ps)
        .ok_or_else(|| FabricationError::UnknownSection {
            section: ps.to_string(),
        })?;
    // Over a node joint the press strip clears the node bolt's head.
    let head_hole =
        joint::press_strip_hole_mm(t).filter(|_| t.joint.is_some() && t.lamellas.g.on_outer_face);
    for (k, span) in spans(slat, &press_cuts, gap).into_iter().enumerate() {
        let mut p = piece(format!("{}-p{:02}", slat.strip, k + 1), span);
        p.kind = PartKind::PressStrip;
        p.material = ps.material.clone();
        p.thickness_mm = ps.thickness_mm;
        p.width_mm = ps.width_mm;
        p.outline = rectangle(span[1] - span[0], ps.width_mm);
        p.holes.clear();
        if let Some(d) = head_hole {
            // Over the node bolt, as far off the centre line as the mullion's hole.
            for &(x, dy, node) in nodes.iter().filter(|n| on(n.0, span)) {
                p.holes.push(Hole {
                    id: String::new(),
                    x_mm: x - span[0],
                    y_mm: 0.5 * ps.width_mm + dy,
                    diameter_mm: d,
                    feature: node.to_string(),
                });
            }
        }
        // Screwed to the mullion between the glass edges, clear of the node bolts' heads.
        if let Some(sc) = screw {
            for &x in screws_s.iter().filter(|&&x| on(x, span)) {
                p.holes.push(Hole {
                    id: String::new(),
                    x_mm: x - span[0],
                    y_mm: 0.5 * ps.width_mm,
                    diameter_mm: sc.hole_mm(),
                    feature: crate::fixings::PRESS_SCREW.into(),
                });
            }
        }
        number(&mut p);
        parts.push(p);
    }
    Ok(())
}
