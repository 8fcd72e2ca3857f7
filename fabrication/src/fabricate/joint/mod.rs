//! The node joint of segmented double A beams (the facade's three-part scissor joint).
//!
//! The two A families meet in one level and their beams stop `JOINT_CLEARANCE_MM` short of
//! every node. The joint is three steel elements threaded on the node bolt along the node axis
//! (the web normal `n`): an element of the first A family at the top and at the bottom of the
//! stack, one of the second family in the middle, so the families turn against each other
//! about the bolt like the blades of a scissor while each family stays straight through the
//! node. An element is a lying **ear** plate (square to `n`, drilled for the node bolt) with
//! a standing **web** plate welded under or over it for each beam end of its family: the web
//! lies in the beam's plane at the node (spanned by `n` and the beam's tangent), enters the
//! beam's twin gap, and is bolted through the two strips with a **packer** either side. The
//! upper and lower elements of the first family share its beam ends (the upper joint hole goes
//! through the upper web, the lower through the lower), the middle element takes both holes
//! of the second family's beam ends. Distance **sleeves** on the bolt between the ears carry
//! the clamping force and are the hinge's bearings. All of it is the same at every node: the
//! intersection angle only turns the hinge.
//!
//! Heights `z` along `n` from the beam's mid-depth, `h` the beam depth, `e` the ear thickness
//! and `c` the clearance (mm): ears at `[h/2 − e, h/2]`, `[−e/2, e/2]`, `[−h/2, −h/2 + e]`;
//! first-family webs at `[e/2 + c, h/2 − e]` (and mirrored), second-family webs at
//! `±(h/2 − e − c)`. A web runs from `web_inner_mm` to `web_reach_mm` from the axis: it starts
//! far enough out that the other family's webs, at the smallest intersection angle φ of the
//! web, pass it (`(t_w + c)/2 / tan(φ/2)`) and clear of the sleeves.

use std::collections::BTreeMap;

use crate::parts::{Grain, Hole, Mark, Part, PartKind};
use lamella_core::Vec3;
use lamella_core::strips::Strip;

use super::pieces::{block_part, label};
use super::{JOINT_CLEARANCE_MM, JOINT_HOLE_FROM_END_MM};
use crate::FabricationError;
use crate::hardware::{check_bolt_length, nut_and_washer};
use crate::pipeline::StripSet;
use crate::template::{JointSpec, Template};

mod fit;
pub use fit::{BeamHoles, JointFit, place_beam_holes};

/// Smallest edge distance of a joint hole, as a multiple of its diameter (EN 1993-1-8's
/// minimum e1, e2 = 1.2·d0).
pub const EDGE_DISTANCE_FACTOR: f64 = 1.2;
/// Shortest weld of a web under its ear (mm): the web's inner end to the ear's end.
pub const MIN_WELD_MM: f64 = 50.0;
/// Side of the square seat plate under a mullion (mm): its corners (28.3 mm off the bolt)
/// stay under a 60 mm mullion and on a 60 mm ear whatever the angle between them.
pub const SEAT_SIDE_MM: f64 = 40.0;
/// Radial clearance around the node bolt's head washer (mm): to the glass edges, and in the
/// press strip's hole over it.
pub const HEAD_CLEARANCE_MM: f64 = 1.0;

/// Diameter (mm) of the press strip's hole over a node bolt's head and washer, where they
/// reach it: the head stands on the mullion's outer face (on the crush sleeve's stand-proud),
/// the press strip over the gaskets and the glass.
pub fn press_strip_hole_mm(t: &Template) -> Option<f64> {
    let f = nut_and_washer(t.hardware.node_bolt.diameter_mm())?;
    let under = 2.0 * t.gasket_mm() + t.panels.as_ref().map_or(0.0, |p| p.thickness_mm);
    let head = t.sleeve_proud_mm() + f.washer_thickness_mm + f.head_height_mm;
    (head + HEAD_CLEARANCE_MM > under).then_some(f.washer_outer_mm + 2.0 * HEAD_CLEARANCE_MM)
}

/// Room (mm) from the edge of a node bolt's washer to a press strip screw's axis: the
/// screw's head and its isolating washer, and a driver beside the bolt head.
pub const SCREW_CLEAR_OF_WASHER_MM: f64 = 10.0;

