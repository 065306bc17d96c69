//! The module's functions: arguments from Python (numpy arrays, plain
//! values) to the door's calls, run off the GIL ([`crate::run`]), and their
//! outcomes back as numpy arrays and dicts with units in the keys.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::PyConfig;
use crate::door;
use crate::errors::{input, py};
use crate::run::{off_gil, Stop, MAX_THREADS};

/// A serde document as the Python objects `json.loads` makes of it.
fn to_python<'py>(py_: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    py_.import("json")?.call_method1("loads", (text,))
}

/// A float array of `shape` from `values` (row-major).
fn array<'py>(py_: Python<'py>, values: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray1::from_vec(py_, values);
    Ok(a.reshape(shape)?.into_any())
}

/// The rows of a 2-D array given as argument `field` and its number of
/// columns (each row a design of the configuration's space, checked by the
/// door with the variables named).
fn rows(
    field: &str,
    a: &PyArrayLikeDyn<'_, f64, AllowTypeChange>,
) -> PyResult<(Vec<Vec<f64>>, usize)> {
    let shape = a.shape().to_vec();
    if shape.len() != 2 {
        let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
        let shown = match dims.as_slice() {
            [one] => format!("({one},)"),
            _ => format!("({})", dims.join(", ")),
        };
        return Err(input(
            field,
            format!(
                "an array of shape {shown}: give a 2-D array of shape (n, k), one design of k ratios per row (one design: [[r1, …, rk]])"
            ),
        ));
    }
    let view = a.as_array();
    let rows = view
        .rows()
        .into_iter()
        .map(|r| r.iter().copied().collect())
        .collect();
    Ok((rows, shape.get(1).copied().unwrap_or(0)))
}

