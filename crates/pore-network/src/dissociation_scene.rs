//! The report's dissociation runs as typed presets (Fig 94–97, L678–719): a lattice, its
//! partially drained boundary, where the crystals sit and the physical parameters.

use crate::square_lattice::unit_uniform;
use crate::{
    Confinement, DEFAULT_COHESION, Dissociation, DissociationControls, DissociationParameters,
    DissociationPhysics, Error, Injection, LatticeMechanics, MechanicsParameters, Network,
    SquareLattice, dissociate_deforming, partially_drained,
};
use rand_pcg::Pcg64;
use rand_pcg::rand_core::SeedableRng;
use seep_core::{Allowed, require};

/// Where the crystals sit: `count` blocks of `block`×`block` pores, one pore apart at least
/// (separate gas clusters at the start), with centres drawn from the scene's seed within
/// `spread` × L/2 of the lattice centre (1 = anywhere off the boundary; the report's Fig 97
/// concentrates them at the centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrateBlocks {
    /// Number of blocks.
    pub count: usize,
    /// Side of a block in pores (the report's Fig 94: 3).
    pub block: usize,
    /// Fraction of the half-width the centres may lie from the lattice centre, in (0, 1] [-].
    pub spread: f64,
}

/// One dissociation run of the report.
#[derive(Debug, Clone, PartialEq)]
pub struct DissociationScene {
    /// The lattice (centre injection geometry: the boundary pores are the outlet, at p0).
    pub lattice: SquareLattice,
    /// Seed of the apertures and of the block centres.
    pub seed: u64,
    /// k and A of the boundary throats are divided by this (the report: 10³, L678) [-].
    pub boundary_reduction: f64,
    /// The crystals.
    pub hydrate: HydrateBlocks,
    /// Physical parameters (`hydrate_pores` is filled by [`DissociationScene::build`]).
    pub params: DissociationParameters,
    /// The deformable lattice, or `None` for a rigid network.
    pub mechanics: Option<MechanicsParameters>,
}

impl DissociationScene {
    /// Fig 94: 200×200, λ = 0.2, ε0 = 0.01, a = 1 µm, μ = 1 mPa·s, γ = 0.07 N/m, equilibrium
    /// at T0 = 0.5 °C and p0 = 2.58 MPa, ΔT = 10 °C (L678 caption); r̄ = a. Where the report is
    /// silent: E* = 2 GPa (Fig 96's), a rigid box, 24 blocks of 3×3 (2 % of the pores), crystals
    /// filling 80 % of their pore, gas 10 %.
    pub fn fig94() -> Self {
        let a = 1e-6;
        DissociationScene {
            lattice: SquareLattice {
                size: 200,
                pore_size: a,
                mean_aperture: a,
                disorder: 0.2,
                surface_tension: 0.07,
                injection: Injection::Centre,
            },
            seed: 94,
            boundary_reduction: 1e3,
            hydrate: HydrateBlocks { count: 24, block: 3, spread: 0.8 },
            params: DissociationParameters {
                viscosity: 1e-3,
                boundary_pressure: 2.58e6,
                initial_temperature: 273.65,
                temperature_step: 10.0,
                compressibility: capillary_core::effective_compressibility(a, 0.07)
                    .expect("a = 1 µm and γ = 0.07 N/m are valid"),
                hydrate_pores: Vec::new(),
                hydrate_fraction: 0.8,
                initial_gas_fraction: 0.1,
            },
            mechanics: Some(MechanicsParameters {
                constrained_modulus: 2e9,
                prestrain: 0.01,
                cohesion: DEFAULT_COHESION,
                confinement: Confinement::RigidBox,
            }),
        }
    }

    /// Fig 95: Fig 94 at 100×100, λ = 0.1 and ΔT = 1.5 °C (6 blocks, 0.5 % of the pores).
    pub fn fig95() -> Self {
        let mut s = Self::fig94();
        s.lattice.size = 100;
        s.lattice.disorder = 0.1;
        s.params.temperature_step = 1.5;
        s.hydrate.count = 6;
        s.seed = 95;
        s
    }

