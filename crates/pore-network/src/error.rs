//! The error type of pore-network.

use seep_core::ParameterError;

/// Everything that can go wrong in pore-network.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A physical parameter or numerical control is outside its allowed range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// An error from capillary-core (entry pressure, dimensionless groups).
    #[error(transparent)]
    Capillary(#[from] capillary_core::Error),
    /// A network is malformed: the field (as the file format spells it) and, for arrays, the
    /// 0-based index of the offending entry.
    #[error("network field `{field}`{}: {reason}", index.map(|i| format!("[{i}]")).unwrap_or_default())]
    InvalidNetwork {
        /// The field, e.g. `throats.pore1`.
        field: &'static str,
        /// The 0-based entry of an array field, `None` for a scalar or a whole array.
        index: Option<usize>,
        /// What is wrong.
        reason: String,
    },
    /// A file could not be read, parsed or written.
    #[error("{path}: {reason}")]
    File {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// An error from seep-core (a gas equation of state).
    #[error(transparent)]
    Core(#[from] seep_core::Error),
    /// An error from hydrate-kinetics (equilibrium curve, dissociation rate, gas EOS).
    #[error(transparent)]
    Hydrate(#[from] hydrate_kinetics::Error),
    /// An explicit scheme refused a step or diverged.
    #[error(transparent)]
    Stability(#[from] seep_core::StabilityError),
    /// The sparse linear solver failed.
    #[error("linear solve at step {step}: {reason}")]
    LinearSolve {
        /// The step number.
        step: usize,
        /// What faer reported.
        reason: String,
    },
}

impl Error {
    /// A malformed-network error for an array entry.
    pub(crate) fn at(field: &'static str, index: usize, reason: impl Into<String>) -> Self {
        Error::InvalidNetwork { field, index: Some(index), reason: reason.into() }
    }
    /// A malformed-network error for a whole field.
    pub(crate) fn field(field: &'static str, reason: impl Into<String>) -> Self {
        Error::InvalidNetwork { field, index: None, reason: reason.into() }
    }
}
