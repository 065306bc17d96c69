//! Integrators over fixed-size state arrays `[R; N]`, allocation-free.
//!
//! - [`Rk4`] (`rk4.rs`): classical fourth-order Runge–Kutta at a fixed step;
//! - [`Dopri5`] (`dopri5.rs`): adaptive Dormand–Prince 5(4);
//! - [`Rosenbrock`] (`rosenbrock.rs`): linearly implicit (Rosenbrock) methods for the
//!   stiff decoupler end stop, one engine for every [`RosenbrockMethod`]
//!   (`tableau.rs`): Shampine & Reichelt's L-stable 2(3) (MATLAB `ode23s`) and
//!   Hairer & Wanner's L-stable Rodas4 with its order-3 continuous extension. It runs
//!   error-controlled (with dense output: samples come from the interpolant, not from
//!   steps cut to the sample grid) or at a fixed step (what an ECU runs), and solves
//!   its linear systems through a [`LinearSolve`] (`linsolve.rs`): a dense LU by
//!   default, or a model's own structured elimination; the stages of one trial
//!   step and their scratch are `stages.rs`;
//! - `control.rs`: [`Tolerances`], the error norm and the step-size controller that
//!   Dopri5 and the Rosenbrock methods share;
//! - `hook.rs`: what an accepted step hands to its observer (the periodic
//!   solver records and replays steps through it);
//! - `variational.rs`: the variational equations integrated beside the state
//!   ([`ColumnForcing`], [`Unforced`]), for the monodromy matrix and the
//!   parameter sensitivities.
//!
//! Every integrator implements [`Integrator::advance`], which hands back the state
//! at a target time exactly, so a caller samples the solution on a uniform grid
//! (the streaming objectives need that) while adaptive methods keep their step size
//! across calls.

mod control;
mod dopri5;
pub(crate) mod hook;
mod linsolve;
mod rk4;
mod rosenbrock;
mod stages;
mod tableau;
pub(crate) mod variational;

pub use crate::system::System;
pub use control::Tolerances;
pub use dopri5::Dopri5;
pub use linsolve::{DenseLu, LinearSolve};
pub use rk4::Rk4;
pub use rosenbrock::{Rosenbrock, StepMode};
pub use tableau::RosenbrockMethod;
pub use variational::{ColumnForcing, Unforced};

use crate::error::OdeError;
use crate::real::Real;

/// Work counters of an integrator (cumulative until [`Work::reset`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Jacobian evaluations.
    pub jacobians: u64,
    /// Factorizations of the iteration matrix.
    pub lu_decompositions: u64,
}

/// A time integrator of systems `S` (an implicit method may need more of `S` than
/// its right-hand side: see [`LinearSolve`]).
pub trait Integrator<R: Real, const N: usize, S: System<R, N> + ?Sized>: Work {
    /// Advance `y` from `*t` to `t_end` (exactly), updating `*t`.
    fn advance(&mut self, sys: &S, t: &mut R, y: &mut [R; N], t_end: R) -> Result<(), OdeError>;
}

/// What every integrator keeps across [`Integrator::advance`] calls, whatever the
/// system: its work counters and its history.
pub trait Work {
    /// Work done so far.
    fn stats(&self) -> Stats;
    /// Forget the step-size history, cached derivatives and counters.
    fn reset(&mut self);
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

#[inline]
fn first_non_finite<R: Real, const N: usize>(y: &[R; N]) -> Option<usize> {
    // One pass without branches first: `v·0` is zero for a finite `v`, NaN otherwise.
    let probe = y.iter().fold(R::ZERO, |a, &v| a + v * R::ZERO);
    if probe.is_finite() {
        None
    } else {
        y.iter().position(|v| !v.is_finite())
    }
}
