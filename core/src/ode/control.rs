//! Error control shared by the adaptive methods: [`Tolerances`], the weighted RMS
//! error norm, the first step and the step-size controller.
//!
//! After a trial step of length `h` with weighted error norm `‖e‖` the next step is
//! `h·clamp(0.9·‖e‖^(−1/q), 0.2, 5)` (`q` = order of the error estimate + 1); the
//! trial is accepted when `‖e‖ ≤ 1`. A non-finite error shrinks the step tenfold.
//! Below `h_min` the integration gives up with a typed error.

use crate::error::{OdeError, ParamError};
use crate::real::Real;

/// Absolute and relative tolerances of the adaptive methods, and their step limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<R: Real, const N: usize> {
    rtol: R,
    atol: [R; N],
    h_min: R,
    h_max: R,
    max_steps: u64,
}

impl<R: Real, const N: usize> Tolerances<R, N> {
    /// `rtol` (> 0) with per-state absolute tolerances `atol` (finite, ≥ 0, in each
    /// state's unit), steps in `[h_min, h_max]` (s, 0 < h_min ≤ h_max), at most 10⁷ steps per
    /// [`Integrator::advance`](super::Integrator::advance) call.
    pub fn new(rtol: R, atol: [R; N], h_min: R, h_max: R) -> Result<Self, ParamError> {
        ParamError::check("integrator.rtol", rtol.to_f64(), 0.0, 1e12, true)?;
        for a in atol.iter() {
            ParamError::check("integrator.atol", a.to_f64(), 0.0, f64::MAX, false)?;
        }
        ParamError::check("integrator.h_min", h_min.to_f64(), 0.0, 1e6, true)?;
        ParamError::check(
            "integrator.h_max",
            h_max.to_f64(),
            h_min.to_f64(),
            1e6,
            false,
        )?;
        Ok(Tolerances {
            rtol,
            atol,
            h_min,
            h_max,
            max_steps: 10_000_000,
        })
    }

    /// The same tolerances with at most `max_steps` accepted plus rejected steps per
    /// `advance` call (at least 1).
    pub fn with_max_steps(self, max_steps: u64) -> Self {
        Tolerances {
            max_steps: max_steps.max(1),
            ..self
        }
    }

    /// Relative tolerance.
    pub fn rtol(&self) -> R {
        self.rtol
    }
    /// Absolute tolerances.
    pub fn atol(&self) -> &[R; N] {
        &self.atol
    }
    /// Smallest step (s).
    pub fn h_min(&self) -> R {
        self.h_min
    }
    /// Largest step (s).
    pub fn h_max(&self) -> R {
        self.h_max
    }
    /// Step budget per `advance` call.
    pub fn max_steps(&self) -> u64 {
        self.max_steps
    }

    /// Weighted RMS norm of an error vector against the larger of two states.
    pub(crate) fn err_norm(&self, err: &[R; N], y0: &[R; N], y1: &[R; N]) -> R {
        let mut s = R::ZERO;
        for (((e, a), y0), y1) in err
            .iter()
            .zip(self.atol.iter())
            .zip(y0.iter())
            .zip(y1.iter())
        {
            let scale = *a + self.rtol * R::max_of(y0.abs(), y1.abs());
            let r = *e / scale;
            s += r * r;
        }
        (s / R::of_usize(N.max(1))).sqrt()
    }

    /// Initial step guess (Hairer's rule, simplified): `0.01·‖y‖/‖f‖`, clamped to the
    /// span and the step limits.
    pub(crate) fn initial_step(&self, y: &[R; N], f0: &[R; N], span: R) -> R {
        let zero = [R::ZERO; N];
        let d0 = self.err_norm(y, &zero, y);
        let d1 = self.err_norm(f0, &zero, y);
        let h = if d0 < R::of(1e-5) || d1 < R::of(1e-5) {
            R::of(1e-6)
        } else {
            R::of(0.01) * d0 / d1
        };
        R::clamp_to(R::min_of(h, span), self.h_min, self.h_max)
    }
}

/// What the controller makes of a trial step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Keep the step.
    Accept,
    /// Try again with the (smaller) step the controller now holds.
    Reject,
    /// The error was not finite at the smallest step.
    NonFinite,
    /// The error was too large at the smallest step.
    TooSmall,
}

/// The step size of an adaptive method across steps and `advance` calls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepControl<R: Real> {
    /// The step the next trial takes (0: not yet chosen).
    pub h: R,
    /// `1/q`, the exponent of the error norm.
    exponent: R,
}

impl<R: Real> StepControl<R> {
    /// A controller for an error estimate of order `q − 1`.
    pub fn new(q: u8) -> Self {
        StepControl {
            h: R::ZERO,
            exponent: R::ONE / R::of(f64::from(q.max(1))),
        }
    }

    /// The step of the next trial toward `t_end` from `t`: the controller's step,
    /// or what remains when that is (nearly) all of it. The flag says whether the
    /// step was cut to land on `t_end`.
    pub fn next_trial(&self, t: R, t_end: R) -> (R, bool) {
        let remaining = t_end - t;
        let h = R::min_of(self.h, remaining);
        if h >= remaining || remaining - h < R::of(1e-3) * h {
            (remaining, true)
        } else {
            (h, false)
        }
    }

    /// Judge a trial of length `h` with weighted error norm `en`, and set the step
    /// of the next trial. `landed`: the trial was cut to land on a target, so an
    /// accepted one keeps the controller's longer step for the next call.
    pub fn judge<const N: usize>(
        &mut self,
        tol: &Tolerances<R, N>,
        h: R,
        en: R,
        landed: bool,
    ) -> Verdict {
        if !en.is_finite() {
            if h <= tol.h_min {
                return Verdict::NonFinite;
            }
            self.h = R::max_of(h * R::of(0.1), tol.h_min);
            return Verdict::Reject;
        }
        let fac = if en == R::ZERO {
            R::of(5.0)
        } else {
            R::clamp_to(R::of(0.9) * en.powf(-self.exponent), R::of(0.2), R::of(5.0))
        };
        if en <= R::ONE {
            if !landed || h >= self.h {
                self.h = R::min_of(h * fac, tol.h_max);
            }
            Verdict::Accept
        } else if h <= tol.h_min {
            Verdict::TooSmall
        } else {
            self.h = R::max_of(h * R::min_of(fac, R::ONE), tol.h_min);
            Verdict::Reject
        }
    }

    /// The error for a verdict that gives up, at trial start `t0` with step `h`.
    pub fn failure<const N: usize>(verdict: Verdict, t0: R, h: R, candidate: &[R; N]) -> OdeError {
        match verdict {
            Verdict::NonFinite => OdeError::NonFinite {
                t: (t0 + h).to_f64(),
                index: super::first_non_finite(candidate).unwrap_or(0),
            },
            _ => OdeError::StepSizeTooSmall {
                t: t0.to_f64(),
                h: h.to_f64(),
            },
        }
    }
}
