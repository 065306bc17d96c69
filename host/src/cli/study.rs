//! `hemopt study params`: the parameter study of Fig. 3; `hemopt study duty`:
//! every duty of the mount at once; `hemopt study fidelity`: the
//! multi-fidelity strategy against plain DTS and the transfer
//! (`docs/multifidelity.md`). Each is published into one folder as a set with
//! its `manifest.json`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, Subcommand};
use serde_json::json;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};
use crate::work;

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
        #[arg(
            long,
            default_value = "hemopt-out/study-params",
            allow_hyphen_values = true
        )]
        out: PathBuf,
        /// Coarser speed grid.
        #[arg(long)]
        quick: bool,
    },
    /// Run-up isolation against idle vibration and road shake (model No. 1): the
    /// Pareto front by the ε-constraint method, the static travel as a constraint.
    Duty {
        /// Output directory.
        #[arg(
            long,
            default_value = "hemopt-out/study-duty",
            allow_hyphen_values = true
        )]
        out: PathBuf,
        /// Two ε levels, small budgets, short runs.
        #[arg(long)]
        quick: bool,
        /// DTS seed, the same for every level (default: reproduce.seed of the
        /// configuration).
        #[arg(long, allow_hyphen_values = true, value_parser = super::args::whole)]
        seed: Option<u64>,
        /// DTS evaluations per ε level (default 150, 24 with --quick).
        #[arg(long, allow_hyphen_values = true, value_parser = super::args::whole)]
        budget: Option<u64>,
    },
    /// Multi-fidelity optimization against plain DTS in model No. 1 and the
    /// transfer from models No. 2 and 3, over several seeds.
    Fidelity {
        /// Output directory.
        #[arg(
            long,
            default_value = "hemopt-out/study-fidelity",
            allow_hyphen_values = true
        )]
        out: PathBuf,
        /// Shorter run-up and smaller budgets (reproduce.quick_*), 2 seeds
        /// unless --seeds says otherwise.
        #[arg(long)]
        quick: bool,
        /// Seeds reproduce.seed, reproduce.seed + 1, …: how many (default 10;
        /// 2 with --quick).
        #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
        seeds: Option<u64>,
        /// What every search minimizes: `paper` or `two-duty` (as `optimize
        /// --objective`).
        #[arg(long, default_value = "paper", allow_hyphen_values = true)]
        objective: String,
    },
}

/// Run `hemopt study`.
pub fn run(ctx: &Ctx, a: &StudyArgs) -> Result<(), HemoptError> {
    match &a.which {
        StudyKind::Params { out, quick } => params(ctx, out, *quick),
        StudyKind::Duty {
            out,
            quick,
            seed,
            budget,
        } => duty(ctx, out, *quick, *seed, *budget),
        StudyKind::Fidelity {
            out,
            quick,
            seeds,
            objective,
        } => fidelity(ctx, out, *quick, *seeds, objective),
    }
}

fn fidelity(
    ctx: &Ctx,
    out: &std::path::Path,
    quick: bool,
    seeds: Option<u64>,
    objective: &str,
) -> Result<(), HemoptError> {
    let objective = crate::study::ObjectiveKind::parse("--objective", objective)?;
    let cfg = if quick {
        ctx.cfg.quick()
    } else {
        ctx.cfg.clone()
    };
    let default = if quick { 2 } else { 10 };
    let seeds = args::count_in("--seeds", seeds.unwrap_or(default), 1, 1000)?;
    ctx.admit(&work::fidelity_study(&cfg, seeds, objective)?)?;
    let command = format!(
        "hemopt study fidelity{} --seeds {seeds} --objective {}",
        if quick { " --quick" } else { "" },
        objective.name()
    );
    let mut stage =
        ctx.outputs
            .folder("--out", out, &command, &crate::report::fidelity::names())?;
    let settings = crate::study::fidelity::compare::FidelityStudySettings {
        objective,
        seeds,
        first_seed: cfg.reproduce.seed,
        progress: ctx.progress(),
    };
    let study = crate::study::fidelity::compare::fidelity_study(&cfg, &settings).map_err(|e| {
        e.in_run(
            format!(
                "multi-fidelity study (models No. 1, 2 and 3, the {} objective)",
                objective.name()
            ),
            crate::study::run_up_at(&cfg),
            crate::reproduce::hint(&cfg),
        )
    })?;
    for (name, bytes) in crate::report::fidelity::files(&study, &command)? {
        stage.write(&name, &bytes)?;
    }
    stage.publish()?;
    if ctx.json {
        emit_json(&json!({
            "out": out.display().to_string(),
            "rows": study.rows,
            "seeds": study.seeds,
        }))
    } else {
        let mut s =
            String::from("strategy        model  mean improvement (%)  worst (%)  mean CPU (s)\n");
        for r in &study.rows {
            let _ = writeln!(
                s,
                "{:<15} {:>5}  {:>20.2}  {:>9.2}  {:>12.1}",
                r.strategy,
                r.model,
                r.mean_improvement_percent,
                r.worst_improvement_percent,
                r.mean_cpu_s
            );
        }
        let _ = writeln!(
            s,
            "wrote fidelity.json, fidelity.csv, fidelity.svg and fidelity.md to {}",
            out.display()
        );
        emit(&s)
    }
}

