//! `hemopt study params`: the parameter study of Fig. 3, published into one
//! folder as a set with its `manifest.json`.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::{Args, Subcommand};
use serde_json::json;

use super::{work, Ctx};
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};
use crate::output::Stage;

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
        #[arg(long, default_value = "hemopt-out", allow_hyphen_values = true)]
        out: PathBuf,
        /// Coarser speed grid.
        #[arg(long)]
        quick: bool,
    },
}

/// Run `hemopt study`.
pub fn run(ctx: &Ctx, a: &StudyArgs) -> Result<(), HemoptError> {
    match &a.which {
        StudyKind::Params { out, quick } => params(ctx, out, *quick),
    }
}

fn params(ctx: &Ctx, out: &std::path::Path, quick: bool) -> Result<(), HemoptError> {
    let cfg = if quick {
        ctx.cfg.quick()
    } else {
        ctx.cfg.clone()
    };
    ctx.admit(&work::parameter_study(&cfg))?;
    let command = format!("hemopt study params{}", if quick { " --quick" } else { "" });
    let mut stage = Stage::folder("--out", out, &command, &crate::report::fig3::names())?;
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
