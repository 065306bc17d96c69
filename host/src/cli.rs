//! The `hemopt` command line (clap). See the command-line contract in
//! `docs/cli.md`: every subcommand takes `--config FILE` and `--json`; bad input
//! exits with status 2 and a one-line message naming the field.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};
use hemopt_core::hem::DesignRatios;
use hemopt_core::objective::{improvement_percent, Window};
use serde_json::json;

use crate::config::Config;
use crate::error::HemoptError;
use crate::models::{self, ModelKind};
use crate::output::{csv_bytes, write_atomic};

/// hemopt: design hydraulic engine mounts.
#[derive(Debug, Parser)]
#[command(name = "hemopt", version, about, long_about = None)]
pub struct Cli {
    /// TOML file overriding the built-in configuration.
    #[arg(long, global = true, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Print one JSON document on stdout and nothing else.
    #[arg(long, global = true)]
    pub json: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// HEM dynamic stiffness and loss angle versus frequency.
    Dynstiff(DynstiffArgs),
    /// One objective evaluation.
    Objective(ObjectiveArgs),
    /// A time series to CSV.
    Simulate(SimulateArgs),
    /// Configuration.
    Config(ConfigArgs),
    /// Directed Tabu Search over K_r, C_1, I_i, R_i, C_b on one model.
    Optimize(OptimizeArgs),
    /// The paper's studies: Fig. 3, Table I, Fig. 4 and report.md.
    Reproduce(ReproduceArgs),
    /// Studies of single parts of the paper.
    Study(StudyArgs),
    /// DTS on a classical test function.
    DtsBench(DtsBenchArgs),
    /// Natural frequencies of the linearized model No. 1 or 2 (decoupler locked).
    Modes(ModesArgs),
}

/// `hemopt modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Model number: 1 or 2.
    #[arg(long)]
    pub model: u8,
    /// Leave the fluid out (rubber only, as the baseline reference figures).
    #[arg(long)]
    pub rubber_only: bool,
    /// Design ratios K_r,C_1,I_i,R_i,C_b, each in [0.5, 2].
    #[arg(long, default_value = "1,1,1,1,1", allow_hyphen_values = true)]
    pub ratios: String,
}

/// `hemopt optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long)]
    pub model: u8,
    /// Objective evaluations (default: reproduce.budget of the configuration).
    #[arg(long, allow_negative_numbers = true)]
    pub budget: Option<u64>,
    /// Seed (default: reproduce.seed of the configuration).
    #[arg(long, allow_negative_numbers = true)]
    pub seed: Option<u64>,
}

/// `hemopt reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output directory.
    #[arg(long, default_value = "hemopt-out")]
    pub out: PathBuf,
    /// Coarser settings (shorter run-up, smaller budgets, coarser grids).
    #[arg(long)]
    pub quick: bool,
    /// Seed of the optimizations (default: reproduce.seed of the configuration).
    #[arg(long, allow_negative_numbers = true)]
    pub seed: Option<u64>,
}

/// `hemopt study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Which study.
    #[command(subcommand)]
    pub which: StudyKind,
}

/// The studies.
#[derive(Debug, Subcommand)]
pub enum StudyKind {
    /// The parameter study of Fig. 3.
    Params {
        /// Output directory.
        #[arg(long, default_value = "hemopt-out")]
        out: PathBuf,
        /// Coarser speed grid.
        #[arg(long)]
        quick: bool,
    },
}

/// `hemopt dts-bench`.
#[derive(Debug, Args)]
pub struct DtsBenchArgs {
    /// Test function name.
    #[arg(long)]
    pub function: String,
    /// Independent runs.
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    pub runs: usize,
    /// Seed of the first run (run i uses seed + i).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Evaluation budget per run.
    #[arg(long, allow_negative_numbers = true)]
    pub budget: Option<u64>,
}

