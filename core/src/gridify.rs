//! Recovery of the regular (i, j) grid from the quad faces of a mesh.
//!
//! Faces are walked breadth-first across shared edges; each face gets integer corner
//! coordinates from its neighbour, so a vertex seen from several faces must get the same
//! coordinates, or coordinates that differ by one period along one axis (cylinder closure).
//! Anything else (a vertex of valence 3 or 5 inside, a twisted closure, a non-manifold edge) is
//! reported with the vertex or face that shows it.

use std::collections::{HashMap, VecDeque};

use crate::error::WebError;
use crate::obj::ObjMesh;
use crate::web::{Closure, Vec3, Web};

/// Relative area below which a face counts as degenerate: |d1 × d2| ≤ this · (mean edge)².
pub const DEGENERATE_FACE_REL_AREA: f64 = 1e-10;

/// A grid recovered from a mesh, with what the recovery had to note.
#[derive(Debug, Clone)]
pub struct GridImport {
    pub web: Web,
    /// Grid index (i, j) of each OBJ vertex, `None` for vertices used by no face.
    pub grid_of_vertex: Vec<Option<(usize, usize)>>,
    /// Things the user should know (dropped unused vertices, quads filled in).
    pub warnings: Vec<String>,
}

type Coord = (i64, i64);
/// A closure: axis (0 = first grid coordinate) and period.
type Period = Option<(usize, i64)>;
/// Grid coordinates of every vertex (`None` = on no face) and the closure found.
type Coords = (Vec<Option<Coord>>, Period);

/// Builds a [`Web`] (without family roles) from a parsed OBJ mesh.
pub fn grid_from_mesh(mesh: &ObjMesh) -> Result<GridImport, WebError> {
    check_faces(mesh)?;
    let edges = edge_faces(mesh)?;
    check_valence(mesh, &edges)?;
    let corner = walk_faces(mesh, &edges)?;
    let (coords, closure) = vertex_coords(mesh, &corner)?;
    let (coords, closure) = canonical_orientation(&coords, closure);
    build(mesh, &coords, closure)
}

fn check_faces(mesh: &ObjMesh) -> Result<(), WebError> {
    let mut edge_sum = 0.0;
    let mut edge_count = 0usize;
    for face in &mesh.faces {
        for k in 0..4 {
            edge_sum += (mesh.positions[face[(k + 1) % 4]] - mesh.positions[face[k]]).norm();
            edge_count += 1;
        }
    }
    let mean = edge_sum / edge_count.max(1) as f64;
    for (f, face) in mesh.faces.iter().enumerate() {
        for a in 0..4 {
            for b in a + 1..4 {
                if face[a] == face[b] {
                    return Err(WebError::ObjTopology(format!(
                        "{} uses {} twice (degenerate face)",
                        mesh.face_name(f),
                        mesh.vertex_name(face[a])
                    )));
                }
            }
        }
        let p = face.map(|v| mesh.positions[v]);
        let area2 = (p[2] - p[0]).cross(&(p[3] - p[1])).norm();
        if !(area2 > DEGENERATE_FACE_REL_AREA * mean * mean) {
            return Err(WebError::ObjTopology(format!(
                "{} has zero area (degenerate face)",
                mesh.face_name(f)
            )));
        }
    }
    Ok(())
}

