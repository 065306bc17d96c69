//! The one search executor: the core's Directed Tabu Search state machine
//! driven over a [`Problem`] with [`SearchOptions`] (budget, seed, start point,
//! strategy, a known incumbent, parallel batches) and an observer of every
//! evaluation. Every caller — `optimize`, the studies, the multi-fidelity
//! refinement, the test-function benchmark — runs its search here.
//!
//! The core's [`Dts`] only asks and tells; this module owns the loop. It takes
//! each batch of mutually independent points ([`Dts::next_batch`]: the
//! coordinate trial points of an exploration step, the two APS points, the new
//! vertices of a simplex), evaluates the batch with rayon when
//! [`SearchOptions::parallel`] is set, and tells the values back in the order the
//! points were asked. Because the machine only sees values in that fixed order,
//! the run is bit-identical for any number of threads.
//!
//! The search can ask again for a point it has already been told (a trial
//! point of one exploration step that another step asks once more): every value
//! told is kept by the point's exact bit pattern and told again instead of
//! calling the objective. The objective must therefore be a function of the
//! point alone, as every objective here is.
//!
//! Evaluations are counted by the core's [`Tally`], in ask order: a failed
//! evaluation (an error, or a value that is not finite) reaches the machine as
//! its worst value, and the first error is kept and reported
//! ([`Outcome::first_failure`]); an evaluation that returns
//! [`HemoptError::Interrupted`] (a caller asked to stop) ends the search with it.
//! The machines work on arrays of a fixed length:
//! the number of variables is dispatched to a constant here, once.

use std::collections::HashMap;

use hemopt_core::dts::{Dts, DtsConfig, Next, Tally, Termination};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use serde::Serialize;

use crate::error::HemoptError;

/// Tabu-list capacity on the host (room for `2n + 2` entries up to n = 12, the
/// most variables a search takes).
pub const HOST_TABU_CAPACITY: usize = 26;
/// Visited-regions capacity on the host.
pub const HOST_VRL_CAPACITY: usize = 64;
/// Distinct local optima kept on the host.
pub const HOST_OPTIMA_CAPACITY: usize = 8;
/// The most variables a search takes (the tabu list holds `2n + 2` entries).
pub const MAX_VARIABLES: usize = 12;

/// The machine the host runs: f64, host capacities, Xoshiro256++.
pub type HostDts<const N: usize> =
    Dts<f64, N, HOST_TABU_CAPACITY, HOST_VRL_CAPACITY, HOST_OPTIMA_CAPACITY, Xoshiro256PlusPlus>;

/// An objective over a box.
pub struct Problem<'a> {
    /// Lower bounds, one per variable.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// The objective: a function of the point alone.
    pub objective: &'a (dyn Fn(&[f64]) -> Result<f64, HemoptError> + Sync),
}

/// How the machine searches.
#[derive(Debug, Clone, PartialEq)]
pub enum Strategy {
    /// The core's defaults for the dimension: the whole of DTS.
    Global,
    /// A local refinement: one main iteration of `exploration_steps`
    /// exploration steps, then Nelder–Mead from its best point, no restarts
    /// (the multi-fidelity strategy's last stage).
    Refine {
        /// Exploration steps of the one main iteration.
        exploration_steps: u32,
    },
    /// The machine's settings as given (their budget replaced by the
    /// options'): for measuring alternatives to the defaults.
    Configured(Box<DtsConfig<f64>>),
}

/// How to run a search.
#[derive(Debug, Clone)]
pub struct SearchOptions {
    /// Evaluations allowed.
    pub budget: u64,
    /// Seed of the machine's generator.
    pub seed: u64,
    /// The first point (inside the box), instead of a random one.
    pub start: Option<Vec<f64>>,
    /// A point known before the search and its value (the baseline): the
    /// outcome's best is never worse than it.
    pub incumbent: Option<Found>,
    /// How the machine searches.
    pub strategy: Strategy,
    /// Evaluate each batch of independent points in parallel (rayon's current
    /// pool).
    pub parallel: bool,
}

impl SearchOptions {
    /// The whole of DTS with `budget` evaluations from `seed`, in parallel.
    pub fn new(budget: u64, seed: u64) -> Self {
        SearchOptions {
            budget,
            seed,
            start: None,
            incumbent: None,
            strategy: Strategy::Global,
            parallel: true,
        }
    }

