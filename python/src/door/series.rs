//! A time series of a design, and the modes of a vehicle model.

use std::sync::atomic::AtomicBool;

use hemopt::error::{num, HemoptError, SpeedAt};
use hemopt::models::{self, sample, ModelKind};
use hemopt::scenario::{Duty, Scenario};

use super::{design, input, Config, Result};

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
            Scenario::at_speed(cfg, rpm, duration_s, ("rpm", "duration_s"))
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

/// The document `hemopt modes --json` prints for model `n` (1 or 2) and
/// design `ratios` (default: the baseline): the library's modal analysis
/// (undamped modes, rubber only or with the locked fluid as a stiffness; the
/// damped modes of the whole linearized model under both linearizations of
/// the decoupler; the engine orders crossing them within the run-up) in the
/// command line's JSON, without a Campbell diagram.
pub fn modes(
    cfg: &Config,
    n: i64,
    ratios: Option<&[f64]>,
    rubber_only: bool,
) -> Result<serde_json::Value> {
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
    let fluid = if rubber_only {
        FluidTreatment::RubberOnly
    } else {
        FluidTreatment::LockedStatic
    };
    let analysis = hemopt::modes::analysis::analyse(cfg, kind, &design, fluid)?;
    let mut doc = hemopt::report::modes::json(&analysis, None);
    if let Some(m) = doc.as_object_mut() {
        m.remove("campbell_svg");
    }
    Ok(doc)
}
