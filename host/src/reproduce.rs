//! `hemopt reproduce`: Fig. 3, Table I, Fig. 4 and `report.md` in one run.
//!
//! Every output is written atomically (temporary file, then rename), so an
//! interrupted run leaves complete files or none.

use std::fmt::Write as _;
use std::path::Path;

use hemopt_core::hem::{DesignRatios, DESIGN_NAMES, N_DESIGN};
use hemopt_core::objective::improvement_percent;
use rayon::prelude::*;
use serde::Serialize;

use crate::config::Config;
use crate::error::HemoptError;
use crate::models::{self, ModelKind};
use crate::output::{csv_bytes, ensure_dir, write_atomic};
use crate::plot::{write_svg, Panel, Series};
use crate::study::{self, Influence, StudyCurve, StudySettings};

/// One row of Table I.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TableRow {
    /// Model number.
    pub model: u8,
    /// "G" or "L1".."L4".
    pub point: String,
    /// Ratios K_r, C_1, I_i, R_i, C_b.
    pub ratios: [f64; N_DESIGN],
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
}

/// Table I.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Table1 {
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
#[derive(Debug, Clone, Copy)]
pub struct ReproduceOptions {
    /// Coarser settings for a first look.
    pub quick: bool,
    /// Seed of the optimizations.
    pub seed: u64,
    /// Progress display on a terminal.
    pub progress: bool,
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
}

fn stage(progress: bool, text: &str) {
    if progress {
        eprintln!("hemopt reproduce: {text}");
    }
}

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
    }
}

/// Write Fig. 3 (one SVG per parameter, one CSV, the ranking).
pub fn write_fig3(
    dir: &Path,
    curves: &[StudyCurve],
    ranking: &[Influence],
) -> Result<(), HemoptError> {
    let mut rows = Vec::new();
    for c in curves {
        let pidx = study::STUDY_PARAMETERS
            .iter()
            .position(|p| *p == c.parameter)
            .unwrap_or(0) as f64;
        for p in &c.points {
            rows.push(vec![
                pidx,
                c.factor,
                p.rpm,
                p.peak,
                p.revolutions as f64,
                f64::from(u8::from(p.steady)),
            ]);
        }
    }
    let bytes = csv_bytes(
        &[
            "parameter_index",
            "factor",
            "rpm",
            "peak_seat_accel_m_s2",
            "revolutions",
            "steady",
        ],
        &rows,
    )?;
    write_atomic(&dir.join("fig3.csv"), &bytes)?;
    let mut rank = String::from("rank,parameter,influence\n");
    for (k, r) in ranking.iter().enumerate() {
        let _ = writeln!(rank, "{},{},{:.6}", k + 1, r.parameter, r.influence);
    }
    write_atomic(&dir.join("fig3-ranking.csv"), rank.as_bytes())?;
    for p in study::STUDY_PARAMETERS {
        let series: Vec<Series> = curves
            .iter()
            .filter(|c| c.parameter == p)
            .map(|c| Series {
                name: format!("{p} x{}", c.factor),
                points: c.points.iter().map(|q| (q.rpm, q.peak)).collect(),
            })
            .collect();
        if series.is_empty() {
            continue;
        }
        let panel = Panel {
            title: format!("Fig. 3: effect of {p} on the driver-seat acceleration (model No. 1)"),
            x_label: "engine speed (rpm)".into(),
            y_label: "steady-state peak acceleration (m/s^2)".into(),
            log_x: false,
            series,
        };
        write_svg(&dir.join(format!("fig3-{p}.svg")), &[panel])?;
    }
    Ok(())
}

