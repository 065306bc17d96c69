//! The work of the runs made of objective evaluations, counted from the
//! scenarios their plans run (`crate::plan::PlanRuns`): one design against the
//! baseline, a time series, a search, the multi-fidelity strategy and its
//! study, the duty study, the parameter study and `reproduce`.

use super::{runs, scenario_runs, Work};
use crate::config::Config;
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::plan::{ObjectiveKind, PlanRuns};
use crate::scenario::{Duty, Scenario};
use crate::study::duty::DutySettings;
use crate::study::fidelity::FidelityOptions;
use crate::study::optimization::OptimizeOptions;
use crate::study::switchable::SwitchSettings;

/// `n` evaluations of `objective` in `kind` under `cfg` with their plan's
/// references: each of the plan's scenarios run `n + 1` times (the baseline's
/// once), and on the road, for models No. 2 and No. 3, model No. 1's body
/// recorded there once.
pub fn evaluations(
    cfg: &Config,
    kind: ModelKind,
    objective: ObjectiveKind,
    n: f64,
) -> Result<Work, HemoptError> {
    let r = PlanRuns::new(cfg, objective)?;
    let each: Vec<(&Scenario, f64)> = r
        .per_evaluation()
        .into_iter()
        .map(|s| (s, n + 1.0))
        .collect();
    let w = runs(cfg, kind, &each);
    Ok(match (&r.low, kind.feels_road_through_base()) {
        (Some((_, road)), true) => w.plus(scenario_runs(cfg, ModelKind::Full, road, 1.0)),
        _ => w,
    })
}

/// `hemopt objective`: the design and the baseline (once when they are the
/// same) under `duty` in `kind`, and model No. 1's body on the road for models
/// No. 2 and No. 3.
pub fn assessment(
    cfg: &Config,
    kind: ModelKind,
    duty: Duty,
    same: bool,
) -> Result<Work, HemoptError> {
    let s = Scenario::new(cfg, duty)?;
    let w = scenario_runs(cfg, kind, &s, if same { 1.0 } else { 2.0 });
    Ok(if s.road().is_some() && kind.feels_road_through_base() {
        w.plus(scenario_runs(cfg, ModelKind::Full, &s, 1.0))
    } else {
        w
    })
}

/// `hemopt simulate`: one run of `kind` under `scenario` (and model No. 1's
/// body on the road for models No. 2 and No. 3).
pub fn series(cfg: &Config, kind: ModelKind, scenario: &Scenario) -> Work {
    let w = scenario_runs(cfg, kind, scenario, 1.0);
    if scenario.road().is_some() && kind.feels_road_through_base() {
        w.plus(scenario_runs(cfg, ModelKind::Full, scenario, 1.0))
    } else {
        w
    }
}

/// `hemopt optimize`.
pub fn optimization(cfg: &Config, o: &OptimizeOptions) -> Result<Work, HemoptError> {
    match o.via {
        None => evaluations(cfg, o.kind, o.objective, o.budget as f64),
        Some(via) => {
            let mut f = FidelityOptions::new(cfg, via, o.seed);
            f.budget = o.budget;
            f.objective = o.objective;
            multi_fidelity(cfg, &f)
        }
    }
}

/// A multi-fidelity run: the cheap search and model No. 1's budget, each with
/// its plan's references.
pub fn multi_fidelity(cfg: &Config, o: &FidelityOptions) -> Result<Work, HemoptError> {
    Ok(
        evaluations(cfg, o.via, o.objective, o.cheap_budget as f64)?.plus(evaluations(
            cfg,
            ModelKind::Full,
            o.objective,
            o.budget as f64,
        )?),
    )
}

/// `hemopt study fidelity` under `cfg` (already `--quick` where asked) over
/// `seeds` seeds on `objective`: the three plans once, then per seed plain DTS
/// in model No. 1 and each cheap search with its transfer and refinement.
pub fn fidelity_study(
    cfg: &Config,
    seeds: u64,
    objective: ObjectiveKind,
) -> Result<Work, HemoptError> {
    let b = cfg.reproduce.budget as f64;
    let k = seeds as f64;
    // Per seed: plain DTS and the two refinements in model No. 1, one search in
    // each cheap model; the plans' references once.
    let full = b + 2.0 * crate::study::fidelity::default_budget(cfg) as f64;
    let mut w = evaluations(cfg, ModelKind::Full, objective, k * full)?;
    for kind in [ModelKind::Powertrain, ModelKind::Single] {
        w = w.plus(evaluations(cfg, kind, objective, k * b)?);
    }
    Ok(w)
}

