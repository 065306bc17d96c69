//! The work of a run, estimated before it starts, and the ceiling beyond which
//! a run is refused (exit status 2) unless `--work-limit` lifts it.
//!
//! Work is counted in integrator steps and converted to CPU time with the cost
//! of one step of each model, measured on the reference machine (the 2-core CI
//! machine, release build; `docs/reliability.md`). The step count of one
//! simulation of `T` seconds is `T` times the larger of
//!
//! - the sample rate (each sample ends a step),
//! - `1 / h_max` (adaptive methods) or `1 / rk4_step_s` (RK4),
//! - the rate the tolerance asks for: the measured rate at `rtol = 1e-4`
//!   scaled by `(1e-4 / rtol)^(1/q)`, `q` the order of the error estimate
//!   (3 for Rosenbrock 2(3), 5 for Dormand–Prince 5(4)), and for the explicit
//!   Dormand–Prince the stability limit of the stiff fluid states.
//!
//! The estimate is meant as an upper bound for ordinary parameters; the
//! property test of the command line (`host/tests/cli_properties.rs`) runs every
//! accepted case under a small ceiling with a time limit and fails if one
//! overruns.
//!
//! The estimates of the runs made of objective evaluations (`reproduce`, the
//! optimizations, the studies) are in `runs.rs`.

use crate::config::{Config, Method};
use crate::error::{num, HemoptError};
use crate::models::ModelKind;

mod runs;

pub use runs::*;

/// The default ceiling (CPU-hours of the reference machine): a full
/// `reproduce` on the defaults is about 0.1 of it.
pub const DEFAULT_LIMIT_CPU_HOURS: f64 = 8.0;

/// The largest ceiling `--work-limit` takes (CPU-hours).
pub const MAX_LIMIT_CPU_HOURS: f64 = 1e6;

/// A run's estimated work.
#[derive(Debug, Clone, PartialEq)]
pub struct Work {
    /// Integrator steps (or, for `dts-bench`, evaluations).
    pub steps: f64,
    /// CPU time on the reference machine (s).
    pub cpu_seconds: f64,
    /// What dominates it, and what to change, in the user's words.
    pub what: String,
    /// The unit of `steps`.
    pub unit: &'static str,
}

impl Work {
    /// `1.2e7 integrator steps, about 40 CPU-seconds`.
    pub fn describe(&self) -> String {
        format!(
            "{} {}, about {}",
            num(two_digits(self.steps)),
            self.unit,
            cpu_time(self.cpu_seconds)
        )
    }
    /// This work `n` times.
    pub fn times(mut self, n: f64) -> Work {
        self.steps *= n;
        self.cpu_seconds *= n;
        self
    }
    /// This work and `other`; `other`'s description is kept when it dominates.
    pub fn plus(mut self, other: Work) -> Work {
        if other.cpu_seconds > self.cpu_seconds {
            self.what = other.what;
        }
        self.steps += other.steps;
        self.cpu_seconds += other.cpu_seconds;
        self
    }
}

/// `x` rounded to two significant digits.
fn two_digits(x: f64) -> f64 {
    format!("{x:.1e}").parse().unwrap_or(x)
}

/// `x` rounded up to two significant digits.
fn round_up(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = 10f64.powf(x.log10().floor() - 1.0);
    two_digits((x / scale).ceil() * scale)
}

/// A count as a whole number (`1000001`), or as [`num`] when it is beyond.
pub fn int(n: f64) -> String {
    if n.is_finite() && n.abs() < 1e15 {
        format!("{}", n.round() as i64)
    } else {
        num(n)
    }
}

fn cpu_time(s: f64) -> String {
    if !s.is_finite() {
        "forever".to_string()
    } else if s < 120.0 {
        format!("{} CPU-seconds", num(two_digits(s)))
    } else if s < 7200.0 {
        format!(
            "{} CPU-minutes",
            crate::error::bound((s / 6.0).round() / 10.0)
        )
    } else {
        format!("{} CPU-hours", num(two_digits(s / 3600.0)))
    }
}

