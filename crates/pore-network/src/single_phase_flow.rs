//! Steady single-phase (Darcy/Stokes) flow across a network: throat conductance
//! g = π r⁴ / (8 μ ℓ) (Poiseuille, = A k/(μ ℓ) with A = πr², k = r²/8), pressures fixed on the
//! inlet and outlet sets, solved for the free pores only with faer's sparse Cholesky in a
//! geometric nested-dissection order (`nested_dissection.rs`, in place of faer's default
//! approximate minimum degree); gives the network's flow rate and permeability.

use crate::nested_dissection::{Graph, nested_dissection};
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

/// Solves Σ_j g_ij (p_i − p_j) = Σ_{fixed j} g_ij p_j for the unknown pores `pores` (`index`
/// maps a pore to its unknown, `u32::MAX` for the others; `boundary(j)` is the pressure of a
/// fixed pore) by faer's sparse Cholesky in a nested-dissection order.
fn solve_unknowns(
    network: &Network,
    g: &[f64],
    pores: &[usize],
    index: &[u32],
    boundary: impl Fn(usize) -> Option<f64>,
) -> Result<Vec<f64>, Error> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::sparse::linalg::cholesky::{SymmetricOrdering, factorize_symbolic_cholesky};
    use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
    let fail = |e: String| Error::LinearSolve { step: 0, reason: e };
    let m = pores.len();
    // The graph of the unknowns and its elimination order.
    let (mut x, mut y) = (Vec::with_capacity(m), Vec::with_capacity(m));
    let mut start = Vec::with_capacity(m + 1);
    let mut neighbours = Vec::with_capacity(2 * network.throat_count());
    start.push(0);
    for &i in pores {
        x.push(network.data().pore_x[i]);
        y.push(network.data().pore_y[i]);
        for &(_, j) in network.adjacency(i) {
            if index[j as usize] != u32::MAX {
                neighbours.push(index[j as usize]);
            }
        }
        start.push(neighbours.len());
    }
    let order = nested_dissection(&Graph { x: &x, y: &y, start: &start, neighbours: &neighbours });
    let mut position = vec![0u32; m];
    for (k, &c) in order.iter().enumerate() {
        position[c as usize] = k as u32;
    }
    // The matrix in the elimination order, upper triangle in CSC (rows sorted, parallel throats
    // merged), so faer's symbolic step reads it as given (`SymmetricOrdering::Identity`: the
    // upper triangle is its working form, no permuted copy), and the right-hand side in the
    // same order.
    let mut col_ptr = Vec::with_capacity(m + 1);
    let mut row_idx = Vec::with_capacity(m + neighbours.len() / 2);
    let mut values = Vec::with_capacity(m + neighbours.len() / 2);
    let mut b = vec![0.0; m];
    let mut column: Vec<(usize, f64)> = Vec::new();
    col_ptr.push(0);
    for (k, &c) in order.iter().enumerate() {
        let i = pores[c as usize];
        column.clear();
        let mut diagonal = 0.0;
        for &(t, j) in network.adjacency(i) {
            let (gt, j) = (g[t as usize], j as usize);
            diagonal += gt;
            if index[j] != u32::MAX {
                let r = position[index[j] as usize] as usize;
                if r < k {
                    column.push((r, -gt));
                }
            } else if let Some(p) = boundary(j) {
                b[k] += gt * p;
            }
        }
        column.push((k, diagonal));
        column.sort_unstable_by_key(|e| e.0);
        for (e, &(r, v)) in column.iter().enumerate() {
            match values.last_mut() {
                Some(last) if e > 0 && column[e - 1].0 == r => *last += v,
                _ => {
                    row_idx.push(r);
                    values.push(v);
                }
            }
        }
        col_ptr.push(row_idx.len());
    }
    let pattern = SymbolicSparseColMatRef::new_checked(m, m, &col_ptr, None, &row_idx);
    let symbolic = factorize_symbolic_cholesky(
        pattern,
        faer::Side::Upper,
        SymmetricOrdering::Identity,
        Default::default(),
    )
    .map_err(|e| fail(format!("{e:?}")))?;
    // Single-threaded: on the shared 2-core machine the rayon-parallel factorisation ran slower
    // (L = 400), and `Par::rayon(0)` gives different bits on 1 and 2 threads.
    let par = faer::Par::Seq;
    let mut factor = vec![0.0; symbolic.len_val()];
    let mut work = MemBuffer::try_new(
        symbolic
            .factorize_numeric_llt_scratch::<f64>(par, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, par)),
    )
    .map_err(|e| fail(format!("{e:?}")))?;
    let llt = symbolic
        .factorize_numeric_llt::<f64>(
            &mut factor,
            SparseColMatRef::new(pattern, &values),
            faer::Side::Upper,
            Default::default(),
            par,
            MemStack::new(&mut work),
            Default::default(),
        )
        .map_err(|e| fail(format!("{e:?}")))?;
    llt.solve_in_place_with_conj(
        faer::Conj::No,
        faer::MatMut::from_column_major_slice_mut(&mut b, m, 1),
        par,
        MemStack::new(&mut work),
    );
    let mut x = vec![0.0; m];
    for (&c, &v) in order.iter().zip(&b) {
        x[c as usize] = v;
    }
    Ok(x)
}

/// Solves Σ_j g_ij (p_j − p_i) = 0 in every free pore, p = `inlet_pressure` on the inlet set
/// and `outlet_pressure` on the outlet set.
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
    let g: Vec<f64> = (0..network.throat_count())
        .map(|t| network.area(t) * network.permeability(t) / (mu * network.length(t)))
        .collect();
    let fixed = |i: usize| network.is_inlet(i) || network.is_outlet(i);
    let boundary = |i: usize| if network.is_inlet(i) { p_in } else { p_out };
    let mut uf = UnionFind::new(n, fixed);
    for t in 0..network.throat_count() {
        let (a, b) = network.throat_pores(t);
        uf.union(a, b);
    }
    let floating: Vec<bool> = (0..n).map(|i| !uf.touches_outlet(i)).collect();
    let unknown = |i: usize| !fixed(i) && !floating[i];
    let mut index = vec![u32::MAX; n];
    let mut pores = Vec::new();
    for i in (0..n).filter(|&i| unknown(i)) {
        index[i] = pores.len() as u32;
        pores.push(i);
    }
    let mut rhs = vec![0.0; n];
    for i in (0..n).filter(|&i| fixed(i)) {
        rhs[i] = boundary(i);
    }
    if !pores.is_empty() {
        let p = solve_unknowns(network, &g, &pores, &index, |j| fixed(j).then(|| boundary(j)))?;
        for (&i, &v) in pores.iter().zip(&p) {
            rhs[i] = v;
        }
    }
    let pressure: Vec<f64> = (0..n).map(|i| if floating[i] { f64::NAN } else { rhs[i] }).collect();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NetworkData;

    /// The nested-dissection solve equals the minimum-degree-ordered Cholesky solve on the full
    /// pattern (the drainage solver) to round-off, on disordered lattices with parallel throats:
    /// L = 37, which faer factorises simplicially, and L = 200, which it factorises by
    /// supernodes (the two paths read the assembled triangle differently).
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
