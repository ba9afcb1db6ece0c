//! Runs the peer benchmark (`/work/shared/peers/dem`): settles an `init_N<N>.csv` packing with
//! the LAMMPS deck's parameters and prints particle-steps per second.
//!
//! Usage: `cargo run --release -p grain-dem --example peer_settle -- init_N1000.csv [dtfac] [steps]`
//! (with `steps`, runs exactly that many steps instead of settling to the static criterion).

use grain_dem::{SettlingProblem, StaticCriterion, settle};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).ok_or("usage: peer_settle init_N<N>.csv [dtfac] [steps]")?;
    let dtfac: f64 = args.get(2).map_or(Ok(0.15), |s| s.parse())?;
    let fixed_steps: Option<u64> = args.get(3).map(|s| s.parse()).transpose()?;
    let packing = SettlingProblem::read_packing(&std::fs::read_to_string(path)?)?;
    let (pos, rad, width) = (packing.positions, packing.radii, packing.width);
    let mut a = SettlingProblem::assembly_of(&pos, &rad, width, dtfac)?;
    let tau = SettlingProblem::tau();
    let limit = a.stability_limit();
    println!(
        "N = {}, dt = {dtfac} τ = {:.4e} s, δt_crit = {:.4e} s = {:.3} τ (pair: normal {:.3} τ, tangential {:.3} τ), threads = {}",
        pos.len(),
        dtfac * tau,
        limit.critical,
        limit.critical / tau,
        limit.normal_pair / tau,
        limit.tangential_pair / tau,
        rayon::current_num_threads()
    );
    let start = Instant::now();
    let steps = match fixed_steps {
        Some(s) => a.run(s)?.steps,
        None => {
            let st = settle(&mut a, StaticCriterion::PEER)?;
            println!(
                "static after {} steps: porosity {:.4}, coordination {:.3}, unbalanced-force ratio {:.2e}",
                st.steps, st.porosity, st.coordination_number, st.unbalanced_force_ratio
            );
            st.steps
        }
    };
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{steps} steps in {secs:.3} s = {:.3e} particle-steps/s ({} neighbour builds)",
        pos.len() as f64 * steps as f64 / secs,
        a.neighbour_builds()
    );
    Ok(())
}
