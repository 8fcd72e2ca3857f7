//! What each bolt of a double-lamella system clamps, measured along its own axis.
//!
//! A node or mid-grid bolt runs along the web normal `n` at its point `P`. Where that normal
//! leans off square to a slat (most at the web's corners), the bolt crosses the slat's faces
//! further apart than the nominal section: a standing lamella of height `h` takes `h / (n·w)`
//! of the shank (`w` its width direction), a lying slat of thickness `e` takes `e / (n·a)`
//! (`a` its face normal). The schedule's grip has to cover the longest of these stacks, or
//! the nut of a leaning bolt runs short of its thread's protrusion, and the 3D model places
//! each bolt on its own stack.

use std::collections::{BTreeMap, BTreeSet};

use lamella_core::Role;

use crate::pipeline::StripSet;
use crate::template::Template;

/// The node and mid-grid bolts of a double-lamella system, sized to their stacks.
#[derive(Debug, Clone, Default)]
pub struct Sized {
    /// Every bolt's stack, by point ID.
    pub stacks: BTreeMap<String, Stack>,
    /// The bolts whose stack the system's bolt does not clamp, with their own length (mm).
    pub lengths: BTreeMap<String, f64>,
    /// The grips of the system's node and mid-grid bolts (mm): their longest stacks, at
    /// least the nominal ones.
    pub grips_mm: [f64; 2],
    pub warnings: Vec<String>,
}

/// The grips of the node and mid-grid bolts through standing A levels, each bolt checked
/// against what it clamps (`mid_count` mid-grid connections): nominally a node bolt takes
/// both lamellas and the level spacer, a mid-grid bolt the G slat and one lamella; the bolts
/// of double lamellas are sized to their stacks (see [`size_bolts`]).
pub fn level_bolts(
    t: &Template,
    (set, axes): (&StripSet, &Axes),
    (nodes, mids): (&BTreeSet<String>, &BTreeSet<String>),
    mid_count: u32,
) -> Result<Sized, crate::FabricationError> {
    let a = &t.lamellas.a;
    let thickness = |s: &str| t.sections.get(s).map_or(0.0, |s| s.thickness_mm);
    let width = t.sections.get(&a.section).map_or(0.0, |s| s.width_mm);
    let spacer = a.level_spacer_section.as_deref().map_or(0.0, thickness);
    let nominal = [
        2.0 * width + spacer,
        thickness(&t.lamellas.g.section) + width,
    ];
    let sized = match a.double && !a.segment_at_nodes {
        true => size_bolts(t, (set, axes), (nodes, mids), nominal)?,
        false => Sized {
            grips_mm: nominal,
            ..Default::default()
        },
    };
    let w = t.hardware.washers_per_bolt;
    let node_key = "hardware.node_bolt.length_mm";
    crate::hardware::check_bolt_length(node_key, &t.hardware.node_bolt, sized.grips_mm[0], w)?;
    if let (Some(b), true) = (&t.hardware.mid_bolt, mid_count > 0) {
        let key = "hardware.mid_bolt.length_mm";
        crate::hardware::check_bolt_length(key, b, sized.grips_mm[1], w)?;
    }
    Ok(sized)
}

/// Sizes the bolts at `nodes` and `mids` to their stacks: the grip of the system's bolt covers
/// the longest stack it takes, and a stack it does not clamp (too short for it, or so short
/// that its plain shank runs past) takes a bolt of its own length. `nominal_mm` are the grips
/// of the sections (node, mid-grid). `Err` where no length clamps a stack.
pub fn size_bolts(
    t: &Template,
    (set, axes): (&StripSet, &Axes),
    (nodes, mids): (&BTreeSet<String>, &BTreeSet<String>),
    nominal_mm: [f64; 2],
) -> Result<Sized, crate::FabricationError> {
    let w = t.hardware.washers_per_bolt;
    let stacks = bolt_stacks(t, set, axes, nodes, mids);
    let key = "hardware.node_bolt.length_mm";
    let mut lengths = resized_bolts(key, &t.hardware.node_bolt, &stacks, nodes, w)?;
    if let Some(b) = &t.hardware.mid_bolt {
        let key = "hardware.mid_bolt.length_mm";
        lengths.extend(resized_bolts(key, b, &stacks, mids, w)?);
    }
    let longest = |ps: &BTreeSet<String>, nominal: f64| {
        longest_mm(&stacks, ps, &lengths).map_or(nominal, |l| l.max(nominal))
    };
    let grips_mm = [longest(nodes, nominal_mm[0]), longest(mids, nominal_mm[1])];
    let mut warnings = warnings(t, &stacks, &lengths, nodes, mids);
    if let Some(b) = &t.hardware.mid_bolt {
        let room = 0.5e-3 * (t.hardware.hole_diameter_mm - b.diameter_mm());
        let off = hole_offsets(set, axes, mids);
        let over: Vec<(&String, &f64)> = off.iter().filter(|(_, d)| **d > room).collect();
        if let Some((id, d)) = over.iter().copied().max_by(|a, b| a.1.total_cmp(b.1)) {
            warnings.push(format!(
                "{} mid-grid bolts stand further off their hole in the lying slat than its \
                 clearance round the bolt ({:.2} mm; up to {:.2} mm at {id}): the slat runs \
                 too nearly along the A lamella there for its hole to follow the lamella's gap",
                over.len(),
                room * 1e3,
                d * 1e3
            ));
        }
    }
    Ok(Sized {
        stacks,
        lengths,
        grips_mm,
        warnings,
    })
}

