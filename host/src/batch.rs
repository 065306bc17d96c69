//! Many designs of one model under one duty at once, against the baseline
//! ([`evaluate_designs`]): on every core of rayon's pool, the results in the
//! order given, a caller's flag able to stop it between designs. What a script
//! that sweeps, samples or scatters designs calls (the Python package's
//! `evaluate`).

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use hemopt_core::objective::improvement_percent;

use crate::assess::{duty_objective, duty_unit, scenario_for};
use crate::config::Config;
use crate::error::HemoptError;
use crate::models::{self, Measures, ModelKind};
use crate::scenario::Duty;

/// One design's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct DesignOutcome {
    /// The duty's objective (in the batch's `objective_unit`).
    pub objective: f64,
    /// `100 (J₀ − J) / J₀` against the baseline (%).
    pub improvement_percent: f64,
    /// Everything the run measured.
    pub measures: Measures,
}

/// A batch's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct BatchOutcome {
    /// Model number.
    pub model: u8,
    /// The duty.
    pub duty: Duty,
    /// The objective's unit.
    pub objective_unit: &'static str,
    /// What it measures.
    pub signal: &'static str,
    /// The baseline's objective.
    pub baseline_objective: f64,
    /// Each design's, in the order given.
    pub designs: Vec<DesignOutcome>,
}

/// Each design of `designs` (ratios in the order of `[design] variables`) in
/// model `kind` under `duty`, and the baseline under the same scenario. A set
/// `cancel` stops the batch between designs ([`HemoptError::Interrupted`]);
/// the first design that fails (in the order given) fails the batch, named.
pub fn evaluate_designs(
    cfg: &Config,
    kind: ModelKind,
    duty: Duty,
    designs: &[Vec<f64>],
    cancel: Option<&AtomicBool>,
) -> Result<BatchOutcome, HemoptError> {
    let space = cfg.design_space()?;
    let points = designs
        .iter()
        .enumerate()
        .map(|(i, x)| space.point(&format!("designs[{i}]"), x))
        .collect::<Result<Vec<_>, _>>()?;
    let scenario = scenario_for(cfg, kind, duty)?;
    let stopped = || cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let run = |d: &crate::config::DesignPoint| -> Result<Measures, HemoptError> {
        if stopped() {
            return Err(HemoptError::Interrupted);
        }
        models::measure(cfg, kind, d, &scenario)
    };
    let (base, all) = rayon::join(
        || run(&space.baseline()),
        || points.par_iter().map(run).collect::<Vec<_>>(),
    );
    let base = base?;
    let j0 = duty_objective(duty, &base);
    let mut out = Vec::with_capacity(all.len());
    for (i, m) in all.into_iter().enumerate() {
        let m = m.map_err(|e| match e {
            HemoptError::Interrupted => e,
            e => e.in_run(
                format!(
                    "designs[{i}], model No. {}, duty {}",
                    kind.number(),
                    duty.name()
                ),
                None,
                crate::study::hint(cfg),
            ),
        })?;
        let j = duty_objective(duty, &m);
        out.push(DesignOutcome {
            objective: j,
            improvement_percent: improvement_percent(j0, j),
            measures: m,
        });
    }
    let (unit, signal) = duty_unit(duty, kind);
    Ok(BatchOutcome {
        model: kind.number(),
        duty,
        objective_unit: unit,
        signal,
        baseline_objective: j0,
        designs: out,
    })
}
