//! The pore-fluid network: explicit and backward-Euler steps agree, the steady state, the
//! explicit stability limit (V13), undrained compression through −δV_p (Eq 11), the volume
//! balance (V14), V1's boundary offsets and bad input.

use grain_dem::{
    DomainMerging, Error, FluidBoundary, FluidProperties, PoreFluid, PoreNetwork, Side, StepCheck,
    ThroatEnd, UniaxialFlowTest,
};
use proptest::prelude::*;

const R: f64 = 0.01;

/// A jittered square lattice of `n` × `n` grains with small gaps.
fn lattice(n: usize) -> (Vec<[f64; 2]>, Vec<f64>) {
    let golden = 0.618_033_988_749_895_f64;
    let mut x = Vec::new();
    let mut r = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let k = (j * n + i) as f64;
            let jitter = [(k * golden).fract() - 0.5, (k * golden * golden).fract() - 0.5];
            x.push([
                2.2 * R * i as f64 + 0.1 * R * jitter[0],
                2.2 * R * j as f64 + 0.1 * R * jitter[1],
            ]);
            r.push(R * (1.0 + 0.3 * (k * 0.754_877_666).fract()));
        }
    }
    (x, r)
}

fn cell(n: usize) -> Result<PoreFluid, Error> {
    let (x, r) = lattice(n);
    let network =
        PoreNetwork::new(&x, &r, FluidProperties::new(1e-3, 1e7)?, DomainMerging::DEFAULT)?;
    let boundary = [
        FluidBoundary::Sealed,
        FluidBoundary::Sealed,
        FluidBoundary::Drained(0.0),
        FluidBoundary::Drained(1e3),
    ];
    PoreFluid::new(network, boundary, 0.0)
}

