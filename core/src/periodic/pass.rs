//! One period `[0, T]` of a `T`-periodic system from a given state: integrated
//! with error control while its step sequence is recorded ([`Grid`]), or that
//! sequence replayed, with the error of every replayed step measured; the state
//! sampled at `t_k = kT/n` from the method's dense output, and the columns of
//! the variational equations advanced and sampled along the same steps.
//!
//! Replaying one recorded sequence makes the period map `s(0) ↦ s(T)` a smooth
//! function of the start and of the system's parameters: an error-controlled
//! integration changes its steps with them, and with each change its result
//! jumps by a fraction of the tolerance, which Newton's method and difference
//! quotients would see as noise.

use super::{NoOrbit, PeriodObserver};
use crate::ode::hook::{AcceptedStep, StepHook};
use crate::ode::variational::{propagate, transition, ColumnWork};
use crate::ode::{ColumnForcing, LinearSolve, Rosenbrock, StepMode};
use crate::real::Real;
use crate::system::System;

/// A recorded step sequence: the end time of each step of one period, in a
/// buffer the caller owns (bounded memory: a period that needs more steps than
/// it holds is a [`NoOrbit::Workspace`]).
#[derive(Debug)]
pub struct Grid<'w, R: Real> {
    ends: &'w mut [R],
    len: usize,
    valid: bool,
}

impl<'w, R: Real> Grid<'w, R> {
    /// An empty grid over `buffer`.
    pub fn new(buffer: &'w mut [R]) -> Self {
        Grid {
            ends: buffer,
            len: 0,
            valid: false,
        }
    }
    /// Steps of the recorded sequence (0: none recorded).
    pub fn steps(&self) -> usize {
        if self.valid {
            self.len
        } else {
            0
        }
    }
    /// Forget the recorded sequence.
    pub fn clear(&mut self) {
        self.len = 0;
        self.valid = false;
    }
    /// The end time of each recorded step (empty when none is recorded).
    pub fn ends(&self) -> &[R] {
        if self.valid {
            self.ends.get(..self.len).unwrap_or(&[])
        } else {
            &[]
        }
    }
    /// Take `ends` (strictly increasing, positive: a recording of the same
    /// period, e.g. kept from an earlier search) as the recorded sequence;
    /// `false` (and nothing recorded) when they are not increasing or do not
    /// fit the buffer.
    pub fn load(&mut self, ends: &[R]) -> bool {
        self.clear();
        let mut last = R::ZERO;
        for &e in ends {
            if !(e > last && e.is_finite()) {
                return false;
            }
            last = e;
        }
        let Some(slot) = self.ends.get_mut(..ends.len()) else {
            return false;
        };
        slot.copy_from_slice(ends);
        self.len = ends.len();
        self.valid = !ends.is_empty();
        self.valid
    }
}

/// What one period gave.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pass<R: Real, const N: usize> {
    /// `s(T)`.
    pub end: [R; N],
    /// The largest weighted error norm of a replayed step (0 for a recorded
    /// pass, whose steps the controller accepted, or a fixed-step one).
    pub max_error: R,
}

/// The hook of one period: records, samples, advances columns.
struct PassHook<'a, 'w, R: Real, const N: usize, F: ?Sized, O: ?Sized> {
    record: Option<&'a mut Grid<'w, R>>,
    overflow: usize,
    period: R,
    samples: usize,
    next: usize,
    observer: &'a mut O,
    forcing: &'a F,
    cols: &'a mut [[R; N]],
    exact: bool,
    work: ColumnWork<R, N>,
}

