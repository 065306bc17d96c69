//! `hemopt reproduce`, the computing: the parameter study of Fig. 3, the
//! optimizations and transfers of Table I, the run-up curves of Fig. 4. The
//! documents are rendered by `report` and published by the command line as one
//! set.

use std::time::Instant;

use hemopt_core::objective::improvement_percent;
use rayon::prelude::*;
use serde::Serialize;

use crate::config::{Config, DesignSpace};
use crate::cpu_time::CpuClock;
use crate::error::HemoptError;
use crate::models::{ModelKind, MODELS};
use crate::plan::{ObjectiveKind, Plan};
use crate::progress::{Bar, Progress};
use crate::study::stages::{stopped, Stages};
use crate::study::{self, DesignResult, Influence, StudyCurve, StudySettings};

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
    /// CPU time of the whole run, every thread (s).
    pub cpu_seconds: f64,
    /// Wall time of each stage (s), from its first evaluation's start to its
    /// last's end: parameter study, optimizations, transfer, Fig. 4. The stages
    /// run side by side: these overlap.
    pub stage_seconds: [f64; 4],
    /// CPU time of each stage's evaluations (s), in the same order.
    pub stage_cpu_seconds: [f64; 4],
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

/// The designs of Table I that model No. `r.model`'s optimization gives: its
/// global optimum `G` and, for models No. 2 and 3, up to `local_points`
/// distinct local optima `L1`….
fn designs_of(r: &study::OptimizeReport, local_points: usize) -> Vec<(u8, String, DesignResult)> {
    let mut designs = vec![(r.model, "G".to_string(), r.global.clone())];
    let local_points = if r.model == 1 { 0 } else { local_points };
    for (k, l) in r
        .local_optima
        .iter()
        .filter(|l| l.ratios != r.global.ratios)
        .take(local_points)
        .enumerate()
    {
        designs.push((r.model, format!("L{}", k + 1), l.clone()));
    }
    designs
}

/// Table I from the optimizations (model No. 1 first) and, for each of their
/// designs ([`designs_of`], in model order), its objective in model No. 1.
fn table1(
    space: &DesignSpace,
    reports: &[study::OptimizeReport; 3],
    designs: &[(u8, String, DesignResult)],
    reference: &[f64],
) -> Table1 {
    let base1 = reports[0].baseline_objective;
    let rows: Vec<TableRow> = designs
        .iter()
        .zip(reference)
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
    Table1 {
        variables: space.variables().iter().map(|v| v.spec.name).collect(),
        symbols: space.variables().iter().map(|v| v.spec.symbol).collect(),
        rows,
        averages,
        baseline_objectives: reports.each_ref().map(|r| r.baseline_objective),
        evaluations: reports.each_ref().map(|r| r.evaluations),
    }
}

/// The stages of a reproduction, in the order of [`Reproduction::stage_seconds`].
const STUDY: usize = 0;
const OPTIMIZATIONS: usize = 1;
const TRANSFER: usize = 2;
const FIG4: usize = 3;

/// What one model's thread computes: its optimization, its designs of Table I
/// with their objectives in model No. 1, and the Fig. 4 curve of its global
/// optimum.
struct ModelOutcome {
    report: study::OptimizeReport,
    designs: Vec<(u8, String, DesignResult)>,
    reference: Vec<f64>,
    curve: study::RunUpCurve,
}

