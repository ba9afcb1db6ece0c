//! Warm-started preconditioned conjugate gradients for the backward-Euler water-pressure system
//! `diagonal[i] p_i − Σ_j coupling(t) p_j = rhs[i]` on the pore graph (symmetric, and strictly
//! diagonally dominant through the storage term c_t V/Δt, so SPD). The preconditioner is the
//! modified incomplete Cholesky factorisation MIC(0) in its diagonal form (Gustafsson 1978):
//! M = (D + L) D⁻¹ (D + Lᵀ) with L the strictly lower part of the matrix and
//!
//! ```text
//! d_i = a_ii − Σ_{k<i, k~i} (c_ik/d_k) ((1 − ω) c_ik + ω Σ_{j>k, j~k} c_kj),   c = −a (off-diagonal)
//! ```
//!
//! (ω = 1 keeps the row sums of the dropped fill-in on the diagonal; ω < 1 for robustness).
//! Rows with no coupling (gas, fixed pores) are solved exactly at the start and never move.

use crate::{Error, Network};

/// The couplings of the current matrix (CSR by row; in each row the lower neighbours first),
/// the preconditioner's pivots and the CG work vectors.
pub(crate) struct ConjugateGradient {
    /// Row i is `entries[start[i]..start[i + 1]]`, its lower part `entries[start[i]..split[i]]`.
    start: Vec<usize>,
    split: Vec<usize>,
    /// (column, c = −a_ij) [rows' units].
    entries: Vec<(u32, f64)>,
    /// Σ_{j>k} c_kj per row [rows' units].
    upper_sum: Vec<f64>,
    /// 1/d_i of the MIC(0) pivots (a multiplication in the sweeps instead of a division on
    /// their dependency chain) [1/rows' units].
    inverse_pivot: Vec<f64>,
    work: CgVectors,
    /// CG iterations over all solves.
    pub(crate) iterations: usize,
    /// Solves done.
    pub(crate) solves: usize,
}

/// The largest number of iterations of one solve, as a multiple of the pore count.
const MAX_ITERATIONS_PER_PORE: usize = 4;
/// The MIC(0) relaxation ω [-].
const RELAXATION: f64 = 0.95;

impl ConjugateGradient {
    /// Empty couplings and work vectors for `network`.
    pub(crate) fn new(network: &Network) -> Self {
        let n = network.pore_count();
        ConjugateGradient {
            start: vec![0; n + 1],
            split: vec![0; n],
            entries: Vec::with_capacity(2 * network.throat_count()),
            upper_sum: vec![0.0; n],
            inverse_pivot: vec![0.0; n],
            work: CgVectors::default(),
            iterations: 0,
            solves: 0,
        }
    }

    /// Sets the off-diagonal couplings: `coupling(t)` is the conductance of throat t between two
    /// unknown pores (0 to decouple). Kept until the next call, so a run of solves that only
    /// changes the diagonal (a time-step search) sets them once.
    pub(crate) fn set_couplings(&mut self, network: &Network, coupling: impl Fn(usize) -> f64) {
        let n = network.pore_count();
        self.entries.clear();
        for i in 0..n {
            self.start[i] = self.entries.len();
            let row_start = self.entries.len();
            for (t, j) in network.neighbours(i) {
                let c = coupling(t);
                if c != 0.0 {
                    self.entries.push((j as u32, c));
                }
            }
            // Lower neighbours first (stable: parallel throats keep their order).
            self.entries[row_start..].sort_by_key(|e| e.0 > i as u32);
            let lower = self.entries[row_start..].iter().filter(|e| (e.0 as usize) < i).count();
            self.split[i] = row_start + lower;
            self.upper_sum[i] = self.entries[row_start + lower..].iter().map(|e| e.1).sum();
        }
        self.start[n] = self.entries.len();
    }

    /// y = A x; returns x·y.
    fn multiply(&self, diagonal: &[f64], x: &[f64], y: &mut [f64]) -> f64 {
        let mut dot = 0.0;
        for (i, yi) in y.iter_mut().enumerate() {
            let mut v = diagonal[i] * x[i];
            for &(j, c) in &self.entries[self.start[i]..self.start[i + 1]] {
                v -= c * x[j as usize];
            }
            *yi = v;
            dot += x[i] * v;
        }
        dot
    }

