//! A banded LU solve with partial pivoting, for the strip-curve KKT systems.
//!
//! Ordered by curve parameter (control points and the multipliers of the node conditions
//! interleaved), those systems are banded with a bandwidth of a few dozen whatever the curve's
//! length, so elimination inside the band costs `O(n · kl · (kl + ku))`. A general sparse LU
//! spends most of its time ordering and in symbolic analysis for such small, regular systems.

/// Solves `A x = b` for a square matrix given by its entries (duplicates summed); `None` when
/// the matrix is singular to working precision.
pub fn solve_banded(n: usize, entries: &[(usize, usize, f64)], b: &[f64]) -> Option<Vec<f64>> {
    debug_assert_eq!(b.len(), n);
    let lu = BandedLu::factor(n, entries)?;
    let mut x = b.to_vec();
    lu.solve_in_place(&mut x);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The LU factors of a banded matrix with partial pivoting, kept to solve for several
/// right-hand sides (the strip curves' reduced systems solve one matrix for a few dozen).
#[derive(Debug, Clone)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    width: usize,
    /// Row k holds U's columns k − kl ..= k + kl + ku at `k * width + (j + kl − k)`.
    a: Vec<f64>,
    /// The last column of U's row k that can hold a nonzero.
    row_end: Vec<usize>,
    /// The row swapped with row k at step k.
    pivot: Vec<usize>,
    /// The nonzero multipliers of every step, `(row, factor)`, step k's in
    /// `mult[mult_start[k]..mult_start[k + 1]]`.
    mult: Vec<(usize, f64)>,
    mult_start: Vec<usize>,
}