/// `hemopt dynstiff`.
#[derive(Debug, Args)]
pub struct DynstiffArgs {
    /// Displacement amplitude of the upper end (mm).
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude_mm: f64,
    /// Lowest frequency (Hz).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub fmin: f64,
    /// Highest frequency (Hz).
    #[arg(long, default_value_t = 250.0, allow_hyphen_values = true)]
    pub fmax: f64,
    /// Number of frequencies (log-spaced).
    #[arg(long, default_value_t = 60, allow_negative_numbers = true)]
    pub points: usize,
    /// SVG plot to write (the CSV goes beside it).
    #[arg(long, default_value = "hemopt-out/dynstiff.svg")]
    pub out: PathBuf,
}

/// `hemopt objective`.
#[derive(Debug, Args)]
pub struct ObjectiveArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long)]
    pub model: u8,
    /// Design ratios K_r,C_1,I_i,R_i,C_b, each in [0.5, 2].
    #[arg(long, default_value = "1,1,1,1,1", allow_hyphen_values = true)]
    pub ratios: String,
}

/// `hemopt simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Model number: 1, 2 or 3.
    #[arg(long)]
    pub model: u8,
    /// Constant engine speed (rpm); without it, the configured run-up.
    #[arg(long, conflicts_with = "run_up", allow_hyphen_values = true)]
    pub rpm: Option<f64>,
    /// The configured run-up (the default).
    #[arg(long)]
    pub run_up: bool,
    /// Duration at constant speed (s).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Design ratios K_r,C_1,I_i,R_i,C_b, each in [0.5, 2].
    #[arg(long, default_value = "1,1,1,1,1", allow_hyphen_values = true)]
    pub ratios: String,
    /// CSV file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// `hemopt config`.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// Print the built-in configuration as TOML.
    #[arg(long)]
    pub print_default: bool,
}

fn input(field: &str, message: impl Into<String>) -> HemoptError {
    HemoptError::Input {
        field: field.into(),
        message: message.into(),
    }
}

/// Load the configuration named by `--config`, or the defaults.
pub fn load_config(path: Option<&Path>) -> Result<Config, HemoptError> {
    match path {
        Some(p) => Config::from_file(p),
        None => Ok(Config::default()),
    }
}

fn print_json(v: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(v).unwrap_or_else(|_| "{}".into())
    );
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<(), HemoptError> {
    let cfg = load_config(cli.config.as_deref())?;
    match cli.command {
        Command::Dynstiff(a) => dynstiff(&cfg, &a, cli.json),
        Command::Objective(a) => objective(&cfg, &a, cli.json),
        Command::Simulate(a) => simulate(&cfg, &a, cli.json),
        Command::Optimize(a) => optimize(&cfg, &a, cli.json),
        Command::Reproduce(a) => reproduce(&cfg, &a, cli.json),
        Command::Study(a) => match a.which {
            StudyKind::Params { out, quick } => study_params(&cfg, &out, quick, cli.json),
        },
        Command::DtsBench(a) => dts_bench(&a, cli.json),
        Command::Modes(a) => modes(&cfg, &a, cli.json),
        Command::Config(a) => {
            if !a.print_default {
                return Err(input("config", "nothing to do: use --print-default"));
            }
            let d = Config::default();
            if cli.json {
                print_json(&serde_json::to_value(&d).unwrap_or_default());
            } else {
                print!("{}", d.to_toml());
            }
            Ok(())
        }
    }
}

fn check_range(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, HemoptError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(v)
    } else {
        Err(input(
            field,
            format!("{v} is out of range: allowed ({lo}, {hi}]"),
        ))
    }
}

