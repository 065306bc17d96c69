//! `hemopt objective`: one objective evaluation, against the baseline design;
//! with `--duty idle|road|idle+road`, model No. 1's measures under that duty
//! (`models::duty`).

use std::fmt::Write as _;

use clap::Args;
use hemopt_core::objective::improvement_percent;
use serde_json::json;

use super::{args, work, Ctx};
use crate::config::DesignPoint;
use crate::error::{check_baseline, design_context, HemoptError, SpeedAt};
use crate::models;
use crate::models::duty::Duty;
use crate::output::stdout::{emit, emit_json};

/// `hemopt objective`.
#[derive(Debug, Args)]
pub struct ObjectiveArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long, allow_hyphen_values = true)]
    pub model: i64,
    /// Design ratios in the order of `[design] variables` (default
    /// K_r,C_1,I_i,R_i,C_b, each in [0.5, 2]); default: the baseline, all 1.
    #[arg(long, allow_hyphen_values = true)]
    pub ratios: Option<String>,
    /// The duty: runup (the default, the paper's objective), idle, road or
    /// idle+road (model No. 1: the seat's W_k-weighted RMS, the mounts'
    /// relative motion).
    #[arg(long, allow_hyphen_values = true)]
    pub duty: Option<String>,
}

/// Run `hemopt objective`.
pub fn run(ctx: &Ctx, a: &ObjectiveArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let kind = args::model(a.model)?;
    crate::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    let base = space.baseline();
    let design = match &a.ratios {
        Some(text) => space.parse("--ratios", text)?,
        None => base.clone(),
    };
    let duty = match a.duty.as_deref() {
        Some(t) => Duty::parse("--duty", t)?,
        None => Duty::RunUp,
    };
    if duty != Duty::RunUp {
        return match kind {
            models::ModelKind::Full => super::duty::objective(ctx, duty, &space, &design),
            models::ModelKind::Powertrain | models::ModelKind::Single => {
                super::duty_reduced::objective(ctx, kind, duty, &space, &design)
            }
        };
    }
    let runs = if design == base { 1.0 } else { 2.0 };
    ctx.admit(&work::evaluations(cfg, kind, runs))?;
    let profile = cfg.run_up.profile().ok().map(SpeedAt);
    // `cached`: the baseline beside another design is computed once per
    // configuration and kept (`models::baseline`); asked for itself, it is run.
    let eval = |d: &DesignPoint, cached: bool| {
        let r = if cached {
            models::baseline::baseline(cfg, kind)
        } else {
            models::evaluate(cfg, kind, d)
        };
        r.map_err(|e| {
            e.in_run(
                format!(
                    "model No. {}, {}",
                    kind.number(),
                    design_context(&space, &d.ratios())
                ),
                profile,
                crate::reproduce::hint(cfg),
            )
        })
    };
    let (e0, e) = if design == base {
        let e = eval(&design, false)?;
        (e, e)
    } else {
        let (r0, r1) = rayon::join(|| eval(&base, true), || eval(&design, false));
        (r0?, r1?)
    };
    check_baseline(kind.number(), e0.objective)?;
    let imp = improvement_percent(e0.objective, e.objective);
    let vars = crate::design::describe(cfg, kind, &space, &design.ratios());
    let statics =
        crate::modes::statics::check_model(cfg, kind, &design).map_err(HemoptError::Vehicle)?;
    let unit = kind.objective_unit();
    if ctx.json {
        emit_json(&json!({
            "model": kind.number(),
            "ratios": design.ratios(),
            "design": vars,
            "objective": e.objective,
            "objective_unit": unit,
            "static_check": statics,
            "baseline_objective": e0.objective,
            "improvement_percent": imp,
            "signal": kind.objective_signal(),
            "peak": e.peak,
            "steps": e.stats.steps,
            "rhs_evaluations": e.stats.rhs_evals,
        }))
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "model No. {}: {}",
            kind.number(),
            kind.objective_signal()
        );
        s.push_str(&crate::report::design::text(&vars));
        if let Some(c) = &statics {
            s.push_str(&crate::report::design::static_line(c));
        }
        let _ = writeln!(
            s,
            "objective (band-limited mean square) = {:.6e} {unit}",
            e.objective
        );
        let _ = writeln!(
            s,
            "baseline objective                   = {:.6e} {unit}",
            e0.objective
        );
        let _ = writeln!(s, "improvement                          = {imp:.3} %");
        emit(&s)
    }
}
