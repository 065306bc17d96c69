//! [`Shooter`]: Newton's method on the period map, the passes it integrates,
//! and the Floquet decision on what it found (the algorithm of the module
//! above).

use super::classify::{self, Response};
use super::floquet::eigenvalues;
use super::pass::{self, Grid};
use super::{newton, NoOrbit, Orbit, PeriodObserver, PeriodicError, Shooting, Work};
use crate::ode::{ColumnForcing, LinearSolve, Rosenbrock, Unforced};
use crate::real::Real;
use crate::system::System;
/// The search: its settings, the buffer of its recorded steps and its work.
#[derive(Debug)]
pub struct Shooter<'w, R: Real, const N: usize> {
    /// The settings.
    pub settings: Shooting<R, N>,
    grid: Grid<'w, R>,
    work: Work,
}

fn identity<R: Real, const N: usize>() -> [[R; N]; N] {
    let mut cols = [[R::ZERO; N]; N];
    for (k, c) in cols.iter_mut().enumerate() {
        if let Some(x) = c.get_mut(k) {
            *x = R::ONE;
        }
    }
    cols
}

/// `M` (row = component) from its columns.
fn from_columns<R: Real, const N: usize>(cols: &[[R; N]; N]) -> [[R; N]; N] {
    let mut m = [[R::ZERO; N]; N];
    for (j, c) in cols.iter().enumerate() {
        for (i, &v) in c.iter().enumerate() {
            if let Some(x) = m.get_mut(i).and_then(|r| r.get_mut(j)) {
                *x = v;
            }
        }
    }
    m
}

fn sub<R: Real, const N: usize>(a: &[R; N], b: &[R; N]) -> [R; N] {
    let mut o = *a;
    for (x, &y) in o.iter_mut().zip(b.iter()) {
        *x -= y;
    }
    o
}

fn step_from<R: Real, const N: usize>(s: &[R; N], lambda: R, d: &[R; N]) -> [R; N] {
    let mut o = *s;
    for (x, &y) in o.iter_mut().zip(d.iter()) {
        *x += lambda * y;
    }
    o
}

/// The last accepted iterate.
#[derive(Clone, Copy)]
struct Iterate<R: Real, const N: usize> {
    s: [R; N],
    residual: R,
    delta: [R; N],
    /// Whether `delta` came from this iterate's own monodromy matrix.
    fresh: bool,
    /// `s(T) − s(0)` there.
    g: [R; N],
    /// The discrete map of its pass (the recording it replayed or made).
    map: u32,
}

/// How a Newton search ended.
enum Search<R: Real, const N: usize> {
    Converged(Orbit<R, N>),
    Stalled { correction: R },
}

impl<'w, R: Real, const N: usize> Shooter<'w, R, N> {
    /// A search with `settings`, recording its steps into `buffer` (one entry
    /// per step of a period).
    pub fn new(settings: Shooting<R, N>, buffer: &'w mut [R]) -> Self {
        Shooter {
            settings,
            grid: Grid::new(buffer),
            work: Work::default(),
        }
    }