#[test]
fn explicit_and_implicit_steps_converge_to_the_same_transient() -> Result<(), Error> {
    let mut explicit = cell(10)?;
    let dt = 0.5 * explicit.stability_limit().critical;
    let mut implicit = explicit.clone();
    let steps = 4000;
    for _ in 0..steps {
        explicit.step_explicit(dt, StepCheck::Enforced, None)?;
    }
    // Backward Euler with 10× and 40× larger steps: first order, so the error falls ≈ 4×.
    let mut coarse = implicit.clone();
    for _ in 0..steps / 40 {
        coarse.step_implicit(40.0 * dt)?;
    }
    for _ in 0..steps / 10 {
        implicit.step_implicit(10.0 * dt)?;
    }
    let diff = |a: &PoreFluid| {
        a.pressures()
            .iter()
            .zip(explicit.pressures())
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    let (fine, rough) = (diff(&implicit), diff(&coarse));
    assert!(fine < 0.01 * 1e3, "{fine}");
    assert!(rough / fine > 2.5 && rough / fine < 6.0, "{rough} / {fine}");
    Ok(())
}

#[test]
fn steady_state_carries_equal_inflow_and_outflow() -> Result<(), Error> {
    let mut c = cell(10)?;
    let steady = c.steady_state()?;
    c.set_pressures(&steady)?;
    let (qin, qout) = (c.inflow_rate(Side::Top), -c.inflow_rate(Side::Bottom));
    assert!(qin > 0.0 && (qin - qout).abs() < 1e-10 * qin, "{qin} vs {qout}");
    assert_eq!(c.inflow_rate(Side::Left), 0.0);
    // Long implicit steps reach it.
    let mut t = cell(10)?;
    let dt = 1e3 * t.stability_limit().critical;
    for _ in 0..2000 {
        t.step_implicit(dt)?;
    }
    for (p, q) in t.pressures().iter().zip(&steady) {
        assert!((p - q).abs() < 1e-6 * 1e3, "{p} vs {q}");
    }
    // Held boundary domains sit at their side's pressure; some exist on both sides.
    let held: Vec<Option<Side>> = (0..steady.len()).map(|k| c.held_by(k)).collect();
    assert!(held.contains(&Some(Side::Top)) && held.contains(&Some(Side::Bottom)));
    Ok(())
}

#[test]
fn explicit_step_is_bounded_below_the_limit_and_stopped_above_it() -> Result<(), Error> {
    let mut c = cell(10)?;
    let limit = c.stability_limit();
    assert!(
        limit.pore_time_scale <= limit.critical && limit.critical <= 2.0 * limit.pore_time_scale
    );
    let run = |fraction: f64| -> Result<f64, Error> {
        let mut f = c.clone();
        for _ in 0..5000 {
            f.step_explicit(fraction * limit.critical, StepCheck::Unchecked, None)?;
        }
        Ok(f.pressures().iter().fold(0.0_f64, |a, p| a.max(p.abs())))
    };
    assert!(run(0.9)? <= 1e3 * (1.0 + 1e-9));
    for fraction in [2.0, 5.0] {
        assert!(matches!(run(fraction), Err(Error::Instability { .. })), "{fraction}");
    }
    match c.step_explicit(1.01 * limit.critical, StepCheck::Enforced, None) {
        Err(Error::TimeStepAboveLimit { critical, .. }) => {
            assert!((critical - limit.critical).abs() < 1e-12 * critical);
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    c.set_stability_fraction(0.5)?;
    assert!(c.step_explicit(0.6 * limit.critical, StepCheck::Enforced, None).is_err());
    assert!(c.step_explicit(0.4 * limit.critical, StepCheck::Enforced, None).is_ok());
    Ok(())
}

#[test]
fn sealed_compression_raises_the_pressure_by_k_f_dv_over_v() -> Result<(), Error> {
    let mut c = cell(8)?;
    for side in Side::ALL {
        c.set_boundary(side, FluidBoundary::Sealed)?;
    }
    // The drained sides had set their boundary domains' pressures: start from rest.
    let rest = vec![0.0; c.pressures().len()];
    c.set_pressures(&rest)?;
    let (x, r) = lattice(8);
    let s = 0.999;
    let moved: Vec<[f64; 2]> = x.iter().map(|p| [p[0] * s, p[1] * s]).collect();
    let before: Vec<f64> = c.network().domains().iter().map(|d| d.volume).collect();
    let dv = c.move_grains(&moved, &r)?;
    // Eq 11 is applied with the pore volumes after the move.
    let volumes: Vec<f64> = c.network().domains().iter().map(|d| d.volume).collect();
    for k in 0..volumes.len() {
        assert!((volumes[k] - before[k] - dv[k]).abs() < 1e-12 * before[k]);
    }
    let dt = 1e-3 * c.stability_limit().critical;
    let b = c.step_explicit(dt, StepCheck::Enforced, Some(&dv))?;
    for k in 0..volumes.len() {
        let expected = -1e7 * dv[k] / volumes[k];
        assert!(expected > 0.0);
        assert!((c.pressures()[k] - expected).abs() < 1e-9 * expected, "{k}");
    }
    assert!(b.imbalance().abs() < 1e-12 * b.throughput());
    assert!(b.inflow.iter().all(|&v| v == 0.0));
    Ok(())
}

#[test]
fn every_throat_joins_two_domains_or_faces_a_side() -> Result<(), Error> {
    let c = cell(6)?;
    let n = c.network().domains().len();
    for t in c.network().throats() {
        assert!(t.domain < n && t.length > 0.0 && t.conductance > 0.0);
        if let ThroatEnd::Domain(j) = t.other {
            assert!(j < n && j != t.domain);
        }
    }
    let area: f64 = c.network().domains().iter().map(|d| d.area).sum();
    assert!((area - c.network().area()).abs() < 1e-15);
    Ok(())
}

#[test]
fn a_cell_without_a_drained_side_has_no_steady_state() -> Result<(), Error> {
    let mut c = cell(5)?;
    for side in Side::ALL {
        c.set_boundary(side, FluidBoundary::Sealed)?;
    }
    assert!(c.steady_state().is_err());
    Ok(())
}

fn not_positive() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(f64::NAN), Just(f64::NEG_INFINITY), -1e9..-1e-12]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn bad_fluid_input_is_an_error(bad in not_positive(), k in 0usize..16) {
        prop_assert!(FluidProperties::new(bad, 1e7).is_err());
        prop_assert!(FluidProperties::new(1e-3, bad).is_err());
        let (x, mut r) = lattice(4);
        let fluid = FluidProperties::new(1e-3, 1e7).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let good = PoreNetwork::new(&x, &r, fluid, DomainMerging::DEFAULT);
        prop_assert!(good.is_ok());
        r[k] = bad;
        prop_assert!(PoreNetwork::new(&x, &r, fluid, DomainMerging::DEFAULT).is_err());
        let bad_merge = DomainMerging { sliver_fraction: bad, ..DomainMerging::DEFAULT };
        prop_assert!(PoreNetwork::new(&x, &lattice(4).1, fluid, bad_merge).is_err() || bad == 0.0);
        let mut c = cell(4).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(c.step_explicit(bad, StepCheck::Enforced, None).is_err());
        prop_assert!(c.step_implicit(bad).is_err());
        prop_assert!(c.set_stability_fraction(bad).is_err());
        prop_assert!(c.set_boundary(Side::Top, FluidBoundary::Drained(f64::NAN)).is_err());
        prop_assert!(c.set_pressures(&[1.0]).is_err());
        prop_assert!(c.hold(usize::MAX, Side::Top).is_err());
        let n = c.network().domains().len();
        let mut dv = vec![0.0; n];
        dv[k % n] = f64::NAN;
        prop_assert!(c.step_explicit(1e-15, StepCheck::Enforced, Some(&dv)).is_err());
        prop_assert!(c.step_explicit(1e-15, StepCheck::Enforced, Some(&dv[1..])).is_err());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Sliver merging only regroups triangles (same area and pore volume), every domain has a
    /// positive volume below its area, the plain network has a throat per interior triangle
    /// edge, and the default (peeling, open pores) keeps at most the hull's area.
    #[test]
    fn merging_regroups_triangles_without_changing_the_pore_space(seed in 0u64..1000) {
        let placement = grain_dem::Placement {
            count: 60,
            min_radius: R,
            max_radius: 5.0 / 3.0 * R,
            region: [0.0, 0.4, 0.0, 0.4],
            seed,
        };
        let (x, r) = placement.place().map_err(|e| TestCaseError::fail(e.to_string()))?;
        let fluid = FluidProperties::new(1e-3, 1e7).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let plain = PoreNetwork::new(&x, &r, fluid, DomainMerging::NONE)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let slivers = DomainMerging { sliver_fraction: 0.05, ..DomainMerging::NONE };
        let merged = PoreNetwork::new(&x, &r, fluid, slivers)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!((plain.area() - merged.area()).abs() < 1e-12 * plain.area());
        prop_assert!((plain.pore_volume() - merged.pore_volume()).abs() < 1e-12 * plain.pore_volume());
        prop_assert_eq!(
            plain.domains().len() - merged.domains().len(),
            merged.merged_triangles()
        );
        for d in merged.domains() {
            prop_assert!(d.volume > 0.0 && d.volume < d.area);
        }
        // The default also removes open space outside the pack and joins open pores.
        if let Ok(default) = PoreNetwork::new(&x, &r, fluid, DomainMerging::DEFAULT) {
            prop_assert!(default.area() <= plain.area() * (1.0 + 1e-12));
            prop_assert!(default.domains().iter().all(|d| d.volume > 0.0));
        }
        // Interior throats of the plain network: every triangle edge but the hull's, once.
        let hull = plain.throats().iter().filter(|t| matches!(t.other, ThroatEnd::Boundary(_))).count();
        let interior = plain.throats().len() - hull;
        // Euler: E = 3T/2 + H/2 for a triangulated disk, so interior edges = (3T − H)/2.
        prop_assert_eq!(2 * interior, 3 * plain.domains().len() - hull);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// The network is a function of the grains, not of their order: reversing the input gives
    /// the same domains (count, total pore volume, sorted volumes) and throats.
    #[test]
    fn the_network_does_not_depend_on_the_grain_order(seed in 0u64..1000) {
        let placement = grain_dem::Placement {
            count: 60,
            min_radius: R,
            max_radius: 5.0 / 3.0 * R,
            region: [0.0, 0.3, 0.0, 0.3],
            seed,
        };
        let (x, r) = placement.place().map_err(|e| TestCaseError::fail(e.to_string()))?;
        let fluid = FluidProperties::new(1e-3, 1e7).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let (xr, rr): (Vec<[f64; 2]>, Vec<f64>) = (x.iter().rev().copied().collect(), r.iter().rev().copied().collect());
        let a = PoreNetwork::new(&x, &r, fluid, DomainMerging::DEFAULT);
        let b = PoreNetwork::new(&xr, &rr, fluid, DomainMerging::DEFAULT);
        prop_assert!(a.is_ok() && b.is_ok(), "{:?} {:?}", a.as_ref().err(), b.as_ref().err());
        if let (Ok(a), Ok(b)) = (a, b) {
            prop_assert_eq!(a.domains().len(), b.domains().len());
            prop_assert_eq!(a.throats().len(), b.throats().len());
            let sorted = |n: &PoreNetwork| {
                let mut v: Vec<f64> = n.domains().iter().map(|d| d.volume).collect();
                v.sort_by(f64::total_cmp);
                v
            };
            for (p, q) in sorted(&a).iter().zip(sorted(&b)) {
                prop_assert!((p - q).abs() <= 1e-12 * p.abs().max(q.abs()));
            }
        }
    }
}

#[test]
fn a_homogeneous_pack_has_no_boundary_offset_and_a_random_one_has() -> Result<(), Error> {
    // The hexagonal lattice's steady profile is straight up to both drained boundaries; the
    // V1 driver's boundary offsets measure how far a pack's layer next to a boundary is off
    // the line (docs/grain-dem-fluids.md, "Why the early τ fail"). Measured at 300 grains:
    // lattice −2.8e-4 / 1.0e-4, settled −2.9e-3 / −2.7e-3 (top / bottom).
    let test = UniaxialFlowTest::report(300);
    let lattice = test.run_on(&test.lattice_bed()?)?;
    assert!(
        lattice.boundary_offsets.iter().all(|o| o.abs() < 1e-3),
        "{:?}",
        lattice.boundary_offsets
    );
    let settled = test.run_on(&test.settled_bed()?)?;
    assert!(settled.boundary_offsets.iter().all(|o| o.is_finite()));
    assert!(
        settled.boundary_offsets.iter().any(|o| o.abs() > 1e-3),
        "{:?}",
        settled.boundary_offsets
    );
    Ok(())
}
