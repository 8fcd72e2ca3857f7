//! The web model: vertices on a regular (i, j) grid, a presence mask, an optional closure in one
//! grid direction, and the role (asymptotic or geodesic) of each of the four polyline families.
//!
//! Positions are in metres. A vertex `(i, j)` is addressed by row `i` and column `j`; the four
//! families are the u-lines (i varies), v-lines (j varies), diagonals (i + j constant) and
//! anti-diagonals (i − j constant).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub use crate::crop::{Crop, CropPlane};
use crate::error::WebError;
pub use crate::families::{Families, Family, Role, WebType};
pub use crate::tags::{Refinement, VertexTag};

/// A point or vector in metres.
pub type Vec3 = Vector3<f64>;

/// Which grid direction, if any, closes on itself (cylinder topology).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Closure {
    /// An open grid patch.
    #[default]
    None,
    /// Row index `i` wraps: row `rows` is row 0.
    I,
    /// Column index `j` wraps: column `cols` is column 0.
    J,
}

/// A quad-grid web.
#[derive(Debug, Clone, PartialEq)]
pub struct Web {
    rows: usize,
    cols: usize,
    closure: Closure,
    positions: Vec<Option<Vec3>>,
    families: Families,
    crop: Crop,
    /// Set on a refined web: which refined vertices carry which constraints.
    refinement: Option<Refinement>,
    /// Per grid cell, what a refined vertex was made from (empty when not refined).
    tags: Vec<Option<VertexTag>>,
}

impl Web {
    /// Builds a web from `(i, j, position)` triples on a `rows × cols` grid and validates it:
    /// indices in range and unique, finite coordinates, every vertex on at least one present
    /// quad, all quads connected through shared edges.
    pub fn try_new(
        rows: usize,
        cols: usize,
        closure: Closure,
        vertices: impl IntoIterator<Item = (usize, usize, Vec3)>,
    ) -> Result<Self, WebError> {
        if rows < 2 || cols < 2 {
            return Err(WebError::Grid(format!(
                "grid is {rows} x {cols}; a web needs at least 2 x 2 vertices"
            )));
        }
        let Some(n) = rows.checked_mul(cols).filter(|&n| n <= MAX_GRID_CELLS) else {
            return Err(WebError::Grid(format!(
                "grid {rows} x {cols} is larger than the supported {MAX_GRID_CELLS} cells"
            )));
        };
        let mut positions = vec![None; n];
        for (i, j, p) in vertices {
            if i >= rows || j >= cols {
                return Err(WebError::Grid(format!(
                    "vertex ({i}, {j}) lies outside the {rows} x {cols} grid"
                )));
            }
            check_position(&p, || format!("vertex {}", node_id(i, j)))?;
            let slot = &mut positions[i * cols + j];
            if slot.is_some() {
                return Err(WebError::Grid(format!(
                    "vertex {} is given twice",
                    node_id(i, j)
                )));
            }
            *slot = Some(p);
        }
        let web = Web {
            rows,
            cols,
            closure,
            positions,
            families: Families::none(),
            crop: Crop::default(),
            refinement: None,
            tags: Vec::new(),
        };
        web.validate_connectivity()?;
        web.validate_edges()?;
        Ok(web)
    }

    /// Returns the same web with the given family roles.
    pub fn with_families(mut self, families: Families) -> Self {
        self.families = families;
        self
    }

    /// Returns the same web with the given crop description.
    pub fn with_crop(mut self, crop: Crop) -> Self {
        self.crop = crop;
        self
    }

