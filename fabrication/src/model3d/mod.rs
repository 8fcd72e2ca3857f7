//! The assembly in 3D (metres, Z up): every slat swept along its strip, blocks and spacers as
//! boxes on the strips, bolts as prisms on the node axes, glass panels as their cut outlines
//! on the web triangles they were developed from. The exporters get triangle meshes grouped by family.
//!
//! A slat occupies, at centre-curve parameter `t`, the cross-section
//! `c + λ·r̂ + (d + e)·a` for `λ` across the strip's width range and `e` within ±thickness/2,
//! with `a` the normal of the slat's plane, `r̂` the strip model's ruling (unit component across
//! the strip) and `d` the slat's offset. Its stretch along the slat (`span_s_mm`) is mapped to
//! `t` through the slat's own arc length; beyond the curve's ends (overhangs) the section
//! continues straight along the end tangent.

use crate::assembly::{Finish, Group, MeshPart};
use crate::parts::{Part, PartKind};
use crate::slats::Slat;
use lamella_core::strips::Strip;
use serde_json::json;

use crate::assembly::sweep::{ArcTable, Hole3, Stretch, arc_table, hole_centre, sweep};
use crate::fabricate::Fabrication;
use crate::pipeline::StripSet;
use crate::template::Template;

mod bolts;
mod glass;
mod joint;
mod mullion;
mod single;
use crate::assembly::solids::{cuboid, perpendicular};
use bolts::{BoltAt, LIFT_STEP_M, bolt_solid, grip_of, on_stack, rise_above, washer_m};

/// A slat, its strip and its arc-length table `(t, s_m)`.
type SlatView<'a, 'b> = (&'a Slat, &'a Strip, &'b ArcTable);

/// The slats of a strip set by ID with their strips and arc-length tables (built once each).
struct Slats<'a> {
    set: &'a StripSet,
    tables: std::collections::HashMap<String, ArcTable>,
}

impl<'a> Slats<'a> {
    /// Slat `id`, its strip and its arc-length table.
    fn get(&mut self, id: &str) -> Option<SlatView<'a, '_>> {
        let set = self.set;
        let slat = set.slats.iter().find(|s| s.id == id)?;
        let strip = set.strips.iter().find(|s| s.id == slat.strip)?;
        let table = self
            .tables
            .entry(slat.id.clone())
            .or_insert_with(|| arc_table(strip, slat));
        Some((slat, strip, table))
    }
}

/// The bolt at point `id`: the system's `bolt`, or a longer one where its stack needs it.
fn sized(bolt: &crate::template::Bolt, fab: &Fabrication, id: &str) -> crate::template::Bolt {
    match fab.bolt_lengths.get(id) {
        Some(&l) => crate::template::Bolt {
            length_mm: l,
            ..bolt.clone()
        },
        None => bolt.clone(),
    }
}

fn mesh(name: &str, finish: Finish, extras: serde_json::Value) -> MeshPart {
    MeshPart {
        name: name.to_string(),
        finish,
        positions: Vec::new(),
        normals: Vec::new(),
        indices: Vec::new(),
        faces: Vec::new(),
        circles: Vec::new(),
        extras,
    }
}

fn extras(p: &Part) -> serde_json::Value {
    json!({
        "kind": p.kind.name(), "family": p.family, "level": p.level, "material": p.material,
        "thickness_mm": p.thickness_mm, "width_mm": p.width_mm, "length_mm": p.length_mm,
        "quantity": p.quantity, "holes": p.holes.len(), "source": p.source,
    })
}

/// Where a block cut `length_mm` long lies along the first twin (metres, the sweep's
/// coordinate): the plan places it along that twin, whose line runs beside the gap's
/// centre, longer or shorter than it where the lamella bends; the block is laid that long on
/// the centre (the reference line at offset 0). Its end at its joint stays where the plan
/// sets it off the bolt; a filler between two joints keeps its middle. Beyond the slat's
/// ends the sweep runs straight, and both lines are as long.
fn cut_length_on_centre(
    strip: &Strip,
    table: &ArcTable,
    b: &crate::fabricate::blocks::BlockPlace,
    length_mm: f64,
) -> [f64; 2] {
    let s = [b.s_mm[0] * 1e-3, b.s_mm[1] * 1e-3];
    let ((ta, out_a), (tb, out_b)) = (table.t_at(s[0]), table.t_at(s[1]));
    let inside = (s[1] - s[0]) - out_b.max(0.0) + out_a.min(0.0);
    let centre = crate::slats::slat_arc_length(strip, 0.0, ta, tb) + (s[1] - s[0] - inside);
    if !(inside > 0.0 && centre > 0.0) {
        return s;
    }
    let along = (s[1] - s[0]) * length_mm * 1e-3 / centre;
    match (b.to_node.is_some(), b.side > 0) {
        (true, _) => {
            let mid = 0.5 * (s[0] + s[1]);
            [mid - 0.5 * along, mid + 0.5 * along]
        }
        (false, true) => [s[0], s[0] + along],
        (false, false) => [s[1] - along, s[1]],
    }
}

