//! Every call of the Python package into hemopt, and nothing else: the
//! configuration, the batch of designs, the mount on the shaker, a fit, an
//! optimization, a time series and the modes, each taking and giving plain
//! Rust values (no Python types), each validated as the command line
//! validates the same input and failing with the same [`HemoptError`]. The
//! bindings (`config.rs`, `calls.rs`) convert to and from Python around these
//! functions; when the library's API moves, this folder is the one to change.
//!
//! Here the configuration and the arguments every call shares; in
//! [`batch`] the batch of designs and the mount on the shaker, in [`study`]
//! a fit and an optimization, in [`series`] a time series and the modes.
//!
//! Where the command line checks an option in its own code (the range of an
//! amplitude, the scenario of `simulate`, the strategy of `optimize`), the
//! same check is made here with the Python argument's name as the field.

use std::path::Path;

pub use hemopt::config::Config;
use hemopt::error::{num, HemoptError};
use hemopt::models::ModelKind;
use hemopt::scenario::Duty;
use hemopt_core::hem::HEM_PARAMETERS;

mod batch;
mod series;
mod study;

pub use batch::{
    check_designs, dynamic_stiffness, evaluate, log_frequencies, Batch, StiffnessPoint,
};
pub use hemopt::scenario::MAX_DURATION_S;
pub use series::{modes, simulate, Run, Series};
pub use study::{fit, optimize, FitData, Fitted};

/// What every call returns.
pub type Result<T> = std::result::Result<T, HemoptError>;

/// An input error of argument `field`.
pub(crate) fn input(field: &str, message: impl Into<String>) -> HemoptError {
    HemoptError::Input {
        field: field.into(),
        message: message.into(),
    }
}

/// `e` with its field renamed to `field` when it is an input error (the
/// library names the command line's option; the caller gave an argument).
pub(crate) fn as_argument(e: HemoptError, field: &str) -> HemoptError {
    match e {
        HemoptError::Input { message, .. } => input(field, message),
        e => e,
    }
}

// ---------------------------------------------------------------- configuration

/// The built-in configuration.
pub fn default_config() -> Config {
    Config::default()
}

/// TOML over the built-in configuration, validated.
pub fn config_from_toml(text: &str) -> Result<Config> {
    Config::from_toml(text)
}

/// A TOML file over the built-in configuration, validated.
pub fn config_from_file(path: &Path) -> Result<Config> {
    Config::from_file(path).map_err(|e| as_argument(e, "path"))
}

/// The whole configuration as TOML (what [`config_from_toml`] reads back to
/// the same values, bit for bit).
pub fn to_toml(cfg: &Config) -> String {
    cfg.to_toml()
}

/// The error of a key that is not a value of `[hem]` (the library's own
/// message, which lists the keys).
fn unknown_key(cfg: &Config, key: &str) -> HemoptError {
    match cfg.with_hem(key, 0.0) {
        Err(e) => e,
        Ok(_) => input(&format!("hem.{key}"), "is not a value of [hem]"),
    }
}

/// The `[hem]` value `key` (SI unit of [`parameters`]).
pub fn hem_value(cfg: &Config, key: &str) -> Result<f64> {
    cfg.hem.get(key).ok_or_else(|| unknown_key(cfg, key))
}

/// `cfg` with the `[hem]` values `pairs` set, validated once with all of them
/// in (as a `[hem]` table that gives them is): a set of values that is valid
/// together is taken whatever their order. The error names the first bad
/// field.
pub fn with_hem(cfg: &Config, pairs: &[(String, f64)]) -> Result<Config> {
    let pairs: Vec<(&str, f64)> = pairs.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    cfg.with_hem_values(&pairs)
}

/// The `[hem]` values of `cfg` that differ from the built-in ones, in the
/// core's order, and whether anything else differs.
pub fn changes(cfg: &Config) -> (Vec<(&'static str, f64)>, bool) {
    let d = Config::default();
    let hem: Vec<(&'static str, f64)> = HEM_PARAMETERS
        .iter()
        .filter_map(|p| {
            let v = cfg.hem.get(p.name)?;
            (d.hem.get(p.name).map(f64::to_bits) != Some(v.to_bits())).then_some((p.name, v))
        })
        .collect();
    let pairs: Vec<(String, f64)> = hem.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    let rest = with_hem(&d, &pairs).map_or(true, |c| c != *cfg);
    (hem, rest)
}

/// One real-valued `[hem]` parameter as the core lists it.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// Key in `[hem]`.
    pub name: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Smallest allowed value.
    pub min: f64,
    /// Whether `min` itself is excluded.
    pub min_exclusive: bool,
    /// Largest allowed value.
    pub max: f64,
    /// The built-in value.
    pub default: f64,
    /// What it is.
    pub meaning: &'static str,
}

/// Every real-valued `[hem]` parameter, in the core's order.
pub fn parameters() -> Vec<Parameter> {
    HEM_PARAMETERS
        .iter()
        .map(|p| Parameter {
            name: p.name,
            symbol: p.symbol,
            unit: p.unit,
            min: p.min,
            min_exclusive: p.min_exclusive,
            max: p.max,
            default: p.default,
            meaning: p.meaning,
        })
        .collect()
}

/// One design variable of `[design]`.
#[derive(Debug, Clone)]
pub struct Variable {
    /// Its `[hem]` key.
    pub name: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// The unit of its value.
    pub unit: &'static str,
    /// Smallest ratio.
    pub lower: f64,
    /// Largest ratio.
    pub upper: f64,
}

/// The design variables of `cfg`, in the order of every ratio array.
pub fn variables(cfg: &Config) -> Result<Vec<Variable>> {
    Ok(cfg
        .design_space()?
        .variables()
        .iter()
        .map(|v| Variable {
            name: v.spec.name,
            symbol: v.spec.symbol,
            unit: v.spec.unit,
            lower: v.lower,
            upper: v.upper,
        })
        .collect())
}

// ---------------------------------------------------------------- arguments

/// Model number `n` (1, 2 or 3) given as argument `field`.
pub fn model(field: &str, n: i64) -> Result<ModelKind> {
    let n = u8::try_from(n).map_err(|_| {
        input(
            field,
            format!("{} is not a model: allowed 1, 2 or 3", num(n as f64)),
        )
    })?;
    ModelKind::from_number(n).map_err(|e| as_argument(e, field))
}

/// A duty by name (`runup`, also spelled `run-up`; `idle`, `road`,
/// `idle+road`), given as argument `field`.
pub fn duty(field: &str, text: &str) -> Result<Duty> {
    match text.trim() {
        "run-up" => Ok(Duty::RunUp),
        t => Duty::parse(field, t),
    }
}

/// The design `ratios` (or the baseline) of `cfg`'s space, named `field`.
pub(crate) fn design(
    cfg: &Config,
    field: &str,
    ratios: Option<&[f64]>,
) -> Result<hemopt::config::DesignPoint> {
    let space = cfg.design_space()?;
    match ratios {
        Some(r) => space.point(field, r),
        None => Ok(space.baseline()),
    }
}

/// Seconds since the Unix epoch, now.
pub(crate) fn unix_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(f64::NAN, |d| d.as_secs_f64())
}
