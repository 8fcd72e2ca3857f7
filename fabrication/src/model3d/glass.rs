//! A glass panel in 3D: its cut outline (the DXF) mapped back onto the bent panel it was
//! developed from, so the solid in the model is the panel the glazier makes, lying on its
//! mullions.
//!
//! The development lays a grid of the bent panel flat (see `panels`); a flat point goes to
//! the bent panel through the grid triangle it lies in (barycentric). The outline's two long
//! sides (along the mullions) are mapped so at stations where the grid's rows cross them, and
//! a few points across each station through the grid, with each face offset by half the
//! thickness along the surface normal there. STEP gets those as ruled faces (a few strips per face of the
//! plate), glTF a triangulation of the same surfaces; where the outline's ends are clipped
//! (sharp corners), the small caps between the end and the first or last station are planar
//! triangles in both.

use crate::assembly::sweep::{orient_outward, push_quad};
use crate::assembly::{Face, Finish, MeshPart};
use crate::panels::PanelInfo;
use crate::panels::edges::to_polyline;
use crate::parts::Part;
use lamella_core::Vec3;

/// Steps across each station, on both faces of the plate (STEP strips and glTF triangles).
const ACROSS: usize = 4;

/// How near (mm) an outline vertex must lie to the developed mullion line, against its ends'
/// lines, to count as one of the long sides.
const SIDE_TOL_MM: f64 = 0.5;

/// Signed area of the flat triangle (a, b, c), twice over.
fn cross2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Triangles of a simple counter-clockwise polygon (ear clipping), as index triples; a run
/// of collinear points (a station line) is never cut off as a sliver.
fn ears(poly: &[[f64; 2]]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let mut out = Vec::new();
    while idx.len() > 3 {
        let n = idx.len();
        let inside = |a: usize, b: usize, c: usize, o: usize| {
            cross2(poly[a], poly[b], poly[o]) > 0.0
                && cross2(poly[b], poly[c], poly[o]) > 0.0
                && cross2(poly[c], poly[a], poly[o]) > 0.0
        };
        let ear = (0..n).find(|&k| {
            let (a, b, c) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            cross2(poly[a], poly[b], poly[c]) > 1e-9
                && idx
                    .iter()
                    .all(|&o| o == a || o == b || o == c || !inside(a, b, c, o))
        });
        let k = ear.unwrap_or(1);
        out.push([idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]]);
        idx.remove(k);
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// The flat grid of a panel and its bent image, with smooth normals at the grid points.
struct Grid<'a> {
    flat: &'a [[f64; 2]],
    bent: &'a [Vec3],
    normals: Vec<Vec3>,
    tris: Vec<[usize; 3]>,
}

impl Grid<'_> {
    /// The bent point and unit normal at flat point `p`: through the grid triangle holding it
    /// (or nearest holding it, for a point a hair outside).
    fn map(&self, p: [f64; 2]) -> Option<(Vec3, Vec3)> {
        let f = self.flat;
        let weights = |t: &[usize; 3]| {
            let whole = cross2(f[t[0]], f[t[1]], f[t[2]]);
            let l1 = cross2(f[t[0]], p, f[t[2]]) / whole;
            let l2 = cross2(f[t[0]], f[t[1]], p) / whole;
            [1.0 - l1 - l2, l1, l2]
        };
        let (t, w) = self.tris.iter().map(|t| (t, weights(t))).max_by(|a, b| {
            let m = |w: &[f64; 3]| w.iter().copied().fold(f64::INFINITY, f64::min);
            m(&a.1).total_cmp(&m(&b.1))
        })?;
        let pos = self.bent[t[0]] * w[0] + self.bent[t[1]] * w[1] + self.bent[t[2]] * w[2];
        let n = self.normals[t[0]] * w[0] + self.normals[t[1]] * w[1] + self.normals[t[2]] * w[2];
        Some((pos, n.try_normalize(1e-15)?))
    }
}

/// Where polylines `a` and `b` cross (the first crossing along `a`).
fn meet(a: &[[f64; 2]], b: &[[f64; 2]]) -> Option<[f64; 2]> {
    a.windows(2).find_map(|s| {
        b.windows(2).find_map(|t| {
            crossing(s[0], s[1], t[0], t[1]).map(|w| {
                [
                    s[0][0] + (s[1][0] - s[0][0]) * w,
                    s[0][1] + (s[1][1] - s[0][1]) * w,
                ]
            })
        })
    })
}

