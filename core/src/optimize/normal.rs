//! Normal equations on a fixed sparsity pattern, factorized by faer's sparse Cholesky.
//!
//! Every row of the least-squares system touches a handful of scalar variables, so
//! `H = Σ w gᵀg + diag` is assembled directly: each row knows, once, where each of its variable
//! pairs lands in the lower triangle, and each iteration only accumulates numbers. The symbolic
//! analysis (AMD ordering, elimination tree) is done once per pattern and reused for every
//! numeric factorization, into a factor buffer and workspace allocated once.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, Par, Side};

use crate::error::WebError;

/// A lower-triangular CSC pattern and the value slot of every (row-variable pair).
pub(crate) struct NormalSystem {
    n: usize,
    pattern: SymbolicSparseColMat<usize>,
    symbolic: SymbolicCholesky<usize>,
    /// Values of the factor, reused every iteration.
    factor: Vec<f64>,
    /// Workspace of the numeric factorization and the solve, allocated once.
    work: MemBuffer,
    /// Value slot of the diagonal entry of each variable.
    diag_slot: Vec<usize>,
    /// For each row, the slot of each variable pair (p ≥ q in local order), flattened, with a
    /// factor 2 where one variable stands twice in a row (both orders land on the diagonal).
    pair_slots: Vec<(usize, f64)>,
    /// Start of each row's pairs in `pair_slots`.
    pair_start: Vec<usize>,
    values: Vec<f64>,
}

impl NormalSystem {
    /// Builds the pattern of `n` variables for rows given by their variable lists.
    pub(crate) fn new(n: usize, row_vars: &[&[u32]]) -> Result<Self, WebError> {
        let mut entries: Vec<(usize, usize)> = (0..n).map(|k| (k, k)).collect();
        for vars in row_vars {
            for (p, &a) in vars.iter().enumerate() {
                for &b in &vars[..=p] {
                    let (a, b) = (a as usize, b as usize);
                    // (column, row) with row ≥ column: the lower triangle.
                    entries.push((a.min(b), a.max(b)));
                }
            }
        }
        entries.sort_unstable();
        entries.dedup();
        let mut col_ptr = vec![0usize; n + 1];
        for &(c, _) in &entries {
            col_ptr[c + 1] += 1;
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        let row_idx: Vec<usize> = entries.iter().map(|&(_, r)| r).collect();
        let slot = |c: usize, r: usize| -> usize {
            let rows = &row_idx[col_ptr[c]..col_ptr[c + 1]];
            // Every pair was inserted above, so the search always succeeds.
            col_ptr[c] + rows.binary_search(&r).unwrap_or(0)
        };
        let diag_slot = (0..n).map(|k| slot(k, k)).collect();
        let mut pair_slots = Vec::new();
        let mut pair_start = Vec::with_capacity(row_vars.len() + 1);
        for vars in row_vars {
            pair_start.push(pair_slots.len());
            for (p, &a) in vars.iter().enumerate() {
                for (q, &b) in vars[..=p].iter().enumerate() {
                    let (a, b) = (a as usize, b as usize);
                    let factor = if a == b && p != q { 2.0 } else { 1.0 };
                    pair_slots.push((slot(a.min(b), a.max(b)), factor));
                }
            }
        }
        pair_start.push(pair_slots.len());
        let nnz = row_idx.len();
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        // Always supernodal (threshold 0), with faer's default supernode relaxation: the
        // normal matrix couples 3-vectors (vertices, normals, binormals) in dense blocks, so
        // dense supernodal kernels win although faer's flop-ratio heuristic picks the
        // simplicial factorization at ~800 vertices. Measured (bench, interleaved runs): 853
        // vertices 2.8 ms per iteration instead of 5.4–6.4, 1512 vertices 10.4–11.5 instead of
        // 12.5–13, 3868 vertices 26.4–26.9 instead of 27.3–29.5.
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold(0.0),
            ..Default::default()
        };
        // AMD: a grid nested dissection (two-line separators, halves recursively) measured
        // 4-8x slower here.
        let symbolic = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Lower,
            SymmetricOrdering::Amd,
            params,
        )
        .map_err(|_| {
            WebError::Optimize(
                "the normal equations are too large to factorize (out of index range or memory)"
                    .into(),
            )
        })?;
        let factor = vec![0.0; symbolic.len_val()];
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let work = MemBuffer::try_new(req)
            .map_err(|_| WebError::Optimize("out of memory for the factorization".into()))?;
        Ok(NormalSystem {
            n,
            pattern,
            symbolic,
            factor,
            work,
            diag_slot,
            pair_slots,
            pair_start,
            values: vec![0.0; nnz],
        })
    }

    /// Stored entries of the lower triangle of `H`.
    pub(crate) fn nonzeros(&self) -> usize {
        self.values.len()
    }

    /// Clears `H` and sets its diagonal to `diag[k]`.
    pub(crate) fn reset(&mut self, diag: &[f64]) {
        debug_assert_eq!(diag.len(), self.n);
        self.values.fill(0.0);
        for (k, &d) in diag.iter().enumerate() {
            self.values[self.diag_slot[k]] = d;
        }
    }

    /// Adds `w · g gᵀ` of row `row` (gradient `g` in the row's local variable order).
    #[inline]
    pub(crate) fn add_row(&mut self, row: usize, w: f64, g: &[f64]) {
        let slots = &self.pair_slots[self.pair_start[row]..self.pair_start[row + 1]];
        let mut k = 0;
        for p in 0..g.len() {
            let wp = w * g[p];
            for &gq in &g[..=p] {
                let (slot, factor) = slots[k];
                self.values[slot] += factor * wp * gq;
                k += 1;
            }
        }
        debug_assert_eq!(k, slots.len());
    }

    /// Factorizes `H` (numeric phase only) into the reused factor buffer.
    pub(crate) fn factorize(&mut self) -> Result<(), WebError> {
        let mat = SparseColMatRef::new(self.pattern.as_ref(), &self.values);
        let stack = MemStack::new(&mut self.work);
        self.symbolic
            .factorize_numeric_llt(
                &mut self.factor,
                mat,
                Side::Lower,
                Default::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(|_| {
                WebError::Optimize(
                    "the linearised constraints cannot be solved even with the largest \
                     regularisation: some value is out of range (a huge weight or target) or \
                     the edits contradict each other"
                        .into(),
                )
            })?;
        Ok(())
    }

    /// Solves `H x = rhs` in place with the last factorization.
    pub(crate) fn solve(&mut self, rhs: &mut [f64]) {
        let llt = LltRef::new(&self.symbolic, &self.factor);
        let col = faer::ColMut::from_slice_mut(rhs);
        llt.solve_in_place_with_conj(
            Conj::No,
            col.as_mat_mut(),
            Par::Seq,
            MemStack::new(&mut self.work),
        );
    }
}

impl std::fmt::Debug for NormalSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NormalSystem")
            .field("n", &self.n)
            .field("nonzeros", &self.values.len())
            .field("factor", &self.factor.len())
            .finish()
    }
}
