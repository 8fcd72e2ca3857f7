//! The dead load of the glass: where each panel's weight bears, and how hard.
//!
//! A panel clamped on its two mullions only cannot hang on its gaskets' friction: it stands on
//! setting blocks, each on a glass carrier screwed to a mullion's outer wall beside a node.
//! The facade's panels are leaning rhombi: the lower end slopes, and its lowest corner is the
//! acute one on a mullion. Two blocks under the lower end, one near each of its corners, carry
//! the weight square to that end; a third, against the mullion edge just above the lowest
//! corner, takes what slides along the sloping end. Three forces of known lines hold a plate
//! in its plane statically determinate: the block loads follow from the panel's weight in its
//! own plane and its centroid, and every one must press (a block cannot pull).
//!
//! Everything here is in the panel's DXF frame (mm) except the weight (N): the weight's
//! direction is taken into the flat through the bent panel's grid at its middle.

use serde::Deserialize;

use super::PanelInfo;

/// Standard gravity (m/s²).
const G: f64 = 9.81;

/// `[panels.glazing.carriers]`: the glass carriers and the blocks on them.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarrierSpec {
    /// The carrier's designation (material, size, how it is fixed).
    pub carrier: String,
    /// The screws fixing a carrier into the mullion's outer wall, and how many.
    pub screw: String,
    pub screws_per_carrier: u32,
    /// Length (mm) of a setting block along the glass edge it bears on.
    pub block_length_mm: f64,
    /// Distance (mm) along its edge from the glass's corner (where the edges cross, before
    /// clips and cuts) to a block's middle: beyond the corner's clip and node cut.
    pub block_from_corner_mm: f64,
    /// Largest bearing pressure (MPa) of a block on the glass edge (its load over its length
    /// times the glass thickness): the block's declared value.
    pub max_block_pressure_mpa: f64,
}

/// What a panel's setting blocks are.
pub const BLOCKS_PER_PANEL: u32 = 3;

/// One setting block of a panel, on its carrier.
#[derive(Debug, Clone, PartialEq)]
pub struct Seat {
    /// The node the carrier is beside and the mullion it is screwed to.
    pub node: String,
    pub mullion: String,
    /// Whether the block bears on the panel's lower end (else on its mullion edge).
    pub on_end: bool,
    /// The block's middle on the glass edge (DXF frame, mm) and the unit direction it pushes
    /// the glass.
    pub at_mm: [f64; 2],
    pub push: [f64; 2],
    /// Distance (mm) along the edge from the glass's corner (its edges' crossing, before
    /// clips and cuts) to the block's middle.
    pub from_corner_mm: f64,
    /// Its load (N) and bearing pressure (MPa).
    pub load_n: f64,
    pub pressure_mpa: f64,
}

/// How a panel stands on its blocks.
#[derive(Debug, Clone, PartialEq)]
pub struct Seating {
    /// The panel's lowest corner (a node).
    pub lowest: String,
    /// The weight's part in the panel's plane (N); the rest is carried across the glass by
    /// its clamped edges.
    pub in_plane_weight_n: f64,
    /// Under the lower end at the lowest corner, under it at the other corner, against the
    /// mullion edge at the lowest corner.
    pub seats: [Seat; 3],
    /// How far (mm) the end blocks' carriers reach beyond their mullions' outer faces, along
    /// the joint: they cantilever from their screws on the face.
    pub carrier_overhang_mm: f64,
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn unit(a: [f64; 2]) -> Option<[f64; 2]> {
    let l = a[0].hypot(a[1]);
    (l > 1e-9).then(|| [a[0] / l, a[1] / l])
}

/// The centroid of a polygon (mm).
fn centroid(poly: &[[f64; 2]]) -> Option<[f64; 2]> {
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        let w = cross(p, q);
        a += w;
        cx += (p[0] + q[0]) * w;
        cy += (p[1] + q[1]) * w;
    }
    (a.abs() > 1e-9).then(|| [cx / (3.0 * a), cy / (3.0 * a)])
}

/// Solves `Σ x_i · cols[i] = rhs` by Cramer's rule; `None` when the columns are (nearly)
/// dependent.
fn solve3(cols: [[f64; 3]; 3], rhs: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        a[0] * (b[1] * c[2] - b[2] * c[1]) - b[0] * (a[1] * c[2] - a[2] * c[1])
            + c[0] * (a[1] * b[2] - a[2] * b[1])
    };
    let d = det(cols[0], cols[1], cols[2]);
    let scale = cols.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(d.abs() > 1e-12 * scale.powi(3)) {
        return None;
    }
    Some([
        det(rhs, cols[1], cols[2]) / d,
        det(cols[0], rhs, cols[2]) / d,
        det(cols[0], cols[1], rhs) / d,
    ])
}

