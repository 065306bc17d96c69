//! `hemopt study switchable`'s documents: `switchable.json` (the two rows),
//! `switchable.svg` (both designs against the passive front, and the seat's
//! acceleration through the drive-away with the valve's opening) and `report.md`.

use std::fmt::Write;

use serde_json::json;

use super::FileSet;
use crate::config::Config;
use crate::error::HemoptError;
use crate::plan::DutyDesign;
use crate::plot::{render_svg, Panel, Series, GREY};
use crate::study::switchable::{SwitchRow, SwitchStudy, SWITCH_VARIABLES};

/// The files the study writes.
pub fn names() -> Vec<String> {
    ["switchable.json", "switchable.svg", "report.md"]
        .map(String::from)
        .to_vec()
}

/// The three files; `command` made them.
pub fn files(cfg: &Config, s: &SwitchStudy, command: &str) -> Result<FileSet, HemoptError> {
    let json = serde_json::to_string_pretty(&json!({ "rows": s.rows })).map_err(|e| {
        HemoptError::Output {
            path: "switchable.json".into(),
            message: e.to_string(),
        }
    })?;
    Ok(vec![
        ("switchable.json".into(), json.into_bytes()),
        (
            "switchable.svg".into(),
            render_svg(&panels(s))?.into_bytes(),
        ),
        ("report.md".into(), markdown(cfg, s, command).into_bytes()),
    ])
}

fn panels(s: &SwitchStudy) -> Vec<Panel> {
    let imp = |d: &DutyDesign, k: usize| d.improvements_percent()[k];
    let pick = |it: &mut dyn Iterator<Item = &DutyDesign>, k: usize| -> Vec<(f64, f64)> {
        it.filter(|d| d.feasible && d.runup_ratio.is_finite())
            .map(|d| (imp(d, 0), imp(d, k)))
            .collect()
    };
    let front: Vec<&DutyDesign> = s
        .passive_front
        .iter()
        .filter_map(|&i| s.passive_designs.get(i))
        .collect();
    let row = |name: &str, k: usize| -> Vec<(f64, f64)> {
        s.rows
            .iter()
            .filter(|r| r.design == name)
            .map(|r| {
                let y = if k == 1 {
                    r.idle_improvement_percent
                } else {
                    r.road_improvement_percent
                };
                (r.runup_improvement_percent, y)
            })
            .collect()
    };
    let mut out: Vec<Panel> = [(1, "idle"), (2, "road shake")]
        .into_iter()
        .map(|(k, what)| Panel {
            title: format!(
                "Switchable against passive: run-up against {what} (model No. 1, improvement over the baseline)"
            ),
            x_label: "run-up improvement (%)".into(),
            y_label: format!("{what} improvement (%)"),
            log_x: false,
            series: vec![
                Series::marks(
                    "passive designs evaluated (feasible)",
                    pick(&mut s.passive_designs.iter(), k),
                )
                .color(GREY),
                Series::marks("passive front (three duties)", pick(&mut front.iter().copied(), k))
                    .color(1),
                Series::highlight("passive: best two-duty design", row("passive", k)).color(2),
                Series::highlight("switchable design", row("switchable", k)).color(3),
                Series::highlight("baseline", vec![(0.0, 0.0)]).color(0),
            ],
        })
        .collect();
    let [p, w] = &s.drive_away;
    out.push(Panel {
        title: "Drive-away: the seat's W_k-weighted vertical acceleration (model No. 1)".into(),
        x_label: "time (s)".into(),
        y_label: "seat acceleration, W_k (m/s²)".into(),
        log_x: false,
        series: vec![
            Series::line(
                "passive design",
                p.iter().map(|x| (x.t_s, x.seat_wk_m_s2)).collect(),
            )
            .color(2),
            Series::line(
                "switchable design",
                w.iter().map(|x| (x.t_s, x.seat_wk_m_s2)).collect(),
            )
            .color(3),
        ],
    });
    out.push(Panel {
        title: "Drive-away: engine speed and the switchable design's valve".into(),
        x_label: "time (s)".into(),
        y_label: "valve opening u (1); engine speed / 1000 rpm".into(),
        log_x: false,
        series: vec![
            Series::line(
                "mount 1's valve opening u",
                w.iter().map(|x| (x.t_s, x.opening)).collect(),
            )
            .color(3),
            Series::line(
                "valve command",
                w.iter().map(|x| (x.t_s, x.command)).collect(),
            )
            .color(5)
            .dashed(),
            Series::line(
                "engine speed / 1000 rpm",
                w.iter().map(|x| (x.t_s, x.rpm / 1000.0)).collect(),
            )
            .color(0),
        ],
    });
    out
}

