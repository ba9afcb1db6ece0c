//! The grain-DEM compaction scene: random placement, gravitational settling, isotropic
//! consolidation and oedometric compaction with grain-dem (L244–270), recording K0 = σ_h/σ_v —
//! grains and walls only, no pore fluid; or, with `drainage = "undrained"`, the consolidated
//! sample sealed with a pore fluid and compacted beside the same compaction dry, fitting the Biot
//! coefficient (L336–343, grain-dem's `UndrainedCompactionTest`).
//!
//! The procedure is grain-dem's `k0_test` with the scene's grains. Its numerical settings are the
//! settling benchmark's (`SettlingProblem`: radii in [1, 5/3] cm, k_n = 1e7 N/m, ρ_s = 2650
//! kg/m³), carried to other grains in units of r_min, τ = √(m_min/k_n) and the benchmark's energy
//! scales, so that the benchmark scene reproduces `k0_test` and other grains get the same
//! dimensionless run: δt = 0.15 τ, dashpots γ_n τ = 0.5771 and γ_t τ = 0.2885, skin 0.2 r_min,
//! servo speed 1.4427e-3 r_min/τ, compaction speed 5.771e-4 r_min/τ; static when the kinetic
//! energy per grain is below 1.2245e-6 m_min g r_min (settling) or 6.25e-5 (2 σ r_min)²/k_n
//! (consolidation).

use super::chart::{LineChart, write_chart};
use super::run::Outputs;
use super::{Drainage, Forcing, Model, Scene, SceneError, need};
use grain_dem::{
    Assembly, BiotResult, BoxWalls, CompactionPoint, ContactModel, Controls, FluidProperties,
    Grains, LoadLeg, Placement, StaticCriterion, StaticState, UndrainedCompactionTest, VtkSeries,
    consolidate_isotropic, oedometric_compaction, settle,
};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

/// Default r_max/r_min (L246) [-].
pub const DEFAULT_RADIUS_RATIO: f64 = 5.0 / 3.0;
/// Default solid density [kg/m³].
pub const DEFAULT_GRAIN_DENSITY: f64 = 2650.0;
/// Default contact friction μ̄ (L256) [-].
pub const DEFAULT_FRICTION: f64 = 0.5;
/// Default isotropic consolidation stress (L256) [Pa].
pub const DEFAULT_CONSOLIDATION_STRESS: f64 = 20e3;
/// Default number of grains [-].
pub const DEFAULT_GRAINS: usize = 400;
/// Gravity during settling [m/s²].
pub const GRAVITY: f64 = 9.81;
/// Default water bulk modulus of an undrained scene, the report's K_f (L340) [Pa].
pub const DEFAULT_WATER_BULK_MODULUS: f64 = 1e7;
/// Default water viscosity [Pa·s].
pub const DEFAULT_WATER_VISCOSITY: f64 = 1e-3;

/// δt/τ, τ = √(m_min/k_n), of the settling benchmark [-].
const STEP_OVER_TAU: f64 = 0.15;
/// Dashpot rates × τ: the benchmark's 2000 and 1000 s⁻¹ at τ = 2.886e-4 s [-].
const DAMPING_TAU: [f64; 2] = [0.5771, 0.2885];
/// Neighbour skin over r_min: the benchmark's 2 mm at 1 cm [-].
const SKIN_OVER_RADIUS: f64 = 0.2;
/// Servo speed limit in r_min/τ: the benchmark's 0.05 m/s [-].
const SERVO_SPEED: f64 = 1.4427e-3;
/// Compaction speed in r_min/τ: the benchmark's 0.02 m/s [-].
const COMPACTION_SPEED: f64 = 5.771e-4;
/// Static settling: kinetic energy per grain over m_min g r_min (the benchmark's 1e-7 J) [-].
const SETTLED_ENERGY: f64 = 1.2245e-6;
/// Static consolidation: kinetic energy per grain over (2 σ r_min)²/k_n (the benchmark's 1e-6
/// J at 20 kPa) [-].
const CONSOLIDATED_ENERGY: f64 = 6.25e-5;
/// Steps between recorded compaction points [-].
const RECORD_EVERY: u64 = 200;

