//! Viscous drainage: bad parameters are errors, the explicit limit is enforced and its breach
//! diverges (V13), water volume balances, runs repeat bit for bit on 1 and 2 threads and resume
//! from their checkpoints to the same bits.

use pore_network::{
    CheckpointSolver, DrainageCheckpoint, DrainageControls, DrainageEvent, DrainageHooks,
    DrainageParameters, Error, Injection, LimitPolicy, LinearSolver, PressureScheme, SquareLattice,
    drain, drain_with,
};
use proptest::prelude::*;
use seep_core::StabilityError;

fn params(ca: f64, size: usize) -> DrainageParameters {
    DrainageParameters::from_capillary_number(ca, size, 0.1e-6, 0.07, 1e-3, 0.0).unwrap()
}

fn explicit(step_fraction: f64, limit_policy: LimitPolicy) -> DrainageControls {
    DrainageControls {
        scheme: PressureScheme::Explicit { step_fraction },
        limit_policy,
        ..DrainageControls::EXPLICIT
    }
}

proptest! {
    #[test]
    fn bad_parameters_are_errors_naming_them(bad in prop_oneof![Just(f64::NAN), Just(0.0), Just(-1.0), Just(f64::INFINITY)], which in 0usize..3) {
        let mut v = [1e-3, 1e-15, 1e-6];
        v[which] = bad;
        let e = DrainageParameters::new(v[0], v[1], 0.0, v[2]).unwrap_err().to_string();
        prop_assert!(e.contains(["`viscosity`", "`injection_rate`", "`compressibility`"][which]), "{}", e);
    }
}

#[test]
fn explicit_limit_is_enforced_and_its_breach_diverges() {
    let net = SquareLattice::report(15, 0.3, Injection::Centre).build(2).unwrap();
    let p = params(1e-3, 15);
    let ok = drain(&net, p, explicit(0.9, LimitPolicy::Enforce)).unwrap();
    assert!(ok.breakthrough);
    assert!(ok.pressure.iter().all(|x| x.is_finite() && *x >= -1e-6));
    for factor in [2.0, 5.0] {
        assert!(matches!(
            drain(&net, p, explicit(factor, LimitPolicy::Enforce)),
            Err(Error::Stability(StabilityError::StepAboveLimit { step: 0, .. }))
        ));
        assert!(matches!(
            drain(&net, p, explicit(factor, LimitPolicy::Unchecked)),
            Err(Error::Stability(StabilityError::Diverged { .. }))
        ));
    }
}

#[test]
fn water_volume_balances_for_both_schemes() {
    let net = SquareLattice::report(15, 0.5, Injection::Centre).build(4).unwrap();
    for scheme in [
        PressureScheme::Explicit { step_fraction: 0.5 },
        PressureScheme::Implicit { max_step: 1e-9 },
    ] {
        let d = drain(
            &net,
            params(1e-2, 15),
            DrainageControls { scheme, ..DrainageControls::EXPLICIT },
        )
        .unwrap();
        assert!(d.volumes.relative_imbalance() < 1e-12, "{scheme:?}: {:?}", d.volumes);
        assert!(d.volumes.injected > 0.0 && d.breakthrough);
        // Gas side, from the meniscus positions alone.
        let gas = d.volumes.gas_volume();
        assert!((gas - d.swept_throat_volume).abs() < 1e-12 * gas, "{scheme:?}: {d:?}");
        // Regression (review): the implicit arrival slivers were also booked as water removed
        // with invaded pores, so both sides of the water balance carried them. `removed` must
        // be exactly the compressibility storage the invaded pores held.
        let c_t = params(1e-2, 15).compressibility;
        let held: f64 = d.events.iter().map(|e| c_t * net.volume(e.pore) * e.water_pressure).sum();
        let removed = d.volumes.removed_with_invaded_pores;
        assert!((held - removed).abs() <= 1e-12 * removed.abs().max(1e-300), "{held} vs {removed}");
        assert_eq!(d.events.iter().filter(|e| net.is_outlet(e.pore)).count(), 1);
        match scheme {
            PressureScheme::Implicit { .. } => {
                assert!(d.linear_solves >= d.steps);
                assert!(d.volumes.arrival_slivers <= 1e-9 * gas, "{:?}", d.volumes);
            }
            PressureScheme::Explicit { .. } => assert!(d.volumes.arrival_slivers.abs() < 1e-300),
        }
    }
}