    /// The MIC(0) pivots of the matrix with this diagonal.
    fn factor(&mut self, diagonal: &[f64]) {
        for (i, &a_ii) in diagonal.iter().enumerate() {
            let mut d = a_ii;
            for &(k, c) in &self.entries[self.start[i]..self.split[i]] {
                let k = k as usize;
                d -= c
                    * self.inverse_pivot[k]
                    * ((1.0 - RELAXATION) * c + RELAXATION * self.upper_sum[k]);
            }
            // Safeguard: a pivot that is not clearly positive falls back to the diagonal.
            self.inverse_pivot[i] = 1.0 / if d > 1e-3 * a_ii { d } else { a_ii };
        }
    }

    /// z = M⁻¹ r: forward (D + L) w = r, then backward (D + Lᵀ) z = D w; returns r·z.
    fn precondition(&self, r: &[f64], z: &mut [f64]) -> f64 {
        for i in 0..r.len() {
            let mut v = r[i];
            for &(k, c) in &self.entries[self.start[i]..self.split[i]] {
                v += c * z[k as usize];
            }
            z[i] = v * self.inverse_pivot[i];
        }
        let mut dot = 0.0;
        for i in (0..r.len()).rev() {
            let mut v = 0.0;
            for &(j, c) in &self.entries[self.split[i]..self.start[i + 1]] {
                v += c * z[j as usize];
            }
            z[i] += v * self.inverse_pivot[i];
            dot += r[i] * z[i];
        }
        dot
    }

    /// Solves the system with the couplings of the last [`Self::set_couplings`] from the initial
    /// guess in `x` (overwritten with the solution) until Σ_i |residual_i| ≤ `tolerance` and
    /// |Σ_i residual_i| ≤ `sum_tolerance` (in the rows' units; the sum is a conservation defect
    /// when the rows are pore balances). Returns the iterations taken.
    pub(crate) fn solve(
        &mut self,
        step: usize,
        diagonal: &[f64],
        rhs: &[f64],
        x: &mut [f64],
        tolerance: f64,
        sum_tolerance: f64,
    ) -> Result<usize, Error> {
        let n = diagonal.len();
        self.solves += 1;
        self.factor(diagonal);
        // Rows without couplings are exact at once.
        for i in 0..n {
            if self.start[i] == self.start[i + 1] {
                x[i] = rhs[i] / diagonal[i];
            }
        }
        let mut work = std::mem::take(&mut self.work);
        let limit = MAX_ITERATIONS_PER_PORE * n + 10;
        let outcome = conjugate_gradients(
            x,
            rhs,
            [tolerance, sum_tolerance],
            limit,
            &mut work,
            |v, av| self.multiply(diagonal, v, av),
            |r, z| self.precondition(r, z),
        );
        self.work = work;
        match outcome {
            Ok(iterations) => {
                self.iterations += iterations;
                Ok(iterations)
            }
            Err(CgStalled { iterations, norm, sum }) => {
                self.iterations += iterations;
                Err(Error::LinearSolve {
                    step,
                    reason: format!(
                        "conjugate gradients: residual {norm:e} (sum {sum:e}) above \
                         {tolerance:e} ({sum_tolerance:e}) after {iterations} iterations"
                    ),
                })
            }
        }
    }
}

/// The work vectors of [`conjugate_gradients`] (resized to the system on each call).
#[derive(Default)]
pub(crate) struct CgVectors {
    residual: Vec<f64>,
    preconditioned: Vec<f64>,
    direction: Vec<f64>,
    product: Vec<f64>,
}

/// Where [`conjugate_gradients`] stopped without meeting its tolerances.
pub(crate) struct CgStalled {
    /// Iterations taken.
    pub(crate) iterations: usize,
    /// Σ|residual| and Σ residual at the end [rows' units].
    pub(crate) norm: f64,
    pub(crate) sum: f64,
}

