//! Steady single-phase (Darcy/Stokes) flow across a network: throat conductance
//! g = π r⁴ / (8 μ ℓ) (Poiseuille, = A k/(μ ℓ) with A = πr², k = r²/8), pressures fixed on the
//! inlet and outlet sets, solved for the free pores only with faer's sparse Cholesky in a
//! geometric nested-dissection order (`nested_dissection.rs`, in place of faer's default
//! approximate minimum degree), large systems split at the top separator into two halves
//! factorised at once (`split_cholesky.rs`); gives the network's flow rate and permeability. A kept
//! [`SinglePhaseFlowSolver`] solves the same network again without redoing the ordering, the
//! symbolic factorisation or the buffers.

use crate::nested_dissection::{Dissection, Graph, nested_dissection};
use crate::split_cholesky::SplitCholesky;
use crate::union_find::UnionFind;
use crate::{Error, Network};
use seep_core::{Allowed, require};

/// The solution of [`single_phase_flow`].
#[derive(Debug, Clone, PartialEq)]
pub struct SinglePhaseFlow {
    /// Pore pressures [Pa]; pores with no path to a fixed pore hold NaN.
    pub pressure: Vec<f64>,
    /// Volumetric flow rate out of the inlet set (= into the outlet set) [m³/s].
    pub flow_rate: f64,
    /// |inflow − outflow| / inflow, the solve's mass balance [-].
    pub relative_imbalance: f64,
}

impl SinglePhaseFlow {
    /// Darcy permeability K = Q μ ℓ / (A Δp) for a sample of length ℓ [m] and cross-section
    /// A [m²] (for a 2D lattice of spacing 2a and L rows: ℓ = 2a (L−1), A = 2a·L·2a) [m²].
    pub fn permeability(
        &self,
        viscosity: f64,
        length: f64,
        area: f64,
        pressure_drop: f64,
    ) -> Result<f64, Error> {
        let mu = require("viscosity", viscosity, "Pa·s", Allowed::POSITIVE)?;
        let l = require("length", length, "m", Allowed::POSITIVE)?;
        let a = require("area", area, "m²", Allowed::POSITIVE)?;
        let dp = require("pressure_drop", pressure_drop, "Pa", Allowed::POSITIVE)?;
        Ok(self.flow_rate * mu * l / (a * dp))
    }
}

/// A reusable single-phase flow solver for one network: what depends only on the network's
/// graph and fixed sets — the free pores, their nested-dissection elimination order, the
/// matrix pattern and its symbolic Cholesky factorisation, and the factor and scratch buffers —
/// is made once by [`SinglePhaseFlowSolver::new`]; each [`SinglePhaseFlowSolver::solve`] then
/// assembles the values, factorises numerically and solves. [`single_phase_flow`] does the same
/// arithmetic once (its solver is built with the solve's own assembly), so a kept solver gives
/// its bits.
///
/// ```
/// use pore_network::{Injection, SinglePhaseFlowSolver, SquareLattice, single_phase_flow};
/// let net = SquareLattice::report(20, 0.5, Injection::Face).build(1)?;
/// let mut solver = SinglePhaseFlowSolver::new(&net)?;
/// for mu in [1e-3, 2e-3] {
///     let flow = solver.solve(mu, 1e5, 0.0)?;
///     assert_eq!(flow, single_phase_flow(&net, mu, 1e5, 0.0)?);
/// }
/// # Ok::<(), pore_network::Error>(())
/// ```
pub struct SinglePhaseFlowSolver<'a> {
    /// The network.
    network: &'a Network,
    /// Per pore: no path joins it to a fixed pore (its pressure is NaN).
    floating: Vec<bool>,
    /// The unknown (free, not floating) pores.
    pores: Vec<usize>,
    /// Per pore: its unknown, `u32::MAX` for the others.
    index: Vec<u32>,
    /// `order[k]`: the unknown eliminated k-th.
    order: Vec<u32>,
    /// Per unknown: its place in `order`.
    position: Vec<u32>,
    /// Values of the upper triangle in the elimination order (CSC, rows sorted within each
    /// column, parallel throats merged), per solve.
    values: Vec<f64>,
    /// The factorisation, split at the top separator when large (`None` without unknowns).
    cholesky: Option<SplitCholesky>,
}

