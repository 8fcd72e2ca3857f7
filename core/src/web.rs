//! The web model: vertices on a regular (i, j) grid, a presence mask, an optional closure in one
//! grid direction, and the role (asymptotic or geodesic) of each of the four polyline families.
//!
//! Positions are in metres. A vertex `(i, j)` is addressed by row `i` and column `j`; the four
//! families are the u-lines (i varies), v-lines (j varies), diagonals (i + j constant) and
//! anti-diagonals (i − j constant).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::WebError;

/// A point or vector in metres.
pub type Vec3 = Vector3<f64>;

/// One of the four polyline families of a quad grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    /// Lines along which `i` varies (`j` constant).
    U,
    /// Lines along which `j` varies (`i` constant).
    V,
    /// Lines with `i + j` constant.
    Diag,
    /// Lines with `i − j` constant.
    Anti,
}

impl Family {
    /// All families in their canonical order (the order used for every report and file).
    pub const ALL: [Family; 4] = [Family::U, Family::V, Family::Diag, Family::Anti];

    /// Grid step `(di, dj)` from a vertex to its successor on this family's polyline.
    pub fn step(self) -> (i64, i64) {
        match self {
            Family::U => (1, 0),
            Family::V => (0, 1),
            Family::Diag => (1, -1),
            Family::Anti => (1, 1),
        }
    }

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Family::U => "u",
            Family::V => "v",
            Family::Diag => "diag",
            Family::Anti => "anti",
        }
    }

    /// Parses a family name as written by [`Family::name`].
    pub fn parse(s: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == s)
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The geometric property a family of polylines carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Role {
    /// Asymptotic: osculating planes tangent to the surface (standing slats).
    A,
    /// Geodesic: osculating planes contain the surface normal (lying slats).
    G,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::A => "A",
            Role::G => "G",
        }
    }
}

/// The role of each family; `None` for a family that is not part of the web.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Families {
    roles: [Option<Role>; 4],
}

impl Families {
    /// No family assigned.
    pub fn none() -> Self {
        Self::default()
    }

    /// Builds an assignment from `(family, role)` pairs; later pairs win.
    pub fn from_pairs(pairs: &[(Family, Role)]) -> Self {
        let mut f = Self::default();
        for &(fam, role) in pairs {
            f.set(fam, Some(role));
        }
        f
    }

    pub fn get(&self, family: Family) -> Option<Role> {
        self.roles[family.index()]
    }

    pub fn set(&mut self, family: Family, role: Option<Role>) {
        self.roles[family.index()] = role;
    }

    /// Families with the given role, in canonical order.
    pub fn with_role(&self, role: Role) -> Vec<Family> {
        Family::ALL
            .into_iter()
            .filter(|&f| self.get(f) == Some(role))
            .collect()
    }

    /// Families that take part in the web, in canonical order.
    pub fn assigned(&self) -> Vec<(Family, Role)> {
        Family::ALL
            .into_iter()
            .filter_map(|f| self.get(f).map(|r| (f, r)))
            .collect()
    }

    /// The web type these roles make, or `None` for a combination Lamella does not know.
    pub fn web_type(&self) -> Option<WebType> {
        let a = self.with_role(Role::A).len();
        let g = self.with_role(Role::G).len();
        match (a, g) {
            (2, 1) => Some(WebType::Aag),
            (1, 2) => Some(WebType::Agg),
            (2, 2) => Some(WebType::Agag),
            (0, 3) => Some(WebType::Ggg),
            (2, 0) => Some(WebType::ANet),
            (0, 2) => Some(WebType::GNet),
            _ => None,
        }
    }

