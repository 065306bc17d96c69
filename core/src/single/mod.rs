//! Model No. 3: a 1-DOF mass on one HEM, seed eq. (10), excited by one third of the
//! vertical engine force.
//!
//! State `[x_e, ẋ_e, P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]`: `x_e` (m) is the mass's
//! displacement into the mount (compression positive), then the mount's fluid state.
//! Eq. (10): `m ẍ_e = F(t) − K_r x_e − C_r ẋ_e − (A_m − A_b) P_1 − (A_p − (A_m − A_b)) P_b`.
//! Output: the force transmitted to the ground, eq. (7).
//!
//! **Base motion** (`docs/model.md` §21): the paper's base stands still. A base
//! that moves ([`BaseMotion`], the body under the engine on a road) is taken in
//! the mount's own frame: `x_e` stays the compression (the mass's displacement
//! relative to the base), so eq. (10) gains the inertial force of the moving frame,
//! `m ẍ_e = F(t) + m ü_b − …` with `ü_b` the base's upward acceleration, and the
//! fluid, the rubber and eq. (7) see the relative motion as before.
//!
//! The model's analytic Jacobian comes from the mount's partial derivatives
//! ([`HemParams::fluid_derivatives_and_partials`]); [`SingleSolve`] (`solve.rs`)
//! solves its Rosenbrock systems through the mount's [`FluidBlock`](crate::hem::FluidBlock)
//! and the mechanical complement of eq. (10). Model No. 3 on an ECU is this model
//! with [`Rosenbrock`] at a fixed step through [`SingleSolve`] ([`ecu_integrator`]).
//!
//! `switchable.rs`: the same model on the switchable mount ([`SwitchableSingle`],
//! the mount's second track and valve added to these nine states).

mod solve;
mod switchable;

pub use solve::SingleSolve;
pub use switchable::{
    join, split, switchable_ecu_integrator, SwitchableSingle, SwitchableSolve, SWITCHABLE_STATES,
};

use crate::error::ParamError;
use crate::excitation::{OrderCoeffs, SpeedProfile};
use crate::hem::{FluidPartials, HemParams, HEM_STATES, HEM_STATE_NAMES};
use crate::ode::{Rosenbrock, RosenbrockMethod, StepMode};
use crate::real::Real;
use crate::system::{Model, System};

/// The built-in supported mass of model No. 3 (kg): a third of the 139.5 kg engine
/// (`docs/parameters.md`); the host's `single.mass_kg` default and the firmware's.
pub const BASELINE_MASS_KG: f64 = 139.5 / 3.0;

/// The built-in fraction of the vertical engine force that drives model No. 3 (one
/// mount of three); the host's `single.force_fraction` default and the firmware's.
pub const BASELINE_FORCE_FRACTION: f64 = 1.0 / 3.0;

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

/// A prescribed vertical motion of model No. 3's base.
pub trait BaseMotion<R: Real> {
    /// The base's upward acceleration (m/s²) and its rate (m/s³) at `t` (s).
    fn acceleration(&self, t: R) -> (R, R);
}

/// A base that stands still: the paper's model No. 3.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StillBase;

impl<R: Real> BaseMotion<R> for StillBase {
    fn acceleration(&self, _t: R) -> (R, R) {
        (R::ZERO, R::ZERO)
    }
}

impl<R: Real, B: BaseMotion<R> + ?Sized> BaseMotion<R> for &B {
    fn acceleration(&self, t: R) -> (R, R) {
        (**self).acceleration(t)
    }
}

/// Model No. 3 on the base `B`. Fields are private: a model that exists is valid.
#[derive(Debug, Clone, Copy)]
pub struct SingleMount<R: Real, B = StillBase> {
    hem: HemParams<R>,
    mass: R,
    forcing: OrderCoeffs<R>,
    profile: SpeedProfile<R>,
    base: B,
}

