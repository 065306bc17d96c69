//! Mount parameters fitted to measured dynamic stiffness.
//!
//! The forward model is the mount on the shaker of [`crate::dynstiff`] at each
//! measured amplitude and frequency; the fit is a bounded nonlinear least
//! squares in the log-ratios of the chosen `[hem]` parameters to the
//! configuration's values ([`lsq`]), from several starts, with standard errors
//! and correlations from the Jacobian at the optimum ([`stats`]), the Jacobian
//! from the periodic orbit's parameter sensitivities ([`sensitivity`]). The data
//! come from CSV files ([`data`]) and are checked for a unit slip ([`sanity`]);
//! [`synthetic`] makes data sets of known truth for the coverage check, and
//! [`vehicle`] carries a fitted mount into models No. 1 and 2; [`mod@starts`] draws
//! the starts. `docs/model.md`
//! (Fitting the mount) gives the residuals, their weights and the
//! parameterisation.

pub mod data;
pub mod lsq;
pub mod sanity;
pub mod sensitivity;
pub mod starts;
pub mod stats;
pub mod synthetic;
pub mod vehicle;

use hemopt_core::hem::{hem_parameter, HemRaw, HEM_VALUE_NAMES};

use crate::dynstiff::{DynStiffPoint, DynStiffSettings};
use crate::error::{bound, num, HemoptError};
use data::Measurement;
use lsq::{EvalFailure, Forward, SolverSettings, StartOutcome};

/// The parameters a rig test identifies, fitted by default: the rubber, the
/// chamber compliances, the inertia track and the decoupler.
pub const RIG_PARAMETERS: [&str; 8] = ["k_r", "c_r", "c_1", "c_2", "i_i", "r_i", "i_d", "r_d"];

/// The decoupler's end-stop and switching constants of eqs. (5) and (8), which
/// `--params` may add.
pub const END_STOP_PARAMETERS: [&str; 5] = ["r_0", "x_0", "q_0", "p_0", "x_1"];

/// Relative standard error above which the data count as hardly determining
/// a parameter: the linear estimate of its error is then no longer reliable
/// (`docs/fit.md`).
pub const WEAK_RELATIVE_ERROR: f64 = 0.1;

/// |correlation| above which two parameters count as not separated.
pub const STRONG_CORRELATION: f64 = 0.95;

pub use sanity::{weak_direction, WeakDirection, WEAK_PAIR, WEAK_PAIR_CORRELATION};
use starts::same_optimum;
pub use starts::{starts, START_SPREAD};

/// How to fit.
#[derive(Debug, Clone)]
pub struct FitSettings {
    /// The `[hem]` keys fitted.
    pub names: Vec<&'static str>,
    /// Starts (the first is the configuration's values).
    pub starts: usize,
    /// Seed of the other starts.
    pub seed: u64,
    /// Each parameter within `[p⁰ / F, p⁰ · F]` of the configuration's value.
    pub bound_factor: f64,
    /// The most iterations of one start.
    pub max_iterations: usize,
    /// The dynamic-stiffness settings of every evaluation.
    pub dynstiff: DynStiffSettings,
    /// Where the bar over the starts is drawn (hidden unless on a terminal).
    pub progress: crate::progress::Progress,
}

impl FitSettings {
    /// The defaults for `names`.
    pub fn new(names: Vec<&'static str>) -> Self {
        FitSettings {
            names,
            starts: 4,
            seed: 1,
            bound_factor: 10.0,
            max_iterations: 30,
            dynstiff: DynStiffSettings::default(),
            progress: crate::progress::Progress::hidden(),
        }
    }
}

/// `--params`: a comma-separated list of `[hem]` keys; unknown or repeated
/// names are refused, naming them.
pub fn parameter_names(field: &str, list: &str) -> Result<Vec<&'static str>, HemoptError> {
    let mut out: Vec<&'static str> = Vec::new();
    for raw in list.split(',') {
        let name = raw.trim();
        if name.is_empty() {
            return Err(HemoptError::Input {
                field: field.into(),
                message: format!(
                    "`{list}` has an empty name: give [hem] keys separated by commas, e.g. k_r,c_r"
                ),
            });
        }
        let Some((_, spec)) = hem_parameter(name) else {
            return Err(HemoptError::Input {
                field: field.into(),
                message: format!(
                    "`{name}` is not a key of [hem]; allowed: {}",
                    HEM_VALUE_NAMES.join(", ")
                ),
            });
        };
        let known = &spec.name;
        if out.contains(known) {
            return Err(HemoptError::Input {
                field: field.into(),
                message: format!("`{name}` is given twice: name each parameter once"),
            });
        }
        out.push(known);
    }
    Ok(out)
}