/// A 1-D array given as argument `field`.
fn vector(field: &str, a: &PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Vec<f64>> {
    if a.ndim() != 1 {
        return Err(input(
            field,
            format!("an array of {} dimensions: give a 1-D array", a.ndim()),
        ));
    }
    Ok(a.as_array().iter().copied().collect())
}

/// `threads` checked: none (rayon's global pool, one thread per core) or
/// `1..=MAX_THREADS`.
fn threads(n: Option<i64>) -> PyResult<Option<usize>> {
    match n {
        None => Ok(None),
        Some(n) if (1..=MAX_THREADS as i64).contains(&n) => Ok(Some(n as usize)),
        Some(n) => Err(input(
            "threads",
            format!("{n} is out of range: allowed [1, {MAX_THREADS}] or None (one per core)"),
        )),
    }
}

/// A whole number given as argument `field`, not negative.
fn whole(field: &str, v: i64) -> PyResult<u64> {
    u64::try_from(v).map_err(|_| input(field, format!("{v} is negative: give a whole number")))
}

/// The mount's real-valued `[hem]` parameters, each a dict of `name`,
/// `symbol`, `unit`, `min`, `min_exclusive`, `max`, `default`, `meaning`.
#[pyfunction]
pub fn parameters(py_: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    door::parameters()
        .into_iter()
        .map(|p| {
            let d = PyDict::new(py_);
            d.set_item("name", p.name)?;
            d.set_item("symbol", p.symbol)?;
            d.set_item("unit", p.unit)?;
            d.set_item("min", p.min)?;
            d.set_item("min_exclusive", p.min_exclusive)?;
            d.set_item("max", p.max)?;
            d.set_item("default", p.default)?;
            d.set_item("meaning", p.meaning)?;
            Ok(d)
        })
        .collect()
}

/// Each design (a row of ratios in the order of `[design] variables`) in
/// model No. `model` under `duty`, against the baseline.
#[pyfunction]
#[pyo3(signature = (config, model, designs, duty = "run-up", *, measures = false, threads = None))]
pub fn evaluate<'py>(
    py_: Python<'py>,
    config: &PyConfig,
    model: i64,
    designs: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    duty: &str,
    measures: bool,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyAny>> {
    let kind = py(door::model("model", model))?;
    let duty = py(door::duty("duty", duty))?;
    let (designs, columns) = rows("designs", &designs)?;
    let pool = self::threads(threads)?;
    let cfg = config.inner.clone();
    let n = designs.len();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    let b = py(off_gil(py_, Stop::Flag(cancel), pool, move || {
        door::evaluate(&cfg, kind, duty, &designs, columns, Some(&flag))
    })?)?;
    if !measures {
        return array(py_, b.objective, &[n]);
    }
    let m = b.mounts;
    let d = PyDict::new(py_);
    d.set_item("objective", array(py_, b.objective, &[n])?)?;
    d.set_item(
        "improvement_percent",
        array(py_, b.improvement_percent, &[n])?,
    )?;
    d.set_item("peak", array(py_, b.peak, &[n])?)?;
    d.set_item("wk_rms", array(py_, b.wk_rms, &[n])?)?;
    d.set_item("wk_peak", array(py_, b.wk_peak, &[n])?)?;
    d.set_item("shake_rms_mm", array(py_, b.shake_rms_mm, &[n])?)?;
    let flat = |rows: Vec<Vec<f64>>| rows.into_iter().flatten().collect::<Vec<f64>>();
    d.set_item(
        "mount_relative_motion_rms_mm",
        array(py_, flat(b.mount_rms_mm), &[n, m])?,
    )?;
    d.set_item(
        "mount_relative_motion_peak_mm",
        array(py_, flat(b.mount_peak_mm), &[n, m])?,
    )?;
    d.set_item("baseline_objective", b.baseline_objective)?;
    d.set_item("objective_unit", b.objective_unit)?;
    d.set_item("signal", b.signal)?;
    d.set_item("started_unix_s", b.started_unix_s)?;
    d.set_item("finished_unix_s", b.finished_unix_s)?;
    Ok(d.into_any())
}

/// Check the arguments of [`evaluate`] without running anything (what
/// `hemopt.distributed` asks before it splits the designs).
#[pyfunction(name = "_check")]
#[pyo3(signature = (config, model, designs, duty = "run-up"))]
pub fn check(
    config: &PyConfig,
    model: i64,
    designs: PyArrayLikeDyn<'_, f64, AllowTypeChange>,
    duty: &str,
) -> PyResult<()> {
    let kind = py(door::model("model", model))?;
    py(door::duty("duty", duty))?;
    let (designs, columns) = rows("designs", &designs)?;
    py(door::check_designs(&config.inner, kind, &designs, columns))
}

/// The mount's dynamic stiffness `|K|` (N/m) and loss angle (degrees) at
/// each of `frequencies_hz` for a displacement amplitude `amplitude_m` (m).
#[pyfunction]
pub fn dynamic_stiffness<'py>(
    py_: Python<'py>,
    config: &PyConfig,
    frequencies_hz: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    amplitude_m: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let f = vector("frequencies_hz", &frequencies_hz)?;
    let n = f.len();
    let cfg = config.inner.clone();
    let pts = py(off_gil(py_, Stop::Never, None, move || {
        door::dynamic_stiffness(&cfg, &f, amplitude_m)
    })?)?;
    let k = pts.iter().map(|p| p.stiffness_n_per_m).collect();
    let loss = pts.iter().map(|p| p.loss_angle_deg).collect();
    Ok((array(py_, k, &[n])?, array(py_, loss, &[n])?))
}

/// `points` frequencies from `fmin` to `fmax` (Hz), evenly spaced in their
/// logarithm: the grid of `hemopt dynstiff`.
#[pyfunction]
pub fn log_frequencies(
    py_: Python<'_>,
    fmin: f64,
    fmax: f64,
    points: i64,
) -> PyResult<Bound<'_, PyAny>> {
    let f = py(door::log_frequencies(fmin, fmax, whole("points", points)?))?;
    let n = f.len();
    array(py_, f, &[n])
}

/// Optimize model No. `model`'s design: the document of `hemopt optimize
/// --json`.
#[pyfunction]
#[pyo3(signature = (config, model, *, budget = None, seed = None, objective = "paper", via = None))]
pub fn optimize<'py>(
    py_: Python<'py>,
    config: &PyConfig,
    model: i64,
    budget: Option<i64>,
    seed: Option<i64>,
    objective: &str,
    via: Option<i64>,
) -> PyResult<Bound<'py, PyAny>> {
    let kind = py(door::model("model", model))?;
    let budget = budget.map(|b| whole("budget", b)).transpose()?;
    let seed = seed.map(|s| whole("seed", s)).transpose()?;
    let cfg = config.inner.clone();
    let objective = objective.to_string();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    // The multi-fidelity strategy does not look at the flag: leave it be.
    let stop = if via.is_none() {
        Stop::Flag(cancel)
    } else {
        Stop::Never
    };
    let doc = py(off_gil(py_, stop, None, move || {
        door::optimize(&cfg, kind, &objective, via, budget, seed, Some(flag))
    })?)?;
    to_python(py_, &doc)
}

