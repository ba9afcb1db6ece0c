//! The linear contact law of Eq 1–2 with dashpots and contact bonds of Eq 5 (Jain & Juanes 2009;
//! Potyondy & Cundall 2004), evaluated for one contact.

use crate::Error;
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};

/// Contact parameters shared by every grain–grain and grain–wall contact.
///
/// ```text
/// Eq 1:  F^n = k_n U_n            ΔF^s = −k_s ΔU_s   (incremental shear spring)
/// Eq 2:  |F^s| ≤ μ̄ F^n            F^n ≤ φ_n, |F^s| ≤ φ_s (bonded)
/// Eq 5:  φ_n = σ̄_c 2 r w          φ_s = τ̄_c 2 r w    (r = smaller radius of the pair, w = 1 m)
/// dashpots (as LAMMPS gran/hooke): F_d = −γ m_eff v_rel, m_eff = m_i m_j/(m_i + m_j)
/// local damping (PFC, per grain):    F_d = −α |F| sign(v), per component of force and moment
/// ```
///
/// The normal force is not clamped at zero: with a dashpot it turns slightly attractive at the
/// end of an impact, exactly as the linear spring–dashpot whose analytic restitution the
/// verification uses (and as LAMMPS). Coulomb slip caps spring plus tangential dashpot at
/// μ̄ max(F^n, 0).
///
/// ```
/// let model = grain_dem::ContactModel::new(1e7, 1e7, 0.5)?.with_damping(2000.0, 1000.0)?;
/// assert!(model.normal_damping() > 0.0);
/// # Ok::<(), grain_dem::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactModel {
    normal_stiffness: f64,
    shear_stiffness: f64,
    friction: f64,
    wall_friction: f64,
    normal_damping: f64,
    shear_damping: f64,
    bond_normal_strength: f64,
    bond_shear_strength: f64,
    #[serde(default)]
    local_damping: f64,
}

/// The history one contact carries from step to step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ContactState {
    /// Elastic tangential displacement ξ of the shear spring, along t = ẑ × n [m].
    pub shear: f64,
    /// Whether a contact bond joins the pair.
    pub bonded: bool,
    /// The sliding force of the last evaluation, if the contact slipped [N]: that force acts
    /// over two half kicks, and the second half of its work is counted at the next evaluation,
    /// with the velocity the second kick produced.
    #[serde(default)]
    pub slip_force: f64,
}

impl ContactState {
    /// The second half of the last sliding force's work, F^s v_t δt/2 with the tangential
    /// velocity `tangential_velocity` after its second kick [J].
    pub(crate) fn deferred_slip_work(&self, tangential_velocity: f64, dt: f64) -> f64 {
        0.5 * self.slip_force * tangential_velocity * dt
    }
}

/// Relative kinematics of one contact at the current step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kinematics {
    /// Overlap U_n = r_i + r_j − d (negative when apart) [m].
    pub overlap: f64,
    /// Normal relative velocity (v_j − v_i)·n, negative when approaching [m/s].
    pub normal_velocity: f64,
    /// Tangential relative velocity of the contact points along t [m/s].
    pub tangential_velocity: f64,
    /// Effective mass m_i m_j/(m_i + m_j) (m_i against a wall) [kg].
    pub effective_mass: f64,
    /// Radius that sets the bond strength (Eq 5) [m].
    pub bond_radius: f64,
}

/// How a bond failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BondFailure {
    /// Tension k_n |U_n| exceeded φ_n.
    Tension,
    /// Shear |k_s ξ| exceeded φ_s.
    Shear,
}

/// Forces and energies of one contact at one step.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ContactForce {
    /// Normal force, repulsive positive, spring + dashpot [N].
    pub normal: f64,
    /// Tangential force on grain i along t (on j it is opposite) [N].
    pub tangential: f64,
    /// Elastic energy stored in the springs after the step, filled in by the caller when it
    /// needs it ([`ContactModel::elastic_energy`]) [J].
    pub elastic: f64,
    /// The normal dashpot's share of `normal` [N].
    pub normal_dashpot: f64,
    /// The tangential dashpot's share of `tangential`; zero while the contact slips, when
    /// Coulomb's limit caps spring and dashpot together and the loss counts as friction [N].
    pub tangential_dashpot: f64,
    /// Energy dissipated by Coulomb slip, or released when a contact opens or a bond breaks [J].
    pub friction_loss: f64,
    /// Whether the pair is touching (or bonded) after the step.
    pub active: bool,
    /// A bond that broke during this step.
    pub broke: Option<BondFailure>,
}