/// Model `kind`'s part of the reproduction, on the calling thread, its
/// evaluations through `stages`; `bars` are its optimization's and Fig. 4's;
/// `full` is model No. 1's plan, where every design is put.
fn model_part(
    full: &Plan,
    kind: ModelKind,
    opts: &ReproduceOptions,
    bars: (&Bar, &Bar),
    stages: &Stages,
) -> Result<ModelOutcome, HemoptError> {
    let (cfg, space) = (full.cfg(), full.space());
    let (bar, fig4_bar) = bars;
    let (seed, progress) = (opts.seed, &opts.progress);
    let m = kind.number();
    let through = |e: &crate::plan::Evaluation<'_>| stages.run(OPTIMIZATIONS, e);
    let in_context = |e: HemoptError| {
        e.in_run(
            format!(
                "optimizing model No. {m} (baseline design {})",
                space.context(&space.baseline().ratios())
            ),
            run_up_at(cfg),
            hint(cfg),
        )
    };
    let own;
    let plan = if kind == full.kind() {
        full
    } else {
        own = Plan::new_through(cfg, kind, ObjectiveKind::Paper, None, &through)
            .map_err(in_context)?;
        &own
    };
    let report =
        study::optimize(plan, cfg.reproduce.budget, seed, bar, &through).map_err(in_context)?;
    crate::error::check_baseline(report.model, report.baseline_objective)?;
    let designs = designs_of(&report, cfg.reproduce.local_points);
    // Model No. 1's designs are in model No. 1 already.
    let reference = if kind == full.kind() {
        designs.iter().map(|(_, _, d)| d.objective).collect()
    } else {
        let bar = progress.count(
            &format!("model No. {m}'s designs in model No. 1"),
            designs.len() as u64,
            "evaluations",
        );
        designs
            .par_iter()
            .map(|(_, _, d)| {
                let r = stages.run(TRANSFER, &|| study::transferred_value(full, m, &d.ratios));
                bar.inc();
                r.map_err(|e| {
                    e.in_run(
                        format!(
                            "model No. {m}'s design in model No. 1, {}",
                            space.context(&d.ratios)
                        ),
                        run_up_at(cfg),
                        hint(cfg),
                    )
                })
            })
            .collect::<Result<_, _>>()?
    };
    let curve = fig4_curve(cfg, space, &report.global.ratios, stages)?;
    fig4_bar.inc();
    Ok(ModelOutcome {
        report,
        designs,
        reference,
        curve,
    })
}

/// The Fig. 4 curve of model No. 1 with the design `x`: its driver-seat
/// acceleration versus engine speed over the run-up.
fn fig4_curve(
    cfg: &Config,
    space: &DesignSpace,
    x: &[f64],
    stages: &Stages,
) -> Result<study::RunUpCurve, HemoptError> {
    let d = space.point("design", x)?;
    stages
        .run(FIG4, &|| {
            study::run_up_curve(cfg, ModelKind::Full, &d, cfg.reproduce.fig4_bin_rpm)
        })
        .map_err(|e| {
            e.in_run(
                format!("Fig. 4, model No. 1, {}", space.context(x)),
                run_up_at(cfg),
                hint(cfg),
            )
        })
}

