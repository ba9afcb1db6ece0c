//! The uniaxial transient-flow test of the report (seed L272–320, Fig 78–79): a settled,
//! rigid grain pack drained at top and bottom with impervious lateral walls, a pressure step Δp
//! on top at t = 0; inflow, outflow and pore pressures against Eq 22–24, the permeability from
//! the steady flow (Eq 25) and the consolidation coefficient from the transient (Eq 26).

use crate::settling_problem::{DENSITY, GRAVITY};
use crate::{
    Assembly, BoxWalls, Controls, DomainMerging, Error, FluidBoundary, FluidProperties,
    FluidStabilityLimit, Grains, OUT_OF_PLANE_WIDTH, Placement, PoreDomain, PoreFluid, PoreNetwork,
    SettlingProblem, Side, StaticCriterion, StepCheck, consolidate_isotropic, settle,
};
use seep_core::{Allowed, require};
use seep_core::{consolidation_inflow, consolidation_outflow, consolidation_pressure};
use std::f64::consts::PI;
use std::time::Instant;

/// The dimensionless times of the report's Fig 79 pressure profiles [-].
pub const PROFILE_TIMES: [f64; 6] = [0.000242, 0.00671, 0.0275, 0.0829, 0.175, 1.404];

/// Flow records are taken at this many log-spaced times per decade of τ, from 1e-4 to 2.
const SAMPLES_PER_DECADE: usize = 12;

/// How the pore pressures are advanced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FluidStepping {
    /// Explicit Eq 11 at `fraction` of the network's stability limit (0 < fraction ≤ 1).
    Explicit {
        /// δt / δt_crit [-].
        fraction: f64,
    },
    /// Backward Euler, `steps_per_sample` equal steps between consecutive record times.
    Implicit {
        /// Steps between record times.
        steps_per_sample: usize,
    },
}

/// Configuration of the uniaxial transient-flow test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniaxialFlowTest {
    /// Number of grains (the report: 1,000).
    pub grains: usize,
    /// Cell width W between the lateral walls (the report: ≈ 0.7 m for 1,000 grains) [m].
    pub width: f64,
    /// Smallest grain radius r_min; radii are uniform in [r_min, 5/3 r_min] [m].
    pub min_radius: f64,
    /// Seed of the random placement.
    pub seed: u64,
    /// The pore fluid.
    pub fluid: FluidProperties,
    /// Pressure step Δp on the top boundary [Pa].
    pub pressure_step: f64,
    /// The time stepping.
    pub stepping: FluidStepping,
    /// How triangles are merged into domains.
    pub merging: DomainMerging,
    /// Domains whose centres lie within this many mean grain diameters of the lowest (highest)
    /// grain centre are held at the bottom (top) pressure, besides those facing the hull [-].
    pub boundary_margin: f64,
    /// Isotropic stress the settled bed is consolidated to between four frictionless walls
    /// before the test (0: the settled bed as it lies) [Pa].
    pub confining_stress: f64,
}

/// Flow rates at one record time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowRecord {
    /// Time t [s].
    pub time: f64,
    /// Q_D^in = Q_in/Q_c [-].
    pub inflow: f64,
    /// Q_D^out = Q_out/Q_c [-].
    pub outflow: f64,
}

/// The pressure profile at one of [`PROFILE_TIMES`].
#[derive(Debug, Clone, PartialEq)]
pub struct PressureProfile {
    /// The nominal τ (record time = τ × the predicted T_c) [-].
    pub nominal_tau: f64,
    /// τ = t / fitted T_c of the record [-].
    pub tau: f64,
    /// (ξ of the centre, p_D, Eq 22 averaged over the domain's triangles) of every free domain
    /// (boundary domains are the boundary condition) [-, -, -].
    pub pores: Vec<[f64; 3]>,
    /// Per layer of one mean grain diameter: (mean ξ, mean p_D, mean of the domain-averaged
    /// Eq 22).
    pub layers: Vec<[f64; 3]>,
    /// Largest |layer-mean p_D − analytic| [-].
    pub error: f64,
    /// |Q_D^in − Eq 23| / max(1, Eq 23) at this time [-].
    pub inflow_error: f64,
    /// |Q_D^out − Eq 24| at this time [-].
    pub outflow_error: f64,
}

