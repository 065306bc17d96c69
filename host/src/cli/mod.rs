//! The `hemopt` command line (clap): one file per command, each parsing its
//! arguments, calling the domain and rendering the answer.
//!
//! The grammar, for every command (the reference is `docs/cli.md`; the firm
//! contract is the command-line table of the shared architecture,
//! `../shared/design/architecture.md`):
//!
//! - `--config FILE` (once) puts a TOML file over the built-in configuration;
//!   `--json` prints one JSON document on standard output and nothing else,
//!   without it a table for people;
//! - bad input is exit status 2 with one line on standard error naming the
//!   option or field and what is allowed; a failed computation is exit status 1
//!   in the user's terms (model, design, time, engine speed); a closed standard
//!   output is exit status 141, quietly;
//! - outputs are checked and locked before the work, staged beside their
//!   destination and published whole at the end; an input, a file hemopt did
//!   not write or a write-protected one is never replaced without `--force`
//!   (an input not even then) ([`crate::output`]);
//! - the work of a run is estimated before it starts and refused beyond
//!   `--work-limit` ([`limit`], the estimate from `crate::work`).

pub mod args;
mod config_cmd;
mod dts_bench;
mod dynstiff;
mod fit;
mod fmu;
pub mod limit;
mod modes;
mod objective;
mod optimize;
mod reproduce;
mod simulate;
mod study;

use std::path::{Path, PathBuf};

use clap::{ArgAction, Parser, Subcommand};

use crate::config::Config;
use crate::error::HemoptError;

/// hemopt: design hydraulic engine mounts.
#[derive(Debug, Parser)]
#[command(name = "hemopt", version, about, long_about = None, subcommand_required = true)]
pub struct Cli {
    /// TOML file overriding the built-in configuration (give it once).
    #[arg(
        long,
        global = true,
        value_name = "FILE",
        action = ArgAction::Append,
        allow_hyphen_values = true
    )]
    pub config: Vec<PathBuf>,
    /// Print one JSON document on stdout and nothing else.
    #[arg(long, global = true)]
    pub json: bool,
    /// Ceiling of a run's estimated work, in CPU-hours of the reference machine
    /// (default 1); a run estimated above it is refused before it starts.
    #[arg(
        long,
        global = true,
        value_name = "CPU_HOURS",
        allow_hyphen_values = true
    )]
    pub work_limit: Option<f64>,
    /// Replace existing files hemopt did not write, and write-protected ones
    /// (never an input of the run).
    #[arg(long, global = true)]
    pub force: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// HEM dynamic stiffness and loss angle versus frequency.
    Dynstiff(dynstiff::DynstiffArgs),
    /// One objective evaluation.
    Objective(objective::ObjectiveArgs),
    /// A time series to CSV.
    Simulate(simulate::SimulateArgs),
    /// Configuration.
    Config(config_cmd::ConfigArgs),
    /// Directed Tabu Search over K_r, C_1, I_i, R_i, C_b on one model.
    Optimize(optimize::OptimizeArgs),
    /// The paper's studies: Fig. 3, Table I, Fig. 4 and report.md.
    Reproduce(reproduce::ReproduceArgs),
    /// Studies of single parts of the paper.
    Study(study::StudyArgs),
    /// DTS on a classical test function.
    DtsBench(dts_bench::DtsBenchArgs),
    /// Natural frequencies of the linearized model No. 1 or 2 (decoupler locked).
    Modes(modes::ModesArgs),
    /// Mount parameters fitted to measured dynamic stiffness (CSV).
    Fit(fit::FitArgs),
    /// The configured mount as an FMI 2.0 FMU (Model Exchange and Co-Simulation).
    Fmu(fmu::FmuArgs),
}

/// What every command gets: the configuration, the output mode, the ceiling.
#[derive(Debug)]
pub struct Ctx {
    /// The configuration (defaults with `--config` over them).
    pub cfg: Config,
    /// `--json`.
    pub json: bool,
    /// The work ceiling.
    pub limit: limit::WorkLimit,
    /// What the run's outputs may replace (`--force`, the inputs); every
    /// output is opened through it.
    pub outputs: crate::output::Policy,
}

impl Ctx {
    /// The run's progress display: bars on a terminal's standard error, not
    /// under `--json` ([`crate::progress::wanted`]).
    pub fn progress(&self) -> crate::progress::Progress {
        crate::progress::Progress::for_run(self.json)
    }
    /// Refuse `w` beyond the ceiling; say it on a terminal when it is long.
    pub fn admit(&self, w: &crate::work::Work) -> Result<(), HemoptError> {
        self.limit.check(w)?;
        limit::start_watchdog(w);
        if crate::progress::wanted(self.json) && w.cpu_seconds > 10.0 {
            crate::output::stdout::note(&format!("estimated work: {}", w.describe()));
        }
        Ok(())
    }
}

