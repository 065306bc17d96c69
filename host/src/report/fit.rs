//! The documents of `hemopt fit`: `fit.toml` (a `[hem]` table of the fitted
//! values for `--config`, each with its standard error in a comment),
//! `fit.md` (values, standard errors, correlations, warnings, starts),
//! `fit.csv` (each measured point beside the fitted model's) and `fit.svg`
//! (measured against fitted |K| and loss angle, per amplitude), and the JSON
//! document of `--json`.

use std::fmt::Write as _;

use hemopt_core::hem::{hem_parameter, Decoupler, HemRaw, HEM_PARAMETERS};
use serde_json::{json, Value};

use crate::config::hem::engineering;
use crate::error::{bound, HemoptError};
use crate::fit::FitOutcome;
use crate::plot::{render_svg, Panel, Series};
use crate::report::csv::csv_bytes;
use crate::report::FileSet;

/// Every file name a fit writes.
pub fn names() -> Vec<String> {
    ["fit.toml", "vehicle.toml", "fit.md", "fit.csv", "fit.svg"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// What the documents say about the run: the data files and the command.
#[derive(Debug, Clone)]
pub struct FitRun<'a> {
    /// The data files, as given.
    pub files: &'a [String],
    /// The command line that made them.
    pub command: &'a str,
    /// The configuration with the fitted mount in models No. 1 and 2
    /// ([`crate::fit::vehicle`]).
    pub vehicle: &'a crate::config::Config,
}

/// A value and its standard error as a person reads them: `1.67e3 N/m
/// (0.3 %)`, or why there is none.
fn std_error_text(p: &crate::fit::FittedParameter) -> String {
    match (p.std_error, p.relative_std_error) {
        (Some(se), Some(rel)) => format!(
            "{} {} ({} %)",
            significant(se),
            p.unit,
            significant(100.0 * rel)
        ),
        _ => "not determined by the data".into(),
    }
}

/// `x` to three significant digits, as hemopt writes numbers.
fn significant(x: f64) -> String {
    let r: f64 = format!("{x:.2e}").parse().unwrap_or(x);
    crate::error::num(r)
}

/// `x` to six significant digits: far finer than any fit determines a
/// parameter, and short to read.
fn rounded(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// The distinct amplitudes of the data (mm), in increasing order.
pub fn amplitudes(o: &FitOutcome) -> Vec<f64> {
    let mut a: Vec<f64> = o.points.iter().map(|(m, _)| m.amplitude_mm).collect();
    a.sort_by(f64::total_cmp);
    a.dedup();
    a
}

/// `fit.toml`: the fitted values, then the configuration's other `[hem]`
/// values that differ from the built-in ones, so that `--config fit.toml`
/// gives the fitted mount.
pub fn toml(o: &FitOutcome, base: &HemRaw<f64>, run: &FitRun) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The mount's parameters fitted by `{}` to {} measured points ({}),",
        run.command,
        o.points.len(),
        run.files.join(", ")
    );
    let _ = writeln!(
        s,
        "# residual RMS {} (|K| {} %, loss angle {} deg). Give this file to --config, or copy",
        significant(o.residual_rms),
        significant(o.stiffness_rms_percent),
        significant(o.loss_angle_rms_deg)
    );
    let _ = writeln!(
        s,
        "# the table into a configuration (only [hem] is here). Each comment gives the standard error."
    );
    s.push_str("[hem]\n");
    for p in &o.parameters {
        let (meaning, symbol) =
            hem_parameter(p.name).map_or(("", ""), |(_, q)| (q.meaning, q.symbol));
        let _ = writeln!(
            s,
            "# {meaning} {symbol} ({}): fitted, standard error {}{}",
            p.unit,
            std_error_text(p),
            if p.at_bound {
                ", at a bound of the fit"
            } else {
                ""
            }
        );
        let _ = writeln!(s, "{} = {}", p.name, engineering(rounded(p.value)));
    }
    let builtin = HemRaw::<f64>::baseline();
    let mut kept = String::new();
    for ((spec, v), d) in HEM_PARAMETERS
        .iter()
        .zip(base.values())
        .zip(builtin.values())
    {
        if v.to_bits() != d.to_bits() && !o.parameters.iter().any(|p| p.name == spec.name) {
            let _ = writeln!(kept, "{} = {}", spec.name, engineering(v));
        }
    }
    if base.bell != builtin.bell {
        let _ = writeln!(kept, "bell = {}", base.bell);
    }
    if base.decoupler != builtin.decoupler {
        let name = match base.decoupler {
            Decoupler::Nonlinear => "nonlinear",
            Decoupler::Locked => "locked",
            Decoupler::Free => "free",
        };
        let _ = writeln!(kept, "decoupler = \"{name}\"");
    }
    if !kept.is_empty() {
        s.push_str("# From the configuration the fit started from (not fitted):\n");
        s.push_str(&kept);
    }
    s
}

/// The fitted values as `(key, value)`, rounded as `fit.toml` writes them.
pub fn fitted_values(o: &FitOutcome) -> Vec<(&'static str, f64)> {
    o.parameters
        .iter()
        .map(|p| (p.name, rounded(p.value)))
        .collect()
}

