//! `hemopt study params`: the parameter study of Fig. 3; `hemopt study duty`:
//! every duty of the mount at once; `hemopt study fidelity`: the
//! multi-fidelity strategy against plain DTS and the transfer
//! (`docs/multifidelity.md`); `hemopt study switchable`: the switchable mount
//! against the best passive one. Each is published into one folder as a set with
//! its `manifest.json`.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::{args, Ctx};
use crate::cpu_time::CpuClock;
use crate::error::HemoptError;
use crate::report::studies::{DutySummary, FidelitySummary, ParamsSummary};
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
    /// The switchable mount (a second inertia track opened at idle by a valve
    /// on engine speed) against the best passive two-duty design, in model No. 1.
    Switchable {
        /// Output directory.
        #[arg(
            long,
            default_value = "hemopt-out/study-switchable",
            allow_hyphen_values = true
        )]
        out: PathBuf,
        /// Small budgets, short runs.
        #[arg(long)]
        quick: bool,
        /// DTS seed of both searches (default: reproduce.seed of the
        /// configuration).
        #[arg(long, allow_hyphen_values = true, value_parser = super::args::whole)]
        seed: Option<u64>,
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
        StudyKind::Switchable { out, quick, seed } => switchable(ctx, out, *quick, *seed),
    }
}

fn fidelity(
    ctx: &Ctx,
    out: &std::path::Path,
    quick: bool,
    seeds: Option<u64>,
    objective: &str,
) -> Result<(), HemoptError> {
    use crate::study::fidelity::compare::{fidelity_study, FidelityStudySettings};
    let objective = crate::study::ObjectiveKind::parse("--objective", objective)?;
    let cfg = ctx.cfg.quick_if(quick)?;
    let default = if quick { 2 } else { 10 };
    let seeds = args::count_in("--seeds", seeds.unwrap_or(default), 1, 1000)?;
    let w = work::fidelity_study(&cfg, seeds, objective)?;
    ctx.admit(&w)?;
    let clock = CpuClock::start();
    let command = format!(
        "hemopt study fidelity{} --seeds {seeds} --objective {}",
        if quick { " --quick" } else { "" },
        objective.name()
    );
    let stage = ctx
        .outputs
        .folder("--out", out, &command, &crate::report::fidelity::names())?;
    let settings = FidelityStudySettings {
        objective,
        seeds,
        first_seed: cfg.reproduce.seed,
        progress: ctx.progress(),
    };
    let study = fidelity_study(&cfg, &settings).map_err(|e| {
        e.in_run(
            format!(
                "multi-fidelity study (models No. 1, 2 and 3, the {} objective)",
                objective.name()
            ),
            crate::study::run_up_at(&cfg),
            crate::study::hint(&cfg),
        )
    })?;
    let files = crate::report::fidelity::files(&study, &command)?;
    let work = super::figures(&w, &clock);
    let summary = FidelitySummary::of(&study, out, work);
    super::publish(ctx, stage, files, work, &summary, FidelitySummary::text)
}

fn params(ctx: &Ctx, out: &std::path::Path, quick: bool) -> Result<(), HemoptError> {
    let cfg = ctx.cfg.quick_if(quick)?;
    let w = work::parameter_study(&cfg)?;
    ctx.admit(&w)?;
    let clock = CpuClock::start();
    let command = format!("hemopt study params{}", if quick { " --quick" } else { "" });
    let stage = ctx
        .outputs
        .folder("--out", out, &command, &crate::report::fig3::names())?;
    let mut settings = crate::reproduce::study_settings(&cfg);
    settings.progress = ctx.progress();
    let outcome = crate::study::parameter_study(&cfg, &settings).map_err(|e| {
        e.in_run(
            "parameter study of Fig. 3 (model No. 1 at constant speeds)".into(),
            None,
            crate::study::hint(&cfg),
        )
    })?;
    let files = crate::report::fig3::files(&outcome.curves, &outcome.ranking)?;
    let work = super::figures(&w, &clock);
    let summary = ParamsSummary::of(&outcome, out, work);
    super::publish(ctx, stage, files, work, &summary, ParamsSummary::text)
}