    /// Compact display, e.g. `u=A v=A anti=G`.
    pub fn describe(&self) -> String {
        self.assigned()
            .iter()
            .map(|(f, r)| format!("{}={}", f.name(), r.name()))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The kinds of webs and nets Lamella recognises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WebType {
    /// Two asymptotic families and one geodesic family.
    Aag,
    /// One asymptotic family and two geodesic families.
    Agg,
    /// The 4-web: an A-net whose two diagonal families are geodesic.
    Agag,
    /// Three geodesic families: recognised, not fabricated.
    Ggg,
    /// A plain A-net (planar vertex stars): recognised, not fabricated.
    ANet,
    /// A plain G-net (equal opposite angles): recognised, not fabricated.
    GNet,
}

impl WebType {
    /// Every known type, richest (most families) first.
    pub const ALL: [WebType; 6] = [
        WebType::Agag,
        WebType::Aag,
        WebType::Agg,
        WebType::Ggg,
        WebType::ANet,
        WebType::GNet,
    ];

    pub fn name(self) -> &'static str {
        match self {
            WebType::Aag => "AAG",
            WebType::Agg => "AGG",
            WebType::Agag => "AGAG",
            WebType::Ggg => "GGG",
            WebType::ANet => "A-net",
            WebType::GNet => "G-net",
        }
    }

    /// Parses `AAG`, `AGG`, `AGAG`, `GGG`, `A-net`, `G-net` (case-insensitive).
    pub fn parse(s: &str) -> Option<WebType> {
        WebType::ALL
            .into_iter()
            .find(|t| t.name().eq_ignore_ascii_case(s))
    }

    /// Number of asymptotic and geodesic families.
    pub fn role_counts(self) -> (usize, usize) {
        match self {
            WebType::Aag => (2, 1),
            WebType::Agg => (1, 2),
            WebType::Agag => (2, 2),
            WebType::Ggg => (0, 3),
            WebType::ANet => (2, 0),
            WebType::GNet => (0, 2),
        }
    }

    /// Whether Lamella turns this type into slats: the strips need both standing (A) and lying
    /// (G) lamellas that meet in a triangulated web.
    pub fn is_fabricable(self) -> bool {
        matches!(self, WebType::Aag | WebType::Agg | WebType::Agag)
    }
}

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

/// A half-space `normal · (p − point) ≤ 0` that keeps the web (metres, unit normal).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CropPlane {
    pub point: [f64; 3],
    pub normal: [f64; 3],
    /// What the plane stands for (`"bottom slab"`, `"side"`): carried to reports.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub label: String,
}

/// How the web was cut from its surface; travels with the web so strips can place end cuts.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Crop {
    /// Half-spaces that keep the web (tested by [`Crop::contains`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub planes: Vec<CropPlane>,
    /// Planes the web ends on that are not a convex cut (the side planes of a 240° range, the
    /// level planes of a generator): recorded for end cuts, never tested as half-spaces. The
    /// normal points out of the web where it meets the plane.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub boundaries: Vec<CropPlane>,
    /// A counter-clockwise polygon in plan (x, y in metres) that keeps the web.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub polygon_xy: Vec<[f64; 2]>,
}

impl Crop {
    pub fn is_empty(&self) -> bool {
        self.planes.is_empty() && self.boundaries.is_empty() && self.polygon_xy.is_empty()
    }

    /// Whether `p` lies inside every half-space and the plan polygon, with slack `tol_m` metres.
    pub fn contains(&self, p: &Vec3, tol_m: f64) -> bool {
        let planes_ok = self.planes.iter().all(|pl| {
            let d = (p.x - pl.point[0]) * pl.normal[0]
                + (p.y - pl.point[1]) * pl.normal[1]
                + (p.z - pl.point[2]) * pl.normal[2];
            d <= tol_m
        });
        planes_ok && (self.polygon_xy.is_empty() || polygon_contains(&self.polygon_xy, p, tol_m))
    }
}