/// How far (mm) from a node bolt's axis the press strip's screws stay: the washer's radius
/// and [`SCREW_CLEAR_OF_WASHER_MM`] (0 without a node joint).
pub fn node_head_keep_mm(t: &Template) -> f64 {
    if t.joint.is_none() {
        return 0.0;
    }
    nut_and_washer(t.hardware.node_bolt.diameter_mm())
        .map_or(0.0, |f| 0.5 * f.washer_outer_mm + SCREW_CLEAR_OF_WASHER_MM)
}

/// Room (mm) from the edge of a node bolt's washer to the glass: cutting and setting
/// tolerances, so glass never bears on steel.
pub const GLASS_CLEAR_OF_WASHER_MM: f64 = 5.0;

/// How far (mm) from a node bolt's axis the glass stays where the bolt's head and washer
/// stand between the panels: the washer's radius and [`GLASS_CLEAR_OF_WASHER_MM`] (0 without
/// a node joint).
pub fn glass_keep_mm(t: &Template) -> f64 {
    if t.joint.is_none() {
        return 0.0;
    }
    nut_and_washer(t.hardware.node_bolt.diameter_mm())
        .map_or(0.0, |f| 0.5 * f.washer_outer_mm + GLASS_CLEAR_OF_WASHER_MM)
}

/// A beam end at a node: which family, which way it leaves the node along the family's
/// tangent there, and the joint holes of its two strips.
#[derive(Debug, Clone)]
pub struct BeamEnd {
    /// 0 for the first A family (upper and lower elements), 1 for the second (middle).
    pub family: usize,
    /// +1 where the beam leaves along the tangent `dirs[family]`, −1 against it.
    pub sign: f64,
    /// Part IDs of the two beam strips ending here.
    pub strips: Vec<String>,
}

/// Where the joint of one node sits.
#[derive(Debug, Clone)]
pub struct NodeJoint {
    pub node: String,
    pub position: Vec3,
    /// The node axis (unit web normal).
    pub axis: Vec3,
    /// The A families' unit tangents at the node, square to the axis.
    pub dirs: [Vec3; 2],
    pub ends: Vec<BeamEnd>,
}

impl NodeJoint {
    /// Angle between the two families' lines (degrees, 0–90).
    pub fn line_angle_deg(&self) -> f64 {
        let c = self.dirs[0].dot(&self.dirs[1]).abs().min(1.0);
        c.acos().to_degrees()
    }
}

/// The joint's dimensions, the same at every node (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct JointLayout {
    pub beam_depth_mm: f64,
    pub web_inner_mm: f64,
    pub web_reach_mm: f64,
    pub web_thickness_mm: f64,
    /// Heights (along the axis) of the upper first-family web (welded under the top ear; the
    /// lower one is its mirror) and of the second family's upper web (welded on the middle
    /// ear; another under it, mirrored).
    pub upper_web_z_mm: [f64; 2],
    pub middle_web_z_mm: [f64; 2],
    /// Heights of the packers, over both joint holes.
    pub packer_z_mm: [f64; 2],
    /// Heights of the three ears, top to bottom.
    pub ear_z_mm: [[f64; 2]; 3],
    pub ear_length_mm: f64,
    pub ear_width_mm: f64,
    pub packer_mm: f64,
    pub hole_offset_mm: f64,
    /// Distance of a joint hole from the node axis.
    pub hole_from_axis_mm: f64,
    pub sleeve_outer_mm: f64,
    pub sleeve_length_mm: f64,
    pub smallest_angle_deg: f64,
    /// The node where the two families meet at that angle.
    pub smallest_angle_node: String,
}

