//! The documents of `hemopt study duty`: `pareto.csv` (the front, the baseline and
//! the paper-style optimum, one row per design), `pareto.svg` (every design
//! evaluated, the front, the knee, the baseline and the paper-style optimum),
//! `stiffness.csv`/`stiffness.svg` (the dynamic stiffness of the baseline, the knee
//! and the paper-style optimum), `models.csv` and `report.md` (with the paper's
//! question under every duty, `duty_models.rs`).

use std::fmt::Write as _;

use crate::config::{Config, DesignSpace};
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::output::sink::field;
use crate::plot::{render_svg, Panel, Series, GREY};
use crate::report::csv::csv_records;
use crate::report::FileSet;
use crate::study::duty::{DutyDesign, DutyStudy, StiffnessCurve};

/// Every file name the study writes.
pub fn names() -> Vec<String> {
    [
        "pareto.csv",
        "pareto.svg",
        "stiffness.csv",
        "stiffness.svg",
        "models.csv",
        "report.md",
    ]
    .map(String::from)
    .to_vec()
}

/// The rows of `pareto.csv`: the baseline, the paper-style optimum, then the front.
fn rows(s: &DutyStudy) -> Vec<(&'static str, DutyDesign)> {
    let n = s.designs.first().map_or(0, |d| d.ratios.len());
    let mut out = vec![(
        "baseline",
        DutyDesign {
            ratios: vec![1.0; n],
            runup_ratio: 1.0,
            idle_ratio: 1.0,
            road_ratio: 1.0,
            static_deflection_mm: s.baseline.static_deflection_mm,
            feasible: s.baseline.static_deflection_mm <= s.baseline.travel_limit_mm,
        },
    )];
    if let Some(d) = s.paper.and_then(|i| s.designs.get(i)) {
        out.push(("paper", d.clone()));
    }
    for &i in &s.front {
        let role = if Some(i) == s.knee { "knee" } else { "front" };
        if let Some(d) = s.designs.get(i) {
            out.push((role, d.clone()));
        }
    }
    out
}

/// The files of the study.
pub fn files(
    cfg: &Config,
    space: &DesignSpace,
    s: &DutyStudy,
    curves: &[StiffnessCurve],
    command: &str,
) -> Result<FileSet, HemoptError> {
    let mut header: Vec<String> = space
        .variables()
        .iter()
        .map(|v| v.spec.name.to_string())
        .collect();
    header.extend(
        [
            "runup_improvement_percent",
            "idle_improvement_percent",
            "road_improvement_percent",
            "static_deflection_mm",
            "feasible",
            "role",
        ]
        .map(String::from),
    );
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let records = rows(s).into_iter().map(|(role, d)| {
        let mut r: Vec<String> = d.ratios.iter().map(|&v| field(v)).collect();
        r.extend(d.improvements_percent().map(field));
        r.push(field(d.static_deflection_mm));
        r.push(d.feasible.to_string());
        r.push(role.to_string());
        r
    });
    let pareto_csv = csv_records(&hdr, records)?;
    let pareto_svg = render_svg(&pareto_panels(s))?.into_bytes();
    let stiff_hdr = [
        "design",
        "amplitude_mm",
        "frequency_hz",
        "stiffness_n_per_m",
        "loss_angle_deg",
    ];
    let stiff_rows = curves.iter().flat_map(|c| {
        c.points.iter().map(move |p| {
            vec![
                c.design.to_string(),
                field(c.amplitude_mm),
                field(p.frequency_hz),
                field(p.stiffness_n_per_m),
                field(p.loss_angle_deg),
            ]
        })
    });
    let stiffness_csv = csv_records(&stiff_hdr, stiff_rows)?;
    let stiffness_svg = render_svg(&stiffness_panels(curves))?.into_bytes();
    let models_csv = super::duty_models::csv(space, &s.models)?;
    let md = markdown(cfg, space, s, command).into_bytes();
    Ok(vec![
        ("pareto.csv".into(), pareto_csv),
        ("pareto.svg".into(), pareto_svg),
        ("stiffness.csv".into(), stiffness_csv),
        ("stiffness.svg".into(), stiffness_svg),
        ("models.csv".into(), models_csv),
        ("report.md".into(), md),
    ])
}

fn pareto_panels(s: &DutyStudy) -> Vec<Panel> {
    let imp = |d: &DutyDesign, k: usize| d.improvements_percent()[k];
    let pick = |ix: &mut dyn Iterator<Item = &DutyDesign>, k: usize| -> Vec<(f64, f64)> {
        ix.filter(|d| d.feasible && d.runup_ratio.is_finite())
            .map(|d| (imp(d, 0), imp(d, k)))
            .collect()
    };
    let front: Vec<&DutyDesign> = s.front.iter().filter_map(|&i| s.designs.get(i)).collect();
    let one = |i: Option<usize>| -> Vec<&DutyDesign> {
        i.and_then(|i| s.designs.get(i)).into_iter().collect()
    };
    [(1, "idle"), (2, "road shake")]
        .into_iter()
        .map(|(k, what)| Panel {
            title: format!(
                "Run-up isolation against {what} (model No. 1, improvement over the baseline)"
            ),
            x_label: "run-up improvement (%)".into(),
            y_label: format!("{what} improvement (%)"),
            log_x: false,
            series: vec![
                Series::marks(
                    "every feasible design evaluated",
                    pick(&mut s.designs.iter(), k),
                )
                .color(GREY),
                Series::marks(
                    "Pareto front (three duties)",
                    pick(&mut front.iter().copied(), k),
                )
                .color(1),
                Series::highlight("knee", pick(&mut one(s.knee).into_iter(), k)).color(2),
                Series::highlight(
                    "paper-style optimum (run-up only)",
                    pick(&mut one(s.paper).into_iter(), k),
                )
                .color(3),
                Series::highlight("baseline", vec![(0.0, 0.0)]).color(0),
            ],
        })
        .collect()
}

