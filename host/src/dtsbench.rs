//! Benchmark harness: DTS (and two baselines) on the classical test functions.
//!
//! Entry point for `hemopt dts-bench`:
//!
//! ```text
//! pub fn run(function: &str, runs: usize, seed: u64, budget: Option<u64>)
//!     -> Result<BenchReport, BenchError>
//! ```
//!
//! - `function`: one of [`hemopt_core::testfns::NAMES`] (`branin`, `goldstein-price`, …);
//!   an unknown name gives [`BenchError::UnknownFunction`], whose message lists
//!   the allowed names;
//! - `runs`: independent runs (≥ 1); run `i` (from 0) is seeded with `seed + i`;
//! - `budget`: evaluation cap per run (`None`: the DTS default,
//!   [`hemopt_core::dts::DtsConfig::budget`]).
//!
//! A run succeeds when its best value meets `|f − f*| < 1e-4·|f*| + 1e-6`.
//! `mean_evaluations` / `median_evaluations` are over the successful runs, each
//! counting the evaluations up to the first one that met the criterion (`null`
//! in JSON when no run succeeded); `mean_total_evaluations` counts every
//! evaluation a run made before it stopped on its own rules; `mean_error` is the
//! mean of `|f_best − f*|` over all runs. Runs execute in parallel (rayon) and
//! each run is deterministic, so the report does not depend on the thread count.
//!
//! [`run_method`] runs the same protocol with a multistart Nelder–Mead or pure
//! random search, for the comparison table in `docs/dts.md`
//! ([`comparison_table`] prints it).

use hemopt_core::dts::DtsConfig;
use hemopt_core::testfns::{self, TestFunction};
use hemopt_core::ParamError;
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use serde::Serialize;

use crate::dts_driver::{minimize_observed, DriverOptions};
use crate::progress::Bar;

/// What went wrong in a benchmark request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BenchError {
    /// The function name is not one of the sixteen.
    #[error("unknown function '{name}'; allowed: {allowed}")]
    UnknownFunction {
        /// The name given.
        name: String,
        /// The allowed names, comma-separated.
        allowed: String,
    },
    /// `runs` was zero.
    #[error("runs = 0 is out of range: allowed [1, ∞)")]
    NoRuns,
    /// `budget` was zero.
    #[error("budget = 0 is out of range: allowed [1, ∞)")]
    ZeroBudget,
    /// A parameter was rejected by the optimizer.
    #[error("{0}")]
    Param(ParamError),
}

/// The search method of a benchmark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Directed Tabu Search (the core's).
    Dts,
    /// Nelder–Mead from uniform random starts until the budget is spent.
    MultistartNelderMead,
    /// Uniform random sampling until the budget is spent.
    RandomSearch,
}

/// The `dts-bench` JSON document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    /// The function's name.
    pub function: String,
    /// Number of variables.
    pub dimension: usize,
    /// Runs made.
    pub runs: usize,
    /// Share of successful runs (0…1).
    pub success_rate: f64,
    /// Mean evaluations to first success over the successful runs.
    pub mean_evaluations: Option<f64>,
    /// Median evaluations to first success over the successful runs.
    pub median_evaluations: Option<f64>,
    /// Mean `|f_best − f*|` over all runs.
    pub mean_error: f64,
    /// Mean evaluations per run until the run stopped on its own rules.
    pub mean_total_evaluations: f64,
    /// The method.
    pub method: Method,
    /// The paper's label of the function.
    pub label: String,
    /// Successful runs.
    pub successes: usize,
    /// Evaluation cap per run (`null`: DTS defaults).
    pub budget: Option<u64>,
    /// First seed (run `i` uses `seed + i`).
    pub seed: u64,
}

/// One run's outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RunResult {
    best: f64,
    first_success: Option<u64>,
    total: u64,
}

/// DTS on `function`: the `dts-bench` command.
pub fn run(
    function: &str,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
) -> Result<BenchReport, BenchError> {
    run_with_progress(function, runs, seed, budget, &Bar::hidden())
}

/// [`run`], ticking `bar` once per run done.
pub fn run_with_progress(
    function: &str,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
    bar: &Bar,
) -> Result<BenchReport, BenchError> {
    let tf = lookup(function)?;
    check_args(runs, budget)?;
    let results = dts_runs(tf, runs, seed, budget, &|_| {}, bar)?;
    Ok(report(Method::Dts, tf, runs, seed, budget, &results))
}

