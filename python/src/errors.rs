//! hemopt's errors as Python exceptions, each with the one-line message the
//! command line prints after `hemopt: `:
//!
//! - bad input (exit status 2 of the command line) → [`InputError`], a
//!   `ValueError`;
//! - a computation that failed, or a result without meaning (exit status 1)
//!   → [`HemoptError`], a `RuntimeError`;
//! - a run stopped on request → `KeyboardInterrupt`.

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    hemopt,
    InputError,
    PyValueError,
    "Bad input: an argument or a configuration value out of its allowed range, a wrong array shape, an unknown key. The message names the field and what is allowed (what the command line says with exit status 2)."
);

pyo3::create_exception!(
    hemopt,
    HemoptError,
    PyRuntimeError,
    "A computation that failed (an integration that could not go on, a baseline with nothing to improve on), said in the user's terms: model, design, time and engine speed (what the command line says with exit status 1)."
);

/// The Python exception of `e`.
pub fn to_py(e: hemopt::error::HemoptError) -> PyErr {
    if matches!(e, hemopt::error::HemoptError::Interrupted) {
        return PyKeyboardInterrupt::new_err(e.to_string());
    }
    match e.exit_code() {
        2 => InputError::new_err(e.to_string()),
        _ => HemoptError::new_err(e.to_string()),
    }
}

/// An [`InputError`] of argument `field`: `field: message`.
pub fn input(field: &str, message: impl std::fmt::Display) -> PyErr {
    InputError::new_err(format!("{field}: {message}"))
}

/// `r` with hemopt's error as a Python exception.
pub fn py<T>(r: Result<T, hemopt::error::HemoptError>) -> PyResult<T> {
    r.map_err(to_py)
}
