//! The stability limit of the current contact network: a Lanczos estimate of the largest
//! eigenvalues of M^-½ K M^-½ and M^-½ C M^-½ (translation and rotation, normal and tangential
//! springs and dashpots, walls as fixed bodies), warm-started from the previous Ritz vector.

use crate::neighbour_list::NeighbourList;
use crate::{BoxWalls, ContactModel, Grains, Side};
use nalgebra::{DMatrix, SymmetricEigen};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Lanczos steps (operator products) for the stiffness eigenvalue.
pub(crate) const STIFFNESS_STEPS: usize = 12;
/// Lanczos steps for the damping eigenvalue (its own warm start).
pub(crate) const DAMPING_STEPS: usize = 8;
/// Grains per work item of the operator; fixed so that the bits do not depend on threads.
const CHUNK: usize = 1024;
/// Entries per partial sum of a dot product.
const DOT_CHUNK: usize = 4096;

/// Result of one estimate on the current network.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NetworkEstimate {
    /// Largest eigenvalue of M^-½ K M^-½ (Lanczos, a lower estimate) [1/s²].
    pub stiffness: f64,
    /// Largest eigenvalue of M^-½ C M^-½ (Lanczos) [1/s].
    pub damping: f64,
    /// Touching grain–grain and grain–wall contacts.
    pub contacts: usize,
    /// Ritz vector of `stiffness`, 3 entries per grain (√m u_x, √m u_y, √I θ), unit norm.
    pub vector: Vec<f64>,
    /// Ritz vector of `damping` (empty without dashpots).
    pub damping_vector: Vec<f64>,
}

/// Warm-start state kept with the assembly (serialised, so a restart repeats the estimates).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct WarmStart {
    /// Stiffness Ritz vector of the last estimate (empty: none yet).
    pub vector: Vec<f64>,
    /// Damping Ritz vector of the last estimate (empty: none yet).
    #[serde(default)]
    pub damping_vector: Vec<f64>,
    /// Contacts at the last estimate.
    pub contacts: usize,
    /// Step of the last estimate.
    pub step: u64,
    /// Estimates made so far.
    pub estimates: u64,
}

/// Linearised geometry of one grain–grain pair: unit normal a → b and its coefficients
/// (normal, tangential) for K and for C; all zero when the pair does not touch.
#[derive(Debug, Clone, Copy, Default)]
struct PairLink {
    normal: [f64; 2],
    stiffness: [f64; 2],
    damping: [f64; 2],
}

/// The contact network frozen at the current positions.
struct Network<'a> {
    grains: &'a Grains,
    neighbours: &'a NeighbourList,
    links: Vec<PairLink>,
    /// Bit w set when grain k touches wall w.
    wall_touch: Vec<u8>,
    inv_sqrt_mass: Vec<f64>,
    inv_sqrt_inertia: Vec<f64>,
    model: ContactModel,
    contacts: usize,
    parallel: bool,
}

/// Which operator to apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Operator {
    Stiffness,
    Damping,
}

