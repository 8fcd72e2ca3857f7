//! The optimization problem of a web: variables (vertices and the auxiliaries of Table 1),
//! rows (constraints, fairness, edits), and the fold guard.

use crate::error::WebError;
use crate::residual::star_normal;
use crate::web::{Family, Role, Vec3, Web, node_id};

use super::AggRows;
use super::edits::{Edits, closest_on_polyline, closest_on_triangles};
use super::rows::{Class, Kind, Row};

/// A row whose target moves with the web: curve gliding or surface proximity.
#[derive(Debug, Clone)]
enum Moving {
    /// Rows `row..row + 3` hold the vertex at base `v` to its closest point on curve `curve`.
    Curve { row: usize, v: u32, curve: usize },
    /// Row `row` holds the vertex to the tangent plane of surface `surface`.
    Surface { row: usize, v: u32, surface: usize },
}

/// Variables and rows of one optimization.
#[derive(Debug)]
pub(crate) struct Problem {
    pub x: Vec<f64>,
    pub rows: Vec<Row>,
    /// Scalar variables that are vertex coordinates: `0..vertex_vars`.
    pub vertex_vars: usize,
    /// Mean edge length (metres): positions are `x · scale`.
    scale: f64,
    rows_cols: (usize, usize),
    /// Vertex index of each grid cell.
    vid: Vec<Option<u32>>,
    /// Handle rows: (row index, start, target) in scaled coordinates, per coordinate.
    handle_rows: Vec<(usize, f64, f64)>,
    /// Rows whose targets follow the web, and the geometry they follow (scaled).
    moving: Vec<Moving>,
    curves: Vec<Vec<Vec3>>,
    surfaces: Vec<Vec<[Vec3; 3]>>,
    /// Quads (vertex bases) and their normals before the last step, for the flip test.
    pub(super) quads: Vec<[u32; 4]>,
    /// Polylines of the web's families, as vertex bases, for the turning-angle test.
    pub(super) lines: Vec<Vec<u32>>,
    /// Edges of those polylines with their length at the input (scaled), for the collapse test.
    pub(super) edges: Vec<(u32, u32, f64)>,
}

impl Problem {
    /// Weight of each variable in the distances the damping and the pull measure: for a vertex
    /// coordinate `1/s²` with `s` the mean length of its edges at the input (relative to the
    /// mean edge), 1 for auxiliaries. A move is then measured against the web's own size
    /// there: the narrow end of a steep funnel, with edges 1/23 of the mean, was otherwise
    /// moved in steps of its own size.
    pub(crate) fn metric(&self) -> Vec<f64> {
        let nv = self.vertex_vars / 3;
        let (mut sum, mut count) = (vec![0.0; nv], vec![0usize; nv]);
        for &(a, b, len) in &self.edges {
            for v in [a, b] {
                sum[v as usize / 3] += len;
                count[v as usize / 3] += 1;
            }
        }
        let mut out = vec![1.0; self.x.len()];
        for k in 0..nv {
            if count[k] > 0 && sum[k] > 0.0 {
                let s = sum[k] / count[k] as f64;
                out[3 * k..3 * k + 3].fill(1.0 / (s * s));
            }
        }
        out
    }
}

/// Fraction of its input length below which a step may not shrink a polyline edge. A vanished
/// edge satisfies the planar-star and geodesic rows trivially, so projections slid into such
/// degenerate webs: a steep funnel with 1 % noise (edges at its narrow end 1/23 of the mean)
/// "converged" to 1e-12 with an anti-diagonal edge of 4e-14 m, its meridian turning 117°.
pub(crate) const COLLAPSE_FRACTION: f64 = 0.1;

