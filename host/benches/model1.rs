//! One objective evaluation of model No. 1 (13-DOF vehicle, three HEMs) at the
//! default run-up (1000 → 5000 rpm: 0.5 s settle, 4 s ramp; 2 kHz samples, 200 Hz
//! band, average over the ramp), with Rosenbrock 2(3) and the structured Jacobian.
//!
//! Before the timed runs it prints a comparison of integrators: RHS evaluations,
//! steps, time and the objective's error against a tight-tolerance reference.
//! `HEMOPT_BENCH_REPORT=0` skips that comparison.

#![allow(clippy::unwrap_used)]

use std::time::Instant;

use criterion::Criterion;
use hemopt::engine::EngineConfig;
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::full::{FullVehicleModel, FULL_STATES};
use hemopt::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES};
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};
use hemopt_core::objective::{band_limited_mean_square, Model, Window};
use hemopt_core::ode::{Dopri5, Integrator, Rosenbrock, RosenbrockMethod, Stats, Tolerances, Work};

const X_REF: f64 = 1e-3;

thread_local! {
    static LAST_CPU: std::cell::Cell<f64> = const { std::cell::Cell::new(f64::NAN) };
}
const H_MAX: f64 = 5e-4;

fn profile() -> SpeedProfile<f64> {
    SpeedProfile::run_up(1000.0, 5000.0, 0.5, 4.0).unwrap()
}

fn window() -> Window<f64> {
    Window::new(2000.0, 200.0, 0.5, 4.5).unwrap()
}

fn model1(analytic: bool) -> FullVehicleModel {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    let mut m = FullVehicleModel::new(
        &VehicleConfig::default(),
        &hem,
        &DesignRatios::baseline(),
        EngineConfig::default().coefficients(),
        profile(),
    )
    .unwrap();
    m.set_analytic_jacobian(analytic);
    m
}

fn model2() -> PowertrainModel {
    let hem = HemParams::new(HemRaw::baseline()).unwrap();
    PowertrainModel::new(
        &VehicleConfig::default().powertrain,
        &hem,
        &DesignRatios::baseline(),
        EngineConfig::default().coefficients(),
        profile(),
    )
    .unwrap()
}

/// On-CPU time of this thread (s), from `/proc/thread-self/schedstat` (NaN elsewhere).
fn cpu_time() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn run<M: Model<f64, N>, I: Integrator<f64, N>, const N: usize>(
    m: &M,
    mut integ: I,
) -> (f64, Stats, f64) {
    let t0 = Instant::now();
    let c0 = cpu_time();
    let r = band_limited_mean_square(m, &mut integ, &window());
    let dt = t0.elapsed().as_secs_f64();
    let cpu = cpu_time() - c0;
    LAST_CPU.with(|c| c.set(cpu));
    match r {
        Ok(acc) => (acc.mean_square(), integ.stats(), dt),
        Err(e) => {
            eprintln!("  failed: {e}");
            (f64::NAN, integ.stats(), dt)
        }
    }
}

fn tol<const N: usize>(rtol: f64, atol: [f64; N]) -> Tolerances<f64, N> {
    Tolerances::new(rtol, atol, 1e-14, H_MAX).unwrap()
}

fn rb<const N: usize>(rtol: f64, atol: [f64; N]) -> Rosenbrock<f64, N> {
    Rosenbrock::adaptive(
        RosenbrockMethod::Ros23,
        Tolerances::new(rtol, atol, 1e-14, H_MAX).unwrap(),
    )
}

fn dp<const N: usize>(rtol: f64, atol: [f64; N]) -> Dopri5<f64, N> {
    Dopri5::new(Tolerances::new(rtol, atol, 1e-14, H_MAX).unwrap())
}

fn line(name: &str, (j, s, t): (f64, Stats, f64), reference: f64) {
    println!(
        "| {name} | {j:.6e} | {:.2e} | {} | {} | {} | {:.3} | {:.3} |",
        ((j - reference) / reference).abs(),
        s.steps,
        s.rejected,
        s.rhs_evals,
        t,
        LAST_CPU.with(|c| c.get())
    );
}