/// `method` on `function` under the `dts-bench` protocol. For the baselines,
/// `budget = None` means the mean total evaluations of DTS on the same function
/// and seeds (rounded up), so that every method spends the same.
pub fn run_method(
    method: Method,
    function: &str,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
) -> Result<BenchReport, BenchError> {
    let tf = lookup(function)?;
    check_args(runs, budget)?;
    let results = match method {
        Method::Dts => dts_runs(tf, runs, seed, budget, &|_| {}, &Bar::hidden())?,
        Method::MultistartNelderMead | Method::RandomSearch => {
            let b = match budget {
                Some(b) => b,
                None => {
                    let d = dts_runs(tf, runs, seed, None, &|_| {}, &Bar::hidden())?;
                    let total: u64 = d.iter().map(|r| r.total).sum();
                    total.div_ceil(runs as u64).max(1)
                }
            };
            baseline_runs(method, tf, runs, seed, b)
        }
    };
    Ok(report(method, tf, runs, seed, budget, &results))
}

/// DTS with the configuration changed by `tweak` (for measuring alternatives).
pub fn run_dts_with(
    function: &str,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
    tweak: &(dyn Fn(&mut DtsConfig<f64>) + Sync),
) -> Result<BenchReport, BenchError> {
    let tf = lookup(function)?;
    check_args(runs, budget)?;
    let results = dts_runs(tf, runs, seed, budget, tweak, &Bar::hidden())?;
    Ok(report(Method::Dts, tf, runs, seed, budget, &results))
}

fn lookup(function: &str) -> Result<&'static TestFunction, BenchError> {
    testfns::by_name(function).ok_or_else(|| BenchError::UnknownFunction {
        name: function.to_string(),
        allowed: testfns::NAMES.join(", "),
    })
}

fn check_args(runs: usize, budget: Option<u64>) -> Result<(), BenchError> {
    if runs == 0 {
        return Err(BenchError::NoRuns);
    }
    if budget == Some(0) {
        return Err(BenchError::ZeroBudget);
    }
    Ok(())
}

fn report(
    method: Method,
    tf: &TestFunction,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
    results: &[RunResult],
) -> BenchReport {
    let mut hits: Vec<u64> = results.iter().filter_map(|r| r.first_success).collect();
    hits.sort_unstable();
    let n = results.len().max(1) as f64;
    let mean_hits = if hits.is_empty() {
        None
    } else {
        Some(hits.iter().sum::<u64>() as f64 / hits.len() as f64)
    };
    let median = if hits.is_empty() {
        None
    } else {
        let m = hits.len() / 2;
        let hi = hits.get(m).copied().unwrap_or(0) as f64;
        if hits.len() & 1 == 0 {
            let lo = hits.get(m.wrapping_sub(1)).copied().unwrap_or(0) as f64;
            Some(0.5 * (lo + hi))
        } else {
            Some(hi)
        }
    };
    BenchReport {
        function: tf.name.to_string(),
        dimension: tf.dimension,
        runs,
        success_rate: hits.len() as f64 / n,
        mean_evaluations: mean_hits,
        median_evaluations: median,
        mean_error: results
            .iter()
            .map(|r| (r.best - tf.f_star).abs())
            .sum::<f64>()
            / n,
        mean_total_evaluations: results.iter().map(|r| r.total as f64).sum::<f64>() / n,
        method,
        label: tf.label.to_string(),
        successes: hits.len(),
        budget,
        seed,
    }
}

type Tweak<'a> = &'a (dyn Fn(&mut DtsConfig<f64>) + Sync);

fn dts_runs(
    tf: &TestFunction,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
    tweak: Tweak<'_>,
    bar: &Bar,
) -> Result<Vec<RunResult>, BenchError> {
    match tf.dimension {
        2 => dts_runs_n::<2>(tf, runs, seed, budget, tweak, bar),
        3 => dts_runs_n::<3>(tf, runs, seed, budget, tweak, bar),
        4 => dts_runs_n::<4>(tf, runs, seed, budget, tweak, bar),
        5 => dts_runs_n::<5>(tf, runs, seed, budget, tweak, bar),
        6 => dts_runs_n::<6>(tf, runs, seed, budget, tweak, bar),
        10 => dts_runs_n::<10>(tf, runs, seed, budget, tweak, bar),
        n => Err(BenchError::Param(ParamError {
            field: "dts.dimension",
            value: n as f64,
            min: 2.0,
            max: 10.0,
            min_exclusive: false,
        })),
    }
}