fn ratios_text(r: &SwitchRow) -> String {
    let v: Vec<String> = r
        .ratios
        .iter()
        .map(|(k, v)| format!("{k} {v:.3}"))
        .collect();
    v.join(", ")
}

fn markdown(cfg: &Config, s: &SwitchStudy, command: &str) -> String {
    let b = &s.baseline;
    let sw = cfg.switch();
    let mut m = String::new();
    let _ = writeln!(m, "# The switchable mount against the best passive one\n");
    let _ = writeln!(m, "Made by `{command}`.\n");
    let _ = writeln!(
        m,
        "Model No. 1. Baseline: run-up objective {:.6e} {}, idle seat W_k RMS {:.4e} m/s², \
         road shake {:.4e} mm, static deflection {:.2} mm (travel {:.1} mm). Improvements \
         are over the baseline: the run-up's in its mean square, idle's in the seat's \
         W_k-weighted RMS, the road's in the mounts' RMS relative motion.\n",
        b.runup_objective,
        b.objective_unit,
        b.idle_seat_wk_rms_m_s2,
        b.road_shake_rms_mm,
        b.static_deflection_mm,
        b.travel_limit_mm
    );
    let _ = writeln!(
        m,
        "**passive**: the duty study's two-duty search (ε = 1: the run-up, with neither idle \
         nor the road worse than the baseline and the static travel kept), {} evaluations \
         ({}). **switchable**: its five ratios, the second track's I_s/I_i in [{}, {}], \
         R_s/R_i in [{}, {}] and the valve's opening speed in [{}, {}] rpm, on the same \
         problem with every duty run with the controller in the loop, and the switch's \
         transient in the drive-away at most the passive design's largest seat \
         acceleration there; {} evaluations ({}), {} designs simulated. Valve time constant \
         {} s, R_v0 {:.3e} N·s/m⁵, hysteresis {} rpm, dwell {} s, period {} s, road told at \
         {} m/s² of seat acceleration held {} s ({}).\n",
        s.evaluations[0],
        s.termination[0],
        SWITCH_VARIABLES[0].1,
        SWITCH_VARIABLES[0].2,
        SWITCH_VARIABLES[1].1,
        SWITCH_VARIABLES[1].2,
        SWITCH_VARIABLES[2].1,
        SWITCH_VARIABLES[2].2,
        s.evaluations[1],
        s.termination[1],
        s.switchable_simulated,
        sw.tau_v,
        sw.r_v,
        sw.hysteresis_rpm,
        sw.dwell_s,
        sw.period_s,
        sw.road_accel_m_s2,
        sw.road_hold_s,
        if sw.road_detect { "on" } else { "off" },
    );
    let _ = writeln!(
        m,
        "Drive-away: {} rpm for {} s, then to {} rpm in {} s, held {} s; measured from {} s. \
         The switch's transient: the largest W_k-weighted seat acceleration within {} s after \
         a change of the valve command; the passive row's figure is its largest in the whole \
         drive-away (no switch), the target's reference.\n",
        cfg.idle.rpm,
        sw.drive_idle_s,
        sw.drive_rpm,
        sw.drive_ramp_s,
        sw.drive_hold_s,
        sw.drive_settle_s,
        sw.transient_s
    );
    let _ = writeln!(
        m,
        "| design | run-up (%) | idle (%) | road (%) | switch transient / largest (m/s², W_k) | ratios |"
    );
    let _ = writeln!(m, "|---|---|---|---|---|---|");
    for r in &s.rows {
        let _ = writeln!(
            m,
            "| {} | {:.1} | {:.1} | {:.1} | {:.4} | {} |",
            r.design,
            r.runup_improvement_percent,
            r.idle_improvement_percent,
            r.road_improvement_percent,
            r.switch_transient_peak_m_s2,
            ratios_text(r)
        );
    }
    let _ = writeln!(m);
    if let Some(r) = s.rows.iter().find(|r| r.design == "switchable") {
        let sched: Vec<String> = r
            .schedule
            .iter()
            .map(|(k, v)| {
                if k.ends_with("rpm") {
                    format!("{k} {v:.1}")
                } else {
                    format!("{k} {v}")
                }
            })
            .collect();
        let _ = writeln!(m, "Schedule found: {}.\n", sched.join(", "));
        let open = r.schedule.get("open_below_rpm").copied().unwrap_or(0.0);
        let close = r.schedule.get("close_above_rpm").copied().unwrap_or(0.0);
        let start = cfg.run_up.rpm_start;
        let _ = writeln!(
            m,
            "{}\n",
            if start <= open {
                format!(
                    "The run-up starts at {start} rpm, at or below the opening speed: its valve \
                     opens at once and closes at the first control instant at or above \
                     {close:.1} rpm, so the run-up's figure includes the soft mount below that \
                     speed and the switch."
                )
            } else {
                format!(
                    "The run-up starts at {start} rpm, above the opening speed: its valve stays \
                     closed throughout."
                )
            }
        );
    }
    let changes: Vec<String> = s
        .switchable
        .changes
        .iter()
        .map(|(t, open)| format!("{t:.2} s {}", if *open { "open" } else { "closed" }))
        .collect();
    let _ = writeln!(
        m,
        "The switchable design's valve in the drive-away: {}; its largest W_k seat \
         acceleration there {:.4} m/s².\n",
        if changes.is_empty() {
            "never changes".to_string()
        } else {
            changes.join(", ")
        },
        s.switchable.drive_peak_m_s2
    );
    // The targets, as figures.
    let (p, w) = (
        s.rows.iter().find(|r| r.design == "passive"),
        s.rows.iter().find(|r| r.design == "switchable"),
    );
    if let (Some(p), Some(w)) = (p, w) {
        let _ = writeln!(m, "## The targets\n");
        let gain = w.runup_improvement_percent - p.runup_improvement_percent;
        let idle = w.idle_improvement_percent - p.idle_improvement_percent;
        let road = w.road_improvement_percent - p.road_improvement_percent;
        let yes = |b: bool| if b { "met" } else { "**missed**" };
        let _ = writeln!(
            m,
            "- run-up at least 20 points over the passive design: {gain:+.1} points, {};",
            yes(gain >= 20.0)
        );
        let _ = writeln!(
            m,
            "- idle no worse than the passive design's: {idle:+.1} points, {};",
            yes(idle >= 0.0)
        );
        let _ = writeln!(
            m,
            "- road within 5 points of the passive design's: {road:+.1} points, {};",
            yes(road >= -5.0)
        );
        let _ = writeln!(
            m,
            "- the switch's transient no larger than the passive design's largest seat \
             acceleration in the drive-away: {:.4} against {:.4} m/s², {}.",
            w.switch_transient_peak_m_s2,
            p.switch_transient_peak_m_s2,
            yes(w.switch_transient_peak_m_s2 <= p.switch_transient_peak_m_s2)
        );
    }
    m
}

