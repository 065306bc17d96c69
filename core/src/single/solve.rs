//! The structured solve of `W = I − γJ` for model No. 3.
//!
//! The unknowns `{0, 2, 4, 8}` (`x_e`, `P_b`, `P_2`, `X_d`) have rows `k_e − γ Σ
//! J_ej k_j = b_e` with no other eliminated unknown in them, so they drop out; the
//! remaining five split into the blocks `(ẋ_e, Q_b)` and `(Q_i, Q_d)`, which couple
//! only through `P_1`. Each solve is then two 2×2 systems (solved in closed form),
//! one scalar equation for `k_3` and back-substitution: about forty operations
//! instead of a dense 9×9 LU. The matrices stay diagonally dominant over the design
//! range (the end stop only enlarges the `Q_d` diagonal), so no pivoting is needed;
//! the factors are checked for zero and non-finite values. Written here (not taken
//! from a crate) because it is this model's own sparsity, allocation-free.

use super::{BaseMotion, Linearization, SingleMount, SINGLE_STATES};
use crate::error::OdeError;
use crate::hem::{P_1, P_2, P_B, Q_B, Q_D, Q_I, X_D};
use crate::ode::LinearSolve;
use crate::real::Real;

/// The non-zero entries of the Jacobian `∂f/∂y` of model No. 3, `j<row><column>`
/// over the state `[x_e, ẋ_e, P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]` (indices 0 … 8).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[allow(missing_docs)]
pub struct Partials<R: Real> {
    pub j01: R,
    pub j10: R,
    pub j11: R,
    pub j12: R,
    pub j13: R,
    pub j21: R,
    pub j25: R,
    pub j31: R,
    pub j35: R,
    pub j36: R,
    pub j37: R,
    pub j46: R,
    pub j47: R,
    pub j51: R,
    pub j52: R,
    pub j53: R,
    pub j55: R,
    pub j63: R,
    pub j64: R,
    pub j66: R,
    pub j73: R,
    pub j74: R,
    pub j77: R,
    pub j78: R,
    pub j87: R,
}

impl<R: Real> Partials<R> {
    /// The entries of model `m`'s Jacobian from its linearization: eq. (10)'s row
    /// from `K_r`, `C_r` and `∂F_u/∂s`, the fluid rows from the mount's partials.
    pub fn of<B: BaseMotion<R>>(m: &SingleMount<R, B>, lin: &Linearization<R>) -> Self {
        let raw = m.hem().raw();
        let inv_m = R::ONE / m.mass();
        let d = &lin.fluid.ds_ds;
        let e = &lin.fluid.ds_dv;
        let u = &lin.fluid.upper;
        Partials {
            j01: R::ONE,
            j10: -raw.k_r * inv_m,
            j11: -raw.c_r * inv_m,
            j12: -u[P_B] * inv_m,
            j13: -u[P_1] * inv_m,
            j21: e[P_B],
            j25: d[P_B][Q_B],
            j31: e[P_1],
            j35: d[P_1][Q_B],
            j36: d[P_1][Q_I],
            j37: d[P_1][Q_D],
            j46: d[P_2][Q_I],
            j47: d[P_2][Q_D],
            j51: e[Q_B],
            j52: d[Q_B][P_B],
            j53: d[Q_B][P_1],
            j55: d[Q_B][Q_B],
            j63: d[Q_I][P_1],
            j64: d[Q_I][P_2],
            j66: d[Q_I][Q_I],
            j73: d[Q_D][P_1],
            j74: d[Q_D][P_2],
            j77: d[Q_D][Q_D],
            j78: d[Q_D][X_D],
            j87: d[X_D][Q_D],
        }
    }

    /// The dense Jacobian (row = equation).
    pub fn dense(&self) -> [[R; SINGLE_STATES]; SINGLE_STATES] {
        let z = R::ZERO;
        let p = self;
        [
            [z, p.j01, z, z, z, z, z, z, z],
            [p.j10, p.j11, p.j12, p.j13, z, z, z, z, z],
            [z, p.j21, z, z, z, p.j25, z, z, z],
            [z, p.j31, z, z, z, p.j35, p.j36, p.j37, z],
            [z, z, z, z, z, z, p.j46, p.j47, z],
            [z, p.j51, p.j52, p.j53, z, p.j55, z, z, z],
            [z, z, z, p.j63, p.j64, z, p.j66, z, z],
            [z, z, z, p.j73, p.j74, z, z, p.j77, p.j78],
            [z, z, z, z, z, z, z, p.j87, z],
        ]
    }
}

/// The factors of the eliminated `W`.
#[derive(Debug, Clone, Copy, Default)]
struct Factors<R: Real> {
    g: R,
    a15: R,
    a51: R,
    a11: R,
    a55: R,
    inv_x: R,
    a31: R,
    a35: R,
    a36: R,
    a37: R,
    a66: R,
    a67: R,
    a76: R,
    a77: R,
    inv_y: R,
    b1: R,
    b5: R,
    b6: R,
    b7: R,
    inv_s: R,
}

/// [`LinearSolve`] of model No. 3 by structured elimination.
#[derive(Debug, Clone, Copy, Default)]
pub struct SingleSolve<R: Real> {
    lin: Linearization<R>,
    p: Partials<R>,
    f: Factors<R>,
    /// The constant partials of the model are in `lin` and `p` (see
    /// [`LinearSolve::restart`]).
    primed: bool,
}

