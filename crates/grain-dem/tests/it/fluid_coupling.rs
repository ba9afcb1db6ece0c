//! Pore fluid acting on the grains: pressure forces (seed L148–150) balance in a uniform
//! pressure, a sealed pack compressed by its walls pressurises the fluid (Eq 11 with −δV_p) and
//! the walls carry it, and the mean pressure around each grain for Eq 10.

use grain_dem::{
    CoupledFluidStep, Coupling, DomainMerging, Error, FluidBoundary, FluidProperties, PoreFluid,
    PoreNetwork, SaturatedAssembly, Side, ThroatEnd, UniaxialFlowTest, WallMotion,
    grain_compression_storage, grain_pressure_forces, mean_pressure_around_grains, wall_pressures,
};

fn water() -> FluidProperties {
    FluidProperties { viscosity: 1e-3, bulk_modulus: 1e7 }
}

#[test]
fn a_grain_feels_one_triangle_over_its_sixty_degree_arc() -> Result<(), Error> {
    // A grain in the middle of six: only the triangle above-right of it is pressurised.
    let r = 0.01;
    let d = 2.0 * r + 1e-3;
    let mut x = vec![[0.0, 0.0]];
    for k in 0..6 {
        let a = std::f64::consts::PI / 3.0 * k as f64;
        x.push([d * a.cos(), d * a.sin()]);
    }
    let radii = vec![r; 7];
    let net = PoreNetwork::new(&x, &radii, water(), DomainMerging::NONE)?;
    let p = 1e4;
    let pressure: Vec<f64> = net
        .domains()
        .iter()
        .map(|dom| if dom.triangles[0].iter().all(|&g| g <= 2) { p } else { 0.0 })
        .collect();
    assert_eq!(pressure.iter().filter(|&&q| q > 0.0).count(), 1);
    let f = grain_pressure_forces(&net, &pressure, &x, &radii);
    // Chord of a 60° arc = r: |F| = p w r, from the triangle's centre towards the grain.
    let m = f[0][0].hypot(f[0][1]);
    assert!((m / (p * r) - 1.0).abs() < 1e-12, "{m}");
    let direction = [-(30f64.to_radians().cos()), -(30f64.to_radians().sin())];
    assert!(
        (f[0][0] / m - direction[0]).abs() < 1e-12 && (f[0][1] / m - direction[1]).abs() < 1e-12
    );
    let around = mean_pressure_around_grains(&net, &pressure, &x);
    assert!((around[0] - p / 6.0).abs() < 1e-9, "{}", around[0]);
    Ok(())
}

#[test]
fn a_uniform_pressure_pushes_no_grain_and_presses_on_every_wall() -> Result<(), Error> {
    let a = UniaxialFlowTest::report(300).lattice_bed()?;
    let g = a.grains();
    let x: Vec<[f64; 2]> = (0..g.len()).map(|k| g.position(k)).collect();
    let r: Vec<f64> = (0..g.len()).map(|k| g.radius(k)).collect();
    let net = PoreNetwork::new(&x, &r, water(), DomainMerging::DEFAULT)?;
    let p = 2e5;
    let pressure = vec![p; net.domains().len()];
    let f = grain_pressure_forces(&net, &pressure, &x, &r);
    let boundary = net.throats().iter().filter(|t| matches!(t.other, ThroatEnd::Boundary(_)));
    assert!(boundary.count() > 20);
    // Inside and on the boundary (where the fluid outside the network pushes back).
    for (k, v) in f.iter().enumerate() {
        assert!(v[0].hypot(v[1]) < 1e-11 * p * r[k], "grain {k}: {v:?}");
    }
    let walls = wall_pressures(&net, &pressure, &x);
    assert!(walls.iter().all(|w| w.is_some_and(|w| (w / p - 1.0).abs() < 1e-12)), "{walls:?}");
    // A pressure that rises along x pushes the grains towards −x.
    let graded: Vec<f64> = net.domains().iter().map(|d| p * (1.0 + d.centre[0])).collect();
    let f = grain_pressure_forces(&net, &graded, &x, &r);
    assert!(f.iter().map(|v| v[0]).sum::<f64>() < 0.0);
    Ok(())
}

