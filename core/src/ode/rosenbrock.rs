//! The Rosenbrock engine: one implementation for every [`RosenbrockMethod`], every
//! [`LinearSolve`], error-controlled or at a fixed step.
//!
//! A step from `(t, y)` with step `h` evaluates the Jacobian once (through the
//! solver), factors `W = I − hγJ` once (again only when a rejection changes `h`),
//! and solves once per stage, in the transformed form of `tableau.rs`; the stage
//! vectors `u_i` come from `W u_i = hγ·(right-hand side)`.
//!
//! - Error-controlled ([`StepMode::Adaptive`]): steps chosen by `control.rs`. With
//!   dense output (the default for methods that have it) the integrator steps
//!   freely and [`Integrator::advance`] returns the interpolant at the target time:
//!   sampling a signal at 2 kHz does not cap the step. The integrator then owns the
//!   trajectory: it continues from its own last step as long as the caller hands
//!   back the `(t, y)` it returned, and restarts from the caller's values otherwise.
//! - Fixed step ([`StepMode::Fixed`]): the fewest equal steps not longer than `h`
//!   per `advance`, without the stages that serve only the error estimate — the
//!   linearly implicit W-method an ECU runs (order 2 for `Ros23` with any `W`).

use super::control::{StepControl, Tolerances, Verdict};
use super::hook::{AcceptedStep, StepHook};
use super::linsolve::{DenseLu, LinearSolve};
use super::stages::{run_stages, Scratch, Trial};
use super::tableau::{RosenbrockMethod, Tableau, MAX_STAGES};
use super::{check_span, first_non_finite, fixed_substeps, is_positive, Integrator, Stats, Work};
use crate::error::OdeError;
use crate::real::Real;
use crate::system::System;

/// How a Rosenbrock method chooses its steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepMode<R: Real, const N: usize> {
    /// Error-controlled steps.
    Adaptive(Tolerances<R, N>),
    /// A fixed step (s), no error estimate.
    Fixed(R),
}

/// The last accepted step, for dense output.
#[derive(Debug, Clone, Copy)]
struct LastStep<R: Real, const N: usize> {
    t0: R,
    h: R,
    y0: [R; N],
    /// `Σ d2_i u_i` and `Σ d3_i u_i`.
    w2: [R; N],
    w3: [R; N],
}

/// A Rosenbrock method over `N` states with the linear solver `L`.
#[derive(Debug, Clone, Copy)]
pub struct Rosenbrock<R: Real, const N: usize, L = DenseLu<R, N>> {
    tab: Tableau<R>,
    method: RosenbrockMethod,
    mode: StepMode<R, N>,
    solver: L,
    ctl: StepControl<R>,
    dense: bool,
    /// Where the integrator's own trajectory stands, and `f` there when known.
    t: R,
    y: [R; N],
    f0: Option<[R; N]>,
    last: Option<LastStep<R, N>>,
    /// What the last `advance` handed out (`None`: nothing yet, or reset).
    out: Option<(R, [R; N])>,
    stats: Stats,
    work: Scratch<R, N>,
}

impl<R: Real, const N: usize> Rosenbrock<R, N, DenseLu<R, N>> {
    /// `method` with error control and a dense LU of the system's analytic Jacobian.
    pub fn adaptive(method: RosenbrockMethod, tol: Tolerances<R, N>) -> Self {
        Self::new(method, StepMode::Adaptive(tol), DenseLu::default())
    }
    /// `method` at a fixed step `h` (s) with a dense LU.
    pub fn fixed(method: RosenbrockMethod, h: R) -> Self {
        Self::new(method, StepMode::Fixed(h), DenseLu::default())
    }
}

impl<R: Real, const N: usize, L> Rosenbrock<R, N, L> {
    /// `method` in `mode`, solving through `solver`. Dense output is on for
    /// error-controlled methods that have an interpolant.
    pub fn new(method: RosenbrockMethod, mode: StepMode<R, N>, solver: L) -> Self {
        let tab = Tableau::of(method);
        Rosenbrock {
            tab,
            method,
            mode,
            solver,
            ctl: StepControl::new(tab.q),
            dense: matches!(mode, StepMode::Adaptive(_)),
            t: R::ZERO,
            y: [R::ZERO; N],
            f0: None,
            last: None,
            out: None,
            stats: Stats::default(),
            work: Scratch {
                u: [[R::ZERO; N]; MAX_STAGES],
                f: [R::ZERO; N],
                dfdt: [R::ZERO; N],
            },
        }
    }