    /// The same web with new positions for its present vertices, given in row-major order
    /// (the order of [`Web::vertices`]).
    pub fn with_vertex_positions(&self, positions: &[Vec3]) -> Result<Web, WebError> {
        if positions.len() != self.vertex_count() {
            return Err(WebError::Grid(format!(
                "{} positions given for {} vertices",
                positions.len(),
                self.vertex_count()
            )));
        }
        let mut out = self.clone();
        let mut it = positions.iter();
        for (k, slot) in out.positions.iter_mut().enumerate() {
            if slot.is_some() {
                let p = *it.next().unwrap_or(&Vec3::zeros());
                check_position(&p, || {
                    format!("vertex {}", node_id(k / self.cols, k % self.cols))
                })?;
                *slot = Some(p);
            }
        }
        out.validate_edges()?;
        Ok(out)
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub fn closure(&self) -> Closure {
        self.closure
    }

    pub fn families(&self) -> Families {
        self.families
    }

    /// How the web was refined, if it was.
    pub fn refinement(&self) -> Option<Refinement> {
        self.refinement
    }

    /// What refined vertex `(i, j)` was made from (`None` on an unrefined web).
    pub fn tag(&self, i: usize, j: usize) -> Option<VertexTag> {
        if i < self.rows && j < self.cols {
            self.tags.get(i * self.cols + j).copied().flatten()
        } else {
            None
        }
    }

    /// Returns the web marked as refined, with one tag per grid cell (row-major).
    pub fn with_refinement(
        mut self,
        refinement: Refinement,
        tags: Vec<Option<VertexTag>>,
    ) -> Result<Self, WebError> {
        if tags.len() != self.rows * self.cols {
            return Err(WebError::Grid(format!(
                "{} vertex tags for a {} x {} grid",
                tags.len(),
                self.rows,
                self.cols
            )));
        }
        for (k, t) in tags.iter().enumerate() {
            if t.is_some() != self.positions[k].is_some() {
                return Err(WebError::Grid(format!(
                    "vertex {} has a tag but no position, or a position but no tag",
                    node_id(k / self.cols, k % self.cols)
                )));
            }
        }
        self.refinement = Some(refinement);
        self.tags = tags;
        Ok(self)
    }

    /// Whether the planar-star constraint applies at `(i, j)`: everywhere on an unrefined web;
    /// on a refined web not at face centres, which lie on no original lamella.
    pub fn star_required(&self, i: usize, j: usize) -> bool {
        !matches!(self.tag(i, j), Some(VertexTag::Face { .. }))
    }

    /// Whether the G family's constraint applies at `(i, j)`: everywhere on an unrefined web;
    /// on a refined web only along the geodesic lamellas (through A-edge midpoints when the
    /// geodesics are shifted, through the nodes otherwise).
    pub fn geodesic_required(&self, i: usize, j: usize) -> bool {
        match (self.refinement, self.tag(i, j)) {
            (None, _) => true,
            (Some(r), Some(t)) => match t {
                VertexTag::MidU { .. } | VertexTag::MidV { .. } => r.shifted_geodesics,
                VertexTag::Node { .. } => !r.shifted_geodesics,
                VertexTag::Face { .. } => false,
            },
            (Some(_), None) => false,
        }
    }

    pub fn crop(&self) -> &Crop {
        &self.crop
    }

    /// The web type of the assigned families, if they form one.
    pub fn web_type(&self) -> Option<WebType> {
        self.families.web_type()
    }

    /// Number of present vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.iter().filter(|p| p.is_some()).count()
    }

    /// Position of vertex `(i, j)` in metres, if present.
    pub fn position(&self, i: usize, j: usize) -> Option<Vec3> {
        if i < self.rows && j < self.cols {
            self.positions[i * self.cols + j]
        } else {
            None
        }
    }

