//! Deformable lattice mechanics (SPEC §3.4 item 3; seed L600–606, L684): grains at the corners
//! of the L×L pore lattice, one Hertzian spring across each throat, and the quasi-static balance
//! of pressure and contact forces, solved by Newton's method with faer's sparse Cholesky
//! (symbolic factorisation once, numeric per iteration, `Par::Seq`: the same bits on any pool).
//! Throat apertures follow the springs' contraction. Model and verification:
//! `docs/pore-network.md`, "Deformable lattice".

use crate::implicit_pressure::symbolic_cholesky;
use crate::{Error, Network, SquareLattice};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymmetricOrdering};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use seep_core::{Allowed, require};
use std::f64::consts::FRAC_1_SQRT_2;

/// L606: the default regularising cohesion κ, as a fraction of the initial Hertz stiffness [-].
pub const DEFAULT_COHESION: f64 = 1e-6;
/// Newton's method stops at ‖R‖∞ ≤ this × S, the force level of the problem: S = max(f(h0),
/// the largest single pressure push |Δp|a²/√2, the largest contact force |f(h)| at the state
/// tested). R's rounding is relative to S, which f(h0) ∝ ε0^{3/2} alone can fall far below [-].
pub const MECHANICS_TOLERANCE: f64 = 1e-10;
/// Newton iterations allowed per solve unless [`LatticeMechanics::set_max_iterations`] is used.
pub const MECHANICS_MAX_ITERATIONS: usize = 50;

/// A held grain direction (no unknown) and a stored entry a wall spring does not have.
const WALL: u32 = u32::MAX;

/// How the right and top platens are held.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Confinement {
    /// Both platens fixed: the sample keeps its size.
    RigidBox,
    /// Each platen carries a constant force equal to its initial reaction, (L−1)·f(h0), so the
    /// sample expands or compacts under a constant confining stress.
    ConstantStress,
}

/// The physical parameters of the deformable lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MechanicsParameters {
    /// Constrained modulus E* of the grain material (L604) [Pa].
    pub constrained_modulus: f64,
    /// Prestrain ε0 = h0/2a ∈ (0, 1): every spring starts compressed by h0 (L600) [-].
    pub prestrain: f64,
    /// Regularising cohesion κ ∈ (0, 1): a linear spring κK0·h, K0 = 2E*√(R*h0), in parallel
    /// with the Hertz contact (L606; [`DEFAULT_COHESION`]) [-].
    pub cohesion: f64,
    /// How the platens are held.
    pub confinement: Confinement,
}

/// What one [`LatticeMechanics::solve`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MechanicsSolve {
    /// Newton iterations (numeric factorisations) [-].
    pub iterations: usize,
    /// ‖Kδ − b‖₂/‖b‖₂ of the last linear solve Kδ = b (0 without one) [-].
    pub linear_residual: f64,
    /// ‖R‖∞/S at the balanced state, S the force level of [`MECHANICS_TOLERANCE`] (the same
    /// scale as the test) [-].
    pub balance_residual: f64,
    /// Springs that opened (h ≤ 0) in this solve [-].
    pub newly_opened: usize,
    /// Open springs after the solve [-].
    pub open: usize,
}

/// L604 with L606's regularisation: f(h) = c·max(h, 0)^{3/2} + κK0·h, c = (4/3)E*√R*, whose
/// tangent 2E*√(R*h) + κK0 is the report's K plus the cohesion: continuous, ≥ κK0 > 0.
#[derive(Debug, Clone, Copy)]
struct ContactLaw {
    hertz: f64,
    cohesive: f64,
}

impl ContactLaw {
    fn force(self, h: f64) -> f64 {
        let c = h.max(0.0);
        self.hertz * c * c.sqrt() + self.cohesive * h
    }
    fn stiffness(self, h: f64) -> f64 {
        1.5 * self.hertz * h.max(0.0).sqrt() + self.cohesive
    }
    /// The point of the law at `force`: h = f⁻¹(force) and the tangent f'(h). For f > 0,
    /// x = √h solves φ(x) = c x³ + κK0 x² − f = 0, φ convex and increasing: Newton's method
    /// from above the root falls monotonically to it and stops when it no longer falls (at the
    /// last float); from below, one step lands above it. It starts at `above` when that is a
    /// contraction (a Newton step's h, at most one or two steps from the root), else at
    /// min((f/c)^{1/3}, (f/κK0)^{1/2}), which is above.
    fn on_law(self, force: f64, above: f64) -> (f64, f64) {
        let (c, k) = (self.hertz, self.cohesive);
        if force <= 0.0 {
            return (force / k, k);
        }
        if force.is_nan() || force == f64::INFINITY {
            return (f64::NAN, f64::NAN);
        }
        let phi = |x: f64| ((c * x + k) * x * x - force, (3.0 * c * x + 2.0 * k) * x);
        let mut x = if above > 0.0 && above < f64::INFINITY {
            above.sqrt()
        } else {
            (force / c).cbrt().min((force / k).sqrt())
        };
        let (mut value, mut slope) = phi(x);
        if value < 0.0 {
            x -= value / slope;
            (value, slope) = phi(x);
        }
        loop {
            let next = x - value / slope;
            if value <= 0.0 || next >= x || next <= 0.0 {
                return (x * x, 1.5 * c * x + k);
            }
            x = next;
            (value, slope) = phi(x);
        }
    }
}

/// L604 integrated: Δr = −Δh(1−ε)/[2√(1+(1−ε)²)], ε = h/2a, is the exact differential of
/// r = a√(1+s²), s = 1 − h/2a, so r(h) − r(h0) needs no time integration (and has no drift).
fn aperture_shift(pore_size: f64, h0: f64, h: f64) -> f64 {
    let s = |h: f64| 1.0 - h / (2.0 * pore_size);
    pore_size * ((1.0 + s(h) * s(h)).sqrt() - (1.0 + s(h0) * s(h0)).sqrt())
}

/// The unknown that moves grain (i, j) along `axis` (0 = x, 1 = y), [`WALL`] where it is held:
/// the interior grains (1..L−1)² one per axis, then (with platens) the right and top platens.
fn dof(l: usize, platens: bool, axis: usize, i: usize, j: usize) -> u32 {
    let (along, across, m) = if axis == 0 { (i, j, l - 1) } else { (j, i, l - 1) };
    if along == 0 || across == 0 || across == l {
        WALL
    } else if along == l {
        if platens { (2 * m * m + axis) as u32 } else { WALL }
    } else {
        (axis * m * m + (j - 1) * m + i - 1) as u32
    }
}

fn at(u: &[f64], d: u32) -> f64 {
    if d == WALL { 0.0 } else { u[d as usize] }
}

