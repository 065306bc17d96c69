//! Host driver for the core's Directed Tabu Search state machine.
//!
//! The core's [`Dts`] only asks and tells; this module owns the loop. It takes
//! each batch of mutually independent points ([`Dts::next_batch`]: the
//! coordinate trial points of an exploration step, the two APS points, the new
//! vertices of a simplex), evaluates the batch with rayon when
//! [`DriverOptions::parallel`] is set, and tells the values back through the
//! batch in the order the points were asked. Because the machine only sees
//! values in that fixed order, the run is bit-identical for any number of
//! threads.
//!
//! The search can ask again for a point it has already been told (a trial
//! point of one exploration step that another step asks once more): the driver
//! keeps every value told, keyed by the point's exact bit pattern, and tells
//! the kept value instead of calling the objective again. The objective must
//! therefore be a function of the point alone, as every objective here is; the
//! search sees the same values in the same order, and counts the point as an
//! evaluation as before.
//!
//! Non-finite values and evaluation errors ([`minimize_fallible`]) count as the
//! worst value and never reach the caller as errors. Each evaluation can be told
//! to an observer ([`minimize_observed`]): how callers count successes or show
//! progress.

use std::collections::HashMap;

use hemopt_core::dts::{Dts, DtsConfig, Next, Point, Termination};
use hemopt_core::ParamError;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

/// Tabu-list capacity on the host (room for `2n + 2` entries up to n = 12, the
/// most design variables `[design]` takes).
pub const HOST_TABU_CAPACITY: usize = 26;
/// Visited-regions capacity on the host.
pub const HOST_VRL_CAPACITY: usize = 64;
/// Distinct local optima kept on the host.
pub const HOST_OPTIMA_CAPACITY: usize = 8;

/// The machine the host runs: f64, host capacities, Xoshiro256++.
pub type HostDts<const N: usize> =
    Dts<f64, N, HOST_TABU_CAPACITY, HOST_VRL_CAPACITY, HOST_OPTIMA_CAPACITY, Xoshiro256PlusPlus>;

/// How to drive a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriverOptions {
    /// The search parameters (budget, iterations, radii, …).
    pub config: DtsConfig<f64>,
    /// Evaluate each batch of independent points in parallel (rayon's current
    /// pool).
    pub parallel: bool,
}

