//! A fit of the mount's parameters, and an optimization.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use hemopt::cli::args::count_in;
use hemopt::error::{num, HemoptError};
use hemopt::models::ModelKind;

use super::{as_argument, input, with_hem, Config, Result};

/// Where a fit's measurements come from.
pub enum FitData<'a> {
    /// CSV files as `hemopt fit --data` names them (`FILE` or `FILE@A`).
    Files(&'a [String]),
    /// A table as CSV text (named `table` in messages), and the amplitude of
    /// every row when it has no amplitude column (mm).
    Table {
        /// The CSV text.
        text: &'a str,
        /// The amplitude (mm).
        amplitude_mm: Option<f64>,
    },
}

/// The most starts of a fit (as `hemopt fit --starts`).
const MAX_STARTS: u64 = 100;

/// A fit's outcome: the document `hemopt fit --json` prints (without the
/// output folder) and the configuration with the fitted values.
pub struct Fitted {
    /// The JSON document.
    pub json: serde_json::Value,
    /// `cfg` with the fitted `[hem]` values.
    pub config: Config,
}

/// The `params` of `cfg`'s mount (default: the rig's parameters) fitted to
/// `data` from `starts` starts (the first the configuration, the others drawn
/// from `seed`), as `hemopt fit` fits them.
pub fn fit(
    cfg: &Config,
    data: FitData<'_>,
    params: Option<&[String]>,
    starts: u64,
    seed: u64,
) -> Result<Fitted> {
    use hemopt::fit::{data as fd, FitSettings, RIG_PARAMETERS};
    let names = match params {
        Some(list) => hemopt::fit::parameter_names("params", &list.join(","))?,
        None => RIG_PARAMETERS.to_vec(),
    };
    let starts = count_in("starts", starts, 1, MAX_STARTS)? as usize;
    let measured = match data {
        FitData::Files(files) => {
            let sources = files
                .iter()
                .map(|t| fd::Source::parse(t))
                .collect::<Result<Vec<_>>>()
                .map_err(|e| as_argument(e, "data"))?;
            fd::read(&sources).map_err(|e| as_argument(e, "data"))?
        }
        FitData::Table { text, amplitude_mm } => {
            fd::from_text("table", text, amplitude_mm).map_err(|e| as_argument(e, "data"))?
        }
    };
    if 2 * measured.len() <= names.len() {
        return Err(input(
            "data",
            format!(
                "{} measured points give {} residuals for {} parameters: give more points than half the parameters, or fewer params",
                measured.len(),
                2 * measured.len(),
                names.len()
            ),
        ));
    }
    cfg.hem.params()?;
    let base = cfg.hem.raw();
    hemopt::fit::check_start("params", &base, &names)?;
    let mut settings = FitSettings::new(names);
    settings.starts = starts;
    settings.seed = seed;
    let estimate = hemopt::work::fit(
        measured.len(),
        settings.names.len(),
        settings.starts,
        settings.max_iterations,
        &settings.dynstiff,
    );
    let (t0, clock) = (
        std::time::Instant::now(),
        hemopt::cpu_time::CpuClock::start(),
    );
    let outcome = hemopt::fit::fit(&base, &measured, &settings)?;
    let time = hemopt::report::fit::FitTime {
        seconds: t0.elapsed().as_secs_f64(),
        work: hemopt::cpu_time::WorkFigures {
            estimated_cpu_s: estimate.cpu_seconds,
            cpu_s: clock.seconds(),
        },
    };
    let mut json = hemopt::report::fit::json(&outcome, "", &time);
    if let Some(doc) = json.as_object_mut() {
        doc.remove("out");
    }
    let pairs: Vec<(String, f64)> = outcome
        .parameters
        .iter()
        .map(|p| (p.name.to_string(), p.value))
        .collect();
    let config = with_hem(cfg, &pairs)?;
    Ok(Fitted { json, config })
}

// ---------------------------------------------------------------- optimization

/// The document `hemopt optimize --json` prints for model `kind` under `cfg`:
/// DTS with `budget` evaluations from `seed` (defaults: `[reproduce]`), or,
/// with `via`, model No. 1 through the cheap model No. `via` (2 or 3). A set
/// `cancel` stops a DTS search between evaluations.
pub fn optimize(
    cfg: &Config,
    kind: ModelKind,
    objective: &str,
    via: Option<i64>,
    budget: Option<u64>,
    seed: Option<u64>,
    cancel: Option<Arc<AtomicBool>>,
) -> Result<serde_json::Value> {
    use hemopt::study::optimization::{optimization, OptimizeOptions};
    let objective = hemopt::plan::ObjectiveKind::parse("objective", objective)?;
    let via = match via {
        None => None,
        Some(_) if kind != ModelKind::Full => {
            return Err(input(
                "via",
                format!(
                    "the multi-fidelity strategy optimizes model No. 1 through a cheap model: give model=1, not {}, or leave via out",
                    kind.number()
                ),
            ))
        }
        Some(2) => Some(ModelKind::Powertrain),
        Some(3) => Some(ModelKind::Single),
        Some(v) => {
            return Err(input(
                "via",
                format!("{} is not a cheap model: allowed 2 or 3", num(v as f64)),
            ))
        }
    };
    hemopt::design::check_applies(cfg, kind)?;
    if let Some(v) = via {
        hemopt::design::check_applies(cfg, v)?;
    }
    let default_budget = match via {
        None => cfg.reproduce.budget,
        Some(_) => hemopt::study::fidelity::default_budget(cfg),
    };
    let o = OptimizeOptions {
        kind,
        objective,
        via,
        budget: count_in("budget", budget.unwrap_or(default_budget), 1, 1_000_000)?,
        seed: seed.unwrap_or(cfg.reproduce.seed),
        cancel,
    };
    let w = hemopt::work::optimization(cfg, &o)?;
    let r = optimization(
        cfg,
        &o,
        &hemopt::progress::Progress::hidden(),
        w.cpu_seconds,
    )?;
    serde_json::to_value(&r).map_err(|e| HemoptError::Numerical {
        context: "optimization".into(),
        message: format!("its document cannot be written: {e}"),
    })
}