impl std::fmt::Debug for SinglePhaseFlowSolver<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SinglePhaseFlowSolver")
            .field("unknowns", &self.pores.len())
            .field("held_values", &self.cholesky.as_ref().map_or(0, |c| c.held_values()))
            .finish()
    }
}

/// Assembled columns of the upper triangle (see `SinglePhaseFlowSolver::assemble_columns`).
struct Columns {
    /// The values, column after column.
    values: Vec<f64>,
    /// Their row indices (empty unless asked for).
    rows: Vec<usize>,
    /// The end of each column in `values`.
    ends: Vec<usize>,
}

/// The Poiseuille conductance g = A k/(μ ℓ) = π r⁴/(8 μ ℓ) of every throat (A = πr², k = r²/8,
/// L676) [m³/(Pa·s)].
fn conductances(network: &Network, viscosity: f64) -> Vec<f64> {
    (0..network.throat_count())
        .map(|t| network.area(t) * network.permeability(t) / (viscosity * network.length(t)))
        .collect()
}

impl<'a> SinglePhaseFlowSolver<'a> {
    /// The free pores, their elimination order, the pattern and its symbolic factorisation for
    /// `network` (which needs an outlet set disjoint from the inlet set).
    pub fn new(network: &'a Network) -> Result<Self, Error> {
        // The pattern, from an assembly with unit conductances (only the pattern is kept).
        let unit = vec![1.0; network.throat_count()];
        Self::build(network, &unit, |_| 0.0, &mut Vec::new())
    }

    /// [`SinglePhaseFlowSolver::new`], its assembly done with conductances `g` and fixed
    /// pressures `boundary`, whose right-hand side is left in `b` (so a one-shot solve
    /// assembles once).
    fn build(
        network: &'a Network,
        g: &[f64],
        boundary: impl Fn(usize) -> f64 + Sync,
        b: &mut Vec<f64>,
    ) -> Result<Self, Error> {
        if network.data().outlet.is_empty() {
            return Err(Error::field("outlet", "single-phase flow needs an outlet set"));
        }
        if let Some(&p) = network.data().inlet.iter().find(|&&p| network.is_outlet(p)) {
            return Err(Error::field(
                "outlet",
                format!("pore {p} is in both the inlet and the outlet set"),
            ));
        }
        let n = network.pore_count();
        let fixed = |i: usize| network.is_inlet(i) || network.is_outlet(i);
        let mut uf = UnionFind::new(n, fixed);
        for t in 0..network.throat_count() {
            let (a, b) = network.throat_pores(t);
            uf.union(a, b);
        }
        let floating: Vec<bool> = (0..n).map(|i| !uf.touches_outlet(i)).collect();
        let mut index = vec![u32::MAX; n];
        let mut pores = Vec::new();
        for i in (0..n).filter(|&i| !fixed(i) && !floating[i]) {
            index[i] = pores.len() as u32;
            pores.push(i);
        }
        let m = pores.len();
        // The graph of the unknowns and its elimination order.
        let (mut x, mut y) = (Vec::with_capacity(m), Vec::with_capacity(m));
        let mut start = Vec::with_capacity(m + 1);
        let mut neighbours = Vec::with_capacity(2 * network.throat_count());
        start.push(0);
        for &i in &pores {
            x.push(network.data().pore_x[i]);
            y.push(network.data().pore_y[i]);
            for &(_, j) in network.adjacency(i) {
                if index[j as usize] != u32::MAX {
                    neighbours.push(index[j as usize]);
                }
            }
            start.push(neighbours.len());
        }
        let Dissection { order, top } =
            nested_dissection(&Graph { x: &x, y: &y, start: &start, neighbours: &neighbours });
        drop((x, y, start, neighbours));
        let mut position = vec![0u32; m];
        for (k, &c) in order.iter().enumerate() {
            position[c as usize] = k as u32;
        }
        let mut solver = SinglePhaseFlowSolver {
            network,
            floating,
            pores,
            index,
            order,
            position,
            values: Vec::new(),
            cholesky: None,
        };
        if m == 0 {
            return Ok(solver);
        }
        let (mut col_ptr, mut row_idx) = (Vec::with_capacity(m + 1), Vec::new());
        solver.assemble(g, boundary, b, Some((&mut col_ptr, &mut row_idx)));
        solver.cholesky = Some(SplitCholesky::new(col_ptr, row_idx, top)?);
        Ok(solver)
    }

