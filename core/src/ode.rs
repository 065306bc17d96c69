//! Integrators over fixed-size state arrays `[R; N]`, allocation-free.
//!
//! - [`Rk4`]: classical fourth-order Runge–Kutta at a fixed step (what an ECU runs);
//! - [`Dopri5`]: adaptive Dormand–Prince 5(4) with FSAL and PI-free step control;
//! - [`Rosenbrock23`]: the L-stable modified Rosenbrock triple of Shampine and
//!   Reichelt (MATLAB `ode23s`), second order with a third-order error estimate, for
//!   the stiff decoupler end stop. It also runs at a fixed step without error control.
//!
//! All three implement [`Integrator::advance`], which carries the state from `t` to a
//! target time exactly, so a caller samples the solution on a uniform grid (the
//! streaming objectives need that) while adaptive methods keep their step size
//! across calls.

use crate::error::OdeError;
use crate::linalg::{at, lu_factor, lu_solve};
use crate::real::Real;

/// A first-order system `y' = f(t, y)` of `N` states.
pub trait System<R: Real, const N: usize> {
    /// Evaluate `dydt = f(t, y)`.
    fn rhs(&self, t: R, y: &[R; N], dydt: &mut [R; N]);

    /// Analytic Jacobian `∂f/∂y` into `jac` (row = equation). Return `false` (the
    /// default) to let the integrator form it by forward differences.
    fn jacobian(&self, _t: R, _y: &[R; N], _jac: &mut [[R; N]; N]) -> bool {
        false
    }
}

/// Work counters of an integrator (cumulative until [`Integrator::reset`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations (including those for finite-difference Jacobians).
    pub rhs_evals: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// LU factorizations.
    pub lu_decompositions: u64,
}

/// A time integrator.
pub trait Integrator<R: Real, const N: usize> {
    /// Advance `y` from `*t` to `t_end` (exactly), updating `*t`.
    fn advance<S: System<R, N>>(
        &mut self,
        sys: &S,
        t: &mut R,
        y: &mut [R; N],
        t_end: R,
    ) -> Result<(), OdeError>;
    /// Work done so far.
    fn stats(&self) -> Stats;
    /// Forget the step-size history, cached derivatives and counters (call after
    /// the state was changed from outside).
    fn reset(&mut self);
}

/// Absolute and relative tolerances of the adaptive methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances<R: Real, const N: usize> {
    /// Relative tolerance.
    pub rtol: R,
    /// Absolute tolerance of each state, in that state's unit.
    pub atol: [R; N],
    /// Smallest step allowed (s).
    pub h_min: R,
    /// Largest step allowed (s).
    pub h_max: R,
    /// Largest number of accepted plus rejected steps per [`Integrator::advance`] call.
    pub max_steps: u64,
}

impl<R: Real, const N: usize> Tolerances<R, N> {
    /// `rtol` with per-state absolute tolerances `atol`, steps in `[h_min, h_max]`.
    pub fn new(rtol: R, atol: [R; N], h_min: R, h_max: R) -> Self {
        Tolerances {
            rtol,
            atol,
            h_min,
            h_max,
            max_steps: 10_000_000,
        }
    }

    /// Weighted RMS norm of an error vector against the larger of two states.
    fn err_norm(&self, err: &[R; N], y0: &[R; N], y1: &[R; N]) -> R {
        let mut s = R::ZERO;
        for (i, e) in err.iter().enumerate() {
            let scale = at(&self.atol, i) + self.rtol * R::max_of(at(y0, i).abs(), at(y1, i).abs());
            let r = *e / scale;
            s += r * r;
        }
        (s / R::of_usize(N.max(1))).sqrt()
    }
}

/// True for a positive number (false for NaN).
fn is_positive<R: Real>(x: R) -> bool {
    x.partial_cmp(&R::ZERO) == Some(core::cmp::Ordering::Greater)
}

fn check_span<R: Real>(t: R, t_end: R) -> Result<(), OdeError> {
    if !t.is_finite() || !t_end.is_finite() || t_end < t {
        Err(OdeError::InvalidSpan)
    } else {
        Ok(())
    }
}

