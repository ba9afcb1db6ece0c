//! Checkpoints of a viscous-drainage run ([`crate::drain_with`]): the state between two time
//! steps — everything the rest of the run depends on — as JSON with floats that read back to
//! the same bits, so a run resumed from a checkpoint repeats the uninterrupted run bit for bit.
//! What is recomputed instead of stored: the network's conductances and storage, the water
//! conductance sums (a function of the gas occupancy), and the linear solvers' per-step state
//! (each step rebuilds its preconditioner or numeric factorisation).

use crate::{DrainageControls, DrainageEvent, DrainageParameters, DrainageVolumes, Error, Network};
use seep_core::BitHash;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The `format` tag of a drainage checkpoint file.
pub const DRAINAGE_CHECKPOINT_FORMAT: &str = "seep-drainage-checkpoint";

/// The checkpoint layout version this build writes and reads.
pub const DRAINAGE_CHECKPOINT_VERSION: u32 = 1;

/// The implicit update's linear solver at a checkpoint, with its counters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CheckpointSolver {
    /// The explicit update (no linear solver).
    None,
    /// Conjugate gradients: iterations and solves so far (they decide the automatic switch).
    ConjugateGradient {
        /// Iterations so far.
        iterations: usize,
        /// Solves so far.
        solves: usize,
    },
    /// The sparse Cholesky factorisation: numeric factorisations and the iterations of the
    /// factor-preconditioned arrival solves so far.
    Cholesky {
        /// Numeric factorisations so far.
        factorisations: usize,
        /// Iterations of the solves that reused a factor.
        reuse_iterations: usize,
    },
}

/// The state of a drainage run between two steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DrainageCheckpoint {
    /// [`DRAINAGE_CHECKPOINT_FORMAT`].
    pub format: String,
    /// [`DRAINAGE_CHECKPOINT_VERSION`].
    pub version: u32,
    /// The network's fingerprint ([`network_fingerprint`]).
    pub network: u64,
    /// The run's parameters and controls as `Debug` prints them (exact floats).
    pub settings: String,
    /// Gas occupancy per pore.
    pub gas: Vec<bool>,
    /// Pore pressures [Pa].
    pub pressure: Vec<f64>,
    /// Per throat, the length ℓ still to sweep [m].
    pub meniscus_length: Vec<f64>,
    /// The front's throats in the run's order.
    pub front: Vec<u32>,
    /// Mass-balance volumes so far.
    pub volumes: DrainageVolumes,
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub steps: usize,
    /// Gas pressure of the last step [Pa].
    pub gas_pressure: f64,
    /// Highest gas pressure so far (the maximum principle's bound) [Pa].
    pub highest_gas_pressure: f64,
    /// Invasions so far.
    pub events: Vec<DrainageEvent>,
    /// Smallest explicit stability limit met so far [s] (`None` before any finite one).
    pub min_stability_limit: Option<f64>,
    /// Linear solves so far.
    pub linear_solves: usize,
    /// Iterations of a conjugate-gradient solver already replaced by the Cholesky one.
    pub replaced_solver_iterations: usize,
    /// The linear solver and its counters.
    pub solver: CheckpointSolver,
    /// The arrival search's last slope d ln φ / d ln Δt.
    pub arrival_slope: f64,
}

/// A stable hash of every field of the network (coordinates, volumes, throats, apertures,
/// lengths, inlet, outlet, γ), so that a checkpoint is only resumed on its own network.
pub fn network_fingerprint(network: &Network) -> u64 {
    let d = network.data();
    let mut h = BitHash::new();
    for values in [&d.pore_x, &d.pore_y, &d.pore_volume, &d.throat_aperture, &d.throat_length] {
        h.u64(values.len() as u64);
        values.iter().for_each(|&v| h.f64(v));
    }
    for indices in [&d.throat_pore1, &d.throat_pore2, &d.inlet, &d.outlet] {
        h.u64(indices.len() as u64);
        indices.iter().for_each(|&i| h.u64(i as u64));
    }
    h.f64(d.surface_tension);
    h.finish()
}

/// The `settings` string of a run.
pub(crate) fn settings(params: &DrainageParameters, controls: &DrainageControls) -> String {
    format!("{params:?} {controls:?}")
}

