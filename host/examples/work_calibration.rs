//! The constants of the work estimate (`host/src/work.rs`): integrator steps per
//! simulated second of each model as the engine speed and the road drive it, and
//! CPU time per step, measured under the configuration's integrator (default:
//! the built-in one) over designs across the box.
//!
//! For each model it runs, one design at a time on this thread:
//!
//! - the engine at each speed of [`SPEEDS`] (a `driven` scenario of 2.5 s): the
//!   mean steps per simulated second over the designs, the rows of
//!   `ROSENBROCK_RATE` (steps per second at each speed of `RATE_RPM`);
//! - the road with the engine off: its steps per second (`ROAD_RATE`);
//! - the CPU time per step over all those runs (`STEP_COST`, the thread's own
//!   CPU time from the scheduler);
//! - then the run-up, idle and the road of the default configuration, each
//!   estimated (`work::run_steps`) against measured, on the baseline design.
//!
//! `cargo run --release -p hemopt --example work_calibration [-- CONFIG.toml]`;
//! `docs/performance.md` records its output.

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

/// The engine speeds of the table (rpm): those of `work::RATE_RPM`.
const SPEEDS: [f64; 6] = [500.0, 1000.0, 2000.0, 3000.0, 4000.0, 6000.0];

/// Steps and thread CPU seconds of one run.
fn run(cfg: &Config, kind: ModelKind, x: &[f64], s: &Scenario) -> (f64, f64) {
    let d = cfg.design_space().unwrap().point("design", x).unwrap();
    let c0 = thread_cpu_seconds().unwrap_or(0.0);
    let m = models::measure(cfg, kind, &d, s).unwrap();
    let cpu = thread_cpu_seconds().unwrap_or(0.0) - c0;
    (m.stats.steps as f64, cpu)
}

/// Mean steps per simulated second over the designs, with the totals.
fn rate(cfg: &Config, kind: ModelKind, s: &Scenario, total: &mut (f64, f64)) -> f64 {
    let mut r = 0.0;
    for x in &DESIGNS {
        let (n, c) = run(cfg, kind, x, s);
        total.0 += n;
        total.1 += c;
        r += n / s.seconds();
    }
    r / DESIGNS.len() as f64
}

fn main() {
    let cfg = match std::env::args().nth(1) {
        Some(p) => Config::from_file(std::path::Path::new(&p)).unwrap(),
        None => Config::default(),
    };
    println!("under {:?}\n", cfg.integrator);
    println!("| model | steps per simulated second at {SPEEDS:?} rpm | road, engine off | CPU per step (µs) |");
    println!("|---|---|---|---|");
    let mut checks = Vec::new();
    for kind in MODELS {
        let mut total = (0.0, 0.0);
        let rates: Vec<f64> = SPEEDS
            .iter()
            .map(|&rpm| {
                let s = Scenario::driven(&cfg, SpeedProfile::constant(rpm).unwrap(), 2.5).unwrap();
                rate(&cfg, kind, &s, &mut total)
            })
            .collect();
        let road = rate(
            &cfg,
            kind,
            &Scenario::new(&cfg, Duty::Road).unwrap(),
            &mut total,
        );
        let shown: Vec<String> = rates.iter().map(|r| format!("{r:.0}")).collect();
        println!(
            "| No. {} | {} | {road:.0} | {:.2} |",
            kind.number(),
            shown.join(", "),
            1e6 * total.1 / total.0
        );
        for duty in [Duty::RunUp, Duty::Idle, Duty::Road, Duty::IdleRoad] {
            let s = Scenario::new(&cfg, duty).unwrap();
            let (n, _) = run(&cfg, kind, &DESIGNS[0], &s);
            let (est, _) = hemopt::work::run_steps(&cfg, kind, &s);
            checks.push(format!(
                "| No. {} | {} | {est:.0} | {n:.0} | {:.2} |",
                kind.number(),
                duty.name(),
                est / n
            ));
        }
    }
    println!("\n| model | duty | estimated steps | measured steps (baseline) | ratio |");
    println!("|---|---|---|---|---|");
    for c in checks {
        println!("{c}");
    }
}
