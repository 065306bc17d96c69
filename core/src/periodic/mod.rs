//! The periodic steady state of a system forced with period `T`, by Newton's
//! method on the period map (shooting), with its Floquet multipliers; and a
//! typed answer when there is no stable orbit of period `T`.
//!
//! The orbit is the fixed point of `P(s) = s(T)` for `s(0) = s`
//! (`docs/model.md`, (P1)–(P5)). From a start, each step integrates one period
//! (`pass`) with the monodromy matrix `M = ∂s(T)/∂s(0)` from the variational
//! equations (`ode/variational.rs`) and solves
//!
//! ```text
//! (M − I)·Δ = −(P(s) − s),    s ← s + λΔ
//! ```
//!
//! in the weighted units of the integrator's tolerances (`Δ̂_i = Δ_i / w_i`,
//! `w_i = atol_i + rtol·|s_i|`), with `λ` backtracked (halved, down to
//! 1/64) when the residual does not fall by `λ/4` or the trial's integration
//! fails. `M` is recomputed on a pass after any step that did not reduce the
//! residual fourfold; otherwise the last one is kept (a chord step). Far from
//! the orbit each pass is error-controlled and records its steps ([`Grid`]);
//! once the correction is below [`Shooting::replay_below`] the passes replay
//! that sequence, so that the period map is smooth and Newton's method
//! converges to the fixed point of one discrete map — unless a replayed step
//! errs by more than [`Shooting::replay_error`] times the tolerance, when the
//! steps are recorded again. Converged: the weighted RMS of `Δ̂` at most
//! [`Shooting::tolerance`].
//!
//! Then the Floquet multipliers (`floquet.rs`, the eigenvalues of `M`) decide:
//! all within the unit circle (or within [`Shooting::margin`] of `+1`, a
//! family of orbits along a conserved quantity) is an [`Orbit`]; one beyond it
//! is a [`NoOrbit`] that names the instability — below `−1` a period doubling,
//! a complex pair a beating (quasi-periodic) response, above `+1` a saddle. The
//! response itself over [`Shooting::evidence_periods`] periods from the start
//! (`classify.rs`) gives the evidence, and when that response has settled on
//! another orbit of period `T` (a jump) the search starts again from it. When
//! Newton's method makes no progress, the response alone decides: it repeats
//! after `m ≥ 2` periods (a subharmonic) or it does not repeat at all.

mod classify;
mod floquet;
mod newton;
mod pass;

pub use classify::Response;
pub use floquet::{eigenvalues, Multiplier};
pub use pass::Grid;

use crate::error::OdeError;
use crate::ode::{ColumnForcing, LinearSolve, Rosenbrock, Unforced};
use crate::real::Real;
use crate::system::System;

/// What the search hands out while it integrates: each pass begins with
/// [`begin`](Self::begin), then gives the state at `t_k = kT/n`, `k = 1 … n`
/// (`n` = [`Shooting::samples`]) and, on a pass with columns, each column at
/// each sample. The last complete pass before [`Shooter::orbit`] returns an
/// orbit is the pass from the orbit's state.
pub trait PeriodObserver<R: Real, const N: usize> {
    /// A pass begins from `start`.
    fn begin(&mut self, _start: &[R; N]) {}
    /// The state at sample `k` (time `t`).
    fn state(&mut self, _k: usize, _t: R, _y: &[R; N]) {}
    /// Column `j` of the variational equations at sample `k` (after
    /// [`state`](Self::state) for that sample).
    fn column(&mut self, _k: usize, _j: usize, _z: &[R; N]) {}
}

