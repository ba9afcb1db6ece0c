//! The undrained uniaxial compaction test (seed L336–343, Fig 80; V3): a settled sample is
//! consolidated isotropically (drained, p = 0), sealed and compacted uniaxially; the same test
//! is run dry; the Biot coefficient b is fitted so that σ − b p (Eq 27) recovers the dry curve
//! and compared with the closed form b = 1 − K/K_s.
//!
//! Eq 10 is a sphere's law, r = r₀(1 − p/(3K_s)): a disk's area changes by −2p/(3K_s), so the
//! modulus of the solid in the 2D closed form is K_s,2D = 3K_s/2, and K is the drained 2D bulk
//! modulus Δσ_m/Δε_v of the dry sample (σ_m = (σ_v + σ_h)/2; in uniaxial strain ε_v = ε).

use crate::atomic_write::write_atomically;
use crate::{
    Assembly, CompactionPoint, ContactModel, CoupledFluidStep, Coupling, Error, FluidBoundary,
    FluidProperties, LoadLeg, PoreFluid, PoreNetwork, SaturatedAssembly, SettlingProblem, Side,
    StaticCriterion, WallMotion, consolidate_isotropic, oedometric_compaction, settle,
};
use seep_core::{Allowed, require};
use std::path::Path;

/// Configuration of the undrained compaction test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UndrainedCompactionTest {
    /// Number of grains (radii uniform in [1, 5/3] cm, the settling benchmark's placement).
    pub grains: usize,
    /// Seed of the placement.
    pub seed: u64,
    /// Normal stiffness k_n [N/m].
    pub normal_stiffness: f64,
    /// k_n/k_s [-].
    pub stiffness_ratio: f64,
    /// Friction coefficient μ̄ between grains (walls frictionless) [-].
    pub friction: f64,
    /// Bond strengths σ̄_c = τ̄_c, bonds made at the consolidated state [Pa].
    pub bond_strength: f64,
    /// The pore fluid (K_f of Eq 11).
    pub fluid: FluidProperties,
    /// K_s of Eq 10 [Pa].
    pub solid_bulk_modulus: f64,
    /// Isotropic confining stress before sealing [Pa].
    pub confining_stress: f64,
    /// Vertical strain of the compaction [-].
    pub strain: f64,
    /// Top-wall speed [m/s].
    pub speed: f64,
    /// Mechanical steps between records.
    pub record_every: u64,
}

impl UndrainedCompactionTest {
    /// The report's test (L340): 1,000 grains, r_min = 1 cm, k_n = 1e7 N/m, k_n/k_s = 2.5,
    /// K_f = 1e7 Pa, 0.1 MPa isotropic, `bond_strength` 1e6 Pa (cemented) or 1e2 Pa
    /// (unconsolidated). K_s is not given: 1e7 Pa = k_n/w ("grain and fluid compressibilities
    /// comparable", L343). μ̄ = 0.5 as in the K0 test; ε = 0.5 % at 2 cm/s.
    pub fn report(grains: usize, bond_strength: f64) -> Self {
        UndrainedCompactionTest {
            grains,
            seed: 2009,
            normal_stiffness: 1e7,
            stiffness_ratio: 2.5,
            friction: 0.5,
            bond_strength,
            fluid: FluidProperties { viscosity: 1e-3, bulk_modulus: 1e7 },
            solid_bulk_modulus: 1e7,
            confining_stress: 1e5,
            strain: 5e-3,
            speed: 0.02,
            record_every: 200,
        }
    }

    fn model(&self) -> Result<ContactModel, Error> {
        let k_s = self.normal_stiffness / self.stiffness_ratio;
        ContactModel::new(self.normal_stiffness, k_s, self.friction)?
            .with_damping(2000.0, 1000.0)?
            .with_wall_friction(0.0)?
            .with_bond_strength(self.bond_strength, self.bond_strength)
    }

    /// The consolidated, bonded sample: settled under gravity, gravity off, isotropic
    /// consolidation to the confining stress with servo walls (drained: no fluid yet), bonds at
    /// every contact.
    pub fn consolidated_sample(&self) -> Result<Assembly, Error> {
        require("stiffness_ratio", self.stiffness_ratio, "-", Allowed::POSITIVE)?;
        require("strain", self.strain, "-", Allowed::open(0.0, 0.2))?;
        require("speed", self.speed, "m/s", Allowed::POSITIVE)?;
        require("record_every", self.record_every as f64, "-", Allowed::POSITIVE)?;
        let mut a = SettlingProblem { count: self.grains, seed: self.seed }.assembly(0.15)?;
        settle(&mut a, StaticCriterion::PEER)?;
        a.set_gravity(0.0)?;
        a.set_model(self.model()?);
        let criterion = StaticCriterion::CONSOLIDATED;
        consolidate_isotropic(&mut a, self.confining_stress, 0.01, 0.05, criterion)?;
        for side in Side::ALL {
            a.walls_mut().set_motion(side, WallMotion::Fixed)?;
        }
        a.bond_contacts()?;
        Ok(a)
    }

    /// Runs the dry and the undrained compaction from the same consolidated sample.
    pub fn run(&self) -> Result<BiotResult, Error> {
        let sample = self.consolidated_sample()?;
        self.run_on(&sample)
    }