/// The scene's grains and loading, resolved with defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompactionSetup {
    /// Number of grains [-].
    pub grains: usize,
    /// Smallest radius [m].
    pub min_radius: f64,
    /// Largest radius [m].
    pub max_radius: f64,
    /// Solid density [kg/m³].
    pub density: f64,
    /// Normal stiffness [N/m].
    pub normal_stiffness: f64,
    /// Shear stiffness [N/m].
    pub shear_stiffness: f64,
    /// Friction [-].
    pub friction: f64,
    /// Isotropic consolidation stress [Pa].
    pub consolidation_stress: f64,
    /// Strain at the end of the first loading [-].
    pub strain: f64,
    /// Whether to unload and reload (dry only).
    pub unload: bool,
    /// Dry or undrained.
    pub drainage: Drainage,
    /// Contact-bond strength σ̄_c = τ̄_c, if the contacts are bonded [Pa].
    pub bond_strength: Option<f64>,
    /// The pore fluid of an undrained run.
    pub fluid: FluidProperties,
    /// K_s of Eq 10 (infinite: rigid grains) [Pa].
    pub grain_bulk_modulus: f64,
}

impl CompactionSetup {
    /// τ = √(m_min/k_n) with m = ρ_s π r² w [s].
    pub fn tau(&self) -> f64 {
        let mass =
            self.density * PI * self.min_radius * self.min_radius * grain_dem::OUT_OF_PLANE_WIDTH;
        (mass / self.normal_stiffness).sqrt()
    }
}

fn invalid(message: String) -> SceneError {
    SceneError::Invalid { message }
}

/// The setup of a scene with `forcing.kind = "oedometric-compaction"`.
pub fn compaction_setup(scene: &Scene) -> Result<CompactionSetup, SceneError> {
    let Forcing::OedometricCompaction {
        consolidation_stress,
        strain,
        unload,
        drainage,
        bond_strength,
    } = &scene.forcing
    else {
        return Err(invalid(
            "grain-dem with pore fluids (gas injection, fracturing) is not wired into `seep run` yet (issues #7–#8); dry grain-dem runs need forcing.kind = \"oedometric-compaction\"".into(),
        ));
    };
    let s = &scene.sediment;
    let mean = need(s.grain_radius, "sediment.grain_radius", "for the grains")?.si();
    let ratio = s.radius_ratio.unwrap_or(DEFAULT_RADIUS_RATIO);
    let check = |name: &'static str, value: f64, unit: &'static str, allowed| {
        seep_core::require(name, value, unit, allowed).map_err(|e| invalid(e.to_string()))
    };
    check("sediment.radius_ratio", ratio, "-", seep_core::Allowed::new(1.0, true, 10.0, true))?;
    check("forcing.strain", *strain, "-", seep_core::Allowed::open(0.0, 0.5))?;
    let kn = need(s.normal_stiffness, "sediment.normal_stiffness", "for grain contacts")?;
    let grains = scene.domain.grains.unwrap_or(DEFAULT_GRAINS);
    check("domain.grains", grains as f64, "-", seep_core::Allowed::new(2.0, true, 1e6, true))?;
    let min_radius = 2.0 * mean / (1.0 + ratio);
    let drainage = drainage.unwrap_or(Drainage::Dry);
    if drainage == Drainage::Undrained && *unload == Some(true) {
        return Err(invalid(
            "forcing.unload is for dry runs; an undrained run loads once (drainage = \"undrained\")"
                .into(),
        ));
    }
    let positive = |name: &'static str, value: f64| {
        check(name, value, "Pa", seep_core::Allowed::new(0.0, false, f64::INFINITY, true))
    };
    let bond_strength = match bond_strength {
        Some(b) => Some(positive("forcing.bond_strength", b.si())?),
        None => None,
    };
    let water_bulk_modulus =
        scene.fluids.water_bulk_modulus.map_or(DEFAULT_WATER_BULK_MODULUS, |k| k.si());
    let viscosity = scene.fluids.water_viscosity.map_or(DEFAULT_WATER_VISCOSITY, |v| v.si());
    let fluid = FluidProperties { viscosity, bulk_modulus: water_bulk_modulus }
        .validated()
        .map_err(|e| invalid(format!("[fluids]: {e}")))?;
    let grain_bulk_modulus = match s.grain_bulk_modulus {
        Some(k) => positive("sediment.grain_bulk_modulus", k.si())?,
        None => f64::INFINITY,
    };
    Ok(CompactionSetup {
        grains,
        min_radius,
        max_radius: ratio * min_radius,
        density: s.grain_density.map_or(DEFAULT_GRAIN_DENSITY, |d| d.si()),
        normal_stiffness: kn,
        shear_stiffness: s.shear_stiffness.unwrap_or(kn),
        friction: s.friction.unwrap_or(DEFAULT_FRICTION),
        consolidation_stress: consolidation_stress.map_or(DEFAULT_CONSOLIDATION_STRESS, |p| p.si()),
        strain: *strain,
        unload: unload.unwrap_or(drainage == Drainage::Dry),
        drainage,
        bond_strength,
        fluid,
        grain_bulk_modulus,
    })
}