/// The fewest equal sub-steps not longer than `h` that cover `span`, and their
/// length (the rounding of `span / h` is tolerated).
fn fixed_substeps<R: Real>(span: R, h: R) -> (u64, R) {
    let ratio = span / h;
    let mut n = ratio.floor().to_f64() as u64;
    if R::of(n as f64) < ratio * (R::ONE - R::of(64.0) * R::EPSILON) {
        n += 1;
    }
    let n = n.max(1);
    (n, span / R::of(n as f64))
}

fn first_non_finite<R: Real, const N: usize>(y: &[R; N]) -> Option<usize> {
    y.iter().position(|v| !v.is_finite())
}

// ---------------------------------------------------------------------------------
// RK4
// ---------------------------------------------------------------------------------

/// Classical RK4 at a fixed step: each `advance` splits its span into the fewest
/// equal sub-steps not longer than `h`.
#[derive(Debug, Clone, Copy)]
pub struct Rk4<R: Real> {
    /// Largest step (s).
    pub h: R,
    stats: Stats,
}

impl<R: Real> Rk4<R> {
    /// RK4 with step `h` (s).
    pub fn new(h: R) -> Self {
        Rk4 {
            h,
            stats: Stats::default(),
        }
    }

    /// One RK4 step of length `h` from `(t, y)`.
    pub fn step<S: System<R, N>, const N: usize>(&mut self, sys: &S, t: R, y: &mut [R; N], h: R) {
        let half = R::of(0.5);
        let mut k1 = [R::ZERO; N];
        let mut k2 = [R::ZERO; N];
        let mut k3 = [R::ZERO; N];
        let mut k4 = [R::ZERO; N];
        let mut tmp = [R::ZERO; N];
        sys.rhs(t, y, &mut k1);
        for (i, o) in tmp.iter_mut().enumerate() {
            *o = at(y, i) + half * h * at(&k1, i);
        }
        sys.rhs(t + half * h, &tmp, &mut k2);
        for (i, o) in tmp.iter_mut().enumerate() {
            *o = at(y, i) + half * h * at(&k2, i);
        }
        sys.rhs(t + half * h, &tmp, &mut k3);
        for (i, o) in tmp.iter_mut().enumerate() {
            *o = at(y, i) + h * at(&k3, i);
        }
        sys.rhs(t + h, &tmp, &mut k4);
        let sixth = h / R::of(6.0);
        let two = R::of(2.0);
        for (i, o) in y.iter_mut().enumerate() {
            *o += sixth * (at(&k1, i) + two * (at(&k2, i) + at(&k3, i)) + at(&k4, i));
        }
        self.stats.steps += 1;
        self.stats.rhs_evals += 4;
    }
}

