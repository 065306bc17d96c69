//! The paper's studies: the optimization of each model (Section IV, here), the
//! steady state at constant speed ([`steady`]), the parameter study of Fig. 3
//! (Section III, [`params`]) and the run-up curves of Fig. 4 (Section V,
//! [`runup`]); beyond the paper, every duty of the mount at once ([`duty`]). Table I and the whole reproduction are `reproduce`.

pub mod duty;
pub mod params;
pub mod runup;
pub mod steady;

pub use params::{
    parameter_study, scaled_parameter, study_parameter_key, Infeasible, Influence, StudyCurve,
    StudyOutcome, StudySettings, STUDY_PARAMETERS,
};
pub use runup::{run_up_curve, RunUpCurve};
pub use steady::{steady_peak, SteadyPeak, SteadySettings};

use hemopt_core::objective::improvement_percent;
use serde::Serialize;

use crate::config::design::with_dimension;
use crate::config::{Config, DesignSpace};
use crate::dts_driver::{minimize_fallible_observed, DriverOptions};
use crate::error::HemoptError;
use crate::models::{self, ModelKind};
use crate::progress::Bar;

/// A design with its objective and improvement over the baseline.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DesignResult {
    /// Ratios, in the order of `[design] variables` (default K_r, C_1, I_i, R_i, C_b).
    pub ratios: Vec<f64>,
    /// The objective in the model it was optimized in.
    pub objective: f64,
    /// Improvement over the baseline in that model (%).
    pub improvement_percent: f64,
}

/// The outcome of `hemopt optimize`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    /// Model number.
    pub model: u8,
    /// Objective of the baseline design.
    pub baseline_objective: f64,
    /// The global optimum found.
    pub global: DesignResult,
    /// Distinct local optima, best first, pairwise ≥ `d_min` apart (the first is
    /// the global optimum).
    pub local_optima: Vec<DesignResult>,
    /// Objective evaluations.
    pub evaluations: u64,
    /// Why DTS stopped.
    pub termination: &'static str,
    /// Evaluations that failed (counted as worst).
    pub failed_evaluations: u64,
    /// Seed of the run.
    pub seed: u64,
    /// Minimum distance between reported optima (ratio units, eq. (32)).
    pub d_min: f64,
}

/// Run DTS on model `kind` with `budget` evaluations, telling them to `bar`
/// (made by [`Progress::optimization`](crate::progress::Progress::optimization)).
pub fn optimize(
    cfg: &Config,
    kind: ModelKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
) -> Result<OptimizeReport, HemoptError> {
    let space = cfg.design_space()?;
    space.check_box(&cfg.hem)?;
    with_dimension!(
        space.len(),
        optimize_in(cfg, &space, kind, budget, seed, bar)
    )
}

/// [`optimize`] over the `N` variables of `space`.
fn optimize_in<const N: usize>(
    cfg: &Config,
    space: &DesignSpace,
    kind: ModelKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
) -> Result<OptimizeReport, HemoptError> {
    let base = models::evaluate(cfg, kind, &space.baseline())?.objective;
    bar.baseline(base);
    let mut opts = DriverOptions::for_dimension(N);
    opts.config.budget = budget;
    let d_min = opts.config.d_min;
    let f = |x: &[f64; N]| -> Result<f64, HemoptError> {
        let d = space.point("design", x)?;
        Ok(models::evaluate(cfg, kind, &d)?.objective)
    };
    let (lo, hi) = (space.lower(), space.upper());
    let lower: [f64; N] = std::array::from_fn(|i| lo.get(i).copied().unwrap_or(f64::NAN));
    let upper: [f64; N] = std::array::from_fn(|i| hi.get(i).copied().unwrap_or(f64::NAN));
    let out = minimize_fallible_observed(f, lower, upper, &opts, seed, |done, _, j| {
        bar.evaluated(done, j)
    })?;
    let result = |x: [f64; N], j: f64| DesignResult {
        ratios: x.to_vec(),
        objective: j,
        improvement_percent: improvement_percent(base, j),
    };
    Ok(OptimizeReport {
        model: kind.number(),
        baseline_objective: base,
        global: result(out.best.x, out.best.f),
        local_optima: out.local_optima.iter().map(|p| result(p.x, p.f)).collect(),
        evaluations: out.evaluations,
        termination: out.termination.as_str(),
        failed_evaluations: out.non_finite,
        seed,
        d_min,
    })
}
