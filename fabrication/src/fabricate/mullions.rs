//! The facade's geodesic mullions and press strips: cut-list pieces from aluminium bars.

use std::collections::BTreeMap;

use crate::parts::{Grain, Hole, Part, PartKind, rectangle};
use crate::slats::{Slat, param_at_mm, slat_arc_length};
use lamella_core::Vec3;
use lamella_core::strips::Strip;

use super::pieces::{slat_part, split_points, usable_length};
use super::{G_OVERHANG_MM, joint};
use crate::FabricationError;
use crate::template::{Section, Template};

/// Where the node bolt at a feature of mullion slat `slat` crosses it: the shift along the
/// slat (mm, from the feature's place at the web node) and the place across its width (mm
/// from its centre line), and how far the bolt leans there against the profile's normal
/// (radians). The bolt runs on the node's hinge axis `axis` through `node` (up
/// to a few degrees off the web normal), and the mullion lies well off the web (on the
/// joints), so the crossing is up to several millimetres from the web node's place: found
/// by Newton on the curve parameter until the axis meets the mullion's mid-plane on the
/// section square to its centre line there.
fn node_bolt_crossing(
    strip: &Strip,
    slat: &Slat,
    t_node: f64,
    (node, axis): (Vec3, Vec3),
) -> Option<(f64, f64, f64)> {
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
    let lean = strip
        .side_frame(t)?
        .across
        .dot(&axis)
        .abs()
        .clamp(0.0, 1.0)
        .acos();
    (e.abs() < 1e-8).then(|| {
        (
            1e3 * slat_arc_length(strip, d, t_node, t),
            1e3 * across,
            lean,
        )
    })
}

/// Least radial room (mm) a leaning bolt's shank keeps to a square-drilled hole or sleeve
/// bore round it: a quarter of a millimetre, so that the bolt goes in without forcing.
const LEAN_PLAY_MM: f64 = 0.25;

/// How far (mm) from the axis of a square-drilled hole the shank of a bolt of diameter
/// `bolt_mm` reaches where it leaves a profile of depth `depth_mm`, leaning `lean` (radians)
/// against the profile's normal and crossing its mid-plane on the hole's axis: its section
/// there is an ellipse of half-width r / cos(lean), and its axis is depth/2 · tan(lean) off.
pub(super) fn leaning_shank_reach_mm(bolt_mm: f64, depth_mm: f64, lean: f64) -> f64 {
    0.5 * bolt_mm / lean.cos() + 0.5 * depth_mm * lean.tan()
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

/// How a bar piece cut straight must be bent to its place: the smallest radius (m) of its
/// centre line (three-point circles over a fifth of the piece) and how far (mm) the line
/// rises off the chord between the piece's ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarBend {
    pub radius_m: f64,
    pub rise_mm: f64,
}

/// Samples along a bend's piece, and the span of a three-point circle in samples.
const BEND_SAMPLES: usize = 41;
const BEND_WINDOW: usize = 8;

/// The bend of the piece over `[s0, s1]` (mm along mullion slat `slat`) of the line `d_mm`
/// across the strip from its curve (the mullion's centre line, or its press strip's).
fn bar_bend(strip: &Strip, slat: &Slat, d_mm: f64, [s0, s1]: [f64; 2]) -> Option<BarBend> {
    // The piece's ends on the slat (its overhang past an end node is left out).
    let (t0, t1) = (param_at_mm(strip, slat, s0), param_at_mm(strip, slat, s1));
    let pts: Vec<Vec3> = (0..BEND_SAMPLES)
        .map(|k| {
            let t = t0 + (t1 - t0) * k as f64 / (BEND_SAMPLES - 1) as f64;
            let f = strip.side_frame(t)?;
            Some(f.point + f.across * (d_mm * 1e-3))
        })
        .collect::<Option<_>>()?;
    let (a, b) = (pts[0], pts[BEND_SAMPLES - 1]);
    let chord = (b - a).try_normalize(1e-12)?;
    let rise = pts
        .iter()
        .map(|p| ((p - a) - chord * (p - a).dot(&chord)).norm())
        .fold(0.0, f64::max);
    let radius = (0..BEND_SAMPLES - 2 * BEND_WINDOW)
        .map(|i| {
            let (p, q, r) = (pts[i], pts[i + BEND_WINDOW], pts[i + 2 * BEND_WINDOW]);
            let twice_area = (q - p).cross(&(r - p)).norm();
            if twice_area > 0.0 {
                (q - p).norm() * (r - q).norm() * (r - p).norm() / (2.0 * twice_area)
            } else {
                f64::INFINITY
            }
        })
        .fold(f64::INFINITY, f64::min);
    Some(BarBend {
        radius_m: radius,
        rise_mm: rise * 1e3,
    })
}

