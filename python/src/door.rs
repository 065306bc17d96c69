//! Every call of the Python package into hemopt, and nothing else: the
//! configuration, the batch of designs, the mount on the shaker, a fit, an
//! optimization, a time series and the modes, each taking and giving plain
//! Rust values (no Python types), each validated as the command line
//! validates the same input and failing with the same [`HemoptError`]. The
//! bindings (`config.rs`, `calls.rs`) convert to and from Python around these
//! functions; when the library's API moves, this file is the one to change.
//!
//! Where the command line checks an option in its own code (the range of an
//! amplitude, the scenario of `simulate`, the strategy of `optimize`), the
//! same check is made here with the Python argument's name as the field.

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use hemopt::cli::args::{closed, count_in, open_closed};
pub use hemopt::config::Config;
use hemopt::error::{bound, num, HemoptError, SpeedAt};
use hemopt::models::{self, sample, ModelKind};
use hemopt::scenario::{Duty, Scenario};
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::HEM_PARAMETERS;

/// What every call returns.
pub type Result<T> = std::result::Result<T, HemoptError>;

/// An input error of argument `field`.
fn input(field: &str, message: impl Into<String>) -> HemoptError {
    HemoptError::Input {
        field: field.into(),
        message: message.into(),
    }
}

/// `e` with its field renamed to `field` when it is an input error (the
/// library names the command line's option; the caller gave an argument).
fn as_argument(e: HemoptError, field: &str) -> HemoptError {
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
    match pairs {
        [] => Ok(cfg.clone()),
        [(key, value)] => cfg.with_hem(key, *value),
        _ => {
            if let Some((key, _)) = pairs.iter().find(|(k, _)| cfg.hem.get(k).is_none()) {
                return Err(unknown_key(cfg, key));
            }
            let mut doc: toml::Table =
                toml::from_str(&cfg.to_toml()).map_err(|e| HemoptError::Numerical {
                    context: "configuration".into(),
                    message: format!("its TOML does not read back: {e}"),
                })?;
            let mut hem = match doc.remove("hem") {
                Some(toml::Value::Table(t)) => t,
                _ => toml::Table::new(),
            };
            for (key, value) in pairs {
                hem.insert(key.clone(), toml::Value::Float(*value));
            }
            doc.insert("hem".into(), toml::Value::Table(hem));
            Config::from_toml(&doc.to_string())
        }
    }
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
fn design(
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
fn unix_now() -> f64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(f64::NAN, |d| d.as_secs_f64())
}

// ---------------------------------------------------------------- a batch of designs

/// The outcome of [`evaluate`], one entry per design in the order given.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The duty's objective of each design (`objective_unit`).
    pub objective: Vec<f64>,
    /// `100 (J₀ − J) / J₀` of each against the baseline (%).
    pub improvement_percent: Vec<f64>,
    /// The largest band-limited magnitude of the signal (its unit).
    pub peak: Vec<f64>,
    /// The signal's `W_k`-weighted RMS (its unit).
    pub wk_rms: Vec<f64>,
    /// The signal's largest `W_k`-weighted magnitude (its unit).
    pub wk_peak: Vec<f64>,
    /// The RMS over the mounts of each one's RMS relative motion (mm).
    pub shake_rms_mm: Vec<f64>,
    /// Each mount's RMS relative motion (mm), a row per design.
    pub mount_rms_mm: Vec<Vec<f64>>,
    /// Each mount's largest relative motion (mm), a row per design.
    pub mount_peak_mm: Vec<Vec<f64>>,
    /// Mounts of the model (3, or 1 for model No. 3).
    pub mounts: usize,
    /// The baseline design's objective (`objective_unit`).
    pub baseline_objective: f64,
    /// The objective's unit.
    pub objective_unit: &'static str,
    /// What the objective measures.
    pub signal: &'static str,
    /// When the work began and ended (s since the Unix epoch).
    pub started_unix_s: f64,
    /// See `started_unix_s`.
    pub finished_unix_s: f64,
}

