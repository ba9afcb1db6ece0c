//! Backward-Euler water-pressure solve on the full pore graph with faer's sparse Cholesky: the
//! pattern (diagonal + every throat) is fixed for a run, so the symbolic factorisation is
//! computed once and only the numeric factorisation is redone each step. Gas and fixed-pressure
//! pores are decoupled rows (identity, explicit zeros off the diagonal). Everything runs on one
//! thread (`Par::Seq`): faer's parallel factorisation gives different bits on 1 and 2 threads.
//!
//! A step's arrival search solves the same couplings with a changed diagonal (the storage
//! c_t V/Δt for another Δt): [`ImplicitPressure::resolve`] then runs conjugate gradients
//! preconditioned by the step's factorisation A₀ instead of factorising A = A₀ + diag(δd). With
//! δd = c_t V (1/Δt − 1/Δt₀) and A₀ ≥ its own storage part, the eigenvalues of A₀⁻¹A lie
//! between 1 and Δt₀/Δt, so a few iterations reach the tolerance when Δt changed little or the
//! storage is weak against the conductances (low Ca).

use crate::pressure_cg::{CgVectors, conjugate_gradients};
use crate::{Error, Network};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// The fixed CSC pattern and its symbolic Cholesky factorisation.
pub(crate) struct ImplicitPressure {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Per stored entry k, the throats joining row and column are
    /// `entry_throats[entry_start[k]..entry_start[k + 1]]` (several when throats run in
    /// parallel between the same two pores); the diagonal holds the single marker `u32::MAX`.
    entry_start: Vec<usize>,
    entry_throats: Vec<u32>,
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// The numeric factor of the last [`ImplicitPressure::solve`].
    factor: Vec<f64>,
    /// Whether `factor` holds the couplings of the current step ([`ImplicitPressure::forget`]
    /// clears it when they change).
    factored: bool,
    /// 1 on the rows with couplings, 0 on the rest: the balance correction's mode.
    balance: Vec<f64>,
    work: MemBuffer,
    /// How many numeric factorisations reused the symbolic one.
    pub(crate) factorisations: usize,
    /// Iterations of the solves [`ImplicitPressure::resolve`] did without a factorisation.
    pub(crate) reuse_iterations: usize,
}

/// The symbolic Cholesky factorisation of the n×n pattern (`col_ptr`, `row_idx`; the `side`
/// triangle stored) and a work buffer for its numeric factorisations and one-column solves on
/// one thread.
pub(crate) fn symbolic_cholesky(
    n: usize,
    col_ptr: &[usize],
    row_idx: &[usize],
    side: Side,
    ordering: SymmetricOrdering<'_, usize>,
) -> Result<(SymbolicCholesky<usize>, MemBuffer), Error> {
    let fail = |e: &dyn std::fmt::Debug| Error::LinearSolve { step: 0, reason: format!("{e:?}") };
    let symbolic = factorize_symbolic_cholesky(
        SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx),
        side,
        ordering,
        Default::default(),
    )
    .map_err(|e| fail(&e))?;
    let work = MemBuffer::try_new(
        symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq)),
    )
    .map_err(|e| fail(&e))?;
    Ok((symbolic, work))
}

/// [`ImplicitPressure::resolve`] gives up (the caller factorises) after this many iterations.
const MAX_REUSE_ITERATIONS: usize = 12;

