//! Same bits on any number of threads: a dense bed above the parallel threshold run on 1, 2 and
//! 3 rayon threads and from outside any pool, below the arrangement-independent bound (two
//! passes per step, kicks in the force pass) and above it (three passes, network estimates).

use crate::stability::hex_bed;
use grain_dem::Assembly;

/// Every position, velocity, angle and spin bit, and the ledger's bits.
fn bits(a: &Assembly) -> (u64, [u64; 5]) {
    let l = a.ledger();
    let ledger = [l.kinetic, l.elastic, l.damping_loss, l.friction_loss, l.wall_work];
    (a.state_hash(), ledger.map(f64::to_bits))
}

#[test]
fn a_dense_run_has_the_same_bits_on_one_two_and_three_threads_and_outside_a_pool()
-> Result<(), Box<dyn std::error::Error>> {
    let bed = hex_bed(5000)?;
    let limit = bed.stability_limit();
    assert!(limit.critical > 1.05 * limit.bound, "{limit:?}");
    for dt in [0.9 * limit.bound, 0.5 * (limit.bound + limit.critical)] {
        let mut start = bed.clone();
        start.set_time_step(dt)?;
        let run = |a: &mut Assembly| a.run(250).map(|_| bits(a));
        let reference = run(&mut start.clone())?;
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
            let mut a = start.clone();
            let found = pool.install(|| run(&mut a))?;
            assert_eq!(found, reference, "{threads} threads, δt = {dt:e} s");
        }
    }
    Ok(())
}
