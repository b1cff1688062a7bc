//! The library's error type: every failure says where and why.

use thiserror::Error;

/// Errors of the gearscope solver.
#[derive(Debug, Error)]
pub enum Error {
    /// A parameter outside its allowed range.
    #[error("{field} = {value} is out of range: {allowed}")]
    FieldOutOfRange {
        field: String,
        value: String,
        allowed: String,
    },
    /// A configuration file that cannot be read or parsed.
    #[error("config: {0}")]
    Config(String),
    /// An iterative solve that did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        what: &'static str,
        iterations: usize,
        residual: f64,
    },
    /// A non-finite value in the solver state.
    #[error("non-finite {quantity} at t = {time_s} s (pinion angle {pinion_angle_deg}°)")]
    NonFinite {
        quantity: String,
        time_s: f64,
        pinion_angle_deg: f64,
    },
    /// The finite-element model failed (mesh generation, factorisation).
    #[error("finite-element model: {0}")]
    FiniteElement(String),
    /// Building, encoding or sending a Rerun recording failed (feature `rerun`).
    #[error("recording {what}: {reason}")]
    Recording { what: String, reason: String },
    /// A failure at one speed of a sweep (the sweep stops at the first one).
    #[error("at {rpm} rpm: {source}")]
    AtSpeed { rpm: f64, source: Box<Error> },
    /// A run stopped by its cancel flag ([`crate::analysis::steady_state::RunControl`]) after
    /// `steps` time steps.
    #[error("cancelled after {steps} time steps")]
    Cancelled { steps: u64 },
    /// I/O at the edges (cache, output files).
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Shorthand for [`Error::FieldOutOfRange`].
    pub fn out_of_range(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Error::FieldOutOfRange {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