impl<R: Real, const N: usize> PeriodObserver<R, N> for () {}

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shooting<R: Real, const N: usize> {
    /// Absolute weights of the norm (each state's unit): the integrator's.
    pub atol: [R; N],
    /// Relative weight of the norm: the integrator's.
    pub rtol: R,
    /// Converged when the weighted RMS of the Newton correction is at most this.
    pub tolerance: R,
    /// Passes from which on the steps are replayed, in units of the norm.
    pub replay_below: R,
    /// The largest error norm of a replayed step before the steps are recorded
    /// again (the controller accepts up to 1).
    pub replay_error: R,
    /// The most one-period integrations of one Newton search (there are at
    /// most two, the second from where the evidence's response settled: a
    /// search costs at most `2·max_periods + evidence_periods` periods).
    pub max_periods: u32,
    /// Periods of the response integrated for the evidence when there is no
    /// stable orbit.
    pub evidence_periods: u32,
    /// A multiplier of modulus above `1 + margin` is unstable; one within
    /// `margin` of `+1` neutral.
    pub margin: R,
    /// Samples per period handed to the observer (0: none).
    pub samples: usize,
    /// Passes that bring a monodromy matrix take it over every `coarse`-th
    /// step of the pass (1: every step, on the pass itself): a matrix for
    /// Newton's steps at a fraction of the work, in a pass of its own.
    pub coarse: usize,
    /// The monodromy matrix of the search's passes exact to the method's
    /// order (`true`), or first-order in the step at half the work (`false`,
    /// the default: enough for Newton's steps and for the multipliers;
    /// `ode/variational.rs`).
    pub exact_monodromy: bool,
    /// Keep the monodromy matrix far from the orbit too, while the residual
    /// falls fourfold a step (a chord method); `false`: a fresh one on every
    /// pass while the correction exceeds [`replay_below`](Self::replay_below).
    pub chord: bool,
}

impl<R: Real, const N: usize> Shooting<R, N> {
    /// The defaults for the integrator's tolerances `atol`, `rtol`:
    /// correction `1e-2`, replay below `10`, replayed step error `2`, 40
    /// periods per search, evidence over 24, margin `1e-3`, no samples.
    pub fn new(atol: [R; N], rtol: R) -> Self {
        Shooting {
            atol,
            rtol,
            tolerance: R::of(1e-2),
            replay_below: R::of(10.0),
            replay_error: R::of(2.0),
            max_periods: 40,
            evidence_periods: 24,
            margin: R::of(1e-3),
            samples: 0,
            chord: false,
            exact_monodromy: false,
            coarse: 1,
        }
    }

    /// Weighted RMS of `d` against the larger of two states.
    pub fn norm(&self, d: &[R; N], a: &[R; N], b: &[R; N]) -> R {
        let mut s = R::ZERO;
        for (((d, w), a), b) in d.iter().zip(self.atol.iter()).zip(a.iter()).zip(b.iter()) {
            let scale = *w + self.rtol * R::max_of(a.abs(), b.abs());
            let r = if scale > R::ZERO { *d / scale } else { *d };
            s += r * r;
        }
        (s / R::of_usize(N.max(1))).sqrt()
    }

    /// The weights of the norm, `atol_i + rtol·max(|a_i|, |b_i|)`.
    pub fn weights(&self, a: &[R; N], b: &[R; N]) -> [R; N] {
        let mut w = [R::ONE; N];
        for (((o, &at), &x), &y) in w
            .iter_mut()
            .zip(self.atol.iter())
            .zip(a.iter())
            .zip(b.iter())
        {
            let s = at + self.rtol * R::max_of(x.abs(), y.abs());
            *o = if s > R::ZERO { s } else { R::ONE };
        }
        w
    }
}

/// The work of one search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// One-period integrations.
    pub periods: u32,
    /// Of them, with the monodromy matrix.
    pub monodromies: u32,
    /// Of them, error-controlled with their steps recorded.
    pub recorded: u32,
    /// Newton steps taken (accepted iterates).
    pub newton: u32,
    /// Backtracked trials.
    pub backtracks: u32,
}

/// A stable periodic orbit of period `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit<R: Real, const N: usize> {
    /// `s(0)` on the orbit: the start of the last pass.
    pub state: [R; N],
    /// `s(T)` of that pass.
    pub end: [R; N],
    /// The monodromy matrix (row = component of `s(T)`).
    pub monodromy: [[R; N]; N],
    /// Its eigenvalues, by decreasing modulus.
    pub multipliers: [Multiplier<R>; N],
    /// Multipliers within the margin of `+1` (neutral: a family of orbits).
    pub neutral: usize,
    /// Weighted RMS of `s(T) − s(0)` of the last pass.
    pub residual: R,
    /// Weighted RMS of the last Newton correction: the estimated distance of
    /// `state` from the fixed point.
    pub correction: R,
    /// What the search took.
    pub work: Work,
}