/// The fit of the files `files` (`hemopt fit --data`), or of the CSV table
/// `text`: the document of `hemopt fit --json` with the fitted configuration
/// under `config`.
#[pyfunction(name = "_fit")]
#[pyo3(signature = (config, files, text, amplitude_mm, params, starts, seed))]
#[allow(clippy::too_many_arguments)]
pub fn fit_data<'py>(
    py_: Python<'py>,
    config: &PyConfig,
    files: Option<Vec<String>>,
    text: Option<String>,
    amplitude_mm: Option<f64>,
    params: Option<Vec<String>>,
    starts: i64,
    seed: i64,
) -> PyResult<Bound<'py, PyAny>> {
    let (starts, seed) = (whole("starts", starts)?, whole("seed", seed)?);
    let cfg = config.inner.clone();
    let fitted = py(off_gil(py_, Stop::Never, None, move || {
        let data = match (&files, &text) {
            (Some(f), _) => door::FitData::Files(f),
            (None, t) => door::FitData::Table {
                text: t.as_deref().unwrap_or(""),
                amplitude_mm,
            },
        };
        door::fit(&cfg, data, params.as_deref(), starts, seed)
    })?)?;
    let doc = to_python(py_, &fitted.json)?;
    doc.set_item(
        "config",
        PyConfig {
            inner: fitted.config,
        },
    )?;
    Ok(doc)
}

/// The time series of a design: a dict of column name (quantity and unit) →
/// numpy array, the columns of `hemopt simulate`'s CSV.
#[pyfunction]
#[pyo3(signature = (config, model, design = None, *, duty = None, rpm = None, duration_s = None))]
pub fn simulate<'py>(
    py_: Python<'py>,
    config: &PyConfig,
    model: i64,
    design: Option<PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
    duty: Option<&str>,
    rpm: Option<f64>,
    duration_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = py(door::model("model", model))?;
    let ratios = design.map(|d| vector("design", &d)).transpose()?;
    let run = match (duty, rpm, duration_s) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            return Err(input(
                "duty",
                "is a scenario of its own: give duty, or rpm (and duration_s), not both",
            ))
        }
        (Some(d), None, None) => door::Run::Duty(py(door::duty("duty", d))?),
        (None, Some(rpm), d) => door::Run::Constant {
            rpm,
            duration_s: d.unwrap_or(1.0),
        },
        (None, None, Some(d)) => {
            return Err(input(
                "duration_s",
                format!(
                    "{d} s is a duration at constant speed and needs rpm; the run-up lasts run_up.t_settle_s + run_up.t_ramp_s"
                ),
            ))
        }
        (None, None, None) => door::Run::Duty(py(door::duty("duty", "runup"))?),
    };
    let cfg = config.inner.clone();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    let series = py(off_gil(py_, Stop::Flag(cancel), None, move || {
        door::simulate(&cfg, kind, ratios.as_deref(), run, Some(&flag))
    })?)?;
    let d = PyDict::new(py_);
    for (name, values) in series.columns.into_iter().zip(series.values) {
        let n = values.len();
        d.set_item(name, array(py_, values, &[n])?)?;
    }
    Ok(d)
}

/// The modes of model No. 1 or 2: the document of `hemopt modes --json`.
#[pyfunction]
#[pyo3(signature = (config, model, design = None, *, rubber_only = false))]
pub fn modes<'py>(
    py_: Python<'py>,
    config: &PyConfig,
    model: i64,
    design: Option<PyArrayLikeDyn<'py, f64, AllowTypeChange>>,
    rubber_only: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let ratios = design.map(|d| vector("design", &d)).transpose()?;
    let cfg = config.inner.clone();
    let doc = py(off_gil(py_, Stop::Never, None, move || {
        door::modes(&cfg, model, ratios.as_deref(), rubber_only)
    })?)?;
    to_python(py_, &doc)
}