    /// The recorded step sequence (that of the last orbit found).
    pub fn grid(&self) -> &Grid<'w, R> {
        &self.grid
    }

    /// The recorded step sequence, to load one kept from an earlier search.
    pub fn grid_mut(&mut self) -> &mut Grid<'w, R> {
        &mut self.grid
    }

    /// The periodic orbit of period `period` of `sys` from `start`, with
    /// `guess` for the monodromy matrix (a nearby orbit's; `None`: computed on
    /// the first pass). `observer` sees every pass; the last is the orbit's.
    pub fn orbit<S, L, O>(
        &mut self,
        integ: &mut Rosenbrock<R, N, L>,
        sys: &S,
        period: R,
        start: &[R; N],
        guess: Option<&[[R; N]; N]>,
        observer: &mut O,
    ) -> Result<Orbit<R, N>, PeriodicError<R>>
    where
        S: System<R, N>,
        L: LinearSolve<R, N, S>,
        O: PeriodObserver<R, N> + ?Sized,
    {
        self.work = Work::default();
        let fail = |why, work| PeriodicError { why, work };
        let mut from = *start;
        let mut guess = guess.copied();
        // A second search from where the response settled, at most once.
        for attempt in 0..2 {
            let search = self
                .newton(integ, sys, period, &from, guess.as_ref(), observer)
                .map_err(|why| fail(why, self.work))?;
            let evidence = |me: &mut Self, integ: &mut Rosenbrock<R, N, L>| {
                classify::response(me, integ, sys, period, start).map_err(|why| fail(why, me.work))
            };
            match search {
                Search::Converged(orbit) => {
                    let margin = self.settings.margin;
                    let unstable = orbit
                        .multipliers
                        .iter()
                        .find(|m| !classify::is_stable_or_neutral(m, margin));
                    let Some(&mu) = unstable else {
                        return Ok(orbit);
                    };
                    let (response, settled) = evidence(self, integ)?;
                    if attempt == 0 && classify::repeats_every_period(&response) {
                        if let Some(s) = settled {
                            from = s;
                            guess = None;
                            continue;
                        }
                    }
                    return Err(fail(classify::unstable(mu, margin, response), self.work));
                }
                Search::Stalled { correction } => {
                    let (response, settled) = evidence(self, integ)?;
                    if attempt == 0 && classify::repeats_every_period(&response) {
                        if let Some(s) = settled {
                            from = s;
                            guess = None;
                            continue;
                        }
                    }
                    return Err(fail(classify::stalled(correction, response), self.work));
                }
            }
        }
        Err(fail(
            NoOrbit::Aperiodic {
                correction: R::of(f64::INFINITY),
                response: Response::default(),
            },
            self.work,
        ))
    }

    /// One pass from `s`, counted.
    #[allow(clippy::too_many_arguments)] // one pass's pieces
    pub(super) fn pass<S, L, F, O>(
        &mut self,
        integ: &mut Rosenbrock<R, N, L>,
        sys: &S,
        period: R,
        s: &[R; N],
        record: bool,
        forcing: &F,
        cols: &mut [[R; N]],
        exact: bool,
        observer: &mut O,
    ) -> Result<pass::Pass<R, N>, NoOrbit<R>>
    where
        S: System<R, N>,
        L: LinearSolve<R, N, S>,
        F: ColumnForcing<R, N> + ?Sized,
        O: PeriodObserver<R, N> + ?Sized,
    {
        self.work.periods += 1;
        if !cols.is_empty() {
            self.work.monodromies += 1;
        }
        let record = record || self.grid.steps() == 0;
        if record {
            self.work.recorded += 1;
        }
        let samples = self.settings.samples;
        pass::run(
            integ,
            sys,
            period,
            s,
            &mut self.grid,
            record,
            1,
            forcing,
            cols,
            exact,
            samples,
            observer,
        )
    }

    /// Newton's iteration from `start`.
    fn newton<S, L, O>(
        &mut self,
        integ: &mut Rosenbrock<R, N, L>,
        sys: &S,
        period: R,
        start: &[R; N],
        guess: Option<&[[R; N]; N]>,
        observer: &mut O,
    ) -> Result<Search<R, N>, NoOrbit<R>>
    where
        S: System<R, N>,
        L: LinearSolve<R, N, S>,
        O: PeriodObserver<R, N> + ?Sized,
    {
        let set = self.settings;
        let quarter = R::of(0.25);
        let half = R::of(0.5);
        let smallest = R::of(1.0 / 64.0);
        let mut s = *start;
        let mut m = guess.copied();
        // The last monodromy matrix computed (not updated): the multipliers'.
        let mut computed = m;
        let mut want_m = m.is_none();
        let mut record = true;
        // Set at the first step that fails: from then on the passes replay the
        // recorded steps (a smooth map: near the orbit the difference of two
        // error-controlled passes would stall the line search), and the
        // trials bring their own monodromy matrix, exact after the third
        // failed step (a strongly nonlinear orbit, on which the cheap one
        // misleads the steps).
        let mut smooth = false;
        let mut prev: Option<Iterate<R, N>> = None;
        let mut lambda = R::ONE;
        let mut correction = R::of(f64::INFINITY);
        let budget = self.work.periods.saturating_add(set.max_periods.max(2));
        loop {
            if self.work.periods >= budget {
                return Ok(Search::Stalled { correction });
            }
            let mut cols = identity::<R, N>();
            // With a coarse monodromy matrix the pass itself runs without columns.
            let coarse = want_m && set.coarse > 1;
            let ncols = if want_m && !coarse { N } else { 0 };
            let replaying = !record && self.grid.steps() > 0;
            let out = self.pass(
                integ,
                sys,
                period,
                &s,
                record,
                &Unforced,
                cols.get_mut(..ncols).unwrap_or(&mut []),
                set.exact_monodromy || self.work.backtracks >= 3,
                observer,
            );
            let p = match out {
                Ok(p) => p,
                Err(NoOrbit::Integration(e)) => match prev {
                    None => return Err(NoOrbit::Integration(e)),
                    Some(it) => {
                        // The trial's integration failed: a shorter step.
                        if lambda <= smallest {
                            return Ok(Search::Stalled { correction });
                        }
                        self.work.backtracks += 1;
                        lambda *= half;
                        s = step_from(&it.s, lambda, &it.delta);
                        record = true;
                        continue;
                    }
                },
                Err(e) => return Err(e),
            };
            // The recorded steps no longer suit the trajectory: near the orbit
            // the pass is made again with steps of its own; far from it the
            // pass serves (its error is far below the correction), and the
            // next records.
            let unsuited = replaying && p.max_error > set.replay_error;
            if unsuited && correction <= set.replay_below {
                record = true;
                continue;
            }
            let g = sub(&p.end, &s);
            let residual = set.norm(&g, &s, &p.end);
            if coarse {
                // The monodromy matrix over every `coarse`-th step of the pass
                // just made (no samples: the observer's last pass stays this one).
                self.work.periods += 1;
                self.work.monodromies += 1;
                let mut grid = core::mem::replace(&mut self.grid, Grid::new(&mut []));
                let out = pass::run(
                    integ,
                    sys,
                    period,
                    &s,
                    &mut grid,
                    false,
                    set.coarse,
                    &Unforced,
                    &mut cols,
                    set.exact_monodromy,
                    0,
                    &mut (),
                );
                self.grid = grid;
                out?;
            }
            if want_m {
                m = Some(from_columns(&cols));
                computed = m;
            }
            let map = self.work.recorded;
            // Whether `m` is this iterate's own.
            let fresh = want_m;
            if let Some(it) = prev {
                // Within the integrator's own error a residual is not compared
                // (two error-controlled passes differ by that much).
                let enough =
                    residual <= (R::ONE - lambda * quarter) * it.residual || residual <= R::ONE;
                if !(enough && residual.is_finite()) {
                    if lambda <= smallest {
                        if !it.fresh {
                            // The step came from an old monodromy matrix: the
                            // last iterate again, with its own.
                            self.work.backtracks += 1;
                            s = it.s;
                            lambda = R::ONE;
                            prev = None;
                            want_m = true;
                            smooth = true;
                            record = self.grid.steps() == 0;
                            continue;
                        }
                        return Ok(Search::Stalled { correction });
                    }
                    self.work.backtracks += 1;
                    lambda *= half;
                    s = step_from(&it.s, lambda, &it.delta);
                    // The trial brings its own matrix: accepted, it steps on.
                    want_m = true;
                    smooth = true;
                    record = self.grid.steps() == 0;
                    continue;
                }
            }
            let w = set.weights(&s, &p.end);
            if let (Some(mm), Some(it), false) = (m.as_mut(), prev, fresh) {
                // Broyden's update of the kept matrix from this step's secant:
                // (M − I)·Δs should give Δg.
                if it.map == map || secant_long(&sub(&s, &it.s), &w) {
                    newton::broyden(mm, &sub(&s, &it.s), &sub(&g, &it.g), &w);
                }
            }
            let Some(mm) = m else {
                want_m = true;
                continue;
            };
            let Some((delta, left)) = newton::correction(&mm, &g, &w) else {
                return Ok(Search::Stalled { correction });
            };
            let zero = [R::ZERO; N];
            correction = set.norm(&delta, &s, &zero);
            // A residual that no correction removes (a drift along a neutral
            // direction): no orbit through here.
            if left > R::of(0.5) * residual && residual > R::ONE {
                if fresh {
                    return Ok(Search::Stalled { correction });
                }
                want_m = true;
                continue;
            }
            if correction <= set.tolerance {
                let Some(multipliers) = eigenvalues(&scaled(&computed.unwrap_or(mm), &w)) else {
                    return Ok(Search::Stalled { correction });
                };
                let neutral = multipliers
                    .iter()
                    .filter(|x| classify::is_neutral(x, set.margin))
                    .count();
                return Ok(Search::Converged(Orbit {
                    state: s,
                    end: p.end,
                    monodromy: computed.unwrap_or(mm),
                    multipliers,
                    neutral,
                    residual,
                    correction,
                    work: self.work,
                }));
            }
            self.work.newton += 1;
            // Far from the orbit every pass brings its own monodromy matrix;
            // near it the last one serves until a step fails to cut the
            // residual fourfold.
            let far = correction > set.replay_below;
            want_m = (far && !set.chord) || prev.is_some_and(|it| residual > quarter * it.residual);
            record = (far && !smooth) || unsuited;
            prev = Some(Iterate {
                s,
                residual,
                delta,
                fresh,
                g,
                map,
            });
            lambda = R::ONE;
            s = step_from(&s, R::ONE, &delta);
        }
    }

    /// One pass from `start` replaying the recorded steps (those of the last
    /// orbit found) with the columns `cols` of the variational equations
    /// forced by `forcing`: the monodromy matrix and the sensitivities to
    /// parameters along the orbit (`docs/model.md`, (F5)). Returns `s(T)`.
    #[allow(clippy::too_many_arguments)] // one pass's pieces
    pub fn columns<S, L, F, O>(
        &mut self,
        integ: &mut Rosenbrock<R, N, L>,
        sys: &S,
        period: R,
        start: &[R; N],
        forcing: &F,
        cols: &mut [[R; N]],
        observer: &mut O,
    ) -> Result<[R; N], NoOrbit<R>>
    where
        S: System<R, N>,
        L: LinearSolve<R, N, S>,
        F: ColumnForcing<R, N> + ?Sized,
        O: PeriodObserver<R, N> + ?Sized,
    {
        self.pass(
            integ, sys, period, start, false, forcing, cols, true, observer,
        )
        .map(|p| p.end)
    }

    /// The work of the last search.
    pub fn work(&self) -> Work {
        self.work
    }
}

/// A step long enough (weighted RMS above 1000) for its secant to stand above
/// the difference of two error-controlled passes (about 1).
fn secant_long<R: Real, const N: usize>(ds: &[R; N], w: &[R; N]) -> bool {
    let mut s = R::ZERO;
    for (&d, &wi) in ds.iter().zip(w.iter()) {
        let r = d / wi;
        s += r * r;
    }
    (s / R::of_usize(N.max(1))).sqrt() > R::of(1e2)
}

/// `D⁻¹ M D` with `D = diag(w)`: the same eigenvalues, balanced.
fn scaled<R: Real, const N: usize>(m: &[[R; N]; N], w: &[R; N]) -> [[R; N]; N] {
    let mut o = *m;
    for (i, row) in o.iter_mut().enumerate() {
        let wi = w.get(i).copied().unwrap_or(R::ONE);
        for (x, &wj) in row.iter_mut().zip(w.iter()) {
            *x = *x * wj / wi;
        }
    }
    o
}
