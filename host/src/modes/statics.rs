//! The engine at rest on its three mounts to the ground (model No. 2's structure,
//! rubber only: the fluid carries no static load): its deflection under gravity
//! ([`static_deflection`]), and the static check of a design ([`static_check`]):
//! under the engine's weight with the drive-torque reaction about the crank axis
//! in either sense, each mount's deflection `|D_i q|` within its travel
//! (`[vehicle.static_check]`). `K q = F` is solved on the 6 engine coordinates
//! (the paper's frame); the displacement is given in ISO 8855.

use hemopt_core::hem::Design;
use hemopt_core::linalg::{lu_factor, lu_solve};
use serde::Serialize;

use crate::vehicle::config::VehicleConfig;
use crate::vehicle::frame::{nvh_to_paper, paper_to_iso6};
use crate::vehicle::structure::{RubberScale, Structure};
use crate::vehicle::VehicleError;

/// Standard gravity (m/s²), ISO 80000-3.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Static deflection of model No. 2 under gravity, rubber only.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StaticDeflection {
    /// Engine displacement `[x, y, z, roll, pitch, yaw]` in ISO 8855 (x forward,
    /// y left, z up; m, rad).
    pub engine: [f64; 6],
    /// Vertical load carried by each mount (N, positive in compression).
    pub mount_loads_n: [f64; 3],
}

/// The engine on its mounts to the ground, its 6×6 stiffness factored once for
/// every load case.
struct Statics {
    st: Structure,
    lu: [[f64; 6]; 6],
    piv: [usize; 6],
}

impl Statics {
    /// Model No. 2's structure with the rubber scaled by `rubber`, factored.
    fn new(cfg: &VehicleConfig, rubber: RubberScale) -> Result<Self, VehicleError> {
        let st = Structure::powertrain(&cfg.powertrain, rubber)?;
        let n = st.n;
        let mut lu = [[0.0; 6]; 6];
        for (i, row) in lu.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = st.stiffness.get(i * n + j).copied().unwrap_or(0.0);
            }
        }
        let mut piv = [0usize; 6];
        if !lu_factor(&mut lu, &mut piv) {
            return Err(VehicleError::NotPositiveDefinite {
                what: "mount stiffness matrix",
            });
        }
        Ok(Statics { st, lu, piv })
    }
    /// The engine's displacement under the generalized load `load` (paper frame:
    /// forces in N, moments in N·m).
    fn solve(&self, load: [f64; 6]) -> [f64; 6] {
        let mut q = load;
        lu_solve(&self.lu, &self.piv, &mut q);
        q
    }
}

/// Static deflection of the engine on its three mounts to the ground (rubber
/// only; the fluid carries no static load) under gravity `g` (m/s²).
pub fn static_deflection(cfg: &VehicleConfig, g: f64) -> Result<StaticDeflection, VehicleError> {
    let mut load = [0.0; 6];
    load[0] = -cfg.powertrain.mass_kg * g;
    let statics = Statics::new(cfg, RubberScale::ONE)?;
    let q = statics.solve(load);
    let mut loads = [0.0; 3];
    for (slot, l) in loads.iter_mut().zip(&statics.st.links) {
        let d: f64 = l.d_map.iter().zip(&q).map(|(a, b)| a * b).sum();
        *slot = -l.k[0] * d;
    }
    Ok(StaticDeflection {
        engine: paper_to_iso6(q),
        mount_loads_n: loads,
    })
}

/// One static load case of the check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticCase {
    /// The load: "weight", "weight + drive torque", "weight − drive torque".
    pub load: &'static str,
    /// Engine displacement `[x, y, z, roll, pitch, yaw]` in ISO 8855 (x forward,
    /// y left, z up; m, rad).
    pub engine: [f64; 6],
    /// Each mount's deflection `|D_i q|` (mm).
    pub mount_deflection_mm: [f64; 3],
}

/// The static check of a design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticCheck {
    /// The load cases.
    pub cases: Vec<StaticCase>,
    /// The largest mount deflection over the cases (mm).
    pub max_deflection_mm: f64,
    /// The mount (1–3) where it is.
    pub worst_mount: usize,
    /// The limit (mm), `[vehicle.static_check] travel_limit_mm`.
    pub travel_limit_mm: f64,
    /// Whether every mount stays within the limit in every case.
    pub feasible: bool,
}

/// The static check of `design` (its K_r and C_r ratios scale the rubber) under
/// gravity `g` (m/s²).
pub fn static_check(
    cfg: &VehicleConfig,
    design: &(impl Design<f64> + ?Sized),
    g: f64,
) -> Result<StaticCheck, VehicleError> {
    let statics = Statics::new(cfg, RubberScale::of(design))?;
    let (st, n) = (&statics.st, statics.st.n);
    let weight = -cfg.powertrain.mass_kg * g;
    // The drive-torque reaction about the crank axis, NVHteam y.
    let torque = nvh_to_paper([0.0, cfg.static_check.drive_torque_n_m, 0.0]);
    let mut cases = Vec::with_capacity(3);
    let with_torque: &[(&'static str, f64)] = if cfg.static_check.drive_torque_n_m > 0.0 {
        &[
            ("weight", 0.0),
            ("weight + drive torque", 1.0),
            ("weight − drive torque", -1.0),
        ]
    } else {
        &[("weight", 0.0)]
    };
    for &(load, sign) in with_torque {
        let f = [
            weight,
            0.0,
            0.0,
            sign * torque[0],
            sign * torque[1],
            sign * torque[2],
        ];
        let q = statics.solve(f);
        let mut defl = [0.0; 3];
        for (slot, l) in defl.iter_mut().zip(&st.links) {
            let d: Vec<f64> = (0..3)
                .map(|a| {
                    (0..n)
                        .map(|j| {
                            l.d_map.get(a * n + j).copied().unwrap_or(0.0)
                                * q.get(j).copied().unwrap_or(0.0)
                        })
                        .sum()
                })
                .collect();
            *slot = 1e3 * d.iter().map(|x| x * x).sum::<f64>().sqrt();
        }
        cases.push(StaticCase {
            load,
            engine: paper_to_iso6(q),
            mount_deflection_mm: defl,
        });
    }
    let (worst_mount, max_deflection_mm) = cases
        .iter()
        .flat_map(|c| c.mount_deflection_mm.iter().enumerate())
        .fold(
            (0, 0.0f64),
            |(wi, w), (i, &d)| if d > w { (i + 1, d) } else { (wi, w) },
        );
    let limit = cfg.static_check.travel_limit_mm;
    Ok(StaticCheck {
        cases,
        max_deflection_mm,
        worst_mount,
        travel_limit_mm: limit,
        feasible: max_deflection_mm <= limit,
    })
}

/// The static check of `design` in model `kind` under `cfg`: `None` for model
/// No. 3, which has no mount layout to check.
pub fn check_model(
    cfg: &crate::config::Config,
    kind: crate::models::ModelKind,
    design: &dyn Design<f64>,
) -> Result<Option<StaticCheck>, VehicleError> {
    if kind.has_vehicle_mounts() {
        static_check(&cfg.vehicle, design, STANDARD_GRAVITY).map(Some)
    } else {
        Ok(None)
    }
}
