//! Work-precision of the three integrators on model No. 3 during the default
//! run-up (the decoupler reaches its end stops): error of the transmitted force and
//! of the objective against a tight reference, versus right-hand-side evaluations
//! and time. `cargo run --release -p hemopt --example work_precision`.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples and tests fail loudly

use std::time::Instant;

use hemopt::config::Config;
use hemopt::models;
use hemopt_core::hem::DesignRatios;
use hemopt_core::objective::{simulate_sampled, BandLimitedMeanSquare};
use hemopt_core::ode::{Dopri5, Integrator, Rk4, Rosenbrock23, Tolerances};
use hemopt_core::single::{SingleMount, SINGLE_STATES};

struct Run {
    force: Vec<f64>,
    objective: f64,
    rhs: u64,
    steps: u64,
    seconds: f64,
    xd_peak: f64,
}

fn run<I: Integrator<f64, SINGLE_STATES>>(
    m: &SingleMount<f64>,
    cfg: &Config,
    mut integ: I,
) -> Option<Run> {
    let w = cfg.window().ok()?;
    let mut acc = BandLimitedMeanSquare::new(&w);
    let mut force = Vec::new();
    let mut xd_peak: f64 = 0.0;
    let t0 = Instant::now();
    simulate_sampled(m, &mut integ, &w, |t, y| {
        let f = m.transmitted_force(y);
        acc.push(t, f);
        force.push(f);
        xd_peak = xd_peak.max(y[8].abs());
    })
    .ok()?;
    let s = integ.stats();
    Some(Run {
        force,
        objective: acc.mean_square(),
        rhs: s.rhs_evals,
        steps: s.steps,
        seconds: t0.elapsed().as_secs_f64(),
        xd_peak,
    })
}

fn main() {
    let cfg = Config::default();
    let prof = cfg.run_up.profile().unwrap();
    let mut m = models::single_model(&cfg, &DesignRatios::baseline(), prof).unwrap();
    // Drive harder than the default so that the decoupler reaches its end stops
    // (the stiff case); the factor is printed with the results.
    let boost: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(3.0);
    m.forcing = m.forcing.scaled(boost);
    let atol = |frac: f64| m.atol(models::X_REF, frac);
    let reference = run(
        &m,
        &cfg,
        Dopri5::new(Tolerances::new(1e-11, atol(1e-11), 1e-15, 1e-4)),
    )
    .unwrap();
    let scale = reference.force.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    println!(
        "forcing x{boost}; reference: Dopri5 rtol 1e-11: J = {:.6e} N², {} rhs, decoupler peak {:.3} mm (X_dmax 0.5 mm)",
        reference.objective,
        reference.rhs,
        reference.xd_peak * 1e3
    );
    println!(
        "| method | setting | max force error (% of peak) | objective error (%) | rhs evals | steps | rhs per simulated s | time (ms) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let dur = cfg.window().unwrap().t_end;
    let report = |name: &str, setting: String, r: Option<Run>| match r {
        Some(r) => {
            let e = r
                .force
                .iter()
                .zip(&reference.force)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            println!(
                "| {name} | {setting} | {:.3e} | {:.3e} | {} | {} | {:.0} | {:.1} |",
                100.0 * e / scale,
                100.0 * (r.objective - reference.objective).abs() / reference.objective,
                r.rhs,
                r.steps,
                r.rhs as f64 / dur,
                1e3 * r.seconds
            );
        }
        None => println!("| {name} | {setting} | failed | | | | | |"),
    };
    for rtol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        report(
            "Rosenbrock23",
            format!("rtol {rtol:e}"),
            run(
                &m,
                &cfg,
                Rosenbrock23::adaptive(Tolerances::new(rtol, atol(rtol), 1e-15, 5e-4)),
            ),
        );
    }
    for rtol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        report(
            "Dopri5",
            format!("rtol {rtol:e}"),
            run(
                &m,
                &cfg,
                Dopri5::new(Tolerances::new(rtol, atol(rtol), 1e-15, 5e-4)),
            ),
        );
    }
    for h in [2e-6, 1e-6, 5e-7] {
        report("RK4", format!("h {h:e} s"), run(&m, &cfg, Rk4::new(h)));
    }
    for h in [1e-4, 5e-5, 2e-5, 1e-5] {
        report(
            "Rosenbrock23 fixed",
            format!("h {h:e} s"),
            run(&m, &cfg, Rosenbrock23::fixed(h)),
        );
    }
}
