//! Pore-pressure evolution on a fluid network (seed L142–194): throat flow Eq 8, the pressure
//! update Eq 11 with −δV_p from grain motion, explicit stepping checked against the network's
//! stability limit (Eq 12–14), a backward-Euler step (faer sparse Cholesky),
//! drained or sealed sides, and the fluid volume balance of every step.

use crate::fluid_implicit::ImplicitFluid;
use crate::pressure_forces::grain_compression_storage;
use crate::{Error, FluidStabilityLimit, PoreNetwork, Side, StepCheck, ThroatEnd};
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};

/// Pressures beyond this multiple of the scale of the problem count as a blow-up [-].
const DIVERGENCE_FACTOR: f64 = 1e3;

/// What a side of the box does to the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FluidBoundary {
    /// Drained to a reservoir at this pressure [Pa].
    Drained(f64),
    /// No flow through it (impervious wall, undrained).
    Sealed,
}

/// Fluid volumes of one step: the inflow through each side equals the stored volume plus the
/// pore-volume change, Σ V_p δp/K_f + Σ δV_p = Σ_sides inflow (linearised mass balance, Eq 11).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepBalance {
    /// Volume that entered through each side during the step, in [`Side::ALL`] order (negative:
    /// outflow) [m³].
    pub inflow: [f64; 4],
    /// Σ V_p δp/K_f: volume stored by compressing the fluid [m³].
    pub stored: f64,
    /// Σ δV_p: pore volume created by grain motion [m³].
    pub pore_volume_change: f64,
}

impl StepBalance {
    /// stored + pore-volume change − net inflow; zero up to round-off [m³].
    pub fn imbalance(&self) -> f64 {
        self.stored + self.pore_volume_change - self.inflow.iter().sum::<f64>()
    }
    /// The volumes the imbalance is measured against: Σ |inflow| + |stored| + |δV| [m³].
    pub fn throughput(&self) -> f64 {
        self.inflow.iter().map(|v| v.abs()).sum::<f64>()
            + self.stored.abs()
            + self.pore_volume_change.abs()
    }
}

/// The linear operator of the network over the free domains: storage D_i = V_i/K_f, links
/// between free domains, and drains from a free domain to a held (boundary) one.
pub(crate) struct Operator {
    /// V_p/K_f per domain [m³/Pa].
    pub storage: Vec<f64>,
    /// Whether each domain's pressure is held by a drained side.
    pub held: Vec<bool>,
    /// Throats between free domains (i, j, C/L) [m³/(Pa·s)].
    pub links: Vec<(usize, usize, f64)>,
    /// Throats from a free domain to a held one (free i, C/L, held pressure, side index)
    /// [-, m³/(Pa·s), Pa, -].
    pub drains: Vec<(usize, f64, f64, usize)>,
}

impl Operator {
    /// y = L x over the free domains (drains on the diagonal, held rows zero).
    pub fn laplacian(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for &(i, j, t) in &self.links {
            let q = t * (x[i] - x[j]);
            y[i] += q;
            y[j] -= q;
        }
        for &(i, t, _, _) in &self.drains {
            y[i] += t * x[i];
        }
    }
}

/// The pore fluid on a network: pressures, boundary conditions, time.
///
/// A domain with a boundary edge facing a drained side is a *boundary domain* held at that side's
/// pressure (the first drained side in [`Side::ALL`] order when it faces several); every
/// other domain is free and follows Eq 11. Sealed sides pass no flow.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PoreFluid {
    network: PoreNetwork,
    boundary: [FluidBoundary; 4],
    /// Per domain: the side index whose pressure holds it.
    held: Vec<Option<usize>>,
    /// Domains held by a side beyond those facing it ([`PoreFluid::hold`]).
    extra_held: Vec<Option<usize>>,
    pressure: Vec<f64>,
    time: f64,
    steps: u64,
    stability_fraction: f64,
    pressure_scale: f64,
    /// Recomputed after a restart (the same bits: Lanczos from a fixed start vector).
    #[serde(skip)]
    limit: Option<FluidStabilityLimit>,
    /// Refactorised after a restart (the same values give the same factor).
    #[serde(skip)]
    implicit: Option<ImplicitFluid>,
    /// K_s of Eq 10 when the grains compress with the pressure (infinite: rigid) [Pa].
    #[serde(with = "crate::serde_nonfinite")]
    solid_bulk_modulus: f64,
    /// Per domain: ∂V_p/∂p from the compression of its grains [m³/Pa].
    grain_storage: Vec<f64>,
}