impl<R, S, L, F, O, const N: usize> StepHook<R, N, S, L> for PassHook<'_, '_, R, N, F, O>
where
    R: Real,
    S: System<R, N> + ?Sized,
    L: LinearSolve<R, N, S>,
    F: ColumnForcing<R, N> + ?Sized,
    O: PeriodObserver<R, N> + ?Sized,
{
    fn accepted(
        &mut self,
        sys: &S,
        solver: &L,
        step: &AcceptedStep<'_, R, N>,
    ) -> Result<(), crate::OdeError> {
        let t1 = step.t1();
        if let Some(g) = self.record.as_deref_mut() {
            match g.ends.get_mut(g.len) {
                Some(slot) => {
                    *slot = t1;
                    g.len += 1;
                }
                None => self.overflow += 1,
            }
        }
        // The samples within (t0, t1]; the last of the period at its end.
        let n = self.samples;
        let period = self.period;
        let slack = R::of(16.0) * R::EPSILON * period;
        let first = self.next;
        while self.next <= n {
            let tk = period * R::of_usize(self.next) / R::of_usize(n);
            if tk > t1 + slack {
                break;
            }
            let y = if self.next == n {
                *step.y1
            } else {
                step.interpolate(tk, step.y0, step.y1, step.u)
            };
            self.observer.state(self.next, tk, &y);
            self.next += 1;
        }
        let taken = first..self.next;
        let observer = &mut *self.observer;
        if !self.exact {
            // The step's linear transition; columns at the samples on the
            // chord between the step's ends.
            let t0 = step.t0;
            let h = step.h;
            return transition(sys, solver, step, self.cols, &mut self.work, |j, z0, z1| {
                for k in taken.clone() {
                    let tk = period * R::of_usize(k) / R::of_usize(n);
                    let s = (tk - t0) / h;
                    let mut z = *z0;
                    for (o, (&a, &b)) in z.iter_mut().zip(z0.iter().zip(z1.iter())) {
                        *o = a + s * (b - a);
                    }
                    observer.column(k, j, &z);
                }
            });
        }
        propagate(
            sys,
            solver,
            step,
            self.forcing,
            self.cols,
            self.exact,
            &mut self.work,
            |j, z0, du, z1| {
                for k in taken.clone() {
                    let z = if k == n {
                        *z1
                    } else {
                        let tk = period * R::of_usize(k) / R::of_usize(n);
                        step.interpolate(tk, z0, z1, du)
                    };
                    observer.column(k, j, &z);
                }
            },
        )
    }
}

/// Integrate one period from `start`: recording a new step sequence into
/// `grid` (`record`), or replaying the one it holds (every `stride`-th step
/// end, and the last; `stride = 1`: all of them); the columns `cols`
/// advanced with `forcing` (exactly or to first order: `exact`); `observer`
/// handed the samples.
#[allow(clippy::too_many_arguments)] // one period's pieces
pub(crate) fn run<R, S, L, F, O, const N: usize>(
    integ: &mut Rosenbrock<R, N, L>,
    sys: &S,
    period: R,
    start: &[R; N],
    grid: &mut Grid<'_, R>,
    record: bool,
    stride: usize,
    forcing: &F,
    cols: &mut [[R; N]],
    exact: bool,
    samples: usize,
    observer: &mut O,
) -> Result<Pass<R, N>, NoOrbit<R>>
where
    R: Real,
    S: System<R, N>,
    L: LinearSolve<R, N, S>,
    F: ColumnForcing<R, N> + ?Sized,
    O: PeriodObserver<R, N> + ?Sized,
{
    observer.begin(start);
    integ.restart_at::<S>(R::ZERO, start);
    let replay = !record && grid.valid && matches!(integ.mode(), StepMode::Adaptive(_));
    if replay {
        let mut hook = PassHook {
            record: None,
            overflow: 0,
            period,
            samples,
            next: 1,
            observer,
            forcing,
            cols,
            exact,
            work: ColumnWork::default(),
        };
        let mut max_error = R::ZERO;
        let mut end = *start;
        let ends = grid.ends();
        let last = ends.len().saturating_sub(1);
        let stride = stride.max(1);
        for (i, &te) in ends.iter().enumerate() {
            if (i + 1) % stride != 0 && i != last {
                continue;
            }
            let (_, y, en) = integ
                .replay_step(sys, te, &mut hook)
                .map_err(NoOrbit::Integration)?;
            end = y;
            max_error = R::max_of(max_error, en);
        }
        return Ok(Pass { end, max_error });
    }
    if record {
        grid.clear();
    }
    let mut hook = PassHook {
        record: if record { Some(grid) } else { None },
        overflow: 0,
        period,
        samples,
        next: 1,
        observer,
        forcing,
        cols,
        exact,
        work: ColumnWork::default(),
    };
    let mut t = R::ZERO;
    let mut y = *start;
    let dense = integ.dense_output();
    integ.set_dense_output(false);
    let out = integ.advance_hooked(sys, &mut t, &mut y, period, &mut hook);
    integ.set_dense_output(dense);
    out.map_err(NoOrbit::Integration)?;
    if let Some(g) = hook.record {
        if hook.overflow > 0 {
            return Err(NoOrbit::Workspace {
                steps: g.len + hook.overflow,
            });
        }
        g.valid = true;
    }
    Ok(Pass {
        end: y,
        max_error: R::ZERO,
    })
}
