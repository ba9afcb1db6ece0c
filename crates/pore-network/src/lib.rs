//! Lattice pore-network models (SPEC §3.4; Holtzman & Juanes 2010, 2011).
//!
//! - [`Network`]: a validated pore/throat graph (A = πr², k = r²/8, entry pressure 2γ/r),
//!   built from [`NetworkData`], by [`SquareLattice`] or from the JSON file format
//!   ([`read_network`], [`write_network`]; `docs/pore-network.md`).
//! - [`invade`]: quasi-static invasion percolation with and without trapping, O(N log N).
//! - Outputs: [`write_invasion_csv`], [`write_capillary_pressure_saturation_csv`],
//!   [`write_network_vtp`] (ParaView), [`write_invasion_svg`].
//! - [`drain`]: viscous drainage with explicit (stability limit enforced) or implicit (faer
//!   Cholesky or MIC(0)-preconditioned CG, [`LinearSolver`])
//!   pressure updates; the pressure halo. [`drain_with`] adds progress reports and
//!   checkpoints ([`DrainageCheckpoint`]) from which a run resumes to the same bits.
//! - [`LatticeMechanics`]: the deformable lattice, grains joined by Hertzian springs across the
//!   throats in quasi-static balance with the pore pressures (Newton, faer Cholesky).
//! - [`dissociate`]: hydrate dissociation (Kim–Bishnoi per crystal, gas clusters with one
//!   pressure, capillary invasion, backward-Euler water) and the report's runs
//!   ([`DissociationScene`], Fig 94–97).
//! - [`single_phase_flow`]: steady Darcy/Stokes flow across the network and its permeability.
//! - [`pattern_features`], [`classify`], [`run_phase_diagram`]: CF/VF classification and the
//!   Ca*–λ phase diagram (rayon, shards).
//! - [`box_counting_dimension`], [`mass_radius_dimension`], [`sandbox_dimension`]: mass fractal
//!   dimension of a pattern.
//!
//! ```
//! use pore_network::{Injection, InvasionOptions, SquareLattice, StopAt, invade};
//! let net = SquareLattice::report(40, 0.5, Injection::Face).build(42)?;
//! let inv = invade(&net, InvasionOptions { trapping: true, stop: StopAt::Breakthrough })?;
//! assert!(inv.breakthrough.is_some());
//! # Ok::<(), pore_network::Error>(())
//! ```

mod arrival_model;
mod deformable_lattice;
mod deformed_throats;
mod dissociation_scene;
mod drainage_checkpoint;
mod error;
mod fractal_dimension;
mod fracture_regime;
mod front;
mod huge_pages;
mod hydrate_dissociation;
mod implicit_pressure;
mod invasion_output;
mod invasion_percolation;
mod nested_dissection;
mod network;
mod network_file;
mod pattern_regime;
mod phase_diagram;
mod pressure_cg;
mod rank_queue;
mod single_phase_flow;
mod split_cholesky;
mod square_lattice;
mod union_find;
mod verify_cases;
mod verify_dissociation;
mod verify_drainage;
mod verify_fracturing;
mod viscous_drainage;

pub use deformable_lattice::{
    Confinement, DEFAULT_COHESION, LatticeMechanics, MECHANICS_MAX_ITERATIONS, MECHANICS_TOLERANCE,
    MechanicsParameters, MechanicsSolve,
};
pub use dissociation_scene::{DissociationScene, HydrateBlocks};
pub use drainage_checkpoint::{
    CheckpointSolver, DRAINAGE_CHECKPOINT_FORMAT, DRAINAGE_CHECKPOINT_VERSION, DrainageCheckpoint,
    network_fingerprint,
};
pub use error::Error;
pub use fractal_dimension::{
    FractalFit, box_counting_dimension, box_sizes, mass_radius_dimension, sandbox_dimension,
};
pub use fracture_regime::{FR_SHARE, classify_deformable, fracture_share};
pub use hydrate_dissociation::{
    Dissociation, DissociationControls, DissociationEvent, DissociationParameters,
    DissociationPhysics, DissociationRecord, dissociate, dissociate_deforming, partially_drained,
};
pub use invasion_output::{
    capillary_pressure_saturation_csv, invasion_csv, invasion_svg, network_vtp, pressure_svg,
    write_capillary_pressure_saturation_csv, write_invasion_csv, write_invasion_svg,
    write_network_vtp,
};
pub use invasion_percolation::{
    Invasion, InvasionOptions, InvasionStep, NOT_INVADED, StopAt, invade,
};
pub use network::{DEFAULT_SURFACE_TENSION, Network, NetworkData};
pub use network_file::{
    NETWORK_FORMAT, NETWORK_FORMAT_VERSION, network_to_json, parse_network, read_network,
    write_atomically, write_network,
};
pub use pattern_regime::{CF_TRAPPING_SHARE, PatternFeatures, Regime, classify, pattern_features};
pub use phase_diagram::{
    PHASE_CSV_HEADER, PHASE_DIAGRAM_MODULUS, PhasePoint, PhaseResult, fracture_grid, phase_grid,
    run_phase_diagram, run_phase_diagram_in, run_phase_point,
};
pub use single_phase_flow::{SinglePhaseFlow, SinglePhaseFlowSolver, single_phase_flow};
pub use square_lattice::{Injection, SquareLattice};
pub use verify_cases::verification_cases;
pub use viscous_drainage::{
    AUTOMATIC_CHOLESKY_PORES, Drainage, DrainageControls, DrainageEvent, DrainageHooks,
    DrainageParameters, DrainageVolumes, LimitPolicy, LinearSolver, PressureScheme, drain,
    drain_deforming, drain_with,
};
