//! `hemopt modes`: natural frequencies of the linearized model No. 1 or 2 — the
//! undamped modes of the mechanics (rubber only, or with the locked fluid as a
//! static stiffness) and the damped modes of the whole linearized model, fluid
//! included, with the decoupler locked and free; `--campbell` draws them against
//! the engine orders. Coordinates are named in ISO 8855 (x forward, y left,
//! z up).

use std::fmt::Write as _;

use clap::Args;
use serde_json::json;

use super::args::{self, input};
use super::Ctx;
use crate::error::HemoptError;
use crate::modes::damped::{damped_modes, DampedMode, Linearization};
use crate::output::stdout::{emit, emit_json};

/// Damped modes are listed up to this frequency in the text (Hz); `--json`
/// has them all.
const MODES_SHOWN_HZ: f64 = 250.0;

/// The frame the modes' coordinates are named in.
const FRAME: &str = "ISO 8855: x forward, y left, z up";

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
    use crate::modes::FluidTreatment;
    let cfg = &ctx.cfg;
    if let Some(out) = &a.out {
        crate::plot::check_svg_path("--out", out)?;
    }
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
    let damped: Vec<(Linearization, Vec<DampedMode>)> = Linearization::BOTH
        .iter()
        .map(|&lin| Ok((lin, damped_modes(cfg, kind, &design, lin)?)))
        .collect::<Result<_, HemoptError>>()?;
    let (rpm_min, rpm_max) = (cfg.run_up.rpm_start, cfg.run_up.rpm_end);
    let crossings =
        crate::modes::campbell::crossings(&damped, rpm_min.min(rpm_max), rpm_min.max(rpm_max));
    if a.campbell {
        let out = a.out.clone().ok_or_else(|| {
            input(
                "--out",
                "--campbell needs --out FILE.svg, the diagram's file",
            )
        })?;
        let mut stage = ctx.outputs.files("--out", &[&out])?;
        // Up to the second order at the top speed, within the objective's band.
        let f_max = (2.2 * rpm_min.max(rpm_max) / 60.0).min(cfg.objective.cutoff_hz.max(1.0));
        let svg = crate::report::campbell::svg(
            kind.number(),
            &damped,
            &crossings,
            (rpm_min.min(rpm_max), rpm_min.max(rpm_max)),
            f_max,
        )?;
        stage.write(&args::file_name(&out), svg.as_bytes())?;
        stage.publish()?;
    }
    if ctx.json {
        let list: Vec<serde_json::Value> = modes
            .iter()
            .map(|m| json!({"frequency_hz": m.frequency_hz, "description": m.description}))
            .collect();
        let damped_json: Vec<serde_json::Value> = damped
            .iter()
            .map(|(lin, list)| json!({"linearization": lin, "modes": list}))
            .collect();
        emit_json(&json!({
            "model": a.model,
            "frame": FRAME,
            "fluid": fluid_name,
            "modes": list,
            "damped": damped_json,
            "crossings": crossings,
            "campbell_svg": a.out.as_ref().map(|p| p.display().to_string()),
        }))
    } else {
        let mut s = format!(
            "coordinates in {FRAME}\nmodel No. {} undamped natural frequencies ({fluid_name}):\n",
            a.model
        );
        for m in &modes {
            let _ = writeln!(s, "  {:>8.2} Hz  {}", m.frequency_hz, m.description);
        }
        for (lin, list) in &damped {
            let _ = writeln!(
                s,
                "damped modes of the linearized model, fluid included ({}):\n  {:>8} {:>9} {:>7}  kinetic energy by coordinate (or fluid energy by mount)",
                lin.label(),
                "f_n (Hz)",
                "zeta (%)",
                "fluid"
            );
            for m in list.iter().filter(|m| m.frequency_hz <= MODES_SHOWN_HZ) {
                let _ = writeln!(
                    s,
                    "  {:>8.2} {:>9.1} {:>6.0}%  {}",
                    m.frequency_hz,
                    100.0 * m.damping_ratio,
                    100.0 * m.fluid_energy_share,
                    m.description
                );
            }
        }
        if !crossings.is_empty() {
            let _ = writeln!(s, "engine orders crossing a damped mode within the run-up:");
            for c in &crossings {
                let _ = writeln!(
                    s,
                    "  order {} at {:>6.0} rpm: {:.2} Hz ({}, zeta {:.1} %) {}",
                    c.order,
                    c.rpm,
                    c.frequency_hz,
                    c.linearization.label(),
                    100.0 * c.damping_ratio,
                    c.description
                );
            }
        }
        if let Some(out) = &a.out {
            let _ = writeln!(s, "wrote {}", out.display());
        }
        emit(&s)
    }
}
