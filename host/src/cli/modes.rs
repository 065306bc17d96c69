//! `hemopt modes`: natural frequencies of the linearized model No. 1 or 2.

use std::fmt::Write as _;

use clap::Args;
use serde_json::json;

use super::args::input;
use super::Ctx;
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};

/// `hemopt modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Model number: 1 or 2.
    #[arg(long, allow_hyphen_values = true)]
    pub model: i64,
    /// Leave the fluid out (rubber only, as the baseline reference figures).
    #[arg(long)]
    pub rubber_only: bool,
    /// Design ratios in the order of `[design] variables` (default
    /// K_r,C_1,I_i,R_i,C_b, each in [0.5, 2]); default: the baseline, all 1.
    #[arg(long, allow_hyphen_values = true)]
    pub ratios: Option<String>,
}

/// Run `hemopt modes`.
pub fn run(ctx: &Ctx, a: &ModesArgs) -> Result<(), HemoptError> {
    use crate::modes::FluidTreatment;
    let cfg = &ctx.cfg;
    let kind = match a.model {
        1 => crate::models::ModelKind::Full,
        2 => crate::models::ModelKind::Powertrain,
        n => {
            return Err(input(
                "--model",
                format!("{n} has no modal analysis: allowed 1 or 2"),
            ))
        }
    };
    crate::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    let design = match &a.ratios {
        Some(text) => space.parse("--ratios", text)?,
        None => space.baseline(),
    };
    let fluid = if a.rubber_only {
        FluidTreatment::RubberOnly
    } else {
        FluidTreatment::LockedStatic
    };
    let fluid_name = if a.rubber_only {
        "rubber only"
    } else {
        "decoupler locked"
    };
    let hem = cfg.hem.params()?;
    let modes = crate::modes::modes_with_design(kind, &cfg.vehicle, &hem, &design, fluid)
        .map_err(HemoptError::Vehicle)?;
    if ctx.json {
        let list: Vec<serde_json::Value> = modes
            .iter()
            .map(|m| json!({"frequency_hz": m.frequency_hz, "description": m.description}))
            .collect();
        emit_json(&json!({
            "model": a.model,
            "fluid": fluid_name,
            "modes": list,
        }))
    } else {
        let mut s = format!(
            "model No. {} natural frequencies ({fluid_name}):\n",
            a.model
        );
        for m in &modes {
            let _ = writeln!(s, "  {:>8.2} Hz  {}", m.frequency_hz, m.description);
        }
        emit(&s)
    }
}