/// Check `designs` as [`evaluate`] does before it runs them (the model
/// applies to `cfg`, each row is a design of its space, named `designs[i]`),
/// without running them.
pub fn check_designs(
    cfg: &Config,
    kind: ModelKind,
    designs: &[Vec<f64>],
    columns: usize,
) -> Result<()> {
    hemopt::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    if designs.is_empty() && columns != space.len() {
        // No row to name: say what the columns are.
        return Err(input(
            "designs",
            format!(
                "an array of shape (0, {columns}): give {} columns, the ratios of {}",
                space.len(),
                space.symbols()
            ),
        ));
    }
    for (i, x) in designs.iter().enumerate() {
        space.point(&format!("designs[{i}]"), x)?;
    }
    Ok(())
}

/// Each of `designs` (ratios in the order of `[design] variables`) in model
/// `kind` under `duty`, against the baseline, on rayon's pool of the calling
/// thread; a set `cancel` stops it between designs. `columns`: the columns
/// of the caller's array (checked when it has no rows).
pub fn evaluate(
    cfg: &Config,
    kind: ModelKind,
    duty: Duty,
    designs: &[Vec<f64>],
    columns: usize,
    cancel: Option<&AtomicBool>,
) -> Result<Batch> {
    check_designs(cfg, kind, designs, columns)?;
    let started_unix_s = unix_now();
    let out = hemopt::batch::evaluate_designs(cfg, kind, duty, designs, cancel)?;
    let finished_unix_s = unix_now();
    let d = &out.designs;
    let col = |f: fn(&hemopt::batch::DesignOutcome) -> f64| d.iter().map(f).collect::<Vec<f64>>();
    Ok(Batch {
        objective: col(|o| o.objective),
        improvement_percent: col(|o| o.improvement_percent),
        peak: col(|o| o.measures.peak),
        wk_rms: col(|o| o.measures.wk_rms),
        wk_peak: col(|o| o.measures.wk_peak),
        shake_rms_mm: col(|o| o.measures.shake_mm()),
        mount_rms_mm: d
            .iter()
            .map(|o| o.measures.mounts.iter().map(|m| m.rms_mm).collect())
            .collect(),
        mount_peak_mm: d
            .iter()
            .map(|o| o.measures.mounts.iter().map(|m| m.peak_mm).collect())
            .collect(),
        mounts: kind.mount_names(cfg).len(),
        baseline_objective: out.baseline_objective,
        objective_unit: out.objective_unit,
        signal: out.signal,
        started_unix_s,
        finished_unix_s,
    })
}

// ---------------------------------------------------------------- the mount on the shaker

/// One point of a dynamic-stiffness curve.
pub use hemopt::dynstiff::DynStiffPoint as StiffnessPoint;

/// The mount of `cfg` on the shaker at `amplitude_m` (m, `(0, 10 mm]`) and
/// each of `frequencies_hz` (each in `[1 mHz, 2 kHz]`), as `hemopt dynstiff`
/// measures it, in parallel over the frequencies.
pub fn dynamic_stiffness(
    cfg: &Config,
    frequencies_hz: &[f64],
    amplitude_m: f64,
) -> Result<Vec<StiffnessPoint>> {
    use hemopt::dynstiff::{MAX_AMPLITUDE_MM, MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ};
    let amp = open_closed("amplitude_m", amplitude_m, 0.0, MAX_AMPLITUDE_MM * 1e-3)?;
    for (i, &f) in frequencies_hz.iter().enumerate() {
        closed(
            &format!("frequencies_hz[{i}]"),
            f,
            MIN_FREQUENCY_HZ,
            MAX_FREQUENCY_HZ,
        )?;
    }
    let hem = cfg.hem.params()?;
    let settings = hemopt::dynstiff::DynStiffSettings::default();
    hemopt::dynstiff::sweep(&hem, amp, frequencies_hz, &settings).map_err(|e| {
        let lo = frequencies_hz.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = frequencies_hz.iter().copied().fold(0.0, f64::max);
        HemoptError::sim(e, &hemopt_core::hem::HEM_STATE_NAMES).in_run(
            format!(
                "dynamic stiffness of the mount at {} mm, {}–{} Hz",
                num(amp * 1e3),
                bound(lo),
                bound(hi)
            ),
            None,
            Some("check the mount's parameters".into()),
        )
    })
}