/// The ceiling of a run's estimated work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkLimit {
    cpu_hours: f64,
}

impl WorkLimit {
    /// From `--work-limit` (CPU-hours; default [`DEFAULT_LIMIT_CPU_HOURS`]).
    pub fn from_option(h: Option<f64>) -> Result<WorkLimit, HemoptError> {
        let cpu_hours = match h {
            None => DEFAULT_LIMIT_CPU_HOURS,
            Some(h) => super::args::open_closed("--work-limit", h, 0.0, MAX_LIMIT_CPU_HOURS)?,
        };
        Ok(WorkLimit { cpu_hours })
    }
    /// Refuse `w` when it is over the ceiling.
    pub fn check(&self, w: &Work) -> Result<(), HemoptError> {
        let limit_s = self.cpu_hours * 3600.0;
        if w.cpu_seconds.is_finite() && w.steps.is_finite() && w.cpu_seconds <= limit_s {
            return Ok(());
        }
        let need = round_up(w.cpu_seconds / 3600.0 * 1.2);
        let lift = if need.is_finite() && need <= MAX_LIMIT_CPU_HOURS {
            format!(", or pass --work-limit {} to run it anyway", num(need))
        } else {
            String::new()
        };
        Err(HemoptError::Input {
            field: "--work-limit".into(),
            message: format!(
                "the estimated work, {}, is over the ceiling of {}: {}{lift}",
                w.describe(),
                cpu_time(limit_s),
                w.what
            ),
        })
    }
}

/// The order of the error estimate of an adaptive method (steps scale as
/// `rtol^(-1/q)`), and whether the method is explicit (stability-limited on
/// the stiff fluid states).
fn method_order(m: Method) -> (f64, bool) {
    if matches!(m, Method::Dopri5) {
        (5.0, true)
    } else {
        (3.0, false)
    }
}

/// Measured on the reference machine with the default configuration
/// (`hemopt objective --model N --json`: `steps` over the 4.5 s run-up):
/// adaptive steps per simulated second at `rtol = atol_frac = 1e-4`, models
/// No. 1, 2, 3, for Rosenbrock 2(3) (43 406, 46 609, 38 247 steps) and
/// Dormand–Prince 5(4) (581 870, 611 793, 279 348 steps, limited by the
/// stability of the stiff fluid states rather than by the tolerance).
const RATE_AT_DEFAULT: [[f64; 3]; 2] = [
    [9_650.0, 10_360.0, 8_500.0],
    [129_000.0, 136_000.0, 62_000.0],
];

/// Extreme but accepted mount parameters take more steps than the baseline
/// (measured on model No. 3: up to 6.1 times with `hem.x_0 = 1e-9`, 3.2 times
/// with `single.mass_kg = 1e-3`); the estimate allows twice the baseline's.
const SAFETY: f64 = 2.0;

/// CPU seconds per integrator step, models No. 1, 2, 3, for Rosenbrock 2(3),
/// Dormand–Prince 5(4) and RK4 (measured on the reference machine, release
/// build, the same runs as [`RATE_AT_DEFAULT`] and RK4 at 2 µs).
const STEP_COST: [[f64; 3]; 3] = [
    [16.1e-6, 13.5e-6, 4.4e-6],
    [8.2e-6, 7.5e-6, 1.7e-6],
    [5.0e-6, 3.9e-6, 1.1e-6],
];

fn model_index(kind: ModelKind) -> usize {
    match kind {
        ModelKind::Full => 0,
        ModelKind::Powertrain => 1,
        ModelKind::Single => 2,
    }
}

