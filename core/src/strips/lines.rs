//! The lamella lines of a web: which polylines become strips, which of their vertices are
//! curve nodes (interpolated) and which are in-between points (fitted), the web normal at each,
//! and the features (crossings) they carry.
//!
//! On an unrefined web every polyline of an A or G family is a lamella and every vertex a node.
//! On a refined web (see [`crate::refine`]) the lamellas are the original lines: A lines are the
//! refined lines of even index, with the original nodes as curve nodes and the A-edge midpoints
//! in between (mid-grid features when the geodesics are shifted); G lines are the refined
//! diagonals on which the geodesic constraint holds (through the midpoints when shifted, every
//! vertex a node; through the nodes otherwise, face centres in between).

use crate::crop::CropPlane;
use crate::families::{Family, Role};
use crate::residual::{bisector_normal, star_normal};
use crate::strip_curve::InBetween;
use crate::tags::VertexTag;
use crate::web::{Vec3, Web, node_id};

/// What a point on a lamella is to the slat that carries it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FeatureKind {
    /// An A–A crossing (a node of the web).
    Node,
    /// An A-edge midpoint where a shifted G lamella crosses (mid-grid connection).
    Mid,
    /// A crossing with an A lamella, on a G lamella.
    Crossing,
    /// Where an A lamella continued past the web meets a plan edge: its end, joined to the
    /// edge lamella running along that edge.
    Edge,
}

impl FeatureKind {
    /// The name used in slats.json.
    pub fn name(self) -> &'static str {
        match self {
            FeatureKind::Node => "node",
            FeatureKind::Mid => "mid",
            FeatureKind::Crossing => "crossing",
            FeatureKind::Edge => "edge",
        }
    }
}

/// A point of a lamella line with its web normal.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePoint {
    /// Grid indices in the web the line was taken from (for a point continued past the web,
    /// those of the vertex it was continued from).
    pub vertex: (usize, usize),
    /// Node ID in the original (unrefined) numbering: `N017-042`, midpoints `N017-042-u`.
    pub id: String,
    pub position: Vec3,
    /// Unit web normal, oriented consistently over the web.
    pub normal: Vec3,
    /// The feature this point is on the slat, if any.
    pub feature: Option<FeatureKind>,
    /// Chords of the A polylines through this vertex (other than the line itself): the
    /// asymptotic directions a G strip must keep away from.
    pub asymptotic_dirs: Vec<Vec3>,
}

/// One lamella line of a web.
#[derive(Debug, Clone, PartialEq)]
pub struct LamellaLine {
    pub family: Family,
    pub role: Role,
    /// Position of the line among the lamellas of its family (0-based, in grid order).
    pub index: usize,
    /// Curve nodes, interpolated exactly.
    pub nodes: Vec<LinePoint>,
    /// In-between points: `between[k]` lies between nodes k and k + 1, if present.
    pub between: Vec<Option<LinePoint>>,
    /// Where the slat's face is not square to the nodes' `normal`, the unit normal it is
    /// square to at each node (one per node): an edge band whose curve follows a boundary
    /// plane (the nodes' normals are that curve's principal normals) but which lies on the
    /// web, its face square to the web normals and so to the bolts through it. Empty for
    /// every other line.
    pub face_normals: Vec<Vec3>,
}

impl LamellaLine {
    /// Whether the line is an edge band laid on the web: a face normal at every node.
    pub fn laid(&self) -> bool {
        self.face_normals.len() == self.nodes.len()
    }

    /// The normal the slat's face is square to at node `k`: its face normal on a laid
    /// band, else the node's normal.
    pub fn face_normal(&self, k: usize) -> Vec3 {
        match self.laid() {
            true => self.face_normals[k],
            false => self.nodes[k].normal,
        }
    }

    /// The in-between points in the form the curve fit takes.
    pub fn in_between(&self) -> Vec<InBetween> {
        self.between
            .iter()
            .enumerate()
            .filter_map(|(k, p)| {
                p.as_ref().map(|p| InBetween {
                    span: k,
                    point: p.position,
                })
            })
            .collect()
    }
}