/// The point and axis of every node and mid-grid bolt, as the 3D model places them: an A
/// lamella's node, a G lamella's point among `mids`, or where an A lamella ends on an edge
/// lamella at that point. The first strip to have a point wins. The axis (`normal`) is the
/// web normal at a node, which lies in the planes of both A lamellas there; a mid-grid bolt
/// is moved onto the mid-plane of the A lamella it passes and runs along that lamella's
/// section line (see [`in_lamella_plane`]), so that it stays in the gap between its twins.
pub fn bolt_axes(set: &StripSet, mids: &BTreeSet<String>) -> Axes {
    bolt_points(set, mids)
        .into_iter()
        .map(|(id, (p, mid))| match mid {
            true => {
                let mut at = p.clone();
                if let Some(h) = lying_hole(set, id) {
                    at.position = h;
                }
                (id.to_string(), in_lamella_plane(set, &at))
            }
            false => (id.to_string(), p.clone()),
        })
        .collect()
}

/// Every bolt's point and axis by point ID, as [`bolt_axes`] finds them: computed once per
/// build (`Fabrication::bolt_axes`) and handed to whatever measures along the bolts.
pub type Axes = BTreeMap<String, lamella_core::strips::LinePoint>;

/// Where the lying slat through mid-grid point `id` is drilled for its bolt: its centre
/// curve at the feature (which the strip set puts on the A lamella's mid-plane).
fn lying_hole(set: &StripSet, id: &str) -> Option<lamella_core::Vec3> {
    set.slats.iter().filter(|s| !s.role.is_a()).find_map(|s| {
        let f = s.features.iter().find(|f| f.node == id)?;
        let strip = set.strips.iter().find(|x| x.id == s.strip)?;
        Some(strip.side_frame(f.t)?.point)
    })
}

/// The web's point of every node and mid-grid bolt (see [`bolt_axes`]), and whether it is a
/// mid-grid one.
fn bolt_points<'s>(
    set: &'s StripSet,
    mids: &BTreeSet<String>,
) -> BTreeMap<&'s str, (&'s lamella_core::strips::LinePoint, bool)> {
    let a_ends = set.a_lamella_ends();
    let mut out = BTreeMap::new();
    for strip in &set.strips {
        for p in &strip.line.nodes {
            let node = strip.line.role == Role::A
                && p.feature == Some(lamella_core::strips::FeatureKind::Node);
            let mid = strip.line.role == Role::G && mids.contains(&p.id);
            if (node || mid) && !out.contains_key(p.id.as_str()) {
                let at = match mid {
                    true => a_ends.get(p.id.as_str()).copied().unwrap_or(p),
                    false => p,
                };
                out.insert(p.id.as_str(), (at, mid));
            }
        }
    }
    out
}

/// How far each mid-grid bolt sits from its hole in the lying slat (metres): the bolt runs on
/// the A lamella's mid-plane (see [`in_lamella_plane`]), and the hole is drilled where the
/// slat crosses it, unless the slat runs along that plane there.
pub fn hole_offsets(set: &StripSet, axes: &Axes, mids: &BTreeSet<String>) -> BTreeMap<String, f64> {
    axes.iter()
        .filter(|(id, _)| mids.contains(*id))
        .filter_map(|(id, p)| Some((id.clone(), (p.position - lying_hole(set, id)?).norm())))
        .collect()
}

