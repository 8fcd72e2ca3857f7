//! The linear systems of one strip-curve fit.
//!
//! The objective (distance to the in-between points plus fairness) and the interpolation
//! rows are the same for x, y and z and for every pass; only the osculating-plane rows
//! `c″(u_k) · d_k = 0` couple the coordinates, and only their directions `d_k` change from
//! pass to pass. [`Reduced`] uses that: it factors the per-coordinate system once and leaves
//! each pass a dense system in the plane multipliers alone (one per node). [`solve_full`]
//! solves the whole coupled system instead, for curves too short for the reduced one.

// Numeric kernels here index several arrays in step; index loops read better than zips.
#![allow(clippy::needless_range_loop)]

use crate::banded::{BandedLu, solve_banded};
use crate::web::Vec3;

/// Added to the objective's diagonal: keeps a system whose fairness leaves a direction free
/// (a straight run between two nodes) solvable without moving any other solution.
const DIAGONAL_SHIFT: f64 = 1e-12;

/// The parts of a fit that stay fixed across its passes.
pub(super) struct NodeRows<'a> {
    /// Number of control points and the degree.
    pub m: usize,
    pub p: usize,
    /// Upper band of the per-coordinate objective: `q1[i][j − i]` for `i ≤ j ≤ i + p`.
    pub q1: &'a [[f64; 6]],
    /// Linear term of the objective, `3 i + d` for coordinate d of control point i.
    pub rhs: &'a [f64],
    /// Basis rows (first control point, values) of the position and of the second
    /// derivative at every node.
    pub pos: Vec<(usize, [f64; 6])>,
    pub second: Vec<(usize, [f64; 6])>,
    /// The nodes the curve passes through (metres).
    pub nodes: &'a [Vec3],
}

impl NodeRows<'_> {
    /// Entry (i, j) of the per-coordinate objective, shift included.
    fn q(&self, i: usize, j: usize) -> f64 {
        let (lo, hi) = if i <= j { (i, j) } else { (j, i) };
        let v = if hi - lo > self.p {
            0.0
        } else {
            self.q1[lo][hi - lo]
        };
        v + if i == j { DIAGONAL_SHIFT } else { 0.0 }
    }

    /// The greatest violation of the node conditions by control points `ctrl`: distance to
    /// the node (metres) and `|c″ · d|` relative to the largest `|c″|` at a node (near an
    /// inflection `c″` itself is small and rounding dominates it).
    fn violation(&self, ctrl: &[Vec3], dirs: &[Vec3]) -> (f64, f64) {
        let eval = |(f, r): &(usize, [f64; 6])| {
            (0..=self.p).fold(Vec3::zeros(), |s, a| s + ctrl[f + a] * r[a])
        };
        let (mut pos, mut plane, mut scale) = (0.0f64, 0.0f64, 0.0f64);
        for k in 0..self.nodes.len() {
            pos = pos.max((eval(&self.pos[k]) - self.nodes[k]).norm());
            let c2 = eval(&self.second[k]);
            scale = scale.max(c2.norm());
            plane = plane.max(c2.dot(&dirs[k]).abs());
        }
        (pos, if scale > 0.0 { plane / scale } else { 0.0 })
    }
}

/// Orders unknowns and multipliers by curve parameter (a multiplier just after the middle of
/// the control points its row touches), which keeps the system banded; `perm[var]` is the
/// position of a variable.
fn band_order(n_vars: usize, rows: &[(usize, usize)]) -> Vec<usize> {
    let mut key: Vec<(f64, usize)> = (0..n_vars).map(|i| (i as f64, i)).collect();
    for (c, &(lo, hi)) in rows.iter().enumerate() {
        key.push((0.5 * (lo + hi) as f64 + 0.25, n_vars + c));
    }
    key.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut perm = vec![0usize; key.len()];
    for (pos, &(_, var)) in key.iter().enumerate() {
        perm[var] = pos;
    }
    perm
}

/// The fit with the coordinates apart: `K = [Q Cᵀ; C 0]` (objective and interpolation rows,
/// one coordinate) factored once, `y_d = K⁻¹ (r_d, p_d)` the fit without plane rows and
/// `Z = K⁻¹ Bᵀ` for the second-derivative rows `B`. With `D_d = diag(d_k[d])` the plane
/// rows of coordinate d are `D_d B`, so their multipliers solve
/// `(M ∘ (d_k · d_l)) μ = (d_k · (B y)_k)` with `M = B Z`, and `x_d = y_d − Z D_d μ`.
pub(super) struct Reduced {
    nk: usize,
    m: usize,
    /// `y_d` at the control points, per coordinate.
    y: [Vec<f64>; 3],
    /// `Z` at the control points, row l (node l's plane row) of m values.
    z: Vec<f64>,
    /// `M = B Z`, nk × nk row-major.
    mm: Vec<f64>,
    /// `(B y_d)_k`: the second derivative at node k of the fit without plane rows.
    by: Vec<Vec3>,
}