/// The ID of a (refined) vertex in the original numbering.
fn point_id(web: &Web, i: usize, j: usize) -> String {
    match web.tag(i, j) {
        None | Some(VertexTag::Node { .. }) => {
            let (a, b) = web.tag(i, j).map_or((i, j), |t| t.source());
            node_id(a, b)
        }
        Some(VertexTag::MidU { i, j }) => format!("{}-u", node_id(i, j)),
        Some(VertexTag::MidV { i, j }) => format!("{}-v", node_id(i, j)),
        Some(VertexTag::Face { i, j }) => format!("{}-f", node_id(i, j)),
    }
}

/// Web normals at every vertex (row-major, `None` where absent): the planar-star normal of the
/// A pair (or the bisector normal of the G pair), from a partial star at the boundary, oriented
/// so that the web's normals point up on average.
pub fn web_normals(web: &Web) -> Vec<Option<Vec3>> {
    let f = web.families();
    let a = f.with_role(Role::A);
    let g = f.with_role(Role::G);
    let (pair, from_a) = if a.len() >= 2 {
        ((a[0], a[1]), true)
    } else if g.len() >= 2 {
        ((g[0], g[1]), false)
    } else {
        ((Family::U, Family::V), true)
    };
    let (rows, cols) = (web.rows(), web.cols());
    let mut out = vec![None; rows * cols];
    for (i, j, v) in web.vertices() {
        let e = [
            web.neighbour(i, j, pair.0, 1).map(|p| p - v),
            web.neighbour(i, j, pair.1, 1).map(|p| p - v),
            web.neighbour(i, j, pair.0, -1).map(|p| p - v),
            web.neighbour(i, j, pair.1, -1).map(|p| p - v),
        ];
        out[i * cols + j] = if let [Some(a), Some(b), Some(c), Some(d)] = e {
            Some(if from_a {
                star_normal(&[a, b, c, d])
            } else {
                bisector_normal(&[a, b, c, d])
            })
        } else {
            partial_star_normal(&e)
        };
    }
    // Fill vertices without a usable star from a neighbour (corners of the grid).
    for _ in 0..2 {
        for (i, j, _) in web.vertices() {
            if out[i * cols + j].is_some() {
                continue;
            }
            let near = Family::ALL.iter().flat_map(|&fam| [(fam, 1), (fam, -1)]);
            for (fam, dir) in near {
                let (di, dj) = fam.step();
                if let Some((a, b)) = web.offset(i, j, di * dir, dj * dir) {
                    if let Some(n) = out[a * cols + b] {
                        out[i * cols + j] = Some(n);
                        break;
                    }
                }
            }
        }
    }
    let up: f64 = out.iter().flatten().map(|n| n.z).sum();
    if up < 0.0 {
        for n in out.iter_mut().flatten() {
            *n = -*n;
        }
    }
    out
}

/// Normal of a star with missing edges (in cyclic order): the plane through the present
/// edges, oriented along the grid normal built from what is there; `None` below two
/// non-parallel edges.
fn partial_star_normal(e: &[Option<Vec3>; 4]) -> Option<Vec3> {
    let first = e[0].or(e[2].map(|x| -x))?;
    let second = e[1].or(e[3].map(|x| -x))?;
    let reference = first.cross(&second);
    if reference.norm() <= 1e-12 * first.norm() * second.norm() {
        return None;
    }
    let present: Vec<Vec3> = e.iter().flatten().copied().collect();
    let full = [
        present[0],
        present[1 % present.len()],
        present[2 % present.len()],
        present[3 % present.len()],
    ];
    let n = star_normal(&full);
    Some(if n.dot(&reference) < 0.0 { -n } else { n })
}

/// Whether refined line `line` of `family` is one of the original lamellas, and which of its
/// vertices are nodes.
fn refined_role(web: &Web, role: Role, line: &[(usize, usize)]) -> bool {
    match role {
        // Original A lines: every vertex a node or an A-edge midpoint.
        Role::A => line.iter().all(|&(i, j)| {
            matches!(
                web.tag(i, j),
                Some(VertexTag::Node { .. } | VertexTag::MidU { .. } | VertexTag::MidV { .. })
            )
        }),
        Role::G => line.iter().any(|&(i, j)| web.geodesic_required(i, j)),
    }
}

