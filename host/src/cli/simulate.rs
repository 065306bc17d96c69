//! `hemopt simulate`: a time series of one model into a CSV file, streamed row
//! by row ([`RowSink`]) and published when complete.

use clap::Args;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::objective::Window;
use hemopt_core::single::{SINGLE_STATES, SINGLE_STATE_NAMES};
use serde_json::json;

use super::{args, work, Ctx};
use crate::error::{bound, design_context, num, HemoptError, SpeedAt};
use crate::models::{self, ModelKind};
use crate::output::stdout::{emit, emit_json};
use crate::output::RowSink;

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
    /// Design ratios K_r,C_1,I_i,R_i,C_b, each in [0.5, 2].
    #[arg(long, default_value = "1,1,1,1,1", allow_hyphen_values = true)]
    pub ratios: String,
    /// CSV file to write.
    #[arg(long, allow_hyphen_values = true)]
    pub out: std::path::PathBuf,
}

/// The longest simulation at constant speed (s).
pub const MAX_DURATION_S: f64 = 600.0;

/// The most values models No. 1 and 2 may hold in memory before writing
/// (`wiring::simulate_vehicle` returns every row; 2.5e8 values are 2 GB).
const MAX_HELD_VALUES: f64 = 2.5e8;

/// Run `hemopt simulate`.
pub fn run(ctx: &Ctx, a: &SimulateArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let kind = args::model(a.model)?;
    let design = models::parse_ratios(&a.ratios)?;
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
    let seconds = window.t_end;
    let samples = window.n_samples() as f64 + 1.0;
    let w = work::simulations(
        cfg,
        kind,
        1.0,
        seconds,
        "shorten the run or change that setting",
    );
    ctx.admit(&w)?;
    let columns = match kind {
        ModelKind::Single => 4 + SINGLE_STATES,
        ModelKind::Powertrain => crate::wiring::POWERTRAIN_COLUMNS.len(),
        ModelKind::Full => crate::wiring::FULL_COLUMNS.len(),
    };
    if kind != ModelKind::Single && samples * columns as f64 > MAX_HELD_VALUES {
        return Err(args::input(
            "--duration",
            format!(
                "{} samples of model No. {} would be held in memory before writing ({} GB): shorten the run or lower objective.sample_rate_hz",
                num(samples),
                kind.number(),
                bound(samples * columns as f64 * 8e-9)
            ),
        ));
    }
    let mut sink = RowSink::open("--out", &a.out)?;
    let fail = |e: HemoptError| {
        e.in_run(
            format!(
                "model No. {}, {}",
                kind.number(),
                design_context(&design.values())
            ),
            Some(SpeedAt(profile)),
            crate::reproduce::hint(cfg),
        )
    };
    let header: Vec<&str> = match kind {
        ModelKind::Single => {
            let m = models::single_model(cfg, &design, profile)?;
            let atol = m.atol(models::X_REF, cfg.integrator.atol_frac);
            let integ = models::AnyIntegrator::<SINGLE_STATES>::from_config(cfg, atol);
            let mut h = vec!["t_s", "rpm", "excitation_n", "transmitted_force_n"];
            h.extend(SINGLE_STATE_NAMES);
            sink.header(&h)?;
            // Rows go to the file as they are computed; the first write error
            // stops the writing and is reported after the run.
            let mut failed: Option<HemoptError> = None;
            let mut row = Vec::with_capacity(h.len());
            models::run_samples(&m, integ, &window, &SINGLE_STATE_NAMES, |t, y| {
                if failed.is_some() {
                    return;
                }
                row.clear();
                row.extend([t, profile.rpm(t), m.force(t), m.transmitted_force(y)]);
                row.extend_from_slice(y);
                if let Err(e) = sink.push(&row) {
                    failed = Some(e);
                }
            })
            .map_err(fail)?;
            if let Some(e) = failed {
                return Err(e);
            }
            h
        }
        ModelKind::Powertrain | ModelKind::Full => {
            // The adapter until `simulate_vehicle` streams: its rows, one at a time.
            let (h, rows) = crate::wiring::simulate_vehicle(cfg, kind, &design, profile, &window)
                .map_err(fail)?;
            sink.header(&h)?;
            for r in &rows {
                sink.push(r)?;
            }
            h
        }
    };
    let rows = sink.finish()?;
    if ctx.json {
        emit_json(&json!({
            "model": kind.number(),
            "ratios": design.values(),
            "out": a.out.display().to_string(),
            "samples": rows,
            "columns": header,
        }))
    } else {
        emit(&format!("wrote {rows} samples to {}\n", a.out.display()))
    }
}
