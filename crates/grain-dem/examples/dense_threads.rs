//! Times a fixed number of steps of one packing on 1 and 2 rayon threads, alternating, inside
//! the pools as `cargo xtask bench-dem` does, and prints the medians and the 2-thread speed-up.
//!
//! Usage: `cargo run --release -p grain-dem --example dense_threads -- dense.csv [steps] [repeat]
//! [threads]` (`dense.csv` as for `peer_settle`: a `# W=` header, then `id,x,y,r` rows;
//! `threads` is `1,2` unless given, e.g. `1` for an instruction count under callgrind).

use grain_dem::SettlingProblem;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).ok_or("usage: dense_threads dense.csv [steps] [repeat]")?;
    let steps: u64 = args.get(2).map_or(Ok(1000), |s| s.parse())?;
    let repeat: usize = args.get(3).map_or(Ok(5), |s| s.parse())?;
    let threads: Vec<usize> = match args.get(4) {
        Some(list) => list.split(',').map(str::parse).collect::<Result<_, _>>()?,
        None => vec![1, 2],
    };
    let packing = SettlingProblem::read_packing(&std::fs::read_to_string(path)?)?;
    let (pos, rad, width) = (packing.positions, packing.radii, packing.width);
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("N = {}, {steps} steps, load {}", pos.len(), load().trim());
    let mut rates: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut hashes = [0u64; 2];
    for _ in 0..repeat {
        for (slot, &workers) in threads.iter().enumerate().take(2) {
            let mut a = SettlingProblem::assembly_of(&pos, &rad, width, 0.15)?;
            let pool = rayon::ThreadPoolBuilder::new().num_threads(workers).build()?;
            let start = Instant::now();
            pool.install(|| a.run(steps))?;
            let secs = start.elapsed().as_secs_f64();
            rates[slot].push(pos.len() as f64 * steps as f64 / secs);
            hashes[slot] = a.state_hash();
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    if rates[1].is_empty() {
        println!("{} thread(s): {:.3e} particle-steps/s", threads[0], median(&mut rates[0]));
        return Ok(());
    }
    let (one, two) = (median(&mut rates[0].clone()), median(&mut rates[1].clone()));
    println!("{} thread(s): {one:.3e} particle-steps/s {:.3?}", threads[0], rates[0]);
    println!("{} thread(s): {two:.3e} particle-steps/s {:.3?}", threads[1], rates[1]);
    println!(
        "speed-up {:.3}, same bits: {} (state hash {:016x}), load {}",
        two / one,
        hashes[0] == hashes[1],
        hashes[0],
        load().trim()
    );
    Ok(())
}