/// The press strip screws through the gap between the glass edges over a mullion, where the
/// side block's carrier stands: for (mullion, node, towards) the screws' distances (mm) along
/// the mullion from the node's bolt, positive towards the other node.
pub type Screws<'a> = dyn Fn(&str, &str, &str) -> Vec<f64> + 'a;

/// How far (mm) a side block's carrier keeps from a press strip screw's axis: the screw's
/// head (M6 pan head, Ø10.5) and a millimetre.
pub const SCREW_KEEP_MM: f64 = 6.5;

/// How panel `info` (glass `thickness_mm` thick, its edges `clearance_mm` inside the node
/// lines, on mullions `mullion_width_mm` wide) stands on its three blocks, or why it cannot:
/// a block that would have to pull, no room for the side block between the press strip
/// screws (`side`), or a degenerate panel.
pub fn seating(
    info: &PanelInfo,
    spec: &CarrierSpec,
    thickness_mm: f64,
    clearance_mm: f64,
    mullion_width_mm: f64,
    side: &Screws,
) -> Result<Seating, String> {
    let (g3, f, c) = (&info.grid_m, &info.grid_flat_mm, info.grid_cols);
    if c < 2 || f.len() < 2 * c || f.len() != g3.len() || f.len() % c != 0 {
        return Err("no bent grid".into());
    }
    let rows = f.len() / c;
    // Corners by grid index: 0 and 3 at row 0, 1 and 2 at the last row; sides 0–1 on
    // mullion 0 (column 0), 3–2 on mullion 1.
    let k = [0, (rows - 1) * c, rows * c - 1, c - 1];
    let z = |i: usize| g3[k[i]].z;
    let lower_first = z(0) + z(3) <= z(1) + z(2);
    let (a, b) = if lower_first { (0, 3) } else { (1, 2) };
    let (low, other) = if z(a) <= z(b) { (a, b) } else { (b, a) };
    // The corner at the far end of each lower corner's mullion side.
    let up = |i: usize| [1, 0, 3, 2][i];
    let mullion = |i: usize| info.mullions[if i == 0 || i == 1 { 0 } else { 1 }].clone();
    let (fl, fo, fs) = (f[k[low]], f[k[other]], f[k[up(low)]]);
    let e = unit(sub(fo, fl)).ok_or("degenerate lower end")?;
    let s = unit(sub(fs, fl)).ok_or("degenerate mullion side")?;
    let inward = |d: [f64; 2], towards: [f64; 2]| {
        let n = [-d[1], d[0]];
        if n[0] * towards[0] + n[1] * towards[1] < 0.0 {
            [-n[0], -n[1]]
        } else {
            n
        }
    };
    let n_end = inward(e, sub(fs, fl));
    let n_side = inward(s, sub(fo, fl));
    // The weight's direction in the panel's plane at its middle, into the flat through the
    // grid's two edges there (least squares on the plane they span).
    let m = (rows / 2) * c + c / 2;
    let (m1, m2) = if m % c + 1 < c {
        (m, m + 1)
    } else {
        (m - 1, m)
    };
    let (m3, m4) = if m + c < f.len() {
        (m, m + c)
    } else {
        (m - c, m)
    };
    let (ta, tb) = (g3[m2] - g3[m1], g3[m4] - g3[m3]);
    let (aa, ab, bb) = (ta.dot(&ta), ta.dot(&tb), tb.dot(&tb));
    let det = aa * bb - ab * ab;
    if !(det > 0.0) {
        return Err("degenerate bent grid".into());
    }
    let down = lamella_core::Vec3::new(0.0, 0.0, -1.0);
    let (da, db) = (down.dot(&ta), down.dot(&tb));
    let (x, y) = ((da * bb - db * ab) / det, (db * aa - da * ab) / det);
    let (fa, fb) = (sub(f[m2], f[m1]), sub(f[m4], f[m3]));
    // Metres of the bent grid to millimetres of the flat: the development keeps lengths.
    let g2 = [
        (x * fa[0] + y * fb[0]) * 1e-3,
        (x * fa[1] + y * fb[1]) * 1e-3,
    ];
    let weight = info.mass_kg * G;
    let w = [weight * g2[0], weight * g2[1]];
    // The glass's shape for its centroid: the grid's boundary.
    let mut ring: Vec<[f64; 2]> = (0..rows).map(|r| f[r * c]).collect();
    ring.extend((0..c).map(|j| f[(rows - 1) * c + j]));
    ring.extend((0..rows).rev().map(|r| f[r * c + c - 1]));
    ring.extend((0..c).rev().map(|j| f[j]));
    let cg = centroid(&ring).ok_or("degenerate outline")?;
    // The glass edges lie `clearance` inside the node lines. Each block's middle is
    // `block_from_corner_mm` along its edge from the glass corner: the end blocks under the
    // lower end, the side block against the mullion edge, standing in the gap between the
    // glass edges over the mullion. An end edge leaves its mullion at the corner's angle θ,
    // so an end block's far end lies (clearance + reach·sin θ) off the mullion's axis: its
    // carrier reaches that far beyond the mullion's half width.
    let fu = f[k[up(other)]];
    let so = unit(sub(fu, fo)).ok_or("degenerate mullion side")?;
    let n_other = inward(so, sub(fl, fo));
    let corner_at = |x: [f64; 2], n1: [f64; 2], n2: [f64; 2]| -> Option<[f64; 2]> {
        // u · n1 = u · n2 = clearance.
        let d = cross(n1, n2);
        let c = clearance_mm;
        (d.abs() > 1e-9).then(|| {
            [
                x[0] + c * (n2[1] - n1[1]) / d,
                x[1] + c * (n1[0] - n2[0]) / d,
            ]
        })
    };
    let cl = corner_at(fl, n_end, n_side).ok_or("lower end along its mullion")?;
    let co = corner_at(fo, n_end, n_other).ok_or("lower end along its mullion")?;
    let sin_l = cross(e, s).abs();
    let sin_o = cross(e, so).abs();
    // The end blocks keep their place; the side block moves up its edge, millimetre by
    // millimetre, until its carrier is clear of the press strip screws in the gap.
    let t_end = spec.block_from_corner_mm;
    let screws = side(&mullion(low), &info.corners[low], &info.corners[up(low)]);
    let corner_along = (cl[0] - fl[0]) * s[0] + (cl[1] - fl[1]) * s[1];
    let half = 0.5 * spec.block_length_mm + SCREW_KEEP_MM;
    let t3 = (0..=200)
        .map(|k| spec.block_from_corner_mm + f64::from(k))
        .find(|t| {
            let c = corner_along + t;
            screws.iter().all(|&d| (d - c).abs() >= half)
        })
        .ok_or("no room for its side block between the press strip screws")?;
    let reach = spec.block_from_corner_mm + 0.5 * spec.block_length_mm;
    let overhang = [sin_l, sin_o]
        .map(|sn| clearance_mm + reach * sn - 0.5 * mullion_width_mm)
        .iter()
        .fold(0.0f64, |m, &v| m.max(v));
    let at = [
        [cl[0] + e[0] * t_end, cl[1] + e[1] * t_end],
        [co[0] - e[0] * t_end, co[1] - e[1] * t_end],
        [cl[0] + s[0] * t3, cl[1] + s[1] * t3],
    ];
    let from = [t_end, t_end, t3];
    let push = [n_end, n_end, n_side];
    // Σ R_i·n_i + W = 0 and Σ (p_i − L) × R_i·n_i + (C − L) × W = 0.
    let col = |i: usize| [push[i][0], push[i][1], cross(sub(at[i], fl), push[i])];
    let rhs = [-w[0], -w[1], -cross(sub(cg, fl), w)];
    let r = solve3([col(0), col(1), col(2)], rhs).ok_or("its blocks' lines meet in a point")?;
    if let Some(i) = (0..3).find(|&i| r[i] < 0.0) {
        return Err(format!(
            "its weight's line falls outside its blocks: the block {} would pull {:.0} N",
            [
                "under its lower end at its lowest corner",
                "under its lower end at the other corner",
                "against its mullion at its lowest corner"
            ][i],
            -r[i]
        ));
    }
    let node = |i: usize| info.corners[i].clone();
    let seat = |i: usize, corner: usize, on_end: bool| Seat {
        node: node(corner),
        mullion: mullion(corner),
        on_end,
        at_mm: at[i],
        push: push[i],
        from_corner_mm: from[i],
        load_n: r[i],
        pressure_mpa: r[i] / (spec.block_length_mm * thickness_mm),
    };
    Ok(Seating {
        lowest: node(low),
        in_plane_weight_n: weight * g2[0].hypot(g2[1]),
        seats: [
            seat(0, low, true),
            seat(1, other, true),
            seat(2, low, false),
        ],
        carrier_overhang_mm: overhang,
    })
}