/// Point `p` moved onto the mid-plane of the standing A lamella with a feature at `p`, and
/// its axis turned into that lamella: along
/// the line across the lamella that its swept solid is built on there (the width direction of
/// a twisted strip, the ruling of a developable one), so that a bolt filling the twins' gap
/// stays in it over the lamella's whole height. Between nodes the web normal leans off that
/// line, out of the lamella's plane and along the slat, by up to a couple of degrees. Where
/// the line leans further than [`MAX_LEAN_DEG`] from the normal (a developable strip's
/// leaning ruling), the axis is the normal turned into the lamella's plane only. Unchanged
/// where no standing lamella passes `p`.
pub fn in_lamella_plane(
    set: &StripSet,
    p: &lamella_core::strips::LinePoint,
) -> lamella_core::strips::LinePoint {
    let mut out = p.clone();
    let frame = set.slats.iter().filter(|s| s.role.is_a()).find_map(|s| {
        let f = s.features.iter().find(|f| f.node == p.id)?;
        let strip = set.strips.iter().find(|x| x.id == s.strip)?;
        let fr = (strip.line.role == Role::A).then(|| strip.side_frame(f.t))??;
        Some((fr, strip.model))
    });
    let Some((fr, model)) = frame else {
        return out;
    };
    let n = p.normal.normalize();
    // The bolt sits in the twins' gap, so on the lamella's plane. Its point is the lying
    // slat's hole, which `pipeline::mids` put on that plane; where the hole could not move
    // (the slat runs along the lamella there), it is the web's vertex, off the A spline by
    // up to a few millimetres, and the hole's clearance takes the difference.
    out.position = p.position - fr.across * (p.position - fr.point).dot(&fr.across);
    let line = match model {
        lamella_core::strips::StripModel::Developable => fr.ruling.normalize(),
        lamella_core::strips::StripModel::Twisted => fr.width_dir,
    };
    let line = if line.dot(&n) < 0.0 { -line } else { line };
    let in_plane = n - fr.across * n.dot(&fr.across);
    if line.dot(&n) >= MAX_LEAN_DEG.to_radians().cos() {
        out.normal = line;
    } else if in_plane.norm() > 0.5 {
        out.normal = in_plane.normalize();
    }
    out
}

/// How far a mid-grid bolt may lean off the web normal to run along its lamella's section
/// line (degrees): the lean its clearance hole in the lying slat takes up.
pub const MAX_LEAN_DEG: f64 = 5.0;

/// A bolt's stack along its axis: from `from_m` to `to_m` (metres along the unit web normal
/// from the bolt's point), the outermost faces of the slats it passes, and the widest gap
/// along the axis between two of them (metres; 0 where they bear on each other), and what
/// the taper washers its sloping end faces take add to it at the bolt (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stack {
    pub from_m: f64,
    pub to_m: f64,
    pub gap_m: f64,
    pub tapers_mm: f64,
}

impl Stack {
    /// The stack's length along the axis (metres).
    pub fn grip_m(&self) -> f64 {
        self.to_m - self.from_m
    }

    /// The stack's length in mm, rounded up to the 0.1 mm the schedules give.
    pub fn grip_mm(&self) -> f64 {
        (self.grip_m() * 1e4 - 1e-6).ceil() / 10.0
    }

    /// What the bolt clamps besides its plain washers (mm): the stack and the taper washers
    /// on its sloping end faces.
    pub fn clamp_mm(&self) -> f64 {
        self.grip_mm() + self.tapers_mm
    }
}

/// One thing a bolt passes: the slat (its ID and the feature's distance along it, mm), or the
/// level spacer (`None`), and the stretch of the bolt's axis it fills (metres along the unit
/// web normal from the bolt's point).
#[derive(Debug, Clone, PartialEq)]
pub struct Pass {
    pub slat: Option<(String, f64)>,
    pub along_m: [f64; 2],
    /// How far the faces a washer would bear on lie off square to the bolt (degrees): a
    /// lying slat's faces, a standing slat's edges; 0 for the level spacer.
    pub tilt_deg: f64,
    /// The unit normal of those faces, pointing along the bolt (the bolt's axis for the
    /// level spacer): two layers' normals give the wedge of the gap between them.
    pub face: lamella_core::Vec3,
}

