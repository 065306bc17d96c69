//! Model No. 3: a 1-DOF mass on one HEM, seed eq. (10), excited by one third of the
//! vertical engine force.
//!
//! State `[x_e, ẋ_e, P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]`: `x_e` (m) is the mass's
//! displacement into the mount (compression positive), then the mount's fluid state.
//! Eq. (10): `m ẍ_e = F(t) − K_r x_e − C_r ẋ_e − (A_m − A_b) P_1 − (A_p − (A_m − A_b)) P_b`.
//! Output: the force transmitted to the ground, eq. (7).

use crate::error::ParamError;
use crate::excitation::{OrderCoeffs, SpeedProfile};
use crate::hem::{HemParams, HEM_STATES, HEM_STATE_NAMES};
use crate::linalg::at;
use crate::objective::Model;
use crate::ode::System;
use crate::real::Real;

/// Number of states of model No. 3.
pub const SINGLE_STATES: usize = 2 + HEM_STATES;

/// Names of the states of model No. 3.
pub const SINGLE_STATE_NAMES: [&str; SINGLE_STATES] = [
    "x_e",
    "v_e",
    HEM_STATE_NAMES[0],
    HEM_STATE_NAMES[1],
    HEM_STATE_NAMES[2],
    HEM_STATE_NAMES[3],
    HEM_STATE_NAMES[4],
    HEM_STATE_NAMES[5],
    HEM_STATE_NAMES[6],
];

/// Model No. 3.
#[derive(Debug, Clone, Copy)]
pub struct SingleMount<R: Real> {
    /// The mount.
    pub hem: HemParams<R>,
    /// The supported mass m (kg).
    pub mass: R,
    /// Excitation along the compression direction (eq. (11) coefficients).
    pub forcing: OrderCoeffs<R>,
    /// Engine speed versus time.
    pub profile: SpeedProfile<R>,
}

impl<R: Real> SingleMount<R> {
    /// A validated model No. 3 (mass in (0, 1e4] kg).
    pub fn new(
        hem: HemParams<R>,
        mass: R,
        forcing: OrderCoeffs<R>,
        profile: SpeedProfile<R>,
    ) -> Result<Self, ParamError> {
        ParamError::check("single.mass", mass.to_f64(), 0.0, 1e4, true)?;
        for (name, a) in [
            ("single.forcing.a1", forcing.a1),
            ("single.forcing.a2", forcing.a2),
            ("single.forcing.a3", forcing.a3),
            ("single.forcing.a4", forcing.a4),
        ] {
            ParamError::check(name, a.to_f64(), -1e3, 1e3, false)?;
        }
        Ok(SingleMount {
            hem,
            mass,
            forcing,
            profile,
        })
    }

    /// Excitation force at time `t` (N, compression positive).
    pub fn force(&self, t: R) -> R {
        self.forcing
            .eval(self.profile.crank_angle(t), self.profile.omega(t))
    }

    /// The fluid part of the state.
    pub fn fluid(y: &[R; SINGLE_STATES]) -> [R; HEM_STATES] {
        let mut s = [R::ZERO; HEM_STATES];
        for (o, v) in s.iter_mut().zip(y.iter().skip(2)) {
            *o = *v;
        }
        s
    }

    /// Force transmitted to the ground at `(t, y)`, eq. (7) (N).
    pub fn transmitted_force(&self, y: &[R; SINGLE_STATES]) -> R {
        self.hem
            .transmitted_force(&Self::fluid(y), at(y, 0), at(y, 1))
    }

    /// Absolute tolerances for adaptive integration, scaled to a stroke `x_ref` (m).
    pub fn atol(&self, x_ref: R, frac: R) -> [R; SINGLE_STATES] {
        let f = self.hem.fluid_atol(x_ref, frac);
        let v_ref = x_ref * R::of(2.0 * core::f64::consts::PI * 50.0);
        let mut a = [R::ZERO; SINGLE_STATES];
        for (i, o) in a.iter_mut().enumerate() {
            *o = match i {
                0 => x_ref * frac,
                1 => v_ref * frac,
                _ => at(&f, i - 2),
            };
        }
        a
    }
}

impl<R: Real> System<R, SINGLE_STATES> for SingleMount<R> {
    fn rhs(&self, t: R, y: &[R; SINGLE_STATES], dydt: &mut [R; SINGLE_STATES]) {
        let (x, v) = (at(y, 0), at(y, 1));
        let s = Self::fluid(y);
        let mut ds = [R::ZERO; HEM_STATES];
        self.hem.fluid_derivatives(&s, v, &mut ds);
        let a = (self.force(t) - self.hem.upper_force(&s, x, v)) / self.mass;
        for (i, o) in dydt.iter_mut().enumerate() {
            *o = match i {
                0 => v,
                1 => a,
                _ => at(&ds, i - 2),
            };
        }
    }
}

impl<R: Real> Model<R, SINGLE_STATES> for SingleMount<R> {
    fn output(&self, _t: R, y: &[R; SINGLE_STATES]) -> R {
        self.transmitted_force(y)
    }
}