/// `f(t, y)` of model No. 3 with everything its Jacobian needs.
#[derive(Debug, Clone, Copy, Default)]
pub struct Linearization<R: Real> {
    /// `f(t, y)`.
    pub f: [R; SINGLE_STATES],
    /// The mount's partial derivatives.
    pub fluid: FluidPartials<R>,
    /// `∂v̇/∂t = (dF/dt)/m + d(ü_b)/dt` (m/s³).
    pub dv_dt: R,
}

impl<R: Real> Linearization<R> {
    /// `∂f/∂t`: only the acceleration depends on time explicitly.
    pub fn time_derivative(&self) -> [R; SINGLE_STATES] {
        let z = R::ZERO;
        [z, self.dv_dt, z, z, z, z, z, z, z]
    }
}

impl<R: Real> SingleMount<R> {
    /// A validated model No. 3 (mass in (0, 1e4] kg, coefficients in [−1e3, 1e3]).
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
            base: StillBase,
        })
    }

    /// The same model on the moving base `base`.
    pub fn on_base<B: BaseMotion<R>>(self, base: B) -> SingleMount<R, B> {
        SingleMount {
            hem: self.hem,
            mass: self.mass,
            forcing: self.forcing,
            profile: self.profile,
            base,
        }
    }
}

impl<R: Real, B: BaseMotion<R>> SingleMount<R, B> {
    /// The mount.
    pub fn hem(&self) -> &HemParams<R> {
        &self.hem
    }
    /// The supported mass m (kg).
    pub fn mass(&self) -> R {
        self.mass
    }
    /// Excitation along the compression direction (eq. (11) coefficients, N·s²).
    pub fn forcing(&self) -> &OrderCoeffs<R> {
        &self.forcing
    }
    /// Engine speed versus time.
    pub fn profile(&self) -> &SpeedProfile<R> {
        &self.profile
    }

    /// Excitation force at time `t` (N, compression positive).
    pub fn force(&self, t: R) -> R {
        self.forcing.value(&self.profile.phase(t))
    }

    /// The fluid part of the state.
    pub fn fluid(y: &[R; SINGLE_STATES]) -> [R; HEM_STATES] {
        let [_, _, p_b, p_1, p_2, q_b, q_i, q_d, x_d] = *y;
        [p_b, p_1, p_2, q_b, q_i, q_d, x_d]
    }

    /// Force transmitted to the ground at `(t, y)`, eq. (7) (N).
    pub fn transmitted_force(&self, y: &[R; SINGLE_STATES]) -> R {
        let [x, v, ..] = *y;
        self.hem.transmitted_force(&Self::fluid(y), x, v)
    }

    /// Absolute tolerances for adaptive integration, scaled to a stroke `x_ref` (m).
    pub fn atol(&self, x_ref: R, frac: R) -> [R; SINGLE_STATES] {
        let [f0, f1, f2, f3, f4, f5, f6] = self.hem.fluid_atol(x_ref, frac);
        let v_ref = x_ref * R::of(2.0 * core::f64::consts::PI * 50.0);
        [x_ref * frac, v_ref * frac, f0, f1, f2, f3, f4, f5, f6]
    }

    /// The base.
    pub fn base(&self) -> &B {
        &self.base
    }

    /// Eq. (10) with the mount's eqs. (1)–(6) for the excitation force `force` (N)
    /// and the base's upward acceleration `base_acc` (m/s²).
    fn eval(
        &self,
        force: R,
        base_acc: R,
        y: &[R; SINGLE_STATES],
        ds: &[R; HEM_STATES],
    ) -> [R; SINGLE_STATES] {
        let [x, v, ..] = *y;
        let a = (force - self.hem.upper_force(&Self::fluid(y), x, v)) / self.mass + base_acc;
        let [d0, d1, d2, d3, d4, d5, d6] = *ds;
        [v, a, d0, d1, d2, d3, d4, d5, d6]
    }

