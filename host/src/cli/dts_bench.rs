//! `hemopt dts-bench`: DTS on a classical test function, many runs.

use clap::Args;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};
use crate::work;

/// `hemopt dts-bench`.
#[derive(Debug, Args)]
pub struct DtsBenchArgs {
    /// Test function name.
    #[arg(long, allow_hyphen_values = true)]
    pub function: String,
    /// Independent runs.
    #[arg(long, default_value_t = 100, allow_hyphen_values = true, value_parser = args::whole)]
    pub runs: u64,
    /// Seed of the first run (run i uses seed + i).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = args::whole)]
    pub seed: u64,
    /// Evaluation budget per run.
    #[arg(long, allow_hyphen_values = true, value_parser = args::whole)]
    pub budget: Option<u64>,
}

/// Run `hemopt dts-bench`.
pub fn run(ctx: &Ctx, a: &DtsBenchArgs) -> Result<(), HemoptError> {
    let runs = args::count_in("--runs", a.runs, 1, 100_000)?;
    if let Some(b) = a.budget {
        args::count_in("--budget", b, 1, 10_000_000)?;
    }
    let Some(tf) = hemopt_core::testfns::by_name(&a.function) else {
        let e = crate::dtsbench::BenchError::UnknownFunction {
            name: a.function.clone(),
            allowed: hemopt_core::testfns::NAMES.join(", "),
        };
        return Err(args::input("--function", e.to_string()));
    };
    ctx.admit(&work::dts_bench(runs, a.budget, tf.dimension))?;
    let bar = ctx
        .progress()
        .count(&format!("DTS on {}", a.function), runs, "runs");
    let r = crate::dtsbench::run_with_progress(&a.function, runs as usize, a.seed, a.budget, &bar)
        .map_err(|e| args::input("--function", e.to_string()));
    drop(bar);
    let r = r?;
    if ctx.json {
        emit_json(&r)
    } else {
        emit(&crate::report::dts_bench::text(&r))
    }
}
