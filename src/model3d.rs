//! The assembly in 3D (metres, Z up): every slat swept along its strip, blocks and spacers as
//! boxes on the strips, bolts as prisms on the node axes, glass panels as thin plates on their
//! web triangles. The exporters get triangle meshes grouped by family.
//!
//! A slat occupies, at centre-curve parameter `t`, the cross-section
//! `c + λ·r̂ + (d + e)·a` for `λ` across the strip's width range and `e` within ±thickness/2,
//! with `a` the normal of the slat's plane, `r̂` the strip model's ruling (unit component across
//! the strip) and `d` the slat's offset. Its stretch along the slat (`span_s_mm`) is mapped to
//! `t` through the slat's own arc length; beyond the curve's ends (overhangs) the section
//! continues straight along the end tangent.

use lamella_core::Vec3;
use lamella_core::strips::FeatureKind;
use lamella_exporters::gltf::{Finish, Group, MeshPart};
use lamella_fabrication::parts::{Part, PartKind};
use serde_json::json;

use crate::fabricate::Fabrication;
use crate::pipeline::StripSet;
use crate::sweep::{Hole3, arc_table, orient_outward, push_quad, sweep};
use crate::template::Template;

/// A prism of `sides` sides around `axis` through `c` (a bolt), radius and length in metres.
fn prism(c: Vec3, axis: Vec3, radius: f64, length: f64, sides: usize, mesh: &mut MeshPart) {
    let a = axis.normalize();
    let helper = if a.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = a.cross(&helper).normalize();
    let v = a.cross(&u);
    let ring = |k: usize| {
        let ang = std::f64::consts::TAU * k as f64 / sides as f64;
        (u * ang.cos() + v * ang.sin(), ang)
    };
    let base = mesh.positions.len() as u32;
    for k in 0..sides {
        let (r, _) = ring(k);
        for e in [-0.5, 0.5] {
            let p = c + r * radius + a * (e * length);
            mesh.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            mesh.normals.push([r.x as f32, r.y as f32, r.z as f32]);
        }
    }
    for k in 0..sides as u32 {
        let j = (k + 1) % sides as u32;
        push_quad(
            mesh,
            [
                base + 2 * k,
                base + 2 * j,
                base + 2 * j + 1,
                base + 2 * k + 1,
            ],
        );
    }
    for e in [-0.5f64, 0.5] {
        let cb = mesh.positions.len() as u32;
        let n = a * e.signum();
        for k in 0..sides {
            let (r, _) = ring(k);
            let p = c + r * radius + a * (e * length);
            mesh.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            mesh.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
        for k in 1..sides as u32 - 1 {
            mesh.indices.extend_from_slice(&[cb, cb + k, cb + k + 1]);
        }
    }
    orient_outward(mesh);
}

fn mesh(name: &str, finish: Finish, extras: serde_json::Value) -> MeshPart {
    MeshPart {
        name: name.to_string(),
        finish,
        positions: Vec::new(),
        normals: Vec::new(),
        indices: Vec::new(),
        faces: Vec::new(),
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

fn thread_mm(thread: &str) -> f64 {
    thread.trim_start_matches(['M', 'm']).parse().unwrap_or(8.0)
}

/// The assembly as mesh groups (A families, G, hardware, glass).
pub fn assembly(t: &Template, set: &StripSet, fab: &Fabrication) -> Vec<Group> {
    let mut a_parts = Vec::new();
    let mut g_parts = Vec::new();
    let mut hw = Vec::new();
    let mut glass = Vec::new();
    let slat_by_id = |id: &str| set.slats.iter().find(|s| s.id == id);
    let strip_by_id = |id: &str| set.strips.iter().find(|s| s.id == id);
    let mut tables: std::collections::HashMap<String, Vec<(f64, f64)>> = Default::default();
    for p in &fab.parts {
        let (Some(span), Some(slat)) = (p.span_s_mm, slat_by_id(&p.source)) else {
            continue;
        };
        let Some(strip) = strip_by_id(&slat.strip) else {
            continue;
        };
        let table = tables
            .entry(slat.id.clone())
            .or_insert_with(|| arc_table(strip, slat));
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
        let d = slat.offset_mm * 1e-3
            + if p.kind == PartKind::PressStrip {
                0.5 * (t
                    .sections
                    .get(&t.lamellas.g.section)
                    .map_or(0.0, |s| s.thickness_mm)
                    + p.thickness_mm)
                    * 1e-3
            } else {
                0.0
            };
        // Holes through the slat, at their place along it (part x from the datum) and across.
        let holes: Vec<Hole3> = if p.nested {
            p.holes
                .iter()
                .map(|h| Hole3 {
                    s_m: (h.x_mm - p.datum_x_mm) * 1e-3,
                    lambda_m: l0 + (l1 - l0) * h.y_mm / p.width_mm,
                    radius_m: 0.5 * h.diameter_mm * 1e-3,
                })
                .collect()
        } else {
            Vec::new()
        };
        sweep(
            strip,
            table,
            span[0] * 1e-3,
            span[1] * 1e-3,
            [l0, l1],
            d,
            p.thickness_mm * 1e-3,
            &holes,
            &mut m,
        );
        if is_a {
            a_parts.push(m)
        } else {
            g_parts.push(m)
        }
    }
    // Blocks between the twins of every double lamella, at each joint marked on side 1.
    let a = &t.lamellas.a;
    if let Some(block) = fab.parts.iter().find(|p| p.kind == PartKind::Block) {
        for slat in set
            .slats
            .iter()
            .filter(|s| s.id.ends_with('1') && s.strip.contains("-A"))
        {
            let Some(strip) = strip_by_id(&slat.strip) else {
                continue;
            };
            let table = tables
                .entry(slat.id.clone())
                .or_insert_with(|| arc_table(strip, slat));
            let lam = strip.spec.boundary_offsets_m();
            for f in slat
                .features
                .iter()
                .filter(|f| f.kind == FeatureKind::Node || fab.mid_points.contains(&f.node))
            {
                for side in [-1.0, 1.0] {
                    let s_a = f.s_mm + side * 0.5 * a.twin_gap_mm;
                    let s_b = s_a + side * a.block_length_mm;
                    let mut m = mesh(&block.id, Finish::Hardware, extras(block));
                    sweep(
                        strip,
                        table,
                        s_a.min(s_b) * 1e-3,
                        s_a.max(s_b) * 1e-3,
                        [lam[0].min(lam[1]), lam[0].max(lam[1])],
                        0.0,
                        a.twin_gap_mm * 1e-3,
                        &[],
                        &mut m,
                    );
                    hw.push(m);
                }
            }
        }
    }
    // Points on the node axes: A–A nodes, and the mid-grid connections (A-edge midpoints a G
    // lamella is bolted to), each once.
    let mut seen = std::collections::BTreeSet::new();
    let mut nodes = Vec::new();
    let mut mids = Vec::new();
    for strip in &set.strips {
        for p in &strip.line.nodes {
            let is_node =
                strip.line.role == lamella_core::Role::A && p.feature == Some(FeatureKind::Node);
            let is_mid = strip.line.role == lamella_core::Role::G && fab.mid_points.contains(&p.id);
            if (is_node || is_mid) && seen.insert(p.id.clone()) {
                if is_node { nodes.push(p) } else { mids.push(p) }
            }
        }
    }
    let bolt_mesh = |p: &lamella_core::strips::LinePoint, bolt: &crate::template::Bolt| {
        let name = format!("{}-B-{}", t.scenario.id_prefix, p.id);
        let mut m = mesh(
            &name,
            Finish::Hardware,
            json!({"kind": "bolt", "designation": bolt.designation()}),
        );
        prism(
            p.position,
            p.normal,
            0.5 * thread_mm(&bolt.thread) * 1e-3,
            bolt.length_mm * 1e-3,
            12,
            &mut m,
        );
        m
    };
    for p in &nodes {
        hw.push(bolt_mesh(p, &t.hardware.node_bolt));
    }
    if let Some(mid_bolt) = &t.hardware.mid_bolt {
        for p in &mids {
            hw.push(bolt_mesh(p, mid_bolt));
        }
    }
    // Level spacers on the node axes, between the two levels.
    if let Some(spacer) = fab
        .parts
        .iter()
        .find(|p| p.kind == PartKind::Spacer && p.nested)
    {
        for p in &nodes {
            let mut m = mesh(&spacer.id, Finish::Hardware, extras(spacer));
            let r = 0.5 * spacer.width_mm * std::f64::consts::SQRT_2 * 1e-3;
            prism(
                p.position,
                p.normal,
                r,
                spacer.thickness_mm * 1e-3,
                4,
                &mut m,
            );
            hw.push(m);
        }
    }
    // Glass: each panel over its four web corners, as a thin plate along the web normal.
    for info in &fab.panels {
        let pts: Vec<Vec3> = info
            .corners
            .iter()
            .filter_map(|id| lamella_core::webjson::parse_node_id(id))
            .filter_map(|(i, j)| set.web.position(i, j))
            .collect();
        if pts.len() != 4 {
            continue;
        }
        let Some(part) = fab.parts.iter().find(|p| p.id == info.id) else {
            continue;
        };
        let mut m = mesh(&info.id, Finish::Glass, extras(part));
        let n = (pts[2] - pts[0]).cross(&(pts[3] - pts[1])).normalize();
        let h = 0.5 * part.thickness_mm * 1e-3;
        for side in [-1.0, 1.0] {
            let base = m.positions.len() as u32;
            for p in &pts {
                let q = p + n * (side * h);
                m.positions.push([q.x as f32, q.y as f32, q.z as f32]);
                let nn = n * side;
                m.normals.push([nn.x as f32, nn.y as f32, nn.z as f32]);
            }
            push_quad(&mut m, [base, base + 1, base + 2, base + 3]);
        }
        // Edges of the plate, so it is a closed solid.
        for k in 0..4 {
            let (p, q) = (pts[k], pts[(k + 1) % 4]);
            let out = ((p + q) * 0.5 - (pts[0] + pts[1] + pts[2] + pts[3]) * 0.25).normalize();
            let base = m.positions.len() as u32;
            for v in [p - n * h, q - n * h, q + n * h, p + n * h] {
                m.positions.push([v.x as f32, v.y as f32, v.z as f32]);
                m.normals.push([out.x as f32, out.y as f32, out.z as f32]);
            }
            push_quad(&mut m, [base, base + 1, base + 2, base + 3]);
        }
        orient_outward(&mut m);
        glass.push(m);
    }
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
