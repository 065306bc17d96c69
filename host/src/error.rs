//! The errors the command line reports. Each maps to an exit status: bad input
//! (configuration, arguments, parameters) is 2, a failed computation is 1.

use hemopt_core::{OdeError, ParamError};

/// An error of hemopt's host side.
#[derive(Debug, thiserror::Error)]
pub enum HemoptError {
    /// A parameter out of its allowed range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// A configuration file that does not parse or has unknown keys.
    #[error("configuration: {message}{}", location(span, source_text))]
    Config {
        /// The parser's message.
        message: String,
        /// Byte span of the offending text.
        span: Option<(usize, usize)>,
        /// The whole file, to name the line.
        source_text: String,
    },
    /// A bad command-line value.
    #[error("{field}: {message}")]
    Input {
        /// The argument or field.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A simulation that failed.
    #[error("simulation failed: {error}{}", state_hint(error, names))]
    Simulation {
        /// The integrator's error.
        error: OdeError,
        /// Names of the model's states.
        names: &'static [&'static str],
    },
    /// A vehicle or engine configuration value, or a vehicle simulation.
    #[error("{0}")]
    Vehicle(crate::vehicle::VehicleError),
    /// An output that could not be written.
    #[error("cannot write {path}: {message}")]
    Output {
        /// The path.
        path: String,
        /// The reason.
        message: String,
    },
}

fn location(span: &Option<(usize, usize)>, text: &str) -> String {
    match span {
        Some((start, _)) => {
            let line = text[..(*start).min(text.len())].matches('\n').count() + 1;
            format!(" (line {line})")
        }
        None => String::new(),
    }
}

fn state_hint(e: &OdeError, names: &[&str]) -> String {
    match e {
        OdeError::NonFinite { index, .. } => match names.get(*index) {
            Some(n) => format!(" (state `{n}`)"),
            None => String::new(),
        },
        _ => String::new(),
    }
}

impl HemoptError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            HemoptError::Param(_) | HemoptError::Config { .. } | HemoptError::Input { .. } => 2,
            HemoptError::Output { .. } => 2,
            HemoptError::Simulation { .. } => 1,
            HemoptError::Vehicle(crate::vehicle::VehicleError::Ode(_)) => 1,
            HemoptError::Vehicle(_) => 2,
        }
    }
    /// A simulation error with the names of the states.
    pub fn sim(e: OdeError, names: &'static [&'static str]) -> Self {
        HemoptError::Simulation { error: e, names }
    }
}