fn duty(
    ctx: &Ctx,
    out: &std::path::Path,
    quick: bool,
    seed: Option<u64>,
    budget: Option<u64>,
) -> Result<(), HemoptError> {
    use crate::study::duty::{duty_study, quick_config, stiffness_curves, DutySettings};
    let cfg = if quick {
        quick_config(&ctx.cfg)?
    } else {
        ctx.cfg.quick_if(false)?
    };
    let seed = seed.unwrap_or(cfg.reproduce.seed);
    let mut settings = if quick {
        DutySettings::quick(seed)
    } else {
        DutySettings::full(seed)
    };
    if let Some(b) = budget {
        settings.budget = args::count_in("--budget", b, 1, 1_000_000)?;
    }
    let w = work::duty_study(&cfg, &settings)?;
    ctx.admit(&w)?;
    let clock = CpuClock::start();
    let command = format!(
        "hemopt study duty --seed {seed}{}{}",
        if quick { " --quick" } else { "" },
        budget.map_or(String::new(), |b| format!(" --budget {b}"))
    );
    let stage = ctx
        .outputs
        .folder("--out", out, &command, &crate::report::duty::names())?;
    let searches = settings.levels.len() + 2 * crate::study::duty_models::PROBLEMS.len();
    let bar = ctx.progress().count(
        "duty study (models No. 1, 2, 3)",
        searches as u64 * settings.budget,
        "designs",
    );
    let study = duty_study(&cfg, &settings, &bar).map_err(|e| {
        e.in_run(
            "duty study (run-up, idle, road)".into(),
            None,
            crate::study::hint(&cfg),
        )
    })?;
    drop(bar);
    let freqs = crate::dynstiff::log_frequencies(1.0, 200.0, if quick { 12 } else { 40 });
    let curves = stiffness_curves(&cfg, &study, &[0.1, 1.0], &freqs)?;
    let space = cfg.design_space()?;
    let files = crate::report::duty::files(&cfg, &space, &study, &curves, &command)?;
    let work = super::figures(&w, &clock);
    let summary = DutySummary::of(&study, out, work);
    super::publish(ctx, stage, files, work, &summary, DutySummary::text)
}

fn switchable(
    ctx: &Ctx,
    out: &std::path::Path,
    quick: bool,
    seed: Option<u64>,
) -> Result<(), HemoptError> {
    use crate::report::switchable::SwitchSummary;
    use crate::study::switchable::{quick_config, switchable_study, SwitchSettings};
    let cfg = if quick {
        quick_config(&ctx.cfg)?
    } else {
        ctx.cfg.quick_if(false)?
    };
    let seed = seed.unwrap_or(cfg.reproduce.seed);
    let settings = if quick {
        SwitchSettings::quick(seed)
    } else {
        SwitchSettings::full(seed)
    };
    let w = work::switchable_study(&cfg, &settings)?;
    ctx.admit(&w)?;
    let clock = CpuClock::start();
    let command = format!(
        "hemopt study switchable --seed {seed}{}",
        if quick { " --quick" } else { "" }
    );
    let stage = ctx
        .outputs
        .folder("--out", out, &command, &crate::report::switchable::names())?;
    let bar = ctx.progress().count(
        "switchable study (model No. 1)",
        2 * settings.budget,
        "designs",
    );
    let study = switchable_study(&cfg, &settings, &bar).map_err(|e| {
        e.in_run(
            "switchable study (run-up, idle, road, drive-away)".into(),
            None,
            crate::study::hint(&cfg),
        )
    })?;
    drop(bar);
    let files = crate::report::switchable::files(&cfg, &study, &command)?;
    let work = super::figures(&w, &clock);
    let summary = SwitchSummary::of(&study, out, work);
    super::publish(ctx, stage, files, work, &summary, SwitchSummary::text)
}
