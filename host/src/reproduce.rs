//! `hemopt reproduce`, the computing: the parameter study of Fig. 3, the
//! optimizations and transfers of Table I, the run-up curves of Fig. 4. The
//! documents are rendered by `report` and published by the command line as one
//! set.

use hemopt_core::objective::improvement_percent;
use rayon::prelude::*;
use serde::Serialize;

use crate::config::Config;
use crate::error::{design_context, HemoptError};
use crate::models::ModelKind;
use crate::progress::{Bar, Progress};
use crate::study::{self, Influence, StudyCurve, StudySettings};

/// One row of Table I.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TableRow {
    /// Model number.
    pub model: u8,
    /// "G" or "L1".."L4".
    pub point: String,
    /// Ratios, in the order of `[design] variables` (default K_r, C_1, I_i, R_i, C_b).
    pub ratios: Vec<f64>,
    /// Improvement in the model it was optimized in (%).
    pub improvement_own_percent: f64,
    /// Improvement in model No. 1 with the design put in (%).
    pub improvement_reference_percent: f64,
}

/// Average improvement in the reference model over a model's rows.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Average {
    /// Model number.
    pub model: u8,
    /// Mean of the rows' `improvement_reference_percent`.
    pub improvement_reference_percent: f64,
    /// How many designs it is the mean of (G and the distinct local optima
    /// found: up to 1 + `reproduce.local_points`).
    pub designs: usize,
}

/// Table I.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Table1 {
    /// The design variables (`[hem]` keys), in the order of every row's ratios.
    pub variables: Vec<&'static str>,
    /// Their symbols (`K_r`, …), in the same order.
    #[serde(skip)]
    pub symbols: Vec<&'static str>,
    /// Rows: model 1 G, model 2 G, L1..L4, model 3 G, L1..L4.
    pub rows: Vec<TableRow>,
    /// Averages for models 2 and 3.
    pub averages: Vec<Average>,
    /// Objective of the baseline in each model, model 1 first.
    pub baseline_objectives: [f64; 3],
    /// Evaluations each optimization made, model 1 first.
    pub evaluations: [u64; 3],
}

/// Settings of one reproduction.
#[derive(Debug, Clone)]
pub struct ReproduceOptions {
    /// Coarser settings for a first look.
    pub quick: bool,
    /// Seed of the optimizations.
    pub seed: u64,
    /// Where the stage notes and the bars go.
    pub progress: Progress,
}

/// Everything `reproduce` computed.
#[derive(Debug, Clone, Serialize)]
pub struct Reproduction {
    /// Table I.
    pub table1: Table1,
    /// Fig. 3 ranking of the parameters by influence.
    pub ranking: Vec<Influence>,
    /// Parameter variations the mount cannot take, left out of Fig. 3.
    pub infeasible: Vec<study::Infeasible>,
    /// Seed.
    pub seed: u64,
    /// Whether `--quick` settings were used.
    pub quick: bool,
    /// Wall time (s).
    pub seconds: f64,
    /// Wall time of each stage (s): parameter study, optimizations, transfer, Fig. 4.
    pub stage_seconds: [f64; 4],
    /// The curves of Fig. 3.
    #[serde(skip)]
    pub curves: Vec<StudyCurve>,
    /// The curves of Fig. 4.
    #[serde(skip)]
    pub fig4: Fig4,
}

/// Fig. 4: the run-up response of model No. 1 for each design.
#[derive(Debug, Clone, Default)]
pub struct Fig4 {
    /// Each design's label and ratios: the original first.
    pub designs: Vec<(String, Vec<f64>)>,
    /// Each design's curve, in the same order.
    pub curves: Vec<study::RunUpCurve>,
}

fn stage(progress: &Progress, text: &str) {
    progress.note(&format!("reproduce: {text}"));
}

pub use crate::study::hint;
use crate::study::run_up_at;