/// Results of the test.
#[derive(Debug, Clone, PartialEq)]
pub struct UniaxialFlowResult {
    /// Domains of the fluid network.
    pub domains: usize,
    /// Throats (interior and boundary).
    pub throats: usize,
    /// Triangles merged into neighbours as slivers.
    pub merged_triangles: usize,
    /// Distance H between the drained boundaries: the heights where the least-squares line
    /// through the steady pressures of the free domains reaches 0 and Δp [m].
    pub height: f64,
    /// Height of the bottom boundary y_bottom (ξ = 0) [m].
    pub bottom: f64,
    /// Width of the flow region (extent of the grain centres) [m].
    pub width: f64,
    /// Bulk porosity of the settled bed in its box [-].
    pub bed_porosity: f64,
    /// Σ V_p / (H W w) over the free domains: porosity of the fluid network [-].
    pub network_porosity: f64,
    /// Steady flow rate Q_c [m³/s].
    pub steady_flow: f64,
    /// Eq 25: k = μ H Q_c/(W w Δp) [m²].
    pub permeability: f64,
    /// T_c predicted from the network storage, c_v = Σ V_p/(K_f H W w) over the free domains
    /// [s].
    pub predicted_time: f64,
    /// T_c fitted to the inflow and outflow curves [s].
    pub fitted_time: f64,
    /// Eq 26: c_v = k T_c/(μ H²) with the fitted T_c [1/Pa].
    pub consolidation_coefficient: f64,
    /// The explicit stability limit of the network.
    pub limit: FluidStabilityLimit,
    /// Fluid steps taken.
    pub steps: u64,
    /// Flow records (log-spaced in τ and at the profile times).
    pub records: Vec<FlowRecord>,
    /// Pressure profiles at [`PROFILE_TIMES`].
    pub profiles: Vec<PressureProfile>,
    /// Largest |Q_D − analytic| at the profile times, inflow and outflow; the inflow error is
    /// relative to max(1, Q_D^in) [-].
    pub flow_error: [f64; 2],
    /// Largest |layer-mean p_D − analytic| over the profiles [-].
    pub profile_error: f64,
    /// Mean p_D − ξ of the steady state in the free layer (one mean grain diameter thick) next
    /// to the top and to the bottom boundary. The pack's heterogeneity near a boundary offsets
    /// its steady profile from the straight line by this much; early in the transient, where
    /// Eq 22's slope at the boundary is 1/√(πτ), the same offset of the boundary appears in the
    /// layer there as ≈ offset/√(πτ) (top, bottom) [-].
    pub boundary_offsets: [f64; 2],
    /// Largest per-step |imbalance| / throughput of the fluid volume balance [-].
    pub mass_balance: f64,
    /// Wall time of settling (and consolidating) the bed [s].
    pub settle_seconds: f64,
    /// Wall time of the fluid run (network, steady state, transient and comparisons) [s].
    pub flow_seconds: f64,
    /// Wall time of the transient's time stepping alone [s].
    pub step_seconds: f64,
}

impl UniaxialFlowTest {
    /// The report's test: 1,000 grains, r_min = 1 cm, W = 0.7 m, water-like viscosity
    /// 1e-3 Pa·s, K_f = 1e7 Pa (the value of the report's undrained test, L340), Δp = 1 kPa,
    /// backward Euler with 100 steps between records, drained boundaries one grain diameter
    /// inside the bed, default domain merging.
    pub fn report(grains: usize) -> Self {
        UniaxialFlowTest {
            grains,
            width: 0.7 * (grains as f64 / 1000.0).sqrt(),
            min_radius: 0.01,
            seed: 2009,
            fluid: FluidProperties { viscosity: 1e-3, bulk_modulus: 1e7 },
            pressure_step: 1e3,
            stepping: FluidStepping::Implicit { steps_per_sample: 100 },
            boundary_margin: 1.0,
            merging: DomainMerging::DEFAULT,
            confining_stress: 1e5,
        }
    }

