//! Tags of refined webs: what each refined vertex was made from, and which constraints apply.

use serde::{Deserialize, Serialize};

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