    /// Present vertices in row-major order.
    pub fn vertices(&self) -> impl Iterator<Item = (usize, usize, Vec3)> + '_ {
        self.positions
            .iter()
            .enumerate()
            .filter_map(|(k, p)| p.map(|p| (k / self.cols, k % self.cols, p)))
    }

    /// Grid index reached from `(i, j)` by `(di, dj)`, wrapping along a closed direction.
    pub fn offset(&self, i: usize, j: usize, di: i64, dj: i64) -> Option<(usize, usize)> {
        let wrap = |x: usize, d: i64, n: usize, closed: bool| -> Option<usize> {
            let y = x as i64 + d;
            let n = n as i64;
            if closed {
                Some(y.rem_euclid(n) as usize)
            } else if (0..n).contains(&y) {
                Some(y as usize)
            } else {
                None
            }
        };
        let ni = wrap(i, di, self.rows, self.closure == Closure::I)?;
        let nj = wrap(j, dj, self.cols, self.closure == Closure::J)?;
        Some((ni, nj))
    }

    /// Position of the neighbour of `(i, j)` along `family`, `dir` = +1 or −1.
    pub fn neighbour(&self, i: usize, j: usize, family: Family, dir: i64) -> Option<Vec3> {
        let (di, dj) = family.step();
        let (ni, nj) = self.offset(i, j, di * dir, dj * dir)?;
        self.position(ni, nj)
    }

    /// Grid indices of the corners of the quad whose lower-left corner is `(i, j)`, counter-
    /// clockwise in (i, j) and wrapping along a closed direction, if all four are present.
    pub fn quad_corners(&self, i: usize, j: usize) -> Option<[(usize, usize); 4]> {
        let mut out = [(0, 0); 4];
        for (k, (di, dj)) in [(0, 0), (1, 0), (1, 1), (0, 1)].into_iter().enumerate() {
            let (a, b) = self.offset(i, j, di, dj)?;
            self.position(a, b)?;
            out[k] = (a, b);
        }
        Some(out)
    }

    /// The four corners of the quad whose lower-left corner is `(i, j)`, if all are present.
    pub fn quad(&self, i: usize, j: usize) -> Option<[Vec3; 4]> {
        let c = self.quad_corners(i, j)?;
        Some(c.map(|(a, b)| self.positions[a * self.cols + b].unwrap_or_else(Vec3::zeros)))
    }

    /// Mean length of the grid edges (u and v directions) in metres.
    pub fn mean_edge_length(&self) -> f64 {
        let mut sum = 0.0;
        let mut count = 0usize;
        for (i, j, p) in self.vertices() {
            for fam in [Family::U, Family::V] {
                if let Some(q) = self.neighbour(i, j, fam, 1) {
                    sum += (q - p).norm();
                    count += 1;
                }
            }
        }
        if count == 0 { 0.0 } else { sum / count as f64 }
    }

    /// Polylines of a family: runs of consecutive present vertices, as grid indices, ordered by
    /// their first vertex. A closed ring is returned once, starting at its lowest index.
    pub fn polylines(&self, family: Family) -> Vec<Vec<(usize, usize)>> {
        let (di, dj) = family.step();
        let mut out = Vec::new();
        let mut seen = vec![false; self.positions.len()];
        for (i, j, _) in self.vertices() {
            if seen[i * self.cols + j] {
                continue;
            }
            // Walk back to the start of the run (or once around a ring).
            // Walk back to the start of the run; a ring starts at (i, j), its lowest index, since
            // vertices are visited in row-major order.
            let (mut si, mut sj) = (i, j);
            while let Some((pi, pj)) = self.offset(si, sj, -di, -dj) {
                if self.position(pi, pj).is_none() {
                    break;
                }
                if (pi, pj) == (i, j) {
                    (si, sj) = (i, j);
                    break;
                }
                (si, sj) = (pi, pj);
            }
            let mut line = vec![(si, sj)];
            seen[si * self.cols + sj] = true;
            let (mut ci, mut cj) = (si, sj);
            while let Some((ni, nj)) = self.offset(ci, cj, di, dj) {
                if self.position(ni, nj).is_none() || seen[ni * self.cols + nj] {
                    break;
                }
                seen[ni * self.cols + nj] = true;
                line.push((ni, nj));
                (ci, cj) = (ni, nj);
            }
            out.push(line);
        }
        out
    }

    /// Grid edges must have length: coincident neighbours make every angle and normal
    /// undefined.
    fn validate_edges(&self) -> Result<(), WebError> {
        for (i, j, p) in self.vertices() {
            for fam in [Family::U, Family::V] {
                let (di, dj) = fam.step();
                let Some((ni, nj)) = self.offset(i, j, di, dj) else {
                    continue;
                };
                if let Some(q) = self.position(ni, nj) {
                    if (q - p).norm() <= MIN_EDGE_M {
                        return Err(WebError::Grid(format!(
                            "vertices {} and {} coincide (edge shorter than {MIN_EDGE_M} m)",
                            node_id(i, j),
                            node_id(ni, nj)
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    fn validate_connectivity(&self) -> Result<(), WebError> {
        let n = self.positions.len();
        let mut on_quad = vec![false; n];
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        let mut quads = 0usize;
        for i in 0..self.rows {
            for j in 0..self.cols {
                let Some(c) = self.quad_corners(i, j) else {
                    continue;
                };
                quads += 1;
                let ids = c.map(|(a, b)| a * self.cols + b);
                for &k in &ids {
                    on_quad[k] = true;
                    let (ra, rb) = (find(&mut parent, ids[0]), find(&mut parent, k));
                    parent[ra] = rb;
                }
            }
        }
        if quads == 0 {
            return Err(WebError::Grid("the web has no complete quad".into()));
        }
        for (i, j, _) in self.vertices() {
            if !on_quad[i * self.cols + j] {
                return Err(WebError::Grid(format!(
                    "vertex {} belongs to no quad of the web",
                    node_id(i, j)
                )));
            }
        }
        let mut root = None;
        for (i, j, _) in self.vertices() {
            let r = find(&mut parent, i * self.cols + j);
            match root {
                None => root = Some(r),
                Some(r0) if r0 != r => {
                    return Err(WebError::Grid(format!(
                        "the web falls into disconnected pieces (vertex {} is not connected to \
                         the first vertex through quads)",
                        node_id(i, j)
                    )));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// Largest grid (rows × cols) accepted, about 2000 × 2000: protects against absurd sizes in
/// hand-written files (the presence mask is allocated for the whole grid).
pub const MAX_GRID_CELLS: usize = 4_000_000;

/// Largest distance of a coordinate from the origin (metres), 1000 km: far beyond any
/// building, and small enough that squared lengths (~1e13) and the cross products of the
/// residuals (~1e25) keep their digits. Beyond it residuals overflow to infinity or NaN.
pub const MAX_COORD_M: f64 = 1e6;

/// Most vertices a web read from a file may have (`check`, `import`, `optimize`): `check` of
/// a 500 × 500 grid takes about 7 s on two cores, a 2000 × 2000 grid took minutes and 2.6 GB.
pub const MAX_WEB_VERTICES: usize = 250_000;

/// `Ok` when every coordinate of `p` is finite and within [`MAX_COORD_M`]; `at` names the
/// vertex for the message.
pub fn check_position(p: &Vec3, at: impl FnOnce() -> String) -> Result<(), WebError> {
    if p.iter().any(|x| !x.is_finite()) {
        return Err(WebError::NonFinite(at()));
    }
    if let Some(&value) = p.iter().find(|x| x.abs() > MAX_COORD_M) {
        return Err(WebError::CoordinateRange {
            at: at(),
            value,
            limit: MAX_COORD_M,
        });
    }
    Ok(())
}

/// The vertices of `verts` (on a `rows × cols` grid) that lie on a complete quad of the others:
/// what a crop, a trim or a re-indexing leaves without one carries no lamella crossing, and
/// [`Web::try_new`] refuses it. One pass suffices: a kept vertex's quad keeps its corners.
pub fn keep_on_quads(
    rows: usize,
    cols: usize,
    verts: Vec<(usize, usize, Vec3)>,
) -> Vec<(usize, usize, Vec3)> {
    let mut present = vec![false; rows * cols];
    for &(i, j, _) in &verts {
        present[i * cols + j] = true;
    }
    let has = |i: usize, j: usize| i < rows && j < cols && present[i * cols + j];
    let on_quad = |i: usize, j: usize| {
        [(0usize, 0usize), (1, 0), (0, 1), (1, 1)]
            .into_iter()
            .any(|(di, dj)| {
                let (Some(a), Some(b)) = (i.checked_sub(di), j.checked_sub(dj)) else {
                    return false;
                };
                has(a, b) && has(a + 1, b) && has(a, b + 1) && has(a + 1, b + 1)
            })
    };
    verts
        .into_iter()
        .filter(|&(i, j, _)| on_quad(i, j))
        .collect()
}

/// `Ok` when a web of `count` vertices is within [`MAX_WEB_VERTICES`]; `what` names it.
pub fn check_vertex_count(what: &str, count: usize) -> Result<(), WebError> {
    if count <= MAX_WEB_VERTICES {
        return Ok(());
    }
    Err(WebError::TooLarge {
        what: what.to_string(),
        count,
        limit: MAX_WEB_VERTICES,
        unit: "vertices",
        why: "the limit of the web readers, see README: Size limits".into(),
    })
}

/// Shortest grid edge accepted (metres): a nanometre, far below any printed coordinate.
pub const MIN_EDGE_M: f64 = 1e-9;

/// The node ID used in every file: `N<row>-<col>`, three digits at least.
pub fn node_id(i: usize, j: usize) -> String {
    format!("N{i:03}-{j:03}")
}
