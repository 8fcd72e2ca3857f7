//! The node joints of segmented beams in 3D (see `fabricate::joint`): per node three drilled
//! ears, a web for each beam end of its family, packers either side of every web in the beam
//! gap, two distance sleeves on the node bolt, and the joint bolts through the beam ends.
//! Metres, in each node's hinge frame (`axis`, the family's direction, their cross product).

use crate::assembly::{Finish, MeshPart};
use crate::parts::Part;
use lamella_core::Vec3;

use super::{extras, mesh};
use crate::assembly::solids::{cuboid, drilled_box, tube};
use crate::fabricate::JointReport;
use crate::fabricate::joint::NodeJoint;
use crate::template::Template;

/// Every joint's solids, each named by its part (or bolt) and carrying its part's extras.
pub(super) fn joint_meshes(t: &Template, jr: &JointReport, parts: &[Part]) -> Vec<MeshPart> {
    let l = &jr.layout;
    let mm = 1e-3;
    let part = |suffix: &str| {
        let id = format!("{}-JNT-{suffix}", t.scenario.id_prefix);
        parts.iter().find(|p| p.id == id)
    };
    let (ear, web_u, web_m, packer, sleeve, seat) = (
        part("EAR"),
        part("WU").or(part("W")),
        part("WM").or(part("W")),
        part("PK"),
        part("SLV"),
        part("SEAT"),
    );
    let bore = 0.5 * t.hardware.hole_diameter_mm * mm;
    let mut out = Vec::new();
    for j in &jr.joints {
        // Every piece of the joint says which node it is at (`extras.at`).
        let mut solid = |p: Option<&Part>, build: &dyn Fn(&mut MeshPart)| {
            if let Some(p) = p {
                let mut m = mesh(&p.id, Finish::Hardware, extras(p));
                m.extras["at"] = serde_json::json!(j.node);
                build(&mut m);
                out.push(m);
            }
        };
        let frame = |fam: usize, sign: f64| {
            let d = j.dirs[fam] * sign;
            (d, j.axis.cross(&d))
        };
        // Ears: top and bottom of the first family, middle of the second.
        for (k, z) in l.ear_z_mm.iter().enumerate() {
            let fam = usize::from(k == 1);
            let (d, s) = frame(fam, 1.0);
            let c = j.position + j.axis * (0.5 * (z[0] + z[1]) * mm);
            let half = [
                0.5 * l.ear_length_mm * mm,
                0.5 * l.ear_width_mm * mm,
                0.5 * (z[1] - z[0]) * mm,
            ];
            solid(ear, &|m| cuboid(c, [d, s, j.axis], half, bore, m));
        }
        for end in &j.ends {
            let (d, s) = frame(end.family, end.sign);
            let along = |a: f64, b: f64| (0.5 * (a + b) * mm, 0.5 * (b - a) * mm);
            let (web_c, web_h) = along(l.web_inner_mm, l.web_reach_mm);
            let u = if end.family == 0 {
                l.upper_web_z_mm
            } else {
                l.middle_web_z_mm
            };
            let zs = [u, [-u[1], -u[0]]];
            let web = if end.family == 0 { web_u } else { web_m };
            // The joint bolts of this end pass square through the webs and packers (along
            // `s`): each plate is drilled where a bolt's height lies within it.
            let bolts_in = |z: [f64; 2], centre_d_m: f64| -> Vec<[f64; 2]> {
                [-l.hole_offset_mm, l.hole_offset_mm]
                    .into_iter()
                    .filter(|b| *b > z[0] && *b < z[1])
                    .map(|b| {
                        [
                            l.hole_from_axis_mm * mm - centre_d_m,
                            (b - 0.5 * (z[0] + z[1])) * mm,
                        ]
                    })
                    .collect()
            };
            for z in &zs {
                let c = j.position + d * web_c + j.axis * (0.5 * (z[0] + z[1]) * mm);
                let half = [
                    web_h,
                    0.5 * (z[1] - z[0]) * mm,
                    0.5 * l.web_thickness_mm * mm,
                ];
                let holes = bolts_in(*z, web_c);
                solid(web, &|m| {
                    drilled_box(c, [d, j.axis, s], half, &holes, bore, m)
                });
            }
            // Packers fill the gap either side of the web, from the beam end to the web's end.
            let (pk_c, pk_h) = along(crate::fabricate::JOINT_CLEARANCE_MM, l.web_reach_mm);
            let z = l.packer_z_mm;
            for e in [-1.0, 1.0] {
                let c = j.position
                    + d * pk_c
                    + s * (e * 0.5 * (l.web_thickness_mm + l.packer_mm) * mm)
                    + j.axis * (0.5 * (z[0] + z[1]) * mm);
                let half = [pk_h, 0.5 * (z[1] - z[0]) * mm, 0.5 * l.packer_mm * mm];
                let holes = bolts_in(z, pk_c);
                solid(packer, &|m| {
                    drilled_box(c, [d, j.axis, s], half, &holes, bore, m)
                });
            }
        }
        // The seat plate on the top ear, under the mullion.
        if let Some(p) = seat {
            let (d, s) = frame(0, 1.0);
            let z0 = l.ear_z_mm[0][1];
            let c = j.position + j.axis * ((z0 + 0.5 * p.thickness_mm) * mm);
            let half = [
                0.5 * p.length_mm * mm,
                0.5 * p.width_mm * mm,
                0.5 * p.thickness_mm * mm,
            ];
            solid(Some(p), &|m| cuboid(c, [d, s, j.axis], half, bore, m));
        }
        // Sleeves between the ears, on the bolt.
        for k in 0..2 {
            let (a, b) = (l.ear_z_mm[k + 1][1], l.ear_z_mm[k][0]);
            let c = j.position + j.axis * (0.5 * (a + b) * mm);
            let outer = 0.5 * l.sleeve_outer_mm * mm;
            solid(sleeve, &|m| tube(c, j.axis, outer, bore, (b - a) * mm, m));
        }
    }
    out
}

