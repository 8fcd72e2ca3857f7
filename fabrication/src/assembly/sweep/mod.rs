//! Sweeping a slat's box section along its strip, with the drilled holes built into the solid.
//!
//! Candidate sections are taken every [`CANDIDATE_STEP_M`]; of those the sweep keeps as few as
//! it can so that every dropped section's corners stay within [`SWEEP_TOL_M`] of the straight
//! edges between the kept ones and no facet warps more than [`FACET_WARP_TOL_M`]. Around every hole the slat is
//! modelled as a straight piece: the two sections that bound it are the hole's own section moved
//! along the tangent, so its faces there are exact planes, the hole is a circle in the two
//! faces it passes through and its wall a cylinder. Where the rulings swing
//! fast (near nodes) a curve section next to a piece could lie partly behind the piece's end
//! plane and fold the solid; such sections are dropped. The mesh (for glTF) keeps the holed
//! faces whole; the polygon faces (for STEP) carry the holes.

mod faces;
mod holed;
mod table;

pub use holed::RIM_SEGMENTS;
pub(crate) use holed::{bore_wall, holed_quad};
pub use table::{ArcTable, arc_table};

use super::MeshPart;
use faces::faces;
use lamella_core::Vec3;
use lamella_core::strips::{Strip, StripModel};

/// Spacing of the candidate sections along the slat (metres).
const CANDIDATE_STEP_M: f64 = 0.005;

/// Largest distance (metres) of a dropped section's corner from the straight edges between
/// the kept sections: how far the facet edges may stray from the slat's edges (0.1 mm; the
/// volume is then short by about `κ·tol/3`, relative: 1e-5 on a 3 m radius).
const SWEEP_TOL_M: f64 = 1e-4;

/// Largest warp (metres) of a facet's four corners (the distance between its diagonals) on a
/// twisted strip: its two triangles then stray at most half of it from the ruled face between
/// the sections. Opposite faces stray alike (parallel diagonals), so the thickness and the
/// volume hold; 0.5 mm keeps facets of a 200 mm face twisting 0.05 rad/m about 50 mm long.
const FACET_WARP_TOL_M: f64 = 5e-4;

/// Closest approach (metres) a curve section may keep to a straight piece's end plane: nearer
/// ones would make sliver facets.
const PIECE_GAP_M: f64 = 5e-4;

/// Longest facet along the slat (metres), so straight members still get sections for
/// rendering and their triangles stay reasonably shaped.
const MAX_FACET_M: f64 = 0.5;

/// A hole through the slat: at slat distance `s_m`, `lambda_m` across the strip, of radius
/// `radius_m` through the face at e = −thickness/2 and `radius_plus_m` through the one at
/// e = +thickness/2 (metres). The two differ only in a hollow section, where each wall is
/// drilled on its own (a bore for a crush sleeve in one wall, the bolt's hole in the other).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hole3 {
    pub s_m: f64,
    pub lambda_m: f64,
    pub radius_m: f64,
    pub radius_plus_m: f64,
}

impl Hole3 {
    /// A hole of one radius through the whole section.
    pub fn through(s_m: f64, lambda_m: f64, radius_m: f64) -> Self {
        Hole3 {
            s_m,
            lambda_m,
            radius_m,
            radius_plus_m: radius_m,
        }
    }
}

/// Centre of a hole drilled square to the slat at slat distance `s_m` (metres from the slat
/// start), `lambda_m` across the strip, on the mid-plane of a slat offset `offset_m`: where the
/// bolt axis meets that slat in the assembly ([`sweep`] builds the straight piece around a hole
/// the same way). `None` only where the strip has no frame.
pub fn hole_centre(
    strip: &Strip,
    table: &ArcTable,
    s_m: f64,
    lambda_m: f64,
    offset_m: f64,
) -> Option<(Vec3, lamella_core::strips::SideFrame)> {
    let (t, beyond) = table.t_at(s_m);
    let f = strip.side_frame(t)?;
    Some((
        f.point + f.t * beyond + f.width_dir * lambda_m + f.across * offset_m,
        f,
    ))
}

/// One section: its corners (`[λ0, −h]`, `[λ1, −h]`, `[λ1, h]`, `[λ0, h]`), the tangent, the
/// strip directions, and the hole whose straight piece starts here.
#[derive(Clone, Copy)]
struct Section {
    corners: [Vec3; 4],
    t: Vec3,
    dir: Vec3,
    across: Vec3,
    centre: Vec3,
    hole_start: Option<usize>,
}

