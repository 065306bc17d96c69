//! Engine excitation of models No. 1 and No. 2: the coefficients `a1 … a4` of seed
//! eq. (11) for each of the six force and torque components acting on the engine
//! body, derived in closed form from the geometry of a V engine.
//!
//! ## Geometry
//!
//! The engine is transverse: the crank axis runs along the NVHteam `y` axis
//! (lateral). Every angle below lies in the plane perpendicular to the crank axis and
//! is measured from the vertical, positive in the sense in which the crank turns
//! ([`CrankRotation`]). The crank angle `θ` is the integrated angle of the
//! [`SpeedProfile`](hemopt_core::excitation::SpeedProfile).
//!
//! - cylinder `j`: bore direction `ψ_j = tilt + bank_j`, throw direction
//!   `θ + φ_j`, axial position `a_j` along `+y` from the crank centre `r_c`;
//! - the angle of the throw from the cylinder's top dead centre is
//!   `θ_j = θ + φ_j − ψ_j`.
//!
//! ## Second-order slider-crank expansion (baseline §4)
//!
//! With `λ = r/l` the piston acceleration along the bore is
//! `s̈ ≈ −r ω² (cos θ_j + λ cos 2θ_j)`, so the reciprocating mass `m` shakes the block
//! with the force `F_j = m r ω² (cos θ_j + λ cos 2θ_j) e_j` along the bore `e_j`,
//! acting on the crank axis. Keeping the crank at constant speed needs the torque
//! `T_j = m ṡ s̈ / ω = m r² ω² (−(λ/4) sin θ_j + ½ sin 2θ_j + (3λ/4) sin 3θ_j + …)`,
//! which the block receives about the crank axis (in the crank's sense). Orders 3
//! and 4 are dropped: eq. (11) holds orders 1 and 2 only.
//!
//! A counterweight of mass-radius product `b·m·r` at phase `φ_k` adds the rotating
//! force `b m r ω² u(θ + φ_k)`. An optional second-order gas torque of amplitude
//! `T_g` at a reference speed is carried in the same `ω²` form (it equals `T_g` at the
//! reference speed only; eq. (11) makes every component scale with `ω²`).
//!
//! Summed over cylinders and counterweights, with the moments `(r_c + a_j ŷ) × F_j`
//! about the engine CG, each component takes the form
//! `a1 ω² sin θ + a2 ω² cos θ + a3 ω² cos 2θ + a4 ω² sin 2θ`. The `a4` term is absent
//! from eq. (11); it appears whenever the geometry puts a second-order component in
//! quadrature (here: the horizontal force and the crank-axis torque) and is kept.
//!
//! The coefficients are reported in the paper's frame (x vertical, y longitudinal,
//! z lateral; see `vehicle::nvh_to_paper`) and act at the engine CG.
//!
//! This file holds the geometry (the configuration, its defaults and its
//! validation); `coefficients.rs` the summation into [`EngineCoefficients`].

use serde::{Deserialize, Serialize};

mod coefficients;

pub use coefficients::EngineCoefficients;

/// A configuration value outside its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value} is out of range: allowed {allowed}")]
pub struct EngineConfigError {
    /// The field, as in the configuration (e.g. `engine.rod_length_m`).
    pub field: String,
    /// The rejected value.
    pub value: f64,
    /// The allowed range, in words.
    pub allowed: String,
}

/// Sense in which the crank turns.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
#[serde(rename_all = "snake_case")]
pub enum CrankRotation {
    /// Right-handed about the NVHteam `+y` axis (the top of the crank moves rearward).
    #[default]
    PositiveY,
    /// Right-handed about `−y` (the top of the crank moves forward).
    NegativeY,
}

impl CrankRotation {
    fn sign(self) -> f64 {
        match self {
            CrankRotation::PositiveY => 1.0,
            CrankRotation::NegativeY => -1.0,
        }
    }
}

/// One cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderConfig {
    /// Angle of the bore from the V bisector (deg), positive in the crank's sense.
    pub bank_angle_deg: f64,
    /// Angle of this cylinder's crank throw at `θ = 0` (deg), from the vertical.
    pub crank_phase_deg: f64,
    /// Position along the crank axis (`+y`, m) from the crank centre.
    pub axial_position_m: f64,
}

