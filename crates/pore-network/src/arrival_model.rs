//! A reduced model of one drainage step's backward-Euler pressures as a function of the step
//! Δt, for the arrival search: the solves of a step all belong to one shifted family
//!
//! ```text
//! (s S + K) δ = f,   s = 1/Δt,   δ = u(Δt) − u(t),   f = b − K u(t)
//! ```
//!
//! (S the storage c_t V, K the conductances and the menisci, b their drive), so the δ's already
//! solved span a rational Krylov space in which the Galerkin projection
//! `(s I + Vᵀ K V) c = Vᵀ f`, δ(s) ≈ V c(s) (V S-orthonormal) is exact at every solved s and
//! close between them. `Vᵀ K V` needs no matrix product: K δ_k = f − s_k S δ_k for a solved δ_k
//! (up to its solve's residual). The search asks the model, not the network, where the next
//! arrival is, and spends a linear solve only to check it.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// The most basis vectors kept (a step's search rarely solves more often).
const MAX_BASIS: usize = 6;

/// A solved δ whose S-norm outside the basis is below this fraction of its own adds nothing.
const IN_SPAN: f64 = 1e-9;

/// The Galerkin model of one step's family of solves.
pub(crate) struct ArrivalModel {
    /// Storage S per unknown (0 on the others) [m³/Pa].
    storage: Vec<f64>,
    /// f = b − K u(t) [m³/s].
    drive: Vec<f64>,
    /// S-orthonormal basis vectors [Pa·√(Pa/m³)]: the first `rank` are in use, the rest are
    /// kept for the next steps (no fresh allocation per step).
    basis: Vec<Vec<f64>>,
    /// Basis vectors in use.
    rank: usize,
    /// H = Vᵀ K V, row-major k × k [1/s].
    reduced: Vec<f64>,
    /// g = Vᵀ f [√(Pa/m³)·m³/s].
    projected_drive: Vec<f64>,
}

impl ArrivalModel {
    /// An empty model for systems of `n` rows.
    pub(crate) fn new(n: usize) -> Self {
        ArrivalModel {
            storage: vec![0.0; n],
            drive: vec![0.0; n],
            basis: Vec::new(),
            rank: 0,
            reduced: Vec::new(),
            projected_drive: Vec::new(),
        }
    }

    /// Starts a step: `storage` and `drive` (f) are filled in by `fill(storage, drive)`; the
    /// basis is emptied.
    pub(crate) fn reset(&mut self, fill: impl FnOnce(&mut [f64], &mut [f64])) {
        fill(&mut self.storage, &mut self.drive);
        self.rank = 0;
        self.reduced.clear();
        self.projected_drive.clear();
    }

    /// Adds the solved `delta` = δ(s) at `s` = 1/Δt [1/s] to the basis, with K δ = f − s S δ
    /// (`product` is scratch).
    pub(crate) fn add_solved(&mut self, delta: &[f64], s: f64, product: &mut [f64]) {
        for (p, ((&f, &storage), &d)) in
            product.iter_mut().zip(self.drive.iter().zip(&self.storage).zip(delta))
        {
            *p = f - s * storage * d;
        }
        self.add_with_product(delta, product);
    }

    /// Adds S⁻¹ f to the basis (where δ(s) ≈ S⁻¹ f / s points for short steps):
    /// `direction` and `product` are scratch, `multiply(x, kx)` sets kx = K x.
    pub(crate) fn add_short_step_direction(
        &mut self,
        direction: &mut [f64],
        product: &mut [f64],
        multiply: impl FnOnce(&[f64], &mut [f64]),
    ) {
        for ((x, &f), &s) in direction.iter_mut().zip(&self.drive).zip(&self.storage) {
            *x = if s > 0.0 { f / s } else { 0.0 };
        }
        multiply(direction, product);
        self.add_with_product(direction, product);
    }

