//! Properties of Directed Tabu Search on random smooth functions (random convex
//! quadratics and random Gaussian mixtures) over random boxes with random
//! budgets: every asked point lies in the box, the memories never exceed their
//! capacities, the same seed gives the same sequence bit for bit, the number of
//! evaluations never exceeds the budget and equals it when the budget ends the
//! run, and a failed evaluation (NaN, ±∞) is taken as worst and the run goes on.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use hemopt_core::dts::{Ask, Dts, DtsConfig, Termination};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    // PROPTEST_CASES and PROPTEST_RNG_SEED override the defaults here.
    let d = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            d.cases
        } else {
            cases
        },
        failure_persistence: None,
        rng_seed: match d.rng_seed {
            RngSeed::Random => RngSeed::Fixed(seed),
            s => s,
        },
        ..d
    }
}

const N: usize = 3;
/// Tabu-list and visited-regions capacities (and used sizes) of [`Small`].
const TABU: usize = 6;
const VRL: usize = 5;
/// Small capacities, so that the lists fill and evict within the budgets drawn.
type Small = Dts<f64, N, TABU, VRL, 3>;

/// A random smooth function on the box.
#[derive(Debug, Clone)]
enum Func {
    /// `Σ a_i (x_i − c_i)² + b (x_0 − c_0)(x_1 − c_1)`, positive definite.
    Quadratic { a: [f64; N], b: f64, c: [f64; N] },
    /// `−Σ_k w_k exp(−|x − m_k|² / (2 s_k²))`.
    Mixture(Vec<(f64, [f64; N], f64)>),
}

impl Func {
    fn value(&self, x: &[f64; N]) -> f64 {
        match self {
            Func::Quadratic { a, b, c } => {
                let d: Vec<f64> = x.iter().zip(c).map(|(x, c)| x - c).collect();
                a.iter().zip(&d).map(|(a, d)| a * d * d).sum::<f64>() + b * d[0] * d[1]
            }
            Func::Mixture(parts) => -parts
                .iter()
                .map(|(w, m, s)| {
                    let r2: f64 = x.iter().zip(m).map(|(x, m)| (x - m).powi(2)).sum();
                    w * (-r2 / (2.0 * s * s)).exp()
                })
                .sum::<f64>(),
        }
    }
}

/// A box `[lo_i, lo_i + w_i]` and a function whose features lie in it.
fn problem() -> impl Strategy<Value = ([f64; N], [f64; N], Func)> {
    let bx = (
        prop::array::uniform3(-100.0f64..100.0),
        prop::array::uniform3(1e-3f64..50.0),
    );
    let unit = prop::array::uniform3(0.0f64..1.0);
    let quad = (
        prop::array::uniform3(0.1f64..10.0),
        -0.1f64..0.1,
        unit.clone(),
    )
        .prop_map(|(a, b, c)| (a, b, c, None));
    let mix = prop::collection::vec((0.1f64..5.0, unit, 0.02f64..0.5), 1..5)
        .prop_map(|parts| ([0.0; N], 0.0, [0.0; N], Some(parts)));
    (bx, prop_oneof![quad, mix]).prop_map(|((lo, w), (a, b, c, parts))| {
        let hi: [f64; N] = std::array::from_fn(|i| lo[i] + w[i]);
        // Place the features in design coordinates; scale the quadratic's
        // curvature so that it is O(1) over the box.
        let to_box = |u: &[f64; N]| -> [f64; N] { std::array::from_fn(|i| lo[i] + u[i] * w[i]) };
        let f = match parts {
            None => Func::Quadratic {
                a: std::array::from_fn(|i| a[i] / (w[i] * w[i])),
                b: b / (w[0] * w[1]),
                c: to_box(&c),
            },
            Some(parts) => {
                let wmin = w.iter().copied().fold(f64::MAX, f64::min);
                Func::Mixture(
                    parts
                        .iter()
                        .map(|(wt, m, s)| (*wt, to_box(m), s * wmin))
                        .collect(),
                )
            }
        };
        (lo, hi, f)
    })
}

struct Trace {
    points: Vec<[f64; N]>,
    termination: Termination,
    evaluations: u64,
    best: Option<(f64, [f64; N])>,
    tabu_full: bool,
}