/// One crank counterweight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CounterweightConfig {
    /// Angle of the counterweight at `θ = 0` (deg), from the vertical.
    pub phase_deg: f64,
    /// Mass-radius product as a multiple of the reciprocating `m·r` (–).
    pub balance: f64,
    /// Position along the crank axis (`+y`, m) from the crank centre.
    pub axial_position_m: f64,
}

/// Optional second-order gas (firing) torque about the crank axis:
/// `T_g (ω/ω_ref)² sin(2θ + φ_g)`, in the crank's sense.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct GasTorqueConfig {
    /// Amplitude `T_g` at the reference speed (N·m); 0 turns it off.
    pub amplitude_n_m: f64,
    /// Reference speed (rpm).
    pub reference_rpm: f64,
    /// Phase `φ_g` (deg).
    pub phase_deg: f64,
}

impl Default for GasTorqueConfig {
    /// Off. NVHteam's HEM study uses 156 N·m at 900 rpm (baseline §3.1), which the
    /// `ω²` form of eq. (11) would raise to 4.8 kN·m at 5000 rpm; the seed paper's
    /// excitation is the inertia of the moving parts only.
    fn default() -> Self {
        GasTorqueConfig {
            amplitude_n_m: 0.0,
            reference_rpm: 900.0,
            phase_deg: 0.0,
        }
    }
}

/// Geometry of the engine's moving parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct EngineConfig {
    /// Reciprocating mass per cylinder `m` (kg): piston, pin, rings, ≈ ⅓ of the rod.
    pub reciprocating_mass_kg: f64,
    /// Crank radius `r` (m), half the stroke.
    pub crank_radius_m: f64,
    /// Connecting-rod length `l` (m).
    pub rod_length_m: f64,
    /// Installation tilt of the V bisector from the vertical (deg), crank's sense.
    pub tilt_deg: f64,
    /// Sense in which the crank turns.
    pub crank_rotation: CrankRotation,
    /// Crank centre relative to the engine CG, NVHteam frame (m).
    #[serde(deserialize_with = "crate::exact::array")]
    pub crank_centre_m: [f64; 3],
    /// The cylinders.
    pub cylinders: Vec<CylinderConfig>,
    /// The crank counterweights.
    pub counterweights: Vec<CounterweightConfig>,
    /// Optional second-order gas torque.
    pub gas_torque: GasTorqueConfig,
}

