//! The constants of the work estimate (`host/src/work.rs`): integrator steps per
//! simulated second of each model as the engine speed and the road drive it, and
//! CPU time per step, measured under the configuration's integrator (default:
//! the built-in one) on a set of designs across the box.
//!
//! For each model it runs, one design at a time on this thread:
//!
//! - the engine at constant speeds from 500 to 6000 rpm (a `driven` scenario of
//!   2 s after 0.5 s), and the road with the engine off: steps per simulated
//!   second against the speed, fitted by least squares as
//!   `base + per_krpm · rpm/1000` (above the sample rate), and the road's
//!   excess over the still ground with the engine off;
//! - the CPU time per step over all runs (the thread's own, from the scheduler).
//!
//! `cargo run --release -p hemopt --example work_calibration [-- CONFIG.toml]`
//! prints the rows of `ROSENBROCK_RATE` and `STEP_COST` and the run-up's
//! estimated against measured steps; `docs/performance.md` records them.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples fail loudly

use hemopt::config::Config;
use hemopt::cpu_time::thread_cpu_seconds;
use hemopt::models::{self, ModelKind, MODELS};
use hemopt::scenario::{Duty, Scenario};
use hemopt_core::excitation::SpeedProfile;

/// Designs across the box: the baseline and four corners.
const DESIGNS: [[f64; 5]; 5] = [
    [1.0; 5],
    [0.5, 2.0, 0.5, 2.0, 2.0],
    [2.0, 0.5, 2.0, 0.5, 0.5],
    [0.5, 0.5, 0.5, 0.5, 0.5],
    [2.0, 2.0, 2.0, 2.0, 2.0],
];

/// Steps, simulated seconds and thread CPU seconds of one run.
fn run(cfg: &Config, kind: ModelKind, x: &[f64], s: &Scenario) -> (f64, f64, f64) {
    let d = cfg.design_space().unwrap().point("design", x).unwrap();
    let c0 = thread_cpu_seconds().unwrap_or(0.0);
    let m = models::measure(cfg, kind, &d, s).unwrap();
    let cpu = thread_cpu_seconds().unwrap_or(0.0) - c0;
    (m.stats.steps as f64, s.seconds(), cpu)
}

/// Least squares `y = a + b x`.
fn line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / n, sy / n);
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let b = sxy / sxx;
    (my - b * mx, b)
}

fn main() {
    let cfg = match std::env::args().nth(1) {
        Some(p) => Config::from_file(std::path::Path::new(&p)).unwrap(),
        None => Config::default(),
    };
    let fs = cfg.objective.sample_rate_hz;
    println!(
        "steps per simulated second and CPU per step under {:?}\n",
        cfg.integrator
    );
    println!("| model | base | per_krpm | road | CPU per step (µs) | run-up steps: estimated / measured |");
    println!("|---|---|---|---|---|---|");
    for kind in MODELS {
        let mut points = Vec::new();
        let (mut steps, mut cpu) = (0.0, 0.0);
        for rpm in [500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0] {
            let s = Scenario::driven(&cfg, SpeedProfile::constant(rpm).unwrap(), 2.5).unwrap();
            for x in &DESIGNS {
                let (n, t, c) = run(&cfg, kind, x, &s);
                steps += n;
                cpu += c;
                // Above the sample rate, where the tolerance sets the step.
                if n / t > 1.2 * fs {
                    points.push((rpm / 1000.0, n / t));
                }
            }
        }
        let (base, per_krpm) = line(&points);
        // The road, engine off: its rate over the fit's base.
        let road = Scenario::new(&cfg, Duty::Road).unwrap();
        let mut road_rate = Vec::new();
        for x in &DESIGNS {
            let (n, t, c) = run(&cfg, kind, x, &road);
            steps += n;
            cpu += c;
            road_rate.push(n / t);
        }
        let road_mean = road_rate.iter().sum::<f64>() / road_rate.len() as f64;
        let up = Scenario::run_up(&cfg).unwrap();
        let (n, _, c) = run(&cfg, kind, &DESIGNS[0], &up);
        steps += n;
        cpu += c;
        let (est, _) = hemopt::work::run_steps(&cfg, kind, &up);
        println!(
            "| No. {} | {base:.0} | {per_krpm:.0} | {:.0} | {:.2} | {est:.0} / {n:.0} |",
            kind.number(),
            (road_mean - base).max(0.0),
            1e6 * cpu / steps,
        );
    }
}
