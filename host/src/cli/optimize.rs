//! `hemopt optimize`: Directed Tabu Search over the design on one model, or
//! the multi-fidelity strategy (model No. 1 through a cheap model,
//! `docs/multifidelity.md`).

use clap::Args;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::output::stdout::{emit, emit_json};
use crate::study::optimization::{optimization, OptimizeOptions};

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
    let o = OptimizeOptions {
        kind,
        objective,
        via,
        budget: args::count_in("--budget", a.budget.unwrap_or(default_budget), 1, 1_000_000)?,
        seed: a.seed.unwrap_or(cfg.reproduce.seed),
        cancel: None,
    };
    let w = crate::work::optimization(cfg, &o)?;
    ctx.admit(&w)?;
    let r = optimization(cfg, &o, &ctx.progress(), w.cpu_seconds)?;
    if ctx.json {
        emit_json(&r)
    } else {
        emit(&crate::report::optimization::text(&r))
    }
}