    /// Fig 96: 100×100, λ = 0.1, apertures scaled by 1/β (r̄ = a/β, so k ∝ β⁻²), ΔT = 10 °C.
    pub fn fig96(beta: f64) -> Self {
        let mut s = Self::fig94();
        s.lattice.size = 100;
        s.lattice.disorder = 0.1;
        s.lattice.mean_aperture = s.lattice.pore_size / beta;
        s.hydrate.count = 6;
        s.seed = 96;
        s
    }

    /// Fig 97: Fig 96 with λ = 0.05, E* = 1.85 GPa and the crystals concentrated at the centre
    /// (spread 0.3). The report gives no confinement for Fig 97; ε0 = 10⁻³ here (at Fig 94's
    /// 0.01, β = 10 moves the apertures by ≈ 1.3 % of r̄ against a 5 % disorder and nothing
    /// opens; `docs/pore-network.md`).
    pub fn fig97(beta: f64) -> Self {
        let mut s = Self::fig96(beta);
        s.lattice.disorder = 0.05;
        if let Some(m) = s.mechanics.as_mut() {
            m.constrained_modulus = 1.85e9;
            m.prestrain = 1e-3;
        }
        s.hydrate.spread = 0.3;
        s.seed = 97;
        s
    }

    /// p_c,min and p_c,max = 2γ/((1 ± λ) r̄) (Fig 96's bounds on p_ex) [Pa].
    pub fn capillary_bounds(&self) -> (f64, f64) {
        let (g, l, r) =
            (self.lattice.surface_tension, self.lattice.disorder, self.lattice.mean_aperture);
        (2.0 * g / ((1.0 + l) * r), 2.0 * g / ((1.0 - l) * r))
    }

    /// The network (boundary throats narrowed) and the parameters with the crystals placed.
    pub fn build(&self) -> Result<(Network, DissociationParameters), Error> {
        let network = partially_drained(&self.lattice.build(self.seed)?, self.boundary_reduction)?;
        let mut params = self.params.clone();
        params.hydrate_pores = self.block_pores()?;
        Ok((network, params))
    }

    /// The fracturing number of the scene's grains, Eq 46 generalised to r̄ ≠ a:
    /// N_f = γ a/(λ r̄² E* ε0^½) = (a/r̄)² · γ/(λ a E* ε0^½) — the pressure push after a pore
    /// drains is (2γ/r̄) a² and the opening it must make is λ r̄ (`docs/pore-network.md`);
    /// `None` on a rigid lattice [-].
    pub fn fracturing_number(&self) -> Result<Option<f64>, Error> {
        let Some(m) = self.mechanics else { return Ok(None) };
        let (a, r) = (self.lattice.pore_size, self.lattice.mean_aperture);
        let eq46 = capillary_core::fracturing_number_deformable(
            self.lattice.surface_tension,
            self.lattice.disorder,
            a,
            m.constrained_modulus,
            m.prestrain,
        )?;
        Ok(Some(eq46 * (a / r) * (a / r)))
    }

    /// Builds and runs the scene (on the deformable lattice when `mechanics` is set).
    pub fn run(
        &self,
        physics: DissociationPhysics,
        controls: DissociationControls,
    ) -> Result<Dissociation, Error> {
        let (network, params) = self.build()?;
        // The grains see the lattice's own apertures; the boundary's narrowing is a flow
        // property (k and A ÷ 10³) and follows their relative change.
        let mut lattice = match self.mechanics {
            Some(m) => {
                Some(LatticeMechanics::new(&self.lattice, &self.lattice.build(self.seed)?, m)?)
            }
            None => None,
        };
        dissociate_deforming(&network, &params, physics, controls, lattice.as_mut())
    }

