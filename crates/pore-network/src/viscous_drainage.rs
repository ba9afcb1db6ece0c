//! Viscous drainage (SPEC §3.4 item 2; Holtzman & Juanes 2010, L578–590): inviscid gas at a
//! uniform pressure p_g displaces water whose pore pressures evolve as
//!
//! ```text
//! p_i(t+Δt) = p_i(t) + Σ_j q_j Δt / (c_t V_i),   q_j = (A k/μ)(p_j − p_i)/ℓ_j,   c_t = a/γ (Eq 45)
//! ```
//!
//! with ℓ = throat length between water pores. A meniscus from a gas pore advances when
//! p_g − p_i > 2γ/r and then ℓ ← ℓ − (q/A)Δt; the water pore is invaded when ℓ reaches 0.
//! Outlet pores are held at p0 (drained boundary). Choices where the report is silent (see
//! `docs/pore-network.md`): the injection rate Q is kept on average — p_g is the smallest
//! pressure that drives at least Q through the moving menisci, and whenever the injected volume
//! runs ahead of Q·t every meniscus is held (p_g at the lowest threshold) while the water relaxes.

use crate::arrival_model::{ArrivalModel, model_root};
use crate::deformed_throats::{Throats, flow_apertures, water_sum_of};
use crate::drainage_checkpoint::{
    CheckpointSolver, DRAINAGE_CHECKPOINT_FORMAT, DRAINAGE_CHECKPOINT_VERSION, DrainageCheckpoint,
    network_fingerprint, settings,
};
use crate::front::Front;
use crate::implicit_pressure::ImplicitPressure;
use crate::pressure_cg::ConjugateGradient;
use crate::{Error, LatticeMechanics, Network};
use seep_core::StabilityError;
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};

/// The physical parameters of a drainage run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrainageParameters {
    /// Water viscosity μ [Pa·s].
    pub viscosity: f64,
    /// Mean volumetric gas injection rate Q [m³/s].
    pub injection_rate: f64,
    /// Drained-boundary (and initial) water pressure p0 [Pa].
    pub boundary_pressure: f64,
    /// Effective compressibility c_t = a/γ (Eq 45) [1/Pa].
    pub compressibility: f64,
}

impl DrainageParameters {
    /// Checked parameters.
    pub fn new(
        viscosity: f64,
        injection_rate: f64,
        boundary_pressure: f64,
        compressibility: f64,
    ) -> Result<Self, Error> {
        Ok(DrainageParameters {
            viscosity: require("viscosity", viscosity, "Pa·s", Allowed::POSITIVE)?,
            injection_rate: require("injection_rate", injection_rate, "m³/s", Allowed::POSITIVE)?,
            boundary_pressure: require(
                "boundary_pressure",
                boundary_pressure,
                "Pa",
                Allowed::FINITE,
            )?,
            compressibility: require(
                "compressibility",
                compressibility,
                "1/Pa",
                Allowed::POSITIVE,
            )?,
        })
    }

    /// Parameters for an L×L lattice of pore size a from the capillary number Ca = μv/γ, with v
    /// the injection rate over the boundary's lateral area 4·(2aL)·(2a) (perimeter × one pore
    /// spacing of thickness), and c_t = a/γ.
    pub fn from_capillary_number(
        capillary_number: f64,
        size: usize,
        pore_size: f64,
        surface_tension: f64,
        viscosity: f64,
        boundary_pressure: f64,
    ) -> Result<Self, Error> {
        let ca = require("capillary_number", capillary_number, "-", Allowed::POSITIVE)?;
        let c_t = capillary_core::effective_compressibility(pore_size, surface_tension)?;
        let area = 4.0 * (2.0 * pore_size * size as f64) * (2.0 * pore_size);
        let q = ca * surface_tension / require("viscosity", viscosity, "Pa·s", Allowed::POSITIVE)?
            * area;
        DrainageParameters::new(viscosity, q, boundary_pressure, c_t)
    }
}

/// How the water pressure is advanced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PressureScheme {
    /// Forward Euler at `step_fraction` × the stability limit Δt_lim = min_i c_t V_i / Σ_j G_ij
    /// (G = Ak/(μℓ) over the pore's water throats and moving menisci; Gershgorin bound, the
    /// exact limit on a uniform lattice).
    Explicit {
        /// Multiple of the stability limit used for each step [-].
        step_fraction: f64,
    },
    /// Backward Euler (solver from [`DrainageControls::linear_solver`]); each step ends at the
    /// first meniscus arrival located with the backward-Euler flows, or at `max_step`.
    Implicit {
        /// The largest step [s].
        max_step: f64,
    },
}

/// The linear solver of the implicit update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearSolver {
    /// The default: [`LinearSolver::Cholesky`] up to [`AUTOMATIC_CHOLESKY_PORES`] pores,
    /// [`LinearSolver::ConjugateGradient`] above (measured crossover: L ≈ 50–70 on a lattice),
    /// turning to Cholesky for the rest of the run if CG averages more than 30 iterations per
    /// solve (low Ca).
    Automatic,
    /// Warm-started conjugate gradients with a MIC(0) preconditioner (a step changes the
    /// pressures little, so few iterations are needed).
    ConjugateGradient,
    /// faer sparse Cholesky on one thread: the symbolic factorisation is computed once per run,
    /// the numeric one once per step, and the step's further arrival-search solves (a changed
    /// diagonal) run CG preconditioned by it, factorising again only if that does not converge.
    Cholesky,
}

/// A deforming run balances the lattice again once a pore pressure has moved by this fraction
/// of the smallest entry pressure since the last balance (and after every invasion) [-].
const MECHANICS_PRESSURE_CHANGE: f64 = 1e-3;
/// [`LinearSolver::Automatic`] factorises networks up to this many pores.
pub const AUTOMATIC_CHOLESKY_PORES: usize = 2500;
/// [`LinearSolver::Automatic`] turns from CG to Cholesky for the rest of a run once CG has
/// averaged more than this many iterations per solve (the storage term is weak: low Ca, long
/// steps). Measured break-even: a numeric factorisation costs ≈ 30 iterations at 10⁴ pores.
const AUTOMATIC_SWITCH_ITERATIONS: usize = 30;
/// … judged after this many solves.
const AUTOMATIC_SWITCH_SOLVES: usize = 20;

/// Whether the explicit stability limit is enforced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LimitPolicy {
    /// Refuse a step above `allowed_fraction` × the limit.
    Enforce,
    /// Take the step anyway (to show the blow-up; the run stops with [`seep_core::StabilityError::Diverged`]).
    Unchecked,
}

