//! The host DTS driver and the benchmark harness: determinism across rayon
//! thread counts, non-finite objectives, budgets and the `dts-bench` contract.

#![allow(clippy::unwrap_used)]

use hemopt::dts_driver::{minimize, minimize_fallible, minimize_observed, DriverOptions};
use hemopt::dtsbench::{self, BenchError, Method};
use hemopt_core::dts::Termination;
use hemopt_core::testfns;

fn shekel_run(
    threads: usize,
    seed: u64,
) -> (Vec<([f64; 4], f64)>, hemopt::dts_driver::DtsOutcome<4>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let t = testfns::by_name("shekel10").unwrap();
    let options = DriverOptions::for_dimension(4);
    assert!(options.parallel);
    pool.install(|| {
        let mut trace = Vec::new();
        let out = minimize_observed(
            |x: &[f64; 4]| t.value(x),
            [0.0; 4],
            [10.0; 4],
            &options,
            seed,
            |_, x, v| trace.push((*x, v)),
        )
        .unwrap();
        (trace, out)
    })
}

#[test]
fn runs_are_bit_identical_for_one_and_two_threads() {
    for seed in [3, 17] {
        let (t1, o1) = shekel_run(1, seed);
        let (t2, o2) = shekel_run(2, seed);
        assert_eq!(t1.len(), t2.len());
        for ((x1, v1), (x2, v2)) in t1.iter().zip(t2.iter()) {
            for (a, b) in x1.iter().zip(x2.iter()) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
            assert_eq!(v1.to_bits(), v2.to_bits());
        }
        assert_eq!(o1, o2);
        assert_eq!(o1.evaluations, t1.len() as u64);
    }
}

#[test]
fn parallel_and_serial_evaluation_agree() {
    let t = testfns::by_name("hartmann6").unwrap();
    let mut options = DriverOptions::for_dimension(6);
    let par = minimize(|x: &[f64; 6]| t.value(x), [0.0; 6], [1.0; 6], &options, 8).unwrap();
    options.parallel = false;
    let ser = minimize(|x: &[f64; 6]| t.value(x), [0.0; 6], [1.0; 6], &options, 8).unwrap();
    assert_eq!(par, ser);
}

#[test]
fn non_finite_values_and_errors_count_as_worst() {
    let t = testfns::by_name("goldstein-price").unwrap();
    let options = DriverOptions::for_dimension(2);
    let out = minimize(
        |x: &[f64; 2]| if x[1] > 0.5 { f64::NAN } else { t.value(x) },
        [-2.0; 2],
        [2.0; 2],
        &options,
        1,
    )
    .unwrap();
    assert!(out.non_finite > 0);
    assert!(out.best.f.is_finite() && out.best.x[1] <= 0.5);
    assert!(t.is_success(out.best.f), "{:?}", out.best);
    let out = minimize_fallible(
        |x: &[f64; 2]| {
            if x[0] < -1.0 {
                Err("solver diverged")
            } else {
                Ok(t.value(x))
            }
        },
        [-2.0; 2],
        [2.0; 2],
        &options,
        2,
    )
    .unwrap();
    assert!(out.non_finite > 0 && out.best.f.is_finite() && out.best.x[0] >= -1.0);
}

#[test]
fn the_budget_caps_the_driver_exactly() {
    let t = testfns::by_name("hartmann3").unwrap();
    let mut options = DriverOptions::for_dimension(3);
    options.config.budget = 77;
    let mut count = 0;
    let out = minimize_observed(
        |x: &[f64; 3]| t.value(x),
        [0.0; 3],
        [1.0; 3],
        &options,
        4,
        |_, _, _| count += 1,
    )
    .unwrap();
    assert_eq!(out.evaluations, 77);
    assert_eq!(count, 77);
    assert_eq!(out.termination, Termination::BudgetExhausted);
}

#[test]
fn local_optima_are_separated_and_start_with_the_global_best() {
    let t = testfns::by_name("shubert").unwrap();
    let options = DriverOptions::for_dimension(2);
    let out = minimize(
        |x: &[f64; 2]| t.value(x),
        [-10.0; 2],
        [10.0; 2],
        &options,
        5,
    )
    .unwrap();
    assert_eq!(out.local_optima.first(), Some(&out.best));
    assert!(out.local_optima.len() >= 5);
    for (i, a) in out.local_optima.iter().enumerate() {
        for b in &out.local_optima[i + 1..] {
            let d = ((a.x[0] - b.x[0]).powi(2) + (a.x[1] - b.x[1]).powi(2)).sqrt();
            assert!(d >= options.config.d_min, "{d}");
        }
    }
}

#[test]
fn bench_report_has_the_contract_fields() {
    let r = dtsbench::run("branin", 12, 7, None).unwrap();
    let v = serde_json::to_value(&r).unwrap();
    for key in [
        "function",
        "dimension",
        "runs",
        "success_rate",
        "mean_evaluations",
        "median_evaluations",
        "mean_error",
        "mean_total_evaluations",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["function"], "branin");
    assert_eq!(v["dimension"], 2);
    assert_eq!(v["runs"], 12);
    assert!(r.success_rate >= 0.9);
    let m = r.mean_evaluations.unwrap();
    assert!(m <= r.mean_total_evaluations);
    // Deterministic.
    assert_eq!(r, dtsbench::run("branin", 12, 7, None).unwrap());
}

#[test]
fn bench_rejects_unknown_functions_and_lists_the_names() {
    let e = dtsbench::run("rastrigin", 1, 0, None).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, BenchError::UnknownFunction { .. }));
    for name in testfns::NAMES {
        assert!(msg.contains(name), "{msg}");
    }
    assert_eq!(
        dtsbench::run("branin", 0, 0, None).unwrap_err(),
        BenchError::NoRuns
    );
    assert_eq!(
        dtsbench::run("branin", 1, 0, Some(0)).unwrap_err(),
        BenchError::ZeroBudget
    );
}

#[test]
fn bench_budget_bounds_every_run_and_baselines_run() {
    let r = dtsbench::run("shekel5", 8, 1, Some(150)).unwrap();
    assert!(r.mean_total_evaluations <= 150.0);
    for method in [Method::MultistartNelderMead, Method::RandomSearch] {
        let b = dtsbench::run_method(method, "zakharov2", 8, 1, Some(300)).unwrap();
        assert!(b.mean_total_evaluations <= 300.0);
        assert_eq!(b.method, method);
    }
    let nm =
        dtsbench::run_method(Method::MultistartNelderMead, "de-joung", 8, 1, Some(2000)).unwrap();
    assert_eq!(nm.success_rate, 1.0);
}