impl DrainageCheckpoint {
    /// An error unless this checkpoint was written by a run of `network` with these settings.
    pub(crate) fn check(&self, network: &Network, settings: &str) -> Result<(), Error> {
        let refuse = |reason: String| Err(Error::File { path: "checkpoint".into(), reason });
        if self.format != DRAINAGE_CHECKPOINT_FORMAT || self.version != DRAINAGE_CHECKPOINT_VERSION
        {
            return refuse(format!(
                "format `{}` version {} is not `{DRAINAGE_CHECKPOINT_FORMAT}` version \
                 {DRAINAGE_CHECKPOINT_VERSION}",
                self.format, self.version
            ));
        }
        if self.network != network_fingerprint(network) {
            return refuse("was written for another network (fingerprint differs)".into());
        }
        if self.settings != settings {
            return refuse(format!(
                "was written with other settings:\n  checkpoint: {}\n  this run:   {settings}",
                self.settings
            ));
        }
        let (n, m) = (network.pore_count(), network.throat_count());
        if self.gas.len() != n || self.pressure.len() != n || self.meniscus_length.len() != m {
            return refuse("array lengths do not match the network".into());
        }
        // The front of a real run: throats with exactly one gas end, each once, with a finite
        // length left to sweep.
        let mut seen = vec![false; m];
        for &t in &self.front {
            let t = t as usize;
            if t >= m {
                return refuse(format!("front throat {t} is not below the throat count {m}"));
            }
            let (a, b) = network.throat_pores(t);
            let ell = self.meniscus_length[t];
            if seen[t] || self.gas[a] == self.gas[b] || !(ell.is_finite() && ell >= 0.0) {
                return refuse(format!(
                    "front throat {t} is listed twice, does not join gas to water, or has \
                     meniscus length {ell:e} m"
                ));
            }
            seen[t] = true;
        }
        if let Some(i) = self.pressure.iter().position(|p| !p.is_finite()) {
            return refuse(format!("pressure of pore {i} is {:e} Pa", self.pressure[i]));
        }
        let v = &self.volumes;
        let scalars = [
            ("time", self.time),
            ("gas_pressure", self.gas_pressure),
            ("highest_gas_pressure", self.highest_gas_pressure),
            ("arrival_slope", self.arrival_slope),
            ("min_stability_limit", self.min_stability_limit.unwrap_or(1.0)),
            ("volumes.injected", v.injected),
            ("volumes.arrival_slivers", v.arrival_slivers),
            ("volumes.outflow", v.outflow),
            ("volumes.stored", v.stored),
            ("volumes.removed_with_invaded_pores", v.removed_with_invaded_pores),
        ];
        if let Some((name, value)) = scalars.iter().find(|(_, x)| !x.is_finite()) {
            return refuse(format!("`{name}` is {value:e}"));
        }
        if self.time < 0.0 || self.arrival_slope <= 0.0 {
            return refuse(format!(
                "`time` {:e} s must be ≥ 0 and `arrival_slope` {:e} > 0",
                self.time, self.arrival_slope
            ));
        }
        // Counters beyond any real run (they would overflow the run's arithmetic).
        let counters = match self.solver {
            CheckpointSolver::None => [0, 0],
            CheckpointSolver::ConjugateGradient { iterations, solves } => [iterations, solves],
            CheckpointSolver::Cholesky { factorisations, reuse_iterations } => {
                [factorisations, reuse_iterations]
            }
        };
        let bound = 1usize << 48;
        if [self.steps, self.linear_solves, self.replaced_solver_iterations, self.events.len()]
            .iter()
            .chain(&counters)
            .any(|&c| c > bound)
        {
            return refuse(format!("a step or solver counter exceeds {bound}"));
        }
        Ok(())
    }

    /// Writes the checkpoint as JSON (temporary file and rename: a killed run never leaves a
    /// partial checkpoint).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let json = serde_json::to_string(self)
            .map_err(|e| Error::File { path: path.display().to_string(), reason: e.to_string() })?;
        crate::write_atomically(path, json.as_bytes())
    }

    /// Reads a checkpoint written by [`DrainageCheckpoint::save`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let file = |reason: String| Error::File { path: path.display().to_string(), reason };
        let text = std::fs::read_to_string(path).map_err(|e| file(e.to_string()))?;
        serde_json::from_str(&text).map_err(|e| file(e.to_string()))
    }
}