    fn validated(&self) -> Result<(), Error> {
        if self.grains < 20 {
            return Err(Error::InvalidInput(format!("{} grains: at least 20", self.grains)));
        }
        require("width", self.width, "m", Allowed::POSITIVE)?;
        require("min_radius", self.min_radius, "m", Allowed::POSITIVE)?;
        require("pressure_step", self.pressure_step, "Pa", Allowed::POSITIVE)?;
        require("boundary_margin", self.boundary_margin, "-", Allowed::closed(0.0, 10.0))?;
        self.fluid.validated()?;
        match self.stepping {
            FluidStepping::Explicit { fraction } => {
                require("fraction", fraction, "-", Allowed::new(0.0, false, 1.0, true))?;
            }
            FluidStepping::Implicit { steps_per_sample } => {
                if steps_per_sample == 0 {
                    return Err(Error::InvalidInput("steps_per_sample must be ≥ 1".into()));
                }
            }
        }
        Ok(())
    }

    /// The settled bed: grains placed at solid fraction 0.4 in the cell and settled under
    /// gravity with the settling benchmark's contact model, δt = 0.15 √(m_min/k_n).
    pub fn settled_bed(&self) -> Result<Assembly, Error> {
        self.validated()?;
        let (r0, r1) = (self.min_radius, self.min_radius * 5.0 / 3.0);
        let mean_r2 = (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
        let solid = self.grains as f64 * PI * mean_r2;
        let placement = Placement {
            count: self.grains,
            min_radius: r0,
            max_radius: r1,
            region: [0.0, self.width, 0.0, solid / (0.4 * self.width)],
            seed: self.seed,
        };
        let (positions, radii) = placement.place()?;
        let grains = Grains::new(DENSITY, &positions, &radii)?;
        let model = SettlingProblem::model()?;
        let tau = (grains.density() * PI * r0 * r0 / model.normal_stiffness()).sqrt();
        let mut controls = Controls::new(0.15 * tau)?;
        controls.check_interval = 500;
        controls.skin = 0.2 * r0;
        let walls = BoxWalls::open_top(0.0, self.width, 0.0)?;
        let mut a = Assembly::new(grains, walls, model, GRAVITY, controls)?;
        // The peer's 1e-7 J per grain at r_min = 1 cm, scaled with the grain weight × size.
        let scale = (r0 / 0.01).powi(3);
        let criterion =
            StaticCriterion { kinetic_energy_per_grain: 1e-7 * scale, ..StaticCriterion::PEER };
        settle(&mut a, criterion)?;
        Ok(a)
    }

    /// The bed of the test: the settled bed consolidated isotropically to `confining_stress`
    /// between four frictionless walls, gravity off (the state the report's undrained test
    /// starts from, L337), or the settled bed when `confining_stress` is 0.
    pub fn bed(&self) -> Result<Assembly, Error> {
        require("confining_stress", self.confining_stress, "Pa", Allowed::NON_NEGATIVE)?;
        let mut bed = self.settled_bed()?;
        if self.confining_stress > 0.0 {
            bed.set_gravity(0.0)?;
            bed.set_model(SettlingProblem::model()?.with_wall_friction(0.0)?);
            // Static under the servo at r_min = 1 cm, scaled with the grain weight × size.
            let scale = (self.min_radius / 0.01).powi(3);
            let c = StaticCriterion::CONSOLIDATED;
            let criterion = StaticCriterion {
                kinetic_energy_per_grain: c.kinetic_energy_per_grain * scale,
                ..c
            };
            let speed = 5.0 * self.min_radius;
            consolidate_isotropic(&mut bed, self.confining_stress, 0.01, speed, criterion)?;
        }
        Ok(bed)
    }

    /// A homogeneous reference pack: `grains` equal disks of the mean radius 4/3 r_min on a
    /// hexagonal lattice (rows along x, gaps of r_min/20, a 1e-2 r_min jitter so that the
    /// Delaunay triangulation is unique), as many columns as fit the width; no gravity.
    pub fn lattice_bed(&self) -> Result<Assembly, Error> {
        self.validated()?;
        let radius = self.min_radius * 4.0 / 3.0;
        let pitch = 2.0 * radius + 0.05 * self.min_radius;
        let columns = ((self.width - 2.0 * radius) / pitch - 0.5).floor().max(2.0) as usize;
        let rows = (self.grains / columns).max(4);
        let golden = 0.618_033_988_749_895_f64;
        let mut positions = Vec::with_capacity(rows * columns);
        for j in 0..rows {
            for i in 0..columns {
                let k = (j * columns + i) as f64;
                let jitter = 0.01 * self.min_radius * ((k * golden).fract() - 0.5);
                let shift = if j % 2 == 0 { 0.0 } else { 0.5 * pitch };
                positions.push([
                    radius + shift + pitch * i as f64 + jitter,
                    radius + 0.5 * 3f64.sqrt() * pitch * j as f64,
                ]);
            }
        }
        let radii = vec![radius; positions.len()];
        let width = pitch * (columns as f64 + 0.5) + 2.0 * radius;
        let grains = Grains::new(DENSITY, &positions, &radii)?;
        let walls = BoxWalls::open_top(0.0, width, 0.0)?;
        let model = SettlingProblem::model()?;
        let tau = (grains.density() * PI * radius * radius / model.normal_stiffness()).sqrt();
        Assembly::new(grains, walls, model, 0.0, Controls::new(0.15 * tau)?)
    }

    /// Settles the bed and runs the flow test on it.
    pub fn run(&self) -> Result<UniaxialFlowResult, Error> {
        let start = Instant::now();
        let bed = self.bed()?;
        let settle_seconds = start.elapsed().as_secs_f64();
        let mut result = self.run_on(&bed)?;
        result.settle_seconds = settle_seconds;
        Ok(result)
    }

    /// Runs the flow test on a settled `bed` (rigid grains).
    pub fn run_on(&self, bed: &Assembly) -> Result<UniaxialFlowResult, Error> {
        self.validated()?;
        let start = Instant::now();
        let (positions, radii) = (bed.grains().positions(), bed.grains().radii());
        let network = PoreNetwork::new(positions, radii, self.fluid, self.merging)?;
        let dp = self.pressure_step;
        let boundary = [
            FluidBoundary::Sealed,
            FluidBoundary::Sealed,
            FluidBoundary::Drained(0.0),
            FluidBoundary::Drained(dp),
        ];
        let mut fluid = PoreFluid::new(network, boundary, 0.0)?;
        let diameter = 2.0 * radii.iter().sum::<f64>() / radii.len() as f64;
        let (lowest, highest) = positions
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[1]), b.max(p[1])));
        let margin = self.boundary_margin * diameter;
        for k in 0..fluid.network().domains().len() {
            let y = fluid.network().domains()[k].centre[1];
            if y < lowest + margin {
                fluid.hold(k, Side::Bottom)?;
            } else if y > highest - margin {
                fluid.hold(k, Side::Top)?;
            }
        }
        let (x0, x1) = positions
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[0]), b.max(p[0])));
        let width = x1 - x0;
        let w = OUT_OF_PLANE_WIDTH;
        let mu = self.fluid.viscosity;
        // Eq 25 from the steady state.
        let steady = fluid.steady_state()?;
        let (y_bottom, y_top) = effective_boundaries(&fluid, &steady, dp);
        let height = y_top - y_bottom;
        if height.is_nan() || height <= 0.0 {
            return Err(Error::InvalidInput(format!(
                "the steady profile gives a cell height {height:e} m"
            )));
        }
        let boundary_offsets = {
            let xi = |y: f64| (y - y_bottom) / height;
            let pores: Vec<[f64; 3]> = (0..fluid.network().domains().len())
                .filter(|&k| fluid.held_by(k).is_none())
                .map(|k| {
                    let y = fluid.network().domains()[k].centre[1];
                    [xi(y), steady[k] / dp, xi(y)]
                })
                .collect();
            let layers = layer_means(&pores, diameter / height);
            let offset = |l: Option<&[f64; 3]>| l.map_or(f64::NAN, |l| l[1] - l[2]);
            [offset(layers.last()), offset(layers.first())]
        };
        let mut probe = fluid.clone();
        probe.set_pressures(&steady)?;
        let steady_flow = probe.inflow_rate(Side::Top);
        let permeability = mu * height * steady_flow / (width * w * dp);
        let pore_volume: f64 = (0..fluid.network().domains().len())
            .filter(|&k| fluid.held_by(k).is_none())
            .map(|k| fluid.network().domains()[k].volume)
            .sum();
        let storage = pore_volume / (self.fluid.bulk_modulus * height * width * w);
        let predicted_time = storage * mu * height * height / permeability;
        let limit = fluid.stability_limit();

        // Record times: log-spaced τ from 1e-4 to 2 and the profile times.
        let decades = 2.0 + 2f64.log10();
        let count = (decades * SAMPLES_PER_DECADE as f64).ceil() as usize;
        let mut taus: Vec<(f64, Option<usize>)> = (0..=count)
            .map(|k| (1e-4 * 10f64.powf(decades * k as f64 / count as f64), None))
            .collect();
        taus.extend(PROFILE_TIMES.iter().enumerate().map(|(k, &t)| (t, Some(k))));
        taus.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut records = Vec::with_capacity(taus.len());
        let mut snapshots: Vec<(usize, f64, Vec<f64>)> = Vec::new();
        let mut mass_balance = 0.0_f64;
        let mut t_prev = 0.0;
        let stepping = Instant::now();
        for &(tau, profile) in &taus {
            let t = tau * predicted_time;
            let interval = t - t_prev;
            match self.stepping {
                FluidStepping::Explicit { fraction } => {
                    let dt_max = fraction * limit.critical;
                    let steps = (interval / dt_max).ceil().max(1.0) as u64;
                    let dt = interval / steps as f64;
                    for _ in 0..steps {
                        let b = fluid.step_explicit(dt, StepCheck::Enforced, None)?;
                        mass_balance = mass_balance.max(relative_imbalance(&b));
                    }
                }
                FluidStepping::Implicit { steps_per_sample } => {
                    let dt = interval / steps_per_sample as f64;
                    for _ in 0..steps_per_sample {
                        let b = fluid.step_implicit(dt)?;
                        mass_balance = mass_balance.max(relative_imbalance(&b));
                    }
                }
            }
            t_prev = t;
            records.push(FlowRecord {
                time: t,
                inflow: fluid.inflow_rate(Side::Top) / steady_flow,
                outflow: -fluid.inflow_rate(Side::Bottom) / steady_flow,
            });
            if let Some(k) = profile {
                snapshots.push((k, t, fluid.pressures().to_vec()));
            }
        }
        let step_seconds = stepping.elapsed().as_secs_f64();
        // The continuum regime: the pressure front beyond five grain diameters.
        let fit_from = (5.0 * diameter / height).powi(2);
        let fitted_time = fit_time(&records, predicted_time, fit_from);
        let consolidation_coefficient = permeability * fitted_time / (mu * height * height);
        let mut profiles = Vec::new();
        for (k, t, p) in snapshots {
            let tau = t / fitted_time;
            let domains = fluid.network().domains();
            let xi = |y: f64| (y - y_bottom) / height;
            let pores: Vec<[f64; 3]> = (0..domains.len())
                .filter(|&k| fluid.held_by(k).is_none())
                .map(|k| {
                    let exact =
                        domain_mean(&domains[k], positions, |y| consolidation_pressure(xi(y), tau));
                    [xi(domains[k].centre[1]), p[k] / dp, exact]
                })
                .collect();
            let layers = layer_means(&pores, diameter / height);
            let error = layers.iter().map(|l| (l[1] - l[2]).abs()).fold(0.0, f64::max);
            let record = records.iter().find(|r| r.time == t).copied().unwrap_or(FlowRecord {
                time: t,
                inflow: f64::NAN,
                outflow: f64::NAN,
            });
            let qin = consolidation_inflow(tau);
            profiles.push(PressureProfile {
                nominal_tau: PROFILE_TIMES[k],
                tau,
                pores,
                layers,
                error,
                inflow_error: (record.inflow - qin).abs() / qin.max(1.0),
                outflow_error: (record.outflow - consolidation_outflow(tau)).abs(),
            });
        }
        let worst = |f: fn(&PressureProfile) -> f64| profiles.iter().map(f).fold(0.0, f64::max);
        let flow_error = [worst(|p| p.inflow_error), worst(|p| p.outflow_error)];
        let profile_error = worst(|p| p.error);
        Ok(UniaxialFlowResult {
            domains: fluid.network().domains().len(),
            throats: fluid.network().throats().len(),
            merged_triangles: fluid.network().merged_triangles(),
            height,
            bottom: y_bottom,
            width,
            bed_porosity: bed.porosity(),
            network_porosity: pore_volume / (height * width * w),
            steady_flow,
            permeability,
            predicted_time,
            fitted_time,
            consolidation_coefficient,
            limit,
            steps: fluid.steps(),
            records,
            profiles,
            flow_error,
            profile_error,
            boundary_offsets,
            mass_balance,
            settle_seconds: 0.0,
            flow_seconds: start.elapsed().as_secs_f64(),
            step_seconds,
        })
    }
}

