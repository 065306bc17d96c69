//! `hemopt simulate`: a time series of one model into a CSV file, streamed row
//! by row ([`RowSink`](crate::output::RowSink)) and published when complete.

use clap::Args;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::objective::Window;
use serde_json::json;

use super::{args, work, Ctx};
use crate::error::{bound, design_context, num, HemoptError, SpeedAt};
use crate::models;
use crate::output::stdout::{emit, emit_json};

/// `hemopt simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long, allow_hyphen_values = true)]
    pub model: i64,
    /// Constant engine speed (rpm); without it, the configured run-up.
    #[arg(long, conflicts_with = "run_up", allow_hyphen_values = true)]
    pub rpm: Option<f64>,
    /// The configured run-up (the default).
    #[arg(long)]
    pub run_up: bool,
    /// Duration at constant speed (s), with --rpm only (default 1).
    #[arg(long, conflicts_with = "run_up", allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// Design ratios in the order of `[design] variables` (default
    /// K_r,C_1,I_i,R_i,C_b, each in [0.5, 2]); default: the baseline, all 1.
    #[arg(long, allow_hyphen_values = true)]
    pub ratios: Option<String>,
    /// A duty of model No. 1 instead of the run-up: idle, road or idle+road
    /// (the `[idle]` and `[road]` tables; runup is the run-up).
    #[arg(long, conflicts_with_all = ["rpm", "run_up", "duration"], allow_hyphen_values = true)]
    pub duty: Option<String>,
    /// CSV file to write.
    #[arg(long, allow_hyphen_values = true)]
    pub out: std::path::PathBuf,
}

/// The longest simulation at constant speed (s).
pub const MAX_DURATION_S: f64 = 600.0;

/// Run `hemopt simulate`.
pub fn run(ctx: &Ctx, a: &SimulateArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let kind = args::model(a.model)?;
    crate::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    let design = match &a.ratios {
        Some(text) => space.parse("--ratios", text)?,
        None => space.baseline(),
    };
    let duty = duty_of(a.duty.as_deref(), kind)?;
    if duty != crate::models::duty::Duty::RunUp {
        return duty_series(ctx, a, duty, &space, &design);
    }
    let (profile, window) = match a.rpm {
        Some(rpm) => {
            let p = SpeedProfile::constant(rpm).map_err(|_| {
                args::input(
                    "--rpm",
                    format!("{} is out of range: allowed (0, 20000]", num(rpm)),
                )
            })?;
            let d =
                args::open_closed("--duration", a.duration.unwrap_or(1.0), 0.0, MAX_DURATION_S)?;
            let w = Window::new(
                cfg.objective.sample_rate_hz,
                cfg.objective.cutoff_hz,
                0.0,
                d,
            )
            .map_err(|e| match e.field {
                "objective.t_start" => args::input(
                    "--duration",
                    format!(
                        "{} is shorter than one sample: allowed [{}, {}]",
                        num(d),
                        bound(1.0 / cfg.objective.sample_rate_hz),
                        num(MAX_DURATION_S)
                    ),
                ),
                _ => e.into(),
            })?;
            (p, w)
        }
        None => {
            if let Some(d) = a.duration {
                return Err(args::input(
                    "--duration",
                    format!(
                        "{} s is a duration at constant speed and needs --rpm; the run-up lasts run_up.t_settle_s + run_up.t_ramp_s = {} s",
                        num(d),
                        num(work::run_up_seconds(cfg))
                    ),
                ));
            }
            (cfg.run_up.profile()?, cfg.window()?)
        }
    };
    let seconds = window.t_end();
    let w = work::simulations(
        cfg,
        kind,
        1.0,
        seconds,
        "shorten the run or change that setting",
    );
    ctx.admit(&w)?;
    let mut sink = ctx.outputs.rows("--out", &a.out)?;
    let fail = |e: HemoptError| {
        e.in_run(
            format!(
                "model No. {}, {}",
                kind.number(),
                design_context(&space, &design.ratios())
            ),
            Some(SpeedAt(profile)),
            crate::reproduce::hint(cfg),
        )
    };
    // Rows go to the file as they are computed (every model streams).
    let header = models::series::columns(kind);
    sink.header(&header)?;
    models::series::simulate(cfg, kind, &design, profile, &window, |r| sink.push(r))
        .map_err(fail)?;
    let rows = sink.finish()?;
    if ctx.json {
        emit_json(&json!({
            "model": kind.number(),
            "ratios": design.ratios(),
            "out": a.out.display().to_string(),
            "samples": rows,
            "columns": header,
        }))
    } else {
        emit(&format!("wrote {rows} samples to {}\n", a.out.display()))
    }
}

/// `hemopt simulate --model 1 --duty …`: the duty's time series.
fn duty_series(
    ctx: &Ctx,
    a: &SimulateArgs,
    duty: crate::models::duty::Duty,
    space: &crate::config::DesignSpace,
    design: &crate::config::DesignPoint,
) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let plan = super::duty::admitted_plan(ctx, duty, 1.0)?;
    let mut sink = ctx.outputs.rows("--out", &a.out)?;
    let header = models::duty::DUTY_COLUMNS.to_vec();
    sink.header(&header)?;
    let (_, e) = models::duty::simulate_duty(cfg, &plan, design, |r| sink.push(r))
        .map_err(|e| super::duty::in_run(cfg, &plan, space, design, e))?;
    let rows = sink.finish()?;
    let m = e.measures;
    if ctx.json {
        emit_json(&json!({
            "model": 1,
            "duty": duty.name(),
            "ratios": design.ratios(),
            "out": a.out.display().to_string(),
            "samples": rows,
            "columns": header,
            "seat_wk_rms_m_s2": m.seat_wk_rms_m_s2,
        }))
    } else {
        emit(&format!(
            "wrote {rows} samples of duty {} to {} (seat W_k RMS {:.4e} m/s^2)\n",
            duty.name(),
            a.out.display(),
            m.seat_wk_rms_m_s2
        ))
    }
}

/// The duty `--duty` names (the run-up without it); the time series of a duty
/// other than the run-up needs model No. 1.
fn duty_of(
    text: Option<&str>,
    kind: crate::models::ModelKind,
) -> Result<crate::models::duty::Duty, HemoptError> {
    let duty = match text {
        Some(t) => crate::models::duty::Duty::parse("--duty", t)?,
        None => crate::models::duty::Duty::RunUp,
    };
    if duty != crate::models::duty::Duty::RunUp && kind != crate::models::ModelKind::Full {
        return Err(super::args::input(
            "--duty",
            format!(
                "the {} time series needs --model 1 (the vehicle on its road, with a driver's seat); `hemopt objective --model {} --duty {}` measures model No. {} under it",
                duty.name(),
                kind.number(),
                duty.name(),
                kind.number()
            ),
        ));
    }
    Ok(duty)
}