impl<R: Real, const N: usize> Integrator<R, N> for Rk4<R> {
    fn advance<S: System<R, N>>(
        &mut self,
        sys: &S,
        t: &mut R,
        y: &mut [R; N],
        t_end: R,
    ) -> Result<(), OdeError> {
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
    fn stats(&self) -> Stats {
        self.stats
    }
    fn reset(&mut self) {
        self.stats = Stats::default();
    }
}

// ---------------------------------------------------------------------------------
// Dormand–Prince 5(4)
// ---------------------------------------------------------------------------------

/// Adaptive Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.5).
#[derive(Debug, Clone, Copy)]
pub struct Dopri5<R: Real, const N: usize> {
    /// Tolerances and step limits.
    pub tol: Tolerances<R, N>,
    h: R,
    fsal: Option<[R; N]>,
    stats: Stats,
}

impl<R: Real, const N: usize> Dopri5<R, N> {
    /// A Dormand–Prince integrator with the given tolerances.
    pub fn new(tol: Tolerances<R, N>) -> Self {
        Dopri5 {
            tol,
            h: R::ZERO,
            fsal: None,
            stats: Stats::default(),
        }
    }
}

/// Initial step guess (Hairer's rule, simplified): h = 0.01·‖y‖/‖f‖ clamped.
fn initial_step<R: Real, const N: usize>(
    tol: &Tolerances<R, N>,
    y: &[R; N],
    f0: &[R; N],
    span: R,
) -> R {
    let zero = [R::ZERO; N];
    let d0 = tol.err_norm(y, &zero, y);
    let d1 = tol.err_norm(f0, &zero, y);
    let h = if d0 < R::of(1e-5) || d1 < R::of(1e-5) {
        R::of(1e-6)
    } else {
        R::of(0.01) * d0 / d1
    };
    R::clamp_to(
        R::min_of(h, span),
        tol.h_min,
        R::max_of(tol.h_min, tol.h_max),
    )
}

impl<R: Real, const N: usize> Integrator<R, N> for Dopri5<R, N> {
    fn advance<S: System<R, N>>(
        &mut self,
        sys: &S,
        t: &mut R,
        y: &mut [R; N],
        t_end: R,
    ) -> Result<(), OdeError> {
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
        if self.h <= R::ZERO {
            self.h = initial_step(&self.tol, y, &k1, t_end - *t);
        }
        let mut k2 = [R::ZERO; N];
        let mut k3 = [R::ZERO; N];
        let mut k4 = [R::ZERO; N];
        let mut k5 = [R::ZERO; N];
        let mut k6 = [R::ZERO; N];
        let mut k7 = [R::ZERO; N];
        let mut yt = [R::ZERO; N];
        let mut y1 = [R::ZERO; N];
        let mut err = [R::ZERO; N];
        let mut attempts: u64 = 0;

        while *t < t_end {
            attempts += 1;
            if attempts > self.tol.max_steps {
                self.fsal = Some(k1);
                return Err(OdeError::StepBudgetExhausted {
                    t: t.to_f64(),
                    steps: attempts - 1,
                });
            }
            let remaining = t_end - *t;
            // Land exactly on t_end; avoid a sliver of a last step.
            let mut h = R::min_of(self.h, remaining);
            let last = h >= remaining || remaining - h < R::of(1e-3) * h;
            if last {
                h = remaining;
            }
            let t0 = *t;
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i) + h * a21 * at(&k1, i);
            }
            sys.rhs(t0 + c2 * h, &yt, &mut k2);
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i) + h * (a31 * at(&k1, i) + a32 * at(&k2, i));
            }
            sys.rhs(t0 + c3 * h, &yt, &mut k3);
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i) + h * (a41 * at(&k1, i) + a42 * at(&k2, i) + a43 * at(&k3, i));
            }
            sys.rhs(t0 + c4 * h, &yt, &mut k4);
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i)
                    + h * (a51 * at(&k1, i)
                        + a52 * at(&k2, i)
                        + a53 * at(&k3, i)
                        + a54 * at(&k4, i));
            }
            sys.rhs(t0 + c5 * h, &yt, &mut k5);
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i)
                    + h * (a61 * at(&k1, i)
                        + a62 * at(&k2, i)
                        + a63 * at(&k3, i)
                        + a64 * at(&k4, i)
                        + a65 * at(&k5, i));
            }
            sys.rhs(t0 + h, &yt, &mut k6);
            for (i, o) in y1.iter_mut().enumerate() {
                *o = at(y, i)
                    + h * (b1 * at(&k1, i)
                        + b3 * at(&k3, i)
                        + b4 * at(&k4, i)
                        + b5 * at(&k5, i)
                        + b6 * at(&k6, i));
            }
            sys.rhs(t0 + h, &y1, &mut k7);
            self.stats.rhs_evals += 6;
            for (i, o) in err.iter_mut().enumerate() {
                *o = h
                    * (e1 * at(&k1, i)
                        + e3 * at(&k3, i)
                        + e4 * at(&k4, i)
                        + e5 * at(&k5, i)
                        + e6 * at(&k6, i)
                        + e7 * at(&k7, i));
            }
            let en = self.tol.err_norm(&err, y, &y1);
            if !en.is_finite() {
                // Overflow inside the step: shrink hard, or give up at h_min.
                self.stats.rejected += 1;
                if h <= self.tol.h_min {
                    self.fsal = None;
                    let index = first_non_finite(&y1)
                        .or_else(|| first_non_finite(&k7))
                        .unwrap_or(0);
                    return Err(OdeError::NonFinite {
                        t: (t0 + h).to_f64(),
                        index,
                    });
                }
                self.h = R::max_of(h * R::of(0.1), self.tol.h_min);
                continue;
            }
            let fac = if en == R::ZERO {
                R::of(5.0)
            } else {
                R::clamp_to(R::of(0.9) * en.powf(R::of(-0.2)), R::of(0.2), R::of(5.0))
            };
            if en <= R::ONE {
                *t = if last { t_end } else { t0 + h };
                *y = y1;
                k1 = k7;
                self.stats.steps += 1;
                // Keep the controller's step, not the clipped last one.
                if !last || h >= self.h {
                    self.h = R::min_of(h * fac, self.tol.h_max);
                }
            } else {
                self.stats.rejected += 1;
                if h <= self.tol.h_min {
                    self.fsal = Some(k1);
                    return Err(OdeError::StepSizeTooSmall {
                        t: t0.to_f64(),
                        h: h.to_f64(),
                    });
                }
                self.h = R::max_of(h * R::min_of(fac, R::ONE), self.tol.h_min);
            }
        }
        self.fsal = Some(k1);
        Ok(())
    }
    fn stats(&self) -> Stats {
        self.stats
    }
    fn reset(&mut self) {
        self.h = R::ZERO;
        self.fsal = None;
        self.stats = Stats::default();
    }
}

