//! From a scenario template (or a plain web) to strips and slats: which web the strips come
//! from, the strip and slat specifications the template asks for, and the IDs of both.
//!
//! IDs (DESIGN §3): strips `<prefix>-<family>-<index>` with family `A1`, `A2` (the A families
//! in family order) or `G` (`G1`, `G2` when there are two), e.g. `R-A1-017`; slats append the
//! level (`T` top, `B` bottom, `C` centred) and, for a double lamella, the side (`1` on the
//! negative side of the slat's plane, `2` on the positive side): `R-A1-017-T2`; segments of a
//! segmented lamella append `-s03`. Edge lamellas along boundary planes are `<prefix>-E-001`, ….

mod boundary;
mod edges;
mod mids;

use lamella_core::strips::extend;
pub use lamella_core::strips::extend::Surround;

use crate::slats::{Slat, SlatRole, SlatSpec, crop_planes, unroll};
use lamella_core::optimize::{Edits, OptimizeOptions, PlaneGlide, optimize};
use lamella_core::strips::{LamellaLine, Placement, Strip, StripOptions, StripSpec, lamella_lines};
use lamella_core::{CropPlane, Family, Role, Vec3, VertexTag, Web};

use crate::FabricationError;
use crate::scenario;
use crate::template::{Level, Template};

/// Section used for strips of a plain web (no template): 80 × 8 mm, centred.
pub const PLAIN_SECTION_MM: (f64, f64) = (80.0, 8.0);

/// Strips and slats of one web.
#[derive(Debug, Clone)]
pub struct StripSet {
    /// The web the strips were taken from (refined when the template asks for shifted
    /// geodesics).
    pub web: Web,
    pub strips: Vec<Strip>,
    pub slats: Vec<Slat>,
    /// Edges of [`EDGE_PLANES`] the template asks a lamella for that got none, and edge
    /// lamella ends that could not be run on to their neighbouring boundary, with why.
    pub missing_edges: Vec<String>,
    /// A lines that end inside a plan edge but could not be continued to it.
    pub notes: Vec<String>,
    /// What reading a user's web did to it (detected families, polishing): information for
    /// the book and the summary, not warnings.
    pub web_notes: Vec<String>,
    /// SHA-256 of a user's web file as read (`None` for a generated web).
    pub web_source_sha256: Option<String>,
    /// The planes an edge lamella that runs on to its neighbouring boundaries ends on (theirs,
    /// or a corner's mitre), by strip ID.
    pub end_planes: std::collections::BTreeMap<String, Vec<lamella_core::CropPlane>>,
}

impl StripSet {
    /// The A lamellas' ends continued to a plan edge ([`FeatureKind::Edge`] points), by ID:
    /// where an edge lamella is bolted to them along their node axes.
    ///
    /// [`FeatureKind::Edge`]: lamella_core::strips::FeatureKind::Edge
    pub fn a_lamella_ends(
        &self,
    ) -> std::collections::BTreeMap<&str, &lamella_core::strips::LinePoint> {
        self.strips
            .iter()
            .filter(|s| s.line.role == Role::A)
            .flat_map(|s| &s.line.nodes)
            .filter(|p| p.feature == Some(lamella_core::strips::FeatureKind::Edge))
            .map(|p| (p.id.as_str(), p))
            .collect()
    }
}

/// The web strips are taken from, with the web around it when it is cut from a larger one
/// by a square in plan (its A lines are continued to the square's edges).
#[derive(Debug, Clone)]
pub struct StripWeb {
    pub web: Web,
    pub surround: Option<Surround>,
    /// Strips end on the web's own boundary (a web nobody cropped: a user's file), see
    /// `boundary::end_planes`; otherwise on the crop planes of the generator.
    pub boundary_cuts: bool,
    /// What reading the web did to it (detected families, polishing).
    pub notes: Vec<String>,
    /// SHA-256 of a user's web file as read (`None` for a generated web).
    pub source_sha256: Option<String>,
}

impl From<Web> for StripWeb {
    fn from(web: Web) -> Self {
        StripWeb {
            web,
            surround: None,
            boundary_cuts: false,
            notes: Vec::new(),
            source_sha256: None,
        }
    }
}

/// How far (in mean coarse edges) the surrounding web reaches past the square: one span is
/// all a continuation crosses, the second keeps the curve fit's end away from it.
const SURROUND_EDGES: f64 = 4.0;