/// The carriers and their screws of `panels` (the setting blocks are the glazing's line):
/// three carriers a panel that stands on them.
pub fn hardware_lines(
    spec: &CarrierSpec,
    panels: &[PanelInfo],
    spare_percent: f64,
) -> Result<Vec<crate::hardware::HardwareLine>, crate::FabricationError> {
    let overflow = |what: &str| crate::FabricationError::CountOverflow { what: what.into() };
    let seated = u32::try_from(panels.iter().filter(|p| p.seating.is_some()).count())
        .map_err(|_| overflow("glass carrier"))?;
    let carriers = seated
        .checked_mul(BLOCKS_PER_PANEL)
        .ok_or_else(|| overflow("glass carrier"))?;
    let screws = carriers
        .checked_mul(spec.screws_per_carrier)
        .ok_or_else(|| overflow("glass carrier screw"))?;
    let line = |item: &str,
                designation: String,
                count: u32|
     -> Result<crate::hardware::HardwareLine, crate::FabricationError> {
        Ok(crate::hardware::HardwareLine {
            item: item.into(),
            designation,
            count,
            spare: crate::hardware::spare(count, spare_percent)?,
            length_mm: None,
            grip_mm: None,
            shear: None,
        })
    };
    Ok(vec![
        line(
            "glass carrier",
            format!(
                "{}: two under each panel's lower end, one against its mullion edge at its \
                 lowest corner (panels.csv block_loads_n)",
                spec.carrier
            ),
            carriers,
        )?,
        line("glass carrier screw", spec.screw.clone(), screws)?,
    ])
}

