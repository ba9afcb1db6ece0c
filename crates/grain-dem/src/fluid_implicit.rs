//! The backward-Euler pore-pressure system (D/δt + L) p⁺ = D p/δt + b on the fluid network,
//! solved with faer's sparse Cholesky: the pattern (diagonal + interior throats) is fixed with
//! the network, the symbolic factorisation is made once, and the numeric one is kept while the
//! storage rate 1/δt and the geometry stay the same.

use crate::Error;
use crate::pore_flow::Operator;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use std::sync::Arc;

/// One thread for the factorisation and the solve, given explicitly: faer's high-level
/// solvers take faer's global (rayon) parallelism, whose bits may depend on the thread count.
const PAR: Par = Par::Seq;

/// Pattern, symbolic factorisation and the last numeric factorisation.
#[derive(Debug, Clone)]
pub(crate) struct ImplicitFluid {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Position of each domain's diagonal entry in `values`.
    diagonal: Vec<usize>,
    /// Positions (i, j) and (j, i) of each interior link in `values`.
    link_entries: Vec<[usize; 2]>,
    /// The symbolic factorisation (approximate minimum degree order), shared by clones.
    symbolic: Arc<SymbolicCholesky<usize>>,
    values: Vec<f64>,
    /// The storage rate of the kept factorisation and the factor's values [1/s].
    factor: Option<(f64, Vec<f64>)>,
}

fn solver_error(step: u64, e: impl std::fmt::Debug) -> Error {
    Error::LinearSolve { step, reason: format!("{e:?}") }
}

impl ImplicitFluid {
    /// The pattern of `n` domains joined by `links` (i, j, _) between free domains.
    pub(crate) fn new(n: usize, links: &[(usize, usize, f64)]) -> Result<Self, Error> {
        let mut columns: Vec<Vec<usize>> = (0..n).map(|j| vec![j]).collect();
        for &(i, j, _) in links {
            columns[i].push(j);
            columns[j].push(i);
        }
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        for c in &mut columns {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
        }
        let position = |row: usize, col: usize| {
            let range = col_ptr[col]..col_ptr[col + 1];
            range.start + row_idx[range].binary_search(&row).unwrap_or(0)
        };
        let diagonal = (0..n).map(|j| position(j, j)).collect();
        let link_entries =
            links.iter().map(|&(i, j, _)| [position(i, j), position(j, i)]).collect();
        let symbolic = Arc::new(
            factorize_symbolic_cholesky(
                SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx),
                Side::Lower,
                SymmetricOrdering::Amd,
                Default::default(),
            )
            .map_err(|e| solver_error(0, e))?,
        );
        let values = vec![0.0; row_idx.len()];
        Ok(ImplicitFluid {
            col_ptr,
            row_idx,
            diagonal,
            link_entries,
            symbolic,
            values,
            factor: None,
        })
    }

    /// The storage or the conductances changed (grains moved): refactorise at the next solve.
    pub(crate) fn values_changed(&mut self) {
        self.factor = None;
    }

    /// Solves (storage_rate D + L) x = rhs in place of `rhs` (storage_rate = 1/δt; 0 for the
    /// steady state), with identity rows for held domains.
    pub(crate) fn solve(
        &mut self,
        step: u64,
        storage_rate: f64,
        op: &Operator,
        rhs: &mut [f64],
    ) -> Result<(), Error> {
        let n = op.storage.len();
        if self.factor.as_ref().is_none_or(|(rate, _)| *rate != storage_rate) {
            self.values.iter_mut().for_each(|v| *v = 0.0);
            for (k, d) in op.storage.iter().enumerate() {
                // Held domains are decoupled identity rows.
                self.values[self.diagonal[k]] = if op.held[k] { 1.0 } else { storage_rate * d };
            }
            for (&(i, j, t), &[ij, ji]) in op.links.iter().zip(&self.link_entries) {
                self.values[self.diagonal[i]] += t;
                self.values[self.diagonal[j]] += t;
                self.values[ij] -= t;
                self.values[ji] -= t;
            }
            for &(i, t, _, _) in &op.drains {
                self.values[self.diagonal[i]] += t;
            }
            let matrix = SparseColMatRef::new(
                SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx),
                &self.values,
            );
            let mut factor = vec![0.0; self.symbolic.len_val()];
            let mut work = MemBuffer::try_new(
                self.symbolic.factorize_numeric_llt_scratch::<f64>(PAR, Default::default()),
            )
            .map_err(|e| solver_error(step, e))?;
            self.symbolic
                .factorize_numeric_llt::<f64>(
                    &mut factor,
                    matrix,
                    Side::Lower,
                    Default::default(),
                    PAR,
                    MemStack::new(&mut work),
                    Default::default(),
                )
                .map_err(|e| solver_error(step, e))?;
            self.factor = Some((storage_rate, factor));
        }
        if let Some((_, factor)) = &self.factor {
            let mut work = MemBuffer::try_new(self.symbolic.solve_in_place_scratch::<f64>(1, PAR))
                .map_err(|e| solver_error(step, e))?;
            LltRef::new(&self.symbolic, factor).solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(rhs, n, 1),
                PAR,
                MemStack::new(&mut work),
            );
        }
        Ok(())
    }
}