impl<'a> Network<'a> {
    fn new(
        grains: &'a Grains,
        neighbours: &'a NeighbourList,
        walls: &BoxWalls,
        model: &ContactModel,
        parallel: bool,
    ) -> Self {
        let (kn, ks) = (model.normal_stiffness(), model.shear_stiffness());
        let (gn, gt) = (model.normal_damping(), model.shear_damping());
        let link = |p: usize| {
            let (a, b) = (neighbours.i[p] as usize, neighbours.j[p] as usize);
            let (pa, pb) = (grains.position[a], grains.position[b]);
            let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
            let d2 = dx * dx + dy * dy;
            let reach = grains.radius[a] + grains.radius[b];
            if (d2 >= reach * reach && !neighbours.state[p].bonded) || d2 == 0.0 {
                return PairLink::default();
            }
            let d = d2.sqrt();
            let (ma, mb) = (grains.mass[a], grains.mass[b]);
            let m_eff = ma * mb / (ma + mb);
            PairLink {
                normal: [dx / d, dy / d],
                stiffness: [kn, ks],
                damping: [gn * m_eff, gt * m_eff],
            }
        };
        let links: Vec<PairLink> = if parallel {
            (0..neighbours.i.len()).into_par_iter().with_min_len(CHUNK).map(link).collect()
        } else {
            (0..neighbours.i.len()).map(link).collect()
        };
        let w = walls.walls();
        let touch = |k: usize| {
            let ([x, y], r) = (grains.position[k], grains.radius[k]);
            let overlaps = [
                r - (x - w[0].position),
                r - (w[1].position - x),
                r - (y - w[2].position),
                r - (w[3].position - y),
            ];
            let mut bits = 0u8;
            for (side, u) in overlaps.iter().enumerate() {
                if w[side].active && *u > 0.0 {
                    bits |= 1 << side;
                }
            }
            bits
        };
        let wall_touch: Vec<u8> = if parallel {
            (0..grains.len()).into_par_iter().with_min_len(CHUNK).map(touch).collect()
        } else {
            (0..grains.len()).map(touch).collect()
        };
        let pair_contacts = links.iter().filter(|l| l.stiffness != [0.0, 0.0]).count();
        let wall_contacts: usize = wall_touch.iter().map(|b| b.count_ones() as usize).sum();
        let contacts = pair_contacts + wall_contacts;
        Network {
            grains,
            neighbours,
            links,
            wall_touch,
            inv_sqrt_mass: grains.mass.iter().map(|m| 1.0 / m.sqrt()).collect(),
            inv_sqrt_inertia: grains.inertia.iter().map(|i| 1.0 / i.sqrt()).collect(),
            model: *model,
            contacts,
            parallel,
        }
    }

    /// out = M^-½ K M^-½ y (or C): the gradient of ½ Σ_c (k_n δ_n² + k_s δ_t²) over the contacts,
    /// δ_n = (u_b − u_a)·n, δ_t = (u_b − u_a)·t − (θ_a r_a + θ_b r_b) for a pair and
    /// δ_n = u·n, δ_t = u·t + θ r against a wall (n outward, t = ẑ × n).
    fn apply(&self, operator: Operator, y: &[f64], out: &mut [f64]) {
        let g = self.grains;
        let nl = self.neighbours;
        let (sm, si) = (&self.inv_sqrt_mass, &self.inv_sqrt_inertia);
        let displacement =
            |k: usize| [y[3 * k] * sm[k], y[3 * k + 1] * sm[k], y[3 * k + 2] * si[k]];
        // Pass 1, per pair: force on b along (x, y) and the tangential force k_s δ_t.
        let pair_pass = |(c, chunk): (usize, &mut [[f64; 3]])| {
            for (o, f) in chunk.iter_mut().enumerate() {
                let p = c * CHUNK + o;
                let link = self.links[p];
                let coefficient =
                    if operator == Operator::Stiffness { link.stiffness } else { link.damping };
                if coefficient == [0.0, 0.0] {
                    *f = [0.0; 3];
                    continue;
                }
                let (a, b) = (nl.i[p] as usize, nl.j[p] as usize);
                let (ua, ub) = (displacement(a), displacement(b));
                let n = link.normal;
                let t = [-n[1], n[0]];
                let du = [ub[0] - ua[0], ub[1] - ua[1]];
                let dn = du[0] * n[0] + du[1] * n[1];
                let dt = du[0] * t[0] + du[1] * t[1] - (ua[2] * g.radius[a] + ub[2] * g.radius[b]);
                let (fn_, fs) = (coefficient[0] * dn, coefficient[1] * dt);
                *f = [fn_ * n[0] + fs * t[0], fn_ * n[1] + fs * t[1], fs];
            }
        };
        let mut pair_out = vec![[0.0; 3]; self.links.len()];
        if self.parallel {
            pair_out.par_chunks_mut(CHUNK).enumerate().for_each(pair_pass);
        } else {
            pair_out.chunks_mut(CHUNK).enumerate().for_each(pair_pass);
        }
        let wall_coefficient = |k: usize| match operator {
            Operator::Stiffness => [self.model.normal_stiffness(), self.model.shear_stiffness()],
            Operator::Damping => {
                [self.model.normal_damping() * g.mass[k], self.model.shear_damping() * g.mass[k]]
            }
        };
        // Pass 2, per grain in the fixed order of its incidence row, then walls.
        let grain_pass = |(c, chunk): (usize, &mut [f64])| {
            for (o, row) in chunk.chunks_mut(3).enumerate() {
                let k = c * CHUNK + o;
                let r = g.radius[k];
                let mut sum = [0.0; 3];
                for &e in &nl.incidence[nl.offsets[k] as usize..nl.offsets[k + 1] as usize] {
                    let f = pair_out[(e >> 1) as usize];
                    let sign = if e & 1 == 0 { -1.0 } else { 1.0 };
                    sum[0] += sign * f[0];
                    sum[1] += sign * f[1];
                    sum[2] -= r * f[2];
                }
                let bits = self.wall_touch[k];
                if bits != 0 {
                    let u = displacement(k);
                    let coefficient = wall_coefficient(k);
                    for side in Side::ALL {
                        if bits & (1 << side.index()) == 0 {
                            continue;
                        }
                        let n = side.outward_normal();
                        let t = [-n[1], n[0]];
                        let dn = u[0] * n[0] + u[1] * n[1];
                        let dt = u[0] * t[0] + u[1] * t[1] + u[2] * r;
                        let (fn_, fs) = (coefficient[0] * dn, coefficient[1] * dt);
                        sum[0] += fn_ * n[0] + fs * t[0];
                        sum[1] += fn_ * n[1] + fs * t[1];
                        sum[2] += r * fs;
                    }
                }
                row[0] = sum[0] * sm[k];
                row[1] = sum[1] * sm[k];
                row[2] = sum[2] * si[k];
            }
        };
        if self.parallel {
            out.par_chunks_mut(3 * CHUNK).enumerate().for_each(grain_pass);
        } else {
            out.chunks_mut(3 * CHUNK).enumerate().for_each(grain_pass);
        }
    }
}

