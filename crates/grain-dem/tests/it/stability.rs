//! The network stability limit in a run: refusal when the network stiffens mid-run, and the
//! same estimate on 1 and 2 threads.

use grain_dem::{Assembly, BoxWalls, ContactModel, Controls, Error, Grains, StabilityLimit};

const R: f64 = 0.01;

#[test]
fn a_run_is_refused_when_a_new_contact_lowers_the_limit() -> Result<(), Error> {
    // A touching pair (limit 0.9 · 2√(m/(6k_s))) and a third disk flying at it.
    let pos = [[0.0, 0.0], [1.999 * R, 0.0], [4.2 * R, 0.0]];
    let grains = Grains::new(2650.0, &pos, &[R, R, R])?;
    let walls = BoxWalls::closed(-1.0, 1.0, -1.0, 1.0)?;
    let model = ContactModel::new(1e7, 1e7, 0.5)?;
    let mut a = Assembly::new(grains, walls, model, 0.0, Controls::new(1.0)?)?;
    let pair = a.stability_limit();
    assert_eq!(pair.network_contacts, 1);
    assert!(pair.critical > pair.bound);
    a.set_time_step(0.97 * pair.critical)?;
    let third = (0..3).find(|&k| a.grains().id(k) == 2).unwrap_or(2);
    a.grains_mut().set_motion(third, [-1.0, 0.0], 0.0)?;
    match a.run(20_000) {
        Err(Error::TimeStepAboveLimit { step, critical, .. }) => {
            assert!(step > 0, "refused at the start");
            assert!(critical < 0.97 * pair.critical);
        }
        other => panic!("expected a refusal mid-run, got {other:?}"),
    }
    Ok(())
}

/// A dense hexagonal bed of `n` slightly overlapping disks of two sizes resting in a box.
pub(crate) fn hex_bed(n: usize) -> Result<Assembly, Error> {
    let columns = 80;
    let (mut pos, mut rad) = (vec![], vec![]);
    for k in 0..n {
        let (row, col) = (k / columns, k % columns);
        let x = R + 1.995 * R * col as f64 + 0.9975 * R * (row % 2) as f64;
        pos.push([x, R + 1.7276 * R * row as f64]);
        rad.push(if (k * 7) % 5 == 0 { 0.995 * R } else { R });
    }
    let grains = Grains::new(2650.0, &pos, &rad)?;
    let walls = BoxWalls::open_top(0.0, 1.995 * R * columns as f64 + R, 0.0)?;
    let model = ContactModel::new(1e7, 1e7, 0.5)?.with_damping(2000.0, 1000.0)?;
    Assembly::new(grains, walls, model, 9.81, Controls::new(1e-6)?)
}

#[test]
fn the_network_estimate_has_the_same_bits_on_one_and_two_threads()
-> Result<(), Box<dyn std::error::Error>> {
    let a = hex_bed(5000)?;
    let limit = |threads: usize| -> Result<StabilityLimit, Box<dyn std::error::Error>> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        Ok(pool.install(|| a.stability_limit()))
    };
    let (one, two) = (limit(1)?, limit(2)?);
    assert!(one.network_contacts > 10_000, "{one:?}");
    assert_eq!(one.critical.to_bits(), two.critical.to_bits());
    assert_eq!(
        one.network_stiffness_eigenvalue.to_bits(),
        two.network_stiffness_eigenvalue.to_bits()
    );
    assert_eq!(one.network_damping_eigenvalue.to_bits(), two.network_damping_eigenvalue.to_bits());
    assert!(one.critical > one.bound);
    Ok(())
}