/// Stations of the along-line table from a mullion's centre line to its press strip's.
const PRESS_TABLE_STEPS: usize = 200;

/// Distances along the press strip's own line (mm from the slat datum) of the places at
/// `s` along the mullion's centre line (the same strip parameter): the press strip lies
/// `press_d_mm` across the strip from the curve (the mullion `slat.offset_mm`), nearer the
/// centre of the mullion's bend or farther, so its length between two stations differs from
/// the mullion's by up to a few tenths of a per cent. A table at equal parameter steps,
/// interpolated; past the slat's ends at the end steps' ratio.
fn press_line(strip: &Strip, slat: &Slat, press_d_mm: f64) -> impl Fn(f64) -> f64 {
    let (dm, dp) = (slat.offset_mm * 1e-3, press_d_mm * 1e-3);
    let n = PRESS_TABLE_STEPS;
    let mut table = vec![(0.0, 0.0)];
    let (mut sm, mut sp) = (0.0, 0.0);
    for k in 1..=n {
        let a = slat.t_start + (slat.t_end - slat.t_start) * (k - 1) as f64 / n as f64;
        let b = slat.t_start + (slat.t_end - slat.t_start) * k as f64 / n as f64;
        sm += slat_arc_length(strip, dm, a, b) * 1e3;
        sp += slat_arc_length(strip, dp, a, b) * 1e3;
        table.push((sm, sp));
    }
    move |s: f64| {
        let k = table
            .partition_point(|&(m, _)| m < s)
            .clamp(1, table.len() - 1);
        let ((m0, p0), (m1, p1)) = (table[k - 1], table[k]);
        if m1 > m0 {
            p0 + (s - m0) * (p1 - p0) / (m1 - m0)
        } else {
            p0 + (s - m0)
        }
    }
}

/// The steepest slope of a bearing face against the square to a bolt on which a plain washer
/// may sit (EN 1090-2, 1/20): steeper needs a taper washer.
pub const PLAIN_WASHER_SLOPE: f64 = 1.0 / 20.0;

/// Refuses node `node` of G slat `slat` when its bolt, leaning `lean` (radians) against
/// the profile's normal, would not pass the profile's square-drilled hole of `hole_d` or
/// the crush sleeve's bore with [`LEAN_PLAY_MM`] to spare, or would lean more than a plain
/// washer on the square-cut sleeve allows ([`PLAIN_WASHER_SLOPE`]).
fn check_lean(
    t: &Template,
    slat: &Slat,
    node: &str,
    g_sec: &Section,
    hole_d: f64,
    lean: f64,
) -> Result<(), FabricationError> {
    let bolt = t.hardware.node_bolt.diameter_mm();
    if lean.tan() > PLAIN_WASHER_SLOPE {
        return Err(FabricationError::Part {
            part: slat.id.clone(),
            message: format!(
                "the M{bolt} node bolt at {node} leans {:.2}° on the {} mm profile's square-cut \
                 face: more than the 1/20 ({:.2}°) a plain washer may sit at (EN 1090-2); \
                 taper washers are needed",
                lean.to_degrees(),
                g_sec.thickness_mm,
                PLAIN_WASHER_SLOPE.atan().to_degrees()
            ),
        });
    }
    // A crush sleeve standing proud reaches that far past the face on the head's side.
    let depth = g_sec.thickness_mm + 2.0 * t.sleeve_proud_mm();
    let reach = leaning_shank_reach_mm(bolt, depth, lean);
    let sleeve = t.lamellas.g.crush_sleeve.as_ref();
    let (bore, what) = match sleeve {
        Some(s) if s.inner_diameter_mm < hole_d => (
            s.inner_diameter_mm,
            "lamellas.g.crush_sleeve.inner_diameter_mm",
        ),
        _ => (hole_d, "lamellas.g.node_hole_diameter_mm"),
    };
    if reach + LEAN_PLAY_MM > 0.5 * bore {
        return Err(FabricationError::Part {
            part: slat.id.clone(),
            message: format!(
                "the M{bolt} node bolt at {node} leans {:.2}° across the {} mm profile and \
                 reaches {reach:.2} mm from its hole's axis: a Ø{bore} mm bore ({what}) \
                 leaves it less than {LEAN_PLAY_MM} mm; Ø{:.1} mm or more is needed",
                lean.to_degrees(),
                g_sec.thickness_mm,
                2.0 * (reach + LEAN_PLAY_MM)
            ),
        });
    }
    Ok(())
}

