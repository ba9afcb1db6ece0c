//! The error type of grain-dem.

use seep_core::ParameterError;

/// Everything that can go wrong in grain-dem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A physical parameter or numerical control is outside its allowed range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The requested time step is above the allowed fraction of the stability limit.
    #[error(
        "time step {dt:e} s is above {fraction} × the critical step {critical:e} s at step {step} (limited by {limited_by})"
    )]
    TimeStepAboveLimit {
        /// The requested step [s].
        dt: f64,
        /// The critical step of the current assembly [s].
        critical: f64,
        /// The allowed fraction of it [-].
        fraction: f64,
        /// The step at which the limit was found (the step count before the run when refused
        /// at its start).
        step: u64,
        /// Which bound sets the critical step.
        limited_by: &'static str,
    },
    /// The run diverged.
    #[error("instability at step {step} (t = {time:e} s): {cause}")]
    Instability {
        /// The step at which the divergence was detected.
        step: u64,
        /// The simulated time then [s].
        time: f64,
        /// What was detected.
        cause: String,
    },
    /// Input that is not a single number is inconsistent (lengths, overlaps, geometry).
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// A procedure did not reach its target within its step budget.
    #[error("{procedure} did not converge within {steps} steps: {detail}")]
    NotConverged {
        /// Which procedure.
        procedure: &'static str,
        /// The step budget used.
        steps: u64,
        /// The state when it stopped.
        detail: String,
    },
    /// Writing an output file failed.
    #[error("cannot write `{path}`: {reason}")]
    Io {
        /// The file.
        path: String,
        /// The operating-system message.
        reason: String,
    },
    /// A sparse linear solve of the fluid network failed (e.g. free domains not connected to a
    /// drained side in a steady-state solve).
    #[error("linear solve of the fluid network at step {step}: {reason}")]
    LinearSolve {
        /// The fluid step.
        step: u64,
        /// The solver's message.
        reason: String,
    },
    /// A triangle of the fluid network turned over as the grains moved: the domains no longer
    /// tile the pore space and the network must be rebuilt.
    #[error("fluid domain {domain}: the triangle of grains {grains:?} has turned over")]
    NetworkInverted {
        /// The domain (index in the network).
        domain: usize,
        /// Its triangle (grain storage indices).
        grains: [usize; 3],
    },
    /// A checkpoint could not be encoded or decoded.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
}