/// The stacks of the bolts at `nodes` and `mids` (point IDs), from every slat with a feature
/// at the point: a standing slat's two edges (its strip's width offsets), a lying slat's two
/// faces (its offset ± half its section's thickness), and at a node the level spacer centred
/// on it. A point no slat passes, or whose axis runs along a slat's faces, gets none.
pub fn bolt_stacks(
    t: &Template,
    set: &StripSet,
    axes: &Axes,
    nodes: &BTreeSet<String>,
    mids: &BTreeSet<String>,
) -> BTreeMap<String, Stack> {
    bolt_passes(t, set, axes, nodes, mids)
        .into_iter()
        .map(|(id, mut p)| {
            p.sort_by(|a, b| a.along_m[0].total_cmp(&b.along_m[0]));
            let (mut reach, mut gap) = (p[0].along_m[1], 0.0f64);
            for q in &p[1..] {
                gap = gap.max(q.along_m[0] - reach);
                reach = reach.max(q.along_m[1]);
            }
            let d = match mids.contains(&id) {
                true => t
                    .hardware
                    .mid_bolt
                    .as_ref()
                    .unwrap_or(&t.hardware.node_bolt),
                false => &t.hardware.node_bolt,
            }
            .diameter_mm();
            let tapers_mm = super::bolt_rows::end_tilts(&p)
                .iter()
                .map(|&a| super::bolt_rows::taper_thickness_mm(a, d))
                .sum();
            let stack = Stack {
                from_m: p[0].along_m[0],
                to_m: reach,
                gap_m: gap,
                tapers_mm,
            };
            (id, stack)
        })
        .collect()
}

/// What each bolt of [`bolt_stacks`] passes, unsorted (points without a stack left out).
pub fn bolt_passes(
    t: &Template,
    set: &StripSet,
    axis: &Axes,
    nodes: &BTreeSet<String>,
    mids: &BTreeSet<String>,
) -> BTreeMap<String, Vec<Pass>> {
    let strips: BTreeMap<&str, &lamella_core::strips::Strip> =
        set.strips.iter().map(|s| (s.id.as_str(), s)).collect();
    let thickness = |section: &str| t.sections.get(section).map_or(0.0, |s| s.thickness_mm);
    let mut passes: BTreeMap<String, Vec<Pass>> = BTreeMap::new();
    let spacer = t.lamellas.a.level_spacer_section.as_deref().map(thickness);
    for id in nodes {
        if let Some(s) = spacer.filter(|&s| s > 0.0) {
            passes.entry(id.clone()).or_default().push(Pass {
                slat: None,
                along_m: [-0.5e-3 * s, 0.5e-3 * s],
                tilt_deg: 0.0,
                face: axis
                    .get(id.as_str())
                    .map_or(lamella_core::Vec3::z(), |p| p.normal.normalize()),
            });
        }
    }
    let mut bad: BTreeSet<String> = Default::default();
    for slat in &set.slats {
        let Some(strip) = strips.get(slat.strip.as_str()) else {
            continue;
        };
        let standing = strip.line.role == Role::A;
        // As the parts are cut: A lamellas from the A section, G and edge lamellas from G's.
        let section = match slat.role.is_a() {
            true => &t.lamellas.a.section,
            false => &t.lamellas.g.section,
        };
        let half = 0.5 * thickness(section) * 1e-3;
        for f in &slat.features {
            let Some(p) = axis.get(f.node.as_str()) else {
                continue;
            };
            let Some(fr) = strip.side_frame(f.t) else {
                continue;
            };
            let n = p.normal.normalize();
            let off = p.position - fr.point;
            let (dir, levels) = if standing {
                let l = strip.spec.boundary_offsets_m();
                (fr.width_dir, [l[0], l[1]])
            } else {
                let d = slat.offset_mm * 1e-3;
                (fr.across, [d - half, d + half])
            };
            let up = n.dot(&dir);
            if !(up.abs() > 1e-3) {
                bad.insert(f.node.clone());
                continue;
            }
            let [u0, u1] = levels.map(|l| (l - off.dot(&dir)) / up);
            passes.entry(f.node.clone()).or_default().push(Pass {
                slat: Some((slat.id.clone(), f.s_mm)),
                along_m: [u0.min(u1), u0.max(u1)],
                tilt_deg: up.abs().min(1.0).acos().to_degrees(),
                face: dir * up.signum(),
            });
        }
    }
    passes.retain(|id, p| {
        !bad.contains(id)
            && axis.contains_key(id.as_str())
            && !p.is_empty()
            && (nodes.contains(id) || mids.contains(id))
    });
    passes
}