impl ImplicitPressure {
    /// The pattern of `network` and its symbolic factorisation.
    pub(crate) fn new(network: &Network) -> Result<Self, Error> {
        let n = network.pore_count();
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        let mut entry_start = vec![0];
        let mut entry_throats = Vec::new();
        col_ptr.push(0);
        for j in 0..n {
            let mut column: Vec<(usize, u32)> =
                network.neighbours(j).map(|(t, i)| (i, t as u32)).collect();
            column.push((j, u32::MAX));
            column.sort_unstable();
            for (k, &(i, t)) in column.iter().enumerate() {
                if k == 0 || column[k - 1].0 != i {
                    if k > 0 {
                        entry_start.push(entry_throats.len());
                    }
                    row_idx.push(i);
                }
                entry_throats.push(t);
            }
            entry_start.push(entry_throats.len());
            col_ptr.push(row_idx.len());
        }
        let (symbolic, work) =
            symbolic_cholesky(n, &col_ptr, &row_idx, Side::Lower, SymmetricOrdering::Amd)?;
        let values = vec![0.0; row_idx.len()];
        let factor = vec![0.0; symbolic.len_val()];
        Ok(ImplicitPressure {
            col_ptr,
            row_idx,
            entry_start,
            entry_throats,
            symbolic,
            values,
            factor,
            factored: false,
            balance: vec![0.0; n],
            work,
            factorisations: 0,
            reuse_iterations: 0,
        })
    }

    /// Marks the factorisation as stale: the couplings are about to change.
    pub(crate) fn forget(&mut self) {
        self.factored = false;
    }

