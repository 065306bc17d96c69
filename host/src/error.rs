//! The errors the command line reports. Each maps to an exit status: bad input
//! (configuration, arguments, parameters) is 2, a failed computation is 1.

use hemopt_core::{OdeError, ParamError};

/// An error of hemopt's host side.
#[derive(Debug, thiserror::Error)]
pub enum HemoptError {
    /// A parameter out of its allowed range.
    #[error("{0}")]
    Param(#[from] ParamError),
    /// A configuration file that does not parse or has unknown keys. Shown on one
    /// line: the key (from the text at the span), the parser's first line, the line
    /// number.
    #[error("configuration: {}", describe(message, span, source_text))]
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

/// `key: first line of the message (line N)`, each part when known.
fn describe(message: &str, span: &Option<(usize, usize)>, text: &str) -> String {
    let first = message.lines().next().unwrap_or("").trim();
    let first = if first.is_empty() {
        "invalid TOML"
    } else {
        first
    };
    let Some((start, _)) = *span else {
        return first.to_string();
    };
    let start = (0..=start.min(text.len()))
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let before = text.get(..start).unwrap_or("");
    let line_no = before.matches('\n').count() + 1;
    match key_at(text, line_no) {
        Some(key) => format!("{key}: {first} (line {line_no})"),
        None => format!("{first} (line {line_no})"),
    }
}

/// The dotted key that line `line_no` (from 1) of a TOML text sets or opens:
/// `table.key` for `key = …` under `[table]`, `table` for a header.
fn key_at(text: &str, line_no: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let line = lines.get(line_no.checked_sub(1)?)?.trim();
    let header = |l: &str| -> Option<String> {
        let l = l.trim();
        if !l.starts_with('[') {
            return None;
        }
        let name = l.trim_start_matches('[');
        let name = name.split(']').next().unwrap_or("").trim();
        (!name.is_empty()).then(|| name.to_string())
    };
    if line.starts_with('[') {
        return header(line);
    }
    let key = line.split('=').next()?.trim().trim_matches('"');
    if key.is_empty() || !line.contains('=') {
        return None;
    }
    let table = lines.iter().take(line_no - 1).rev().find_map(|l| header(l));
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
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
