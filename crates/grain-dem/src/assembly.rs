//! The assembly of grains, walls and contacts, advanced in time by velocity Verlet with forces
//! computed in parallel and summed in a fixed order (same bits on any number of threads).

use crate::contact_model::{ContactForce, Kinematics};
use crate::neighbour_list::{NeighbourList, PairForce};
use crate::network_limit::{WarmStart, estimate};
use crate::parallel_pass::{run_chunks, with_workers_awake};
use crate::stability::{CONTACT_CHANGE, RECOMPUTE_INTERVAL, stability_limit};
use crate::{
    BondFailure, BoxWalls, ContactModel, ContactState, Controls, EnergyLedger, Error, Grains, Side,
    StabilityLimit, StepCheck, WallMotion,
};
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};

/// One chunk of grain positions, velocities, angles and spins.
type KinematicChunk<'a> =
    (usize, ((&'a mut [[f64; 2]], &'a mut [[f64; 2]]), (&'a mut [f64], &'a mut [f64])));
/// One chunk of grain forces, their dissipative parts, wall-contact histories and the bits
/// saying which of those histories are not empty, with the chunk's kinematics.
type ForceChunk<'a> = (
    usize,
    (
        ((&'a mut [[f64; 3]], &'a mut [[f64; 3]]), (&'a mut [[ContactState; 4]], &'a mut [u8])),
        KinematicParts<'a>,
    ),
);
/// Positions, velocities, angles and spins of one chunk.
type KinematicParts<'a> =
    ((&'a mut [[f64; 2]], &'a mut [[f64; 2]]), (&'a mut [f64], &'a mut [f64]));

/// What a coupled run calls after every step.
type Between<'a> = dyn FnMut(&mut Assembly) -> Result<(), Error> + 'a;
/// Stiffness and damping Ritz vectors of a network estimate.
type RitzVectors = (Vec<f64>, Vec<f64>);
/// Pairs per parallel work item; fixed so that partial sums do not depend on the thread count.
const PAIR_CHUNK: usize = 1024;
/// Grains per parallel work item.
const GRAIN_CHUNK: usize = 512;
/// Fewer grains than this run on the calling thread (rayon's wake-up costs more than it saves);
/// the chunking, and so the bits, are the same either way.
const PARALLEL_MIN_GRAINS: usize = 4096;
/// Overlap / smaller radius that counts as an instability.
const OVERLAP_LIMIT: f64 = 0.5;

/// A bond that broke: which grains, when and where (later issues draw fractures from these).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BrokenBond {
    /// Input ids of the two grains.
    pub grains: [u32; 2],
    /// Step at which it broke.
    pub step: u64,
    /// Time at which it broke [s].
    pub time: f64,
    /// Contact point [m].
    pub position: [f64; 2],
    /// Tension or shear.
    pub mode: BondFailure,
}

/// One grain–grain contact as reported to outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Storage indices of the two grains.
    pub grains: [usize; 2],
    /// Contact point [m].
    pub point: [f64; 2],
    /// Unit normal from the first grain to the second [-].
    pub normal: [f64; 2],
    /// Normal force, repulsive positive [N].
    pub normal_force: f64,
    /// Tangential force on the first grain along ẑ × normal [N].
    pub tangential_force: f64,
    /// Whether a bond joins the pair.
    pub bonded: bool,
}

/// What a call to [`Assembly::run`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Steps taken.
    pub steps: u64,
    /// Neighbour-list rebuilds during those steps.
    pub rebuilds: u64,
    /// The smallest stability limit found during the steps (at the start, and at every
    /// re-estimate of a checked run). A checked run whose step is below the
    /// arrangement-independent bound, which no network can lower, makes no network estimate and
    /// reports the bound ([`StabilityLimit::network`] is `None`).
    pub limit: StabilityLimit,
}

/// Sums of one parallel work item.
#[derive(Debug, Clone, Default)]
struct Tally {
    elastic: f64,
    damping: f64,
    friction: f64,
    external: f64,
    wall_force: [f64; 4],
    wall_spring: [f64; 4],
    wall_contacts: [usize; 4],
    pair_contacts: usize,
    max_overlap: f64,
    broke: Vec<(usize, BondFailure)>,
    kinetic: f64,
    rotational: f64,
    gravitational: f64,
    bad_grain: Option<usize>,
}

impl Tally {
    fn add(mut self, o: Tally) -> Tally {
        self.elastic += o.elastic;
        self.damping += o.damping;
        self.external += o.external;
        self.friction += o.friction;
        for k in 0..4 {
            self.wall_force[k] += o.wall_force[k];
            self.wall_spring[k] += o.wall_spring[k];
            self.wall_contacts[k] += o.wall_contacts[k];
        }
        self.pair_contacts += o.pair_contacts;
        self.max_overlap = self.max_overlap.max(o.max_overlap);
        self.broke.extend(o.broke);
        self.kinetic += o.kinetic;
        self.rotational += o.rotational;
        self.gravitational += o.gravitational;
        self.bad_grain = self.bad_grain.or(o.bad_grain);
        self
    }
}

/// Ledger terms of a step whose closing half kick is still to come.
#[derive(Debug, Clone, Copy)]
struct OpenStep {
    /// Work of the dissipative forces in the opening half kick (negative of it) [J].
    kick_loss: f64,
    /// Work of the external forces in the opening half kick [J].
    kick_work: f64,
    /// Work of the moving walls [J].
    wall_work: f64,
    /// The part of `wall_work` taken up by the wall dashpots [J].
    wall_dashpot_work: f64,
    /// Elastic energy after the step [J].
    elastic: f64,
    /// Friction loss of the step [J].
    friction: f64,
}

/// Sums of one chunk of a pass over the grains (kicks and drift).
#[derive(Debug, Clone, Copy, Default)]
struct GrainPass {
    /// Dissipative work taken out by the closing kick [J].
    damping: f64,
    /// External work of the closing kick [J].
    external: f64,
    kinetic: f64,
    rotational: f64,
    gravitational: f64,
    bad_grain: Option<usize>,
    /// Dissipative work taken out by the opening kick [J].
    open_loss: f64,
    /// External work of the opening kick [J].
    open_work: f64,
    /// Whether a grain has moved more than half the skin since the neighbour list was built.
    moved: bool,
    /// Whether `kinetic`, `rotational` and `gravitational` were summed.
    energies: bool,
}

impl GrainPass {
    fn add(mut self, o: GrainPass) -> GrainPass {
        self.damping += o.damping;
        self.external += o.external;
        self.kinetic += o.kinetic;
        self.rotational += o.rotational;
        self.gravitational += o.gravitational;
        self.bad_grain = self.bad_grain.or(o.bad_grain);
        self.open_loss += o.open_loss;
        self.open_work += o.open_work;
        self.moved |= o.moved;
        self
    }
}

/// What the kicks read, for all grains.
struct KickData<'a> {
    mass: &'a [f64],
    inertia: &'a [f64],
    /// 1/m and 1/I per grain [1/kg, 1/(kg·m²)].
    inverse: &'a [[f64; 2]],
    external: &'a [[f64; 2]],
    /// Positions at the last neighbour-list build [m].
    reference: &'a [[f64; 2]],
    /// (skin/2)² [m²].
    moved_limit: f64,
    dt: f64,
    gravity: f64,
}

/// What a pass over the grains reads: the kick data and the forces of the last evaluation.
struct PassContext<'a> {
    data: KickData<'a>,
    force: &'a [[f64; 3]],
    dissipative: &'a [[f64; 3]],
}

impl KickData<'_> {
    /// The part of this context for chunk `c` of `n` grains.
    fn local(&self, c: usize, n: usize) -> ChunkKick<'_> {
        let range = c * GRAIN_CHUNK..c * GRAIN_CHUNK + n;
        ChunkKick {
            mass: &self.mass[range.clone()],
            inertia: &self.inertia[range.clone()],
            inverse: &self.inverse[range.clone()],
            external: self.external.get(range.clone()),
            reference: self.reference.get(range),
            half: 0.5 * self.dt,
            dt: self.dt,
            gravity: self.gravity,
            moved_limit: self.moved_limit,
            start: c * GRAIN_CHUNK,
        }
    }
}

