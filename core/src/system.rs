//! The bottom layer's two traits: what an integrator integrates ([`System`]) and
//! what an objective observes ([`Model`]). Everything above (the mount, the
//! models, the integrators, the objectives) depends on these, and they on nothing
//! but [`Real`].

use crate::real::Real;

/// A first-order system `y' = f(t, y)` of `N` states.
pub trait System<R: Real, const N: usize> {
    /// Evaluate `dydt = f(t, y)`.
    fn rhs(&self, t: R, y: &[R; N], dydt: &mut [R; N]);

    /// The analytic Jacobian `∂f/∂y` into `jac` (row = equation) and `∂f/∂t` into
    /// `dfdt`, every entry of both (they hold what the last call left). Return
    /// `false` (the default) when the system has none: explicit
    /// methods still work, a stiff method then needs a structured solver of its own
    /// (see [`crate::ode::LinearSolve`]).
    fn jacobian(&self, _t: R, _y: &[R; N], _jac: &mut [[R; N]; N], _dfdt: &mut [R; N]) -> bool {
        false
    }
}

/// A simulated system with an initial state and a scalar output signal.
pub trait Model<R: Real, const N: usize>: System<R, N> {
    /// The state at `t = 0`.
    fn initial_state(&self) -> [R; N] {
        [R::ZERO; N]
    }
    /// The output signal (the objective's signal) at `(t, y)`.
    fn output(&self, t: R, y: &[R; N]) -> R;
}
