//! Model No. 1: the 13-DOF full vehicle (seed eqs. (12)–(31)): the 6-DOF engine on
//! three inclined HEMs on a body that heaves, rolls and pitches, on four
//! suspensions, unsprung masses and tyres, on a still ground or on a road
//! ([`FullVehicleModel::with_road`]).
//!
//! State (47): `q = [x_e, y_e, z_e, θ_ex, θ_ey, θ_ez, x_s, θ_sy, θ_sz, x_u1 … x_u4]`
//! (paper frame; wheels front-left, rear-left, rear-right, front-right), `q̇`, then
//! the fluid state `[P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]` of mounts 1, 2, 3.
//!
//! Output: the vertical acceleration of the driver-seat point of the body,
//! `ẍ_s + z_seat θ̈_sy − y_seat θ̈_sz` (m/s²).

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{Design, HemParams};
use hemopt_core::objective::Model;
use hemopt_core::ode::System;
use serde::Serialize;

use super::config::VehicleConfig;
use super::dynamics::{design, Dynamics};
use super::structure::Structure;
use super::{MountForce, VehicleError, VehicleSystem, FLUID_STATES, MOUNTS};
use crate::engine::EngineCoefficients;
use crate::road::body::BodySample;
use crate::road::{WheelInput, WHEELS};
use std::sync::Arc;

/// Mechanical degrees of freedom of model No. 1.
pub const FULL_DOF: usize = 13;
/// The first of the body's coordinates (heave, roll, pitch) in `q`.
pub const FULL_BODY: usize = 6;
/// States of model No. 1: 26 mechanical + 3 × 7 fluid.
pub const FULL_STATES: usize = 2 * FULL_DOF + FLUID_STATES;

/// Names of the states of model No. 1 (paper frame; `m<i>_` the fluid of mount i).
pub const FULL_STATE_NAMES: [&str; 47] = [
    "x_e", "y_e", "z_e", "theta_ex", "theta_ey", "theta_ez", "x_s", "theta_sy", "theta_sz", "x_u1",
    "x_u2", "x_u3", "x_u4", "v_x_e", "v_y_e", "v_z_e", "omega_ex", "omega_ey", "omega_ez", "v_x_s",
    "omega_sy", "omega_sz", "v_x_u1", "v_x_u2", "v_x_u3", "v_x_u4", "m1_p_b", "m1_p_1", "m1_p_2",
    "m1_q_b", "m1_q_i", "m1_q_d", "m1_x_d", "m2_p_b", "m2_p_1", "m2_p_2", "m2_q_b", "m2_q_i",
    "m2_q_d", "m2_x_d", "m3_p_b", "m3_p_1", "m3_p_2", "m3_q_b", "m3_q_i", "m3_q_d", "m3_x_d",
];

/// One sample of a model No. 1 time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FullVehicleSample {
    /// Time (s).
    pub t_s: f64,
    /// Engine speed (rpm).
    pub rpm: f64,
    /// Seat-point vertical acceleration (m/s²).
    pub seat_acceleration_m_s2: f64,
    /// Vertical force of mount 1 on the body, positive down (N).
    pub mount1_vertical_force_n: f64,
    /// Vertical force of mount 2 on the body, positive down (N).
    pub mount2_vertical_force_n: f64,
    /// Vertical force of mount 3 on the body, positive down (N).
    pub mount3_vertical_force_n: f64,
    /// Engine CG vertical displacement (m).
    pub engine_vertical_m: f64,
    /// Body heave (m).
    pub body_heave_m: f64,
    /// Body roll (rad).
    pub body_roll_rad: f64,
    /// Body pitch (rad).
    pub body_pitch_rad: f64,
}

/// Model No. 1.
#[derive(Debug, Clone)]
pub struct FullVehicleModel {
    dynamics: Dynamics,
}

impl FullVehicleModel {
    /// Build model No. 1 (arguments as [`PowertrainModel::new`](super::powertrain::PowertrainModel::new)).
    pub fn new(
        cfg: &VehicleConfig,
        hem: &HemParams<f64>,
        ratios: &(impl Design<f64> + ?Sized),
        forcing: EngineCoefficients,
        profile: SpeedProfile<f64>,
    ) -> Result<Self, VehicleError> {
        let (fluid, rubber) = design(hem, &cfg.powertrain.mounts, ratios)?;
        let st = Structure::full(cfg, rubber)?;
        Ok(FullVehicleModel {
            dynamics: Dynamics::new(st, fluid, forcing, profile)?,
        })
    }

