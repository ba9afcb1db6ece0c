//! Hydrate dissociation in a pore network (SPEC §3.4 item 4; Holtzman & Juanes 2011, seed
//! L641–719). Crystals in chosen pores are heated by ΔT at t = 0 and dissociate by Kim–Bishnoi
//! kinetics (Eq 47) against the pressure of the gas around them; each gas cluster has one
//! uniform pressure from its moles and volume (an EOS; the report's ideal gas, L674); gas
//! invades a neighbouring water pore through throat t once p_g − p_w > 2γ/r_t, its meniscus then
//! advancing as in viscous drainage (ℓ ← ℓ − (q/A)Δt, q = (Ak/μ)(p_g − p_w)/ℓ); clusters that
//! touch merge; water pressures follow the drainage model's pore balance (Eq 45's c_t = a/γ),
//! here by backward Euler (faer sparse Cholesky); the outlet (boundary) pores stay at p0.
//!
//! Bookkeeping where the report is silent (`docs/pore-network.md`, "Hydrate dissociation"):
//! - a hydrate pore holds its crystal (`hydrate_fraction` of the pore), the water the crystal
//!   releases (immobile, it stays in the pore) and gas space: `initial_gas_fraction` of the pore,
//!   holding gas at p0 and T0, plus (ΔV_h − ΔV_w) per kilogram dissociated (20 % of the hydrate
//!   volume, L674);
//! - a cluster's gas volume is the gas space of its hydrate pores, the whole volume of every other
//!   pore it invaded and the throat volume its menisci swept, A (length − ℓ);
//! - an invaded pore's water is pushed at once into its water neighbours, shared by throat
//!   conductance (outlet neighbours pass it on): the water-pressure peak after a jump;
//! - the gas warms at constant volume at the step: its pressure goes from p0 to p(T, V/n).
//!
//! Time steps adapt: dissociation moves a cluster's pressure by at most 1 % a step and lands
//! on the next entry threshold and below P_eq(T) instead of stepping over them; a moving
//! meniscus sweeps at most its throat's remaining water, and at most 1e-3 of its cluster's
//! volume (the gas pressure is taken from the start of the step); after an invasion the step
//! starts again from the explicit water-pressure limit and at most doubles each step, so the
//! pressure transient (t_p) is resolved and the slow build-up (t_d) is crossed in few steps.

use crate::deformed_throats::{Throats, flow_apertures, water_sum_of};
use crate::front::Front;
use crate::implicit_pressure::ImplicitPressure;
use crate::union_find::UnionFind;
use crate::{Error, LatticeMechanics, Network, NetworkData};
use hydrate_kinetics::{EquilibriumCurve, KimBishnoi};
use seep_core::{Allowed, GasEos, StabilityError, require};
use serde::{Deserialize, Serialize};

/// The physical set-up of a dissociation run.
#[derive(Debug, Clone, PartialEq)]
pub struct DissociationParameters {
    /// Water viscosity μ [Pa·s].
    pub viscosity: f64,
    /// Initial and boundary water pressure p0 (the report: 2.58 MPa, in equilibrium at T0) [Pa].
    pub boundary_pressure: f64,
    /// Temperature before the step T0 [K].
    pub initial_temperature: f64,
    /// The sudden temperature rise ΔT > 0 [K].
    pub temperature_step: f64,
    /// Effective compressibility c_t = a/γ (Eq 45) [1/Pa].
    pub compressibility: f64,
    /// The pores that hold a crystal (none of them an outlet pore).
    pub hydrate_pores: Vec<usize>,
    /// Crystal volume over pore volume in a hydrate pore, in (0, 1) [-].
    pub hydrate_fraction: f64,
    /// Gas volume over pore volume in a hydrate pore at the start, at p0 and T0 [-]; the
    /// crystal and the gas fill at most the pore.
    pub initial_gas_fraction: f64,
}

/// Kinetics, gas EOS and equilibrium curve of a dissociation run.
#[derive(Clone, Copy)]
pub struct DissociationPhysics<'a> {
    /// Kim–Bishnoi kinetics (Eq 47).
    pub kinetics: KimBishnoi,
    /// The gas equation of state (the report: ideal gas).
    pub eos: &'a dyn GasEos,
    /// The three-phase equilibrium curve P_eq(T).
    pub curve: &'a dyn EquilibriumCurve,
}

/// Numerical limits of a dissociation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DissociationControls {
    /// Simulated time at which the run stops if it has not finished [s].
    pub duration: f64,
    /// The largest time step [s].
    pub max_step: f64,
    /// Give up (error) after this many steps.
    pub max_steps: usize,
    /// Stop once nothing dissociates any more and no meniscus is driven, without waiting for
    /// the water to come to rest: the peak overpressure is then final (without dissociation
    /// the gas pressures can only fall).
    pub stop_when_dissociated: bool,
}

/// The state at the start of one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DissociationRecord {
    /// Time [s].
    pub time: f64,
    /// Gas pressure of the tracked cluster (the one holding the first hydrate pore) [Pa].
    pub tracked_gas_pressure: f64,
    /// Water pressure of the pore ahead of the tracked cluster's front throat closest to its
    /// entry threshold (NaN when the cluster has no front) [Pa].
    pub adjacent_water_pressure: f64,
    /// Mean gas pressure p̄_g = Σ p_c V_c / Σ V_c over the clusters (Fig 95) [Pa].
    pub mean_gas_pressure: f64,
    /// Methane in the tracked cluster [mol].
    pub tracked_gas_moles: f64,
    /// Methane in all gas [mol].
    pub gas_moles: f64,
    /// Methane still in hydrate [mol].
    pub hydrate_moles: f64,
    /// The largest water overpressure max_i (p_i − p0) over the water pores [Pa].
    pub largest_water_overpressure: f64,
    /// Gas-filled pores (hydrate pores included).
    pub gas_pores: usize,
    /// Springs of the deformable lattice in tension (open), 0 on a rigid network.
    pub open_springs: usize,
}