/// `hemopt study duty` under `cfg` (already `--quick` where asked): model
/// No. 1's searches at every level (and the paper's problems where the levels
/// lack one), then models No. 2 and No. 3 on the two problems, each with its
/// plan's references.
pub fn duty_study(cfg: &Config, s: &DutySettings) -> Result<Work, HemoptError> {
    let problems = crate::study::duty_models::PROBLEMS.len() as f64;
    let b = s.budget as f64;
    let mut w = evaluations(
        cfg,
        ModelKind::Full,
        ObjectiveKind::TwoDuty,
        s.levels.len() as f64 * b,
    )?;
    for kind in [ModelKind::Powertrain, ModelKind::Single] {
        w = w.plus(evaluations(
            cfg,
            kind,
            ObjectiveKind::TwoDuty,
            problems * b,
        )?);
    }
    Ok(w)
}

/// The parameter study of Fig. 3 under `cfg` (already `--quick` where asked):
/// every (parameter, factor) and the baseline at every speed, each run at
/// constant speed up to `steady_t_max_s` (and at least one revolution).
pub fn parameter_study(cfg: &Config) -> Result<Work, HemoptError> {
    let settings = crate::reproduce::study_settings(cfg);
    let variants = 1.0 + 2.0 * settings.parameters.len() as f64;
    let mut w = Work::none();
    for &rpm in &settings.rpms {
        let p = hemopt_core::excitation::SpeedProfile::constant(rpm)?;
        let s = Scenario::driven(cfg, p, settings.steady.t_max.max(60.0 / rpm))?;
        w = w.plus(scenario_runs(cfg, ModelKind::Full, &s, variants));
    }
    Ok(w)
}

/// A whole reproduction under `cfg` (already `--quick` where asked): the
/// parameter study, the three searches with their references, the transfer of
/// models No. 2 and No. 3's designs into model No. 1, and Fig. 4's four run-ups.
pub fn reproduce(cfg: &Config) -> Result<Work, HemoptError> {
    let b = cfg.reproduce.budget as f64;
    let transfers = 2.0 * (1.0 + cfg.reproduce.local_points as f64);
    let mut w = parameter_study(cfg)?;
    // Model No. 1's runs: its search, the designs of the others, Fig. 4.
    w = w.plus(evaluations(
        cfg,
        ModelKind::Full,
        ObjectiveKind::Paper,
        b + transfers + 4.0,
    )?);
    for kind in [ModelKind::Powertrain, ModelKind::Single] {
        w = w.plus(evaluations(cfg, kind, ObjectiveKind::Paper, b)?);
    }
    Ok(w)
}

/// A run of model No. 1 on switchable mounts with the controller in the loop
/// over model No. 1's of the same scenario: measured 1.2–1.9× in CPU time
/// (1.0–1.3× the steps, each dearer by the six track states, the three borders
/// and the control instants; the baseline design and track, the quick study's
/// four scenarios, `steps_of_switched_runs_against_model_one_s` in
/// `host/tests/studies/switchable.rs`).
pub const SWITCHED_RUN_FACTOR: f64 = 2.0;

/// `hemopt study switchable` under `cfg` (already `--quick` where asked): the
/// passive two-duty search in model No. 1 with its plan's references, then the
/// switchable search, each evaluation its run-up, idle, road and drive-away
/// (counted as model No. 1's runs times [`SWITCHED_RUN_FACTOR`]), and the two
/// designs' drive-aways once more.
pub fn switchable_study(cfg: &Config, s: &SwitchSettings) -> Result<Work, HemoptError> {
    let b = s.budget as f64;
    let passive = evaluations(cfg, ModelKind::Full, ObjectiveKind::TwoDuty, b)?;
    let drive = Scenario::drive_away(cfg)?;
    let r = PlanRuns::new(cfg, ObjectiveKind::TwoDuty)?;
    let mut each: Vec<(&Scenario, f64)> = r
        .per_evaluation()
        .into_iter()
        .map(|sc| (sc, b + 1.0))
        .collect();
    each.push((&drive, b + 3.0));
    Ok(passive.plus(runs(cfg, ModelKind::Full, &each).times(SWITCHED_RUN_FACTOR)))
}
