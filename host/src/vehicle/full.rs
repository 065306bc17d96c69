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

use super::config::VehicleConfig;
use super::model::VehicleModel;
use super::structure::Structure;
use super::{VehicleError, FLUID_STATES};
use crate::engine::EngineCoefficients;
use crate::road::body::BodySample;
use crate::road::{WheelInput, WHEELS};
use std::sync::Arc;

/// Mechanical degrees of freedom of model No. 1.
pub const FULL_DOF: usize = 13;
pub use super::structure::FULL_BODY;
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

/// Model No. 1.
pub type FullVehicleModel = VehicleModel<FULL_STATES>;

impl VehicleModel<FULL_STATES> {
    /// Build model No. 1 (arguments as [`PowertrainModel::new`](super::powertrain::PowertrainModel::new)).
    pub fn new(
        cfg: &VehicleConfig,
        hem: &HemParams<f64>,
        ratios: &(impl Design<f64> + ?Sized),
        forcing: EngineCoefficients,
        profile: SpeedProfile<f64>,
    ) -> Result<Self, VehicleError> {
        Self::assemble(&cfg.powertrain.mounts, hem, ratios, forcing, profile, |r| {
            Structure::full(cfg, r)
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

    /// The body's heave (m), roll and pitch (rad) at `y`.
    pub fn body_position(&self, y: &[f64; FULL_STATES]) -> [f64; 3] {
        std::array::from_fn(|j| y[FULL_BODY + j])
    }

    /// Seat-point vertical acceleration (m/s²): the objective's signal.
    pub fn seat_acceleration(&self, y: &[f64; FULL_STATES]) -> f64 {
        self.dynamics.seat_acceleration(y)
    }
}

impl Model<f64, FULL_STATES> for FullVehicleModel {
    fn output(&self, _t: f64, y: &[f64; FULL_STATES]) -> f64 {
        self.seat_acceleration(y)
    }
}
