//! Mechanical data of models No. 1 and No. 2, with the baseline as default.
//!
//! Every position, stiffness and damping is given in the NVHteam data frame
//! (x rearward, y right, z up) as in `baseline-parameters.md`; the models map them
//! to the paper's frame. The mount fluid is the core's
//! [`HemParams`] of the shared `[hem]` table, which a
//! mount may change for itself (`hem` of [`MountConfig`]).
//!
//! The types and their defaults are here; `validate.rs` checks every field.
//!
//! TOML shape (every table optional; a given `mounts` array must hold three mounts):
//!
//! ```toml
//! [powertrain]
//! mass_kg = 139.5
//! inertia_kg_m2 = [[8.493, -1.187, -0.368], [-1.187, 3.505, 1.476], [-0.368, 1.476, 7.147]]
//! [[powertrain.mounts]]
//! name = "engine side (HEM)"
//! position_m = [-0.0135, 0.389, 0.203]
//! stiffness_n_per_m = [91e3, 200e3, 512.95e3]
//! damping_n_s_per_m = [48.3, 106.1, 198.0]
//! axis_angle_deg = 90.0
//! hydraulic = true
//! # … two more
//! [body]
//! mass_kg = 868.0
//! roll_inertia_kg_m2 = 235.0
//! pitch_inertia_kg_m2 = 920.0
//! engine_cg_m = [-0.807, -0.154, 0.312]
//! seat_m = [-0.10, -0.37, 0.05]
//! [suspension.front]
//! position_x_m = -1.40
//! half_track_m = 0.72
//! unsprung_mass_kg = 29.5
//! spring_n_per_m = 20580.0
//! damper_n_s_per_m = 3200.0
//! tyre_n_per_m = 200000.0
//! [suspension.rear]
//! position_x_m = 1.40
//! # …
//! ```

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

use serde::{Deserialize, Serialize};

use std::collections::BTreeMap;

use hemopt_core::hem::{hem_parameter, HemParams};

use super::error::config_err;
use super::VehicleError;

mod validate;

/// Models No. 1 and No. 2: powertrain, body, suspension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema, Default)]
#[serde(deny_unknown_fields, default)]
pub struct VehicleConfig {
    /// The engine and its mounts (model No. 2 uses only this).
    pub powertrain: PowertrainConfig,
    /// The sprung body.
    pub body: BodyConfig,
    /// Suspensions, wheels and tyres.
    pub suspension: SuspensionConfig,
    /// The static loads a design must carry within its mounts' travel.
    pub static_check: StaticCheckConfig,
}

/// The static check of a design: the engine's weight with the drive-torque
/// reaction in either sense, each mount's deflection within the travel before
/// its snubbers. Estimates (`docs/parameters.md`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct StaticCheckConfig {
    /// Drive-torque reaction about the crank axis (N·m), checked in both senses:
    /// engine torque × overall first-gear ratio at full load is 150–200 N·m ×
    /// 12–15 for a 1.6–2.0 L engine. 0 (the default) checks the weight alone:
    /// the baseline's linear rubber, without the progressive snubbers that carry
    /// such a torque, deflects its torque strut 32 mm under 2.5 kN·m.
    pub drive_torque_n_m: f64,
    /// Largest deflection of a mount (mm) before its snubbers.
    pub travel_limit_mm: f64,
}

impl Default for StaticCheckConfig {
    fn default() -> Self {
        StaticCheckConfig {
            drive_torque_n_m: 0.0,
            travel_limit_mm: 8.0,
        }
    }
}

/// The engine as a rigid body on three mounts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PowertrainConfig {
    /// Engine mass (kg). Source: NVHteam `Hydraulic/InputParameters.m` (baseline §3.1).
    pub mass_kg: f64,
    /// Inertia tensor about the engine CG, NVHteam frame (kg·m²). Source: §3.1.
    #[serde(deserialize_with = "crate::exact::matrix")]
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// The three mounts.
    #[serde(deserialize_with = "crate::exact::array")]
    pub mounts: [MountConfig; 3],
}

fn yes() -> bool {
    true
}
fn vertical() -> f64 {
    90.0
}

/// One mount: position and rubber per direction; the fluid is the core's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MountConfig {
    /// A label.
    #[serde(default)]
    pub name: String,
    /// Mount point relative to the engine CG, NVHteam frame (m).
    #[serde(deserialize_with = "crate::exact::array")]
    pub position_m: [f64; 3],
    /// Rubber stiffness along NVHteam x, y, z (N/m); scaled by the design ratio K_r.
    #[serde(deserialize_with = "crate::exact::array")]
    pub stiffness_n_per_m: [f64; 3],
    /// Rubber damping along NVHteam x, y, z (N·s/m).
    #[serde(deserialize_with = "crate::exact::array")]
    pub damping_n_s_per_m: [f64; 3],
    /// Angle α of the mount axis to the paper's y axis (longitudinal) in the
    /// paper's x–y (vertical–longitudinal) plane (deg); 90 = vertical. Estimate.
    #[serde(default = "vertical")]
    pub axis_angle_deg: f64,
    /// Whether the mount carries the HEM fluid (false: rubber only).
    #[serde(default = "yes")]
    pub hydraulic: bool,
    /// This mount's own fluid: `[hem]` keys whose value differs here from the
    /// shared `[hem]` table (SI units, the same allowed ranges), e.g.
    /// `hem = { i_i = 8.0e6, c_1 = 2.5e-11 }`; empty: the shared mount. Not
    /// `k_r` or `c_r`: this mount's rubber is `stiffness_n_per_m` and
    /// `damping_n_s_per_m`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub hem: BTreeMap<String, f64>,
}