fn relative_imbalance(b: &crate::StepBalance) -> f64 {
    let through = b.throughput();
    if through > 0.0 { b.imbalance().abs() / through } else { 0.0 }
}

/// The least-squares line p/Δp = (y − y_bottom)/H through the steady pressures of the free
/// domains: the heights where the Darcy profile reaches 0 and Δp (y_bottom, y_top) [m].
fn effective_boundaries(fluid: &PoreFluid, steady: &[f64], dp: f64) -> (f64, f64) {
    let (mut n, mut sy, mut sp, mut syy, mut syp) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, d) in fluid.network().domains().iter().enumerate() {
        if fluid.held_by(k).is_none() {
            let (y, p) = (d.centre[1], steady[k] / dp);
            n += 1.0;
            sy += y;
            sp += p;
            syy += y * y;
            syp += y * p;
        }
    }
    let slope = (n * syp - sy * sp) / (n * syy - sy * sy);
    let intercept = (sp - slope * sy) / n;
    (-intercept / slope, (1.0 - intercept) / slope)
}

/// Sub-triangles per edge for the domain averages of the analytic profile.
const SUBDIVISION: usize = 6;

/// Area-weighted mean of `f(y)` over the triangles of `domain` (centroids of SUBDIVISION²
/// equal sub-triangles each).
fn domain_mean(domain: &PoreDomain, positions: &[[f64; 2]], f: impl Fn(f64) -> f64) -> f64 {
    let m = SUBDIVISION as f64;
    let (mut sum, mut area) = (0.0, 0.0);
    for t in &domain.triangles {
        let [a, b, c] = t.map(|g| positions[g][1]);
        let [pa, pb, pc] = t.map(|g| positions[g]);
        let weight =
            0.5 * ((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])).abs();
        let mut mean = 0.0;
        for i in 0..SUBDIVISION {
            for j in 0..SUBDIVISION - i {
                let (u, v) = ((i as f64 + 1.0 / 3.0) / m, (j as f64 + 1.0 / 3.0) / m);
                mean += f(a + u * (b - a) + v * (c - a));
                if i + j + 1 < SUBDIVISION {
                    let (u, v) = ((i as f64 + 2.0 / 3.0) / m, (j as f64 + 2.0 / 3.0) / m);
                    mean += f(a + u * (b - a) + v * (c - a));
                }
            }
        }
        sum += weight * mean / (m * m);
        area += weight;
    }
    sum / area
}