/// Numerical controls of a drainage run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrainageControls {
    /// The pressure scheme.
    pub scheme: PressureScheme,
    /// Enforce the explicit limit or not.
    pub limit_policy: LimitPolicy,
    /// The largest allowed multiple of the explicit stability limit [-].
    pub allowed_fraction: f64,
    /// Stop after this many invaded pores (breakthrough always stops).
    pub max_invasions: usize,
    /// Give up (error) after this many steps.
    pub max_steps: usize,
    /// The linear solver of [`PressureScheme::Implicit`] (unused by the explicit update).
    pub linear_solver: LinearSolver,
}

impl DrainageControls {
    /// Explicit steps at 0.9 × the limit, enforced, until breakthrough.
    pub const EXPLICIT: DrainageControls = DrainageControls {
        scheme: PressureScheme::Explicit { step_fraction: 0.9 },
        limit_policy: LimitPolicy::Enforce,
        allowed_fraction: 1.0,
        max_invasions: usize::MAX,
        max_steps: 50_000_000,
        linear_solver: LinearSolver::Automatic,
    };
}

/// One invaded pore of a drainage run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DrainageEvent {
    /// 1-based invasion number.
    pub step: usize,
    /// The pore invaded.
    pub pore: usize,
    /// The throat its meniscus came through.
    pub throat: usize,
    /// Time of invasion [s].
    pub time: f64,
    /// Gas pressure at that moment [Pa].
    pub gas_pressure: f64,
    /// Water pressure of the pore just before it was invaded [Pa].
    pub water_pressure: f64,
    /// The throat's aperture when it was invaded (deformed on a deformable lattice) [m]; NaN
    /// in checkpoints written before this field existed.
    #[serde(default = "not_recorded")]
    pub aperture: f64,
}

fn not_recorded() -> f64 {
    f64::NAN
}

/// Volumes of the run, for the mass balance [m³].
///
/// Two independent balances: the water one, `injected = outflow + stored +
/// removed_with_invaded_pores` (what the menisci pushed into the water went out, was stored or
/// left with invaded pores), and the gas one, [`DrainageVolumes::gas_volume`] = the throat
/// volume swept by the menisci ([`Drainage::swept_throat_volume`], from the meniscus positions).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DrainageVolumes {
    /// Water displaced by the moving menisci through the pressure update, Σ q Δt [m³].
    pub injected: f64,
    /// Throat volume taken at once when the implicit scheme's arrival search stops (at most
    /// 1e-8 of the arriving throat, `drain`): gas injected whose displaced water is not routed
    /// through the pressure update, so it is not in `injected` [m³].
    pub arrival_slivers: f64,
    /// Water that left through the fixed-pressure pores [m³].
    pub outflow: f64,
    /// Water stored by compressibility in water pores, Σ c_t V (p − p0) [m³].
    pub stored: f64,
    /// Stored water removed with pores when they were invaded [m³].
    pub removed_with_invaded_pores: f64,
}

impl DrainageVolumes {
    /// Gas injected: meniscus displacement plus arrival slivers [m³].
    pub fn gas_volume(&self) -> f64 {
        self.injected + self.arrival_slivers
    }
    /// Water balance |injected − outflow − stored − removed| / injected [-].
    pub fn relative_imbalance(&self) -> f64 {
        (self.injected - self.outflow - self.stored - self.removed_with_invaded_pores).abs()
            / self.injected.max(f64::MIN_POSITIVE)
    }
}

/// The result of [`drain`].
#[derive(Debug, Clone, PartialEq)]
pub struct Drainage {
    /// Invaded pores in order.
    pub events: Vec<DrainageEvent>,
    /// Whether a fixed-pressure (outlet) pore was invaded.
    pub breakthrough: bool,
    /// Final pore pressures (gas pores at the gas pressure): the pressure halo [Pa].
    pub pressure: Vec<f64>,
    /// Final gas occupancy per pore.
    pub gas: Vec<bool>,
    /// Final gas pressure [Pa].
    pub gas_pressure: f64,
    /// Simulated time [s].
    pub time: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Smallest explicit stability limit met [s].
    pub min_stability_limit: f64,
    /// Mass-balance volumes.
    pub volumes: DrainageVolumes,
    /// Throat volume behind the menisci at the end, Σ_t A_t (length_t − ℓ_t) over the throats
    /// with a gas end: the gas balance's independent side [m³].
    pub swept_throat_volume: f64,
    /// Numeric factorisations done by the implicit scheme with [`LinearSolver::Cholesky`], all
    /// on one symbolic factorisation (0 otherwise).
    pub factorisations: usize,
    /// Linear solves done by the implicit scheme: one per step plus the extra ones that locate
    /// meniscus arrivals (`drain`).
    pub linear_solves: usize,
    /// Conjugate-gradient iterations over the run: [`LinearSolver::ConjugateGradient`]'s, or
    /// [`LinearSolver::Cholesky`]'s in the arrival searches, preconditioned by the step's
    /// factorisation (linear solves − factorisations of them).
    pub solver_iterations: usize,
    /// Balances of the deformable lattice ([`drain_deforming`]; 0 on a rigid network).
    pub mechanics_solves: usize,
    /// The largest force-balance residual ‖R‖∞/S of those balances, S the force scale of
    /// `MechanicsSolve::balance_residual` [-].
    pub mechanics_residual: f64,
}

/// The implicit update's linear solver.
enum ImplicitSolver {
    Direct(Box<ImplicitPressure>),
    Iterative(Box<ConjugateGradient>),
}

/// CG stops when Σ|residual| ≤ this × Σ|rhs| over the water pores (the pressures' accuracy) …
const CG_RELATIVE_TOLERANCE: f64 = 1e-9;
/// … and |Σ residual| ≤ this × Σ|rhs|: the water balance of a step is off by exactly
/// Σ residual × Δt.
const CG_BALANCE_TOLERANCE: f64 = 1e-14;
/// An arrival is located when |ln φ| ≤ this: the sliver left is at most this fraction of the
/// throat [-]. (1e-10 asked more of φ than pressures solved to `CG_RELATIVE_TOLERANCE` give:
/// the last secant moves chased solver noise.)
const ARRIVAL_TOLERANCE: f64 = 1e-8;
/// The inexact arrival search: a trial solve stops at Σ|residual| ≤ `SEARCH_TOLERANCE_GAIN` ×
/// (last |ln φ|)² × Σ|rhs|, within [`CG_RELATIVE_TOLERANCE`, `SEARCH_LOOSEST_TOLERANCE`];
/// the first trial of a step assumes |ln φ| = `SEARCH_FIRST_MISS` (the one-pore model's
/// typical miss).
const SEARCH_TOLERANCE_GAIN: f64 = 1e-3;
const SEARCH_LOOSEST_TOLERANCE: f64 = 1e-5;
const SEARCH_FIRST_MISS: f64 = 0.3;
/// The most solves spent locating one arrival; a step that does not converge is taken as it is
/// (no arrival, ℓ shrinks) and the next step searches again.
const MAX_ARRIVAL_SEARCHES: usize = 40;
/// A loose trial bounds the arrival only when its |ln φ| exceeds this multiple of its solve's
/// relative tolerance.
const BRACKET_MARGIN: f64 = 100.0;
/// The arrival model's predictions are followed while each trial's |ln φ| is at most this
/// fraction of the last one's.
const MODEL_GAIN: f64 = 0.1;

