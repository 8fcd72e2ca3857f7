//! The single-lamella system in 3D: A slats with their half-lap slots, the welded saddles
//! (cap and flange plates as boxes), studs, cross bolts, spacers and the bolts through two G
//! slats. Metres.
//!
//! A slotted slat is modelled as two solids under its part's name: the half across the width
//! that runs through its slots whole, and the slotted half in pieces between the slots.

use crate::assembly::solids::cuboid;
use crate::assembly::sweep::{Hole3, Stretch, hole_centre, sweep};
use crate::assembly::{Finish, MeshPart};
use crate::fabricate::Fabrication;
use crate::fabricate::single::SingleReport;
use crate::parts::{Part, PartKind};
use crate::template::Template;

use super::{BoltAt, Slats, bolt_solid, extras, mesh, washer_m};

/// Whether `p` is an A slat piece this module models (with its slots).
pub(super) fn is_single_a(fab: &Fabrication, p: &Part) -> bool {
    fab.single.is_some() && p.kind == PartKind::Slat && p.family.starts_with('A')
}

/// The A slat pieces of a single-lamella web (into `a_parts`) and its saddles and fasteners
/// (into `hw`).
pub(super) fn meshes(
    t: &Template,
    fab: &Fabrication,
    r: &SingleReport,
    slats: &mut Slats,
    a_parts: &mut Vec<MeshPart>,
    hw: &mut Vec<MeshPart>,
) {
    for p in fab.parts.iter().filter(|p| is_single_a(fab, p)) {
        a_slat(p, r, slats, a_parts);
    }
    let Some(sd) = &t.saddle else { return };
    let a_w = t
        .sections
        .get(&t.lamellas.a.section)
        .map_or(0.0, |s| s.width_mm);
    let a_t = t
        .sections
        .get(&t.lamellas.a.section)
        .map_or(0.0, |s| s.thickness_mm);
    let g_t = t
        .sections
        .get(&t.lamellas.g.section)
        .map_or(0.0, |s| s.thickness_mm);
    let plate = sd.plate_thickness_mm * 1e-3;
    let nw = crate::hardware::nut_and_washer(sd.cross_bolt.diameter_mm());
    let washer = nw.map_or(0.0, |n| n.washer_thickness_mm) * 1e-3;
    let spacer = fab.parts.iter().find(|p| p.kind == PartKind::Spacer);
    for place in &r.saddles {
        let ty = &r.types[place.kind];
        let Some((slat, strip, table)) = slats.get(&place.carrier) else {
            continue;
        };
        let Some((c, f)) = hole_centre(strip, table, place.s_mm * 1e-3, 0.0, slat.offset_mm * 1e-3)
        else {
            continue;
        };
        let n = strip
            .line
            .nodes
            .iter()
            .find(|q| q.id == place.node)
            .map_or(f.width_dir, |q| q.normal);
        // The slat's outer edge at the node, and the up direction square to the slat.
        let up = {
            let u = n - f.t * n.dot(&f.t) - f.across * n.dot(&f.across);
            u.normalize()
        };
        let ruling = f.ruling;
        let out = if ruling.dot(&up) >= 0.0 { 0.5 } else { -0.5 } * a_w * 1e-3;
        let edge = c + ruling * out;
        let cap_c = edge + up * (0.5 * plate);
        let mut cap = mesh(
            &format!("{}-CAP", ty.id),
            Finish::Hardware,
            saddle_extras(fab, &format!("{}-CAP", ty.id)),
        );
        cuboid(
            cap_c,
            [f.t, f.across, up],
            [
                0.5 * ty.length_mm * 1e-3,
                0.5 * ty.cap_width_mm * 1e-3,
                0.5 * plate,
            ],
            0.0,
            &mut cap,
        );
        hw.push(cap);
        // Flange tabs either side: the positive side's as typed (mirrored along the slat when
        // the crossing runs the other way), the negative side's turned half round.
        let z_mid = (0.5 * a_t + sd.clearance_mm) * 1e-3 + 0.5 * plate;
        let depth = sd.flange_depth_mm * 1e-3;
        for side in [1.0, -1.0] {
            let flip = if place.mirrored { -1.0 } else { 1.0 } * side;
            for (k, [x0, x1]) in ty.tabs.iter().enumerate() {
                let (a, b) = (flip * x0 * 1e-3, flip * x1 * 1e-3);
                let id = if ty.tabs.len() == 1 {
                    format!("{}-FL", ty.id)
                } else {
                    format!("{}-FL{}", ty.id, k + 1)
                };
                let mut m = mesh(&id, Finish::Hardware, saddle_extras(fab, &id));
                cuboid(
                    edge + f.t * (0.5 * (a + b)) + f.across * (side * z_mid) - up * (0.5 * depth),
                    [f.t, up, f.across],
                    [0.5 * (b - a).abs(), 0.5 * depth, 0.5 * plate],
                    0.0,
                    &mut m,
                );
                hw.push(m);
            }
        }
        // The stud on the cap, up the node axis.
        let stud_len = sd.stud.length_mm * 1e-3;
        let name = format!("{}-B-{}-S", t.scenario.id_prefix, place.node);
        // A stud welded to the cap: its bare shank from the cap up.
        let at = BoltAt {
            head: edge + up * plate,
            into: up,
            grip_m: None,
        };
        debug_assert!(stud_len > 0.0);
        hw.push(bolt_solid(&name, &sd.stud, at));
        // Cross bolts through the flanges and the slat, head on the positive side.
        let lam = strip.spec.boundary_offsets_m();
        let below = sd.cross_bolt_below_edge_mm * 1e-3;
        let lambda = if out > 0.0 {
            lam[0].max(lam[1]) - below
        } else {
            lam[0].min(lam[1]) + below
        };
        let len = sd.cross_bolt.length_mm * 1e-3;
        let start = (0.5 * a_t + sd.clearance_mm) * 1e-3 + plate + washer;
        for dx in [-ty.bolt_x_mm, ty.bolt_x_mm] {
            let s = (place.s_mm + dx) * 1e-3;
            if let Some((hc, hf)) = hole_centre(strip, table, s, lambda, slat.offset_mm * 1e-3) {
                let name = format!("{}-B-{}-X", t.scenario.id_prefix, place.node);
                // Head on its washer outside the near flange; the grip is both flanges, the
                // slat and the clearances between them.
                let at = BoltAt {
                    head: hc - hf.across * start,
                    into: hf.across,
                    grip_m: Some(2.0 * (start - washer)),
                };
                debug_assert!(len > 2.0 * start);
                hw.push(bolt_solid(&name, &sd.cross_bolt, at));
            }
        }
        if let (Some(sp), true) = (spacer, r.spacers.contains(&place.node)) {
            let mut m = mesh(&sp.id, Finish::Hardware, extras(sp));
            cuboid(
                edge + up * (plate + 0.5 * sp.thickness_mm * 1e-3),
                [f.t, f.across, up],
                [
                    0.5 * sp.length_mm * 1e-3,
                    0.5 * sp.width_mm * 1e-3,
                    0.5 * sp.thickness_mm * 1e-3,
                ],
                0.5 * t.hardware.hole_diameter_mm * 1e-3,
                &mut m,
            );
            hw.push(m);
        }
    }
    // Bolts through two G slats crossing off every A slat, centred on the G stack.
    for node in &r.gg_bolts {
        let point = slats
            .set
            .strips
            .iter()
            .flat_map(|s| s.line.nodes.iter())
            .find(|q| &q.id == node);
        // The G lines are lifted onto their levels: the bolt is placed from the web's node.
        let base = point.and_then(|q| Some((slats.set.web.position(q.vertex.0, q.vertex.1)?, q)));
        if let Some((at, q)) = base {
            let n = q.normal.normalize();
            let mid = (0.5 * a_w + sd.plate_thickness_mm + g_t) * 1e-3;
            let name = format!("{}-B-{}", t.scenario.id_prefix, node);
            let bolt = &t.hardware.node_bolt;
            let stack = BoltAt::centred(at + n * mid, n, 2.0 * g_t * 1e-3, washer_m(bolt));
            hw.push(bolt_solid(&name, bolt, stack));
        }
    }
}