/// Why there is no stable orbit of period `T` (or no search).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoOrbit<R: Real> {
    /// The integration from the start failed.
    Integration(OdeError),
    /// A period needs more steps than the grid's buffer holds.
    Workspace {
        /// Steps it needed.
        steps: usize,
    },
    /// An orbit of period `T` exists but a real multiplier below `−1` repels
    /// from it: the response doubles its period (a subharmonic of `2T`).
    PeriodDoubling {
        /// That multiplier.
        multiplier: R,
        /// The response from the start.
        response: Response<R>,
    },
    /// An orbit of period `T` exists but a complex pair of multipliers of
    /// modulus above 1 (or on the unit circle, undamped) repels from it or
    /// circles it: the response beats, quasi-periodic, at `angle / (2πT)`.
    Beating {
        /// The multiplier of the pair with positive angle.
        multiplier: Multiplier<R>,
        /// The response from the start.
        response: Response<R>,
    },
    /// An orbit of period `T` exists but a real multiplier above `+1` repels
    /// from it, and the response did not settle on another.
    Saddle {
        /// That multiplier.
        multiplier: R,
        /// The response from the start.
        response: Response<R>,
    },
    /// No orbit of period `T` found; the response repeats after `order`
    /// periods.
    Subharmonic {
        /// The period of the response in periods of the forcing (2 … 4).
        order: u32,
        /// The response from the start.
        response: Response<R>,
    },
    /// No orbit of period `T` found and the response does not repeat within
    /// 4 periods: quasi-periodic, irregular or still drifting.
    Aperiodic {
        /// The last Newton correction (weighted RMS).
        correction: R,
        /// The response from the start.
        response: Response<R>,
    },
}

/// A search that ended without a stable orbit: why, and what it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicError<R: Real> {
    /// Why.
    pub why: NoOrbit<R>,
    /// The work done.
    pub work: Work,
}

impl<R: Real> core::fmt::Display for NoOrbit<R> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            NoOrbit::Integration(e) => write!(f, "the integration failed: {e:?}"),
            NoOrbit::Workspace { steps } => {
                write!(f, "one period needs {steps} steps, more than the buffer holds")
            }
            NoOrbit::PeriodDoubling { multiplier, .. } => write!(
                f,
                "no stable response of the forcing's period: a Floquet multiplier of {:.4} (below −1) doubles the period",
                multiplier.to_f64()
            ),
            NoOrbit::Beating { multiplier, .. } => write!(
                f,
                "no stable response of the forcing's period: a pair of Floquet multipliers of modulus {:.4} at ±{:.4} rad per period makes it beat",
                multiplier.modulus().to_f64(),
                multiplier.angle().to_f64()
            ),
            NoOrbit::Saddle { multiplier, .. } => write!(
                f,
                "the response of the forcing's period is unstable (a Floquet multiplier of {:.4} above +1)",
                multiplier.to_f64()
            ),
            NoOrbit::Subharmonic { order, .. } => write!(
                f,
                "no response of the forcing's period: the response repeats every {order} periods"
            ),
            NoOrbit::Aperiodic { .. } => write!(
                f,
                "no response of the forcing's period: the response does not repeat within 4 periods"
            ),
        }
    }
}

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
    fn pass<S, L, F, O>(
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

/// The start `S(0)` of the periodic solution of the variational equations,
/// `S(0) = (I − M)⁻¹·Z(T)`, for the column `z_end = Z(T)` of a pass from
/// `Z(0) = 0` with the monodromy matrix `m` (`docs/model.md`, (F5)): the
/// sensitivity of the orbit's start to the column's parameter. Solved in the
/// weights `w` as Newton's corrections are, neutral directions (a conserved
/// quantity, which a parameter does not move along the orbit) left out;
/// `None` when the decomposition fails.
pub fn periodic_start<R: Real, const N: usize>(
    m: &[[R; N]; N],
    z_end: &[R; N],
    w: &[R; N],
) -> Option<[R; N]> {
    newton::correction(m, z_end, w).map(|(s, _)| s)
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