impl PassContext<'_> {
    /// One chunk: the closing half kick (`CLOSE`, with the kinetic and gravitational energies
    /// when `ENERGIES`), then the opening half kick and drift (`OPEN`).
    #[inline(always)]
    fn chunk<const CLOSE: bool, const OPEN: bool, const ENERGIES: bool>(
        &self,
        (c, ((xs, vs), (thetas, ws))): KinematicChunk<'_>,
    ) -> GrainPass {
        let n = xs.len();
        let local = self.data.local(c, n);
        let range = c * GRAIN_CHUNK..c * GRAIN_CHUNK + n;
        let (force, diss) = (&self.force[range.clone()], &self.dissipative[range]);
        let mut sums = KickSums::default();
        for o in 0..n {
            let grain = (&mut xs[o], &mut vs[o], &mut thetas[o], &mut ws[o]);
            local.kick::<CLOSE, OPEN, ENERGIES>(o, force[o], diss[o], grain, &mut sums);
        }
        local.finish::<OPEN>(sums, xs, vs, ws)
    }
}

/// The data of one chunk of grains that the kicks read.
struct ChunkKick<'a> {
    mass: &'a [f64],
    inertia: &'a [f64],
    inverse: &'a [[f64; 2]],
    external: Option<&'a [[f64; 2]]>,
    reference: Option<&'a [[f64; 2]]>,
    half: f64,
    dt: f64,
    gravity: f64,
    moved_limit: f64,
    /// Storage index of the chunk's first grain.
    start: usize,
}

/// Running sums of the kicks over one chunk.
#[derive(Debug, Clone, Copy, Default)]
struct KickSums {
    pass: GrainPass,
    /// Non-finite when a position or velocity after a closing kick is.
    probe: f64,
    /// Largest squared displacement since the neighbour-list build [m²].
    max_moved: f64,
}

/// Position, velocity, angle and spin of one grain.
type Kinematic<'a> = (&'a mut [f64; 2], &'a mut [f64; 2], &'a mut f64, &'a mut f64);

impl ChunkKick<'_> {
    /// Grain `o` of the chunk with force and torque `f` and its dissipative part `d`: the
    /// closing half kick (`CLOSE`, energies with `ENERGIES`), then the opening half kick and
    /// drift (`OPEN`).
    #[inline(always)]
    fn kick<const CLOSE: bool, const OPEN: bool, const ENERGIES: bool>(
        &self,
        o: usize,
        f: [f64; 3],
        d: [f64; 3],
        (x, v, theta, w): Kinematic<'_>,
        sums: &mut KickSums,
    ) {
        let (half, [im, ii]) = (self.half, self.inverse[o]);
        let t = &mut sums.pass;
        if CLOSE {
            let before = (*v, *w);
            v[0] += half * f[0] * im;
            v[1] += half * f[1] * im;
            *w += half * f[2] * ii;
            t.damping += half * kick_dissipation(d, before, (*v, *w));
            if let Some(e) = self.external.map(|e| e[o]) {
                t.external -= half * kick_dissipation([e[0], e[1], 0.0], before, (*v, *w));
            }
            sums.probe += (v[0] + v[1]) + (*w + (x[0] + x[1]));
            if ENERGIES {
                t.kinetic += 0.5 * self.mass[o] * (v[0] * v[0] + v[1] * v[1]);
                t.rotational += 0.5 * self.inertia[o] * *w * *w;
                t.gravitational += self.mass[o] * self.gravity * x[1];
            }
        }
        if OPEN {
            let before = (*v, *w);
            v[0] += half * f[0] * im;
            v[1] += half * f[1] * im;
            *w += half * f[2] * ii;
            t.open_loss += half * kick_dissipation(d, before, (*v, *w));
            if let Some(e) = self.external.map(|e| e[o]) {
                t.open_work -= half * kick_dissipation([e[0], e[1], 0.0], before, (*v, *w));
            }
            x[0] += self.dt * v[0];
            x[1] += self.dt * v[1];
            *theta += self.dt * *w;
            if let Some(r) = self.reference.map(|r| r[o]) {
                let (dx, dy) = (x[0] - r[0], x[1] - r[1]);
                let d2 = dx * dx + dy * dy;
                // A NaN is left to the next closing kick's check.
                if d2 > sums.max_moved {
                    sums.max_moved = d2;
                }
            }
        }
    }

    /// The chunk's sums, naming a non-finite grain if the probe caught one.
    fn finish<const OPEN: bool>(
        &self,
        sums: KickSums,
        xs: &[[f64; 2]],
        vs: &[[f64; 2]],
        ws: &[f64],
    ) -> GrainPass {
        let mut t = sums.pass;
        if !sums.probe.is_finite() {
            let finite = |o: usize| {
                let (x, v) = (xs[o], vs[o]);
                x[0].is_finite()
                    && x[1].is_finite()
                    && v[0].is_finite()
                    && v[1].is_finite()
                    && ws[o].is_finite()
            };
            // The first grain not finite now: the one the sum caught (non-finite values stay
            // so through the opening kick and drift) or an earlier one those made non-finite.
            t.bad_grain = (0..xs.len()).find(|&o| !finite(o)).map(|o| self.start + o);
        }
        t.moved = OPEN && (self.reference.is_none() || sums.max_moved > self.moved_limit);
        t
    }
}

/// Grains in a box with their contacts, advanced by velocity Verlet.
///
/// ```text
/// v ← v + ½δt F/m,  ω ← ω + ½δt T/I      (forces of the previous step)
/// x ← x + δt v,     θ ← θ + δt ω,  walls move
/// F, T ← contacts at the new positions with the half-step velocities (dashpots, shear increment)
/// v ← v + ½δt F/m,  ω ← ω + ½δt T/I
/// ```
///
/// ```
/// use grain_dem::{Assembly, BoxWalls, ContactModel, Controls, Grains};
/// let grains = Grains::new(2650.0, &[[0.5, 0.011]], &[0.01])?;
/// let walls = BoxWalls::open_top(0.0, 1.0, 0.0)?;
/// let model = ContactModel::new(1e7, 1e7, 0.5)?.with_damping(2000.0, 1000.0)?;
/// let mut a = Assembly::new(grains, walls, model, 9.81, Controls::new(1e-5)?)?;
/// a.run(20_000)?;
/// // At rest on the floor the wall carries the weight.
/// let weight = a.grains().mass(0) * 9.81;
/// assert!((a.walls().normal_force(grain_dem::Side::Bottom) / weight - 1.0).abs() < 1e-6);
/// # Ok::<(), grain_dem::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assembly {
    grains: Grains,
    walls: BoxWalls,
    model: ContactModel,
    gravity: f64,
    controls: Controls,
    neighbours: NeighbourList,
    wall_state: Vec<[ContactState; 4]>,
    time: f64,
    step: u64,
    ledger: EnergyLedger,
    broken: Vec<BrokenBond>,
    forces_ready: bool,
    ledger_ready: bool,
    /// Warm start of the network stability estimate.
    #[serde(default)]
    warm: WarmStart,
    /// Touching grain–grain and grain–wall contacts at the last force evaluation.
    #[serde(default)]
    touching: usize,
    /// 1/m and 1/I per grain, refreshed at the start of every run (the kicks multiply).
    #[serde(skip)]
    inverse_mass: Vec<[f64; 2]>,
    /// Per grain, bit w set when it touches wall w or has a contact history with it (after an
    /// evaluation the two agree), so the wall loop skips the other walls unread. Derived from
    /// `wall_state` and the positions (rebuilt when missing).
    #[serde(skip)]
    wall_history: Vec<u8>,
}