    /// The machine's settings for `n` variables.
    pub fn dts_config(&self, n: usize) -> DtsConfig<f64> {
        let mut c = match &self.strategy {
            Strategy::Global => DtsConfig::for_dimension(n),
            Strategy::Refine { exploration_steps } => DtsConfig {
                main_iterations: 1,
                inner_iterations: *exploration_steps,
                intensification_starts: 0,
                ..DtsConfig::for_dimension(n)
            },
            Strategy::Configured(c) => **c,
        };
        c.budget = self.budget;
        c
    }
}

/// A point and its value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Found {
    /// The point.
    pub x: Vec<f64>,
    /// Its value.
    pub f: f64,
}

/// What a search found.
#[derive(Debug)]
pub struct Outcome {
    /// The best point: the search's, or the incumbent when the search found
    /// nothing better.
    pub best: Found,
    /// Whether the search found a point better than the incumbent (always,
    /// without one, once any evaluation succeeded).
    pub improved: bool,
    /// Distinct local optima, best first, pairwise at least `d_min` apart.
    pub local_optima: Vec<Found>,
    /// The machine's minimum distance between reported optima (variable units).
    pub d_min: f64,
    /// Evaluations made.
    pub evaluations: u64,
    /// Why the search stopped.
    pub termination: Termination,
    /// Evaluations that failed (an error or a value that is not finite).
    pub failed: u64,
    /// The first failed evaluation's error, and its number (from 1).
    pub first_failure: Option<(u64, HemoptError)>,
}

/// `f::<N>(args…)` for `n` variables, `N` a constant from 1 to
/// [`MAX_VARIABLES`]; any other `n` is refused as bad input of
/// `design.variables`.
macro_rules! with_dimension {
    ($n:expr, $f:ident $args:tt) => {
        with_dimension!(@arms $n, $f $args, 1 2 3 4 5 6 7 8 9 10 11 12)
    };
    (@arms $n:expr, $f:ident $args:tt, $($k:literal)*) => {
        match $n {
            $($k => $f::<$k> $args,)*
            n => Err(HemoptError::Input {
                field: "design.variables".into(),
                message: format!("{n} variables: allowed 1 to {MAX_VARIABLES}"),
            }),
        }
    };
}

/// Minimise `problem` as `options` say, telling `observer(index, point, value)`
/// every evaluation in ask order (`index` from 1; the value as the objective
/// returned it, +∞ for an error).
pub fn search(
    problem: &Problem<'_>,
    options: &SearchOptions,
    observer: &mut dyn FnMut(u64, &[f64], f64),
) -> Result<Outcome, HemoptError> {
    let n = problem.lower.len();
    if problem.upper.len() != n {
        return Err(HemoptError::Input {
            field: "design.bounds".into(),
            message: format!(
                "{n} lower bounds and {} upper bounds: give one of each per variable",
                problem.upper.len()
            ),
        });
    }
    with_dimension!(n, search_in(problem, options, observer))
}

fn array<const N: usize>(v: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN))
}

/// The exact bit pattern of a point: the key of the values told.
fn bits<const N: usize>(x: &[f64; N]) -> [u64; N] {
    x.map(f64::to_bits)
}