/// `points` frequencies from `fmin` to `fmax` (Hz), evenly spaced in their
/// logarithm: the grid of `hemopt dynstiff --fmin --fmax --points`.
pub fn log_frequencies(fmin: f64, fmax: f64, points: u64) -> Result<Vec<f64>> {
    use hemopt::dynstiff::{MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ};
    let fmin = closed("fmin", fmin, MIN_FREQUENCY_HZ, MAX_FREQUENCY_HZ)?;
    let fmax = closed("fmax", fmax, fmin, MAX_FREQUENCY_HZ)?;
    let points = count_in("points", points, 1, 100_000)?;
    Ok(hemopt::dynstiff::log_frequencies(
        fmin,
        fmax,
        points as usize,
    ))
}

// ---------------------------------------------------------------- fit

/// Where a fit's measurements come from.
pub enum FitData<'a> {
    /// CSV files as `hemopt fit --data` names them (`FILE` or `FILE@A`).
    Files(&'a [String]),
    /// A table as CSV text (named `table` in messages), and the amplitude of
    /// every row when it has no amplitude column (mm).
    Table {
        /// The CSV text.
        text: &'a str,
        /// The amplitude (mm).
        amplitude_mm: Option<f64>,
    },
}

/// The most starts of a fit (as `hemopt fit --starts`).
const MAX_STARTS: u64 = 100;

/// A fit's outcome: the document `hemopt fit --json` prints (without the
/// output folder) and the configuration with the fitted values.
pub struct Fitted {
    /// The JSON document.
    pub json: serde_json::Value,
    /// `cfg` with the fitted `[hem]` values.
    pub config: Config,
}

/// The `params` of `cfg`'s mount (default: the rig's parameters) fitted to
/// `data` from `starts` starts (the first the configuration, the others drawn
/// from `seed`), as `hemopt fit` fits them.
pub fn fit(
    cfg: &Config,
    data: FitData<'_>,
    params: Option<&[String]>,
    starts: u64,
    seed: u64,
) -> Result<Fitted> {
    use hemopt::fit::{data as fd, FitSettings, RIG_PARAMETERS};
    let names = match params {
        Some(list) => hemopt::fit::parameter_names("params", &list.join(","))?,
        None => RIG_PARAMETERS.to_vec(),
    };
    let starts = count_in("starts", starts, 1, MAX_STARTS)? as usize;
    let measured = match data {
        FitData::Files(files) => {
            let sources = files
                .iter()
                .map(|t| fd::Source::parse(t))
                .collect::<Result<Vec<_>>>()
                .map_err(|e| as_argument(e, "data"))?;
            fd::read(&sources).map_err(|e| as_argument(e, "data"))?
        }
        FitData::Table { text, amplitude_mm } => {
            fd::from_text("table", text, amplitude_mm).map_err(|e| as_argument(e, "data"))?
        }
    };
    if 2 * measured.len() <= names.len() {
        return Err(input(
            "data",
            format!(
                "{} measured points give {} residuals for {} parameters: give more points than half the parameters, or fewer params",
                measured.len(),
                2 * measured.len(),
                names.len()
            ),
        ));
    }
    cfg.hem.params()?;
    let base = cfg.hem.raw();
    hemopt::fit::check_start("params", &base, &names)?;
    let mut settings = FitSettings::new(names);
    settings.starts = starts;
    settings.seed = seed;
    let t0 = std::time::Instant::now();
    let outcome = hemopt::fit::fit(&base, &measured, &settings)?;
    let seconds = t0.elapsed().as_secs_f64();
    let mut json = hemopt::report::fit::json(&outcome, "", seconds);
    if let Some(doc) = json.as_object_mut() {
        doc.remove("out");
    }
    let pairs: Vec<(String, f64)> = outcome
        .parameters
        .iter()
        .map(|p| (p.name.to_string(), p.value))
        .collect();
    let config = with_hem(cfg, &pairs)?;
    Ok(Fitted { json, config })
}

// ---------------------------------------------------------------- optimization

