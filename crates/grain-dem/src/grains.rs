//! The disks: radius, mass π r² w ρ_s (w = 1 m), moment of inertia ½ m r², position, velocity,
//! angle and spin, stored as arrays (structure of arrays) for the force loops.

use crate::Error;
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Out-of-plane width of the 2D assembly, w = 1 m as in PFC2D (L131).
pub const OUT_OF_PLANE_WIDTH: f64 = 1.0;

/// A set of disks of one solid density.
///
/// Mass m = π r² w ρ_s (the report's "2π r²" at L131 is a slip: a disk of unit width has area
/// π r²), moment of inertia I = ½ m r² about the centre. A `mass_scaling` factor > 1 multiplies
/// both (density scaling for quasi-static runs; reported in run metadata when on). The
/// per-grain accessors take a storage index `k < len()` and panic otherwise, as slice indexing
/// does; [`Grains::set_motion`] returns an error instead.
///
/// ```
/// let g = grain_dem::Grains::new(2650.0, &[[0.0, 0.0]], &[0.01])?;
/// assert!((g.mass(0) - 2650.0 * std::f64::consts::PI * 1e-4).abs() < 1e-12);
/// # Ok::<(), grain_dem::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grains {
    pub(crate) density: f64,
    pub(crate) mass_scaling: f64,
    pub(crate) id: Vec<u32>,
    pub(crate) radius: Vec<f64>,
    pub(crate) mass: Vec<f64>,
    pub(crate) inertia: Vec<f64>,
    pub(crate) position: Vec<[f64; 2]>,
    pub(crate) velocity: Vec<[f64; 2]>,
    pub(crate) angle: Vec<f64>,
    pub(crate) spin: Vec<f64>,
    /// Force x, force y [N] and torque [N·m] from the last force evaluation.
    pub(crate) force: Vec<[f64; 3]>,
    /// The dissipative part of `force` (dashpots, local damping) [N, N, N·m]: the energy
    /// ledger takes its work from the kicks, where it is exact.
    pub(crate) dissipative: Vec<[f64; 3]>,
    /// A constant external force on each grain (pore-fluid pressure) [N]; empty when none.
    #[serde(default)]
    pub(crate) external: Vec<[f64; 2]>,
}

impl Grains {
    /// Disks at rest at `positions` [m] with `radii` [m] and solid density `density` [kg/m³].
    pub fn new(density: f64, positions: &[[f64; 2]], radii: &[f64]) -> Result<Self, Error> {
        require("density", density, "kg/m³", Allowed::POSITIVE)?;
        if positions.len() != radii.len() {
            return Err(Error::InvalidInput(format!(
                "{} positions but {} radii",
                positions.len(),
                radii.len()
            )));
        }
        if radii.len() > u32::MAX as usize / 2 {
            return Err(Error::InvalidInput("too many grains".into()));
        }
        for (k, p) in positions.iter().enumerate() {
            require("radius", radii[k], "m", Allowed::POSITIVE)?;
            require("position.x", p[0], "m", Allowed::FINITE)?;
            require("position.y", p[1], "m", Allowed::FINITE)?;
        }
        let n = radii.len();
        let mut grains = Grains {
            density,
            mass_scaling: 1.0,
            id: (0..n as u32).collect(),
            radius: radii.to_vec(),
            mass: vec![0.0; n],
            inertia: vec![0.0; n],
            position: positions.to_vec(),
            velocity: vec![[0.0; 2]; n],
            angle: vec![0.0; n],
            spin: vec![0.0; n],
            force: vec![[0.0; 3]; n],
            dissipative: vec![[0.0; 3]; n],
            external: Vec::new(),
        };
        grains.update_masses();
        Ok(grains)
    }

    fn update_masses(&mut self) {
        for k in 0..self.radius.len() {
            let r = self.radius[k];
            let m = PI * r * r * OUT_OF_PLANE_WIDTH * self.density * self.mass_scaling;
            self.mass[k] = m;
            self.inertia[k] = 0.5 * m * r * r;
        }
    }

    /// Multiplies every mass and inertia by `factor` ≥ 1 (density scaling) [-].
    pub fn with_mass_scaling(mut self, factor: f64) -> Result<Self, Error> {
        self.mass_scaling =
            require("mass_scaling", factor, "-", Allowed::new(1.0, true, f64::INFINITY, false))?;
        self.update_masses();
        Ok(self)
    }