impl<R: Real> SingleSolve<R> {
    /// The Jacobian entries of the last evaluation.
    pub fn partials(&self) -> &Partials<R> {
        &self.p
    }

    fn factors(p: &Partials<R>, g: R) -> Option<Factors<R>> {
        let one = R::ONE;
        let g2 = g * g;
        let a11 = one - g * p.j11 - g2 * p.j10 - g2 * p.j12 * p.j21;
        let a13 = -g * p.j13;
        let a15 = -g2 * p.j12 * p.j25;
        let a51 = -g * p.j51 - g2 * p.j52 * p.j21;
        let a53 = -g * p.j53;
        let a55 = one - g * p.j55 - g2 * p.j52 * p.j25;
        let det_x = a11 * a55 - a15 * a51;
        let a63 = -g * p.j63;
        let a66 = one - g * p.j66 - g2 * p.j64 * p.j46;
        let a67 = -g2 * p.j64 * p.j47;
        let a73 = -g * p.j73;
        let a76 = -g2 * p.j74 * p.j46;
        let a77 = one - g * p.j77 - g2 * p.j74 * p.j47 - g2 * p.j78 * p.j87;
        let det_y = a66 * a77 - a67 * a76;
        if !(det_x != R::ZERO && det_x.is_finite() && det_y != R::ZERO && det_y.is_finite()) {
            return None;
        }
        let inv_x = one / det_x;
        let inv_y = one / det_y;
        // k1 = α1 + β1 k3, k5 = α5 + β5 k3, k6 = α6 + β6 k3, k7 = α7 + β7 k3
        let b1 = (a15 * a53 - a55 * a13) * inv_x;
        let b5 = (a51 * a13 - a11 * a53) * inv_x;
        let b6 = (a67 * a73 - a77 * a63) * inv_y;
        let b7 = (a76 * a63 - a66 * a73) * inv_y;
        let (a31, a35, a36, a37) = (-g * p.j31, -g * p.j35, -g * p.j36, -g * p.j37);
        let s = one + a31 * b1 + a35 * b5 + a36 * b6 + a37 * b7;
        if !(s != R::ZERO && s.is_finite()) {
            return None;
        }
        Some(Factors {
            g,
            a15,
            a51,
            a11,
            a55,
            inv_x,
            a31,
            a35,
            a36,
            a37,
            a66,
            a67,
            a76,
            a77,
            inv_y,
            b1,
            b5,
            b6,
            b7,
            inv_s: one / s,
        })
    }

    /// Linearize `m` at `(t, y)` and keep the Jacobian entries: all of them once,
    /// then only those that depend on the state
    /// (`HemParams::fluid_derivatives_and_varying_partials`: in the rows of `Q_b`,
    /// `Q_i` and `Q_d`).
    fn linearize<B: BaseMotion<R>>(
        &mut self,
        m: &SingleMount<R, B>,
        t: R,
        y: &[R; SINGLE_STATES],
        dfdt: &mut [R; SINGLE_STATES],
    ) {
        m.linearize(t, y, &mut self.lin, self.primed);
        if self.primed {
            let (d, e) = (&self.lin.fluid.ds_ds, &self.lin.fluid.ds_dv);
            self.p.j51 = e[Q_B];
            self.p.j55 = d[Q_B][Q_B];
            self.p.j66 = d[Q_I][Q_I];
            self.p.j77 = d[Q_D][Q_D];
            self.p.j78 = d[Q_D][X_D];
        } else {
            self.p = Partials::of(m, &self.lin);
            self.primed = true;
        }
        *dfdt = [R::ZERO; SINGLE_STATES];
        if let Some(d) = dfdt.get_mut(1) {
            *d = self.lin.dv_dt;
        }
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
        match Self::factors(&self.p, gamma) {
            Some(f) => {
                self.f = f;
                true
            }
            None => false,
        }
    }

    fn solve(&self, _sys: &SingleMount<R, B>, b: &mut [R; SINGLE_STATES]) {
        let [b0, b1, b2, b3, b4, b5, b6, b7, b8] = *b;
        let (f, p) = (&self.f, &self.p);
        let g = f.g;
        // Right-hand sides of the kept rows after eliminating k0, k2, k4, k8.
        let c1 = b1 + g * (p.j10 * b0 + p.j12 * b2);
        let c5 = b5 + g * p.j52 * b2;
        let c6 = b6 + g * p.j64 * b4;
        let c7 = b7 + g * (p.j74 * b4 + p.j78 * b8);
        let al1 = (f.a55 * c1 - f.a15 * c5) * f.inv_x;
        let al5 = (f.a11 * c5 - f.a51 * c1) * f.inv_x;
        let al6 = (f.a77 * c6 - f.a67 * c7) * f.inv_y;
        let al7 = (f.a66 * c7 - f.a76 * c6) * f.inv_y;
        let k3 = (b3 - f.a31 * al1 - f.a35 * al5 - f.a36 * al6 - f.a37 * al7) * f.inv_s;
        let k1 = al1 + f.b1 * k3;
        let k5 = al5 + f.b5 * k3;
        let k6 = al6 + f.b6 * k3;
        let k7 = al7 + f.b7 * k3;
        let k0 = b0 + g * p.j01 * k1;
        let k2 = b2 + g * (p.j21 * k1 + p.j25 * k5);
        let k4 = b4 + g * (p.j46 * k6 + p.j47 * k7);
        let k8 = b8 + g * p.j87 * k7;
        *b = [k0, k1, k2, k3, k4, k5, k6, k7, k8];
    }
}