/// The assembly as mesh groups (A families, G, hardware, glass).
pub fn assembly(t: &Template, set: &StripSet, fab: &Fabrication) -> Vec<Group> {
    let mut a_parts = Vec::new();
    let mut g_parts = Vec::new();
    let mut hw = Vec::new();
    let mut glass = Vec::new();
    let mut slats = Slats {
        set,
        tables: Default::default(),
    };
    for p in &fab.parts {
        let Some(span) = p.span_s_mm else { continue };
        if single::is_single_a(fab, p) {
            continue;
        }
        let Some((slat, strip, table)) = slats.get(&p.source) else {
            continue;
        };
        let is_a =
            matches!(p.kind, PartKind::Slat | PartKind::BeamStrip) && p.family.starts_with('A');
        let mut m = mesh(
            &p.id,
            if is_a {
                Finish::AFamily
            } else {
                Finish::GFamily
            },
            extras(p),
        );
        let lam = strip.spec.boundary_offsets_m();
        let (l0, l1) = match p.kind {
            // A mullion stands on the strip centred, its section across the width.
            PartKind::Mullion | PartKind::PressStrip => {
                (-0.5 * p.width_mm * 1e-3, 0.5 * p.width_mm * 1e-3)
            }
            _ => (lam[0].min(lam[1]), lam[0].max(lam[1])),
        };
        // A press strip lies on the glass over its mullion, on the mullion's outer side (the
        // slat plane's normal of a lying strip is against the web normal).
        let d = slat.offset_mm * 1e-3
            + if p.kind == PartKind::PressStrip {
                let outward = if t.lamellas.g.on_outer_face {
                    -1.0
                } else {
                    1.0
                };
                outward * t.press_strip_above_mullion_mm(p.thickness_mm) * 1e-3
            } else {
                0.0
            };
        // Holes through the slat, at their place along it (part x from the datum) and across;
        // a hollow mullion is drilled wall by wall at its node bolts.
        let hollow = mullion::hollow(t, p, [l0, l1]);
        let holes: Vec<Hole3> = if let Some(profile) = &hollow {
            profile.holes.clone()
        } else if p.nested {
            p.holes
                .iter()
                .map(|h| {
                    Hole3::through(
                        (h.x_mm - p.datum_x_mm) * 1e-3,
                        l0 + (l1 - l0) * h.y_mm / p.width_mm,
                        0.5 * h.diameter_mm * 1e-3,
                    )
                })
                .collect()
        } else {
            Vec::new()
        };
        sweep(
            strip,
            table,
            &Stretch {
                s_m: [span[0] * 1e-3, span[1] * 1e-3],
                lam_m: [l0, l1],
                offset_m: d,
                thickness_m: p.thickness_mm * 1e-3,
                end_cut_tan: [
                    p.end_cuts_deg[0].to_radians().tan(),
                    p.end_cuts_deg[1].to_radians().tan(),
                ],
                holes: &holes,
                wall_m: hollow.as_ref().map(|h| h.wall_m),
            },
            &mut m,
        );
        if let Some(hollow) = &hollow {
            hw.extend(mullion::crush_sleeves(
                t,
                p,
                hollow,
                strip,
                table,
                slat,
                p.thickness_mm * 1e-3,
            ));
        }
        if is_a {
            a_parts.push(m)
        } else {
            g_parts.push(m)
        }
    }
    // Blocks between the twins of every double lamella, where the block plan put them.
    let a = &t.lamellas.a;
    let block_parts: std::collections::BTreeMap<&str, &Part> = fab
        .parts
        .iter()
        .filter(|p| p.kind == PartKind::Block)
        .map(|p| (p.id.as_str(), p))
        .collect();
    for b in &fab.blocks {
        let (Some((_, strip, table)), Some(block)) =
            (slats.get(&b.slat), block_parts.get(b.part.as_str()))
        else {
            continue;
        };
        let lam = strip.spec.boundary_offsets_m();
        let mut m = mesh(&block.id, Finish::Hardware, extras(block));
        m.extras["at"] = json!(format!("{}/{}", b.node, b.slat));
        let s_m = cut_length_on_centre(strip, table, b, b.length_mm);
        sweep(
            strip,
            table,
            &Stretch::plain(
                s_m,
                [lam[0].min(lam[1]), lam[0].max(lam[1])],
                0.0,
                a.twin_gap_mm * 1e-3,
            ),
            &mut m,
        );
        hw.push(m);
    }
    // A splice plate over every split of a slat, on the slat's outer face (away from its twin;
    // the +a side of a single slat), as long as the template says, centred on the cut.
    if let Some(splice) = fab.parts.iter().find(|p| p.kind == PartKind::SplicePlate) {
        let pieces: Vec<&Part> = fab
            .parts
            .iter()
            .filter(|p| p.kind == PartKind::Slat && p.span_s_mm.is_some())
            .collect();
        for w in pieces.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (Some(sa), Some(sb)) = (a.span_s_mm, b.span_s_mm) else {
                continue;
            };
            let Some((slat, strip, table)) = slats.get(&a.source).filter(|_| a.source == b.source)
            else {
                continue;
            };
            let cut_mm = 0.5 * (sa[1] + sb[0]);
            let side = if slat.offset_mm < 0.0 { -1.0 } else { 1.0 };
            let d =
                slat.offset_mm * 1e-3 + side * 0.5 * (a.thickness_mm + splice.thickness_mm) * 1e-3;
            let lam = strip.spec.boundary_offsets_m();
            let is_a = a.family.starts_with('A');
            let finish = if is_a {
                Finish::AFamily
            } else {
                Finish::GFamily
            };
            let mut m = mesh(&splice.id, finish, extras(splice));
            sweep(
                strip,
                table,
                &Stretch::centred(
                    cut_mm,
                    splice.length_mm,
                    [lam[0].min(lam[1]), lam[0].max(lam[1])],
                    d,
                    splice.thickness_mm * 1e-3,
                ),
                &mut m,
            );
            if is_a {
                a_parts.push(m)
            } else {
                g_parts.push(m)
            }
        }
    }
    if let Some(r) = &fab.single {
        single::meshes(t, fab, r, &mut slats, &mut a_parts, &mut hw);
        return groups_of(a_parts, g_parts, hw, glass);
    }
    // Facade: a bar spacer in the gap of every beam at each spacer hole of its first strip.
    if let Some(spacer) = fab
        .parts
        .iter()
        .find(|p| p.kind == PartKind::Spacer && !p.nested)
    {
        for p in fab.parts.iter().filter(|p| p.kind == PartKind::BeamStrip) {
            let Some(span) = p.span_s_mm else { continue };
            let Some((slat, strip, table)) = slats.get(&p.source) else {
                continue;
            };
            // Spacers couple the two strips of a beam: modelled once, on the first.
            if !slat.role.counts_couplings() {
                continue;
            }
            let lam = strip.spec.boundary_offsets_m();
            let (l0, l1) = (lam[0].min(lam[1]), lam[0].max(lam[1]));
            let bore = 0.5 * t.hardware.hole_diameter_mm * 1e-3;
            let spacer_holes = p.holes.iter().filter(|h| h.feature == "spacer");
            for (k, h) in spacer_holes.enumerate() {
                let s_mm = h.x_mm - p.datum_x_mm;
                debug_assert!(s_mm >= span[0] && s_mm <= span[1]);
                let l = l0 + (l1 - l0) * h.y_mm / p.width_mm;
                let Some((c, f)) = hole_centre(strip, table, s_mm * 1e-3, l, 0.0) else {
                    continue;
                };
                // The bar as cut: a straight block bored through the gap, square to the
                // strips at its bolt (the strips bend less than 0.02 mm over its length).
                let mut m = mesh(&spacer.id, Finish::Hardware, extras(spacer));
                m.extras["at"] = json!(format!("{}-SP{}", p.id, k + 1));
                let half = [
                    0.5 * spacer.length_mm * 1e-3,
                    0.5 * spacer.width_mm * 1e-3,
                    0.5 * a.twin_gap_mm * 1e-3,
                ];
                cuboid(c, [f.t, f.width_dir, f.across], half, bore, &mut m);
                hw.push(m);
                // The spacer bolt through both strips and the spacer, centred on the gap.
                if let Some(b) = &t.hardware.spacer_bolt {
                    let rest = p.id.strip_prefix(&format!("{}-", t.scenario.id_prefix));
                    let name = format!(
                        "{}-B-{}-SP{}",
                        t.scenario.id_prefix,
                        rest.unwrap_or(&p.id),
                        k + 1
                    );
                    let at = match grip_of(fab, "spacer bolt") {
                        Some(g) => BoltAt::centred(c, f.across, g, washer_m(b)),
                        None => BoltAt::shank(c, f.across, b.length_mm * 1e-3),
                    };
                    hw.push(bolt_solid(&name, b, at));
                }
            }
        }
    }
    // Points on the node axes: A–A nodes, and the mid-grid connections (A-edge midpoints a G
    // lamella is bolted to), each once, on the axes the stacks were measured along.
    let axes = &fab.bolt_axes;
    let (mids, nodes): (Vec<_>, Vec<_>) =
        axes.values().partition(|p| fab.mid_points.contains(&p.id));
    // A bolt on a node axis: centred on its stack (`grip` metres) at `shift` along the web
    // normal, head on the side against the normal; with no grip, its shank centred there.
    let bolt_mesh = |p: &lamella_core::strips::LinePoint,
                     bolt: &crate::template::Bolt,
                     shift: f64,
                     grip: Option<f64>| {
        let name = format!("{}-B-{}", t.scenario.id_prefix, p.id);
        let n = p.normal.normalize();
        let c = p.position + n * shift;
        let at = match grip {
            Some(g) => BoltAt::centred(c, n, g, washer_m(bolt)),
            None => BoltAt::shank(c, n, bolt.length_mm * 1e-3),
        };
        bolt_solid(&name, bolt, at)
    };
    // A node joint's bolt runs on the hinge axis with its head over the stack; elsewhere the
    // bolt is centred on the node along the web normal.
    let hinge: std::collections::BTreeMap<&str, &crate::fabricate::joint::NodeJoint> = fab
        .joint
        .iter()
        .flat_map(|jr| jr.joints.iter().map(|j| (j.node.as_str(), j)))
        .collect();
    for p in &nodes {
        match (fab.joint.as_ref(), hinge.get(p.id.as_str())) {
            (Some(jr), Some(j)) => {
                let (head, axis) = joint::node_bolt_head(t, jr, j);
                let name = format!("{}-B-{}", t.scenario.id_prefix, p.id);
                // A plain washer rests on the high side of the crush sleeve's end, which is
                // square to the mullion while the bolt leans: the head is lifted by what the
                // end rises above the washer's plane, rounded up to 0.1 mm (so that the node
                // bolts come in a few shapes, each written once), and the nut stays on the
                // lower ear: the bolt clamps that much more than the stack.
                let sleeve = hw.iter().find(|m| m.name == format!("{name}-CS"));
                let w = washer_m(&t.hardware.node_bolt);
                let rise = sleeve.map_or(0.0, |m| rise_above(m, head - axis * w, axis));
                let lift = (rise / LIFT_STEP_M).ceil() * LIFT_STEP_M;
                let at = BoltAt {
                    head: head + axis * lift,
                    into: -axis,
                    grip_m: Some(jr.grips_mm[0] * 1e-3 + lift),
                };
                hw.push(bolt_solid(&name, &t.hardware.node_bolt, at));
            }
            _ => match fab.bolt_stacks.get(&p.id) {
                // On its own stack, head on the side against the normal.
                Some(st) => hw.push(bolt_solid(
                    &format!("{}-B-{}", t.scenario.id_prefix, p.id),
                    &sized(&t.hardware.node_bolt, fab, &p.id),
                    on_stack(p, st, false, washer_m(&t.hardware.node_bolt)),
                )),
                None => hw.push(bolt_mesh(
                    p,
                    &t.hardware.node_bolt,
                    0.0,
                    grip_of(fab, "node bolt"),
                )),
            },
        }
    }
    if let Some(mid_bolt) = &t.hardware.mid_bolt {
        // A mid-grid bolt joins the G slat to the one A lamella through that point, on the
        // bottom or the top level: its head rests on the G slat's far face and the shank runs
        // through that lamella (offsets along the web normal, top positive).
        let level_of: std::collections::BTreeMap<&str, &str> = set
            .slats
            .iter()
            .filter(|s| s.role.is_a())
            .flat_map(|s| {
                s.features
                    .iter()
                    .map(move |f| (f.node.as_str(), s.level.as_str()))
            })
            .collect();
        let g_half = 0.5
            * t.sections
                .get(&t.lamellas.g.section)
                .map_or(0.0, |s| s.thickness_mm)
            * 1e-3;
        // The stack runs from the G slat's far face through the lamella: the grip of the
        // schedule (the bolt's own length where it gives none).
        let grip = grip_of(fab, "mid-grid bolt");
        let stack = grip.unwrap_or(mid_bolt.length_mm * 1e-3);
        // The schedule's head side: on the lying slat, wherever it lies.
        let heads: std::collections::BTreeMap<&str, bool> = fab
            .bolts
            .iter()
            .map(|r| (r.point.as_str(), r.head_up))
            .collect();
        for p in &mids {
            let n = p.normal.normalize();
            // Head up on a bottom-level lamella's G slat, down on a top-level one's.
            let (shift, into) = match level_of.get(p.id.as_str()) {
                Some(&"B") => (g_half - 0.5 * stack, -n),
                Some(&"T") => (0.5 * stack - g_half, n),
                _ => (0.0, n),
            };
            let name = format!("{}-B-{}", t.scenario.id_prefix, p.id);
            let c = p.position + n * shift;
            let at = match (fab.bolt_stacks.get(&p.id), grip) {
                (Some(st), _) => {
                    let up = heads.get(p.id.as_str()).copied();
                    on_stack(p, st, up.unwrap_or(into.dot(&n) < 0.0), washer_m(mid_bolt))
                }
                (None, Some(g)) => BoltAt::centred(c, into, g, washer_m(mid_bolt)),
                (None, None) => BoltAt::shank(c, into, stack),
            };
            hw.push(bolt_solid(&name, &sized(mid_bolt, fab, &p.id), at));
        }
    }
    // Facade: the node joints and the joint bolts through the beam ends.
    if let Some(jr) = &fab.joint {
        hw.extend(joint::joint_meshes(t, jr, &fab.parts));
        hw.extend(joint::joint_bolts(t, jr));
    }
    // Level spacers on the node axes, between the two levels.
    if let Some(spacer) = fab
        .parts
        .iter()
        .find(|p| p.kind == PartKind::Spacer && p.nested)
    {
        // Drilled for the node bolt as the flat part is; square to the node axis.
        let bore = spacer
            .holes
            .first()
            .map_or(0.0, |h| 0.5 * h.diameter_mm * 1e-3);
        for p in nodes.iter().filter(|p| !fab.edge_nodes.contains(&p.id)) {
            let mut m = mesh(&spacer.id, Finish::Hardware, extras(spacer));
            m.extras["at"] = json!(p.id);
            let n = p.normal.normalize();
            // Its sides along the lying slat passing nearest (see `fabricate::spacers`).
            let u = fab.spacer_along.get(&p.id).map_or_else(
                || perpendicular(n),
                |a| {
                    (lamella_core::Vec3::from(*a) - n * n.dot(&lamella_core::Vec3::from(*a)))
                        .normalize()
                },
            );
            let half = 0.5 * spacer.width_mm * 1e-3;
            cuboid(
                p.position,
                [u, n.cross(&u), n],
                [half, half, 0.5 * spacer.thickness_mm * 1e-3],
                bore,
                &mut m,
            );
            hw.push(m);
        }
    }
    // Glass: each panel's cut outline mapped back onto the web triangles it was developed
    // from, on its gasket over the mullions (see `glass`).
    for info in &fab.panels {
        let Some(part) = fab.parts.iter().find(|p| p.id == info.id) else {
            continue;
        };
        if let Some(m) = glass::glass_mesh(info, part, mesh(&info.id, Finish::Glass, extras(part)))
        {
            glass.push(m);
        }
    }
    groups_of(a_parts, g_parts, hw, glass)
}

/// The non-empty groups, in the order the writers list them.
fn groups_of(
    a_parts: Vec<MeshPart>,
    g_parts: Vec<MeshPart>,
    hw: Vec<MeshPart>,
    glass: Vec<MeshPart>,
) -> Vec<Group> {
    let mut groups = Vec::new();
    for (name, parts) in [
        ("A lamellas", a_parts),
        ("G lamellas", g_parts),
        ("hardware", hw),
        ("glass", glass),
    ] {
        if !parts.is_empty() {
            groups.push(Group {
                name: name.into(),
                parts,
            });
        }
    }
    groups
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_hollow;
#[cfg(test)]
mod tests_stacks;
