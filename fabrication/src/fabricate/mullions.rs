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

/// The mullion pieces of G slat `slat` (section `g_sec`, holes of diameter `hole_d` at its
/// nodes, where the node bolts of `axes` (node ID → node and hinge axis) cross it) and the
/// press strips over them, pushed onto `parts`.
pub(super) fn mullion_pieces(
    t: &Template,
    (slat, strip): (&Slat, Option<&Strip>),
    g_sec: &Section,
    hole_d: f64,
    axes: &BTreeMap<&str, (Vec3, Vec3)>,
    parts: &mut Vec<Part>,
) -> Result<(), FabricationError> {
    // Facade mullions and press strips: cut list pieces as long as the bar allows,
    // butted midway between nodes, drilled at every node they pass; past a line's end
    // node they run on by the overhang so its hole keeps its edge distance.
    let usable = usable_length(t, &g_sec.material, g_sec.thickness_mm).ok_or_else(|| {
        FabricationError::Part {
            part: slat.id.clone(),
            message: format!("no {} bar {} mm thick", g_sec.material, g_sec.thickness_mm),
        }
    })?;
    let over = [G_OVERHANG_MM; 2];
    let cuts =
        split_points(slat, over, usable, 0.0, 0.0).ok_or_else(|| FabricationError::Part {
            part: slat.id.clone(),
            message: format!(
                "{:.0} mm cannot be cut between its nodes into {} bars of {usable:.0} mm",
                slat.length_mm + 2.0 * G_OVERHANG_MM,
                g_sec.material
            ),
        })?;
    let mut bounds = vec![-over[0]];
    bounds.extend(cuts.iter().copied());
    bounds.push(slat.length_mm + over[1]);
    for (k, w) in bounds.windows(2).enumerate() {
        let (s0, s1) = (w[0], w[1]);
        let len = s1 - s0;
        let id = format!("{}-m{:02}", slat.strip, k + 1);
        let mut m = slat_part(
            id.clone(),
            slat,
            &g_sec.material,
            0.0,
            len,
            [0.0, 0.0],
            PartKind::Mullion,
            Grain::Free,
        );
        m.nested = false;
        m.thickness_mm = g_sec.thickness_mm;
        m.datum_x_mm = -s0;
        m.span_s_mm = Some([s0, s1]);
        let inside = slat.features.iter().filter(|f| f.s_mm > s0 && f.s_mm < s1);
        for (h, f) in inside.enumerate() {
            let (ds, dy) = strip
                .zip(axes.get(f.node.as_str()))
                .and_then(|(st, &a)| node_bolt_crossing(st, slat, f.t, a))
                .unwrap_or((0.0, 0.0));
            m.holes.push(Hole {
                id: format!("{id}-H{:02}", h + 1),
                x_mm: f.s_mm - s0 + ds,
                y_mm: 0.5 * slat.width_mm + dy,
                diameter_mm: hole_d,
                feature: f.node.clone(),
            });
        }
        let strip_part = m.clone();
        // The press strip's screws go into threads tapped in the mullion at the same places.
        let screw = t
            .panels
            .as_ref()
            .and_then(|g| g.glazing.as_ref())
            .and_then(|g| g.press_strip_screw.as_ref())
            .filter(|_| t.lamellas.g.press_strip_section.is_some());
        let nodes_mm: Vec<f64> = m.holes.iter().map(|h| h.x_mm).collect();
        let screws_mm = match screw {
            Some(sc) => sc.places(len, &nodes_mm, joint::node_head_keep_mm(t)),
            None => Vec::new(),
        };
        if let Some(sc) = screw {
            let tap = sc.tap_drill_mm()?;
            for &x in &screws_mm {
                m.holes.push(Hole {
                    id: String::new(),
                    x_mm: x,
                    y_mm: 0.5 * slat.width_mm,
                    diameter_mm: tap,
                    feature: crate::fixings::PRESS_SCREW_TAPPED.into(),
                });
            }
            m.holes.sort_by(|a, b| a.x_mm.total_cmp(&b.x_mm));
            for (k, h) in m.holes.iter_mut().enumerate() {
                h.id = format!("{id}-H{:02}", k + 1);
            }
        }
        parts.push(m);
        let m = strip_part;
        if let Some(ps) = &t.lamellas.g.press_strip_section {
            let ps = t
                .sections
                .get(ps)
                .ok_or_else(|| FabricationError::UnknownSection {
                    section: ps.to_string(),
                })?;
            let mut p = m;
            p.id = format!("{}-p{:02}", slat.strip, k + 1);
            p.kind = PartKind::PressStrip;
            p.material = ps.material.clone();
            p.thickness_mm = ps.thickness_mm;
            p.width_mm = ps.width_mm;
            p.outline = rectangle(len, ps.width_mm);
            // Over a node joint the press strip clears the node bolt's head.
            let head_hole = joint::press_strip_hole_mm(t)
                .filter(|_| t.joint.is_some() && t.lamellas.g.on_outer_face);
            match head_hole {
                Some(d) => {
                    for h in &mut p.holes {
                        // Over the node bolt, as far off the centre line as the mullion's hole.
                        h.diameter_mm = d;
                        h.y_mm = 0.5 * ps.width_mm + (h.y_mm - 0.5 * slat.width_mm);
                    }
                }
                None => p.holes.clear(),
            }
            // Screwed to the mullion between the glass edges, clear of the node bolts' heads.
            if let Some(screw) = screw {
                for &x in &screws_mm {
                    p.holes.push(Hole {
                        id: String::new(),
                        x_mm: x,
                        y_mm: 0.5 * ps.width_mm,
                        diameter_mm: screw.hole_mm(),
                        feature: crate::fixings::PRESS_SCREW.into(),
                    });
                }
                p.holes.sort_by(|a, b| a.x_mm.total_cmp(&b.x_mm));
            }
            let id = p.id.clone();
            for (k, h) in p.holes.iter_mut().enumerate() {
                h.id = format!("{id}-H{:02}", k + 1);
            }
            parts.push(p);
        }
    }
    Ok(())
}
