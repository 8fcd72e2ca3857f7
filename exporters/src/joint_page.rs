//! The book's node joint page: the three-part joint of the facade to scale in both families'
//! planes, and the glazing over a mullion at a node in section.

use crate::book::{BLACK, BLUE, GREY, RED};
use crate::fmt_fixed;
use crate::pdf::{Font, Page};
use lamella_fabrication::template::Template;

/// Scale of the node joint drawing (1 : `JOINT_SCALE`).
const JOINT_SCALE: f64 = 3.0;

/// The node joint drawn to scale: each family's elements in that family's plane (the ears,
/// the webs welded to them, sleeves, seat and mullion on the node axis, the beam strips' ends
/// and the joint holes), with the figures the welder and the fitter need.
pub(crate) fn joint_page(
    pg: &mut Page,
    t: &Template,
    jr: &lamella_fabrication::fabricate::JointReport,
) {
    let l = &jr.layout;
    let k = 1.0 / JOINT_SCALE;
    let clear = lamella_fabrication::fabricate::JOINT_CLEARANCE_MM;
    let mullion = t.g_outer_faces_mm();
    for (view, origin) in [(0usize, [105.0, 150.0]), (1, [305.0, 150.0])] {
        let at = |s: f64, z: f64| [origin[0] + s * k, origin[1] + z * k];
        let rect = |pg: &mut Page, s: [f64; 2], z: [f64; 2]| {
            pg.polyline(
                &[
                    at(s[0], z[0]),
                    at(s[1], z[0]),
                    at(s[1], z[1]),
                    at(s[0], z[1]),
                ],
                true,
            );
        };
        let title = if view == 0 {
            "First A family: top and bottom elements"
        } else {
            "Second A family: middle element"
        };
        pg.text([origin[0] - 95.0, 245.0], 4.0, Font::Sans, title);
        // Beam strips beyond the clearance, both sides (grey), and the packers.
        pg.pen(GREY, 0.2);
        let h = 0.5 * l.beam_depth_mm;
        for sign in [-1.0, 1.0] {
            let s = [sign * clear, sign * (l.web_reach_mm + 40.0)];
            rect(pg, [s[0].min(s[1]), s[0].max(s[1])], [-h, h]);
        }
        if let Some(f) = mullion {
            rect(
                pg,
                [-l.web_reach_mm - 40.0, l.web_reach_mm + 40.0],
                [f[0], f[1]],
            );
            pg.text(
                at(l.web_reach_mm - 30.0, f[1] + 4.0),
                2.5,
                Font::Sans,
                "mullion",
            );
            rect(pg, [-20.0, 20.0], [h, f[0]]);
        }
        // Ears and webs of this family (red: cut parts).
        pg.pen(RED, 0.35);
        let (ears, webs): (Vec<usize>, [f64; 2]) = if view == 0 {
            (vec![0, 2], l.upper_web_z_mm)
        } else {
            (vec![1], l.middle_web_z_mm)
        };
        for e in &ears {
            let z = l.ear_z_mm[*e];
            rect(pg, [-0.5 * l.ear_length_mm, 0.5 * l.ear_length_mm], z);
        }
        for zz in [webs, [-webs[1], -webs[0]]] {
            for sign in [-1.0f64, 1.0] {
                let s = [sign * l.web_inner_mm, sign * l.web_reach_mm];
                rect(pg, [s[0].min(s[1]), s[0].max(s[1])], zz);
            }
        }
        // The other family's ear(s), sleeves and the node bolt on the axis (grey).
        pg.pen(GREY, 0.2);
        for e in 0..3 {
            if !ears.contains(&e) {
                let z = l.ear_z_mm[e];
                rect(pg, [-0.5 * l.ear_width_mm, 0.5 * l.ear_width_mm], z);
            }
        }
        for s in 0..2 {
            let z = [l.ear_z_mm[s + 1][1], l.ear_z_mm[s][0]];
            rect(pg, [-0.5 * l.sleeve_outer_mm, 0.5 * l.sleeve_outer_mm], z);
        }
        pg.pen(BLACK, 0.25);
        let top = mullion.map_or(h, |f| f[1]);
        pg.line(at(0.0, -h - 25.0), at(0.0, top + 15.0));
        for sign in [-1.0, 1.0] {
            for z in [-l.hole_offset_mm, l.hole_offset_mm] {
                let r = 0.5 * t.hardware.hole_diameter_mm;
                pg.circle(at(sign * l.hole_from_axis_mm, z), r * k);
            }
        }
        // Figures.
        let f = |v: f64| fmt_fixed(v, 0);
        pg.text(
            at(-l.web_reach_mm, -h - 18.0),
            2.5,
            Font::Sans,
            &format!(
                "webs {}-{} mm from the axis; joint holes {} mm out, +/-{} mm; beam ends at {} mm",
                f(l.web_inner_mm),
                f(l.web_reach_mm),
                f(l.hole_from_axis_mm),
                f(l.hole_offset_mm),
                f(clear)
            ),
        );
    }
    glazing_section(pg, t);
    let lines = [
        format!(
            "Scale 1:{JOINT_SCALE}. Red: the element's cut parts in its family's plane (ears {} x {} x {} mm, webs {} mm thick).",
            fmt_fixed(l.ear_length_mm, 0),
            fmt_fixed(l.ear_width_mm, 0),
            fmt_fixed(l.ear_z_mm[0][1] - l.ear_z_mm[0][0], 0),
            fmt_fixed(l.web_thickness_mm, 0)
        ),
        "Grey: beam strips (two per beam, the webs between them with a packer either side), the other family's ear(s),".into(),
        "sleeves, the seat and the mullion. Black: the node bolt's axis and the joint holes.".into(),
        "Weld every web to its ear's face along the marked lines (both sides), square to the ear; the same three".into(),
        format!(
            "elements at every node. Smallest angle between the families {} deg (at {}); packers {} mm.",
            fmt_fixed(l.smallest_angle_deg, 1),
            l.smallest_angle_node,
            fmt_fixed(l.packer_mm, 1)
        ),
        format!(
            "Beam joint holes placed on the web holes' axes ({} holes); beam strips sprung up to {} mm into line ({}).",
            jr.fit.holes_placed,
            fmt_fixed(jr.fit.max_side_shift_mm, 1),
            jr.fit.worst_side_shift
        ),
    ];
    for (r, line) in lines.iter().enumerate() {
        pg.text([15.0, 60.0 - 6.0 * r as f64], 3.2, Font::Sans, line);
    }
}