/// A sealed lattice pack of grains of bulk modulus `k_s` (Eq 10; infinite: rigid) compressed
/// from the top by `strain`; returns (mean pressure, predicted from the pore-volume change and
/// the storage, coupled run).
fn sealed_compression(strain: f64, k_s: f64) -> Result<(f64, f64, SaturatedAssembly), Error> {
    let mut a = UniaxialFlowTest::report(200).lattice_bed()?;
    let top = a.bed_height();
    a.walls_mut().place(Side::Top, top + 1e-4)?;
    let network = PoreNetwork::from_assembly(&a, water())?;
    let v0 = network.pore_volume();
    let fluid = PoreFluid::new(network, [FluidBoundary::Sealed; 4], 0.0)?;
    let coupling = Coupling {
        fluid_step: CoupledFluidStep::Implicit { interval: 1 },
        solid_bulk_modulus: k_s,
        radius_interval: 1,
    };
    let mut s = SaturatedAssembly::new(a, fluid, coupling)?;
    let limit = s.limit();
    assert!(limit.coupled == limit.mechanical && limit.fluid < 1e-3 * limit.mechanical);
    // Contacts form as the wall moves in: step within the contact-network bound.
    let bound = s.assembly().stability_limit().bound;
    s.assembly_mut().set_time_step(0.5 * bound.min(limit.coupled))?;
    let dt = s.assembly().controls().dt;
    let h = s.assembly().box_height();
    let speed = strain * h / (8_000.0 * dt);
    s.assembly_mut().walls_mut().set_motion(Side::Top, WallMotion::Velocity(speed))?;
    s.run(8_000)?;
    s.assembly_mut().walls_mut().set_motion(Side::Top, WallMotion::Fixed)?;
    s.run(2_000)?;
    let net = s.fluid().network();
    let v1 = net.pore_volume();
    let g = s.assembly().grains();
    let x: Vec<[f64; 2]> = (0..g.len()).map(|k| g.position(k)).collect();
    // The network keeps the reference radii: at zero pressure, the assembly's initial ones.
    let r0 = vec![UniaxialFlowTest::report(200).min_radius * 4.0 / 3.0; x.len()];
    let grain_storage: f64 = if k_s.is_finite() {
        grain_compression_storage(net, &x, &r0, k_s).iter().sum()
    } else {
        0.0
    };
    let predicted = -(v1 - v0) / (v1 / water().bulk_modulus + grain_storage);
    Ok((s.mean_pressure(), predicted, s))
}

#[test]
fn a_sealed_pack_squeezed_by_its_walls_pressurises_its_fluid_and_the_walls_carry_it()
-> Result<(), Error> {
    let (p, predicted, s) = sealed_compression(2e-3, f64::INFINITY)?;
    // Undrained: p = −K_f ΔV_p/V_p for a fluid that has equalised (no flow out).
    assert!(p > 1e4, "{p}");
    assert!((p / predicted - 1.0).abs() < 0.02, "{p} vs {predicted}");
    let l = s.fluid_ledger();
    let scale = l.pore_volume_change.abs();
    assert!(l.worst_step < 1e-12 * scale && l.imbalance().abs() < 1e-10 * scale, "{l:?}");
    assert!(l.inflow.abs() < 1e-12 * l.pore_volume_change.abs());
    // The top wall carries the fluid pressure plus the skeleton's share.
    let total = s.total_wall_stress(Side::Top);
    assert!(total > 0.9 * p, "{total} vs {p}");
    // The energy ledger stays closed with the pressure forces' work booked.
    let e = s.assembly().ledger();
    assert!(e.imbalance().abs() < 1e-2 * e.throughput(), "{e:?}");
    Ok(())
}

#[test]
fn compressible_grains_take_up_part_of_the_squeeze() -> Result<(), Error> {
    let (soft, predicted, s) = sealed_compression(2e-3, 1e7)?;
    // What rigid grains would give for the same pore-volume loss (checked in the test above).
    let net = s.fluid().network();
    let lost: f64 = -s.fluid_ledger().pore_volume_change;
    let rigid = water().bulk_modulus * lost / net.pore_volume();
    // Eq 10 shrinks the grains with the pressure around them, so the fluid is squeezed less:
    // (2/3)(1 − φ)/φ · K_f/K_s ≈ 2 of extra storage for every unit of V_p/K_f.
    assert!(soft < 0.5 * rigid && soft > 0.1 * rigid, "{soft} vs {rigid}");
    assert!((soft / predicted - 1.0).abs() < 0.02, "{soft} vs {predicted}");
    // Every grain has the radius of Eq 10 for the pressure around it.
    let g = s.assembly().grains();
    let x: Vec<[f64; 2]> = (0..g.len()).map(|k| g.position(k)).collect();
    let around = mean_pressure_around_grains(s.fluid().network(), s.fluid().pressures(), &x);
    let r0 = UniaxialFlowTest::report(200).min_radius * 4.0 / 3.0;
    for (k, p) in around.iter().enumerate() {
        let eq10 = r0 * (1.0 - p / 3e7);
        assert!((g.radius(k) / eq10 - 1.0).abs() < 1e-6, "grain {k}: {} vs {eq10}", g.radius(k));
    }
    let l = s.fluid_ledger();
    // Round-off only: < 1e-16 per step, summed over 10,000 steps.
    assert!(l.worst_step < 1e-12 * l.pore_volume_change.abs(), "{l:?}");
    assert!(l.imbalance().abs() < 1e-10 * l.pore_volume_change.abs(), "{l:?}");
    Ok(())
}