/// Glides for the vertices of `web` on its boundary planes (base slab, sides): supports and
/// edge lamellas are built on those planes, so they stay on them while the web is made exact.
fn boundary_glides(web: &Web) -> Edits {
    let mut edits = Edits::default();
    for pl in &web.crop().boundaries {
        let (o, n) = (Vec3::from(pl.point), Vec3::from(pl.normal).normalize());
        let nodes: Vec<(usize, usize)> = web
            .vertices()
            .filter(|(_, _, p)| (p - o).dot(&n).abs() <= ON_PLANE_M)
            .map(|(i, j, _)| (i, j))
            .collect();
        if !nodes.is_empty() {
            edits.planes.push(PlaneGlide {
                nodes,
                point_m: o,
                normal: n,
                label: pl.label.clone(),
            });
        }
    }
    edits
}

/// `coarse` refined 2 × 2 and made exact with its shifted geodesics.
fn refined_exact(t: &Template, coarse: &Web) -> Result<Web, FabricationError> {
    let refined = lamella_core::refine::subdivide(coarse, true).map_err(|source| {
        FabricationError::WebIn {
            context: format!("scenario `{}`", t.scenario.name),
            source,
        }
    })?;
    // A user's web is the designer's: the refined copy stays nearest to it. The generated
    // webs keep the plain projection their outputs were made with.
    let opts = if t.web.file().is_some() {
        OptimizeOptions::near_input()
    } else {
        OptimizeOptions::default()
    };
    let (out, _) = optimize(&refined, &boundary_glides(&refined), &opts).map_err(|source| {
        FabricationError::WebIn {
            context: format!("scenario `{}`: refinement", t.scenario.name),
            source,
        }
    })?;
    Ok(out)
}

/// `web` re-indexed so that its two A families run along u and v, as the refinement for
/// shifted geodesics needs; a note says so when the indices (and so the node IDs) change.
fn a_net_on_grid(web: Web, notes: &mut Vec<String>) -> Result<Web, FabricationError> {
    let a = web.families().with_role(Role::A);
    let [fa, fb] = a[..] else {
        return Err(FabricationError::NeedsTwoAFamilies { found: a.len() });
    };
    if (fa, fb) == (Family::U, Family::V) {
        return Ok(web);
    }
    let (out, dropped) = lamella_core::regrid::regrid(&web, fa, fb)?;
    notes.push(format!(
        "web re-indexed onto its A-net ({} and {} as the grid's u and v) for the refinement: \
         node IDs count along the A lamellas{}",
        fa.name(),
        fb.name(),
        if dropped > 0 {
            format!("; {dropped} corner vertices in no A-net quad are left out")
        } else {
            String::new()
        }
    ));
    Ok(out)
}

/// Grid offset from `small`'s indices to `big`'s, when every vertex of `small` is a vertex of
/// `big` at one common offset (a rotational web and its grown version share their nodes).
fn grid_offset(small: &Web, big: &Web) -> Option<(i64, i64)> {
    let (i0, j0, p0) = small.vertices().next()?;
    let (bi, bj, _) = big
        .vertices()
        .find(|(_, _, q)| (q - p0).norm() <= ON_PLANE_M)?;
    let off = (bi as i64 - i0 as i64, bj as i64 - j0 as i64);
    let same = small.vertices().all(|(i, j, p)| {
        let (a, b) = (i as i64 + off.0, j as i64 + off.1);
        a >= 0
            && b >= 0
            && big
                .position(a as usize, b as usize)
                .is_some_and(|q| (q - p).norm() <= ON_PLANE_M)
    });
    same.then_some(off)
}