impl Assembly {
    /// An assembly; grains are reordered spatially (their input index is `Grains::id`).
    ///
    /// `gravity` g ≥ 0 acts along −y [m/s²]. Grains must not overlap each other deeply nor lie
    /// outside the walls.
    pub fn new(
        mut grains: Grains,
        walls: BoxWalls,
        model: ContactModel,
        gravity: f64,
        controls: Controls,
    ) -> Result<Self, Error> {
        require("gravity", gravity, "m/s²", Allowed::NON_NEGATIVE)?;
        let controls = controls.validated()?;
        if grains.is_empty() {
            return Err(Error::InvalidInput("an assembly needs at least one grain".into()));
        }
        for k in 0..grains.len() {
            let [x, y] = grains.position[k];
            let r = grains.radius[k];
            let w = walls.walls();
            let outside = (w[0].active && x - r < w[0].position - OVERLAP_LIMIT * r)
                || (w[1].active && x + r > w[1].position + OVERLAP_LIMIT * r)
                || (w[2].active && y - r < w[2].position - OVERLAP_LIMIT * r)
                || (w[3].active && y + r > w[3].position + OVERLAP_LIMIT * r);
            if outside {
                return Err(Error::InvalidInput(format!(
                    "grain {k} at ({x}, {y}) with radius {r} lies outside the walls"
                )));
            }
        }
        let (_, r_max) = grains.radius_range();
        grains.sort_spatially(2.0 * r_max + controls.skin);
        let n = grains.len();
        let mut a = Assembly {
            grains,
            walls,
            model,
            gravity,
            controls,
            neighbours: NeighbourList { skin: controls.skin, ..Default::default() },
            wall_state: vec![[ContactState::default(); 4]; n],
            time: 0.0,
            step: 0,
            ledger: EnergyLedger::default(),
            broken: Vec::new(),
            forces_ready: false,
            ledger_ready: false,
            warm: WarmStart::default(),
            touching: 0,
            inverse_mass: Vec::new(),
            wall_history: vec![0; n],
        };
        a.neighbours.rebuild(&a.grains.position, &a.grains.radius);
        let pair_overlap = a.deepest_pair_overlap();
        if pair_overlap > OVERLAP_LIMIT {
            return Err(Error::InvalidInput(format!(
                "two grains overlap by {pair_overlap} of the smaller radius (limit {OVERLAP_LIMIT})"
            )));
        }
        Ok(a)
    }

    fn deepest_pair_overlap(&self) -> f64 {
        let nl = &self.neighbours;
        (0..nl.i.len())
            .map(|p| {
                let (a, b) = (nl.i[p] as usize, nl.j[p] as usize);
                let (pa, pb) = (self.grains.position[a], self.grains.position[b]);
                let d = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt();
                let (ra, rb) = (self.grains.radius[a], self.grains.radius[b]);
                (ra + rb - d) / ra.min(rb)
            })
            .fold(0.0, f64::max)
    }

    /// The grains.
    pub fn grains(&self) -> &Grains {
        &self.grains
    }
    /// The grains, to change velocities between runs.
    pub fn grains_mut(&mut self) -> &mut Grains {
        self.forces_ready = false;
        self.ledger_ready = false;
        &mut self.grains
    }
    /// The walls.
    pub fn walls(&self) -> &BoxWalls {
        &self.walls
    }
    /// The walls, to change their motion between runs.
    pub fn walls_mut(&mut self) -> &mut BoxWalls {
        self.forces_ready = false;
        self.ledger_ready = false;
        &mut self.walls
    }
    /// The contact model.
    pub fn model(&self) -> &ContactModel {
        &self.model
    }
    /// Gravity along −y [m/s²].
    pub fn gravity(&self) -> f64 {
        self.gravity
    }
    /// The numerical controls.
    pub fn controls(&self) -> &Controls {
        &self.controls
    }
    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// The energy ledger at the last step.
    pub fn ledger(&self) -> &EnergyLedger {
        &self.ledger
    }
    /// Bonds broken so far, in the order they broke.
    pub fn broken_bonds(&self) -> &[BrokenBond] {
        &self.broken
    }
    /// Neighbour-list builds so far.
    pub fn neighbour_builds(&self) -> u64 {
        self.neighbours.builds
    }

    /// Changes the time step (checked at the next run) [s].
    pub fn set_time_step(&mut self, dt: f64) -> Result<(), Error> {
        self.controls = Controls { dt, ..self.controls }.validated()?;
        Ok(())
    }

    /// Replaces the numerical controls (the skin is kept).
    pub fn set_controls(&mut self, controls: Controls) -> Result<(), Error> {
        self.controls = Controls { skin: self.controls.skin, ..controls }.validated()?;
        Ok(())
    }

    /// Sets gravity along −y (e.g. off after settling, for a stress-controlled test) [m/s²].
    pub fn set_gravity(&mut self, gravity: f64) -> Result<(), Error> {
        self.gravity = require("gravity", gravity, "m/s²", Allowed::NON_NEGATIVE)?;
        self.forces_ready = false;
        self.ledger_ready = false;
        Ok(())
    }

    /// Replaces the contact model (e.g. friction off for a consolidation stage).
    pub fn set_model(&mut self, model: ContactModel) {
        self.model = model;
        self.forces_ready = false;
        self.ledger_ready = false;
    }

    /// Sets a constant external force on every grain (by storage index), applied from the next
    /// step on, e.g. pore-fluid pressure forces [N]. Its work enters the ledger's
    /// `external_work`, taken from the kicks where it is exact.
    pub fn set_external_forces(&mut self, forces: &[[f64; 2]]) -> Result<(), Error> {
        if forces.len() != self.grains.len() {
            return Err(Error::InvalidInput(format!(
                "external_forces has {} entries for {} grains",
                forces.len(),
                self.grains.len()
            )));
        }
        for (k, f) in forces.iter().enumerate() {
            if !(f[0].is_finite() && f[1].is_finite()) {
                return Err(Error::InvalidInput(format!(
                    "external_forces[{k}] = ({}, {}) N must be finite",
                    f[0], f[1]
                )));
            }
        }
        let g = &mut self.grains;
        for (k, f) in forces.iter().enumerate() {
            let old = g.external.get(k).copied().unwrap_or([0.0; 2]);
            g.force[k][0] += f[0] - old[0];
            g.force[k][1] += f[1] - old[1];
        }
        g.external = forces.to_vec();
        Ok(())
    }

    /// Changes the grain radii (by storage index), e.g. grains compressed by pore pressure
    /// (Eq 10), at constant mass and moment of inertia [m]. The forces are re-evaluated at once;
    /// the change of elastic energy (and any slip it causes) is work done on the grains and
    /// enters the ledger's `external_work`.
    pub fn set_radii(&mut self, radii: &[f64]) -> Result<(), Error> {
        if radii.len() != self.grains.len() {
            return Err(Error::InvalidInput(format!(
                "radii has {} entries for {} grains",
                radii.len(),
                self.grains.len()
            )));
        }
        for (k, &r) in radii.iter().enumerate() {
            let old = self.grains.radius[k];
            if !(r.is_finite() && r > 0.5 * old && r < 1.5 * old) {
                return Err(Error::InvalidInput(format!(
                    "radii[{k}] = {r} m must lie within ±50 % of the present radius {old} m"
                )));
            }
        }
        self.grains.radius = radii.to_vec();
        self.neighbours.rebuild(&self.grains.position, &self.grains.radius);
        if !(self.forces_ready && self.ledger_ready) {
            self.forces_ready = false;
            return Ok(());
        }
        let before = self.ledger.elastic;
        let tally = self.compute_forces(0.0, true)?;
        let l = &mut self.ledger;
        l.elastic = tally.elastic;
        l.friction_loss += tally.friction;
        l.external_work += tally.elastic - before + tally.friction;
        Ok(())
    }

    /// The stability limit of the assembly as it is: the current contact network's (Lanczos,
    /// warm-started from the last estimate of a run), never below the arrangement-independent
    /// bound, which is also the limit in free flight.
    pub fn stability_limit(&self) -> StabilityLimit {
        self.limit_with_vector().0
    }

