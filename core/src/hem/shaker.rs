//! A mount on a shaker (seed Fig. 2 test set-up): the system behind the dynamic
//! stiffness.

use super::{FluidBlock, FluidPartials, HemParams, HEM_STATES};
use crate::error::OdeError;
use crate::linalg::{lu_factor, lu_solve};
use crate::ode::LinearSolve;
use crate::real::Real;
use crate::system::System;

/// A mount on a shaker: the upper end driven with `x_e = X·sin(ωt)`, base fixed.
/// The system for dynamic-stiffness measurements (seed Fig. 2 test set-up).
#[derive(Debug, Clone, Copy)]
pub struct Shaker<R: Real> {
    /// The mount.
    pub hem: HemParams<R>,
    /// Displacement amplitude X (m).
    pub amplitude: R,
    /// Angular frequency ω (rad/s).
    pub omega: R,
}

impl<R: Real> Shaker<R> {
    /// Imposed displacement and velocity at time `t`.
    pub fn input(&self, t: R) -> (R, R) {
        let (s, c) = (self.omega * t).sin_cos();
        (self.amplitude * s, self.amplitude * self.omega * c)
    }
    /// The fluid state at `t = 0` of the periodic response of the mount
    /// linearized about rest (eq. (P6) of `docs/model.md`): with
    /// `A = ∂ṡ/∂s` and `b = ∂ṡ/∂ẋ_e` at `s = 0`, `ẋ_e = 0`, the response to
    /// `ẋ_e = Xω·cos ωt` is `s(t) = Re(S e^{jωt})`, `(jωI − A)·S = Xω·b`, so
    /// `s(0) = Re S = x` with `(A² + ω²I)·x = −Xω·A·b`. A start for the search
    /// of the periodic orbit that excites none of the mount's free
    /// oscillations (from rest, the lightly damped bell passage rings for
    /// tens of milliseconds). Where the disc's linear travel exceeds its free
    /// travel `X_d-max`, the same with the decoupler locked (eq. (5)'s wall
    /// holds it at its seat; a start beyond the seat is a stiff wall the
    /// integrator cannot leave). `None` when the matrix is singular.
    pub fn linear_start(&self) -> Option<[R; HEM_STATES]> {
        let free = self.linear_response(&self.hem)?;
        let travel = free.get(super::X_D).map_or(R::ZERO, |x| x.abs());
        if travel <= self.hem.raw().x_dmax || self.hem.raw().decoupler == super::Decoupler::Locked {
            return Some(free);
        }
        // The disc would travel beyond its seats: the mount with the disc
        // held there (the large-amplitude limit of eq. (5)).
        let mut raw = *self.hem.raw();
        raw.decoupler = super::Decoupler::Locked;
        let locked = HemParams::new(raw).ok()?;
        self.linear_response(&locked)
    }

    /// [`linear_start`](Self::linear_start) of the mount `hem`.
    fn linear_response(&self, hem: &HemParams<R>) -> Option<[R; HEM_STATES]> {
        let zero = [R::ZERO; HEM_STATES];
        let mut ds = zero;
        let mut jp = FluidPartials::default();
        hem.fluid_derivatives_and_partials(&zero, R::ZERO, &mut ds, &mut jp);
        let a = &jp.ds_ds;
        let w2 = self.omega * self.omega;
        let mut m = [[R::ZERO; HEM_STATES]; HEM_STATES];
        for (i, (mr, ar)) in m.iter_mut().zip(a.iter()).enumerate() {
            for (j, me) in mr.iter_mut().enumerate() {
                let mut s = R::ZERO;
                for (k, &aik) in ar.iter().enumerate() {
                    s += aik * a.get(k).and_then(|r| r.get(j)).copied().unwrap_or(R::ZERO);
                }
                *me = s + if i == j { w2 } else { R::ZERO };
            }
        }
        let xw = self.amplitude * self.omega;
        let mut x = [R::ZERO; HEM_STATES];
        for (xi, ar) in x.iter_mut().zip(a.iter()) {
            let mut s = R::ZERO;
            for (&aik, &bk) in ar.iter().zip(jp.ds_dv.iter()) {
                s += aik * bk;
            }
            *xi = -xw * s;
        }
        let mut piv = [0usize; HEM_STATES];
        if !lu_factor(&mut m, &mut piv) {
            return None;
        }
        lu_solve(&m, &piv, &mut x);
        x.iter().all(|v| v.is_finite()).then_some(x)
    }

