//! `hemopt.Config`: a validated configuration (TOML over the built-in
//! defaults), its mount's parameters read and set by `[hem]` key, validated
//! as the `[hem]` table is. It pickles as its TOML text, so a distributed
//! engine can ship it.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::door;
use crate::errors::py;

/// A hemopt configuration: the built-in defaults with whatever a TOML text or
/// file changes, validated.
#[pyclass(module = "hemopt", name = "Config", eq)]
#[derive(Clone, PartialEq)]
pub struct PyConfig {
    /// The configuration.
    pub inner: door::Config,
}

#[pymethods]
impl PyConfig {
    /// The built-in configuration (as `Config.default()`).
    #[new]
    fn new() -> Self {
        PyConfig {
            inner: door::default_config(),
        }
    }

    /// The built-in configuration: the paper's vehicle, engine and run-up, and
    /// hemopt's baseline mount.
    #[staticmethod]
    fn default() -> Self {
        Self::new()
    }

    /// A TOML text over the built-in configuration, validated (unknown keys
    /// and out-of-range values raise `InputError`).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Ok(PyConfig {
            inner: py(door::config_from_toml(text))?,
        })
    }

    /// A TOML file over the built-in configuration, validated.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(PyConfig {
            inner: py(door::config_from_file(&path))?,
        })
    }

    /// The whole configuration as TOML (`Config.from_toml` reads it back to
    /// the same values, bit for bit).
    fn to_toml(&self) -> String {
        door::to_toml(&self.inner)
    }

    /// The `[hem]` value `key` in its SI unit (`hemopt.parameters()` gives
    /// each key's unit and range).
    fn __getitem__(&self, key: &str) -> PyResult<f64> {
        py(door::hem_value(&self.inner, key))
    }

    /// Set the `[hem]` value `key` (SI unit), validated as the `[hem]` table
    /// is; on an error the configuration is left as it was.
    fn __setitem__(&mut self, key: &str, value: f64) -> PyResult<()> {
        self.inner = py(door::with_hem(&self.inner, &[(key.to_string(), value)]))?;
        Ok(())
    }

    /// Whether `key` is a real-valued `[hem]` key.
    fn __contains__(&self, key: &str) -> bool {
        door::hem_value(&self.inner, key).is_ok()
    }

    /// The real-valued `[hem]` keys, in the core's order.
    fn keys(&self) -> Vec<&'static str> {
        door::parameters().iter().map(|p| p.name).collect()
    }

    /// The `[hem]` values as a dict, key → value (SI units).
    fn hem<'py>(&self, py_: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py_);
        for p in door::parameters() {
            d.set_item(p.name, py(door::hem_value(&self.inner, p.name))?)?;
        }
        Ok(d)
    }

    /// A copy with the `[hem]` values given as keywords (SI units) set,
    /// validated once with all of them in: `cfg.with_hem(k_r=6.2e5,
    /// c_r=250.0)`.
    #[pyo3(signature = (**values))]
    fn with_hem(&self, values: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut pairs = Vec::new();
        if let Some(v) = values {
            for (k, x) in v.iter() {
                pairs.push((k.extract::<String>()?, x.extract::<f64>()?));
            }
        }
        Ok(PyConfig {
            inner: py(door::with_hem(&self.inner, &pairs))?,
        })
    }

    /// The design variables of `[design]`, in the order of every ratio array:
    /// each a dict of `name` (its `[hem]` key), `symbol`, `unit`, `lower` and
    /// `upper` (the bounds of its ratio).
    fn design_variables<'py>(&self, py_: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        py(door::variables(&self.inner))?
            .into_iter()
            .map(|v| {
                let d = PyDict::new(py_);
                d.set_item("name", v.name)?;
                d.set_item("symbol", v.symbol)?;
                d.set_item("unit", v.unit)?;
                d.set_item("lower", v.lower)?;
                d.set_item("upper", v.upper)?;
                Ok(d)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        let (hem, rest) = door::changes(&self.inner);
        let mut parts: Vec<String> = hem.iter().map(|(k, v)| format!("{k}={v:?}")).collect();
        if rest {
            parts.push("…".into());
        }
        format!("hemopt.Config({})", parts.join(", "))
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Pickled as its TOML text.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let text = slf.borrow().to_toml();
        let from = slf.get_type().getattr("from_toml")?;
        PyTuple::new(slf.py(), [from, PyTuple::new(slf.py(), [text])?.into_any()])
    }
}
