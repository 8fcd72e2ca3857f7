//! Residuals of the discrete web constraints, measured on a web with a family assignment.
//!
//! Every residual is a dimensionless number: lengths are divided by the mean edge length `L`
//! and the binormal constraint `n · m` (an area) by `L²`. What is measured, per web type:
//!
//! * **planar star** — with two A families: `n · (vₖ − v) / L` for the four star edges, where
//!   `n` is the unit normal that minimises `Σ (n · eₖ)²` (the best value constraints (6)–(7)
//!   admit at that vertex);
//! * **equal angles** — with two G families: `g₁·g₂ − g₃·g₄` and `g₂·g₃ − g₄·g₁` on the unit
//!   edge vectors in cyclic order (eq. 9);
//! * **geodesic** — for every G family that does not define the normal: `n · m / L²` with
//!   `m = (v_a − v) × (v_c − v)` (eq. 13);
//! * **asymptotic** — for every A family that does not define the normal:
//!   `n · (v_a − v) / L`, `n · (v_c − v) / L` (eq. 12).
//!
//! The normal comes from the A pair when there is one, else from the G pair (the bisector of
//! eq. 10). A turning angle per family (the angle between consecutive edges of its polylines)
//! catches folded meshes, which can satisfy every constraint while being useless.

use nalgebra::{Matrix3, SymmetricEigen};

use crate::error::WebError;
use crate::web::{Families, Family, Role, Vec3, Web, node_id};

/// Turning angle (degrees) along a polyline above which the web counts as folded: a real
/// gridshell lamella turns a few degrees per edge, a folded mesh close to 180°.
pub const FOLD_TURNING_LIMIT_DEG: f64 = 120.0;

/// Which discrete constraint a residual measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ResidualKind {
    PlanarStar,
    EqualAngles,
    Geodesic,
    Asymptotic,
}

impl ResidualKind {
    pub const ALL: [ResidualKind; 4] = [
        ResidualKind::PlanarStar,
        ResidualKind::Geodesic,
        ResidualKind::Asymptotic,
        ResidualKind::EqualAngles,
    ];

    /// The key used in JSON reports.
    pub fn key(self) -> &'static str {
        match self {
            ResidualKind::PlanarStar => "planar_star",
            ResidualKind::EqualAngles => "equal_angles",
            ResidualKind::Geodesic => "geodesic",
            ResidualKind::Asymptotic => "asymptotic",
        }
    }
}

/// Max and RMS of one set of constraint values, with the vertex of the largest.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stat {
    /// Largest absolute value.
    pub max: f64,
    /// Root mean square.
    pub rms: f64,
    /// Number of scalar constraint values.
    pub count: usize,
    /// Grid index of the vertex with the largest value.
    pub worst: Option<(usize, usize)>,
}

#[derive(Debug, Default, Clone, Copy)]
struct Acc {
    sum_sq: f64,
    count: usize,
    max: f64,
    worst: Option<(usize, usize)>,
}

impl Acc {
    fn push(&mut self, value: f64, at: (usize, usize)) {
        let a = value.abs();
        self.sum_sq += a * a;
        self.count += 1;
        if self.worst.is_none() || a > self.max || a.is_nan() {
            self.max = a;
            self.worst = Some(at);
        }
    }

    fn stat(&self) -> Stat {
        Stat {
            max: self.max,
            rms: if self.count == 0 {
                0.0
            } else {
                (self.sum_sq / self.count as f64).sqrt()
            },
            count: self.count,
            worst: self.worst,
        }
    }
}

/// The residual of one constraint kind on one or two families.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyResidual {
    pub kind: ResidualKind,
    /// The family (geodesic, asymptotic) or pair (planar star, equal angles) measured.
    pub families: Vec<Family>,
    pub stat: Stat,
}

/// The largest turning angle along one family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turning {
    pub family: Family,
    pub max_deg: f64,
    pub worst: Option<(usize, usize)>,
}

/// Every residual that applies to a web type, plus fold detection.
#[derive(Debug, Clone, PartialEq)]
pub struct ResidualReport {
    pub mean_edge_m: f64,
    pub residuals: Vec<FamilyResidual>,
    pub turning: Vec<Turning>,
}

impl ResidualReport {
    /// The combined statistic of one kind over all its families, if the kind applies.
    pub fn kind(&self, kind: ResidualKind) -> Option<Stat> {
        let parts: Vec<&FamilyResidual> =
            self.residuals.iter().filter(|r| r.kind == kind).collect();
        if parts.is_empty() {
            return None;
        }
        let mut acc = Acc::default();
        for p in &parts {
            acc.sum_sq += p.stat.rms * p.stat.rms * p.stat.count as f64;
            acc.count += p.stat.count;
            if acc.worst.is_none() || p.stat.max > acc.max {
                acc.max = p.stat.max;
                acc.worst = p.stat.worst;
            }
        }
        Some(acc.stat())
    }