/// The web a template's strips come from: the scenario web, refined 2 × 2 and re-optimized
/// when its G lamellas are shifted to the A-edge midpoints. With a square crop the web around
/// it is generated as well (grown by [`SURROUND_EDGES`] edges, refined and made exact in one
/// piece), and the cropped web takes its positions from it: the two agree where they overlap,
/// so its A lines continue smoothly to the plan edges.
pub fn strip_web(t: &Template) -> Result<StripWeb, FabricationError> {
    let mut made = scenario::web_from_template(t)?;
    if t.web.file().is_some() {
        let web = if t.lamellas.g.shifted {
            let coarse = a_net_on_grid(made.web, &mut made.notes)?;
            refined_exact(t, &coarse)?
        } else {
            made.web
        };
        return Ok(StripWeb {
            web,
            surround: None,
            boundary_cuts: true,
            notes: made.notes,
            source_sha256: made.source_sha256,
        });
    }
    let coarse = made.web;
    // A surface that cannot be grown (its profile ends past the top level, say) only loses
    // the continuation to the plan edges: the build then reports the top edge as not built.
    let grown = scenario::surround_from_template(t, SURROUND_EDGES * coarse.mean_edge_length())
        .ok()
        .flatten();
    let around = grown.and_then(|g| grid_offset(&coarse, &g).map(|off| (g, off)));
    if !t.lamellas.g.shifted {
        let surround = around.map(|(web, offset)| Surround::new(web, offset));
        return Ok(StripWeb {
            web: coarse,
            surround,
            boundary_cuts: false,
            notes: Vec::new(),
            source_sha256: None,
        });
    }
    match around.and_then(|(big, off)| refined_inside(t, &coarse, &big, off)) {
        Some(sw) => Ok(sw),
        None => Ok(refined_exact(t, &coarse)?.into()),
    }
}

/// `coarse` refined and made exact inside its grown copy `big` (grid offset `off`): the
/// refined copy is optimized in one piece and `coarse`'s refined vertices take their positions
/// from it. `None` when that fails (the caller refines `coarse` alone).
fn refined_inside(t: &Template, coarse: &Web, big: &Web, off: (i64, i64)) -> Option<StripWeb> {
    let big = refined_exact(t, big).ok()?;
    let offset = (2 * off.0, 2 * off.1);
    let small = lamella_core::refine::subdivide(coarse, true).ok()?;
    let positions = small
        .vertices()
        .map(|(i, j, _)| {
            let (a, b) = (i as i64 + offset.0, j as i64 + offset.1);
            big.position(usize::try_from(a).ok()?, usize::try_from(b).ok()?)
        })
        .collect::<Option<Vec<Vec3>>>()?;
    let web = small.with_vertex_positions(&positions).ok()?;
    Some(StripWeb {
        web,
        surround: Some(Surround::new(big, offset)),
        boundary_cuts: false,
        notes: Vec::new(),
        source_sha256: None,
    })
}

fn family_labels(web: &Web) -> Vec<(Family, String)> {
    let assigned = web.families().assigned();
    let mut out = Vec::new();
    for role in [Role::A, Role::G] {
        let fams: Vec<Family> = assigned
            .iter()
            .filter(|(_, r)| *r == role)
            .map(|(f, _)| *f)
            .collect();
        for (k, f) in fams.iter().enumerate() {
            let label = if role == Role::G && fams.len() == 1 {
                "G".to_string()
            } else {
                format!("{}{}", role.name(), k + 1)
            };
            out.push((*f, label));
        }
    }
    out
}

/// A centred strip with one slat on it (G lamellas, plain webs).
fn centred(
    strip_id: &str,
    width_mm: f64,
    thickness_mm: f64,
    role: SlatRole,
) -> (StripSpec, Vec<SlatSpec>) {
    let spec = StripSpec {
        width_m: width_mm * 1e-3,
        placement: Placement::Centred,
        clearance_m: 0.0,
    };
    let slat = SlatSpec {
        id: format!("{strip_id}-C"),
        level: "C".into(),
        offset_m: 0.0,
        width_mm,
        thickness_mm,
        segment_at_nodes: false,
        role,
    };
    (spec, vec![slat])
}

/// Width over thickness below which a section is a compact bar rather than a flat slat.
pub const COMPACT_RATIO: f64 = 3.0;