/// Seats every panel of `panels` on its carriers (`[panels.glazing.carriers]`), the side
/// blocks clear of the press strip screws the mullion pieces of `parts` are tapped for; a
/// panel that cannot stand on them, or presses a block beyond its limit, is a warning.
pub fn seat_panels(
    t: &crate::template::Template,
    spec: &crate::template::Panels,
    parts: &[crate::parts::Part],
    panels: &mut [PanelInfo],
    warnings: &mut Vec<String>,
) {
    let Some(cs) = spec.glazing.as_ref().and_then(|g| g.carriers.as_ref()) else {
        return;
    };
    let width = t
        .sections
        .get(&t.lamellas.g.section)
        .map_or(0.0, |s| s.width_mm);
    // Along each mullion line (its strip): the node bolts' and the screws' stations (mm
    // along the line, from the pieces' own places on it).
    type Line = (std::collections::BTreeMap<String, f64>, Vec<f64>);
    let mut lines: std::collections::BTreeMap<&str, Line> = Default::default();
    for p in parts
        .iter()
        .filter(|p| p.kind == crate::parts::PartKind::Mullion)
    {
        let Some((strip, _)) = p.id.rsplit_once("-m") else {
            continue;
        };
        let e = lines.entry(strip).or_default();
        for h in &p.holes {
            let s = h.x_mm - p.datum_x_mm;
            if h.feature == crate::fixings::PRESS_SCREW_TAPPED {
                e.1.push(s);
            } else {
                e.0.insert(h.feature.clone(), s);
            }
        }
    }
    let side = |mullion: &str, node: &str, towards: &str| -> Vec<f64> {
        let Some((nodes, screws)) = lines.get(mullion) else {
            return Vec::new();
        };
        let (Some(&a), Some(&b)) = (nodes.get(node), nodes.get(towards)) else {
            return Vec::new();
        };
        let sign = if b >= a { 1.0 } else { -1.0 };
        screws.iter().map(|&x| (x - a) * sign).collect()
    };
    for info in panels.iter_mut() {
        match seating(
            info,
            cs,
            spec.thickness_mm,
            spec.edge_clearance_mm,
            width,
            &side,
        ) {
            Ok(st) => {
                if let Some(worst) = st
                    .seats
                    .iter()
                    .find(|x| x.pressure_mpa > cs.max_block_pressure_mpa)
                {
                    warnings.push(format!(
                        "panel {}: its setting block at {} bears {:.0} N, {:.2} MPa on the \
                         glass edge (limit {} MPa)",
                        info.id,
                        worst.node,
                        worst.load_n,
                        worst.pressure_mpa,
                        cs.max_block_pressure_mpa
                    ));
                }
                info.seating = Some(st);
            }
            Err(why) => warnings.push(format!(
                "panel {}: cannot stand on its three setting blocks: {why}",
                info.id
            )),
        }
    }
}
