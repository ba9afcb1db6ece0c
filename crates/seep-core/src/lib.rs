//! Units, physical constants and gas equations of state shared by every seep crate (SPEC §3.1).
//!
//! Kernels work in plain SI `f64`. Where crates and configuration files meet, the typed
//! [`Quantity`] parses values with units (`"3 MPa"`, `"50 um"`, `"0.5 °C"`) and serialises back
//! to SI. Every constructor that takes physical input returns a `Result` whose error names the
//! parameter, its value and the allowed range ([`ParameterError`]).
//!
//! ```
//! use seep_core::{GasEos, Pressure, Temperature, eos::Duan1992};
//! let p: Pressure = "10 MPa".parse()?;
//! let t: Temperature = "6.85 °C".parse()?;
//! let state = Duan1992::methane().state(t.si(), p.si())?;
//! // Setzmann & Wagner (1991) give 85.507 kg/m³ for methane at 280 K and 10 MPa.
//! assert!((state.density / 85.507 - 1.0).abs() < 1e-2);
//! # Ok::<(), seep_core::Error>(())
//! ```

mod atomic_write;
mod bit_hash;
mod consolidation_series;
pub mod constants;
pub mod eos;
mod error;
mod parameter;
mod quantity;
mod stability_error;
pub mod verification;
mod verify_cases;

pub use atomic_write::write_atomically;
pub use bit_hash::BitHash;
pub use consolidation_series::{
    consolidation_inflow, consolidation_outflow, consolidation_pressure,
};
pub use eos::{EosKind, GasEos, GasState, SolverControls};
pub use error::Error;
pub use parameter::{Allowed, ParameterError, require};
pub use quantity::{
    Density, Dimension, Length, Permeability, Pressure, Quantity, SurfaceTension, Temperature,
    TemperatureDifference, Time, Unit, Viscosity, dimension,
};
pub use stability_error::StabilityError;
pub use verify_cases::{ReferenceState, methane_reference_table, verification_cases};

/// The floating-point scalar used throughout seep (SI units).
pub type Real = f64;