impl Problem {
    pub(crate) fn build(web: &Web, edits: &Edits, agg_rows: AggRows) -> Result<Problem, WebError> {
        let families = web.families();
        let Some(t) = families.web_type() else {
            return Err(WebError::Families(
                "the web has no family roles to optimize".into(),
            ));
        };
        let a = families.with_role(Role::A);
        let g = families.with_role(Role::G);
        if a.len() < 2 && g.len() < 2 || (a.is_empty() && g.len() == 3) {
            return Err(WebError::Families(format!(
                "{} webs are not optimized (AAG, AGG, AGAG, A-net and G-net are)",
                t.name()
            )));
        }
        let scale = web.mean_edge_length();
        let (rows, cols) = (web.rows(), web.cols());
        let mut vid = vec![None; rows * cols];
        let mut x = Vec::new();
        for (k, (i, j, p)) in web.vertices().enumerate() {
            vid[i * cols + j] = Some((3 * k) as u32);
            x.extend([p.x / scale, p.y / scale, p.z / scale]);
        }
        let vertex_vars = x.len();
        let base = |i: usize, j: usize| vid[i * cols + j];
        let nb = |i: usize, j: usize, f: Family, d: i64| -> Option<u32> {
            let (di, dj) = f.step();
            let (a, b) = web.offset(i, j, di * d, dj * d)?;
            base(a, b)
        };
        let star = |i: usize, j: usize, f1: Family, f2: Family| -> Option<[u32; 4]> {
            Some([
                nb(i, j, f1, 1)?,
                nb(i, j, f2, 1)?,
                nb(i, j, f1, -1)?,
                nb(i, j, f2, -1)?,
            ])
        };
        let pos = |b: u32, x: &[f64]| {
            let b = b as usize;
            Vec3::new(x[b], x[b + 1], x[b + 2])
        };
        let mut out = Vec::new();
        for (i, j, _) in web.vertices() {
            let Some(v) = base(i, j) else { continue };
            let mut normal = None;
            if a.len() >= 2 && web.star_required(i, j) {
                if let Some(s) = star(i, j, a[0], a[1]) {
                    let e = s.map(|q| pos(q, &x) - pos(v, &x));
                    let n0 = star_normal(&e);
                    let n = x.len() as u32;
                    x.extend([n0.x, n0.y, n0.z]);
                    for w in s {
                        out.push(Row::new(Kind::StarEdge { n, v, w }, Class::Hard, 1.0));
                    }
                    out.push(Row::new(Kind::Unit { n }, Class::Hard, 1.0));
                    normal = Some(n);
                }
            }
            if g.len() >= 2 && a.len() < 2 && agg_rows == AggRows::BisectorNormal {
                if let Some(s) = star(i, j, g[0], g[1]) {
                    // The G pair against an auxiliary normal, started at the normal of the
                    // two tangents (defined also where both geodesics run straight).
                    let u = s.map(|q| (pos(q, &x) - pos(v, &x)).normalize());
                    let n0 = (u[0] - u[2]).cross(&(u[1] - u[3]));
                    let n0 = if n0.norm() > 0.0 { n0.normalize() } else { n0 };
                    let n = x.len() as u32;
                    x.extend([n0.x, n0.y, n0.z]);
                    out.push(Row::new(Kind::Unit { n }, Class::Hard, 1.0));
                    for (pa, pc) in [(s[0], s[2]), (s[1], s[3])] {
                        for plane in [false, true] {
                            out.push(Row::new(
                                Kind::Bisector {
                                    n,
                                    v,
                                    a: pa,
                                    c: pc,
                                    plane,
                                },
                                Class::Hard,
                                1.0,
                            ));
                        }
                    }
                    for &fam in &a {
                        for d in [1, -1] {
                            if let Some(w) = nb(i, j, fam, d) {
                                out.push(Row::new(Kind::StarEdge { n, v, w }, Class::Hard, 1.0));
                            }
                        }
                    }
                }
            } else if g.len() >= 2 {
                if let Some(s) = star(i, j, g[0], g[1]) {
                    for swap in [false, true] {
                        out.push(Row::new(
                            Kind::EqualAngle { v, p: s, swap },
                            Class::Hard,
                            1.0,
                        ));
                    }
                    if a.len() < 2 {
                        // AGG: the normal is the bisector sum; A families asymptotic to it.
                        for &fam in &a {
                            for d in [1, -1] {
                                if let Some(p) = nb(i, j, fam, d) {
                                    out.push(Row::new(
                                        Kind::AsymptoticG { v, p: s, a: p },
                                        Class::Hard,
                                        1.0,
                                    ));
                                }
                            }
                        }
                    }
                }
            }
            if let Some(n) = normal.filter(|_| web.geodesic_required(i, j)) {
                // G families against the A-star normal, with a binormal auxiliary each.
                for &fam in &g {
                    let (Some(pa), Some(pc)) = (nb(i, j, fam, 1), nb(i, j, fam, -1)) else {
                        continue;
                    };
                    let m0 = (pos(pa, &x) - pos(v, &x)).cross(&(pos(pc, &x) - pos(v, &x)));
                    let m = x.len() as u32;
                    x.extend([m0.x, m0.y, m0.z]);
                    for k in 0..3u8 {
                        out.push(Row::new(
                            Kind::Cross {
                                m,
                                k,
                                v,
                                a: pa,
                                c: pc,
                            },
                            Class::Hard,
                            1.0,
                        ));
                    }
                    out.push(Row::new(Kind::Dot { n, m }, Class::Hard, 1.0));
                }
            }
        }
        // Fairness: second differences along every polyline of the web's families.
        let mut lines = Vec::new();
        let mut edges = Vec::new();
        for (fam, _) in families.assigned() {
            for line in web.polylines(fam) {
                let ids: Vec<u32> = line.iter().filter_map(|&(i, j)| base(i, j)).collect();
                for w in ids.windows(3) {
                    for k in 0..3u8 {
                        out.push(Row::new(
                            Kind::SecondDiff {
                                a: w[0],
                                b: w[1],
                                c: w[2],
                                k,
                                rest: 0.0,
                            },
                            Class::Fair,
                            1.0,
                        ));
                    }
                }
                for w in ids.windows(2) {
                    let len = (pos(w[1], &x) - pos(w[0], &x)).norm();
                    edges.push((w[0], w[1], len));
                }
                if ids.len() >= 3 {
                    lines.push(ids);
                }
            }
        }
        let mut handle_rows = Vec::new();
        for h in &edits.handles {
            let Some(v) = base_checked(web, &vid, h.node)? else {
                continue;
            };
            if !(h.weight.is_finite() && h.weight > 0.0) {
                return Err(WebError::Optimize(format!(
                    "handle {}: weight {} must be positive",
                    node_id(h.node.0, h.node.1),
                    h.weight
                )));
            }
            let t = h.target_m / scale;
            for k in 0..3 {
                let s = v + k as u32;
                handle_rows.push((out.len(), x[s as usize], t[k]));
                out.push(Row::new(
                    Kind::Target {
                        s,
                        target: x[s as usize],
                    },
                    Class::Edit,
                    h.weight,
                ));
            }
        }
        for pl in &edits.planes {
            let len = pl.normal.norm();
            if !(len > 0.0 && len.is_finite()) {
                return Err(WebError::Optimize(format!(
                    "plane `{}` has no normal",
                    pl.label
                )));
            }
            let nrm = pl.normal / len;
            let offset = nrm.dot(&pl.point_m) / scale;
            for &node in &pl.nodes {
                let Some(v) = base_checked(web, &vid, node)? else {
                    continue;
                };
                out.push(Row::new(
                    Kind::Plane {
                        v,
                        normal: [nrm.x, nrm.y, nrm.z],
                        offset,
                    },
                    Class::Hard,
                    1.0,
                ));
            }
        }
        let mut moving = Vec::new();
        let mut curves = Vec::new();
        for (ci, c) in edits.curves.iter().enumerate() {
            if c.points_m.len() < 2 || !(c.weight.is_finite() && c.weight > 0.0) {
                return Err(WebError::Optimize(format!(
                    "curve {ci}: needs at least two points and a positive weight"
                )));
            }
            curves.push(c.points_m.iter().map(|p| p / scale).collect());
            for &node in &c.nodes {
                let Some(v) = base_checked(web, &vid, node)? else {
                    continue;
                };
                moving.push(Moving::Curve {
                    row: out.len(),
                    v,
                    curve: ci,
                });
                for k in 0..3 {
                    out.push(Row::new(
                        Kind::Target {
                            s: v + k,
                            target: x[(v + k) as usize],
                        },
                        Class::Hard,
                        c.weight,
                    ));
                }
            }
        }
        let mut surfaces = Vec::new();
        for (si, sf) in edits.surfaces.iter().enumerate() {
            if sf.triangles.is_empty() {
                return Err(WebError::Optimize(format!("surface {si} has no triangles")));
            }
            surfaces.push(sf.triangles.iter().map(|t| t.map(|p| p / scale)).collect());
            let nodes: Vec<(usize, usize)> = if sf.nodes.is_empty() {
                web.vertices().map(|(i, j, _)| (i, j)).collect()
            } else {
                sf.nodes.clone()
            };
            for node in nodes {
                let Some(v) = base_checked(web, &vid, node)? else {
                    continue;
                };
                moving.push(Moving::Surface {
                    row: out.len(),
                    v,
                    surface: si,
                });
                out.push(Row::new(
                    Kind::Plane {
                        v,
                        normal: [0.0, 0.0, 1.0],
                        offset: x[v as usize + 2],
                    },
                    Class::Prox,
                    1.0,
                ));
            }
        }
        for kl in &edits.lengths {
            let Some(line) = web
                .polylines(kl.family)
                .into_iter()
                .find(|l| l.contains(&kl.node))
            else {
                return Err(WebError::Optimize(format!(
                    "keep-length: no {} polyline through {}",
                    kl.family.name(),
                    node_id(kl.node.0, kl.node.1)
                )));
            };
            let ids: Vec<u32> = line.iter().filter_map(|&(i, j)| base(i, j)).collect();
            if ids.len() < 2 || !(kl.weight.is_finite() && kl.weight > 0.0) {
                return Err(WebError::Optimize(format!(
                    "keep-length through {}: the polyline is a single vertex or the weight is \
                     not positive",
                    node_id(kl.node.0, kl.node.1)
                )));
            }
            let mut row = Row::length(&ids, 0.0, kl.weight);
            let mut g = vec![0.0; row.vars.len()];
            let now = row.eval(&x, &mut g);
            row.kind = Kind::Length { target: now };
            out.push(row);
        }
        if let Some(na) = edits.node_angle {
            if a.len() < 2 || !(na.weight.is_finite() && na.weight > 0.0) {
                return Err(WebError::Optimize(
                    "a node angle needs two A families and a positive weight".into(),
                ));
            }
            let cos_target = na.degrees.to_radians().cos();
            for (i, j, _) in web.vertices() {
                if let Some(p) = star(i, j, a[0], a[1]) {
                    out.push(Row::new(
                        Kind::NodeAngle { p, cos_target },
                        Class::Edit,
                        na.weight,
                    ));
                }
            }
        }
        let mut quads = Vec::new();
        for i in 0..rows {
            for j in 0..cols {
                if let Some(c) = web.quad_corners(i, j) {
                    // Every corner is present, so each has a vertex base.
                    quads.push(c.map(|(a, b)| base(a, b).unwrap_or(0)));
                }
            }
        }
        Ok(Problem {
            x,
            rows: out,
            vertex_vars,
            scale,
            rows_cols: (rows, cols),
            vid,
            handle_rows,
            moving,
            curves,
            surfaces,
            quads,
            lines,
            edges,
        })
    }