    /// Force transmitted to the fixed base at `(t, s)` (N).
    pub fn transmitted_force(&self, t: R, s: &[R; HEM_STATES]) -> R {
        let (x, v) = self.input(t);
        self.hem.transmitted_force(s, x, v)
    }
}

impl<R: Real> System<R, HEM_STATES> for Shaker<R> {
    fn rhs(&self, t: R, y: &[R; HEM_STATES], dydt: &mut [R; HEM_STATES]) {
        let v = self.amplitude * self.omega * (self.omega * t).cos();
        self.hem.fluid_derivatives(y, v, dydt);
    }

    fn jacobian(
        &self,
        t: R,
        y: &[R; HEM_STATES],
        jac: &mut [[R; HEM_STATES]; HEM_STATES],
        dfdt: &mut [R; HEM_STATES],
    ) -> bool {
        let (_, v) = self.input(t);
        let mut ds = [R::ZERO; HEM_STATES];
        let mut jp = FluidPartials::default();
        self.hem
            .fluid_derivatives_and_partials(y, v, &mut ds, &mut jp);
        *jac = jp.ds_ds;
        // ∂ṡ/∂t = ∂ṡ/∂ẋ_e · ẍ_e, ẍ_e = −X ω² sin ωt
        let (s, _) = (self.omega * t).sin_cos();
        let acc = -self.amplitude * self.omega * self.omega * s;
        for (o, &g) in dfdt.iter_mut().zip(jp.ds_dv.iter()) {
            *o = g * acc;
        }
        true
    }
}

/// The shaker's Rosenbrock matrix `W = I − γJ` factored and solved along the
/// mount's sparsity ([`FluidBlock`]): about forty operations per solve where a
/// dense LU takes a hundred, and no factorization of a 7×7. What
/// `hemopt dynstiff` and the fit integrate with.
#[derive(Debug, Clone, Copy, Default)]
pub struct ShakerSolve<R: Real> {
    jac: FluidPartials<R>,
    block: Option<FluidBlock<R>>,
}

impl<R: Real> ShakerSolve<R> {
    fn partials(
        &mut self,
        sys: &Shaker<R>,
        t: R,
        y: &[R; HEM_STATES],
        f: &mut [R; HEM_STATES],
        dfdt: &mut [R; HEM_STATES],
    ) {
        let (_, v) = sys.input(t);
        self.jac = FluidPartials::default();
        sys.hem
            .fluid_derivatives_and_partials(y, v, f, &mut self.jac);
        let (s, _) = (sys.omega * t).sin_cos();
        let acc = -sys.amplitude * sys.omega * sys.omega * s;
        for (o, &g) in dfdt.iter_mut().zip(self.jac.ds_dv.iter()) {
            *o = g * acc;
        }
    }
}

impl<R: Real> LinearSolve<R, HEM_STATES, Shaker<R>> for ShakerSolve<R> {
    fn jacobian(
        &mut self,
        sys: &Shaker<R>,
        t: R,
        y: &[R; HEM_STATES],
        dfdt: &mut [R; HEM_STATES],
    ) -> Result<(), OdeError> {
        let mut f = [R::ZERO; HEM_STATES];
        self.partials(sys, t, y, &mut f, dfdt);
        Ok(())
    }

    fn rhs_and_jacobian(
        &mut self,
        sys: &Shaker<R>,
        t: R,
        y: &[R; HEM_STATES],
        f: &mut [R; HEM_STATES],
        dfdt: &mut [R; HEM_STATES],
    ) -> Result<(), OdeError> {
        self.partials(sys, t, y, f, dfdt);
        Ok(())
    }

    fn factor(&mut self, _sys: &Shaker<R>, gamma: R) -> bool {
        self.block = FluidBlock::factor(&self.jac.ds_ds, gamma);
        self.block.is_some()
    }

    fn solve(&self, _sys: &Shaker<R>, b: &mut [R; HEM_STATES]) {
        if let Some(block) = &self.block {
            block.solve(b);
        }
    }
}