#[test]
fn an_explicit_fluid_refuses_a_mechanical_step_above_its_limit() -> Result<(), Error> {
    let a = UniaxialFlowTest::report(200).lattice_bed()?;
    let network = PoreNetwork::from_assembly(&a, water())?;
    let f = PoreFluid::new(network, [FluidBoundary::Sealed; 4], 0.0)?;
    let explicit = Coupling { fluid_step: CoupledFluidStep::Explicit, ..Coupling::implicit(1) };
    let mut s = SaturatedAssembly::new(a, f, explicit)?;
    let limit = s.limit();
    assert!(limit.coupled == limit.fluid && limit.fluid < limit.mechanical);
    match s.run(1) {
        Err(Error::TimeStepAboveLimit { limited_by, critical, .. }) => {
            assert!(limited_by.contains("fluid") && (critical / limit.fluid - 1.0).abs() < 1e-12);
        }
        other => panic!("expected a refused step, got {other:?}"),
    }
    // Within the coupled limit it steps.
    s.assembly_mut().set_time_step(0.9 * limit.coupled)?;
    s.run(100)?;
    assert_eq!(s.fluid_ledger().steps, 100);
    Ok(())
}

#[test]
fn bad_undrained_test_parameters_are_errors() {
    use grain_dem::UndrainedCompactionTest;
    let base = UndrainedCompactionTest::report(300, 1e6);
    for bad in [
        UndrainedCompactionTest { strain: 0.0, ..base },
        UndrainedCompactionTest { speed: -1.0, ..base },
        UndrainedCompactionTest { stiffness_ratio: f64::NAN, ..base },
        UndrainedCompactionTest { record_every: 0, ..base },
    ] {
        assert!(bad.consolidated_sample().is_err(), "{bad:?}");
    }
}

#[test]
fn bad_coupling_controls_are_errors() -> Result<(), Error> {
    let a = UniaxialFlowTest::report(200).lattice_bed()?;
    let network = PoreNetwork::from_assembly(&a, water())?;
    let f = PoreFluid::new(network, [FluidBoundary::Sealed; 4], 0.0)?;
    let zero = Coupling::implicit(0);
    assert!(SaturatedAssembly::new(a.clone(), f.clone(), zero).is_err());
    let nan = Coupling { solid_bulk_modulus: f64::NAN, ..Coupling::implicit(1) };
    assert!(SaturatedAssembly::new(a.clone(), f.clone(), nan).is_err());
    let never = Coupling { radius_interval: 0, ..Coupling::implicit(1) };
    assert!(SaturatedAssembly::new(a, f, never).is_err());
    Ok(())
}

/// A jittered square lattice of `n` × `n` grains in a box: positions, radii, wall positions.
fn square_lattice(n: usize, shake: f64) -> (Vec<[f64; 2]>, Vec<f64>, [Option<f64>; 4]) {
    let r = 0.01;
    let golden = 0.618_033_988_749_895_f64;
    let x = (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            let jitter =
                [(k as f64 * golden).fract() - 0.5, (k as f64 * golden * golden).fract() - 0.5];
            [
                2.2 * r * (i + 0.5) + shake * r * jitter[0],
                2.2 * r * (j + 0.5) + shake * r * jitter[1],
            ]
        })
        .collect();
    let side = 2.2 * r * n as f64;
    (x, vec![r; n * n], [Some(0.0), Some(side), Some(0.0), Some(side)])
}