impl Reduced {
    /// `None` when the per-coordinate system is singular (the coupled one may not be).
    pub(super) fn new(rows: &NodeRows) -> Option<Reduced> {
        let (m, p, nk) = (rows.m, rows.p, rows.nodes.len());
        let nonzero = |(f, r): &(usize, [f64; 6])| -> (usize, usize) {
            let idx: Vec<usize> = (0..=p).filter(|&a| r[a] != 0.0).map(|a| f + a).collect();
            (
                idx.first().copied().unwrap_or(*f),
                idx.last().copied().unwrap_or(*f),
            )
        };
        let spans: Vec<(usize, usize)> = rows.pos.iter().map(nonzero).collect();
        let perm = band_order(m, &spans);
        let size = m + nk;
        let mut entries = Vec::with_capacity(m * (2 * p + 1) + 2 * nk * (p + 1));
        for i in 0..m {
            for j in i.saturating_sub(p)..(i + p + 1).min(m) {
                let v = rows.q(i, j);
                if v != 0.0 {
                    entries.push((perm[i], perm[j], v));
                }
            }
        }
        for (k, (f, r)) in rows.pos.iter().enumerate() {
            for a in (0..=p).filter(|&a| r[a] != 0.0) {
                entries.push((perm[m + k], perm[f + a], r[a]));
                entries.push((perm[f + a], perm[m + k], r[a]));
            }
        }
        let lu = BandedLu::factor(size, &entries)?;
        // The three coordinates' fits and one column per plane row, solved side by side.
        let cols = 3 + nk;
        let mut x = vec![0.0; size * cols];
        for d in 0..3 {
            for i in 0..m {
                x[perm[i] * cols + d] = rows.rhs[3 * i + d];
            }
            for k in 0..nk {
                x[perm[m + k] * cols + d] = rows.nodes[k][d];
            }
        }
        for (l, (f, r)) in rows.second.iter().enumerate() {
            for a in 0..=p {
                x[perm[f + a] * cols + 3 + l] += r[a];
            }
        }
        lu.solve_many_in_place(&mut x, cols);
        let y: [Vec<f64>; 3] =
            std::array::from_fn(|d| (0..m).map(|i| x[perm[i] * cols + d]).collect());
        let mut z = vec![0.0; nk * m];
        for l in 0..nk {
            for i in 0..m {
                z[l * m + i] = x[perm[i] * cols + 3 + l];
            }
        }
        let row_dot = |(f, r): &(usize, [f64; 6]), v: &[f64]| -> f64 {
            (0..=p).map(|a| r[a] * v[f + a]).sum()
        };
        let mut mm = vec![0.0; nk * nk];
        for k in 0..nk {
            for l in 0..nk {
                mm[k * nk + l] = row_dot(&rows.second[k], &z[l * m..(l + 1) * m]);
            }
        }
        let by = rows
            .second
            .iter()
            .map(|row| {
                Vec3::new(
                    row_dot(row, &y[0]),
                    row_dot(row, &y[1]),
                    row_dot(row, &y[2]),
                )
            })
            .collect();
        let all_finite = y
            .iter()
            .flatten()
            .chain(&z)
            .chain(&mm)
            .all(|v| v.is_finite());
        all_finite.then_some(Reduced {
            nk,
            m,
            y,
            z,
            mm,
            by,
        })
    }

    /// Control points for plane directions `dirs` (one per node); `None` when the multiplier
    /// system is singular or the result misses the node conditions by more than rounding
    /// (then the coupled system decides).
    pub(super) fn solve(&self, rows: &NodeRows, dirs: &[Vec3]) -> Option<Vec<Vec3>> {
        let (nk, m) = (self.nk, self.m);
        let s =
            nalgebra::DMatrix::from_fn(nk, nk, |k, l| self.mm[k * nk + l] * dirs[k].dot(&dirs[l]));
        let g = nalgebra::DVector::from_fn(nk, |k, _| dirs[k].dot(&self.by[k]));
        let mu = s.lu().solve(&g)?;
        let mut ctrl: Vec<Vec3> = (0..m)
            .map(|i| Vec3::new(self.y[0][i], self.y[1][i], self.y[2][i]))
            .collect();
        for l in 0..nk {
            let w = dirs[l] * mu[l];
            for (c, &zl) in ctrl.iter_mut().zip(&self.z[l * m..(l + 1) * m]) {
                *c -= w * zl;
            }
        }
        if !ctrl.iter().all(|c| c.iter().all(|v| v.is_finite())) {
            return None;
        }
        let reach = rows.nodes.iter().fold(1.0f64, |a, n| a.max(n.norm()));
        let (pos, plane) = rows.violation(&ctrl, dirs);
        (pos <= 1e-11 * reach && plane <= 1e-9).then_some(ctrl)
    }
}

