//! `hemopt objective`: one design against the baseline in one model, under the
//! run-up (the paper's objective) or a low-speed duty (`crate::assess`).

use clap::Args;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};
use crate::scenario::Duty;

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
    /// idle+road (the signal's W_k-weighted RMS, the mounts' relative motion).
    #[arg(long, allow_hyphen_values = true)]
    pub duty: Option<String>,
}

/// Run `hemopt objective`.
pub fn run(ctx: &Ctx, a: &ObjectiveArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let kind = args::model(a.model)?;
    crate::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    let design = match &a.ratios {
        Some(text) => space.parse("--ratios", text)?,
        None => space.baseline(),
    };
    let duty = match a.duty.as_deref() {
        Some(t) => Duty::parse("--duty", t)?,
        None => Duty::RunUp,
    };
    let same = design == space.baseline();
    let w = crate::work::assessment(cfg, kind, duty, same)?;
    ctx.admit(&w)?;
    let r = crate::assess::assess(cfg, kind, duty, &design, w.cpu_seconds)?;
    if ctx.json {
        emit_json(&r)
    } else {
        emit(&crate::report::assessment::text(&r))
    }
}