impl DriverOptions {
    /// Core defaults for `n` variables, parallel.
    pub fn for_dimension(n: usize) -> Self {
        DriverOptions {
            config: DtsConfig::for_dimension(n),
            parallel: true,
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct DtsOutcome<const N: usize> {
    /// The global best (design coordinates).
    pub best: Point<f64, N>,
    /// Distinct local optima, best first (the first is the global best),
    /// pairwise at least `d_min` apart in design-variable units.
    pub local_optima: Vec<Point<f64, N>>,
    /// Objective evaluations made.
    pub evaluations: u64,
    /// Why the run stopped.
    pub termination: Termination,
    /// Evaluations whose value was NaN, ±∞ or an error.
    pub non_finite: u64,
}

/// Minimise `f` over `[lower, upper]` with DTS seeded by `seed`.
pub fn minimize<F, const N: usize>(
    f: F,
    lower: [f64; N],
    upper: [f64; N],
    options: &DriverOptions,
    seed: u64,
) -> Result<DtsOutcome<N>, ParamError>
where
    F: Fn(&[f64; N]) -> f64 + Sync,
{
    minimize_observed(f, lower, upper, options, seed, |_, _, _| {})
}

/// [`minimize`] for an objective that can fail: an `Err` counts as the worst
/// value.
pub fn minimize_fallible<F, E, const N: usize>(
    f: F,
    lower: [f64; N],
    upper: [f64; N],
    options: &DriverOptions,
    seed: u64,
) -> Result<DtsOutcome<N>, ParamError>
where
    F: Fn(&[f64; N]) -> Result<f64, E> + Sync,
{
    minimize_fallible_observed(f, lower, upper, options, seed, |_, _, _| {})
}

/// [`minimize_fallible`] with an observer as [`minimize_observed`]'s (an `Err`
/// reaches it as +∞).
pub fn minimize_fallible_observed<F, E, O, const N: usize>(
    f: F,
    lower: [f64; N],
    upper: [f64; N],
    options: &DriverOptions,
    seed: u64,
    observer: O,
) -> Result<DtsOutcome<N>, ParamError>
where
    F: Fn(&[f64; N]) -> Result<f64, E> + Sync,
    O: FnMut(u64, &[f64; N], f64),
{
    minimize_observed(
        |x| f(x).unwrap_or(f64::INFINITY),
        lower,
        upper,
        options,
        seed,
        observer,
    )
}

/// [`minimize_fallible_observed`] started from `start` (inside the box) instead
/// of a random point ([`Dts::starting_at`]): the refinement of a known design.
pub fn minimize_fallible_from<F, E, O, const N: usize>(
    f: F,
    lower: [f64; N],
    upper: [f64; N],
    start: [f64; N],
    options: &DriverOptions,
    seed: u64,
    observer: O,
) -> Result<DtsOutcome<N>, ParamError>
where
    F: Fn(&[f64; N]) -> Result<f64, E> + Sync,
    O: FnMut(u64, &[f64; N], f64),
{
    let dts = HostDts::<N>::with_seed(lower, upper, options.config, seed)?.starting_at(start)?;
    drive(
        dts,
        |x| f(x).unwrap_or(f64::INFINITY),
        lower,
        options,
        observer,
    )
}

/// [`minimize`] that also calls `observer(index, point, value)` for every
/// evaluation, in the order the points were asked (`index` counts from 1; the
/// value is as returned by `f`, before non-finite values are replaced).
pub fn minimize_observed<F, O, const N: usize>(
    f: F,
    lower: [f64; N],
    upper: [f64; N],
    options: &DriverOptions,
    seed: u64,
    observer: O,
) -> Result<DtsOutcome<N>, ParamError>
where
    F: Fn(&[f64; N]) -> f64 + Sync,
    O: FnMut(u64, &[f64; N], f64),
{
    let dts = HostDts::<N>::with_seed(lower, upper, options.config, seed)?;
    drive(dts, f, lower, options, observer)
}

/// The exact bit pattern of a point: the key of the values told.
fn bits<const N: usize>(x: &[f64; N]) -> [u64; N] {
    x.map(f64::to_bits)
}

/// The loop: `dts` to its end, each batch's new points evaluated (in parallel
/// when asked), the others told their kept values.
fn drive<F, O, const N: usize>(
    mut dts: HostDts<N>,
    f: F,
    lower: [f64; N],
    options: &DriverOptions,
    mut observer: O,
) -> Result<DtsOutcome<N>, ParamError>
where
    F: Fn(&[f64; N]) -> f64 + Sync,
    O: FnMut(u64, &[f64; N], f64),
{
    let mut points: Vec<[f64; N]> = Vec::with_capacity(N + 2);
    let mut values: Vec<f64> = Vec::with_capacity(N + 2);
    // Every value told so far, by the point's bit pattern; and the points of
    // the batch that are new, each once.
    let mut told: HashMap<[u64; N], f64> = HashMap::new();
    let mut fresh: Vec<[f64; N]> = Vec::with_capacity(N + 2);
    let mut fresh_values: Vec<f64> = Vec::with_capacity(N + 2);
    let mut index = 0u64;
    let mut non_finite = 0u64;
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
        fresh_values.clear();
        if options.parallel && fresh.len() > 1 {
            fresh_values.par_extend(fresh.par_iter().map(&f));
        } else {
            fresh_values.extend(fresh.iter().map(&f));
        }
        for (x, &v) in fresh.iter().zip(&fresh_values) {
            told.insert(bits(x), v);
        }
        values.clear();
        // Every point is kept by now: the fallback is never taken.
        values.extend(
            points
                .iter()
                .map(|x| told.get(&bits(x)).copied().unwrap_or(f64::INFINITY)),
        );
        for (x, &v) in points.iter().zip(values.iter()) {
            index += 1;
            if !v.is_finite() {
                non_finite += 1;
            }
            observer(index, x, v);
        }
        // One value per point, in ask order.
        batch.tell_all(values.iter().copied());
    };
    let best = dts.best().unwrap_or(Point {
        x: lower,
        f: f64::MAX,
    });
    Ok(DtsOutcome {
        best,
        local_optima: dts.local_optima().iter().copied().collect(),
        evaluations: dts.evaluations(),
        termination,
        non_finite,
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
        let f = |x: &[f64; 6]| {
            calls.fetch_add(1, Ordering::Relaxed);
            t.value(x)
        };
        let mut told: Vec<([u64; 6], f64)> = Vec::new();
        let mut options = DriverOptions::for_dimension(6);
        options.config.budget = 300;
        let out = minimize_observed(f, [0.0; 6], [1.0; 6], &options, 5, |_, x, v| {
            told.push((bits(x), v))
        })
        .unwrap();
        let mut first: HashMap<[u64; 6], f64> = HashMap::new();
        for (x, v) in &told {
            // Every time a point is told, it is told the same value.
            assert_eq!(first.entry(*x).or_insert(*v).to_bits(), v.to_bits());
        }
        assert_eq!(out.evaluations, told.len() as u64);
        assert!(
            first.len() < told.len(),
            "this run asks no point twice: it checks nothing"
        );
        // One call per distinct point.
        assert_eq!(calls.load(Ordering::Relaxed), first.len() as u64);
    }
}
