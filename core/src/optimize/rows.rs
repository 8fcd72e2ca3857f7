//! The rows of the least-squares system: each a scalar function of a few variables, with its
//! gradient. Hard constraints (Table 1 of the paper) and soft terms share this form; only their
//! weight differs.
//!
//! Variables are scalars in one vector `x`; a 3-vector (vertex, normal, binormal) occupies
//! three consecutive slots starting at its base index. Positions are scaled by the mean edge
//! length, so every row is of order one.

/// What a row measures. Indices are base indices of 3-vectors unless said otherwise.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Kind {
    /// `n · (x_w − x_v)`: planar vertex star (eq. 6).
    StarEdge { n: u32, v: u32, w: u32 },
    /// `n · n − 1` (eq. 7).
    Unit { n: u32 },
    /// `m_k − ((x_a − x_v) × (x_c − x_v))_k`: the binormal of a geodesic polyline (eq. 13).
    Cross {
        m: u32,
        k: u8,
        v: u32,
        a: u32,
        c: u32,
    },
    /// `n · m`: the osculating plane contains the normal (eq. 13).
    Dot { n: u32, m: u32 },
    /// Equal opposite angles (eq. 9) on unit edge vectors `gₖ = eₖ/|eₖ|`:
    /// `g₁·g₂ − g₃·g₄` (`swap` = the second equation, `g₂·g₃ − g₄·g₁`).
    ///
    /// The paper lags the norms (quadratic rows); here they are differentiated at the current
    /// iterate, because with lagged norms a noisy cylindrical AGG web stalled at 1e-3 (measured),
    /// while exact Gauss–Newton converges.
    EqualAngle { v: u32, p: [u32; 4], swap: bool },
    /// `n̄ · (x_a − x_v)` with `n̄ = g₁ + g₃ ± (g₂ + g₄)`: the tangent osculating plane of an
    /// asymptotic diagonal in a G-net (eqs. 10, 12), norms differentiated as above. The sign
    /// makes the two bisectors add up; it is taken at each evaluation (and held fixed for the
    /// derivative), since noise can turn a bisector of a slightly curved polyline around.
    AsymptoticG { v: u32, p: [u32; 4], a: u32 },
    /// `n · (ĝ_a − ĝ_c)` with `ĝ = (x − x_v)/|x − x_v|` (`plane` false), or `n · (ĝ_a × ĝ_c)`
    /// (`plane` true): a geodesic polyline through `v` against an auxiliary unit normal `n`
    /// (the bisector-normal form of a G-net). The first says `n` makes equal angles with both
    /// edges, the second that `n` lies in their osculating plane; together, `n` bisects them.
    /// The second vanishes on a straight polyline whatever `n` is, as it should: a straight
    /// line is geodesic on every surface through it.
    Bisector {
        n: u32,
        v: u32,
        a: u32,
        c: u32,
        plane: bool,
    },
    /// `x_a − 2 x_b + x_c − rest` in coordinate `k`: fairness of a polyline (`rest` = 0), or
    /// of its displacement from the input when the optimizer stays near it (`rest` = the
    /// input's second difference, so that a web left where it was costs nothing).
    SecondDiff {
        a: u32,
        b: u32,
        c: u32,
        k: u8,
        rest: f64,
    },
    /// `x_s − target`: one scalar variable pulled to a value (handles, fixed points).
    Target { s: u32, target: f64 },
    /// `normal · x_v − offset`: a vertex gliding on a plane (normal of unit length). Also the
    /// tangent plane at the closest point of a reference surface, refreshed every iteration.
    Plane {
        v: u32,
        normal: [f64; 3],
        offset: f64,
    },
    /// `Σ |x_{k+1} − x_k| − target`: total length of a polyline, whose vertices are the row's
    /// variables in triples.
    Length { target: f64 },
    /// `t₁·t₂ − cos α` with `t₁, t₂` the unit central differences of the two A polylines at
    /// `v` (neighbours `p` in the order F1+, F2+, F1−, F2−): the node angle of the A-net.
    NodeAngle { p: [u32; 4], cos_target: f64 },
}

/// A row: what it measures, how it is weighted, and its variables in local order.
#[derive(Debug, Clone)]
pub(crate) struct Row {
    pub kind: Kind,
    pub class: Class,
    /// Weight factor within the class (1 for hard constraints).
    pub weight: f64,
    pub vars: Vec<u32>,
}

/// Weight classes, scheduled by the optimizer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Class {
    /// The web constraints and gliding: always weight 1.
    Hard,
    /// Fairness (ω₁).
    Fair,
    /// Design edits with their own weight (handles, node angles), switched off for polishing.
    Edit,
    /// Proximity to a reference surface (ω₃), switched off for polishing.
    Prox,
}