fn dts_runs_n<const N: usize>(
    tf: &TestFunction,
    runs: usize,
    seed: u64,
    budget: Option<u64>,
    tweak: Tweak<'_>,
    bar: &Bar,
) -> Result<Vec<RunResult>, BenchError> {
    let mut lower = [0.0; N];
    let mut upper = [0.0; N];
    for ((l, u), (&tl, &tu)) in lower
        .iter_mut()
        .zip(upper.iter_mut())
        .zip(tf.lower.iter().zip(tf.upper.iter()))
    {
        *l = tl;
        *u = tu;
    }
    let mut options = DriverOptions::for_dimension(N);
    options.parallel = false;
    if let Some(b) = budget {
        options.config.budget = b;
    }
    tweak(&mut options.config);
    (0..runs)
        .into_par_iter()
        .map(|i| {
            let mut first = None;
            let out = minimize_observed(
                |x: &[f64; N]| tf.value(x),
                lower,
                upper,
                &options,
                seed.wrapping_add(i as u64),
                |k, _, v| {
                    if first.is_none() && tf.is_success(v) {
                        first = Some(k);
                    }
                },
            )
            .map_err(BenchError::Param)?;
            bar.inc();
            Ok(RunResult {
                best: out.best.f,
                first_success: first,
                total: out.evaluations,
            })
        })
        .collect()
}

// ----- baselines ---------------------------------------------------------------

/// Counts evaluations against a budget and remembers the first success.
struct Evaluator<'a> {
    tf: &'a TestFunction,
    budget: u64,
    evals: u64,
    best: f64,
    first_success: Option<u64>,
    design: Vec<f64>,
}

impl Evaluator<'_> {
    /// `f` at the normalised point `z`, or `None` when the budget is spent.
    fn eval(&mut self, z: &[f64]) -> Option<f64> {
        if self.evals >= self.budget {
            return None;
        }
        self.evals += 1;
        for ((d, &zi), (&l, &u)) in self
            .design
            .iter_mut()
            .zip(z.iter())
            .zip(self.tf.lower.iter().zip(self.tf.upper.iter()))
        {
            *d = (l + zi.clamp(0.0, 1.0) * (u - l)).clamp(l, u);
        }
        let v = self.tf.value(&self.design);
        let v = if v.is_finite() { v } else { f64::MAX };
        if v < self.best {
            self.best = v;
        }
        if self.first_success.is_none() && self.tf.is_success(v) {
            self.first_success = Some(self.evals);
        }
        Some(v)
    }
}

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

fn baseline_runs(
    method: Method,
    tf: &TestFunction,
    runs: usize,
    seed: u64,
    budget: u64,
) -> Vec<RunResult> {
    (0..runs)
        .into_par_iter()
        .map(|i| {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed.wrapping_add(i as u64));
            let mut ev = Evaluator {
                tf,
                budget,
                evals: 0,
                best: f64::MAX,
                first_success: None,
                design: vec![0.0; tf.dimension],
            };
            match method {
                Method::RandomSearch | Method::Dts => random_search(&mut ev, &mut rng),
                Method::MultistartNelderMead => multistart_nm(&mut ev, &mut rng),
            }
            RunResult {
                best: ev.best,
                first_success: ev.first_success,
                total: ev.evals,
            }
        })
        .collect()
}

fn random_search(ev: &mut Evaluator<'_>, rng: &mut Xoshiro256PlusPlus) {
    let mut z = vec![0.0; ev.tf.dimension];
    loop {
        z.iter_mut().for_each(|v| *v = uniform(rng));
        if ev.eval(&z).is_none() {
            return;
        }
    }
}