/// Run the whole study (the computing only; `report::reproduction_files` renders
/// it).
///
/// The stages run side by side, each model's on a thread of its own that hands
/// its evaluations to rayon's pool: model No. 1's optimization (the longest
/// chain: each batch of DTS waits for the one before) starts at once, and the
/// other optimizations, the transfers of their designs into model No. 1 (each as
/// soon as its optimization ends), the parameter study and Fig. 4 fill the
/// threads of the pool that its batches leave idle. Every evaluation is a pure
/// function of its inputs and every result is collected in input order, so the
/// results do not depend on the interleaving. The first stage to fail ends the
/// run: the others start no more evaluations, and its error is the one told.
pub fn reproduce(cfg: &Config, opts: &ReproduceOptions) -> Result<Reproduction, HemoptError> {
    let cfg = cfg.quick_if(opts.quick)?;
    // The optimizations search the whole design box: refuse one they cannot
    // before any work.
    let space = cfg.design_space()?;
    space.check_box(&cfg.hem)?;
    let start = Instant::now();
    let cpu = CpuClock::start();
    let stages = Stages::new(start);
    let budget = cfg.reproduce.budget;
    stage(
        &opts.progress,
        &format!(
            "optimizing models No. 1, 2, 3 (budget {budget} each), their designs in model \
             No. 1, the parameter study (Fig. 3) and Fig. 4, side by side"
        ),
    );
    let kinds = MODELS;
    // One line each, in model order, made before any of them starts.
    let bars: Vec<Bar> = kinds
        .iter()
        .map(|k| {
            opts.progress
                .optimization(k.number(), budget, k.objective_unit())
        })
        .collect();
    let fig4_bar = opts.progress.count("Fig. 4", 4, "run-ups of model No. 1");
    let mut settings = study_settings(&cfg);
    settings.progress = opts.progress.clone();
    let original = space.baseline().ratios();
    // Model No. 1's plan (its baseline), where every model's designs are put.
    let full = Plan::new_through(&cfg, ModelKind::Full, ObjectiveKind::Paper, None, &|e| {
        stages.run(OPTIMIZATIONS, e)
    })
    .map_err(|e| {
        e.in_run(
            format!(
                "model No. 1's baseline (baseline design {})",
                space.context(&original)
            ),
            run_up_at(&cfg),
            hint(&cfg),
        )
    })?;
    let (parts, study_part) = std::thread::scope(|s| {
        // Model No. 1's thread is started first: its evaluations are the first in
        // the pool.
        let models: Vec<_> = kinds
            .iter()
            .zip(&bars)
            .map(|(&k, bar)| {
                let (full, stages, fig4_bar) = (&full, &stages, &fig4_bar);
                s.spawn(move || {
                    let r = model_part(full, k, opts, (bar, fig4_bar), stages);
                    stages.keep(r)
                })
            })
            .collect();
        let study = s.spawn(|| {
            let curve = fig4_curve(&cfg, &space, &original, &stages);
            fig4_bar.inc();
            let outcome =
                study::parameter_study_through(&cfg, &settings, &|e| stages.run(STUDY, e)).map_err(
                    |e| {
                        e.in_run(
                            "parameter study of Fig. 3 (model No. 1 at constant speeds)".into(),
                            None,
                            hint(&cfg),
                        )
                    },
                );
            (stages.keep(curve), stages.keep(outcome))
        });
        let parts: Vec<Option<ModelOutcome>> = models.into_iter().map(joined).collect();
        (parts, joined(study))
    });
    drop(bars);
    drop(fig4_bar);
    if let Some(e) = stages.failure() {
        return Err(e);
    }
    let (Some(original_curve), Some(outcome)) = study_part else {
        return Err(stopped());
    };
    let parts: Vec<ModelOutcome> = parts.into_iter().flatten().collect();
    let [p1, p2, p3]: [ModelOutcome; 3] = parts.try_into().map_err(|_| stopped())?;
    let designs: Vec<_> = [&p1, &p2, &p3]
        .iter()
        .flat_map(|p| p.designs.iter().cloned())
        .collect();
    let reference: Vec<f64> = [&p1, &p2, &p3]
        .iter()
        .flat_map(|p| p.reference.iter().copied())
        .collect();
    let mut fig4 = Fig4 {
        designs: vec![("original".into(), original)],
        curves: vec![original_curve],
    };
    let [p1, p2, p3] = [p1, p2, p3].map(|p| {
        fig4.designs.push((
            format!("optimized in model No. {}", p.report.model),
            p.report.global.ratios.clone(),
        ));
        fig4.curves.push(p.curve);
        p.report
    });
    let table = table1(&space, &[p1, p2, p3], &designs, &reference);
    let (stage_cpu_seconds, stage_seconds) = stages.seconds();
    Ok(Reproduction {
        table1: table,
        ranking: outcome.ranking,
        infeasible: outcome.infeasible,
        seed: opts.seed,
        quick: opts.quick,
        seconds: start.elapsed().as_secs_f64(),
        cpu_seconds: cpu.seconds(),
        stage_seconds,
        stage_cpu_seconds,
        curves: outcome.curves,
        fig4,
    })
}

/// What the thread of `h` returned; its panic raised again here.
fn joined<T>(h: std::thread::ScopedJoinHandle<'_, T>) -> T {
    h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))
}
