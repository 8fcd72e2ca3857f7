//! What the site needs besides the parts: where every node is, which lamellas meet there, the
//! lamellas' centre lines for the key plan and elevations, and the order the structure goes
//! up in.
//!
//! The order follows the erection strategy of asymptotic gridshells: the two A families form a
//! scissor grid that is assembled first (flat where its joints let it turn) and brought into
//! shape; the geodesic family is threaded or attached after and locks the shape. What each
//! stage does depends on the construction system (double lamellas with blocks, segmented
//! beams with node joints, or single lamellas in half-laps).

use std::collections::BTreeMap;

use lamella_core::{Role, Vec3};

use crate::fabricate::Fabrication;
use crate::pipeline::StripSet;

/// A point where lamellas meet (or a lamella ends): its ID, position (metres) and the
/// lamellas (strip IDs) through it.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeRow {
    pub id: String,
    pub position_m: Vec3,
    pub lamellas: Vec<String>,
}

/// One lamella for the drawings: its ID, family label (`A1`, `A2`, `G`, `E` for an edge
/// lamella), level, and its centre line through its nodes (metres).
#[derive(Debug, Clone, PartialEq)]
pub struct LamellaPath {
    pub id: String,
    pub family: String,
    pub level: String,
    pub points_m: Vec<Vec3>,
}

/// One stage of the assembly: what is done, and the lamellas it takes in the order they go
/// in (empty for a stage that adds none).
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    pub action: String,
    pub lamellas: Vec<String>,
}

/// The erection data of a package.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Erection {
    /// Every node, sorted by ID.
    pub nodes: Vec<NodeRow>,
    /// Every lamella, in strip order.
    pub lamellas: Vec<LamellaPath>,
    pub stages: Vec<Stage>,
    /// The set-out of the jigs the double A lamellas are glued in (none without twins).
    pub jigs: Vec<crate::jigs::JigPoint>,
}

/// The nodes of `set`: every point of a strip's line (its nodes and its mid-grid points) that
/// two or more strips share, with those strips, where the standing (A) slats have them: a node where an A curve
/// passes it, a mid-grid point where the A curve is between its nodes (the bolt hole's
/// place, which on a rough web is not the web's edge midpoint). Lying (G) lines may run on
/// levels off the web (single lamellas): where no A line passes, the mean of all lines'.
pub fn nodes(set: &StripSet) -> Vec<NodeRow> {
    // Per ID: sums and counts of the A lines' points and of all, and the strips.
    type Acc = (Vec3, usize, Vec3, usize, Vec<String>);
    let mut by_id: BTreeMap<&str, Acc> = BTreeMap::new();
    for s in &set.strips {
        let standing = s.line.role == Role::A;
        let mids = s.line.between.iter().zip(&s.curve.mid_params);
        let points = s
            .line
            .nodes
            .iter()
            .map(|p| (p, p.position))
            .chain(mids.filter_map(|(p, &t)| p.as_ref().map(|p| (p, s.curve.spline.point(t)))));
        for (p, at) in points {
            let e = by_id.entry(p.id.as_str()).or_insert((
                Vec3::zeros(),
                0,
                Vec3::zeros(),
                0,
                Vec::new(),
            ));
            if standing {
                e.0 += at;
                e.1 += 1;
            }
            e.2 += at;
            e.3 += 1;
            if !e.4.contains(&s.id) {
                e.4.push(s.id.clone());
            }
        }
    }
    // Where a lamella only ends or passes alone nothing is joined: not a node to set out.
    by_id
        .into_iter()
        .filter(|(_, acc)| acc.4.len() >= 2)
        .map(|(id, (a, na, all, n, mut lamellas))| {
            lamellas.sort();
            NodeRow {
                id: id.to_string(),
                position_m: if na > 0 {
                    a / na as f64
                } else {
                    all / n as f64
                },
                lamellas,
            }
        })
        .collect()
}

/// Family label and level of every strip, from its first slat.
fn families(set: &StripSet) -> BTreeMap<&str, (String, String)> {
    let mut out = BTreeMap::new();
    for sl in &set.slats {
        out.entry(sl.strip.as_str()).or_insert_with(|| {
            let r = &sl.role;
            let family = match (r.role, r.edge) {
                (_, true) => "E".to_string(),
                (Role::A, false) => format!("A{}", r.family_rank + 1),
                (Role::G, false) => "G".to_string(),
            };
            (family, sl.level.clone())
        });
    }
    out
}

/// The lamellas with their family, level and centre line.
pub fn lamellas(set: &StripSet) -> Vec<LamellaPath> {
    let fam = families(set);
    set.strips
        .iter()
        .map(|s| {
            let (family, level) = fam.get(s.id.as_str()).cloned().unwrap_or_default();
            LamellaPath {
                id: s.id.clone(),
                family,
                level,
                points_m: s.line.nodes.iter().map(|p| p.position).collect(),
            }
        })
        .collect()
}