/// The joints at every node where segmented beams meet, in node order.
pub fn node_joints(set: &StripSet) -> Vec<NodeJoint> {
    let strips: BTreeMap<&str, &Strip> = set.strips.iter().map(|s| (s.id.as_str(), s)).collect();
    let mut out: BTreeMap<String, NodeJoint> = BTreeMap::new();
    for slat in set.slats.iter().filter(|s| s.role.is_a()) {
        let (Some(first), Some(last)) = (slat.features.first(), slat.features.last()) else {
            continue;
        };
        let Some(strip) = strips.get(slat.strip.as_str()) else {
            continue;
        };
        let fam = slat.role.family_rank.min(1);
        for (f, sign) in [(first, 1.0), (last, -1.0)] {
            let Some(p) = strip.line.nodes.iter().find(|p| p.id == f.node) else {
                continue;
            };
            let Some(frame) = strip.side_frame(f.t) else {
                continue;
            };
            let n = p.normal.normalize();
            let j = out.entry(f.node.clone()).or_insert_with(|| NodeJoint {
                node: f.node.clone(),
                position: p.position,
                axis: n,
                dirs: [Vec3::zeros(); 2],
                ends: Vec::new(),
            });
            j.dirs[fam] = frame.t;
            match j
                .ends
                .iter_mut()
                .find(|e| e.family == fam && e.sign == sign && same_beam(&e.strips, &slat.id))
            {
                Some(e) => e.strips.push(slat.id.clone()),
                None => j.ends.push(BeamEnd {
                    family: fam,
                    sign,
                    strips: vec![slat.id.clone()],
                }),
            }
        }
    }
    // The hinge axis is square to both beams' tangents, on the web normal's side: a smooth
    // beam through the nodes leaves a node up to ~1° out of the discrete tangent plane, which
    // would lift its joint holes by millimetres 170 mm out.
    out.into_values()
        .filter_map(|mut j| {
            let c = j.dirs[0].cross(&j.dirs[1]);
            if !(c.norm() > 1e-6) {
                return None;
            }
            let a = c.normalize();
            j.axis = if a.dot(&j.axis) < 0.0 { -a } else { a };
            j.dirs = j.dirs.map(|d| (d - j.axis * d.dot(&j.axis)).normalize());
            Some(j)
        })
        .collect()
}

/// Whether slat `id` is the twin of the slats in `strips` (`…-C1-s03` and `…-C2-s03`).
fn same_beam(strips: &[String], id: &str) -> bool {
    let key = |s: &str| s.replace("-C2-", "-C1-");
    strips.iter().any(|s| key(s) == key(id))
}

