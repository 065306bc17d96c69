//! The two baselines DTS is compared with (`docs/dts.md`): pure random search
//! and a multistart Nelder–Mead, on the same protocol (budget, success rule,
//! seeds) as DTS.

use hemopt_core::testfns::TestFunction;
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

use super::{Method, RunResult};

/// Counts evaluations against a budget and remembers the first success.
struct Evaluator<'a> {
    tf: &'a TestFunction,
    budget: u64,
    evals: u64,
    best: f64,
    first_success: Option<u64>,
    design: Vec<f64>,
}

impl Evaluator<'_> {
    /// `f` at the normalised point `z`, or `None` when the budget is spent.
    fn eval(&mut self, z: &[f64]) -> Option<f64> {
        if self.evals >= self.budget {
            return None;
        }
        self.evals += 1;
        for ((d, &zi), (&l, &u)) in self
            .design
            .iter_mut()
            .zip(z.iter())
            .zip(self.tf.lower.iter().zip(self.tf.upper.iter()))
        {
            *d = (l + zi.clamp(0.0, 1.0) * (u - l)).clamp(l, u);
        }
        let v = self.tf.value(&self.design);
        let v = if v.is_finite() { v } else { f64::MAX };
        if v < self.best {
            self.best = v;
        }
        if self.first_success.is_none() && self.tf.is_success(v) {
            self.first_success = Some(self.evals);
        }
        Some(v)
    }
}

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

pub(super) fn baseline_runs(
    method: Method,
    tf: &TestFunction,
    runs: usize,
    seed: u64,
    budget: u64,
) -> Vec<RunResult> {
    (0..runs)
        .into_par_iter()
        .map(|i| {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed.wrapping_add(i as u64));
            let mut ev = Evaluator {
                tf,
                budget,
                evals: 0,
                best: f64::MAX,
                first_success: None,
                design: vec![0.0; tf.dimension],
            };
            match method {
                Method::RandomSearch | Method::Dts => random_search(&mut ev, &mut rng),
                Method::MultistartNelderMead => multistart_nm(&mut ev, &mut rng),
            }
            RunResult {
                best: ev.best,
                first_success: ev.first_success,
                total: ev.evals,
            }
        })
        .collect()
}

fn random_search(ev: &mut Evaluator<'_>, rng: &mut Xoshiro256PlusPlus) {
    let mut z = vec![0.0; ev.tf.dimension];
    loop {
        z.iter_mut().for_each(|v| *v = uniform(rng));
        if ev.eval(&z).is_none() {
            return;
        }
    }
}

/// Textbook Nelder–Mead (coefficients 1, 2, ½, ½) in normalised coordinates,
/// restarted from a uniform random point whenever it converges, until the
/// budget is spent. Points are clamped to the box.
fn multistart_nm(ev: &mut Evaluator<'_>, rng: &mut Xoshiro256PlusPlus) {
    let n = ev.tf.dimension;
    loop {
        let x0: Vec<f64> = (0..n).map(|_| uniform(rng)).collect();
        let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
        for j in 0..=n {
            let mut x = x0.clone();
            if j > 0 {
                if let Some(c) = x.get_mut(j - 1) {
                    *c = if *c + 0.05 <= 1.0 {
                        *c + 0.05
                    } else {
                        *c - 0.05
                    };
                }
            }
            let Some(f) = ev.eval(&x) else { return };
            simplex.push((x, f));
        }
        loop {
            simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
            let (fb, fw) = match (simplex.first(), simplex.last()) {
                (Some(b), Some(w)) => (b.1, w.1),
                _ => return,
            };
            let size = simplex
                .iter()
                .skip(1)
                .map(|(x, _)| dist(x, &simplex[0].0))
                .fold(0.0, f64::max);
            if fw - fb <= 1e-8 * fb.abs() + 1e-10 || size <= 1e-7 {
                break;
            }
            let mut c = vec![0.0; n];
            for (x, _) in simplex.iter().take(n) {
                c.iter_mut()
                    .zip(x.iter())
                    .for_each(|(ci, xi)| *ci += xi / n as f64);
            }
            let w = simplex[n].0.clone();
            let along = |t: f64| -> Vec<f64> {
                c.iter()
                    .zip(w.iter())
                    .map(|(ci, wi)| (ci + t * (ci - wi)).clamp(0.0, 1.0))
                    .collect()
            };
            let xr = along(1.0);
            let Some(fr) = ev.eval(&xr) else { return };
            let f_second = simplex[n - 1].1;
            if fr < fb {
                let xe = along(2.0);
                let Some(fe) = ev.eval(&xe) else { return };
                simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
            } else if fr < f_second {
                simplex[n] = (xr, fr);
            } else {
                let (xc, inside) = if fr < fw {
                    (along(0.5), false)
                } else {
                    (along(-0.5), true)
                };
                let Some(fc) = ev.eval(&xc) else { return };
                if (!inside && fc <= fr) || (inside && fc < fw) {
                    simplex[n] = (xc, fc);
                } else {
                    let b = simplex[0].0.clone();
                    for v in simplex.iter_mut().skip(1) {
                        v.0.iter_mut()
                            .zip(b.iter())
                            .for_each(|(xi, bi)| *xi = bi + 0.5 * (*xi - bi));
                        let Some(f) = ev.eval(&v.0) else { return };
                        v.1 = f;
                    }
                }
            }
        }
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b.iter())
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt()
}