/// The assembly stages for what `fab` is built of.
/// `glued` is [`glued_ratio`].
pub fn stages(fab: &Fabrication, paths: &[LamellaPath], glued: Option<f64>) -> Vec<Stage> {
    // Lamellas glued curved in their jigs can neither lie flat nor turn as a scissor grid:
    // they are set in place on shoring.
    let curved = glued.is_some() && !fab.blocks.is_empty();
    let of = |f: &str| -> Vec<String> {
        paths
            .iter()
            .filter(|p| p.family == f)
            .map(|p| p.id.clone())
            .collect()
    };
    let level = |f: &str| {
        let code = paths
            .iter()
            .find(|p| p.family == f)
            .map(|p| p.level.as_str());
        match code {
            Some("B") => "bottom",
            Some("T") => "top",
            Some("C") => "centred",
            _ => "its",
        }
    };
    let both_a: Vec<String> = of("A1").into_iter().chain(of("A2")).collect();
    let stage = |action: String, lamellas: Vec<String>| Stage { action, lamellas };
    let mut out = Vec::new();
    if fab.single.is_some() {
        out.push(stage(
            "Slot the A slats of both families together at their half-laps (saddles.csv lists \
             the slots), on the ground where the crossings can turn, else in place"
                .into(),
            both_a,
        ));
        out.push(stage(
            "Bring the A grid into its shape and set it on its supports; check it against \
             nodes.csv"
                .into(),
            Vec::new(),
        ));
        out.push(stage(
            "Set the saddles on the A crossings and bolt the G lamellas into them; this \
             locks the shape"
                .into(),
            of("G"),
        ));
    } else if fab.joint.is_some() {
        out.push(stage(
            "Bolt the two strips of every beam segment together over their spacers".into(),
            both_a,
        ));
        out.push(stage(
            "Set out the node joints at the positions in nodes.csv: ears and sleeves held \
             on a temporary pin in the node bolt's hole (the node bolt also clamps the \
             mullion, so it goes in at the mullion stage); prop each joint until its beams \
             are bolted"
                .into(),
            Vec::new(),
        ));
        for f in ["A1", "A2"] {
            out.push(stage(
                format!(
                    "Bolt the beam segments of family {f} to the webs of their joints (joint \
                     bolts through packers either side)"
                ),
                of(f),
            ));
        }
        let has = |item: &str| fab.hardware.iter().any(|h| h.item == item);
        let spigots = if has("mullion spigot") {
            "each line from its lowest piece up, the next piece slid onto the spigot riveted \
             in the one below with its open joint kept (hardware.csv: mullion spigot); "
        } else {
            ""
        };
        out.push(stage(
            format!(
                "Lay the mullions (G) on the seat plates of the joints, {spigots}at each node \
                 replace the pin by the node bolt, from the mullion's outer face through the \
                 crush sleeve, mullion, ears and sleeves"
            ),
            of("G"),
        ));
        out.push(stage(
            "Check every node against nodes.csv, then tighten every bolt: the press strips \
             will cover the node bolts' heads"
                .into(),
            Vec::new(),
        ));
        if fab.hardware.iter().any(|h| h.item == "glass carrier") {
            out.push(stage(
                "Screw three glass carriers to the mullions for each panel beside its lower \
                 nodes and bond a setting block to each: two under its lower end, one in the \
                 gap between the glass edges against its mullion edge above its lowest corner, \
                 each its distance along that edge from the glass's sharp corner, before its \
                 clip (panels.csv block_nodes, block_from_corner_mm)"
                    .into(),
                Vec::new(),
            ));
        }
        // Too warped to be forced onto the mullions on site (a press strip screw closes
        // millimetres, the warp is a panel's width's worth): each panel comes bent.
        let warp = fab.panels.iter().map(|p| p.warp_mm).fold(0.0, f64::max);
        out.push(stage(
            format!(
                "Set each glass panel, delivered bent to its shape (laminated on a form, its \
                 plies bent before bonding: warps up to {warp:.0} mm, panels.csv), on its \
                 setting blocks at its lower end and lowest corner, outer face out as drawn \
                 (the book's glass pages), onto the mullions' gaskets: it must lie on them \
                 along both edges unforced, within the gaskets' compression; one that stands \
                 off further goes back to the glazier"
            ),
            Vec::new(),
        ));
        out.push(stage(
            "Fit the press strips and screw them down from their lower ends up, both sides \
             in turn, until the gaskets are at their pressed thickness"
                .into(),
            Vec::new(),
        ));
        if fab
            .hardware
            .iter()
            .any(|h| h.item == crate::fixings::WEATHER_SEAL)
        {
            out.push(stage(
                "Seal the joints across the panel ends, between the mullions, on backer rod \
                 (hardware.csv: weather seal)"
                    .into(),
                Vec::new(),
            ));
        }
        return out;
    } else {
        if let Some(ratio) = glued.filter(|_| !fab.blocks.is_empty()) {
            out.push(stage(
                format!(
                    "Laminate every A lamella in a jig set out to its curve (jigs.csv): stand \
                     its twins on edge along the curve, the first twin (-B1, -T1) on the -y \
                     side, and glue and screw the blocks at their marks (blocks.csv). Each \
                     twin is engraved on the face that lay up on the sheet: the first twin's \
                     outer face (its marks show where to screw, its ID stays readable), the \
                     second twin's inner face (its marks show where to glue; its ID is inside \
                     the lamella once glued, which reads by the first twin's). The \
                     glued pair keeps the curve and each twin only its own bending stress \
                     (slat_stresses.csv); glued straight and bent on site, the pair's outer \
                     faces would take {:.1} times that. The pair still twists on site, as \
                     stiff as gluing makes it: the engineer checks the blocks' glue lines in \
                     shear for that twist (slat_stresses.csv: twist_rad_per_m)",
                    ratio
                ),
                both_a,
            ));
        }
        // Edge lamellas through nodes sit between the levels in the spacers' place: they go
        // in with A2; the others are bolted to the A lamella ends afterwards.
        let (at_nodes, at_ends): (Vec<String>, Vec<String>) = of("E").into_iter().partition(|e| {
            let piece = format!("{e}-");
            fab.bolts.iter().any(|b| {
                b.kind == "node"
                    && b.clamps
                        .iter()
                        .any(|c| c.split('+').any(|p| p.starts_with(&piece)))
            })
        });
        let in_spacers = match at_nodes.is_empty() {
            true => String::new(),
            false => format!(
                " ({} in the spacers' place at the nodes it passes)",
                at_nodes.join(", ")
            ),
        };
        let a2 = |mut a2: Vec<String>| {
            a2.extend(at_nodes.iter().cloned());
            a2
        };
        match curved {
            true => {
                out.push(stage(
                    format!(
                        "Set up shoring under the nodes at their places (nodes.csv), then set \
                         family A1 on it on the {} level, each lamella as glued, its nodes on \
                         their supports",
                        level("A1")
                    ),
                    of("A1"),
                ));
                out.push(stage(
                    format!(
                        "Set family A2 across it on the {} level, a level spacer at every \
                         node{in_spacers}, and thread the node bolts loosely",
                        level("A2")
                    ),
                    a2(of("A2")),
                ));
                if !at_ends.is_empty() {
                    out.push(stage(
                        "Bolt the edge lamellas to the A lamella ends, splice plates glued \
                         and screwed over their butts"
                            .into(),
                        at_ends,
                    ));
                }
            }
            false => {
                out.push(stage(
                    format!(
                        "Lay out family A1 flat on the {} level, side by side",
                        level("A1")
                    ),
                    of("A1"),
                ));
                out.push(stage(
                    format!(
                        "Lay family A2 across it on the {} level, set a level spacer at every \
                         node{in_spacers} and thread the node bolts loosely: the grid turns as \
                         a scissor mechanism",
                        level("A2")
                    ),
                    a2(of("A2")),
                ));
                out.push(stage(
                    "Push the grid up into its shape, set it on its supports and bolt the \
                     edge lamellas to the A lamella ends"
                        .into(),
                    at_ends,
                ));
            }
        }
        out.push(stage(
            "Thread the G lamellas between the levels and bolt them at their mid-grid \
             points; this braces the grid"
                .into(),
            of("G"),
        ));
    }
    out.push(stage(
        "Check every node against nodes.csv, then tighten every bolt".into(),
        Vec::new(),
    ));
    if curved {
        out.push(stage("Strike the shoring".into(), Vec::new()));
    }
    out
}