/// Table I: optimize the three models and put each design into model No. 1.
pub fn table1(
    cfg: &Config,
    opts: &ReproduceOptions,
    times: &mut [f64; 4],
) -> Result<Table1, HemoptError> {
    let budget = cfg.reproduce.budget;
    let t0 = std::time::Instant::now();
    stage(
        opts.progress,
        &format!("optimizing models No. 1, 2, 3 (budget {budget} each)"),
    );
    let reports: Vec<study::OptimizeReport> =
        [ModelKind::Full, ModelKind::Powertrain, ModelKind::Single]
            .into_par_iter()
            .map(|k| study::optimize(cfg, k, budget, opts.seed, opts.progress))
            .collect::<Result<_, _>>()?;
    times[1] = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    stage(
        opts.progress,
        "putting the designs of models No. 2 and 3 into model No. 1",
    );
    let base1 = reports[0].baseline_objective;
    // Designs to carry over: G and up to `local_points` local optima of models 2, 3.
    let mut designs: Vec<(u8, String, study::DesignResult)> =
        vec![(1, "G".into(), reports[0].global)];
    for r in &reports[1..] {
        designs.push((r.model, "G".into(), r.global));
        for (k, l) in r
            .local_optima
            .iter()
            .filter(|l| l.ratios != r.global.ratios)
            .take(cfg.reproduce.local_points)
            .enumerate()
        {
            designs.push((r.model, format!("L{}", k + 1), *l));
        }
    }
    let reference: Vec<f64> = designs
        .par_iter()
        .map(|(m, _, d)| {
            if *m == 1 {
                Ok(d.objective)
            } else {
                let dr = DesignRatios::new(d.ratios)?;
                Ok(models::evaluate(cfg, ModelKind::Full, &dr)?.objective)
            }
        })
        .collect::<Result<_, HemoptError>>()?;
    times[2] = t1.elapsed().as_secs_f64();
    let rows: Vec<TableRow> = designs
        .iter()
        .zip(&reference)
        .map(|((m, p, d), j1)| TableRow {
            model: *m,
            point: p.clone(),
            ratios: d.ratios,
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
            }
        })
        .collect();
    Ok(Table1 {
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

fn table1_markdown(t: &Table1) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| model | point | K_r | C_1 | I_i | R_i | C_b | improvement in own model (%) | improvement in reference model No. 1 (%) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for r in &t.rows {
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            r.model,
            r.point,
            r.ratios[0],
            r.ratios[1],
            r.ratios[2],
            r.ratios[3],
            r.ratios[4],
            r.improvement_own_percent,
            r.improvement_reference_percent
        );
    }
    for a in &t.averages {
        let _ = writeln!(
            s,
            "| {} | average | | | | | | | {:.2} |",
            a.model, a.improvement_reference_percent
        );
    }
    s
}

/// Write Table I as JSON, CSV and Markdown.
pub fn write_table1(dir: &Path, t: &Table1) -> Result<(), HemoptError> {
    let json = serde_json::to_string_pretty(t).map_err(|e| HemoptError::Output {
        path: "table1.json".into(),
        message: e.to_string(),
    })?;
    write_atomic(&dir.join("table1.json"), json.as_bytes())?;
    let mut csv = String::from(
        "model,point,K_r,C_1,I_i,R_i,C_b,improvement_own_percent,improvement_reference_percent\n",
    );
    for r in &t.rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{}",
            r.model,
            r.point,
            r.ratios[0],
            r.ratios[1],
            r.ratios[2],
            r.ratios[3],
            r.ratios[4],
            r.improvement_own_percent,
            r.improvement_reference_percent
        );
    }
    write_atomic(&dir.join("table1.csv"), csv.as_bytes())?;
    write_atomic(&dir.join("table1.md"), table1_markdown(t).as_bytes())
}

