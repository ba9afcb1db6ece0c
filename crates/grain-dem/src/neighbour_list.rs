//! Verlet neighbour list built with a cell list: every pair closer than r_i + r_j + skin, with
//! its contact history, sorted by (i, j), and the per-grain incidence used to sum forces in a
//! fixed order.

use crate::ContactState;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Per-pair result of the last force evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct PairForce {
    /// Force on grain i [N]; grain j receives the opposite.
    pub force: [f64; 2],
    /// Tangential force along t; torque on i is r_i·this and on j r_j·this [N].
    pub tangential: f64,
    /// The dashpots' share of the force on grain i [N, N] and of the tangential force [N].
    pub dissipative: [f64; 3],
    /// Whether the pair touches (or is bonded).
    pub active: bool,
}

/// The neighbour pairs and their history.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct NeighbourList {
    pub i: Vec<u32>,
    pub j: Vec<u32>,
    pub state: Vec<ContactState>,
    pub out: Vec<PairForce>,
    /// CSR offsets into `incidence`, one row per grain.
    pub offsets: Vec<u32>,
    /// Pair index × 2 + (0 when the grain is i, 1 when it is j).
    pub incidence: Vec<u32>,
    /// Positions at the last build [m].
    pub reference: Vec<[f64; 2]>,
    /// Skin distance [m].
    pub skin: f64,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighbourList {
    /// Whether a grain has moved more than half the skin since the last build.
    pub fn needs_rebuild(&self, position: &[[f64; 2]]) -> bool {
        if self.reference.len() != position.len() {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        let moved = |(p, q): (&[f64; 2], &[f64; 2])| {
            let (dx, dy) = (p[0] - q[0], p[1] - q[1]);
            let d2 = dx * dx + dy * dy;
            d2.is_nan() || d2 > limit
        };
        if position.len() >= 4096 {
            position.par_iter().zip(self.reference.par_iter()).with_min_len(4096).any(moved)
        } else {
            position.iter().zip(self.reference.iter()).any(moved)
        }
    }

    /// Rebuilds the pair list, carrying over the history of pairs that persist (and keeping
    /// bonded pairs whatever their distance).
    pub fn rebuild(&mut self, position: &[[f64; 2]], radius: &[f64]) {
        let n = position.len();
        let r_max = radius.iter().fold(0.0_f64, |a, &b| a.max(b));
        let cell = 2.0 * r_max + self.skin;
        let (mut x0, mut y0, mut x1, mut y1) =
            (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in position {
            x0 = x0.min(p[0]);
            y0 = y0.min(p[1]);
            x1 = x1.max(p[0]);
            y1 = y1.max(p[1]);
        }
        // Grains flung far apart (a diverging run) must not ask for a huge grid: the cells grow
        // until there are at most 4 per grain.
        let max_cells = (4 * n + 16) as f64;
        let area_cells = ((x1 - x0) / cell + 1.0) * ((y1 - y0) / cell + 1.0);
        let cell =
            if area_cells > max_cells { cell * (area_cells / max_cells).sqrt() } else { cell };
        let nx = (((x1 - x0) / cell) as usize + 1).max(1);
        let ny = (((y1 - y0) / cell) as usize + 1).max(1);
        let cell_of = |p: [f64; 2]| -> (usize, usize) {
            (
                (((p[0] - x0) / cell) as usize).min(nx - 1),
                (((p[1] - y0) / cell) as usize).min(ny - 1),
            )
        };
        // Counting sort of grains by cell.
        let mut start = vec![0u32; nx * ny + 1];
        for p in position {
            let (cx, cy) = cell_of(*p);
            start[cy * nx + cx + 1] += 1;
        }
        for c in 0..nx * ny {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut members = vec![0u32; n];
        for (k, p) in position.iter().enumerate() {
            let (cx, cy) = cell_of(*p);
            let c = cy * nx + cx;
            members[fill[c] as usize] = k as u32;
            fill[c] += 1;
        }
        let skin = self.skin;
        let candidates: Vec<Vec<u32>> = (0..n)
            .into_par_iter()
            .with_min_len(256)
            .map(|a| {
                let pa = position[a];
                let (cx, cy) = cell_of(pa);
                let mut found = Vec::new();
                for gy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                    for gx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                        let c = gy * nx + gx;
                        for &b in &members[start[c] as usize..start[c + 1] as usize] {
                            if (b as usize) <= a {
                                continue;
                            }
                            let pb = position[b as usize];
                            let reach = radius[a] + radius[b as usize] + skin;
                            let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
                            if dx * dx + dy * dy < reach * reach {
                                found.push(b);
                            }
                        }
                    }
                }
                found.sort_unstable();
                found
            })
            .collect();
        // Merge with the old sorted list.
        let total: usize = candidates.iter().map(Vec::len).sum();
        let (mut ni, mut nj, mut ns) =
            (Vec::with_capacity(total), Vec::with_capacity(total), Vec::with_capacity(total));
        let mut old = 0usize;
        let old_len = self.i.len();
        let key = |i: u32, j: u32| ((i as u64) << 32) | j as u64;
        for (a, list) in candidates.iter().enumerate() {
            for &b in list {
                let k_new = key(a as u32, b);
                while old < old_len && key(self.i[old], self.j[old]) < k_new {
                    if self.state[old].bonded {
                        ni.push(self.i[old]);
                        nj.push(self.j[old]);
                        ns.push(self.state[old]);
                    }
                    old += 1;
                }
                let mut state = ContactState::default();
                if old < old_len && key(self.i[old], self.j[old]) == k_new {
                    state = self.state[old];
                    old += 1;
                }
                ni.push(a as u32);
                nj.push(b);
                ns.push(state);
            }
        }
        while old < old_len {
            if self.state[old].bonded {
                ni.push(self.i[old]);
                nj.push(self.j[old]);
                ns.push(self.state[old]);
            }
            old += 1;
        }
        self.out = vec![PairForce::default(); ni.len()];
        self.i = ni;
        self.j = nj;
        self.state = ns;
        self.build_incidence(n);
        self.reference = position.to_vec();
        self.builds += 1;
    }

    fn build_incidence(&mut self, n: usize) {
        let mut offsets = vec![0u32; n + 1];
        for (&a, &b) in self.i.iter().zip(&self.j) {
            offsets[a as usize + 1] += 1;
            offsets[b as usize + 1] += 1;
        }
        for k in 0..n {
            offsets[k + 1] += offsets[k];
        }
        let mut fill = offsets.clone();
        let mut incidence = vec![0u32; offsets[n] as usize];
        for (p, (&a, &b)) in self.i.iter().zip(&self.j).enumerate() {
            incidence[fill[a as usize] as usize] = 2 * p as u32;
            fill[a as usize] += 1;
            incidence[fill[b as usize] as usize] = 2 * p as u32 + 1;
            fill[b as usize] += 1;
        }
        self.offsets = offsets;
        self.incidence = incidence;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_apart_grains_do_not_need_a_huge_grid() {
        let pos = vec![[0.0, 0.0], [1e9, 1e9], [0.015, 0.0]];
        let rad = vec![0.01; 3];
        let mut list = NeighbourList { skin: 0.002, ..Default::default() };
        list.rebuild(&pos, &rad);
        assert_eq!((list.i.as_slice(), list.j.as_slice()), (&[0u32][..], &[2u32][..]));
    }

    #[test]
    fn cell_list_finds_the_same_pairs_as_brute_force() {
        let mut x = 0.123_f64;
        let mut next = || {
            x = (x * 9301.0 + 49297.0) % 233280.0;
            x / 233280.0
        };
        let pos: Vec<[f64; 2]> = (0..400).map(|_| [next() * 2.0, next() * 1.0]).collect();
        let rad: Vec<f64> = (0..400).map(|_| 0.01 + 0.02 * next()).collect();
        let mut list = NeighbourList { skin: 0.005, ..Default::default() };
        list.rebuild(&pos, &rad);
        let mut brute = Vec::new();
        for a in 0..pos.len() {
            for b in a + 1..pos.len() {
                let reach = rad[a] + rad[b] + 0.005;
                let d2 = (pos[a][0] - pos[b][0]).powi(2) + (pos[a][1] - pos[b][1]).powi(2);
                if d2 < reach * reach {
                    brute.push((a as u32, b as u32));
                }
            }
        }
        let found: Vec<(u32, u32)> = list.i.iter().copied().zip(list.j.iter().copied()).collect();
        assert_eq!(found, brute);
        assert_eq!(list.offsets[pos.len()] as usize, 2 * brute.len());
    }
}
