//! Times a full invasion with trapping on face-injected lattices and fits the exponent of time
//! against the pore count N = L² (medians; the issue's goal is an exponent ≤ 1.15):
//!
//! ```text
//! cargo run --release -p pore-network --example ip_scaling -- [REPEATS] [L ...]
//! ```
//!
//! Defaults: 7 repeats, L = 100 200 400 800 1600. One repeat at one size is the input for
//! `valgrind --tool=callgrind`.

use pore_network::{Injection, InvasionOptions, SquareLattice, StopAt, invade};
use seep_core::verification::{loglog_slope, median_seconds};
use std::process::ExitCode;

fn run(args: &[String]) -> Result<String, String> {
    let repeats: usize = match args.first() {
        Some(a) => a.parse().map_err(|e| format!("REPEATS: {e}"))?,
        None => 7,
    };
    let mut sizes: Vec<usize> = Vec::new();
    for a in args.iter().skip(1) {
        sizes.push(a.parse().map_err(|e| format!("L: {e}"))?);
    }
    if sizes.is_empty() {
        sizes = vec![100, 200, 400, 800, 1600];
    }
    let options = InvasionOptions { trapping: true, stop: StopAt::All };
    let mut out = String::from("L,pores,invaded,median_ms\n");
    let mut points = Vec::new();
    for &size in &sizes {
        let net = SquareLattice::report(size, 0.5, Injection::Face)
            .build(1)
            .map_err(|e| e.to_string())?;
        let mut invaded = 0;
        let seconds = median_seconds(repeats, || {
            invaded = invade(&net, options).map(|i| i.steps.len()).unwrap_or(0);
        });
        out.push_str(&format!("{size},{},{invaded},{:.3}\n", net.pore_count(), 1e3 * seconds));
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
            eprintln!("ip_scaling: {e}");
            ExitCode::FAILURE
        }
    }
}