impl ContactModel {
    /// A frictional linear contact without damping or bonds.
    ///
    /// `normal_stiffness` k_n [N/m] and `shear_stiffness` k_s [N/m] positive, `friction` μ̄ ≥ 0.
    pub fn new(normal_stiffness: f64, shear_stiffness: f64, friction: f64) -> Result<Self, Error> {
        Ok(ContactModel {
            normal_stiffness: require(
                "normal_stiffness",
                normal_stiffness,
                "N/m",
                Allowed::POSITIVE,
            )?,
            shear_stiffness: require("shear_stiffness", shear_stiffness, "N/m", Allowed::POSITIVE)?,
            friction: require("friction", friction, "-", Allowed::NON_NEGATIVE)?,
            wall_friction: friction,
            normal_damping: 0.0,
            shear_damping: 0.0,
            bond_normal_strength: 0.0,
            bond_shear_strength: 0.0,
            local_damping: 0.0,
        })
    }

    /// Adds viscous dashpots F = −γ m_eff v (normal γ_n and tangential γ_t, both ≥ 0 [1/s]).
    ///
    /// The normal damping ratio of a pair is ζ = γ_n / (2 √(k_n/m_eff)).
    pub fn with_damping(mut self, normal_rate: f64, tangential_rate: f64) -> Result<Self, Error> {
        self.normal_damping = require("normal_damping", normal_rate, "1/s", Allowed::NON_NEGATIVE)?;
        self.shear_damping =
            require("shear_damping", tangential_rate, "1/s", Allowed::NON_NEGATIVE)?;
        Ok(self)
    }

    /// Adds PFC's local (non-viscous) damping with coefficient α ∈ [0, 1) [-] (Cundall 1987;
    /// Potyondy & Cundall 2004): each grain feels F_d = −α |F| sign(v) per translational and
    /// rotational component, F its unbalanced force. It damps accelerating motion, not steady
    /// motion, so it suits quasi-static procedures; a free oscillation loses amplitude by
    /// √((1−α)/(1+α)) per half period.
    pub fn with_local_damping(mut self, alpha: f64) -> Result<Self, Error> {
        self.local_damping =
            require("local_damping", alpha, "-", Allowed::new(0.0, true, 1.0, false))?;
        Ok(self)
    }

    /// Local damping coefficient α [-] (0: none).
    pub fn local_damping(&self) -> f64 {
        self.local_damping
    }

    /// Sets the contact-bond strengths σ̄_c and τ̄_c (Eq 5, stress units, ≥ 0 [Pa]); zero means
    /// no bonds. Bonds are created with [`crate::Assembly::bond_contacts`].
    pub fn with_bond_strength(mut self, normal: f64, shear: f64) -> Result<Self, Error> {
        self.bond_normal_strength =
            require("bond_normal_strength", normal, "Pa", Allowed::NON_NEGATIVE)?;
        self.bond_shear_strength =
            require("bond_shear_strength", shear, "Pa", Allowed::NON_NEGATIVE)?;
        Ok(self)
    }

    /// Sets the grain–wall friction coefficient μ̄_w ≥ 0 (by default equal to μ̄) [-];
    /// frictionless walls (0) make the lateral walls of an oedometer carry no shear.
    pub fn with_wall_friction(mut self, friction: f64) -> Result<Self, Error> {
        self.wall_friction = require("wall_friction", friction, "-", Allowed::NON_NEGATIVE)?;
        Ok(self)
    }

    /// Grain–wall friction coefficient μ̄_w [-].
    pub fn wall_friction(&self) -> f64 {
        self.wall_friction
    }

    /// The model grain–wall contacts use: μ̄ replaced by μ̄_w.
    pub(crate) fn for_walls(&self) -> ContactModel {
        ContactModel { friction: self.wall_friction, ..*self }
    }

