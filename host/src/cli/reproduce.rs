//! `hemopt reproduce`: Fig. 3, Table I, Fig. 4 and `report.md`, published into
//! one folder as a set with its `manifest.json`.

use std::path::PathBuf;

use clap::Args;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::report::studies::ReproduceSummary;
use crate::work::{self, WorkFigures};

/// `hemopt reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output directory.
    #[arg(
        long,
        default_value = "hemopt-out/reproduce",
        allow_hyphen_values = true
    )]
    pub out: PathBuf,
    /// Coarser settings (shorter run-up, smaller budgets, coarser grids).
    #[arg(long)]
    pub quick: bool,
    /// Seed of the optimizations (default: reproduce.seed of the configuration).
    #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
    pub seed: Option<u64>,
}

/// Run `hemopt reproduce`.
pub fn run(ctx: &Ctx, a: &ReproduceArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let opts = crate::reproduce::ReproduceOptions {
        quick: a.quick,
        seed: a.seed.unwrap_or(cfg.reproduce.seed),
        progress: ctx.progress(),
    };
    let effective = cfg.quick_if(a.quick)?;
    let w = work::reproduce(&effective)?;
    ctx.admit(&w)?;
    let command = format!(
        "hemopt reproduce{} --seed {}",
        if a.quick { " --quick" } else { "" },
        opts.seed
    );
    let stage = ctx.outputs.folder(
        "--out",
        &a.out,
        &command,
        &crate::report::reproduction_file_names(),
    )?;
    let r = crate::reproduce::reproduce(cfg, &opts)?;
    let files = crate::report::reproduction_files(cfg, &r)?;
    let work = WorkFigures {
        estimated_cpu_s: w.cpu_seconds,
        cpu_s: r.cpu_seconds,
    };
    let summary = ReproduceSummary::of(&r, &a.out, work);
    super::publish(ctx, stage, files, work, &summary, ReproduceSummary::text)
}