fn dem_error(e: grain_dem::Error) -> SceneError {
    SceneError::Model { model: Model::GrainDem, message: e.to_string() }
}

/// Runs the procedure and writes `k0.csv`, `k0.svg`, `stress_strain.svg` and the VTK frames
/// `vtk/grains_*.vtp` (settled, consolidated, final) with `vtk/grains.pvd` into `dir`.
pub fn run_compaction_scene(scene: &Scene, dir: &Path) -> Result<Outputs, SceneError> {
    let c = compaction_setup(scene)?;
    let tau = c.tau();
    let mean_r2 = (c.min_radius.powi(2) + c.min_radius * c.max_radius + c.max_radius.powi(2)) / 3.0;
    let solid = c.grains as f64 * PI * mean_r2;
    let width = (2.0 * solid / 0.83).sqrt();
    let height = solid / (0.4 * width);
    let placement = Placement {
        count: c.grains,
        min_radius: c.min_radius,
        max_radius: c.max_radius,
        region: [0.0, width, 0.0, height],
        seed: scene.seed,
    };
    let (positions, radii) = placement.place().map_err(dem_error)?;
    let grains = Grains::new(c.density, &positions, &radii).map_err(dem_error)?;
    let walls = BoxWalls::open_top(0.0, width, 0.0).map_err(dem_error)?;
    let model = ContactModel::new(c.normal_stiffness, c.shear_stiffness, c.friction)
        .and_then(|m| m.with_damping(DAMPING_TAU[0] / tau, DAMPING_TAU[1] / tau))
        .map_err(dem_error)?;
    let mut controls = Controls::new(STEP_OVER_TAU * tau).map_err(dem_error)?;
    controls.skin = SKIN_OVER_RADIUS * c.min_radius;
    controls.check_interval = 500;
    let mut a = Assembly::new(grains, walls, model, GRAVITY, controls).map_err(dem_error)?;
    let mut vtk = VtkSeries::new(&dir.join("vtk"), "grains").map_err(dem_error)?;

    let m_min = c.density * PI * c.min_radius * c.min_radius * grain_dem::OUT_OF_PLANE_WIDTH;
    let settling = StaticCriterion {
        kinetic_energy_per_grain: SETTLED_ENERGY * m_min * GRAVITY * c.min_radius,
        ..StaticCriterion::PEER
    };
    let settled = settle(&mut a, settling).map_err(dem_error)?;
    vtk.write_frame(&a).map_err(dem_error)?;
    a.set_gravity(0.0).map_err(dem_error)?;
    // Frictionless walls, as an oedometer with lubricated walls.
    a.set_model(model.with_wall_friction(0.0).map_err(dem_error)?);
    let force = 2.0 * c.consolidation_stress * c.min_radius * grain_dem::OUT_OF_PLANE_WIDTH;
    let consolidation = StaticCriterion {
        kinetic_energy_per_grain: CONSOLIDATED_ENERGY * force * force / c.normal_stiffness,
        min_steps: 2000,
        max_steps: 400_000,
    };
    let consolidated = consolidate_isotropic(
        &mut a,
        c.consolidation_stress,
        0.01,
        SERVO_SPEED * c.min_radius / tau,
        consolidation,
    )
    .map_err(dem_error)?;
    vtk.write_frame(&a).map_err(dem_error)?;
    if let Some(strength) = c.bond_strength {
        a.set_model(
            model
                .with_wall_friction(0.0)
                .and_then(|m| m.with_bond_strength(strength, strength))
                .map_err(dem_error)?,
        );
        a.bond_contacts().map_err(dem_error)?;
    }
    let speed = COMPACTION_SPEED * c.min_radius / tau;
    if c.drainage == Drainage::Undrained {
        return run_undrained(&c, &a, speed, dir, [&settled, &consolidated], tau);
    }
    let mut legs = vec![LoadLeg { speed, strain: c.strain, stress_floor: 0.0 }];
    if c.unload {
        legs.push(LoadLeg { speed: -speed, strain: 0.0, stress_floor: c.consolidation_stress });
        legs.push(LoadLeg { speed, strain: 1.5 * c.strain, stress_floor: 0.0 });
    }
    let points = oedometric_compaction(&mut a, &legs, RECORD_EVERY).map_err(dem_error)?;
    vtk.write_frame(&a).map_err(dem_error)?;

    let files = ["k0.csv", "k0.svg", "stress_strain.svg"];
    write_k0_csv(&dir.join(files[0]), &points)?;
    write_chart(&dir.join(files[1]), &k0_chart(&points, c.strain))?;
    write_chart(&dir.join(files[2]), &stress_strain_chart(&points))?;
    let first = points[0];
    let peak = peak_point(&points, c.strain);
    let results = results(&a, &settled, &consolidated, first, peak, tau);
    let mut outputs: Vec<String> = files.iter().map(|f| f.to_string()).collect();
    outputs.extend((0..3).map(|k| format!("vtk/grains_{k:05}.vtp")));
    outputs.push("vtk/grains.pvd".into());
    Ok((results, outputs))
}

