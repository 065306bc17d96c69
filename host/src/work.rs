//! The work of a run, estimated before it starts from what it will run: each
//! plan's scenarios (`crate::plan`), the number of its evaluations, the
//! dynamic-stiffness points of a sweep or a fit. The command line refuses a run
//! beyond its ceiling (`cli::limit`).
//!
//! Work is counted in integrator steps and converted to CPU time with the cost
//! of one step of each model, measured on the reference machine (the 2-core CI
//! machine, release build). The steps of one run are integrated over its
//! scenario: at each time the larger of
//!
//! - `1 / h_max` (the adaptive methods step past the samples, with dense
//!   output) or, for RK4, `1 / rk4_step_s` and the sample rate (each sample
//!   ends a step),
//! - the rate the tolerance asks for: a rate measured at the default tolerances
//!   (`rtol = 1e-4`, `atol_frac = 2e-5`) at the engine speed driving the model (a
//!   table over speed) or, when larger, the road's under it, scaled by
//!   `((1e-4 + 25·2e-5) / (rtol + 25·atol_frac))^(1/3)` (the error estimate of
//!   the Rosenbrock methods is of order 3; the weight 25 of `atol_frac` fitted
//!   to the step counts of the error scan); for the explicit Dormand–Prince, the
//!   stability limit of the stiff fluid states.
//!
//! The runs of the studies and searches (`studies.rs`) are the plans' own
//! scenarios counted as the studies run them. Each command records the estimate
//! beside the CPU time it took (`"work": {"estimated_cpu_s", "cpu_s"}`);
//! `docs/performance.md` tabulates the two.

use crate::config::{Config, Method};
use crate::error::num;
use crate::models::ModelKind;
use crate::scenario::Scenario;

mod studies;

pub use studies::*;

pub use crate::cpu_time::WorkFigures;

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
    /// No work.
    pub fn none() -> Work {
        Work {
            steps: 0.0,
            cpu_seconds: 0.0,
            what: String::new(),
            unit: "integrator steps",
        }
    }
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
pub(crate) fn two_digits(x: f64) -> f64 {
    format!("{x:.1e}").parse().unwrap_or(x)
}