#[allow(clippy::too_many_arguments)]
fn section(
    strip: &Strip,
    table: &ArcTable,
    s: f64,
    shift: f64,
    lam: [f64; 2],
    d: f64,
    h: f64,
) -> Option<Section> {
    let (t, beyond) = table.t_at(s);
    let f = strip.side_frame(t)?;
    // A straight piece around a hole is square to the slat, as the flat blank is there (its
    // hole sits `λ` across, not along a leaning ruling); a ruling section next to it that
    // reaches behind its end is dropped by the fold guard.
    // Beyond the curve's ends the slat runs on straight along the end tangent, square like a
    // straight piece: a ruling leaning far along the slat there would reach behind the end
    // hole's piece and be dropped, cutting the overhang off.
    let dir = match (strip.model, shift != 0.0 || beyond != 0.0) {
        (StripModel::Developable, false) => f.ruling,
        _ => f.width_dir,
    };
    let c = f.point + f.t * (beyond + shift);
    let corner = |l: f64, e: f64| c + dir * l + f.across * (d + e);
    Some(Section {
        corners: [
            corner(lam[0], -h),
            corner(lam[1], -h),
            corner(lam[1], h),
            corner(lam[0], h),
        ],
        t: f.t,
        dir,
        across: f.across,
        centre: c,
        hole_start: None,
    })
}

fn push(mesh: &mut MeshPart, v: Vec3, n: Vec3) -> u32 {
    mesh.positions.push([v.x, v.y, v.z]);
    mesh.normals.push([n.x as f32, n.y as f32, n.z as f32]);
    (mesh.positions.len() - 1) as u32
}

/// Two triangles of a quad.
pub fn push_quad(mesh: &mut MeshPart, q: [u32; 4]) {
    mesh.indices
        .extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
}

/// Flips every triangle whose winding disagrees with its vertices' normals.
pub fn orient_outward(mesh: &mut MeshPart) {
    for tri in mesh.indices.chunks_mut(3) {
        let p = |i: u32| Vec3::from(mesh.positions[i as usize]);
        let n = Vec3::from(mesh.normals[tri[0] as usize].map(f64::from));
        let w = (p(tri[1]) - p(tri[0])).cross(&(p(tri[2]) - p(tri[0])));
        if w.dot(&n) < 0.0 {
            tri.swap(1, 2);
        }
    }
}

/// Shears the first and last of the sorted candidate sections along the slat so the solid's
/// ends follow the end cuts (`tan`, see [`Stretch::end_cut_tan`]), and drops the sections that
/// would reach beyond those end planes (except the ends of straight pieces).
fn shear_ends(cand: &mut Vec<(f64, Section)>, lam: [f64; 2], tan: [f64; 2], pieces: &[(f64, f64)]) {
    let n = cand.len();
    if n < 2 {
        return;
    }
    let mid = 0.5 * (lam[0] + lam[1]);
    let at = [lam[0], lam[1], lam[1], lam[0]];
    for (i, tn) in [(0, tan[0]), (n - 1, tan[1])] {
        let sec = &mut cand[i].1;
        // A developable strip's section runs along the ruling, which leans along the slat by
        // `dir·t` per unit across: take that lean out so the end follows the blank's cut line.
        let lean = sec.dir.dot(&sec.t);
        let t = sec.t;
        for (c, l) in sec.corners.iter_mut().zip(at) {
            *c += t * ((l - mid) * tn - l * lean);
        }
    }
    // The end planes, their normals along the slat.
    let plane = |sec: &Section| {
        let nrm = (sec.corners[1] - sec.corners[0])
            .cross(&(sec.corners[3] - sec.corners[0]))
            .normalize();
        (
            sec.corners[0],
            if nrm.dot(&sec.t) < 0.0 { -nrm } else { nrm },
        )
    };
    let ((a, na), (b, nb)) = (plane(&cand[0].1), plane(&cand[n - 1].1));
    let mut i = 0;
    cand.retain(|(s, c)| {
        let k = i;
        i += 1;
        let piece = c.hole_start.is_some() || pieces.iter().any(|p| (p.1 - s).abs() < 1e-9);
        debug_assert!(
            !piece
                || c.corners
                    .iter()
                    .all(|x| (x - a).dot(&na) > 0.0 && (b - x).dot(&nb) > 0.0),
            "a hole's straight piece reaches beyond the slat's end cut"
        );
        k == 0
            || k + 1 == n
            || piece
            || c.corners
                .iter()
                .all(|x| (x - a).dot(&na) > PIECE_GAP_M && (b - x).dot(&nb) > PIECE_GAP_M)
    });
}