    fn limit_with_vector(&self) -> (StabilityLimit, Option<RitzVectors>) {
        let parallel = self.grains.len() >= PARALLEL_MIN_GRAINS;
        let network = estimate(
            &self.grains,
            &self.neighbours,
            &self.walls,
            &self.model,
            (&self.warm.vector, &self.warm.damping_vector),
            parallel,
        );
        let limit = stability_limit(&self.grains, &self.walls, &self.model, network.as_ref());
        (limit, network.map(|e| (e.vector, e.damping_vector)))
    }

    /// Estimates the limit and keeps the Ritz vector and contact count for the next estimate.
    fn refresh_limit(&mut self) -> StabilityLimit {
        let (limit, vectors) = self.limit_with_vector();
        let (vector, damping_vector) = vectors.unwrap_or_else(|| {
            (std::mem::take(&mut self.warm.vector), std::mem::take(&mut self.warm.damping_vector))
        });
        self.warm = WarmStart {
            vector,
            damping_vector,
            contacts: limit.network_contacts,
            step: self.step,
            estimates: self.warm.estimates + 1,
        };
        limit
    }

    /// Whether the network changed enough since the last estimate to need a new one: every
    /// [`RECOMPUTE_INTERVAL`] steps, or when the contact count moved by more than
    /// [`CONTACT_CHANGE`] of max(contacts at the last estimate, N/2) (the floor keeps a sparse,
    /// collisional network from being re-estimated at every collision).
    fn limit_is_stale(&self) -> bool {
        let w = &self.warm;
        let change = self.touching.abs_diff(w.contacts) as f64;
        let scale = w.contacts.max(self.grains.len() / 2) as f64;
        self.step >= w.step + RECOMPUTE_INTERVAL || change > CONTACT_CHANGE * scale
    }

    /// Estimates of the network stability limit made so far by checked runs.
    pub fn limit_estimates(&self) -> u64 {
        self.warm.estimates
    }

    /// Bonds every pair that touches now; returns how many were bonded.
    pub fn bond_contacts(&mut self) -> Result<usize, Error> {
        if !self.model.bonds_enabled() {
            return Err(Error::InvalidInput(
                "bond strengths are zero; set them with ContactModel::with_bond_strength".into(),
            ));
        }
        let mut count = 0;
        for p in 0..self.neighbours.i.len() {
            let (a, b) = (self.neighbours.i[p] as usize, self.neighbours.j[p] as usize);
            let (pa, pb) = (self.grains.position[a], self.grains.position[b]);
            let d2 = (pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2);
            let reach = self.grains.radius[a] + self.grains.radius[b];
            if d2 <= reach * reach {
                self.neighbours.state[p].bonded = true;
                count += 1;
            }
        }
        Ok(count)
    }

    /// Grain–grain contacts that touch (or are bonded) at the last step.
    pub fn contacts(&self) -> Vec<Contact> {
        let nl = &self.neighbours;
        (0..nl.i.len())
            .filter(|&p| nl.out[p].active)
            .map(|p| {
                let (a, b) = (nl.i[p] as usize, nl.j[p] as usize);
                let (pa, pb) = (self.grains.position[a], self.grains.position[b]);
                let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
                let d = (dx * dx + dy * dy).sqrt();
                let n = [dx / d, dy / d];
                let ra = self.grains.radius[a];
                let rb = self.grains.radius[b];
                let s = ra + 0.5 * (d - ra - rb);
                Contact {
                    grains: [a, b],
                    point: [pa[0] + s * n[0], pa[1] + s * n[1]],
                    normal: n,
                    // The force on a is −F_n n + F_t t.
                    normal_force: -(nl.out[p].force[0] * n[0] + nl.out[p].force[1] * n[1]),
                    tangential_force: nl.out[p].tangential,
                    bonded: nl.state[p].bonded,
                }
            })
            .collect()
    }

    /// Number of touching grain–grain contacts at the last step.
    pub fn contact_count(&self) -> usize {
        self.neighbours.out.iter().filter(|o| o.active).count()
    }

    /// Mean coordination number 2 C / N (grain–grain contacts only) [-].
    pub fn coordination_number(&self) -> f64 {
        2.0 * self.contact_count() as f64 / self.grains.len() as f64
    }

    /// Height of the bed above the bottom wall: max(y + r) − y_bottom [m].
    pub fn bed_height(&self) -> f64 {
        let top = (0..self.grains.len())
            .map(|k| self.grains.position[k][1] + self.grains.radius[k])
            .fold(f64::NEG_INFINITY, f64::max);
        top - self.walls.walls[Side::Bottom.index()].position
    }

    /// Height of the box: top − bottom wall, or the bed height without a top wall [m].
    pub fn box_height(&self) -> f64 {
        let w = self.walls.walls();
        if w[3].active { w[3].position - w[2].position } else { self.bed_height() }
    }

    /// Porosity of the box: 1 − solid area / (width × height) [-].
    pub fn porosity(&self) -> f64 {
        1.0 - self.grains.solid_area() / (self.walls.width() * self.box_height())
    }

    /// Normal stress on the wall on `side`, compression positive [Pa].
    pub fn wall_stress(&self, side: Side) -> f64 {
        self.walls.normal_force(side) / self.walls.length(side, self.bed_height())
    }

    /// Average stress tensor of the box from the grain–grain contacts (Love–Weber),
    /// σ = (1/A) Σ_c f_c ⊗ l_c with l_c the branch vector i → j and f_c the force on j,
    /// compression positive, A = width × height [Pa]. Wall contacts are left out, so near a
    /// wall-dominated boundary layer (about one radius thick) σ is slightly below the wall stress.
    pub fn average_stress(&self) -> [[f64; 2]; 2] {
        let mut s = [[0.0; 2]; 2];
        let nl = &self.neighbours;
        for p in 0..nl.i.len() {
            let o = nl.out[p];
            if !o.active {
                continue;
            }
            let (a, b) = (nl.i[p] as usize, nl.j[p] as usize);
            let (pa, pb) = (self.grains.position[a], self.grains.position[b]);
            let l = [pb[0] - pa[0], pb[1] - pa[1]];
            let f = [-o.force[0], -o.force[1]];
            for (r, fr) in f.iter().enumerate() {
                for (c, lc) in l.iter().enumerate() {
                    s[r][c] += fr * lc;
                }
            }
        }
        let area = self.walls.width() * self.box_height();
        for row in &mut s {
            for v in row.iter_mut() {
                *v /= area;
            }
        }
        s
    }

    /// Starts the ledger from the current state.
    fn start_ledger(&mut self) {
        let t = self.grain_pass_energies();
        let elastic = self.contact_elastic_energy();
        self.ledger = EnergyLedger {
            kinetic: t.kinetic,
            rotational: t.rotational,
            elastic,
            gravitational: t.gravitational,
            initial: t.kinetic + t.rotational + elastic + t.gravitational,
            initial_gravitational: t.gravitational,
            ..EnergyLedger::default()
        };
    }

