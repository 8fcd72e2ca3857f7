//! The single-lamella system (`[saddle]`): one standing slat per A lamella, half-lap slots where
//! two A families cross, lying G slats stacked on the A level's outer edge and fastened at
//! every node by a welded steel saddle over the standing slat (see
//! [`crate::template::SaddleSpec`]).
//!
//! At a node the saddle sits on the A slat whose outer edge runs through it (the second A
//! family's, slotted from its inner edge, where two cross). Its flanges hug that slat; where
//! the other A family crosses, they are cut into tabs around it, and the two cross bolts move
//! out along the slat until their washers clear it. Saddles are typed by the crossing angle in
//! [`ANGLE_STEP_DEG`] steps, each type made for the whole step.

use std::collections::BTreeMap;

use lamella_core::Vec3;

use crate::FabricationError;
use crate::parts::{Grain, Hole, PartKind};
use crate::pipeline::StripSet;
use crate::slats::Slat;
use crate::template::{SaddleSpec, Section, Template};

use super::pieces::{block_part, cut_plan, end_overhang, label, slat_pieces, splice_part};
use super::{Fabrication, G_OVERHANG_MM};

mod geometry;
mod hardware;
pub use geometry::SaddleType;

/// Width of a saddle type's range of crossing angles (degrees).
pub const ANGLE_STEP_DEG: f64 = 5.0;

/// Flattest crossing of two A families a saddle is made for (degrees): below it the tabs and
/// bolts would spread over more than a grid span.
pub const MIN_CROSSING_DEG: f64 = 10.0;

/// A saddle at a node.
#[derive(Debug, Clone, PartialEq)]
pub struct SaddlePlace {
    pub node: String,
    /// The A slat it sits on and the node's place along it (mm from its datum).
    pub carrier: String,
    pub s_mm: f64,
    /// Index into [`SingleReport::types`].
    pub kind: usize,
    /// The crossing A slat runs to the carrier's negative side where it runs forward: the
    /// tabs are those of the type mirrored along the carrier (x → −x).
    pub mirrored: bool,
}

/// A half-lap slot of an A slat at a node (mm along the slat from its datum).
#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub slat: String,
    pub node: String,
    pub s_mm: f64,
    pub width_mm: f64,
    /// Cut from the slat's outer edge (first A family) or its inner edge (second).
    pub from_outer: bool,
}

/// How the nodes of a single-lamella web are joined.
#[derive(Debug, Clone, PartialEq)]
pub struct SingleReport {
    pub types: Vec<SaddleType>,
    pub saddles: Vec<SaddlePlace>,
    pub slots: Vec<Slot>,
    /// Nodes where two G slats cross with no A slat: bolted through both.
    pub gg_bolts: Vec<String>,
    /// Saddle nodes the lower G family does not pass: a spacer takes its place on the stud.
    pub spacers: Vec<String>,
    /// Nodes only one lamella passes, or two A slats with no G slat (slot only).
    pub unfastened: Vec<String>,
    /// Nodes where the two A slats cross flatter than [`MIN_CROSSING_DEG`] (node, degrees):
    /// neither slotted nor fastened.
    pub too_flat: Vec<(String, f64)>,
    /// Per A slat: whether its outer edge is the part's y = width edge.
    pub outer_top: BTreeMap<String, bool>,
}

impl SingleReport {
    /// Lines for the book's summary: how the nodes are joined.
    pub fn summary_lines(&self) -> Vec<String> {
        let mut out = vec![
            String::new(),
            format!(
                "Saddles: {} in {} types (schedules/saddles.csv places each); half-lap slots: \
                 {}; bolts through two G slats: {}; stud spacers: {}",
                self.saddles.len(),
                self.types.len(),
                self.slots.len(),
                self.gg_bolts.len(),
                self.spacers.len()
            ),
        ];
        for ty in &self.types {
            let n = self
                .saddles
                .iter()
                .filter(|s| self.types[s.kind].id == ty.id)
                .count();
            let range = ty.crossing_deg.map_or("one A slat".to_string(), |[a, b]| {
                format!("A slats crossing at {a:.0} to {b:.0}°")
            });
            out.push(format!(
                "  {} x {}: {range}, cap {:.1} mm, cross bolts {:.1} mm either side of the node",
                n, ty.id, ty.length_mm, ty.bolt_x_mm
            ));
        }
        out
    }
}

