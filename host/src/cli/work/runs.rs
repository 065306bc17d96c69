//! The work of the runs made of objective evaluations: the run-up objective and
//! the two-duty one, the parameter study, `reproduce`, the multi-fidelity
//! strategy and its study, each as `simulations` of the models.

use super::{simulations, Work};
use crate::config::Config;
use crate::models::ModelKind;
use crate::study::ObjectiveKind;

/// The length of the configured run-up (s).
pub fn run_up_seconds(cfg: &Config) -> f64 {
    cfg.run_up.t_settle_s + cfg.run_up.t_ramp_s
}

/// The low-speed runs' step rate as a share of the run-up's, an upper bound
/// (measured on model No. 1 at the defaults, `docs/performance.md`: idle 2.1 k
/// steps per simulated second, road 1.0 k, the run-up 7.7 k: 0.27 and 0.13).
const LOW_SPEED_RATE_SHARE: f64 = 0.35;

/// Run-up-equivalent simulated time of one two-duty evaluation (s): the run-up,
/// then the idle and road runs at their lower step rate.
pub fn two_duty_seconds(cfg: &Config) -> f64 {
    let low = cfg.idle.settle_s + cfg.idle.duration_s + cfg.road.settle_s + cfg.road.duration_s;
    run_up_seconds(cfg) + LOW_SPEED_RATE_SHARE * low
}

/// `n` objective evaluations of `kind` on the run-up.
pub fn evaluations(cfg: &Config, kind: ModelKind, n: f64) -> Work {
    evaluations_of(cfg, kind, ObjectiveKind::Paper, n)
}

/// `n` evaluations of `objective` in `kind`: the run-up, and for the two-duty
/// objective the idle and road runs as well.
pub fn evaluations_of(cfg: &Config, kind: ModelKind, objective: ObjectiveKind, n: f64) -> Work {
    let (seconds, advice) = match objective {
        ObjectiveKind::Paper => (
            run_up_seconds(cfg),
            "shorten the run-up (run_up.t_ramp_s), lower the budget, or loosen that setting",
        ),
        ObjectiveKind::TwoDuty => (
            two_duty_seconds(cfg),
            "shorten the run-up, idle and road runs, lower the budget, or loosen that setting",
        ),
    };
    simulations(cfg, kind, n, seconds, advice)
}

/// The parameter study of Fig. 3 under `cfg` (already `--quick` where asked):
/// every (parameter, factor) and the baseline at every speed, each at most
/// `steady_t_max_s` of simulated time.
pub fn parameter_study(cfg: &Config) -> Work {
    let r = &cfg.reproduce;
    let variants = 1.0 + 2.0 * crate::study::STUDY_PARAMETERS.len() as f64;
    let runs = variants * r.study_points as f64;
    // A speed's revolution is simulated whole: at low speed that is longer
    // than the time limit.
    let longest_rev = 60.0 / r.study_rpm_min.max(f64::MIN_POSITIVE);
    let per_run = r.steady_t_max_s.max(0.0) + longest_rev;
    simulations(
        cfg,
        ModelKind::Full,
        runs,
        per_run,
        "the parameter study runs each speed up to reproduce.steady_t_max_s and at least one revolution at reproduce.study_rpm_min: lower reproduce.study_points or reproduce.steady_t_max_s, or raise reproduce.study_rpm_min",
    )
}

/// A whole reproduction under `cfg` (already `--quick` where asked).
pub fn reproduce(cfg: &Config) -> Work {
    let b = cfg.reproduce.budget as f64;
    let transfers = 1.0 + 2.0 * (1.0 + cfg.reproduce.local_points as f64);
    parameter_study(cfg)
        .plus(evaluations(cfg, ModelKind::Full, b + 1.0 + transfers + 4.0))
        .plus(evaluations(cfg, ModelKind::Powertrain, b + 1.0))
        .plus(evaluations(cfg, ModelKind::Single, b + 1.0))
}

/// A multi-fidelity run: the cheap search and model No. 1's budget, each with
/// its baseline.
pub fn multi_fidelity(cfg: &Config, o: &crate::study::fidelity::FidelityOptions) -> Work {
    evaluations_of(cfg, o.via, o.objective, o.cheap_budget as f64 + 1.0).plus(evaluations_of(
        cfg,
        ModelKind::Full,
        o.objective,
        o.budget as f64 + 1.0,
    ))
}

/// `hemopt study fidelity` under `cfg` (already `--quick` where asked) over
/// `seeds` seeds on `objective`: per seed plain DTS in model No. 1, and each cheap search with
/// its transfer and refinement.
pub fn fidelity_study(cfg: &Config, seeds: u64, objective: ObjectiveKind) -> Work {
    let b = cfg.reproduce.budget as f64;
    let one = |via| {
        let mut o = crate::study::fidelity::FidelityOptions::new(cfg, via, 0);
        o.objective = objective;
        multi_fidelity(cfg, &o)
    };
    evaluations_of(cfg, ModelKind::Full, objective, b + 1.0)
        .plus(one(ModelKind::Powertrain))
        .plus(one(ModelKind::Single))
        .times(seeds as f64)
}