    /// The largest of all residual maxima (0 when nothing applies).
    pub fn max_residual(&self) -> f64 {
        self.residuals
            .iter()
            .map(|r| r.stat.max)
            .fold(0.0, f64::max)
    }

    /// The largest RMS of any residual: the score used to detect families.
    pub fn max_rms(&self) -> f64 {
        self.residuals
            .iter()
            .map(|r| r.stat.rms)
            .fold(0.0, f64::max)
    }

    /// The largest turning angle along any family, in degrees.
    pub fn max_turning_deg(&self) -> f64 {
        self.turning.iter().map(|t| t.max_deg).fold(0.0, f64::max)
    }

    /// One line per residual, with the worst vertex, for terminals.
    pub fn describe(&self) -> String {
        let mut out = String::new();
        for r in &self.residuals {
            let fams: Vec<&str> = r.families.iter().map(|f| f.name()).collect();
            out.push_str(&format!(
                "  {:<13} {:<9} max {:.3e}  rms {:.3e}  worst {}\n",
                r.kind.key(),
                fams.join("+"),
                r.stat.max,
                r.stat.rms,
                r.stat.worst.map_or("-".into(), |(i, j)| node_id(i, j))
            ));
        }
        for t in &self.turning {
            out.push_str(&format!(
                "  turning angle {:<9} max {:.2} deg  at {}\n",
                t.family.name(),
                t.max_deg,
                t.worst.map_or("-".into(), |(i, j)| node_id(i, j))
            ));
        }
        out
    }
}

/// Edges from `(i, j)` to its two neighbours along each of two families, in the cyclic order
/// F1+, F2+, F1−, F2−.
fn star(web: &Web, i: usize, j: usize, f1: Family, f2: Family) -> Option<[Vec3; 4]> {
    let v = web.position(i, j)?;
    Some([
        web.neighbour(i, j, f1, 1)? - v,
        web.neighbour(i, j, f2, 1)? - v,
        web.neighbour(i, j, f1, -1)? - v,
        web.neighbour(i, j, f2, -1)? - v,
    ])
}

/// Unit normal minimising `Σ (n · eₖ)²` over the star edges, oriented along the grid normal
/// `(e₁ − e₃) × (e₂ − e₄)`.
pub fn star_normal(e: &[Vec3; 4]) -> Vec3 {
    let mut m = Matrix3::zeros();
    for ek in e {
        m += ek * ek.transpose();
    }
    let eig = SymmetricEigen::new(m);
    let mut k = 0;
    for c in 1..3 {
        if eig.eigenvalues[c] < eig.eigenvalues[k] {
            k = c;
        }
    }
    let n: Vec3 = eig.eigenvectors.column(k).into_owned();
    orient(n, &grid_normal(e))
}

/// Normal of a G-net star: the normal `(ĝ₁ − ĝ₃) × (ĝ₂ − ĝ₄)` of its two unit tangents,
/// turned to the side of the grid normal. Where opposite angles are equal (eq. 9) it is the
/// common bisector of both polylines (eq. 10), since each bisector is orthogonal to its own
/// tangent and the half-turn about it swaps the other pair. Unlike the sum of the bisectors it
/// stays defined where both polylines run straight: at an inflection of a developable the
/// bisectors shrink to rounding noise (measured 1e-9) and their sum points anywhere. Where the
/// two tangents are parallel, the sum of the bisectors.
pub fn bisector_normal(e: &[Vec3; 4]) -> Vec3 {
    let g = e.map(|x| x / x.norm());
    let ng = grid_normal(e);
    let nt = orient((g[0] - g[2]).cross(&(g[1] - g[3])), &ng);
    if nt.norm() > 1e-9 {
        return nt.normalize();
    }
    let n = orient(g[0] + g[2], &ng) + orient(g[1] + g[3], &ng);
    if n.norm() > 1e-9 {
        n.normalize()
    } else {
        ng.normalize()
    }
}

fn grid_normal(e: &[Vec3; 4]) -> Vec3 {
    (e[0] - e[2]).cross(&(e[1] - e[3]))
}

fn orient(v: Vec3, reference: &Vec3) -> Vec3 {
    if v.dot(reference) < 0.0 { -v } else { v }
}

/// Equal-angle residuals (eq. 9) of a star in cyclic order.
pub fn equal_angle_values(e: &[Vec3; 4]) -> [f64; 2] {
    let g = e.map(|x| x / x.norm());
    [
        g[0].dot(&g[1]) - g[2].dot(&g[3]),
        g[1].dot(&g[2]) - g[3].dot(&g[0]),
    ]
}