    fn contact_elastic_energy(&self) -> f64 {
        let (kn, ks) = (self.model.normal_stiffness(), self.model.shear_stiffness());
        let nl = &self.neighbours;
        let mut e = 0.0;
        for p in 0..nl.i.len() {
            if nl.out[p].active {
                let (a, b) = (nl.i[p] as usize, nl.j[p] as usize);
                let (pa, pb) = (self.grains.position[a], self.grains.position[b]);
                let d = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2)).sqrt();
                let u = self.grains.radius[a] + self.grains.radius[b] - d;
                e += 0.5 * (kn * u * u + ks * nl.state[p].shear.powi(2));
            }
        }
        for (k, states) in self.wall_state.iter().enumerate() {
            for (w, s) in states.iter().enumerate() {
                let u = self.wall_overlap(k, w);
                if u > 0.0 {
                    e += 0.5 * (kn * u * u + ks * s.shear * s.shear);
                }
            }
        }
        e
    }

    fn wall_overlap(&self, k: usize, w: usize) -> f64 {
        wall_overlap(&self.walls, w, self.grains.position[k], self.grains.radius[k])
    }

    fn grain_pass_energies(&self) -> Tally {
        let g = &self.grains;
        let mut t = Tally::default();
        for k in 0..g.len() {
            let v = g.velocity[k];
            t.kinetic += 0.5 * g.mass[k] * (v[0] * v[0] + v[1] * v[1]);
            t.rotational += 0.5 * g.inertia[k] * g.spin[k] * g.spin[k];
            t.gravitational += g.mass[k] * self.gravity * g.position[k][1];
        }
        t
    }

    /// Checks the time step against the stability limit of the assembly as it is (unless
    /// unchecked).
    pub fn check_time_step(&self) -> Result<StabilityLimit, Error> {
        let limit = self.stability_limit();
        self.compare_step(&limit)?;
        Ok(limit)
    }

    fn compare_step(&self, limit: &StabilityLimit) -> Result<(), Error> {
        let c = self.controls;
        if c.step_check == StepCheck::Enforced && c.dt > c.stability_fraction * limit.critical {
            return Err(Error::TimeStepAboveLimit {
                dt: c.dt,
                critical: limit.critical,
                fraction: c.stability_fraction,
                step: self.step,
                limited_by: if limit.critical > limit.bound {
                    "the current contact network (Lanczos estimate with the safety factor)"
                } else {
                    "the arrangement-independent bound (tangential springs with rotation, \
                     several contacts per grain)"
                },
            });
        }
        Ok(())
    }

    /// Advances `steps` steps; refuses a step above the limit before the first one and stops
    /// with [`Error::Instability`] when the run diverges.
    pub fn run(&mut self, steps: u64) -> Result<StepReport, Error> {
        self.run_until(steps, |_| false)
    }

    /// Advances until `stop` returns true (checked every `check_interval` steps) or `max_steps`.
    pub fn run_until(
        &mut self,
        max_steps: u64,
        stop: impl FnMut(&Assembly) -> bool,
    ) -> Result<StepReport, Error> {
        self.run_steps(max_steps, None, stop)
    }

    /// Advances like [`Assembly::run_until`], calling `between` after every step, e.g. to
    /// advance a pore fluid with the grains and set its pressure forces with
    /// [`Assembly::set_external_forces`] for the next step; an error from `between` stops the run.
    pub fn run_coupled(
        &mut self,
        max_steps: u64,
        mut between: impl FnMut(&mut Assembly) -> Result<(), Error>,
        stop: impl FnMut(&Assembly) -> bool,
    ) -> Result<StepReport, Error> {
        self.run_steps(max_steps, Some(&mut between), stop)
    }

    /// The stepping loop. Without `between`, the closing half kick of a step is fused with the
    /// opening half kick and drift of the next (one pass over the grains instead of two); it is
    /// completed on its own before every energy check, before `stop`, at the end of the run and
    /// before a refusal, so callers only ever see whole steps, and the bits are those of
    /// separate passes (the same operations on the same numbers).
    fn run_steps(
        &mut self,
        max_steps: u64,
        between: Option<&mut Between<'_>>,
        stop: impl FnMut(&Assembly) -> bool,
    ) -> Result<StepReport, Error> {
        if self.grains.len() >= PARALLEL_MIN_GRAINS {
            with_workers_awake(|top_up| self.run_steps_with(max_steps, between, stop, top_up))
        } else {
            self.run_steps_with(max_steps, between, stop, &|| {})
        }
    }

    /// [`Assembly::run_steps`] with `top_up` called at every step (it respawns the pollers of
    /// [`with_workers_awake`] that have returned).
    fn run_steps_with(
        &mut self,
        max_steps: u64,
        mut between: Option<&mut Between<'_>>,
        mut stop: impl FnMut(&Assembly) -> bool,
        top_up: &dyn Fn(),
    ) -> Result<StepReport, Error> {
        let checked = self.controls.step_check == StepCheck::Enforced;
        // Below the arrangement-independent bound no contact network can make the step too
        // large, so a checked run estimates the network limit only above it (at the start and
        // whenever the network has changed).
        let c = self.controls;
        let bound = stability_limit(&self.grains, &self.walls, &self.model, None);
        let watch_network = checked && c.dt > c.stability_fraction * bound.bound;
        let mut limit = if watch_network {
            self.refresh_limit()
        } else if checked {
            bound
        } else {
            self.stability_limit()
        };
        self.compare_step(&limit)?;
        let builds = self.neighbours.builds;
        if !self.forces_ready {
            // Forces of the current state without advancing the shear springs.
            if self.neighbours.needs_rebuild(&self.grains.position) {
                self.neighbours.rebuild(&self.grains.position, &self.grains.radius);
            }
            self.compute_forces(0.0, true)?;
            self.forces_ready = true;
        }
        if !self.ledger_ready {
            self.start_ledger();
            self.ledger_ready = true;
        }
        let m_max = self.grains.mass.iter().fold(0.0_f64, |a, &b| a.max(b));
        let g = &self.grains;
        self.inverse_mass =
            g.mass.iter().zip(&g.inertia).map(|(m, i)| [1.0 / m, 1.0 / i]).collect();
        // Where no refusal can come mid-run, the closing kick and the next opening kick and
        // drift even go into the force pass (`drifted` holds the next step's opening sums).
        let deep = !watch_network && between.is_none();
        let (mut open, mut drifted) = (None, None);
        let mut taken = 0;
        while taken < max_steps {
            top_up();
            let check_now = (self.step + 1).is_multiple_of(self.controls.check_interval);
            let alone = between.is_some() || check_now || taken + 1 == max_steps;
            if deep {
                let pass = match drifted.take() {
                    Some(pass) => pass,
                    None => self.grain_pass::<false, true, false>(),
                };
                if alone {
                    let (opened, _) = self.finish_open::<false>(&pass, m_max, true)?;
                    self.close_step(opened)?;
                } else {
                    let (opened, next) = self.finish_open::<true>(&pass, m_max, false)?;
                    self.close_ledger(opened, &next)?;
                    drifted = Some(next);
                }
            } else {
                let opened = self.open_step(open.take(), m_max, alone)?;
                if alone {
                    self.close_step(opened)?;
                } else {
                    open = Some(opened);
                }
            }
            taken += 1;
            if let Some(between) = between.as_mut() {
                between(self)?;
            }
            if watch_network && self.limit_is_stale() {
                let now = self.refresh_limit();
                if let Err(refusal) = self.compare_step(&now) {
                    if let Some(opened) = open.take() {
                        // A step not meant to be observed: its elastic energy was not summed.
                        self.close_step(opened)?;
                        self.ledger.elastic = self.contact_elastic_energy();
                    }
                    return Err(refusal);
                }
                if now.critical < limit.critical {
                    limit = now;
                }
            }
            if check_now {
                self.check_energy()?;
                if stop(self) {
                    break;
                }
            }
        }
        Ok(StepReport { steps: taken, rebuilds: self.neighbours.builds - builds, limit })
    }

    fn instability(&self, cause: String) -> Error {
        Error::Instability { step: self.step, time: self.time, cause }
    }

    fn check_energy(&self) -> Result<(), Error> {
        let l = &self.ledger;
        let ratio = l.imbalance().abs() / l.throughput().max(f64::MIN_POSITIVE);
        if ratio.is_nan() || ratio > self.controls.energy_tolerance {
            return Err(self.instability(format!(
                "energy ledger imbalance {:.3e} J is {ratio:.3e} of the energy throughput \
                 (tolerance {}): the integration creates energy",
                l.imbalance(),
                self.controls.energy_tolerance
            )));
        }
        Ok(())
    }

    /// The opening half of a step: the closing half kick of the previous step first when
    /// `closing` holds one (fused into the same pass over the grains), then the opening half
    /// kick and drift, wall motion and the forces at the new positions. The step is complete
    /// once [`Assembly::close_step`] (or the next call with the result) has kicked the grains.
    ///
    /// `observed`: this step will be closed on its own, and its energies are then needed.
    fn open_step(
        &mut self,
        closing: Option<OpenStep>,
        m_max: f64,
        observed: bool,
    ) -> Result<OpenStep, Error> {
        let pass = if closing.is_some() {
            self.grain_pass::<true, true, false>()
        } else {
            self.grain_pass::<false, true, false>()
        };
        if let Some(open) = closing {
            self.close_ledger(open, &pass)?;
        }
        self.finish_open::<false>(&pass, m_max, observed).map(|(open, _)| open)
    }

    /// The rest of the opening half of a step after the opening kick and drift `pass`: wall
    /// motion and the forces at the new positions; with `KICK`, also this step's closing kick
    /// and the next step's opening kick and drift in the same pass (their sums returned).
    fn finish_open<const KICK: bool>(
        &mut self,
        pass: &GrainPass,
        m_max: f64,
        observed: bool,
    ) -> Result<(OpenStep, GrainPass), Error> {
        let dt = self.controls.dt;
        let old_spring_force = self.walls.spring_force;
        let bed = self.bed_height_fast();
        let dashpot = self.model.normal_damping() * m_max;
        self.walls.update_velocities(self.model.normal_stiffness(), dashpot, dt, bed);
        self.walls.advance(dt);
        self.step += 1;
        self.time += dt;
        if pass.moved {
            self.neighbours.rebuild(&self.grains.position, &self.grains.radius);
        }
        let (tally, kicked) = self.compute_forces_with::<KICK>(dt, observed)?;
        let (mut wall_work, mut wall_dashpot_work) = (0.0, 0.0);
        for side in Side::ALL {
            let k = side.index();
            let n = side.outward_normal();
            let v_in = -self.walls.walls[k].axis_velocity * (n[0] + n[1]);
            // Force on the grains is inward. The springs' work is the trapezoid of the old and new
            // spring forces; the dashpots' is their force (taken at this step's velocities)
            // times the displacement, as the dashpot dissipation is counted.
            let (spring_old, spring_new) = (old_spring_force[k], self.walls.spring_force[k]);
            let dashpot_new = self.walls.normal_force[k] - spring_new;
            wall_work += (0.5 * (spring_old + spring_new) + dashpot_new) * v_in * dt;
            wall_dashpot_work += dashpot_new * v_in * dt;
        }
        let open = OpenStep {
            kick_loss: pass.open_loss,
            kick_work: pass.open_work,
            wall_work,
            wall_dashpot_work,
            elastic: tally.elastic,
            friction: tally.friction,
        };
        Ok((open, kicked))
    }

    /// The closing half kick of an opened step, on its own, and the step's ledger.
    fn close_step(&mut self, open: OpenStep) -> Result<(), Error> {
        let pass = self.grain_pass::<true, false, true>();
        self.close_ledger(open, &pass)
    }

    /// Books a completed step in the ledger (the same sums in the same order whether or not
    /// its closing kick was fused with the next opening one, so the bits agree). The energies
    /// stored (kinetic, elastic, …) are those of the last step closed on its own; the
    /// cumulative terms are kept at every step.
    fn close_ledger(&mut self, open: OpenStep, pass: &GrainPass) -> Result<(), Error> {
        if let Some(k) = pass.bad_grain {
            return Err(self.instability(format!(
                "grain {} has a non-finite position or velocity",
                self.grains.id[k]
            )));
        }
        let l = &mut self.ledger;
        if pass.energies {
            l.kinetic = pass.kinetic;
            l.rotational = pass.rotational;
            l.gravitational = pass.gravitational;
            l.elastic = open.elastic;
        }
        // The kicks give the work of the dissipative forces on the grains exactly; a moving
        // wall's dashpots also take up the work the wall does through them.
        l.damping_loss += open.kick_loss + pass.damping + open.wall_dashpot_work;
        l.friction_loss += open.friction;
        l.wall_work += open.wall_work;
        l.external_work += open.kick_work + pass.external;
        Ok(())
    }

    /// One pass over the grains with the forces of the last evaluation: the closing half kick
    /// (`CLOSE`, with the energies), then the opening half kick and drift (`OPEN`, with the
    /// neighbour-list displacement check), chunk by chunk.
    fn grain_pass<const CLOSE: bool, const OPEN: bool, const ENERGIES: bool>(
        &mut self,
    ) -> GrainPass {
        let parallel = self.grains.len() >= PARALLEL_MIN_GRAINS;
        let dt = self.controls.dt;
        let g = &mut self.grains;
        let context = PassContext {
            data: KickData {
                mass: &g.mass,
                inertia: &g.inertia,
                inverse: &self.inverse_mass,
                external: &g.external,
                reference: &self.neighbours.reference,
                moved_limit: 0.25 * self.neighbours.skin * self.neighbours.skin,
                dt,
                gravity: self.gravity,
            },
            force: &g.force,
            dissipative: &g.dissipative,
        };
        let work = |chunk: KinematicChunk<'_>| context.chunk::<CLOSE, OPEN, ENERGIES>(chunk);
        let items = g
            .position
            .chunks_mut(GRAIN_CHUNK)
            .zip(g.velocity.chunks_mut(GRAIN_CHUNK))
            .zip(g.angle.chunks_mut(GRAIN_CHUNK).zip(g.spin.chunks_mut(GRAIN_CHUNK)))
            .enumerate();
        let passes = run_chunks(items.collect(), parallel, work);
        let pass = passes.into_iter().fold(GrainPass::default(), GrainPass::add);
        GrainPass { energies: CLOSE && ENERGIES, ..pass }
    }

    /// Bed height from the neighbour-list bounding information, cheap enough for every step.
    fn bed_height_fast(&self) -> f64 {
        let w = &self.walls.walls;
        let side_servo = [w[0], w[1]].iter().any(|w| matches!(w.motion, WallMotion::Servo { .. }));
        if w[Side::Top.index()].active || !side_servo { 0.0 } else { self.bed_height() }
    }

    /// Contact forces at the current positions and velocities, with wall forces and checks.
    /// The neighbour list must be up to date (rebuilt when a grain has moved half the skin).
    /// The elastic energy is summed only with `energies` (the ledger needs it only where a run
    /// can be observed: at energy checks and at the end).
    fn compute_forces(&mut self, dt: f64, energies: bool) -> Result<Tally, Error> {
        self.compute_forces_with::<false>(dt, energies).map(|(tally, _)| tally)
    }

    /// Like [`Assembly::compute_forces`]; with `KICK`, each grain, once its force is summed,
    /// gets this step's closing half kick and the next step's opening half kick and drift
    /// (the same operations as [`Assembly::grain_pass`], so the same bits), whose sums are
    /// returned.
    fn compute_forces_with<const KICK: bool>(
        &mut self,
        dt: f64,
        energies: bool,
    ) -> Result<(Tally, GrainPass), Error> {
        let model = self.model;
        let g = &self.grains;
        let nl = &mut self.neighbours;
        let (pi, pj) = (&nl.i, &nl.j);
        let parallel = g.len() >= PARALLEL_MIN_GRAINS;
        let pair_work = |(c, (states, outs)): (usize, (&mut [ContactState], &mut [PairForce]))| {
            let mut t = Tally::default();
            for (o, (state, out)) in states.iter_mut().zip(outs.iter_mut()).enumerate() {
                let p = c * PAIR_CHUNK + o;
                let (a, b) = (pi[p] as usize, pj[p] as usize);
                let (cf, overlap_ratio) = pair_force(g, &model, a, b, state, out, dt, energies);
                t.elastic += cf.elastic;
                t.friction += cf.friction_loss;
                if let Some(mode) = cf.broke {
                    t.broke.push((p, mode));
                }
                t.max_overlap = t.max_overlap.max(overlap_ratio);
                t.pair_contacts += usize::from(cf.active);
            }
            t
        };
        let items = nl.state.chunks_mut(PAIR_CHUNK).zip(nl.out.chunks_mut(PAIR_CHUNK)).enumerate();
        let tallies = run_chunks(items.collect(), parallel, pair_work);
        let pair_tally = tallies.into_iter().fold(Tally::default(), Tally::add);
        for &(p, mode) in &pair_tally.broke {
            let (a, b) = (nl.i[p] as usize, nl.j[p] as usize);
            let (pa, pb) = (g.position[a], g.position[b]);
            self.broken.push(BrokenBond {
                grains: [g.id[a], g.id[b]],
                step: self.step,
                time: self.time,
                position: [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])],
                mode,
            });
        }
        let walls = &self.walls;
        let wall_model = self.model.for_walls();
        let local_damping = self.model.local_damping();
        let gravity = self.gravity;
        let (offsets, incidence, outs) = (&nl.offsets, &nl.incidence, &nl.out);
        let g = &mut self.grains;
        let (radius, mass, external) = (&g.radius, &g.mass, &g.external);
        let kick_data = KickData {
            mass: &g.mass,
            inertia: &g.inertia,
            inverse: &self.inverse_mass,
            external: &g.external,
            reference: &nl.reference,
            moved_limit: 0.25 * nl.skin * nl.skin,
            dt,
            gravity: self.gravity,
        };
        let wall_state = &mut self.wall_state;
        if self.wall_history.len() != wall_state.len() {
            // From a checkpoint without it: a touching wall has a non-empty history or
            // overlaps now.
            self.wall_history = wall_state
                .iter()
                .enumerate()
                .map(|(k, states)| {
                    (0..4)
                        .filter(|&w| {
                            let s = states[w];
                            s.shear != 0.0
                                || s.slip_force != 0.0
                                || wall_overlap(walls, w, g.position[k], radius[k]) > 0.0
                        })
                        .fold(0u8, |bits, w| bits | (1 << w))
                })
                .collect();
        }
        let wall_history = &mut self.wall_history;
        // Wall positions, an inactive wall at infinity (its overlap is then −∞).
        let plane = |side: Side, away: f64| {
            let w = &walls.walls[side.index()];
            if w.active { w.position } else { away }
        };
        let planes = [
            plane(Side::Left, f64::NEG_INFINITY),
            plane(Side::Right, f64::INFINITY),
            plane(Side::Bottom, f64::NEG_INFINITY),
            plane(Side::Top, f64::INFINITY),
        ];
        let grain_work =
            |(c, (((forces, dissipative), (wall_states, histories)), kinematics)): ForceChunk<
                '_,
            >| {
                let ((xs, vs), (thetas, spins)) = kinematics;
                // Only a kicking pass reads the kick data (1/m is set up by the run).
                let local = KICK.then(|| kick_data.local(c, xs.len()));
                let mut sums = KickSums::default();
                let mut t = Tally::default();
                let grains = forces
                    .iter_mut()
                    .zip(dissipative.iter_mut())
                    .zip(wall_states.iter_mut().zip(histories.iter_mut()));
                for (o, ((f, d), (ws, history))) in grains.enumerate() {
                    let k = c * GRAIN_CHUNK + o;
                    let (position, velocity, spin) = (xs[o], vs[o], spins[o]);
                    let r = radius[k];
                    let e = external.get(k).copied().unwrap_or([0.0; 2]);
                    let mut sum = [e[0], e[1] - mass[k] * gravity, 0.0];
                    let mut diss = [0.0; 3];
                    for &e in &incidence[offsets[k] as usize..offsets[k + 1] as usize] {
                        let po = outs[(e >> 1) as usize];
                        if !po.active {
                            continue;
                        }
                        let sign = if e & 1 == 0 { 1.0 } else { -1.0 };
                        sum[0] += sign * po.force[0];
                        sum[1] += sign * po.force[1];
                        sum[2] += r * po.tangential;
                        diss[0] += sign * po.dissipative[0];
                        diss[1] += sign * po.dissipative[1];
                        diss[2] += r * po.dissipative[2];
                    }
                    // The overlaps u = r − distance to each wall (as `wall_overlap`).
                    let x = position;
                    let overlaps = [
                        r - (x[0] - planes[0]),
                        r - (planes[1] - x[0]),
                        r - (x[1] - planes[2]),
                        r - (planes[3] - x[1]),
                    ];
                    let near = *history != 0 || overlaps.iter().any(|&u| u > 0.0 || u.is_nan());
                    for side in Side::ALL.into_iter().filter(|_| near) {
                        let w = side.index();
                        let (bit, u) = (1u8 << w, overlaps[w]);
                        if !walls.walls[w].active || (u <= 0.0 && *history & bit == 0) {
                            continue;
                        }
                        let n = side.outward_normal();
                        let tv = [-n[1], n[0]];
                        let wall_v = walls.walls[w].axis_velocity;
                        let vw = [wall_v * n[0].abs(), wall_v * n[1].abs()];
                        let v = velocity;
                        let vr = [vw[0] - v[0] - spin * r * tv[0], vw[1] - v[1] - spin * r * tv[1]];
                        let kin = Kinematics {
                            overlap: u,
                            normal_velocity: vr[0] * n[0] + vr[1] * n[1],
                            tangential_velocity: vr[0] * tv[0] + vr[1] * tv[1],
                            effective_mass: mass[k],
                            bond_radius: r,
                        };
                        let mut cf = wall_model.force(kin, &mut ws[w], dt);
                        if energies && cf.active {
                            cf.elastic = wall_model.elastic_energy(u, ws[w].shear);
                        }
                        if cf.active || ws[w].shear != 0.0 || ws[w].slip_force != 0.0 {
                            *history |= bit;
                        } else {
                            *history &= !bit;
                        }
                        t.elastic += cf.elastic;
                        t.friction += cf.friction_loss;
                        if cf.active {
                            sum[0] += -cf.normal * n[0] + cf.tangential * tv[0];
                            sum[1] += -cf.normal * n[1] + cf.tangential * tv[1];
                            sum[2] += r * cf.tangential;
                            let (dn, dtan) = (cf.normal_dashpot, cf.tangential_dashpot);
                            diss[0] += -dn * n[0] + dtan * tv[0];
                            diss[1] += -dn * n[1] + dtan * tv[1];
                            diss[2] += r * dtan;
                            t.wall_force[w] += cf.normal;
                            t.wall_spring[w] += model.normal_stiffness() * u;
                            t.wall_contacts[w] += 1;
                            t.max_overlap = t.max_overlap.max(u / r);
                        }
                    }
                    if local_damping > 0.0 {
                        // Local damping: −α |F| sign(v) per component, with the half-step
                        // velocities the dashpots use.
                        let v = velocity;
                        for (c, vc) in [v[0], v[1], spin].into_iter().enumerate() {
                            if vc != 0.0 {
                                let fd = (local_damping * sum[c].abs()).copysign(vc);
                                sum[c] -= fd;
                                diss[c] -= fd;
                            }
                        }
                    }
                    *f = sum;
                    *d = diss;
                    if let Some(local) = &local {
                        let grain = (&mut xs[o], &mut vs[o], &mut thetas[o], &mut spins[o]);
                        local.kick::<true, true, false>(o, sum, diss, grain, &mut sums);
                    }
                }
                let kicked = match &local {
                    Some(local) => local.finish::<true>(sums, xs, vs, spins),
                    None => sums.pass,
                };
                (t, kicked)
            };
        let items = g
            .force
            .chunks_mut(GRAIN_CHUNK)
            .zip(g.dissipative.chunks_mut(GRAIN_CHUNK))
            .zip(wall_state.chunks_mut(GRAIN_CHUNK).zip(wall_history.chunks_mut(GRAIN_CHUNK)))
            .zip(
                g.position
                    .chunks_mut(GRAIN_CHUNK)
                    .zip(g.velocity.chunks_mut(GRAIN_CHUNK))
                    .zip(g.angle.chunks_mut(GRAIN_CHUNK).zip(g.spin.chunks_mut(GRAIN_CHUNK))),
            )
            .enumerate();
        let tallies = run_chunks(items.collect(), parallel, grain_work);
        let (mut grain_tally, mut kicked) = (Tally::default(), GrainPass::default());
        for (t, p) in tallies {
            grain_tally = grain_tally.add(t);
            kicked = kicked.add(p);
        }
        self.walls.normal_force = grain_tally.wall_force;
        self.walls.contacts = grain_tally.wall_contacts;
        self.walls.spring_force = grain_tally.wall_spring;
        self.touching = pair_tally.pair_contacts + grain_tally.wall_contacts.iter().sum::<usize>();
        let tally = pair_tally.add(grain_tally);
        if tally.max_overlap > OVERLAP_LIMIT {
            return Err(self.instability(format!(
                "an overlap reached {:.3} of the grain radius (limit {OVERLAP_LIMIT})",
                tally.max_overlap
            )));
        }
        Ok((tally, kicked))
    }
}

