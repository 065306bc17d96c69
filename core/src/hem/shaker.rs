//! A mount on a shaker (seed Fig. 2 test set-up): the system behind the dynamic
//! stiffness.

use super::{FluidPartials, HemParams, HEM_STATES};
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
    /// Force transmitted to the fixed base at `(t, s)` (N).
    pub fn transmitted_force(&self, t: R, s: &[R; HEM_STATES]) -> R {
        let (x, v) = self.input(t);
        self.hem.transmitted_force(s, x, v)
    }
}

impl<R: Real> System<R, HEM_STATES> for Shaker<R> {
    fn rhs(&self, t: R, y: &[R; HEM_STATES], dydt: &mut [R; HEM_STATES]) {
        let (_, v) = self.input(t);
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