/// Refuse a fitted parameter that is zero in the configuration: its
/// log-ratio has no start.
pub fn check_start(
    field: &str,
    base: &HemRaw<f64>,
    names: &[&'static str],
) -> Result<(), HemoptError> {
    for name in names {
        let v = value_of(base, name).unwrap_or(f64::NAN);
        if !(v.is_finite() && v > 0.0) {
            return Err(HemoptError::Input {
                field: field.into(),
                message: format!(
                    "hem.{name} = {} in the configuration: the fit scales each parameter from a positive starting value; set hem.{name} > 0 in --config",
                    num(v)
                ),
            });
        }
    }
    Ok(())
}

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedParameter {
    /// The `[hem]` key.
    pub name: &'static str,
    /// Its SI unit.
    pub unit: &'static str,
    /// The configuration's value (the first start).
    pub start: f64,
    /// The fitted value.
    pub value: f64,
    /// Its standard error (`None`: the data do not determine it).
    pub std_error: Option<f64>,
    /// The standard error of its logarithm: the relative error for small ones.
    pub relative_std_error: Option<f64>,
    /// At (within 1 % in log-ratio of) a bound of `[p⁰ / F, p⁰ · F]`.
    pub at_bound: bool,
}

/// One start's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct StartSummary {
    /// The residual RMS at its end (dimensionless).
    pub residual_rms: f64,
    /// Its iterations.
    pub iterations: usize,
    /// Its evaluations (each one of every point).
    pub evaluations: usize,
    /// What stopped it.
    pub stop: String,
}

/// The outcome of a fit.
#[derive(Debug, Clone)]
pub struct FitOutcome {
    /// The fitted parameters, in the order asked.
    pub parameters: Vec<FittedParameter>,
    /// Their correlation matrix (`None` where undetermined).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// RMS of all residuals (relative |K| errors and loss-angle errors in rad).
    pub residual_rms: f64,
    /// RMS of the relative |K| errors (%).
    pub stiffness_rms_percent: f64,
    /// RMS of the loss-angle errors (degrees).
    pub loss_angle_rms_deg: f64,
    /// A poor fit ([`sanity::poor_fit`]): its warning leads the warnings.
    pub poor: bool,
    /// Each measured point with the fitted model's.
    pub points: Vec<(Measurement, DynStiffPoint)>,
    /// Each start, in order.
    pub starts: Vec<StartSummary>,
    /// The start that gave the fit.
    pub best_start: usize,
    /// Starts that reached the best fit (every determined parameter within
    /// three standard errors of it).
    pub starts_at_best: usize,
    /// What the user should know: undetermined parameters, strong
    /// correlations, bounds, unsteady points.
    pub warnings: Vec<String>,
    /// The weak `c_1`–`c_b` direction when the data cannot separate them
    /// (its warning is among the warnings).
    pub weak_direction: Option<WeakDirection>,
    /// The configuration's mount with the fitted values.
    pub fitted: HemRaw<f64>,
    /// Evaluations over all starts and the statistics.
    pub evaluations: usize,
}