    /// The same model with its tyres on `road` (eq. (12)'s `x_t`).
    pub fn with_road(mut self, road: Arc<dyn WheelInput>) -> Result<Self, VehicleError> {
        self.dynamics.set_road(road)?;
        Ok(self)
    }

    /// The road under each wheel at `t`, `(x_t, ẋ_t)` (m, m/s); none on a still
    /// ground.
    pub fn road_inputs(&self, t: f64) -> Option<[(f64, f64); WHEELS]> {
        self.dynamics.road_inputs(t)
    }

    /// The body's heave, roll and pitch at `(t, y)`: displacement, velocity and
    /// acceleration (the base of models No. 2 and No. 3 on this road).
    pub fn body_sample(&self, t: f64, y: &[f64; FULL_STATES]) -> BodySample {
        let mut f = [0.0; FULL_STATES];
        self.rhs(t, y, &mut f);
        let pick = |v: &[f64], o: usize| std::array::from_fn(|j| v[o + FULL_BODY + j]);
        BodySample {
            q: pick(y, 0),
            v: pick(y, FULL_DOF),
            a: pick(&f, FULL_DOF),
        }
    }

    /// The axial compression of each mount, engine against body (m).
    pub fn mount_compressions(&self, y: &[f64; FULL_STATES]) -> [f64; MOUNTS] {
        self.dynamics.compressions(y)
    }

    /// Each mount's fluid after the design ratios.
    pub fn hems(&self) -> &[HemParams<f64>; MOUNTS] {
        &self.dynamics.hems
    }

    /// The speed profile.
    pub fn profile(&self) -> &SpeedProfile<f64> {
        &self.dynamics.profile
    }

    /// Engine force and torque of eq. (11) at `t`, paper frame (N, N·m).
    pub fn excitation(&self, t: f64) -> [f64; 6] {
        self.dynamics.excitation(t)
    }

    /// Seat-point vertical acceleration (m/s²): the objective's signal.
    pub fn seat_acceleration(&self, y: &[f64; FULL_STATES]) -> f64 {
        self.dynamics.seat_acceleration(y)
    }

    /// The forces of the three mounts on the body.
    pub fn mount_forces(&self, y: &[f64; FULL_STATES]) -> [MountForce; MOUNTS] {
        self.dynamics.mount_forces(y)
    }

    /// Vertical force of the three mounts on the body, positive down (N).
    pub fn body_vertical_force(&self, y: &[f64; FULL_STATES]) -> f64 {
        self.mount_forces(y)
            .iter()
            .map(MountForce::vertical_down_n)
            .sum()
    }

    /// Kinetic + elastic (rubber, suspension, tyres) + fluid energy (J).
    pub fn energy(&self, y: &[f64; FULL_STATES]) -> f64 {
        self.dynamics.energy(y)
    }

    /// Absolute tolerances for a stroke `x_ref` (m), times `frac`.
    pub fn atol(&self, x_ref: f64, frac: f64) -> [f64; FULL_STATES] {
        let mut a = [0.0; FULL_STATES];
        self.dynamics.atol(x_ref, frac, &mut a);
        a
    }

    /// One time-series sample.
    pub fn sample(&self, t: f64, y: &[f64; FULL_STATES]) -> FullVehicleSample {
        let f = self.mount_forces(y);
        FullVehicleSample {
            t_s: t,
            rpm: self.dynamics.profile.rpm(t),
            seat_acceleration_m_s2: self.seat_acceleration(y),
            mount1_vertical_force_n: f[0].vertical_down_n(),
            mount2_vertical_force_n: f[1].vertical_down_n(),
            mount3_vertical_force_n: f[2].vertical_down_n(),
            engine_vertical_m: y[0],
            body_heave_m: y[6],
            body_roll_rad: y[7],
            body_pitch_rad: y[8],
        }
    }
}

impl System<f64, FULL_STATES> for FullVehicleModel {
    fn rhs(&self, t: f64, y: &[f64; FULL_STATES], dydt: &mut [f64; FULL_STATES]) {
        self.dynamics.rhs(t, y, dydt);
    }

    fn jacobian(
        &self,
        t: f64,
        y: &[f64; FULL_STATES],
        jac: &mut [[f64; FULL_STATES]; FULL_STATES],
        dfdt: &mut [f64; FULL_STATES],
    ) -> bool {
        self.dynamics.jacobian(y, jac);
        self.dynamics.time_derivative(t, dfdt);
        true
    }
}

impl VehicleSystem for FullVehicleModel {
    fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }
}

impl Model<f64, FULL_STATES> for FullVehicleModel {
    fn output(&self, _t: f64, y: &[f64; FULL_STATES]) -> f64 {
        self.seat_acceleration(y)
    }
}
