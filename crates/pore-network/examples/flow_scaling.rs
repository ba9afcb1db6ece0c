//! Times the single-phase flow solve ([`single_phase_flow`], μ = 1 mPa·s, 1 bar across the
//! lattice) on face-injected lattices (medians) and fits the exponent of time against N = L²;
//! also the repeated solve on a kept [`SinglePhaseFlowSolver`] (assembly, numeric
//! factorisation and solve; ordering, symbolic factorisation and buffers made once):
//!
//! ```text
//! cargo run --release -p pore-network --example flow_scaling -- [REPEATS] [L ...]
//! ```
//!
//! Defaults: 5 repeats, L = 100 200 400 800. One repeat at one size is the input for
//! `valgrind --tool=callgrind`.

use pore_network::{Injection, SinglePhaseFlowSolver, SquareLattice, single_phase_flow};
use seep_core::verification::{loglog_slope, median_seconds};
use std::process::ExitCode;

fn run(args: &[String]) -> Result<String, String> {
    let repeats: usize = match args.first() {
        Some(a) => a.parse().map_err(|e| format!("REPEATS: {e}"))?,
        None => 5,
    };
    let mut sizes: Vec<usize> = Vec::new();
    for a in args.iter().skip(1) {
        sizes.push(a.parse().map_err(|e| format!("L: {e}"))?);
    }
    if sizes.is_empty() {
        sizes = vec![100, 200, 400, 800];
    }
    let mut out = String::from("L,pores,flow_rate,median_ms,reused_solver_median_ms\n");
    let mut points = Vec::new();
    for &size in &sizes {
        let net = SquareLattice::report(size, 0.5, Injection::Face)
            .build(1)
            .map_err(|e| e.to_string())?;
        let mut rate = 0.0;
        let seconds = median_seconds(repeats, || {
            rate = single_phase_flow(&net, 1e-3, 1e5, 0.0).map(|f| f.flow_rate).unwrap_or(0.0);
        });
        let mut solver = SinglePhaseFlowSolver::new(&net).map_err(|e| e.to_string())?;
        let reused = median_seconds(repeats, || {
            rate = solver.solve(1e-3, 1e5, 0.0).map(|f| f.flow_rate).unwrap_or(0.0);
        });
        out.push_str(&format!(
            "{size},{},{rate:e},{:.3},{:.3}\n",
            net.pore_count(),
            1e3 * seconds,
            1e3 * reused
        ));
        points.push([net.pore_count() as f64, seconds]);
    }
    if let Some(exponent) = loglog_slope(&points) {
        out.push_str(&format!("fitted exponent of time vs N: {exponent:.3}\n"));
    }
    Ok(out)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(s) => {
            print!("{s}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("flow_scaling: {e}");
            ExitCode::FAILURE
        }
    }
}