/// Eq (one-pore model of a backward-Euler arrival): a meniscus of conductance `g` with `volume`
/// = Aℓ left, into a pore of storage S = c_t V whose water neighbours keep their old pressures,
/// has u(Δt) = (S/Δt u_o + g_tot P + R)/(S/Δt + C) and arrives when g Δt (P − u(Δt)) = volume:
/// `g B Δt² + (g S (P − u_o) − volume C) Δt − volume S = 0` with `drive` = P − u_o,
/// `b` = B = G P − R and `c` = C = g_tot + G (G, R = Σ G_j, Σ G_j u_j over the water
/// neighbours). The smallest positive root [s], or ∞ when it never arrives.
fn one_pore_arrival(g: f64, volume: f64, storage: f64, drive: f64, b: f64, c: f64) -> f64 {
    let (qa, qb, qc) = (g * b, g * storage * drive - volume * c, -volume * storage);
    if qa == 0.0 {
        return if qb > 0.0 { -qc / qb } else { f64::INFINITY };
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 || (qa < 0.0 && qb <= 0.0) {
        return f64::INFINITY;
    }
    // Both forms of the smaller positive root, chosen to avoid cancellation.
    if qb > 0.0 { 2.0 * qc / (-qb - disc.sqrt()) } else { (-qb + disc.sqrt()) / (2.0 * qa) }
}

/// Runs viscous drainage on `network` from its inlet pores (gas) with its outlet pores held at
/// p0, until breakthrough or `controls.max_invasions`.
pub fn drain(
    network: &Network,
    params: DrainageParameters,
    controls: DrainageControls,
) -> Result<Drainage, Error> {
    drain_with(network, params, controls, DrainageHooks::default())
}

/// A checkpoint callback of [`DrainageHooks`]: receives the run's state; an error from it
/// stops the run with that error.
pub type CheckpointWriter<'a> = &'a mut dyn FnMut(&DrainageCheckpoint) -> Result<(), Error>;

/// What [`drain_with`] does besides the run itself; none of it changes the run's bits.
#[derive(Default)]
pub struct DrainageHooks<'a> {
    /// Called with each invasion as it happens (a progress display).
    pub progress: Option<&'a mut dyn FnMut(&DrainageEvent)>,
    /// Every so many steps (the first number, > 0, else an error), called with the run's state
    /// before the next step; an error from it stops the run with that error. Typically
    /// [`DrainageCheckpoint::save`] to a file.
    pub checkpoint: Option<(usize, CheckpointWriter<'a>)>,
    /// Continue from this state (written by a run of the same network, parameters and
    /// controls: checked) instead of from the start.
    pub resume: Option<DrainageCheckpoint>,
}

/// [`drain`] with progress reports, periodic checkpoints and a start from a checkpoint: a run
/// resumed from any of its checkpoints ends with the same bits as the uninterrupted run.
pub fn drain_with(
    network: &Network,
    params: DrainageParameters,
    controls: DrainageControls,
    hooks: DrainageHooks,
) -> Result<Drainage, Error> {
    drain_deforming(network, params, controls, hooks, None)
}

/// [`drain_with`] on a deformable lattice (SPEC §3.4 item 3; L600–606): each step invades,
/// updates the pressures, then balances the grains against the pore pressures (gas pores at
/// p_g) — after every invasion and whenever a pore pressure has moved by more than 10⁻³ of the
/// smallest entry pressure since the last balance — and the next step uses the deformed
/// apertures (entry pressures, areas, conductances), so the invasion order follows them.
/// `mechanics` must be built on the same lattice (flow apertures: the network's times the
/// lattice's relative change since the start). Checkpoints of a deforming run are not written yet
/// (an error).
pub fn drain_deforming(
    network: &Network,
    params: DrainageParameters,
    controls: DrainageControls,
    mut hooks: DrainageHooks,
    mut mechanics: Option<&mut LatticeMechanics>,
) -> Result<Drainage, Error> {
    if mechanics.is_some() && (hooks.checkpoint.is_some() || hooks.resume.is_some()) {
        return Err(Error::field(
            "checkpoint",
            "checkpoints and resume of a deforming drainage run are not supported yet",
        ));
    }
    let p = DrainageParameters::new(
        params.viscosity,
        params.injection_rate,
        params.boundary_pressure,
        params.compressibility,
    )?;
    require("allowed_fraction", controls.allowed_fraction, "-", Allowed::POSITIVE)?;
    match controls.scheme {
        PressureScheme::Explicit { step_fraction } => {
            require("step_fraction", step_fraction, "-", Allowed::POSITIVE)?;
        }
        PressureScheme::Implicit { max_step } => {
            require("max_step", max_step, "s", Allowed::POSITIVE)?;
        }
    }
    let (n, m) = (network.pore_count(), network.throat_count());
    let (mu, c_t, p0, q_target) =
        (p.viscosity, p.compressibility, p.boundary_pressure, p.injection_rate);
    // Throat area, entry pressure, conductance Ak/μ and water–water conductance Ak/(μℓ), from
    // the apertures (the deformed ones when the lattice deforms).
    let mut throats = Throats::new(network, &network.data().throat_aperture, mu);
    // The deformable lattice: excess pressures now and at the last balance [Pa], the smallest
    // entry pressure (the scale of a change worth a new balance) [Pa], the invasions balanced.
    let (mut excess_now, mut balanced_at) = (vec![0.0; n], vec![0.0; n]);
    let smallest_entry = throats.entry.iter().copied().fold(f64::INFINITY, f64::min);
    // The lattice's apertures at the start: flow apertures follow their relative change.
    let lattice_start: Vec<f64> = mechanics.as_ref().map_or(Vec::new(), |m| m.apertures().to_vec());
    // The current flow apertures [m].
    let mut apertures = network.data().throat_aperture.clone();
    let (mut mechanics_solves, mut mechanics_residual, mut events_balanced) = (0, 0.0f64, 0);
    // Storage c_t V per pore [m³/Pa].
    let storage_capacity: Vec<f64> = (0..n).map(|i| c_t * network.volume(i)).collect();
    let mut gas = vec![false; n];
    let fixed: Vec<bool> = (0..n).map(|i| network.is_outlet(i)).collect();
    let mut pressure = vec![p0; n];
    let mut ell: Vec<f64> = network.data().throat_length.clone();
    let mut front = Front::from_throats(Vec::new(), m);
    // The throats from a free pore to a fixed one (throat, free pore, fixed pore): the
    // outflow through the drained boundary.
    let boundary_throats: Vec<(usize, usize, usize)> = (0..m)
        .filter_map(|t| {
            let (a, b) = network.throat_pores(t);
            match (fixed[a], fixed[b]) {
                (false, true) => Some((t, a, b)),
                (true, false) => Some((t, b, a)),
                _ => None,
            }
        })
        .collect();
    // The pressures at the start of a step [Pa].
    let mut old = vec![p0; n];
    for &i in &network.data().inlet {
        gas[i] = true;
    }
    // Σ G over each pore's water neighbours (kept up to date as pores are invaded).
    let mut water_sum: Vec<f64> =
        (0..n).map(|i| water_sum_of(network, &throats.water_conductance, i, &gas)).collect();
    for &i in &network.data().inlet {
        for (t, j) in network.neighbours(i) {
            if !gas[j] {
                front.insert(t);
            }
        }
    }
    let solver_choice = match controls.linear_solver {
        LinearSolver::Automatic if n <= AUTOMATIC_CHOLESKY_PORES => LinearSolver::Cholesky,
        LinearSolver::Automatic => LinearSolver::ConjugateGradient,
        chosen => chosen,
    };
    let mut implicit = match (controls.scheme, solver_choice) {
        (PressureScheme::Implicit { .. }, LinearSolver::Cholesky) => {
            Some(ImplicitSolver::Direct(Box::new(ImplicitPressure::new(network)?)))
        }
        (PressureScheme::Implicit { .. }, _) => {
            Some(ImplicitSolver::Iterative(Box::new(ConjugateGradient::new(network))))
        }
        (PressureScheme::Explicit { .. }, _) => None,
    };
    let (mut base_d, mut base_b, mut diagonal, mut rhs, mut solution) =
        (vec![0.0; n], vec![0.0; n], vec![1.0; n], vec![0.0; n], vec![0.0; n]);
    // The arrival search's trial before the last (for the warm start's extrapolation).
    let mut earlier_solution = vec![0.0; n];
    // The step's reduced model of its solves (`arrival_model`), a δ = u(Δt) − u(t) buffer and
    // one for K δ.
    let (mut model, mut delta, mut product) = (ArrivalModel::new(n), vec![0.0; n], vec![0.0; n]);
    let mut linear_solves = 0;
    let (mut cg_iterations, mut switch_to_cholesky) = (0, false);
    let mut arrival_located = false;
    let mut last_slope = 1.0f64;
    let mut volumes = DrainageVolumes::default();
    let (mut time, mut steps, mut p_gas, mut p_high) = (0.0f64, 0usize, p0, p0);
    let mut events = Vec::new();
    let mut breakthrough = false;
    let mut min_limit = f64::INFINITY;
    // Per-step work arrays.
    let mut active: Vec<(usize, usize, f64)> = Vec::new(); // (throat, water pore, G/ℓ-conductance)
    let mut flows: Vec<f64> = Vec::new();
    let mut inflow = vec![0.0; n];
    let mut diag_extra = vec![0.0; n];
    let water_end = |t: usize, gas: &[bool]| {
        let (a, b) = network.throat_pores(t);
        if gas[a] { b } else { a }
    };
    if let Some((every, _)) = &hooks.checkpoint {
        require("checkpoint interval", *every as f64, "steps", Allowed::POSITIVE)?;
    }
    let run_settings = settings(&params, &controls);
    if let Some(c) = hooks.resume.take() {
        c.check(network, &run_settings)?;
        // The solver this run built gets the checkpoint's counters; a Cholesky checkpoint of
        // an automatic run taken after its switch from CG replaces the CG it built.
        let automatic = controls.linear_solver == LinearSolver::Automatic;
        match (c.solver, &mut implicit) {
            (CheckpointSolver::None, None) => {}
            (
                CheckpointSolver::ConjugateGradient { iterations, solves },
                Some(ImplicitSolver::Iterative(cg)),
            ) => (cg.iterations, cg.solves) = (iterations, solves),
            (CheckpointSolver::Cholesky { factorisations, reuse_iterations }, Some(solver))
                if automatic || matches!(solver, ImplicitSolver::Direct(_)) =>
            {
                if let ImplicitSolver::Iterative(_) = solver {
                    *solver = ImplicitSolver::Direct(Box::new(ImplicitPressure::new(network)?));
                }
                if let ImplicitSolver::Direct(direct) = solver {
                    (direct.factorisations, direct.reuse_iterations) =
                        (factorisations, reuse_iterations);
                }
            }
            (solver, _) => {
                return Err(Error::File {
                    path: "checkpoint".into(),
                    reason: format!(
                        "its solver {solver:?} does not fit this run's scheme and linear solver"
                    ),
                });
            }
        }
        (gas, pressure, ell) = (c.gas, c.pressure, c.meniscus_length);
        front = Front::from_throats(c.front, m);
        water_sum =
            (0..n).map(|i| water_sum_of(network, &throats.water_conductance, i, &gas)).collect();
        (volumes, time, steps, p_gas, p_high) =
            (c.volumes, c.time, c.steps, c.gas_pressure, c.highest_gas_pressure);
        events = c.events;
        min_limit = c.min_stability_limit.unwrap_or(f64::INFINITY);
        (linear_solves, cg_iterations, last_slope) =
            (c.linear_solves, c.replaced_solver_iterations, c.arrival_slope);
    }
    let first_step = steps;
    while !breakthrough && events.len() < controls.max_invasions {
        if front.throats.is_empty() {
            break;
        }
        if let Some((every, write)) = hooks.checkpoint.as_mut()
            && steps > first_step
            && steps % *every == 0
        {
            write(&DrainageCheckpoint {
                format: DRAINAGE_CHECKPOINT_FORMAT.into(),
                version: DRAINAGE_CHECKPOINT_VERSION,
                network: network_fingerprint(network),
                settings: run_settings.clone(),
                gas: gas.clone(),
                pressure: pressure.clone(),
                meniscus_length: ell.clone(),
                front: front.throats.clone(),
                volumes,
                time,
                steps,
                gas_pressure: p_gas,
                highest_gas_pressure: p_high,
                events: events.clone(),
                min_stability_limit: Some(min_limit).filter(|l| l.is_finite()),
                linear_solves,
                replaced_solver_iterations: cg_iterations,
                solver: match &implicit {
                    None => CheckpointSolver::None,
                    Some(ImplicitSolver::Iterative(cg)) => CheckpointSolver::ConjugateGradient {
                        iterations: cg.iterations,
                        solves: cg.solves,
                    },
                    Some(ImplicitSolver::Direct(d)) => CheckpointSolver::Cholesky {
                        factorisations: d.factorisations,
                        reuse_iterations: d.reuse_iterations,
                    },
                },
                arrival_slope: last_slope,
            })?;
        }
        if steps >= controls.max_steps {
            return Err(Error::Stability(StabilityError::Diverged {
                step: steps,
                time,
                reason: format!("no breakthrough within {} steps", controls.max_steps),
            }));
        }
        // 1. Gas pressure and moving menisci.
        let mut candidates: Vec<(f64, usize, usize, f64)> = front
            .throats
            .iter()
            .map(|&t| {
                let t = t as usize;
                let i = water_end(t, &gas);
                (pressure[i] + throats.entry[t], t, i, throats.conductance[t] / ell[t])
            })
            .collect();
        let ahead = volumes.gas_volume() - q_target * time;
        active.clear();
        let mut idle = f64::INFINITY;
        // When even at the lowest threshold the moving menisci carry more than Q, the explicit
        // update alternates moving and holding; its small-step limit moves every active meniscus
        // for the fraction θ = Q / (their flow at the threshold) of the time [-].
        let mut duty: Option<f64> = None;
        if ahead > 1e-12 * volumes.gas_volume().max(f64::MIN_POSITIVE) {
            p_gas = candidates.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
            idle = ahead / q_target;
        } else {
            candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let (mut sum_g, mut sum_gp) = (0.0, 0.0);
            let mut count = candidates.len();
            p_gas = candidates[0].0;
            for (k, c) in candidates.iter().enumerate() {
                sum_g += c.3;
                sum_gp += c.3 * pressure[c.2];
                let at_threshold = sum_g * c.0 - sum_gp;
                if at_threshold >= q_target {
                    p_gas = c.0;
                    count = k + 1;
                    duty = Some(q_target / at_threshold);
                    break;
                }
                let solved = (q_target + sum_gp) / sum_g;
                if candidates.get(k + 1).is_none_or(|next| solved <= next.0) {
                    p_gas = solved;
                    count = k + 1;
                    break;
                }
            }
            active.extend(candidates[..count].iter().map(|c| (c.1, c.2, c.3)));
        }
        p_high = p_high.max(p_gas);
        // 2. Step size: explicit limit, next meniscus arrival, idle time.
        diag_extra.iter_mut().for_each(|d| *d = 0.0);
        for &(_, i, g) in &active {
            diag_extra[i] += g;
        }
        let mut arrival = f64::INFINITY;
        for &(t, i, g) in &active {
            let q = g * (p_gas - pressure[i]);
            if q > 0.0 {
                arrival = arrival.min(ell[t] * throats.area[t] / q);
            }
        }
        let mut limit = f64::INFINITY;
        for i in (0..n).filter(|&i| !gas[i] && !fixed[i]) {
            let g = water_sum[i] + diag_extra[i];
            if g > 0.0 {
                limit = limit.min(storage_capacity[i] / g);
            }
        }
        min_limit = min_limit.min(limit);
        let dt = match controls.scheme {
            PressureScheme::Explicit { step_fraction } => {
                if controls.limit_policy == LimitPolicy::Enforce
                    && step_fraction > controls.allowed_fraction
                {
                    return Err(Error::Stability(StabilityError::StepAboveLimit {
                        step: steps,
                        dt: step_fraction * limit,
                        limit,
                        fraction: controls.allowed_fraction,
                    }));
                }
                (step_fraction * limit).min(arrival).min(idle)
            }
            PressureScheme::Implicit { max_step } => {
                // Start the arrival search from the one-pore backward-Euler model.
                let mut model = f64::INFINITY;
                for &(t, i, g) in &active {
                    let volume = ell[t] * throats.area[t];
                    let drive = p_gas - p0;
                    let g = duty.unwrap_or(1.0) * g;
                    model = model.min(if fixed[i] {
                        volume / (g * drive)
                    } else {
                        let (mut sum_g, mut sum_gu) = (0.0, 0.0);
                        for (u, j) in network.neighbours(i).filter(|&(_, j)| !gas[j]) {
                            sum_g += throats.water_conductance[u];
                            sum_gu += throats.water_conductance[u] * (pressure[j] - p0);
                        }
                        one_pore_arrival(
                            g,
                            volume,
                            storage_capacity[i],
                            drive - (pressure[i] - p0),
                            sum_g * drive - sum_gu,
                            duty.unwrap_or(1.0) * diag_extra[i] + sum_g,
                        )
                    });
                }
                max_step.min(if model.is_finite() { model } else { arrival }).min(idle)
            }
        };
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Stability(StabilityError::Diverged {
                step: steps,
                time,
                reason: format!("time step {dt} s"),
            }));
        }
        // 3. Pressure update.
        old.copy_from_slice(&pressure);
        let mut dt = dt;
        match implicit.as_mut() {
            None => {
                inflow.iter_mut().for_each(|f| *f = 0.0);
                for (t, &g) in throats.water_conductance.iter().enumerate() {
                    let (a, b) = network.throat_pores(t);
                    if !gas[a] && !gas[b] {
                        let q = g * (old[b] - old[a]);
                        inflow[a] += q;
                        inflow[b] -= q;
                    }
                }
                flows.clear();
                for &(_, i, g) in &active {
                    let q = g * (p_gas - old[i]);
                    flows.push(q);
                    inflow[i] += q;
                }
                for i in (0..n).filter(|&i| !gas[i]) {
                    if fixed[i] {
                        volumes.outflow += inflow[i] * dt;
                    } else {
                        pressure[i] = old[i] + inflow[i] * dt / storage_capacity[i];
                    }
                }
            }
            Some(solver) => {
                // Rows in u = p − p0 (so round-off does not scale with p0), storage apart:
                // (c_t V/Δt + base_d) u_i − Σ_j G u_j = c_t V/Δt u_i(t) + base_b.
                // Fixed pores stay at p0, so in u their couplings add nothing to the right side.
                let unknown = |i: usize| !gas[i] && !fixed[i];
                for i in 0..n {
                    base_b[i] = 0.0;
                    base_d[i] = if unknown(i) { diag_extra[i] + water_sum[i] } else { 0.0 };
                }
                // Held at the threshold (`duty`), the menisci move the fraction θ of the time:
                // conductance θ g, the explicit update's move/hold alternation in its small-step
                // limit (the flows stay ≤ g (p_g − p_i), so the maximum principle holds).
                let theta = duty.unwrap_or(1.0);
                for &(_, i, g) in &active {
                    if unknown(i) {
                        base_d[i] -= (1.0 - theta) * g;
                        base_b[i] += theta * g * (p_gas - p0);
                    }
                }
                let coupling = |t: usize| {
                    let (a, b) = network.throat_pores(t);
                    if unknown(a) && unknown(b) { throats.water_conductance[t] } else { 0.0 }
                };
                match solver {
                    ImplicitSolver::Iterative(cg) => cg.set_couplings(coupling),
                    ImplicitSolver::Direct(direct) => direct.forget(),
                }
                for i in 0..n {
                    solution[i] = old[i] - p0;
                }
                // The arrival model of this step: f = b − K u(t) and the short-step direction
                // (`delta` holds K u(t) first).
                // K x: the CG's matrix with base_d as diagonal (0 on the known rows, which
                // have no couplings), or throat by throat for the direct solver.
                let apply_k = |x: &[f64], kx: &mut [f64]| match &*solver {
                    ImplicitSolver::Iterative(cg) => {
                        cg.multiply(&base_d, x, kx);
                    }
                    ImplicitSolver::Direct(_) => {
                        for i in 0..n {
                            kx[i] = if unknown(i) { base_d[i] * x[i] } else { 0.0 };
                        }
                        for t in 0..m {
                            let c = coupling(t);
                            if c != 0.0 {
                                let (a, b) = network.throat_pores(t);
                                kx[a] -= c * x[b];
                                kx[b] -= c * x[a];
                            }
                        }
                    }
                };
                apply_k(&solution, &mut delta);
                model.reset(|storage, drive| {
                    for i in 0..n {
                        let known = !unknown(i);
                        storage[i] = if known { 0.0 } else { storage_capacity[i] };
                        drive[i] = if known { 0.0 } else { base_b[i] - delta[i] };
                    }
                });
                model.add_short_step_direction(&mut delta, &mut product, apply_k);
                let mut cap = match controls.scheme {
                    PressureScheme::Implicit { max_step } => max_step.min(idle),
                    PressureScheme::Explicit { .. } => dt,
                };
                // φ(Δt) = max over the moving menisci of the throat fraction swept in Δt,
                // θ g (p_g − p_i) Δt/(A ℓ), with u = p − p0 of the free pores from `u`.
                let swept_fraction = |dt: f64, u: &dyn Fn(usize) -> f64| {
                    active
                        .iter()
                        .map(|&(t, i, g)| {
                            let u = if fixed[i] { 0.0 } else { u(i) };
                            theta * g * (p_gas - p0 - u) * dt / (throats.area[t] * ell[t])
                        })
                        .fold(0.0f64, f64::max)
                };
                let (mut previous, mut below, mut above): (Option<(f64, f64)>, _, _) =
                    (None, None::<(f64, f64)>, None::<(f64, f64)>);
                let mut searches = 0;
                let mut trusted = true;
                arrival_located = false;
                // Inexact search: a trial Δt only has to tell where the arrival is, so its solve
                // stops at a tolerance that shrinks with the last |ln φ|; the solve whose pressures
                // are kept (the step's end) is always redone to `CG_RELATIVE_TOLERANCE`.
                let (mut tight, mut miss) = (false, SEARCH_FIRST_MISS);
                // The Δt of `solution` and of `earlier_solution` within this search.
                let (mut solved_at, mut earlier_at): (Option<f64>, Option<f64>) = (None, None);
                loop {
                    // Warm start: from the third trial on, the solution extrapolated linearly in
                    // Δt from the last two trials (Δt moves by ≲ 1 % there).
                    if let Some(at) = solved_at.filter(|&at| at != dt) {
                        let weight = earlier_at.map_or(0.0, |before| (dt - at) / (at - before));
                        let weight = if weight.is_finite() { weight } else { 0.0 };
                        for (x, earlier) in solution.iter_mut().zip(earlier_solution.iter_mut()) {
                            let last = *x;
                            // With weight 0 (the second trial) the last step's `earlier` is not
                            // read, so a step never depends on the one before through it.
                            if weight != 0.0 {
                                *x = last + weight * (last - *earlier);
                            }
                            *earlier = last;
                        }
                        earlier_at = Some(at);
                    }
                    let relative = if tight {
                        CG_RELATIVE_TOLERANCE
                    } else {
                        (SEARCH_TOLERANCE_GAIN * miss * miss)
                            .clamp(CG_RELATIVE_TOLERANCE, SEARCH_LOOSEST_TOLERANCE)
                    };
                    let (mut scale, per_step) = (0.0, 1.0 / dt);
                    for i in 0..n {
                        if unknown(i) {
                            let storage = storage_capacity[i] * per_step;
                            diagonal[i] = storage + base_d[i];
                            rhs[i] = storage * (old[i] - p0) + base_b[i];
                            scale += rhs[i].abs();
                        } else {
                            diagonal[i] = 1.0;
                            rhs[i] = old[i] - p0;
                        }
                    }
                    match solver {
                        ImplicitSolver::Direct(direct) => {
                            // Later solves of the search change only the diagonal: the
                            // step's factorisation preconditions them.
                            let reused = direct.resolve(
                                &diagonal,
                                &rhs,
                                &mut solution,
                                relative * scale,
                                CG_BALANCE_TOLERANCE * scale,
                            );
                            if !reused {
                                solution.copy_from_slice(&rhs);
                                direct.solve(steps, &diagonal, coupling, &mut solution)?;
                            }
                        }
                        ImplicitSolver::Iterative(cg) => {
                            cg.solve(
                                steps,
                                &diagonal,
                                &rhs,
                                &mut solution,
                                relative * scale,
                                CG_BALANCE_TOLERANCE * scale,
                            )?;
                            switch_to_cholesky = controls.linear_solver == LinearSolver::Automatic
                                && cg.solves >= AUTOMATIC_SWITCH_SOLVES
                                && cg.iterations > AUTOMATIC_SWITCH_ITERATIONS * cg.solves;
                            if switch_to_cholesky {
                                cg_iterations += cg.iterations;
                            }
                        }
                    }
                    if switch_to_cholesky {
                        *solver = ImplicitSolver::Direct(Box::new(ImplicitPressure::new(network)?));
                        switch_to_cholesky = false;
                    }
                    linear_solves += 1;
                    solved_at = Some(dt);
                    searches += 1;
                    let exact = tight || relative <= CG_RELATIVE_TOLERANCE;
                    if active.is_empty() {
                        if exact {
                            break;
                        }
                        tight = true;
                        continue;
                    }
                    let phi = swept_fraction(dt, &|i| solution[i]);
                    let (x, y) = (dt.ln(), phi.ln());
                    // Every way out of the search keeps this solve: refine it first.
                    let given_up = searches >= MAX_ARRIVAL_SEARCHES || !y.is_finite();
                    if (y.abs() <= ARRIVAL_TOLERANCE || given_up) && !exact {
                        tight = true;
                        continue;
                    }
                    if y.abs() <= ARRIVAL_TOLERANCE {
                        arrival_located = true;
                        break;
                    }
                    if y < 0.0 && dt >= cap && searches < MAX_ARRIVAL_SEARCHES {
                        // No arrival within the cap. If the flows have collapsed (menisci into
                        // water cut off from the outlet, which fills up to p_g), p_g must be
                        // re-chosen for the rate Q: halve the step until they carry ≥ Q/2.
                        let carried: f64 = active
                            .iter()
                            .map(|&(_, i, g)| {
                                let u = if fixed[i] { 0.0 } else { solution[i] };
                                theta * g * (p_gas - p0 - u)
                            })
                            .sum();
                        if carried >= 0.5 * q_target {
                            if !exact {
                                tight = true;
                                continue;
                            }
                            break;
                        }
                        cap = 0.5 * dt;
                        (dt, previous, below, above, tight) = (cap, None, None, None, false);
                        continue;
                    }
                    if given_up {
                        break;
                    }
                    // A bracket end must have the right sign: a loose solve's ln φ is trusted
                    // only well above its tolerance (its error is of the order of `relative`).
                    if exact || y.abs() > BRACKET_MARGIN * relative {
                        if y < 0.0 {
                            below = Some((x, y));
                        } else {
                            above = Some((x, y));
                        }
                    }
                    // The first move uses the last arrival's slope d ln φ/d ln Δt (1 at first).
                    let slope = match previous
                        .map(|(xp, yp): (f64, f64)| (y - yp) / (x - xp))
                        .filter(|s| s.is_finite() && *s > 0.0)
                    {
                        Some(s) => {
                            last_slope = s.clamp(0.05, 2.0);
                            s
                        }
                        None => last_slope,
                    };
                    let mut next = x - y / slope;
                    // Better: where the step's reduced model of its solves puts the arrival.
                    for i in 0..n {
                        delta[i] = if unknown(i) { solution[i] - (old[i] - p0) } else { 0.0 };
                    }
                    model.add_solved(&delta, 1.0 / dt, &mut product);
                    let model_y = |x: f64| {
                        let dt = x.exp();
                        let c = model.coefficients(1.0 / dt)?;
                        Some(swept_fraction(dt, &|i| old[i] - p0 + model.change(&c, i)).ln())
                    };
                    // The model's trials must gain at least MODEL_GAIN each, or the step's
                    // search goes on without it (a model built on loose solves can settle on a
                    // wrong root).
                    trusted &= previous.is_none_or(|(_, yp)| y.abs() <= MODEL_GAIN * yp.abs());
                    if trusted && let Some(root) = model_root(model_y, x, next) {
                        next = root;
                    }
                    if let (Some(lo), Some(hi)) = (below, above)
                        && !(next > lo.0 && next < hi.0)
                    {
                        next = 0.5 * (lo.0 + hi.0);
                    }
                    previous = Some((x, y));
                    dt = next.exp().min(cap);
                    (tight, miss) = (false, y.abs().min(1.0));
                }
                for i in (0..n).filter(|&i| unknown(i)) {
                    pressure[i] = solution[i] + p0;
                }
                for &(t, inner, outer) in &boundary_throats {
                    if !gas[inner] && !gas[outer] {
                        volumes.outflow +=
                            throats.water_conductance[t] * (pressure[inner] - old[outer]) * dt;
                    }
                }
                flows.clear();
                for &(_, i, g) in &active {
                    let q = theta * g * (p_gas - if fixed[i] { old[i] } else { pressure[i] });
                    flows.push(q);
                    if fixed[i] {
                        volumes.outflow += q * dt;
                    }
                }
            }
        }
        // 4. Divergence: the maximum principle bounds every water pressure. Backward Euler keeps
        // it exactly (M-matrix), so for it the check only guards the iterative solve, whose
        // pressures are accurate to its tolerance, not to round-off.
        let relative_slack = if implicit.is_some() { 1e-6 } else { 1e-9 };
        let slack = relative_slack * (p_high - p0).abs().max(1.0);
        if let Some(i) = (0..n)
            .find(|&i| !gas[i] && !(p0.min(p_gas) - slack..=p_high + slack).contains(&pressure[i]))
        {
            return Err(Error::Stability(StabilityError::Diverged {
                step: steps,
                time,
                reason: format!(
                    "water pressure {:e} Pa in pore {i} left [{p0:e}, {p_high:e}] Pa (maximum principle)",
                    pressure[i]
                ),
            }));
        }
        // 5. Menisci advance; arrivals invade.
        let mut arrived = Vec::new();
        let (mut swept_most, mut first) = (f64::NEG_INFINITY, usize::MAX);
        for (&(t, i, _), &q) in active.iter().zip(&flows) {
            let swept = q * dt / (throats.area[t] * ell[t]);
            if swept > swept_most {
                (swept_most, first) = (swept, t);
            }
            volumes.injected += q * dt;
            ell[t] -= q * dt / throats.area[t];
            if ell[t] <= 1e-9 * network.length(t) {
                arrived.push((t, i));
            }
        }
        // A located arrival leaves at most ARRIVAL_TOLERANCE of the arriving throat: it is taken
        // at once and booked apart from the water balance (its water bypasses the update).
        if arrival_located && first != usize::MAX && ell[first] > 0.0 {
            volumes.arrival_slivers += ell[first] * throats.area[first];
            ell[first] = 0.0;
            arrived.push((first, water_end(first, &gas)));
        }
        time += dt;
        steps += 1;
        arrived.sort_unstable_by_key(|&(t, _)| t);
        for (t, i) in arrived {
            if gas[i] {
                continue;
            }
            gas[i] = true;
            volumes.removed_with_invaded_pores += storage_capacity[i] * (pressure[i] - p0);
            let event = DrainageEvent {
                step: events.len() + 1,
                pore: i,
                throat: t,
                time,
                gas_pressure: p_gas,
                water_pressure: pressure[i],
                aperture: apertures[t],
            };
            if let Some(progress) = hooks.progress.as_mut() {
                progress(&event);
            }
            events.push(event);
            pressure[i] = p_gas;
            for (_, j) in network.neighbours(i) {
                water_sum[j] = water_sum_of(network, &throats.water_conductance, j, &gas);
            }
            for (u, j) in network.neighbours(i) {
                if gas[j] {
                    front.remove(u);
                } else {
                    ell[u] = network.length(u);
                    front.insert(u);
                }
            }
            if fixed[i] {
                breakthrough = true;
            }
        }
        // 6. The grains balanced against the pore pressures; the apertures follow.
        if let Some(mechanics) = mechanics.as_deref_mut() {
            for i in 0..n {
                excess_now[i] = if gas[i] { p_gas - p0 } else { pressure[i] - p0 };
            }
            let moved = excess_now
                .iter()
                .zip(&balanced_at)
                .map(|(now, then)| (now - then).abs())
                .fold(0.0, f64::max);
            if events.len() > events_balanced || moved > MECHANICS_PRESSURE_CHANGE * smallest_entry
            {
                let solve = mechanics.solve(steps, &excess_now)?;
                balanced_at.copy_from_slice(&excess_now);
                events_balanced = events.len();
                mechanics_solves += 1;
                mechanics_residual = mechanics_residual.max(solve.balance_residual);
                apertures = flow_apertures(network, &lattice_start, mechanics.apertures());
                throats.update(network, &apertures, mu);
                for (i, sum) in water_sum.iter_mut().enumerate() {
                    *sum = water_sum_of(network, &throats.water_conductance, i, &gas);
                }
            }
        }
    }
    volumes.stored = (0..n)
        .filter(|&i| !gas[i] && !fixed[i])
        .map(|i| storage_capacity[i] * (pressure[i] - p0))
        .sum();
    for i in (0..n).filter(|&i| gas[i]) {
        pressure[i] = p_gas;
    }
    let swept_throat_volume = (0..m)
        .filter(|&t| {
            let (a, b) = network.throat_pores(t);
            gas[a] || gas[b]
        })
        .map(|t| throats.area[t] * (network.length(t) - ell[t]))
        .sum();
    Ok(Drainage {
        events,
        breakthrough,
        pressure,
        gas,
        gas_pressure: p_gas,
        time,
        steps,
        min_stability_limit: min_limit,
        volumes,
        swept_throat_volume,
        factorisations: match &implicit {
            Some(ImplicitSolver::Direct(direct)) => direct.factorisations,
            _ => 0,
        },
        linear_solves,
        solver_iterations: cg_iterations
            + match &implicit {
                Some(ImplicitSolver::Iterative(cg)) => cg.iterations,
                Some(ImplicitSolver::Direct(direct)) => direct.reuse_iterations,
                None => 0,
            },
        mechanics_solves,
        mechanics_residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Confinement, DEFAULT_COHESION, Injection, MechanicsParameters, SquareLattice};

    /// A centre-injected L = 21 lattice at Ca* = 10 (λ = 0.3) and its deformable lattice.
    fn deformable(modulus: f64, prestrain: f64) -> (Network, LatticeMechanics, DrainageParameters) {
        let (size, lambda) = (21, 0.3);
        let lattice = SquareLattice::report(size, lambda, Injection::Centre);
        let net = lattice.build(3).unwrap();
        let mechanics = LatticeMechanics::new(
            &lattice,
            &net,
            MechanicsParameters {
                constrained_modulus: modulus,
                prestrain,
                cohesion: DEFAULT_COHESION,
                confinement: Confinement::RigidBox,
            },
        )
        .unwrap();
        let ca = 10.0 * lambda / (1.0 - lambda * lambda) / size as f64;
        let params =
            DrainageParameters::from_capillary_number(ca, size, 0.1e-6, 0.07, 1e-3, 0.0).unwrap();
        (net, mechanics, params)
    }

    const IMPLICIT: DrainageControls = DrainageControls {
        scheme: PressureScheme::Implicit { max_step: 1.0 },
        ..DrainageControls::EXPLICIT
    };

    #[test]
    fn very_stiff_grains_drain_like_the_rigid_lattice() {
        let (net, mut mechanics, params) = deformable(1e15, 0.05);
        let rigid = drain(&net, params, IMPLICIT).unwrap();
        let soft =
            drain_deforming(&net, params, IMPLICIT, DrainageHooks::default(), Some(&mut mechanics))
                .unwrap();
        let pores = |d: &Drainage| d.events.iter().map(|e| e.pore).collect::<Vec<_>>();
        assert_eq!(pores(&soft), pores(&rigid));
        assert!(soft.mechanics_solves >= soft.events.len());
        assert_eq!(rigid.mechanics_solves, 0);
    }

    #[test]
    fn soft_grains_open_throats_and_change_the_invasion() {
        // E* = 1 GPa, ε0 = 5e-3 (N_f = 0.033): the balances converge, springs around the gas go
        // into tension, and the invasion departs from the rigid one.
        let (net, mut mechanics, params) = deformable(1e9, 5e-3);
        let rigid = drain(&net, params, IMPLICIT).unwrap();
        let soft =
            drain_deforming(&net, params, IMPLICIT, DrainageHooks::default(), Some(&mut mechanics))
                .unwrap();
        assert!(soft.breakthrough);
        assert!(soft.mechanics_residual <= 1e-10, "{}", soft.mechanics_residual);
        assert!(mechanics.open_count() > 0);
        let opened = (0..net.throat_count())
            .filter(|&t| mechanics.apertures()[t] > net.aperture(t) * (1.0 + 1e-3))
            .count();
        assert!(opened > 0);
        assert_ne!(soft.gas, rigid.gas);
        // A deforming run does not checkpoint yet: an error, not a silent run.
        let mut write = |_: &DrainageCheckpoint| Ok(());
        let hooks =
            DrainageHooks { checkpoint: Some((10, &mut write)), ..DrainageHooks::default() };
        let e = drain_deforming(&net, params, IMPLICIT, hooks, Some(&mut mechanics)).unwrap_err();
        assert!(e.to_string().contains("checkpoint"), "{e}");
    }

    /// The quadratic's root against the model evaluated directly: g Δt (P − u(Δt)) = volume.
    #[test]
    fn one_pore_arrival_solves_the_one_pore_model() {
        let (g, storage, p, u_o) = (2e-19, 1.4e-27, 1.2e6, 3e5);
        for (sum_g, sum_gu) in [(0.0, 0.0), (6e-19, 6e-19 * 2e5), (6e-19, 6e-19 * 1.5e6)] {
            for volume in [1e-24, 3e-21, 1e-19] {
                let dt =
                    one_pore_arrival(g, volume, storage, p - u_o, sum_g * p - sum_gu, g + sum_g);
                let swept = |dt: f64| {
                    let s = storage / dt;
                    g * dt * (p - (s * u_o + g * p + sum_gu) / (s + g + sum_g))
                };
                if dt.is_finite() {
                    assert!(dt > 0.0 && (swept(dt) / volume - 1.0).abs() < 1e-12, "{dt:e}");
                } else {
                    // A closed pore filling up to p_g, or neighbours above p_g: the swept
                    // volume stays bounded below this throat's.
                    assert!((-300..0).all(|k| swept(10f64.powf(k as f64 / 10.0)) < volume));
                }
            }
        }
        // Flow that dies out before the throat is swept (steady flow 0): never arrives.
        assert!(one_pore_arrival(g, 1.0, storage, p - u_o, 0.0, g).is_infinite());
    }
}
