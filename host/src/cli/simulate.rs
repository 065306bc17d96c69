//! `hemopt simulate`: a time series of one model into a CSV file, streamed row
//! by row ([`RowSink`](crate::output::RowSink)) and published when complete:
//! the run-up, a run at a constant speed, or a low-speed duty
//! (`crate::scenario`).

use clap::Args;

use super::{args, Ctx};
use crate::error::{num, HemoptError, SpeedAt};
use crate::models::{self, base, sample};
use crate::output::stdout::{emit, emit_json};
use crate::report::simulation::{self, Simulated};
use crate::scenario::{Duty, Scenario};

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
    /// A low-speed duty instead of the run-up: idle, road or idle+road (the
    /// `[idle]` and `[road]` tables; runup is the run-up). Models No. 2 and
    /// No. 3 feel the road through their base, model No. 1's body on it.
    #[arg(long, conflicts_with_all = ["rpm", "run_up", "duration"], allow_hyphen_values = true)]
    pub duty: Option<String>,
    /// CSV file to write.
    #[arg(long, allow_hyphen_values = true)]
    pub out: std::path::PathBuf,
}

/// The scenario the options ask for.
fn scenario(ctx: &Ctx, a: &SimulateArgs) -> Result<Scenario, HemoptError> {
    let cfg = &ctx.cfg;
    if let Some(t) = a.duty.as_deref() {
        return Scenario::new(cfg, Duty::parse("--duty", t)?);
    }
    let Some(rpm) = a.rpm else {
        if let Some(d) = a.duration {
            let run_up = Scenario::run_up(cfg)?;
            return Err(args::input(
                "--duration",
                format!(
                    "{} s is a duration at constant speed and needs --rpm; the run-up lasts run_up.t_settle_s + run_up.t_ramp_s = {} s",
                    num(d),
                    num(run_up.seconds())
                ),
            ));
        }
        return Scenario::run_up(cfg);
    };
    Scenario::at_speed(cfg, rpm, a.duration.unwrap_or(1.0), ("--rpm", "--duration"))
}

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
    let scenario = scenario(ctx, a)?;
    ctx.admit(&crate::work::series(cfg, kind, &scenario))?;
    let mut sink = ctx.outputs.rows("--out", &a.out)?;
    let name = scenario.name();
    let at = scenario.engine_on().then_some(SpeedAt(*scenario.profile()));
    let fail = |e: HemoptError| {
        let run = format!(
            "model No. {}, {name}, {}",
            kind.number(),
            space.context(&design.ratios())
        );
        e.in_run(run, at, crate::study::hint(cfg))
    };
    let scenario = if kind.feels_road_through_base() {
        base::with_body(cfg, scenario).map_err(fail)?
    } else {
        scenario
    };
    // Rows go to the file as they are computed.
    let on_road = scenario.road().is_some();
    let columns = sample::columns(kind, on_road);
    sink.header(&columns)?;
    let m = models::stream(cfg, kind, &design, &scenario, |s| {
        sink.push(&sample::row(kind, on_road, s))
    })
    .map_err(fail)?;
    let done = Simulated {
        model: kind.number(),
        scenario: scenario.name().to_string(),
        ratios: design.ratios(),
        out: a.out.display().to_string(),
        samples: sink.finish()?,
        columns,
        signal_wk_rms: m.wk_rms,
        signal_unit: kind.signal_unit(),
    };
    if ctx.json {
        emit_json(&done)
    } else {
        emit(&simulation::text(&done))
    }
}
