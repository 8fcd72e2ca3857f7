//! From strips and slats to the physical parts of a scenario (DESIGN §4), with their hardware.
//!
//! Bamboo roof: every A slat (two per double lamella and level) with block and gap marks at
//! its nodes and mid-grid points, each block's ID engraved between its marks; two coupling
//! blocks per double lamella at each of those joints (see `blocks`); one level spacer per
//! node; G slats with clearance holes at their A crossings; the template's bolts at the nodes
//! and the mid-grid connections, their grips measured along each bolt's axis (see `stacks`). Slats longer than the longest board are split between features with a splice
//! plate, or refused when the template forbids splicing.
//!
//! Steel–glass facade: the A beams are cut at every node into segments of two strips, each
//! ending `JOINT_CLEARANCE_MM` short of the node with two joint holes near each end and spacer
//! holes at the template's interval; the node joint of `joint` and its bolts at every node; geodesic
//! mullions and press strips cut from bars, butted between nodes (cut list); glass panels between
//! neighbouring mullions, developed flat (see `panels`).

use crate::parts::{Grain, Hole, Mark, Part, PartKind};
use lamella_core::strips::FeatureKind;

use crate::FabricationError;
use crate::hardware::HardwareLine;
use crate::panels::{PanelInfo, glass_panels};
use crate::pipeline::StripSet;
use crate::template::Template;

mod beams;
pub mod blocks;
pub mod bolt_rows;
mod bolts;
pub mod joint;
mod mullions;
pub use mullions::BarBend;
mod pieces;
pub mod single;
pub mod spacers;
pub mod stacks;
use pieces::{
    block_end_overhang, block_part, cut_plan, end_overhang, label, slat_pieces, splice_part,
};

/// How far a beam strip stops short of its node on each side, where the joint plates sit (mm).
pub const JOINT_CLEARANCE_MM: f64 = 120.0;
/// Joint-hole distance from a beam strip's end (mm).
pub const JOINT_HOLE_FROM_END_MM: f64 = 50.0;
/// Length beyond the end features of a G slat (mm): room for the end hole.
pub const G_OVERHANG_MM: f64 = 40.0;
/// Everything a scenario is made of.
#[derive(Debug, Clone)]
pub struct Fabrication {
    pub parts: Vec<Part>,
    pub hardware: Vec<HardwareLine>,
    pub panels: Vec<PanelInfo>,
    /// A–A nodes and mid-grid connections, counted from the slats.
    pub node_count: u32,
    pub mid_count: u32,
    /// IDs of the mid-grid connections (A-edge midpoints joined to a G lamella).
    pub mid_points: std::collections::BTreeSet<String>,
    /// Nodes an edge lamella passes: it sits between the levels there, in the level
    /// spacer's place.
    pub edge_nodes: std::collections::BTreeSet<String>,
    pub warnings: Vec<String>,
    /// The node joints of segmented beams, their layout and how the beam holes meet them.
    pub joint: Option<JointReport>,
    /// The saddles, slots and bolts of a single-lamella web.
    pub single: Option<single::SingleReport>,
    /// Every coupling block between the twins of a double lamella.
    pub blocks: Vec<blocks::BlockPlace>,
    /// What each node and mid-grid bolt of a double-lamella system clamps along its own
    /// axis, by point ID (empty for the other systems).
    pub bolt_stacks: std::collections::BTreeMap<String, stacks::Stack>,
    /// Every node and mid-grid bolt's point and axis (see [`stacks::bolt_axes`]), as the
    /// stacks, the blocks and the 3D model use them.
    pub bolt_axes: stacks::Axes,
    /// The node and mid-grid bolts longer than the system's (mm, by point ID): where a stack
    /// needs more than its bolt clamps.
    pub bolt_lengths: std::collections::BTreeMap<String, f64>,
    /// Which bolt each node and mid-grid point takes (`schedules/bolts.csv`).
    pub bolts: Vec<stacks::BoltRow>,
    /// The direction each level spacer's sides run in, by node (unit, square to the node
    /// axis, along the nearest lying slat: see [`spacers`]).
    pub spacer_along: std::collections::BTreeMap<String, [f64; 3]>,
    /// What the construction system does by design that a reader should know (not warnings:
    /// nothing to act on).
    pub notes: Vec<String>,
    /// Nodes, lamella lines and assembly stages for the erection drawings.
    pub erection: crate::erection::Erection,
    /// How each curved bar piece (mullions, press strips) is bent to its place, by part ID.
    pub bends: std::collections::BTreeMap<String, BarBend>,
}