impl PoreFluid {
    /// Fluid at `initial_pressure` [Pa] in every free domain of `network`, with `boundary`
    /// conditions per side in [`Side::ALL`] order (left, right, bottom, top).
    pub fn new(
        network: PoreNetwork,
        boundary: [FluidBoundary; 4],
        initial_pressure: f64,
    ) -> Result<Self, Error> {
        require("initial_pressure", initial_pressure, "Pa", Allowed::FINITE)?;
        let n = network.domains().len();
        let mut fluid = PoreFluid {
            network,
            boundary: [FluidBoundary::Sealed; 4],
            held: vec![None; n],
            extra_held: vec![None; n],
            pressure: vec![initial_pressure; n],
            time: 0.0,
            steps: 0,
            stability_fraction: 1.0,
            pressure_scale: 0.0,
            limit: None,
            implicit: None,
            solid_bulk_modulus: f64::INFINITY,
            grain_storage: vec![0.0; n],
        };
        for side in Side::ALL {
            fluid.set_boundary(side, boundary[side.index()])?;
        }
        Ok(fluid)
    }

    fn refresh(&mut self) {
        self.held.iter_mut().for_each(|h| *h = None);
        let mut faces = vec![[false; 4]; self.held.len()];
        for t in self.network.throats() {
            if let ThroatEnd::Boundary(side) = t.other {
                faces[t.domain][side.index()] = true;
            }
        }
        for (k, f) in faces.iter().enumerate() {
            let drained = |s: usize| matches!(self.boundary[s], FluidBoundary::Drained(_));
            self.held[k] = Side::ALL.iter().map(|s| s.index()).find(|&s| f[s] && drained(s));
            if let Some(s) = self.extra_held[k]
                && drained(s)
            {
                self.held[k] = Some(s);
            }
        }
        for (k, h) in self.held.iter().enumerate() {
            if let Some(s) = *h
                && let FluidBoundary::Drained(p) = self.boundary[s]
            {
                self.pressure[k] = p;
            }
        }
        let mut scale = self.pressure.iter().fold(1.0_f64, |a, p| a.max(p.abs()));
        for b in self.boundary {
            if let FluidBoundary::Drained(p) = b {
                scale = scale.max(p.abs());
            }
        }
        self.pressure_scale = scale;
        self.limit = None;
        self.implicit = None;
    }

    /// Sets the condition on `side` (boundary domains of a drained side take its pressure).
    pub fn set_boundary(&mut self, side: Side, condition: FluidBoundary) -> Result<(), Error> {
        if let FluidBoundary::Drained(p) = condition {
            require("boundary pressure", p, "Pa", Allowed::FINITE)?;
        }
        self.boundary[side.index()] = condition;
        self.refresh();
        Ok(())
    }

    /// Makes domain `k` a boundary domain of `side`: held at its pressure while `side` is
    /// drained (e.g. to place a drained boundary inside the bed, away from a wall layer).
    pub fn hold(&mut self, k: usize, side: Side) -> Result<(), Error> {
        let n = self.extra_held.len();
        let slot = self
            .extra_held
            .get_mut(k)
            .ok_or_else(|| Error::InvalidInput(format!("domain {k} of {n}")))?;
        *slot = Some(side.index());
        self.refresh();
        Ok(())
    }

    /// Sets every domain pressure [Pa] (held domains keep their side's pressure).
    pub fn set_pressures(&mut self, pressure: &[f64]) -> Result<(), Error> {
        if pressure.len() != self.pressure.len() {
            return Err(Error::InvalidInput(format!(
                "{} pressures for {} domains",
                pressure.len(),
                self.pressure.len()
            )));
        }
        for &p in pressure {
            require("pressure", p, "Pa", Allowed::FINITE)?;
        }
        self.pressure.copy_from_slice(pressure);
        self.refresh();
        Ok(())
    }

