//! The host DTS driver and the benchmark harness: determinism across rayon
//! thread counts, non-finite objectives, budgets and the `dts-bench` contract.

#![allow(clippy::unwrap_used)]

use hemopt::dtsbench::{self, BenchError, Method};
use hemopt::error::HemoptError;
use hemopt::search::{search, Outcome, Problem, SearchOptions};
use hemopt_core::dts::{DtsConfig, Termination};
use hemopt_core::testfns;

/// DTS over `[lower, upper]` on `f` with the core defaults and `budget` (none:
/// the default budget), observed.
fn run(
    f: &(dyn Fn(&[f64]) -> Result<f64, HemoptError> + Sync),
    lower: Vec<f64>,
    upper: Vec<f64>,
    budget: Option<u64>,
    seed: u64,
    parallel: bool,
    observer: &mut dyn FnMut(u64, &[f64], f64),
) -> Outcome {
    let n = lower.len();
    let mut o = SearchOptions::new(
        budget.unwrap_or(DtsConfig::<f64>::for_dimension(n).budget),
        seed,
    );
    o.parallel = parallel;
    let problem = Problem {
        lower,
        upper,
        objective: f,
    };
    search(&problem, &o, observer).unwrap()
}

/// What two runs must agree on.
fn key(o: &Outcome) -> String {
    format!(
        "{:?} {:?} {} {:?} {}",
        o.best, o.local_optima, o.evaluations, o.termination, o.failed
    )
}

fn shekel_run(threads: usize, seed: u64) -> (Vec<(Vec<f64>, f64)>, Outcome) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let t = testfns::by_name("shekel10").unwrap();
    pool.install(|| {
        let mut trace = Vec::new();
        let f = |x: &[f64]| Ok(t.value(x));
        let out = run(
            &f,
            vec![0.0; 4],
            vec![10.0; 4],
            None,
            seed,
            true,
            &mut |_, x, v| trace.push((x.to_vec(), v)),
        );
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
        assert_eq!(key(&o1), key(&o2));
        assert_eq!(o1.evaluations, t1.len() as u64);
    }
}

#[test]
fn parallel_and_serial_evaluation_agree() {
    let t = testfns::by_name("hartmann6").unwrap();
    let f = |x: &[f64]| Ok(t.value(x));
    let par = run(
        &f,
        vec![0.0; 6],
        vec![1.0; 6],
        None,
        8,
        true,
        &mut |_, _, _| {},
    );
    let ser = run(
        &f,
        vec![0.0; 6],
        vec![1.0; 6],
        None,
        8,
        false,
        &mut |_, _, _| {},
    );
    assert_eq!(key(&par), key(&ser));
}

#[test]
fn non_finite_values_and_errors_count_as_worst() {
    let t = testfns::by_name("goldstein-price").unwrap();
    let f = |x: &[f64]| Ok(if x[1] > 0.5 { f64::NAN } else { t.value(x) });
    let out = run(
        &f,
        vec![-2.0; 2],
        vec![2.0; 2],
        None,
        1,
        true,
        &mut |_, _, _| {},
    );
    assert!(out.failed > 0);
    assert!(out.first_failure.is_none(), "a NaN is no error");
    assert!(out.best.f.is_finite() && out.best.x[1] <= 0.5);
    assert!(t.is_success(out.best.f), "{:?}", out.best);
    let f = |x: &[f64]| {
        if x[0] < -1.0 {
            Err(HemoptError::Input {
                field: "x".into(),
                message: "solver diverged".into(),
            })
        } else {
            Ok(t.value(x))
        }
    };
    let out = run(
        &f,
        vec![-2.0; 2],
        vec![2.0; 2],
        None,
        2,
        true,
        &mut |_, _, _| {},
    );
    assert!(out.failed > 0 && out.best.f.is_finite() && out.best.x[0] >= -1.0);
    // The first failure's message is kept, with its evaluation's number.
    let (k, e) = out.first_failure.unwrap();
    assert!(
        k >= 1 && e.to_string().contains("solver diverged"),
        "{k}: {e}"
    );
}

#[test]
fn the_budget_caps_the_driver_exactly() {
    let t = testfns::by_name("hartmann3").unwrap();
    let mut count = 0;
    let f = |x: &[f64]| Ok(t.value(x));
    let out = run(
        &f,
        vec![0.0; 3],
        vec![1.0; 3],
        Some(77),
        4,
        true,
        &mut |_, _, _| count += 1,
    );
    assert_eq!(out.evaluations, 77);
    assert_eq!(count, 77);
    assert_eq!(out.termination, Termination::BudgetExhausted);
}

#[test]
fn local_optima_are_separated_and_start_with_the_global_best() {
    let t = testfns::by_name("shubert").unwrap();
    let f = |x: &[f64]| Ok(t.value(x));
    let out = run(
        &f,
        vec![-10.0; 2],
        vec![10.0; 2],
        None,
        5,
        true,
        &mut |_, _, _| {},
    );
    assert_eq!(out.local_optima.first(), Some(&out.best));
    assert!(out.local_optima.len() >= 5);
    for (i, a) in out.local_optima.iter().enumerate() {
        for b in &out.local_optima[i + 1..] {
            let d = ((a.x[0] - b.x[0]).powi(2) + (a.x[1] - b.x[1]).powi(2)).sqrt();
            assert!(d >= out.d_min, "{d}");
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
