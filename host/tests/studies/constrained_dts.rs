//! DTS with feasibility first ([`hemopt::constrained`]) on problems whose constrained
//! optimum is known: the optimum is found, and it is feasible.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // tests fail loudly

use hemopt::constrained::{decode, feasibility_first, violation, Decoded};
use hemopt::search::{search, Problem, SearchOptions};

struct Outcome {
    successes: usize,
    evaluations: Vec<u64>,
}

/// `runs` seeds of DTS on `f` under `g` (each `(g_i, scale_i)`, feasible at ≤ 0).
fn run<const N: usize>(
    f: impl Fn(&[f64; N]) -> f64 + Sync,
    g: impl Fn(&[f64; N]) -> Vec<(f64, f64)> + Sync,
    lower: [f64; N],
    upper: [f64; N],
    f_star: f64,
    budget: u64,
    runs: u64,
) -> Outcome {
    let mut opts = SearchOptions::new(budget, 0);
    opts.parallel = false;
    let mut out = Outcome {
        successes: 0,
        evaluations: Vec::new(),
    };
    for seed in 1..=runs {
        let value = |x: &[f64]| {
            let x: [f64; N] = x.try_into().unwrap();
            Ok(feasibility_first(f(&x), violation(&g(&x))))
        };
        let problem = Problem {
            lower: lower.to_vec(),
            upper: upper.to_vec(),
            objective: &value,
        };
        opts.seed = seed;
        let r = search(&problem, &opts, &mut |_, _, _| {}).unwrap();
        let Decoded::Feasible(best) = decode(r.best.f) else {
            continue;
        };
        let x: [f64; N] = r.best.x.as_slice().try_into().unwrap();
        assert!(violation(&g(&x)) == 0.0);
        if (best - f_star).abs() <= 1e-3 * f_star.abs().max(1.0) {
            out.successes += 1;
        }
        out.evaluations.push(r.evaluations);
    }
    out
}

#[test]
fn an_active_linear_constraint_is_met_at_the_known_optimum() {
    // min x² + y² subject to x + y ≥ 1: (0.5, 0.5), f* = 0.5, the constraint active.
    let o = run(
        |x: &[f64; 2]| x[0] * x[0] + x[1] * x[1],
        |x| vec![(1.0 - x[0] - x[1], 1.0)],
        [-2.0; 2],
        [2.0; 2],
        0.5,
        500,
        10,
    );
    eprintln!(
        "linear: {} of 10, evaluations {:?}",
        o.successes, o.evaluations
    );
    assert!(o.successes >= 9, "{} of 10", o.successes);
}

#[test]
fn g06_is_solved_within_its_narrow_feasible_crescent() {
    // CEC 2006 g06: min (x1 − 10)³ + (x2 − 20)³ on a crescent between two circles;
    // x* = (14.095, 0.84296), f* = −6961.81387558015.
    let o = run(
        |x: &[f64; 2]| (x[0] - 10.0).powi(3) + (x[1] - 20.0).powi(3),
        |x| {
            vec![
                (100.0 - (x[0] - 5.0).powi(2) - (x[1] - 5.0).powi(2), 100.0),
                ((x[0] - 6.0).powi(2) + (x[1] - 5.0).powi(2) - 82.81, 82.81),
            ]
        },
        [13.0, 0.0],
        [100.0, 100.0],
        -6_961.813_875_580_15,
        2000,
        10,
    );
    eprintln!(
        "g06: {} of 10, evaluations {:?}",
        o.successes, o.evaluations
    );
    assert!(o.successes >= 8, "{} of 10", o.successes);
}
