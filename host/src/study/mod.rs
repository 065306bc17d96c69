//! The paper's studies: the optimization of each model (Section IV, here), the
//! steady state at constant speed ([`steady`]), the parameter study of Fig. 3
//! (Section III, [`params`]) and the run-up curves of Fig. 4 (Section V,
//! [`runup`]); beyond the paper, one design under every duty in any model
//! ([`duty_measure`]), every duty of the mount at once ([`duty`]) and the
//! paper's question under every duty ([`duty_models`]);
//! what a search minimizes ([`objective`]); the multi-fidelity strategy and its
//! comparison with plain DTS and the transfer ([`fidelity`]); the stages of a
//! reproduction side by side on one pool, metered ([`stages`]). Table I and the
//! whole reproduction are `reproduce`.

pub mod duty;
pub mod duty_measure;
pub mod duty_models;
pub mod fidelity;
pub mod objective;
pub mod params;
pub mod runup;
pub mod stages;
pub mod steady;

pub use objective::ObjectiveKind;
pub use params::{
    parameter_study, parameter_study_through, scaled_parameter, study_parameter_key, Infeasible,
    Influence, StudyCurve, StudyOutcome, StudySettings, STUDY_PARAMETERS,
};
pub use runup::{run_up_curve, RunUpCurve};
pub use steady::{steady_peak, SteadyPeak, SteadySettings};

use serde::Serialize;

use crate::config::design::with_dimension;
use crate::config::{Config, DesignSpace, Method};
use crate::dts_driver::{minimize_fallible_observed, DriverOptions};
use crate::error::{design_context, integrator_hint, HemoptError, SpeedAt};
use crate::models::ModelKind;
use crate::progress::Bar;

/// What to change when an integration fails, in the configuration's words.
pub fn hint(cfg: &Config) -> Option<String> {
    let ic = &cfg.integrator;
    Some(integrator_hint(
        matches!(ic.method, Method::Rk4),
        ic.rtol,
        ic.h_max_s,
        ic.rk4_step_s,
    ))
}

/// The configured run-up, to give the engine speed of a failure.
pub fn run_up_at(cfg: &Config) -> Option<SpeedAt> {
    cfg.run_up.profile().ok().map(SpeedAt)
}

/// The objective in model No. 1 (the reference) of the design `ratios` found
/// in model No. `from`: the paper's transfer (Table I). A failure names the
/// design and where it came from.
pub fn reference_objective(
    cfg: &Config,
    objective: ObjectiveKind,
    space: &DesignSpace,
    from: u8,
    ratios: &[f64],
) -> Result<f64, HemoptError> {
    let d = space.point("design", ratios)?;
    objective.evaluate(cfg, ModelKind::Full, &d).map_err(|e| {
        e.in_run(
            format!(
                "model No. 1 with the design of model No. {from}, {}",
                design_context(space, ratios)
            ),
            run_up_at(cfg),
            hint(cfg),
        )
    })
}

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

/// One evaluation of a study (an objective, a steady-state run), ready to run.
pub type Evaluation<'a, T = f64> = dyn Fn() -> Result<T, HemoptError> + Sync + 'a;

/// How a study runs each of its evaluations (an optimization's, its baseline's
/// too; the parameter study's steady-state runs): [`optimize`] calls them as
/// they are (`&|e| e()`); a caller that meters them or stops them early runs
/// them through its own function.
pub type Through<'a, T = f64> = dyn Fn(&Evaluation<'_, T>) -> Result<T, HemoptError> + Sync + 'a;

/// Run DTS on model `kind` with `budget` evaluations, telling them to `bar`
/// (made by [`Progress::optimization`](crate::progress::Progress::optimization)).
pub fn optimize(
    cfg: &Config,
    kind: ModelKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
) -> Result<OptimizeReport, HemoptError> {
    optimize_through(cfg, kind, budget, seed, bar, &|e| e())
}

/// [`optimize`] with each evaluation run through `through`.
pub fn optimize_through(
    cfg: &Config,
    kind: ModelKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
    through: &Through<'_>,
) -> Result<OptimizeReport, HemoptError> {
    optimize_with_through(cfg, kind, ObjectiveKind::Paper, budget, seed, bar, through)
}

/// [`optimize`] for the objective `objective`.
pub fn optimize_with(
    cfg: &Config,
    kind: ModelKind,
    objective: ObjectiveKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
) -> Result<OptimizeReport, HemoptError> {
    optimize_with_through(cfg, kind, objective, budget, seed, bar, &|e| e())
}

/// [`optimize_with`], each evaluation run through `through`.
fn optimize_with_through(
    cfg: &Config,
    kind: ModelKind,
    objective: ObjectiveKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
    through: &Through<'_>,
) -> Result<OptimizeReport, HemoptError> {
    let space = cfg.design_space()?;
    space.check_box(&cfg.hem)?;
    with_dimension!(
        space.len(),
        optimize_in(cfg, &space, kind, objective, budget, seed, bar, through)
    )
}

/// [`optimize`] over the `N` variables of `space`, each evaluation run through
/// `through`.
#[allow(clippy::too_many_arguments)]
fn optimize_in<const N: usize>(
    cfg: &Config,
    space: &DesignSpace,
    kind: ModelKind,
    objective: ObjectiveKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
    through: &Through<'_>,
) -> Result<OptimizeReport, HemoptError> {
    let base = through(&|| objective.evaluate(cfg, kind, &space.baseline()))?;
    bar.baseline(base);
    let mut opts = DriverOptions::for_dimension(N);
    opts.config.budget = budget;
    let d_min = opts.config.d_min;
    let f = |x: &[f64; N]| -> Result<f64, HemoptError> {
        let d = space.point("design", x)?;
        through(&|| objective.evaluate(cfg, kind, &d))
    };
    let (lower, upper) = space.box_arrays::<N>();
    let out = minimize_fallible_observed(f, lower, upper, &opts, seed, |done, _, j| {
        bar.evaluated(done, j)
    })?;
    let result = |x: [f64; N], j: f64| DesignResult {
        ratios: x.to_vec(),
        objective: j,
        improvement_percent: objective.improvement_percent(base, j),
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