/// One pore invaded by gas.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DissociationEvent {
    /// Time of invasion [s].
    pub time: f64,
    /// The pore invaded.
    pub pore: usize,
    /// The throat its meniscus came through.
    pub throat: usize,
    /// Pressure of the invading cluster at the start of that step [Pa].
    pub gas_pressure: f64,
    /// Water pressure of the invaded pore at the start of that step [Pa].
    pub water_pressure: f64,
    /// The throat's (flow) aperture when it was invaded, deformed on a deformable lattice [m].
    pub aperture: f64,
}

/// The result of [`dissociate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Dissociation {
    /// The state at the start of every step, and at the end.
    pub records: Vec<DissociationRecord>,
    /// Invaded pores in order.
    pub events: Vec<DissociationEvent>,
    /// Final gas occupancy per pore.
    pub gas: Vec<bool>,
    /// Final water pressures (gas pores at their cluster's pressure) [Pa].
    pub pressure: Vec<f64>,
    /// P_eq(T0 + ΔT) [Pa].
    pub equilibrium_pressure: f64,
    /// The largest p_g/P_eq over every cluster at every step: below 1 (self-preservation) [-].
    pub highest_equilibrium_ratio: f64,
    /// The largest mean overpressure p̄_g − p0 over the run (Fig 96's p_ex) [Pa].
    pub peak_mean_overpressure: f64,
    /// Methane in hydrate and gas at the start and at the end [mol].
    pub methane: (f64, f64),
    /// Build-up times t_d: when the tracked cluster's menisci come to rest, (P_eq − p_g)/ṗ_g
    /// with ṗ_g the pressure rate from dissociation alone [s].
    pub buildup_times: Vec<f64>,
    /// Whether gas reached an outlet pore (the run stops there).
    pub breakthrough: bool,
    /// Whether the run came to rest: every crystal used up or at P_eq, no meniscus driven and
    /// (unless `stop_when_dissociated`) the water at rest; otherwise it stopped at `duration`.
    pub finished: bool,
    /// Simulated time [s].
    pub time: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Numeric Cholesky factorisations of the water-pressure system (faer, one symbolic
    /// factorisation per run).
    pub factorisations: usize,
    /// Iterations of the solves preconditioned by an earlier factorisation.
    pub solver_iterations: usize,
    /// Throat volume taken at once when a meniscus had at most `ARRIVAL_SNAP` of its throat
    /// left [m³].
    pub snapped_volume: f64,
    /// Water of invaded pores that had no water neighbour to go to (left in place) [m³].
    pub stranded_water: f64,
    /// Balances of the deformable lattice (0 on a rigid network).
    pub mechanics_solves: usize,
    /// The largest force-balance residual ‖R‖∞/S of those balances, S the force scale of
    /// `MechanicsSolve::balance_residual` [-].
    pub mechanics_residual: f64,
}

impl Dissociation {
    /// |methane at the end − at the start| / at the start [-].
    pub fn methane_imbalance(&self) -> f64 {
        (self.methane.1 - self.methane.0).abs() / self.methane.0
    }

    /// Pressure-dissipation times t_p (Fig 95 inset a, "between the peak and the plateau"):
    /// between one invasion and the next, the time from the peak P of the largest water
    /// overpressure to the first record after it within (P − F)/e of the plateau F, the lowest
    /// value after the peak. Windows whose peak rises less than `resolution` above the plateau
    /// are skipped [s].
    pub fn relaxation_times(&self, resolution: f64) -> Vec<f64> {
        let mut bounds: Vec<f64> = self.events.iter().map(|e| e.time).collect();
        bounds.dedup();
        bounds.push(f64::INFINITY);
        let mut times = Vec::new();
        for w in bounds.windows(2) {
            let window: Vec<&DissociationRecord> =
                self.records.iter().filter(|r| r.time >= w[0] && r.time < w[1]).collect();
            let Some((k, peak)) = window
                .iter()
                .enumerate()
                .map(|(k, r)| (k, r.largest_water_overpressure))
                .max_by(|a, b| a.1.total_cmp(&b.1))
            else {
                continue;
            };
            let plateau =
                window[k..].iter().map(|r| r.largest_water_overpressure).fold(peak, f64::min);
            if peak - plateau < resolution {
                continue;
            }
            let level = plateau + (peak - plateau) / std::f64::consts::E;
            if let Some(r) = window[k..].iter().find(|r| r.largest_water_overpressure <= level) {
                times.push(r.time - window[k].time);
            }
        }
        times
    }
}

/// A step grows by at most this factor over the one before [-].
const STEP_GROWTH: f64 = 2.0;
/// Dissociation changes a cluster's pressure by at most this fraction in a step [-].
const PRESSURE_FRACTION: f64 = 0.01;
/// … and covers at most this fraction of its distance to an entry threshold or to P_eq [-] …
const APPROACH_FRACTION: f64 = 0.5;
/// … down to this fraction of its pressure, so that thresholds are crossed [-].
const APPROACH_FLOOR: f64 = 1e-9;
/// A meniscus whose drive is short of its threshold by at most this fraction of it stays held
/// (moving as the gas supply allows): the round-off of holding must not stop it [-].
const HOLD_FRACTION: f64 = 1e-4;
/// Menisci moving at full flow (their cluster far above its holding pressure) add at most this
/// fraction to their cluster's volume in a step [-].
const VOLUME_FRACTION: f64 = 0.02;
/// A meniscus with at most this fraction of its throat left arrives [-].
const ARRIVAL_SNAP: f64 = 1e-6;
/// Dissociation keeps every cluster at or below (1 − this) P_eq [-].
const EQUILIBRIUM_MARGIN: f64 = 1e-9;
/// The water counts as at rest when no pore pressure changed by more than this in the last
/// step (water cut off from the outlet keeps its overpressure) [Pa].
const RELAXED: f64 = 1e-6;
/// The lattice is balanced again once a pore pressure has moved by this fraction of the
/// smallest entry pressure since the last balance (and after every invasion) [-].
const MECHANICS_PRESSURE_CHANGE: f64 = 1e-3;
/// Tolerances of a solve preconditioned by an earlier factorisation, relative to Σ|rhs| (as in
/// drainage).
const SOLVE_RELATIVE_TOLERANCE: f64 = 1e-10;
const SOLVE_BALANCE_TOLERANCE: f64 = 1e-14;

