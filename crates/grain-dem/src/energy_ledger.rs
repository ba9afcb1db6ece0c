//! The energy ledger kept every step: kinetic, elastic and gravitational energy, work by the
//! walls, and energy dissipated by dashpots and by Coulomb slip.

use serde::{Deserialize, Serialize};

/// Energies of the assembly at the last step (cumulative terms since the run began).
///
/// ```text
/// balance:  (E_kin + E_rot + E_el + E_grav) − E_0  =  W_walls + W_ext − D_damping − D_friction + imbalance
/// ```
/// The imbalance is the integrator's error: O(δt²) and bounded when the step is stable, growing
/// without bound when it is not (used by the instability detector).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Translational kinetic energy Σ ½ m v² [J].
    pub kinetic: f64,
    /// Rotational kinetic energy Σ ½ I ω² [J].
    pub rotational: f64,
    /// Elastic energy in normal and shear springs (grain and wall contacts) [J].
    pub elastic: f64,
    /// Gravitational potential Σ m g y [J].
    pub gravitational: f64,
    /// Work done on the grains by moving walls since the start [J].
    pub wall_work: f64,
    /// Work done on the grains by external forces (pore-fluid pressure forces, grain
    /// compression with pore pressure) since the start [J].
    #[serde(default)]
    pub external_work: f64,
    /// Energy dissipated by the dashpots since the start [J].
    pub damping_loss: f64,
    /// Energy dissipated by Coulomb slip, opening contacts and broken bonds since the start [J].
    pub friction_loss: f64,
    /// Mechanical energy when the ledger was started [J].
    pub initial: f64,
    /// Gravitational part of `initial` [J].
    pub initial_gravitational: f64,
}

impl EnergyLedger {
    /// Kinetic + rotational + elastic + gravitational energy [J].
    pub fn mechanical(&self) -> f64 {
        self.kinetic + self.rotational + self.elastic + self.gravitational
    }
    /// Stored − initial − wall and external work + dissipated: zero for an exact integrator [J].
    pub fn imbalance(&self) -> f64 {
        self.mechanical() - self.initial - self.wall_work - self.external_work
            + self.damping_loss
            + self.friction_loss
    }
    /// The energy that has flowed through the ledger, the scale the imbalance is judged on [J].
    pub fn throughput(&self) -> f64 {
        let initial_motion = (self.initial - self.initial_gravitational).abs();
        initial_motion
            + self.kinetic
            + self.rotational
            + self.elastic
            + (self.gravitational - self.initial_gravitational).abs()
            + self.wall_work.abs()
            + self.external_work.abs()
            + self.damping_loss
            + self.friction_loss
    }
}