impl BandedLu {
    /// Factors the square matrix of order `n` given by its entries (duplicates summed);
    /// `None` when an index is out of range or the matrix is singular to working precision.
    pub fn factor(n: usize, entries: &[(usize, usize, f64)]) -> Option<BandedLu> {
        let (mut kl, mut ku) = (0usize, 0usize);
        for &(i, j, _) in entries {
            if i >= n || j >= n {
                return None;
            }
            kl = kl.max(i.saturating_sub(j));
            ku = ku.max(j.saturating_sub(i));
        }
        // Row i keeps columns i − kl ..= i + kl + ku (the extra kl for fill-in from pivoting).
        let width = 2 * kl + ku + 1;
        let mut a = vec![0.0f64; n * width];
        let at = |i: usize, j: usize| i * width + (j + kl - i);
        // The last column each row can hold a nonzero in: a row's own last entry, grown only
        // by the rows subtracted from it. Elimination stops there instead of at the band's
        // edge (without pivoting rows never reach it), skipping only products with exact zeros.
        let mut row_end: Vec<usize> = (0..n).collect();
        for &(i, j, v) in entries {
            a[at(i, j)] += v;
            row_end[i] = row_end[i].max(j);
        }
        // The largest entry (after summing duplicates): only the entries' own places can hold one.
        let scale = entries
            .iter()
            .fold(0.0f64, |m, &(i, j, _)| m.max(a[at(i, j)].abs()));
        if !(scale > 0.0) {
            return None;
        }
        let mut pivot = Vec::with_capacity(n);
        let mut mult: Vec<(usize, f64)> = Vec::with_capacity(n * kl.min(8));
        let mut mult_start = Vec::with_capacity(n + 1);
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let mut piv = k;
            for r in k + 1..=last_row {
                if a[at(r, k)].abs() > a[at(piv, k)].abs() {
                    piv = r;
                }
            }
            if a[at(piv, k)].abs() <= 1e-300_f64.max(scale * 1e-18) {
                return None;
            }
            if piv != k {
                let len = row_end[k].max(row_end[piv]) - k + 1;
                let (head, tail) = a.split_at_mut(at(piv, k));
                head[at(k, k)..at(k, k) + len].swap_with_slice(&mut tail[..len]);
                row_end.swap(k, piv);
            }
            pivot.push(piv);
            let last_col = row_end[k];
            let d = a[at(k, k)];
            // The multipliers first (independent divisions overlap), skipping rows without
            // an entry in this column before dividing: most have none.
            let first = mult.len();
            mult_start.push(first);
            for r in k + 1..=last_row {
                let e = a[at(r, k)];
                if e != 0.0 {
                    let f = e / d;
                    if f != 0.0 {
                        mult.push((r, f));
                    }
                }
            }
            for &(r, f) in &mult[first..] {
                a[at(r, k)] = 0.0;
                // Columns k+1 ..= last_col are contiguous in both rows' storage.
                let len = last_col - k;
                let (src, dst) = (at(k, k + 1), at(r, k + 1));
                let (head, tail) = a.split_at_mut(dst);
                for (d, s) in tail[..len].iter_mut().zip(&head[src..src + len]) {
                    *d -= f * s;
                }
                row_end[r] = row_end[r].max(last_col);
            }
        }
        mult_start.push(mult.len());
        Some(BandedLu {
            n,
            kl,
            width,
            a,
            row_end,
            pivot,
            mult,
            mult_start,
        })
    }

    /// Solves for `cols` right-hand sides at once, stored row by row (`x[i * cols + c]` is
    /// entry i of column c) and overwritten with the solutions. Each column sees exactly the
    /// operations of [`BandedLu::solve_in_place`]; side by side they overlap instead of
    /// waiting on one another.
    pub fn solve_many_in_place(&self, x: &mut [f64], cols: usize) {
        assert_eq!(x.len(), self.n * cols, "right-hand sides of the wrong size");
        if cols == 0 {
            return;
        }
        let at = |i: usize, j: usize| i * self.width + (j + self.kl - i);
        for k in 0..self.n {
            let piv = self.pivot[k];
            if piv != k {
                let (head, tail) = x.split_at_mut(piv * cols);
                head[k * cols..(k + 1) * cols].swap_with_slice(&mut tail[..cols]);
            }
            // A zero row leaves every row below as it is (sparse right-hand sides start
            // with many).
            if x[k * cols..(k + 1) * cols].iter().all(|v| *v == 0.0) {
                continue;
            }
            for &(r, f) in &self.mult[self.mult_start[k]..self.mult_start[k + 1]] {
                let (head, tail) = x.split_at_mut(r * cols);
                for (xr, xk) in tail[..cols].iter_mut().zip(&head[k * cols..(k + 1) * cols]) {
                    *xr -= f * xk;
                }
            }
        }
        let mut s = vec![0.0; cols];
        for k in (0..self.n).rev() {
            let (head, tail) = x.split_at_mut((k + 1) * cols);
            let xk = &mut head[k * cols..];
            s.copy_from_slice(xk);
            for j in k + 1..=self.row_end[k] {
                let a = self.a[at(k, j)];
                let xj = &tail[(j - k - 1) * cols..(j - k) * cols];
                for (s, xj) in s.iter_mut().zip(xj) {
                    *s -= a * xj;
                }
            }
            let d = self.a[at(k, k)];
            for (xk, s) in xk.iter_mut().zip(&s) {
                *xk = s / d;
            }
        }
    }

    /// Overwrites `x` (of the matrix's order) with the solution of `A x = b`: the same
    /// operations, in the same order, as eliminating `b` along with the matrix.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.n, "right-hand side of the wrong length");
        self.solve_many_in_place(x, 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_tridiagonal_system_that_needs_pivoting() {
        // Zero on the diagonal at the first row: partial pivoting must swap.
        let n = 6;
        let mut e = Vec::new();
        for i in 0..n {
            e.push((i, i, if i == 0 { 0.0 } else { 4.0 }));
            if i + 1 < n {
                e.push((i, i + 1, 1.0));
                e.push((i + 1, i, 2.0));
            }
        }
        let xs: Vec<f64> = (0..n).map(|i| i as f64 - 2.5).collect();
        let mut b = vec![0.0; n];
        for &(i, j, v) in &e {
            b[i] += v * xs[j];
        }
        let x = solve_banded(n, &e, &b).expect("solves");
        for (a, b) in x.iter().zip(&xs) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn refuses_a_singular_matrix() {
        let e = vec![(0, 0, 1.0), (0, 1, 2.0), (1, 0, 2.0), (1, 1, 4.0)];
        assert!(solve_banded(2, &e, &[1.0, 2.0]).is_none());
    }

    #[test]
    fn many_right_hand_sides_solve_as_each_alone() {
        // Pivoting at the first row, fill beyond the band; solved column by column and
        // side by side, bit for bit the same.
        let n = 12;
        let mut entries = Vec::new();
        for i in 0..n {
            entries.push((i, i, if i == 0 { 0.0 } else { 3.0 + i as f64 }));
            if i + 2 < n {
                entries.push((i, i + 2, 1.0));
                entries.push((i + 1, i, 2.0 - 0.1 * i as f64));
            }
        }
        let lu = BandedLu::factor(n, &entries).expect("factors");
        let cols = 5;
        let b: Vec<f64> = (0..n * cols)
            .map(|v| ((v * 37) % 11) as f64 - 5.0)
            .collect();
        let mut many = b.clone();
        lu.solve_many_in_place(&mut many, cols);
        for c in 0..cols {
            let mut one: Vec<f64> = (0..n).map(|i| b[i * cols + c]).collect();
            lu.solve_in_place(&mut one);
            for i in 0..n {
                assert_eq!(
                    one[i].to_bits(),
                    many[i * cols + c].to_bits(),
                    "row {i} col {c}"
                );
            }
        }
    }
}