/// The coupled system in all 3m control coordinates and every node row at once; `None` when
/// it is singular.
pub(super) fn solve_full(rows: &NodeRows, dirs: &[Vec3]) -> Option<Vec<Vec3>> {
    let (m, p) = (rows.m, rows.p);
    let nx = 3 * m;
    // Constraint rows: interpolation (3 per node) and the plane condition per node.
    let mut crow: Vec<(Vec<(usize, f64)>, f64)> = Vec::with_capacity(4 * rows.nodes.len());
    for (k, ((f0, r0), (f2, r2))) in rows.pos.iter().zip(&rows.second).enumerate() {
        for d in 0..3 {
            let row = (0..=p).map(|a| (3 * (f0 + a) + d, r0[a])).collect();
            crow.push((row, rows.nodes[k][d]));
        }
        let row = (0..=p)
            .flat_map(|a| (0..3).map(move |d| (3 * (f2 + a) + d, r2[a] * dirs[k][d])))
            .collect();
        crow.push((row, 0.0));
    }
    let spans: Vec<(usize, usize)> = crow
        .iter()
        .map(|(row, _)| {
            let lo = row.iter().map(|&(i, _)| i).min().unwrap_or(0);
            let hi = row.iter().map(|&(i, _)| i).max().unwrap_or(0);
            (lo, hi)
        })
        .collect();
    let perm = band_order(nx, &spans);
    let size = perm.len();
    let coupled: usize = crow.iter().map(|(row, _)| 2 * row.len()).sum();
    let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(nx * (2 * p + 1) + coupled);
    let mut rhs_p = vec![0.0; size];
    // Control points interact only within one basis support, |a − b| ≤ p, and only in the
    // same coordinate.
    for i in 0..nx {
        let (ci, d) = (i / 3, i % 3);
        for cj in ci.saturating_sub(p)..(ci + p + 1).min(m) {
            let v = rows.q(ci, cj);
            if v != 0.0 {
                entries.push((perm[i], perm[3 * cj + d], v));
            }
        }
        rhs_p[perm[i]] = rows.rhs[i];
    }
    for (c, (row, val)) in crow.iter().enumerate() {
        let r = perm[nx + c];
        // Zero coefficients (basis functions that vanish at a knot) would only widen the band.
        for &(i, v) in row.iter().filter(|e| e.1 != 0.0) {
            entries.push((r, perm[i], v));
            entries.push((perm[i], r, v));
        }
        rhs_p[r] = *val;
    }
    let sol = solve_banded(size, &entries, &rhs_p)?;
    Some(
        (0..m)
            .map(|i| Vec3::new(sol[perm[3 * i]], sol[perm[3 * i + 1]], sol[perm[3 * i + 2]]))
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A fit-shaped system: a diagonally dominant band objective, node rows four control
    /// points apart (as double knots give), random plane directions.
    fn system(nk: usize, seed: u64) -> (Vec<[f64; 6]>, Vec<f64>, NodeRows<'static>, Vec<Vec3>) {
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut rnd = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
        };
        let p = 5;
        let m = 4 * (nk - 1) + 2;
        let q1: Vec<[f64; 6]> = (0..m)
            .map(|_| std::array::from_fn(|o| if o == 0 { 4.0 } else { 0.3 * rnd() }))
            .collect();
        let rhs: Vec<f64> = (0..3 * m).map(|_| rnd()).collect();
        let first = |k: usize| (4 * k).min(m - p - 1);
        let pos = (0..nk)
            .map(|k| (first(k), std::array::from_fn(|_| 0.5 + rnd())))
            .collect();
        let second = (0..nk)
            .map(|k| (first(k), std::array::from_fn(|_| 4.0 * rnd())))
            .collect();
        let nodes: Vec<Vec3> = (0..nk).map(|k| Vec3::new(k as f64, rnd(), rnd())).collect();
        let dirs = (0..nk)
            .map(|_| Vec3::new(rnd(), rnd(), rnd()).normalize())
            .collect();
        let rows = NodeRows {
            m,
            p,
            q1: Box::leak(q1.clone().into_boxed_slice()),
            rhs: Box::leak(rhs.clone().into_boxed_slice()),
            pos,
            second,
            nodes: Box::leak(nodes.into_boxed_slice()),
        };
        (q1, rhs, rows, dirs)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The reduced solve and the coupled one are two derivations of one minimizer.
        #[test]
        fn reduced_and_coupled_systems_agree(nk in 4usize..40, seed in any::<u64>()) {
            let (_, _, rows, dirs) = system(nk, seed);
            let full = solve_full(&rows, &dirs).expect("the coupled system solves");
            let reduced = Reduced::new(&rows).expect("the reduced system factors");
            let fast = reduced.solve(&rows, &dirs).expect("the reduced system solves");
            let scale = full.iter().fold(1.0f64, |a, c| a.max(c.norm()));
            let diff = full.iter().zip(&fast).fold(0.0f64, |a, (x, y)| a.max((x - y).norm()));
            prop_assert!(diff <= 1e-10 * scale, "differ by {diff:e} (scale {scale})");
            let (pos, plane) = rows.violation(&fast, &dirs);
            prop_assert!(pos <= 1e-12 && plane <= 1e-11, "violation {pos:e}, {plane:e}");
        }
    }
}
