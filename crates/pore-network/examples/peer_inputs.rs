//! Writes the inputs of the OpenPNM comparison (`benches/openpnm_compare.py`) and seep's side of
//! it: a face-injected lattice as a network file, seep's wall times for a full invasion with
//! trapping and a single-phase flow solve (one-shot, and repeated on a kept
//! `SinglePhaseFlowSolver`), and seep's pore pressures.
//!
//! ```text
//! cargo run --release -p pore-network --example peer_inputs -- L DIR
//! python3 crates/pore-network/benches/openpnm_compare.py DIR/network.json DIR/seep.json
//! ```

use pore_network::{
    Injection, InvasionOptions, NOT_INVADED, SinglePhaseFlowSolver, SquareLattice, StopAt, invade,
    single_phase_flow, write_atomically, write_network,
};
use seep_core::verification::median_seconds;
use std::process::ExitCode;

fn run(args: &[String]) -> Result<String, String> {
    let size: usize =
        args.first().ok_or("usage: peer_inputs L DIR")?.parse().map_err(|e| format!("L: {e}"))?;
    let dir = std::path::PathBuf::from(args.get(1).ok_or("usage: peer_inputs L DIR")?);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let net =
        SquareLattice::report(size, 0.5, Injection::Face).build(1).map_err(|e| e.to_string())?;
    write_network(&net, dir.join("network.json")).map_err(|e| e.to_string())?;
    let options = InvasionOptions { trapping: true, stop: StopAt::All };
    let mut invaded = 0;
    let ip_seconds =
        median_seconds(5, || invaded = invade(&net, options).map(|i| i.steps.len()).unwrap_or(0));
    let mut pressure = Vec::new();
    let flow_seconds = median_seconds(5, || {
        pressure = single_phase_flow(&net, 1e-3, 1e5, 0.0).map(|f| f.pressure).unwrap_or_default();
    });
    let mut solver = SinglePhaseFlowSolver::new(&net).map_err(|e| e.to_string())?;
    let reused_seconds = median_seconds(5, || {
        let _ = solver.solve(1e-3, 1e5, 0.0);
    });
    // The invasion orders, for the script to compare with OpenPNM's: per pore the step it was
    // invaded at, -1 for water, without trapping and with it.
    let steps = |trapping: bool| -> Result<String, String> {
        let inv = invade(&net, InvasionOptions { trapping, stop: StopAt::All })
            .map_err(|e| e.to_string())?;
        let step = |&s: &u32| if s == NOT_INVADED { "-1".to_string() } else { s.to_string() };
        Ok(inv.pore_step.iter().map(step).collect::<Vec<_>>().join(","))
    };
    let json = format!(
        "{{\"size\": {size}, \"ip_seconds\": {ip_seconds:?}, \"ip_invaded\": {invaded}, \"flow_seconds\": {flow_seconds:?}, \"flow_reused_seconds\": {reused_seconds:?}, \"pressure\": [{}], \"pore_step_without_trapping\": [{}], \"pore_step_with_trapping\": [{}]}}",
        pressure.iter().map(|p| format!("{p:?}")).collect::<Vec<_>>().join(","),
        steps(false)?,
        steps(true)?
    );
    write_atomically(dir.join("seep.json"), json.as_bytes()).map_err(|e| e.to_string())?;
    Ok(format!(
        "L = {size}: IP with trapping {ip_seconds:.4} s ({invaded} pores), single-phase flow {flow_seconds:.4} s (kept solver {reused_seconds:.4} s)"
    ))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(s) => {
            println!("{s}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("peer_inputs: {e}");
            ExitCode::FAILURE
        }
    }
}
