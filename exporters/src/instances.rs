//! Congruent parts written once: a part whose solid is a rigid motion of an earlier part's
//! (the same mesh and faces, every vertex and circle moved by one rotation and translation)
//! is written as the earlier one placed by that motion: in STEP a `MAPPED_ITEM` of its
//! representation, in glTF a node on its mesh with the motion as the node's matrix. Joint
//! plates, packers, sleeves, spacers and bolts repeat at every node; writing each once keeps
//! the files small and lets readers share the geometry.

use std::collections::HashMap;

use lamella_core::Vec3;
use lamella_fabrication::assembly::MeshPart;

/// How far (metres) a moved vertex or circle centre may land from the part's own and still
/// count as the same solid: far below the 1e-6 mm grid the writer puts points on.
const SAME_POINT_M: f64 = 1e-10;

/// A rigid motion `x ↦ rotation · x + translation` (rotation as a matrix, metres).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Motion {
    pub rotation: nalgebra::Matrix3<f64>,
    pub translation_m: Vec3,
}

impl Motion {
    /// The motion as a glTF node matrix: 4 × 4, column-major.
    pub fn column_major(&self) -> [f64; 16] {
        let r = &self.rotation;
        let t = &self.translation_m;
        [
            r[(0, 0)],
            r[(1, 0)],
            r[(2, 0)],
            0.0,
            r[(0, 1)],
            r[(1, 1)],
            r[(2, 1)],
            0.0,
            r[(0, 2)],
            r[(1, 2)],
            r[(2, 2)],
            0.0,
            t.x,
            t.y,
            t.z,
            1.0,
        ]
    }

    fn apply(&self, p: [f64; 3]) -> Vec3 {
        self.rotation * Vec3::from(p) + self.translation_m
    }

    fn turn(&self, d: [f64; 3]) -> Vec3 {
        self.rotation * Vec3::from(d)
    }
}

/// What congruent meshes share, cheap to compare: their finish, sizes and a few vertex
/// distances (to 1e-7 m, so parts that differ only slightly mostly fall in other buckets).
type Key = (u8, usize, usize, usize, usize, [i64; 4]);

fn key(m: &MeshPart) -> Key {
    let n = m.positions.len();
    let at = |i: usize| Vec3::from(m.positions[i.min(n.saturating_sub(1))]);
    let d = |a: usize, b: usize| {
        if n == 0 {
            0
        } else {
            ((at(a) - at(b)).norm() * 1e7).round() as i64
        }
    };
    (
        m.finish as u8,
        n,
        m.circles.len(),
        m.indices.len(),
        m.faces.len(),
        [
            d(0, n / 3),
            d(0, 2 * n / 3),
            d(0, n - 1),
            d(n / 3, 2 * n / 3),
        ],
    )
}

/// Three vertices that span the solid: the first, the farthest from it, and the farthest
/// from the line through both. `None` when the mesh is flat to a line.
fn spanning(m: &MeshPart) -> Option<[usize; 3]> {
    let p = |i: usize| Vec3::from(m.positions[i]);
    let far = (0..m.positions.len()).max_by(|&a, &b| {
        (p(a) - p(0))
            .norm()
            .total_cmp(&(p(b) - p(0)).norm())
            .then(b.cmp(&a))
    })?;
    let axis = (p(far) - p(0)).try_normalize(0.0)?;
    let off = |i: usize| {
        let v = p(i) - p(0);
        (v - axis * v.dot(&axis)).norm()
    };
    let third =
        (0..m.positions.len()).max_by(|&a, &b| off(a).total_cmp(&off(b)).then(b.cmp(&a)))?;
    (off(third) > 1e-6).then_some([0, far, third])
}

/// The orthonormal frame (columns) of three points: along the first pair, then square to it
/// towards the third, then their cross product.
fn frame(a: Vec3, b: Vec3, c: Vec3) -> nalgebra::Matrix3<f64> {
    let e1 = (b - a).normalize();
    let w = c - a;
    let e2 = (w - e1 * w.dot(&e1)).normalize();
    nalgebra::Matrix3::from_columns(&[e1, e2, e1.cross(&e2)])
}