/// The joint's dimensions for `joints`, or the template key that makes it impossible.
pub fn layout(
    t: &Template,
    j: &JointSpec,
    joints: &[NodeJoint],
) -> Result<JointLayout, FabricationError> {
    let bad = |key: &str, msg: String| FabricationError::key(format!("joint.{key}"), msg);
    let a = &t.lamellas.a;
    let h = t.sections.get(&a.section).map_or(0.0, |s| s.width_mm);
    let (e, c, tw) = (j.ear_thickness_mm, j.clearance_mm, j.web_thickness_mm);
    let d0 = t.hardware.hole_diameter_mm;
    let edge = EDGE_DISTANCE_FACTOR * d0;
    if tw > a.twin_gap_mm {
        return Err(bad(
            "web_thickness_mm",
            format!(
                "{tw} mm does not fit the beams' {} mm twin gap",
                a.twin_gap_mm
            ),
        ));
    }
    let ear_reach = (0.5 * j.ear_length_mm).hypot(0.5 * j.ear_width_mm) + c;
    if ear_reach > JOINT_CLEARANCE_MM {
        return Err(bad(
            "ear_length_mm",
            format!(
                "an ear {} × {} mm reaches {ear_reach:.1} mm from the axis (with the \
                 clearance), past the beam ends at {JOINT_CLEARANCE_MM} mm",
                j.ear_length_mm, j.ear_width_mm
            ),
        ));
    }
    let upper = [0.5 * e + c, 0.5 * h - e];
    let middle = [0.5 * e, 0.5 * h - e - c];
    let z = j.hole_offset_mm;
    if [upper, middle]
        .iter()
        .any(|w| z - w[0] < edge || w[1] - z < edge)
    {
        return Err(bad(
            "hole_offset_mm",
            format!(
                "holes {z} mm off mid-depth leave less than {edge:.1} mm ({EDGE_DISTANCE_FACTOR} \
                 × Ø{d0}) to a web edge (outer webs {:.1}–{:.1} mm, middle webs {:.1}–{:.1} mm)",
                upper[0], upper[1], middle[0], middle[1]
            ),
        ));
    }
    let hole_s = JOINT_CLEARANCE_MM + JOINT_HOLE_FROM_END_MM;
    if j.web_reach_mm - hole_s < edge {
        return Err(bad(
            "web_reach_mm",
            format!(
                "{} mm leaves less than {edge:.1} mm past the joint hole at {hole_s} mm",
                j.web_reach_mm
            ),
        ));
    }
    let bolt_d = t.hardware.node_bolt.diameter_mm();
    let nw = nut_and_washer(bolt_d).ok_or_else(|| {
        FabricationError::from(crate::BoltError::NoNutTable {
            key: "hardware.node_bolt.thread".into(),
            thread: t.hardware.node_bolt.thread.clone(),
        })
    })?;
    let (smallest, smallest_node) = joints
        .iter()
        .map(|j| (j.line_angle_deg(), j.node.as_str()))
        .fold((90.0, ""), |a, b| if b.0 < a.0 { b } else { a });
    let half = 0.5 * smallest.to_radians();
    let pass = (0.5 * (tw + c)) / half.tan();
    let inner = (pass.max(0.5 * nw.washer_outer_mm + c)).ceil();
    if 0.5 * j.ear_length_mm - inner < MIN_WELD_MM {
        return Err(bad(
            "ear_length_mm",
            format!(
                "at the web's smallest intersection angle ({smallest:.1}° at {smallest_node}) \
                 the webs start {inner} mm from the axis, leaving less than {MIN_WELD_MM} mm of \
                 weld under a {} mm ear (it may reach {:.0} mm; thinner webs, \
                 joint.web_thickness_mm, start nearer the axis)",
                j.ear_length_mm,
                2.0 * ((JOINT_CLEARANCE_MM - c).powi(2) - (0.5 * j.ear_width_mm).powi(2))
                    .max(0.0)
                    .sqrt()
            ),
        ));
    }
    Ok(JointLayout {
        beam_depth_mm: h,
        web_inner_mm: inner,
        web_reach_mm: j.web_reach_mm,
        web_thickness_mm: tw,
        upper_web_z_mm: upper,
        middle_web_z_mm: middle,
        packer_z_mm: [-middle[1], middle[1]],
        ear_z_mm: [
            [0.5 * h - e, 0.5 * h],
            [-0.5 * e, 0.5 * e],
            [-0.5 * h, -0.5 * h + e],
        ],
        ear_length_mm: j.ear_length_mm,
        ear_width_mm: j.ear_width_mm,
        packer_mm: 0.5 * (a.twin_gap_mm - tw),
        hole_offset_mm: z,
        hole_from_axis_mm: hole_s,
        sleeve_outer_mm: nw.washer_outer_mm,
        sleeve_length_mm: 0.5 * h - e - 0.5 * e,
        smallest_angle_deg: smallest,
        smallest_angle_node: smallest_node.to_string(),
    })
}

