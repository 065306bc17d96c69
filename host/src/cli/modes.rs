//! `hemopt modes`: natural frequencies of the linearized model No. 1 or 2 — the
//! undamped modes of the mechanics (rubber only, or with the locked fluid as a
//! static stiffness) and the damped modes of the whole linearized model, fluid
//! included, with the decoupler locked and free; `--campbell` draws them against
//! the engine orders. Coordinates are named in ISO 8855 (x forward, y left,
//! z up).

use clap::Args;

use super::args::{self, input};
use super::Ctx;
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::modes::analysis::analyse;
use crate::modes::FluidTreatment;
use crate::output::stdout::{emit, emit_json};
use crate::report;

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
    /// Draw the Campbell diagram (the damped modes against engine speed with the
    /// first and second engine orders, the crossings within the run-up marked)
    /// into `--out`.
    #[arg(long)]
    pub campbell: bool,
    /// The Campbell diagram's SVG file (with `--campbell`).
    #[arg(long, requires = "campbell")]
    pub out: Option<std::path::PathBuf>,
}

/// Run `hemopt modes`.
pub fn run(ctx: &Ctx, a: &ModesArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    if let Some(out) = &a.out {
        crate::plot::check_svg_path("--out", out)?;
    }
    let kind = match a.model {
        1 => ModelKind::Full,
        2 => ModelKind::Powertrain,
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
    let m = analyse(cfg, kind, &design, fluid)?;
    if a.campbell {
        let out = a.out.as_ref().ok_or_else(|| {
            input(
                "--out",
                "--campbell needs --out FILE.svg, the diagram's file",
            )
        })?;
        let mut stage = ctx.outputs.files("--out", &[out])?;
        // Up to the second order at the top speed, within the objective's band.
        let f_max = (2.2 * m.run_up_rpm.1 / 60.0).min(cfg.objective.cutoff_hz.max(1.0));
        let svg = crate::report::campbell::svg(
            m.model,
            &m.damped_pairs(),
            &m.crossings,
            m.run_up_rpm,
            f_max,
        )?;
        stage.write(&args::file_name(out), svg.as_bytes())?;
        stage.publish()?;
    }
    let svg = a.out.as_deref().filter(|_| a.campbell);
    if ctx.json {
        emit_json(&report::modes::json(&m, svg))
    } else {
        emit(&report::modes::text(&m, svg))
    }
}