/// The rigid motion taking `proto` onto `part`, if `part` is `proto` moved: the same mesh
/// and faces, every vertex, circle (centre, axis, start direction, radius) and normal moved
/// alike.
fn motion(proto: &MeshPart, span: [usize; 3], part: &MeshPart) -> Option<Motion> {
    if proto.indices != part.indices || proto.faces != part.faces {
        return None;
    }
    let [a, b, c] = span.map(|i| Vec3::from(proto.positions[i]));
    let [qa, qb, qc] = span.map(|i| Vec3::from(part.positions[i]));
    let rotation = frame(qa, qb, qc) * frame(a, b, c).transpose();
    let m = Motion {
        rotation,
        translation_m: qa - rotation * a,
    };
    let near = |v: Vec3, w: [f64; 3]| (v - Vec3::from(w)).norm() <= SAME_POINT_M;
    let points = proto
        .positions
        .iter()
        .zip(&part.positions)
        .all(|(p, q)| near(m.apply(*p), *q));
    let circles = proto.circles.iter().zip(&part.circles).all(|(p, q)| {
        near(m.apply(p.centre), q.centre)
            && (m.turn(p.axis) - Vec3::from(q.axis)).norm() <= 1e-9
            && (m.turn(p.ref_dir) - Vec3::from(q.ref_dir)).norm() <= 1e-9
            && (p.radius_m - q.radius_m).abs() <= SAME_POINT_M
    });
    // Normals only steer which way faces are written: the same side is enough.
    let normals = proto.normals.iter().zip(&part.normals).all(|(p, q)| {
        let p = [f64::from(p[0]), f64::from(p[1]), f64::from(p[2])];
        let q = Vec3::new(f64::from(q[0]), f64::from(q[1]), f64::from(q[2]));
        m.turn(p).dot(&q) > 0.5
    });
    (points && circles && normals).then_some(m)
}

/// The solids written so far, found again by shape.
#[derive(Default)]
pub(crate) struct Library<'a> {
    buckets: HashMap<Key, Vec<usize>>,
    /// Per written solid: its mesh, the mesh's spanning vertices and the representation that
    /// holds the solid.
    protos: Vec<(&'a MeshPart, [usize; 3], usize)>,
}

impl<'a> Library<'a> {
    /// The representation of an earlier solid `part` is a moved copy of, and the motion.
    pub fn find(&self, part: &MeshPart) -> Option<(usize, Motion)> {
        let list = self.buckets.get(&key(part))?;
        list.iter().find_map(|&k| {
            let (proto, span, rep) = self.protos[k];
            motion(proto, span, part).map(|m| (rep, m))
        })
    }