/// The strip and slat specifications of one lamella line.
fn specs(
    line: &LamellaLine,
    rank: usize,
    edge: bool,
    t: Option<&Template>,
    strip_id: &str,
) -> Result<(StripSpec, Vec<SlatSpec>), FabricationError> {
    let role = SlatRole {
        role: line.role,
        family_rank: rank,
        twin: None,
        edge,
    };
    let Some(t) = t else {
        let (w, th) = PLAIN_SECTION_MM;
        return Ok(centred(strip_id, w, th, role));
    };
    let section = |name: &str| {
        t.sections.get(name).ok_or_else(|| {
            FabricationError::UnknownSection {
                section: name.to_string(),
            }
            .within(format!("scenario `{}`", t.scenario.name))
        })
    };
    match line.role {
        Role::A => {
            let a = &t.lamellas.a;
            let sec = section(&a.section)?;
            let level = a.levels[rank.min(1)];
            let spacer = match &a.level_spacer_section {
                Some(s) if level != Level::Centred => section(s)?.thickness_mm,
                _ => 0.0,
            };
            let (placement, letter) = match level {
                Level::Top => (Placement::Positive, "T"),
                Level::Bottom => (Placement::Negative, "B"),
                Level::Centred => (Placement::Centred, "C"),
            };
            let spec = StripSpec {
                width_m: sec.width_mm * 1e-3,
                placement,
                clearance_m: 0.5 * spacer * 1e-3,
            };
            let sides: Vec<(String, f64, Option<u8>)> = if a.double {
                let d = 0.5 * (a.twin_gap_mm + sec.thickness_mm) * 1e-3;
                vec![
                    (format!("{letter}1"), -d, Some(0)),
                    (format!("{letter}2"), d, Some(1)),
                ]
            } else {
                vec![(letter.to_string(), 0.0, None)]
            };
            let slats = sides
                .into_iter()
                .map(|(suffix, d, twin)| SlatSpec {
                    id: format!("{strip_id}-{suffix}"),
                    level: letter.into(),
                    offset_m: d,
                    width_mm: sec.width_mm,
                    thickness_mm: sec.thickness_mm,
                    segment_at_nodes: a.segment_at_nodes,
                    role: SlatRole { twin, ..role },
                })
                .collect();
            Ok((spec, slats))
        }
        Role::G => {
            let g = &t.lamellas.g;
            let sec = section(&g.section)?;
            let (spec, mut slats) = centred(strip_id, sec.width_mm, sec.thickness_mm, role);
            if let Some(faces) = t.g_outer_faces_mm() {
                // On the outer face of the centred A level: the slat plane's normal of a
                // lying strip is the principal normal, against the web normal.
                // On saddles the G lines themselves are lifted (see `lift_lying_lines`).
                if t.saddle.is_none() {
                    for s in &mut slats {
                        s.offset_m = -0.5 * (faces[0] + faces[1]) * 1e-3;
                    }
                }
            }
            Ok((spec, slats))
        }
    }
}

/// Lifts the G lines of a system with saddles onto their level: every point moves along its
/// web normal to the mid-plane of its lying slat (on the saddle caps, a second G family on the
/// first). The strip is then built on the curve the slat's centre line follows, so the slat is
/// its strip's own development and its holes lie on the stud axes.
fn lift_lying_lines(t: &Template, web: &Web, lines: &mut [(LamellaLine, String)]) {
    let Some(faces) = t.g_outer_faces_mm().filter(|_| t.saddle.is_some()) else {
        return;
    };
    let g = t
        .sections
        .get(&t.lamellas.g.section)
        .map_or(0.0, |s| s.thickness_mm);
    let families = web.families().with_role(Role::G);
    for (line, _) in lines.iter_mut().filter(|(l, _)| l.role == Role::G) {
        let rank = families.iter().position(|f| *f == line.family).unwrap_or(0);
        let h = (0.5 * (faces[0] + faces[1]) + rank as f64 * g) * 1e-3;
        for p in &mut line.nodes {
            p.position += p.normal.normalize() * h;
        }
    }
}

/// A line's strip, its slats and a note on how an edge band was laid.
type Built = (Strip, Vec<Slat>, Option<String>);

/// Boundary planes an edge lamella may run along, in the order they are taken.
pub const EDGE_PLANES: [&str; 2] = ["bottom", "top"];

/// How far (metres) a node may lie from a boundary plane to count as on it: the generators put
/// boundary nodes on their planes to rounding.
pub(super) const ON_PLANE_M: f64 = 1e-6;