    /// The same integrator with dense output on or off (off: every step is cut to
    /// land on the target times). Fixed steps never use it.
    pub fn with_dense_output(mut self, on: bool) -> Self {
        self.dense = on && matches!(self.mode, StepMode::Adaptive(_));
        self
    }

    /// Start the next [`Integrator::advance`] from the caller's `(t, y)`, keeping
    /// the step size: for a system whose input changed at `t` (a new
    /// communication step of a co-simulation), where continuing the own
    /// trajectory would reuse derivatives of the old input.
    pub fn restart(&mut self) {
        self.out = None;
    }

    /// Whether dense output is on.
    pub(crate) fn dense_output(&self) -> bool {
        self.dense
    }

    /// Dense output on or off between calls. Turned off while the integrator's
    /// own trajectory is ahead of what it handed out (a dense step past the
    /// last target), the next call restarts from the caller's values.
    pub(crate) fn set_dense_output(&mut self, on: bool) {
        if !on && self.out.is_some_and(|(t, _)| t != self.t) {
            self.out = None;
        }
        self.dense = on && matches!(self.mode, StepMode::Adaptive(_));
    }

    /// The method.
    pub fn method(&self) -> RosenbrockMethod {
        self.method
    }

    /// The step mode.
    pub fn mode(&self) -> &StepMode<R, N> {
        &self.mode
    }

    /// The interpolant of the last step at `t` (within it).
    fn interpolate(&self, last: &LastStep<R, N>, t: R) -> [R; N] {
        let s = (t - last.t0) / last.h;
        let s1 = R::ONE - s;
        let mut out = [R::ZERO; N];
        for ((((o, &y0), &y1), &w2), &w3) in out
            .iter_mut()
            .zip(last.y0.iter())
            .zip(self.y.iter())
            .zip(last.w2.iter())
            .zip(last.w3.iter())
        {
            *o = s1 * y0 + s * y1 + s * s1 * (w2 + s * w3);
        }
        out
    }
}