/// Where segments `a`–`b` and `p`–`q` cross, as the fraction along `a`–`b` (ends included).
fn crossing(a: [f64; 2], b: [f64; 2], p: [f64; 2], q: [f64; 2]) -> Option<f64> {
    let (r, s) = ([b[0] - a[0], b[1] - a[1]], [q[0] - p[0], q[1] - p[1]]);
    let den = r[0] * s[1] - r[1] * s[0];
    if den.abs() < 1e-12 {
        return None;
    }
    let (wx, wy) = (p[0] - a[0], p[1] - a[1]);
    let w = (wx * s[1] - wy * s[0]) / den;
    let u = (wx * r[1] - wy * r[0]) / den;
    ((0.0..=1.0).contains(&w) && (0.0..=1.0).contains(&u)).then_some(w)
}

/// The outline (counter-clockwise) cut into its two long sides, each from the grid's first
/// row end to its last, and the two ends between them (from side 1's end to side 2's):
/// `(side1, side2, near end, far end)`, or `None` if it does not show that shape.
type Chains = (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<[f64; 2]>);

fn chains(ring: &[[f64; 2]], grid: &Grid, cols: usize) -> Option<Chains> {
    let f = grid.flat;
    let rows = f.len() / cols;
    let col = |j: usize| -> Vec<[f64; 2]> { (0..rows).map(|k| f[k * cols + j]).collect() };
    let row = |k: usize| -> Vec<[f64; 2]> { (0..cols).map(|j| f[k * cols + j]).collect() };
    let (c0, c1, r0, r1) = (col(0), col(cols - 1), row(0), row(rows - 1));
    let n = ring.len();
    // Which long side a vertex belongs to (it may also be an end's corner).
    let side = |p: [f64; 2]| -> u8 {
        let (d0, d1) = (to_polyline(p, &c0), to_polyline(p, &c1));
        let end = to_polyline(p, &r0).min(to_polyline(p, &r1));
        if d0 <= end + SIDE_TOL_MM && d0 < d1 {
            1
        } else if d1 <= end + SIDE_TOL_MM && d1 < d0 {
            2
        } else {
            0
        }
    };
    let tags: Vec<u8> = ring.iter().map(|&p| side(p)).collect();
    // The run of side `s`, cyclically: its first vertex follows one that is not on it.
    let run = |s: u8| -> Option<Vec<usize>> {
        let start = (0..n).find(|&k| tags[k] == s && tags[(k + n - 1) % n] != s)?;
        let ids: Vec<usize> = (0..n)
            .map(|k| (start + k) % n)
            .take_while(|&k| tags[k] == s)
            .collect();
        (tags.iter().filter(|&&t| t == s).count() == ids.len() && ids.len() >= 2).then_some(ids)
    };
    let (s1, s2) = (run(1)?, run(2)?);
    // Counter-clockwise, side 1 runs one way along the grid's rows and side 2 the other; both
    // are turned to start at the grid's first row.
    let pts = |ids: &[usize]| -> Vec<[f64; 2]> { ids.iter().map(|&k| ring[k]).collect() };
    let first_row =
        |ids: &[usize]| to_polyline(ring[ids[0]], &r0) < to_polyline(ring[ids[ids.len() - 1]], &r0);
    let (mut a, mut b) = (pts(&s1), pts(&s2));
    let (a_fwd, b_fwd) = (first_row(&s1), first_row(&s2));
    if !a_fwd {
        a.reverse();
    }
    if !b_fwd {
        b.reverse();
    }
    // The ends: the vertices between the runs, with the runs' end vertices.
    let between = |from: usize, to: usize| -> Vec<[f64; 2]> {
        let mut v = vec![ring[from]];
        let mut k = (from + 1) % n;
        while k != to {
            v.push(ring[k]);
            k = (k + 1) % n;
        }
        v.push(ring[to]);
        v
    };
    let (s1_end, s2_end) = (s1[s1.len() - 1], s2[s2.len() - 1]);
    let (e12, mut e21) = (between(s1_end, s2[0]), between(s2_end, s1[0]));
    // Each end from side 1 to side 2: with side 1 running away from the first row, the end
    // after it is the far one.
    e21.reverse();
    Some(if a_fwd {
        (a, b, e21, e12)
    } else {
        (a, b, e12, e21)
    })
}