    /// Remembers `part` as written in representation `rep`; a part with no spanning frame
    /// (flat to a line) is not shared.
    pub fn add(&mut self, part: &'a MeshPart, rep: usize) {
        if let Some(span) = spanning(part) {
            self.protos.push((part, span, rep));
            let k = self.protos.len() - 1;
            self.buckets.entry(key(part)).or_default().push(k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lamella_fabrication::assembly::{Finish, solids::cuboid};

    fn drilled_box(c: Vec3, ax: [Vec3; 3]) -> MeshPart {
        let mut m = MeshPart {
            name: "box".into(),
            finish: Finish::Hardware,
            positions: Vec::new(),
            normals: Vec::new(),
            indices: Vec::new(),
            faces: Vec::new(),
            circles: Vec::new(),
            extras: serde_json::Value::Null,
        };
        cuboid(c, ax, [0.03, 0.02, 0.01], 0.005, &mut m);
        m
    }

    fn turned(angle: f64) -> [Vec3; 3] {
        let r = nalgebra::Rotation3::from_axis_angle(
            &nalgebra::Unit::new_normalize(Vec3::new(1.0, 2.0, 3.0)),
            angle,
        );
        [r * Vec3::x(), r * Vec3::y(), r * Vec3::z()]
    }

    #[test]
    fn a_moved_copy_is_found_with_its_motion() {
        let a = drilled_box(Vec3::new(1.0, 2.0, 3.0), turned(0.0));
        let b = drilled_box(Vec3::new(-4.0, 0.5, 7.0), turned(1.1));
        let mut lib = Library::default();
        lib.add(&a, 77);
        let (stored, m) = lib.find(&b).expect("b is a moved a");
        assert_eq!(stored, 77);
        // Checked against the motion built from the boxes' own frames.
        let want = nalgebra::Matrix3::from_columns(&turned(1.1))
            * nalgebra::Matrix3::from_columns(&turned(0.0)).transpose();
        assert!((m.rotation - want).norm() < 1e-12);
        let c = m.apply([1.0, 2.0, 3.0]);
        assert!((c - Vec3::new(-4.0, 0.5, 7.0)).norm() < 1e-12);
    }

    fn bolt(name: &str, c: Vec3, axis: Vec3) -> MeshPart {
        let mut m = drilled_box(Vec3::zeros(), turned(0.0));
        m.positions.clear();
        m.normals.clear();
        m.indices.clear();
        m.faces.clear();
        m.circles.clear();
        m.name = name.into();
        m.extras = serde_json::json!({"kind": "bolt", "designation": "M8 \u{d7} 100 ISO 4014"});
        let a = axis.normalize();
        lamella_fabrication::assembly::solids::revolved(c - a * 0.05, a, &[(0.004, 0.1)], &mut m);
        m
    }

    #[test]
    fn a_copy_is_written_once_and_placed_under_its_own_id() {
        let groups = [lamella_fabrication::assembly::Group {
            name: "hardware".into(),
            parts: vec![
                bolt("B-1", Vec3::new(1.0, 0.0, 0.0), Vec3::z()),
                drilled_box(Vec3::zeros(), turned(0.3)),
                bolt("B-2", Vec3::new(0.0, 2.0, 1.0), Vec3::new(1.0, 1.0, 0.0)),
            ],
        }];
        let text = crate::step::step("p", &groups).expect("a finite model");
        let count = |what: &str| text.matches(what).count();
        // Two solids written (the bolt once, the box), four placements (the group, 3 parts).
        assert_eq!(count("MANIFOLD_SOLID_BREP("), 2);
        assert_eq!(count("NEXT_ASSEMBLY_USAGE_OCCURRENCE("), 4);
        assert_eq!(count("PRODUCT('bolt M8 x 100 ISO 4014'"), 1);
        assert!(text.contains("NEXT_ASSEMBLY_USAGE_OCCURRENCE('B-1:1'"));
        assert!(text.contains("NEXT_ASSEMBLY_USAGE_OCCURRENCE('B-2:3'"));
        assert!(text.is_ascii());
        // The glTF the same way: two meshes, the second bolt a node on the first's mesh,
        // moved by its matrix.
        let glb = crate::gltf::glb("p", &groups).expect("glb");
        let len = u32::from_le_bytes(glb[12..16].try_into().expect("4 bytes")) as usize;
        let doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + len]).expect("json");
        assert_eq!(doc["meshes"].as_array().map(Vec::len), Some(2));
        let b2 = doc["nodes"]
            .as_array()
            .expect("nodes")
            .iter()
            .find(|n| n["name"] == "B-2")
            .expect("B-2");
        assert_eq!(b2["mesh"], 0);
        let m: Vec<f64> = b2["matrix"]
            .as_array()
            .expect("matrix")
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect();
        // Column-major: the translation is B-1's centre moved onto B-2's.
        let moved = Vec3::new(m[12], m[13], m[14])
            + nalgebra::Matrix3::new(m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10])
                * Vec3::new(1.0, 0.0, 0.0);
        assert!((moved - Vec3::new(0.0, 2.0, 1.0)).norm() < 1e-9, "{moved}");
    }

    #[test]
    fn other_sizes_and_mirror_images_are_not_copies() {
        let a = drilled_box(Vec3::zeros(), turned(0.0));
        let mut lib = Library::default();
        lib.add(&a, 1);
        let mut longer = drilled_box(Vec3::zeros(), turned(0.4));
        let last = longer.positions.len() - 1;
        longer.positions[last][0] += 1e-6;
        assert!(lib.find(&longer).is_none());
        // A mirror image: every vertex reflected in the x = 0 plane.
        let mut mirror = a.clone();
        for p in &mut mirror.positions {
            p[0] = -p[0];
        }
        for c in &mut mirror.circles {
            c.centre[0] = -c.centre[0];
            c.axis[0] = -c.axis[0];
            c.ref_dir[0] = -c.ref_dir[0];
        }
        assert!(lib.find(&mirror).is_none());
    }
}
