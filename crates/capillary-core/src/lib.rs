//! Young–Laplace entry pressures, throat geometry and conductance, dimensionless groups (SPEC §3.2).
//!
//! Every formula carries the report's equation number (`seed/000_3f5108aec0114e61.txt`) and works
//! in SI `f64`. Functions that take physical input check it and return [`Error`] naming the
//! parameter, its value and the allowed range; nothing here panics on user input.
//!
//! The throat of a 2D grain pair is read as a collapsed 3D cubic packing ([`ThroatGeometry`]):
//! one geometry gives the inscribed radius (Eq 44, entry pressure Eq 15), the area and the
//! perimeter (conductance Eq 34–36, Eq 9). The report's Fig 87 area and perimeter are not used;
//! `docs/capillary-core.md` derives the replacements and lists the differences.
//!
//! ```
//! use capillary_core::ThroatGeometry;
//! let throat = ThroatGeometry::new(50e-6, 0.0)?;            // r_g = 50 µm, grains touching
//! let entry = throat.entry_pressure(0.07)?;                 // Eq 15 [Pa]
//! assert!((entry - 2.0 * 0.07 / (50e-6 * (2f64.sqrt() - 1.0))).abs() < 1e-9);
//! let c = throat.conductance_2d(1e-3, 1.0)?;               // Eq 9 [m⁴/(Pa·s)]
//! assert!(c > 0.0);
//! # Ok::<(), capillary_core::Error>(())
//! ```

mod buoyant_mobilisation;
mod capillary_number;
mod conductance;
mod cylindrical_throat;
mod drainage_regime;
mod effective_compressibility;
mod entry_pressure;
mod error;
mod fig87_as_printed;
mod fracturing_number;
mod granular_regime;
mod lefm;
mod throat_geometry;
mod throat_quadrature;
mod verify_cases;

pub use buoyant_mobilisation::buoyant_mobilisation_height;
pub use capillary_number::{
    capillary_number, crossover_length, disorder_factor, modified_capillary_number,
};
pub use conductance::{
    collapse_flow_rate, conductance_2d, dimensionless_conductance, shape_factor,
    throat_conductance, throat_flow_rate,
};
pub use cylindrical_throat::{
    cylindrical_throat_area, cylindrical_throat_conductance, cylindrical_throat_flow_rate,
    cylindrical_throat_permeability,
};
pub use drainage_regime::{
    DrainageClassification, DrainageRegime, FRACTURING_BOUNDARY, TRANSITION_BAND,
    VISCOUS_FINGERING_BOUNDARY, classify_drainage,
};
pub use effective_compressibility::effective_compressibility;
pub use entry_pressure::{
    CONTACT_THROAT_RATIO, THREE_SPHERE_THROAT_RATIO, collapsed_entry_pressure,
    collapsed_throat_radius, cylinder_entry_pressure, mean_grain_radius,
    three_sphere_entry_pressure, three_sphere_entry_pressure_estimate, three_sphere_throat_radius,
};
pub use error::Error;
pub use fracturing_number::{
    critical_particle_diameter, elastic_to_friction_ratio, fracturing_number_deformable,
    fracturing_number_frictional,
};
pub use granular_regime::{
    BED_THICKNESS_IN_DIAMETERS, FRICTIONAL_SLIDING_MIN_RATIO, FluidPair, GrainMaterial,
    GranularExperiment, GranularGroups, GranularPrediction, GranularSetup, MILLILITRE_PER_MINUTE,
};
pub use lefm::{lefm_capillary_opening_overpressure, lefm_opening_overpressure};
pub use throat_geometry::ThroatGeometry;
pub use throat_quadrature::{ThroatQuadrature, inscribed_radius_by_search};
pub use verify_cases::verification_cases;