impl MountConfig {
    /// This mount's own fluid values as (index in `HEM_PARAMETERS`, value), each
    /// a known key other than the rubber's and within its range; the error names
    /// `powertrain.mounts[i].hem.<key>`.
    fn own_fluid(&self, i: usize) -> Result<Vec<(usize, f64)>, VehicleError> {
        let mut out = Vec::with_capacity(self.hem.len());
        for (key, &value) in &self.hem {
            let field = format!("powertrain.mounts[{i}].hem.{key}");
            let Some((index, spec)) =
                hem_parameter(key).filter(|(_, s)| !VEHICLE_RUBBER_KEYS.contains(&s.name))
            else {
                return Err(config_err(
                    field,
                    value,
                    "a key of [hem] other than k_r and c_r (this mount's rubber is stiffness_n_per_m and damping_n_s_per_m)",
                ));
            };
            if let Err(e) = spec.check(value) {
                return Err(config_err(field, value, &e.allowed().to_string()));
            }
            out.push((index, value));
        }
        Ok(out)
    }

    /// The fluid of mount `i`: the shared `hem` with this mount's own values,
    /// validated (the error names the field under `powertrain.mounts[i].hem`).
    pub fn fluid(&self, i: usize, shared: &HemParams<f64>) -> Result<HemParams<f64>, VehicleError> {
        let mut raw = *shared.raw();
        for (index, value) in self.own_fluid(i)? {
            if let Some(slot) = raw.values_mut().into_iter().nth(index) {
                *slot = value;
            }
        }
        HemParams::new(raw).map_err(|e| {
            config_err(
                format!("powertrain.mounts[{i}].{}", e.field),
                e.value,
                &format!("{} with this mount's own values", e.allowed()),
            )
        })
    }
}

/// The `[hem]` keys of the rubber, which models No. 1 and 2 take per mount and
/// direction instead (`stiffness_n_per_m`, `damping_n_s_per_m`): neither the
/// shared `[hem]` values nor a mount's own `hem` may set them there.
pub const VEHICLE_RUBBER_KEYS: [&str; 2] = ["k_r", "c_r"];

impl VehicleConfig {
    /// The rule that `[hem]`'s rubber means each mount's own in models No. 1
    /// and 2, written once: a factor on `k_r` scales every direction of every
    /// mount's rubber stiffness, on `c_r` every direction of their damping (the
    /// design ratios K_r and C_r do the same at build time, `RubberScale`);
    /// other keys change nothing here.
    pub fn scale_rubber(&mut self, key: &str, factor: f64) {
        for m in self.powertrain.mounts.iter_mut() {
            let row = match key {
                "k_r" => &mut m.stiffness_n_per_m,
                "c_r" => &mut m.damping_n_s_per_m,
                _ => return,
            };
            row.iter_mut().for_each(|v| *v *= factor);
        }
    }
}

/// What a ratio on a rubber key scales in models No. 1 and 2 (none for the
/// other keys).
pub fn rubber_meaning(key: &str) -> Option<&'static str> {
    match key {
        "k_r" => Some("each mount's rubber stiffness"),
        "c_r" => Some("each mount's rubber damping"),
        _ => None,
    }
}

impl Default for PowertrainConfig {
    /// Baseline §3.1 (NVHteam HEM study set) with three HEMs: rubber of mount 1 from
    /// §1.1, of mounts 2 and 3 from §1.7, damping by the recommended
    /// `c ≈ 5.3e-4 s·k` (§1.7, §6) except mount 1 vertical (198 N·s/m, source).
    fn default() -> Self {
        PowertrainConfig {
            mass_kg: 139.5,
            inertia_kg_m2: [
                [8.493, -1.187, -0.368],
                [-1.187, 3.505, 1.476],
                [-0.368, 1.476, 7.147],
            ],
            mounts: [
                MountConfig {
                    name: "1 engine side".to_string(),
                    position_m: [-0.0135, 0.389, 0.203],
                    stiffness_n_per_m: [91e3, 200e3, 512.95e3],
                    damping_n_s_per_m: [48.3, 106.1, 198.0],
                    axis_angle_deg: 90.0,
                    hydraulic: true,
                    hem: BTreeMap::new(),
                },
                MountConfig {
                    name: "2 torque strut".to_string(),
                    position_m: [0.424, -0.092, -0.175],
                    stiffness_n_per_m: [147e3, 61e3, 140e3],
                    damping_n_s_per_m: [78.0, 32.4, 74.3],
                    axis_angle_deg: 90.0,
                    hydraulic: true,
                    hem: BTreeMap::new(),
                },
                MountConfig {
                    name: "3 gearbox side".to_string(),
                    position_m: [-0.182, -0.454, -0.068],
                    stiffness_n_per_m: [80e3, 156e3, 150e3],
                    damping_n_s_per_m: [42.4, 82.8, 79.6],
                    axis_angle_deg: 90.0,
                    hydraulic: true,
                    hem: BTreeMap::new(),
                },
            ],
        }
    }
}