/// Layer means of (ξ, p_D, analytic p_D averaged over each domain).
fn layer_means(pores: &[[f64; 3]], thickness: f64) -> Vec<[f64; 3]> {
    let layers = (1.0 / thickness).round().max(1.0) as usize;
    let mut sums = vec![[0.0; 4]; layers];
    for p in pores {
        let k = ((p[0] * layers as f64).floor().max(0.0) as usize).min(layers - 1);
        sums[k][0] += p[0];
        sums[k][1] += p[1];
        sums[k][2] += p[2];
        sums[k][3] += 1.0;
    }
    sums.iter().filter(|s| s[3] > 0.0).map(|s| [s[0] / s[3], s[1] / s[3], s[2] / s[3]]).collect()
}

/// Eq 26's T_c: the time scale that best matches the recorded inflow and outflow curves
/// (least squares; the inflow residual relative to max(1, Q_D^in)) from τ = `from` on (the
/// continuum holds once the pressure front has crossed a few grain layers), by golden-section
/// search in ln T_c over ±1 about the prediction [s].
fn fit_time(records: &[FlowRecord], predicted: f64, from: f64) -> f64 {
    let misfit = |ln_t: f64| {
        let t_c = ln_t.exp();
        records
            .iter()
            .filter(|r| r.time >= from * predicted)
            .map(|r| {
                let tau = r.time / t_c;
                let qin = consolidation_inflow(tau);
                let ein = (r.inflow - qin) / qin.max(1.0);
                let eout = r.outflow - consolidation_outflow(tau);
                ein * ein + eout * eout
            })
            .sum::<f64>()
    };
    let (mut a, mut b) = (predicted.ln() - 1.0, predicted.ln() + 1.0);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - phi * (b - a), a + phi * (b - a));
    let (mut fc, mut fd) = (misfit(c), misfit(d));
    for _ in 0..80 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            fc = misfit(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            fd = misfit(d);
        }
    }
    (0.5 * (a + b)).exp()
}