/// Textbook Nelder–Mead (coefficients 1, 2, ½, ½) in normalised coordinates,
/// restarted from a uniform random point whenever it converges, until the
/// budget is spent. Points are clamped to the box.
fn multistart_nm(ev: &mut Evaluator<'_>, rng: &mut Xoshiro256PlusPlus) {
    let n = ev.tf.dimension;
    loop {
        let x0: Vec<f64> = (0..n).map(|_| uniform(rng)).collect();
        let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
        for j in 0..=n {
            let mut x = x0.clone();
            if j > 0 {
                if let Some(c) = x.get_mut(j - 1) {
                    *c = if *c + 0.05 <= 1.0 {
                        *c + 0.05
                    } else {
                        *c - 0.05
                    };
                }
            }
            let Some(f) = ev.eval(&x) else { return };
            simplex.push((x, f));
        }
        loop {
            simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
            let (fb, fw) = match (simplex.first(), simplex.last()) {
                (Some(b), Some(w)) => (b.1, w.1),
                _ => return,
            };
            let size = simplex
                .iter()
                .skip(1)
                .map(|(x, _)| dist(x, &simplex[0].0))
                .fold(0.0, f64::max);
            if fw - fb <= 1e-8 * fb.abs() + 1e-10 || size <= 1e-7 {
                break;
            }
            let mut c = vec![0.0; n];
            for (x, _) in simplex.iter().take(n) {
                c.iter_mut()
                    .zip(x.iter())
                    .for_each(|(ci, xi)| *ci += xi / n as f64);
            }
            let w = simplex[n].0.clone();
            let along = |t: f64| -> Vec<f64> {
                c.iter()
                    .zip(w.iter())
                    .map(|(ci, wi)| (ci + t * (ci - wi)).clamp(0.0, 1.0))
                    .collect()
            };
            let xr = along(1.0);
            let Some(fr) = ev.eval(&xr) else { return };
            let f_second = simplex[n - 1].1;
            if fr < fb {
                let xe = along(2.0);
                let Some(fe) = ev.eval(&xe) else { return };
                simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
            } else if fr < f_second {
                simplex[n] = (xr, fr);
            } else {
                let (xc, inside) = if fr < fw {
                    (along(0.5), false)
                } else {
                    (along(-0.5), true)
                };
                let Some(fc) = ev.eval(&xc) else { return };
                if (!inside && fc <= fr) || (inside && fc < fw) {
                    simplex[n] = (xc, fc);
                } else {
                    let b = simplex[0].0.clone();
                    for v in simplex.iter_mut().skip(1) {
                        v.0.iter_mut()
                            .zip(b.iter())
                            .for_each(|(xi, bi)| *xi = bi + 0.5 * (*xi - bi));
                        let Some(f) = ev.eval(&v.0) else { return };
                        v.1 = f;
                    }
                }
            }
        }
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt()
}

// ----- the comparison table ------------------------------------------------------

/// Published DTS ballparks (evaluations, success %) from the reference notes
/// (recalled, unverified), in [`testfns::NAMES`] order.
pub const PUBLISHED_DTS: [(&str, u32, Option<u32>); 16] = [
    ("branin", 212, Some(100)),
    ("easom", 223, Some(82)),
    ("goldstein-price", 230, Some(100)),
    ("shubert", 274, Some(92)),
    ("de-joung", 446, None),
    ("hartmann3", 438, Some(100)),
    ("shekel5", 819, Some(75)),
    ("shekel7", 812, Some(65)),
    ("shekel10", 828, Some(52)),
    ("hartmann6", 1787, Some(83)),
    ("rosenbrock2", 254, Some(100)),
    ("zakharov2", 201, Some(100)),
    ("rosenbrock5", 1684, Some(85)),
    ("zakharov5", 1003, Some(100)),
    ("rosenbrock10", 9037, Some(85)),
    ("zakharov10", 4032, Some(100)),
];

fn cell(r: &BenchReport) -> String {
    let ev = r
        .mean_evaluations
        .map_or("—".to_string(), |m| format!("{m:.0}"));
    format!("{:.0} % / {ev}", 100.0 * r.success_rate)
}

/// The Markdown results table of `docs/dts.md`: for every function, DTS
/// (success, mean and median evaluations to success, mean total evaluations),
/// the published DTS ballpark, multistart Nelder–Mead and random search with
/// DTS's mean total evaluations as their budget.
pub fn comparison_table(runs: usize, seed: u64) -> Result<String, BenchError> {
    let mut out = String::new();
    out.push_str(
        "| function | n | hemopt DTS succ. / mean evals | median | mean total | mean error | \
         published DTS succ. / evals | multistart NM succ. / mean evals | random search succ. / mean evals |\n",
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|\n");
    for (name, pub_evals, pub_succ) in PUBLISHED_DTS {
        let d = run(name, runs, seed, None)?;
        let budget = (d.mean_total_evaluations.ceil() as u64).max(1);
        let nm = run_method(Method::MultistartNelderMead, name, runs, seed, Some(budget))?;
        let rs = run_method(Method::RandomSearch, name, runs, seed, Some(budget))?;
        let ps = pub_succ.map_or("—".to_string(), |s| format!("{s} %"));
        out.push_str(&format!(
            "| {name} | {} | {} | {} | {:.0} | {:.2e} | {ps} / {pub_evals} | {} | {} |\n",
            d.dimension,
            cell(&d),
            d.median_evaluations
                .map_or("—".to_string(), |m| format!("{m:.0}")),
            d.mean_total_evaluations,
            d.mean_error,
            cell(&nm),
            cell(&rs),
        ));
    }
    Ok(out)
}