/// max(m, |v|), NaN if v is NaN (so that a NaN residual is never taken for a small one).
fn max_abs(m: f64, v: f64) -> f64 {
    if v.abs() > m || v.is_nan() { v.abs() } else { m }
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// The grains and springs of a square lattice and their balanced state.
///
/// Grain (I, J), I, J ∈ [0, L], sits at ((2I−1)a, (2J−1)a); the horizontal throat
/// (i, j)–(i+1, j) is crossed by the vertical spring (i+1, j)–(i+1, j+1) and the vertical throat
/// (i, j)–(i, j+1) by the horizontal spring (i, j+1)–(i+1, j+1), so springs carry the throat's
/// index. Springs are axis-aligned: the x balance holds horizontal springs only, the y balance
/// vertical ones (one SPD system holds both).
///
/// ```
/// use pore_network::{Confinement, Injection, LatticeMechanics, MechanicsParameters, SquareLattice};
/// let lattice = SquareLattice::report(8, 0.5, Injection::Centre);
/// let params = MechanicsParameters {
///     constrained_modulus: 1e8, prestrain: 0.05, cohesion: pore_network::DEFAULT_COHESION,
///     confinement: Confinement::ConstantStress,
/// };
/// let mut mech = LatticeMechanics::new(&lattice, &lattice.build(1)?, params)?;
/// let solve = mech.solve(0, &vec![1e5; 64])?;
/// assert!(solve.balance_residual <= pore_network::MECHANICS_TOLERANCE && solve.open == 0);
/// # Ok::<(), pore_network::Error>(())
/// ```
pub struct LatticeMechanics {
    size: usize,
    pore_size: f64,
    h0: f64,
    law: ContactLaw,
    platens: bool,
    /// Per spring, the unknowns of its lower (left) and upper (right) grain along the spring:
    /// h = h0 − (u[upper] − u[lower]).
    ends: Vec<[u32; 2]>,
    /// Per spring, the stored entries its stiffness adds to: the two diagonals and the
    /// off-diagonal ([`WALL`] where an end is held).
    slots: Vec<[u32; 3]>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// The upper triangle of the tangent stiffness, column by column.
    values: Vec<f64>,
    symbolic: SymbolicCholesky<usize>,
    factor: Vec<f64>,
    work: MemBuffer,
    /// The platen loads per unknown (zero elsewhere) [N].
    external: Vec<f64>,
    initial_aperture: Vec<f64>,
    displacement: Vec<f64>,
    contraction: Vec<f64>,
    aperture: Vec<f64>,
    max_iterations: usize,
}

impl LatticeMechanics {
    /// The prestressed lattice (every h = h0, no displacement) of `network`, which must have
    /// the shape `lattice.build(..)` gives (L² pores at (2a i, 2a j), its 2L(L−1) throats).
    pub fn new(
        lattice: &SquareLattice,
        network: &Network,
        params: MechanicsParameters,
    ) -> Result<Self, Error> {
        let e =
            require("constrained_modulus", params.constrained_modulus, "Pa", Allowed::POSITIVE)?;
        let eps0 = require("prestrain", params.prestrain, "-", Allowed::open(0.0, 1.0))?;
        let kappa = require("cohesion", params.cohesion, "-", Allowed::open(0.0, 1.0))?;
        let a = require("pore_size", lattice.pore_size, "m", Allowed::POSITIVE)?;
        let l = lattice.size;
        let (pores, throats) = (network.pore_count(), network.throat_count());
        if !(2..=40_000).contains(&l) || pores != l * l || throats != 2 * l * (l - 1) {
            let why = format!("{pores} pores, {throats} throats: not a lattice of L = {l}");
            return Err(Error::field("pores.x", why));
        }
        let data = network.data();
        for p in 0..pores {
            let (x, y) = (2.0 * a * (p % l) as f64, 2.0 * a * (p / l) as f64);
            if (data.pore_x[p] - x).abs().max((data.pore_y[p] - y).abs()) > 1e-9 * a {
                return Err(Error::at("pores.x", p, format!("not at ({x:e}, {y:e}) m")));
            }
        }
        let h0 = 2.0 * a * eps0;
        let law = ContactLaw {
            hertz: 4.0 / 3.0 * e * (a / 2.0).sqrt(),
            cohesive: kappa * 2.0 * e * (a / 2.0 * h0).sqrt(),
        };
        let (f0, k) = (law.force(h0), law.cohesive);
        if !(f0.is_finite() && f0 > 0.0 && k > 0.0) {
            let why = format!("f(h0) = {f0:e} N, κK0 = {k:e} N/m: need both finite and > 0");
            return Err(Error::field("constrained_modulus", why));
        }
        let platens = params.confinement == Confinement::ConstantStress;
        let d = |axis, i, j| dof(l, platens, axis, i, j);
        let mut ends = Vec::with_capacity(throats);
        for t in 0..throats {
            let (vertical, p) = match t.checked_sub(l * (l - 1)) {
                None => (false, t / (l - 1) * l + t % (l - 1)),
                Some(v) => (true, v),
            };
            let q = if vertical { p + l } else { p + 1 };
            if network.throat_pores(t) != (p, q) {
                return Err(Error::at("throats.pore1", t, format!("does not join pores {p}, {q}")));
            }
            let (i, j) = (p % l, p / l);
            ends.push(if vertical {
                [d(0, i, j + 1), d(0, i + 1, j + 1)]
            } else {
                [d(1, i + 1, j), d(1, i + 1, j + 1)]
            });
        }
        // The upper triangle's pattern, (column, row) sorted: the diagonal and every spring
        // between two unknowns. The unknowns form disjoint chains (a row's x, a column's y)
        // numbered from one end, the platens last, so the natural order has no fill: no
        // fill-reducing ordering (whose permutation faer would redo at every factorisation).
        let n = 2 * (l - 1) * (l - 1) + if platens { 2 } else { 0 };
        let mut entries: Vec<(u32, u32)> = (0..n as u32).map(|k| (k, k)).collect();
        entries
            .extend(ends.iter().filter(|e| !e.contains(&WALL)).map(|&[a, b]| (a.max(b), a.min(b))));
        entries.sort_unstable();
        entries.dedup();
        let mut col_ptr = vec![0; n + 1];
        entries.iter().for_each(|&(c, _)| col_ptr[c as usize + 1] += 1);
        (0..n).for_each(|c| col_ptr[c + 1] += col_ptr[c]);
        let row_idx: Vec<usize> = entries.iter().map(|&(_, r)| r as usize).collect();
        let slot = |a: u32, b: u32| match (a.max(b), a.min(b)) {
            (WALL, _) => WALL,
            column_row => entries.binary_search(&column_row).unwrap() as u32,
        };
        let slots = ends.iter().map(|&[a, b]| [slot(a, a), slot(b, b), slot(a, b)]).collect();
        let (symbolic, work) =
            symbolic_cholesky(n, &col_ptr, &row_idx, Side::Upper, SymmetricOrdering::Identity)?;
        let mut mech = LatticeMechanics {
            size: l,
            pore_size: a,
            h0,
            law,
            platens,
            ends,
            slots,
            values: vec![0.0; row_idx.len()],
            factor: vec![0.0; symbolic.len_val()],
            col_ptr,
            row_idx,
            symbolic,
            work,
            external: vec![0.0; n],
            initial_aperture: data.throat_aperture.clone(),
            displacement: vec![0.0; n],
            contraction: vec![h0; throats],
            aperture: data.throat_aperture.clone(),
            max_iterations: MECHANICS_MAX_ITERATIONS,
        };
        // The platen loads balance the platens' reactions in the prestressed state.
        let mut reaction = vec![0.0; n];
        mech.residual(&vec![0.0; n], &vec![0.0; n], &mut reaction);
        mech.external = reaction.iter().map(|r| -r).collect();
        Ok(mech)
    }

    /// Newton iterations allowed per solve ([`MECHANICS_MAX_ITERATIONS`]).
    pub fn set_max_iterations(&mut self, iterations: usize) {
        self.max_iterations = iterations;
    }

    /// Balances the lattice under `excess_pressure` Δp = p − p0 per pore (finite, one per
    /// pore) [Pa], from the current state, by Newton's method on R(u) = F_platen + F_p + Σ f_c
    /// = 0 to [`MECHANICS_TOLERANCE`] (relative to the force level S). The first iteration
    /// from h(t) is the report's f_c ← f_c + KΔh (L602). Each later one linearises every
    /// spring at the force the last step predicted for it, f + KΔh, put back on the law at
    /// h = f⁻¹(f + KΔh), not at the spring's new h (Newton's method on the balance and the
    /// law h = f⁻¹(f) together): an open spring's law is then linear and the step of a segment
    /// held only by the cohesion is not 1/κ too long. No line search is needed: every chain
    /// of springs converges monotonically (`docs/pore-network.md`, "Deformable lattice").
    /// On an error the state is unchanged.
    pub fn solve(&mut self, step: usize, excess_pressure: &[f64]) -> Result<MechanicsSolve, Error> {
        let (l, n) = (self.size, self.displacement.len());
        if excess_pressure.len() != l * l {
            let why = format!("{} values for {} pores", excess_pressure.len(), l * l);
            return Err(Error::field("excess_pressure", why));
        }
        if let Some((k, p)) = excess_pressure.iter().enumerate().find(|(_, p)| !p.is_finite()) {
            return Err(Error::at("excess_pressure", k, format!("{p} Pa is not finite")));
        }
        // L602: pore (i, j) pushes its four corner grains with Δp·A_p at 45°, A_p = a².
        let mut forces = self.external.clone();
        let component = FRAC_1_SQRT_2 * self.pore_size * self.pore_size;
        for (k, &dp) in excess_pressure.iter().enumerate() {
            for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                for (axis, corner) in [(0, di), (1, dj)] {
                    let d = dof(l, self.platens, axis, k % l + di, k / l + dj);
                    if d != WALL {
                        forces[d as usize] += if corner == 1 { dp } else { -dp } * component;
                    }
                }
            }
        }
        // The force level of the problem: the largest of f(h0), of a single push and of the
        // contact forces at the state tested. The balance test is relative to it.
        let largest_push = excess_pressure.iter().fold(0.0, |m: f64, p| m.max(p.abs())) * component;
        let floor = self.law.force(self.h0).max(largest_push);
        let (law, springs) = (self.law, self.ends.len());
        let mut u = self.displacement.clone();
        // Each spring's point on its law, (η, f(η)), and the tangent f'(η) there: at the start
        // η = h(u); after a Newton step, the step's linear force and η = f⁻¹ of it.
        let mut eta: Vec<f64> = self.ends.iter().map(|&e| self.spring(&u, e)).collect();
        let mut force: Vec<f64> = eta.iter().map(|&h| law.force(h)).collect();
        let mut tangent: Vec<f64> = eta.iter().map(|&h| law.stiffness(h)).collect();
        // R(u) and the step's right-hand side R_f + Bᵀ k (h(u) − η), R_f with the forces f
        // (the same at the start).
        let (mut r, mut rhs) = (vec![0.0; n], vec![0.0; n]);
        let (mut norm, largest) = self.load(&forces, |t| force[t], &mut r);
        rhs.copy_from_slice(&r);
        let mut scale = floor.max(largest);
        norm /= scale;
        let (mut delta, mut kd) = (vec![0.0; n], vec![0.0; n]);
        let (mut iterations, mut linear_residual) = (0, 0.0);
        while norm.is_nan() || norm > MECHANICS_TOLERANCE {
            if iterations == self.max_iterations || !norm.is_finite() {
                return Err(Error::LinearSolve {
                    step,
                    reason: format!(
                        "Newton's method: balance residual {norm:e} of the force scale {scale:e} \
                         N after {iterations} iterations (tolerance {MECHANICS_TOLERANCE:e})"
                    ),
                });
            }
            self.assemble_tangents(&tangent);
            delta.copy_from_slice(&rhs);
            let matrix = SparseColMatRef::new(
                SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx),
                &self.values,
            );
            self.symbolic
                .factorize_numeric_llt::<f64>(
                    &mut self.factor,
                    matrix,
                    Side::Upper,
                    Default::default(),
                    Par::Seq,
                    MemStack::new(&mut self.work),
                    Default::default(),
                )
                .map_err(|e| Error::LinearSolve { step, reason: format!("{e:?}") })?
                .solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(&mut delta, n, 1),
                    Par::Seq,
                    MemStack::new(&mut self.work),
                );
            self.multiply(&delta, &mut kd);
            kd.iter_mut().zip(&rhs).for_each(|(k, r)| *k -= r);
            linear_residual = dot(&kd, &kd).sqrt() / dot(&rhs, &rhs).sqrt();
            u.iter_mut().zip(&delta).for_each(|(u, d)| *u += d);
            // Each spring back on its law at the step's force k(h − η) + f, not at its h; in
            // the same pass R(u) and the next right-hand side.
            r.copy_from_slice(&forces);
            rhs.copy_from_slice(&forces);
            let mut largest = 0.0f64;
            for t in 0..springs {
                let [lower, upper] = self.ends[t];
                let h = self.spring(&u, [lower, upper]);
                let f = law.force(h);
                largest = max_abs(largest, f);
                force[t] += tangent[t] * (h - eta[t]);
                (eta[t], tangent[t]) = law.on_law(force[t], h);
                let predicted = force[t] + tangent[t] * (h - eta[t]);
                if lower != WALL {
                    r[lower as usize] -= f;
                    rhs[lower as usize] -= predicted;
                }
                if upper != WALL {
                    r[upper as usize] += f;
                    rhs[upper as usize] += predicted;
                }
            }
            scale = floor.max(largest);
            norm = r.iter().fold(0.0, |m, &v| max_abs(m, v)) / scale;
            iterations += 1;
        }
        let (contraction, aperture) = self
            .springs_at(&u)
            .map_err(|(t, why)| Error::at("throats.aperture", t, format!("step {step}: {why}")))?;
        let newly_opened =
            (0..contraction.len()).filter(|&t| contraction[t] <= 0.0 && !self.is_open(t)).count();
        (self.displacement, self.contraction, self.aperture) = (u, contraction, aperture);
        let open = self.open_count();
        Ok(MechanicsSolve {
            iterations,
            linear_residual,
            balance_residual: norm,
            newly_opened,
            open,
        })
    }

    /// The contraction h = h0 − (u[upper] − u[lower]) of the spring with these `ends` [m].
    fn spring(&self, u: &[f64], [lower, upper]: [u32; 2]) -> f64 {
        self.h0 - (at(u, upper) - at(u, lower))
    }

    /// R(u) = `forces` + Σ contact forces per unknown into `r`; returns ‖R‖∞ [N].
    fn residual(&self, u: &[f64], forces: &[f64], r: &mut [f64]) -> f64 {
        self.load(forces, |t| self.law.force(self.spring(u, self.ends[t])), r).0
    }

    /// `forces` + Σ (`spring_force`(t) per spring t) per unknown into `r`; returns ‖r‖∞ and
    /// the largest |spring force| [N].
    fn load(
        &self,
        forces: &[f64],
        spring_force: impl Fn(usize) -> f64,
        r: &mut [f64],
    ) -> (f64, f64) {
        r.copy_from_slice(forces);
        let mut largest = 0.0f64;
        for (t, &[lower, upper]) in self.ends.iter().enumerate() {
            let f = spring_force(t);
            largest = max_abs(largest, f);
            if lower != WALL {
                r[lower as usize] -= f;
            }
            if upper != WALL {
                r[upper as usize] += f;
            }
        }
        (r.iter().fold(0.0, |m, &v| max_abs(m, v)), largest)
    }

    /// The tangent stiffness K = −∂R/∂u at `u` into `values`.
    #[cfg(test)]
    fn assemble(&mut self, u: &[f64]) {
        let k: Vec<f64> =
            self.ends.iter().map(|&e| self.law.stiffness(self.spring(u, e))).collect();
        self.assemble_tangents(&k);
    }

    /// The stiffness matrix of the spring stiffnesses `tangent` into `values`.
    fn assemble_tangents(&mut self, tangent: &[f64]) {
        self.values.fill(0.0);
        for (&k, slots) in tangent.iter().zip(&self.slots) {
            for (&s, k) in slots.iter().zip([k, k, -k]) {
                if s != WALL {
                    self.values[s as usize] += k;
                }
            }
        }
    }

    /// y = K x for the upper triangle in `values`.
    fn multiply(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        for c in 0..x.len() {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                let (r, v) = (self.row_idx[k], self.values[k]);
                y[r] += v * x[c];
                if r != c {
                    y[c] += v * x[r];
                }
            }
        }
    }

    /// The contraction and aperture of every spring at `u`, or the first throat whose aperture
    /// would be ≤ 0 or whose spring is compressed to h ≥ 2a (grains through each other, where
    /// L604's aperture law turns back), and why.
    fn springs_at(&self, u: &[f64]) -> Result<(Vec<f64>, Vec<f64>), (usize, String)> {
        let h: Vec<f64> = self.ends.iter().map(|&ends| self.spring(u, ends)).collect();
        let mut r = self.initial_aperture.clone();
        for (t, r) in r.iter_mut().enumerate() {
            *r += aperture_shift(self.pore_size, self.h0, h[t]);
            if h[t] >= 2.0 * self.pore_size {
                return Err((t, format!("its spring is compressed to h = {:e} m ≥ 2a", h[t])));
            }
            if *r <= 0.0 {
                return Err((t, format!("it closes to r = {r:e} m")));
            }
        }
        Ok((h, r))
    }

    /// Throat apertures r per throat (L604) [m].
    pub fn apertures(&self) -> &[f64] {
        &self.aperture
    }

    /// Spring contraction h per throat (h0 at the start, ≤ 0 when open) [m].
    pub fn contraction(&self) -> &[f64] {
        &self.contraction
    }

    /// Whether the spring across `throat` is open (h ≤ 0; L604 "removed", it carries only the
    /// cohesive tension).
    pub fn is_open(&self, throat: usize) -> bool {
        self.contraction[throat] <= 0.0
    }

    /// How many springs are open.
    pub fn open_count(&self) -> usize {
        self.contraction.iter().filter(|&&h| h <= 0.0).count()
    }

    /// Grain displacements [u_x, u_y], grain (I, J) at index J·(L+1) + I, zero along a held
    /// direction [m].
    pub fn displacement(&self) -> Vec<[f64; 2]> {
        let (l, u) = (self.size, &self.displacement);
        let grain = |k: usize| {
            [0, 1].map(|axis| at(u, dof(l, self.platens, axis, k % (l + 1), k / (l + 1))))
        };
        (0..(l + 1) * (l + 1)).map(grain).collect()
    }

    /// The state for a checkpoint: the displacement of every unknown (the interior grains'
    /// x, then their y, then under constant stress the right and top platens) [m].
    pub fn state(&self) -> &[f64] {
        &self.displacement
    }

    /// Restores a [`LatticeMechanics::state`] of a lattice with the same network and parameters.
    pub fn restore(&mut self, state: &[f64]) -> Result<(), Error> {
        if state.len() != self.displacement.len() {
            let why = format!("{} values for {} unknowns", state.len(), self.displacement.len());
            return Err(Error::field("state", why));
        }
        if let Some((k, v)) = state.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::at("state", k, format!("{v} m is not finite")));
        }
        let (h, r) = self
            .springs_at(state)
            .map_err(|(t, why)| Error::at("throats.aperture", t, format!("restored: {why}")))?;
        (self.displacement, self.contraction, self.aperture) = (state.to_vec(), h, r);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Injection;
    use proptest::prelude::*;
    use std::f64::consts::SQRT_2;

    fn params(confinement: Confinement, cohesion: f64) -> MechanicsParameters {
        MechanicsParameters { constrained_modulus: 1e8, prestrain: 0.05, cohesion, confinement }
    }

    fn mechanics(l: usize, confinement: Confinement, cohesion: f64) -> LatticeMechanics {
        let lattice = SquareLattice::report(l, 0.5, Injection::Centre);
        LatticeMechanics::new(&lattice, &lattice.build(3).unwrap(), params(confinement, cohesion))
            .unwrap()
    }

    /// max |a − b| / scale.
    fn max_error(a: &[f64], b: &[f64], scale: f64) -> f64 {
        a.iter().zip(b).map(|(a, b)| (a - b).abs() / scale).fold(0.0, f64::max)
    }

    /// The root of `increasing`(x) = 0 in [lo, hi] by bisection down to adjacent floats.
    fn bisect(increasing: impl Fn(f64) -> f64, (mut lo, mut hi): (f64, f64)) -> f64 {
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return mid;
            }
            if increasing(mid) < 0.0 { lo = mid } else { hi = mid }
        }
    }

    /// f⁻¹(target) (f is strictly increasing; h0 ≫ the tests' |h| / 1e6).
    fn inverse(law: ContactLaw, target: f64, h0: f64) -> f64 {
        bisect(|h| law.force(h) - target, (-1e8 * h0, 1e3 * h0))
    }

    /// A chain of springs between fixed walls, `load[k]` on the grain between springs k and
    /// k+1: its balance f_k − f_{k+1} + load[k] = 0 makes the forces f_0 + c_k, c_k =
    /// Σ_{i<k} load[i], and the walls fix Σ(h_k − h0) = 0, increasing in f_0.
    fn chain(law: ContactLaw, h0: f64, load: &[f64]) -> Vec<f64> {
        let c: Vec<f64> = std::iter::once(0.0)
            .chain(load.iter().scan(0.0, |s, &f| Some(*s + f).inspect(|v| *s = *v)))
            .collect();
        let h = |f0: f64| c.iter().map(|c| inverse(law, f0 + c, h0)).collect::<Vec<_>>();
        let spread = c.iter().map(|c| c.abs()).sum::<f64>();
        let f0 = law.force(h0);
        let f0 = bisect(|f| h(f).iter().map(|h| h - h0).sum(), (f0 - spread, f0 + spread));
        // An open spring's force κK0·h is known to ε·f(h0), its h only to ε·f(h0)/(κK0): take
        // it from the compatibility instead (here the open springs of a chain share one force).
        let mut h = h(f0);
        let open: Vec<usize> = (0..h.len()).filter(|&k| h[k] <= 0.0).collect();
        assert!(open.iter().all(|&k| c[k] == c[open[0]]));
        let closed: f64 = h.iter().filter(|&&h| h > 0.0).map(|h| h - h0).sum();
        open.iter().for_each(|&k| h[k] = h0 - closed / open.len() as f64);
        h
    }

    /// The throats of the horizontal spring (I, J)–(I+1, J) and the vertical (I, J)–(I, J+1).
    fn horizontal(l: usize, i: usize, j: usize) -> usize {
        l * (l - 1) + (j - 1) * l + i
    }
    fn vertical(l: usize, i: usize, j: usize) -> usize {
        j * (l - 1) + i - 1
    }

    type Crack = (usize, usize, usize);

    fn crack_pressure(l: usize, (c, j0, j1): Crack, p: f64) -> Vec<f64> {
        let inside = |k: usize| k % l == c && (j0..=j1).contains(&(k / l));
        (0..l * l).map(|k| if inside(k) { p } else { 0.0 }).collect()
    }

    /// The contraction of every spring for pores (c, j0..=j1) at Δp = `p` in a rigid box: every
    /// row and column of springs is a chain between the walls, loaded only near the crack.
    fn crack_reference(mech: &LatticeMechanics, (c, j0, j1): Crack, p: f64) -> Vec<f64> {
        let (l, law, h0) = (mech.size, mech.law, mech.h0);
        let q = p * mech.pore_size * mech.pore_size * FRAC_1_SQRT_2;
        // Grain g of a chain (1..L−1) pushed by −q·n at `back` and +q·n at `ahead`.
        let load = |back: usize, ahead: usize, n: f64| -> Vec<f64> {
            (1..l).map(|g| n * q * ((g == ahead) as i32 - (g == back) as i32) as f64).collect()
        };
        let mut h = vec![h0; mech.contraction.len()];
        // Row J: crack pores (c, J−1) and (c, J) push grain c by −q and grain c+1 by +q each.
        for row in 1..l {
            let n = [row - 1, row].iter().filter(|j| (j0..=j1).contains(j)).count();
            for (i, hk) in chain(law, h0, &load(c, c + 1, n as f64)).into_iter().enumerate() {
                h[horizontal(l, i, row)] = hk;
            }
        }
        // Columns c and c+1: pore (c, j0) pushes grain (I, j0) by −q, pore (c, j1) grain
        // (I, j1+1) by +q; the grains between have two crack pores whose pushes cancel.
        for column in [c, c + 1] {
            for (j, hk) in chain(law, h0, &load(j0, j1 + 1, 1.0)).into_iter().enumerate() {
                h[vertical(l, column, j)] = hk;
            }
        }
        h
    }

    #[test]
    fn uniform_excess_pressure_strains_the_sample_uniformly() {
        // Constant stress, uniform Δp: at an interior grain the four pores' 45° pushes cancel; a
        // platen grain (L, J) has two pores inside, each pushing it outwards by A_pΔp/√2. Balance
        // at every grain makes a row's spring forces equal, and the platen's balance
        // (L−1)[f(h) + √2 A_pΔp] = (L−1) f(h0) gives f(h) = f(h0) − √2 A_pΔp; the same in y.
        // The grains then move linearly, u_x(I, J) = −I(h − h0), u_y(I, J) = −J(h − h0).
        let l = 12;
        let mut mech = mechanics(l, Confinement::ConstantStress, DEFAULT_COHESION);
        let (a, h0) = (mech.pore_size, mech.h0);
        let dp = 0.4 * mech.law.force(h0) / (SQRT_2 * a * a);
        let solve = mech.solve(0, &vec![dp; l * l]).unwrap();
        let h = inverse(mech.law, mech.law.force(h0) - SQRT_2 * a * a * dp, h0);
        assert!(h > 0.0 && h < 0.8 * h0);
        let error = max_error(mech.contraction(), &vec![h; mech.contraction().len()], h);
        let inside = |along: usize, across: usize| along > 0 && across > 0 && across < l;
        let (u, mut expected) = (mech.displacement().concat(), vec![]);
        for (i, j) in (0..(l + 1) * (l + 1)).map(|k| (k % (l + 1), k / (l + 1))) {
            expected.push(if inside(i, j) { -(i as f64) * (h - h0) } else { 0.0 });
            expected.push(if inside(j, i) { -(j as f64) * (h - h0) } else { 0.0 });
        }
        let u_error = max_error(&u, &expected, l as f64 * (h0 - h));
        assert!(error <= 1e-10 && u_error <= 1e-10, "{error:e} {u_error:e}");
        assert!(solve.balance_residual <= 1e-10 && solve.linear_residual < 1e-10, "{solve:?}");
        // A rigid box holds the sample: the interior pushes cancel and nothing moves.
        let mut rigid = mechanics(l, Confinement::RigidBox, DEFAULT_COHESION);
        rigid.solve(0, &vec![dp; l * l]).unwrap();
        assert!(max_error(&rigid.displacement().concat(), &vec![0.0; u.len()], h0) <= 1e-12);
    }

    #[test]
    fn a_pressurised_crack_in_a_rigid_box_matches_the_chain_solutions() {
        let (l, crack) = (9, (4, 2, 6));
        let mut mech = mechanics(l, Confinement::RigidBox, DEFAULT_COHESION);
        let (a, h0) = (mech.pore_size, mech.h0);
        let p = 0.5 * mech.law.force(h0) / (a * a);
        let solve = mech.solve(3, &crack_pressure(l, crack, p)).unwrap();
        let reference = crack_reference(&mech, crack, p);
        let r_reference: Vec<f64> = (0..reference.len())
            .map(|t| mech.initial_aperture[t] + aperture_shift(a, h0, reference[t]))
            .collect();
        let error = max_error(mech.contraction(), &reference, h0);
        let r_error = max_error(mech.apertures(), &r_reference, h0);
        assert!(error <= 1e-10 && r_error <= 1e-10, "{error:e} {r_error:e}");
        assert!(solve.balance_residual <= 1e-10 && solve.linear_residual < 1e-10, "{solve:?}");
        // The springs across the crack's own throats open, the rest of their rows compress.
        for (row, i) in (3..=6).flat_map(|row| (0..l).map(move |i| (row, i))) {
            let t = horizontal(l, i, row);
            assert_eq!(mech.apertures()[t] > mech.initial_aperture[t], i == 4, "{i} {row}");
            assert_eq!(mech.contraction()[t] < h0, i == 4);
        }
        // Mirror symmetry about the crack's column x = 8a and its middle row y = 8a.
        let h = mech.contraction();
        for (j, i) in (1..l).flat_map(|j| (0..l).map(move |i| (j, i))) {
            let mirrored = [
                (horizontal(l, i, j), horizontal(l, l - 1 - i, l - j)),
                (vertical(l, j, i), vertical(l, l - j, l - 1 - i)),
            ];
            assert!(mirrored.iter().all(|&(t, m)| (h[t] - h[m]).abs() <= 1e-12 * h0));
        }
        assert_eq!((solve.open, solve.newly_opened), (0, 0));
    }

    #[test]
    fn a_crack_in_tension_opens_its_springs_whatever_the_cohesion() {
        let (l, crack) = (9, (4, 2, 6));
        let [(stiff, s1), (soft, s2)] = [1e-6, 1e-8].map(|kappa| {
            let mut mech = mechanics(l, Confinement::RigidBox, kappa);
            let p = 2.0 * SQRT_2 * mech.law.force(mech.h0) / (mech.pore_size * mech.pore_size);
            let solve = mech.solve(0, &crack_pressure(l, crack, p)).unwrap();
            let reference = crack_reference(&mech, crack, p);
            let error = max_error(mech.contraction(), &reference, mech.h0);
            assert!(error <= 1e-10 && solve.iterations <= 8, "κ = {kappa}: {error:e} {solve:?}");
            assert_eq!(solve.open, reference.iter().filter(|&&h| h <= 0.0).count());
            (mech, solve)
        });
        assert!(s1.open >= 4 && s1.newly_opened == s1.open && s2.open == s1.open, "{s1:?} {s2:?}");
        // The open springs carry κK0·h instead of 0: that shifts the forces of their chains by
        // at most δf = κK0·max|h_open| and the closed springs' h by δf/K, K ≥ the least
        // closed stiffness; their apertures by less than δh/2 (|dr/dh| < 1/2).
        let h_open = stiff.contraction.iter().fold(0.0, |m: f64, &h| m.max(-h));
        let closed: Vec<usize> =
            (0..stiff.contraction.len()).filter(|&t| !stiff.is_open(t)).collect();
        let k_min = closed.iter().map(|&t| stiff.law.stiffness(stiff.contraction[t]));
        let bound = stiff.law.cohesive * h_open / k_min.fold(f64::INFINITY, f64::min);
        let change = |x: &[f64], y: &[f64]| {
            max_error(
                &closed.iter().map(|&t| x[t]).collect::<Vec<_>>(),
                &closed.iter().map(|&t| y[t]).collect::<Vec<_>>(),
                1.0,
            )
        };
        let dh = change(stiff.contraction(), soft.contraction());
        let dr = change(stiff.apertures(), soft.apertures());
        assert!(dh > 0.0 && dh <= bound && dr <= 0.5 * bound, "{dh:e} {dr:e} {bound:e}");
    }

    #[test]
    fn newton_returns_from_any_state_to_the_unique_balance() {
        // Π is strictly convex, so without load the only balance is the prestressed state,
        // reached from restored states with 15–65 of the 144 springs open, to the balance
        // tolerance: |δh| ≤ L·1e-10 f(h0)/K(h0) ≈ 6e-10 h0 along a chain of L = 9. Under
        // constant stress this takes 17–18 Newton iterations without the line search.
        let l = 9;
        for confinement in [Confinement::RigidBox, Confinement::ConstantStress] {
            for amplitude in [1.0, 3.0, 9.0] {
                let mut mech = mechanics(l, confinement, DEFAULT_COHESION);
                let u: Vec<f64> = (0..mech.state().len())
                    .map(|k| amplitude * mech.h0 * (1.7 * k as f64).sin())
                    .collect();
                mech.restore(&u).unwrap();
                assert!(mech.open_count() >= 15);
                let solve = mech.solve(1, &vec![0.0; l * l]).unwrap();
                let error = max_error(mech.contraction(), &vec![mech.h0; 2 * l * (l - 1)], mech.h0);
                assert!(error <= 1e-9 && solve.open == 0 && solve.iterations <= 12, "{solve:?}");
            }
        }
    }

    #[test]
    fn the_tangent_is_the_derivative_of_the_balance() {
        let mut mech = mechanics(4, Confinement::ConstantStress, DEFAULT_COHESION);
        let n = mech.displacement.len();
        // A state with springs in tension and in compression, and a direction.
        let u: Vec<f64> = (0..n).map(|k| 1.3 * mech.h0 * (1.7 * k as f64).sin()).collect();
        let v: Vec<f64> = (0..n).map(|k| (0.9 * k as f64).cos()).collect();
        assert!(mech.springs_at(&u).unwrap().0.iter().any(|&h| h < 0.0));
        // The natural order has no fill: the factor has the matrix's pattern.
        assert_eq!(mech.factor.len(), mech.values.len());
        mech.assemble(&u);
        let mut kv = vec![0.0; n];
        mech.multiply(&v, &mut kv);
        let eps = 1e-6 * mech.h0;
        let [plus, minus] = [eps, -eps].map(|s| {
            let shifted: Vec<f64> = u.iter().zip(&v).map(|(u, v)| u + s * v).collect();
            let mut r = vec![0.0; n];
            mech.residual(&shifted, &mech.external, &mut r);
            r
        });
        let fd: Vec<f64> = plus.iter().zip(&minus).map(|(p, m)| -(p - m) / (2.0 * eps)).collect();
        // Central differences at 1e-6 h0: truncation ~1e-12 and rounding ~1e-16/1e-6 of K.
        assert!(max_error(&fd, &kv, mech.law.stiffness(2.0 * mech.h0)) <= 1e-8);
    }

    #[test]
    fn the_aperture_state_function_integrates_the_reports_increment() {
        // L604: dr/dh = −(1 − ε)/[2√(1 + (1 − ε)²)], ε = h/2a; Simpson's rule from h0 to h
        // with 2000 intervals (error ~(h − h0)⁵/m⁴ · r⁽⁴⁾ ≪ 1e-14 a), then rounding.
        let (a, h0, m) = (0.1e-6, 0.01e-6, 2000);
        let rate =
            |h: f64| -(1.0 - h / (2.0 * a)) / (2.0 * (1.0 + (1.0 - h / (2.0 * a)).powi(2)).sqrt());
        for h in [-0.05e-6, 0.0, 0.004e-6, 0.03e-6] {
            let dx = (h - h0) / m as f64;
            let weight = |k: usize| if k == 0 || k == m { 1.0 } else { (2 + 2 * (k % 2)) as f64 };
            let simpson: f64 =
                (0..=m).map(|k| weight(k) * rate(h0 + k as f64 * dx)).sum::<f64>() * dx / 3.0;
            assert!((aperture_shift(a, h0, h) - simpson).abs() <= 1e-14 * a, "{h}");
        }
    }

    #[test]
    fn failures_leave_the_state_unchanged_and_restore_repeats_it() {
        let l = 6;
        let mut mech = mechanics(l, Confinement::ConstantStress, DEFAULT_COHESION);
        let unit = mech.law.force(mech.h0) / (mech.pore_size * mech.pore_size);
        // Suction: f(h) = 142 f(h0) puts h at 27 h0 > 2a.
        let e = mech.solve(7, &vec![-100.0 * unit; l * l]).unwrap_err().to_string();
        assert!(
            e.contains("throats.aperture") && e.contains("step 7") && e.contains("≥ 2a"),
            "{e}"
        );
        // Apertures from 0.1 r̄ (λ = 0.9) close at h ≈ 4 h0; −20 f(h0)/a² compresses to 9.4 h0.
        let lattice = SquareLattice::report(l, 0.9, Injection::Centre);
        let params = params(Confinement::ConstantStress, DEFAULT_COHESION);
        let mut narrow =
            LatticeMechanics::new(&lattice, &lattice.build(3).unwrap(), params).unwrap();
        let e = narrow.solve(6, &vec![-20.0 * unit; l * l]).unwrap_err().to_string();
        assert!(e.contains("throats.aperture") && e.contains("step 6: it closes"), "{e}");
        mech.set_max_iterations(1);
        let p = crack_pressure(l, (2, 1, 4), unit);
        let e = mech.solve(8, &p).unwrap_err().to_string();
        assert!(e.contains("step 8") && e.contains("balance residual"), "{e}");
        assert!(mech.state().iter().all(|&u| u == 0.0) && mech.open_count() == 0);
        mech.set_max_iterations(MECHANICS_MAX_ITERATIONS);
        mech.solve(9, &p).unwrap();
        let mut copy = mechanics(l, Confinement::ConstantStress, DEFAULT_COHESION);
        copy.restore(mech.state()).unwrap();
        assert_eq!((copy.contraction(), copy.apertures()), (mech.contraction(), mech.apertures()));
        assert_eq!(copy.solve(10, &p).unwrap().iterations, 0);
        assert!(copy.restore(&[0.0; 3]).is_err());
        assert!(copy.restore(&vec![f64::NAN; mech.state().len()]).is_err());
    }

    /// The fracturing runs' lattice (E* = 1 GPa, λ = 0.3, a = 0.1 µm) in a rigid box.
    fn fracturing(l: usize, prestrain: f64) -> LatticeMechanics {
        let lattice = SquareLattice::report(l, 0.3, Injection::Centre);
        let params = MechanicsParameters {
            constrained_modulus: 1e9,
            prestrain,
            cohesion: DEFAULT_COHESION,
            confinement: Confinement::RigidBox,
        };
        LatticeMechanics::new(&lattice, &lattice.build(1).unwrap(), params).unwrap()
    }

    /// The balance of every interior grain of a rigid box recomputed from the grain
    /// displacements alone (not the solver's unknowns or springs): f(h), h = h0 − (u_right −
    /// u_left) or h0 − (u_top − u_bottom), and the four pores' 45° pushes. Returns max |R| and
    /// the force scale max(f(h0), largest push, largest |f|) [N]; checks on the way that
    /// `contraction()` is these h.
    fn independent_balance(mech: &LatticeMechanics, dp: &[f64]) -> (f64, f64) {
        let (l, h0, law) = (mech.size, mech.h0, mech.law);
        let u = mech.displacement();
        let g = |i: usize, j: usize| u[j * (l + 1) + i];
        let push = mech.pore_size * mech.pore_size / SQRT_2;
        let hx = |i: usize, j: usize| h0 - (g(i + 1, j)[0] - g(i, j)[0]);
        let hy = |i: usize, j: usize| h0 - (g(i, j + 1)[1] - g(i, j)[1]);
        let mut scale = law.force(h0).max(dp.iter().fold(0.0, |m: f64, p| m.max(p.abs())) * push);
        for (a, b) in (0..l).flat_map(|a| (1..l).map(move |b| (a, b))) {
            assert_eq!(mech.contraction()[horizontal(l, a, b)].to_bits(), hx(a, b).to_bits());
            assert_eq!(mech.contraction()[vertical(l, b, a)].to_bits(), hy(b, a).to_bits());
            scale = scale.max(law.force(hx(a, b)).abs()).max(law.force(hy(b, a)).abs());
        }
        let mut worst = 0.0f64;
        for (i, j) in (1..l).flat_map(|j| (1..l).map(move |i| (i, j))) {
            let mut r = [
                law.force(hx(i - 1, j)) - law.force(hx(i, j)),
                law.force(hy(i, j - 1)) - law.force(hy(i, j)),
            ];
            for (pi, pj) in [(i - 1, j - 1), (i, j - 1), (i - 1, j), (i, j)] {
                let p = dp[pj * l + pi] * push;
                r[0] += if pi + 1 == i { p } else { -p };
                r[1] += if pj + 1 == j { p } else { -p };
            }
            worst = worst.max(r[0].abs()).max(r[1].abs());
        }
        (worst, scale)
    }

    /// How far the balance of `mech` under `dp` is from the one a fresh lattice reaches from
    /// rest: the largest spring-force difference relative to `scale` and contraction
    /// difference relative to a.
    fn from_rest(mech: &LatticeMechanics, prestrain: f64, dp: &[f64], scale: f64) -> (f64, f64) {
        let mut fresh = fracturing(mech.size, prestrain);
        fresh.solve(0, dp).unwrap();
        let force = |m: &LatticeMechanics| {
            m.contraction().iter().map(|&h| m.law.force(h)).collect::<Vec<_>>()
        };
        let df = max_error(&force(mech), &force(&fresh), scale);
        (df, max_error(mech.contraction(), fresh.contraction(), mech.pore_size))
    }

    /// Pore pressures of a drainage in progress: the gas pores at `p_gas`, the water around
    /// them in a halo decaying over three pores from 0.4 `p_gas` (Fig 89b's shape).
    fn drainage_field(l: usize, gas: &[bool], p_gas: f64) -> Vec<f64> {
        let distance = |k: usize| {
            let (i, j) = ((k % l) as f64, (k / l) as f64);
            let to = |g: usize| ((g % l) as f64 - i).abs() + ((g / l) as f64 - j).abs();
            (0..l * l).filter(|&g| gas[g]).map(to).fold(f64::INFINITY, f64::min)
        };
        (0..l * l)
            .map(|k| if gas[k] { p_gas } else { 0.4 * p_gas * (-(distance(k) - 1.0) / 3.0).exp() })
            .collect()
    }

    /// Gas pores about the centre: a cross of arms 4 (`shape` 0), a 5×5 block (1), a plus (2).
    fn cluster(l: usize, shape: usize) -> Vec<bool> {
        let c = l / 2;
        let near = |k: usize| ((k % l).abs_diff(c), (k / l).abs_diff(c));
        let inside = |(di, dj): (usize, usize)| match shape {
            0 => di.min(dj) == 0 && di.max(dj) <= 4,
            1 => di.max(dj) <= 2,
            _ => di + dj <= 1,
        };
        (0..l * l).map(|k| inside(near(k))).collect()
    }

    #[test]
    fn a_gas_cross_at_tiny_prestrain_opens_its_rim_and_balances_to_the_force_level() {
        // ε0 = 5e-6: f(h0) = 3.0e-13 N against pushes of 5 MPa·a²/√2 = 3.5e-8 N. A test of
        // ‖R‖∞ against 1e-10 f(h0) asked for 1e-23 N, below the rounding of the forces (the
        // solver stopped after 50 iterations); the springs around the cross open and the
        // segments between them float on the cohesion κK0 = 4.5e-7 N/m, where Newton's
        // displacement step (1/κ too long) stalled its line search.
        let l = 15;
        let mut mech = fracturing(l, 5e-6);
        let dp = drainage_field(l, &cluster(l, 0), 5e6);
        let solve = mech.solve(0, &dp).unwrap();
        let (worst, scale) = independent_balance(&mech, &dp);
        assert!(worst <= MECHANICS_TOLERANCE * scale, "{worst:e} of {scale:e} N");
        assert!(scale >= 1e5 * mech.law.force(mech.h0), "{scale:e}");
        assert!(solve.open >= 20 && solve.iterations <= 10, "{solve:?}");
        assert!(solve.balance_residual <= MECHANICS_TOLERANCE && solve.linear_residual < 1e-10);
        // The solver's own test agrees: restored, the state needs no iteration.
        let mut copy = fracturing(l, 5e-6);
        copy.restore(mech.state()).unwrap();
        assert_eq!(copy.solve(1, &dp).unwrap().iterations, 0);
    }

    #[test]
    fn a_growing_gas_cluster_balances_at_every_prestrain_of_the_fracturing_runs() {
        // The regime of drain_deforming at Ca* = 10, E* = 1 GPa on 15²: the gas grows pore by
        // pore from the centre into a branched finger, from the start-up pressure 66 MPa down
        // to 2–5 MPa, with a water halo; each balance starts from the last, as in the run.
        let l = 15;
        let c = l / 2;
        let path = [
            (0, 0),
            (1, 0),
            (2, 0),
            (2, 1),
            (2, 2),
            (3, 0),
            (4, 0),
            (2, -1),
            (-1, 0),
            (-2, 0),
            (-2, -1),
            (4, 1),
            (5, 1),
            (-2, -2),
            (2, 3),
            (-3, 0),
            (5, 2),
            (0, 1),
            (6, 1),
        ];
        let pressure =
            |k: usize| if k == 0 { 66e6 } else { 2e6 + 3e6 * (0.7 * k as f64).cos().abs() };
        for prestrain in [5e-3, 5e-4, 5e-5, 5e-6] {
            let mut mech = fracturing(l, prestrain);
            let mut gas = vec![false; l * l];
            let (mut iterations, mut dp) = (vec![], vec![]);
            for (k, &(di, dj)) in path.iter().enumerate() {
                gas[(c as i32 + dj) as usize * l + (c as i32 + di) as usize] = true;
                dp = drainage_field(l, &gas, pressure(k));
                let solve = mech.solve(k, &dp).unwrap_or_else(|e| panic!("ε0 = {prestrain}: {e}"));
                let (worst, scale) = independent_balance(&mech, &dp);
                assert!(
                    worst <= MECHANICS_TOLERANCE * scale,
                    "ε0 = {prestrain}, step {k}: {worst:e}"
                );
                assert!(solve.linear_residual < 1e-10, "ε0 = {prestrain}, step {k}: {solve:?}");
                iterations.push(solve.iterations);
            }
            assert!(
                iterations.iter().all(|&n| n <= 10) && mech.open_count() >= 20,
                "ε0 = {prestrain}: {iterations:?}"
            );
            // The balance is unique: from rest, the same spring forces.
            let (df, dh) = from_rest(&mech, prestrain, &dp, independent_balance(&mech, &dp).1);
            assert!(df <= 1e-9 && dh <= 1e-9, "ε0 = {prestrain}: {df:e} {dh:e}");
        }
    }

    #[test]
    fn newton_closes_a_lattice_of_floating_segments_in_a_few_iterations() {
        // Restored states with about half of the 420 springs open, so that most chain
        // segments float between open springs on the cohesion alone, balanced under a gas
        // cluster's field (ε0 = 5e-4: the tolerance is not the issue here). Newton's
        // displacement step moved each floating segment by its load/κK0 and the line search
        // on that one direction then closed a few springs per iteration: 31–62 iterations.
        let l = 15;
        for (amplitude, shape) in [0.1, 0.3].into_iter().flat_map(|a| (0..3).map(move |s| (a, s))) {
            let mut mech = fracturing(l, 5e-4);
            let u: Vec<f64> = (0..mech.state().len())
                .map(|k| amplitude * mech.pore_size * (1.7 * k as f64).sin())
                .collect();
            mech.restore(&u).unwrap();
            assert!(mech.open_count() >= 200);
            let dp = drainage_field(l, &cluster(l, shape), 5e6);
            let solve = mech.solve(0, &dp).unwrap();
            let (worst, scale) = independent_balance(&mech, &dp);
            let case = format!("amplitude {amplitude} a, shape {shape}: {solve:?}");
            assert!(worst <= MECHANICS_TOLERANCE * scale && solve.iterations <= 10, "{case}");
            assert!(solve.open >= 16 && solve.linear_residual < 1e-10, "{case}");
            // The same balance as from rest (it is unique).
            let (df, dh) = from_rest(&mech, 5e-4, &dp, scale);
            assert!(df <= 1e-9 && dh <= 1e-9, "{case}: {df:e} {dh:e}");
        }
    }

    #[test]
    fn the_law_is_inverted_to_rounding() {
        // on_law(f, above) = (f⁻¹(f), f'(f⁻¹(f))) from any start, over forces
        // from −1e3 f(h0) (tension, 6.7e8 h0 open) to 1e12 f(h0) (h = 1e8 h0).
        let mech = fracturing(5, 5e-4);
        let (law, f0, h0) = (mech.law, mech.law.force(mech.h0), mech.h0);
        for f in
            [-1e3, -1.0, -1e-9, 0.0, 1e-12, 1e-6, 1e-3, 0.5, 1.0, 7.0, 1e4, 1e12].map(|x| x * f0)
        {
            let exact = bisect(|h| law.force(h) - f, (-1e12 * h0, 1e9 * h0));
            for above in [0.0, 0.5 * exact, exact * (1.0 + 1e-12), 2.0 * exact, 1e3 * exact + h0] {
                let (h, k) = law.on_law(f, if f > 0.0 { above } else { 0.0 });
                let error = (law.force(h) - f).abs() / f.abs().max(1e-300);
                assert!(
                    error <= 4.0 * f64::EPSILON
                        && (h - exact).abs() <= 4e-16 * exact.abs().max(1e-30 * h0),
                    "{f:e} {above:e}: {h:e} {exact:e}"
                );
                assert!((k - law.stiffness(h)).abs() <= 1e-15 * k, "{f:e}");
            }
        }
        assert!(law.on_law(f64::NAN, h0).0.is_nan() && law.on_law(f64::INFINITY, h0).0.is_nan());
        assert_eq!(law.on_law(f0, f64::INFINITY), law.on_law(f0, 0.0));
    }

    fn real() -> impl Strategy<Value = f64> {
        prop_oneof![any::<f64>(), -2.0..2.0f64, 1e5..1e10f64, Just(f64::NAN), Just(0.0), Just(1.0)]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn bad_input_is_an_error_never_a_panic(e in real(), eps in real(), kappa in real(), size in 2usize..6, other in 0usize..4, bad in 0usize..5, at in 0usize..100) {
            let lattice = SquareLattice::report(size, 0.5, Injection::Face);
            let net = lattice.build(1).unwrap();
            let p = MechanicsParameters { constrained_modulus: e, prestrain: eps, cohesion: kappa, confinement: Confinement::RigidBox };
            // In range and far from under/overflow of f(h0) and κK0: Ok; out of range: Err.
            let in_range = e > 0.0 && e.is_finite() && eps > 0.0 && eps < 1.0 && kappa > 0.0 && kappa < 1.0;
            let result = LatticeMechanics::new(&lattice, &net, p);
            if !in_range || (e < 1e300 && eps.min(kappa) > 1e-100) {
                prop_assert_eq!(result.is_ok(), in_range);
            }
            // A network of another size or spacing is refused.
            let mut wrong = SquareLattice::report(size + other, 0.5, Injection::Face);
            wrong.pore_size *= if other == 0 { 1.5 } else { 1.0 };
            prop_assert!(LatticeMechanics::new(&wrong, &net, params(Confinement::RigidBox, 1e-6)).is_err());
            // Pressures: one too many, or NaN, ±∞ at a random pore; a finite one is fine.
            let mut mech = mechanics(size, Confinement::ConstantStress, 1e-6);
            let mut dp = vec![1e5; size * size + (bad == 0) as usize];
            let k = at % dp.len();
            dp[k] = [1e5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e5][bad];
            prop_assert_eq!(mech.solve(0, &dp).is_ok(), bad == 4);
        }

        #[test]
        fn solves_repeat_mirror_and_open_apertures_monotonically(l in 3usize..8, field in proptest::collection::vec(-0.5..0.5f64, 49), rigid: bool, p1 in -1.0..0.6f64, dp in 1e-3..0.3f64) {
            let confinement = if rigid { Confinement::RigidBox } else { Confinement::ConstantStress };
            let [mut a, mut b, mut m] = [(); 3].map(|_| mechanics(l, confinement, DEFAULT_COHESION));
            let unit = a.law.force(a.h0) / (a.pore_size * a.pore_size);
            let p: Vec<f64> = (0..l * l).map(|k| unit * field[k]).collect();
            let mirrored: Vec<f64> = (0..l * l).map(|k| p[k / l * l + l - 1 - k % l]).collect();
            prop_assert_eq!(a.solve(0, &p).unwrap(), b.solve(0, &p).unwrap());
            prop_assert!(a.state().iter().zip(b.state()).all(|(x, y)| x.to_bits() == y.to_bits()));
            // Mirrored about x: the springs mirror; the displacements too in a rigid box (under
            // constant stress the left wall stays, so they differ by a translation).
            m.solve(0, &mirrored).unwrap();
            let (h, hm, h0) = (a.contraction(), m.contraction(), a.h0);
            for (j, i) in (1..l).flat_map(|j| (0..l).map(move |i| (j, i))) {
                prop_assert!((h[horizontal(l, i, j)] - hm[horizontal(l, l - 1 - i, j)]).abs() <= 1e-9 * h0);
                prop_assert!((h[vertical(l, j, i)] - hm[vertical(l, l - j, i)]).abs() <= 1e-9 * h0);
            }
            let (u, um) = (a.displacement(), m.displacement());
            for k in (0..u.len()).filter(|_| rigid) {
                let km = k / (l + 1) * (l + 1) + l - k % (l + 1);
                prop_assert!((u[k][0] + um[km][0]).abs().max((u[k][1] - um[km][1]).abs()) <= 1e-9 * h0);
            }
            // Constant stress: a larger uniform excess pressure opens every throat further.
            let uniform = |p: f64| {
                let mut mech = mechanics(l, Confinement::ConstantStress, DEFAULT_COHESION);
                mech.solve(0, &vec![p * unit / SQRT_2; l * l]).unwrap();
                mech.aperture
            };
            let (low, high) = (uniform(p1), uniform(p1 + dp));
            prop_assert!(low.iter().zip(&high).all(|(l, h)| h > l));
        }
    }
}