    /// Assembles the values of the upper triangle in the elimination order for conductances
    /// `g` (and, given `pattern`, its column offsets and row indices), and the right-hand side
    /// Σ_{fixed j} g_ij p_j with `boundary(j)` the pressure of fixed pore j, into `b`. The two
    /// halves of the columns are assembled on two rayon tasks (the same bits on any number of
    /// threads: each column's arithmetic is the same).
    fn assemble(
        &mut self,
        g: &[f64],
        boundary: impl Fn(usize) -> f64 + Sync,
        b: &mut Vec<f64>,
        pattern: Option<(&mut Vec<usize>, &mut Vec<usize>)>,
    ) {
        let m = self.pores.len();
        b.clear();
        b.resize(m, 0.0);
        let (b_low, b_high) = b.split_at_mut(m / 2);
        let rows = pattern.is_some();
        let (low, high) = rayon::join(
            || self.assemble_columns(0, g, &boundary, b_low, rows),
            || self.assemble_columns(m / 2, g, &boundary, b_high, rows),
        );
        self.values.clear();
        self.values.extend_from_slice(&low.values);
        self.values.extend_from_slice(&high.values);
        if let Some((col_ptr, row_idx)) = pattern {
            col_ptr.clear();
            col_ptr.push(0);
            col_ptr.extend_from_slice(&low.ends);
            col_ptr.extend(high.ends.iter().map(|&e| e + low.values.len()));
            row_idx.clear();
            row_idx.extend_from_slice(&low.rows);
            row_idx.extend_from_slice(&high.rows);
        }
    }

    /// The upper triangle's columns `first..first + b.len()` (elimination order) and their
    /// right-hand side in `b`; the row indices only when `rows`.
    fn assemble_columns(
        &self,
        first: usize,
        g: &[f64],
        boundary: &impl Fn(usize) -> f64,
        b: &mut [f64],
        rows: bool,
    ) -> Columns {
        let network = self.network;
        let mut out = Columns { values: Vec::new(), rows: Vec::new(), ends: Vec::new() };
        let mut column: Vec<(usize, f64)> = Vec::new();
        for (offset, &c) in self.order[first..first + b.len()].iter().enumerate() {
            let k = first + offset;
            let i = self.pores[c as usize];
            column.clear();
            let mut diagonal = 0.0;
            for &(t, j) in network.adjacency(i) {
                let (gt, j) = (g[t as usize], j as usize);
                diagonal += gt;
                if self.index[j] != u32::MAX {
                    let r = self.position[self.index[j] as usize] as usize;
                    if r < k {
                        column.push((r, -gt));
                    }
                } else if !self.floating[j] {
                    b[offset] += gt * boundary(j);
                }
            }
            column.push((k, diagonal));
            column.sort_unstable_by_key(|e| e.0);
            for (e, &(r, v)) in column.iter().enumerate() {
                match out.values.last_mut() {
                    Some(last) if e > 0 && column[e - 1].0 == r => *last += v,
                    _ => {
                        if rows {
                            out.rows.push(r);
                        }
                        out.values.push(v);
                    }
                }
            }
            out.ends.push(out.values.len());
        }
        out
    }