/// Fig. 4: the driver-seat acceleration of model No. 1 versus engine speed for the
/// original design and the global optimum of each model.
pub fn fig4(cfg: &Config, dir: &Path, t: &Table1) -> Result<(), HemoptError> {
    let mut designs: Vec<(String, [f64; N_DESIGN])> = vec![("original".into(), [1.0; N_DESIGN])];
    for m in 1..=3u8 {
        if let Some(r) = t.rows.iter().find(|r| r.model == m && r.point == "G") {
            designs.push((format!("optimized in model No. {m}"), r.ratios));
        }
    }
    let bin = cfg.reproduce.fig4_bin_rpm;
    let curves: Vec<study::RunUpCurve> = designs
        .par_iter()
        .map(|(_, x)| study::run_up_curve(cfg, ModelKind::Full, &DesignRatios::new(*x)?, bin))
        .collect::<Result<_, HemoptError>>()?;
    let mut header = vec!["rpm".to_string()];
    for (k, _) in designs.iter().enumerate() {
        header.push(format!("peak_{k}"));
        header.push(format!("rms_{k}"));
    }
    let nb = curves.first().map_or(0, |c| c.rpm.len());
    let rows: Vec<Vec<f64>> = (0..nb)
        .map(|b| {
            let mut r = vec![curves[0].rpm[b]];
            for c in &curves {
                r.push(c.peak[b]);
                r.push(c.rms[b]);
            }
            r
        })
        .collect();
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    write_atomic(&dir.join("fig4.csv"), &csv_bytes(&hdr, &rows)?)?;
    let series = |use_peak: bool| -> Vec<Series> {
        designs
            .iter()
            .zip(&curves)
            .map(|((name, _), c)| Series {
                name: name.clone(),
                points: c
                    .rpm
                    .iter()
                    .zip(if use_peak { &c.peak } else { &c.rms })
                    .map(|(a, b)| (*a, *b))
                    .collect(),
            })
            .collect()
    };
    let panels = [
        Panel {
            title: "Fig. 4: driver-seat acceleration during the run-up (model No. 1), peak per bin"
                .into(),
            x_label: "engine speed (rpm)".into(),
            y_label: "peak acceleration (m/s^2)".into(),
            log_x: false,
            series: series(true),
        },
        Panel {
            title: "RMS per bin".into(),
            x_label: "engine speed (rpm)".into(),
            y_label: "RMS acceleration (m/s^2)".into(),
            log_x: false,
            series: series(false),
        },
    ];
    write_svg(&dir.join("fig4.svg"), &panels)
}

/// The paper's published figures (Table I) for the comparison in `report.md`.
const PAPER_MODEL1: f64 = 71.09;
const PAPER_MODEL2_G: f64 = 67.74;
const PAPER_MODEL2_AVG: f64 = 68.0;
const PAPER_MODEL3_G: f64 = 66.72;
const PAPER_MODEL3_AVG: f64 = 62.1;