/// The configuration's mount failing at a data point, as a run failure.
fn at_point(e: EvalFailure, data: &[Measurement], what: &str) -> HemoptError {
    match e {
        EvalFailure::Invalid(f) => HemoptError::Numerical {
            context: what.into(),
            message: format!("the mount is not valid ({f})"),
        },
        EvalFailure::Simulation { point, error } => {
            let at = data.get(point).map_or(String::new(), |m| {
                format!(
                    " at {} mm, {} Hz",
                    num(m.amplitude_mm),
                    bound(m.frequency_hz)
                )
            });
            HemoptError::sim(error, &hemopt_core::hem::HEM_STATE_NAMES).in_run(
                format!("{what}{at}"),
                None,
                Some("check the mount's parameters".into()),
            )
        }
        EvalFailure::NotPeriodic { point, response } => {
            let at = data.get(point).map_or(String::new(), |m| {
                format!(
                    " at {} mm, {} Hz",
                    num(m.amplitude_mm),
                    bound(m.frequency_hz)
                )
            });
            HemoptError::Numerical {
                context: format!("{what}{at}"),
                message: format!(
                    "the response is {}, not a stable periodic orbit of the forcing's period: its dynamic stiffness is not defined; check the mount's parameters or drop the point",
                    response.describe()
                ),
            }
        }
    }
}