fn dynstiff(cfg: &Config, a: &DynstiffArgs, json_out: bool) -> Result<(), HemoptError> {
    let amp_mm = check_range("--amplitude-mm", a.amplitude_mm, 0.0, 10.0)?;
    let fmin = check_range("--fmin", a.fmin, 0.0, 1000.0)?;
    let fmax = check_range("--fmax", a.fmax, fmin, 2000.0).map_err(|_| {
        input(
            "--fmax",
            format!("{} must exceed --fmin {fmin} and be at most 2000", a.fmax),
        )
    })?;
    if a.points == 0 || a.points > 2000 {
        return Err(input(
            "--points",
            format!("{} is out of range: allowed [1, 2000]", a.points),
        ));
    }
    let hem = cfg.hem.params()?;
    // Outputs: CSV beside the SVG, each written atomically; the folder is checked
    // before the sweep.
    if let Some(dir) = a.out.parent() {
        if !dir.as_os_str().is_empty() {
            crate::output::ensure_dir(dir)?;
        }
    }
    let freqs = crate::dynstiff::log_frequencies(fmin, fmax, a.points);
    let settings = crate::dynstiff::DynStiffSettings::default();
    let pts = crate::dynstiff::sweep(&hem, amp_mm * 1e-3, &freqs, &settings)
        .map_err(|e| HemoptError::sim(e, &hemopt_core::hem::HEM_STATE_NAMES))?;
    let csv_path = a.out.with_extension("csv");
    let rows: Vec<Vec<f64>> = pts
        .iter()
        .map(|p| {
            vec![
                p.frequency_hz,
                p.stiffness_n_per_m,
                p.loss_angle_deg,
                p.storage_n_per_m,
                p.loss_n_per_m,
            ]
        })
        .collect();
    let bytes = csv_bytes(
        &[
            "frequency_hz",
            "stiffness_n_per_m",
            "loss_angle_deg",
            "storage_n_per_m",
            "loss_n_per_m",
        ],
        &rows,
    )?;
    let title = format!("HEM dynamic stiffness, amplitude {amp_mm} mm");
    let panels = [
        crate::plot::Panel {
            title: title.clone(),
            x_label: "frequency (Hz)".into(),
            y_label: "|K| (kN/m)".into(),
            log_x: true,
            series: vec![crate::plot::Series {
                name: format!("{amp_mm} mm"),
                points: pts
                    .iter()
                    .map(|p| (p.frequency_hz, p.stiffness_n_per_m / 1e3))
                    .collect(),
            }],
        },
        crate::plot::Panel {
            title: "loss angle".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "loss angle (deg)".into(),
            log_x: true,
            series: vec![crate::plot::Series {
                name: format!("{amp_mm} mm"),
                points: pts
                    .iter()
                    .map(|p| (p.frequency_hz, p.loss_angle_deg))
                    .collect(),
            }],
        },
    ];
    crate::plot::write_svg(&a.out, &panels)?;
    write_atomic(&csv_path, &bytes)?;
    if json_out {
        print_json(&json!({
            "amplitude_mm": amp_mm,
            "points": pts,
            "svg": a.out.display().to_string(),
            "csv": csv_path.display().to_string(),
        }));
    } else {
        println!("{title}");
        println!("{:>10} {:>14} {:>10}", "f (Hz)", "|K| (kN/m)", "loss (deg)");
        for p in &pts {
            println!(
                "{:>10.2} {:>14.1} {:>10.2}",
                p.frequency_hz,
                p.stiffness_n_per_m / 1e3,
                p.loss_angle_deg
            );
        }
        println!("wrote {} and {}", a.out.display(), csv_path.display());
    }
    Ok(())
}

fn objective(cfg: &Config, a: &ObjectiveArgs, json_out: bool) -> Result<(), HemoptError> {
    let kind = ModelKind::from_number(a.model)?;
    let design = models::parse_ratios(&a.ratios)?;
    let base = DesignRatios::baseline();
    let (e0, e) = if design == base {
        let e = models::evaluate(cfg, kind, &design)?;
        (e, e)
    } else {
        let (r0, r1) = rayon::join(
            || models::baseline::baseline(cfg, kind),
            || models::evaluate(cfg, kind, &design),
        );
        (r0?, r1?)
    };
    let imp = improvement_percent(e0.objective, e.objective);
    if json_out {
        print_json(&json!({
            "model": kind.number(),
            "ratios": design.values(),
            "objective": e.objective,
            "baseline_objective": e0.objective,
            "improvement_percent": imp,
            "signal": kind.objective_signal(),
            "peak": e.peak,
            "steps": e.stats.steps,
            "rhs_evaluations": e.stats.rhs_evals,
        }));
    } else {
        println!("model No. {}: {}", kind.number(), kind.objective_signal());
        println!("ratios K_r,C_1,I_i,R_i,C_b = {:?}", design.values());
        println!("objective (band-limited mean square) = {:.6e}", e.objective);
        println!(
            "baseline objective                   = {:.6e}",
            e0.objective
        );
        println!("improvement                          = {imp:.3} %");
    }
    Ok(())
}