// ---------------------------------------------------------------------------------
// Rosenbrock 2(3), L-stable (ode23s)
// ---------------------------------------------------------------------------------

/// How the Rosenbrock method chooses its steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepMode<R: Real, const N: usize> {
    /// Error-controlled steps.
    Adaptive(Tolerances<R, N>),
    /// A fixed step (s), no error estimate (one LU and two f-evaluations a step).
    Fixed(R),
}

/// The modified Rosenbrock triple of Shampine & Reichelt, "The MATLAB ODE Suite",
/// SIAM J. Sci. Comput. 18 (1997): L-stable, order 2, error estimate of order 3.
///
/// Each step solves with `W = I − h·d·J`, `d = 1/(2 + √2)`. The Jacobian `J` comes
/// from [`System::jacobian`] or forward differences; `∂f/∂t` from a forward
/// difference in time.
#[derive(Debug, Clone, Copy)]
pub struct Rosenbrock23<R: Real, const N: usize> {
    /// Step selection.
    pub mode: StepMode<R, N>,
    h: R,
    fsal: Option<[R; N]>,
    stats: Stats,
}

impl<R: Real, const N: usize> Rosenbrock23<R, N> {
    /// Error-controlled Rosenbrock 2(3).
    pub fn adaptive(tol: Tolerances<R, N>) -> Self {
        Rosenbrock23 {
            mode: StepMode::Adaptive(tol),
            h: R::ZERO,
            fsal: None,
            stats: Stats::default(),
        }
    }
    /// Fixed-step linearly implicit Rosenbrock (the second-order formula only).
    pub fn fixed(h: R) -> Self {
        Rosenbrock23 {
            mode: StepMode::Fixed(h),
            h,
            fsal: None,
            stats: Stats::default(),
        }
    }

    /// Jacobian (analytic or forward differences) and time derivative at `(t, y)`.
    #[allow(clippy::too_many_arguments)] // all inputs and both outputs of one evaluation
    fn jacobian<S: System<R, N>>(
        &mut self,
        sys: &S,
        t: R,
        y: &[R; N],
        f0: &[R; N],
        h: R,
        jac: &mut [[R; N]; N],
        dfdt: &mut [R; N],
    ) {
        let sqrt_eps = R::EPSILON.sqrt();
        let atol = match &self.mode {
            StepMode::Adaptive(tol) => Some(tol.atol),
            StepMode::Fixed(_) => None,
        };
        if !sys.jacobian(t, y, jac) {
            let mut yp = *y;
            let mut fp = [R::ZERO; N];
            for j in 0..N {
                let yj = at(y, j);
                // Perturbation scaled by the state's own size or its tolerance.
                let floor = match &atol {
                    Some(a) => at(a, j) * R::of(1e3),
                    None => R::of(1e-8),
                };
                let dj = sqrt_eps * R::max_of(yj.abs(), floor);
                let dj = if dj > R::ZERO { dj } else { sqrt_eps };
                if let Some(p) = yp.get_mut(j) {
                    *p = yj + dj;
                }
                let dj = at(&yp, j) - yj; // the representable perturbation
                sys.rhs(t, &yp, &mut fp);
                self.stats.rhs_evals += 1;
                for (row, (&fpi, &f0i)) in jac.iter_mut().zip(fp.iter().zip(f0.iter())) {
                    if let Some(e) = row.get_mut(j) {
                        *e = (fpi - f0i) / dj;
                    }
                }
                if let Some(p) = yp.get_mut(j) {
                    *p = yj;
                }
            }
        }
        let dt = sqrt_eps * R::max_of(t.abs(), h);
        let mut ft = [R::ZERO; N];
        sys.rhs(t + dt, y, &mut ft);
        self.stats.rhs_evals += 1;
        for ((d, &a), &b) in dfdt.iter_mut().zip(ft.iter()).zip(f0.iter()) {
            *d = (a - b) / dt;
        }
        self.stats.jacobians += 1;
    }
}