#[test]
fn same_run_same_bits_on_one_and_two_threads() {
    // The default solver on a small lattice, and the Cholesky path (its factorisations and the
    // factor-preconditioned arrival solves) on one large enough for faer's supernodal code.
    for (size, linear_solver, invasions) in
        [(15, LinearSolver::Automatic, usize::MAX), (61, LinearSolver::Cholesky, 60)]
    {
        let net = SquareLattice::report(size, 0.5, Injection::Centre).build(6).unwrap();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                drain(
                    &net,
                    params(1e-2, size),
                    DrainageControls {
                        scheme: PressureScheme::Implicit { max_step: 1e-9 },
                        linear_solver,
                        max_invasions: invasions,
                        ..DrainageControls::EXPLICIT
                    },
                )
                .unwrap()
            })
        };
        let (a, b) = (run(1), run(2));
        assert_eq!(a.events.len(), b.events.len());
        assert!(a.pressure.iter().zip(&b.pressure).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(a.time.to_bits() == b.time.to_bits());
        if linear_solver == LinearSolver::Cholesky {
            assert!(a.linear_solves > a.factorisations, "the arrival solves reuse the factor");
        }
    }
}

#[test]
fn progress_sees_every_invasion_in_order_and_changes_nothing() {
    let net = SquareLattice::report(21, 0.5, Injection::Centre).build(3).unwrap();
    let controls = DrainageControls {
        scheme: PressureScheme::Implicit { max_step: 1e-9 },
        ..DrainageControls::EXPLICIT
    };
    let mut seen = Vec::new();
    let mut record = |e: &DrainageEvent| seen.push(*e);
    let hooks = DrainageHooks { progress: Some(&mut record), ..DrainageHooks::default() };
    let watched = drain_with(&net, params(1e-2, 21), controls, hooks).unwrap();
    let plain = drain(&net, params(1e-2, 21), controls).unwrap();
    assert!(watched.breakthrough && !seen.is_empty());
    assert_eq!(seen, watched.events);
    assert_eq!(watched, plain);
}

/// Bitwise equality of two runs (pressures and times by their bits, the rest by value).
fn assert_same_bits(a: &pore_network::Drainage, b: &pore_network::Drainage) {
    assert_eq!(a, b);
    assert!(a.pressure.iter().zip(&b.pressure).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.events.iter().zip(&b.events).all(|(x, y)| x.time.to_bits() == y.time.to_bits()));
    assert_eq!(a.time.to_bits(), b.time.to_bits());
    assert_eq!(a.volumes.injected.to_bits(), b.volumes.injected.to_bits());
}