/// The joint's parts for `joints` (ears, webs, packers, sleeves), with the joint bolt count.
pub fn parts(
    t: &Template,
    j: &JointSpec,
    lay: &JointLayout,
    joints: &[NodeJoint],
) -> (Vec<Part>, u32) {
    let prefix = &t.scenario.id_prefix;
    let label_h = t.output.label_height_mm;
    let hole_d = t.hardware.hole_diameter_mm;
    let nodes = joints.len() as u32;
    let ends = |fam: usize| {
        joints
            .iter()
            .flat_map(|j| &j.ends)
            .filter(|e| e.family == fam)
            .count() as u32
    };
    let (ends0, ends1) = (ends(0), ends(1));
    let mut out = Vec::new();
    let mat = &j.material;
    // Ear: centred bolt hole, the web's weld lines marked either side of its axis.
    let (el, ew) = (lay.ear_length_mm, lay.ear_width_mm);
    // A rectangular plate `l × w × th` with one hole at `at` (mm from its lower left).
    let plate = |suffix: &str, kind, [th, l, w]: [f64; 3], qty, at: [f64; 2], feature: &str| {
        let mut p = block_part(
            format!("{prefix}-JNT-{suffix}"),
            kind,
            mat,
            th,
            l,
            w,
            qty,
            Grain::Free,
        );
        p.holes.push(Hole {
            id: format!("{}-H01", p.id),
            x_mm: at[0],
            y_mm: at[1],
            diameter_mm: hole_d,
            feature: feature.into(),
        });
        p
    };
    let mut ear = plate(
        "EAR",
        PartKind::JointPlate,
        [j.ear_thickness_mm, el, ew],
        3 * nodes,
        [0.5 * el, 0.5 * ew],
        "node bolt",
    );
    for y in [
        0.5 * (ew - lay.web_thickness_mm),
        0.5 * (ew + lay.web_thickness_mm),
    ] {
        for (a, b) in [
            (0.0, 0.5 * el - lay.web_inner_mm),
            (0.5 * el + lay.web_inner_mm, el),
        ] {
            ear.marks.push(Mark::Line {
                a: [a, y],
                b: [b, y],
            });
        }
    }
    label(&mut ear, label_h);
    out.push(ear);
    // Webs: x from the inner end (at the axis side), y up from the edge at the ear side.
    let web_len = lay.web_reach_mm - lay.web_inner_mm;
    let x_hole = lay.hole_from_axis_mm - lay.web_inner_mm;
    // Every web carries one hole, measured from its edge at the ear; the outer and the
    // middle elements' webs are one part where that distance is the same.
    let (up, mid) = (lay.upper_web_z_mm, lay.middle_web_z_mm);
    let (y_up, y_mid) = (up[1] - lay.hole_offset_mm, lay.hole_offset_mm - mid[0]);
    let webs = if (y_up - y_mid).abs() < 1e-9 && (up[1] - up[0] - (mid[1] - mid[0])).abs() < 1e-9 {
        vec![("W", up[1] - up[0], y_up, 2 * (ends0 + ends1))]
    } else {
        vec![
            ("WU", up[1] - up[0], y_up, 2 * ends0),
            ("WM", mid[1] - mid[0], y_mid, 2 * ends1),
        ]
    };
    for (suffix, height, y, qty) in webs {
        let mut web = plate(
            suffix,
            PartKind::JointPlate,
            [lay.web_thickness_mm, web_len, height],
            qty,
            [x_hole, y],
            "joint bolt",
        );
        label(&mut web, label_h);
        if qty > 0 {
            out.push(web);
        }
    }
    // Packers: from the beam end to the web's end, over both holes.
    if lay.packer_mm > 0.0 {
        let len = lay.web_reach_mm - JOINT_CLEARANCE_MM;
        let height = lay.packer_z_mm[1] - lay.packer_z_mm[0];
        let mut pk = block_part(
            format!("{prefix}-JNT-PK"),
            PartKind::Packer,
            mat,
            lay.packer_mm,
            len,
            height,
            2 * (ends0 + ends1),
            Grain::Free,
        );
        for (k, y) in [
            0.5 * height - lay.hole_offset_mm,
            0.5 * height + lay.hole_offset_mm,
        ]
        .iter()
        .enumerate()
        {
            pk.holes.push(Hole {
                id: format!("{}-H{:02}", pk.id, k + 1),
                x_mm: JOINT_HOLE_FROM_END_MM,
                y_mm: *y,
                diameter_mm: hole_d,
                feature: "joint bolt".into(),
            });
        }
        label(&mut pk, label_h);
        out.push(pk);
    }
    // Seat: a square plate on the top ear under the mullion, drilled for the node bolt.
    if j.seat_thickness_mm > 0.0 && t.lamellas.g.on_outer_face {
        let side = SEAT_SIDE_MM;
        let mut seat = plate(
            "SEAT",
            PartKind::Packer,
            [j.seat_thickness_mm, side, side],
            nodes,
            [0.5 * side, 0.5 * side],
            "node bolt",
        );
        label(&mut seat, label_h);
        out.push(seat);
    }
    // Sleeves: tube pieces on the node bolt between the ears (cut list, not nested).
    let mut sl = block_part(
        format!("{prefix}-JNT-SLV"),
        PartKind::Sleeve,
        mat,
        lay.sleeve_outer_mm,
        lay.sleeve_length_mm,
        lay.sleeve_outer_mm,
        2 * nodes,
        Grain::Free,
    );
    sl.nested = false;
    out.push(sl);
    (out, 2 * (ends0 + ends1))
}