/// The joint bolts through the beam ends: one per placed hole pair, on the web hole's axis
/// (square to the web), centred on the web.
pub(super) fn joint_bolts(t: &Template, jr: &JointReport) -> Vec<MeshPart> {
    let Some(spec) = &t.joint else {
        return Vec::new();
    };
    let l = &jr.layout;
    let mm = 1e-3;
    // Each joint bolt clamps its web between the packers and the beam's two strips, centred
    // on the web.
    let grip = jr.grips_mm[1] * mm;
    let mut out = Vec::new();
    for j in &jr.joints {
        for (k, end) in j.ends.iter().enumerate() {
            let d = j.dirs[end.family] * end.sign;
            let s = j.axis.cross(&d);
            for (h, z) in [-l.hole_offset_mm, l.hole_offset_mm].iter().enumerate() {
                let c = j.position + d * (l.hole_from_axis_mm * mm) + j.axis * (z * mm);
                let name = format!(
                    "{}-B-{}-J{}{}",
                    t.scenario.id_prefix,
                    j.node,
                    k + 1,
                    ["L", "U"][h]
                );
                let at = super::BoltAt::centred(c, s, grip, super::washer_m(&spec.bolt));
                out.push(super::bolt_solid(&name, &spec.bolt, at));
            }
        }
    }
    out
}

/// Where the node bolt of joint `j` sits: the underside of its head and the hinge axis (the
/// head lies on the side the axis points to), on the washer over the mullion (or the top
/// ear) so the shank runs down through the stack.
pub(super) fn node_bolt_head(t: &Template, jr: &JointReport, j: &NodeJoint) -> (Vec3, Vec3) {
    let mm = 1e-3;
    let top = t
        .g_outer_faces_mm()
        .map_or(jr.layout.beam_depth_mm * 0.5, |f| f[1]);
    let washer = crate::hardware::nut_and_washer(t.hardware.node_bolt.diameter_mm())
        .map_or(0.0, |f| f.washer_thickness_mm);
    let head_face = top + t.sleeve_proud_mm() + washer;
    (j.position + j.axis * (head_face * mm), j.axis)
}