/// `network` with every throat that touches an outlet pore narrowed so that its permeability k
/// and area A are both `reduction` times smaller (aperture ÷ √reduction): the report's partially
/// drained boundary (k and A ÷ 10³, L678).
pub fn partially_drained(network: &Network, reduction: f64) -> Result<Network, Error> {
    let reduction = require("reduction", reduction, "-", Allowed::new(1.0, true, 1e12, true))?;
    let mut data: NetworkData = network.data().clone();
    for t in 0..network.throat_count() {
        let (a, b) = network.throat_pores(t);
        if network.is_outlet(a) || network.is_outlet(b) {
            data.throat_aperture[t] /= reduction.sqrt();
        }
    }
    Network::new(data)
}

/// Gas clusters: disjoint sets of gas pores with methane moles and gas volume at each root.
struct Clusters {
    sets: UnionFind,
    moles: Vec<f64>,
    volume: Vec<f64>,
}

impl Clusters {
    /// Merges the cluster of pore `b` into the cluster with root `root`; returns the new root.
    fn merge(&mut self, root: usize, b: usize) -> usize {
        let other = self.sets.find(b);
        let merged = self.sets.join(root, other);
        if merged != other || merged != root {
            let gone = if merged == root { other } else { root };
            self.moles[merged] += std::mem::take(&mut self.moles[gone]);
            self.volume[merged] += std::mem::take(&mut self.volume[gone]);
        }
        merged
    }
}

fn check(p: &DissociationParameters, c: &DissociationControls, n: usize) -> Result<(), Error> {
    require("viscosity", p.viscosity, "Pa·s", Allowed::POSITIVE)?;
    require("boundary_pressure", p.boundary_pressure, "Pa", Allowed::POSITIVE)?;
    require("initial_temperature", p.initial_temperature, "K", Allowed::POSITIVE)?;
    require("temperature_step", p.temperature_step, "K", Allowed::POSITIVE)?;
    require("compressibility", p.compressibility, "1/Pa", Allowed::POSITIVE)?;
    require("hydrate_fraction", p.hydrate_fraction, "-", Allowed::open(0.0, 1.0))?;
    let room = 1.0 - p.hydrate_fraction;
    require(
        "initial_gas_fraction",
        p.initial_gas_fraction,
        "-",
        Allowed::new(0.0, false, room, true),
    )?;
    require("duration", c.duration, "s", Allowed::POSITIVE)?;
    require("max_step", c.max_step, "s", Allowed::POSITIVE)?;
    if p.hydrate_pores.is_empty() {
        return Err(Error::field("hydrate_pores", "no pore holds hydrate"));
    }
    let mut seen = vec![false; n];
    for (k, &h) in p.hydrate_pores.iter().enumerate() {
        if h >= n || seen[h] {
            let why = if h >= n { "does not exist" } else { "is listed twice" };
            return Err(Error::at("hydrate_pores", k, format!("pore {h} {why} ({n} pores)")));
        }
        seen[h] = true;
    }
    Ok(())
}

/// Runs thermally induced dissociation on `network` (outlet pores held at p0, no inlet used)
/// from the crystals of `params`, until every crystal is used up or at equilibrium and the
/// water is at rest, gas reaches an outlet pore, or `controls.duration`.
pub fn dissociate(
    network: &Network,
    params: &DissociationParameters,
    physics: DissociationPhysics,
    controls: DissociationControls,
) -> Result<Dissociation, Error> {
    dissociate_deforming(network, params, physics, controls, None)
}

