//! Failure to build or run a vehicle model.

use hemopt_core::error::{OdeError, ParamError};

use crate::engine::EngineConfigError;

/// Failure to build or run a vehicle model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// A configuration value outside its allowed range.
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    Config {
        /// The field, as in the configuration.
        field: String,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A mount or design parameter failed the core's validation.
    #[error("{0}")]
    Param(ParamError),
    /// The engine geometry failed validation.
    #[error("{0}")]
    Engine(EngineConfigError),
    /// The integration failed.
    #[error("{0}")]
    Ode(OdeError),
    /// A matrix that must be positive definite is not.
    #[error("{what} is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
}

impl From<ParamError> for VehicleError {
    fn from(e: ParamError) -> Self {
        VehicleError::Param(e)
    }
}
impl From<EngineConfigError> for VehicleError {
    fn from(e: EngineConfigError) -> Self {
        VehicleError::Engine(e)
    }
}
impl From<OdeError> for VehicleError {
    fn from(e: OdeError) -> Self {
        VehicleError::Ode(e)
    }
}

pub(crate) fn config_err(field: String, value: f64, allowed: &str) -> VehicleError {
    VehicleError::Config {
        field,
        value,
        allowed: allowed.to_string(),
    }
}