fn vec3(base: u32) -> [u32; 3] {
    [base, base + 1, base + 2]
}

impl Row {
    pub(crate) fn new(kind: Kind, class: Class, weight: f64) -> Row {
        let mut vars = Vec::with_capacity(18);
        match kind {
            Kind::StarEdge { n, v, w } => {
                vars.extend(vec3(n));
                vars.extend(vec3(w));
                vars.extend(vec3(v));
            }
            Kind::Unit { n } => vars.extend(vec3(n)),
            Kind::Cross { m, k, v, a, c } => {
                vars.push(m + k as u32);
                vars.extend(vec3(a));
                vars.extend(vec3(c));
                vars.extend(vec3(v));
            }
            Kind::Dot { n, m } => {
                vars.extend(vec3(n));
                vars.extend(vec3(m));
            }
            Kind::EqualAngle { v, p, .. } => {
                vars.extend(vec3(v));
                for q in p {
                    vars.extend(vec3(q));
                }
            }
            Kind::AsymptoticG { v, p, a, .. } => {
                vars.extend(vec3(v));
                for q in p {
                    vars.extend(vec3(q));
                }
                vars.extend(vec3(a));
            }
            Kind::Bisector { n, v, a, c, .. } => {
                vars.extend(vec3(n));
                vars.extend(vec3(a));
                vars.extend(vec3(c));
                vars.extend(vec3(v));
            }
            Kind::SecondDiff { a, b, c, k, .. } => {
                vars.extend([a + k as u32, b + k as u32, c + k as u32]);
            }
            Kind::Target { s, .. } => vars.push(s),
            Kind::Plane { v, .. } => vars.extend(vec3(v)),
            // The polyline's vertices are added by `Row::length`.
            Kind::Length { .. } => {}
            Kind::NodeAngle { p, .. } => {
                for q in p {
                    vars.extend(vec3(q));
                }
            }
        }
        Row {
            kind,
            class,
            weight,
            vars,
        }
    }

    /// A total-length row over the polyline with vertex bases `line`.
    pub(crate) fn length(line: &[u32], target: f64, weight: f64) -> Row {
        let mut row = Row::new(Kind::Length { target }, Class::Hard, weight);
        for &b in line {
            row.vars.extend(vec3(b));
        }
        row
    }

