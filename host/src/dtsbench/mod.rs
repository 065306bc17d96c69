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
//! random search (`baselines`), for the comparison table in `docs/dts.md`
//! ([`comparison_table`] prints it).

use hemopt_core::dts::DtsConfig;
use hemopt_core::testfns::{self, TestFunction};
use hemopt_core::ParamError;
use rayon::prelude::*;
use serde::Serialize;

use crate::search::{search, Problem, SearchOptions, Strategy};

mod baselines;
use crate::progress::Bar;
use baselines::baseline_runs;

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
    /// The search refused its problem (the message says why).
    #[error("{0}")]
    Search(String),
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
    let mut config = DtsConfig::for_dimension(tf.dimension);
    tweak(&mut config);
    let mut options = SearchOptions::new(budget.unwrap_or(config.budget), seed);
    options.strategy = Strategy::Configured(Box::new(config));
    options.parallel = false;
    let f = |x: &[f64]| Ok(tf.value(x));
    let problem = Problem {
        lower: tf.lower.to_vec(),
        upper: tf.upper.to_vec(),
        objective: &f,
    };
    (0..runs)
        .into_par_iter()
        .map(|i| {
            let mut first = None;
            let mut o = options.clone();
            o.seed = seed.wrapping_add(i as u64);
            let out = search(&problem, &o, &mut |k, _, v| {
                if first.is_none() && tf.is_success(v) {
                    first = Some(k);
                }
            })
            .map_err(|e| match e {
                crate::error::HemoptError::Param(p) => BenchError::Param(p),
                e => BenchError::Search(e.to_string()),
            })?;
            bar.inc();
            Ok(RunResult {
                best: out.best.f,
                first_success: first,
                total: out.evaluations,
            })
        })
        .collect()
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
