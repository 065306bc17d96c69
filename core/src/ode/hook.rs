//! What an accepted Rosenbrock step hands to the code that runs after it: the
//! step itself ([`AcceptedStep`], with its dense output), and the
//! [`StepHook`] that receives it (the variational equations of
//! `variational.rs`, the recording and sampling of one period in
//! `crate::periodic`).

use super::tableau::{Tableau, MAX_STAGES};
use crate::error::OdeError;
use crate::real::Real;

/// An accepted step as a [`StepHook`] sees it: its start, its length and its
/// stage vectors `u_i` (the first `stages` of them), with the factorization of
/// `W = I − hγJ` at its start still current in the solver.
pub(crate) struct AcceptedStep<'a, R: Real, const N: usize> {
    /// The coefficients of the method.
    pub tab: &'a Tableau<R>,
    /// Where the step started.
    pub t0: R,
    /// Its length.
    pub h: R,
    /// The state at its start.
    pub y0: &'a [R; N],
    /// The state at its end.
    pub y1: &'a [R; N],
    /// Its stage vectors.
    pub u: &'a [[R; N]; MAX_STAGES],
    /// How many stages made the step.
    pub stages: usize,
}

/// What runs after each accepted step, with the step and the solver that made
/// it (the variational equations, `variational.rs`); `()` does nothing.
pub(crate) trait StepHook<R: Real, const N: usize, S: ?Sized, L> {
    /// Called once per accepted step, before the integrator moves on.
    fn accepted(
        &mut self,
        sys: &S,
        solver: &L,
        step: &AcceptedStep<'_, R, N>,
    ) -> Result<(), OdeError>;
}

impl<R: Real, const N: usize, S: ?Sized, L> StepHook<R, N, S, L> for () {
    #[inline(always)]
    fn accepted(&mut self, _: &S, _: &L, _: &AcceptedStep<'_, R, N>) -> Result<(), OdeError> {
        Ok(())
    }
}

impl<R: Real, const N: usize> AcceptedStep<'_, R, N> {
    /// The stages the solution uses (an error-only last stage left out).
    pub fn used_stages(&self) -> usize {
        self.tab
            .m
            .iter()
            .take(self.stages.min(MAX_STAGES))
            .rposition(|&m| m != R::ZERO)
            .map_or(0, |i| i + 1)
    }

    /// The end of the step.
    pub fn t1(&self) -> R {
        self.t0 + self.h
    }

    /// The method's dense output at `t` within the step for a quantity that
    /// went from `z0` to `z1` with stage vectors `u` (the state's own, or a
    /// column's of the variational equations: the formula is linear in them):
    /// `(1 − s) z0 + s z1 + s(1 − s)(Σ d2_i u_i + s Σ d3_i u_i)`, `s = (t − t0)/h`.
    pub fn interpolate(&self, t: R, z0: &[R; N], z1: &[R; N], u: &[[R; N]; MAX_STAGES]) -> [R; N] {
        let s = (t - self.t0) / self.h;
        let s1 = R::ONE - s;
        let mut out = [R::ZERO; N];
        for ((o, &a), &b) in out.iter_mut().zip(z0.iter()).zip(z1.iter()) {
            *o = s1 * a + s * b;
        }
        let w = s * s1;
        for ((ui, &d2), &d3) in u
            .iter()
            .zip(self.tab.d2.iter())
            .zip(self.tab.d3.iter())
            .take(self.used_stages())
        {
            let c = w * (d2 + s * d3);
            if c != R::ZERO {
                for (o, &v) in out.iter_mut().zip(ui.iter()) {
                    *o += c * v;
                }
            }
        }
        out
    }
}