    /// Moves every handle target to `start + ramp · (target − start)`.
    pub(crate) fn set_handle_ramp(&mut self, ramp: f64) {
        for &(r, start, target) in &self.handle_rows {
            if let Kind::Target { s, .. } = self.rows[r].kind {
                self.rows[r].kind = Kind::Target {
                    s,
                    target: start + ramp * (target - start),
                };
            }
        }
    }

    /// Moves the targets of curve and surface rows to the closest points of the current web.
    pub(crate) fn update_targets(&mut self) {
        for m in &self.moving {
            match *m {
                Moving::Curve { row, v, curve } => {
                    let p = self.vec_at(v);
                    let q = closest_on_polyline(&self.curves[curve], &p);
                    for k in 0..3 {
                        self.rows[row + k].kind = Kind::Target {
                            s: v + k as u32,
                            target: q[k],
                        };
                    }
                }
                Moving::Surface { row, v, surface } => {
                    let p = self.vec_at(v);
                    let (q, n) = closest_on_triangles(&self.surfaces[surface], &p);
                    self.rows[row].kind = Kind::Plane {
                        v,
                        normal: [n.x, n.y, n.z],
                        offset: n.dot(&q),
                    };
                }
            }
        }
    }

    /// Makes fairness measure the displacement from the current web instead of its shape: a
    /// web left where it is then costs nothing, so a no-op edit moves nothing.
    pub(crate) fn fair_displacement(&mut self) {
        let x = &self.x;
        for row in self.rows.iter_mut().filter(|r| r.class == Class::Fair) {
            if let Kind::SecondDiff { a, b, c, k, .. } = row.kind {
                let at = |v: u32| x[v as usize + k as usize];
                let rest = at(a) - 2.0 * at(b) + at(c);
                row.kind = Kind::SecondDiff { a, b, c, k, rest };
            }
        }
    }