/// Distance from `p` to the segment `a`–`b`.
fn to_segment(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let ab = b - a;
    let u = ((p - a).dot(&ab) / ab.norm_squared().max(1e-30)).clamp(0.0, 1.0);
    (p - (a + ab * u)).norm()
}

/// Distance between the diagonals `a`–`c` and `b`–`e` of a quad (0 when it is planar).
fn warp(a: Vec3, b: Vec3, c: Vec3, e: Vec3) -> f64 {
    let n = (c - a).cross(&(e - b));
    let len = n.norm();
    if len < 1e-30 {
        return 0.0;
    }
    (b - a).dot(&n).abs() / len
}

/// The sections to build the solid from: the first, the last, both ends of every straight
/// piece, and in between as few as keep every dropped corner within [`SWEEP_TOL_M`] of the
/// edges between its neighbours (greedy: each kept section reaches as far as it can).
fn keep_sections(cand: &[(f64, Section)]) -> Vec<Section> {
    let mut out: Vec<Section> = Vec::new();
    let Some(first) = cand.first() else {
        return out;
    };
    out.push(first.1);
    let mut last = 0usize;
    // The last section and every piece start are kept; a piece's end is kept right after
    // its start (below).
    let forced = |k: usize| k + 1 == cand.len() || cand[k].1.hole_start.is_some();
    let fits = |from: usize, to: usize| {
        let (a, b) = (&cand[from].1.corners, &cand[to].1.corners);
        cand[to].0 - cand[from].0 <= MAX_FACET_M
            && (0..4).all(|q| warp(a[q], a[(q + 1) % 4], b[(q + 1) % 4], b[q]) <= FACET_WARP_TOL_M)
            && (from + 1..to).all(|i| {
                (0..4).all(|q| {
                    to_segment(
                        cand[i].1.corners[q],
                        cand[from].1.corners[q],
                        cand[to].1.corners[q],
                    ) <= SWEEP_TOL_M
                })
            })
    };
    let mut k = 1;
    while k < cand.len() {
        // A piece's end follows its start directly.
        if cand[last].1.hole_start.is_some() && k == last + 1 {
            out.push(cand[k].1);
            last = k;
            k += 1;
            continue;
        }
        if !fits(last, k) && k > last + 1 {
            out.push(cand[k - 1].1);
            last = k - 1;
            continue;
        }
        if forced(k) {
            out.push(cand[k].1);
            last = k;
        }
        k += 1;
    }
    out
}

/// What [`sweep`] builds: a box section over a stretch of a slat.
#[derive(Debug, Clone, Copy)]
pub struct Stretch<'a> {
    /// Slat distances of the two ends (metres, from the slat datum).
    pub s_m: [f64; 2],
    /// Range across the strip (metres along the section direction), lower first.
    pub lam_m: [f64; 2],
    /// Offset of the section's centre along the normal of the slat's plane (metres).
    pub offset_m: f64,
    pub thickness_m: f64,
    /// Tangents of the end-cut angles at the start and the end (0: square), in the
    /// convention of the flat blank: the cut passes through the mid-width at the end and
    /// reaches `(λ − λ_mid)·tan` further along the slat at `λ`.
    pub end_cut_tan: [f64; 2],
    /// Holes through the faces at `e = ±thickness/2`.
    pub holes: &'a [Hole3],
    /// The wall (metres) of a hollow box section (a tube open at its ends, drilled wall by
    /// wall), or `None` for a solid one.
    pub wall_m: Option<f64>,
}