/// The sprung body (without the engine).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct BodyConfig {
    /// Sprung mass without the engine (kg). Source: NVHteam "Ohadi's Data" (§2.1).
    pub mass_kg: f64,
    /// Roll inertia about the longitudinal axis (kg·m²). Source: §2.1.
    pub roll_inertia_kg_m2: f64,
    /// Pitch inertia about the lateral axis (kg·m²). Source: §2.1.
    pub pitch_inertia_kg_m2: f64,
    /// Engine CG relative to the body CG, NVHteam frame (m). Source: §2.1 (the code's
    /// signs; the lateral sign is doubtful, §6).
    #[serde(deserialize_with = "crate::exact::array")]
    pub engine_cg_m: [f64; 3],
    /// Driver-seat point relative to the body CG, NVHteam frame (m). Estimate (§2.3).
    #[serde(deserialize_with = "crate::exact::array")]
    pub seat_m: [f64; 3],
}

impl Default for BodyConfig {
    fn default() -> Self {
        BodyConfig {
            mass_kg: 868.0,
            roll_inertia_kg_m2: 235.0,
            pitch_inertia_kg_m2: 920.0,
            engine_cg_m: [-0.807, -0.154, 0.312],
            seat_m: [-0.10, -0.37, 0.05],
        }
    }
}

/// One axle: two suspensions, two wheels, two tyres (left and right alike).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AxleConfig {
    /// Axle position along NVHteam x from the body CG (m; front negative).
    pub position_x_m: f64,
    /// Half-track (m).
    pub half_track_m: f64,
    /// Unsprung mass per wheel (kg).
    pub unsprung_mass_kg: f64,
    /// Suspension stiffness per wheel (N/m).
    pub spring_n_per_m: f64,
    /// Suspension damping per wheel (N·s/m).
    pub damper_n_s_per_m: f64,
    /// Tyre stiffness per wheel (N/m).
    pub tyre_n_per_m: f64,
}

/// Front and rear axles. Source: NVHteam "Ohadi's Data" (§2.1); a = b = 1.40 m is
/// kept as sourced (§6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SuspensionConfig {
    /// Front axle.
    pub front: AxleConfig,
    /// Rear axle.
    pub rear: AxleConfig,
}

impl Default for SuspensionConfig {
    fn default() -> Self {
        SuspensionConfig {
            front: AxleConfig {
                position_x_m: -1.40,
                half_track_m: 0.72,
                unsprung_mass_kg: 29.5,
                spring_n_per_m: 20_580.0,
                damper_n_s_per_m: 3200.0,
                tyre_n_per_m: 200_000.0,
            },
            rear: AxleConfig {
                position_x_m: 1.40,
                half_track_m: 0.72,
                unsprung_mass_kg: 27.5,
                spring_n_per_m: 19_600.0,
                damper_n_s_per_m: 1700.0,
                tyre_n_per_m: 200_000.0,
            },
        }
    }
}

/// One wheel station in the NVHteam frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelStation {
    /// Longitudinal position (m).
    pub x_m: f64,
    /// Lateral position (m).
    pub y_m: f64,
    /// Unsprung mass (kg).
    pub unsprung_mass: f64,
    /// Suspension stiffness (N/m).
    pub spring: f64,
    /// Suspension damping (N·s/m).
    pub damper: f64,
    /// Tyre stiffness (N/m).
    pub tyre: f64,
}

impl SuspensionConfig {
    /// The four wheels in the baseline order: front-left, rear-left, rear-right,
    /// front-right (left is NVHteam −y).
    pub fn wheels(&self) -> [WheelStation; 4] {
        let w = |a: &AxleConfig, side: f64| WheelStation {
            x_m: a.position_x_m,
            y_m: side * a.half_track_m,
            unsprung_mass: a.unsprung_mass_kg,
            spring: a.spring_n_per_m,
            damper: a.damper_n_s_per_m,
            tyre: a.tyre_n_per_m,
        };
        [
            w(&self.front, -1.0),
            w(&self.rear, -1.0),
            w(&self.rear, 1.0),
            w(&self.front, 1.0),
        ]
    }
}