/// Faces on each undirected edge; an edge on three or more faces is an error.
fn edge_faces(mesh: &ObjMesh) -> Result<HashMap<(usize, usize), Vec<usize>>, WebError> {
    let mut edges: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (f, face) in mesh.faces.iter().enumerate() {
        for k in 0..4 {
            let (a, b) = (face[k], face[(k + 1) % 4]);
            let list = edges.entry((a.min(b), a.max(b))).or_default();
            list.push(f);
            if list.len() > 2 {
                return Err(WebError::ObjTopology(format!(
                    "non-manifold edge between {} and {}: used by the faces at lines {}",
                    mesh.vertex_name(a),
                    mesh.vertex_name(b),
                    list.iter()
                        .map(|&g| mesh.face_lines[g].to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
    }
    Ok(edges)
}

/// Interior vertices (every edge shared by two faces) must have four faces; no vertex more.
fn check_valence(
    mesh: &ObjMesh,
    edges: &HashMap<(usize, usize), Vec<usize>>,
) -> Result<(), WebError> {
    let n = mesh.positions.len();
    let mut faces_at = vec![0usize; n];
    for face in &mesh.faces {
        for &v in face {
            faces_at[v] += 1;
        }
    }
    let mut boundary = vec![false; n];
    for (&(a, b), list) in edges {
        if list.len() == 1 {
            boundary[a] = true;
            boundary[b] = true;
        }
    }
    for v in 0..n {
        let k = faces_at[v];
        if k > 4 || (k > 0 && !boundary[v] && k != 4) {
            return Err(WebError::ObjTopology(format!(
                "irregular valence: {} is surrounded by {k} faces; a grid vertex has 4",
                mesh.vertex_name(v)
            )));
        }
    }
    Ok(())
}

/// Breadth-first walk assigning integer corner coordinates to every face.
fn walk_faces(
    mesh: &ObjMesh,
    edges: &HashMap<(usize, usize), Vec<usize>>,
) -> Result<Vec<[Coord; 4]>, WebError> {
    let nf = mesh.faces.len();
    let mut corner: Vec<Option<[Coord; 4]>> = vec![None; nf];
    corner[0] = Some([(0, 0), (1, 0), (1, 1), (0, 1)]);
    let mut queue = VecDeque::from([0usize]);
    while let Some(f) = queue.pop_front() {
        let face = mesh.faces[f];
        let Some(cf) = corner[f] else { continue };
        for k in 0..4 {
            let (a, b) = (face[k], face[(k + 1) % 4]);
            let Some(list) = edges.get(&(a.min(b), a.max(b))) else {
                continue;
            };
            for &g in list {
                if g == f || corner[g].is_some() {
                    continue;
                }
                let (ca, cb) = (cf[k], cf[(k + 1) % 4]);
                let ad = cf[(k + 3) % 4];
                let s = (ad.0 - ca.0, ad.1 - ca.1);
                let gf = mesh.faces[g];
                let pa = gf.iter().position(|&v| v == a);
                let pb = gf.iter().position(|&v| v == b);
                let (Some(pa), Some(pb)) = (pa, pb) else {
                    continue;
                };
                let mut cg = [(0i64, 0i64); 4];
                cg[pa] = ca;
                cg[pb] = cb;
                // The other two corners of g sit one step across the shared edge.
                let (next_a, next_b) = if (pa + 1) % 4 == pb {
                    ((pa + 3) % 4, (pb + 1) % 4)
                } else {
                    ((pa + 1) % 4, (pb + 3) % 4)
                };
                cg[next_a] = (ca.0 - s.0, ca.1 - s.1);
                cg[next_b] = (cb.0 - s.0, cb.1 - s.1);
                corner[g] = Some(cg);
                queue.push_back(g);
            }
        }
    }
    corner
        .iter()
        .enumerate()
        .map(|(f, c)| {
            c.ok_or_else(|| {
                WebError::ObjTopology(format!(
                    "the mesh falls into disconnected pieces: {} is not connected to the first \
                     face through shared edges (unwelded vertices?)",
                    mesh.face_name(f)
                ))
            })
        })
        .collect()
}

/// One coordinate per vertex; detects a closure period along one axis.
fn vertex_coords(mesh: &ObjMesh, corner: &[[Coord; 4]]) -> Result<Coords, WebError> {
    let n = mesh.positions.len();
    let mut first: Vec<Option<Coord>> = vec![None; n];
    // Closure: axis (0 = first coordinate, 1 = second) and period.
    let mut period: Period = None;
    for (f, face) in mesh.faces.iter().enumerate() {
        for k in 0..4 {
            let v = face[k];
            let c = corner[f][k];
            let Some(c0) = first[v] else {
                first[v] = Some(c);
                continue;
            };
            let d = (c.0 - c0.0, c.1 - c0.1);
            if d == (0, 0) {
                continue;
            }
            let (axis, len) = match d {
                (x, 0) => (0, x.abs()),
                (0, y) => (1, y.abs()),
                _ => {
                    return Err(WebError::ObjTopology(format!(
                        "the grid closes with a twist at {} ({}): only a plain cylinder closure \
                         in one grid direction is supported",
                        mesh.vertex_name(v),
                        mesh.face_name(f)
                    )));
                }
            };
            match period {
                None => period = Some((axis, len)),
                Some((ax, p)) if ax == axis && len % p == 0 => {}
                Some((ax, p)) if ax == axis && p % len == 0 => period = Some((ax, len)),
                Some(_) => {
                    return Err(WebError::ObjTopology(format!(
                        "the grid closes inconsistently at {}: closures in two directions \
                         (torus) or with different periods are not supported",
                        mesh.vertex_name(v)
                    )));
                }
            }
        }
    }
    let coords = match period {
        None => first,
        Some((axis, p)) => first
            .into_iter()
            .map(|c| {
                c.map(|(x, y)| {
                    if axis == 0 {
                        (x.rem_euclid(p), y)
                    } else {
                        (x, y.rem_euclid(p))
                    }
                })
            })
            .collect(),
    };
    Ok((coords, period))
}

/// Picks among the eight grid symmetries the one whose row-major order best follows the file's
/// vertex order (lexicographically smallest sequence of file indices), so a file written row by
/// row keeps its rows and columns.
fn canonical_orientation(coords: &[Option<Coord>], period: Period) -> Coords {
    let first_vertex = coords.iter().position(Option::is_some);
    let mut best: Option<(Vec<usize>, Coords)> = None;
    for t in 0..8u8 {
        let swap = t & 4 != 0;
        let (fx, fy) = (t & 1 != 0, t & 2 != 0);
        let map = |(x, y): Coord| {
            let (x, y) = if swap { (y, x) } else { (x, y) };
            (if fx { -x } else { x }, if fy { -y } else { y })
        };
        let per = period.map(|(ax, p)| (if swap { 1 - ax } else { ax }, p));
        let mut out: Vec<Option<Coord>> = coords.iter().map(|c| c.map(map)).collect();
        // Translate: open axes to start at 0; a closed axis so the first file vertex sits at 0.
        for axis in 0..2 {
            let get = |c: &Coord| if axis == 0 { c.0 } else { c.1 };
            let shift = match per {
                Some((ax, _)) if ax == axis => first_vertex
                    .and_then(|v| out[v].as_ref().map(get))
                    .unwrap_or(0),
                _ => out.iter().flatten().map(get).min().unwrap_or(0),
            };
            for c in out.iter_mut().flatten() {
                let val = get(c) - shift;
                let val = match per {
                    Some((ax, p)) if ax == axis => val.rem_euclid(p),
                    _ => val,
                };
                if axis == 0 {
                    c.0 = val;
                } else {
                    c.1 = val;
                }
            }
        }
        let mut order: Vec<(Coord, usize)> = out
            .iter()
            .enumerate()
            .filter_map(|(v, c)| c.map(|c| (c, v)))
            .collect();
        order.sort_unstable();
        let key: Vec<usize> = order.into_iter().map(|(_, v)| v).collect();
        if best.as_ref().is_none_or(|(k, _)| key < *k) {
            best = Some((key, (out, per)));
        }
    }
    match best {
        Some((_, c)) => c,
        None => (coords.to_vec(), period),
    }
}

fn build(mesh: &ObjMesh, coords: &[Option<Coord>], period: Period) -> Result<GridImport, WebError> {
    let mut rows = 0usize;
    let mut cols = 0usize;
    for &(x, y) in coords.iter().flatten() {
        rows = rows.max(x as usize + 1);
        cols = cols.max(y as usize + 1);
    }
    let closure = match period {
        None => Closure::None,
        Some((0, p)) => {
            rows = p as usize;
            Closure::I
        }
        Some((_, p)) => {
            cols = p as usize;
            Closure::J
        }
    };
    let mut owner: HashMap<Coord, usize> = HashMap::new();
    let mut vertices: Vec<(usize, usize, Vec3)> = Vec::new();
    let mut grid_of_vertex = vec![None; coords.len()];
    let mut unused = 0usize;
    for (v, c) in coords.iter().enumerate() {
        let Some(c) = *c else {
            unused += 1;
            continue;
        };
        if let Some(&other) = owner.get(&c) {
            return Err(WebError::ObjTopology(format!(
                "{} and {} fall on the same grid position ({}, {}): the mesh overlaps itself",
                mesh.vertex_name(other),
                mesh.vertex_name(v),
                c.0,
                c.1
            )));
        }
        owner.insert(c, v);
        grid_of_vertex[v] = Some((c.0 as usize, c.1 as usize));
        vertices.push((c.0 as usize, c.1 as usize, mesh.positions[v]));
    }
    let web = Web::try_new(rows, cols, closure, vertices)?;
    let mut warnings = Vec::new();
    if unused > 0 {
        warnings.push(format!("{unused} vertices used by no face were dropped"));
    }
    let mut grid_quads = 0usize;
    for i in 0..rows {
        for j in 0..cols {
            if web.quad(i, j).is_some() {
                grid_quads += 1;
            }
        }
    }
    if grid_quads > mesh.faces.len() {
        warnings.push(format!(
            "{} grid quads with all four corners present had no face in the file (openings one \
             quad wide); the web keeps their edges",
            grid_quads - mesh.faces.len()
        ));
    }
    Ok(GridImport {
        web,
        grid_of_vertex,
        warnings,
    })
}
