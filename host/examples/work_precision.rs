//! Work-precision of the integrators on the objective of models No. 3, 2 and 1
//! during the default run-up, through the production path (`models::evaluate`):
//! objective error against a tight reference (Rodas4, rtol = atol_frac = 1e-9)
//! versus CPU time of the evaluating thread, right-hand sides and steps; and the
//! start-transient bias of the objective: settle 0.5 s against 2.0 s (25
//! revolutions later at 1000 rpm, so the ramp starts at the same crank angle), with
//! and without a fade-in of the forcing, and the default settle against 2.0 s.
//!
//! `cargo run --release -p hemopt --example work_precision [-- MODEL …]`
//! (default: 3 2 1). The tables in `docs/performance.md` come from it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // examples and tests fail loudly

use std::time::Instant;

use hemopt::config::{Config, Method};
use hemopt::models::{self, Measures, ModelKind};
use hemopt_core::hem::DesignRatios;

/// CPU time of this thread (s), from the scheduler's own account; wall time where
/// the system has none.
fn cpu_seconds(start: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map(|ns| ns * 1e-9)
        .unwrap_or_else(|| start.elapsed().as_secs_f64())
}

fn eval(cfg: &Config, kind: ModelKind) -> (Measures, f64) {
    let start = Instant::now();
    let c0 = cpu_seconds(start);
    let e = models::evaluate(cfg, kind, &DesignRatios::baseline()).unwrap();
    (e, cpu_seconds(start) - c0)
}

fn with(method: Method, tol: f64, h_max: f64) -> Config {
    Config::default()
        .edited(|c| {
            c.integrator.method = method;
            c.integrator.rtol = tol;
            c.integrator.atol_frac = tol;
            c.integrator.h_max_s = h_max;
        })
        .unwrap()
}

fn main() {
    let args: Vec<u8> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let models_to_run = if args.is_empty() { vec![3, 2, 1] } else { args };
    for n in models_to_run {
        let kind = ModelKind::from_number(n).unwrap();
        let (reference, ref_s) = eval(&with(Method::Rodas4, 1e-9, 5e-4), kind);
        println!(
            "\n### Model No. {n}: reference J = {:.9e} {} (Rodas4 1e-9: {} steps, {:.1} s)\n",
            reference.objective,
            kind.objective_unit(),
            reference.stats.steps,
            ref_s
        );
        println!("| method | rtol = atol_frac | h_max (s) | objective error | CPU (ms) | RHS | steps | rejected |");
        println!("|---|---|---|---|---|---|---|---|");
        let rows: [(Method, &str, &[f64]); 3] = [
            (
                Method::Rosenbrock23,
                "Ros23",
                &[1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5, 1e-6],
            ),
            (
                Method::Rodas4,
                "Rodas4",
                &[1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5, 1e-6],
            ),
            (Method::Dopri5, "Dopri5", &[1e-3, 1e-4]),
        ];
        for (method, name, tols) in rows {
            for &tol in tols {
                for h_max in [5e-4, 1e-2] {
                    let (e, s) = eval(&with(method, tol, h_max), kind);
                    let err = (e.objective - reference.objective).abs() / reference.objective;
                    println!(
                        "| {name} | {tol:.0e} | {h_max:.0e} | {err:.2e} | {:.1} | {} | {} | {} |",
                        1e3 * s,
                        e.stats.rhs_evals,
                        e.stats.steps,
                        e.stats.rejected
                    );
                }
            }
        }
        // Start transient: the same run-up after a short settle and after 2 s at the
        // start speed (same crank angle at the ramp), tight tolerances.
        println!("\n| settle (s) | fade-in (s) | J | J, settle 2 s | start-transient bias |");
        println!("|---|---|---|---|---|");
        let default_settle = Config::default().run_up.t_settle_s;
        for (settle, fade) in [(0.5, 0.0), (0.5, 0.25), (default_settle, 0.0)] {
            let c = with(Method::Rodas4, 1e-7, 5e-4)
                .edited(|c| {
                    c.run_up.fade_in_s = fade;
                    c.run_up.t_settle_s = settle;
                })
                .unwrap();
            let (short, _) = eval(&c, kind);
            let c = c.edited(|c| c.run_up.t_settle_s = 2.0).unwrap();
            let (long, _) = eval(&c, kind);
            println!(
                "| {settle} | {fade} | {:.6e} | {:.6e} | {:.2e} |",
                short.objective,
                long.objective,
                (short.objective - long.objective) / long.objective
            );
        }
    }
}
