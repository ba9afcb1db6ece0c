//! The Ca*–λ phase diagram (Fig 90), or with `--fracturing` the Ca*–N_f diagram of a deformable
//! lattice (Fig 91), as CSV, runnable in shards for cluster job arrays:
//!
//! ```text
//! cargo run --release -p pore-network --example phase_diagram -- [--size L] [--seeds N]
//!     [--ca-stars A,B,..] [--disorders X,Y,..] [--fracturing N1,N2,..] [--shard i/n]
//!     [--resume] --out SHARD.csv
//! ```
//!
//! With `--fracturing`, the grid is Ca* × N_f at the first disorder (E* = 1 GPa, ε0 from
//! Eq 46; the CSV's regime is then CF, VF or FR). Otherwise:
//! Grid: Ca* = 0.01 … 100 (half decades) × λ = 0.1, 0.2, 0.3, 0.45, 0.6, 0.8 unless given,
//! `--seeds` seeds per point (default 1), L = 200 by default. Shard i of n runs points k with
//! k mod n = i; the CSV rows carry the point index so shards can be concatenated. Each point's
//! row is also written, as soon as it is done, to `SHARD.csv.points/point-k.csv`; after a
//! killed or timed-out job, `--resume` runs only the points without a file; `SHARD.csv` is then
//! what the uninterrupted run would have written, apart from the wall-time column of the
//! points run again. On a terminal a progress line counts the points.

use pore_network::{fracture_grid, phase_grid, run_phase_diagram_in, write_atomically};
use std::io::{IsTerminal, Write as _};
use std::process::ExitCode;

fn run(args: &[String]) -> Result<String, String> {
    let (mut size, mut seeds, mut shard, mut shards, mut out) =
        (200usize, 1usize, 0usize, 1usize, None);
    let mut resume = false;
    let mut ca_stars: Vec<f64> = (0..=8).map(|k| 10f64.powf(-2.0 + 0.5 * k as f64)).collect();
    let mut disorders = vec![0.1, 0.2, 0.3, 0.45, 0.6, 0.8];
    let mut fracturing: Option<Vec<f64>> = None;
    let list = |value: &str, name: &str| -> Result<Vec<f64>, String> {
        value.split(',').map(|v| v.trim().parse().map_err(|e| format!("{name}: {e}"))).collect()
    };
    let mut i = 0;
    while i < args.len() {
        if args[i] == "--resume" {
            resume = true;
            i += 1;
            continue;
        }
        let value = args.get(i + 1).ok_or_else(|| format!("{} needs a value", args[i]))?;
        match args[i].as_str() {
            "--size" => size = value.parse().map_err(|e| format!("--size: {e}"))?,
            "--seeds" => seeds = value.parse().map_err(|e| format!("--seeds: {e}"))?,
            "--shard" => {
                let (a, b) = value.split_once('/').ok_or("--shard i/n")?;
                shard = a.parse().map_err(|e| format!("--shard: {e}"))?;
                shards = b.parse().map_err(|e| format!("--shard: {e}"))?;
            }
            "--out" => out = Some(value.clone()),
            "--ca-stars" => ca_stars = list(value, "--ca-stars")?,
            "--disorders" => disorders = list(value, "--disorders")?,
            "--fracturing" => fracturing = Some(list(value, "--fracturing")?),
            other => return Err(format!("unknown argument {other}")),
        }
        i += 2;
    }
    let out = out.ok_or("--out SHARD.csv is required")?;
    let points = match &fracturing {
        Some(numbers) => fracture_grid(&ca_stars, numbers, disorders[0], seeds, 1000),
        None => phase_grid(&ca_stars, &disorders, seeds, 1000),
    };
    let points_dir = format!("{out}.points");
    let terminal = std::io::stderr().is_terminal();
    // Called from worker threads at once: show the most points seen done so far.
    let most = std::sync::Mutex::new(0);
    let progress = |done: usize, total: usize| {
        if terminal && let Ok(mut most) = most.lock() {
            *most = (*most).max(done);
            eprint!("\rshard {shard}/{shards}: {}/{total} points", *most);
            let _ = std::io::stderr().flush();
        }
    };
    let csv = run_phase_diagram_in(
        points_dir.as_ref(),
        size,
        &points,
        (shard, shards),
        resume,
        &progress,
    )
    .map_err(|e| e.to_string())?;
    if terminal {
        eprintln!();
    }
    write_atomically(&out, csv.as_bytes()).map_err(|e| e.to_string())?;
    Ok(format!(
        "shard {shard}/{shards}: {} of {} points written to {out} (rows also in {points_dir})",
        csv.lines().count() - 1,
        points.len()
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
            eprintln!("phase_diagram: {e}");
            ExitCode::FAILURE
        }
    }
}