#[test]
fn a_run_resumed_from_any_of_its_checkpoints_ends_with_the_same_bits() {
    let dir = std::env::temp_dir().join(format!("pore-network-drain-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("checkpoint.json");
    let net = SquareLattice::report(21, 0.5, Injection::Centre).build(4).unwrap();
    let implicit = |linear_solver| DrainageControls {
        scheme: PressureScheme::Implicit { max_step: 1e-9 },
        linear_solver,
        ..DrainageControls::EXPLICIT
    };
    for (controls, every) in [
        (explicit(0.9, LimitPolicy::Enforce), 400),
        (implicit(LinearSolver::ConjugateGradient), 40),
        (implicit(LinearSolver::Cholesky), 40),
    ] {
        let p = params(1e-2, 21);
        let mut saved = Vec::new();
        let mut keep = |c: &DrainageCheckpoint| {
            saved.push(c.clone());
            Ok(())
        };
        let hooks =
            DrainageHooks { checkpoint: Some((every, &mut keep)), ..DrainageHooks::default() };
        let straight = drain_with(&net, p, controls, hooks).unwrap();
        assert_same_bits(&straight, &drain(&net, p, controls).unwrap());
        assert!(straight.breakthrough && saved.len() >= 3, "{} checkpoints", saved.len());
        for c in [&saved[0], &saved[saved.len() / 2], &saved[saved.len() - 1]] {
            assert_eq!(c.steps % every, 0);
            c.save(&path).unwrap();
            let read = DrainageCheckpoint::load(&path).unwrap();
            assert_eq!(&read, c);
            let hooks = DrainageHooks { resume: Some(read), ..DrainageHooks::default() };
            assert_same_bits(&drain_with(&net, p, controls, hooks).unwrap(), &straight);
        }
        // Another network or other settings are refused.
        let other = SquareLattice::report(21, 0.5, Injection::Centre).build(5).unwrap();
        let hooks = DrainageHooks { resume: Some(saved[0].clone()), ..DrainageHooks::default() };
        let e = drain_with(&other, p, controls, hooks).unwrap_err().to_string();
        assert!(e.contains("another network"), "{e}");
        let hooks = DrainageHooks { resume: Some(saved[0].clone()), ..DrainageHooks::default() };
        let e = drain_with(&net, params(2e-2, 21), controls, hooks).unwrap_err().to_string();
        assert!(e.contains("other settings"), "{e}");
        let mut short = saved[0].clone();
        short.gas.pop();
        let hooks = DrainageHooks { resume: Some(short), ..DrainageHooks::default() };
        let e = drain_with(&net, p, controls, hooks).unwrap_err().to_string();
        assert!(e.contains("array lengths"), "{e}");
    }
    // A truncated file is an error naming it, not a panic.
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, &text[..text.len() / 2]).unwrap();
    let e = DrainageCheckpoint::load(&path).unwrap_err().to_string();
    assert!(e.contains("checkpoint.json"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_resumed_across_the_automatic_switch_to_cholesky_ends_with_the_same_bits() {
    // L = 61 has more pores than `AUTOMATIC_CHOLESKY_PORES`: the automatic solver starts with
    // CG and, at Ca = 1e-5, switches to Cholesky between two checkpoints.
    let net = SquareLattice::report(61, 0.5, Injection::Centre).build(4).unwrap();
    let (p, every) = (params(1e-5, 61), 20);
    let controls = DrainageControls {
        scheme: PressureScheme::Implicit { max_step: 1.0 },
        max_invasions: 300,
        ..DrainageControls::EXPLICIT
    };
    let mut saved = Vec::new();
    let mut keep = |c: &DrainageCheckpoint| {
        saved.push(c.clone());
        Ok(())
    };
    let hooks = DrainageHooks { checkpoint: Some((every, &mut keep)), ..DrainageHooks::default() };
    let straight = drain_with(&net, p, controls, hooks).unwrap();
    let switched = saved
        .iter()
        .position(|c| matches!(c.solver, CheckpointSolver::Cholesky { .. }))
        .expect("the automatic solver switches to Cholesky");
    assert!(switched > 0 && matches!(saved[0].solver, CheckpointSolver::ConjugateGradient { .. }));
    for c in [&saved[switched - 1], &saved[switched]] {
        let hooks = DrainageHooks { resume: Some(c.clone()), ..DrainageHooks::default() };
        assert_same_bits(&drain_with(&net, p, controls, hooks).unwrap(), &straight);
    }
}

#[test]
fn crafted_checkpoints_are_errors_not_panics_or_other_runs() {
    let net = SquareLattice::report(21, 0.5, Injection::Centre).build(4).unwrap();
    let p = params(1e-2, 21);
    let controls = DrainageControls {
        scheme: PressureScheme::Implicit { max_step: 1e-9 },
        linear_solver: LinearSolver::ConjugateGradient,
        ..DrainageControls::EXPLICIT
    };
    let mut saved = Vec::new();
    let mut keep = |c: &DrainageCheckpoint| {
        saved.push(c.clone());
        Ok(())
    };
    let hooks = DrainageHooks { checkpoint: Some((40, &mut keep)), ..DrainageHooks::default() };
    drain_with(&net, p, controls, hooks).unwrap();
    let good = saved[0].clone();
    let water = (0..net.throat_count())
        .find(|&t| {
            let (a, b) = net.throat_pores(t);
            !good.gas[a] && !good.gas[b]
        })
        .unwrap() as u32;
    type Craft = Box<dyn Fn(&mut DrainageCheckpoint)>;
    let crafted: Vec<(&str, Craft)> = vec![
        ("listed twice", Box::new(|c| c.front.push(c.front[0]))),
        ("does not join gas to water", Box::new(move |c| c.front.push(water))),
        ("meniscus length", Box::new(|c| c.meniscus_length[c.front[0] as usize] = f64::NAN)),
        ("pressure of pore", Box::new(|c| c.pressure[3] = f64::INFINITY)),
        ("`time`", Box::new(|c| c.time = f64::NAN)),
        ("`volumes.outflow`", Box::new(|c| c.volumes.outflow = f64::NEG_INFINITY)),
        ("`arrival_slope`", Box::new(|c| c.arrival_slope = 0.0)),
        ("counter exceeds", Box::new(|c| c.linear_solves = usize::MAX)),
        (
            "counter exceeds",
            Box::new(|c| {
                c.solver = CheckpointSolver::ConjugateGradient { iterations: usize::MAX, solves: 1 }
            }),
        ),
        (
            "does not fit",
            Box::new(|c| {
                c.solver = CheckpointSolver::Cholesky { factorisations: 1, reuse_iterations: 0 }
            }),
        ),
        ("does not fit", Box::new(|c| c.solver = CheckpointSolver::None)),
    ];
    for (expected, craft) in &crafted {
        let mut c = good.clone();
        craft(&mut c);
        let hooks = DrainageHooks { resume: Some(c), ..DrainageHooks::default() };
        let e = drain_with(&net, p, controls, hooks).unwrap_err().to_string();
        assert!(e.contains(expected), "expected `{expected}` in: {e}");
    }
    let mut never = |_: &DrainageCheckpoint| Ok(());
    let hooks = DrainageHooks { checkpoint: Some((0, &mut never)), ..DrainageHooks::default() };
    let e = drain_with(&net, p, controls, hooks).unwrap_err().to_string();
    assert!(e.contains("checkpoint interval"), "{e}");
}

/// Regression (round 2): a backward-Euler step sized by the old-pressure flow ended short of
/// the arrival and the rest of the throat (up to half the gas at Ca = 1e-4) was taken at once,
/// so invasion times at low Ca were off. The arrival is now located with the backward-Euler
/// flows. Reference: the explicit update at 0.01 × its stability limit. The implicit times must
/// converge to it as the step falls, and the arrival-limited run (no step cap) must be close.
#[test]
fn implicit_invasion_times_converge_to_the_explicit_reference_at_low_ca() {
    let net = SquareLattice::report(15, 0.3, Injection::Centre).build(7).unwrap();
    let p = params(1e-4, 15);
    let cap = |c: DrainageControls| DrainageControls { max_invasions: 6, ..c };
    let reference = drain(&net, p, cap(explicit(0.01, LimitPolicy::Enforce))).unwrap();
    let error = |d: &pore_network::Drainage| {
        d.events
            .iter()
            .zip(&reference.events)
            .map(|(a, b)| (a.time / b.time - 1.0).abs())
            .fold(0.0f64, f64::max)
    };
    let mut errors = Vec::new();
    for max_step in [1.0, 1e-9, 3e-10, 1e-10] {
        for linear_solver in [LinearSolver::ConjugateGradient, LinearSolver::Cholesky] {
            let d = drain(
                &net,
                p,
                cap(DrainageControls {
                    scheme: PressureScheme::Implicit { max_step },
                    linear_solver,
                    ..DrainageControls::EXPLICIT
                }),
            )
            .unwrap();
            assert!(d.volumes.arrival_slivers <= 1e-9 * d.volumes.gas_volume(), "{d:?}");
            let e = error(&d);
            println!("max step {max_step:e} s, {linear_solver:?}: worst time error {e:.3e}");
            if linear_solver == LinearSolver::Cholesky {
                errors.push(e);
            }
        }
    }
    for f in [0.9, 0.1] {
        let d = drain(&net, p, cap(explicit(f, LimitPolicy::Enforce))).unwrap();
        println!("explicit {f}×: {:.3e} {} steps", error(&d), d.steps);
    }
    // Arrival-limited steps: 16 % (before the fix: 95 %, the throat filled at the Haines-jump
    // rate instead of the held rate Q). Then first order in the step, to the reference's own
    // error (≈ 1 %: explicit 0.005× differs from it by 1.4 %): 7.3, 3.8, 2.1 % at 1, 0.3, 0.1 ns.
    assert!(errors[0] < 0.25, "{errors:?}");
    assert!(errors[1..].windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    assert!(errors[errors.len() - 1] < 3e-2, "{errors:?}");
}