/// Scale of the glazing section beside the node joint (1 : `GLAZING_SCALE`).
const GLAZING_SCALE: f64 = 2.0;

/// The glazing over a mullion at a node, in section across the mullion: the mullion, the
/// node bolt's head and washer on it, the gaskets and glass either side of the gap between
/// the glass edges, the press strip over them and its screw (drawn beside the node: the
/// screws stay clear of the heads).
fn glazing_section(pg: &mut Page, t: &Template) {
    let (Some(f), Some(p)) = (t.g_outer_faces_mm(), &t.panels) else {
        return;
    };
    let Some(press) = t.press_strip() else {
        return;
    };
    let mullion_w = t
        .sections
        .get(&t.lamellas.g.section)
        .map_or(0.0, |s| s.width_mm);
    let (k, origin) = (1.0 / GLAZING_SCALE, [350.0, 66.0]);
    let at = |x: f64, z: f64| [origin[0] + x * k, origin[1] + (z - f[0]) * k];
    let rect = |pg: &mut Page, x: [f64; 2], z: [f64; 2]| {
        pg.polyline(
            &[
                at(x[0], z[0]),
                at(x[1], z[0]),
                at(x[1], z[1]),
                at(x[0], z[1]),
            ],
            true,
        );
    };
    let g = t.gasket_mm();
    let (c, glass) = (p.edge_clearance_mm, p.thickness_mm);
    let reach = 0.5 * mullion_w + 25.0;
    pg.pen(GREY, 0.2);
    rect(pg, [-0.5 * mullion_w, 0.5 * mullion_w], [f[0], f[1]]);
    // A hollow profile's chamber, and the crush sleeve standing in it on the inner wall, up
    // through the outer wall's bore to the outer face under the washer.
    let wall = t
        .sections
        .get(&t.lamellas.g.section)
        .and_then(|s| s.wall_mm);
    if let Some(w) = wall {
        let inner = 0.5 * mullion_w - w;
        rect(pg, [-inner, inner], [f[0] + w, f[1] - w]);
        if let Some(sl) = &t.lamellas.g.crush_sleeve {
            let (ro, ri) = (0.5 * sl.outer_diameter_mm, 0.5 * sl.inner_diameter_mm);
            pg.pen(BLACK, 0.15);
            for x in [[-ro, -ri], [ri, ro]] {
                rect(pg, x, [f[0] + w, f[1] + sl.proud_mm]);
            }
            pg.text(
                at(-0.5 * mullion_w - 24.0, 0.5 * (f[0] + f[1]) - 1.0),
                2.0,
                Font::Sans,
                "crush sleeve",
            );
            pg.pen(GREY, 0.2);
        }
    }
    pg.pen(BLUE, 0.25);
    for sign in [-1.0f64, 1.0] {
        let x = [sign * c, sign * reach];
        let x = [x[0].min(x[1]), x[0].max(x[1])];
        rect(pg, x, [f[1] + g, f[1] + g + glass]);
        if g > 0.0 {
            let gx = [sign * c, sign * (c + 12.0)];
            let gx = [gx[0].min(gx[1]), gx[0].max(gx[1])];
            rect(pg, gx, [f[1], f[1] + g]);
            rect(pg, gx, [f[1] + g + glass, f[1] + 2.0 * g + glass]);
        }
    }
    let top = f[1] + 2.0 * g + glass;
    pg.pen(GREY, 0.2);
    rect(
        pg,
        [-0.5 * press.width_mm, 0.5 * press.width_mm],
        [top, top + press.thickness_mm],
    );
    let head = lamella_fabrication::hardware::nut_and_washer(t.hardware.node_bolt.diameter_mm());
    pg.pen(BLACK, 0.25);
    if let Some(h) = head {
        // The washer on the crush sleeve's stand-proud.
        let base = f[1] + t.sleeve_proud_mm();
        let r = 0.5 * h.washer_outer_mm;
        rect(pg, [-r, r], [base, base + h.washer_thickness_mm]);
        let hr = 0.75 * t.hardware.node_bolt.diameter_mm();
        rect(
            pg,
            [-hr, hr],
            [
                base + h.washer_thickness_mm,
                base + h.washer_thickness_mm + h.head_height_mm,
            ],
        );
    }
    pg.line(at(0.0, f[0] - 5.0), at(0.0, top + press.thickness_mm + 5.0));
    for (x, z, label) in [
        (reach + 3.0, f[1] + g + 0.5 * glass - 1.0, "glass"),
        (
            0.5 * press.width_mm + 3.0,
            top + 0.5 * press.thickness_mm - 1.0,
            "press strip",
        ),
        (0.5 * mullion_w + 3.0, f[1] + 2.0, "gasket"),
        (0.5 * mullion_w + 3.0, 0.5 * (f[0] + f[1]), "mullion"),
    ] {
        pg.text(at(x, z), 2.0, Font::Sans, label);
    }
    let screw = p
        .glazing
        .as_ref()
        .and_then(|g| g.press_strip_screw.as_ref());
    let mut notes = vec![
        format!("Glazing over a mullion at a node, in section, 1:{GLAZING_SCALE}:"),
        format!(
            "glass {} mm on {} mm gaskets both faces, its edges {} mm off the mullion's axis;",
            fmt_fixed(glass, 0),
            fmt_fixed(g, 0),
            fmt_fixed(c, 0)
        ),
        format!(
            "the node bolt's head on its washer under the {} x {} mm press strip;",
            fmt_fixed(press.width_mm, 0),
            fmt_fixed(press.thickness_mm, 0)
        ),
    ];
    if let Some(nw) =
        lamella_fabrication::hardware::nut_and_washer(t.hardware.node_bolt.diameter_mm())
    {
        notes.push(format!(
            "at the node its corners are cut back to {} mm off the bolt (glass_order.csv node_cuts);",
            fmt_fixed(
                0.5 * nw.washer_outer_mm
                    + lamella_fabrication::fabricate::joint::GLASS_CLEAR_OF_WASHER_MM,
                0
            )
        ));
    }
    match &t.lamellas.g.crush_sleeve {
        Some(sl) => notes.push(format!(
            "the washer bears on the crush sleeve alone, {} mm proud of the mullion's face.",
            fmt_fixed(sl.proud_mm, 1)
        )),
        None => notes.push("the washer bears on the mullion's outer face.".into()),
    }
    if let Some(s) = screw {
        notes.push(format!(
            "Press strip screws {}, at most {} mm apart,",
            s.designation,
            fmt_fixed(s.spacing_mm, 0)
        ));
        notes.push("through the gap between the glass edges, clear of the node bolts.".into());
    }
    for (r, line) in notes.iter().enumerate() {
        pg.text([245.0, 58.0 - 4.0 * r as f64], 2.5, Font::Sans, line);
    }
}
