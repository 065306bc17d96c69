//! # hemopt-python
//!
//! The extension module `hemopt._native` of the Python package `hemopt`
//! (`python/hemopt/`, built by maturin): hemopt's configuration, batched
//! evaluation, dynamic stiffness, fit, optimization, time series and modes
//! over numpy arrays, each call run off the GIL.
//!
//! ## Modules
//!
//! - [`door`]: every call into hemopt, with plain Rust values (the one folder
//!   that changes when hemopt's library API does);
//! - [`run`]: the work on a thread of its own with the GIL released, a
//!   keyboard interrupt seen while it runs;
//! - [`errors`]: hemopt's errors as Python exceptions (`InputError`,
//!   `HemoptError`) with the command line's messages;
//! - [`config`]: the `Config` class;
//! - [`calls`]: the module's functions, from and to numpy arrays and dicts.

pub mod calls;
pub mod config;
pub mod door;
pub mod errors;
pub mod run;

use pyo3::prelude::*;

/// The module `hemopt._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py_ = m.py();
    m.add_class::<config::PyConfig>()?;
    m.add("InputError", py_.get_type::<errors::InputError>())?;
    m.add("HemoptError", py_.get_type::<errors::HemoptError>())?;
    m.add_function(wrap_pyfunction!(calls::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(calls::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(calls::check, m)?)?;
    m.add_function(wrap_pyfunction!(calls::dynamic_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(calls::log_frequencies, m)?)?;
    m.add_function(wrap_pyfunction!(calls::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(calls::fit_data, m)?)?;
    m.add_function(wrap_pyfunction!(calls::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(calls::modes, m)?)?;
    m.add("POLL_S", run::POLL.as_secs_f64())?;
    Ok(())
}