impl Stretch<'static> {
    /// A square-ended stretch without holes (blocks, spacers, splice plates).
    pub fn plain(s_m: [f64; 2], lam_m: [f64; 2], offset_m: f64, thickness_m: f64) -> Self {
        Stretch {
            s_m,
            lam_m,
            offset_m,
            thickness_m,
            end_cut_tan: [0.0; 2],
            holes: &[],
            wall_m: None,
        }
    }

    /// A square-ended stretch `length_mm` long centred at slat distance `at_mm` (splice
    /// plates over a cut, spacers at a hole).
    pub fn centred(
        at_mm: f64,
        length_mm: f64,
        lam_m: [f64; 2],
        offset_m: f64,
        thickness_m: f64,
    ) -> Self {
        Stretch::plain(
            [
                (at_mm - 0.5 * length_mm) * 1e-3,
                (at_mm + 0.5 * length_mm) * 1e-3,
            ],
            lam_m,
            offset_m,
            thickness_m,
        )
    }
}

/// Sweeps the box section of `st` along `strip` (`table`: the slat's arc lengths) into `mesh`.
pub fn sweep(strip: &Strip, table: &ArcTable, st: &Stretch, mesh: &mut MeshPart) {
    let (s0, s1, lam, d, thickness, holes) = (
        st.s_m[0],
        st.s_m[1],
        st.lam_m,
        st.offset_m,
        st.thickness_m,
        st.holes,
    );
    let h = 0.5 * thickness;
    // The straight pieces around the holes, as slat-distance intervals; holes whose pieces
    // overlap (two across the slat at one place) share one piece.
    let mut order: Vec<usize> = (0..holes.len()).collect();
    order.sort_by(|&x, &y| holes[x].s_m.total_cmp(&holes[y].s_m));
    let mut pieces: Vec<(f64, f64)> = Vec::new();
    let mut piece_holes: Vec<Vec<usize>> = Vec::new();
    for k in order {
        let hh = holes[k];
        let a = hh.radius_m.max(hh.radius_plus_m) + 0.003;
        let (lo, hi) = (hh.s_m - a, hh.s_m + a);
        match pieces.last_mut() {
            Some(last) if lo < last.1 => {
                last.1 = last.1.max(hi);
                piece_holes.last_mut().expect("piece").push(k);
            }
            _ => {
                pieces.push((lo, hi));
                piece_holes.push(vec![k]);
            }
        }
    }
    let inside = |s: f64| pieces.iter().any(|&(a, b)| s > a - 1e-6 && s < b + 1e-6);
    let n = (((s1 - s0) / CANDIDATE_STEP_M).ceil() as usize).max(1);
    let mut cand: Vec<(f64, Section)> = Vec::with_capacity(n + 1 + 2 * holes.len());
    for k in 0..=n {
        let s = s0 + (s1 - s0) * k as f64 / n as f64;
        if inside(s) {
            continue;
        }
        if let Some(sec) = section(strip, table, s, 0.0, lam, d, h) {
            cand.push((s, sec));
        }
    }
    let mut ends: Vec<(Section, Section)> = Vec::with_capacity(pieces.len());
    for (k, (ks, &(a, b))) in piece_holes.iter().zip(&pieces).enumerate() {
        // Both ends of the straight piece from the section at its holes (their mean place).
        let at = ks.iter().map(|&i| holes[i].s_m).sum::<f64>() / ks.len() as f64;
        if let (Some(mut p0), Some(p1)) = (
            section(strip, table, at, a - at, lam, d, h),
            section(strip, table, at, b - at, lam, d, h),
        ) {
            p0.hole_start = Some(k);
            cand.push((a, p0));
            cand.push((b, p1));
            ends.push((p0, p1));
        }
    }
    // Curve sections reaching behind a piece's end plane (or ahead of its start plane) would
    // fold the solid there.
    cand.retain(|(s, c)| {
        c.hole_start.is_some()
            || ends.iter().zip(&pieces).all(|((p0, p1), &(a, b))| {
                let along = |p: &Section, q: usize| (c.corners[q] - p.corners[q]).dot(&p.t);
                if *s < a - 1e-9 {
                    (0..4).all(|q| along(p0, q) < -PIECE_GAP_M)
                } else if *s > b + 1e-9 {
                    (0..4).all(|q| along(p1, q) > PIECE_GAP_M)
                } else {
                    // The piece's own end section.
                    true
                }
            })
    });
    cand.sort_by(|x, y| x.0.total_cmp(&y.0));
    shear_ends(&mut cand, lam, st.end_cut_tan, &pieces);
    let sections = keep_sections(&cand);
    if sections.len() < 2 {
        return;
    }
    faces(
        mesh,
        &sections,
        &piece_holes,
        &pieces,
        holes,
        lam,
        d,
        h,
        st.wall_m,
    );
    orient_outward(mesh);
}