/// Σ a_i b_i in fixed chunks added in order.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.chunks(DOT_CHUNK)
        .zip(b.chunks(DOT_CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum::<f64>())
        .sum()
}

/// The fixed start vector when there is no warm start: 1 + a golden-ratio sequence in
/// [−½, ½), so that no symmetry of the packing hides a mode.
fn fixed_start(len: usize) -> Vec<f64> {
    const GOLDEN: f64 = 0.618_033_988_749_894_9;
    (0..len).map(|i| 1.0 + ((i as f64 * GOLDEN).fract() - 0.5)).collect()
}

/// Lanczos on `operator` from `start` for at most `steps` steps (stopping early at an invariant
/// subspace). Returns the tridiagonal (α, β) and the Lanczos vectors.
fn lanczos(
    network: &Network<'_>,
    operator: Operator,
    start: &[f64],
    steps: usize,
) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let len = start.len();
    let norm = dot(start, start).sqrt();
    let mut basis: Vec<Vec<f64>> = vec![start.iter().map(|x| x / norm).collect()];
    let mut w = vec![0.0; len];
    let (mut alphas, mut betas) = (Vec::with_capacity(steps), Vec::with_capacity(steps));
    for j in 0..steps {
        let v = &basis[j];
        network.apply(operator, v, &mut w);
        let alpha = dot(&w, v);
        for (wi, vi) in w.iter_mut().zip(v) {
            *wi -= alpha * vi;
        }
        if j > 0 {
            let beta_previous = betas[j - 1];
            for (wi, pi) in w.iter_mut().zip(&basis[j - 1]) {
                *wi -= beta_previous * pi;
            }
        }
        alphas.push(alpha);
        let beta = dot(&w, &w).sqrt();
        if j + 1 == steps || beta.is_nan() || beta <= 1e-10 * alpha.abs() {
            break;
        }
        betas.push(beta);
        basis.push(w.iter().map(|x| x / beta).collect());
    }
    basis.truncate(alphas.len());
    (alphas, betas, basis)
}