    /// Adds `x` (zero off the unknowns) to the basis given `product` = K x (nothing when the
    /// basis is full or x lies in its span): classical Gram–Schmidt twice in the S inner
    /// product, and the new row of H = Vᵀ K V from the product; four fused passes.
    pub(crate) fn add_with_product(&mut self, x: &[f64], product: &[f64]) {
        let k = self.rank;
        if k >= MAX_BASIS {
            return;
        }
        if self.basis.len() == k {
            self.basis.push(vec![0.0; x.len()]);
        }
        let (used, rest) = self.basis.split_at_mut(k);
        let w = &mut rest[0];
        // Pass 1: α = Vᵀ S x, Vᵀ K x, xᵀ S x and xᵀ K x.
        let (mut alpha, mut vkx) = ([0.0; MAX_BASIS], [0.0; MAX_BASIS]);
        let (mut size, mut xkx) = (0.0, 0.0);
        for i in 0..x.len() {
            let (sx, p) = (self.storage[i] * x[i], product[i]);
            for (j, v) in used.iter().enumerate() {
                alpha[j] += v[i] * sx;
                vkx[j] += v[i] * p;
            }
            size += x[i] * sx;
            xkx += x[i] * p;
        }
        let size = size.sqrt();
        if !(size.is_finite() && size > 0.0) {
            return;
        }
        // Pass 2: w = x − V α and the second α' = Vᵀ S w; pass 3: w −= V α', β² = wᵀ S w, wᵀ f.
        let mut again = [0.0; MAX_BASIS];
        for i in 0..x.len() {
            let mut wi = x[i];
            for (j, v) in used.iter().enumerate() {
                wi -= alpha[j] * v[i];
            }
            w[i] = wi;
            let swi = self.storage[i] * wi;
            for (j, v) in used.iter().enumerate() {
                again[j] += v[i] * swi;
            }
        }
        let (mut beta, mut g) = (0.0, 0.0);
        for i in 0..x.len() {
            let mut wi = w[i];
            for (j, v) in used.iter().enumerate() {
                wi -= again[j] * v[i];
            }
            w[i] = wi;
            beta += self.storage[i] * wi * wi;
            g += wi * self.drive[i];
        }
        let beta = beta.sqrt();
        if beta.is_nan() || beta <= IN_SPAN * size {
            return;
        }
        // Pass 4: normalise.
        w.iter_mut().for_each(|w| *w /= beta);
        for j in 0..k {
            alpha[j] += again[j];
        }
        let h = |i: usize, j: usize| self.reduced[i * k + j];
        // v_iᵀ K w with w = (x − Σ α_j v_j)/β, and wᵀ K w.
        let column: Vec<f64> = (0..k)
            .map(|i| (vkx[i] - (0..k).map(|j| alpha[j] * h(i, j)).sum::<f64>()) / beta)
            .collect();
        let quadratic: f64 =
            (0..k).map(|i| (0..k).map(|j| alpha[i] * alpha[j] * h(i, j)).sum::<f64>()).sum();
        let cross: f64 = (0..k).map(|j| alpha[j] * vkx[j]).sum();
        let corner = (xkx - 2.0 * cross + quadratic) / (beta * beta);
        self.grow(column, corner, g / beta);
    }

    /// Takes the basis vector after the used ones in, with its column of H, its diagonal entry
    /// and its g.
    fn grow(&mut self, column: Vec<f64>, corner: f64, g: f64) {
        let k = self.rank;
        let mut grown = vec![0.0; (k + 1) * (k + 1)];
        for i in 0..k {
            grown[i * (k + 1)..i * (k + 1) + k].copy_from_slice(&self.reduced[i * k..i * k + k]);
            grown[i * (k + 1) + k] = column[i];
            grown[k * (k + 1) + i] = column[i];
        }
        grown[k * (k + 1) + k] = corner;
        self.reduced = grown;
        self.projected_drive.push(g);
        self.rank += 1;
    }

    /// The coefficients c(s) of δ(s) ≈ V c, or None when (s I + H) is not positive definite
    /// (a model spoiled by loose solves).
    pub(crate) fn coefficients(&self, s: f64) -> Option<Vec<f64>> {
        let k = self.rank;
        let a = Mat::<f64>::from_fn(k, k, |i, j| {
            // The symmetric part of H (loose solves leave it a little asymmetric).
            0.5 * (self.reduced[i * k + j] + self.reduced[j * k + i]) + if i == j { s } else { 0.0 }
        });
        let llt = a.llt(Side::Lower).ok()?;
        let c = llt.solve(Mat::<f64>::from_fn(k, 1, |i, _| self.projected_drive[i]));
        let c: Vec<f64> = (0..k).map(|i| c[(i, 0)]).collect();
        c.iter().all(|c| c.is_finite()).then_some(c)
    }