fn rms(xs: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 {
        0.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Fit `settings.names` of `base` to `data`.
pub fn fit(
    base: &HemRaw<f64>,
    data: &[Measurement],
    settings: &FitSettings,
) -> Result<FitOutcome, HemoptError> {
    let n = settings.names.len();
    let fwd = Forward {
        base,
        names: &settings.names,
        data,
        settings: &settings.dynstiff,
    };
    let half_width = settings.bound_factor.ln();
    let solver = SolverSettings {
        half_width,
        max_iterations: settings.max_iterations,
    };
    let bar = settings
        .progress
        .count("fit", settings.starts as u64, "starts");
    let mut outcomes: Vec<Option<StartOutcome>> = Vec::new();
    let mut evaluations = 0;
    let mut best: Option<(usize, f64)> = None;
    for (k, theta0) in starts(n, settings.starts, settings.seed, half_width)
        .into_iter()
        .enumerate()
    {
        evaluations += 1;
        let start = match fwd.evaluate(&theta0, None) {
            Ok(ev) => ev,
            Err(e) if k == 0 => {
                return Err(at_point(e, data, "the configuration's mount on the shaker"))
            }
            Err(_) => {
                outcomes.push(None);
                continue;
            }
        };
        if k == 0 {
            sanity::check_scale(data, &start.points, settings.bound_factor)?;
        }
        let o = lsq::solve(fwd, solver, &theta0, start);
        evaluations += o.evaluations - 1;
        let cost = o.evaluation.cost();
        if best.is_none_or(|(_, c)| cost < c) {
            best = Some((k, cost));
        }
        outcomes.push(Some(o));
        bar.inc();
    }
    drop(bar);
    let (best_start, _) = best.unwrap_or((0, f64::INFINITY));
    let Some(Some(best)) = outcomes.get(best_start).cloned() else {
        return Err(HemoptError::Numerical {
            context: "fit".into(),
            message: "no start could be evaluated".into(),
        });
    };
    let jac = fwd
        .jacobian(&best.theta, &best.evaluation)
        .map_err(|e| at_point(e, data, "the fitted mount's sensitivities"))?;
    evaluations += 1;
    let st = stats::statistics(&jac, &best.evaluation.residuals);
    let values = fwd.values(&best.theta);
    let mut fitted = *base;
    for (name, v) in settings.names.iter().zip(&values) {
        if let Some(slot) = value_mut(&mut fitted, name) {
            *slot = *v;
        }
    }
    let mut warnings = Vec::new();
    let parameters: Vec<FittedParameter> = settings
        .names
        .iter()
        .enumerate()
        .map(|(j, &name)| {
            let start = value_of(base, name).unwrap_or(f64::NAN);
            let value = values.get(j).copied().unwrap_or(f64::NAN);
            let rel = st.std_theta.get(j).copied().flatten();
            let theta = best.theta.get(j).copied().unwrap_or(0.0);
            FittedParameter {
                name,
                unit: unit_of(name),
                start,
                value,
                std_error: rel.map(|s| s * value),
                relative_std_error: rel,
                at_bound: theta.abs() >= 0.99 * half_width,
            }
        })
        .collect();
    for group in &st.undetermined {
        let names: Vec<&str> = group
            .iter()
            .filter_map(|&j| settings.names.get(j).copied())
            .collect();
        warnings.push(match names.as_slice() {
            [one] => format!("the data cannot determine {one}: the measured curves do not depend on it"),
            _ => format!(
                "the data cannot separate {}: only a combination of them changes the measured curves",
                names.join(", ")
            ),
        });
    }
    for p in &parameters {
        if let Some(r) = p.relative_std_error {
            if r > WEAK_RELATIVE_ERROR {
                warnings.push(format!(
                    "the data hardly determine {}: its standard error is {} % of its value, and its true error may be larger",
                    p.name,
                    bound((100.0 * r).round())
                ));
            }
        }
        if p.at_bound {
            let side = if p.value > p.start { "upper" } else { "lower" };
            warnings.push(format!(
                "{} at its {side} bound {} {} ({} of the configuration's {}): the bound, not the data, stops it",
                p.name,
                bound(p.value),
                p.unit,
                if side == "upper" {
                    format!("×{}", num(settings.bound_factor))
                } else {
                    format!("÷{}", num(settings.bound_factor))
                },
                bound(p.start)
            ));
        }
    }
    let weak = weak_direction(&settings.names, &st.correlation);
    if let Some(w) = &weak {
        warnings.push(w.warning());
    }
    for i in 0..n {
        for j in (i + 1)..n {
            // The weak pair has its own warning.
            let pair = [settings.names.get(i), settings.names.get(j)];
            if weak.is_some()
                && pair
                    .iter()
                    .all(|p| p.is_some_and(|p| WEAK_PAIR.contains(p)))
            {
                continue;
            }
            if let Some(c) = st
                .correlation
                .get(i)
                .and_then(|r| r.get(j))
                .copied()
                .flatten()
            {
                if c.abs() > STRONG_CORRELATION {
                    warnings.push(format!(
                        "the data cannot separate {} and {}: their estimates are correlated by {:.3}",
                        settings.names.get(i).copied().unwrap_or(""),
                        settings.names.get(j).copied().unwrap_or(""),
                        c
                    ));
                }
            }
        }
    }
    let residuals = &best.evaluation.residuals;
    let stiffness_rms_percent = 100.0 * rms(residuals.iter().step_by(2).copied());
    let loss_angle_rms_deg = rms(residuals.iter().skip(1).step_by(2).copied()).to_degrees();
    let poor = sanity::poor_fit(stiffness_rms_percent, loss_angle_rms_deg);
    if let Some(w) = &poor {
        warnings.insert(0, w.clone());
    }
    let starts: Vec<StartSummary> = outcomes
        .iter()
        .map(|o| match o {
            Some(o) => StartSummary {
                residual_rms: rms(o.evaluation.residuals.iter().copied()),
                iterations: o.iterations,
                evaluations: o.evaluations,
                stop: o.stop.describe(),
            },
            None => StartSummary {
                residual_rms: f64::NAN,
                iterations: 0,
                evaluations: 1,
                stop: "its starting mount could not be evaluated".into(),
            },
        })
        .collect();
    let starts_at_best = outcomes
        .iter()
        .flatten()
        .filter(|o| same_optimum(&o.theta, &best.theta, &st.std_theta))
        .count();
    Ok(FitOutcome {
        parameters,
        correlation: st.correlation,
        residual_rms: rms(residuals.iter().copied()),
        stiffness_rms_percent,
        loss_angle_rms_deg,
        poor: poor.is_some(),
        points: data
            .iter()
            .copied()
            .zip(best.evaluation.points.iter().copied())
            .collect(),
        starts,
        best_start,
        starts_at_best,
        warnings,
        weak_direction: weak,
        fitted,
        evaluations,
    })
}

/// The SI unit of `[hem]` key `name`.
pub fn unit_of(name: &str) -> &'static str {
    hem_parameter(name).map_or("", |(_, p)| p.unit)
}

/// The value of `[hem]` key `name` in `raw`.
pub fn value_of(raw: &HemRaw<f64>, name: &str) -> Option<f64> {
    let (i, _) = hem_parameter(name)?;
    raw.values().get(i).copied()
}

/// The value of `[hem]` key `name` in `raw`, to change it.
pub fn value_mut<'a>(raw: &'a mut HemRaw<f64>, name: &str) -> Option<&'a mut f64> {
    let (i, _) = hem_parameter(name)?;
    raw.values_mut().into_iter().nth(i)
}