    /// Sets the velocity [m/s] and spin [rad/s] of grain `k`.
    pub fn set_motion(&mut self, k: usize, velocity: [f64; 2], spin: f64) -> Result<(), Error> {
        if k >= self.len() {
            return Err(Error::InvalidInput(format!("grain {k} of {}", self.len())));
        }
        require("velocity.x", velocity[0], "m/s", Allowed::FINITE)?;
        require("velocity.y", velocity[1], "m/s", Allowed::FINITE)?;
        require("spin", spin, "rad/s", Allowed::FINITE)?;
        self.velocity[k] = velocity;
        self.spin[k] = spin;
        Ok(())
    }

    /// The external force on grain `k` set by [`crate::Assembly::set_external_forces`] [N].
    pub fn external_force(&self, k: usize) -> [f64; 2] {
        self.external.get(k).copied().unwrap_or([0.0; 2])
    }

    /// Number of grains.
    pub fn len(&self) -> usize {
        self.radius.len()
    }
    /// Whether there are no grains.
    pub fn is_empty(&self) -> bool {
        self.radius.is_empty()
    }
    /// Solid density ρ_s (before mass scaling) [kg/m³].
    pub fn density(&self) -> f64 {
        self.density
    }
    /// Density-scaling factor applied to masses and inertias [-].
    pub fn mass_scaling(&self) -> f64 {
        self.mass_scaling
    }
    /// Input index of grain `k` (grains are stored in spatial order).
    pub fn id(&self, k: usize) -> u32 {
        self.id[k]
    }
    /// Radius of grain `k` [m].
    pub fn radius(&self, k: usize) -> f64 {
        self.radius[k]
    }
    /// Mass of grain `k` [kg].
    pub fn mass(&self, k: usize) -> f64 {
        self.mass[k]
    }
    /// Moment of inertia of grain `k` [kg·m²].
    pub fn inertia(&self, k: usize) -> f64 {
        self.inertia[k]
    }
    /// Centre of grain `k` [m].
    pub fn position(&self, k: usize) -> [f64; 2] {
        self.position[k]
    }
    /// Centres of all grains, by storage index [m].
    pub fn positions(&self) -> &[[f64; 2]] {
        &self.position
    }
    /// Radii of all grains, by storage index [m].
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }
    /// Velocity of grain `k` [m/s].
    pub fn velocity(&self, k: usize) -> [f64; 2] {
        self.velocity[k]
    }
    /// Rotation angle of grain `k` [rad].
    pub fn angle(&self, k: usize) -> f64 {
        self.angle[k]
    }
    /// Spin (angular velocity) of grain `k` [rad/s].
    pub fn spin(&self, k: usize) -> f64 {
        self.spin[k]
    }
    /// Net force [N, N] and torque [N·m] on grain `k` at the last step.
    pub fn force(&self, k: usize) -> [f64; 3] {
        self.force[k]
    }
    /// Smallest and largest radius [m].
    pub fn radius_range(&self) -> (f64, f64) {
        self.radius.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), &r| (a.min(r), b.max(r)))
    }
    /// Total solid area Σ π r² [m²].
    pub fn solid_area(&self) -> f64 {
        self.radius.iter().map(|r| PI * r * r).sum()
    }
    /// Total linear momentum Σ m v [kg·m/s].
    pub fn momentum(&self) -> [f64; 2] {
        let mut p = [0.0; 2];
        for k in 0..self.len() {
            p[0] += self.mass[k] * self.velocity[k][0];
            p[1] += self.mass[k] * self.velocity[k][1];
        }
        p
    }
    /// Reorders the grains along a row-major grid of `cell` [m] cells so that neighbours are near
    /// in memory; `id` keeps the input order.
    pub(crate) fn sort_spatially(&mut self, cell: f64) {
        let n = self.len();
        if n == 0 {
            return;
        }
        let (mut x0, mut y0, mut x1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for p in &self.position {
            x0 = x0.min(p[0]);
            y0 = y0.min(p[1]);
            x1 = x1.max(p[0]);
        }
        let nx = ((x1 - x0) / cell) as u64 + 1;
        let key = |p: [f64; 2]| ((p[1] - y0) / cell) as u64 * nx + ((p[0] - x0) / cell) as u64;
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&k| (key(self.position[k]), k));
        fn take<T: Copy>(v: &[T], order: &[usize]) -> Vec<T> {
            order.iter().map(|&k| v[k]).collect()
        }
        self.id = take(&self.id, &order);
        self.radius = take(&self.radius, &order);
        self.mass = take(&self.mass, &order);
        self.inertia = take(&self.inertia, &order);
        self.position = take(&self.position, &order);
        self.velocity = take(&self.velocity, &order);
        self.angle = take(&self.angle, &order);
        self.spin = take(&self.spin, &order);
        self.force = take(&self.force, &order);
        self.dissipative = take(&self.dissipative, &order);
        if !self.external.is_empty() {
            self.external = take(&self.external, &order);
        }
    }
}
