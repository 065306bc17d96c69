//! Adaptive Dormand–Prince 5(4) with FSAL (Hairer, Nørsett & Wanner, *Solving ODEs
//! I*, II.5), its steps controlled by [`super::control`].

use super::control::{StepControl, Tolerances, Verdict};
use super::{check_span, Integrator, Stats, Work};
use crate::error::OdeError;
use crate::real::Real;
use crate::system::System;

/// Adaptive Dormand–Prince 5(4).
#[derive(Debug, Clone, Copy)]
pub struct Dopri5<R: Real, const N: usize> {
    tol: Tolerances<R, N>,
    ctl: StepControl<R>,
    fsal: Option<[R; N]>,
    stats: Stats,
}

impl<R: Real, const N: usize> Dopri5<R, N> {
    /// A Dormand–Prince integrator with the given tolerances.
    pub fn new(tol: Tolerances<R, N>) -> Self {
        Dopri5 {
            tol,
            ctl: StepControl::new(5),
            fsal: None,
            stats: Stats::default(),
        }
    }
}

/// `out = y + h·Σ c_j k_j`.
fn combine<R: Real, const N: usize>(out: &mut [R; N], y: &[R; N], h: R, terms: &[(R, &[R; N])]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = R::ZERO;
        for (c, k) in terms {
            s += *c * k.get(i).copied().unwrap_or(R::ZERO);
        }
        *o = y.get(i).copied().unwrap_or(R::ZERO) + h * s;
    }
}

impl<R: Real, const N: usize, S: System<R, N> + ?Sized> Integrator<R, N, S> for Dopri5<R, N> {
    fn advance(&mut self, sys: &S, t: &mut R, y: &mut [R; N], t_end: R) -> Result<(), OdeError> {
        check_span(*t, t_end)?;
        let c = |x: f64| R::of(x);
        let (c2, c3, c4, c5) = (c(0.2), c(0.3), c(0.8), c(8.0 / 9.0));
        let a21 = c(0.2);
        let (a31, a32) = (c(3.0 / 40.0), c(9.0 / 40.0));
        let (a41, a42, a43) = (c(44.0 / 45.0), c(-56.0 / 15.0), c(32.0 / 9.0));
        let (a51, a52, a53, a54) = (
            c(19372.0 / 6561.0),
            c(-25360.0 / 2187.0),
            c(64448.0 / 6561.0),
            c(-212.0 / 729.0),
        );
        let (a61, a62, a63, a64, a65) = (
            c(9017.0 / 3168.0),
            c(-355.0 / 33.0),
            c(46732.0 / 5247.0),
            c(49.0 / 176.0),
            c(-5103.0 / 18656.0),
        );
        let (b1, b3, b4, b5, b6) = (
            c(35.0 / 384.0),
            c(500.0 / 1113.0),
            c(125.0 / 192.0),
            c(-2187.0 / 6784.0),
            c(11.0 / 84.0),
        );
        let (e1, e3, e4, e5, e6, e7) = (
            c(71.0 / 57600.0),
            c(-71.0 / 16695.0),
            c(71.0 / 1920.0),
            c(-17253.0 / 339200.0),
            c(22.0 / 525.0),
            c(-1.0 / 40.0),
        );

        let mut k1 = match self.fsal {
            Some(k) => k,
            None => {
                let mut k = [R::ZERO; N];
                sys.rhs(*t, y, &mut k);
                self.stats.rhs_evals += 1;
                k
            }
        };
        if self.ctl.h <= R::ZERO {
            self.ctl.h = self.tol.initial_step(y, &k1, t_end - *t);
        }
        let mut k2 = [R::ZERO; N];
        let mut k3 = [R::ZERO; N];
        let mut k4 = [R::ZERO; N];
        let mut k5 = [R::ZERO; N];
        let mut k6 = [R::ZERO; N];
        let mut k7 = [R::ZERO; N];
        let mut yt = [R::ZERO; N];
        let mut y1 = [R::ZERO; N];
        let zero = [R::ZERO; N];
        let mut err = [R::ZERO; N];
        let mut attempts: u64 = 0;

        while *t < t_end {
            attempts += 1;
            if attempts > self.tol.max_steps() {
                self.fsal = Some(k1);
                return Err(OdeError::StepBudgetExhausted {
                    t: t.to_f64(),
                    steps: attempts - 1,
                });
            }
            let (h, last) = self.ctl.next_trial(*t, t_end);
            let t0 = *t;
            combine(&mut yt, y, h, &[(a21, &k1)]);
            sys.rhs(t0 + c2 * h, &yt, &mut k2);
            combine(&mut yt, y, h, &[(a31, &k1), (a32, &k2)]);
            sys.rhs(t0 + c3 * h, &yt, &mut k3);
            combine(&mut yt, y, h, &[(a41, &k1), (a42, &k2), (a43, &k3)]);
            sys.rhs(t0 + c4 * h, &yt, &mut k4);
            combine(
                &mut yt,
                y,
                h,
                &[(a51, &k1), (a52, &k2), (a53, &k3), (a54, &k4)],
            );
            sys.rhs(t0 + c5 * h, &yt, &mut k5);
            combine(
                &mut yt,
                y,
                h,
                &[(a61, &k1), (a62, &k2), (a63, &k3), (a64, &k4), (a65, &k5)],
            );
            sys.rhs(t0 + h, &yt, &mut k6);
            combine(
                &mut y1,
                y,
                h,
                &[(b1, &k1), (b3, &k3), (b4, &k4), (b5, &k5), (b6, &k6)],
            );
            sys.rhs(t0 + h, &y1, &mut k7);
            self.stats.rhs_evals += 6;
            combine(
                &mut err,
                &zero,
                h,
                &[
                    (e1, &k1),
                    (e3, &k3),
                    (e4, &k4),
                    (e5, &k5),
                    (e6, &k6),
                    (e7, &k7),
                ],
            );
            let en = self.tol.err_norm(&err, y, &y1);
            match self.ctl.judge(&self.tol, h, en, last) {
                Verdict::Accept => {
                    *t = if last { t_end } else { t0 + h };
                    *y = y1;
                    k1 = k7;
                    self.stats.steps += 1;
                }
                Verdict::Reject => self.stats.rejected += 1,
                v => {
                    self.stats.rejected += 1;
                    self.fsal = if v == Verdict::NonFinite {
                        None
                    } else {
                        Some(k1)
                    };
                    return Err(StepControl::failure(v, t0, h, &y1));
                }
            }
        }
        self.fsal = Some(k1);
        Ok(())
    }
}

impl<R: Real, const N: usize> Work for Dopri5<R, N> {
    fn stats(&self) -> Stats {
        self.stats
    }
    fn reset(&mut self) {
        self.ctl.h = R::ZERO;
        self.fsal = None;
        self.stats = Stats::default();
    }
}