/// Drive a search; `value` may fail (NaN). Checks box and capacities at every ask.
fn run(
    lo: [f64; N],
    hi: [f64; N],
    budget: u64,
    seed: u64,
    value: impl Fn(usize, &[f64; N]) -> f64,
) -> Result<Trace, TestCaseError> {
    let mut cfg = DtsConfig::<f64>::for_dimension(N);
    cfg.budget = budget;
    cfg.tabu_size = TABU;
    cfg.vrl_size = VRL;
    let mut dts = Small::with_seed(lo, hi, cfg, seed).unwrap();
    let mut points = Vec::new();
    let mut tabu_full = false;
    let termination = loop {
        match dts.ask() {
            Ask::Point(x) => {
                for ((&v, &l), &u) in x.iter().zip(&lo).zip(&hi) {
                    prop_assert!(v >= l && v <= u, "asked {x:?} outside [{lo:?}, {hi:?}]");
                }
                let m = dts.memory();
                prop_assert!(m.tabu <= m.tabu_capacity, "{m:?}");
                prop_assert!(m.vrl <= m.vrl_capacity, "{m:?}");
                prop_assert!(m.optima <= m.optima_capacity, "{m:?}");
                tabu_full |= m.tabu == m.tabu_capacity;
                let f = value(points.len(), &x);
                points.push(x);
                dts.tell(f).unwrap();
            }
            Ask::Done(t) => break t,
            Ask::Wait => prop_assert!(false, "Wait with nothing outstanding"),
        }
    };
    prop_assert!(dts.local_optima().len() <= 3);
    Ok(Trace {
        points,
        termination,
        evaluations: dts.evaluations(),
        best: dts.best().map(|p| (p.f, p.x)),
        tabu_full,
    })
}

proptest! {
    #![proptest_config(config(256, 0xd75))]

    #[test]
    fn dts_stays_in_the_box_within_capacity_and_budget_and_repeats_itself(
        (lo, hi, func) in problem(),
        budget in 1u64..600,
        seed in any::<u64>(),
    ) {
        let a = run(lo, hi, budget, seed, |_, x| func.value(x))?;
        if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
            eprintln!("dts budget {budget}: {} evaluations, {:?}, tabu full {}", a.evaluations, a.termination, a.tabu_full);
        }
        prop_assert_eq!(a.evaluations, a.points.len() as u64);
        prop_assert!(a.evaluations <= budget);
        match a.termination {
            Termination::BudgetExhausted => prop_assert_eq!(a.evaluations, budget),
            Termination::Completed => {}
            Termination::TargetReached => prop_assert!(false, "no target was set"),
        }
        if budget >= 300 {
            prop_assert!(a.tabu_full, "the tabu list never filled in {} evaluations", a.evaluations);
        }
        let b = run(lo, hi, budget, seed, |_, x| func.value(x))?;
        prop_assert_eq!(a.points.len(), b.points.len());
        for (x, y) in a.points.iter().zip(&b.points) {
            prop_assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits));
        }
        prop_assert_eq!(a.termination, b.termination);
        let best_a = a.best.map(|(f, x)| (f.to_bits(), x.map(f64::to_bits)));
        let best_b = b.best.map(|(f, x)| (f.to_bits(), x.map(f64::to_bits)));
        prop_assert_eq!(best_a, best_b);
        // The best value is the smallest value told.
        let min = a.points.iter().map(|x| func.value(x)).fold(f64::INFINITY, f64::min);
        prop_assert_eq!(a.best.map(|(f, _)| f), Some(min));
    }

    #[test]
    fn dts_takes_a_failed_evaluation_as_worst_and_goes_on(
        (lo, hi, func) in problem(),
        budget in 20u64..400,
        seed in any::<u64>(),
        every in 2usize..7,
        kind in 0usize..3,
    ) {
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][kind];
        let fails = |k: usize| k % every == 1;
        let value = |k: usize, x: &[f64; N]| if fails(k) { bad } else { func.value(x) };
        let a = run(lo, hi, budget, seed, value)?;
        prop_assert!(a.evaluations <= budget);
        // The run went past the failures: more than one failed and more than one
        // good value were told, and the best is a good one.
        let failed = (0..a.points.len()).filter(|&k| fails(k)).count();
        prop_assert!(failed >= 2 && a.points.len() - failed >= 2, "{} evaluations", a.points.len());
        let (best, x) = a.best.unwrap();
        prop_assert!(best.is_finite(), "best {best}");
        let good_min = a
            .points
            .iter()
            .enumerate()
            .filter(|(k, _)| !fails(*k))
            .map(|(_, x)| func.value(x))
            .fold(f64::INFINITY, f64::min);
        prop_assert_eq!(best, good_min);
        prop_assert_eq!(func.value(&x), best);
    }
}