/// Point in a convex or concave counter-clockwise polygon, with slack: inside, or within `tol`
/// of an edge.
fn polygon_contains(poly: &[[f64; 2]], p: &Vec3, tol: f64) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut near_edge = false;
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        if (a[1] > p.y) != (b[1] > p.y) {
            let x = a[0] + (p.y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if x > p.x {
                inside = !inside;
            }
        }
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len2 = ex * ex + ey * ey;
        if len2 > 0.0 {
            let t = (((p.x - a[0]) * ex + (p.y - a[1]) * ey) / len2).clamp(0.0, 1.0);
            let (dx, dy) = (a[0] + t * ex - p.x, a[1] + t * ey - p.y);
            near_edge |= dx * dx + dy * dy <= tol * tol;
        }
    }
    inside || near_edge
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
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return Err(WebError::NonFinite(format!("vertex {}", node_id(i, j))));
            }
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
                if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                    return Err(WebError::NonFinite(format!(
                        "vertex {}",
                        node_id(k / self.cols, k % self.cols)
                    )));
                }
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

    /// The four corners of the quad whose lower-left corner is `(i, j)`, if all are present.
    pub fn quad(&self, i: usize, j: usize) -> Option<[Vec3; 4]> {
        let c = [(0, 0), (1, 0), (1, 1), (0, 1)];
        let mut out = [Vec3::zeros(); 4];
        for (k, (di, dj)) in c.into_iter().enumerate() {
            let (a, b) = self.offset(i, j, di, dj)?;
            out[k] = self.position(a, b)?;
        }
        Some(out)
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
                if self.quad(i, j).is_none() {
                    continue;
                }
                quads += 1;
                let ids: Vec<usize> = [(0, 0), (1, 0), (1, 1), (0, 1)]
                    .into_iter()
                    .filter_map(|(di, dj)| self.offset(i, j, di, dj))
                    .map(|(a, b)| a * self.cols + b)
                    .collect();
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

/// How a web was refined by 2 × 2 subdivision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Refinement {
    /// The geodesic lamellas run through the midpoints of A edges (the bamboo roof) instead of
    /// through the nodes.
    pub shifted_geodesics: bool,
}

/// What a refined vertex was made from; `(i, j)` are indices of the unrefined web.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VertexTag {
    /// Original node `(i, j)`.
    Node { i: usize, j: usize },
    /// Midpoint of the u-edge from `(i, j)` to `(i + 1, j)`.
    MidU { i: usize, j: usize },
    /// Midpoint of the v-edge from `(i, j)` to `(i, j + 1)`.
    MidV { i: usize, j: usize },
    /// Centre of the quad with lower corner `(i, j)`.
    Face { i: usize, j: usize },
}

impl VertexTag {
    /// The name used in web.json.
    pub fn kind(&self) -> &'static str {
        match self {
            VertexTag::Node { .. } => "node",
            VertexTag::MidU { .. } => "mid_u",
            VertexTag::MidV { .. } => "mid_v",
            VertexTag::Face { .. } => "face",
        }
    }

    /// The original node the tag refers to (`N<i>-<j>`).
    pub fn source(&self) -> (usize, usize) {
        match *self {
            VertexTag::Node { i, j }
            | VertexTag::MidU { i, j }
            | VertexTag::MidV { i, j }
            | VertexTag::Face { i, j } => (i, j),
        }
    }

    /// Parses a web.json tag.
    pub fn parse(kind: &str, i: usize, j: usize) -> Option<VertexTag> {
        Some(match kind {
            "node" => VertexTag::Node { i, j },
            "mid_u" => VertexTag::MidU { i, j },
            "mid_v" => VertexTag::MidV { i, j },
            "face" => VertexTag::Face { i, j },
            _ => return None,
        })
    }
}

/// Largest grid (rows × cols) accepted, about 2000 × 2000: protects against absurd sizes in
/// hand-written files (the presence mask is allocated for the whole grid).
pub const MAX_GRID_CELLS: usize = 4_000_000;

/// Shortest grid edge accepted (metres): a nanometre, far below any printed coordinate.
pub const MIN_EDGE_M: f64 = 1e-9;

/// The node ID used in every file: `N<row>-<col>`, three digits at least.
pub fn node_id(i: usize, j: usize) -> String {
    format!("N{i:03}-{j:03}")
}