fn report() {
    let m = model1(true);
    let atol = |frac: f64| m.atol(X_REF, frac);
    println!("model No. 1, default run-up");
    let reference = run::<_, _, FULL_STATES>(&m, dp(1e-9, atol(1e-9)));
    let ref_rb = run::<_, _, FULL_STATES>(
        &m,
        hemopt::vehicle::rosenbrock(RosenbrockMethod::Ros23, tol(1e-7, atol(1e-7))),
    );
    println!(
        "reference J = {:.9e} (Dopri5 rtol 1e-9, {} steps, {:.2} s); structured Rosenbrock23 rtol 1e-7: {:.9e} ({:.1e})",
        reference.0,
        reference.1.steps,
        reference.2,
        ref_rb.0,
        ((ref_rb.0 - reference.0) / reference.0).abs()
    );
    println!("| integrator | J | rel. error | steps | rejected | RHS evals | wall (s) | CPU (s) |");
    println!("|---|---|---|---|---|---|---|---|");
    for t in [1e-3, 1e-4, 1e-5] {
        let r = run::<_, _, FULL_STATES>(
            &m,
            hemopt::vehicle::rosenbrock(RosenbrockMethod::Ros23, tol(t, atol(t))),
        );
        line(
            &format!("structured Rosenbrock23, rtol = atol_frac = {t:e}"),
            r,
            reference.0,
        );
    }
    for t in [1e-3, 1e-4] {
        let r = run::<_, _, FULL_STATES>(&m, rb(t, atol(t)));
        line(
            &format!("core Rosenbrock23 (dense LU), analytic J, {t:e}"),
            r,
            reference.0,
        );
    }
    let fd = model1(false);
    let r = run::<_, _, FULL_STATES>(&fd, rb(1e-4, atol(1e-4)));
    line(
        "core Rosenbrock23 (dense LU), FD Jacobian, 1e-4",
        r,
        reference.0,
    );
    for t in [1e-4, 1e-6] {
        let r = run::<_, _, FULL_STATES>(&m, dp(t, atol(t)));
        line(&format!("Dopri5, {t:e}"), r, reference.0);
    }
    let m2 = model2();
    let a2 = m2.atol(X_REF, 1e-4);
    let r = run::<_, _, POWERTRAIN_STATES>(
        &m2,
        hemopt::vehicle::rosenbrock(RosenbrockMethod::Ros23, tol(1e-4, a2)),
    );
    println!(
        "model No. 2, structured Rosenbrock23 1e-4: J = {:.6e} N², {} steps, {} RHS, {:.3} s",
        r.0, r.1.steps, r.1.rhs_evals, r.2
    );
    let r = run::<_, _, POWERTRAIN_STATES>(&m2, rb(1e-4, a2));
    println!(
        "model No. 2, core Rosenbrock23 1e-4: J = {:.6e} N², {} steps, {} RHS, {:.3} s",
        r.0, r.1.steps, r.1.rhs_evals, r.2
    );
}

fn main() {
    if std::env::var("HEMOPT_BENCH_REPORT")
        .map(|v| v != "0")
        .unwrap_or(true)
    {
        report();
    }
    let mut c = Criterion::default().sample_size(10).configure_from_args();
    let m = model1(true);
    let atol = m.atol(X_REF, 1e-4);
    c.bench_function("model1_objective_structured_rosenbrock23_1e-4", |b| {
        b.iter(|| {
            run::<_, _, FULL_STATES>(
                &m,
                hemopt::vehicle::rosenbrock(RosenbrockMethod::Ros23, tol(1e-4, atol)),
            )
            .0
        })
    });
    c.bench_function("model1_objective_core_rosenbrock23_1e-4", |b| {
        b.iter(|| run::<_, _, FULL_STATES>(&m, rb(1e-4, atol)).0)
    });
    c.final_summary();
}