/// Preconditioned conjugate gradients on A x = rhs from the guess in `x` (overwritten), with
/// `multiply(v, Av)` returning v·Av and `precondition(r, z)` setting z = M⁻¹r and returning r·z,
/// until Σ|residual| ≤ `tolerances[0]` and |Σ residual| ≤ `tolerances[1]` (in the rows' units;
/// the sum is a conservation defect when the rows are pore balances). Returns the iterations
/// taken, or where it stood after `limit` iterations or at a non-finite residual.
pub(crate) fn conjugate_gradients(
    x: &mut [f64],
    rhs: &[f64],
    tolerances: [f64; 2],
    limit: usize,
    work: &mut CgVectors,
    mut multiply: impl FnMut(&[f64], &mut [f64]) -> f64,
    mut precondition: impl FnMut(&[f64], &mut [f64]) -> f64,
) -> Result<usize, CgStalled> {
    let n = x.len();
    let CgVectors { residual, preconditioned, direction, product } = work;
    for v in [&mut *residual, &mut *preconditioned, &mut *direction, &mut *product] {
        v.resize(n, 0.0);
    }
    let _ = multiply(x, product);
    let (mut norm, mut sum) = (0.0, 0.0);
    for i in 0..n {
        let r = rhs[i] - product[i];
        residual[i] = r;
        norm += r.abs();
        sum += r;
    }
    let mut rz = precondition(residual, preconditioned);
    direction.copy_from_slice(preconditioned);
    let mut iterations = 0;
    loop {
        if norm <= tolerances[0] && sum.abs() <= tolerances[1] {
            return Ok(iterations);
        }
        if iterations >= limit || !norm.is_finite() {
            return Err(CgStalled { iterations, norm, sum });
        }
        let curvature = multiply(direction, product);
        let alpha = rz / curvature;
        (norm, sum) = (0.0, 0.0);
        for i in 0..n {
            x[i] += alpha * direction[i];
            let r = residual[i] - alpha * product[i];
            residual[i] = r;
            norm += r.abs();
            sum += r;
        }
        let rz_next = precondition(residual, preconditioned);
        let beta = rz_next / rz;
        for (d, &z) in direction.iter_mut().zip(preconditioned.iter()) {
            *d = z + beta * *d;
        }
        rz = rz_next;
        iterations += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CG and faer's Cholesky agree on a random lattice system.
    #[test]
    fn agrees_with_the_direct_solve() {
        let net = crate::SquareLattice::report(9, 0.5, crate::Injection::Centre).build(3).unwrap();
        let n = net.pore_count();
        let g = |t: usize| net.aperture(t).powi(4) * 1e28;
        let fixed = |i: usize| net.is_outlet(i) || net.is_inlet(i);
        let coupling = |t: usize| {
            let (a, b) = net.throat_pores(t);
            if fixed(a) || fixed(b) { 0.0 } else { g(t) }
        };
        let mut diagonal = vec![1.0; n];
        let mut rhs = vec![0.0; n];
        for i in 0..n {
            if fixed(i) {
                rhs[i] = 2.0;
            } else {
                diagonal[i] = 0.3 + net.neighbours(i).map(|(t, _)| g(t)).sum::<f64>();
                rhs[i] = (i % 7) as f64;
            }
        }
        let mut direct = rhs.clone();
        crate::implicit_pressure::ImplicitPressure::new(&net)
            .unwrap()
            .solve(0, &diagonal, coupling, &mut direct)
            .unwrap();
        let mut cg = ConjugateGradient::new(&net);
        cg.set_couplings(&net, coupling);
        let mut x = vec![0.0; n];
        cg.solve(0, &diagonal, &rhs, &mut x, 1e-12, 1e-12).unwrap();
        for (a, b) in x.iter().zip(&direct) {
            assert!((a - b).abs() < 1e-11, "{a} vs {b}");
        }
        // Warm start from the solution: no iteration needed.
        assert_eq!(cg.solve(0, &diagonal, &rhs, &mut x, 1e-10, 1e-10).unwrap(), 0);
    }
}