/// The estimate `w` beside the CPU time `clock` has counted.
pub(crate) fn figures(
    w: &crate::work::Work,
    clock: &crate::cpu_time::CpuClock,
) -> crate::cpu_time::WorkFigures {
    crate::cpu_time::WorkFigures {
        estimated_cpu_s: w.cpu_seconds,
        cpu_s: clock.seconds(),
    }
}

/// Publish a study's folder: `files` into `stage` with the run's `work` in its
/// manifest, then `summary` on standard output (as JSON under `--json`, else
/// its `text`).
pub(crate) fn publish<T: serde::Serialize>(
    ctx: &Ctx,
    mut stage: crate::output::Stage,
    files: crate::report::FileSet,
    work: crate::cpu_time::WorkFigures,
    summary: &T,
    text: impl FnOnce(&T) -> String,
) -> Result<(), HemoptError> {
    for (name, bytes) in files {
        stage.write(&name, &bytes)?;
    }
    stage.record_work(work);
    stage.publish()?;
    if ctx.json {
        crate::output::stdout::emit_json(summary)
    } else {
        crate::output::stdout::emit(&text(summary))
    }
}

/// Load the configuration named by `--config`, or the defaults.
pub fn load_config(path: Option<&Path>) -> Result<Config, HemoptError> {
    match path {
        Some(p) => Config::from_file(p),
        None => Ok(Config::default()),
    }
}

/// A global option that takes a value (`--config`, `--work-limit`) given more
/// than once in `args` (the command line without the program name): clap keeps
/// only the last of one given before and after the command, so the occurrences
/// are counted here and a repetition refused.
pub fn repeated_global(args: &[String]) -> Option<HemoptError> {
    for name in ["--config", "--work-limit"] {
        let prefix = format!("{name}=");
        let given = args
            .iter()
            .take_while(|a| a.as_str() != "--")
            .filter(|a| a.as_str() == name || a.starts_with(&prefix))
            .count();
        if given > 1 {
            let what = if name == "--config" {
                "give one configuration file (put what you need from both into one)"
            } else {
                "give it once"
            };
            return Some(HemoptError::Input {
                field: name.into(),
                message: format!("given {given} times: {what}"),
            });
        }
    }
    None
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<(), HemoptError> {
    let path = match cli.config.as_slice() {
        [] => None,
        [one] => Some(one.as_path()),
        many => {
            let names: Vec<String> = many.iter().map(|p| p.display().to_string()).collect();
            return Err(HemoptError::Input {
                field: "--config".into(),
                message: format!(
                    "given {} times ({}): give one configuration file",
                    many.len(),
                    names.join(", ")
                ),
            });
        }
    };
    let ctx = Ctx {
        cfg: load_config(path)?,
        json: cli.json,
        limit: limit::WorkLimit::from_option(cli.work_limit)?,
        outputs: match path {
            Some(p) => crate::output::Policy::new(cli.force).with_input("--config", p),
            None => crate::output::Policy::new(cli.force),
        },
    };
    match cli.command {
        Command::Dynstiff(a) => dynstiff::run(&ctx, &a),
        Command::Objective(a) => objective::run(&ctx, &a),
        Command::Simulate(a) => simulate::run(&ctx, &a),
        Command::Optimize(a) => optimize::run(&ctx, &a),
        Command::Reproduce(a) => reproduce::run(&ctx, &a),
        Command::Study(a) => study::run(&ctx, &a),
        Command::DtsBench(a) => dts_bench::run(&ctx, &a),
        Command::Modes(a) => modes::run(&ctx, &a),
        Command::Fit(a) => fit::run(&ctx, &a),
        Command::Fmu(a) => fmu::run(&ctx, &a),
        Command::Config(a) => config_cmd::run(&ctx, &a),
    }
}

/// The one-line usage for a missing command: the commands there are.
pub fn usage_line(path: &[&str]) -> String {
    use clap::CommandFactory;
    let mut cmd = Cli::command();
    for name in path {
        match cmd.find_subcommand(name) {
            Some(c) => cmd = c.clone(),
            None => break,
        }
    }
    let subs: Vec<String> = cmd
        .get_subcommands()
        .filter(|c| c.get_name() != "help")
        .map(|c| c.get_name().to_string())
        .collect();
    let full = if path.is_empty() {
        "hemopt".to_string()
    } else {
        format!("hemopt {}", path.join(" "))
    };
    let what = if path.is_empty() {
        "a command is required".to_string()
    } else {
        format!("{}: a subcommand is required", path.join(" "))
    };
    format!(
        "{what}: one of {}; usage: {full} <COMMAND> [OPTIONS] [--config FILE] [--json]; `{full} --help` tells more",
        subs.join(", ")
    )
}
