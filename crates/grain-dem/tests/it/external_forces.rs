//! External forces (the pore-fluid pressure forces) and radius changes (Eq 10) keep the energy
//! ledger closed: their work is `external_work`.

use grain_dem::{Assembly, BoxWalls, ContactModel, Controls, Error, Grains};

const R: f64 = 0.01;

fn pair(gap: f64) -> Result<Assembly, Error> {
    let grains = Grains::new(2650.0, &[[-R - gap, 0.0], [R + gap, 0.0]], &[R, R])?;
    let walls = BoxWalls::closed(-1.0, 1.0, -1.0, 1.0)?;
    Assembly::new(grains, walls, ContactModel::new(1e7, 1e7, 0.5)?, 0.0, Controls::new(1e-6)?)
}

#[test]
fn a_constant_force_does_work_f_dot_displacement() -> Result<(), Error> {
    let mut a = pair(0.1)?;
    a.run(1)?;
    let x0: Vec<[f64; 2]> = (0..2).map(|k| a.grains().position(k)).collect();
    let f = [[3.0, -1.0], [-2.0, 0.5]];
    a.set_external_forces(&f)?;
    a.run(2000)?;
    let work: f64 = (0..2)
        .map(|k| {
            let x = a.grains().position(k);
            f[k][0] * (x[0] - x0[k][0]) + f[k][1] * (x[1] - x0[k][1])
        })
        .sum();
    let l = a.ledger();
    assert!(work > 0.0);
    assert!((l.external_work - work).abs() < 1e-9 * work, "{} vs {work}", l.external_work);
    assert!(l.imbalance().abs() < 1e-9 * l.throughput(), "{}", l.imbalance());
    assert!((a.grains().external_force(1)[0] + 2.0).abs() < 1e-15);
    Ok(())
}

#[test]
fn pushing_two_disks_together_stores_the_work_in_the_spring() -> Result<(), Error> {
    let mut a = pair(0.0)?;
    a.set_model(ContactModel::new(1e7, 1e7, 0.5)?.with_damping(5000.0, 0.0)?);
    let (left, right) = if a.grains().id(0) == 0 { (0, 1) } else { (1, 0) };
    let mut f = [[0.0; 2]; 2];
    f[left] = [100.0, 0.0];
    f[right] = [-100.0, 0.0];
    a.set_external_forces(&f)?;
    a.run(20_000)?;
    // At rest the spring carries the push: overlap = F/k_n.
    let c = a.contacts();
    assert!((c[0].normal_force / 100.0 - 1.0).abs() < 1e-6, "{}", c[0].normal_force);
    let l = a.ledger();
    let elastic = 0.5 * 100.0 * 100.0 / 1e7;
    assert!((l.elastic / elastic - 1.0).abs() < 1e-5);
    assert!(l.imbalance().abs() < 1e-7 * l.throughput(), "{}", l.imbalance());
    // Shrinking the grains (Eq 10) unloads the spring; the ledger books it as external work.
    let before = l.elastic;
    let shrunk: Vec<f64> = (0..2).map(|k| a.grains().radius(k) * (1.0 - 2e-4)).collect();
    a.set_radii(&shrunk)?;
    let l = a.ledger();
    assert!(l.elastic < 0.5 * before, "{} vs {before}", l.elastic);
    assert!(l.imbalance().abs() < 1e-7 * l.throughput(), "{}", l.imbalance());
    a.run(20_000)?;
    // Pushed back into contact by the same force.
    assert!((a.contacts()[0].normal_force / 100.0 - 1.0).abs() < 1e-6);
    assert!(a.ledger().imbalance().abs() < 1e-6 * a.ledger().throughput());
    Ok(())
}

#[test]
fn bad_external_forces_and_radii_are_errors() -> Result<(), Error> {
    let mut a = pair(0.0)?;
    assert!(a.set_external_forces(&[[0.0; 2]]).is_err());
    let e = a.set_external_forces(&[[0.0, f64::NAN], [0.0; 2]]).unwrap_err();
    assert!(e.to_string().contains("external_forces[0]"), "{e}");
    assert!(a.set_radii(&[R]).is_err());
    let e = a.set_radii(&[R, 0.0]).unwrap_err();
    assert!(e.to_string().contains("radii[1]"), "{e}");
    assert!(a.set_radii(&[R, f64::INFINITY]).is_err());
    Ok(())
}

/// Relative ledger imbalance of a damped pair pushed together by a force that changes after
/// every step, at time step `dt` over the same physical time.
fn imbalance_with_changing_push(dt: f64) -> Result<f64, Error> {
    let grains = Grains::new(2650.0, &[[-R, 0.0], [R, 0.0]], &[R, R])?;
    let walls = BoxWalls::closed(-1.0, 1.0, -1.0, 1.0)?;
    let model = ContactModel::new(1e7, 1e7, 0.5)?.with_damping(2000.0, 0.0)?;
    let mut a = Assembly::new(grains, walls, model, 0.0, Controls::new(dt)?)?;
    let (left, right) = if a.grains().id(0) == 0 { (0, 1) } else { (1, 0) };
    let steps = (5e-3 / dt).round() as u64;
    a.run_coupled(
        steps,
        |a| {
            let push = 50.0 * (1.5 + (a.time() / 3e-4).sin());
            let mut f = [[0.0; 2]; 2];
            f[left] = [push, 0.0];
            f[right] = [-push, 0.0];
            a.set_external_forces(&f)
        },
        |_| false,
    )?;
    let l = a.ledger();
    // The push never lets go: the spring stays loaded, with no slip or contact changes.
    assert!(l.external_work > 0.0 && l.elastic > 0.0, "{l:?}");
    assert_eq!(a.step_count(), steps);
    Ok(l.imbalance().abs() / l.throughput())
}

#[test]
fn a_force_changed_after_every_step_keeps_the_ledger_exact_to_second_order() -> Result<(), Error> {
    // The kicks book the external work exactly; what is left is velocity Verlet's O(δt²) error.
    let (coarse, fine) = (imbalance_with_changing_push(1e-6)?, imbalance_with_changing_push(5e-7)?);
    assert!(coarse < 1e-5, "{coarse}");
    assert!(coarse / fine > 3.5, "{coarse} / {fine}: not second order");
    Ok(())
}
