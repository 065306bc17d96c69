//! `hemopt optimize`: Directed Tabu Search over the design on one model.

use std::fmt::Write as _;

use clap::Args;

use super::{args, work, Ctx};
use crate::error::{check_baseline, design_context, HemoptError, SpeedAt};
use crate::output::stdout::{emit, emit_json};

/// `hemopt optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long, allow_hyphen_values = true)]
    pub model: i64,
    /// Objective evaluations (default: reproduce.budget of the configuration).
    #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
    pub budget: Option<u64>,
    /// Seed (default: reproduce.seed of the configuration).
    #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
    pub seed: Option<u64>,
}

/// Run `hemopt optimize`.
pub fn run(ctx: &Ctx, a: &OptimizeArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let kind = args::model(a.model)?;
    crate::design::check_applies(cfg, kind)?;
    let budget = args::count_in(
        "--budget",
        a.budget.unwrap_or(cfg.reproduce.budget),
        1,
        1_000_000,
    )?;
    let seed = a.seed.unwrap_or(cfg.reproduce.seed);
    ctx.admit(&work::evaluations(cfg, kind, budget as f64 + 1.0))?;
    let space = cfg.design_space()?;
    let bar = ctx
        .progress()
        .optimization(kind.number(), budget, kind.objective_unit());
    let r = crate::study::optimize(cfg, kind, budget, seed, &bar).map_err(|e| {
        e.in_run(
            format!(
                "optimizing model No. {} (baseline {})",
                kind.number(),
                design_context(&space, &space.baseline().ratios())
            ),
            cfg.run_up.profile().ok().map(SpeedAt),
            crate::reproduce::hint(cfg),
        )
    })?;
    drop(bar);
    check_baseline(r.model, r.baseline_objective)?;
    let unit = kind.objective_unit();
    let vars = crate::design::describe(cfg, kind, &space, &r.global.ratios);
    let statics =
        crate::modes::statics::check_model(cfg, kind, &space.point("design", &r.global.ratios)?)
            .map_err(HemoptError::Vehicle)?;
    if ctx.json {
        let mut v = serde_json::to_value(&r).map_err(|e| HemoptError::Output {
            path: "standard output".into(),
            message: e.to_string(),
        })?;
        if let Some(o) = v.as_object_mut() {
            o.insert("objective_unit".into(), unit.into());
            o.insert("static_check".into(), serde_json::json!(statics));
            o.insert(
                "bound_notes".into(),
                crate::design::bound_notes(&vars).into(),
            );
        }
        if let Some(g) = v.get_mut("global").and_then(|g| g.as_object_mut()) {
            g.insert("design".into(), serde_json::json!(vars));
        }
        emit_json(&v)
    } else {
        let mut s = String::new();
        let _ = writeln!(s, "model No. {}: {}", r.model, kind.objective_signal());
        let _ = writeln!(s, "baseline objective {:.6e} {unit}", r.baseline_objective);
        let _ = writeln!(
            s,
            "global optimum, ratios {}: objective {:.6e} {unit}, improvement {:.2} %",
            crate::models::format_ratios(&r.global.ratios),
            r.global.objective,
            r.global.improvement_percent
        );
        s.push_str(&crate::report::design::text(&vars));
        if let Some(c) = &statics {
            s.push_str(&crate::report::design::static_line(c));
        }
        for (k, l) in r.local_optima.iter().enumerate() {
            let _ = writeln!(
                s,
                "  optimum {}: ratios {}: objective {:.6e} {unit}, improvement {:.2} %",
                k + 1,
                crate::models::format_ratios(&l.ratios),
                l.objective,
                l.improvement_percent
            );
        }
        let _ = writeln!(
            s,
            "{} evaluations, stopped: {}",
            r.evaluations, r.termination
        );
        emit(&s)
    }
}