    /// The pores of the blocks, block by block, row by row within a block.
    fn block_pores(&self) -> Result<Vec<usize>, Error> {
        let (l, b) = (self.lattice.size, self.hydrate.block);
        let spread =
            require("spread", self.hydrate.spread, "-", Allowed::new(0.0, false, 1.0, true))?;
        if b == 0 || l < b + 4 {
            return Err(Error::field("hydrate.block", format!("{b} pores does not fit L = {l}")));
        }
        // Block corners (lower left) keep one pore from the boundary ring.
        let (lo, hi) = (2.0, (l - b - 1) as f64);
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo) * spread);
        let mut rng = Pcg64::seed_from_u64(self.seed ^ 0x0068_7964_7261_7465);
        let mut corners: Vec<(usize, usize)> = Vec::new();
        let mut tries = 0;
        while corners.len() < self.hydrate.count {
            tries += 1;
            if tries > 10_000 * self.hydrate.count.max(1) {
                return Err(Error::field(
                    "hydrate.count",
                    format!("{} blocks of {b}×{b} do not fit apart", self.hydrate.count),
                ));
            }
            let draw = |rng: &mut Pcg64| {
                (mid - half + 2.0 * half * unit_uniform(rng)).round().clamp(lo, hi) as usize
            };
            let (i, j) = (draw(&mut rng), draw(&mut rng));
            // One water pore at least between two blocks.
            if corners.iter().all(|&(ci, cj)| i.abs_diff(ci) > b || j.abs_diff(cj) > b) {
                corners.push((i, j));
            }
        }
        Ok(corners
            .iter()
            .flat_map(|&(i, j)| {
                (j..j + b).flat_map(move |y| (i..i + b).map(move |x| self.lattice.pore(x, y)))
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_apart_inside_and_repeat_with_the_seed() {
        let scene = DissociationScene::fig95();
        let (net, params) = scene.build().unwrap();
        assert_eq!(params.hydrate_pores.len(), 6 * 9);
        assert_eq!(params.hydrate_pores, scene.build().unwrap().1.hydrate_pores);
        let mut sorted = params.hydrate_pores.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 54, "blocks overlap");
        let hydrate: Vec<bool> =
            (0..net.pore_count()).map(|p| params.hydrate_pores.contains(&p)).collect();
        for &h in &params.hydrate_pores {
            assert!(!net.is_outlet(h));
            for (_, j) in net.neighbours(h) {
                assert!(!net.is_outlet(j), "a block touches the boundary ring");
            }
        }
        // Blocks are separate: the 4-connected clusters of hydrate pores are exactly 6.
        let mut seen = vec![false; net.pore_count()];
        let mut clusters = 0;
        for &h in &params.hydrate_pores {
            if seen[h] {
                continue;
            }
            clusters += 1;
            let mut stack = vec![h];
            seen[h] = true;
            while let Some(p) = stack.pop() {
                for (_, j) in net.neighbours(p) {
                    if hydrate[j] && !seen[j] {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        assert_eq!(clusters, 6);
    }

    #[test]
    fn fig96_bounds_scale_with_beta_and_bad_blocks_are_errors() {
        let (lo1, hi1) = DissociationScene::fig96(1.0).capillary_bounds();
        let (lo10, hi10) = DissociationScene::fig96(10.0).capillary_bounds();
        assert!((lo10 / lo1 - 10.0).abs() < 1e-12 && (hi10 / hi1 - 10.0).abs() < 1e-12);
        assert!((lo1 - 0.14e6 / 1.1).abs() < 1e-6);
        let mut s = DissociationScene::fig95();
        s.hydrate.count = 5000;
        assert!(s.build().unwrap_err().to_string().contains("hydrate.count"));
        s.hydrate = HydrateBlocks { count: 1, block: 3, spread: 0.0 };
        assert!(s.build().unwrap_err().to_string().contains("spread"));
    }
}