fn report_markdown(cfg: &Config, r: &Reproduction) -> String {
    let t = &r.table1;
    let g = |m: u8| {
        t.rows
            .iter()
            .find(|x| x.model == m && x.point == "G")
            .map_or(f64::NAN, |x| x.improvement_reference_percent)
    };
    let avg = |m: u8| {
        t.averages
            .iter()
            .find(|a| a.model == m)
            .map_or(f64::NAN, |a| a.improvement_reference_percent)
    };
    let (g1, g2, g3, a2, a3) = (g(1), g(2), g(3), avg(2), avg(3));
    let mut s = String::new();
    let _ = writeln!(s, "# hemopt reproduction of \"Optimization of Hydraulic Engine Mounts through Simplified and Full Vehicle models\"\n");
    let _ = writeln!(
        s,
        "Command: `hemopt reproduce{} --seed {}` (hemopt {}). Wall time {:.0} s on this machine ({} threads).\n",
        if r.quick { " --quick" } else { "" },
        r.seed,
        env!("CARGO_PKG_VERSION"),
        r.seconds,
        rayon::current_num_threads()
    );
    let rc = &cfg.run_up;
    let _ = writeln!(
        s,
        "Run-up {:.0} → {:.0} rpm over {} s after {} s at the start speed; objective: band-limited (0–{} Hz) mean square of the driver-seat vertical acceleration (model No. 1) or of the vertical force transmitted to the ground (models No. 2 and 3); design ratios K_r, C_1, I_i, R_i, C_b in [0.5, 2]; DTS budget {} evaluations per model ({} / {} / {} made).\n",
        rc.rpm_start, rc.rpm_end, rc.t_ramp_s, rc.t_settle_s, cfg.objective.cutoff_hz,
        cfg.reproduce.budget, t.evaluations[0], t.evaluations[1], t.evaluations[2]
    );
    let _ = writeln!(
        s,
        "Baseline objectives (all ratios 1): model No. 1 {:.4e} (m/s²)², model No. 2 {:.4e} N², model No. 3 {:.4e} N².\n",
        t.baseline_objectives[0], t.baseline_objectives[1], t.baseline_objectives[2]
    );
    let _ = writeln!(s, "## Table I\n");
    s.push_str(&table1_markdown(t));
    let _ = writeln!(s, "\n## Comparison with the paper\n");
    let _ = writeln!(s, "| quantity | paper | hemopt |\n|---|---|---|");
    let _ = writeln!(
        s,
        "| model No. 1, G, improvement | {PAPER_MODEL1:.2} % | {g1:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 2, G, in model No. 1 | {PAPER_MODEL2_G:.2} % | {g2:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 2, average of 5, in model No. 1 | {PAPER_MODEL2_AVG:.1} % | {a2:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 3, G, in model No. 1 | {PAPER_MODEL3_G:.2} % | {g3:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 3, average of 5, in model No. 1 | {PAPER_MODEL3_AVG:.1} % | {a3:.2} % |"
    );
    let _ = writeln!(
        s,
        "| loss against model No. 1 (model 2 / model 3 averages) | ≈ 3 % / ≈ 9 % | {:.2} % / {:.2} % |\n",
        g1 - a2,
        g1 - a3
    );
    // Plain statements, derived from the numbers.
    let _ = writeln!(s, "### What agrees and what does not\n");
    let verdict = |ok: bool| if ok { "agrees" } else { "does not agree" };
    let _ = writeln!(
        s,
        "- Optimizing the full vehicle improves its ride-comfort objective by {g1:.1} % (paper {PAPER_MODEL1:.1} %): the finding that optimization pays {}.",
        verdict(g1 > 10.0)
    );
    let order_ok = a2 >= a3;
    let _ = writeln!(
        s,
        "- The ordering model No. 2 ≥ model No. 3 as a stand-in for model No. 1 (paper: 68.0 % vs 62.1 %) {}: hemopt gives {a2:.1} % vs {a3:.1} %.",
        verdict(order_ok)
    );
    let _ = writeln!(
        s,
        "- The losses of the simplified models against model No. 1 are {:.1} % (model No. 2) and {:.1} % (model No. 3), against the paper's ≈ 3 % and ≈ 9 %.",
        g1 - a2,
        g1 - a3
    );
    let kr: Vec<f64> = t
        .rows
        .iter()
        .filter(|x| x.point == "G")
        .map(|x| x.ratios[0])
        .collect();
    let _ = writeln!(
        s,
        "- The global optima put K_r at {} (paper: 0.51, 0.57, 0.51): a softer rubber is what every model asks for first.",
        kr.iter().map(|k| format!("{k:.2}")).collect::<Vec<_>>().join(", ")
    );
    let best_transfer = t
        .rows
        .iter()
        .filter(|x| x.model != 1)
        .map(|x| x.improvement_reference_percent)
        .fold(f64::NEG_INFINITY, f64::max);
    if best_transfer > g1 {
        let _ = writeln!(
            s,
            "- A transferred design beats model No. 1's own optimum in model No. 1 by {:.2} points: model No. 1's DTS run, with its budget of {} evaluations, did not find the global optimum of its own objective; the transferred point shows where it lies.",
            best_transfer - g1,
            cfg.reproduce.budget
        );
    } else {
        let _ = writeln!(
            s,
            "- No transferred design beats model No. 1's own optimum in model No. 1 (best transferred {best_transfer:.2} % vs {g1:.2} %)."
        );
    }
    let _ = writeln!(
        s,
        "\nWhy the numbers differ from the paper's: the paper publishes no parameter values; hemopt's mount, vehicle and V-4 engine are the documented baseline of `docs/parameters.md` (public NVHteam data and estimates), the run-up duration, band limit and decoupler end-stop constants are hemopt's documented choices (`docs/model.md`), and DTS is stochastic with a finite budget. The question the paper asks — does a simplified model deliver most of the full-vehicle optimum — is answered by the last column of Table I for this vehicle.\n"
    );
    let _ = writeln!(
        s,
        "## Fig. 3: parameter study (model No. 1, steady-state peak driver-seat acceleration)\n"
    );
    let _ = writeln!(
        s,
        "Ranking by influence (mean |peak(×2) − peak(×0.5)| / peak(×1) over the speed grid):\n"
    );
    let _ = writeln!(s, "| rank | parameter | influence |\n|---|---|---|");
    for (k, i) in r.ranking.iter().enumerate() {
        let _ = writeln!(s, "| {} | {} | {:.3} |", k + 1, i.parameter, i.influence);
    }
    for i in &r.infeasible {
        let _ = writeln!(
            s,
            "\n{} × {} is left out: {}.",
            i.parameter, i.factor, i.reason
        );
    }
    let design_set: Vec<&str> = DESIGN_NAMES.to_vec();
    let top5: Vec<&str> = r
        .ranking
        .iter()
        .take(5)
        .map(|i| i.parameter.as_str())
        .collect();
    let common = top5.iter().filter(|p| design_set.contains(p)).count();
    let _ = writeln!(
        s,
        "\nThe paper chose K_r, C_1, I_i, R_i and C_b as design variables; {common} of them are among hemopt's five most influential parameters ({}).\n",
        top5.join(", ")
    );
    for p in study::STUDY_PARAMETERS {
        let _ = writeln!(s, "![{p}](fig3-{p}.svg)");
    }
    let _ = writeln!(
        s,
        "\n## Fig. 4: driver-seat acceleration versus engine speed (model No. 1)\n"
    );
    let _ = writeln!(s, "![Fig. 4](fig4.svg)\n");
    let _ = writeln!(
        s,
        "Stage times: parameter study {:.0} s, optimizations {:.0} s, transfer to model No. 1 {:.0} s, Fig. 4 {:.0} s.",
        r.stage_seconds[0], r.stage_seconds[1], r.stage_seconds[2], r.stage_seconds[3]
    );
    s
}

