//! The four polyline families of a quad grid, the roles they carry (asymptotic or geodesic),
//! and the web types those roles make.

use serde::{Deserialize, Serialize};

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