/// Lines of fewer nodes make no lamella: a two-node line is a single edge cut off at a grid
/// corner, too short to carry a joint at both ends and without an osculating plane to speak of.
pub const MIN_LINE_NODES: usize = 3;

/// The lamella lines of every A and G family of `web`, in family order; lines of fewer than
/// [`MIN_LINE_NODES`] nodes are left out.
pub fn lamella_lines(web: &Web) -> Vec<LamellaLine> {
    let normals = web_normals(web);
    let cols = web.cols();
    let refinement = web.refinement();
    let mut out = Vec::new();
    for (family, role) in web.families().assigned() {
        let mut index = 0;
        for line in web.polylines(family) {
            if refinement.is_some() && !refined_role(web, role, &line) {
                continue;
            }
            let mut nodes: Vec<LinePoint> = Vec::new();
            let mut between: Vec<Option<LinePoint>> = Vec::new();
            let mut pending: Option<LinePoint> = None;
            for &(i, j) in &line {
                let (Some(p), Some(n)) = (web.position(i, j), normals[i * cols + j]) else {
                    continue;
                };
                let tag = web.tag(i, j);
                let is_node = match (refinement, role) {
                    (None, _) => true,
                    (Some(_), Role::A) => matches!(tag, Some(VertexTag::Node { .. })),
                    (Some(r), Role::G) => {
                        if r.shifted_geodesics {
                            !matches!(tag, Some(VertexTag::Face { .. }))
                        } else {
                            matches!(tag, Some(VertexTag::Node { .. }))
                        }
                    }
                };
                let feature = match (role, tag) {
                    (Role::A, None | Some(VertexTag::Node { .. })) => Some(FeatureKind::Node),
                    (Role::A, Some(VertexTag::MidU { .. } | VertexTag::MidV { .. })) => refinement
                        .filter(|r| r.shifted_geodesics)
                        .map(|_| FeatureKind::Mid),
                    (Role::G, Some(VertexTag::Face { .. })) => None,
                    (Role::G, _) => Some(FeatureKind::Crossing),
                    _ => None,
                };
                let asymptotic_dirs = if role == Role::G {
                    web.families()
                        .with_role(Role::A)
                        .into_iter()
                        .filter_map(|af| {
                            let a = web.neighbour(i, j, af, 1).unwrap_or(p);
                            let b = web.neighbour(i, j, af, -1).unwrap_or(p);
                            let d = a - b;
                            (d.norm() > 0.0).then_some(d)
                        })
                        .collect()
                } else {
                    Vec::new()
                };
                let point = LinePoint {
                    vertex: (i, j),
                    id: point_id(web, i, j),
                    position: p,
                    normal: n,
                    feature,
                    asymptotic_dirs,
                };
                if is_node {
                    if !nodes.is_empty() {
                        between.push(pending.take());
                    }
                    pending = None;
                    nodes.push(point);
                } else if !nodes.is_empty() {
                    pending = Some(point);
                }
            }
            if nodes.len() < MIN_LINE_NODES {
                continue;
            }
            out.push(LamellaLine {
                family,
                role,
                index,
                nodes,
                between,
                face_normals: Vec::new(),
            });
            index += 1;
        }
    }
    out
}