fn results(
    a: &Assembly,
    settled: &StaticState,
    consolidated: &StaticState,
    first: CompactionPoint,
    peak: CompactionPoint,
    tau: f64,
) -> Vec<(String, f64)> {
    vec![
        ("grains".to_string(), a.grains().len() as f64),
        ("time_step_s".to_string(), a.controls().dt),
        ("time_step_over_tau".to_string(), a.controls().dt / tau),
        ("settling_steps".to_string(), settled.steps as f64),
        ("settled_porosity".to_string(), settled.porosity),
        ("consolidation_steps".to_string(), consolidated.steps as f64),
        ("consolidated_porosity".to_string(), consolidated.porosity),
        ("coordination_number".to_string(), consolidated.coordination_number),
        ("k0_start".to_string(), first.k0),
        ("k0_end_of_loading".to_string(), peak.k0),
        ("vertical_stress_end_of_loading_Pa".to_string(), peak.vertical_stress),
        ("horizontal_stress_end_of_loading_Pa".to_string(), peak.horizontal_stress),
        ("total_steps".to_string(), a.step_count() as f64),
    ]
}

/// The last point of the first loading leg.
fn peak_point(points: &[CompactionPoint], strain: f64) -> CompactionPoint {
    points.iter().take_while(|p| p.strain <= strain + 1e-9).last().copied().unwrap_or(points[0])
}

/// Which leg each point belongs to: 0 loading, 1 unloading, 2 reloading.
fn legs_of(points: &[CompactionPoint]) -> Vec<u8> {
    let mut leg = 0u8;
    let mut out = Vec::with_capacity(points.len());
    for (k, p) in points.iter().enumerate() {
        if k > 0 {
            let previous = points[k - 1].strain;
            if leg == 0 && p.strain < previous {
                leg = 1;
            } else if leg == 1 && p.strain > previous {
                leg = 2;
            }
        }
        out.push(leg);
    }
    out
}

fn write_k0_csv(path: &Path, points: &[CompactionPoint]) -> Result<(), SceneError> {
    let mut csv =
        String::from("leg [-],vertical strain [-],sigma_v [Pa],sigma_h [Pa],K0 [-],porosity [-]\n");
    for (p, leg) in points.iter().zip(legs_of(points)) {
        let _ = writeln!(
            csv,
            "{leg},{:e},{:e},{:e},{:e},{:e}",
            p.strain, p.vertical_stress, p.horizontal_stress, p.k0, p.porosity
        );
    }
    super::write_atomically(path, csv.as_bytes())
}

fn by_leg(
    points: &[CompactionPoint],
    f: impl Fn(&CompactionPoint) -> (f64, f64),
) -> Vec<(String, Vec<(f64, f64)>)> {
    let legs = legs_of(points);
    ["loading", "unloading", "reloading"]
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let pts =
                points.iter().zip(&legs).filter(|(_, l)| usize::from(**l) == k).map(|(p, _)| f(p));
            (name.to_string(), pts.collect::<Vec<_>>())
        })
        .filter(|(_, pts)| !pts.is_empty())
        .collect()
}