/// Largest eigenvalue of the tridiagonal (α, β) and its eigenvector.
pub(crate) fn largest_ritz(alphas: &[f64], betas: &[f64]) -> (f64, Vec<f64>) {
    let m = alphas.len();
    let t = DMatrix::from_fn(m, m, |r, c| {
        if r == c {
            alphas[r]
        } else if r + 1 == c {
            betas[r]
        } else if c + 1 == r {
            betas[c]
        } else {
            0.0
        }
    });
    let eigen = SymmetricEigen::new(t);
    let mut best = 0;
    for k in 1..m {
        if eigen.eigenvalues[k] > eigen.eigenvalues[best] {
            best = k;
        }
    }
    (eigen.eigenvalues[best], eigen.eigenvectors.column(best).iter().copied().collect())
}

/// Largest eigenvalue of `operator` and its unit Ritz vector: Lanczos from the previous Ritz
/// vector `warm` plus the fixed start (the fixed start alone when `warm` does not match).
fn largest_eigenpair(
    network: &Network<'_>,
    operator: Operator,
    warm: &[f64],
    steps: usize,
) -> (f64, Vec<f64>) {
    let len = 3 * network.grains.len();
    let mut start = fixed_start(len);
    let spread = dot(&start, &start).sqrt();
    let warm_norm = if warm.len() == len { dot(warm, warm).sqrt() } else { 0.0 };
    if warm_norm > 0.0 && warm_norm.is_finite() {
        // The previous Ritz vector is often localised on one cluster; the spread part keeps the
        // Krylov space reaching every grain, so a new worst cluster elsewhere is not missed.
        for (s, w) in start.iter_mut().zip(warm) {
            *s = *s / spread + w / warm_norm;
        }
    }
    let (alphas, betas, basis) = lanczos(network, operator, &start, steps);
    let (value, y) = largest_ritz(&alphas, &betas);
    let mut vector = vec![0.0; len];
    for (yj, v) in y.iter().zip(&basis) {
        for (x, vi) in vector.iter_mut().zip(v) {
            *x += yj * vi;
        }
    }
    let norm = dot(&vector, &vector).sqrt();
    if norm > 0.0 && norm.is_finite() {
        vector.iter_mut().for_each(|x| *x /= norm);
    } else {
        vector = fixed_start(len);
    }
    (value.max(0.0), vector)
}