impl Default for EngineConfig {
    /// A 60° V-4 with both crankpins in phase, each pin shared by one cylinder of
    /// each bank, counterweights opposite the pins that cancel the forward-rotating
    /// half of each pair's primary force (`b = 1` per pin), bisector vertical.
    /// What remains is a first-order force of `m r ω²` turning against the crank
    /// (vertical `cos θ`, horizontal `−sin θ`) and a second-order force of
    /// `√3 m r λ ω²` (vertical `cos 2θ`, horizontal `sin 2θ`), plus the inertia torque
    /// about the crank axis. `m`, `r`, `l` are the representative 1.6–2.0 L values
    /// of baseline §4 (estimate); the layout, the 90 mm pair spacing, the 20 mm bank
    /// stagger and the crank centre 0.10 m toward the timing side (+y) and 0.05 m
    /// below the CG are estimates.
    fn default() -> Self {
        let pin = |axial: f64, stagger: f64| {
            [
                CylinderConfig {
                    bank_angle_deg: -30.0,
                    crank_phase_deg: 0.0,
                    axial_position_m: axial - stagger,
                },
                CylinderConfig {
                    bank_angle_deg: 30.0,
                    crank_phase_deg: 0.0,
                    axial_position_m: axial + stagger,
                },
            ]
        };
        let mut cylinders = Vec::with_capacity(4);
        cylinders.extend(pin(-0.045, 0.01));
        cylinders.extend(pin(0.045, 0.01));
        EngineConfig {
            reciprocating_mass_kg: 0.55,
            crank_radius_m: 0.043,
            rod_length_m: 0.139,
            tilt_deg: 0.0,
            crank_rotation: CrankRotation::PositiveY,
            crank_centre_m: [0.0, 0.10, -0.05],
            cylinders,
            counterweights: vec![
                CounterweightConfig {
                    phase_deg: 180.0,
                    balance: 1.0,
                    axial_position_m: -0.045,
                },
                CounterweightConfig {
                    phase_deg: 180.0,
                    balance: 1.0,
                    axial_position_m: 0.045,
                },
            ],
            gas_torque: GasTorqueConfig::default(),
        }
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn range(
    field: String,
    value: f64,
    lo: f64,
    hi: f64,
    lo_open: bool,
) -> Result<(), EngineConfigError> {
    let below = if lo_open { value <= lo } else { value < lo };
    if !value.is_finite() || below || value > hi {
        let open = if lo_open { "(" } else { "[" };
        Err(EngineConfigError {
            field,
            value,
            allowed: format!("{open}{lo}, {hi}]"),
        })
    } else {
        Ok(())
    }
}

impl EngineConfig {
    /// Rod ratio `λ = r/l`.
    pub fn lambda(&self) -> f64 {
        self.crank_radius_m / self.rod_length_m
    }

    /// Unit vector of the crank axis in the NVHteam frame, oriented so that the
    /// crank turns positively about it.
    pub fn crank_axis(&self) -> [f64; 3] {
        [0.0, self.crank_rotation.sign(), 0.0]
    }

    /// Unit vector in the crank plane at angle `gamma` (rad) from the vertical, in
    /// the crank's sense (NVHteam frame): `ẑ cos γ + (c × ẑ) sin γ`.
    pub fn plane_direction(&self, gamma: f64) -> [f64; 3] {
        let c = self.crank_axis();
        let cz = cross(c, [0.0, 0.0, 1.0]);
        let (s, co) = gamma.sin_cos();
        [cz[0] * s, cz[1] * s, co + cz[2] * s]
    }

    /// Check every field; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), EngineConfigError> {
        let f = |s: &str| format!("engine.{s}");
        range(
            f("reciprocating_mass_kg"),
            self.reciprocating_mass_kg,
            0.0,
            20.0,
            true,
        )?;
        range(f("crank_radius_m"), self.crank_radius_m, 0.0, 0.5, true)?;
        // λ ≤ 0.5 keeps the second-order expansion within a few per cent.
        range(
            f("rod_length_m"),
            self.rod_length_m,
            2.0 * self.crank_radius_m,
            3.0,
            false,
        )?;
        range(f("tilt_deg"), self.tilt_deg, -180.0, 180.0, false)?;
        for (k, v) in self.crank_centre_m.iter().enumerate() {
            range(format!("engine.crank_centre_m[{k}]"), *v, -2.0, 2.0, false)?;
        }
        let n = self.cylinders.len() as f64;
        range(f("cylinders (count)"), n, 1.0, 16.0, false)?;
        for (j, c) in self.cylinders.iter().enumerate() {
            let g = |s: &str| format!("engine.cylinders[{j}].{s}");
            range(g("bank_angle_deg"), c.bank_angle_deg, -180.0, 180.0, false)?;
            range(
                g("crank_phase_deg"),
                c.crank_phase_deg,
                -360.0,
                360.0,
                false,
            )?;
            range(g("axial_position_m"), c.axial_position_m, -2.0, 2.0, false)?;
        }
        range(
            f("counterweights (count)"),
            self.counterweights.len() as f64,
            0.0,
            32.0,
            false,
        )?;
        for (j, c) in self.counterweights.iter().enumerate() {
            let g = |s: &str| format!("engine.counterweights[{j}].{s}");
            range(g("phase_deg"), c.phase_deg, -360.0, 360.0, false)?;
            range(g("balance"), c.balance, 0.0, 16.0, false)?;
            range(g("axial_position_m"), c.axial_position_m, -2.0, 2.0, false)?;
        }
        let gt = &self.gas_torque;
        range(
            f("gas_torque.amplitude_n_m"),
            gt.amplitude_n_m,
            0.0,
            1e4,
            false,
        )?;
        range(
            f("gas_torque.reference_rpm"),
            gt.reference_rpm,
            0.0,
            20_000.0,
            true,
        )?;
        range(
            f("gas_torque.phase_deg"),
            gt.phase_deg,
            -360.0,
            360.0,
            false,
        )?;
        Ok(())
    }
}