/// `vehicle.toml`: the whole configuration the fit started from, with the fitted
/// mount in models No. 1 and 2 (the rule of [`crate::fit::vehicle`]).
pub fn vehicle_toml(o: &FitOutcome, run: &FitRun) -> String {
    format!(
        "# The configuration with the mount fitted by `{}` ({} points, residual RMS {}),\n\
         # for models No. 1 and 2: [hem] holds the fitted fluid; a fitted k_r or c_r scales\n\
         # every direction of every mount's rubber in [[vehicle.powertrain.mounts]] by its\n\
         # ratio to the built-in [hem] value (docs/fit.md). Give it to --config.\n{}",
        run.command,
        o.points.len(),
        significant(o.residual_rms),
        run.vehicle.to_toml()
    )
}

/// How long a fit took: wall time and its work (estimated and measured CPU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitTime {
    /// Wall time of the fit (s).
    pub seconds: f64,
    /// The estimate it was admitted with and the process's CPU time (s).
    pub work: crate::cpu_time::WorkFigures,
}

/// What `hemopt fit` prints: the residual, each parameter with its standard
/// error, the warnings and the files written into `out`.
pub fn text(o: &FitOutcome, time: &FitTime, out: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}fitted {} parameters to {} points in {:.0} s ({:.0} CPU-s): residual RMS {:.3e} (|K| {:.2} %, loss angle {:.3} deg)",
        if o.poor { "POOR FIT: " } else { "" },
        o.parameters.len(),
        o.points.len(),
        time.seconds,
        time.work.cpu_s,
        o.residual_rms,
        o.stiffness_rms_percent,
        o.loss_angle_rms_deg
    );
    for p in &o.parameters {
        let err = match (p.std_error, p.relative_std_error) {
            (Some(se), Some(r)) => format!("± {se:.2e} {} ({:.2e} %)", p.unit, 100.0 * r),
            _ => "(not determined by the data)".into(),
        };
        let _ = writeln!(
            s,
            "  {:<8} = {:>11.4e} {:<10} {err}",
            p.name, p.value, p.unit
        );
    }
    for w in &o.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    let _ = writeln!(
        s,
        "wrote fit.toml (for model No. 3 and dynstiff), vehicle.toml (for models No. 1 and 2; give either to --config), fit.md, fit.csv and fit.svg to {out}"
    );
    s
}

/// `fit.md`: the fitted values with their standard errors, correlations,
/// warnings and starts.
pub fn markdown(o: &FitOutcome, run: &FitRun) -> String {
    let mut s = String::from("# Mount parameters fitted to measured dynamic stiffness\n\n");
    let amps: Vec<String> = amplitudes(o).iter().map(|a| bound(*a)).collect();
    let _ = writeln!(
        s,
        "`{}`: {} points from {} at amplitudes {} mm. Residual RMS {} (|K| {} %, loss angle {} deg); {} of {} starts reached the best fit (start {}).\n",
        run.command,
        o.points.len(),
        run.files.join(", "),
        amps.join(", "),
        significant(o.residual_rms),
        significant(o.stiffness_rms_percent),
        significant(o.loss_angle_rms_deg),
        o.starts_at_best,
        o.starts.len(),
        o.best_start + 1
    );
    if o.poor {
        s.push_str("**A poor fit**: the model with these values does not describe the data (see the first warning).\n\n");
    }
    s.push_str("| parameter | symbol | unit | start | fitted | standard error |\n|---|---|---|---|---|---|\n");
    for p in &o.parameters {
        let symbol = hem_parameter(p.name).map_or("", |(_, q)| q.symbol);
        let _ = writeln!(
            s,
            "| {} | {symbol} | {} | {} | {} | {}{} |",
            p.name,
            p.unit,
            significant(p.start),
            significant(p.value),
            std_error_text(p),
            if p.at_bound { ", at a bound" } else { "" }
        );
    }
    s.push_str("\n## Correlation of the estimates\n\n|");
    for p in &o.parameters {
        let _ = write!(s, " | {}", p.name);
    }
    s.push_str(" |\n|---|");
    for _ in &o.parameters {
        s.push_str("---|");
    }
    s.push('\n');
    for (p, row) in o.parameters.iter().zip(&o.correlation) {
        let _ = write!(s, "| {}", p.name);
        for c in row {
            match c {
                Some(c) => {
                    let _ = write!(s, " | {c:.3}");
                }
                None => s.push_str(" | –"),
            }
        }
        s.push_str(" |\n");
    }
    s.push_str("\n## Warnings\n\n");
    if o.warnings.is_empty() {
        s.push_str("None: every fitted parameter is determined by the data.\n");
    }
    for w in &o.warnings {
        let _ = writeln!(s, "- {w}");
    }
    s.push_str("\n## Starts\n\n| start | residual RMS | iterations | evaluations | stop |\n|---|---|---|---|---|\n");
    for (k, st) in o.starts.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            k + 1,
            significant(st.residual_rms),
            st.iterations,
            st.evaluations,
            st.stop
        );
    }
    s
}