/// Where the node bolt's and a joint bolt's shear planes fall, in mm from the bearing face
/// under the head (its washer included), nearest the head first.
///
/// The node bolt: the mullion's inner face and the seat's face on the top ear when the
/// mullion rests on the joint, and every ear face that meets a node sleeve (the hinge turns
/// there); the bottom ear's lower face bears on the nut's washer. A joint bolt: both faces
/// of each packer, between the beam strip and the web.
pub fn shear_planes_mm(t: &Template, lay: &JointLayout) -> [Vec<f64>; 2] {
    let washer = |b: &crate::template::Bolt| {
        nut_and_washer(b.diameter_mm()).map_or(0.0, |f| f.washer_thickness_mm)
    };
    let hw = &t.hardware;
    let ears = &lay.ear_z_mm;
    let (top, mut heights) = match t.g_outer_faces_mm() {
        Some(f) => (
            f[1] + t.sleeve_proud_mm(),
            vec![f[0], 0.5 * lay.beam_depth_mm],
        ),
        None => (0.5 * lay.beam_depth_mm, Vec::new()),
    };
    heights.extend([ears[0][0], ears[1][1], ears[1][0], ears[2][1]]);
    let bearing = top + washer(&hw.node_bolt);
    let mut node: Vec<f64> = heights.iter().map(|z| bearing - z).collect();
    node.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let joint_bolt = t.joint.as_ref().map_or(&hw.node_bolt, |j| &j.bolt);
    let strip = t
        .sections
        .get(&t.lamellas.a.section)
        .map_or(0.0, |s| s.thickness_mm);
    let first = washer(joint_bolt) + strip;
    let mut joint = vec![
        first,
        first + lay.packer_mm,
        first + lay.packer_mm + lay.web_thickness_mm,
        first + 2.0 * lay.packer_mm + lay.web_thickness_mm,
    ];
    joint.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    [node, joint]
}

/// Checks the node bolt's length against what it clamps: the three ears and sleeves (the
/// beam depth), and the mullion when the G lamellas rest on the joints; a clear error names
/// the key to change. Returns the grips (mm, washers excluded) of the node bolt and of a
/// joint bolt.
pub fn check_node_bolt(t: &Template, lay: &JointLayout) -> Result<[f64; 2], FabricationError> {
    let hw = &t.hardware;
    // The seat plate and the mullion over the top ear, when the mullions rest on the joints.
    let mullion = t.g_outer_faces_mm().map_or(0.0, |f| {
        f[1] - 0.5 * lay.beam_depth_mm + t.sleeve_proud_mm()
    });
    let joint_bolt = t.joint.as_ref().map_or(&hw.node_bolt, |j| &j.bolt);
    let checks = [
        (
            "hardware.node_bolt.length_mm",
            &hw.node_bolt,
            lay.beam_depth_mm + mullion,
        ),
        (
            "joint.bolt.length_mm",
            joint_bolt,
            t.lamellas.a.twin_gap_mm
                + 2.0
                    * t.sections
                        .get(&t.lamellas.a.section)
                        .map_or(0.0, |s| s.thickness_mm),
        ),
    ];
    // The head sits on its washer on the mullion's outer face, between the glass edges and
    // under the press strip (drilled for it where the head reaches it).
    if let (true, Some(p)) = (t.lamellas.g.on_outer_face, &t.panels) {
        let f = nut_and_washer(hw.node_bolt.diameter_mm()).ok_or_else(|| {
            FabricationError::from(crate::BoltError::NoNutTable {
                key: "hardware.node_bolt.thread".into(),
                thread: hw.node_bolt.thread.clone(),
            })
        })?;
        let need = 0.5 * f.washer_outer_mm + HEAD_CLEARANCE_MM;
        if p.edge_clearance_mm < need {
            return Err(FabricationError::key(
                "panels.edge_clearance_mm",
                format!(
                    "{} mm leaves the node bolt's Ø{} washer on the \
                 mullion against the glass edges; at least {need} mm",
                    p.edge_clearance_mm, f.washer_outer_mm
                ),
            ));
        }
        let press = t.press_strip().map_or(0.0, |s| s.thickness_mm);
        let head = t.sleeve_proud_mm() + f.washer_thickness_mm + f.head_height_mm;
        let room = p.thickness_mm + 2.0 * t.gasket_mm() + press;
        if head > room {
            return Err(FabricationError::key(
                "hardware.node_bolt",
                format!(
                    "its head and washer ({head:.1} mm, on the crush sleeve) stand higher than the \
                 gaskets, the glass and the press strip over the mullion ({room:.1} mm)"
                ),
            ));
        }
    }
    for (key, bolt, grip) in checks {
        check_bolt_length(key, bolt, grip, hw.washers_per_bolt)?;
    }
    Ok(checks.map(|c| c.2))
}
