//! The library's error type: every failure says where and why.

mod field;
mod finite_element;

pub use field::{FieldError, FieldProblem};
pub use finite_element::FeError;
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
    /// Every problem of a parameter set at once: values out of range, unknown keys, values of
    /// the wrong type (each names the key or flag as the user wrote it, and what is allowed).
    #[error("{}", list_fields(errors))]
    InvalidFields { errors: Vec<FieldError> },
    /// A configuration file that is not valid TOML (the parser's error, with line and column,
    /// is the source).
    #[error("not valid TOML")]
    ConfigSyntax {
        #[source]
        source: Box<toml::de::Error>,
    },
    /// An input file (a config, a CSV) that cannot be used: missing, not a regular file, too
    /// large, unreadable.
    #[error("cannot read {path}: {reason}")]
    InputFile { path: String, reason: String },
    /// An error in the named file.
    #[error("{path}")]
    InFile {
        path: String,
        #[source]
        source: Box<Error>,
    },
    /// An iterative solve that did not converge.
    #[error("{what} did not converge after {iterations} iterations (residual {residual:e})")]
    NoConvergence {
        what: &'static str,
        iterations: usize,
        residual: f64,
    },
    /// A result the model can compute but that has no physical meaning (a negative stiffness,
    /// say), with why and what to change.
    #[error("non-physical {quantity}: {why}")]
    NonPhysical { quantity: &'static str, why: String },
    /// A failure at one brake torque of a family of them (a transmission-error map).
    #[error("at brake torque {torque_n_m} N m")]
    AtTorque { torque_n_m: f64, source: Box<Error> },
    /// A failure of the static analysis at one pinion position.
    #[error("at pinion angle {pinion_angle_deg:.3}°")]
    AtPosition {
        pinion_angle_deg: f64,
        source: Box<Error>,
    },
    /// A non-finite value in the solver state.
    #[error("non-finite {quantity} at t = {time_s} s (pinion angle {pinion_angle_deg}°)")]
    NonFinite {
        quantity: String,
        time_s: f64,
        pinion_angle_deg: f64,
    },
    /// The finite-element model failed; the [`FeError`] says where (meshing, assembly,
    /// factorisation, a load case, an evaluation point, the contact-force solve).
    #[error("finite-element model")]
    FiniteElement(#[from] FeError),
    /// Building, encoding or sending a Rerun recording failed (feature `rerun`): `what` names
    /// the entity or stream, the source is the SDK's error or what was wrong with the value.
    #[error("recording {what}")]
    Recording {
        what: String,
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A failure at one speed of a sweep (the sweep stops at the first one).
    #[error("at {rpm} rpm")]
    AtSpeed { rpm: f64, source: Box<Error> },
    /// A run stopped by its cancel flag ([`crate::analysis::steady_state::RunControl`]) after
    /// `steps` time steps.
    #[error("cancelled after {steps} time steps")]
    Cancelled { steps: u64 },
    /// I/O at the edges (cache, output files); the system's reason is the source.
    #[error("{path}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// One problem: as [`FieldError`]'s own line; several: a count, then one per line.
fn list_fields(errors: &[FieldError]) -> String {
    match errors {
        [one] => one.to_string(),
        many => {
            let lines: Vec<String> = many.iter().map(|e| format!("  - {e}")).collect();
            format!("{} invalid parameters:\n{}", many.len(), lines.join("\n"))
        }
    }
}

impl Error {
    /// Whether the error is the user's input (a value out of range, a malformed or unreadable
    /// input file): the binary exits with code 2 for these, 1 for solver failures.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::FieldOutOfRange { .. }
            | Error::InvalidFields { .. }
            | Error::ConfigSyntax { .. }
            | Error::InputFile { .. } => true,
            Error::InFile { source, .. }
            | Error::AtSpeed { source, .. }
            | Error::AtTorque { source, .. }
            | Error::AtPosition { source, .. } => source.is_bad_input(),
            // A gear too large for the FE model is the input's doing, refused before any work.
            Error::FiniteElement(FeError::MeshTooLarge { .. }) => true,
            _ => false,
        }
    }

    /// The fields this error names (the config keys or flags), outermost file context removed.
    pub fn fields(&self) -> Vec<&FieldError> {
        match self {
            Error::InvalidFields { errors } => errors.iter().collect(),
            Error::InFile { source, .. } => source.fields(),
            _ => Vec::new(),
        }
    }

    /// The whole message with its chain of sources (`file.toml: not valid TOML: …`), for text
    /// shown where no error reporter formats the chain (the explorer).
    pub fn report(&self) -> String {
        let mut text = self.to_string();
        let mut source = std::error::Error::source(self);
        while let Some(s) = source {
            text.push_str(": ");
            text.push_str(&s.to_string());
            source = s.source();
        }
        text
    }

    /// Shorthand for [`Error::Recording`]: `why` is an error or a message.
    pub fn recording(
        what: impl Into<String>,
        why: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        Error::Recording {
            what: what.into(),
            source: why.into(),
        }
    }

    /// `self` at pinion angle `angle` [rad] ([`Error::AtPosition`]), saying where.
    pub fn at_position(self, angle: f64) -> Self {
        Error::AtPosition {
            pinion_angle_deg: angle.to_degrees(),
            source: Box::new(self),
        }
    }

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