/// The header of `fit.csv`.
pub const CSV_HEADER: [&str; 8] = [
    "file",
    "line",
    "amplitude_mm",
    "frequency_hz",
    "stiffness_n_per_m",
    "fitted_stiffness_n_per_m",
    "loss_angle_deg",
    "fitted_loss_angle_deg",
];

/// `fit.csv`: each measured point (file numbered from 1, line) beside the
/// fitted model's.
pub fn csv(o: &FitOutcome) -> Result<Vec<u8>, HemoptError> {
    let rows: Vec<Vec<f64>> = o
        .points
        .iter()
        .map(|(m, p)| {
            vec![
                (m.file + 1) as f64,
                m.line as f64,
                m.amplitude_mm,
                m.frequency_hz,
                m.stiffness_n_per_m,
                p.stiffness_n_per_m,
                m.loss_angle_deg,
                p.loss_angle_deg,
            ]
        })
        .collect();
    csv_bytes(&CSV_HEADER, &rows)
}

/// `fit.svg`: measured (marks) against fitted (lines) |K| and loss angle,
/// one colour per amplitude.
pub fn svg(o: &FitOutcome) -> Result<Vec<u8>, HemoptError> {
    let amps = amplitudes(o);
    let series = |stiffness: bool| -> Vec<Series> {
        let mut out = Vec::new();
        for fitted in [false, true] {
            for &a in &amps {
                let mut pts: Vec<(f64, f64)> = o
                    .points
                    .iter()
                    .filter(|(m, _)| m.amplitude_mm == a)
                    .map(|(m, p)| {
                        let y = match (stiffness, fitted) {
                            (true, false) => m.stiffness_n_per_m / 1e3,
                            (true, true) => p.stiffness_n_per_m / 1e3,
                            (false, false) => m.loss_angle_deg,
                            (false, true) => p.loss_angle_deg,
                        };
                        (m.frequency_hz, y)
                    })
                    .collect();
                pts.sort_by(|x, y| x.0.total_cmp(&y.0));
                let name = format!(
                    "{} mm {}",
                    bound(a),
                    if fitted { "fitted" } else { "measured" }
                );
                out.push(if fitted {
                    Series::line(name, pts)
                } else {
                    Series::marks(name, pts)
                });
            }
        }
        out
    };
    let panels = [
        Panel {
            title: "HEM dynamic stiffness: measured and fitted".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "|K| (kN/m)".into(),
            log_x: true,
            series: series(true),
        },
        Panel {
            title: "loss angle: measured and fitted".into(),
            x_label: "frequency (Hz)".into(),
            y_label: "loss angle (deg)".into(),
            log_x: true,
            series: series(false),
        },
    ];
    Ok(render_svg(&panels)?.into_bytes())
}

/// Every document of a fit.
pub fn files(o: &FitOutcome, base: &HemRaw<f64>, run: &FitRun) -> Result<FileSet, HemoptError> {
    Ok(vec![
        ("fit.toml".into(), toml(o, base, run).into_bytes()),
        ("vehicle.toml".into(), vehicle_toml(o, run).into_bytes()),
        ("fit.md".into(), markdown(o, run).into_bytes()),
        ("fit.csv".into(), csv(o)?),
        ("fit.svg".into(), svg(o)?),
    ])
}

/// The JSON document of `hemopt fit --json` (names as in the configuration,
/// SI units; `null` for a standard error the data do not give).
pub fn json(o: &FitOutcome, out: &str, time: &FitTime) -> Value {
    let parameters: Vec<Value> = o
        .parameters
        .iter()
        .map(|p| {
            json!({
                "name": p.name,
                "value": p.value,
                "std_error": p.std_error,
                "relative_std_error": p.relative_std_error,
                "unit": p.unit,
                "start": p.start,
                "at_bound": p.at_bound,
            })
        })
        .collect();
    let starts: Vec<Value> = o
        .starts
        .iter()
        .map(|s| {
            json!({
                "residual_rms": s.residual_rms,
                "iterations": s.iterations,
                "evaluations": s.evaluations,
                "stop": s.stop,
            })
        })
        .collect();
    let names: Vec<&str> = o.parameters.iter().map(|p| p.name).collect();
    json!({
        "parameters": parameters,
        "residual_rms": o.residual_rms,
        "stiffness_rms_percent": o.stiffness_rms_percent,
        "loss_angle_rms_deg": o.loss_angle_rms_deg,
        "correlation": {"names": names, "matrix": o.correlation},
        "warnings": o.warnings,
        "weak_direction": o.weak_direction.as_ref().map(|w| json!({
            "parameters": w.parameters,
            "correlation": w.correlation,
        })),
        "poor_fit": o.poor,
        "points": o.points.len(),
        "amplitudes_mm": amplitudes(o),
        "starts": starts,
        "best_start": o.best_start + 1,
        "starts_at_best": o.starts_at_best,
        "evaluations": o.evaluations,
        "seconds": time.seconds,
        "work": time.work,
        "out": out,
    })
}