/// The edge line along a boundary plane: the points of the A lines in `lines` whose feature is
/// one of `kinds` (A–A nodes, A ends on a plan edge) within `tol_m` of `plane` (its normal
/// pointing out of the web), and the featureless `extra` points on it (where the lamella runs
/// on past the last of them), ordered along the boundary, as a G-role line whose point normals are the boundary's own curvature directions in the plane. Its strip is then
/// the rectifying developable of that planar curve: the rulings run along the plane normal
/// (the binormal of a planar curve), so an edge lamella is a straight flat slat bent about
/// its weak axis into a band square to the boundary plane. The node order makes the band's
/// positive side point into the web (against the plane's normal). `None` when
/// fewer than [`MIN_LINE_NODES`] nodes lie on the plane.
pub fn edge_line<'a>(
    lines: impl IntoIterator<Item = &'a LamellaLine>,
    plane: &CropPlane,
    tol_m: f64,
    family: Family,
    index: usize,
    kinds: &[FeatureKind],
    extra: &[LinePoint],
) -> Option<LamellaLine> {
    let (point, n) = (
        Vec3::from(plane.point),
        Vec3::from(plane.normal).normalize(),
    );
    let mut nodes: Vec<LinePoint> = Vec::new();
    for p in lines
        .into_iter()
        .filter(|l| l.role == Role::A)
        .flat_map(|l| &l.nodes)
        .filter(|p| p.feature.is_some_and(|k| kinds.contains(&k)))
    {
        if (p.position - point).dot(&n).abs() <= tol_m && !nodes.iter().any(|q| q.id == p.id) {
            nodes.push(p.clone());
        }
    }
    if nodes.len() < MIN_LINE_NODES {
        return None;
    }
    nodes.extend(extra.iter().cloned());
    // Order along the boundary: from the node farthest from the nodes' centroid (an end of an
    // open arc, even one bent past a half circle), always on to the nearest node not yet taken.
    let centroid = nodes.iter().fold(Vec3::zeros(), |c, p| c + p.position) / nodes.len() as f64;
    let start = (0..nodes.len())
        .max_by(|&a, &b| {
            (nodes[a].position - centroid)
                .norm()
                .total_cmp(&(nodes[b].position - centroid).norm())
                .then(nodes[b].id.cmp(&nodes[a].id))
        })
        .unwrap_or(0);
    let mut rest = nodes;
    let mut ordered = vec![rest.swap_remove(start)];
    while !rest.is_empty() {
        let last = ordered[ordered.len() - 1].position;
        let k = (0..rest.len())
            .min_by(|&a, &b| {
                (rest[a].position - last)
                    .norm()
                    .total_cmp(&(rest[b].position - last).norm())
                    .then(rest[a].id.cmp(&rest[b].id))
            })
            .unwrap_or(0);
        ordered.push(rest.swap_remove(k));
    }
    let mut nodes = ordered;
    let chord = nodes[nodes.len() - 1].position - nodes[0].position;
    // Principal normals of a plane curve: in the plane, square to the tangent (central
    // differences, one-sided at the ends), on the side the polyline bends to.
    let m = nodes.len();
    let bend: Vec<Vec3> = (0..m)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(m - 1));
            let t = nodes[b].position - nodes[a].position;
            let side = n.cross(&t).normalize();
            let i = k.clamp(1, m - 2);
            let turn = nodes[i - 1].position + nodes[i + 1].position - nodes[i].position * 2.0;
            let sign = if turn.dot(&side) < 0.0 { -1.0 } else { 1.0 };
            if side.norm().is_finite() && chord.norm() > 0.0 {
                side * sign
            } else {
                n.cross(&chord).normalize()
            }
        })
        .collect();
    let mut face_normals: Vec<Vec3> = nodes.iter().map(|p| p.normal.normalize()).collect();
    for (p, c) in nodes.iter_mut().zip(&bend) {
        p.normal = *c;
        // A web node stays a node; an A lamella's end is a crossing on the edge lamella.
        if p.feature == Some(FeatureKind::Edge) {
            p.feature = Some(FeatureKind::Crossing);
        }
        p.asymptotic_dirs.clear();
    }
    // A G strip's width runs along normal × tangent: point it into the web.
    let t0 = nodes[1].position - nodes[0].position;
    if nodes[0].normal.cross(&t0).dot(&n) > 0.0 {
        nodes.reverse();
        face_normals.reverse();
    }
    Some(LamellaLine {
        family,
        role: Role::G,
        index,
        between: vec![None; nodes.len() - 1],
        nodes,
        face_normals,
    })
}
