//! The viscous-drainage scene: gas injected at the centre of a rigid Holtzman–Juanes lattice at
//! a capillary number Ca, displacing viscous water to the drained perimeter (pore-network's
//! `drain`, backward Euler), with the pattern classified CF/VF against invasion percolation on
//! the same lattice (Fig 90). The classifier looks at trapped water only: compact growth, which
//! pore-network's drainage shows at Ca ≳ 0.01 (`docs/pore-network.md`, V8), traps none and is
//! called VF too — hence the result's name, `classifier_viscous_fingering`.

use super::classify::{grain_radius, surface_tension};
use super::run::Outputs;
use super::{Forcing, Model, Scene, SceneError, need, write_atomically};
use pore_network::{
    DrainageControls, DrainageParameters, Injection, InvasionOptions, PressureScheme,
    SquareLattice, StopAt, classify, drain, invade, network_vtp, pattern_features, pressure_svg,
};
use std::fmt::Write as _;
use std::path::Path;

/// Water viscosity when the scene gives none [Pa·s].
pub const DEFAULT_WATER_VISCOSITY: f64 = 1e-3;
/// Pores per side when the scene gives no `domain_size` [-].
pub const DEFAULT_DRAINAGE_LATTICE: usize = 64;

fn network_error(e: pore_network::Error) -> SceneError {
    SceneError::Model { model: Model::ViscousDrainage, message: e.to_string() }
}

/// Runs the drainage and writes `drainage.csv`, `pressure.svg` and `network.vtp` into `dir`.
///
/// Lattice as the invasion-percolation scene (a = r_g, r̄ = r_g(√2 − 1), spacing 2a, L =
/// domain_size/(2a)) but injected at the centre with the perimeter drained, as the report's
/// phase diagram; Q from Ca by `DrainageParameters::from_capillary_number`; implicit steps of
/// at most one mean pore volume of injection, to breakthrough.
pub fn run_drainage_scene(scene: &Scene, dir: &Path) -> Result<Outputs, SceneError> {
    let Forcing::GasInjection { capillary_number, domain_size } = &scene.forcing else {
        return Err(SceneError::Invalid {
            message: "viscous-drainage needs forcing.kind = \"gas-injection\"".into(),
        });
    };
    let ca = need(*capillary_number, "forcing.capillary_number", "for viscous drainage")?;
    let a = grain_radius(scene, "for the pore lattice")?;
    let gamma = surface_tension(scene, "for the entry pressures")?;
    let lambda = need(scene.sediment.disorder, "sediment.disorder", "for the pore lattice")?;
    let mu = scene.fluids.water_viscosity.map_or(DEFAULT_WATER_VISCOSITY, |m| m.si());
    let size =
        domain_size.map_or(DEFAULT_DRAINAGE_LATTICE, |l| (l.si() / (2.0 * a)).round() as usize);
    let lattice = SquareLattice {
        size,
        pore_size: a,
        mean_aperture: a * (2f64.sqrt() - 1.0),
        disorder: lambda,
        surface_tension: gamma,
        injection: Injection::Centre,
    };
    let network = lattice.build(scene.seed).map_err(network_error)?;
    let params = DrainageParameters::from_capillary_number(ca, size, a, gamma, mu, 0.0)
        .map_err(network_error)?;
    let mean_volume = (0..network.pore_count()).map(|p| network.volume(p)).sum::<f64>()
        / network.pore_count() as f64;
    let controls = DrainageControls {
        scheme: PressureScheme::Implicit { max_step: mean_volume / params.injection_rate },
        ..DrainageControls::EXPLICIT
    };
    let run = drain(&network, params, controls).map_err(network_error)?;
    let features = pattern_features(&network, &run.gas, size).map_err(network_error)?;
    let ip = invade(&network, InvasionOptions { trapping: true, stop: StopAt::Breakthrough })
        .map_err(network_error)?;
    let ip_gas: Vec<bool> = (0..network.pore_count()).map(|p| ip.is_invaded(p)).collect();
    let ip_trapped =
        pattern_features(&network, &ip_gas, size).map_err(network_error)?.trapped_fraction;
    let regime = classify(&features, ip_trapped);

    let files = ["drainage.csv", "pressure.svg", "network.vtp"];
    let mut csv =
        String::from("step [-],pore [-],time [s],gas pressure [Pa],water pressure [Pa]\n");
    for e in &run.events {
        let _ = writeln!(
            csv,
            "{},{},{:e},{:e},{:e}",
            e.step, e.pore, e.time, e.gas_pressure, e.water_pressure
        );
    }
    write_atomically(&dir.join(files[0]), csv.as_bytes())?;
    let svg = pressure_svg(&network, &run.pressure, &run.gas, run.gas_pressure, 0.0, 800)
        .map_err(network_error)?;
    write_atomically(&dir.join(files[1]), svg.as_bytes())?;
    write_atomically(
        &dir.join(files[2]),
        network_vtp(&network, None, Some(&run.pressure)).as_bytes(),
    )?;
    let results = vec![
        ("lattice_size".to_string(), size as f64),
        ("injection_rate_m3_per_s".to_string(), params.injection_rate),
        ("invaded_pores".to_string(), run.events.len() as f64),
        ("breakthrough".to_string(), f64::from(u8::from(run.breakthrough))),
        ("final_gas_pressure_Pa".to_string(), run.gas_pressure),
        ("time_s".to_string(), run.time),
        ("steps".to_string(), run.steps as f64),
        ("water_balance_error".to_string(), run.volumes.relative_imbalance()),
        ("box_dimension".to_string(), features.box_dimension.dimension),
        ("trapped_fraction".to_string(), features.trapped_fraction),
        ("ip_trapped_fraction".to_string(), ip_trapped),
        ("front_roughness".to_string(), features.front_roughness),
        (
            "pattern_is_viscous_fingering".to_string(),
            f64::from(u8::from(regime == pore_network::Regime::ViscousFingering)),
        ),
    ];
    Ok((results, files.iter().map(|f| f.to_string()).collect()))
}
