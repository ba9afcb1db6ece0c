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
    /// Row i's (throat, neighbour) pairs are `ordered[row_start[i]..row_start[i + 1]]`, in the
    /// order of its entries.
    row_start: Vec<u32>,
    ordered: Vec<(u32, u32)>,
    /// Row i is `start[i]..start[i + 1]` in `columns` / `couplings` / `scaled`, its lower part
    /// `start[i]..split[i]`.
    start: Vec<u32>,
    split: Vec<u32>,
    /// Column of each entry.
    columns: Vec<u32>,
    /// c = −a_ij per entry [rows' units].
    couplings: Vec<f64>,
    /// c_ij / d_i per entry (d the MIC(0) pivots): with these each row of the two triangular
    /// sweeps is one dependent multiply-add on the previous row's result [-].
    scaled: Vec<f64>,
    /// Σ_{j>k} c_kj per row [rows' units].
    upper_sum: Vec<f64>,
    /// 1/d_i of the MIC(0) pivots [1/rows' units].
    inverse_pivot: Vec<f64>,
    /// 1 on the rows with couplings, 0 on the rest: the balance correction's mode.
    balance: Vec<f64>,
    /// Σ_j c_ij per row, so that A·balance = diagonal ∘ balance − row_sum [rows' units].
    row_sum: Vec<f64>,
    /// Whether the pivots belong to the current couplings. They are computed by the first
    /// solve after [`Self::set_couplings`] and kept for the solves that only change the
    /// diagonal a little (an arrival search): still an SPD preconditioner, one sweep less.
    factored: bool,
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
        // Each row's (throat, neighbour) pairs in the order the rows keep their entries: lower
        // neighbours first, in increasing column order, then the upper ones in decreasing
        // order, so that a sweep meets its neighbour i ∓ 1 last (stable: parallel throats keep
        // their order). Fixed by the network, so sorted once.
        let mut row_start = Vec::with_capacity(n + 1);
        let mut ordered = Vec::with_capacity(2 * network.throat_count());
        for i in 0..n {
            row_start.push(ordered.len() as u32);
            let first = ordered.len();
            ordered.extend(network.neighbours(i).map(|(t, j)| (t as u32, j as u32)));
            ordered[first..]
                .sort_by_key(|e| if (e.1 as usize) < i { (0, e.1) } else { (1, u32::MAX - e.1) });
        }
        row_start.push(ordered.len() as u32);
        ConjugateGradient {
            row_start,
            ordered,
            start: vec![0; n + 1],
            split: vec![0; n],
            columns: Vec::with_capacity(2 * network.throat_count()),
            couplings: Vec::with_capacity(2 * network.throat_count()),
            scaled: Vec::with_capacity(2 * network.throat_count()),
            upper_sum: vec![0.0; n],
            inverse_pivot: vec![0.0; n],
            balance: vec![0.0; n],
            row_sum: vec![0.0; n],
            factored: false,
            work: CgVectors::default(),
            iterations: 0,
            solves: 0,
        }
    }

    /// The entries of row `i`, and where its upper part begins.
    #[inline]
    fn row(&self, i: usize) -> (std::ops::Range<usize>, usize) {
        (self.start[i] as usize..self.start[i + 1] as usize, self.split[i] as usize)
    }

    /// Sets the off-diagonal couplings: `coupling(t)` is the conductance of throat t between two
    /// unknown pores (0 to decouple). Kept until the next call, so a run of solves that only
    /// changes the diagonal (a time-step search) sets them once.
    pub(crate) fn set_couplings(&mut self, coupling: impl Fn(usize) -> f64) {
        let n = self.split.len();
        self.columns.clear();
        self.couplings.clear();
        for i in 0..n {
            self.start[i] = self.columns.len() as u32;
            let (mut lower, mut upper, mut total) = (0u32, 0.0, 0.0);
            let pairs = &self.ordered[self.row_start[i] as usize..self.row_start[i + 1] as usize];
            for &(t, j) in pairs {
                let c = coupling(t as usize);
                if c != 0.0 {
                    if (j as usize) < i {
                        lower += 1;
                    } else {
                        upper += c;
                    }
                    total += c;
                    self.columns.push(j);
                    self.couplings.push(c);
                }
            }
            self.split[i] = self.start[i] + lower;
            self.upper_sum[i] = upper;
            self.row_sum[i] = total;
            self.balance[i] = if self.columns.len() as u32 > self.start[i] { 1.0 } else { 0.0 };
        }
        self.start[n] = self.columns.len() as u32;
        self.scaled.resize(self.couplings.len(), 0.0);
        self.factored = false;
    }

    /// y = A x; returns x·y.
    pub(crate) fn multiply(&self, diagonal: &[f64], x: &[f64], y: &mut [f64]) -> f64 {
        let mut dot = 0.0;
        for (i, yi) in y.iter_mut().enumerate() {
            let (entries, _) = self.row(i);
            let mut v = diagonal[i] * x[i];
            for (&j, &c) in self.columns[entries.clone()].iter().zip(&self.couplings[entries]) {
                v -= c * x[j as usize];
            }
            *yi = v;
            dot += x[i] * v;
        }
        dot
    }

    /// The MIC(0) pivots of the matrix with this diagonal, and the pivot-scaled couplings.
    fn factor(&mut self, diagonal: &[f64]) {
        for (i, &a_ii) in diagonal.iter().enumerate() {
            let (entries, split) = self.row(i);
            let mut d = a_ii;
            for (&k, &c) in
                self.columns[entries.start..split].iter().zip(&self.couplings[entries.start..split])
            {
                let k = k as usize;
                d -= c
                    * self.inverse_pivot[k]
                    * ((1.0 - RELAXATION) * c + RELAXATION * self.upper_sum[k]);
            }
            // Safeguard: a pivot that is not clearly positive falls back to the diagonal.
            let inverse = 1.0 / if d > 1e-3 * a_ii { d } else { a_ii };
            self.inverse_pivot[i] = inverse;
            for (s, &c) in self.scaled[entries.clone()].iter_mut().zip(&self.couplings[entries]) {
                *s = c * inverse;
            }
        }
    }

    /// z = M⁻¹ r: forward (D + L) w = r, then backward (D + Lᵀ) z = D w; returns r·z. With
    /// s = c/d: w_i = r_i/d_i + Σ_{k<i} s_ik w_k and z_i = w_i + Σ_{j>i} s_ij z_j.
    ///
    /// The row's neighbour i ∓ 1, met last, is taken from a register rather than reloaded from
    /// `z` just after it was stored: that is the sweeps' dependency chain.
    fn precondition(&self, r: &[f64], z: &mut [f64]) -> f64 {
        let mut last = 0.0;
        for i in 0..r.len() {
            let (entries, split) = self.row(i);
            let mut v = r[i] * self.inverse_pivot[i];
            let (mut neighbour, mut lower) = (0.0, entries.start..split);
            if split > entries.start && self.columns[split - 1] as usize + 1 == i {
                neighbour = self.scaled[split - 1];
                lower.end -= 1;
            }
            for (&k, &s) in self.columns[lower.clone()].iter().zip(&self.scaled[lower]) {
                v += s * z[k as usize];
            }
            last = v + neighbour * last;
            z[i] = last;
        }
        let mut dot = 0.0;
        for i in (0..r.len()).rev() {
            let (entries, split) = self.row(i);
            let mut v = z[i];
            let (mut neighbour, mut upper) = (0.0, split..entries.end);
            if entries.end > split && self.columns[entries.end - 1] as usize == i + 1 {
                neighbour = self.scaled[entries.end - 1];
                upper.end -= 1;
            }
            for (&j, &s) in self.columns[upper.clone()].iter().zip(&self.scaled[upper]) {
                v += s * z[j as usize];
            }
            last = v + neighbour * last;
            z[i] = last;
            dot += r[i] * last;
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
        if !self.factored {
            self.factor(diagonal);
            self.factored = true;
        }
        // Rows without couplings are exact at once.
        for i in 0..n {
            if self.balance[i] == 0.0 {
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
            &self.balance,
            |v, av| self.multiply(diagonal, v, av),
            |ae| {
                // A e = diagonal ∘ e − (row sums of the couplings): no pass over the matrix.
                let mut energy = 0.0;
                for (i, v) in ae.iter_mut().enumerate() {
                    *v = self.balance[i] * diagonal[i] - self.row_sum[i];
                    energy += self.balance[i] * *v;
                }
                energy
            },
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
/// `multiply(v, Av)` returning v·Av, `mode_product(Ae)` setting Ae for e = `balance` and
/// returning eᵀAe, and `precondition(r, z)` setting z = M⁻¹r and returning r·z,
/// until Σ|residual| ≤ `tolerances[0]` and |Σ residual| ≤ `tolerances[1]` (in the rows' units;
/// the sum is a conservation defect when the rows are pore balances). Returns the iterations
/// taken, or where it stood after `limit` iterations or at a non-finite residual.
///
/// Once the norm test holds, a sum still above its tolerance is removed by the Galerkin
/// correction along `balance` (1 on the coupled rows, 0 on the rest): x ← x + δ e with
/// δ = eᵀr / eᵀAe, the energy-optimal shift along e, after which eᵀr = 0 to round-off and
/// Σ|residual| grows by at most |eᵀr| (A e ≥ 0 for these M-matrices); CG then restarts from
/// the corrected guess if the norm test no longer holds. Without it the sum, whose error mode
/// is the smoothest one, took ≈ 2.7× the iterations of the norm.
#[allow(clippy::too_many_arguments)]
pub(crate) fn conjugate_gradients(
    x: &mut [f64],
    rhs: &[f64],
    tolerances: [f64; 2],
    limit: usize,
    work: &mut CgVectors,
    balance: &[f64],
    mut multiply: impl FnMut(&[f64], &mut [f64]) -> f64,
    mut mode_product: impl FnMut(&mut [f64]) -> f64,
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
    // The search direction restarts from the preconditioned residual, computed only when an
    // iteration follows (a warm start or a correction that already meets the tests skips it).
    let (mut restart, mut rz) = (true, 0.0);
    let mut iterations = 0;
    loop {
        if norm <= tolerances[0] && sum.abs() > tolerances[1] {
            let mode_energy = mode_product(product);
            let mode_residual: f64 = balance.iter().zip(residual.iter()).map(|(e, r)| e * r).sum();
            if mode_energy > 0.0 {
                let delta = mode_residual / mode_energy;
                (norm, sum) = advance(x, residual, delta, balance, product);
                restart = true;
            }
        }
        if norm <= tolerances[0] && sum.abs() <= tolerances[1] {
            return Ok(iterations);
        }
        if iterations >= limit || !norm.is_finite() {
            return Err(CgStalled { iterations, norm, sum });
        }
        if restart {
            rz = precondition(residual, preconditioned);
            direction.copy_from_slice(preconditioned);
            restart = false;
        }
        let curvature = multiply(direction, product);
        let alpha = rz / curvature;
        (norm, sum) = advance(x, residual, alpha, direction, product);
        let rz_next = precondition(residual, preconditioned);
        let beta = rz_next / rz;
        for (d, &z) in direction.iter_mut().zip(preconditioned.iter()) {
            *d = z + beta * *d;
        }
        rz = rz_next;
        iterations += 1;
    }
}

/// x ← x + α v and r ← r − α Av (`product` = Av); returns Σ|r| and Σ r.
fn advance(
    x: &mut [f64],
    residual: &mut [f64],
    alpha: f64,
    v: &[f64],
    product: &[f64],
) -> (f64, f64) {
    let (mut norm, mut sum) = (0.0, 0.0);
    for i in 0..x.len() {
        x[i] += alpha * v[i];
        let r = residual[i] - alpha * product[i];
        residual[i] = r;
        norm += r.abs();
        sum += r;
    }
    (norm, sum)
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
        cg.set_couplings(coupling);
        let mut x = vec![0.0; n];
        cg.solve(0, &diagonal, &rhs, &mut x, 1e-12, 1e-12).unwrap();
        for (a, b) in x.iter().zip(&direct) {
            assert!((a - b).abs() < 1e-11, "{a} vs {b}");
        }
        // A norm tolerance 10⁶ looser than the sum's: the balance correction, not extra
        // iterations, brings the true residual's sum to its tolerance.
        let scale: f64 = rhs.iter().map(|r| r.abs()).sum();
        let residual = |cg: &ConjugateGradient, x: &[f64]| {
            let mut product = vec![0.0; n];
            cg.multiply(&diagonal, x, &mut product);
            let r: Vec<f64> = rhs.iter().zip(&product).map(|(b, p)| b - p).collect();
            (r.iter().sum::<f64>(), r.iter().map(|r| r.abs()).sum::<f64>())
        };
        let mut norm_only = vec![0.0; n];
        let plain = cg.solve(0, &diagonal, &rhs, &mut norm_only, 1e-8 * scale, f64::MAX).unwrap();
        assert!(residual(&cg, &norm_only).0.abs() > 1e-14 * scale);
        let mut balanced = vec![0.0; n];
        let with_sum = cg.solve(0, &diagonal, &rhs, &mut balanced, 1e-8 * scale, 1e-14 * scale);
        assert_eq!(with_sum.unwrap(), plain);
        let (sum, norm) = residual(&cg, &balanced);
        assert!(sum.abs() <= 1e-14 * scale && norm <= 2e-8 * scale, "{sum:e} {norm:e}");
        // Warm start from the solution: no iteration needed.
        assert_eq!(cg.solve(0, &diagonal, &rhs, &mut x, 1e-10, 1e-10).unwrap(), 0);
    }
}
