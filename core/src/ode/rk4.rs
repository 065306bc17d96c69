//! Classical fourth-order Runge–Kutta at a fixed step.

use super::{check_span, first_non_finite, fixed_substeps, is_positive, Integrator, Stats, Work};
use crate::error::OdeError;
use crate::real::Real;
use crate::system::System;

/// Classical RK4 at a fixed step: each `advance` splits its span into the fewest
/// equal sub-steps not longer than `h`.
#[derive(Debug, Clone, Copy)]
pub struct Rk4<R: Real> {
    h: R,
    stats: Stats,
}

/// `out = y + c·k`.
fn axpy<R: Real, const N: usize>(out: &mut [R; N], y: &[R; N], c: R, k: &[R; N]) {
    for ((o, &a), &b) in out.iter_mut().zip(y.iter()).zip(k.iter()) {
        *o = a + c * b;
    }
}

impl<R: Real> Rk4<R> {
    /// RK4 with step `h` (s).
    pub fn new(h: R) -> Self {
        Rk4 {
            h,
            stats: Stats::default(),
        }
    }

    /// The largest step (s).
    pub fn step_size(&self) -> R {
        self.h
    }

    /// One RK4 step of length `h` from `(t, y)`.
    pub fn step<S: System<R, N> + ?Sized, const N: usize>(
        &mut self,
        sys: &S,
        t: R,
        y: &mut [R; N],
        h: R,
    ) {
        let half = R::of(0.5);
        let mut k1 = [R::ZERO; N];
        let mut k2 = [R::ZERO; N];
        let mut k3 = [R::ZERO; N];
        let mut k4 = [R::ZERO; N];
        let mut tmp = [R::ZERO; N];
        sys.rhs(t, y, &mut k1);
        axpy(&mut tmp, y, half * h, &k1);
        sys.rhs(t + half * h, &tmp, &mut k2);
        axpy(&mut tmp, y, half * h, &k2);
        sys.rhs(t + half * h, &tmp, &mut k3);
        axpy(&mut tmp, y, h, &k3);
        sys.rhs(t + h, &tmp, &mut k4);
        let sixth = h / R::of(6.0);
        let two = R::of(2.0);
        for ((((o, &a), &b), &c), &d) in y
            .iter_mut()
            .zip(k1.iter())
            .zip(k2.iter())
            .zip(k3.iter())
            .zip(k4.iter())
        {
            *o += sixth * (a + two * (b + c) + d);
        }
        self.stats.steps += 1;
        self.stats.rhs_evals += 4;
    }
}

impl<R: Real, const N: usize, S: System<R, N> + ?Sized> Integrator<R, N, S> for Rk4<R> {
    fn advance(&mut self, sys: &S, t: &mut R, y: &mut [R; N], t_end: R) -> Result<(), OdeError> {
        check_span(*t, t_end)?;
        if !is_positive(self.h) {
            return Err(OdeError::InvalidSpan);
        }
        let span = t_end - *t;
        if span == R::ZERO {
            return Ok(());
        }
        let (n, h) = fixed_substeps(span, self.h);
        let t0 = *t;
        for k in 0..n {
            let tk = t0 + R::of(k as f64) * h;
            self.step(sys, tk, y, h);
            if let Some(index) = first_non_finite(y) {
                return Err(OdeError::NonFinite {
                    t: (tk + h).to_f64(),
                    index,
                });
            }
        }
        *t = t_end;
        Ok(())
    }
}

impl<R: Real> Work for Rk4<R> {
    fn stats(&self) -> Stats {
        self.stats
    }
    fn reset(&mut self) {
        self.stats = Stats::default();
    }
}
