//! The cost of the deformable lattice in viscous drainage: wall time per invasion event at
//! L = 100, 200, 400 (or those given), with and without the mechanics, over the first
//! `--invasions` events (default 100) at Ca* = 10, λ = 0.3, E* = 1 GPa, ε0 = 0.05:
//!
//! ```text
//! cargo run --release -p pore-network --example deformable_cost -- [--sizes 100,200,400]
//!     [--invasions N] [--repeats R]
//! ```
//!
//! Prints, per L, the medians over `--repeats` (default 3) runs, the lattice's share of the
//! time and the balances per invasion.

use pore_network::{
    Confinement, DEFAULT_COHESION, DrainageControls, DrainageHooks, DrainageParameters, Injection,
    LatticeMechanics, MechanicsParameters, PressureScheme, SquareLattice, drain, drain_deforming,
};
use seep_core::verification::median;
use std::process::ExitCode;
use std::time::Instant;

fn run(args: &[String]) -> Result<String, String> {
    let (mut sizes, mut invasions, mut repeats) = (vec![100usize, 200, 400], 100usize, 3usize);
    let mut i = 0;
    while i < args.len() {
        let value = args.get(i + 1).ok_or_else(|| format!("{} needs a value", args[i]))?;
        match args[i].as_str() {
            "--sizes" => {
                sizes = value
                    .split(',')
                    .map(|v| v.parse().map_err(|e| format!("--sizes: {e}")))
                    .collect::<Result<_, _>>()?
            }
            "--invasions" => invasions = value.parse().map_err(|e| format!("--invasions: {e}"))?,
            "--repeats" => repeats = value.parse().map_err(|e| format!("--repeats: {e}"))?,
            other => return Err(format!("unknown argument {other}")),
        }
        i += 2;
    }
    let mut out = String::from(
        "L,invasions,rigid_ms_per_invasion,deforming_ms_per_invasion,lattice_share,balances_per_invasion\n",
    );
    for &size in &sizes {
        let lambda = 0.3;
        let lattice = SquareLattice::report(size, lambda, Injection::Centre);
        let network = lattice.build(1).map_err(|e| e.to_string())?;
        let ca = 10.0 * lambda / (1.0 - lambda * lambda) / size as f64;
        let params = DrainageParameters::from_capillary_number(ca, size, 0.1e-6, 0.07, 1e-3, 0.0)
            .map_err(|e| e.to_string())?;
        let controls = DrainageControls {
            scheme: PressureScheme::Implicit { max_step: 1.0 },
            max_invasions: invasions,
            ..DrainageControls::EXPLICIT
        };
        let grains = MechanicsParameters {
            constrained_modulus: 1e9,
            prestrain: 0.05,
            cohesion: DEFAULT_COHESION,
            confinement: Confinement::RigidBox,
        };
        let (mut rigid, mut soft, mut balances) = (Vec::new(), Vec::new(), 0);
        for _ in 0..repeats {
            let start = Instant::now();
            let d = drain(&network, params, controls).map_err(|e| e.to_string())?;
            rigid.push(start.elapsed().as_secs_f64() / d.events.len() as f64);
            let mut mechanics =
                LatticeMechanics::new(&lattice, &network, grains).map_err(|e| e.to_string())?;
            let start = Instant::now();
            let d = drain_deforming(
                &network,
                params,
                controls,
                DrainageHooks::default(),
                Some(&mut mechanics),
            )
            .map_err(|e| e.to_string())?;
            soft.push(start.elapsed().as_secs_f64() / d.events.len() as f64);
            balances = d.mechanics_solves;
        }
        let (r, s) = (median(rigid), median(soft));
        out.push_str(&format!(
            "{size},{invasions},{:.3},{:.3},{:.3},{:.2}\n",
            r * 1e3,
            s * 1e3,
            (s - r) / s,
            balances as f64 / invasions as f64
        ));
    }
    Ok(out)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("deformable_cost: {e}");
            ExitCode::FAILURE
        }
    }
}