/// Run the whole study into `dir`.
pub fn reproduce(
    cfg: &Config,
    dir: &Path,
    opts: &ReproduceOptions,
) -> Result<Reproduction, HemoptError> {
    ensure_dir(dir)?;
    let cfg = if opts.quick { cfg.quick() } else { cfg.clone() };
    let start = std::time::Instant::now();
    let mut times = [0.0; 4];
    stage(opts.progress, "parameter study (Fig. 3)");
    let settings = study_settings(&cfg);
    let outcome = study::parameter_study(&cfg, &settings)?;
    times[0] = start.elapsed().as_secs_f64();
    write_fig3(dir, &outcome.curves, &outcome.ranking)?;
    let table = table1(&cfg, opts, &mut times)?;
    write_table1(dir, &table)?;
    stage(opts.progress, "Fig. 4");
    let t3 = std::time::Instant::now();
    fig4(&cfg, dir, &table)?;
    times[3] = t3.elapsed().as_secs_f64();
    let rep = Reproduction {
        table1: table,
        ranking: outcome.ranking,
        infeasible: outcome.infeasible,
        seed: opts.seed,
        quick: opts.quick,
        seconds: start.elapsed().as_secs_f64(),
        stage_seconds: times,
    };
    write_atomic(
        &dir.join("report.md"),
        report_markdown(&cfg, &rep).as_bytes(),
    )?;
    Ok(rep)
}