fn saddle_extras(fab: &Fabrication, id: &str) -> serde_json::Value {
    fab.parts
        .iter()
        .find(|p| p.id == id)
        .map_or(serde_json::Value::Null, extras)
}

/// An A slat piece: the half through its slots whole, the slotted half between the slots.
fn a_slat(p: &Part, r: &SingleReport, slats: &mut Slats, a_parts: &mut Vec<MeshPart>) {
    let Some(span) = p.span_s_mm else { return };
    let Some((slat, strip, table)) = slats.get(&p.source) else {
        return;
    };
    let lam = strip.spec.boundary_offsets_m();
    let (l0, l1) = (lam[0].min(lam[1]), lam[0].max(lam[1]));
    let mid = 0.5 * (l0 + l1);
    let holes: Vec<Hole3> = p
        .holes
        .iter()
        .map(|h| {
            Hole3::through(
                (h.x_mm - p.datum_x_mm) * 1e-3,
                l0 + (l1 - l0) * h.y_mm / p.width_mm,
                0.5 * h.diameter_mm * 1e-3,
            )
        })
        .collect();
    // Slots of this piece, and which half they cut (y = width is λ = l1).
    let top = r.outer_top.get(&p.source).copied().unwrap_or(true);
    let mut cuts: Vec<(f64, f64)> = Vec::new();
    let mut upper = None;
    for sl in r.slots.iter().filter(|x| x.slat == p.source) {
        if sl.s_mm < span[0] || sl.s_mm >= span[1] {
            continue;
        }
        cuts.push((
            (sl.s_mm - 0.5 * sl.width_mm) * 1e-3,
            (sl.s_mm + 0.5 * sl.width_mm) * 1e-3,
        ));
        upper = Some(sl.from_outer == top);
    }
    cuts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let tan = [
        p.end_cuts_deg[0].to_radians().tan(),
        p.end_cuts_deg[1].to_radians().tan(),
    ];
    let halves: Vec<([f64; 2], bool)> = match upper {
        None => vec![([l0, l1], false)],
        Some(up) => vec![([l0, mid], !up), ([mid, l1], up)],
    };
    let (s0, s1) = (span[0] * 1e-3, span[1] * 1e-3);
    for (range, slotted) in halves {
        let shift = 0.5 * (range[0] + range[1]) - mid;
        let mut bounds = vec![s0];
        if slotted {
            for (a, b) in &cuts {
                bounds.push(*a);
                bounds.push(*b);
            }
        }
        bounds.push(s1);
        for k in (0..bounds.len()).step_by(2) {
            let (a, b) = (bounds[k], bounds[k + 1]);
            let first = k == 0;
            let last = k + 2 == bounds.len();
            let mine: Vec<Hole3> = holes
                .iter()
                .filter(|h| h.lambda_m >= range[0] && h.lambda_m <= range[1])
                .filter(|h| h.s_m > a && h.s_m < b)
                .copied()
                .collect();
            let mut m = mesh(&p.id, Finish::AFamily, extras(p));
            sweep(
                strip,
                table,
                &Stretch {
                    s_m: [
                        if first { a + shift * tan[0] } else { a },
                        if last { b + shift * tan[1] } else { b },
                    ],
                    lam_m: range,
                    offset_m: slat.offset_mm * 1e-3,
                    thickness_m: p.thickness_mm * 1e-3,
                    end_cut_tan: [
                        if first { tan[0] } else { 0.0 },
                        if last { tan[1] } else { 0.0 },
                    ],
                    holes: &mine,
                    wall_m: None,
                },
                &mut m,
            );
            a_parts.push(m);
        }
    }
}