/// `x` rounded up to two significant digits.
pub(crate) fn round_up(x: f64) -> f64 {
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

pub(crate) fn cpu_time(s: f64) -> String {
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

/// The engine speeds of the measured step-rate table (rpm).
pub const RATE_RPM: [f64; 6] = [500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0];

/// Integrator steps per simulated second of each model, Rosenbrock 2(3) at
/// [`RATE_RTOL`] and [`RATE_ATOL_FRAC`], with eq. (11) driving the engine at each speed of
/// [`RATE_RPM`]: the mean over the baseline and four corners of the design box.
/// Measured on the reference machine
/// (`cargo run --release -p hemopt --example work_calibration`,
/// `docs/performance.md`), models No. 1, 2, 3.
const ROSENBROCK_RATE: [[f64; 6]; 3] = [
    [1_520.0, 7_090.0, 15_180.0, 14_110.0, 15_060.0, 18_790.0],
    [2_190.0, 8_130.0, 15_610.0, 14_690.0, 15_950.0, 19_720.0],
    [800.0, 4_470.0, 11_520.0, 11_180.0, 15_090.0, 20_020.0],
];

/// Steps per simulated second with the road under model No. 1 (models No. 2
/// and No. 3 on its body) and the engine off, measured as [`ROSENBROCK_RATE`].
const ROAD_RATE: [f64; 3] = [1_650.0, 2_070.0, 1_240.0];

/// The tolerances at which [`ROSENBROCK_RATE`] and [`ROAD_RATE`] were measured:
/// the defaults of `[integrator]`.
const RATE_RTOL: f64 = 1e-4;
const RATE_ATOL_FRAC: f64 = 2e-5;

/// The weight of `atol_frac` against `rtol` in the step rate: the steps of
/// Rosenbrock 2(3) over the run-up go as `(rtol + 25·atol_frac)^(−1/3)` within
/// 6 % for every setting of the error scan (`examples/error_scan.rs`: rtol 1e-4
/// and 3e-4, atol_frac 1e-4 to 2e-5, 100 designs per model; docs/performance.md).
const ATOL_WEIGHT: f64 = 25.0;

/// The rate of the table at `rpm`: linear between its speeds, the first below
/// them, proportional to the speed above them.
fn table_rate(row: &[f64; 6], rpm: f64) -> f64 {
    let last = RATE_RPM.len() - 1;
    if rpm <= RATE_RPM[0] {
        return row[0];
    }
    if rpm >= RATE_RPM[last] {
        return row[last] * rpm / RATE_RPM[last];
    }
    let k = RATE_RPM
        .iter()
        .position(|&r| r >= rpm)
        .unwrap_or(last)
        .max(1);
    let (r0, r1) = (RATE_RPM[k - 1], RATE_RPM[k]);
    row[k - 1] + (row[k] - row[k - 1]) * (rpm - r0) / (r1 - r0)
}

/// Rodas4 against Rosenbrock 2(3) at the same tolerance: its steps (a
/// fourth-order method takes longer steps) and its cost per step (six stages
/// against three), from `docs/performance.md`'s work-precision tables of model
/// No. 3 at 1e-4 (22 149 against 36 577 steps, 0.98 against 0.55 µs).
const RODAS4_STEPS: f64 = 0.61;
const RODAS4_COST: f64 = 1.8;

/// Steps per simulated second of Dormand–Prince 5(4), limited by the
/// stability of the stiff fluid states rather than by the tolerance (the
/// work-precision tables at 1e-4: 725 810, 839 582 and 342 691 steps over the
/// 5.46 s run-up), models No. 1, 2, 3.
const DOPRI_RATE: [f64; 3] = [133_000.0, 154_000.0, 63_000.0];

/// CPU seconds per integrator step, models No. 1, 2, 3: Rosenbrock 2(3) as
/// [`ROSENBROCK_RATE`] measured it (Rodas4 [`RODAS4_COST`] times that),
/// Dormand–Prince 5(4) from the work-precision tables (2.35 s over 725 810
/// steps, …) and RK4 at 0.6 of it (four stages against six).
const STEP_COST: [[f64; 3]; 3] = [
    [5.7e-6, 4.0e-6, 1.16e-6],
    [3.2e-6, 2.1e-6, 0.78e-6],
    [1.9e-6, 1.3e-6, 0.47e-6],
];

/// Pieces of a run over which its step rate is taken as constant.
const PIECES: usize = 64;

/// Integrator steps of one run of model `kind` under `scenario`, and what sets
/// their number, in the configuration's words.
pub fn run_steps(cfg: &Config, kind: ModelKind, scenario: &Scenario) -> (f64, String) {
    let ic = &cfg.integrator;
    let fs = scenario.window().sample_rate_hz();
    let t_end = scenario.seconds();
    let k = kind.index();
    match ic.method {
        Method::Rk4 => {
            // Each sample interval is cut into whole steps of at most rk4_step_s.
            let per_sample = (1.0 / (fs * ic.rk4_step_s)).ceil().max(1.0);
            let why = if per_sample > 1.0 {
                format!("integrator.rk4_step_s = {} s", num(ic.rk4_step_s))
            } else {
                format!(
                    "a step per sample at objective.sample_rate_hz = {}",
                    num(fs)
                )
            };
            return (fs * per_sample * t_end, why);
        }
        Method::Dopri5 => {
            let rate = DOPRI_RATE.get(k).copied().unwrap_or(f64::INFINITY);
            return (
                rate.max(fs) * t_end,
                "the stability limit of the explicit integrator.method = \"dopri5\" on the stiff fluid states".into(),
            );
        }
        Method::Rosenbrock23 | Method::Rodas4 => {}
    }
    let row = ROSENBROCK_RATE
        .get(k)
        .copied()
        .unwrap_or([f64::INFINITY; 6]);
    let road = ROAD_RATE.get(k).copied().unwrap_or(f64::INFINITY);
    // The error is weighed against atol + rtol·|y|, the error estimate of both
    // Rosenbrock methods is of order 3: the rate scales with the cube root of
    // the combined tolerance (ATOL_WEIGHT).
    let tol_scale = ((RATE_RTOL + ATOL_WEIGHT * RATE_ATOL_FRAC)
        / (ic.rtol + ATOL_WEIGHT * ic.atol_frac))
        .powf(1.0 / 3.0);
    let on_road = scenario.road().is_some();
    let h_rate = 1.0 / ic.h_max_s;
    let dt = t_end / PIECES as f64;
    let method_steps = if ic.method == Method::Rodas4 {
        RODAS4_STEPS
    } else {
        1.0
    };
    let (mut steps, mut by_h) = (0.0, 0.0);
    for i in 0..PIECES {
        let t = (i as f64 + 0.5) * dt;
        let rpm = if scenario.engine_on() {
            scenario.profile().rpm(t)
        } else {
            0.0
        };
        // The engine's forcing sets the rate; on the road, the road does too.
        let engine = if rpm > 0.0 {
            table_rate(&row, rpm)
        } else {
            0.0
        };
        // Dense output: the steps need not end at the samples.
        let tol_rate = engine.max(if on_road { road } else { 0.0 }) * tol_scale * method_steps;
        let rate = tol_rate.max(h_rate);
        if rate > tol_rate {
            by_h += dt;
        }
        steps += rate * dt;
    }
    let why = if by_h >= 0.5 * t_end {
        format!("integrator.h_max_s = {} s", num(ic.h_max_s))
    } else {
        format!(
            "the accuracy asked by integrator.rtol = {} and integrator.atol_frac = {}",
            num(ic.rtol),
            num(ic.atol_frac)
        )
    };
    (steps, why)
}

/// `n` things, with the plural when `n` is not one.
fn plural(n: f64, one: &str, many: &str) -> String {
    format!("{} {}", int(n), if n == 1.0 { one } else { many })
}

/// CPU seconds of one step of model `kind` under `cfg`'s method.
pub fn step_cost(cfg: &Config, kind: ModelKind) -> f64 {
    let (row, factor) = match cfg.integrator.method {
        Method::Rosenbrock23 => (0, 1.0),
        Method::Rodas4 => (0, RODAS4_COST),
        Method::Dopri5 => (1, 1.0),
        Method::Rk4 => (2, 1.0),
    };
    factor
        * STEP_COST
            .get(row)
            .and_then(|r| r.get(kind.index()))
            .copied()
            .unwrap_or(f64::INFINITY)
}

/// `n` runs of model `kind` under `scenario`.
pub fn scenario_runs(cfg: &Config, kind: ModelKind, scenario: &Scenario, n: f64) -> Work {
    let (steps, why) = run_steps(cfg, kind, scenario);
    let seconds = scenario.seconds();
    Work {
        steps: steps * n,
        cpu_seconds: steps * n * step_cost(cfg, kind),
        what: format!(
            "{} of {} s of model No. {} ({}) at about {} steps per simulated second ({why}); shorten the runs (run_up.t_ramp_s, [idle], [road]), lower the budget, or loosen that setting",
            plural(n, "run", "runs"),
            num(two_digits(seconds)),
            kind.number(),
            scenario.name(),
            num(two_digits(steps / seconds.max(f64::MIN_POSITIVE))),
        ),
        unit: "integrator steps",
    }
}

/// The runs of model `kind`, each a scenario with how many times it is run.
pub fn runs(cfg: &Config, kind: ModelKind, runs: &[(&Scenario, f64)]) -> Work {
    runs.iter()
        .map(|(s, n)| scenario_runs(cfg, kind, s, *n))
        .reduce(Work::plus)
        .unwrap_or_else(Work::none)
}

/// Measured cost of one period of the mount on the shaker (CPU seconds): a
/// period with the monodromy matrix included, the dearest kind (Rodas4 at
/// rtol 1e-5; `dynstiff --amplitude-mm 1 --points 60`, docs/performance.md).
const DYNSTIFF_PERIOD_COST: f64 = 4e-3;

/// The most periods one point's search integrates: two Newton searches and
/// the evidence between them (`hemopt_core::periodic::Shooting`).
fn dynstiff_periods(s: &crate::dynstiff::DynStiffSettings) -> f64 {
    2.0 * f64::from(s.max_periods) + 24.0
}

/// A dynamic-stiffness sweep of `points` frequencies, each at most
/// `dynstiff_periods` periods.
pub fn dynstiff(points: u64, s: &crate::dynstiff::DynStiffSettings) -> Work {
    let cycles = points as f64 * dynstiff_periods(s);
    Work {
        steps: cycles,
        cpu_seconds: cycles * DYNSTIFF_PERIOD_COST,
        what: format!(
            "{} frequencies of up to {} periods each; lower --points",
            int(points as f64),
            int(dynstiff_periods(s))
        ),
        unit: "mount periods",
    }
}

/// Measured cost of one DTS evaluation of a test function in `dim` variables,
/// the search's own work included (CPU seconds; `rosenbrock10`, 20 runs of
/// 50 000 evaluations in 1.2 s).
fn dts_evaluation_cost(dim: usize) -> f64 {
    1.1e-7 * (1.0 + dim as f64)
}

/// Periods of one point of a fit's evaluation after the first: it starts
/// from the orbit of nearly the same mount (measured: 2 to 3 periods).
const FIT_WARM_PERIODS: f64 = 6.0;

/// Periods' worth of work of one point's sensitivities to `n` parameters: one
/// period with `7 + n` variational columns (measured: TODO).
fn fit_sensitivity_periods(n: f64) -> f64 {
    4.0 + 2.0 * n
}

/// A fit of `parameters` to `points` measured points from `starts` starts of
/// at most `iterations` Jacobians each: every start's first evaluation from
/// the linear response (each point up to its period limit), then per
/// iteration one Jacobian from the orbits' sensitivities and a few
/// evaluations from the last orbits.
pub fn fit(
    points: usize,
    parameters: usize,
    starts: usize,
    iterations: usize,
    s: &crate::dynstiff::DynStiffSettings,
) -> Work {
    let (p, n) = (points as f64, parameters as f64);
    let per_start = p * dynstiff_periods(s)
        + iterations as f64 * p * (fit_sensitivity_periods(n) + 2.0 * FIT_WARM_PERIODS);
    let cycles = starts as f64 * per_start;
    Work {
        steps: cycles,
        cpu_seconds: cycles * DYNSTIFF_PERIOD_COST,
        what: format!(
            "{} starts of up to {} iterations over {} points for {} parameters; lower --starts, give fewer points or fewer --params",
            int(starts as f64),
            int(iterations as f64),
            int(p),
            int(n)
        ),
        unit: "mount periods",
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