fn params(ctx: &Ctx, out: &std::path::Path, quick: bool) -> Result<(), HemoptError> {
    let cfg = if quick {
        ctx.cfg.quick()
    } else {
        ctx.cfg.clone()
    };
    ctx.admit(&work::parameter_study(&cfg)?)?;
    let command = format!("hemopt study params{}", if quick { " --quick" } else { "" });
    let mut stage = ctx
        .outputs
        .folder("--out", out, &command, &crate::report::fig3::names())?;
    let mut settings = crate::reproduce::study_settings(&cfg);
    settings.progress = ctx.progress();
    let outcome = crate::study::parameter_study(&cfg, &settings).map_err(|e| {
        e.in_run(
            "parameter study of Fig. 3 (model No. 1 at constant speeds)".into(),
            None,
            crate::reproduce::hint(&cfg),
        )
    })?;
    for (name, bytes) in crate::report::fig3::files(&outcome.curves, &outcome.ranking)? {
        stage.write(&name, &bytes)?;
    }
    stage.publish()?;
    let ranking = &outcome.ranking;
    if ctx.json {
        emit_json(&json!({
            "out": out.display().to_string(),
            "ranking": ranking,
            "curves": outcome.curves,
            "infeasible": outcome.infeasible,
        }))
    } else {
        let mut s = String::new();
        for i in &outcome.infeasible {
            let _ = writeln!(s, "left out: {} x{}: {}", i.parameter, i.factor, i.reason);
        }
        let _ = writeln!(
            s,
            "parameter ranking (influence on the steady-state peak seat acceleration):"
        );
        for (k, r) in ranking.iter().enumerate() {
            let _ = writeln!(s, "  {:>2}. {:<4} {:.3}", k + 1, r.parameter, r.influence);
        }
        let _ = writeln!(
            s,
            "wrote fig3-*.svg, fig3.csv, fig3-ranking.csv to {}",
            out.display()
        );
        emit(&s)
    }
}

fn duty(
    ctx: &Ctx,
    out: &std::path::Path,
    quick: bool,
    seed: Option<u64>,
    budget: Option<u64>,
) -> Result<(), HemoptError> {
    use crate::study::duty::{duty_study, quick_config, DutySettings};
    let cfg = if quick {
        quick_config(&ctx.cfg)
    } else {
        ctx.cfg.clone()
    };
    let seed = seed.unwrap_or(cfg.reproduce.seed);
    let mut settings = if quick {
        DutySettings::quick(seed)
    } else {
        DutySettings::full(seed)
    };
    if let Some(b) = budget {
        settings.budget = super::args::count_in("--budget", b, 1, 1_000_000)?;
    }
    let searches = settings.levels.len() + 2 * crate::study::duty_models::PROBLEMS.len();
    let runs = (searches as u64 * settings.budget) as f64;
    ctx.admit(&work::duty_study(&cfg, &settings)?)?;
    let mut command = format!("hemopt study duty --seed {seed}");
    if quick {
        command.push_str(" --quick");
    }
    if let Some(b) = budget {
        let _ = write!(command, " --budget {b}");
    }
    let mut stage = ctx
        .outputs
        .folder("--out", out, &command, &crate::report::duty::names())?;
    let bar = ctx
        .progress()
        .count("duty study (models No. 1, 2, 3)", runs as u64, "designs");
    let study = duty_study(&cfg, &settings, &bar).map_err(|e| {
        e.in_run(
            "duty study (run-up, idle, road)".into(),
            None,
            crate::reproduce::hint(&cfg),
        )
    })?;
    drop(bar);
    let freqs = crate::dynstiff::log_frequencies(1.0, 200.0, if quick { 12 } else { 40 });
    let curves = crate::study::duty::stiffness_curves(&cfg, &study, &[0.1, 1.0], &freqs)?;
    let space = cfg.design_space()?;
    for (name, bytes) in crate::report::duty::files(&cfg, &space, &study, &curves, &command)? {
        stage.write(&name, &bytes)?;
    }
    stage.publish()?;
    let row = |i: Option<usize>| {
        i.and_then(|i| study.designs.get(i)).map(|d| {
            let [r, i, o] = d.improvements_percent();
            json!({"ratios": d.ratios, "runup_improvement_percent": r,
                   "idle_improvement_percent": i, "road_improvement_percent": o,
                   "static_deflection_mm": d.static_deflection_mm})
        })
    };
    if ctx.json {
        emit_json(&json!({
            "out": out.display().to_string(),
            "baseline": study.baseline,
            "knee": row(study.knee),
            "paper": row(study.paper),
            "front": study.front.iter().map(|&i| row(Some(i))).collect::<Vec<_>>(),
            "sub_problems": study.sub_problems,
            "simulated": study.simulated,
            "models": study.models,
        }))
    } else {
        let mut s = String::new();
        let line = |s: &mut String, name: &str, i: Option<usize>| {
            if let Some(d) = i.and_then(|i| study.designs.get(i)) {
                let [r, i, o] = d.improvements_percent();
                let _ =
                    writeln!(
                    s,
                    "{name:<28} run-up {r:>6.1} %  idle {i:>6.1} %  road {o:>6.1} %  (ratios {})",
                    d.ratios.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>().join(", ")
                );
            }
        };
        line(&mut s, "paper-style optimum:", study.paper);
        line(&mut s, "knee of the front:", study.knee);
        for r in &study.models {
            if r.model == 1 {
                continue;
            }
            let _ = writeln!(
                s,
                "model No. {} on the {} problem {}",
                r.model,
                r.problem,
                crate::report::duty_models::verdict(r)
            );
        }
        let _ = writeln!(
            s,
            "{} designs on the front of {} simulated in model No. 1; wrote {} to {}",
            study.front.len(),
            study.simulated,
            crate::report::duty::names().join(", "),
            out.display()
        );
        emit(&s)
    }
}
