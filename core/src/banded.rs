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
    // The last column each row can hold a nonzero in: a row's own last entry, grown only by
    // the rows subtracted from it. Elimination stops there instead of at the band's edge
    // (without pivoting rows never reach it), skipping only products with exact zeros.
    let mut row_end: Vec<usize> = (0..n).collect();
    for &(i, j, v) in entries {
        a[at(i, j)] += v;
        row_end[i] = row_end[i].max(j);
    }
    let mut x = b.to_vec();
    // The largest entry (after summing duplicates): only the entries' own places can hold one.
    let scale = entries
        .iter()
        .fold(0.0f64, |m, &(i, j, _)| m.max(a[at(i, j)].abs()));
    if !(scale > 0.0) {
        return None;
    }
    let mut mult: Vec<(usize, f64)> = Vec::with_capacity(kl);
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
            x.swap(k, piv);
            row_end.swap(k, piv);
        }
        let last_col = row_end[k];
        let d = a[at(k, k)];
        // The multipliers first (independent divisions overlap), skipping rows without an
        // entry in this column before dividing: most have none.
        mult.clear();
        for r in k + 1..=last_row {
            let e = a[at(r, k)];
            if e != 0.0 {
                let f = e / d;
                if f != 0.0 {
                    mult.push((r, f));
                }
            }
        }
        for &(r, f) in &mult {
            a[at(r, k)] = 0.0;
            // Columns k+1 ..= last_col are contiguous in both rows' storage.
            let len = last_col - k;
            let (src, dst) = (at(k, k + 1), at(r, k + 1));
            let (head, tail) = a.split_at_mut(dst);
            for (d, s) in tail[..len].iter_mut().zip(&head[src..src + len]) {
                *d -= f * s;
            }
            x[r] -= f * x[k];
            row_end[r] = row_end[r].max(last_col);
        }
    }
    for k in (0..n).rev() {
        let last_col = row_end[k];
        let mut s = x[k];
        for j in k + 1..=last_col {
            s -= a[at(k, j)] * x[j];
        }
        x[k] = s / a[at(k, k)];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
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
}