/// The parameter study settings for `cfg`.
pub fn study_settings(cfg: &Config) -> StudySettings {
    let r = &cfg.reproduce;
    let n = r.study_points.max(1);
    let rpms = if n == 1 {
        vec![r.study_rpm_min]
    } else {
        (0..n)
            .map(|k| {
                r.study_rpm_min + (r.study_rpm_max - r.study_rpm_min) * k as f64 / (n - 1) as f64
            })
            .collect()
    };
    StudySettings {
        rpms,
        factors: vec![0.5, 1.0, 2.0],
        steady: study::SteadySettings {
            tol: r.steady_tol,
            revolutions: r.steady_revolutions,
            t_max: r.steady_t_max_s,
        },
        parameters: study::STUDY_PARAMETERS
            .iter()
            .map(|s| s.to_string())
            .collect(),
        progress: Progress::hidden(),
    }
}

/// Table I: optimize the three models and put each design into model No. 1.
pub fn table1(
    cfg: &Config,
    opts: &ReproduceOptions,
    times: &mut [f64; 4],
) -> Result<Table1, HemoptError> {
    let budget = cfg.reproduce.budget;
    let space = cfg.design_space()?;
    let t0 = std::time::Instant::now();
    stage(
        &opts.progress,
        &format!("optimizing models No. 1, 2, 3 (budget {budget} each)"),
    );
    let kinds = [ModelKind::Full, ModelKind::Powertrain, ModelKind::Single];
    // One line each, in model order, made before any of them starts.
    let bars: Vec<Bar> = kinds
        .iter()
        .map(|k| {
            opts.progress
                .optimization(k.number(), budget, k.objective_unit())
        })
        .collect();
    let reports: Vec<study::OptimizeReport> = kinds
        .into_par_iter()
        .zip(&bars)
        .map(|(k, bar)| {
            study::optimize(cfg, k, budget, opts.seed, bar).map_err(|e| {
                e.in_run(
                    format!(
                        "optimizing model No. {} (baseline design {})",
                        k.number(),
                        design_context(&space, &space.baseline().ratios())
                    ),
                    run_up_at(cfg),
                    hint(cfg),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    drop(bars);
    for r in &reports {
        crate::error::check_baseline(r.model, r.baseline_objective)?;
    }
    times[1] = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    stage(
        &opts.progress,
        "putting the designs of models No. 2 and 3 into model No. 1",
    );
    let base1 = reports[0].baseline_objective;
    // Designs to carry over: G and up to `local_points` local optima of models 2, 3.
    let mut designs: Vec<(u8, String, study::DesignResult)> =
        vec![(1, "G".into(), reports[0].global.clone())];
    for r in &reports[1..] {
        designs.push((r.model, "G".into(), r.global.clone()));
        for (k, l) in r
            .local_optima
            .iter()
            .filter(|l| l.ratios != r.global.ratios)
            .take(cfg.reproduce.local_points)
            .enumerate()
        {
            designs.push((r.model, format!("L{}", k + 1), l.clone()));
        }
    }
    let bar = opts.progress.count(
        "designs in model No. 1",
        designs.len() as u64,
        "evaluations",
    );
    let reference: Vec<f64> = designs
        .par_iter()
        .map(|(m, _, d)| {
            if *m == 1 {
                Ok(d.objective)
            } else {
                study::reference_objective(cfg, study::ObjectiveKind::Paper, &space, *m, &d.ratios)
            }
        })
        .inspect(|_| bar.inc())
        .collect::<Result<_, HemoptError>>()?;
    drop(bar);
    times[2] = t1.elapsed().as_secs_f64();
    let rows: Vec<TableRow> = designs
        .iter()
        .zip(&reference)
        .map(|((m, p, d), j1)| TableRow {
            model: *m,
            point: p.clone(),
            ratios: d.ratios.clone(),
            improvement_own_percent: d.improvement_percent,
            improvement_reference_percent: improvement_percent(base1, *j1),
        })
        .collect();
    let averages = [2u8, 3]
        .iter()
        .map(|&m| {
            let v: Vec<f64> = rows
                .iter()
                .filter(|r| r.model == m)
                .map(|r| r.improvement_reference_percent)
                .collect();
            Average {
                model: m,
                improvement_reference_percent: v.iter().sum::<f64>() / v.len().max(1) as f64,
                designs: v.len(),
            }
        })
        .collect();
    Ok(Table1 {
        variables: space.variables().iter().map(|v| v.spec.name).collect(),
        symbols: space.variables().iter().map(|v| v.spec.symbol).collect(),
        rows,
        averages,
        baseline_objectives: [
            reports[0].baseline_objective,
            reports[1].baseline_objective,
            reports[2].baseline_objective,
        ],
        evaluations: [
            reports[0].evaluations,
            reports[1].evaluations,
            reports[2].evaluations,
        ],
    })
}

/// Fig. 4: the driver-seat acceleration of model No. 1 versus engine speed for the
/// original design and the global optimum of each model; `progress` shows the
/// run-ups done.
pub fn fig4(cfg: &Config, t: &Table1, progress: &Progress) -> Result<Fig4, HemoptError> {
    let space = cfg.design_space()?;
    let mut designs: Vec<(String, Vec<f64>)> = vec![("original".into(), space.baseline().ratios())];
    for m in 1..=3u8 {
        if let Some(r) = t.rows.iter().find(|r| r.model == m && r.point == "G") {
            designs.push((format!("optimized in model No. {m}"), r.ratios.clone()));
        }
    }
    let bin = cfg.reproduce.fig4_bin_rpm;
    let bar = progress.count("Fig. 4", designs.len() as u64, "run-ups of model No. 1");
    let curves: Vec<study::RunUpCurve> = designs
        .par_iter()
        .map(|(_, x)| {
            let d = space.point("design", x)?;
            study::run_up_curve(cfg, ModelKind::Full, &d, bin).map_err(|e| {
                e.in_run(
                    format!("Fig. 4, model No. 1, {}", design_context(&space, x)),
                    run_up_at(cfg),
                    hint(cfg),
                )
            })
        })
        .inspect(|_| bar.inc())
        .collect::<Result<_, HemoptError>>()?;
    drop(bar);
    Ok(Fig4 { designs, curves })
}

/// Run the whole study (the computing only; `report::reproduction_files` renders
/// it).
pub fn reproduce(cfg: &Config, opts: &ReproduceOptions) -> Result<Reproduction, HemoptError> {
    let cfg = if opts.quick { cfg.quick() } else { cfg.clone() };
    // The optimizations search the whole design box: refuse one they cannot
    // before the parameter study's minutes.
    cfg.design_space()?.check_box(&cfg.hem)?;
    let start = std::time::Instant::now();
    let mut times = [0.0; 4];
    stage(&opts.progress, "parameter study (Fig. 3)");
    let mut settings = study_settings(&cfg);
    settings.progress = opts.progress.clone();
    let outcome = study::parameter_study(&cfg, &settings).map_err(|e| {
        e.in_run(
            "parameter study of Fig. 3 (model No. 1 at constant speeds)".into(),
            None,
            hint(&cfg),
        )
    })?;
    times[0] = start.elapsed().as_secs_f64();
    let table = table1(&cfg, opts, &mut times)?;
    stage(&opts.progress, "Fig. 4");
    let t3 = std::time::Instant::now();
    let fig4 = fig4(&cfg, &table, &opts.progress)?;
    times[3] = t3.elapsed().as_secs_f64();
    Ok(Reproduction {
        table1: table,
        ranking: outcome.ranking,
        infeasible: outcome.infeasible,
        seed: opts.seed,
        quick: opts.quick,
        seconds: start.elapsed().as_secs_f64(),
        stage_seconds: times,
        curves: outcome.curves,
        fig4,
    })
}