/// Measures every residual that applies to `families` on `web`.
pub fn residuals(web: &Web, families: &Families) -> Result<ResidualReport, WebError> {
    if families.web_type().is_none() {
        return Err(WebError::Families(format!(
            "`{}` is not a known web type (AAG, AGG, AGAG, GGG, A-net, G-net)",
            families.describe()
        )));
    }
    let l = web.mean_edge_length();
    if !l.is_finite() {
        return Err(WebError::NonFiniteResult {
            quantity: "the mean edge length".into(),
            value: l,
            at: None,
        });
    }
    if !(l > 0.0) {
        return Err(WebError::Grid(
            "the web has no edge of positive length".into(),
        ));
    }
    let a = families.with_role(Role::A);
    let g = families.with_role(Role::G);
    // The pair that defines the normal, and the families measured against it.
    let (normal_pair, from_a) = if a.len() >= 2 {
        ((a[0], a[1]), true)
    } else {
        ((g[0], g[1]), false)
    };
    let mut planar = Acc::default();
    let mut equal = Acc::default();
    let others: Vec<(Family, Role)> = families
        .assigned()
        .into_iter()
        .filter(|(f, _)| *f != normal_pair.0 && *f != normal_pair.1)
        .collect();
    let mut other_acc = vec![Acc::default(); others.len()];
    for (i, j, v) in web.vertices() {
        if g.len() >= 2 {
            if let Some(e) = star(web, i, j, g[0], g[1]) {
                for val in equal_angle_values(&e) {
                    equal.push(val, (i, j));
                }
            }
        }
        let Some(e) = star(web, i, j, normal_pair.0, normal_pair.1) else {
            continue;
        };
        if from_a && !web.star_required(i, j) {
            continue;
        }
        let n = if from_a {
            let n = star_normal(&e);
            for ek in &e {
                planar.push(n.dot(ek) / l, (i, j));
            }
            n
        } else {
            bisector_normal(&e)
        };
        for (k, &(fam, role)) in others.iter().enumerate() {
            if role == Role::G && !web.geodesic_required(i, j) {
                continue;
            }
            let (Some(pa), Some(pc)) = (web.neighbour(i, j, fam, 1), web.neighbour(i, j, fam, -1))
            else {
                continue;
            };
            let (ea, ec) = (pa - v, pc - v);
            match role {
                Role::G => other_acc[k].push(n.dot(&ea.cross(&ec)) / (l * l), (i, j)),
                Role::A => {
                    other_acc[k].push(n.dot(&ea) / l, (i, j));
                    other_acc[k].push(n.dot(&ec) / l, (i, j));
                }
            }
        }
    }
    let mut out = Vec::new();
    if a.len() >= 2 {
        out.push(FamilyResidual {
            kind: ResidualKind::PlanarStar,
            families: vec![a[0], a[1]],
            stat: planar.stat(),
        });
    }
    if g.len() >= 2 {
        out.push(FamilyResidual {
            kind: ResidualKind::EqualAngles,
            families: vec![g[0], g[1]],
            stat: equal.stat(),
        });
    }
    for (k, &(fam, role)) in others.iter().enumerate() {
        out.push(FamilyResidual {
            kind: match role {
                Role::G => ResidualKind::Geodesic,
                Role::A => ResidualKind::Asymptotic,
            },
            families: vec![fam],
            stat: other_acc[k].stat(),
        });
    }
    let turning: Vec<Turning> = families
        .assigned()
        .into_iter()
        .map(|(f, _)| turning(web, f))
        .collect();
    let at = |w: Option<(usize, usize)>| w.map(|(i, j)| format!("vertex {}", node_id(i, j)));
    for r in &out {
        for value in [r.stat.max, r.stat.rms] {
            if !value.is_finite() {
                return Err(WebError::NonFiniteResult {
                    quantity: format!("the {} residual", r.kind.key()),
                    value,
                    at: at(r.stat.worst),
                });
            }
        }
    }
    for t in &turning {
        if !t.max_deg.is_finite() {
            return Err(WebError::NonFiniteResult {
                quantity: format!("the turning angle along {}", t.family.name()),
                value: t.max_deg,
                at: at(t.worst),
            });
        }
    }
    Ok(ResidualReport {
        mean_edge_m: l,
        residuals: out,
        turning,
    })
}

/// Largest turning angle (degrees) along the polylines of one family.
pub fn turning(web: &Web, family: Family) -> Turning {
    let mut best = Turning {
        family,
        max_deg: 0.0,
        worst: None,
    };
    for (i, j, v) in web.vertices() {
        let (Some(next), Some(prev)) = (
            web.neighbour(i, j, family, 1),
            web.neighbour(i, j, family, -1),
        ) else {
            continue;
        };
        let (a, b) = (v - prev, next - v);
        let denom = a.norm() * b.norm();
        if denom <= 0.0 {
            continue;
        }
        let ang = (a.dot(&b) / denom).clamp(-1.0, 1.0).acos().to_degrees();
        if best.worst.is_none() || ang > best.max_deg || ang.is_nan() {
            best.max_deg = ang;
            best.worst = Some((i, j));
        }
    }
    best
}