    /// Runs both compactions from `sample` (see [`UndrainedCompactionTest::consolidated_sample`]).
    pub fn run_on(&self, sample: &Assembly) -> Result<BiotResult, Error> {
        let leg = LoadLeg { speed: self.speed, strain: self.strain, stress_floor: 0.0 };
        let mut dry_sample = sample.clone();
        let dry = oedometric_compaction(&mut dry_sample, &[leg], self.record_every)?;
        let network = PoreNetwork::from_assembly(sample, self.fluid)?;
        let fluid = PoreFluid::new(network, [FluidBoundary::Sealed; 4], 0.0)?;
        let coupling = Coupling {
            fluid_step: CoupledFluidStep::Implicit { interval: 1 },
            solid_bulk_modulus: self.solid_bulk_modulus,
            radius_interval: 1,
        };
        let mut s = SaturatedAssembly::new(sample.clone(), fluid, coupling)?;
        let h0 = s.assembly().box_height();
        s.assembly_mut().walls_mut().set_motion(Side::Top, WallMotion::Velocity(self.speed))?;
        let record = |s: &SaturatedAssembly| SaturatedPoint {
            strain: (h0 - s.assembly().box_height()) / h0,
            total_vertical_stress: s.total_wall_stress(Side::Top),
            total_horizontal_stress: 0.5
                * (s.total_wall_stress(Side::Left) + s.total_wall_stress(Side::Right)),
            pressure: s.mean_pressure(),
        };
        // The dry leg's step budget and chunks, so both curves are recorded at the same strains.
        let dt = s.assembly().controls().dt;
        let budget = (self.strain * h0 / (self.speed * dt)).ceil() as u64;
        let mut saturated = vec![record(&s)];
        let mut taken = 0;
        while taken < budget {
            let chunk = self.record_every.min(budget - taken);
            s.run(chunk)?;
            taken += chunk;
            saturated.push(record(&s));
        }
        Ok(BiotResult::fit(self, dry, saturated, s.fluid_ledger().imbalance()))
    }
}

/// One record of the undrained compaction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaturatedPoint {
    /// Vertical strain, compression positive [-].
    pub strain: f64,
    /// Total vertical stress on the top wall (grains + fluid) [Pa].
    pub total_vertical_stress: f64,
    /// Total horizontal stress, mean of the side walls [Pa].
    pub total_horizontal_stress: f64,
    /// Volume-weighted mean pore pressure [Pa].
    pub pressure: f64,
}

/// The dry and undrained curves and the Biot coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct BiotResult {
    /// The dry compaction.
    pub dry: Vec<CompactionPoint>,
    /// The undrained compaction at the same strains.
    pub saturated: Vec<SaturatedPoint>,
    /// b of Eq 27 fitted by least squares so that σ − b p matches the dry σ_v [-].
    pub fitted_biot: f64,
    /// The largest |σ − b p − σ_dry| over the curve, relative to the dry stress increase
    /// σ_dry(ε) − σ_dry(0) at the end [-].
    pub recovery_error: f64,
    /// The drained 2D bulk modulus K = Δσ_m/Δε_v of the dry curve (secant over the leg) [Pa].
    pub drained_bulk_modulus: f64,
    /// b = 1 − K/K_s,2D with K_s,2D = 3K_s/2 [-].
    pub closed_form_biot: f64,
    /// Fluid volume imbalance over the undrained run [m³].
    pub fluid_imbalance: f64,
}

impl BiotResult {
    fn fit(
        test: &UndrainedCompactionTest,
        dry: Vec<CompactionPoint>,
        saturated: Vec<SaturatedPoint>,
        fluid_imbalance: f64,
    ) -> Self {
        let pairs = || dry.iter().zip(&saturated).skip(1);
        let (num, den) = pairs().fold((0.0, 0.0), |(n, d), (dp, sp)| {
            (
                n + sp.pressure * (sp.total_vertical_stress - dp.vertical_stress),
                d + sp.pressure.powi(2),
            )
        });
        let fitted_biot = if den > 0.0 { num / den } else { f64::NAN };
        let (first, last) = (dry[0], dry[dry.len() - 1]);
        let rise = last.vertical_stress - first.vertical_stress;
        let recovery_error = pairs()
            .map(|(dp, sp)| {
                (sp.total_vertical_stress - fitted_biot * sp.pressure - dp.vertical_stress).abs()
            })
            .fold(0.0, f64::max)
            / rise.abs();
        let mean = |p: &CompactionPoint| 0.5 * (p.vertical_stress + p.horizontal_stress);
        let drained_bulk_modulus = (mean(&last) - mean(&first)) / (last.strain - first.strain);
        let closed_form_biot = 1.0 - drained_bulk_modulus / (1.5 * test.solid_bulk_modulus);
        BiotResult {
            dry,
            saturated,
            fitted_biot,
            recovery_error,
            drained_bulk_modulus,
            closed_form_biot,
            fluid_imbalance,
        }
    }
}

/// Header of [`BiotResult::write_csv`].
pub const BIOT_CSV_COLUMNS: &str = "strain,dry_vertical_stress_pa,dry_horizontal_stress_pa,\
total_vertical_stress_pa,total_horizontal_stress_pa,pore_pressure_pa,recovered_stress_pa";

impl BiotResult {
    /// Writes both curves, one row per record, with σ − b p of the fitted b (atomically).
    pub fn write_csv(&self, path: &Path) -> Result<(), Error> {
        let mut out = String::from(BIOT_CSV_COLUMNS);
        out.push('\n');
        for (d, s) in self.dry.iter().zip(&self.saturated) {
            out.push_str(&format!(
                "{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
                d.strain,
                d.vertical_stress,
                d.horizontal_stress,
                s.total_vertical_stress,
                s.total_horizontal_stress,
                s.pressure,
                s.total_vertical_stress - self.fitted_biot * s.pressure
            ));
        }
        write_atomically(path, out.as_bytes())
    }
}