impl<R: Real, const N: usize> Integrator<R, N> for Rosenbrock23<R, N> {
    fn advance<S: System<R, N>>(
        &mut self,
        sys: &S,
        t: &mut R,
        y: &mut [R; N],
        t_end: R,
    ) -> Result<(), OdeError> {
        check_span(*t, t_end)?;
        let d = R::ONE / (R::of(2.0) + R::of(2.0).sqrt());
        let e32 = R::of(6.0) + R::of(2.0).sqrt();
        let half = R::of(0.5);
        let two = R::of(2.0);
        let (adaptive, tol) = match self.mode {
            StepMode::Adaptive(tol) => (true, Some(tol)),
            StepMode::Fixed(h) => {
                if !is_positive(h) {
                    return Err(OdeError::InvalidSpan);
                }
                (false, None)
            }
        };
        let mut f0 = match self.fsal {
            Some(f) => f,
            None => {
                let mut f = [R::ZERO; N];
                sys.rhs(*t, y, &mut f);
                self.stats.rhs_evals += 1;
                f
            }
        };
        let span = t_end - *t;
        let mut n_fixed: u64 = 0;
        let mut h_fixed = R::ZERO;
        if let StepMode::Fixed(h) = self.mode {
            if span > R::ZERO {
                (n_fixed, h_fixed) = fixed_substeps(span, h);
            }
        } else if let Some(tol) = &tol {
            if self.h <= R::ZERO {
                self.h = initial_step(tol, y, &f0, span);
            }
        }
        let mut jac = [[R::ZERO; N]; N];
        let mut dfdt = [R::ZERO; N];
        let mut piv = [0usize; N];
        let mut k1 = [R::ZERO; N];
        let mut k2 = [R::ZERO; N];
        let mut k3 = [R::ZERO; N];
        let mut f1 = [R::ZERO; N];
        let mut f2 = [R::ZERO; N];
        let mut yt = [R::ZERO; N];
        let mut err = [R::ZERO; N];
        let mut attempts: u64 = 0;
        let mut fixed_done: u64 = 0;
        let mut need_jac = true;
        let mut w = [[R::ZERO; N]; N];
        let mut w_h: Option<R> = None;

        while *t < t_end {
            attempts += 1;
            let (h, last) = if adaptive {
                let Some(tol) = &tol else {
                    return Err(OdeError::InvalidSpan);
                };
                if attempts > tol.max_steps {
                    self.fsal = Some(f0);
                    return Err(OdeError::StepBudgetExhausted {
                        t: t.to_f64(),
                        steps: attempts - 1,
                    });
                }
                let remaining = t_end - *t;
                let mut h = R::min_of(self.h, remaining);
                let last = h >= remaining || remaining - h < R::of(1e-3) * h;
                if last {
                    h = remaining;
                }
                (h, last)
            } else {
                (h_fixed, fixed_done + 1 == n_fixed)
            };
            let t0 = *t;
            if need_jac {
                self.jacobian(sys, t0, y, &f0, h, &mut jac, &mut dfdt);
                need_jac = false;
                w_h = None;
            }
            // W = I − h d J, factored again only when J or h changed.
            if w_h != Some(h) {
                for (i, (wr, jr)) in w.iter_mut().zip(jac.iter()).enumerate() {
                    for (j, (we, &je)) in wr.iter_mut().zip(jr.iter()).enumerate() {
                        *we = if i == j { R::ONE } else { R::ZERO } - h * d * je;
                    }
                }
                self.stats.lu_decompositions += 1;
                if !lu_factor(&mut w, &mut piv) {
                    self.fsal = Some(f0);
                    return Err(OdeError::SingularMatrix { t: t0.to_f64() });
                }
                w_h = Some(h);
            }
            // k1 = W⁻¹ (f0 + h d T)
            for (i, o) in k1.iter_mut().enumerate() {
                *o = at(&f0, i) + h * d * at(&dfdt, i);
            }
            lu_solve(&w, &piv, &mut k1);
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i) + half * h * at(&k1, i);
            }
            sys.rhs(t0 + half * h, &yt, &mut f1);
            // k2 = W⁻¹ (f1 − k1) + k1
            for (i, o) in k2.iter_mut().enumerate() {
                *o = at(&f1, i) - at(&k1, i);
            }
            lu_solve(&w, &piv, &mut k2);
            for (o, &a) in k2.iter_mut().zip(k1.iter()) {
                *o += a;
            }
            for (i, o) in yt.iter_mut().enumerate() {
                *o = at(y, i) + h * at(&k2, i);
            }
            let t1 = if last { t_end } else { t0 + h };
            sys.rhs(t1, &yt, &mut f2);
            self.stats.rhs_evals += 2;