    fn vec_at(&self, b: u32) -> Vec3 {
        let b = b as usize;
        Vec3::new(self.x[b], self.x[b + 1], self.x[b + 2])
    }

    /// Largest absolute value of the hard rows at the current variables.
    pub(crate) fn constraint_max(&self) -> f64 {
        self.constraint_max_at(&self.x)
    }

    /// Largest absolute value of the hard rows at `x`.
    pub(crate) fn constraint_max_at(&self, x: &[f64]) -> f64 {
        let mut g = vec![0.0; self.rows.iter().map(|r| r.vars.len()).max().unwrap_or(0)];
        self.rows
            .iter()
            .filter(|r| r.class == Class::Hard)
            .map(|r| r.eval(x, &mut g[..r.vars.len()]).abs())
            .fold(0.0, f64::max)
    }

    /// The web at the current variables (metres).
    pub(crate) fn web_from_x(&self, web: &Web) -> Result<Web, WebError> {
        let s = self.scale;
        let moved: Vec<Vec3> = (0..self.vertex_vars / 3)
            .map(|k| {
                Vec3::new(
                    self.x[3 * k] * s,
                    self.x[3 * k + 1] * s,
                    self.x[3 * k + 2] * s,
                )
            })
            .collect();
        web.with_vertex_positions(&moved)
    }

    pub(super) fn name(&self, b: u32) -> String {
        let cols = self.rows_cols.1;
        match self.vid.iter().position(|&v| v == Some(b)) {
            Some(k) => node_id(k / cols, k % cols),
            None => format!("variable {b}"),
        }
    }
}

fn base_checked(
    web: &Web,
    vid: &[Option<u32>],
    node: (usize, usize),
) -> Result<Option<u32>, WebError> {
    let (i, j) = node;
    if i >= web.rows() || j >= web.cols() || vid[i * web.cols() + j].is_none() {
        return Err(WebError::Optimize(format!(
            "edit names vertex {} which the web does not have",
            node_id(i, j)
        )));
    }
    Ok(vid[i * web.cols() + j])
}
