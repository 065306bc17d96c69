//! `hemopt optimize`: Directed Tabu Search over the design on one model, or
//! the multi-fidelity strategy (model No. 1 through a cheap model,
//! `docs/multifidelity.md`).

use std::fmt::Write as _;

use clap::Args;

use super::{args, work, Ctx};
use crate::error::{check_baseline, design_context, HemoptError, SpeedAt};
use crate::models::ModelKind;
use crate::output::stdout::{emit, emit_json};
use crate::study::fidelity::FidelityReport;

/// `hemopt optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long, allow_hyphen_values = true)]
    pub model: i64,
    /// Objective evaluations (default: reproduce.budget of the configuration);
    /// with `--strategy multi-fidelity`, the evaluations of model No. 1
    /// (default: reproduce.budget / 6, rounded up).
    #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
    pub budget: Option<u64>,
    /// Seed (default: reproduce.seed of the configuration).
    #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
    pub seed: Option<u64>,
    /// `dts` (DTS on the model) or `multi-fidelity` (model No. 1 only: DTS on
    /// the cheap model `--via`, its optima put into model No. 1, then refined
    /// there).
    #[arg(long, default_value = "dts", allow_hyphen_values = true)]
    pub strategy: String,
    /// The cheap model of `--strategy multi-fidelity`: 2 or 3 (default 2).
    #[arg(long, allow_hyphen_values = true)]
    pub via: Option<i64>,
    /// What is minimized: `paper` (the run-up objective) or `two-duty` (the
    /// run-up ratio with neither the idle nor the road duty worse than the
    /// baseline's, and the static travel; `docs/model.md` §20–21).
    #[arg(long, default_value = "paper", allow_hyphen_values = true)]
    pub objective: String,
}

/// The cheap model of a multi-fidelity run, `None` for plain DTS: `--strategy`
/// and `--via` checked against `kind`.
fn strategy(a: &OptimizeArgs, kind: ModelKind) -> Result<Option<ModelKind>, HemoptError> {
    match a.strategy.as_str() {
        "dts" => match a.via {
            None => Ok(None),
            Some(_) => Err(args::input(
                "--via",
                "is for --strategy multi-fidelity only: leave it out, or give --strategy multi-fidelity",
            )),
        },
        "multi-fidelity" => {
            if kind != ModelKind::Full {
                return Err(args::input(
                    "--strategy",
                    format!(
                        "multi-fidelity optimizes model No. 1 (through a cheap model, --via): give --model 1, not {}",
                        kind.number()
                    ),
                ));
            }
            match a.via.unwrap_or(2) {
                2 => Ok(Some(ModelKind::Powertrain)),
                3 => Ok(Some(ModelKind::Single)),
                v => Err(args::input(
                    "--via",
                    format!("{v} is not a cheap model: allowed 2 or 3"),
                )),
            }
        }
        other => Err(args::input(
            "--strategy",
            format!("`{other}` is not a strategy: allowed dts or multi-fidelity"),
        )),
    }
}

/// Run `hemopt optimize`.
pub fn run(ctx: &Ctx, a: &OptimizeArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let kind = args::model(a.model)?;
    let via = strategy(a, kind)?;
    let objective = crate::study::ObjectiveKind::parse("--objective", &a.objective)?;
    crate::design::check_applies(cfg, kind)?;
    if let Some(v) = via {
        crate::design::check_applies(cfg, v)?;
    }
    let default_budget = match via {
        None => cfg.reproduce.budget,
        Some(_) => crate::study::fidelity::default_budget(cfg),
    };
    let budget = args::count_in("--budget", a.budget.unwrap_or(default_budget), 1, 1_000_000)?;
    let seed = a.seed.unwrap_or(cfg.reproduce.seed);
    let space = cfg.design_space()?;
    let context = |e: HemoptError, what: String| {
        e.in_run(
            format!(
                "{what} (baseline {})",
                design_context(&space, &space.baseline().ratios())
            ),
            cfg.run_up.profile().ok().map(SpeedAt),
            crate::reproduce::hint(cfg),
        )
    };
    let (r, fidelity) = match via {
        None => {
            ctx.admit(&work::evaluations_of(
                cfg,
                kind,
                objective,
                budget as f64 + 1.0,
            ))?;
            let bar = ctx
                .progress()
                .optimization(kind.number(), budget, objective.unit(kind));
            let r = crate::study::optimize_with(cfg, kind, objective, budget, seed, &bar)
                .map_err(|e| context(e, format!("optimizing model No. {}", kind.number())))?;
            drop(bar);
            (r, None)
        }
        Some(v) => {
            let mut o = crate::study::fidelity::FidelityOptions::new(cfg, v, seed);
            o.budget = budget;
            o.objective = objective;
            ctx.admit(&work::multi_fidelity(cfg, &o))?;
            let f =
                crate::study::fidelity::multi_fidelity(cfg, &o, &ctx.progress()).map_err(|e| {
                    context(
                        e,
                        format!("optimizing model No. 1 through model No. {}", v.number()),
                    )
                })?;
            (f.result.clone(), Some(f))
        }
    };
    check_baseline(r.model, r.baseline_objective)?;
    let unit = objective.unit(kind);
    let vars = crate::design::describe(cfg, kind, &space, &r.global.ratios);
    let statics =
        crate::modes::statics::check_model(cfg, kind, &space.point("design", &r.global.ratios)?)
            .map_err(HemoptError::Vehicle)?;
    if ctx.json {
        let value = match &fidelity {
            Some(f) => serde_json::to_value(f),
            None => serde_json::to_value(&r),
        };
        let mut v = value.map_err(|e| HemoptError::Output {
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
        if let Some(f) = &fidelity {
            s.push_str(&fidelity_text(f));
        }
        let _ = writeln!(s, "model No. {}: {}", r.model, objective.signal(kind));
        if !objective.meets(r.global.objective) {
            let _ = writeln!(
                s,
                "no design found meets the {} objective's constraints: keep the baseline",
                objective.name()
            );
        }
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

/// The stages of a multi-fidelity run, for people.
fn fidelity_text(f: &FidelityReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "multi-fidelity through model No. {}: its global optimum improves model No. 1 by {:.2} %, the best of its optima there by {:.2} %; {:.1} s of CPU time in all",
        f.via,
        f.transferred.first().map_or(f64::NAN, |g| g.improvement_percent),
        f.transferred
            .iter()
            .map(|t| t.improvement_percent)
            .fold(f64::NEG_INFINITY, f64::max),
        f.cpu_s
    );
    for c in &f.stages {
        let _ = writeln!(
            s,
            "  {:<31} model No. {}: {:>5} evaluations, {:>8.1} s CPU",
            c.stage, c.model, c.evaluations, c.cpu_s
        );
    }
    s
}