    /// δ_i of the model with coefficients `c`.
    pub(crate) fn change(&self, c: &[f64], i: usize) -> f64 {
        self.basis[..self.rank].iter().zip(c).map(|(v, c)| v[i] * c).sum()
    }
}

/// The root of `y(x)` (ln φ against ln Δt of the model) by secant steps from `x0` and `x1`,
/// to |y| ≤ 1e-13 within 30 steps; None when it does not get there.
pub(crate) fn model_root(y: impl Fn(f64) -> Option<f64>, x0: f64, x1: f64) -> Option<f64> {
    let (mut xa, mut ya) = (x0, y(x0)?);
    let mut xb = x1;
    for _ in 0..30 {
        let yb = y(xb)?;
        if !yb.is_finite() {
            return None;
        }
        if yb.abs() <= 1e-13 {
            return Some(xb);
        }
        let slope = (yb - ya) / (xb - xa);
        if !(slope.is_finite() && slope > 0.0) {
            return None;
        }
        (xa, ya) = (xb, yb);
        xb -= yb / slope;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense shifted family (s S + K) δ = f with a 3×3 K: with three solved shifts the
    /// model is exact everywhere; with one it is exact at its shift only.
    #[test]
    fn the_model_is_exact_at_solved_shifts_and_in_a_full_basis() {
        let storage = [2.0, 1.0, 0.5];
        let k = [[3.0, -1.0, 0.0], [-1.0, 2.5, -1.0], [0.0, -1.0, 1.5]];
        let f = [1.0, 0.0, 0.2];
        let solve = |s: f64| -> Vec<f64> {
            let a = Mat::<f64>::from_fn(3, 3, |i, j| {
                k[i][j] + if i == j { s * storage[i] } else { 0.0 }
            });
            let x = a.llt(Side::Lower).unwrap().solve(Mat::<f64>::from_fn(3, 1, |i, _| f[i]));
            (0..3).map(|i| x[(i, 0)]).collect()
        };
        let mut model = ArrivalModel::new(3);
        model.reset(|s, d| {
            s.copy_from_slice(&storage);
            d.copy_from_slice(&f);
        });
        let mut scratch = vec![0.0; 3];
        model.add_solved(&solve(2.0), 2.0, &mut scratch);
        let at = |model: &ArrivalModel, s: f64| {
            let c = model.coefficients(s).unwrap();
            (0..3).map(|i| model.change(&c, i)).collect::<Vec<f64>>()
        };
        for (a, b) in at(&model, 2.0).iter().zip(solve(2.0)) {
            assert!((a - b).abs() < 1e-14, "{a} vs {b}");
        }
        let off: f64 = at(&model, 0.3).iter().zip(solve(0.3)).map(|(a, b)| (a - b).abs()).sum();
        assert!(off > 1e-6, "one vector cannot be exact elsewhere: {off:e}");
        model.add_solved(&solve(0.5), 0.5, &mut scratch);
        model.add_solved(&solve(7.0), 7.0, &mut scratch);
        for s in [0.1, 0.3, 1.0, 20.0] {
            for (a, b) in at(&model, s).iter().zip(solve(s)) {
                assert!((a - b).abs() < 1e-12, "s = {s}: {a} vs {b}");
            }
        }
        // A fourth solve lies in the span: nothing is added.
        model.add_solved(&solve(3.0), 3.0, &mut scratch);
        assert_eq!(model.rank, 3);
    }

    /// The secant root finder finds ln x = ln 2 of y = ln(x²/4) in ln x.
    #[test]
    fn model_root_finds_the_root() {
        let y = |x: f64| Some(2.0 * x - 4f64.ln());
        let root = model_root(y, 0.0, 0.1).unwrap();
        assert!((root - 2f64.ln()).abs() < 1e-12);
        assert!(model_root(|x: f64| Some(-x), 0.0, 1.0).is_none());
    }
}