impl<R: Real, const N: usize, L> Rosenbrock<R, N, L> {
    /// Factor `W` for step `h` at `t0`.
    fn factor<S: System<R, N>>(&mut self, sys: &S, t0: R, h: R) -> Result<(), OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        self.stats.lu_decompositions += 1;
        if self.solver.factor(sys, h * self.tab.gamma) {
            Ok(())
        } else {
            Err(OdeError::SingularMatrix { t: t0.to_f64() })
        }
    }

    /// Take the trial as the new point of the trajectory.
    fn accept(&mut self, trial: Trial<R, N>, h: R, landed_on: Option<R>) -> Result<R, OdeError> {
        let t0 = self.t;
        let t1 = landed_on.unwrap_or(t0 + h);
        if let Some(index) = first_non_finite(&trial.y1) {
            self.f0 = None;
            self.last = None;
            return Err(OdeError::NonFinite {
                t: t1.to_f64(),
                index,
            });
        }
        if self.dense {
            let mut w2 = [R::ZERO; N];
            let mut w3 = [R::ZERO; N];
            for ((ui, &d2), &d3) in self
                .work
                .u
                .iter()
                .zip(self.tab.d2.iter())
                .zip(self.tab.d3.iter())
                .take(self.tab.stages)
            {
                for ((a, b), &v) in w2.iter_mut().zip(w3.iter_mut()).zip(ui.iter()) {
                    *a += d2 * v;
                    *b += d3 * v;
                }
            }
            self.last = Some(LastStep {
                t0,
                h,
                y0: self.y,
                w2,
                w3,
            });
        }
        self.y = trial.y1;
        self.t = t1;
        self.f0 = trial.f1;
        self.stats.steps += 1;
        Ok(h)
    }

    /// `f` and the Jacobian at the integrator's own point (`f` kept from the
    /// last step when it has it).
    fn start_step<S: System<R, N>>(&mut self, sys: &S) -> Result<[R; N], OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        let (t0, y0) = (self.t, self.y);
        let dfdt = &mut self.work.dfdt;
        match self.f0 {
            Some(f) => {
                self.solver.jacobian(sys, t0, &y0, dfdt)?;
                Ok(f)
            }
            None => {
                let mut f = [R::ZERO; N];
                self.solver.rhs_and_jacobian(sys, t0, &y0, &mut f, dfdt)?;
                self.stats.rhs_evals += 1;
                Ok(f)
            }
        }
    }

    /// One step of exactly `h` from the integrator's own point, taken without
    /// a test: a fixed step, or a step replayed from a recorded sequence. With
    /// `check` all stages run and the step's weighted error norm is returned
    /// (0 without).
    fn take_step<S: System<R, N>, H: StepHook<R, N, S, L>>(
        &mut self,
        sys: &S,
        h: R,
        check: Option<&Tolerances<R, N>>,
        f0: [R; N],
        hook: &mut H,
    ) -> Result<R, OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        let t0 = self.t;
        self.factor(sys, t0, h)?;
        let trial = run_stages(
            &self.tab,
            check,
            t0,
            &self.y,
            sys,
            &self.solver,
            &f0,
            h,
            &mut self.work,
            &mut self.stats,
        );
        let en = trial.en;
        let y0 = self.y;
        self.accept(trial, h, None)?;
        let stages = if check.is_some() {
            self.tab.stages
        } else {
            self.tab.main_stages
        };
        self.after(sys, hook, t0, h, &y0, stages)?;
        Ok(en)
    }

    /// Restart the integrator's own trajectory at `(t, y)`.
    pub(crate) fn restart_at<S: System<R, N>>(&mut self, t: R, y: &[R; N])
    where
        L: LinearSolve<R, N, S>,
    {
        self.t = t;
        self.y = *y;
        self.f0 = None;
        self.last = None;
        self.out = None;
        <L as LinearSolve<R, N, S>>::restart(&mut self.solver);
    }

    /// One step from the integrator's own point (after
    /// [`restart_at`](Self::restart_at) or an earlier replayed step) to `t_end`, accepted
    /// whatever its error, handed to `hook`; returns the new point and, when
    /// the integrator is error-controlled, the step's weighted error norm
    /// (the controller would have accepted it at ≤ 1), else 0.
    pub(crate) fn replay_step<S: System<R, N>, H: StepHook<R, N, S, L>>(
        &mut self,
        sys: &S,
        t_end: R,
        hook: &mut H,
    ) -> Result<(R, [R; N], R), OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        let h = t_end - self.t;
        if !is_positive(h) || !h.is_finite() {
            return Err(OdeError::InvalidSpan);
        }
        let f0 = self.start_step(sys)?;
        self.stats.jacobians += 1;
        let check = match self.mode {
            StepMode::Adaptive(tol) => Some(tol),
            StepMode::Fixed(_) => None,
        };
        let en = self.take_step(sys, h, check.as_ref(), f0, hook)?;
        self.t = t_end;
        self.out = Some((self.t, self.y));
        Ok((self.t, self.y, en))
    }

    /// Hand the step just accepted to `hook`.
    #[inline(always)]
    fn after<S: System<R, N>, H: StepHook<R, N, S, L>>(
        &self,
        sys: &S,
        hook: &mut H,
        t0: R,
        h: R,
        y0: &[R; N],
        stages: usize,
    ) -> Result<(), OdeError> {
        hook.accepted(
            sys,
            &self.solver,
            &AcceptedStep {
                tab: &self.tab,
                t0,
                h,
                y0,
                y1: &self.y,
                u: &self.work.u,
                stages,
            },
        )
    }

    /// One step from the integrator's `(t, y)`: a fixed step of `h_fixed`, or
    /// error-controlled trials (cut to land on `t_end` without dense output) until
    /// one is accepted.
    fn step<S: System<R, N>, H: StepHook<R, N, S, L>>(
        &mut self,
        sys: &S,
        t_end: R,
        h_fixed: R,
        attempts: &mut u64,
        hook: &mut H,
    ) -> Result<(), OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        let t0 = self.t;
        let f0 = self.start_step(sys)?;
        self.stats.jacobians += 1;
        let tol = match self.mode {
            StepMode::Adaptive(tol) => tol,
            StepMode::Fixed(_) => return self.take_step(sys, h_fixed, None, f0, hook).map(|_| ()),
        };
        if self.ctl.h <= R::ZERO {
            self.ctl.h = tol.initial_step(&self.y, &f0, R::max_of(t_end - t0, tol.h_min()));
        }
        let mut factored: Option<R> = None;
        loop {
            *attempts += 1;
            if *attempts > tol.max_steps() {
                self.f0 = Some(f0);
                return Err(OdeError::StepBudgetExhausted {
                    t: t0.to_f64(),
                    steps: *attempts - 1,
                });
            }
            let (h, landed) = if self.dense {
                (self.ctl.h, false)
            } else {
                self.ctl.next_trial(t0, t_end)
            };
            if factored != Some(h) {
                self.factor(sys, t0, h)?;
                factored = Some(h);
            }
            let trial = run_stages(
                &self.tab,
                Some(&tol),
                t0,
                &self.y,
                sys,
                &self.solver,
                &f0,
                h,
                &mut self.work,
                &mut self.stats,
            );
            match self.ctl.judge(&tol, h, trial.en, landed) {
                Verdict::Accept => {
                    let end = if landed { Some(t_end) } else { None };
                    let y0 = self.y;
                    self.accept(trial, h, end)?;
                    return self.after(sys, hook, t0, h, &y0, self.tab.stages);
                }
                Verdict::Reject => self.stats.rejected += 1,
                v => {
                    self.stats.rejected += 1;
                    self.f0 = Some(f0);
                    return Err(StepControl::failure(v, t0, h, &trial.y1));
                }
            }
        }
    }
}