/// Estimates the largest stiffness and damping eigenvalues of the current contact network;
/// `None` when nothing touches (free flight). `warm` and `warm_damping` are the previous Ritz
/// vectors (ignored when their length does not match).
pub(crate) fn estimate(
    grains: &Grains,
    neighbours: &NeighbourList,
    walls: &BoxWalls,
    model: &ContactModel,
    warm: (&[f64], &[f64]),
    parallel: bool,
) -> Option<NetworkEstimate> {
    let network = Network::new(grains, neighbours, walls, model, parallel);
    if network.contacts == 0 {
        return None;
    }
    let (stiffness, vector) =
        largest_eigenpair(&network, Operator::Stiffness, warm.0, STIFFNESS_STEPS);
    let (damping, damping_vector) = if model.normal_damping() > 0.0 || model.shear_damping() > 0.0 {
        largest_eigenpair(&network, Operator::Damping, warm.1, DAMPING_STEPS)
    } else {
        (0.0, Vec::new())
    };
    Some(NetworkEstimate { stiffness, damping, contacts: network.contacts, vector, damping_vector })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn network_of(grains: &Grains, walls: &BoxWalls, model: &ContactModel) -> NetworkEstimate {
        let mut nl = NeighbourList { skin: 0.002, ..Default::default() };
        nl.rebuild(&grains.position, &grains.radius);
        estimate(grains, &nl, walls, model, (&[], &[]), false).unwrap()
    }

    #[test]
    fn pair_and_wall_eigenvalues_match_the_closed_forms() {
        let model = ContactModel::new(1e7, 1e7, 0.5).unwrap();
        let walls = BoxWalls::open_top(-1.0, 1.0, -1.0).unwrap();
        // Two equal disks overlapping: the tangential mode with rotation, k_s (2/m + 2r²/I) = 6k/m.
        let g = Grains::new(2650.0, &[[0.0, 0.0], [0.0199, 0.0]], &[0.01, 0.01]).unwrap();
        let m = g.mass(0);
        let e = network_of(&g, &walls, &model);
        assert_eq!(e.contacts, 1);
        assert!((e.stiffness / (6.0 * 1e7 / m) - 1.0).abs() < 1e-12, "{}", e.stiffness);
        // One disk on the floor: k_s (1/m + r²/I) = 3k/m.
        let g = Grains::new(2650.0, &[[0.0, -0.991]], &[0.01]).unwrap();
        let e = network_of(&g, &walls, &model);
        assert!((e.stiffness / (3.0 * 1e7 / m) - 1.0).abs() < 1e-12, "{}", e.stiffness);
    }

    /// A small hexagonal cluster of overlapping disks of two sizes in a box that touches it.
    fn cluster() -> (Grains, BoxWalls) {
        let (mut pos, mut rad) = (vec![], vec![]);
        for row in 0..3 {
            for col in 0..4 {
                let r = if (row + col) % 3 == 0 { 0.012 } else { 0.01 };
                let x = 0.0199 * col as f64 + 0.00995 * (row % 2) as f64;
                pos.push([x, 0.0172 * row as f64]);
                rad.push(r);
            }
        }
        let g = Grains::new(2650.0, &pos, &rad).unwrap();
        (g, BoxWalls::closed(-0.0095, 0.0692, -0.0098, 0.0440).unwrap())
    }

    #[test]
    fn lanczos_matches_the_dense_eigenvalues_of_the_assembled_operator() {
        let (g, walls) = cluster();
        let model =
            ContactModel::new(1e7, 0.7e7, 0.5).unwrap().with_damping(2000.0, 1000.0).unwrap();
        let mut nl = NeighbourList { skin: 0.002, ..Default::default() };
        nl.rebuild(&g.position, &g.radius);
        let network = Network::new(&g, &nl, &walls, &model, false);
        assert!(network.wall_touch.iter().any(|&b| b != 0));
        let dim = 3 * g.len();
        let e = estimate(&g, &nl, &walls, &model, (&[], &[]), false).unwrap();
        for (operator, estimated) in
            [(Operator::Stiffness, e.stiffness), (Operator::Damping, e.damping)]
        {
            let mut a = DMatrix::zeros(dim, dim);
            let mut unit = vec![0.0; dim];
            let mut column = vec![0.0; dim];
            for c in 0..dim {
                unit.iter_mut().for_each(|x| *x = 0.0);
                unit[c] = 1.0;
                network.apply(operator, &unit, &mut column);
                for r in 0..dim {
                    a[(r, c)] = column[r];
                }
            }
            let scale = a.amax();
            assert!((&a - a.transpose()).amax() < 1e-12 * scale, "{operator:?} not symmetric");
            let eigen = SymmetricEigen::new(a);
            assert!(eigen.eigenvalues.min() > -1e-9 * scale, "{operator:?} not positive");
            let exact = eigen.eigenvalues.max();
            assert!(estimated <= exact * (1.0 + 1e-12), "{operator:?}: {estimated} > {exact}");
            assert!(estimated > 0.99 * exact, "{operator:?}: {estimated} against {exact}");
        }
    }

    #[test]
    fn free_flight_has_no_network() {
        let model = ContactModel::new(1e7, 1e7, 0.5).unwrap();
        let walls = BoxWalls::open_top(-1.0, 1.0, -1.0).unwrap();
        let g = Grains::new(2650.0, &[[0.0, 0.0], [0.05, 0.0]], &[0.01, 0.01]).unwrap();
        let mut nl = NeighbourList { skin: 0.002, ..Default::default() };
        nl.rebuild(&g.position, &g.radius);
        assert!(estimate(&g, &nl, &walls, &model, (&[], &[]), false).is_none());
    }
}
