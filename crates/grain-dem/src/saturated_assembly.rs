//! Grains and pore fluid stepped together (seed L142–194): after every mechanical step (or every
//! `fluid_interval` steps) the network follows the grains (−δV_p of Eq 11), the pressures are
//! advanced, the pressure forces are set on the grains for the next steps, and the grains are
//! compressed by the pressure around them (Eq 10). The coupled step is limited by both the
//! mechanical and the fluid stability limits (Eq 7, Eq 12–14) when the fluid is explicit.

use crate::pore_domains::wall_positions;
use crate::pressure_forces::{grain_pressure_forces, mean_pressure_around_grains, wall_pressures};
use crate::{Assembly, Error, PoreFluid, Side, StepBalance, StepCheck};
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};

/// How the pore pressures follow the grains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CoupledFluidStep {
    /// Explicit Eq 11 at every mechanical step: the mechanical step must also be below the
    /// fluid network's stability limit.
    Explicit,
    /// Backward Euler every `interval` mechanical steps with δt_f = interval × δt (stable at
    /// any step; the pressure forces are held between updates).
    Implicit {
        /// Mechanical steps per fluid update (≥ 1).
        interval: u64,
    },
}

/// Controls of the coupling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coupling {
    /// How the fluid is advanced.
    pub fluid_step: CoupledFluidStep,
    /// Bulk modulus K_s of the grains in Eq 10, r = r₀ (1 − p/(3K_s)) (infinite: rigid) [Pa].
    #[serde(with = "crate::serde_nonfinite")]
    pub solid_bulk_modulus: f64,
    /// Fluid updates between grain-radius updates (each re-evaluates the forces once) [-].
    pub radius_interval: u64,
}

impl Coupling {
    /// Implicit fluid every `interval` steps, rigid grains.
    pub fn implicit(interval: u64) -> Coupling {
        Coupling {
            fluid_step: CoupledFluidStep::Implicit { interval },
            solid_bulk_modulus: f64::INFINITY,
            radius_interval: 1,
        }
    }

    fn validated(self) -> Result<Self, Error> {
        if let CoupledFluidStep::Implicit { interval } = self.fluid_step {
            require("fluid_step.interval", interval as f64, "-", Allowed::POSITIVE)?;
        }
        require("radius_interval", self.radius_interval as f64, "-", Allowed::POSITIVE)?;
        if self.solid_bulk_modulus.is_nan() || self.solid_bulk_modulus <= 0.0 {
            return Err(Error::InvalidInput(format!(
                "solid_bulk_modulus {} Pa must be > 0 (infinite: rigid grains)",
                self.solid_bulk_modulus
            )));
        }
        Ok(self)
    }
}

/// The fluid volume balance summed over a run, and its worst step (V14).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FluidLedger {
    /// Fluid steps taken.
    pub steps: u64,
    /// Σ inflow over all sides [m³].
    pub inflow: f64,
    /// Σ V_p δp/K_f [m³].
    pub stored: f64,
    /// Σ δV_p from grain motion and compression [m³].
    pub pore_volume_change: f64,
    /// The largest |imbalance| of a single step [m³].
    pub worst_step: f64,
    /// Network rebuilds after a triangle turned over.
    pub rebuilds: u64,
    /// Σ of the pore-volume differences between old and new tessellations at the rebuilds,
    /// taken up by a uniform pressure shift that keeps the fluid content [m³].
    pub remap_volume: f64,
}

impl FluidLedger {
    fn add(&mut self, b: &StepBalance) {
        self.steps += 1;
        self.inflow += b.inflow.iter().sum::<f64>();
        self.stored += b.stored;
        self.pore_volume_change += b.pore_volume_change;
        self.worst_step = self.worst_step.max(b.imbalance().abs());
    }

    /// stored + pore-volume change − inflow over the run; zero up to round-off [m³].
    pub fn imbalance(&self) -> f64 {
        self.stored + self.pore_volume_change - self.inflow
    }
}

/// A grain assembly saturated by a pore fluid.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SaturatedAssembly {
    assembly: Assembly,
    fluid: PoreFluid,
    coupling: Coupling,
    /// Radii at zero pore pressure, r₀ of Eq 10 [m].
    reference_radii: Vec<f64>,
    fluid_updates: u64,
    ledger: FluidLedger,
}

/// The stability limits of the coupled step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledLimit {
    /// The mechanical limit of the contact network (Eq 7) [s].
    pub mechanical: f64,
    /// The explicit fluid limit of the network (Eq 12–14) [s].
    pub fluid: f64,
    /// The step allowed: the minimum of the two with an explicit fluid, the mechanical limit
    /// with an implicit one [s].
    pub coupled: f64,
}

impl SaturatedAssembly {
    /// Couples `fluid` (a network built on `assembly`'s grains) to `assembly`; the present radii
    /// are taken as r₀ at zero pressure. The pressure forces of the initial pressures are set at
    /// once.
    pub fn new(
        mut assembly: Assembly,
        fluid: PoreFluid,
        coupling: Coupling,
    ) -> Result<Self, Error> {
        let coupling = coupling.validated()?;
        let n = assembly.grains().len();
        let needed = fluid
            .network()
            .domains()
            .iter()
            .flat_map(|d| d.grains.iter())
            .max()
            .map_or(0, |g| g + 1);
        if needed > n {
            return Err(Error::InvalidInput(format!(
                "the fluid network has grains up to index {} but the assembly has {n}",
                needed - 1
            )));
        }
        let reference_radii = assembly.grains().radii().to_vec();
        let positions = assembly.grains().positions().to_vec();
        let mut fluid = fluid;
        fluid.set_grain_compressibility(
            coupling.solid_bulk_modulus,
            &positions,
            &reference_radii,
        )?;
        assembly.set_external_forces(&grain_pressure_forces(
            fluid.network(),
            fluid.pressures(),
            &positions,
            &reference_radii,
        ))?;
        Ok(SaturatedAssembly {
            assembly,
            fluid,
            coupling,
            reference_radii,
            fluid_updates: 0,
            ledger: FluidLedger::default(),
        })
    }