impl<R, const N: usize, L> Rosenbrock<R, N, L>
where
    R: Real,
{
    /// [`Integrator::advance`] for any system this solver can solve.
    pub fn advance_with<S: System<R, N>>(
        &mut self,
        sys: &S,
        t: &mut R,
        y: &mut [R; N],
        t_end: R,
    ) -> Result<(), OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        self.advance_hooked(sys, t, y, t_end, &mut ())
    }

    /// [`advance_with`](Self::advance_with), handing every accepted step to
    /// `hook`.
    pub(crate) fn advance_hooked<S: System<R, N>, H: StepHook<R, N, S, L>>(
        &mut self,
        sys: &S,
        t: &mut R,
        y: &mut [R; N],
        t_end: R,
        hook: &mut H,
    ) -> Result<(), OdeError>
    where
        L: LinearSolve<R, N, S>,
    {
        check_span(*t, t_end)?;
        if let StepMode::Fixed(h) = self.mode {
            if !is_positive(h) {
                return Err(OdeError::InvalidSpan);
            }
        }
        // Continue the own trajectory only from what was handed out last.
        let continuing = matches!(self.out, Some((to, yo)) if to == *t && yo == *y);
        if !continuing {
            self.t = *t;
            self.y = *y;
            self.f0 = None;
            self.last = None;
            self.solver.restart();
        }
        let mut attempts: u64 = 0;
        match self.mode {
            StepMode::Fixed(h) => {
                let span = t_end - self.t;
                if span > R::ZERO {
                    // Each step advances `self.t` by `h` (no integer-to-float
                    // conversion per step: software on a Cortex-M4F); the last lands
                    // on `t_end` exactly below.
                    let (n, h) = fixed_substeps(span, h);
                    for _ in 0..n {
                        self.step(sys, t_end, h, &mut attempts, hook)?;
                    }
                }
                self.t = t_end;
                *y = self.y;
            }
            StepMode::Adaptive(_) => {
                while self.t < t_end {
                    self.step(sys, t_end, R::ZERO, &mut attempts, hook)?;
                }
                *y = match &self.last {
                    Some(last) if self.dense && self.t > t_end => self.interpolate(last, t_end),
                    _ => self.y,
                };
            }
        }
        *t = t_end;
        self.out = Some((t_end, *y));
        Ok(())
    }
}

impl<R, S, L, const N: usize> Integrator<R, N, S> for Rosenbrock<R, N, L>
where
    R: Real,
    S: System<R, N>,
    L: LinearSolve<R, N, S>,
{
    fn advance(&mut self, sys: &S, t: &mut R, y: &mut [R; N], t_end: R) -> Result<(), OdeError> {
        self.advance_with(sys, t, y, t_end)
    }
}

impl<R: Real, const N: usize, L> Work for Rosenbrock<R, N, L> {
    // (A restart from new values after `reset` also restarts the solver: see
    // `advance_with`.)
    fn stats(&self) -> Stats {
        self.stats
    }
    fn reset(&mut self) {
        self.ctl.h = R::ZERO;
        self.f0 = None;
        self.last = None;
        self.out = None;
        self.stats = Stats::default();
    }
}