fn k0_chart(points: &[CompactionPoint], strain: f64) -> LineChart {
    LineChart {
        title: format!("K0 = σ_h/σ_v in oedometric compaction to ε_v = {strain}"),
        x_label: "σ_v [kPa]".into(),
        y_label: "K0 [-]".into(),
        series: by_leg(points, |p| (p.vertical_stress / 1e3, p.k0)),
    }
}

fn stress_strain_chart(points: &[CompactionPoint]) -> LineChart {
    LineChart {
        title: "Oedometric stress–strain: loading, unloading, reloading".into(),
        x_label: "vertical strain ε_v [-]".into(),
        y_label: "stress [kPa]".into(),
        series: by_leg(points, |p| (p.strain, p.vertical_stress / 1e3)),
    }
}

/// The undrained compaction of the consolidated sample `a` beside the dry one: writes
/// `biot.csv` and `biot.svg` with the VTK frames of the settled and consolidated grains.
fn run_undrained(
    c: &CompactionSetup,
    a: &Assembly,
    speed: f64,
    dir: &Path,
    [settled, consolidated]: [&StaticState; 2],
    tau: f64,
) -> Result<Outputs, SceneError> {
    // `run_on` uses the strain, speed, record interval, fluid and K_s of the test.
    let test = UndrainedCompactionTest {
        strain: c.strain,
        speed,
        record_every: RECORD_EVERY,
        fluid: c.fluid,
        solid_bulk_modulus: c.grain_bulk_modulus,
        ..UndrainedCompactionTest::report(c.grains, c.bond_strength.unwrap_or(0.0))
    };
    let r = test.run_on(a).map_err(dem_error)?;
    let files = ["biot.csv", "biot.svg"];
    r.write_csv(&dir.join(files[0])).map_err(dem_error)?;
    write_chart(&dir.join(files[1]), &biot_chart(&r))?;
    let last = r.saturated[r.saturated.len() - 1];
    let results = vec![
        ("grains".to_string(), a.grains().len() as f64),
        ("time_step_over_tau".to_string(), a.controls().dt / tau),
        ("settling_steps".to_string(), settled.steps as f64),
        ("consolidation_steps".to_string(), consolidated.steps as f64),
        ("consolidated_porosity".to_string(), consolidated.porosity),
        ("biot_fitted".to_string(), r.fitted_biot),
        ("biot_closed_form".to_string(), r.closed_form_biot),
        ("drained_bulk_modulus_Pa".to_string(), r.drained_bulk_modulus),
        ("dry_curve_recovery_error".to_string(), r.recovery_error),
        ("pore_pressure_end_Pa".to_string(), last.pressure),
        ("total_vertical_stress_end_Pa".to_string(), last.total_vertical_stress),
        ("fluid_volume_imbalance_m3".to_string(), r.fluid_imbalance),
    ];
    let mut outputs: Vec<String> = files.iter().map(|f| f.to_string()).collect();
    outputs.extend((0..2).map(|k| format!("vtk/grains_{k:05}.vtp")));
    outputs.push("vtk/grains.pvd".into());
    Ok((results, outputs))
}

fn biot_chart(r: &BiotResult) -> LineChart {
    let curve = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..r.dry.len()).map(|k| (r.dry[k].strain, f(k) / 1e3)).collect()
    };
    LineChart {
        title: format!(
            "Undrained compaction: σ − b p recovers the dry curve (b = {:.3})",
            r.fitted_biot
        ),
        x_label: "vertical strain ε_v [-]".into(),
        y_label: "vertical stress [kPa]".into(),
        series: vec![
            ("dry".into(), curve(&|k| r.dry[k].vertical_stress)),
            ("undrained, total".into(), curve(&|k| r.saturated[k].total_vertical_stress)),
            (
                "undrained, σ − b p".into(),
                curve(&|k| {
                    r.saturated[k].total_vertical_stress - r.fitted_biot * r.saturated[k].pressure
                }),
            ),
            ("pore pressure".into(), curve(&|k| r.saturated[k].pressure)),
        ],
    }
}
