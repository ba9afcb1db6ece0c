//! Hydrate dissociation: over random settings the gas stays below P_eq, methane is conserved
//! and no pore is invaded twice; any bad number is an error, never a panic.

use hydrate_kinetics::{KimBishnoi, Kwon2006};
use pore_network::{
    DissociationControls, DissociationParameters, DissociationPhysics, DissociationScene,
    HydrateBlocks, dissociate,
};
use proptest::prelude::*;
use seep_core::eos::IdealGas;

const CONTROLS: DissociationControls = DissociationControls {
    duration: 50.0,
    max_step: 1.0,
    max_steps: 200_000,
    stop_when_dissociated: true,
};

fn physics(eos: &IdealGas) -> DissociationPhysics<'_> {
    DissociationPhysics { kinetics: KimBishnoi::CLARKE_BISHNOI_2001, eos, curve: &Kwon2006 }
}

/// A small Fig 96-like scene: 12², one 3×3 block, rigid or deforming.
fn scene(beta: f64, disorder: f64, step: f64, deforming: bool, seed: u64) -> DissociationScene {
    let mut s = DissociationScene::fig96(beta);
    s.lattice.size = 12;
    s.lattice.disorder = disorder;
    s.params.temperature_step = step;
    s.hydrate = HydrateBlocks { count: 1, block: 3, spread: 1.0 };
    s.seed = seed;
    if !deforming {
        s.mechanics = None;
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn gas_stays_below_equilibrium_and_methane_is_conserved(
        beta in 1.0f64..20.0,
        disorder in 0.05f64..0.5,
        step in 0.2f64..12.0,
        deforming in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let eos = IdealGas::methane();
        let scene = scene(beta, disorder, step, deforming, seed);
        let run = scene.run(physics(&eos), CONTROLS).unwrap();
        prop_assert!(run.highest_equilibrium_ratio < 1.0);
        prop_assert!(run.methane_imbalance() < 1e-9, "{:e}", run.methane_imbalance());
        prop_assert!(run.peak_mean_overpressure < run.equilibrium_pressure - 2.58e6);
        let mut pores: Vec<usize> = run.events.iter().map(|e| e.pore).collect();
        pores.sort_unstable();
        pores.dedup();
        prop_assert_eq!(pores.len(), run.events.len());
        for r in &run.records {
            prop_assert!(r.tracked_gas_pressure < run.equilibrium_pressure);
            prop_assert!(r.hydrate_moles >= 0.0 && r.gas_moles > 0.0);
        }
    }

    #[test]
    fn a_bad_number_is_an_error_not_a_panic(
        bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0), Just(0.0)],
        which in 0usize..7,
    ) {
        let eos = IdealGas::methane();
        let (network, params) = scene(1.0, 0.1, 1.5, false, 1).build().unwrap();
        let mut p: DissociationParameters = params.clone();
        let mut c = CONTROLS;
        match which {
            0 => p.viscosity = bad,
            1 => p.boundary_pressure = bad,
            2 => p.temperature_step = bad,
            3 => p.compressibility = bad,
            4 => p.hydrate_fraction = bad,
            5 => p.initial_gas_fraction = bad,
            _ => c.duration = bad,
        }
        let result = dissociate(&network, &p, physics(&eos), c);
        prop_assert!(result.is_err());
    }
}