/// Integrator steps per simulated second of model `kind` under `cfg`, and
/// what sets that rate, in the configuration's words.
pub fn step_rate(cfg: &Config, kind: ModelKind) -> (f64, String) {
    let ic = &cfg.integrator;
    let fs = cfg.objective.sample_rate_hz;
    let k = model_index(kind);
    let sampling = (
        fs,
        format!(
            "a step per sample at objective.sample_rate_hz = {}",
            num(fs)
        ),
    );
    if matches!(ic.method, Method::Rk4) {
        // Each sample interval is cut into whole steps of at most rk4_step_s.
        let per_sample = (1.0 / (fs * ic.rk4_step_s)).ceil().max(1.0);
        if per_sample <= 1.0 {
            return sampling;
        }
        return (
            fs * per_sample,
            format!("integrator.rk4_step_s = {} s", num(ic.rk4_step_s)),
        );
    }
    let (q, explicit) = method_order(ic.method);
    let row = usize::from(explicit);
    let base = RATE_AT_DEFAULT
        .get(row)
        .and_then(|r| r.get(k))
        .copied()
        .unwrap_or(f64::INFINITY);
    // The error is weighed against atol + rtol·|y|: the looser of the two sets
    // the step. Faster engine speeds put more cycles into each second.
    let tol = ic.rtol.max(ic.atol_frac);
    let rpm_max = cfg
        .run_up
        .rpm_start
        .max(cfg.run_up.rpm_end)
        .max(cfg.reproduce.study_rpm_max);
    let speed = (rpm_max / 5000.0).max(1.0).sqrt();
    let tol_rate = SAFETY * speed * base * (1e-4 / tol).powf(1.0 / q);
    let h_rate = 1.0 / ic.h_max_s;
    let mut best = sampling;
    if h_rate > best.0 {
        best = (
            h_rate,
            format!("integrator.h_max_s = {} s", num(ic.h_max_s)),
        );
    }
    if tol_rate > best.0 {
        best = (
            tol_rate,
            format!(
                "the accuracy asked by integrator.rtol = {} and integrator.atol_frac = {}",
                num(ic.rtol),
                num(ic.atol_frac)
            ),
        );
    }
    best
}

/// `n` things, with the plural when `n` is not one.
fn plural(n: f64, one: &str, many: &str) -> String {
    format!("{} {}", int(n), if n == 1.0 { one } else { many })
}

/// CPU seconds of one step of model `kind` under `cfg`'s method.
pub fn step_cost(cfg: &Config, kind: ModelKind) -> f64 {
    let m = cfg.integrator.method;
    let row = if matches!(m, Method::Rk4) {
        2
    } else {
        usize::from(method_order(m).1)
    };
    STEP_COST
        .get(row)
        .and_then(|r| r.get(model_index(kind)))
        .copied()
        .unwrap_or(f64::INFINITY)
}

/// `runs` simulations of `kind` over `seconds` of simulated time each;
/// `advice` says what to change besides the rate's own setting.
pub fn simulations(cfg: &Config, kind: ModelKind, runs: f64, seconds: f64, advice: &str) -> Work {
    let (rate, why) = step_rate(cfg, kind);
    let steps = rate * seconds * runs;
    Work {
        steps,
        cpu_seconds: steps * step_cost(cfg, kind),
        what: format!(
            "{} of {} s of model No. {} at about {} steps per simulated second ({why}); {advice}",
            plural(runs, "simulation", "simulations"),
            num(two_digits(seconds)),
            kind.number(),
            num(two_digits(rate)),
        ),
        unit: "integrator steps",
    }
}

/// Measured cost of one dynamic-stiffness cycle (64 samples, Rosenbrock 2(3)
/// at rtol 1e-6 on the mount alone): CPU seconds (`dynstiff --amplitude-mm 1`,
/// 715 cycles in 4.2 s).
const DYNSTIFF_CYCLE_COST: f64 = 6e-3;

/// A dynamic-stiffness sweep of `points` frequencies, each at most
/// `max_cycles` cycles.
pub fn dynstiff(points: u64, s: &crate::dynstiff::DynStiffSettings) -> Work {
    let cycles = points as f64 * s.max_cycles as f64;
    Work {
        steps: cycles,
        cpu_seconds: cycles * DYNSTIFF_CYCLE_COST,
        what: format!(
            "{} frequencies of up to {} cycles each; lower --points",
            int(points as f64),
            s.max_cycles
        ),
        unit: "mount cycles",
    }
}