/// Power taken by dissipative force `d` from a grain whose velocity and spin go from `before` to
/// `after` in a kick: −d · (before + after)/2; times the kick's length it is exact for the
/// kinetic energy ½mv² + ½Iω², whose change is linear in the force [W].
fn kick_dissipation(d: [f64; 3], before: ([f64; 2], f64), after: ([f64; 2], f64)) -> f64 {
    let ((vb, wb), (va, wa)) = (before, after);
    -0.5 * (d[0] * (vb[0] + va[0]) + d[1] * (vb[1] + va[1]) + d[2] * (wb + wa))
}

/// Overlap of grain (`x`, `r`) with wall `w` (negative when apart) [m].
fn wall_overlap(walls: &BoxWalls, w: usize, x: [f64; 2], r: f64) -> f64 {
    let p = walls.walls[w].position;
    match w {
        0 => r - (x[0] - p),
        1 => r - (p - x[0]),
        2 => r - (x[1] - p),
        _ => r - (p - x[1]),
    }
}

/// Evaluates pair (`a`, `b`) and stores the force on `a`; the elastic energy only with
/// `energies`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_force(
    g: &Grains,
    model: &ContactModel,
    a: usize,
    b: usize,
    state: &mut ContactState,
    out: &mut PairForce,
    dt: f64,
    energies: bool,
) -> (ContactForce, f64) {
    let (pa, pb) = (g.position[a], g.position[b]);
    let (ra, rb) = (g.radius[a], g.radius[b]);
    let (dx, dy) = (pb[0] - pa[0], pb[1] - pa[1]);
    let d2 = dx * dx + dy * dy;
    let reach = ra + rb;
    if d2 >= reach * reach && !state.bonded {
        if out.active {
            *out = PairForce::default();
        }
        if state.shear == 0.0 && state.slip_force == 0.0 {
            // Open since the last step: nothing to release.
            return (ContactForce::default(), 0.0);
        }
        let mut released = 0.5 * model.shear_stiffness() * state.shear * state.shear;
        if state.slip_force != 0.0 {
            // The pair opened right after slipping: the second half of that slip's work.
            let d = d2.sqrt();
            let t = [-dy / d, dx / d];
            let (va, vb) = (g.velocity[a], g.velocity[b]);
            let roll = g.spin[a] * ra + g.spin[b] * rb;
            let vt = (vb[0] - va[0]) * t[0] + (vb[1] - va[1]) * t[1] - roll;
            released += state.deferred_slip_work(vt, dt);
        }
        state.shear = 0.0;
        state.slip_force = 0.0;
        return (ContactForce { friction_loss: released, ..ContactForce::default() }, 0.0);
    }
    let d = d2.sqrt();
    let inverse_d = 1.0 / d;
    let n = [dx * inverse_d, dy * inverse_d];
    let t = [-n[1], n[0]];
    let (va, vb) = (g.velocity[a], g.velocity[b]);
    let roll = g.spin[a] * ra + g.spin[b] * rb;
    let vr = [vb[0] - va[0] - roll * t[0], vb[1] - va[1] - roll * t[1]];
    let (ma, mb) = (g.mass[a], g.mass[b]);
    let kin = Kinematics {
        overlap: reach - d,
        normal_velocity: vr[0] * n[0] + vr[1] * n[1],
        tangential_velocity: vr[0] * t[0] + vr[1] * t[1],
        effective_mass: ma * mb / (ma + mb),
        bond_radius: ra.min(rb),
    };
    let mut cf = model.force(kin, state, dt);
    if energies && cf.active {
        cf.elastic = model.elastic_energy(kin.overlap, state.shear);
    }
    let (dn, dt_) = (cf.normal_dashpot, cf.tangential_dashpot);
    *out = PairForce {
        force: [-cf.normal * n[0] + cf.tangential * t[0], -cf.normal * n[1] + cf.tangential * t[1]],
        tangential: cf.tangential,
        dissipative: [-dn * n[0] + dt_ * t[0], -dn * n[1] + dt_ * t[1], dt_],
        active: cf.active,
    };
    // Overlap / smaller radius, only where it can approach the instability limit.
    let r_min = ra.min(rb);
    let deep = cf.active && kin.overlap > 0.25 * OVERLAP_LIMIT * r_min;
    let ratio = if deep { kin.overlap / r_min } else { 0.0 };
    (cf, ratio)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grain_flung_to_infinity_stops_the_run_naming_it() {
        // One free grain whose first drift overflows its height.
        let grains = Grains::new(2650.0, &[[0.5, 1.7e308]], &[0.01]).unwrap();
        let walls = BoxWalls::open_top(0.0, 1.0, 0.0).unwrap();
        let model = ContactModel::new(1e7, 1e7, 0.5).unwrap();
        let controls = Controls { step_check: StepCheck::Unchecked, ..Controls::new(1.0).unwrap() };
        let mut a = Assembly::new(grains, walls, model, 0.0, controls).unwrap();
        a.grains_mut().set_motion(0, [0.0, 1e308], 0.0).unwrap();
        match a.run(5) {
            Err(Error::Instability { step, cause, .. }) => {
                assert_eq!(step, 1);
                assert!(cause.contains("grain 0 has a non-finite"), "{cause}");
            }
            other => panic!("expected an instability, got {other:?}"),
        }
    }

    #[test]
    fn fused_and_separate_kicks_give_the_same_bits() {
        // Closing every step on its own (a coupled run with nothing in between) and fusing the
        // closing kick with the next opening one must agree bit for bit: into the force pass
        // below the bound (0.15 τ), into the next kick pass above it (0.2 τ).
        let problem = crate::SettlingProblem { count: 300, seed: 4 };
        let mut bed = problem.assembly(0.15).unwrap();
        crate::settle(&mut bed, crate::StaticCriterion::PEER).unwrap();
        for dt_over_tau in [0.15, 0.2] {
            let mut a = bed.clone();
            a.set_time_step(dt_over_tau * crate::SettlingProblem::tau()).unwrap();
            fused_and_separate_agree(a, dt_over_tau);
        }
    }

    fn fused_and_separate_agree(mut fused: Assembly, dt_over_tau: f64) {
        let limit = fused.stability_limit();
        let above = fused.controls().dt > limit.bound;
        assert_eq!(above, dt_over_tau > 0.159, "{limit:?}");
        let mut separate = fused.clone();
        fused.run(450).unwrap();
        separate.run_coupled(450, |_| Ok(()), |_| false).unwrap();
        let bits = |a: &Assembly| {
            let g = a.grains();
            (0..g.len())
                .flat_map(|k| {
                    let (x, v) = (g.position(k), g.velocity(k));
                    [x[0], x[1], v[0], v[1], g.spin(k), g.angle(k)]
                })
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&fused), bits(&separate));
        let (l, m) = (fused.ledger(), separate.ledger());
        assert_eq!(l.damping_loss.to_bits(), m.damping_loss.to_bits());
        assert_eq!(l.friction_loss.to_bits(), m.friction_loss.to_bits());
        assert_eq!(l.kinetic.to_bits(), m.kinetic.to_bits());
        assert_eq!(l.elastic.to_bits(), m.elastic.to_bits());
    }
}
