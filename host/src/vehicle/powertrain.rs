//! Model No. 2: the 6-DOF engine on three inclined HEMs to the ground (seed
//! eqs. (23)–(31) with the body displacements of eqs. (18), (20), (22) set to zero).
//!
//! State (33): `q = [x_e, y_e, z_e, θ_ex, θ_ey, θ_ez]` (paper frame, m and rad,
//! about the static equilibrium), `q̇`, then the fluid state
//! `[P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]` of mounts 1, 2, 3.
//!
//! Output: the vertical force transmitted to the ground, summed over the three
//! mounts (rubber plus the fluid part of eq. (7)), positive pushing the ground down.

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{Design, HemParams};
use hemopt_core::objective::Model;

use std::sync::Arc;

use super::base::BaseMaps;
use super::config::PowertrainConfig;
use super::model::VehicleModel;
use super::structure::Structure;
use super::{VehicleError, FLUID_STATES};
use crate::engine::EngineCoefficients;
use crate::road::body::BodyMotion;

/// Mechanical degrees of freedom of model No. 2.
pub const POWERTRAIN_DOF: usize = 6;
/// States of model No. 2: 12 mechanical + 3 × 7 fluid.
pub const POWERTRAIN_STATES: usize = 2 * POWERTRAIN_DOF + FLUID_STATES;

/// Names of the states of model No. 2 (paper frame; `m<i>_` the fluid of mount i).
pub const POWERTRAIN_STATE_NAMES: [&str; 33] = [
    "x_e", "y_e", "z_e", "theta_ex", "theta_ey", "theta_ez", "v_x_e", "v_y_e", "v_z_e", "omega_ex",
    "omega_ey", "omega_ez", "m1_p_b", "m1_p_1", "m1_p_2", "m1_q_b", "m1_q_i", "m1_q_d", "m1_x_d",
    "m2_p_b", "m2_p_1", "m2_p_2", "m2_q_b", "m2_q_i", "m2_q_d", "m2_x_d", "m3_p_b", "m3_p_1",
    "m3_p_2", "m3_q_b", "m3_q_i", "m3_q_d", "m3_x_d",
];

/// Model No. 2.
pub type PowertrainModel = VehicleModel<POWERTRAIN_STATES>;

impl VehicleModel<POWERTRAIN_STATES> {
    /// Build model No. 2 from the mechanical data, the baseline mount fluid `hem`
    /// (used by all three mounts), the design ratios (K_r scales every rubber
    /// stiffness; C_1, I_i, R_i, C_b scale the fluid via `HemParams::with_design`),
    /// the engine excitation and the speed profile.
    pub fn new(
        cfg: &PowertrainConfig,
        hem: &HemParams<f64>,
        ratios: &(impl Design<f64> + ?Sized),
        forcing: EngineCoefficients,
        profile: SpeedProfile<f64>,
    ) -> Result<Self, VehicleError> {
        Self::assemble(&cfg.mounts, hem, ratios, forcing, profile, |r| {
            Structure::powertrain(cfg, r)
        })
    }

    /// The same model on a base moving as model No. 1's body does in `motion`
    /// (`base.rs`): the state is then relative to the frame of the base.
    pub fn on_base(mut self, motion: Arc<BodyMotion>, maps: &BaseMaps) -> Self {
        self.dynamics
            .set_base(super::base::BaseLink::new(motion, maps));
        self
    }

    /// Vertical force transmitted to the ground, summed over the mounts, positive
    /// down (N): the objective's signal.
    pub fn ground_vertical_force(&self, y: &[f64; POWERTRAIN_STATES]) -> f64 {
        self.base_vertical_force(y)
    }
}

impl Model<f64, POWERTRAIN_STATES> for PowertrainModel {
    fn output(&self, _t: f64, y: &[f64; POWERTRAIN_STATES]) -> f64 {
        self.ground_vertical_force(y)
    }
}