    /// Solves `diagonal[i] p_i − Σ_j coupling(t) p_j = rhs[i]` in place of `rhs`, where
    /// `coupling(t)` is the conductance of throat t between two unknown pores (0 to decouple),
    /// and keeps the factorisation for [`ImplicitPressure::resolve`].
    pub(crate) fn solve(
        &mut self,
        step: usize,
        diagonal: &[f64],
        coupling: impl Fn(usize) -> f64,
        rhs: &mut [f64],
    ) -> Result<(), Error> {
        let n = diagonal.len();
        for (j, &d) in diagonal.iter().enumerate() {
            let mut coupled = false;
            for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                let throats = &self.entry_throats[self.entry_start[k]..self.entry_start[k + 1]];
                self.values[k] = if throats == [u32::MAX] {
                    d
                } else {
                    let value = -throats.iter().map(|&t| coupling(t as usize)).sum::<f64>();
                    coupled |= value != 0.0;
                    value
                };
            }
            self.balance[j] = if coupled { 1.0 } else { 0.0 };
        }
        self.factored = false;
        let matrix = SparseColMatRef::new(
            SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx),
            &self.values,
        );
        let llt = self
            .symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.factor,
                matrix,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut self.work),
                Default::default(),
            )
            .map_err(|e| Error::LinearSolve { step, reason: format!("{e:?}") })?;
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.work),
        );
        self.factorisations += 1;
        self.factored = true;
        Ok(())
    }

    /// y = A x for the couplings of the last factorisation and `diagonal`; returns x·y.
    fn multiply(&self, diagonal: &[f64], x: &[f64], y: &mut [f64]) -> f64 {
        for (j, yj) in y.iter_mut().enumerate() {
            let mut v = diagonal[j] * x[j];
            for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[k];
                if i != j {
                    v += self.values[k] * x[i];
                }
            }
            *yj = v;
        }
        x.iter().zip(y.iter()).map(|(a, b)| a * b).sum()
    }

    /// Solves `diagonal[i] p_i − Σ_j coupling(t) p_j = rhs[i]` for the couplings of this step's
    /// [`ImplicitPressure::solve`] and a new `diagonal`, by conjugate gradients preconditioned
    /// with that factorisation, from the guess in `x`, until Σ|residual| ≤ `tolerance` and
    /// |Σ residual| ≤ `sum_tolerance` (the test of the CG solver). Ok(false), `x` unspecified,
    /// when there is no factorisation for this step's couplings or it did not converge within
    /// [`MAX_REUSE_ITERATIONS`]: factorise then.
    pub(crate) fn resolve(
        &mut self,
        diagonal: &[f64],
        rhs: &[f64],
        x: &mut [f64],
        tolerance: f64,
        sum_tolerance: f64,
    ) -> bool {
        if !self.factored {
            return false;
        }
        let n = diagonal.len();
        let mut buffer =
            std::mem::replace(&mut self.work, MemBuffer::new(faer::dyn_stack::StackReq::EMPTY));
        let llt = LltRef::<'_, usize, f64>::new(&self.symbolic, &self.factor);
        let outcome = conjugate_gradients(
            x,
            rhs,
            [tolerance, sum_tolerance],
            MAX_REUSE_ITERATIONS,
            &mut CgVectors::default(),
            &self.balance,
            |v, av| self.multiply(diagonal, v, av),
            |ae| self.multiply(diagonal, &self.balance, ae),
            |r, z| {
                z.copy_from_slice(r);
                llt.solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(z, n, 1),
                    Par::Seq,
                    MemStack::new(&mut buffer),
                );
                r.iter().zip(z.iter()).map(|(r, z)| r * z).sum()
            },
        );
        self.work = buffer;
        match outcome {
            Ok(iterations) => {
                self.reuse_iterations += iterations;
                true
            }
            Err(_) => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice system: inlet/outlet rows fixed, the rest storage `storage` + conductances.
    fn system(net: &Network, storage: f64) -> (Vec<f64>, Vec<f64>) {
        let n = net.pore_count();
        let (mut diagonal, mut rhs) = (vec![1.0; n], vec![2.0; n]);
        for i in 0..n {
            if !(net.is_outlet(i) || net.is_inlet(i)) {
                diagonal[i] =
                    storage + net.neighbours(i).map(|(t, _)| conductance(net, t)).sum::<f64>();
                rhs[i] = (i % 5) as f64;
            }
        }
        (diagonal, rhs)
    }

    fn conductance(net: &Network, t: usize) -> f64 {
        net.aperture(t).powi(4) * 1e28
    }

    #[test]
    fn a_changed_diagonal_is_solved_with_the_last_factorisation() {
        let net = crate::SquareLattice::report(15, 0.5, crate::Injection::Centre).build(5).unwrap();
        let fixed = |i: usize| net.is_outlet(i) || net.is_inlet(i);
        let coupling = |t: usize| {
            let (a, b) = net.throat_pores(t);
            if fixed(a) || fixed(b) { 0.0 } else { conductance(&net, t) }
        };
        let mut solver = ImplicitPressure::new(&net).unwrap();
        let (d0, b0) = system(&net, 0.2);
        let mut x = b0.clone();
        solver.solve(0, &d0, coupling, &mut x).unwrap();
        // Half the time step: twice the storage.
        let (d1, b1) = system(&net, 0.4);
        let mut exact = b1.clone();
        ImplicitPressure::new(&net).unwrap().solve(0, &d1, coupling, &mut exact).unwrap();
        let scale: f64 = b1.iter().map(|b| b.abs()).sum();
        assert!(solver.resolve(&d1, &b1, &mut x, 1e-13 * scale, 1e-14 * scale));
        assert_eq!(solver.factorisations, 1);
        assert!(solver.reuse_iterations > 0 && solver.reuse_iterations <= MAX_REUSE_ITERATIONS);
        for (a, b) in x.iter().zip(&exact) {
            assert!((a - b).abs() < 1e-11 * b.abs().max(1.0), "{a} vs {b}");
        }
        // A diagonal far from the factorised one (Δt₀/Δt = 5e6) does not converge in the
        // allowed iterations to the drainage's own tolerance: the caller is told to factorise.
        let (d2, b2) = system(&net, 1e6);
        let mut y = vec![0.0; x.len()];
        let scale: f64 = b2.iter().map(|b| b.abs()).sum();
        assert!(!solver.resolve(&d2, &b2, &mut y, 1e-9 * scale, 1e-14 * scale));
        // After `forget` (new couplings) or without a factorisation there is nothing to reuse.
        solver.forget();
        assert!(!solver.resolve(&d1, &b1, &mut x, f64::INFINITY, f64::INFINITY));
        let mut fresh = ImplicitPressure::new(&net).unwrap();
        assert!(!fresh.resolve(&d1, &b1, &mut y, f64::INFINITY, f64::INFINITY));
    }
}
