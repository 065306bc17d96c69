//! `hemopt fit`: the mount's parameters fitted to measured dynamic stiffness,
//! published into one folder as a set with its `manifest.json`: `fit.toml`
//! for `--config` (model No. 3, dynstiff), `vehicle.toml` (models No. 1 and 2),
//! `fit.md`, `fit.csv`, `fit.svg`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{ArgAction, Args};

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::fit::{self, data, FitSettings, RIG_PARAMETERS};
use crate::output::stdout::{emit, emit_json};
use crate::report;
use crate::work;

/// `hemopt fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// CSV of measured dynamic stiffness (give it once per file): columns
    /// frequency_hz, amplitude_mm, stiffness_n_per_m, loss_angle_deg (other
    /// units: docs/fit.md); FILE.csv@A for a file at one amplitude A (mm)
    /// without an amplitude column.
    #[arg(
        long,
        value_name = "FILE.csv",
        required = true,
        action = ArgAction::Append,
        allow_hyphen_values = true
    )]
    pub data: Vec<String>,
    /// The [hem] parameters to fit, comma-separated (default
    /// k_r,c_r,c_1,c_2,i_i,r_i,i_d,r_d; the end-stop constants r_0, x_0, q_0,
    /// p_0, x_1 may be added).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub params: Option<String>,
    /// Starts of the solver: the configuration's values, then seeded draws.
    #[arg(long, default_value_t = 4, allow_hyphen_values = true, value_parser = args::whole)]
    pub starts: u64,
    /// Seed of the starts after the first.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = args::whole)]
    pub seed: u64,
    /// Output directory.
    #[arg(long, default_value = "hemopt-out/fit", allow_hyphen_values = true)]
    pub out: PathBuf,
}

/// The most starts `--starts` takes.
pub const MAX_STARTS: u64 = 100;

/// Run `hemopt fit`.
pub fn run(ctx: &Ctx, a: &FitArgs) -> Result<(), HemoptError> {
    let names = match &a.params {
        Some(list) => fit::parameter_names("--params", list)?,
        None => RIG_PARAMETERS.to_vec(),
    };
    let starts = args::count_in("--starts", a.starts, 1, MAX_STARTS)? as usize;
    let sources = a
        .data
        .iter()
        .map(|t| data::Source::parse(t))
        .collect::<Result<Vec<_>, _>>()?;
    let measured = data::read(&sources)?;
    enough_points(measured.len(), names.len())?;
    // The mount of the configuration is the first start: it must be valid.
    ctx.cfg.hem.params()?;
    let base = ctx.cfg.hem.raw();
    fit::check_start("--params", &base, &names)?;
    let mut settings = FitSettings::new(names);
    settings.starts = starts;
    settings.seed = a.seed;
    settings.progress = ctx.progress();
    let estimate = work::fit(
        measured.len(),
        settings.names.len(),
        starts,
        settings.max_iterations,
        &settings.dynstiff,
    );
    ctx.admit(&estimate)?;
    let command = command_line(a, &settings);
    let inputs = sources.iter().map(|s| s.path.as_path());
    let outputs = ctx.outputs.clone().with_inputs(data::OPTION, inputs);
    let mut stage = outputs.folder("--out", &a.out, &command, &report::fit::names())?;
    let clock = (
        std::time::Instant::now(),
        crate::cpu_time::CpuClock::start(),
    );
    let outcome = fit::fit(&base, &measured, &settings)?;
    let time = report::fit::FitTime {
        seconds: clock.0.elapsed().as_secs_f64(),
        work: super::figures(&estimate, &clock.1),
    };
    let vehicle = fit::vehicle::vehicle_config(&ctx.cfg, &report::fit::fitted_values(&outcome))?;
    let run = report::fit::FitRun {
        files: &a.data,
        command: &command,
        vehicle: &vehicle,
    };
    for (name, bytes) in report::fit::files(&outcome, &base, &run)? {
        stage.write(&name, &bytes)?;
    }
    stage.record_work(time.work);
    stage.publish()?;
    let out = a.out.display().to_string();
    // The weak direction on stderr too, whatever the output's form.
    if let Some(w) = &outcome.weak_direction {
        eprintln!("hemopt: warning: {}", w.warning());
    }
    if ctx.json {
        emit_json(&report::fit::json(&outcome, &out, &time))
    } else {
        emit(&report::fit::text(&outcome, &time, &out))
    }
}

/// More residuals than parameters: two per measured point.
fn enough_points(points: usize, parameters: usize) -> Result<(), HemoptError> {
    if 2 * points > parameters {
        return Ok(());
    }
    Err(args::input(
        data::OPTION,
        format!(
            "{points} measured points give {} residuals for {parameters} parameters: give more points than half the parameters, or fewer --params",
            2 * points
        ),
    ))
}

/// The command line as the manifest and the documents give it.
fn command_line(a: &FitArgs, settings: &FitSettings) -> String {
    let mut c = String::from("hemopt fit");
    for d in &a.data {
        let _ = write!(c, " --data {d}");
    }
    let _ = write!(
        c,
        " --params {} --starts {} --seed {}",
        settings.names.join(","),
        settings.starts,
        settings.seed
    );
    c
}