    /// Solves Σ_j g_ij (p_j − p_i) = 0 in every free pore, p = `inlet_pressure` on the inlet
    /// set and `outlet_pressure` on the outlet set, g = π r⁴ / (8 μ ℓ).
    pub fn solve(
        &mut self,
        viscosity: f64,
        inlet_pressure: f64,
        outlet_pressure: f64,
    ) -> Result<SinglePhaseFlow, Error> {
        let mu = require("viscosity", viscosity, "Pa·s", Allowed::POSITIVE)?;
        let p_in = require("inlet_pressure", inlet_pressure, "Pa", Allowed::FINITE)?;
        let p_out = require("outlet_pressure", outlet_pressure, "Pa", Allowed::FINITE)?;
        let network = self.network;
        let g = conductances(network, mu);
        let mut b = Vec::new();
        self.assemble(&g, |i| if network.is_inlet(i) { p_in } else { p_out }, &mut b, None);
        self.finish(&g, b, p_in, p_out)
    }

    /// The numeric factorisation and solve of the assembled system (right-hand side `b`), the
    /// pore pressures and the flows through the fixed faces.
    fn finish(
        &mut self,
        g: &[f64],
        mut b: Vec<f64>,
        p_in: f64,
        p_out: f64,
    ) -> Result<SinglePhaseFlow, Error> {
        let network = self.network;
        let n = network.pore_count();
        let mut pressure: Vec<f64> = (0..n)
            .map(|i| {
                if network.is_inlet(i) {
                    p_in
                } else if network.is_outlet(i) {
                    p_out
                } else if self.floating[i] {
                    f64::NAN
                } else {
                    0.0
                }
            })
            .collect();
        if let Some(cholesky) = &mut self.cholesky {
            cholesky.factorize_and_solve(&self.values, &mut b)?;
            for (&c, &v) in self.order.iter().zip(&b) {
                pressure[self.pores[c as usize]] = v;
            }
        }
        let (mut inflow, mut outflow) = (0.0, 0.0);
        for (t, &gt) in g.iter().enumerate() {
            let (a, b) = network.throat_pores(t);
            for (here, there) in [(a, b), (b, a)] {
                if network.is_inlet(here) && !network.is_inlet(there) {
                    inflow += gt * (pressure[here] - pressure[there]);
                }
                if network.is_outlet(here) && !network.is_outlet(there) {
                    outflow += gt * (pressure[there] - pressure[here]);
                }
            }
        }
        Ok(SinglePhaseFlow {
            pressure,
            flow_rate: inflow,
            relative_imbalance: (inflow - outflow).abs() / inflow.abs().max(f64::MIN_POSITIVE),
        })
    }
}