    /// Allowed fraction of the stability limit for checked explicit steps (default 1) [-].
    pub fn set_stability_fraction(&mut self, fraction: f64) -> Result<(), Error> {
        self.stability_fraction =
            require("stability_fraction", fraction, "-", Allowed::new(0.0, false, 1.0, true))?;
        Ok(())
    }

    /// The network.
    pub fn network(&self) -> &PoreNetwork {
        &self.network
    }
    /// Domain pressures [Pa].
    pub fn pressures(&self) -> &[f64] {
        &self.pressure
    }
    /// The boundary conditions in [`Side::ALL`] order.
    pub fn boundary(&self) -> [FluidBoundary; 4] {
        self.boundary
    }
    /// The side holding domain `k`'s pressure, if it is a drained boundary domain.
    pub fn held_by(&self, k: usize) -> Option<Side> {
        self.held.get(k).copied().flatten().map(|s| Side::ALL[s])
    }
    /// Simulated fluid time [s].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub(crate) fn operator(&self) -> Operator {
        let k_f = self.network.fluid().bulk_modulus;
        let storage = self
            .network
            .domains()
            .iter()
            .zip(&self.grain_storage)
            .map(|(d, s)| d.volume / k_f + s)
            .collect();
        let held: Vec<bool> = self.held.iter().map(Option::is_some).collect();
        let mut links = Vec::new();
        let mut drains = Vec::new();
        for t in self.network.throats() {
            let ThroatEnd::Domain(j) = t.other else { continue };
            let i = t.domain;
            let tr = t.transmissibility();
            match (self.held[i], self.held[j]) {
                (None, None) => links.push((i, j, tr)),
                (None, Some(s)) => drains.push((i, tr, self.pressure[j], s)),
                (Some(s), None) => drains.push((j, tr, self.pressure[i], s)),
                (Some(_), Some(_)) => {}
            }
        }
        Operator { storage, held, links, drains }
    }

    /// Eq 12–14: the stability limit of the explicit step on the current network (cached until
    /// the geometry or a boundary condition changes).
    pub fn stability_limit(&mut self) -> FluidStabilityLimit {
        if let Some(l) = self.limit {
            return l;
        }
        let l = FluidStabilityLimit::of(self);
        self.limit = Some(l);
        l
    }

    /// Flow rate into the free domains from the boundary domains of `side` at the current
    /// pressures (Eq 8; negative: outflow) [m³/s].
    pub fn inflow_rate(&self, side: Side) -> f64 {
        self.operator()
            .drains
            .iter()
            .filter(|d| d.3 == side.index())
            .map(|&(i, t, p_b, _)| t * (p_b - self.pressure[i]))
            .sum()
    }

    /// Moves the network with the grains (same domains and throats, new volumes, gaps and
    /// conductances) and returns δV_p per domain for the next [`PoreFluid::step_explicit`]
    /// [m³].
    pub fn move_grains(
        &mut self,
        positions: &[[f64; 2]],
        radii: &[f64],
    ) -> Result<Vec<f64>, Error> {
        let dv = self.network.update_geometry(positions, radii)?;
        if self.solid_bulk_modulus.is_finite() {
            self.grain_storage =
                grain_compression_storage(&self.network, positions, radii, self.solid_bulk_modulus);
        }
        self.limit = None;
        // Same domains and throats: the pattern and its symbolic factorisation stay.
        if let Some(solver) = self.implicit.as_mut() {
            solver.values_changed();
        }
        Ok(dv)
    }

    /// Grains of bulk modulus `solid_bulk_modulus` K_s that compress with the pressure around
    /// them (Eq 10), r = r₀ (1 − p/(3K_s)): the network keeps the grains at their reference radii
    /// r₀ (`radii`, at zero pressure) and each domain gains the storage ∂V_p/∂p of its grains'
    /// compression, so the pressure and the radii are advanced together
    /// ([`crate::grain_compression_storage`]). Infinite: rigid grains [Pa].
    pub fn set_grain_compressibility(
        &mut self,
        solid_bulk_modulus: f64,
        positions: &[[f64; 2]],
        radii: &[f64],
    ) -> Result<(), Error> {
        if solid_bulk_modulus.is_nan() || solid_bulk_modulus <= 0.0 {
            return Err(Error::InvalidInput(format!(
                "solid_bulk_modulus {solid_bulk_modulus} Pa must be > 0 (infinite: rigid grains)"
            )));
        }
        self.solid_bulk_modulus = solid_bulk_modulus;
        self.grain_storage = if solid_bulk_modulus.is_finite() {
            grain_compression_storage(&self.network, positions, radii, solid_bulk_modulus)
        } else {
            vec![0.0; self.pressure.len()]
        };
        self.limit = None;
        if let Some(solver) = self.implicit.as_mut() {
            solver.values_changed();
        }
        Ok(())
    }

    /// K_s of Eq 10 (infinite: rigid grains) [Pa].
    pub fn solid_bulk_modulus(&self) -> f64 {
        self.solid_bulk_modulus
    }

    /// Moves the network with the grains and the walls (the wall strips of
    /// [`PoreNetwork::set_walls`]) and returns δV_p per domain [m³].
    pub fn move_grains_and_walls(
        &mut self,
        positions: &[[f64; 2]],
        radii: &[f64],
        walls: [Option<f64>; 4],
    ) -> Result<Vec<f64>, Error> {
        self.network.set_walls(walls);
        self.move_grains(positions, radii)
    }

    fn check_volume_change(&self, volume_change: Option<&[f64]>) -> Result<(), Error> {
        let n = self.pressure.len();
        match volume_change {
            Some(dv) if dv.len() != n => {
                Err(Error::InvalidInput(format!("{} volume changes for {n} domains", dv.len())))
            }
            Some(dv) => {
                for &v in dv {
                    require("volume_change", v, "m³", Allowed::FINITE)?;
                }
                Ok(())
            }
            None => Ok(()),
        }
    }

    /// One explicit step of Eq 11, δp = (K_f/V_p)(−δV_p − Σ_j q_j δt), with the flows of Eq 8 at
    /// the current pressures and `volume_change` δV_p per domain (None: rigid grains; held
    /// domains ignore theirs) [m³].
    ///
    /// With [`StepCheck::Enforced`] a step above the allowed fraction of the stability limit is
    /// refused ([`Error::TimeStepAboveLimit`]); a run that blows up stops with
    /// [`Error::Instability`] (non-finite pressure, or one beyond 1,000 × the scale of the
    /// boundary, initial and grain-driven pressures).
    pub fn step_explicit(
        &mut self,
        dt: f64,
        check: StepCheck,
        volume_change: Option<&[f64]>,
    ) -> Result<StepBalance, Error> {
        require("dt", dt, "s", Allowed::POSITIVE)?;
        self.check_volume_change(volume_change)?;
        if check == StepCheck::Enforced {
            let limit = self.stability_limit();
            if dt > self.stability_fraction * limit.critical {
                return Err(Error::TimeStepAboveLimit {
                    dt,
                    critical: limit.critical,
                    fraction: self.stability_fraction,
                    step: self.steps,
                    limited_by: "fluid network (Eq 11–14)",
                });
            }
        }
        let op = self.operator();
        let mut outflow = vec![0.0; self.pressure.len()];
        op.laplacian(&self.pressure, &mut outflow);
        let mut balance = StepBalance::default();
        for &(i, t, p_b, side) in &op.drains {
            outflow[i] -= t * p_b;
            balance.inflow[side] += t * (p_b - self.pressure[i]) * dt;
        }
        let mut grain_scale = 0.0_f64;
        for (k, d) in op.storage.iter().enumerate() {
            if op.held[k] {
                continue;
            }
            let dv = volume_change.map_or(0.0, |v| v[k]);
            let dp = (-dv - outflow[k] * dt) / d;
            self.pressure[k] += dp;
            balance.stored += d * dp;
            balance.pore_volume_change += dv;
            grain_scale = grain_scale.max(dv.abs() / d);
        }
        self.pressure_scale += grain_scale;
        self.steps += 1;
        self.time += dt;
        let bound = DIVERGENCE_FACTOR * self.pressure_scale;
        if let Some((k, p)) =
            self.pressure.iter().enumerate().find(|(_, p)| !p.is_finite() || p.abs() > bound)
        {
            return Err(Error::Instability {
                step: self.steps,
                time: self.time,
                cause: format!(
                    "pore pressure {p:e} Pa in domain {k} beyond {bound:e} Pa (explicit fluid \
                     step {dt:e} s)"
                ),
            });
        }
        Ok(balance)
    }

    /// One backward-Euler step for rigid grains: (D/δt + L) p⁺ = D p/δt + b, D = V_p/K_f, with
    /// the flows of Eq 8 at the new pressures. Unconditionally stable; the factorisation is kept
    /// while δt, the geometry and the boundary conditions stay the same.
    pub fn step_implicit(&mut self, dt: f64) -> Result<StepBalance, Error> {
        self.step_implicit_moving(dt, None)
    }

    /// One backward-Euler step of Eq 11 with `volume_change` δV_p per domain from grain motion
    /// (see [`PoreFluid::move_grains`]; None: rigid grains):
    /// (D/δt + L) p⁺ = D p/δt − δV_p/δt + b. After a move the numeric factorisation is redone
    /// on the kept symbolic one.
    pub fn step_implicit_moving(
        &mut self,
        dt: f64,
        volume_change: Option<&[f64]>,
    ) -> Result<StepBalance, Error> {
        require("dt", dt, "s", Allowed::POSITIVE)?;
        self.check_volume_change(volume_change)?;
        let op = self.operator();
        if self.implicit.is_none() {
            self.implicit = Some(ImplicitFluid::new(self.network.domains().len(), &op.links)?);
        }
        let old = self.pressure.clone();
        let mut rhs: Vec<f64> = op.storage.iter().zip(&old).map(|(d, p)| d * p / dt).collect();
        for (k, r) in rhs.iter_mut().enumerate() {
            if op.held[k] {
                *r = old[k];
            } else if let Some(dv) = volume_change {
                *r -= dv[k] / dt;
            }
        }
        for &(i, t, p_b, _) in &op.drains {
            rhs[i] += t * p_b;
        }
        if let Some(solver) = self.implicit.as_mut() {
            solver.solve(self.steps, 1.0 / dt, &op, &mut rhs)?;
        }
        self.pressure.copy_from_slice(&rhs);
        let mut balance = StepBalance::default();
        for (k, d) in op.storage.iter().enumerate() {
            if !op.held[k] {
                balance.stored += d * (self.pressure[k] - old[k]);
                balance.pore_volume_change += volume_change.map_or(0.0, |v| v[k]);
            }
        }
        for &(i, t, p_b, side) in &op.drains {
            balance.inflow[side] += t * (p_b - self.pressure[i]) * dt;
        }
        self.steps += 1;
        self.time += dt;
        if let Some((k, p)) = self.pressure.iter().enumerate().find(|(_, p)| !p.is_finite()) {
            return Err(Error::Instability {
                step: self.steps,
                time: self.time,
                cause: format!("pore pressure {p:e} Pa in domain {k} (implicit fluid step)"),
            });
        }
        Ok(balance)
    }

    /// The steady pressures L p = b for the current boundary conditions (an error when some
    /// free domains are not connected to a drained side) [Pa].
    pub fn steady_state(&self) -> Result<Vec<f64>, Error> {
        let op = self.operator();
        if op.drains.is_empty() {
            return Err(Error::InvalidInput(
                "a steady state needs a drained side connected to a free domain".into(),
            ));
        }
        let mut solver = ImplicitFluid::new(self.network.domains().len(), &op.links)?;
        let mut rhs: Vec<f64> = (0..op.storage.len())
            .map(|k| if op.held[k] { self.pressure[k] } else { 0.0 })
            .collect();
        for &(i, t, p_b, _) in &op.drains {
            rhs[i] += t * p_b;
        }
        solver.solve(self.steps, 0.0, &op, &mut rhs)?;
        Ok(rhs)
    }
}