    /// Normal stiffness k_n [N/m].
    pub fn normal_stiffness(&self) -> f64 {
        self.normal_stiffness
    }
    /// Shear stiffness k_s [N/m].
    pub fn shear_stiffness(&self) -> f64 {
        self.shear_stiffness
    }
    /// Friction coefficient μ̄ [-].
    pub fn friction(&self) -> f64 {
        self.friction
    }
    /// Normal dashpot rate γ_n [1/s].
    pub fn normal_damping(&self) -> f64 {
        self.normal_damping
    }
    /// Tangential dashpot rate γ_t [1/s].
    pub fn shear_damping(&self) -> f64 {
        self.shear_damping
    }
    /// Bond normal strength σ̄_c [Pa].
    pub fn bond_normal_strength(&self) -> f64 {
        self.bond_normal_strength
    }
    /// Bond shear strength τ̄_c [Pa].
    pub fn bond_shear_strength(&self) -> f64 {
        self.bond_shear_strength
    }
    /// Whether bonds can form (either strength positive).
    pub fn bonds_enabled(&self) -> bool {
        self.bond_normal_strength > 0.0 || self.bond_shear_strength > 0.0
    }

    /// Eq 5: normal and shear bond strengths in force units for a contact of radius r [N].
    pub fn bond_strengths(&self, radius: f64) -> (f64, f64) {
        (self.bond_normal_strength * 2.0 * radius, self.bond_shear_strength * 2.0 * radius)
    }

    /// Elastic energy ½ k_n U_n² + ½ k_s ξ² of a touching (or bonded) contact with overlap
    /// `overlap` [m] and shear-spring displacement `shear` [m] [J].
    #[inline(always)]
    pub(crate) fn elastic_energy(&self, overlap: f64, shear: f64) -> f64 {
        0.5 * (self.normal_stiffness * overlap * overlap + self.shear_stiffness * shear * shear)
    }

    /// Evaluates the contact for one step of length `dt`, updating its history.
    #[inline(always)]
    pub(crate) fn force(&self, kin: Kinematics, state: &mut ContactState, dt: f64) -> ContactForce {
        let mut out = ContactForce {
            friction_loss: state.deferred_slip_work(kin.tangential_velocity, dt),
            ..ContactForce::default()
        };
        state.slip_force = 0.0;
        if kin.overlap <= 0.0 && !state.bonded {
            // Open contact: the shear spring relaxes, its energy is released.
            out.friction_loss += 0.5 * state.shear * state.shear * self.shear_stiffness;
            state.shear = 0.0;
            return out;
        }
        let (kn, ks, m) = (self.normal_stiffness, self.shear_stiffness, kin.effective_mass);
        let damp_n = -self.normal_damping * m * kin.normal_velocity;
        let damp_t = self.shear_damping * m * kin.tangential_velocity;
        let mut xi = state.shear + kin.tangential_velocity * dt;
        if state.bonded {
            let (phi_n, phi_s) = self.bond_strengths(kin.bond_radius);
            let tension = -kn * kin.overlap;
            let failure = if tension > phi_n {
                Some(BondFailure::Tension)
            } else if (ks * xi).abs() > phi_s {
                Some(BondFailure::Shear)
            } else {
                None
            };
            if let Some(mode) = failure {
                state.bonded = false;
                out.broke = Some(mode);
                if kin.overlap <= 0.0 {
                    out.friction_loss += 0.5 * ks * xi * xi + 0.5 * kn * kin.overlap * kin.overlap;
                    state.shear = 0.0;
                    return out;
                }
            }
        }
        let normal = kn * kin.overlap + damp_n;
        let mut tangential = ks * xi + damp_t;
        let mut friction_loss = 0.0;
        let mut tangential_dashpot = damp_t;
        if !state.bonded {
            let limit = self.friction * normal.max(0.0);
            if tangential.abs() > limit {
                // Coulomb slip (Eq 2): rescale so that spring + dashpot equals μ̄ F^n.
                let target = limit.copysign(tangential);
                let xi_new = (target - damp_t) / ks;
                // Energy dissipated by sliding: the work the contact absorbs, F^s v_t δt with
                // v_t averaged over the half steps before and after (the second half at the
                // next evaluation), less the change of the spring's energy (the dashpot's
                // share is lumped in).
                friction_loss = 0.5 * target * kin.tangential_velocity * dt
                    - 0.5 * ks * (xi_new * xi_new - state.shear * state.shear);
                state.slip_force = target;
                xi = xi_new;
                tangential = target;
                tangential_dashpot = 0.0;
            }
        }
        state.shear = xi;
        out.normal = normal;
        out.tangential = tangential;
        out.normal_dashpot = damp_n;
        out.tangential_dashpot = tangential_dashpot;
        out.friction_loss += friction_loss;
        out.active = true;
        out
    }
}
