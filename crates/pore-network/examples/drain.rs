//! Viscous drainage on a centre-injected square lattice, writing the pressure halo (Fig 89b):
//!
//! ```text
//! cargo run --release -p pore-network --example drain -- [--size L] [--disorder λ] [--ca CA]
//!     [--seed S] [--explicit] [--cholesky|--cg] [--invasions N] [--svg HALO.svg] [--vtp NET.vtp]
//!     [--csv EVENTS.csv] [--checkpoint FILE [--checkpoint-every STEPS]] [--resume FILE]
//! ```
//!
//! Defaults: L = 61, λ = 0.3, Ca = 1e-3, seed 1, implicit pressure update; the report's a = 0.1 µm,
//! γ = 0.07 N/m, μ = 1 mPa·s, p0 = 0. EVENTS.csv: `step,pore,throat,time,gas_pressure`. On a
//! terminal a progress line shows the pores invaded, the simulated time and the gas pressure.
//! With `--checkpoint`, the run's state is saved to FILE every STEPS steps (default 200;
//! temporary file and rename); `--resume FILE` continues a killed run from it, with the same
//! arguments otherwise, and ends with the same bits as a run never stopped.

use pore_network::{
    DrainageCheckpoint, DrainageControls, DrainageEvent, DrainageHooks, DrainageParameters,
    Injection, LinearSolver, PressureScheme, SquareLattice, drain_with, pressure_svg,
    write_atomically, write_network_vtp,
};
use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::process::ExitCode;
use std::time::{Duration, Instant};

fn run(args: &[String]) -> Result<String, String> {
    let (mut size, mut disorder, mut ca, mut seed, mut explicit, mut cholesky, mut cg) =
        (61usize, 0.3, 1e-3, 1u64, false, false, false);
    let (mut svg, mut vtp, mut csv, mut max_invasions) = (None, None, None, usize::MAX);
    let (mut checkpoint, mut every, mut resume) = (None::<String>, 200usize, None::<String>);
    let mut every_given = false;
    let mut i = 0;
    while i < args.len() {
        let value = || args.get(i + 1).cloned().ok_or_else(|| format!("{} needs a value", args[i]));
        let bad = |e: &dyn std::fmt::Display| format!("{}: {e}", args[i]);
        match args[i].as_str() {
            "--explicit" => {
                explicit = true;
                i += 1;
                continue;
            }
            "--cg" => {
                cg = true;
                i += 1;
                continue;
            }
            "--cholesky" => {
                cholesky = true;
                i += 1;
                continue;
            }
            "--size" => size = value()?.parse().map_err(|e| bad(&e))?,
            "--disorder" => disorder = value()?.parse().map_err(|e| bad(&e))?,
            "--ca" => ca = value()?.parse().map_err(|e| bad(&e))?,
            "--seed" => seed = value()?.parse().map_err(|e| bad(&e))?,
            "--invasions" => max_invasions = value()?.parse().map_err(|e| bad(&e))?,
            "--svg" => svg = Some(value()?),
            "--vtp" => vtp = Some(value()?),
            "--csv" => csv = Some(value()?),
            "--checkpoint" => checkpoint = Some(value()?),
            "--checkpoint-every" => {
                every = value()?.parse().map_err(|e| bad(&e))?;
                every_given = true;
            }
            "--resume" => resume = Some(value()?),
            other => return Err(format!("unknown argument {other}")),
        }
        i += 2;
    }
    let net = SquareLattice::report(size, disorder, Injection::Centre)
        .build(seed)
        .map_err(|e| e.to_string())?;
    let params = DrainageParameters::from_capillary_number(ca, size, 0.1e-6, 0.07, 1e-3, 0.0)
        .map_err(|e| e.to_string())?;
    let scheme = if explicit {
        PressureScheme::Explicit { step_fraction: 0.9 }
    } else {
        PressureScheme::Implicit { max_step: 1.0 }
    };
    let start = Instant::now();
    let linear_solver = match (cholesky, cg) {
        (true, _) => LinearSolver::Cholesky,
        (_, true) => LinearSolver::ConjugateGradient,
        _ => LinearSolver::Automatic,
    };
    let terminal = std::io::stderr().is_terminal();
    let mut shown = start;
    let mut progress = |e: &DrainageEvent| {
        if terminal && shown.elapsed() >= Duration::from_millis(200) {
            shown = Instant::now();
            eprint!(
                "\r{} pores invaded, t = {:.3e} s, p_g = {:.4e} Pa, {:.0} s",
                e.step,
                e.time,
                e.gas_pressure,
                start.elapsed().as_secs_f64()
            );
            let _ = std::io::stderr().flush();
        }
    };
    if checkpoint.is_none() && every_given {
        return Err("--checkpoint-every needs --checkpoint FILE".into());
    }
    let mut save = |c: &DrainageCheckpoint| c.save(checkpoint.as_deref().unwrap_or_default());
    let resumed = resume.as_ref().map(DrainageCheckpoint::load).transpose();
    let hooks = DrainageHooks {
        progress: Some(&mut progress),
        checkpoint: checkpoint.is_some().then_some((every, &mut save as _)),
        resume: resumed.map_err(|e| e.to_string())?,
    };
    let d = drain_with(
        &net,
        params,
        DrainageControls { scheme, linear_solver, max_invasions, ..DrainageControls::EXPLICIT },
        hooks,
    )
    .map_err(|e| match &resume {
        Some(path) => format!("resuming from {path}: {e}"),
        None => e.to_string(),
    })?;
    if terminal {
        eprintln!();
    }
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = svg {
        let image = pressure_svg(&net, &d.pressure, &d.gas, d.gas_pressure, 0.0, 800)
            .map_err(|e| e.to_string())?;
        write_atomically(path, image.as_bytes()).map_err(|e| e.to_string())?;
    }
    if let Some(path) = vtp {
        write_network_vtp(&net, None, Some(&d.pressure), path).map_err(|e| e.to_string())?;
    }
    if let Some(path) = csv {
        let mut out = String::from("step,pore,throat,time,gas_pressure\n");
        for e in &d.events {
            let _ = writeln!(
                out,
                "{},{},{},{:?},{:?}",
                e.step, e.pore, e.throat, e.time, e.gas_pressure
            );
        }
        write_atomically(path, out.as_bytes()).map_err(|e| e.to_string())?;
    }
    Ok(format!(
        "{} pores invaded, breakthrough {}, {} steps ({} linear solves, {} CG iterations, {} \
         factorisations) in \
         {seconds:.2} s, t = {:e} s, p_g = {:e} Pa, mass imbalance {:.1e}, slivers {:.1e} of the gas",
        d.events.len(),
        d.breakthrough,
        d.steps,
        d.linear_solves,
        d.solver_iterations,
        d.factorisations,
        d.time,
        d.gas_pressure,
        d.volumes.relative_imbalance(),
        d.volumes.arrival_slivers / d.volumes.gas_volume()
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
            eprintln!("drain: {e}");
            ExitCode::FAILURE
        }
    }
}
