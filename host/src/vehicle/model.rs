//! The one vehicle model type: the shared first-order system ([`Dynamics`]) over
//! `N` states, what models No. 1 and No. 2 both are. What differs between them is
//! the structure they are built from (`full.rs`: engine, body and wheels;
//! `powertrain.rs`: the engine on the ground), their output signal and what they
//! stand on (a road, a moving base); those are written there, on
//! [`VehicleModel`] of their state size. Everything else — the mounts' forces and
//! motion, the fluid, the energy, the tolerances, the Jacobian — is written once
//! here.

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{Design, HemParams};
use hemopt_core::ode::System;

use super::config::MountConfig;
use super::dynamics::{design, Dynamics};
use super::structure::Structure;
use super::{MountForce, VehicleError, VehicleSystem, MOUNTS};
use crate::engine::EngineCoefficients;

/// A vehicle model of `N` states: model No. 1 ([`FullVehicleModel`](super::full::FullVehicleModel))
/// or No. 2 ([`PowertrainModel`](super::powertrain::PowertrainModel)).
#[derive(Debug, Clone)]
pub struct VehicleModel<const N: usize> {
    pub(super) dynamics: Dynamics,
}

impl<const N: usize> VehicleModel<N> {
    /// The model of the structure `build` makes with the rubber of `mounts`
    /// scaled by the design, each mount's fluid (the shared `hem` with the
    /// mount's own values) after the design's ratios, driven by `forcing` over
    /// `profile`. `build` makes the structure of `N` states: models No. 1 and
    /// No. 2 each pair their own structure with their own state count.
    pub(super) fn assemble(
        mounts: &[MountConfig; MOUNTS],
        hem: &HemParams<f64>,
        ratios: &(impl Design<f64> + ?Sized),
        forcing: EngineCoefficients,
        profile: SpeedProfile<f64>,
        build: impl FnOnce(super::structure::RubberScale) -> Result<Structure, VehicleError>,
    ) -> Result<Self, VehicleError> {
        let (fluid, rubber) = design(hem, mounts, ratios)?;
        Ok(VehicleModel {
            dynamics: Dynamics::new(build(rubber)?, fluid, forcing, profile)?,
        })
    }

    /// The axial compression of each mount, engine against its base (m).
    pub fn mount_compressions(&self, y: &[f64; N]) -> [f64; MOUNTS] {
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

    /// The forces of the three mounts on their base.
    pub fn mount_forces(&self, y: &[f64; N]) -> [MountForce; MOUNTS] {
        self.dynamics.mount_forces(y)
    }

    /// Vertical force of the three mounts on their base (body or ground),
    /// positive down (N).
    pub fn base_vertical_force(&self, y: &[f64; N]) -> f64 {
        self.mount_forces(y)
            .iter()
            .map(MountForce::vertical_down_n)
            .sum()
    }

    /// Kinetic + elastic (rubber; suspension and tyres where there are) + fluid
    /// energy (J).
    pub fn energy(&self, y: &[f64; N]) -> f64 {
        self.dynamics.energy(y)
    }

    /// Absolute tolerances for a stroke `x_ref` (m), times `frac`.
    pub fn atol(&self, x_ref: f64, frac: f64) -> [f64; N] {
        let mut a = [0.0; N];
        self.dynamics.atol(x_ref, frac, &mut a);
        a
    }
}

impl<const N: usize> System<f64, N> for VehicleModel<N> {
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.dynamics.rhs(t, y, dydt);
    }

    fn jacobian(&self, t: f64, y: &[f64; N], jac: &mut [[f64; N]; N], dfdt: &mut [f64; N]) -> bool {
        self.dynamics.jacobian(y, jac);
        self.dynamics.time_derivative(t, dfdt);
        true
    }
}

impl<const N: usize> VehicleSystem for VehicleModel<N> {
    fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }
}