fn search_in<const N: usize>(
    problem: &Problem<'_>,
    options: &SearchOptions,
    observer: &mut dyn FnMut(u64, &[f64], f64),
) -> Result<Outcome, HemoptError> {
    let (lower, upper) = (array::<N>(&problem.lower), array::<N>(&problem.upper));
    let config = options.dts_config(N);
    let mut dts = HostDts::<N>::with_seed(lower, upper, config, options.seed)?;
    if let Some(s) = &options.start {
        dts = dts.starting_at(array::<N>(s))?;
    }
    let f = |x: &[f64; N]| (problem.objective)(x);
    let mut points: Vec<[f64; N]> = Vec::with_capacity(N + 2);
    let mut told: HashMap<[u64; N], f64> = HashMap::new();
    let mut fresh: Vec<[f64; N]> = Vec::with_capacity(N + 2);
    let mut tally: Tally<HemoptError> = Tally::new();
    let termination = loop {
        let batch = match dts.next_batch() {
            Next::Batch(batch) => batch,
            Next::Done(t) => break t,
        };
        points.clear();
        points.extend(batch.points());
        fresh.clear();
        for x in &points {
            if !told.contains_key(&bits(x)) && !fresh.iter().any(|y| bits(y) == bits(x)) {
                fresh.push(*x);
            }
        }
        let outcomes: Vec<Result<f64, HemoptError>> = if options.parallel && fresh.len() > 1 {
            fresh.par_iter().map(f).collect()
        } else {
            fresh.iter().map(f).collect()
        };
        // A caller's request to stop is no failed evaluation: the search ends.
        if outcomes
            .iter()
            .any(|r| matches!(r, Err(HemoptError::Interrupted)))
        {
            return Err(HemoptError::Interrupted);
        }
        // The fresh points' outcomes, in ask order of their first appearance.
        let mut outcomes: HashMap<[u64; N], Result<f64, HemoptError>> =
            fresh.iter().map(bits).zip(outcomes).collect();
        let mut values = Vec::with_capacity(points.len());
        for x in &points {
            let k = bits(x);
            let (raw, told_value) = match told.get(&k) {
                Some(&v) => (v, tally.record(Ok(v))),
                None => {
                    let r = outcomes.remove(&k).unwrap_or(Ok(f64::INFINITY));
                    let raw = r.as_ref().map_or(f64::INFINITY, |v| *v);
                    let v = tally.record(r);
                    told.insert(k, raw);
                    (raw, v)
                }
            };
            observer(tally.evaluations(), x, raw);
            values.push(told_value);
        }
        // One value per point, in ask order.
        batch.tell_all(values);
    };
    let best = dts.best().map(|p| Found {
        x: p.x.to_vec(),
        f: p.f,
    });
    let (best, improved) = match (best, &options.incumbent) {
        // The incumbent holds unless the search found better (a NaN never does).
        (Some(b), Some(inc)) if b.f.partial_cmp(&inc.f) != Some(std::cmp::Ordering::Less) => {
            (inc.clone(), false)
        }
        (Some(b), _) => (b, true),
        (None, Some(inc)) => (inc.clone(), false),
        (None, None) => (
            Found {
                x: lower.to_vec(),
                f: f64::INFINITY,
            },
            false,
        ),
    };
    Ok(Outcome {
        best,
        improved,
        local_optima: dts
            .local_optima()
            .iter()
            .map(|p| Found {
                x: p.x.to_vec(),
                f: p.f,
            })
            .collect(),
        d_min: config.d_min,
        evaluations: dts.evaluations(),
        termination,
        failed: tally.failures(),
        first_failure: tally.into_first_error(),
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use std::collections::HashMap;
    use std::sync::atomic::{AtomicU64, Ordering};

    use super::*;

    #[test]
    fn a_point_asked_again_is_told_its_kept_value_without_a_new_call() {
        let t = hemopt_core::testfns::by_name("hartmann6").unwrap();
        let calls = AtomicU64::new(0);
        let f = |x: &[f64]| {
            calls.fetch_add(1, Ordering::Relaxed);
            Ok(t.value(x))
        };
        let problem = Problem {
            lower: vec![0.0; 6],
            upper: vec![1.0; 6],
            objective: &f,
        };
        let mut told: Vec<(Vec<u64>, f64)> = Vec::new();
        let out = search(&problem, &SearchOptions::new(300, 5), &mut |_, x, v| {
            told.push((x.iter().map(|v| v.to_bits()).collect(), v))
        })
        .unwrap();
        let mut first: HashMap<Vec<u64>, f64> = HashMap::new();
        for (x, v) in &told {
            // Every time a point is told, it is told the same value.
            assert_eq!(first.entry(x.clone()).or_insert(*v).to_bits(), v.to_bits());
        }
        assert_eq!(out.evaluations, told.len() as u64);
        assert!(
            first.len() < told.len(),
            "this run asks no point twice: it checks nothing"
        );
        // One call per distinct point.
        assert_eq!(calls.load(Ordering::Relaxed), first.len() as u64);
    }

    #[test]
    fn the_first_error_is_kept_and_the_incumbent_holds_when_nothing_beats_it() {
        let f = |x: &[f64]| {
            if x[0] > 0.5 {
                Err(HemoptError::Input {
                    field: "x".into(),
                    message: format!("{} is too large", x[0]),
                })
            } else {
                Ok(10.0 + x[0])
            }
        };
        let problem = Problem {
            lower: vec![0.0],
            upper: vec![1.0],
            objective: &f,
        };
        let mut o = SearchOptions::new(40, 3);
        o.incumbent = Some(Found {
            x: vec![0.0],
            f: 1.0,
        });
        let out = search(&problem, &o, &mut |_, _, _| {}).unwrap();
        assert!(!out.improved);
        assert_eq!(out.best.f, 1.0);
        assert!(out.failed > 0);
        let (k, e) = out.first_failure.unwrap();
        assert!(k >= 1 && e.to_string().contains("too large"), "{e}");
    }
}