/// The document `hemopt optimize --json` prints for model `kind` under `cfg`:
/// DTS with `budget` evaluations from `seed` (defaults: `[reproduce]`), or,
/// with `via`, model No. 1 through the cheap model No. `via` (2 or 3). A set
/// `cancel` stops a DTS search between evaluations.
pub fn optimize(
    cfg: &Config,
    kind: ModelKind,
    objective: &str,
    via: Option<i64>,
    budget: Option<u64>,
    seed: Option<u64>,
    cancel: Option<Arc<AtomicBool>>,
) -> Result<serde_json::Value> {
    use hemopt::study::optimization::{optimization, OptimizeOptions};
    let objective = hemopt::plan::ObjectiveKind::parse("objective", objective)?;
    let via = match via {
        None => None,
        Some(_) if kind != ModelKind::Full => {
            return Err(input(
                "via",
                format!(
                    "the multi-fidelity strategy optimizes model No. 1 through a cheap model: give model=1, not {}, or leave via out",
                    kind.number()
                ),
            ))
        }
        Some(2) => Some(ModelKind::Powertrain),
        Some(3) => Some(ModelKind::Single),
        Some(v) => {
            return Err(input(
                "via",
                format!("{} is not a cheap model: allowed 2 or 3", num(v as f64)),
            ))
        }
    };
    hemopt::design::check_applies(cfg, kind)?;
    if let Some(v) = via {
        hemopt::design::check_applies(cfg, v)?;
    }
    let default_budget = match via {
        None => cfg.reproduce.budget,
        Some(_) => hemopt::study::fidelity::default_budget(cfg),
    };
    let o = OptimizeOptions {
        kind,
        objective,
        via,
        budget: count_in("budget", budget.unwrap_or(default_budget), 1, 1_000_000)?,
        seed: seed.unwrap_or(cfg.reproduce.seed),
        cancel,
    };
    let w = hemopt::work::optimization(cfg, &o)?;
    let r = optimization(
        cfg,
        &o,
        &hemopt::progress::Progress::hidden(),
        w.cpu_seconds,
    )?;
    serde_json::to_value(&r).map_err(|e| HemoptError::Numerical {
        context: "optimization".into(),
        message: format!("its document cannot be written: {e}"),
    })
}

// ---------------------------------------------------------------- time series

/// What a time series runs under.
#[derive(Debug, Clone, Copy)]
pub enum Run {
    /// One of the mount's duties (the run-up among them).
    Duty(Duty),
    /// The engine at `rpm` for `duration_s` (s) on a still ground.
    Constant {
        /// Engine speed (rpm).
        rpm: f64,
        /// Duration (s).
        duration_s: f64,
    },
}

/// The longest run at constant speed (s), as `hemopt simulate --duration`.
pub const MAX_DURATION_S: f64 = 600.0;

/// A time series: each column's name (quantity and unit) and values.
#[derive(Debug, Clone)]
pub struct Series {
    /// Column names, in the order of `hemopt simulate`'s CSV.
    pub columns: Vec<&'static str>,
    /// Each column's values, one per sample.
    pub values: Vec<Vec<f64>>,
}

/// The scenario of `run` under `cfg`.
fn scenario(cfg: &Config, run: Run) -> Result<Scenario> {
    match run {
        Run::Duty(d) => Scenario::new(cfg, d),
        Run::Constant { rpm, duration_s } => {
            let p = SpeedProfile::constant(rpm).map_err(|_| {
                input(
                    "rpm",
                    format!("{} is out of range: allowed (0, 20000]", num(rpm)),
                )
            })?;
            let d = open_closed("duration_s", duration_s, 0.0, MAX_DURATION_S)?;
            Scenario::driven(cfg, p, d).map_err(|e| match e.field {
                "objective.t_start" => input(
                    "duration_s",
                    format!(
                        "{} is shorter than one sample: allowed [{}, {}]",
                        num(d),
                        bound(1.0 / cfg.objective.sample_rate_hz),
                        num(MAX_DURATION_S)
                    ),
                ),
                _ => e.into(),
            })
        }
    }
}