    /// The grains.
    pub fn assembly(&self) -> &Assembly {
        &self.assembly
    }
    /// The grains, e.g. to move walls between runs.
    pub fn assembly_mut(&mut self) -> &mut Assembly {
        &mut self.assembly
    }
    /// The fluid.
    pub fn fluid(&self) -> &PoreFluid {
        &self.fluid
    }
    /// The coupling controls.
    pub fn coupling(&self) -> Coupling {
        self.coupling
    }
    /// The fluid volume balance so far.
    pub fn fluid_ledger(&self) -> FluidLedger {
        self.ledger
    }

    /// The mechanical and fluid limits and the coupled step they allow.
    pub fn limit(&mut self) -> CoupledLimit {
        let mechanical = self.assembly.stability_limit().critical;
        let fluid = self.fluid.stability_limit().critical;
        let coupled = match self.coupling.fluid_step {
            CoupledFluidStep::Explicit => mechanical.min(fluid),
            CoupledFluidStep::Implicit { .. } => mechanical,
        };
        CoupledLimit { mechanical, fluid, coupled }
    }

    /// Volume-weighted mean pore pressure Σ p V_p / Σ V_p [Pa].
    pub fn mean_pressure(&self) -> f64 {
        let d = self.fluid.network().domains();
        let v: f64 = d.iter().map(|d| d.volume).sum();
        d.iter().zip(self.fluid.pressures()).map(|(d, p)| d.volume * p).sum::<f64>() / v
    }

    /// Total normal stress on a wall: the grains' contact forces plus the pressure of the fluid
    /// against it [Pa].
    pub fn total_wall_stress(&self, side: Side) -> f64 {
        let positions = self.assembly.grains().positions();
        let fluid = wall_pressures(self.fluid.network(), self.fluid.pressures(), positions);
        self.assembly.wall_stress(side) + fluid[side.index()].unwrap_or(0.0)
    }

    /// Advances `steps` mechanical steps with the fluid.
    pub fn run(&mut self, steps: u64) -> Result<(), Error> {
        let dt = self.assembly.controls().dt;
        let check = self.assembly.controls().step_check;
        if self.coupling.fluid_step == CoupledFluidStep::Explicit && check == StepCheck::Enforced {
            // Refused before the first step, like the mechanical limit.
            let limit = self.fluid.stability_limit();
            let fraction = self.assembly.controls().stability_fraction;
            if dt > fraction * limit.critical {
                return Err(Error::TimeStepAboveLimit {
                    dt,
                    critical: limit.critical,
                    fraction,
                    step: self.assembly.step_count(),
                    limited_by: "fluid network (Eq 11–14) of the coupled step",
                });
            }
        }
        let SaturatedAssembly { assembly, fluid, coupling, reference_radii, fluid_updates, ledger } =
            self;
        let coupling = *coupling;
        assembly.run_coupled(
            steps,
            |a| {
                let interval = match coupling.fluid_step {
                    CoupledFluidStep::Explicit => 1,
                    CoupledFluidStep::Implicit { interval } => interval,
                };
                if !a.step_count().is_multiple_of(interval) {
                    return Ok(());
                }
                let positions = a.grains().positions().to_vec();
                let radii = a.grains().radii().to_vec();
                // The network keeps the reference radii; Eq 10's compression is its storage.
                let walls = wall_positions(a);
                let dv = match fluid.move_grains_and_walls(&positions, reference_radii, walls) {
                    Err(Error::NetworkInverted { .. }) => {
                        // The grains have rearranged: a new network, pressures carried over.
                        let (rebuilt, remap) = fluid.rebuilt(&positions, reference_radii, walls)?;
                        *fluid = rebuilt;
                        ledger.rebuilds += 1;
                        ledger.remap_volume += remap.volume_change;
                        vec![0.0; fluid.network().domains().len()]
                    }
                    other => other?,
                };
                let balance = match coupling.fluid_step {
                    CoupledFluidStep::Explicit => {
                        // Checked before the first step; the blow-up detector runs every step.
                        fluid.step_explicit(dt, StepCheck::Unchecked, Some(&dv))?
                    }
                    CoupledFluidStep::Implicit { interval } => {
                        fluid.step_implicit_moving(dt * interval as f64, Some(&dv))?
                    }
                };
                ledger.add(&balance);
                *fluid_updates += 1;
                let p = fluid.pressures();
                a.set_external_forces(&grain_pressure_forces(
                    fluid.network(),
                    p,
                    &positions,
                    &radii,
                ))?;
                let k_s = coupling.solid_bulk_modulus;
                if k_s.is_finite() && fluid_updates.is_multiple_of(coupling.radius_interval) {
                    // Eq 10: r = r₀ (1 − p/(3 K_s)), p the mean pressure around the grain.
                    let around = mean_pressure_around_grains(fluid.network(), p, &positions);
                    let compressed: Vec<f64> = reference_radii
                        .iter()
                        .zip(&around)
                        .map(|(r0, p)| r0 * (1.0 - p / (3.0 * k_s)))
                        .collect();
                    a.set_radii(&compressed)?;
                }
                Ok(())
            },
            |_| false,
        )?;
        Ok(())
    }
}