            let accept = if let Some(tol) = &tol {
                // k3 = W⁻¹ [f2 − e32 (k2 − f1) − 2 (k1 − f0) + h d T]
                for (i, o) in k3.iter_mut().enumerate() {
                    *o = at(&f2, i)
                        - e32 * (at(&k2, i) - at(&f1, i))
                        - two * (at(&k1, i) - at(&f0, i))
                        + h * d * at(&dfdt, i);
                }
                lu_solve(&w, &piv, &mut k3);
                let h6 = h / R::of(6.0);
                for (i, o) in err.iter_mut().enumerate() {
                    *o = h6 * (at(&k1, i) - two * at(&k2, i) + at(&k3, i));
                }
                let en = tol.err_norm(&err, y, &yt);
                if !en.is_finite() {
                    self.stats.rejected += 1;
                    if h <= tol.h_min {
                        self.fsal = None;
                        let index = first_non_finite(&yt).unwrap_or(0);
                        return Err(OdeError::NonFinite {
                            t: t1.to_f64(),
                            index,
                        });
                    }
                    self.h = R::max_of(h * R::of(0.1), tol.h_min);
                    false
                } else {
                    let fac = if en == R::ZERO {
                        R::of(5.0)
                    } else {
                        R::clamp_to(
                            R::of(0.9) * en.powf(R::of(-1.0 / 3.0)),
                            R::of(0.2),
                            R::of(5.0),
                        )
                    };
                    if en <= R::ONE {
                        if !last || h >= self.h {
                            self.h = R::min_of(h * fac, tol.h_max);
                        }
                        true
                    } else {
                        self.stats.rejected += 1;
                        if h <= tol.h_min {
                            self.fsal = Some(f0);
                            return Err(OdeError::StepSizeTooSmall {
                                t: t0.to_f64(),
                                h: h.to_f64(),
                            });
                        }
                        // The Jacobian at t0 stays valid; only W changes with h.
                        self.h = R::max_of(h * R::min_of(fac, R::ONE), tol.h_min);
                        false
                    }
                }
            } else {
                true
            };
            if accept {
                if let Some(index) = first_non_finite(&yt) {
                    self.fsal = None;
                    return Err(OdeError::NonFinite {
                        t: t1.to_f64(),
                        index,
                    });
                }
                *y = yt;
                *t = t1;
                f0 = f2;
                self.stats.steps += 1;
                fixed_done += 1;
                need_jac = true;
                if !adaptive && fixed_done >= n_fixed {
                    *t = t_end;
                }
            }
        }
        self.fsal = Some(f0);
        Ok(())
    }
    fn stats(&self) -> Stats {
        self.stats
    }
    fn reset(&mut self) {
        if let StepMode::Fixed(h) = self.mode {
            self.h = h;
        } else {
            self.h = R::ZERO;
        }
        self.fsal = None;
        self.stats = Stats::default();
    }
}