/// The bolt sites among `sites` whose stack `bolt` (the system's, under template key `key`)
/// does not clamp, too long or too short, each with the shortest preferred length that does
/// (mm). `Err` (the system bolt's own error) when no length clamps a stack.
pub fn resized_bolts(
    key: &str,
    bolt: &crate::template::Bolt,
    stacks: &BTreeMap<String, Stack>,
    sites: &BTreeSet<String>,
    washers: u32,
) -> Result<BTreeMap<String, f64>, crate::BoltError> {
    let mut out = BTreeMap::new();
    for (id, st) in sites.iter().filter_map(|id| Some((id, stacks.get(id)?))) {
        let grip = st.clamp_mm();
        if let Err(e) = crate::hardware::check_bolt_length(key, bolt, grip, washers) {
            let l = crate::hardware::shortest_fitting_mm(bolt, grip, washers).ok_or(e)?;
            out.insert(id.clone(), l);
        }
    }
    Ok(out)
}

/// The longest of `stacks` at `points` that `skip` leaves out, its taper washers included
/// (mm, rounded up to 0.1 mm),
/// `None` when none is known.
pub fn longest_mm<'a>(
    stacks: &BTreeMap<String, Stack>,
    points: impl IntoIterator<Item = &'a String>,
    skip: &BTreeMap<String, f64>,
) -> Option<f64> {
    points
        .into_iter()
        .filter(|p| !skip.contains_key(*p))
        .filter_map(|p| stacks.get(p))
        .map(Stack::clamp_mm)
        .reduce(f64::max)
}

/// Least gap (metres) along a bolt between two slats it clamps that the build reports: a
/// stack that open needs a packer, while a smaller gap closes as the bolt is tightened (the
/// slats flex that much between their joints).
const GAP_M: f64 = 1e-3;

/// Warnings for the bolts a reader must act on: those of another length than the system's
/// (how many of each kind, the stacks they clamp), and stacks with a gap between two slats a packer must fill
/// (not in the schedules).
pub fn warnings(
    t: &Template,
    stacks: &BTreeMap<String, Stack>,
    longer: &BTreeMap<String, f64>,
    nodes: &BTreeSet<String>,
    mids: &BTreeSet<String>,
) -> Vec<String> {
    let mut out = Vec::new();
    let kinds = [
        ("node", nodes, Some(&t.hardware.node_bolt)),
        ("mid-grid", mids, t.hardware.mid_bolt.as_ref()),
    ];
    for (what, sites, bolt) in kinds {
        let Some(bolt) = bolt else { continue };
        let long: Vec<(&String, f64)> = longer
            .iter()
            .filter(|(id, _)| sites.contains(*id))
            .map(|(id, &l)| (id, l))
            .collect();
        let grips: Vec<(&String, f64)> = long
            .iter()
            .filter_map(|(id, _)| Some((*id, stacks.get(*id)?.clamp_mm())))
            .collect();
        let most = grips.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
        let least = grips.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
        if let (Some((hi_id, hi)), Some((lo_id, lo))) = (most, least) {
            let lengths: BTreeSet<u64> = long.iter().map(|(_, l)| *l as u64).collect();
            out.push(format!(
                "{} {what} bolts clamp stacks the {} x {} does not ({lo:.1} mm at {lo_id} to \
                 {hi:.1} mm at {hi_id} along the bolt, taper washers included, where its slats \
                 lean, overlap or stand apart, or its faces slope): they are {} x {} mm (hardware.csv)",
                long.len(),
                bolt.thread,
                bolt.length_mm,
                bolt.thread,
                lengths
                    .iter()
                    .map(|l| l.to_string())
                    .collect::<Vec<_>>()
                    .join("/")
            ));
        }
        let open: Vec<(&String, f64)> = stacks
            .iter()
            .filter(|(id, s)| sites.contains(*id) && s.gap_m > GAP_M)
            .map(|(id, s)| (id, s.gap_m))
            .collect();
        if let Some((id, gap)) = open.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1)) {
            out.push(format!(
                "{} {what} bolts clamp slats that stand apart along the bolt (up to {:.1} mm \
                 at {id}, where the strip curve misses the web's point): each gap takes a \
                 packer of its whole millimetres (bolts.csv: clamps; hardware.csv: packer)",
                open.len(),
                gap * 1e3
            ));
        }
    }
    out
}

pub use super::bolt_rows::BoltRow;