    /// Value of the row at `x`, and its gradient in local variable order into `g`.
    pub(crate) fn eval(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let p3 = |b: u32| {
            let b = b as usize;
            [x[b], x[b + 1], x[b + 2]]
        };
        let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        match self.kind {
            Kind::StarEdge { n, v, w } => {
                let (nn, e) = (p3(n), sub(p3(w), p3(v)));
                for k in 0..3 {
                    g[k] = e[k];
                    g[3 + k] = nn[k];
                    g[6 + k] = -nn[k];
                }
                dot(nn, e)
            }
            Kind::Unit { n } => {
                let nn = p3(n);
                for k in 0..3 {
                    g[k] = 2.0 * nn[k];
                }
                dot(nn, nn) - 1.0
            }
            Kind::Cross { m, k, v, a, c } => {
                let (ea, ec) = (sub(p3(a), p3(v)), sub(p3(c), p3(v)));
                let k = k as usize;
                let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                // f_k = ea_i ec_j − ea_j ec_i
                let f = ea[i] * ec[j] - ea[j] * ec[i];
                g[0] = 1.0;
                g[1..10].fill(0.0);
                // ∂f/∂ea, ∂f/∂ec; the row is m_k − f, and x_v enters with −(∂ea + ∂ec).
                g[1 + i] = -ec[j];
                g[1 + j] = ec[i];
                g[4 + j] = -ea[i];
                g[4 + i] = ea[j];
                for q in 0..3 {
                    g[7 + q] = -(g[1 + q] + g[4 + q]);
                }
                x[m as usize + k] - f
            }
            Kind::Dot { n, m } => {
                let (nn, mm) = (p3(n), p3(m));
                g[..3].copy_from_slice(&mm);
                g[3..6].copy_from_slice(&nn);
                dot(nn, mm)
            }
            Kind::EqualAngle { v, p, swap } => {
                let xv = p3(v);
                let e: [[f64; 3]; 4] = p.map(|q| sub(p3(q), xv));
                let l = e.map(|x| dot(x, x).sqrt().max(1e-300));
                let u: [[f64; 3]; 4] = [0, 1, 2, 3].map(|q| e[q].map(|c| c / l[q]));
                // (a, b) − (c, d): pairs of edge indices in the two products.
                let ((a, b), (c, d)) = if swap {
                    ((1, 2), (3, 0))
                } else {
                    ((0, 1), (2, 3))
                };
                g.fill(0.0);
                // ∂(g_q·g_o)/∂e_q = (g_o − (g_q·g_o) g_q)/l_q.
                let add = |q: usize, other: usize, s: f64, g: &mut [f64]| {
                    let cq = dot(u[q], u[other]);
                    for k in 0..3 {
                        g[3 + 3 * q + k] += s * (u[other][k] - cq * u[q][k]) / l[q];
                    }
                };
                add(a, b, 1.0, g);
                add(b, a, 1.0, g);
                add(c, d, -1.0, g);
                add(d, c, -1.0, g);
                for k in 0..3 {
                    g[k] = -(g[3 + k] + g[6 + k] + g[9 + k] + g[12 + k]);
                }
                dot(u[a], u[b]) - dot(u[c], u[d])
            }
            Kind::AsymptoticG { v, p, a } => {
                let xv = p3(v);
                let e: [[f64; 3]; 4] = p.map(|q| sub(p3(q), xv));
                let l = e.map(|x| dot(x, x).sqrt().max(1e-300));
                let u: [[f64; 3]; 4] = [0, 1, 2, 3].map(|q| e[q].map(|c| c / l[q]));
                let b1 = [0, 1, 2].map(|k| u[0][k] + u[2][k]);
                let b2 = [0, 1, 2].map(|k| u[1][k] + u[3][k]);
                let sign = if dot(b1, b2) < 0.0 { -1.0 } else { 1.0 };
                let coef = [1.0, sign, 1.0, sign];
                let mut nb = [0.0; 3];
                for q in 0..4 {
                    for k in 0..3 {
                        nb[k] += coef[q] * u[q][k];
                    }
                }
                let ea = sub(p3(a), xv);
                // The unit normal n̂ = n̄/|n̄|: rows of the same size whether the G polylines
                // are strongly or slightly curved.
                let ln = dot(nb, nb).sqrt().max(1e-300);
                let nh = nb.map(|c| c / ln);
                let val = dot(nh, ea);
                // ∂(n̂·ea)/∂n̄ = (ea − (n̂·ea) n̂)/|n̄|.
                let w = [0, 1, 2].map(|k| (ea[k] - val * nh[k]) / ln);
                g.fill(0.0);
                for q in 0..4 {
                    let cq = dot(u[q], w);
                    for k in 0..3 {
                        g[3 + 3 * q + k] = coef[q] * (w[k] - cq * u[q][k]) / l[q];
                    }
                }
                for k in 0..3 {
                    g[15 + k] = nh[k];
                    // x_v enters every edge and ea with a minus sign.
                    g[k] = -(g[3 + k] + g[6 + k] + g[9 + k] + g[12 + k]) - nh[k];
                }
                val
            }
            Kind::Bisector { n, v, a, c, plane } => {
                let (nn, xv) = (p3(n), p3(v));
                let (ea, ec) = (sub(p3(a), xv), sub(p3(c), xv));
                let (la, lc) = (
                    dot(ea, ea).sqrt().max(1e-300),
                    dot(ec, ec).sqrt().max(1e-300),
                );
                let (ua, uc) = (ea.map(|q| q / la), ec.map(|q| q / lc));
                let cross = |p: [f64; 3], q: [f64; 3]| {
                    [
                        p[1] * q[2] - p[2] * q[1],
                        p[2] * q[0] - p[0] * q[2],
                        p[0] * q[1] - p[1] * q[0],
                    ]
                };
                // The value, its gradient in n, and its gradients in the unit vectors ĝ_a, ĝ_c.
                let (val, gn, wa, wc) = if plane {
                    let m = cross(ua, uc);
                    (dot(nn, m), m, cross(uc, nn), cross(nn, ua))
                } else {
                    let d = sub(ua, uc);
                    (dot(nn, d), d, nn, nn.map(|q| -q))
                };
                // ∂ĝ/∂e = (I − ĝĝᵀ)/|e|.
                let (ca, cc) = (dot(ua, wa), dot(uc, wc));
                for k in 0..3 {
                    g[k] = gn[k];
                    g[3 + k] = (wa[k] - ca * ua[k]) / la;
                    g[6 + k] = (wc[k] - cc * uc[k]) / lc;
                    g[9 + k] = -(g[3 + k] + g[6 + k]);
                }
                val
            }
            Kind::SecondDiff { a, b, c, k, rest } => {
                g[0] = 1.0;
                g[1] = -2.0;
                g[2] = 1.0;
                let k = k as usize;
                x[a as usize + k] - 2.0 * x[b as usize + k] + x[c as usize + k] - rest
            }
            Kind::Target { s, target } => {
                g[0] = 1.0;
                x[s as usize] - target
            }
            Kind::Plane { v, normal, offset } => {
                g[..3].copy_from_slice(&normal);
                dot(normal, p3(v)) - offset
            }
            Kind::Length { target } => {
                g.fill(0.0);
                let n = self.vars.len() / 3;
                let mut total = 0.0;
                for k in 0..n.saturating_sub(1) {
                    let (a, b) = (p3(self.vars[3 * k]), p3(self.vars[3 * k + 3]));
                    let e = sub(b, a);
                    let l = dot(e, e).sqrt().max(1e-300);
                    total += l;
                    for c in 0..3 {
                        g[3 * k + c] -= e[c] / l;
                        g[3 * k + 3 + c] += e[c] / l;
                    }
                }
                total - target
            }
            Kind::NodeAngle { p, cos_target } => {
                let d1 = sub(p3(p[0]), p3(p[2]));
                let d2 = sub(p3(p[1]), p3(p[3]));
                let (l1, l2) = (
                    dot(d1, d1).sqrt().max(1e-300),
                    dot(d2, d2).sqrt().max(1e-300),
                );
                let (t1, t2) = (d1.map(|c| c / l1), d2.map(|c| c / l2));
                let c12 = dot(t1, t2);
                for k in 0..3 {
                    let a = (t2[k] - c12 * t1[k]) / l1;
                    let b = (t1[k] - c12 * t2[k]) / l2;
                    g[k] = a;
                    g[6 + k] = -a;
                    g[3 + k] = b;
                    g[9 + k] = -b;
                }
                c12 - cos_target
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row's analytic gradient against central differences.
    #[test]
    fn gradients_match_finite_differences() {
        let x: Vec<f64> = (0..30)
            .map(|k| ((k * 7919 % 97) as f64 / 97.0) - 0.5 + 0.3 * (k % 3) as f64)
            .collect();
        let rows = [
            Row::new(Kind::StarEdge { n: 0, v: 3, w: 6 }, Class::Hard, 1.0),
            Row::new(Kind::Unit { n: 9 }, Class::Hard, 1.0),
            Row::new(
                Kind::Cross {
                    m: 12,
                    k: 1,
                    v: 15,
                    a: 18,
                    c: 21,
                },
                Class::Hard,
                1.0,
            ),
            Row::new(Kind::Dot { n: 0, m: 12 }, Class::Hard, 1.0),
            Row::new(
                Kind::EqualAngle {
                    v: 0,
                    p: [3, 6, 9, 12],
                    swap: true,
                },
                Class::Hard,
                1.0,
            ),
            Row::new(
                Kind::AsymptoticG {
                    v: 0,
                    p: [3, 6, 9, 12],
                    a: 15,
                },
                Class::Hard,
                1.0,
            ),
            Row::new(
                Kind::Bisector {
                    n: 0,
                    v: 3,
                    a: 6,
                    c: 9,
                    plane: false,
                },
                Class::Hard,
                1.0,
            ),
            Row::new(
                Kind::Bisector {
                    n: 12,
                    v: 3,
                    a: 6,
                    c: 21,
                    plane: true,
                },
                Class::Hard,
                1.0,
            ),
            Row::new(
                Kind::Plane {
                    v: 3,
                    normal: [0.6, 0.0, 0.8],
                    offset: 0.2,
                },
                Class::Hard,
                1.0,
            ),
            Row::length(&[0, 3, 6, 9], 2.0, 1.0),
            Row::new(
                Kind::NodeAngle {
                    p: [3, 6, 9, 12],
                    cos_target: 0.1,
                },
                Class::Edit,
                1.0,
            ),
        ];
        for row in &rows {
            let mut g = vec![0.0; row.vars.len()];
            row.eval(&x, &mut g);
            let mut scratch = vec![0.0; row.vars.len()];
            for (p, &var) in row.vars.iter().enumerate() {
                let h = 1e-6;
                let mut xp = x.clone();
                xp[var as usize] += h;
                let fp = row.eval(&xp, &mut scratch);
                xp[var as usize] -= 2.0 * h;
                let fm = row.eval(&xp, &mut scratch);
                let fd = (fp - fm) / (2.0 * h);
                assert!(
                    (fd - g[p]).abs() < 1e-7,
                    "{:?} var {p}: {fd} vs {}",
                    row.kind,
                    g[p]
                );
            }
        }
    }
}