/// The closed plate of panel `info` with cut outline `part.outline` (mm, DXF frame), or
/// `None` when its outline or grid is degenerate.
pub fn glass_mesh(info: &PanelInfo, part: &Part, mut m: MeshPart) -> Option<MeshPart> {
    let (f, x, cols) = (&info.grid_flat_mm, &info.grid_m, info.grid_cols);
    if cols < 2 || f.len() != x.len() || f.len() % cols != 0 || f.len() < 2 * cols {
        return None;
    }
    let rows = f.len() / cols;
    let at = |k: usize, j: usize| k * cols + j;
    let mut tris = Vec::with_capacity(2 * rows * cols);
    for k in 0..rows - 1 {
        for j in 0..cols - 1 {
            tris.push([at(k, j), at(k + 1, j), at(k + 1, j + 1)]);
            tris.push([at(k, j), at(k + 1, j + 1), at(k, j + 1)]);
        }
    }
    // Smooth normals at the grid points, as the flat +z maps onto the bent panel.
    let mut gn = vec![Vec3::zeros(); x.len()];
    for t in &tris {
        let s = cross2(f[t[0]], f[t[1]], f[t[2]]).signum();
        let w = (x[t[1]] - x[t[0]]).cross(&(x[t[2]] - x[t[0]])) * s;
        for &v in t {
            gn[v] += w;
        }
    }
    let grid = Grid {
        flat: f,
        bent: x,
        normals: gn
            .iter()
            .map(|v| v.try_normalize(1e-15))
            .collect::<Option<_>>()?,
        tris,
    };
    let mut ring: Vec<[f64; 2]> = part.outline.iter().map(|v| [v.x_mm, v.y_mm]).collect();
    if crate::panels::twice_signed_area(&ring) < 0.0 {
        ring.reverse();
    }
    let (s1, s2, near, far) = chains(&ring, &grid, cols)?;
    // Stations: the sides' ends and, between, where each inner grid row crosses them.
    let row = |k: usize| -> Vec<[f64; 2]> { (0..cols).map(|j| f[k * cols + j]).collect() };
    let stations_on = |side: &[[f64; 2]]| -> Option<Vec<[f64; 2]>> {
        let mut out = vec![side[0]];
        for k in 1..rows - 1 {
            out.push(meet(side, &row(k))?);
        }
        out.push(side[side.len() - 1]);
        Some(out)
    };
    let (s1, s2) = (stations_on(&s1)?, stations_on(&s2)?);
    let h = 0.5 * part.thickness_mm * 1e-3;
    let mapped = |p: [f64; 2]| grid.map(p);
    let side1: Vec<(Vec3, Vec3)> = s1.iter().map(|&p| mapped(p)).collect::<Option<_>>()?;
    let side2: Vec<(Vec3, Vec3)> = s2.iter().map(|&p| mapped(p)).collect::<Option<_>>()?;
    let stations = side1.len();
    // Vertices: for each face side (+1 top, −1 bottom) the stations' points across.
    let push = |m: &mut MeshPart, q: Vec3, n: Vec3| -> u32 {
        m.positions.push([q.x, q.y, q.z]);
        m.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        (m.positions.len() - 1) as u32
    };
    // A point across station r and its normal: mapped through the grid from the flat line
    // between the station's two side points (the bent panel is not ruled along the
    // stations), so the faces are offset point by point along the panel's own normals.
    let across_pts: Vec<Vec<(Vec3, Vec3)>> = (0..stations)
        .map(|r| {
            (0..=ACROSS)
                .map(|c| match c {
                    // The sides' own points exactly, so the faces meet the edge bands bit
                    // for bit.
                    0 => Some(side1[r]),
                    c if c == ACROSS => Some(side2[r]),
                    _ => {
                        let (a, b, w) = (s1[r], s2[r], c as f64 / ACROSS as f64);
                        mapped([a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w])
                    }
                })
                .collect::<Option<Vec<_>>>()
        })
        .collect::<Option<_>>()?;
    let across = |r: usize, c: usize| -> (Vec3, Vec3) { across_pts[r][c] };
    let point = |r: usize, c: usize, s: f64| -> (Vec3, Vec3) {
        let (p, n) = across(r, c);
        (p + n * (h * s), n * s)
    };
    let mut face_ids = [Vec::new(), Vec::new()];
    for (fi, s) in [1.0, -1.0].into_iter().enumerate() {
        for r in 0..stations {
            for c in 0..=ACROSS {
                let (q, n) = point(r, c, s);
                face_ids[fi].push(push(&mut m, q, n));
            }
        }
    }
    let id = |fi: usize, r: usize, c: usize| face_ids[fi][r * (ACROSS + 1) + c];
    for fi in 0..2 {
        for r in 0..stations - 1 {
            for c in 0..ACROSS {
                push_quad(
                    &mut m,
                    [
                        id(fi, r, c),
                        id(fi, r + 1, c),
                        id(fi, r + 1, c + 1),
                        id(fi, r, c + 1),
                    ],
                );
            }
        }
        for c in 0..ACROSS {
            let left: Vec<u32> = (0..stations).map(|r| id(fi, r, c)).collect();
            let right: Vec<u32> = (0..stations).map(|r| id(fi, r, c + 1)).collect();
            m.faces.push(Face::Band { left, right });
        }
    }
    // The caps at the ends where the outline's end is not the first or last station's line
    // (clipped corners): between the station line (with its points across) and the end's
    // points, triangulated in the flat.
    for (end, r, flat_r) in [
        (&near, 0usize, (s1[0], s2[0])),
        (&far, stations - 1, (s1[stations - 1], s2[stations - 1])),
    ] {
        if end.len() <= 2 {
            continue;
        }
        let interior: Vec<[f64; 2]> = end[1..end.len() - 1].to_vec();
        let bent: Vec<(Vec3, Vec3)> = interior.iter().map(|&p| mapped(p)).collect::<Option<_>>()?;
        // The cap in the flat: the station line from side 1 to side 2, then the end back;
        // triangulated once for both faces.
        let (a, b) = flat_r;
        let mut cap: Vec<[f64; 2]> = (0..=ACROSS)
            .map(|c| {
                let w = c as f64 / ACROSS as f64;
                [a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w]
            })
            .collect();
        cap.extend(interior.iter().rev());
        let reversed = crate::panels::twice_signed_area(&cap) < 0.0;
        if reversed {
            cap.reverse();
        }
        let tris = ears(&cap);
        for (fi, s) in [1.0, -1.0].into_iter().enumerate() {
            let mut ids: Vec<u32> = (0..=ACROSS).map(|c| id(fi, r, c)).collect();
            for &(p, n) in bent.iter().rev() {
                ids.push(push(&mut m, p + n * (h * s), n * s));
            }
            if reversed {
                ids.reverse();
            }
            for e in &tris {
                let tri = e.map(|k| ids[k]);
                m.indices.extend_from_slice(&tri);
                m.faces.push(Face::Polygon {
                    outer: tri.to_vec(),
                    holes: Vec::new(),
                });
            }
        }
    }
    // The edge faces: bands between the bottom and the top along the outline's four chains,
    // facing out (a counter-clockwise edge has the outside on its right: edge × normal).
    let centre = side1
        .iter()
        .chain(&side2)
        .fold(Vec3::zeros(), |a, p| a + p.0)
        / (2 * stations) as f64;
    // A long side is one ruled face (its edges are the faces' side chains); an end is a
    // face per segment, since the faces and caps meet it segment by segment (STEP shares an
    // edge only between faces that bound it with the same chain of points).
    let chain3 = |pts: Vec<(Vec3, Vec3)>, m: &mut MeshPart, per_segment: bool| {
        let out_of = |k: usize| -> Vec3 {
            let (a, b) = if k + 1 < pts.len() {
                (pts[k], pts[k + 1])
            } else {
                (pts[k - 1], pts[k])
            };
            let o = (b.0 - a.0).cross(&(a.1 + b.1)).normalize();
            // The chains run either way round: face away from the panel's middle.
            if o.dot(&(a.0 - centre)) < 0.0 { -o } else { o }
        };
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for (k, &(p, n)) in pts.iter().enumerate() {
            let o = out_of(k);
            lo.push(push(m, p - n * h, o));
            hi.push(push(m, p + n * h, o));
        }
        for k in 0..pts.len() - 1 {
            push_quad(m, [lo[k], lo[k + 1], hi[k + 1], hi[k]]);
            if per_segment {
                m.faces.push(Face::Band {
                    left: vec![lo[k], lo[k + 1]],
                    right: vec![hi[k], hi[k + 1]],
                });
            }
        }
        if !per_segment {
            m.faces.push(Face::Band {
                left: lo,
                right: hi,
            });
        }
    };
    chain3(side1.clone(), &mut m, false);
    chain3(side2.clone(), &mut m, false);
    for (end, r) in [(&near, 0), (&far, stations - 1)] {
        let pts: Vec<(Vec3, Vec3)> = if end.len() <= 2 {
            // Straight across: through the station's own points, as the faces are.
            (0..=ACROSS).map(|c| across(r, c)).collect()
        } else {
            // The end's first and last points are the stations' side points.
            let mut pts: Vec<(Vec3, Vec3)> =
                end.iter().map(|&p| mapped(p)).collect::<Option<_>>()?;
            let k = pts.len() - 1;
            pts[0] = side1[r];
            pts[k] = side2[r];
            pts
        };
        chain3(pts, &mut m, true);
    }
    orient_outward(&mut m);
    m.finish = Finish::Glass;
    Some(m)
}