/// How much more a double lamella's twins would be stressed at their outer faces if glued
/// straight and bent as one section than each bent alone: the pair's depth over a slat's
/// thickness, from the first A twin's offset (its centre from the gap's); `None` without
/// twins.
fn glued_ratio(set: &StripSet) -> Option<f64> {
    set.slats
        .iter()
        .find(|s| s.role.is_a() && s.role.twin.is_some())
        .map(|s| (2.0 * s.offset_mm.abs() + s.thickness_mm) / s.thickness_mm)
}

/// Where each slat's blank begins and ends (mm from the slat datum, by slat ID), over all
/// the pieces it is cut in.
fn blank_ends(fab: &Fabrication) -> std::collections::BTreeMap<String, [f64; 2]> {
    let mut out: std::collections::BTreeMap<String, [f64; 2]> = Default::default();
    for p in fab.parts.iter().filter(|p| p.span_s_mm.is_some()) {
        let b = p.bbox();
        let e = out
            .entry(p.source.clone())
            .or_insert([f64::INFINITY, f64::NEG_INFINITY]);
        e[0] = e[0].min(b[0] - p.datum_x_mm);
        e[1] = e[1].max(b[2] - p.datum_x_mm);
    }
    out
}

/// The whole erection data of a package.
pub fn plan(fab: &Fabrication, set: &StripSet) -> Erection {
    let lamellas = lamellas(set);
    Erection {
        nodes: nodes(set),
        stages: stages(fab, &lamellas, glued_ratio(set)),
        jigs: match fab.blocks.is_empty() {
            true => Vec::new(),
            false => crate::jigs::jig_points(set, &blank_ends(fab)),
        },
        lamellas,
    }
}
