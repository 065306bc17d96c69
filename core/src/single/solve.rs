//! The structured solve of `W = I − γJ` for model No. 3: the mount's fluid block
//! through [`FluidBlock`], then the mechanical complement of eq. (10)'s two states,
//! as the vehicle models do with theirs.
//!
//! Over the state `[x_e, ẋ_e, s]` (`s` the mount's fluid state), `J` has the rows
//!
//! - `ẋ_e` for `x_e`;
//! - `ẍ_e = a_x x_e + a_v ẋ_e + g·s + …` with `a_x = −K_r/m`, `a_v = −C_r/m` and
//!   `g = −(∂F_u/∂s)/m`, non-zero at `P_b` and `P_1` only (eq. (9));
//! - `ṡ = D s + e ẋ_e + …` with `D = ∂ṡ/∂s` and `e = ∂ṡ/∂ẋ_e`, the mount's partials.
//!
//! `W k = b` then splits as
//!
//! - fluid rows: `(I − γD) s = b_s + γ e v`, so `s = z + γ v c` with
//!   `z = (I − γD)⁻¹ b_s` and `c = (I − γD)⁻¹ e`, both solved by [`FluidBlock`];
//! - `x_e` row: `x = b_x + γ v`;
//! - `ẋ_e` row, the complement (a scalar):
//!   `(1 − γ a_v − γ² a_x − γ² g·c) v = b_v + γ a_x b_x + γ g·z`.
//!
//! One factorization is the fluid block's, one block solve for `c` and one
//! reciprocal; one solve is a block solve and a few operations per state. The
//! complement stays away from zero over the design range (it is `1 + O(γ)` with
//! damping terms of the same sign); a zero or non-finite pivot is reported as a
//! singular `W`, as a dense LU would.

use super::{BaseMotion, Linearization, SingleMount, SINGLE_STATES};
use crate::error::OdeError;
use crate::hem::{regular_pivots, FluidBlock, HEM_STATES, P_1, P_B};
use crate::ode::LinearSolve;
use crate::real::Real;

/// The constant partials of eq. (10)'s acceleration: `∂ẍ_e/∂x_e`, `∂ẍ_e/∂ẋ_e`,
/// `∂ẍ_e/∂P_b` and `∂ẍ_e/∂P_1`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Mechanics<R: Real> {
    a_x: R,
    a_v: R,
    g_b: R,
    g_1: R,
}

impl<R: Real> Mechanics<R> {
    fn of<B: BaseMotion<R>>(m: &SingleMount<R, B>, lin: &Linearization<R>) -> Self {
        let raw = m.hem().raw();
        let inv_m = R::ONE / m.mass();
        let u = &lin.fluid.upper;
        Mechanics {
            a_x: -raw.k_r * inv_m,
            a_v: -raw.c_r * inv_m,
            g_b: -u[P_B] * inv_m,
            g_1: -u[P_1] * inv_m,
        }
    }

    /// `g·s`: the fluid acts on the mass through `P_b` and `P_1` only (eq. (9)).
    fn fluid_term(&self, s: &[R; HEM_STATES]) -> R {
        let [p_b, p_1, ..] = *s;
        self.g_b * p_b + self.g_1 * p_1
    }
}

/// [`LinearSolve`] of model No. 3: [`FluidBlock`] and a scalar mechanical
/// complement.
#[derive(Debug, Clone, Copy, Default)]
pub struct SingleSolve<R: Real> {
    lin: Linearization<R>,
    mech: Mechanics<R>,
    g: R,
    block: FluidBlock<R>,
    /// `(I − γD)⁻¹ e`.
    c: [R; HEM_STATES],
    /// The inverse of the complement's pivot.
    inv_v: R,
    /// The constant partials of the model are in `lin` and `mech` (see
    /// [`LinearSolve::restart`]).
    primed: bool,
}

impl<R: Real> SingleSolve<R> {
    /// The linearization of the last Jacobian evaluation.
    pub fn linearization(&self) -> &Linearization<R> {
        &self.lin
    }

    /// Linearize `m` at `(t, y)`: all partials once, then only those that depend
    /// on the state (`HemParams::fluid_derivatives_and_varying_partials`).
    fn linearize<B: BaseMotion<R>>(
        &mut self,
        m: &SingleMount<R, B>,
        t: R,
        y: &[R; SINGLE_STATES],
        dfdt: &mut [R; SINGLE_STATES],
    ) {
        m.linearize(t, y, &mut self.lin, self.primed);
        if !self.primed {
            self.mech = Mechanics::of(m, &self.lin);
            self.primed = true;
        }
        *dfdt = self.lin.time_derivative();
    }
}

impl<R: Real, B: BaseMotion<R>> LinearSolve<R, SINGLE_STATES, SingleMount<R, B>>
    for SingleSolve<R>
{
    fn jacobian(
        &mut self,
        sys: &SingleMount<R, B>,
        t: R,
        y: &[R; SINGLE_STATES],
        dfdt: &mut [R; SINGLE_STATES],
    ) -> Result<(), OdeError> {
        self.linearize(sys, t, y, dfdt);
        Ok(())
    }

    fn rhs_and_jacobian(
        &mut self,
        sys: &SingleMount<R, B>,
        t: R,
        y: &[R; SINGLE_STATES],
        f: &mut [R; SINGLE_STATES],
        dfdt: &mut [R; SINGLE_STATES],
    ) -> Result<(), OdeError> {
        self.linearize(sys, t, y, dfdt);
        *f = self.lin.f;
        Ok(())
    }

    fn restart(&mut self) {
        self.primed = false;
    }

    fn factor(&mut self, _sys: &SingleMount<R, B>, gamma: R) -> bool {
        let fluid = &self.lin.fluid;
        let Some(block) = FluidBlock::factor(&fluid.ds_ds, gamma) else {
            return false;
        };
        let mut c = fluid.ds_dv;
        block.solve(&mut c);
        let (g, m) = (gamma, &self.mech);
        let pivot = R::ONE - g * m.a_v - g * g * (m.a_x + m.fluid_term(&c));
        let inv_v = R::ONE / pivot;
        if !regular_pivots([pivot], [inv_v]) {
            return false;
        }
        self.g = g;
        self.block = block;
        self.c = c;
        self.inv_v = inv_v;
        true
    }

    // Not inlined into the engine's stage loop: there it made the compiler keep
    // the factors in stack slots across the loop (measured on the Cortex-M4F).
    #[inline(never)]
    fn solve(&self, _sys: &SingleMount<R, B>, b: &mut [R; SINGLE_STATES]) {
        let [bx, bv, z @ ..] = b;
        let g = self.g;
        self.block.solve(z);
        let v = (*bv + g * (self.mech.a_x * *bx + self.mech.fluid_term(z))) * self.inv_v;
        let gv = g * v;
        *bx += gv;
        *bv = v;
        for (s, &c) in z.iter_mut().zip(self.c.iter()) {
            *s += gv * c;
        }
    }
}