/// What `hemopt study switchable` prints.
#[derive(Debug, serde::Serialize)]
pub struct SwitchSummary<'a> {
    /// The folder written.
    pub out: String,
    /// The two rows.
    pub rows: &'a [SwitchRow],
    /// The estimated and the measured work.
    pub work: crate::cpu_time::WorkFigures,
}

impl<'a> SwitchSummary<'a> {
    /// The summary of `s`, written to `out`.
    pub fn of(
        s: &'a SwitchStudy,
        out: &std::path::Path,
        work: crate::cpu_time::WorkFigures,
    ) -> Self {
        SwitchSummary {
            out: out.display().to_string(),
            rows: &s.rows,
            work,
        }
    }

    /// For people.
    pub fn text(&self) -> String {
        let mut s = String::new();
        for r in self.rows {
            let _ = writeln!(
                s,
                "{:<11} run-up {:>6.1} %  idle {:>6.1} %  road {:>6.1} %  transient {:.4} m/s^2  ({})",
                r.design,
                r.runup_improvement_percent,
                r.idle_improvement_percent,
                r.road_improvement_percent,
                r.switch_transient_peak_m_s2,
                ratios_text(r)
            );
        }
        let _ = writeln!(
            s,
            "wrote {} to {} ({})",
            names().join(", "),
            self.out,
            super::studies::work_text(&self.work)
        );
        s
    }
}