    /// The dense Jacobian `∂f/∂y` (row = equation) of the linearization `lin`:
    /// eq. (10)'s row from `K_r`, `C_r` and `∂F_u/∂s`, the fluid rows from the
    /// mount's partials.
    pub fn dense_jacobian(&self, lin: &Linearization<R>) -> [[R; SINGLE_STATES]; SINGLE_STATES] {
        let raw = self.hem.raw();
        let inv_m = R::ONE / self.mass;
        let mut jac = [[R::ZERO; SINGLE_STATES]; SINGLE_STATES];
        let [x_row, v_row, fluid_rows @ ..] = &mut jac;
        let [_, dx_dv, ..] = x_row;
        *dx_dv = R::ONE;
        let [dv_dx, dv_dv, dv_ds @ ..] = v_row;
        *dv_dx = -raw.k_r * inv_m;
        *dv_dv = -raw.c_r * inv_m;
        for (o, &u) in dv_ds.iter_mut().zip(lin.fluid.upper.iter()) {
            *o = -u * inv_m;
        }
        for ((row, d), &e) in fluid_rows
            .iter_mut()
            .zip(lin.fluid.ds_ds.iter())
            .zip(lin.fluid.ds_dv.iter())
        {
            let [_, ds_dv, ds_ds @ ..] = row;
            *ds_dv = e;
            *ds_ds = *d;
        }
        jac
    }

    /// `f(t, y)`, the mount's partial derivatives and `∂v̇/∂t`, in one pass, into
    /// `lin`: all partials, or with `varying_only` those that depend on the state
    /// (in a `lin` filled in full before for this model).
    pub fn linearize(
        &self,
        t: R,
        y: &[R; SINGLE_STATES],
        lin: &mut Linearization<R>,
        varying_only: bool,
    ) {
        let [_, v, ..] = *y;
        let mut ds = [R::ZERO; HEM_STATES];
        let s = Self::fluid(y);
        if varying_only {
            self.hem
                .fluid_derivatives_and_varying_partials(&s, v, &mut ds, &mut lin.fluid);
        } else {
            self.hem
                .fluid_derivatives_and_partials(&s, v, &mut ds, &mut lin.fluid);
        }
        let (force, rate) = self.forcing.value_and_rate(&self.profile.phase(t));
        let (base_acc, base_jerk) = self.base.acceleration(t);
        lin.f = self.eval(force, base_acc, y, &ds);
        lin.dv_dt = rate / self.mass + base_jerk;
    }
}

impl<R: Real, B: BaseMotion<R>> System<R, SINGLE_STATES> for SingleMount<R, B> {
    // Not inlined into the Rosenbrock engine's stage loop, where it made the
    // compiler spill the loop's values (measured on the Cortex-M4F: 70 instructions
    // per ECU step more).
    #[inline(never)]
    fn rhs(&self, t: R, y: &[R; SINGLE_STATES], dydt: &mut [R; SINGLE_STATES]) {
        let [_, v, ..] = *y;
        let mut ds = [R::ZERO; HEM_STATES];
        self.hem.fluid_derivatives(&Self::fluid(y), v, &mut ds);
        *dydt = self.eval(self.force(t), self.base.acceleration(t).0, y, &ds);
    }

    fn jacobian(
        &self,
        t: R,
        y: &[R; SINGLE_STATES],
        jac: &mut [[R; SINGLE_STATES]; SINGLE_STATES],
        dfdt: &mut [R; SINGLE_STATES],
    ) -> bool {
        let mut lin = Linearization::default();
        self.linearize(t, y, &mut lin, false);
        *jac = self.dense_jacobian(&lin);
        *dfdt = lin.time_derivative();
        true
    }
}

impl<R: Real, B: BaseMotion<R>> Model<R, SINGLE_STATES> for SingleMount<R, B> {
    fn output(&self, _t: R, y: &[R; SINGLE_STATES]) -> R {
        self.transmitted_force(y)
    }
}

/// The integrator of model No. 3 on an ECU: Rosenbrock 2(3) at the fixed step `h`
/// (s), no error estimate, linear systems by [`SingleSolve`]. Per step: one
/// right-hand side with its Jacobian, one more right-hand side, two solves.
pub fn ecu_integrator<R: Real>(h: R) -> Rosenbrock<R, SINGLE_STATES, SingleSolve<R>> {
    Rosenbrock::new(
        RosenbrockMethod::Ros23,
        StepMode::Fixed(h),
        SingleSolve::default(),
    )
}