fn simulate(cfg: &Config, a: &SimulateArgs, json_out: bool) -> Result<(), HemoptError> {
    let kind = ModelKind::from_number(a.model)?;
    let design = models::parse_ratios(&a.ratios)?;
    let (profile, window) = match a.rpm {
        Some(rpm) => {
            let p = hemopt_core::excitation::SpeedProfile::constant(rpm).map_err(|_| {
                input(
                    "--rpm",
                    format!("{rpm} is out of range: allowed (0, 20000]"),
                )
            })?;
            let d = check_range("--duration", a.duration, 0.0, 600.0)?;
            let w = Window::new(
                cfg.objective.sample_rate_hz,
                cfg.objective.cutoff_hz,
                0.0,
                d,
            )
            .map_err(|e| match e.field {
                "objective.t_start" => input(
                    "--duration",
                    format!(
                        "{d} is shorter than one sample: allowed [{}, 600]",
                        1.0 / cfg.objective.sample_rate_hz
                    ),
                ),
                _ => e.into(),
            })?;
            (p, w)
        }
        None => (cfg.run_up.profile()?, cfg.window()?),
    };
    if let Some(dir) = a.out.parent() {
        if !dir.as_os_str().is_empty() {
            crate::output::ensure_dir(dir)?;
        }
    }
    let header = models::series::columns(kind);
    let mut rows = Vec::new();
    models::series::simulate(cfg, kind, &design, profile, &window, |r| {
        rows.push(r.to_vec());
        Ok(())
    })?;
    let bytes = csv_bytes(&header, &rows)?;
    write_atomic(&a.out, &bytes)?;
    if json_out {
        print_json(&json!({
            "model": kind.number(),
            "ratios": design.values(),
            "out": a.out.display().to_string(),
            "samples": rows.len(),
            "columns": header,
        }));
    } else {
        println!("wrote {} samples to {}", rows.len(), a.out.display());
    }
    Ok(())
}

fn progress_wanted(json_out: bool) -> bool {
    use std::io::IsTerminal;
    !json_out && std::io::stderr().is_terminal()
}

fn optimize(cfg: &Config, a: &OptimizeArgs, json_out: bool) -> Result<(), HemoptError> {
    let kind = ModelKind::from_number(a.model)?;
    let budget = a.budget.unwrap_or(cfg.reproduce.budget);
    if budget == 0 || budget > 1_000_000 {
        return Err(input(
            "--budget",
            format!("{budget} is out of range: allowed [1, 1000000]"),
        ));
    }
    let seed = a.seed.unwrap_or(cfg.reproduce.seed);
    let r = crate::study::optimize(cfg, kind, budget, seed, progress_wanted(json_out))?;
    if json_out {
        print_json(&serde_json::to_value(&r).unwrap_or_default());
    } else {
        println!("model No. {}: {}", r.model, kind.objective_signal());
        println!("baseline objective {:.6e}", r.baseline_objective);
        println!(
            "global optimum {:?}: objective {:.6e}, improvement {:.2} %",
            r.global.ratios, r.global.objective, r.global.improvement_percent
        );
        for (k, l) in r.local_optima.iter().enumerate() {
            println!(
                "  optimum {}: {:?} improvement {:.2} %",
                k + 1,
                l.ratios,
                l.improvement_percent
            );
        }
        println!("{} evaluations, stopped: {}", r.evaluations, r.termination);
    }
    Ok(())
}

