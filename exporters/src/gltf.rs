//! glTF 2.0 binary (GLB) of the assembly: one mesh per part with shared vertices and normals
//! (a part congruent to an earlier one is a node on the earlier mesh, moved by the node's
//! matrix), node names equal to the part IDs, one material per family (A blue, G red, hardware grey,
//! glass transparent), metres with Y up (the root node turns the Z-up model), and the part's
//! schedule fields as `extras`. The hierarchy is project → family → part.
//!
//! Written by hand (the format is small): a JSON chunk and one binary buffer; every
//! bufferView is 4-byte aligned, POSITION accessors carry min/max, colours are linear.

use lamella_fabrication::assembly::{Finish, Group};
use serde_json::{Value, json};

/// The glTF material of a finish (linear RGB).
fn material(finish: Finish) -> Value {
    // Linear RGB.
    let (name, rgba, blend) = match finish {
        Finish::AFamily => ("A lamellas", [0.05, 0.2, 0.8, 1.0], false),
        Finish::GFamily => ("G lamellas", [0.8, 0.05, 0.05, 1.0], false),
        Finish::Hardware => ("hardware", [0.35, 0.35, 0.35, 1.0], false),
        Finish::Glass => ("glass", [0.6, 0.8, 0.9, 0.35], true),
    };
    let mut m = json!({
        "name": name,
        "pbrMetallicRoughness": {
            "baseColorFactor": rgba,
            "metallicFactor": if finish == Finish::Hardware { 0.8 } else { 0.0 },
            "roughnessFactor": 0.6
        },
        "doubleSided": blend
    });
    if blend {
        m["alphaMode"] = json!("BLEND");
    }
    m
}

fn pad4(buf: &mut Vec<u8>, fill: u8) {
    while buf.len() % 4 != 0 {
        buf.push(fill);
    }
}

/// The GLB bytes of `project` with its groups; refused when a part's mesh is not finite or
/// indexes past its vertices.
pub fn glb(project: &str, groups: &[Group]) -> Result<Vec<u8>, crate::ExportError> {
    crate::check_groups(groups)?;
    let mut bin: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut meshes = Vec::new();
    let mut nodes = vec![json!({})]; // the root, filled below
    let mut root_children = Vec::new();
    let mut shared = crate::instances::Library::default();
    let mut view = |bin: &mut Vec<u8>, bytes: &[u8], target: u32| -> usize {
        pad4(bin, 0);
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        views.push(
            json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "target": target}),
        );
        views.len() - 1
    };
    // Only the finishes some part wears: an unused material is an object a viewer lists for
    // nothing (the validator reports it).
    let used: Vec<Finish> = Finish::ALL
        .iter()
        .copied()
        .filter(|f| {
            groups.iter().any(|g| {
                g.parts
                    .iter()
                    .any(|p| p.finish == *f && !p.positions.is_empty() && !p.indices.is_empty())
            })
        })
        .collect();
    for g in groups {
        let gi = nodes.len();
        nodes.push(json!({"name": g.name, "children": []}));
        root_children.push(gi);
        let mut children = Vec::new();
        for p in &g.parts {
            if p.positions.is_empty() || p.indices.is_empty() {
                continue;
            }
            if let Some((mesh, motion)) = shared.find(p) {
                let ni = nodes.len();
                nodes.push(json!({
                    "name": p.name, "mesh": mesh, "matrix": motion.column_major(),
                    "extras": p.extras
                }));
                children.push(ni);
                continue;
            }
            let mut pos = Vec::with_capacity(12 * p.positions.len());
            let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
            for v in &p.positions {
                for k in 0..3 {
                    let x = v[k] as f32;
                    lo[k] = lo[k].min(x);
                    hi[k] = hi[k].max(x);
                    pos.extend_from_slice(&x.to_le_bytes());
                }
            }
            let mut nor = Vec::with_capacity(12 * p.normals.len());
            for v in &p.normals {
                for x in v {
                    nor.extend_from_slice(&x.to_le_bytes());
                }
            }
            let mut idx = Vec::with_capacity(4 * p.indices.len());
            for i in &p.indices {
                idx.extend_from_slice(&i.to_le_bytes());
            }
            let vp = view(&mut bin, &pos, 34962);
            let vn = view(&mut bin, &nor, 34962);
            let vi = view(&mut bin, &idx, 34963);
            let a = accessors.len();
            accessors.push(json!({"bufferView": vp, "componentType": 5126, "count": p.positions.len(), "type": "VEC3", "min": lo, "max": hi}));
            accessors.push(json!({"bufferView": vn, "componentType": 5126, "count": p.normals.len(), "type": "VEC3"}));
            accessors.push(json!({"bufferView": vi, "componentType": 5125, "count": p.indices.len(), "type": "SCALAR"}));
            let fi = used.iter().position(|f| *f == p.finish).unwrap_or(0);
            meshes.push(json!({
                "name": p.name,
                "primitives": [{"attributes": {"POSITION": a, "NORMAL": a + 1}, "indices": a + 2, "material": fi}]
            }));
            shared.add(p, meshes.len() - 1);
            let ni = nodes.len();
            nodes.push(json!({"name": p.name, "mesh": meshes.len() - 1, "extras": p.extras}));
            children.push(ni);
        }
        nodes[gi]["children"] = json!(children);
    }
    // Z up (web) to Y up (glTF): −90° about x.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    nodes[0] = json!({"name": project, "rotation": [-h, 0.0, 0.0, h], "children": root_children});
    let materials: Vec<Value> = used.iter().map(|f| material(*f)).collect();
    // Drop empty groups' children arrays: glTF wants non-empty arrays.
    for n in &mut nodes {
        if n.get("children")
            .and_then(|c| c.as_array())
            .is_some_and(|c| c.is_empty())
        {
            if let Some(o) = n.as_object_mut() {
                o.remove("children");
            }
        }
    }
    pad4(&mut bin, 0);
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": concat!("lamella ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": project, "nodes": [0]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": bin.len()}],
    });
    // glTF wants every array it holds non-empty: an assembly without parts has no materials.
    if used.is_empty() {
        if let Some(o) = doc.as_object_mut() {
            o.remove("materials");
        }
    }
    let mut js = serde_json::to_vec(&doc).unwrap_or_default();
    pad4(&mut js, b' ');
    let total = 12 + 8 + js.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(js.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&js);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}