/// The time series of design `ratios` (default: the baseline) in model
/// `kind` under `run`, as `hemopt simulate` writes it; a set `cancel` stops
/// it at the next sample.
pub fn simulate(
    cfg: &Config,
    kind: ModelKind,
    ratios: Option<&[f64]>,
    run: Run,
    cancel: Option<&AtomicBool>,
) -> Result<Series> {
    hemopt::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    let design = design(cfg, "design", ratios)?;
    let scenario = scenario(cfg, run)?;
    let at = scenario.engine_on().then_some(SpeedAt(*scenario.profile()));
    let fail = |e: HemoptError| {
        e.in_run(
            format!(
                "model No. {}, {}, {}",
                kind.number(),
                scenario.name(),
                space.context(&design.ratios())
            ),
            at,
            hemopt::study::hint(cfg),
        )
    };
    let scenario = if kind.feels_road_through_base() {
        models::base::with_body(cfg, scenario.clone()).map_err(fail)?
    } else {
        scenario.clone()
    };
    let on_road = scenario.road().is_some();
    let columns = sample::columns(kind, on_road);
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let stopped = || cancel.is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
    models::stream(cfg, kind, &design, &scenario, |s| {
        if stopped() {
            return Err(HemoptError::Interrupted);
        }
        for (col, v) in values.iter_mut().zip(sample::row(kind, on_road, s)) {
            col.push(v);
        }
        Ok(())
    })
    .map_err(fail)?;
    Ok(Series { columns, values })
}

// ---------------------------------------------------------------- modes

/// The frame the modes' coordinates are named in, as `hemopt modes` says it.
const MODES_FRAME: &str = "ISO 8855: x forward, y left, z up";

/// The document `hemopt modes --json` prints for model `n` (1 or 2) and
/// design `ratios` (default: the baseline): the undamped modes (rubber only,
/// or with the locked fluid as a stiffness), the damped modes of the whole
/// linearized model with the decoupler locked and free, and the engine
/// orders crossing them within the run-up.
pub fn modes(
    cfg: &Config,
    n: i64,
    ratios: Option<&[f64]>,
    rubber_only: bool,
) -> Result<serde_json::Value> {
    use hemopt::modes::damped::{damped_modes, DampedMode, Linearization};
    use hemopt::modes::FluidTreatment;
    let kind = match n {
        1 => ModelKind::Full,
        2 => ModelKind::Powertrain,
        n => {
            return Err(input(
                "model",
                format!("{} has no modal analysis: allowed 1 or 2", num(n as f64)),
            ))
        }
    };
    hemopt::design::check_applies(cfg, kind)?;
    let design = design(cfg, "design", ratios)?;
    let (fluid, fluid_name) = if rubber_only {
        (FluidTreatment::RubberOnly, "rubber only")
    } else {
        (FluidTreatment::LockedStatic, "decoupler locked")
    };
    let hem = cfg.hem.params()?;
    let undamped = hemopt::modes::modes_with_design(kind, &cfg.vehicle, &hem, &design, fluid)
        .map_err(HemoptError::Vehicle)?;
    let damped: Vec<(Linearization, Vec<DampedMode>)> = Linearization::BOTH
        .iter()
        .map(|&lin| Ok((lin, damped_modes(cfg, kind, &design, lin)?)))
        .collect::<Result<_>>()?;
    let (lo, hi) = (cfg.run_up.rpm_start, cfg.run_up.rpm_end);
    let crossings = hemopt::modes::campbell::crossings(&damped, lo.min(hi), lo.max(hi));
    let list: Vec<serde_json::Value> = undamped
        .iter()
        .map(|m| serde_json::json!({"frequency_hz": m.frequency_hz, "description": m.description}))
        .collect();
    let damped: Vec<serde_json::Value> = damped
        .iter()
        .map(|(lin, list)| serde_json::json!({"linearization": lin, "modes": list}))
        .collect();
    Ok(serde_json::json!({
        "model": n,
        "frame": MODES_FRAME,
        "fluid": fluid_name,
        "modes": list,
        "damped": damped,
        "crossings": crossings,
    }))
}