fn reproduce(cfg: &Config, a: &ReproduceArgs, json_out: bool) -> Result<(), HemoptError> {
    let opts = crate::reproduce::ReproduceOptions {
        quick: a.quick,
        seed: a.seed.unwrap_or(cfg.reproduce.seed),
        progress: progress_wanted(json_out),
    };
    let r = crate::reproduce::reproduce(cfg, &a.out, &opts)?;
    if json_out {
        print_json(&json!({
            "out": a.out.display().to_string(),
            "table1": r.table1,
            "ranking": r.ranking,
            "seed": r.seed,
            "quick": r.quick,
            "seconds": r.seconds,
        }));
    } else {
        println!(
            "wrote Table I, Fig. 3, Fig. 4 and report.md to {} in {:.0} s",
            a.out.display(),
            r.seconds
        );
        for row in &r.table1.rows {
            println!(
                "  model {} {:>2}: {:?} own {:.2} %, in model No. 1 {:.2} %",
                row.model,
                row.point,
                row.ratios,
                row.improvement_own_percent,
                row.improvement_reference_percent
            );
        }
    }
    Ok(())
}

fn study_params(cfg: &Config, out: &Path, quick: bool, json_out: bool) -> Result<(), HemoptError> {
    let cfg = if quick { cfg.quick() } else { cfg.clone() };
    crate::output::ensure_dir(out)?;
    let settings = crate::reproduce::study_settings(&cfg);
    let outcome = crate::study::parameter_study(&cfg, &settings)?;
    let ranking = &outcome.ranking;
    crate::reproduce::write_fig3(out, &outcome.curves, ranking)?;
    if json_out {
        print_json(&json!({
            "out": out.display().to_string(),
            "ranking": ranking,
            "curves": outcome.curves,
            "infeasible": outcome.infeasible,
        }));
    } else {
        for i in &outcome.infeasible {
            println!("left out: {} x{}: {}", i.parameter, i.factor, i.reason);
        }
        println!("parameter ranking (influence on the steady-state peak seat acceleration):");
        for (k, r) in ranking.iter().enumerate() {
            println!("  {:>2}. {:<4} {:.3}", k + 1, r.parameter, r.influence);
        }
        println!(
            "wrote fig3-*.svg, fig3.csv, fig3-ranking.csv to {}",
            out.display()
        );
    }
    Ok(())
}

fn dts_bench(a: &DtsBenchArgs, json_out: bool) -> Result<(), HemoptError> {
    if a.runs == 0 || a.runs > 100_000 {
        return Err(input(
            "--runs",
            format!("{} is out of range: allowed [1, 100000]", a.runs),
        ));
    }
    if let Some(b) = a.budget {
        if b == 0 || b > 10_000_000 {
            return Err(input(
                "--budget",
                format!("{b} is out of range: allowed [1, 10000000]"),
            ));
        }
    }
    let r = crate::dtsbench::run(&a.function, a.runs, a.seed, a.budget)
        .map_err(|e| input("--function", e.to_string()))?;
    if json_out {
        print_json(&serde_json::to_value(&r).unwrap_or_default());
    } else {
        println!("{}", serde_json::to_string_pretty(&r).unwrap_or_default());
    }
    Ok(())
}

fn modes(cfg: &Config, a: &ModesArgs, json_out: bool) -> Result<(), HemoptError> {
    use crate::modes::FluidTreatment;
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
    let design = models::parse_ratios(&a.ratios)?;
    let fluid = if a.rubber_only {
        FluidTreatment::RubberOnly
    } else {
        FluidTreatment::LockedStatic
    };
    let hem = cfg.hem.params()?;
    let modes = crate::modes::modes_with_design(kind, &cfg.vehicle, &hem, &design, fluid)
        .map_err(HemoptError::Vehicle)?;
    if json_out {
        let list: Vec<serde_json::Value> = modes
            .iter()
            .map(|m| json!({"frequency_hz": m.frequency_hz, "description": m.description}))
            .collect();
        print_json(&json!({
            "model": a.model,
            "fluid": if a.rubber_only { "rubber only" } else { "decoupler locked" },
            "modes": list,
        }));
    } else {
        println!(
            "model No. {} natural frequencies ({}):",
            a.model,
            if a.rubber_only {
                "rubber only"
            } else {
                "decoupler locked"
            }
        );
        for m in &modes {
            println!("  {:>8.2} Hz  {}", m.frequency_hz, m.description);
        }
    }
    Ok(())
}
