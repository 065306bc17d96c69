//! A simulation that blows up is a typed error naming the time and the state; the
//! command line reports it in one line with exit status 1; an objective is never
//! NaN or ±∞; the optimizer takes a failed evaluation as the worst and goes on.
//!
//! The divergent configuration: fixed-step RK4 on model No. 3 with
//! `integrator.rk4_step_s = 1e-2`. Each step is cut to the 0.5 ms sample interval,
//! still some hundred times the stability limit of the stiff fluid states.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use hemopt::config::{Config, Method};
use hemopt::error::HemoptError;
use hemopt::models::{self, ModelKind};
use hemopt::search::{search, Problem, SearchOptions};
use hemopt_core::hem::{DesignRatios, N_DESIGN, RATIO_MAX, RATIO_MIN};
use hemopt_core::single::SINGLE_STATE_NAMES;
use hemopt_core::OdeError;

const DIVERGENT_TOML: &str = "[integrator]\nmethod = \"rk4\"\nrk4_step_s = 1e-2\n";

fn divergent() -> Config {
    Config::default()
        .edited(|c| {
            c.integrator.method = Method::Rk4;
            c.integrator.rk4_step_s = 1e-2;
        })
        .unwrap()
}

/// A short run-up, so that each evaluation is cheap.
fn short(cfg: Config) -> Config {
    cfg.edited(|c| {
        c.run_up.t_settle_s = 0.05;
        c.run_up.t_ramp_s = 0.2;
    })
    .unwrap()
}

#[test]
fn a_blow_up_is_a_typed_error_naming_the_time_and_the_state() {
    let cfg = divergent();
    assert_eq!(Config::from_toml(DIVERGENT_TOML).unwrap(), cfg);
    let e = models::evaluate(&cfg, ModelKind::Single, &DesignRatios::baseline()).unwrap_err();
    let HemoptError::Simulation {
        error: OdeError::NonFinite { t, index },
        names,
    } = e
    else {
        panic!("not a non-finite simulation error: {e:?}");
    };
    assert!(t > 0.0 && t < 0.1, "blew up at t = {t} s");
    assert!(index < SINGLE_STATE_NAMES.len());
    assert_eq!(names, &SINGLE_STATE_NAMES[..]);
    assert_eq!(e.exit_code(), 1);
    let text = e.to_string();
    assert!(
        text.contains(&format!("`{}`", SINGLE_STATE_NAMES[index])),
        "{text}"
    );
    assert!(text.contains(" s") && text.contains("t = "), "{text}");
    assert!(!text.contains('\n'), "{text}");
}

#[test]
fn the_command_line_reports_a_blow_up_in_one_line_with_exit_1_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("div.toml"), DIVERGENT_TOML).unwrap();
    let runs: [&[&str]; 3] = [
        &[
            "--config",
            "div.toml",
            "objective",
            "--model",
            "3",
            "--json",
        ],
        &[
            "--config", "div.toml", "optimize", "--model", "3", "--budget", "5",
        ],
        &[
            "--config",
            "div.toml",
            "simulate",
            "--model",
            "3",
            "--rpm",
            "3000",
            "--duration",
            "0.05",
            "--out",
            "s.csv",
        ],
    ];
    for args in runs {
        let out = Command::new(env!("CARGO_BIN_EXE_hemopt"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("non-finite at t = "), "{args:?}: {err}");
        assert!(
            SINGLE_STATE_NAMES
                .iter()
                .any(|n| err.contains(&format!("(state `{n}`)"))),
            "{args:?} names no state: {err}"
        );
    }
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(left, ["div.toml"], "files left behind");
}

#[test]
fn an_objective_is_finite_or_an_error_never_nan_or_infinite() {
    // From a stable step to a divergent one: every outcome is a finite positive
    // objective or a simulation error.
    let mut seen = (0, 0);
    for h in [2e-5, 1e-4, 3e-4, 1e-3, 1e-2] {
        let cfg = short(divergent())
            .edited(|c| c.integrator.rk4_step_s = h)
            .unwrap();
        for design in [[1.0; N_DESIGN], [0.5; N_DESIGN], [2.0; N_DESIGN]] {
            let d = DesignRatios::new(design).unwrap();
            match models::evaluate(&cfg, ModelKind::Single, &d) {
                Ok(e) => {
                    assert!(
                        e.objective.is_finite() && e.objective > 0.0,
                        "h = {h}: {}",
                        e.objective
                    );
                    seen.0 += 1;
                }
                Err(HemoptError::Simulation { .. }) => seen.1 += 1,
                Err(e) => panic!("h = {h}: {e}"),
            }
        }
    }
    assert!(seen.0 > 0 && seen.1 > 0, "{seen:?}: both outcomes expected");
}

#[test]
fn the_optimizer_takes_a_failed_evaluation_as_worst_and_goes_on() {
    // Designs with K_r below 0.7, where the objective is smallest, diverge (RK4 at
    // 10 ms); the others evaluate.
    let good = short(Config::default());
    let bad = short(divergent());
    let failed = std::sync::atomic::AtomicU64::new(0);
    let f = |x: &[f64]| -> Result<f64, HemoptError> {
        let d = DesignRatios::new(x.try_into().unwrap())?;
        let cfg = if x[0] < 0.7 { &bad } else { &good };
        let r = models::evaluate(cfg, ModelKind::Single, &d);
        if r.is_err() {
            failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        Ok(r?.objective)
    };
    // A point asked again is told its kept value without a new simulation, so
    // DTS may see a failure more often than the model failed.
    let mut told_failed = 0;
    let problem = Problem {
        lower: vec![RATIO_MIN; N_DESIGN],
        upper: vec![RATIO_MAX; N_DESIGN],
        objective: &f,
    };
    let out = search(&problem, &SearchOptions::new(40, 3), &mut |_, _, j| {
        told_failed += u64::from(!j.is_finite())
    })
    .unwrap();
    let failed = failed.into_inner();
    assert!(failed > 0, "no evaluation failed: the test proves nothing");
    assert_eq!(out.failed, told_failed);
    // The first failure is kept, in the user's terms.
    let (_, first) = out.first_failure.as_ref().unwrap();
    assert!(first.to_string().contains("non-finite"), "{first}");
    assert!(failed <= told_failed, "{failed} failed, {told_failed} told");
    assert_eq!(out.evaluations, 40, "the search stopped early");
    assert!(out.best.f.is_finite() && out.best.f > 0.0);
    assert!(
        out.best.x[0] >= 0.7,
        "a failed design won: {:?}",
        out.best.x
    );
}