/// A lamella slat at a node: its index in the strip set, the node's place along it.
#[derive(Clone, Copy)]
struct AtNode {
    slat: usize,
    s_mm: f64,
    t: f64,
    rank: usize,
}

/// Which side of an A slat's part (y = width or y = 0) is its outer edge, from the strip's
/// width direction against the web normal at its first node.
fn outer_is_top(set: &StripSet, slat: &Slat, normals: &BTreeMap<&str, Vec3>) -> bool {
    let strip = set.strips.iter().find(|s| s.id == slat.strip);
    let f = slat.features.first();
    match (strip, f) {
        (Some(st), Some(f)) => match (st.side_frame(f.t), normals.get(f.node.as_str())) {
            (Some(fr), Some(n)) => fr.width_dir.dot(n) >= 0.0,
            _ => true,
        },
        _ => true,
    }
}

/// The parts and hardware of a single-lamella web.
pub(super) fn fabricate(
    t: &Template,
    sd: &SaddleSpec,
    set: &StripSet,
) -> Result<Fabrication, FabricationError> {
    let sec = |name: &str| -> Result<&Section, FabricationError> {
        t.sections
            .get(name)
            .ok_or_else(|| FabricationError::UnknownSection {
                section: name.to_string(),
            })
    };
    let a_sec = sec(&t.lamellas.a.section)?;
    let g_sec = sec(&t.lamellas.g.section)?;
    let spacer_sec = sec(&sd.spacer_section)?;
    let hole_d = t.hardware.hole_diameter_mm;
    let prefix = t.scenario.id_prefix.as_str();
    let grain = |m: &str| {
        if t.materials.get(m).is_some_and(|m| m.kind.is_grained()) {
            Grain::AlongX
        } else {
            Grain::Free
        }
    };
    let mut warnings = Vec::new();
    let normals: BTreeMap<&str, Vec3> = set
        .strips
        .iter()
        .flat_map(|s| s.line.nodes.iter().map(|p| (p.id.as_str(), p.normal)))
        .collect();
    // Who passes each node.
    let mut at: BTreeMap<&str, (Vec<AtNode>, Vec<AtNode>)> = BTreeMap::new();
    for (k, slat) in set.slats.iter().enumerate() {
        for f in &slat.features {
            let e = at.entry(f.node.as_str()).or_default();
            let a = AtNode {
                slat: k,
                s_mm: f.s_mm,
                t: f.t,
                rank: slat.role.family_rank,
            };
            if slat.role.is_a() {
                e.0.push(a)
            } else {
                e.1.push(a)
            }
        }
    }
    let g_families = set.web.families().with_role(lamella_core::Role::G).len();
    let geo = geometry::Geometry::new(t, sd, a_sec, g_sec)?;
    let mut report = SingleReport {
        types: Vec::new(),
        saddles: Vec::new(),
        slots: Vec::new(),
        gg_bolts: Vec::new(),
        spacers: Vec::new(),
        unfastened: Vec::new(),
        outer_top: BTreeMap::new(),
        too_flat: Vec::new(),
    };
    let mut type_of: BTreeMap<Option<u32>, usize> = BTreeMap::new();
    let mut fastened: std::collections::BTreeSet<&str> = Default::default();
    let mut node_count = 0u32;
    for (&node, (a_here, g_here)) in &at {
        if a_here.len() + g_here.len() >= 2 {
            node_count += 1;
        }
        let frame = |a: &AtNode| {
            let slat = &set.slats[a.slat];
            let strip = set.strips.iter().find(|s| s.id == slat.strip)?;
            strip.side_frame(a.t)
        };
        let n = normals.get(node).copied().unwrap_or_else(Vec3::z);
        let crossing = if a_here.len() >= 2 {
            let (p, q) = (&a_here[0], &a_here[1]);
            let (Some(fp), Some(fq)) = (frame(p), frame(q)) else {
                return Err(FabricationError::Node {
                    node: node.to_string(),
                    message: "an A strip has no frame there".into(),
                });
            };
            let cross = geometry::Crossing::new(&fp, &fq, n);
            if cross.angle_deg < MIN_CROSSING_DEG {
                report.too_flat.push((node.to_string(), cross.angle_deg));
                continue;
            }
            for (me, fm, fo) in [(p, &fp, &fq), (q, &fq, &fp)] {
                report.slots.push(Slot {
                    slat: set.slats[me.slat].id.clone(),
                    node: node.to_string(),
                    s_mm: me.s_mm,
                    width_mm: geo.slot_width_mm(&cross, fm, fo, n),
                    from_outer: me.rank == 0,
                });
            }
            Some((cross, fp, fq))
        } else {
            None
        };
        if g_here.is_empty() {
            if !a_here.is_empty() {
                report.unfastened.push(node.to_string());
            }
            continue;
        }
        if a_here.is_empty() {
            if g_here.len() >= 2 {
                report.gg_bolts.push(node.to_string());
                fastened.insert(node);
            } else {
                report.unfastened.push(node.to_string());
            }
            continue;
        }
        // The carrier: the A slat whose outer edge runs through the node.
        let carrier = a_here
            .iter()
            .max_by_key(|a| a.rank)
            .copied()
            .unwrap_or(a_here[0]);
        let (bucket, mirrored) = match &crossing {
            Some((c, fp, fq)) => {
                let (fc, fo) = if a_here[0].slat == carrier.slat {
                    (fp, fq)
                } else {
                    (fq, fp)
                };
                let side = fo.t.dot(&fc.t).signum() * fo.t.dot(&fc.across);
                let b = (c.angle_deg / ANGLE_STEP_DEG).floor() as u32;
                (Some(b.min((90.0 / ANGLE_STEP_DEG) as u32 - 1)), side < 0.0)
            }
            None => (None, false),
        };
        let kind = match type_of.get(&bucket) {
            Some(&k) => k,
            None => {
                let ty = geo.saddle_type(prefix, bucket)?;
                report.types.push(ty);
                type_of.insert(bucket, report.types.len() - 1);
                report.types.len() - 1
            }
        };
        report.saddles.push(SaddlePlace {
            node: node.to_string(),
            carrier: set.slats[carrier.slat].id.clone(),
            s_mm: carrier.s_mm,
            kind,
            mirrored,
        });
        fastened.insert(node);
        if g_families > 1 && g_here.iter().all(|g| g.rank != 0) {
            report.spacers.push(node.to_string());
        }
    }
    // Saddle types in the order of their IDs, so the schedule does not depend on which node
    // came first.
    let mut order: Vec<usize> = (0..report.types.len()).collect();
    order.sort_by(|&x, &y| report.types[x].id.cmp(&report.types[y].id));
    let rank_of: Vec<usize> = {
        let mut r = vec![0; order.len()];
        for (new, &old) in order.iter().enumerate() {
            r[old] = new;
        }
        r
    };
    report.types = order.iter().map(|&k| report.types[k].clone()).collect();
    for s in &mut report.saddles {
        s.kind = rank_of[s.kind];
    }
    let mut parts = Vec::new();
    let mut splice_count = 0u32;
    for slat in &set.slats {
        let is_a = slat.role.is_a();
        let mat = if is_a {
            &a_sec.material
        } else {
            &g_sec.material
        };
        let overhang = if is_a {
            geo.a_end_overhang(slat, &report)
        } else {
            end_overhang(slat, G_OVERHANG_MM, Some(hole_d))
        };
        let cuts = cut_plan(t, set, slat, mat, overhang, &mut warnings)?;
        splice_count += cuts.len() as u32;
        let top = outer_is_top(set, slat, &normals);
        if is_a {
            report.outer_top.insert(slat.id.clone(), top);
        }
        for mut p in slat_pieces(slat, mat, grain(mat), overhang, &cuts) {
            let [s0, s1] = p.span_s_mm.unwrap_or_default();
            let inside = |s: f64| s >= s0 && s < s1;
            if is_a {
                geo.a_features(&mut p, slat, top, &report, s0, s1);
            } else {
                for f in slat.features.iter().filter(|f| inside(f.s_mm)) {
                    if !fastened.contains(f.node.as_str()) {
                        continue;
                    }
                    let k = p.holes.len() + 1;
                    p.holes.push(Hole {
                        id: format!("{}-H{:02}", p.id, k),
                        x_mm: p.datum_x_mm + f.s_mm,
                        y_mm: 0.5 * slat.width_mm,
                        diameter_mm: hole_d,
                        feature: f.id.clone(),
                    });
                }
            }
            label(&mut p, t.output.label_height_mm);
            parts.push(p);
        }
    }
    if splice_count > 0 {
        let p = splice_part(t, a_sec, splice_count, grain(&a_sec.material));
        parts.push(p);
    }
    let mut counts = vec![0u32; report.types.len()];
    for s in &report.saddles {
        counts[s.kind] += 1;
    }
    for (ty, &n) in report.types.iter().zip(&counts) {
        parts.extend(geo.saddle_parts(ty, n, t.output.label_height_mm));
    }
    if !report.spacers.is_empty() {
        let mut p = block_part(
            format!("{prefix}-SPC"),
            PartKind::Spacer,
            &spacer_sec.material,
            spacer_sec.thickness_mm,
            spacer_sec.width_mm,
            spacer_sec.width_mm,
            report.spacers.len() as u32,
            grain(&spacer_sec.material),
        );
        p.holes.push(Hole {
            id: format!("{}-H01", p.id),
            x_mm: 0.5 * spacer_sec.width_mm,
            y_mm: 0.5 * spacer_sec.width_mm,
            diameter_mm: hole_d,
            feature: "stud".into(),
        });
        label(&mut p, t.output.label_height_mm);
        parts.push(p);
    }
    let hardware = hardware::lines(t, sd, &report, g_families, g_sec, a_sec)?;
    if !report.unfastened.is_empty() {
        warnings.push(format!(
            "{} node(s) have no fastener: one lamella passes, or two A slats interlock with no \
             G slat over them (first {})",
            report.unfastened.len(),
            report.unfastened[0]
        ));
    }
    if let Some((node, deg)) = report.too_flat.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
        warnings.push(format!(
            "{} node(s) where the two A lamellas cross flatter than {MIN_CROSSING_DEG}° are \
             neither slotted nor fastened: the slats would lie on each other there (flattest \
             {node}, {deg:.1}°); trim one of them or move the web's boundary",
            report.too_flat.len()
        ));
    }
    warnings.extend(set.missing_edges.iter().cloned());
    warnings.extend(set.notes.iter().cloned());
    parts.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(Fabrication {
        parts,
        hardware,
        panels: Vec::new(),
        node_count,
        mid_count: 0,
        mid_points: Default::default(),
        edge_nodes: Default::default(),
        warnings,
        joint: None,
        single: Some(report),
        blocks: Vec::new(),
        bolt_stacks: Default::default(),
        bolt_axes: Default::default(),
        bolt_lengths: Default::default(),
        bolts: Vec::new(),
        spacer_along: Default::default(),
        notes: Vec::new(),
        erection: Default::default(),
        bends: Default::default(),
    })
}