/// Solves Σ_j g_ij (p_j − p_i) = 0 in every free pore, p = `inlet_pressure` on the inlet set
/// and `outlet_pressure` on the outlet set: a [`SinglePhaseFlowSolver`] built with this
/// assembly and solved once (keep a solver to solve the same network again without its
/// ordering and symbolic factorisation).
///
/// ```
/// use pore_network::{Injection, SquareLattice, single_phase_flow};
/// let net = SquareLattice::report(20, 0.5, Injection::Face).build(1)?;
/// let flow = single_phase_flow(&net, 1e-3, 1e5, 0.0)?;
/// assert!(flow.flow_rate > 0.0 && flow.relative_imbalance < 1e-10);
/// # Ok::<(), pore_network::Error>(())
/// ```
pub fn single_phase_flow(
    network: &Network,
    viscosity: f64,
    inlet_pressure: f64,
    outlet_pressure: f64,
) -> Result<SinglePhaseFlow, Error> {
    let mu = require("viscosity", viscosity, "Pa·s", Allowed::POSITIVE)?;
    let p_in = require("inlet_pressure", inlet_pressure, "Pa", Allowed::FINITE)?;
    let p_out = require("outlet_pressure", outlet_pressure, "Pa", Allowed::FINITE)?;
    let g = conductances(network, mu);
    let mut b = Vec::new();
    let boundary = |i: usize| if network.is_inlet(i) { p_in } else { p_out };
    let mut solver = SinglePhaseFlowSolver::build(network, &g, boundary, &mut b)?;
    solver.finish(&g, b, p_in, p_out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NetworkData;

    /// The nested-dissection solve equals the minimum-degree-ordered Cholesky solve on the full
    /// pattern (the drainage solver) to round-off, on disordered lattices with parallel throats:
    /// L = 37, which faer factorises whole and simplicially, and L = 200, which is split at its
    /// top separator (each half factorised by supernodes).
    #[test]
    fn nested_dissection_solve_equals_the_minimum_degree_solve() {
        for size in [37, 200] {
            solves_equal_on_a_lattice(size);
        }
    }

    /// One lattice size of the test above.
    fn solves_equal_on_a_lattice(size: usize) {
        let net = crate::SquareLattice::report(size, 0.6, crate::Injection::Face).build(3).unwrap();
        let mut d = net.data().clone();
        for t in [5, 400, 1300] {
            d.throat_pore1.push(d.throat_pore1[t]);
            d.throat_pore2.push(d.throat_pore2[t]);
            d.throat_aperture.push(0.5 * d.throat_aperture[t]);
            d.throat_length.push(d.throat_length[t]);
        }
        let net = Network::new(d).unwrap();
        let flow = single_phase_flow(&net, 1e-3, 2e5, 1e5).unwrap();
        let g: Vec<f64> = (0..net.throat_count())
            .map(|t| net.area(t) * net.permeability(t) / (1e-3 * net.length(t)))
            .collect();
        let fixed = |i: usize| net.is_inlet(i) || net.is_outlet(i);
        let n = net.pore_count();
        let (mut diagonal, mut rhs) = (vec![1.0; n], vec![0.0; n]);
        for i in 0..n {
            if fixed(i) {
                rhs[i] = if net.is_inlet(i) { 2e5 } else { 1e5 };
                continue;
            }
            diagonal[i] = net.neighbours(i).map(|(t, _)| g[t]).sum();
            for (t, j) in net.neighbours(i).filter(|&(_, j)| fixed(j)) {
                rhs[i] += g[t] * if net.is_inlet(j) { 2e5 } else { 1e5 };
            }
        }
        let coupling = |t: usize| {
            let (a, b) = net.throat_pores(t);
            if fixed(a) || fixed(b) { 0.0 } else { g[t] }
        };
        let mut direct = crate::implicit_pressure::ImplicitPressure::new(&net).unwrap();
        direct.solve(0, &diagonal, coupling, &mut rhs).unwrap();
        let worst = flow.pressure.iter().zip(&rhs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12 * 2e5, "L = {size}: {worst}");
    }

    /// The same pressure bits on one and on two rayon threads (split path, L = 200; the split
    /// module's own test covers a separator of 1,000).
    #[test]
    fn same_bits_on_one_and_two_threads() {
        let net = crate::SquareLattice::report(200, 0.5, crate::Injection::Face).build(2).unwrap();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| single_phase_flow(&net, 1e-3, 1e5, 0.0).unwrap())
        };
        let (one, two) = (on(1), on(2));
        let bits = |f: &SinglePhaseFlow| f.pressure.iter().map(|p| p.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&one), bits(&two));
        assert_eq!(one.flow_rate.to_bits(), two.flow_rate.to_bits());
    }

    /// A kept solver gives the one-shot solve's bits, solve after solve with other
    /// viscosities and pressures (its buffers are reused), also with a floating pore.
    #[test]
    fn a_reused_solver_repeats_the_one_shot_bits() {
        // L = 30 is factorised whole, L = 92 (8,280 unknowns) split at its top separator.
        for size in [30, 92] {
            let net =
                crate::SquareLattice::report(size, 0.6, crate::Injection::Face).build(5).unwrap();
            let mut d = net.data().clone();
            // Two pores joined only to each other, off the lattice: floating (NaN).
            let n = size * size;
            d.pore_x.extend([100.0, 101.0]);
            d.pore_y.extend([100.0, 100.0]);
            d.pore_volume.extend([1e-18, 1e-18]);
            d.throat_pore1.push(n);
            d.throat_pore2.push(n + 1);
            d.throat_aperture.push(1e-7);
            d.throat_length.push(1e-6);
            let net = Network::new(d).unwrap();
            let mut solver = SinglePhaseFlowSolver::new(&net).unwrap();
            for (mu, p_in, p_out) in [(1e-3, 2e5, 1e5), (3e-3, 1e5, 0.0), (1e-3, 2e5, 1e5)] {
                let kept = solver.solve(mu, p_in, p_out).unwrap();
                let fresh = single_phase_flow(&net, mu, p_in, p_out).unwrap();
                assert!(kept.pressure[n].is_nan() && kept.pressure[n + 1].is_nan());
                let bits = |f: &SinglePhaseFlow| {
                    f.pressure.iter().map(|p| p.to_bits()).collect::<Vec<_>>()
                };
                assert_eq!(bits(&kept), bits(&fresh));
                assert_eq!(kept.flow_rate.to_bits(), fresh.flow_rate.to_bits());
            }
            assert!(solver.solve(-1.0, 1.0, 0.0).is_err());
            assert!(solver.solve(1e-3, f64::NAN, 0.0).is_err());
            assert!(format!("{solver:?}").contains("unknowns"));
        }
    }

    /// Fixed sets that leave nothing to solve, or no outlet, or an inlet pore in the outlet set.
    #[test]
    fn solver_set_errors_and_no_unknowns() {
        let mut d = crate::SquareLattice::report(2, 0.5, crate::Injection::Face)
            .build(1)
            .unwrap()
            .data()
            .clone();
        let all_fixed = Network::new(d.clone()).unwrap();
        let flow = SinglePhaseFlowSolver::new(&all_fixed).unwrap().solve(1e-3, 1.0, 0.0).unwrap();
        assert!(flow.pressure.iter().all(|p| *p == 0.0 || *p == 1.0) && flow.flow_rate > 0.0);
        d.outlet.push(d.inlet[0]);
        assert!(SinglePhaseFlowSolver::new(&Network::new(d.clone()).unwrap()).is_err());
        d.outlet.clear();
        assert!(SinglePhaseFlowSolver::new(&Network::new(d).unwrap()).is_err());
    }

    /// A lattice with equal apertures: pressure linear across it, Q = rows · g · Δp/(L − 1).
    #[test]
    fn uniform_lattice_matches_the_series_parallel_formula() {
        let l = 12;
        let lat = crate::SquareLattice::report(l, 0.5, crate::Injection::Face);
        let mut d: NetworkData = lat.build(0).unwrap().data().clone();
        d.throat_aperture.iter_mut().for_each(|r| *r = 0.1e-6);
        let net = Network::new(d).unwrap();
        let flow = single_phase_flow(&net, 1e-3, 2e5, 1e5).unwrap();
        let g = std::f64::consts::PI * 1e-28 / (8.0 * 1e-3 * 0.2e-6);
        let expected = l as f64 * g * 1e5 / (l - 1) as f64;
        assert!(
            (flow.flow_rate / expected - 1.0).abs() < 1e-12,
            "{} vs {expected}",
            flow.flow_rate
        );
        for i in 0..l {
            let p = flow.pressure[lat.pore(i, 3)];
            assert!((p - (2e5 - 1e5 * i as f64 / (l - 1) as f64)).abs() < 1e-12 * 2e5);
        }
        let k = flow
            .permeability(1e-3, 0.2e-6 * (l - 1) as f64, 0.2e-6 * l as f64 * 0.2e-6, 1e5)
            .unwrap();
        assert!((k / (std::f64::consts::PI * 1e-28 / 8.0 / 0.04e-12) - 1.0).abs() < 1e-12);
    }
}