/// [`dissociate`] on a deformable lattice: after every invasion, and whenever a pore pressure
/// has moved by more than 10⁻³ of the smallest entry pressure since the last balance, the
/// grains are balanced against the pore pressures (gas pores at their cluster's pressure) and
/// the run continues with the deformed apertures (entry pressures, areas, conductances): each
/// throat's aperture in `network` times the relative change of the lattice's since the start.
/// `mechanics` must be built on the same lattice (its apertures may differ from the network's,
/// as the partially drained boundary's do).
pub fn dissociate_deforming(
    network: &Network,
    params: &DissociationParameters,
    physics: DissociationPhysics,
    controls: DissociationControls,
    mut mechanics: Option<&mut LatticeMechanics>,
) -> Result<Dissociation, Error> {
    let (n, m) = (network.pore_count(), network.throat_count());
    check(params, &controls, n)?;
    let fixed: Vec<bool> = (0..n).map(|i| network.is_outlet(i)).collect();
    if let Some(k) = params.hydrate_pores.iter().position(|&h| fixed[h]) {
        return Err(Error::at("hydrate_pores", k, "an outlet pore cannot hold hydrate"));
    }
    let (eos, curve, kinetics) = (physics.eos, physics.curve, physics.kinetics);
    let stoichiometry = *kinetics.stoichiometry();
    let (t0, p0, c_t) =
        (params.initial_temperature, params.boundary_pressure, params.compressibility);
    let temperature = t0 + params.temperature_step;
    let p_eq = curve.pressure(temperature)?;
    let f_eq = eos.fugacity(temperature, p_eq)?;
    let p_cap = (1.0 - EQUILIBRIUM_MARGIN) * p_eq;
    let moles_per_kg = stoichiometry.methane_moles_per_mass();
    let space_per_kg = stoichiometry.gas_space_per_mass();
    let molar_volume_0 = eos.state(t0, p0)?.molar_volume;
    let mut throats = Throats::new(network, &network.data().throat_aperture, params.viscosity);
    // The deformable lattice: the excess pressures now and at the last balance [Pa], the
    // smallest entry pressure (the scale of a pressure change worth a new balance) [Pa].
    let (mut excess_now, mut balanced_at) = (vec![0.0; n], vec![0.0; n]);
    let smallest_entry = throats.entry.iter().copied().fold(f64::INFINITY, f64::min);
    // The lattice's apertures at the start: flow apertures follow their relative change.
    let lattice_start: Vec<f64> = mechanics.as_ref().map_or(Vec::new(), |m| m.apertures().to_vec());
    // The current flow apertures [m].
    let mut apertures = network.data().throat_aperture.clone();
    let (mut mechanics_solves, mut mechanics_residual, mut open_springs) = (0, 0.0f64, 0);
    let storage: Vec<f64> = (0..n).map(|i| c_t * network.volume(i)).collect();
    // The explicit water-pressure limit: the first step after an invasion.
    let first_step = (0..n)
        .map(|i| {
            storage[i]
                / network.neighbours(i).map(|(t, _)| throats.water_conductance[t]).sum::<f64>()
        })
        .fold(f64::INFINITY, f64::min);

    let mut gas = vec![false; n];
    let mut mass = vec![0.0; n];
    let mut clusters = Clusters {
        sets: UnionFind::new(n, |p| fixed[p]),
        moles: vec![0.0; n],
        volume: vec![0.0; n],
    };
    for &h in &params.hydrate_pores {
        let v = network.volume(h);
        gas[h] = true;
        mass[h] = params.hydrate_fraction * v * stoichiometry.hydrate_density;
        clusters.volume[h] = params.initial_gas_fraction * v;
        clusters.moles[h] = clusters.volume[h] / molar_volume_0;
    }
    for &h in &params.hydrate_pores {
        for (_, j) in network.neighbours(h) {
            if gas[j] {
                let root = clusters.sets.find(h);
                clusters.merge(root, j);
            }
        }
    }
    let methane = |mass: &[f64], c: &Clusters, roots: &[usize]| -> (f64, f64) {
        let hydrate: f64 =
            params.hydrate_pores.iter().map(|&h| mass[h]).sum::<f64>() * moles_per_kg;
        (hydrate, roots.iter().map(|&r| c.moles[r]).sum())
    };
    let mut ell: Vec<f64> = network.data().throat_length.clone();
    let mut front = Front::from_throats(Vec::new(), m);
    for &h in &params.hydrate_pores {
        for (t, j) in network.neighbours(h) {
            if !gas[j] {
                front.insert(t);
            }
        }
    }
    let mut water_sum: Vec<f64> =
        (0..n).map(|i| water_sum_of(network, &throats.water_conductance, i, &gas)).collect();
    // Water overpressure u = p − p0 (0 on the outlet pores; unused on gas pores).
    let mut u = vec![0.0; n];
    let mut direct = ImplicitPressure::new(network)?;
    let mut couplings_stale = true;
    let (mut diagonal, mut rhs, mut solution) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut extra_d, mut extra_b) = (vec![0.0; n], vec![0.0; n]);
    // Per-root scratch: pressure, dissociation mass rate, margin to the nearest threshold,
    // meniscus flow.
    let (mut p_gas, mut rate, mut margin, mut outflow) =
        (vec![0.0; n], vec![0.0; n], vec![f64::INFINITY; n], vec![0.0; n]);
    // Per-root scratch of the held clusters: p*, V*(0) and dV*/dΔt (step 4); then the share θ
    // of the full meniscus flow (steps 4–6) and of the step's dissociation (step 7).
    let (mut target, mut excess, mut supply) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut share = vec![1.0; n];
    // Per crystal: dissociation rate [kg/s], mass lost in the step [kg].
    let mut crystal_rate = vec![0.0; params.hydrate_pores.len()];
    let mut dissociated = vec![0.0; params.hydrate_pores.len()];
    let mut roots: Vec<usize> = Vec::new();
    let mut active: Vec<(usize, usize, usize, f64)> = Vec::new(); // throat, water pore, root, g
    // Throat, water pore, gas pore, the water pore's overpressure at the start of the step.
    let mut arrived: Vec<(usize, usize, usize, f64)> = Vec::new();
    let mut u_start = vec![0.0; n];

    let mut records = Vec::new();
    let mut events: Vec<DissociationEvent> = Vec::new();
    let (mut time, mut steps, mut last_dt) = (0.0f64, 0usize, first_step);
    let (mut highest_ratio, mut peak_overpressure) = (0.0f64, f64::NEG_INFINITY);
    let mut buildup_times = Vec::new();
    let mut tracked_was_moving = false;
    let (mut breakthrough, mut finished, mut snapped_volume) = (false, false, 0.0);
    let mut stranded_water = 0.0;
    // The largest water-pressure change of the last step (∞ before the first) [Pa].
    let mut largest_change = f64::INFINITY;
    let mut start_methane = None;
    // The highest gas overpressure so far: the water's maximum principle bound [Pa].
    let mut highest = 0.0f64;
    loop {
        // 1. Clusters and their pressures.
        roots.clear();
        roots.extend(params.hydrate_pores.iter().map(|&h| clusters.sets.find(h)));
        let tracked = roots[0];
        roots.sort_unstable();
        roots.dedup();
        for &r in &roots {
            let p = eos.pressure(temperature, clusters.volume[r] / clusters.moles[r])?;
            highest_ratio = highest_ratio.max(p / p_eq);
            if p >= p_eq {
                return Err(Error::Stability(StabilityError::Diverged {
                    step: steps,
                    time,
                    reason: format!("gas pressure {p:e} Pa reached P_eq = {p_eq:e} Pa"),
                }));
            }
            (p_gas[r], rate[r], margin[r], outflow[r]) = (p, 0.0, f64::INFINITY, 0.0);
            (target[r], excess[r], supply[r]) = (f64::INFINITY, 0.0, 0.0);
        }
        let (hydrate_moles, gas_moles) = methane(&mass, &clusters, &roots);
        start_methane.get_or_insert(hydrate_moles + gas_moles);
        // 2. Moving menisci; the margin of the others.
        active.clear();
        let mut nearest = (f64::INFINITY, f64::NAN);
        // Whether a meniscus is driven past its threshold by more than the hold tolerance (not
        // only held at it, nor nudged by a rebalanced lattice).
        let mut driven = false;
        for &t in &front.throats {
            let t = t as usize;
            let (a, b) = network.throat_pores(t);
            let (g_end, i) = if gas[a] { (a, b) } else { (b, a) };
            let r = clusters.sets.find(g_end);
            let shortfall = throats.entry[t] - (p_gas[r] - p0 - u[i]);
            if r == tracked && shortfall < nearest.0 {
                nearest = (shortfall, p0 + u[i]);
            }
            // At its threshold to within HOLD_FRACTION, a meniscus moves (or is held).
            driven |= shortfall < -HOLD_FRACTION * throats.entry[t];
            if shortfall <= HOLD_FRACTION * throats.entry[t] {
                active.push((t, i, r, throats.conductance[t] / ell[t]));
            } else {
                margin[r] = margin[r].min(shortfall);
            }
        }
        let largest_u = (0..n).filter(|&i| !gas[i]).map(|i| u[i].abs()).fold(0.0, f64::max);
        let volume_total: f64 = roots.iter().map(|&r| clusters.volume[r]).sum();
        let mean = roots.iter().map(|&r| p_gas[r] * clusters.volume[r]).sum::<f64>() / volume_total;
        peak_overpressure = peak_overpressure.max(mean - p0);
        records.push(DissociationRecord {
            time,
            tracked_gas_pressure: p_gas[tracked],
            adjacent_water_pressure: nearest.1,
            mean_gas_pressure: mean,
            tracked_gas_moles: clusters.moles[tracked],
            gas_moles,
            hydrate_moles,
            largest_water_overpressure: largest_u,
            open_springs,
            gas_pores: gas.iter().filter(|&&g| g).count(),
        });
        // 3. Dissociation rates from the pressures at the start of the step.
        for (k, &h) in params.hydrate_pores.iter().enumerate() {
            let r = clusters.sets.find(h);
            crystal_rate[k] = if mass[h] > 0.0 {
                let f = eos.fugacity(temperature, p_gas[r])?;
                kinetics.dissociation_rate(temperature, mass[h], f_eq, f)?
            } else {
                0.0
            };
            rate[r] += crystal_rate[k];
        }
        let pressure_rate = |r: usize, rate: &[f64]| {
            p_gas[r]
                * (rate[r] * moles_per_kg / clusters.moles[r]
                    - rate[r] * space_per_kg / clusters.volume[r])
        };
        let tracked_moving = active.iter().any(|a| a.2 == tracked);
        if tracked_was_moving && !tracked_moving {
            let rise = pressure_rate(tracked, &rate);
            if rise > 0.0 {
                buildup_times.push((p_eq - p_gas[tracked]) / rise);
            }
        }
        tracked_was_moving = tracked_moving;
        // At rest: no dissociation, the water relaxed, and no meniscus driven (one held at its
        // threshold without gas supply stays).
        let water_at_rest = controls.stop_when_dissociated || largest_change <= RELAXED;
        if !driven && water_at_rest && roots.iter().all(|&r| rate[r] == 0.0) {
            finished = true;
            break;
        }
        if time >= controls.duration {
            break;
        }
        if steps >= controls.max_steps {
            return Err(Error::Stability(StabilityError::Diverged {
                step: steps,
                time,
                reason: format!("not finished within {} steps", controls.max_steps),
            }));
        }
        // 4. The step. A cluster with moving menisci is held at the lowest of their
        // thresholds, p* (the quasi-static limit of the report's stick–slip menisci): in a step
        // of length Δt they sweep the volume that brings it back to p* after the step's
        // dissociation, V*(Δt) = (n + ṅΔt) v(p*) − (V + V̇Δt) = excess + supply·Δt, but never more
        // than their full flow Q Δt, Q = Σ g (p_g − p_w); the flows are scaled by
        // θ = min(1, V*/(QΔt)).
        for &(t, i, r, g) in &active {
            outflow[r] += g * (p_gas[r] - p0 - u[i]);
            target[r] = target[r].min(p0 + u[i] + throats.entry[t]);
        }
        for &r in roots.iter().filter(|&&r| outflow[r] > 0.0) {
            let v = eos.state(temperature, target[r])?.molar_volume;
            excess[r] = clusters.moles[r] * v - clusters.volume[r];
            supply[r] = rate[r] * (moles_per_kg * v - space_per_kg);
        }
        let mut dt = (STEP_GROWTH * last_dt).min(controls.max_step).min(controls.duration - time);
        for &r in &roots {
            let rise = pressure_rate(r, &rate);
            if rise > 0.0 {
                dt = dt.min(PRESSURE_FRACTION * p_gas[r] / rise);
            }
            if rise > 0.0 && outflow[r] == 0.0 {
                let floor = APPROACH_FLOOR * p_gas[r];
                if margin[r].is_finite() {
                    dt = dt.min((APPROACH_FRACTION * margin[r]).max(floor) / rise);
                }
                // Close to P_eq the share in step 7 holds the cluster below it instead.
                if p_cap - p_gas[r] > floor {
                    dt = dt.min(APPROACH_FRACTION * (p_cap - p_gas[r]) / rise);
                }
            }
            // Far above p* the menisci move at full flow and the gas pressure of the step's
            // start is used: they add at most VOLUME_FRACTION to the volume.
            if outflow[r] > 0.0 && excess[r] > VOLUME_FRACTION * clusters.volume[r] {
                dt = dt.min(VOLUME_FRACTION * clusters.volume[r] / outflow[r]);
            }
        }
        // A meniscus arrives no later than the step's end: the smallest Δt at which its share
        // q/Q of min(V*(Δt), QΔt) reaches its throat's water volume.
        for &(t, i, r, g) in &active {
            let q = g * (p_gas[r] - p0 - u[i]);
            let need = throats.area[t] * ell[t] * outflow[r] / q;
            let full = need / outflow[r];
            let arrival = if excess[r] + supply[r] * full >= need {
                full
            } else if supply[r] > 0.0 {
                (need - excess[r]) / supply[r]
            } else {
                f64::INFINITY
            };
            dt = dt.min(arrival);
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Stability(StabilityError::Diverged {
                step: steps,
                time,
                reason: format!("time step {dt} s"),
            }));
        }
        for &r in roots.iter().filter(|&&r| outflow[r] > 0.0) {
            share[r] = ((excess[r] + supply[r] * dt) / (outflow[r] * dt)).clamp(0.0, 1.0);
        }
        // 5. Backward-Euler water pressures with the moving menisci as sources.
        let unknown = |i: usize, gas: &[bool]| !gas[i] && !fixed[i];
        if couplings_stale {
            direct.forget();
            couplings_stale = false;
        }
        extra_d.iter_mut().for_each(|d| *d = 0.0);
        extra_b.iter_mut().for_each(|b| *b = 0.0);
        for &(_, i, r, g) in &active {
            extra_d[i] += share[r] * g;
            extra_b[i] += share[r] * g * (p_gas[r] - p0);
        }
        let mut scale = 0.0;
        for i in 0..n {
            if unknown(i, &gas) {
                let s = storage[i] / dt;
                diagonal[i] = s + water_sum[i] + extra_d[i];
                rhs[i] = s * u[i] + extra_b[i];
                scale += rhs[i].abs();
            } else {
                diagonal[i] = 1.0;
                rhs[i] = u[i];
            }
        }
        largest_change = 0.0;
        u_start.copy_from_slice(&u);
        if scale > 0.0 {
            // The factorisation of the last invasion's couplings preconditions the steps until
            // the next one (only Δt, θ and the storage diagonal change); refactorised when that
            // does not converge.
            solution.copy_from_slice(&u);
            let reused = direct.resolve(
                &diagonal,
                &rhs,
                &mut solution,
                SOLVE_RELATIVE_TOLERANCE * scale,
                SOLVE_BALANCE_TOLERANCE * scale,
            );
            if !reused {
                solution.copy_from_slice(&rhs);
                direct.solve(
                    steps,
                    &diagonal,
                    |t| {
                        let (a, b) = network.throat_pores(t);
                        if unknown(a, &gas) && unknown(b, &gas) {
                            throats.water_conductance[t]
                        } else {
                            0.0
                        }
                    },
                    &mut solution,
                )?;
            }
            for i in (0..n).filter(|&i| unknown(i, &gas)) {
                largest_change = largest_change.max((solution[i] - u[i]).abs());
                u[i] = solution[i];
            }
        }
        highest = roots.iter().map(|&r| p_gas[r] - p0).fold(highest, f64::max);
        let slack = 1e-6 * highest.max(1.0);
        if let Some(i) =
            (0..n).find(|&i| unknown(i, &gas) && !(-slack..=highest + slack).contains(&u[i]))
        {
            return Err(Error::Stability(StabilityError::Diverged {
                step: steps,
                time,
                reason: format!(
                    "water overpressure {:e} Pa in pore {i} left [0, {highest:e}] Pa \
                     (maximum principle)",
                    u[i]
                ),
            }));
        }
        // 6. Menisci advance; the gas they push out joins their cluster's volume.
        arrived.clear();
        for &(t, i, r, g) in &active {
            let q = (share[r] * g * (p_gas[r] - p0 - u[i])).max(0.0);
            let swept = (q * dt).min(throats.area[t] * ell[t]);
            ell[t] -= swept / throats.area[t];
            clusters.volume[r] += swept;
            if ell[t] <= ARRIVAL_SNAP * network.length(t) {
                let (a, b) = network.throat_pores(t);
                arrived.push((t, i, if a == i { b } else { a }, u_start[i]));
            }
        }
        // 7. Dissociation over the step, held at or below (1 − margin) P_eq per cluster: the
        // mass each crystal would lose, summed per cluster in `rate` …
        for &r in &roots {
            rate[r] = 0.0;
        }
        for (k, &h) in params.hydrate_pores.iter().enumerate() {
            dissociated[k] = (crystal_rate[k] * dt).min(mass[h]);
            rate[clusters.sets.find(h)] += dissociated[k];
        }
        // … and the share of it each cluster may take: 1 unless that would pass P_eq, else the
        // largest share that keeps it below (bisection). (θ is no longer needed.)
        for &r in &roots {
            let (n0, v0, dm) = (clusters.moles[r], clusters.volume[r], rate[r]);
            let pressure_after = |s: f64| {
                eos.pressure(
                    temperature,
                    (v0 + s * dm * space_per_kg) / (n0 + s * dm * moles_per_kg),
                )
            };
            share[r] = 1.0;
            if dm > 0.0 && pressure_after(1.0)? > p_cap {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if pressure_after(mid)? > p_cap { hi = mid } else { lo = mid }
                }
                share[r] = lo;
            }
        }
        for (k, &h) in params.hydrate_pores.iter().enumerate() {
            let r = clusters.sets.find(h);
            let dm = dissociated[k] * share[r];
            mass[h] -= dm;
            clusters.moles[r] += dm * moles_per_kg;
            clusters.volume[r] += dm * space_per_kg;
        }
        time += dt;
        steps += 1;
        last_dt = dt;
        // 8. Invasions: the water pore becomes gas and joins (and merges) the clusters around.
        arrived.sort_unstable_by_key(|a| a.0);
        let mut invaded_now = false;
        for &(t, i, g_end, u_before) in &arrived {
            if gas[i] {
                continue;
            }
            let r = clusters.sets.find(g_end);
            snapped_volume += throats.area[t] * ell[t];
            clusters.volume[r] += throats.area[t] * ell[t] + network.volume(i);
            ell[t] = 0.0;
            gas[i] = true;
            u[i] = 0.0;
            // The pore's water is pushed into its water neighbours at once (by conductance):
            // the pressure peak that then dissipates (t_p).
            let around: f64 = network
                .neighbours(i)
                .filter(|&(_, j)| !gas[j])
                .map(|(s, _)| throats.water_conductance[s])
                .sum();
            if around > 0.0 {
                for (s, j) in network.neighbours(i).filter(|&(_, j)| !gas[j] && !fixed[j]) {
                    u[j] += network.volume(i) * throats.water_conductance[s] / around / storage[j];
                    highest = highest.max(u[j]);
                }
            } else {
                stranded_water += network.volume(i);
            }
            let mut root = clusters.merge(r, i);
            for (s, j) in network.neighbours(i) {
                if gas[j] {
                    front.remove(s);
                    root = clusters.merge(root, j);
                } else {
                    ell[s] = network.length(s);
                    front.insert(s);
                }
                water_sum[j] = water_sum_of(network, &throats.water_conductance, j, &gas);
            }
            events.push(DissociationEvent {
                time,
                pore: i,
                throat: t,
                gas_pressure: p_gas[r],
                water_pressure: p0 + u_before,
                aperture: apertures[t],
            });
            breakthrough |= fixed[i];
            invaded_now = true;
        }
        if invaded_now {
            couplings_stale = true;
            last_dt = first_step;
        }
        // 9. The grains balanced against the pore pressures; the apertures follow.
        if let Some(mechanics) = mechanics.as_deref_mut() {
            // Each cluster's pressure once (merged clusters live on at one of the step's roots;
            // the other keeps no moles).
            for &r in roots.iter().filter(|&&r| clusters.moles[r] > 0.0) {
                p_gas[r] = eos.pressure(temperature, clusters.volume[r] / clusters.moles[r])?;
            }
            for i in 0..n {
                excess_now[i] = if gas[i] { p_gas[clusters.sets.find(i)] - p0 } else { u[i] };
            }
            let moved = excess_now
                .iter()
                .zip(&balanced_at)
                .map(|(now, then)| (now - then).abs())
                .fold(0.0, f64::max);
            if invaded_now || moved > MECHANICS_PRESSURE_CHANGE * smallest_entry {
                let solve = mechanics.solve(steps, &excess_now)?;
                balanced_at.copy_from_slice(&excess_now);
                mechanics_solves += 1;
                mechanics_residual = mechanics_residual.max(solve.balance_residual);
                open_springs = solve.open;
                apertures = flow_apertures(network, &lattice_start, mechanics.apertures());
                throats.update(network, &apertures, params.viscosity);
                for (i, sum) in water_sum.iter_mut().enumerate() {
                    *sum = water_sum_of(network, &throats.water_conductance, i, &gas);
                }
                couplings_stale = true;
            }
        }
        if breakthrough {
            break;
        }
    }
    let (hydrate_moles, gas_moles) = methane(&mass, &clusters, &roots);
    let mut pressure: Vec<f64> = u.iter().map(|&x| p0 + x).collect();
    for i in (0..n).filter(|&i| gas[i]) {
        let r = clusters.sets.find(i);
        pressure[i] = eos.pressure(temperature, clusters.volume[r] / clusters.moles[r])?;
    }
    Ok(Dissociation {
        records,
        events,
        gas,
        pressure,
        equilibrium_pressure: p_eq,
        highest_equilibrium_ratio: highest_ratio,
        peak_mean_overpressure: peak_overpressure,
        methane: (start_methane.unwrap_or(0.0), hydrate_moles + gas_moles),
        buildup_times,
        breakthrough,
        finished,
        time,
        steps,
        factorisations: direct.factorisations,
        solver_iterations: direct.reuse_iterations,
        snapped_volume,
        stranded_water,
        mechanics_solves,
        mechanics_residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Injection, SquareLattice};
    use hydrate_kinetics::Kwon2006;
    use seep_core::eos::IdealGas;

    /// A `size`² lattice with a = r̄/β = 1 µm / … and a 3×3 block of hydrate at the centre.
    fn setup(size: usize, disorder: f64, beta: f64) -> (Network, DissociationParameters) {
        let a = 1e-6;
        let lattice = SquareLattice {
            size,
            pore_size: a,
            mean_aperture: a / beta,
            disorder,
            surface_tension: 0.07,
            injection: Injection::Centre,
        };
        let net = partially_drained(&lattice.build(5).unwrap(), 1e3).unwrap();
        let c = size / 2;
        let hydrate_pores = (c - 1..=c + 1)
            .flat_map(|j| (c - 1..=c + 1).map(move |i| lattice.pore(i, j)))
            .collect();
        let params = DissociationParameters {
            viscosity: 1e-3,
            boundary_pressure: 2.58e6,
            initial_temperature: 273.65,
            temperature_step: 1.5,
            compressibility: a / 0.07,
            hydrate_pores,
            hydrate_fraction: 0.8,
            initial_gas_fraction: 0.1,
        };
        (net, params)
    }

    fn physics(eos: &IdealGas) -> DissociationPhysics<'_> {
        DissociationPhysics { kinetics: KimBishnoi::CLARKE_BISHNOI_2001, eos, curve: &Kwon2006 }
    }

    const CONTROLS: DissociationControls = DissociationControls {
        duration: 200.0,
        max_step: 1.0,
        max_steps: 100_000,
        stop_when_dissociated: false,
    };

    #[test]
    fn fig95_setting_stays_below_equilibrium_within_the_capillary_bounds() {
        // Fig 95: λ = 0.1, ΔT = 1.5 K, a = r̄ = 1 µm (30² here): gas invades by capillarity,
        // p_g < P_eq at every step (V10), methane is conserved, and the mean overpressure lies
        // between 2γ/((1+λ) r̄) = 127.3 kPa and 2γ/((1−λ) r̄) = 155.6 kPa.
        let (net, params) = setup(30, 0.1, 1.0);
        let eos = IdealGas::methane();
        let run = dissociate(&net, &params, physics(&eos), CONTROLS).unwrap();
        assert!(run.events.len() >= 2, "{} events", run.events.len());
        assert!(!run.breakthrough);
        assert!(run.highest_equilibrium_ratio < 1.0, "{}", run.highest_equilibrium_ratio);
        for r in &run.records {
            assert!(r.tracked_gas_pressure < run.equilibrium_pressure);
        }
        assert!(run.methane_imbalance() < 1e-9, "{:e}", run.methane_imbalance());
        let (low, high) = (2.0 * 0.07 / (1.1 * 1e-6), 2.0 * 0.07 / (0.9 * 1e-6));
        let p_ex = run.peak_mean_overpressure;
        assert!(p_ex > low && p_ex < high, "p_ex = {p_ex} Pa outside [{low}, {high}]");
        // The timescales (L690): dissociation builds pressure over seconds, an invasion's water
        // peak dissipates within microseconds.
        let t_p = run.relaxation_times(1.0);
        assert!(!t_p.is_empty() && !run.buildup_times.is_empty());
        let longest_t_p = t_p.iter().copied().fold(0.0, f64::max);
        let shortest_t_d = run.buildup_times.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(shortest_t_d / longest_t_p > 1e4, "t_d {shortest_t_d} s, t_p {longest_t_p} s");
        // The invaded pore's water went to its neighbours: a water peak after each event.
        let first = run.records.iter().find(|r| r.time >= run.events[0].time).unwrap();
        assert!(first.largest_water_overpressure > 1e3, "{}", first.largest_water_overpressure);
    }

    #[test]
    fn thresholds_above_equilibrium_hold_the_gas_just_below_it() {
        // r̄ = a/30: entry pressures ≈ 4.2 MPa, above P_eq(2 °C) − p0 ≈ 0.5 MPa, so nothing
        // invades and the gas approaches P_eq from below (self-preservation), never reaching it.
        let (net, params) = setup(12, 0.1, 30.0);
        let eos = IdealGas::methane();
        let run = dissociate(&net, &params, physics(&eos), CONTROLS).unwrap();
        assert!(run.events.is_empty());
        assert!(run.highest_equilibrium_ratio < 1.0);
        assert!(run.highest_equilibrium_ratio > 0.999, "{}", run.highest_equilibrium_ratio);
        assert!(run.methane_imbalance() < 1e-9);
    }

    fn deforming(
        size: usize,
        beta: f64,
        modulus: f64,
    ) -> Result<(Dissociation, Dissociation), Error> {
        let (net, params) = setup(size, 0.05, beta);
        let lattice = SquareLattice {
            size,
            pore_size: 1e-6,
            mean_aperture: 1e-6 / beta,
            disorder: 0.05,
            surface_tension: 0.07,
            injection: Injection::Centre,
        };
        let mut mechanics = LatticeMechanics::new(
            &lattice,
            &net,
            crate::MechanicsParameters {
                constrained_modulus: modulus,
                prestrain: 0.01,
                cohesion: crate::DEFAULT_COHESION,
                confinement: crate::Confinement::RigidBox,
            },
        )?;
        let eos = IdealGas::methane();
        let mut p = params.clone();
        p.temperature_step = 10.0;
        let soft = dissociate_deforming(&net, &p, physics(&eos), CONTROLS, Some(&mut mechanics))?;
        let rigid = dissociate(&net, &p, physics(&eos), CONTROLS)?;
        Ok((soft, rigid))
    }

    #[test]
    fn a_deforming_lattice_stays_balanced_and_opens_the_pressurised_throats() {
        // Fig 97's grains (E* = 1.85 GPa, ε0 = 0.01) at β = 10: every balance converges, the
        // methane is conserved, p_g < P_eq, and the gas pressure opens the throats around the
        // clusters, so gas invades at a lower pressure than on the rigid lattice.
        let (soft, rigid) = deforming(20, 10.0, 1.85e9).unwrap();
        assert!(soft.mechanics_solves >= soft.events.len() && soft.mechanics_solves > 0);
        assert!(soft.mechanics_residual < 1e-10, "{}", soft.mechanics_residual);
        assert!(soft.methane_imbalance() < 1e-9);
        assert!(soft.highest_equilibrium_ratio < 1.0);
        assert!(!soft.events.is_empty());
        assert!(
            soft.peak_mean_overpressure < rigid.peak_mean_overpressure,
            "{} against rigid {}",
            soft.peak_mean_overpressure,
            rigid.peak_mean_overpressure
        );
        assert_eq!(rigid.mechanics_solves, 0);
    }

    #[test]
    fn very_stiff_grains_give_the_rigid_run() {
        // E* = 10⁶ GPa: apertures move by ≈ 10⁻¹⁰ of themselves; the invasions are the rigid
        // run's, pore for pore.
        let (soft, rigid) = deforming(16, 1.0, 1e15).unwrap();
        let pores = |d: &Dissociation| d.events.iter().map(|e| e.pore).collect::<Vec<_>>();
        assert!(!rigid.events.is_empty());
        assert_eq!(pores(&soft), pores(&rigid));
        let gap = (soft.peak_mean_overpressure / rigid.peak_mean_overpressure - 1.0).abs();
        assert!(gap < 1e-6, "{gap:e}");
    }

    #[test]
    fn the_same_run_gives_the_same_bits() {
        let (net, params) = setup(16, 0.2, 1.0);
        let eos = IdealGas::methane();
        let a = dissociate(&net, &params, physics(&eos), CONTROLS).unwrap();
        let b = dissociate(&net, &params, physics(&eos), CONTROLS).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn the_partially_drained_boundary_narrows_only_its_throats() {
        let (net, _) = setup(8, 0.1, 1.0);
        let wide = SquareLattice {
            size: 8,
            pore_size: 1e-6,
            mean_aperture: 1e-6,
            disorder: 0.1,
            surface_tension: 0.07,
            injection: Injection::Centre,
        }
        .build(5)
        .unwrap();
        for t in 0..net.throat_count() {
            let (a, b) = net.throat_pores(t);
            let ratio = wide.permeability(t) / net.permeability(t);
            let expected = if net.is_outlet(a) || net.is_outlet(b) { 1e3 } else { 1.0 };
            assert!((ratio / expected - 1.0).abs() < 1e-12, "throat {t}: {ratio}");
            assert!((wide.area(t) / net.area(t) / expected - 1.0).abs() < 1e-12);
        }
        assert!(partially_drained(&net, 0.5).is_err());
    }

    #[test]
    fn bad_input_is_an_error_naming_it() {
        let (net, params) = setup(8, 0.1, 1.0);
        let eos = IdealGas::methane();
        let run = |p: &DissociationParameters, c: DissociationControls| {
            dissociate(&net, p, physics(&eos), c).unwrap_err().to_string()
        };
        let mut p = params.clone();
        p.hydrate_pores.push(10_000);
        assert!(run(&p, CONTROLS).contains("hydrate_pores"), "{}", run(&p, CONTROLS));
        let mut p = params.clone();
        p.hydrate_pores.push(params.hydrate_pores[0]);
        assert!(run(&p, CONTROLS).contains("twice"));
        let mut p = params.clone();
        p.hydrate_pores = vec![0];
        assert!(run(&p, CONTROLS).contains("outlet"));
        let mut p = params.clone();
        p.initial_gas_fraction = 0.5;
        assert!(run(&p, CONTROLS).contains("initial_gas_fraction"));
        let mut p = params.clone();
        p.temperature_step = f64::NAN;
        assert!(run(&p, CONTROLS).contains("temperature_step"));
        let c = DissociationControls { duration: -1.0, ..CONTROLS };
        assert!(run(&params, c).contains("duration"));
        let c = DissociationControls { max_steps: 5, ..CONTROLS };
        assert!(run(&params, c).contains("5 steps"));
    }
}
