//! Two-dimensional discrete element method for dry sediment (SPEC §3.5; Jain & Juanes 2009).
//!
//! Disks with linear contacts, incremental shear springs, Coulomb slip and breakable contact
//! bonds (Eq 1–5), viscous dashpots, velocity-Verlet integration with a stability limit computed
//! from the actual stiffnesses, masses and inertias of the contact network (Eq 6–7), rigid and servo walls, and the
//! settling, consolidation and oedometric-compaction procedures (L244–270). Forces are computed
//! in parallel with rayon and summed in a fixed order, so a run gives the same bits on any
//! number of threads.

mod assembly;
mod atomic_write;
mod checkpoint;
mod contact_model;
mod controls;
mod disk_triangle_area;
mod energy_ledger;
mod error;
mod fluid_implicit;
mod fluid_properties;
mod fluid_remap;
mod fluid_stability;
mod grains;
mod neighbour_list;
mod network_limit;
mod parallel_pass;
mod placement;
mod pore_domains;
mod pore_flow;
mod pressure_forces;
mod procedures;
mod saturated_assembly;
mod serde_nonfinite;
mod settling_problem;
mod stability;
mod time_series;
mod undrained_compaction;
mod uniaxial_flow;
mod verify_cases;
mod verify_fluid_cases;
mod vtk_output;
mod walls;

pub use assembly::{Assembly, BrokenBond, Contact, StepReport};
pub use contact_model::{BondFailure, ContactModel, ContactState};
pub use controls::{Controls, StepCheck};
pub use energy_ledger::EnergyLedger;
pub use error::Error;
pub use fluid_properties::FluidProperties;
pub use fluid_remap::Remap;
pub use fluid_stability::FluidStabilityLimit;
pub use grains::{Grains, OUT_OF_PLANE_WIDTH};
pub use placement::Placement;
pub use pore_domains::{DomainMerging, PoreDomain, PoreNetwork, Throat, ThroatEnd};
pub use pore_flow::{FluidBoundary, PoreFluid, StepBalance};
pub use pressure_forces::{
    grain_compression_storage, grain_pressure_forces, mean_pressure_around_grains, wall_pressures,
};
pub use procedures::{
    CompactionPoint, LoadLeg, StaticCriterion, StaticState, consolidate_isotropic,
    oedometric_compaction, settle, unbalanced_force_ratio, window_porosity,
};
pub use saturated_assembly::{
    CoupledFluidStep, CoupledLimit, Coupling, FluidLedger, SaturatedAssembly,
};
pub use settling_problem::{Packing, SettlingProblem};
pub use stability::{CONTACT_CHANGE, RECOMPUTE_INTERVAL, SAFETY_FACTOR, StabilityLimit};
pub use time_series::{RunMetadata, TIME_SERIES_COLUMNS, TimeSeries};
pub use undrained_compaction::{
    BIOT_CSV_COLUMNS, BiotResult, SaturatedPoint, UndrainedCompactionTest,
};
pub use uniaxial_flow::{
    FlowRecord, FluidStepping, PROFILE_TIMES, PressureProfile, UniaxialFlowResult, UniaxialFlowTest,
};
pub use verify_cases::{k0_test, verification_cases};
pub use vtk_output::{VtkSeries, fluid_frame_xml, frame_xml};
pub use walls::{BoxWalls, Side, Wall, WallMotion};
