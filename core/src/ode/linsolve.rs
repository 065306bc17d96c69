//! The linear algebra of a Rosenbrock step: `W = I − γJ` with `J = ∂f/∂y`, factored
//! once per step size and solved once per stage.
//!
//! [`LinearSolve`] is what the [`Rosenbrock`](super::Rosenbrock) engine asks of it;
//! [`DenseLu`] does it for any [`System`] with an analytic Jacobian. A model whose
//! Jacobian has structure (the mounts' fluid blocks, the mechanical Schur
//! complement) implements the trait for itself and solves in a fraction of the
//! dense work: model No. 3 in `single/solve.rs`, the vehicle models in the host,
//! both through the mount's `FluidBlock`.

use crate::error::OdeError;
use crate::linalg::{lu_factor, lu_solve};
use crate::real::Real;
use crate::system::System;

/// Jacobian evaluation, factorization and solve of `W = I − γJ` for systems `S`.
pub trait LinearSolve<R: Real, const N: usize, S: System<R, N> + ?Sized> {
    /// Evaluate what the solver needs of `J = ∂f/∂y` at `(t, y)`, and `∂f/∂t` into
    /// `dfdt` (every entry: it holds the last step's).
    fn jacobian(&mut self, sys: &S, t: R, y: &[R; N], dfdt: &mut [R; N]) -> Result<(), OdeError>;

    /// `f(t, y)` into `f` together with [`jacobian`](Self::jacobian); a solver that
    /// shares work between the two overrides it.
    fn rhs_and_jacobian(
        &mut self,
        sys: &S,
        t: R,
        y: &[R; N],
        f: &mut [R; N],
        dfdt: &mut [R; N],
    ) -> Result<(), OdeError> {
        sys.rhs(t, y, f);
        self.jacobian(sys, t, y, dfdt)
    }

    /// Forget what was kept of the system between steps (the integrator calls it
    /// when it restarts from a state it did not produce, and on reset): a solver
    /// may keep the parts of the Jacobian that do not change along a trajectory.
    fn restart(&mut self) {}

    /// Factor `W = I − γJ` for the last Jacobian; `false` when it is singular.
    fn factor(&mut self, sys: &S, gamma: R) -> bool;

    /// Solve `W x = b` in place with the last factorization.
    fn solve(&self, sys: &S, b: &mut [R; N]);
}

/// Dense LU with partial pivoting of the system's analytic Jacobian
/// ([`System::jacobian`]).
#[derive(Debug, Clone, Copy)]
pub struct DenseLu<R: Real, const N: usize> {
    jac: [[R; N]; N],
    lu: [[R; N]; N],
    piv: [usize; N],
}

impl<R: Real, const N: usize> Default for DenseLu<R, N> {
    fn default() -> Self {
        DenseLu {
            jac: [[R::ZERO; N]; N],
            lu: [[R::ZERO; N]; N],
            piv: [0; N],
        }
    }
}

impl<R: Real, const N: usize, S: System<R, N> + ?Sized> LinearSolve<R, N, S> for DenseLu<R, N> {
    fn jacobian(&mut self, sys: &S, t: R, y: &[R; N], dfdt: &mut [R; N]) -> Result<(), OdeError> {
        if sys.jacobian(t, y, &mut self.jac, dfdt) {
            Ok(())
        } else {
            Err(OdeError::NoJacobian)
        }
    }

    fn factor(&mut self, _sys: &S, gamma: R) -> bool {
        for (i, (wr, jr)) in self.lu.iter_mut().zip(self.jac.iter()).enumerate() {
            for (j, (we, &je)) in wr.iter_mut().zip(jr.iter()).enumerate() {
                *we = if i == j { R::ONE } else { R::ZERO } - gamma * je;
            }
        }
        lu_factor(&mut self.lu, &mut self.piv)
    }

    fn solve(&self, _sys: &S, b: &mut [R; N]) {
        lu_solve(&self.lu, &self.piv, b);
    }
}
