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
use hemopt_core::ode::System;
use serde::Serialize;

use std::sync::Arc;

use super::base::BaseMaps;
use super::config::PowertrainConfig;
use super::dynamics::{design, Dynamics};
use super::structure::Structure;
use super::{MountForce, VehicleError, VehicleSystem, FLUID_STATES, MOUNTS};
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

/// One sample of a model No. 2 time series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowertrainSample {
    /// Time (s).
    pub t_s: f64,
    /// Engine speed (rpm).
    pub rpm: f64,
    /// Total vertical force on the ground, positive down (N).
    pub ground_vertical_force_n: f64,
    /// Vertical force of mount 1 on the ground, positive down (N).
    pub mount1_vertical_force_n: f64,
    /// Vertical force of mount 2 on the ground, positive down (N).
    pub mount2_vertical_force_n: f64,
    /// Vertical force of mount 3 on the ground, positive down (N).
    pub mount3_vertical_force_n: f64,
    /// Engine CG vertical displacement (m).
    pub engine_vertical_m: f64,
}

/// Model No. 2.
#[derive(Debug, Clone)]
pub struct PowertrainModel {
    dynamics: Dynamics,
}

impl PowertrainModel {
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
        let (fluid, rubber) = design(hem, &cfg.mounts, ratios)?;
        let st = Structure::powertrain(cfg, rubber)?;
        Ok(PowertrainModel {
            dynamics: Dynamics::new(st, fluid, forcing, profile)?,
        })
    }

    /// The same model on a base moving as model No. 1's body does in `motion`
    /// (`base.rs`): the state is then relative to the frame of the base.
    pub fn on_base(mut self, motion: Arc<BodyMotion>, maps: &BaseMaps) -> Self {
        self.dynamics.set_base(motion, maps);
        self
    }

    /// The axial compression of each mount, engine against base (m).
    pub fn mount_compressions(&self, y: &[f64; POWERTRAIN_STATES]) -> [f64; MOUNTS] {
        self.dynamics.compressions(y)
    }

    /// Each mount's fluid after the design ratios.
    pub fn hems(&self) -> &[HemParams<f64>; MOUNTS] {
        &self.dynamics.hems
    }

    /// The engine excitation.
    pub fn forcing(&self) -> &EngineCoefficients {
        &self.dynamics.forcing
    }

    /// The speed profile.
    pub fn profile(&self) -> &SpeedProfile<f64> {
        &self.dynamics.profile
    }

    /// Engine force and torque of eq. (11) at `t`, paper frame `[F_x, F_y, F_z,
    /// T_x, T_y, T_z]` (N, N·m).
    pub fn excitation(&self, t: f64) -> [f64; 6] {
        self.dynamics.excitation(t)
    }

    /// The forces of the three mounts.
    pub fn mount_forces(&self, y: &[f64; POWERTRAIN_STATES]) -> [MountForce; MOUNTS] {
        self.dynamics.mount_forces(y)
    }

    /// Vertical force transmitted to the ground, summed over the mounts, positive
    /// down (N): the objective's signal.
    pub fn ground_vertical_force(&self, y: &[f64; POWERTRAIN_STATES]) -> f64 {
        self.mount_forces(y)
            .iter()
            .map(MountForce::vertical_down_n)
            .sum()
    }

    /// Kinetic + rubber + fluid energy (J).
    pub fn energy(&self, y: &[f64; POWERTRAIN_STATES]) -> f64 {
        self.dynamics.energy(y)
    }

    /// Absolute tolerances for a stroke `x_ref` (m), times `frac`.
    pub fn atol(&self, x_ref: f64, frac: f64) -> [f64; POWERTRAIN_STATES] {
        let mut a = [0.0; POWERTRAIN_STATES];
        self.dynamics.atol(x_ref, frac, &mut a);
        a
    }

    /// One time-series sample.
    pub fn sample(&self, t: f64, y: &[f64; POWERTRAIN_STATES]) -> PowertrainSample {
        let f = self.mount_forces(y);
        PowertrainSample {
            t_s: t,
            rpm: self.dynamics.profile.rpm(t),
            ground_vertical_force_n: f.iter().map(MountForce::vertical_down_n).sum(),
            mount1_vertical_force_n: f[0].vertical_down_n(),
            mount2_vertical_force_n: f[1].vertical_down_n(),
            mount3_vertical_force_n: f[2].vertical_down_n(),
            engine_vertical_m: y[0],
        }
    }
}

impl System<f64, POWERTRAIN_STATES> for PowertrainModel {
    fn rhs(&self, t: f64, y: &[f64; POWERTRAIN_STATES], dydt: &mut [f64; POWERTRAIN_STATES]) {
        self.dynamics.rhs(t, y, dydt);
    }

    fn jacobian(
        &self,
        t: f64,
        y: &[f64; POWERTRAIN_STATES],
        jac: &mut [[f64; POWERTRAIN_STATES]; POWERTRAIN_STATES],
        dfdt: &mut [f64; POWERTRAIN_STATES],
    ) -> bool {
        self.dynamics.jacobian(y, jac);
        self.dynamics.time_derivative(t, dfdt);
        true
    }
}

impl VehicleSystem for PowertrainModel {
    fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }
}

impl Model<f64, POWERTRAIN_STATES> for PowertrainModel {
    fn output(&self, _t: f64, y: &[f64; POWERTRAIN_STATES]) -> f64 {
        self.ground_vertical_force(y)
    }
}