/// Builds every strip and slat of `web`, with the template's sections and levels when given.
/// With a surrounding web, A lines that end inside a plan edge are continued to it first.
pub fn strips_and_slats(
    sw: &StripWeb,
    t: Option<&Template>,
    opts: &StripOptions,
) -> Result<StripSet, FabricationError> {
    let web = &sw.web;
    let nodes = web
        .vertices()
        .filter(|&(i, j, _)| matches!(web.tag(i, j), None | Some(VertexTag::Node { .. })))
        .count();
    scenario::check_node_budget("the web", nodes)?;
    crate::ensure_fabricable(web)?;
    let prefix = t.map_or("W", |t| t.scenario.id_prefix.as_str());
    let labels = family_labels(web);
    let planes = crop_planes(web.crop());
    let reach = 1.5 * web.mean_edge_length() * if web.refinement().is_some() { 2.0 } else { 1.0 };
    let mut found = lamella_lines(web);
    let notes = match &sw.surround {
        Some(s) => {
            let edges: Vec<CropPlane> = planes
                .iter()
                .filter(|p| edges::is_plan_edge(p))
                .cloned()
                .collect();
            extend::continue_to_plan_edges(&mut found, s, &edges, &opts.curve)
        }
        None => Vec::new(),
    };
    let mut lines: Vec<(LamellaLine, String)> = found
        .into_iter()
        .map(|line| {
            let label = labels
                .iter()
                .find(|(f, _)| *f == line.family)
                .map_or("X", |(_, l)| l.as_str());
            let id = format!("{prefix}-{label}-{:03}", line.index + 1);
            (line, id)
        })
        .collect();
    let top_curve = sw.surround.as_ref().map(|s| (s, &opts.curve));
    let edges = edges::edge_lines(web, t, &lines, top_curve);
    let missing_edges = edges.missing;
    let mut end_planes = edges.end_planes;
    if sw.boundary_cuts {
        let user = match t.and_then(|t| t.web.file()) {
            Some(f) => crate::userweb::boundary_planes(f)?,
            None => Vec::new(),
        };
        end_planes.extend(boundary::end_planes(web, &lines, &planes, &user, reach)?);
    }
    let edge_ids: std::collections::BTreeSet<String> =
        edges.lines.iter().map(|(_, id)| id.clone()).collect();
    lines.extend(edges.lines);
    if let Some(t) = t {
        lift_lying_lines(t, web, &mut lines);
    }
    let build = |(line, id): &(LamellaLine, String)| -> Result<Built, FabricationError> {
        let id = id.clone();
        let rank = web
            .families()
            .with_role(line.role)
            .iter()
            .position(|f| *f == line.family)
            .unwrap_or(0);
        let (spec, slat_specs) = specs(line, rank, edge_ids.contains(&id), t, &id)?;
        // A compact bar (a 60 x 50 mm mullion) bends about either axis alike: a bow in
        // "the slat's plane" is ordinary bending there, not one a flat slat refuses, so
        // it is measured (strips.json) but not warned about.
        let compact = slat_specs
            .first()
            .is_some_and(|s| s.width_mm < COMPACT_RATIO * s.thickness_mm);
        let mut strip_opts = *opts;
        if compact {
            strip_opts.max_in_plane_bow_m = f64::INFINITY;
        }
        let (strip, note) = edges::edge_band(&id, line, &spec, &strip_opts)?;
        let mut slats = Vec::new();
        // An edge lamella that runs on to its neighbouring boundaries ends on those planes.
        let ends = end_planes.get(&id).unwrap_or(&planes);
        for s in &slat_specs {
            slats.extend(unroll(&strip, s, ends, reach)?);
        }
        Ok((strip, slats, note))
    };
    let mut strips = Vec::new();
    let mut slats = Vec::new();
    let mut notes = notes;
    for r in parallel_map(&lines, build) {
        let (strip, s, note) = r?;
        strips.push(strip);
        slats.extend(s);
        notes.extend(note);
    }
    if strips.is_empty() {
        return Err(FabricationError::NoLamellaLines);
    }
    mids::onto_a_lamellas(&strips, &mut slats);
    Ok(StripSet {
        web: web.clone(),
        strips,
        slats,
        missing_edges,
        notes,
        web_notes: sw.notes.clone(),
        web_source_sha256: sw.source_sha256.clone(),
        end_planes,
    })
}

/// Maps `f` over `items` on the machine's cores, keeping the order of the results (so output
/// does not depend on scheduling).
pub fn parallel_map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8)
        .min(items.len().max(1));
    if threads <= 1 {
        return items.iter().map(&f).collect();
    }
    // Items are handed out one at a time (strips differ tenfold in work, so fixed chunks left
    // one core idle); each result goes back to its item's index, so the order is the input's.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let (f, next) = (&f, &next);
    let mut done: Vec<(usize, R)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(move || {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(item) = items.get(i) else { break };
                        out.push((i, f(item)));
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    done.sort_unstable_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}