/// What [`joint`] made of the template's node joint.
#[derive(Debug, Clone)]
pub struct JointReport {
    pub layout: joint::JointLayout,
    /// What the node bolt and a joint bolt clamp (mm, washers excluded).
    pub grips_mm: [f64; 2],
    /// Where the node bolt's and a joint bolt's shear planes fall (mm from the head's
    /// bearing face, see [`joint::shear_planes_mm`]).
    pub shear_planes_mm: [Vec<f64>; 2],
    pub fit: joint::JointFit,
    pub joints: Vec<joint::NodeJoint>,
}

/// The parts and hardware of `set` as the template describes them.
pub fn fabricate(t: &Template, set: &StripSet) -> Result<Fabrication, FabricationError> {
    let mut fab = match &t.saddle {
        Some(sd) => single::fabricate(t, sd, set)?,
        None => lamellas_and_beams(t, set)?,
    };
    fab.erection = crate::erection::plan(&fab, set);
    Ok(fab)
}

/// The parts of a double-lamella or segmented-beam system.
fn lamellas_and_beams(t: &Template, set: &StripSet) -> Result<Fabrication, FabricationError> {
    let a = &t.lamellas.a;
    let sec = |name: &str| {
        t.sections
            .get(name)
            .ok_or_else(|| FabricationError::UnknownSection {
                section: name.to_string(),
            })
    };
    let hole_d = t.hardware.hole_diameter_mm;
    let label_h = t.output.label_height_mm;
    let prefix = t.scenario.id_prefix.as_str();
    let a_sec = sec(&a.section)?;
    let g_sec = sec(&t.lamellas.g.section)?;
    let grain = |m: &str| {
        if t.materials.get(m).is_some_and(|m| m.kind.is_grained()) {
            Grain::AlongX
        } else {
            Grain::Free
        }
    };
    let mut parts = Vec::new();
    let mut bends = std::collections::BTreeMap::new();
    let mut warnings = Vec::new();
    // Connections first: A–A nodes, and mid-grid points where an A lamella and a G lamella
    // both pass (a hole or a block anywhere else would join nothing).
    let mut nodes: std::collections::BTreeSet<String> = Default::default();
    let mut a_mids: std::collections::BTreeSet<String> = Default::default();
    let mut g_points: std::collections::BTreeSet<String> = Default::default();
    for slat in &set.slats {
        let is_a = slat.role.is_a();
        for f in &slat.features {
            match (is_a, f.kind) {
                (true, FeatureKind::Node) => {
                    nodes.insert(f.node.clone());
                }
                (true, FeatureKind::Mid | FeatureKind::Edge) => {
                    a_mids.insert(f.node.clone());
                }
                (false, _) => {
                    g_points.insert(f.node.clone());
                }
                _ => {}
            }
        }
    }
    let mids: std::collections::BTreeSet<String> =
        a_mids.intersection(&g_points).cloned().collect();
    // The A points a G slat is bolted to.
    let g_targets = if t.lamellas.g.shifted { &mids } else { &nodes };
    let joint = |f: &crate::slats::Feature| f.kind == FeatureKind::Node || mids.contains(&f.node);
    let mut spacer_count = 0u32;
    let mut joint_bolts = 0u32;
    // The node joints first: the beams' joint holes are placed to meet them.
    let (joint_report, beam_holes) = match &t.joint {
        Some(js) => {
            let joints = joint::node_joints(set);
            let jointless: Vec<&String> = nodes
                .iter()
                .filter(|n| joints.binary_search_by(|j| j.node.cmp(n)).is_err())
                .collect();
            if let Some(first) = jointless.first() {
                warnings.push(format!(
                    "node joints: {} node(s) where the two A families do not cross get no joint \
                     (first {first}); their beam ends keep the nominal joint holes",
                    jointless.len()
                ));
            }
            let lay = joint::layout(t, js, &joints)?;
            let grips_mm = joint::check_node_bolt(t, &lay)?;
            let shear_planes_mm = joint::shear_planes_mm(t, &lay);
            let placed = joint::place_beam_holes(t, set, &joints, &lay);
            let fit = placed.fit.clone();
            if fit.max_misfit_mm > 1e-3 {
                warnings.push(format!(
                    "node joints: a beam's joint hole could not be placed on its web hole's \
                     axis: {:.3} mm off ({}; {:.2} mm is what the hole's clearance takes)",
                    fit.max_misfit_mm, fit.worst_misfit, fit.allowed_misfit_mm
                ));
            }
            (
                Some(JointReport {
                    layout: lay,
                    grips_mm,
                    shear_planes_mm,
                    fit,
                    joints,
                }),
                placed.holes,
            )
        }
        None => (None, Default::default()),
    };
    let bolt_axes = stacks::bolt_axes(set, &mids);
    // The coupling blocks of every double lamella, planned on its first twin.
    let mut blocks = Vec::new();
    if a.double && a.block_section.is_some() && !a.segment_at_nodes {
        let mut too_close = Vec::new();
        let twins: std::collections::BTreeMap<(&str, &str), &crate::slats::Slat> = set
            .slats
            .iter()
            .filter(|s| s.role.is_a() && s.role.twin == Some(1))
            .map(|s| ((s.strip.as_str(), s.level.as_str()), s))
            .collect();
        for slat in set
            .slats
            .iter()
            .filter(|s| s.role.is_a() && s.role.twin == Some(0))
        {
            let js: Vec<&crate::slats::Feature> =
                slat.features.iter().filter(|f| joint(f)).collect();
            let twin = twins
                .get(&(slat.strip.as_str(), slat.level.as_str()))
                .copied();
            let setbacks = set
                .strips
                .iter()
                .find(|st| st.id == slat.strip)
                .map(|st| blocks::bolt_setbacks_mm(st, slat, &js, &bolt_axes, 0.5 * a.twin_gap_mm))
                .unwrap_or_default();
            blocks.extend(blocks::plan(
                prefix,
                slat,
                twin,
                &js,
                &setbacks,
                a,
                &mut too_close,
            ));
        }
        if let Some(first) = too_close.first() {
            warnings.push(format!(
                "{} pair(s) of joints lie too close for a block between them (first {first}): \
                 their bolts share the space",
                too_close.len()
            ));
        }
    }
    let block_marks = blocks::marks(&blocks, &set.slats);
    let block_ids = blocks::part_ids(&blocks, &set.slats);
    let notes = blocks::notes(t, &blocks, a_sec.thickness_mm);
    let beams = beams::Beams::new(t, set, hole_d, label_h, &beam_holes);
    let mut side_overhangs: Vec<f64> = Vec::new();
    let mut splice_count = 0u32;
    // Node bolts on their hinge axes, for the mullion holes (node ID → node and axis).
    let axes: std::collections::BTreeMap<&str, (lamella_core::Vec3, lamella_core::Vec3)> =
        joint_report
            .iter()
            .flat_map(|jr| &jr.joints)
            .map(|j| (j.node.as_str(), (j.position, j.axis)))
            .collect();
    for slat in &set.slats {
        let is_a = slat.role.is_a();
        let is_edge = slat.role.edge;
        if is_a && a.segment_at_nodes {
            let (p, spacers) = beams.strip(slat, &a_sec.material, grain(&a_sec.material))?;
            spacer_count += spacers;
            parts.push(p);
            continue;
        }
        let (mat, overhang) = if is_a {
            (
                a_sec.material.clone(),
                a.block_length_mm + 0.5 * a.twin_gap_mm + 10.0,
            )
        } else {
            (g_sec.material.clone(), G_OVERHANG_MM)
        };
        if !is_a && a.segment_at_nodes {
            let strip = set.strips.iter().find(|s| s.id == slat.strip);
            let (p, b) = (&mut parts, &mut bends);
            let d = t.lamellas.g.node_hole_diameter_mm.unwrap_or(hole_d);
            mullions::mullion_pieces(t, (slat, strip), g_sec, d, &axes, p, b)?;
            continue;
        }
        let g_hole_d = if is_edge {
            let (d, tilt) = pieces::edge_hole_mm(set, slat, &bolt_axes, hole_d, t);
            if d > hole_d {
                warnings.push(format!(
                    "edge lamella {}: its bolts run along the A lamellas' node axes, up to \
                     {tilt:.1}° off square to the band, so its holes are Ø{d}",
                    slat.id
                ));
            }
            d
        } else {
            hole_d
        };
        let overhang = match is_a && !blocks.is_empty() {
            true => block_end_overhang(slat, overhang),
            false => end_overhang(slat, overhang, (!is_a).then_some(g_hole_d)),
        };
        let cuts = cut_plan(t, set, slat, &mat, overhang, &mut warnings)?;
        splice_count += cuts.len() as u32;
        // Ends that run on past a side plane between modules (their end node lies on it).
        for (k, cut) in slat.end_cuts.iter().enumerate() {
            if cut.along.starts_with("side") && overhang[k] > 0.0 {
                side_overhangs.push(overhang[k]);
            }
        }
        for mut p in slat_pieces(slat, &mat, grain(&mat), overhang, &cuts) {
            let [s0, s1] = p.span_s_mm.unwrap_or_default();
            let y = 0.5 * slat.width_mm;
            for f in slat.features.iter().filter(|f| f.s_mm >= s0 && f.s_mm < s1) {
                let x = p.datum_x_mm + f.s_mm;
                // An edge lamella is bolted at every node it passes.
                let g_hole = g_targets.contains(&f.node) || is_edge && f.kind == FeatureKind::Node;
                if is_a && !joint(f) || !is_a && !g_hole {
                    continue;
                }
                if is_a {
                    p.marks.push(Mark::Joint {
                        x_mm: x,
                        id: f.node.clone(),
                    });
                    // The near and the far end of each block at this joint.
                    for side in [-1i8, 1] {
                        let key = (slat.strip.clone(), slat.level.clone(), f.node.clone(), side);
                        let Some(&(near, len)) = block_marks.get(&key) else {
                            continue;
                        };
                        let sd = f64::from(side);
                        for dx in [sd * near, sd * (near + len)] {
                            p.marks.push(Mark::Line {
                                a: [x + dx, 0.0],
                                b: [x + dx, slat.width_mm],
                            });
                        }
                        let block = block_ids.get(&key).map(String::as_str).unwrap_or("");
                        let mid = x + sd * (near + 0.5 * len);
                        p.marks
                            .extend(blocks::mark_text(block, mid, len, slat.width_mm, label_h));
                    }
                } else {
                    let n = p.holes.len() + 1;
                    p.holes.push(Hole {
                        id: format!("{}-H{:02}", p.id, n),
                        x_mm: x,
                        y_mm: y,
                        diameter_mm: g_hole_d,
                        feature: f.id.clone(),
                    });
                }
            }
            label(&mut p, label_h);
            parts.push(p);
        }
    }
    let node_count = nodes.len() as u32;
    let edge_nodes: std::collections::BTreeSet<String> = set
        .slats
        .iter()
        .filter(|s| s.role.edge)
        .flat_map(|s| &s.features)
        .filter(|f| f.kind == FeatureKind::Node && nodes.contains(&f.node))
        .map(|f| f.node.clone())
        .collect();
    if let Some(most) = side_overhangs.iter().copied().reduce(f64::max) {
        warnings.push(format!(
            "{} slat ends run up to {most:.0} mm past a side plane between modules (room for \
             the joint at their end node): where modules meet, neighbouring lamellas would \
             overlap there; the module junction is not detailed",
            side_overhangs.len()
        ));
    }
    warnings.extend(set.missing_edges.iter().cloned());
    warnings.extend(set.notes.iter().cloned());
    let mid_count = mids.len() as u32;
    if let Some(bs) = &a.block_section {
        let bs = sec(bs)?;
        // One part per block length, as many as the plans place.
        let mut by_part: std::collections::BTreeMap<&str, (f64, u32)> = Default::default();
        for b in &blocks {
            by_part.entry(&b.part).or_insert((b.length_mm, 0)).1 += 1;
        }
        for (id, (len, n)) in by_part {
            let mut p = block_part(
                id.to_string(),
                PartKind::Block,
                &bs.material,
                bs.thickness_mm,
                len,
                bs.width_mm,
                n,
                grain(&bs.material),
            );
            label(&mut p, label_h);
            parts.push(p);
        }
    }
    let mut spacer_along = Default::default();
    if let Some(ss) = &a.level_spacer_section {
        let (p, along, w) =
            spacers::part(t, set, sec(ss)?, (&nodes, &edge_nodes), (hole_d, label_h));
        spacer_along = along;
        warnings.extend(w);
        parts.push(p);
    }
    if splice_count > 0 {
        let p = splice_part(t, a_sec, splice_count, grain(&a_sec.material));
        parts.push(p);
    }
    if a.segment_at_nodes {
        // Facade: coupling spacers between the strips (bar-cut) and three joint plates per node.
        if let Some(s) = t.sections.get("spacer") {
            if spacer_count > 0 {
                // Cut from bar to the gap's length and bored along it for the spacer bolt.
                let mut p = block_part(
                    format!("{prefix}-SPC"),
                    PartKind::Spacer,
                    &s.material,
                    s.thickness_mm,
                    a.twin_gap_mm,
                    s.width_mm,
                    spacer_count,
                    Grain::Free,
                );
                p.holes.push(Hole {
                    id: format!("{}-H01", p.id),
                    x_mm: 0.5 * a.twin_gap_mm,
                    y_mm: 0.5 * s.width_mm,
                    diameter_mm: hole_d,
                    feature: "spacer bolt".into(),
                });
                p.nested = false;
                parts.push(p);
            }
        }
        if let (Some(js), Some(jr)) = (&t.joint, &joint_report) {
            let (ps, bolts) = joint::parts(t, js, &jr.layout, &jr.joints);
            parts.extend(ps);
            joint_bolts = bolts;
        }
    }
    // Grips (mm): through two standing A levels the node bolt takes both lamellas and the
    // level spacer, a mid-grid bolt the G slat and one lamella; the node joint says its own.
    let mut grips = [0.0, 0.0, 0.0];
    let mut sized = stacks::Sized::default();
    if !a.levels.contains(&crate::template::Level::Centred) {
        sized = stacks::level_bolts(t, (set, &bolt_axes), (&nodes, &mids), mid_count)?;
        grips = [sized.grips_mm[0], sized.grips_mm[1], 0.0];
        warnings.extend(sized.warnings.iter().cloned());
    }
    if let Some(jr) = &joint_report {
        grips[0] = jr.grips_mm[0];
        grips[2] = jr.grips_mm[1];
    }
    // A spacer bolt clamps both strips of a beam and the spacer in the gap between them.
    let spacer_grip = a.twin_gap_mm + 2.0 * a_sec.thickness_mm;
    if let (Some(b), true) = (&t.hardware.spacer_bolt, spacer_count > 0) {
        crate::hardware::check_bolt_length(
            "hardware.spacer_bolt.length_mm",
            b,
            spacer_grip,
            t.hardware.washers_per_bolt,
        )?;
    }
    let mut panels = Vec::new();
    if let Some(pspec) = &t.panels {
        let (ps, mut infos) = glass_panels(t, pspec, set, &axes, &mut warnings)?;
        crate::panels::seats::seat_panels(t, pspec, &parts, &mut infos, &mut warnings);
        parts.extend(ps);
        panels = infos;
    }
    let counts = bolts::Counts {
        node: node_count,
        mid: mid_count,
        joint: joint_bolts,
        spacer: spacer_count,
    };
    let grips = bolts::Grips {
        node: grips[0],
        mid: grips[1],
        joint: grips[2],
        spacer: spacer_grip,
    };
    let mut hardware = bolts::bolt_lines(
        t,
        joint_report.as_ref(),
        &counts,
        &grips,
        &bolts::Longer {
            lengths: &sized.lengths,
            stacks: &sized.stacks,
            mids: &mids,
        },
    )?;
    if let Some(fx) = &t.hardware.fixings {
        if a.double {
            fx.check_screw(a_sec.thickness_mm, a.twin_gap_mm)?;
        }
        if parts
            .iter()
            .any(|p| p.kind == crate::parts::PartKind::SplicePlate)
        {
            // The plate is cut from the A section; it laps A and G slats alike.
            let slat = a_sec.thickness_mm.min(g_sec.thickness_mm);
            fx.check_splice_screw(a_sec.thickness_mm, slat)?;
        }
        hardware.extend(fx.lines(&parts, t.hardware.spare_percent)?);
    }
    hardware.extend(crate::fixings::crush_sleeves(t, g_sec, &parts)?);
    hardware.extend(crate::fixings::profile_splices(t, &parts)?);
    if let Some((p, g)) = t
        .panels
        .as_ref()
        .and_then(|p| Some((p, p.glazing.as_ref()?)))
    {
        if let Some(screw) = &g.press_strip_screw {
            let press = t.press_strip().map_or(0.0, |s| s.thickness_mm);
            screw.check_length(press, 2.0 * g.gasket_thickness_mm + p.thickness_mm)?;
        }
        hardware.extend(g.lines(&parts, &panels, t.hardware.spare_percent)?);
        if let Some(cs) = &g.carriers {
            hardware.extend(crate::panels::seats::hardware_lines(
                cs,
                &panels,
                t.hardware.spare_percent,
            )?);
        }
    }
    parts.sort_by(|a, b| a.id.cmp(&b.id));
    let sites = (&nodes, &mids, &edge_nodes);
    let bolts = bolt_rows::schedule(t, (set, &bolt_axes), &parts, &sized, sites, &mut warnings);
    hardware.extend(bolt_rows::taper_lines(&bolts, t.hardware.spare_percent)?);
    let mid_d = t
        .hardware
        .mid_bolt
        .as_ref()
        .unwrap_or(&t.hardware.node_bolt);
    let pk = (mid_d.diameter_mm(), hole_d, t.hardware.spare_percent);
    hardware.extend(bolt_rows::packer_lines(&bolts, pk.0, pk.1, pk.2)?);
    Ok(Fabrication {
        parts,
        hardware,
        panels,
        node_count,
        mid_count,
        mid_points: mids,
        edge_nodes,
        warnings,
        joint: joint_report,
        single: None,
        blocks,
        bolt_stacks: sized.stacks,
        bolt_axes,
        bolt_lengths: sized.lengths,
        bolts,
        spacer_along,
        notes,
        erection: Default::default(),
        bends,
    })
}