#[test]
fn a_rebuilt_network_keeps_the_fluid_content_and_the_pressure_field() -> Result<(), Error> {
    let (x, r, walls) = square_lattice(12, 0.02);
    let mut net = PoreNetwork::new(&x, &r, water(), DomainMerging::DEFAULT)?;
    net.set_walls(walls);
    net.update_geometry(&x, &r)?;
    let mut fluid = PoreFluid::new(net, [FluidBoundary::Sealed; 4], 0.0)?;
    let graded: Vec<f64> =
        fluid.network().domains().iter().map(|d| 1e5 * (1.0 + 2.0 * d.centre[0])).collect();
    fluid.set_pressures(&graded)?;
    // Shaken differently, the square cells split along other diagonals.
    let (y, _, _) = square_lattice(12, 0.03);
    fluid.move_grains_and_walls(&y, &r, walls)?;
    let (rebuilt, remap) = fluid.rebuilt(&y, &r, walls)?;
    let changed = rebuilt.network().domains().len() != fluid.network().domains().len()
        || rebuilt.network().throats().len() != fluid.network().throats().len()
        || rebuilt
            .network()
            .domains()
            .iter()
            .zip(fluid.network().domains())
            .any(|(a, b)| a.triangles != b.triangles);
    assert!(changed, "the tessellation should differ");
    // The box holds the same pore space however it is cut.
    assert!(remap.volume_change.abs() < 1e-12 * fluid.network().pore_volume(), "{remap:?}");
    let content = |f: &PoreFluid| -> f64 {
        let k_f = water().bulk_modulus;
        f.network()
            .domains()
            .iter()
            .zip(f.pressures())
            .map(|(d, p)| d.volume * (1.0 + p / k_f))
            .sum()
    };
    assert!((content(&rebuilt) / content(&fluid) - 1.0).abs() < 1e-14);
    // Each new domain carries the field where it lies: within one cell's variation.
    for (d, p) in rebuilt.network().domains().iter().zip(rebuilt.pressures()) {
        let field = 1e5 * (1.0 + 2.0 * d.centre[0]);
        assert!((p - field).abs() < 1e5 * 2.0 * 0.03, "{p} vs {field}");
    }
    Ok(())
}