/// Measured cost of one DTS evaluation of a test function in `dim` variables,
/// the search's own work included (CPU seconds; `rosenbrock10`, 20 runs of
/// 50 000 evaluations in 1.2 s).
fn dts_evaluation_cost(dim: usize) -> f64 {
    1.1e-7 * (1.0 + dim as f64)
}

/// Cycles of one point of a fit's evaluation after the first: it starts from
/// the periodic state of nearly the same mount (measured: 4.8 CPU-ms per point
/// and evaluation on average, `docs/fit.md`, less than one cycle of
/// [`DYNSTIFF_CYCLE_COST`]; 8 leaves room).
const FIT_WARM_CYCLES: f64 = 8.0;

/// A fit of `parameters` to `points` measured points from `starts` starts of
/// at most `iterations` Jacobians each: every start's first evaluation from
/// rest (each point up to its cycle limit), then `parameters + 1`
/// evaluations per iteration, each point from the last periodic state.
pub fn fit(
    points: usize,
    parameters: usize,
    starts: usize,
    iterations: usize,
    s: &crate::dynstiff::DynStiffSettings,
) -> Work {
    let (p, n) = (points as f64, parameters as f64);
    let per_start =
        p * s.max_cycles as f64 + (iterations as f64 * (n + 1.0) + n) * p * FIT_WARM_CYCLES;
    let cycles = starts as f64 * per_start;
    Work {
        steps: cycles,
        cpu_seconds: cycles * DYNSTIFF_CYCLE_COST,
        what: format!(
            "{} starts of up to {} iterations over {} points for {} parameters; lower --starts, give fewer points or fewer --params",
            int(starts as f64),
            int(iterations as f64),
            int(p),
            int(n)
        ),
        unit: "mount cycles",
    }
}

/// `runs` DTS runs of at most `budget` evaluations (default: the DTS budget).
pub fn dts_bench(runs: u64, budget: Option<u64>, dim: usize) -> Work {
    let per_run = budget
        .unwrap_or_else(|| hemopt_core::dts::DtsConfig::<f64>::for_dimension(dim).budget)
        as f64;
    let evaluations = runs as f64 * per_run;
    Work {
        steps: evaluations,
        cpu_seconds: evaluations * dts_evaluation_cost(dim),
        what: format!(
            "{} runs of up to {} evaluations; lower --runs or --budget",
            int(runs as f64),
            int(per_run)
        ),
        unit: "evaluations",
    }
}

/// The watchdog's allowance: a run may take this much wall time plus
/// [`WATCHDOG_FACTOR`] times its estimated CPU time before it is stopped.
pub const WATCHDOG_BASE_S: f64 = 120.0;

/// See [`WATCHDOG_BASE_S`].
pub const WATCHDOG_FACTOR: f64 = 20.0;

/// Stop the run (exit status 1, outputs cleaned up) if it takes far longer
/// than estimated: the last guarantee that every accepted input ends, for
/// parameters whose responses outrun the estimate.
pub fn start_watchdog(w: &Work) {
    let allowance = WATCHDOG_BASE_S + WATCHDOG_FACTOR * w.cpu_seconds;
    let Ok(limit) = std::time::Duration::try_from_secs_f64(allowance.min(1e9)) else {
        return;
    };
    let estimate = w.describe();
    // Without the thread the run goes on unwatched; nothing else to do.
    let _ = std::thread::Builder::new()
        .name("hemopt-watchdog".into())
        .spawn(move || {
            std::thread::sleep(limit);
            let mut reg = crate::output::cleanup::hold();
            reg.remove_all();
            crate::output::stdout::note(&format!(
                "stopped after {} s, more than {} times the estimated work ({estimate}): some parameter makes the response far faster than the integrator can follow (e.g. a very small hem.x_0 or single.mass_kg, or a very tight integrator.rtol); check the configuration",
                int(limit.as_secs_f64()),
                int(WATCHDOG_FACTOR)
            ));
            std::process::exit(1);
        });
}