/// The mullion pieces of G slat `slat` (section `g_sec`, holes of diameter `hole_d` at its
/// nodes, where the node bolts of `axes` (node ID → node and hinge axis) cross it) and the
/// press strips over them, pushed onto `parts`.
///
/// Both are cut from bars as long as the bar allows, butted at the same places: with
/// `lamellas.g.splice` at its fraction of a node span (near where the mullion's bending
/// changes sign) with its open joint, else midway. The press strip screws are planned along
/// the whole line, clear of the node bolts' heads and out of the spigots, and each piece
/// takes those on it (the mullion tapped, the strip drilled).
pub(super) fn mullion_pieces(
    t: &Template,
    (slat, strip): (&Slat, Option<&Strip>),
    g_sec: &Section,
    hole_d: f64,
    axes: &BTreeMap<&str, (Vec3, Vec3)>,
    parts: &mut Vec<Part>,
    bends: &mut BTreeMap<String, BarBend>,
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
    // Press strips come in the mullion's bar length. With a splice they butt where the
    // mullion does, with the same open joint, so the stack can move there; without one,
    // both butt midway.
    let press_cuts = cuts.clone();
    let butt_keep = splice.map_or(0.0, |s| s.screw_keep_mm());
    // Every node the line passes: where its bolt crosses the mullion (mm along the slat and
    // across from the centre line).
    let nodes: Vec<(f64, f64, &str)> = slat
        .features
        .iter()
        .map(|f| {
            let (ds, dy, lean) = strip
                .zip(axes.get(f.node.as_str()))
                .and_then(|(st, &a)| node_bolt_crossing(st, slat, f.t, a))
                .unwrap_or((0.0, 0.0, 0.0));
            check_lean(t, slat, &f.node, g_sec, hole_d, lean)?;
            Ok((f.s_mm + ds, dy, f.node.as_str()))
        })
        .collect::<Result<_, FabricationError>>()?;
    // The press strip's screws go into threads tapped in the mullion at the same places.
    let screw = t
        .panels
        .as_ref()
        .and_then(|g| g.glazing.as_ref())
        .and_then(|g| g.press_strip_screw.as_ref())
        .filter(|_| t.lamellas.g.press_strip_section.is_some());
    let screws_s: Vec<f64> = match screw {
        Some(sc) => {
            let keep = joint::node_head_keep_mm(t);
            // Screws are placed PRESS_SCREW_END_MM inside a stretch's ends: a stretch ending
            // at a butt is cut back so they also keep `butt_keep` from its middle.
            let back = (butt_keep - 0.5 * gap - crate::fixings::PRESS_SCREW_END_MM).max(0.0);
            let line_end = slat.length_mm + G_OVERHANG_MM;
            spans(slat, &cuts, gap)
                .into_iter()
                .map(|[a, b]| {
                    let a = if a > -G_OVERHANG_MM { a + back } else { a };
                    let b = if b < line_end { b - back } else { b };
                    [a, b]
                })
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
        if let Some(b) = strip.and_then(|st| bar_bend(st, slat, slat.offset_mm, span)) {
            bends.insert(m.id.clone(), b);
        }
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
    // The strip's own line, on the glass over the mullion (the slat plane's normal of a lying
    // strip is against the web normal when the mullions lie on the outer face): its pieces
    // are cut to that line's lengths and drilled at its distances, the places where the
    // screws and bolts, square to the mullion, pass it.
    let outward = if t.lamellas.g.on_outer_face {
        -1.0
    } else {
        1.0
    };
    let press_d = slat.offset_mm + outward * t.press_strip_above_mullion_mm(ps.thickness_mm);
    let along: Box<dyn Fn(f64) -> f64> = match strip {
        Some(st) => Box::new(press_line(st, slat, press_d)),
        None => Box::new(|s| s),
    };
    for (k, span) in spans(slat, &press_cuts, gap).into_iter().enumerate() {
        let mut p = piece(format!("{}-p{:02}", slat.strip, k + 1), span);
        // Its ends: the butt's middle (or the line's end) on the strip's line, the open
        // joint kept there.
        let end = |x: f64, toward: f64| -> f64 {
            let butt = x - toward * 0.5 * gap;
            match cuts.iter().any(|&c| (c - butt).abs() < 1e-9) {
                true => along(butt) + toward * 0.5 * gap,
                false => along(x),
            }
        };
        let [p0, p1] = [end(span[0], 1.0), end(span[1], -1.0)];
        p.kind = PartKind::PressStrip;
        p.material = ps.material.clone();
        p.thickness_mm = ps.thickness_mm;
        p.width_mm = ps.width_mm;
        p.length_mm = p1 - p0;
        p.outline = rectangle(p1 - p0, ps.width_mm);
        p.datum_x_mm = -p0;
        p.holes.clear();
        if let Some(d) = head_hole {
            // Over the node bolt, as far off the centre line as the mullion's hole.
            for &(x, dy, node) in nodes.iter().filter(|n| on(n.0, span)) {
                p.holes.push(Hole {
                    id: String::new(),
                    x_mm: along(x) - p0,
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
                    x_mm: along(x) - p0,
                    y_mm: 0.5 * ps.width_mm,
                    diameter_mm: sc.hole_mm(),
                    feature: crate::fixings::PRESS_SCREW.into(),
                });
            }
        }
        number(&mut p);
        if let Some(b) = strip.and_then(|st| bar_bend(st, slat, press_d, span)) {
            bends.insert(p.id.clone(), b);
        }
        parts.push(p);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::parts::PartKind;

    /// A node bolt leaning past 1/20 on the square-cut sleeve is refused, naming the node
    /// and asking for taper washers; at the facade's own leans (up to ~2.2°) it passes.
    #[test]
    fn a_bolt_leaning_past_a_plain_washer_is_refused() {
        let t = crate::scenario::load_template("steel-glass-facade").expect("template");
        let web = crate::pipeline::strip_web(&t).expect("web");
        let set =
            crate::pipeline::strips_and_slats(&web, Some(&t), &Default::default()).expect("strips");
        let slat = set
            .slats
            .iter()
            .find(|s| s.role.role == lamella_core::Role::G)
            .expect("a mullion");
        let g = &t.sections[&t.lamellas.g.section];
        let at = |deg: f64| super::check_lean(&t, slat, "N001-002", g, 20.0, deg.to_radians());
        assert!(at(2.2).is_ok());
        let limit = (1.0f64 / 20.0).atan().to_degrees();
        assert!(at(limit - 0.01).is_ok());
        let e = at(limit + 0.01).expect_err("refused").to_string();
        assert!(e.contains("N001-002") && e.contains("taper washers"), "{e}");
    }

    /// Every press strip screw hole of the facade, taken back from the strip's own line to
    /// the mullion's by bisection on the two lines' arc lengths (`carry_over_mm`, not the
    /// table the pieces were cut by), lands on a thread tapped in the mullion within
    /// 0.02 mm.
    #[test]
    fn press_strip_holes_are_over_the_mullions_threads() {
        let t = crate::scenario::load_template("steel-glass-facade").expect("template");
        let web = crate::pipeline::strip_web(&t).expect("web");
        let set =
            crate::pipeline::strips_and_slats(&web, Some(&t), &Default::default()).expect("strips");
        let fab = crate::fabricate::fabricate(&t, &set).expect("parts");
        let ps = t.sections["press_strip"].thickness_mm;
        let (mut judged, mut worst) = (0, 0.0f64);
        for slat in set
            .slats
            .iter()
            .filter(|s| s.role.role == lamella_core::Role::G)
        {
            let Some(strip) = set.strips.iter().find(|s| s.id == slat.strip) else {
                continue;
            };
            let mut press = slat.clone();
            press.offset_mm -= t.press_strip_above_mullion_mm(ps);
            let of = |kind: PartKind| {
                fab.parts
                    .iter()
                    .filter(move |p| p.kind == kind && p.source == slat.id)
            };
            let threads: Vec<f64> = of(PartKind::Mullion)
                .flat_map(|p| {
                    p.holes
                        .iter()
                        .filter(|h| h.feature == crate::fixings::PRESS_SCREW_TAPPED)
                        .map(move |h| h.x_mm - p.datum_x_mm)
                })
                .collect();
            for p in of(PartKind::PressStrip) {
                for h in p
                    .holes
                    .iter()
                    .filter(|h| h.feature == crate::fixings::PRESS_SCREW)
                {
                    let s = crate::slats::carry_over_mm(strip, &press, slat, h.x_mm - p.datum_x_mm);
                    let near = threads
                        .iter()
                        .map(|x| (x - s).abs())
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(near);
                    assert!(
                        near < 0.02,
                        "{}: a screw hole {near:.3} mm off its thread",
                        p.id
                    );
                    judged += 1;
                }
            }
        }
        assert!(judged > 1000, "{judged} screw holes");
        eprintln!("{judged} press strip screw holes within {worst:.4} mm of their threads");
    }
}
