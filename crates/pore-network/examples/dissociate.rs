//! Hydrate dissociation on one of the report's presets (Fig 94–97), writing the pressure
//! records (Fig 95) and the invasions:
//!
//! ```text
//! cargo run --release -p pore-network --example dissociate -- [--preset fig94|fig95|fig96|fig97]
//!     [--beta B] [--size L] [--duration S] [--rigid | --prestrain ε0 --modulus E*]
//!     [--csv RECORDS.csv] [--events EVENTS.csv]
//! ```
//!
//! Defaults: Fig 95 (100×100, λ = 0.1, ΔT = 1.5 °C), β = 1, at most 100 s; the run stops
//! once the hydrate is used up (or at P_eq) and no meniscus is driven. The lattice deforms
//! (the preset's E* and ε0, or those given) unless `--rigid`. RECORDS.csv has one row per
//! step: `time,tracked_gas_pressure,adjacent_water_pressure,mean_gas_pressure,
//! tracked_gas_moles,gas_moles,hydrate_moles,largest_water_overpressure,gas_pores`;
//! EVENTS.csv `time,pore,throat,gas_pressure`.

use hydrate_kinetics::{KimBishnoi, Kwon2006};
use pore_network::{
    DissociationControls, DissociationPhysics, DissociationScene, FR_SHARE, fracture_share,
    write_atomically,
};
use seep_core::eos::IdealGas;
use seep_core::verification::median;
use std::fmt::Write as _;
use std::process::ExitCode;
use std::time::Instant;

fn run(args: &[String]) -> Result<String, String> {
    let (mut preset, mut beta, mut size, mut duration) = ("fig95".to_string(), 1.0, None, 100.0);
    let (mut csv, mut events_csv) = (None::<String>, None::<String>);
    let mut rigid = false;
    let (mut prestrain, mut modulus) = (None, None);
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--rigid" {
            rigid = true;
            i += 1;
            continue;
        }
        let value = || args.get(i + 1).cloned().ok_or_else(|| format!("{} needs a value", args[i]));
        let bad = |e: &dyn std::fmt::Display| format!("{}: {e}", args[i]);
        match args[i].as_str() {
            "--preset" => preset = value()?,
            "--beta" => beta = value()?.parse().map_err(|e| bad(&e))?,
            "--size" => size = Some(value()?.parse::<usize>().map_err(|e| bad(&e))?),
            "--duration" => duration = value()?.parse().map_err(|e| bad(&e))?,
            "--prestrain" => prestrain = Some(value()?.parse::<f64>().map_err(|e| bad(&e))?),
            "--modulus" => modulus = Some(value()?.parse::<f64>().map_err(|e| bad(&e))?),
            "--csv" => csv = Some(value()?),
            "--events" => events_csv = Some(value()?),
            other => return Err(format!("unknown argument {other}")),
        }
        i += 2;
    }
    let mut scene = match preset.as_str() {
        "fig94" => DissociationScene::fig94(),
        "fig95" => DissociationScene::fig95(),
        "fig96" => DissociationScene::fig96(beta),
        "fig97" => DissociationScene::fig97(beta),
        other => return Err(format!("--preset {other}: one of fig94, fig95, fig96, fig97")),
    };
    if let Some(l) = size {
        scene.lattice.size = l;
    }
    if let Some(m) = scene.mechanics.as_mut() {
        m.prestrain = prestrain.unwrap_or(m.prestrain);
        m.constrained_modulus = modulus.unwrap_or(m.constrained_modulus);
    }
    if rigid {
        scene.mechanics = None;
    }
    let (network, params) = scene.build().map_err(|e| e.to_string())?;
    let eos = IdealGas::methane();
    let physics = DissociationPhysics {
        kinetics: KimBishnoi::CLARKE_BISHNOI_2001,
        eos: &eos,
        curve: &Kwon2006,
    };
    let controls = DissociationControls {
        duration,
        max_step: 1.0,
        max_steps: 50_000_000,
        stop_when_dissociated: true,
    };
    let start = Instant::now();
    let run = scene.run(physics, controls).map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = csv {
        let mut out = String::from(
            "time,tracked_gas_pressure,adjacent_water_pressure,mean_gas_pressure,\
             tracked_gas_moles,gas_moles,hydrate_moles,largest_water_overpressure,gas_pores\n",
        );
        for r in &run.records {
            writeln!(
                out,
                "{:e},{},{},{},{:e},{:e},{:e},{},{}",
                r.time,
                r.tracked_gas_pressure,
                r.adjacent_water_pressure,
                r.mean_gas_pressure,
                r.tracked_gas_moles,
                r.gas_moles,
                r.hydrate_moles,
                r.largest_water_overpressure,
                r.gas_pores
            )
            .expect("writing to a String");
        }
        write_atomically(&path, out.as_bytes()).map_err(|e| e.to_string())?;
    }
    if let Some(path) = events_csv {
        let mut out = String::from("time,pore,throat,gas_pressure\n");
        for e in &run.events {
            writeln!(out, "{:e},{},{},{}", e.time, e.pore, e.throat, e.gas_pressure)
                .expect("writing to a String");
        }
        write_atomically(&path, out.as_bytes()).map_err(|e| e.to_string())?;
    }
    let (low, high) = scene.capillary_bounds();
    let n_f = scene.fracturing_number().map_err(|e| e.to_string())?;
    let share = fracture_share(
        &network,
        run.events.iter().map(|e| (e.throat, e.aperture)),
        scene.lattice.disorder,
    )
    .map_err(|e| e.to_string())?;
    let t_p = median(run.relaxation_times(1.0));
    let t_d = median(run.buildup_times.clone());
    Ok(format!(
        "{preset} L = {} β = {beta}: {} invasions, {} steps, {:.3} s simulated ({}), \
         breakthrough {}\n\
         p_ex = {:.4} MPa, capillary bounds [{:.4}, {:.4}] MPa, P_eq − p0 = {:.4} MPa, \
         max p_g/P_eq = {:.6}\n\
         t_p median {t_p:.3e} s, t_d median {t_d:.3e} s, ratio {:.3e}; methane imbalance {:.1e}\n\
         wall {wall:.2} s ({:.1} µs per step, {} factorisations, {} reuse iterations); \
         {} lattice balances (worst residual {:.1e}), {} springs open at the end; \
         {:.3} of the invasions through throats opened by more than λ (FR at ≥ {FR_SHARE}); \
         N_f = γa/(λ r̄² E* √ε0) = {n_f:?}",
        scene.lattice.size,
        run.events.len(),
        run.steps,
        run.time,
        if run.finished { "finished" } else { "stopped at the duration" },
        run.breakthrough,
        run.peak_mean_overpressure / 1e6,
        low / 1e6,
        high / 1e6,
        (run.equilibrium_pressure - params.boundary_pressure) / 1e6,
        run.highest_equilibrium_ratio,
        t_d / t_p,
        run.methane_imbalance(),
        wall * 1e6 / run.steps.max(1) as f64,
        run.factorisations,
        run.solver_iterations,
        run.mechanics_solves,
        run.mechanics_residual,
        run.records.last().map_or(0, |r| r.open_springs),
        share,
    ))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(summary) => {
            println!("{summary}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("dissociate: {e}");
            ExitCode::FAILURE
        }
    }
}
