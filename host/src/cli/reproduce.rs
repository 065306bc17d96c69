//! `hemopt reproduce`: Fig. 3, Table I, Fig. 4 and `report.md`, published into
//! one folder as a set with its `manifest.json`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};
use crate::work;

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

/// Per-stage figures (s) by stage name, as `Reproduction::stage_seconds` orders them.
fn stages(v: [f64; 4]) -> serde_json::Value {
    json!({
        "parameter_study": v[0],
        "optimizations": v[1],
        "transfer": v[2],
        "fig4": v[3],
    })
}

/// Run `hemopt reproduce`.
pub fn run(ctx: &Ctx, a: &ReproduceArgs) -> Result<(), HemoptError> {
    let cfg = &ctx.cfg;
    let opts = crate::reproduce::ReproduceOptions {
        quick: a.quick,
        seed: a.seed.unwrap_or(cfg.reproduce.seed),
        progress: ctx.progress(),
    };
    let effective = if a.quick { cfg.quick() } else { cfg.clone() };
    ctx.admit(&work::reproduce(&effective)?)?;
    let command = format!(
        "hemopt reproduce{} --seed {}",
        if a.quick { " --quick" } else { "" },
        opts.seed
    );
    let mut stage = ctx.outputs.folder(
        "--out",
        &a.out,
        &command,
        &crate::report::reproduction_file_names(),
    )?;
    let r = crate::reproduce::reproduce(cfg, &opts)?;
    for (name, bytes) in crate::report::reproduction_files(cfg, &r)? {
        stage.write(&name, &bytes)?;
    }
    stage.publish()?;
    if ctx.json {
        emit_json(&json!({
            "out": a.out.display().to_string(),
            "table1": r.table1,
            "ranking": r.ranking,
            "seed": r.seed,
            "quick": r.quick,
            "seconds": r.seconds,
            "cpu_seconds": r.cpu_seconds,
            "stage_seconds": stages(r.stage_seconds),
            "stage_cpu_seconds": stages(r.stage_cpu_seconds),
        }))
    } else {
        let mut s = format!(
            "wrote Table I, Fig. 3, Fig. 4 and report.md to {} in {:.0} s ({:.0} s of CPU time)\n",
            a.out.display(),
            r.seconds,
            r.cpu_seconds
        );
        let c = r.stage_cpu_seconds;
        let _ = writeln!(
            s,
            "  CPU time by stage: parameter study {:.1} s, optimizations {:.1} s, \
             transfer to model No. 1 {:.1} s, Fig. 4 {:.1} s",
            c[0], c[1], c[2], c[3]
        );
        let _ = writeln!(
            s,
            "  model point: ratios {}; improvement in its own model, in model No. 1",
            r.table1.symbols.join(",")
        );
        for row in &r.table1.rows {
            let _ = writeln!(
                s,
                "  model {} {:>2}: {}; {:.2} %, {:.2} %",
                row.model,
                row.point,
                crate::models::format_ratios(&row.ratios),
                row.improvement_own_percent,
                row.improvement_reference_percent
            );
        }
        emit(&s)
    }
}