#[test]
fn the_biot_test_writes_its_curves_as_csv() -> Result<(), Error> {
    // A small, quick instance: 60 grains, 0.1 % strain.
    let test = grain_dem::UndrainedCompactionTest {
        strain: 1e-3,
        ..grain_dem::UndrainedCompactionTest::report(60, 1e6)
    };
    let r = test.run()?;
    assert_eq!(r.dry.len(), r.saturated.len());
    assert!(r.fitted_biot > 0.0 && r.fitted_biot <= 1.0, "{}", r.fitted_biot);
    let dir = std::env::temp_dir().join(format!("grain-dem-biot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| Error::InvalidInput(e.to_string()))?;
    let path = dir.join("biot.csv");
    r.write_csv(&path)?;
    let text = std::fs::read_to_string(&path).map_err(|e| Error::InvalidInput(e.to_string()))?;
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(grain_dem::BIOT_CSV_COLUMNS));
    assert_eq!(lines.count(), r.dry.len());
    std::fs::remove_dir_all(&dir).map_err(|e| Error::InvalidInput(e.to_string()))?;
    Ok(())
}

#[test]
fn the_fluid_network_is_written_for_paraview() -> Result<(), Error> {
    let a = UniaxialFlowTest::report(200).lattice_bed()?;
    let network = PoreNetwork::from_assembly(&a, water())?;
    let (domains, links) = (
        network.domains().len(),
        network.throats().iter().filter(|t| matches!(t.other, ThroatEnd::Domain(_))).count(),
    );
    let fluid = PoreFluid::new(network, [FluidBoundary::Sealed; 4], 3e4)?;
    let dir = std::env::temp_dir().join(format!("grain-dem-pores-{}", std::process::id()));
    let mut series = grain_dem::VtkSeries::new(&dir, "pores")?;
    series.write_fluid_frame(&fluid)?;
    let path = series.write_fluid_frame(&fluid)?;
    let vtp = std::fs::read_to_string(&path).map_err(|e| Error::InvalidInput(e.to_string()))?;
    let head = format!(
        "NumberOfPoints=\"{domains}\" NumberOfVerts=\"{domains}\" NumberOfLines=\"{links}\""
    );
    assert!(vtp.contains(&head), "{head}");
    assert!(vtp.contains("Name=\"pressure\"") && vtp.contains("3e4 "));
    let pvd = std::fs::read_to_string(dir.join("pores.pvd"))
        .map_err(|e| Error::InvalidInput(e.to_string()))?;
    assert!(pvd.contains("pores_00001.vtp"));
    std::fs::remove_dir_all(&dir).map_err(|e| Error::InvalidInput(e.to_string()))?;
    Ok(())
}

#[test]
fn a_restarted_saturated_run_has_the_same_bits() -> Result<(), Error> {
    let mut a = UniaxialFlowTest::report(200).lattice_bed()?;
    let top = a.bed_height();
    a.walls_mut().place(Side::Top, top + 1e-4)?;
    let network = PoreNetwork::from_assembly(&a, water())?;
    let fluid = PoreFluid::new(network, [FluidBoundary::Sealed; 4], 0.0)?;
    let coupling = Coupling { solid_bulk_modulus: 1e7, ..Coupling::implicit(2) };
    let mut s = SaturatedAssembly::new(a, fluid, coupling)?;
    let bound = s.assembly().stability_limit().bound;
    s.assembly_mut().set_time_step(0.5 * bound)?;
    s.assembly_mut().walls_mut().set_motion(Side::Top, WallMotion::Velocity(0.05))?;
    s.run(301)?;
    let dir = std::env::temp_dir().join(format!("grain-dem-sat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| Error::InvalidInput(e.to_string()))?;
    let path = dir.join("saturated.json");
    s.save_checkpoint(&path)?;
    s.run(400)?;
    let mut restarted = SaturatedAssembly::load_checkpoint(&path)?;
    restarted.run(400)?;
    std::fs::remove_dir_all(&dir).map_err(|e| Error::InvalidInput(e.to_string()))?;
    assert_eq!(s.assembly().state_hash(), restarted.assembly().state_hash());
    let bits = |s: &SaturatedAssembly| {
        s.fluid().pressures().iter().map(|p| p.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&s), bits(&restarted));
    assert!(s.mean_pressure() > 0.0);
    assert_eq!(s.coupling(), restarted.coupling());
    Ok(())
}

#[test]
fn a_drained_bed_squeezed_from_the_side_rebuilds_its_network_and_keeps_its_balance()
-> Result<(), Error> {
    // A settled bed under gravity, drained at the top, squeezed by the right wall by 10 % of its
    // width: the grains rearrange, triangles turn over and the coupled run rebuilds the network.
    let mut a = UniaxialFlowTest::report(200).settled_bed()?;
    let top = a.bed_height();
    a.walls_mut().place(Side::Top, top + 1e-4)?;
    let network = PoreNetwork::from_assembly(&a, water())?;
    let mut boundary = [FluidBoundary::Sealed; 4];
    boundary[Side::Top.index()] = FluidBoundary::Drained(0.0);
    let fluid = PoreFluid::new(network, boundary, 0.0)?;
    let coupling = Coupling {
        fluid_step: CoupledFluidStep::Implicit { interval: 1 },
        solid_bulk_modulus: f64::INFINITY,
        radius_interval: 1,
    };
    let mut s = SaturatedAssembly::new(a, fluid, coupling)?;
    let bound = s.assembly().stability_limit().bound;
    s.assembly_mut().set_time_step(0.5 * bound)?;
    let steps = 20_000;
    let speed = 0.1 * s.assembly().walls().width() / (steps as f64 * s.assembly().controls().dt);
    s.assembly_mut().walls_mut().set_motion(Side::Right, WallMotion::Velocity(-speed))?;
    s.run(steps)?;
    let l = s.fluid_ledger();
    assert!(l.rebuilds >= 1, "{l:?}");
    // The fluid balance closes over the run, rebuilds included (the remap keeps the content).
    let scale = l.pore_volume_change.abs();
    assert!(l.imbalance().abs() < 1e-12 * scale && l.worst_step < 1e-14 * scale, "{l:?}");
    // The pore volume hardly depends on how the grains are triangulated: a rebuild at the
    // present positions changes it only through the overlap lenses and the boundary triangles
    // peeled at the open top (1e-7 of it here).
    let x = s.assembly().grains().positions().to_vec();
    let radii = s.assembly().grains().radii().to_vec();
    let w = s.assembly().walls().walls();
    let walls: [Option<f64>; 4] = std::array::from_fn(|k| w[k].active.then_some(w[k].position));
    let (rebuilt, remap) = s.fluid().rebuilt(&x, &radii, walls)?;
    let volume = s.fluid().network().pore_volume();
    assert!(remap.volume_change.abs() < 1e-6 * volume, "{remap:?} of {volume}");
    assert!(rebuilt.pressures().iter().all(|p| p.is_finite()));
    Ok(())
}