/// One colour per design, the larger amplitude solid and the smaller dashed.
fn stiffness_panels(curves: &[StiffnessCurve]) -> Vec<Panel> {
    let mut designs: Vec<&str> = Vec::new();
    for c in curves {
        if !designs.contains(&c.design) {
            designs.push(c.design);
        }
    }
    let largest = curves
        .iter()
        .map(|c| c.amplitude_mm)
        .fold(f64::NEG_INFINITY, f64::max);
    let series = |loss: bool| -> Vec<Series> {
        curves
            .iter()
            .map(|c| {
                let s = Series::line(
                    format!("{} at {} mm", c.design, c.amplitude_mm),
                    c.points
                        .iter()
                        .map(|p| {
                            let y = if loss {
                                p.loss_angle_deg
                            } else {
                                p.stiffness_n_per_m / 1e3
                            };
                            (p.frequency_hz, y)
                        })
                        .collect(),
                )
                .color(designs.iter().position(|d| *d == c.design).unwrap_or(0));
                if c.amplitude_mm < largest {
                    s.dashed()
                } else {
                    s
                }
            })
            .collect()
    };
    vec![
        Panel {
            title: "Dynamic stiffness of the mount".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|K| (kN/m)".into(),
            log_x: true,
            series: series(false),
        },
        Panel {
            title: "Loss angle of the mount".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "loss angle (deg)".into(),
            log_x: true,
            series: series(true),
        },
    ]
}

fn markdown(cfg: &Config, space: &DesignSpace, s: &DutyStudy, command: &str) -> String {
    let b = &s.baseline;
    let mut m = String::new();
    let _ = writeln!(m, "# Every duty of the mount\n");
    let _ = writeln!(m, "Made by `{command}`.\n");
    let _ = writeln!(
        m,
        "Baseline: run-up objective {:.6e} {}, idle seat W_k RMS {:.4e} m/s², road shake \
         {:.4e} mm, static deflection {:.2} mm (travel {:.1} mm).\n",
        b.runup_objective,
        b.objective_unit,
        b.idle_seat_wk_rms_m_s2,
        b.road_shake_rms_mm,
        b.static_deflection_mm,
        b.travel_limit_mm
    );
    let _ = writeln!(
        m,
        "Improvements are over the baseline design: the run-up's in its mean square, \
         idle's in the seat's W_k-weighted RMS, the road's in the mounts' RMS relative \
         motion. {} designs simulated; {} on the front.\n",
        s.simulated,
        s.front.len()
    );
    let _ = writeln!(
        m,
        "## Sub-problems of model No. 1 (ε-constraint on the worse low-speed ratio)\n"
    );
    let _ = writeln!(
        m,
        "| ε | best: ratios | run-up (%) | idle (%) | road (%) | local optima | evaluations |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|---|");
    for sp in &s.sub_problems {
        let level = if sp.level.is_finite() {
            format!("{:.2}", sp.level)
        } else {
            "∞ (run-up only)".into()
        };
        match sp.best.and_then(|i| s.designs.get(i)) {
            Some(d) => {
                let [r, i, o] = d.improvements_percent();
                let _ = writeln!(
                    m,
                    "| {level} | {} | {r:.1} | {i:.1} | {o:.1} | {} | {} |",
                    ratios(&d.ratios),
                    sp.local_optima.len(),
                    sp.evaluations
                );
            }
            None => {
                let _ = writeln!(
                    m,
                    "| {level} | no feasible design found | | | | 0 | {} |",
                    sp.evaluations
                );
            }
        }
    }
    let _ = writeln!(m);
    m.push_str(&super::duty_models::markdown(&s.models));
    let _ = writeln!(m, "## The designs that matter (model No. 1)\n");
    for (role, d) in rows(s) {
        if role == "front" {
            continue;
        }
        let [r, i, o] = d.improvements_percent();
        let _ = writeln!(
            m,
            "### {role}\n\nRun-up {r:.1} %, idle {i:.1} %, road {o:.1} %; static deflection {:.2} mm.\n",
            d.static_deflection_mm
        );
        let _ = writeln!(m, "| variable | ratio | value |");
        let _ = writeln!(m, "|---|---|---|");
        for v in crate::design::describe(cfg, ModelKind::Full, space, &d.ratios) {
            let value = v
                .value
                .map_or("scales each mount's rubber".to_string(), |x| {
                    format!("{x:.4e} {}", v.unit)
                });
            let _ = writeln!(m, "| {} | {:.3} | {value} |", v.symbol, v.ratio);
        }
        let _ = writeln!(m);
    }
    let _ = writeln!(m, "## The front (model No. 1)\n");
    let _ = writeln!(
        m,
        "| ratios | run-up (%) | idle (%) | road (%) | static (mm) |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|");
    for &k in &s.front {
        if let Some(d) = s.designs.get(k) {
            let [r, i, o] = d.improvements_percent();
            let _ = writeln!(
                m,
                "| {} | {r:.1} | {i:.1} | {o:.1} | {:.2} |",
                ratios(&d.ratios),
                d.static_deflection_mm
            );
        }
    }
    m
}

fn ratios(r: &[f64]) -> String {
    r.iter()
        .map(|v| format!("{v:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}
