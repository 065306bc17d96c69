//! Vehicle models No. 1 and No. 2 of the seed paper.
//!
//! - [`powertrain`]: model No. 2, the 6-DOF engine on three inclined HEMs to the
//!   ground (seed eqs. (17)–(31) with the body held still);
//! - [`full`]: model No. 1, the 13-DOF vehicle: the engine on three HEMs on a body
//!   that heaves, rolls and pitches on four suspensions and wheels (eqs. (12)–(31));
//! - [`config`]: the mechanical data (masses, inertias, mount positions and rubber,
//!   suspension, seat) with the baseline as default.
//!
//! Both models share one assembly: the mechanical part is linear, written once as
//! mass, stiffness and damping matrices over the mechanical coordinates; each mount
//! adds its fluid state (core [`HemParams`], eqs. (1)–(9)) driven by the axial
//! compression. The engine's rotational equations keep the gyroscopic term of the
//! full inertia tensor.
//!
//! ## Frames
//!
//! The equations use the paper's frame: `x` vertical (up), `y` longitudinal
//! (rearward), `z` lateral (right): a cyclic relabelling of the NVHteam data frame
//! (`x` rearward, `y` right, `z` up), so `paper (x, y, z) = NVHteam (z, x, y)` and
//! both frames are right-handed. Roll is `θ_y`, pitch `θ_z`, yaw `θ_x`.
//!
//! ## Mount force convention (passive)
//!
//! For mount `i` with engine-side point `r_i` (about the engine CG) and base point
//! `r'_i` (about the body CG), `d_i` is the displacement of the engine point minus
//! that of the base point. The rubber acts per global direction, `f = K_i d_i + C_i
//! ḋ_i` on the base and `−f` on the engine (eqs. (17)–(22) with `K_i` diagonal in the
//! paper frame). The fluid sees the axial compression `x_e = −n_i·d_i` along the
//! mount axis `n_i = (sin α_i, cos α_i, 0)` (base to engine); its force
//! `F_u` (eq. (9), fluid part) pushes the engine along `+n_i` and its transmitted
//! force `F_T` (eq. (7), fluid part) pushes the base along `−n_i`.
//!
//! Motion is about the static equilibrium: gravity and the static deflection cancel,
//! pressures are gauge pressures about the static state.

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

pub mod config;
pub mod full;
pub mod powertrain;

use hemopt_core::error::{OdeError, ParamError};
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{Decoupler, HemParams, HEM_STATES, P_1, P_2, P_B, Q_B, Q_D, Q_I};
use hemopt_core::linalg::{lu_factor, lu_solve};
use hemopt_core::ode::{Integrator, Stats, System, Tolerances};
use serde::Serialize;

use crate::engine::{EngineCoefficients, EngineConfigError};
use config::{MountConfig, PowertrainConfig, VehicleConfig};

/// Number of mounts (all three are HEMs by default).
pub const MOUNTS: usize = 3;
/// Fluid states of the three mounts.
pub const FLUID_STATES: usize = MOUNTS * HEM_STATES;

/// A vector in the NVHteam frame (x rearward, y right, z up) in the paper's frame
/// (x up, y rearward, z right).
pub fn nvh_to_paper(v: [f64; 3]) -> [f64; 3] {
    [v[2], v[0], v[1]]
}

/// A vector in the paper's frame in the NVHteam frame.
pub fn paper_to_nvh(v: [f64; 3]) -> [f64; 3] {
    [v[1], v[2], v[0]]
}

/// A second-order tensor (e.g. an inertia tensor) from the NVHteam frame to the
/// paper's frame: `T'_ab = T_σ(a)σ(b)` with `σ = (z, x, y)`.
pub fn tensor_nvh_to_paper(t: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let s = [2usize, 0, 1];
    let mut o = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            o[a][b] = t[s[a]][s[b]];
        }
    }
    o
}

/// Which host model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ModelKind {
    /// Model No. 1: the 13-DOF full vehicle.
    FullVehicle,
    /// Model No. 2: the 6-DOF engine on three HEMs to the ground.
    Powertrain,
}

impl ModelKind {
    /// The paper's model number (1 or 2).
    pub fn number(self) -> u8 {
        match self {
            ModelKind::FullVehicle => 1,
            ModelKind::Powertrain => 2,
        }
    }
    /// From the paper's model number.
    pub fn from_number(n: u8) -> Option<Self> {
        match n {
            1 => Some(ModelKind::FullVehicle),
            2 => Some(ModelKind::Powertrain),
            _ => None,
        }
    }
}

/// Failure to build or run a vehicle model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum VehicleError {
    /// A configuration value outside its allowed range.
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    Config {
        /// The field, as in the configuration.
        field: String,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A mount or design parameter failed the core's validation.
    #[error("{0}")]
    Param(ParamError),
    /// The engine geometry failed validation.
    #[error("{0}")]
    Engine(EngineConfigError),
    /// The integration failed.
    #[error("{0}")]
    Ode(OdeError),
    /// A matrix that must be positive definite is not.
    #[error("{what} is not positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
}

impl From<ParamError> for VehicleError {
    fn from(e: ParamError) -> Self {
        VehicleError::Param(e)
    }
}
impl From<EngineConfigError> for VehicleError {
    fn from(e: EngineConfigError) -> Self {
        VehicleError::Engine(e)
    }
}
impl From<OdeError> for VehicleError {
    fn from(e: OdeError) -> Self {
        VehicleError::Ode(e)
    }
}

/// The forces of one mount at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MountForce {
    /// Force of the mount on the base (body or ground), paper frame (N): rubber
    /// `K d + C ḋ` plus the fluid's `−F_T n`.
    pub on_base_n: [f64; 3],
    /// Axial compression `x_e = −n·d` (m).
    pub compression_m: f64,
    /// Fluid part of the transmitted force, eq. (7) (N, compression positive).
    pub fluid_transmitted_n: f64,
    /// Fluid part of the force on the engine side, eq. (9) (N, compression positive).
    pub fluid_upper_n: f64,
}

impl MountForce {
    /// Vertical force pushing the base down (N): `−on_base_n[0]`, the sense of a
    /// static engine weight and of model No. 3's eq. (7) force.
    pub fn vertical_down_n(&self) -> f64 {
        -self.on_base_n[0]
    }
}

// ---------------------------------------------------------------------------------
// Dense helpers (row-major n×n)
// ---------------------------------------------------------------------------------

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn mat3_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// Inverse of an n×n matrix by Gauss–Jordan with partial pivoting.
fn invert(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut m = a.to_vec();
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        inv[i * n + i] = 1.0;
    }
    for k in 0..n {
        let (mut p, mut best) = (k, 0.0);
        for i in k..n {
            let v = m[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best.is_nan() || best <= 0.0 || !best.is_finite() {
            return None;
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
                inv.swap(k * n + j, p * n + j);
            }
        }
        let piv = m[k * n + k];
        for j in 0..n {
            m[k * n + j] /= piv;
            inv[k * n + j] /= piv;
        }
        for i in 0..n {
            if i != k {
                let f = m[i * n + k];
                if f != 0.0 {
                    for j in 0..n {
                        m[i * n + j] -= f * m[k * n + j];
                        inv[i * n + j] -= f * inv[k * n + j];
                    }
                }
            }
        }
    }
    Some(inv)
}

fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * n];
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            if aik != 0.0 {
                for j in 0..n {
                    c[i * n + j] += aik * b[k * n + j];
                }
            }
        }
    }
    c
}

fn matvec(a: &[f64], x: &[f64], n: usize) -> Vec<f64> {
    (0..n).map(|i| dot(&a[i * n..(i + 1) * n], x)).collect()
}

fn config_err(field: String, value: f64, allowed: &str) -> VehicleError {
    VehicleError::Config {
        field,
        value,
        allowed: allowed.to_string(),
    }
}

// ---------------------------------------------------------------------------------
// Structure: the linear mechanical part
// ---------------------------------------------------------------------------------

/// Geometry and rubber of one mount in the mechanical coordinates.
#[derive(Debug, Clone)]
pub(crate) struct MountLink {
    /// `d = D q`: relative displacement engine point − base point (3×n, paper).
    pub d_map: Vec<f64>,
    /// Rubber stiffness per paper direction (N/m), after the K_r ratio.
    pub k: [f64; 3],
    /// Rubber damping per paper direction (N·s/m).
    pub c: [f64; 3],
    /// Mount axis `n` (paper frame, base → engine).
    pub axis: [f64; 3],
    /// `x_e = w·q` (compression).
    pub w: Vec<f64>,
    /// Generalized force per unit `F_u` (fluid force on the engine along `+n`).
    pub b_upper: Vec<f64>,
    /// Generalized force per unit `F_T` (fluid force on the base along `−n`).
    pub b_base: Vec<f64>,
    /// Whether the mount carries fluid.
    pub hydraulic: bool,
}

/// The linear mechanical part of a model: coordinates, matrices, mounts.
#[derive(Debug, Clone)]
pub(crate) struct Structure {
    /// Mechanical degrees of freedom.
    pub n: usize,
    /// Names of the degrees of freedom (for mode descriptions).
    pub dof_names: Vec<&'static str>,
    /// Mass matrix (n×n).
    pub mass: Vec<f64>,
    /// Stiffness matrix (rubber, suspension, tyres).
    pub stiffness: Vec<f64>,
    /// Damping matrix.
    pub damping: Vec<f64>,
    /// The mounts.
    pub links: Vec<MountLink>,
    /// Engine inertia tensor about its CG, paper frame (kg·m²).
    pub inertia: [[f64; 3]; 3],
    /// Seat vertical acceleration as a row over the accelerations (model No. 1).
    pub seat_row: Option<Vec<f64>>,
}

/// The engine DOF names (paper frame).
const ENGINE_DOFS: [&str; 6] = [
    "engine vertical (x)",
    "engine fore-aft (y)",
    "engine lateral (z)",
    "engine yaw (θx)",
    "engine roll (θy)",
    "engine pitch (θz)",
];

/// Skew matrix `[r]ₓ` with `[r]ₓ v = r × v`.
fn skew(r: [f64; 3]) -> [[f64; 3]; 3] {
    [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]]
}

fn validate_mount(i: usize, m: &MountConfig) -> Result<(), VehicleError> {
    let name = |s: &str| format!("powertrain.mounts[{i}].{s}");
    for (k, v) in m.position_m.iter().enumerate() {
        if !v.is_finite() || v.abs() > 3.0 {
            return Err(config_err(
                name(&format!("position_m[{k}]")),
                *v,
                "[-3, 3] m",
            ));
        }
    }
    for (k, v) in m.stiffness_n_per_m.iter().enumerate() {
        if !v.is_finite() || *v < 0.0 || *v > 1e9 {
            return Err(config_err(
                name(&format!("stiffness_n_per_m[{k}]")),
                *v,
                "[0, 1e9] N/m",
            ));
        }
    }
    for (k, v) in m.damping_n_s_per_m.iter().enumerate() {
        if !v.is_finite() || *v < 0.0 || *v > 1e7 {
            return Err(config_err(
                name(&format!("damping_n_s_per_m[{k}]")),
                *v,
                "[0, 1e7] N·s/m",
            ));
        }
    }
    let a = m.axis_angle_deg;
    if !a.is_finite() || !(0.0..=180.0).contains(&a) {
        return Err(config_err(name("axis_angle_deg"), a, "[0, 180] deg"));
    }
    Ok(())
}

fn check_positive(field: &str, v: f64, hi: f64, unit: &str) -> Result<(), VehicleError> {
    if !v.is_finite() || v <= 0.0 || v > hi {
        Err(config_err(
            field.to_string(),
            v,
            &format!("(0, {hi:e}] {unit}"),
        ))
    } else {
        Ok(())
    }
}

fn check_inertia(field: &str, t: &[[f64; 3]; 3]) -> Result<(), VehicleError> {
    for a in 0..3 {
        for b in 0..3 {
            let v = t[a][b];
            if !v.is_finite() || v.abs() > 1e5 {
                return Err(config_err(
                    format!("{field}[{a}][{b}]"),
                    v,
                    "[-1e5, 1e5] kg·m²",
                ));
            }
            if (v - t[b][a]).abs() > 1e-9 * (1.0 + v.abs()) {
                return Err(config_err(
                    format!("{field}[{a}][{b}]"),
                    v,
                    &format!("symmetric: equal to [{b}][{a}] = {}", t[b][a]),
                ));
            }
        }
    }
    // Leading principal minors positive (Sylvester).
    let m1 = t[0][0];
    let m2 = t[0][0] * t[1][1] - t[0][1] * t[1][0];
    let m3 = t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1])
        - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0])
        + t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
    if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
        return Err(VehicleError::NotPositiveDefinite {
            what: "powertrain.inertia_kg_m2",
        });
    }
    Ok(())
}

impl Structure {
    fn new_empty(n: usize, names: Vec<&'static str>) -> Self {
        Structure {
            n,
            dof_names: names,
            mass: vec![0.0; n * n],
            stiffness: vec![0.0; n * n],
            damping: vec![0.0; n * n],
            links: Vec::new(),
            inertia: [[0.0; 3]; 3],
            seat_row: None,
        }
    }

    fn add_engine_mass(&mut self, pt: &PowertrainConfig) {
        let n = self.n;
        for k in 0..3 {
            self.mass[k * n + k] = pt.mass_kg;
        }
        self.inertia = tensor_nvh_to_paper(pt.inertia_kg_m2);
        for a in 0..3 {
            for b in 0..3 {
                self.mass[(3 + a) * n + 3 + b] = self.inertia[a][b];
            }
        }
    }

    /// Add a mount whose engine point is `r` (about the engine CG) and whose base
    /// point moves as `base_map` (3×n, may be all zero for the ground).
    fn add_mount(&mut self, m: &MountConfig, k_scale: f64, base_map: &[f64]) {
        let n = self.n;
        let r = nvh_to_paper(m.position_m);
        let sk = skew(r);
        let mut d_map = vec![0.0; 3 * n];
        for a in 0..3 {
            d_map[a * n + a] = 1.0;
            for b in 0..3 {
                // θ × r = −[r]ₓ θ
                d_map[a * n + 3 + b] = -sk[a][b];
            }
            for j in 0..n {
                d_map[a * n + j] -= base_map[a * n + j];
            }
        }
        let k = nvh_to_paper(m.stiffness_n_per_m).map(|x| x * k_scale);
        let c = nvh_to_paper(m.damping_n_s_per_m);
        let alpha = m.axis_angle_deg.to_radians();
        let axis = [alpha.sin(), alpha.cos(), 0.0];
        // K += Dᵀ diag(k) D, C += Dᵀ diag(c) D
        for i in 0..n {
            for j in 0..n {
                let (mut ks, mut cs) = (0.0, 0.0);
                for a in 0..3 {
                    let p = d_map[a * n + i] * d_map[a * n + j];
                    ks += k[a] * p;
                    cs += c[a] * p;
                }
                self.stiffness[i * n + j] += ks;
                self.damping[i * n + j] += cs;
            }
        }
        let mut w = vec![0.0; n];
        let mut b_upper = vec![0.0; n];
        let mut b_base = vec![0.0; n];
        for j in 0..n {
            let nd: f64 = (0..3).map(|a| axis[a] * d_map[a * n + j]).sum();
            w[j] = -nd;
            let nb: f64 = (0..3).map(|a| axis[a] * base_map[a * n + j]).sum();
            // engine part of D is the engine point map; base part is −base_map
            b_upper[j] = nd + nb; // G_eᵀ n
            b_base[j] = -nb; // −G_sᵀ n
        }
        self.links.push(MountLink {
            d_map,
            k,
            c,
            axis,
            w,
            b_upper,
            b_base,
            hydraulic: m.hydraulic,
        });
    }

    /// Model No. 2: the engine on three mounts to the ground.
    pub fn powertrain(pt: &PowertrainConfig, k_scale: f64) -> Result<Self, VehicleError> {
        pt.validate()?;
        let n = 6;
        let mut s = Structure::new_empty(n, ENGINE_DOFS.to_vec());
        s.add_engine_mass(pt);
        let ground = vec![0.0; 3 * n];
        for m in &pt.mounts {
            s.add_mount(m, k_scale, &ground);
        }
        Ok(s)
    }

    /// Model No. 1: engine (0..6), body heave/roll/pitch (6..9), wheels (9..13).
    pub fn full(cfg: &VehicleConfig, k_scale: f64) -> Result<Self, VehicleError> {
        cfg.validate()?;
        let n = 13;
        let mut names = ENGINE_DOFS.to_vec();
        names.extend([
            "body heave",
            "body roll",
            "body pitch",
            "wheel hop front-left",
            "wheel hop rear-left",
            "wheel hop rear-right",
            "wheel hop front-right",
        ]);
        let mut s = Structure::new_empty(n, names);
        s.add_engine_mass(&cfg.powertrain);
        let b = &cfg.body;
        s.mass[6 * n + 6] = b.mass_kg;
        s.mass[7 * n + 7] = b.roll_inertia_kg_m2;
        s.mass[8 * n + 8] = b.pitch_inertia_kg_m2;
        let cg = nvh_to_paper(b.engine_cg_m);
        for m in &cfg.powertrain.mounts {
            // base point r' = engine CG + r (body frame, paper axes); its motion
            // (x_s, 0, 0) + θ_s × r' with θ_s = (0, θ_sy, θ_sz)  (eqs. (18), (20), (22))
            let r = nvh_to_paper(m.position_m);
            let rp = [cg[0] + r[0], cg[1] + r[1], cg[2] + r[2]];
            let mut base = vec![0.0; 3 * n];
            base[6] = 1.0; // x: x_s
            base[7] = rp[2]; // x: + z' θ_sy
            base[8] = -rp[1]; // x: − y' θ_sz
            base[n + 8] = rp[0]; // y: + x' θ_sz
            base[2 * n + 7] = -rp[0]; // z: − x' θ_sy
            s.add_mount(m, k_scale, &base);
        }
        // Suspensions and tyres, eqs. (12), (16): δ = x_s + z θ_sy − y θ_sz − x_u
        let wheels = cfg.suspension.wheels();
        for (i, wh) in wheels.iter().enumerate() {
            let p = nvh_to_paper([wh.x_m, wh.y_m, 0.0]);
            let mut row = vec![0.0; n];
            row[6] = 1.0;
            row[7] = p[2];
            row[8] = -p[1];
            row[9 + i] = -1.0;
            for a in 0..n {
                for c in 0..n {
                    s.stiffness[a * n + c] += wh.spring * row[a] * row[c];
                    s.damping[a * n + c] += wh.damper * row[a] * row[c];
                }
            }
            s.stiffness[(9 + i) * n + 9 + i] += wh.tyre;
            s.mass[(9 + i) * n + 9 + i] = wh.unsprung_mass;
        }
        let seat = nvh_to_paper(b.seat_m);
        let mut seat_row = vec![0.0; n];
        seat_row[6] = 1.0;
        seat_row[7] = seat[2];
        seat_row[8] = -seat[1];
        s.seat_row = Some(seat_row);
        Ok(s)
    }

    /// Add the static fluid stiffness `k` along each hydraulic mount's axis.
    pub fn add_axial_stiffness(&mut self, k: f64) {
        let n = self.n;
        for l in &self.links {
            if !l.hydraulic {
                continue;
            }
            for i in 0..n {
                for j in 0..n {
                    self.stiffness[i * n + j] += k * l.w[i] * l.w[j];
                }
            }
        }
    }
}

impl PowertrainConfig {
    /// Check every field; the error names the field and its range.
    pub fn validate(&self) -> Result<(), VehicleError> {
        check_positive("powertrain.mass_kg", self.mass_kg, 1e4, "kg")?;
        check_inertia("powertrain.inertia_kg_m2", &self.inertia_kg_m2)?;
        for (i, m) in self.mounts.iter().enumerate() {
            validate_mount(i, m)?;
        }
        Ok(())
    }
}

impl VehicleConfig {
    /// Check every field; the error names the field and its range.
    pub fn validate(&self) -> Result<(), VehicleError> {
        self.powertrain.validate()?;
        let b = &self.body;
        check_positive("body.mass_kg", b.mass_kg, 1e12, "kg")?;
        check_positive(
            "body.roll_inertia_kg_m2",
            b.roll_inertia_kg_m2,
            1e13,
            "kg·m²",
        )?;
        check_positive(
            "body.pitch_inertia_kg_m2",
            b.pitch_inertia_kg_m2,
            1e13,
            "kg·m²",
        )?;
        for (k, v) in b.engine_cg_m.iter().enumerate() {
            if !v.is_finite() || v.abs() > 5.0 {
                return Err(config_err(
                    format!("body.engine_cg_m[{k}]"),
                    *v,
                    "[-5, 5] m",
                ));
            }
        }
        for (k, v) in b.seat_m.iter().enumerate() {
            if !v.is_finite() || v.abs() > 5.0 {
                return Err(config_err(format!("body.seat_m[{k}]"), *v, "[-5, 5] m"));
            }
        }
        for (name, a) in [
            ("front", &self.suspension.front),
            ("rear", &self.suspension.rear),
        ] {
            let f = |s: &str| format!("suspension.{name}.{s}");
            if !a.position_x_m.is_finite() || a.position_x_m.abs() > 5.0 {
                return Err(config_err(f("position_x_m"), a.position_x_m, "[-5, 5] m"));
            }
            check_positive(&f("half_track_m"), a.half_track_m, 3.0, "m")?;
            check_positive(&f("unsprung_mass_kg"), a.unsprung_mass_kg, 1e4, "kg")?;
            check_positive(&f("spring_n_per_m"), a.spring_n_per_m, 1e8, "N/m")?;
            check_positive(&f("tyre_n_per_m"), a.tyre_n_per_m, 1e9, "N/m")?;
            if !a.damper_n_s_per_m.is_finite()
                || a.damper_n_s_per_m < 0.0
                || a.damper_n_s_per_m > 1e7
            {
                return Err(config_err(
                    f("damper_n_s_per_m"),
                    a.damper_n_s_per_m,
                    "[0, 1e7] N·s/m",
                ));
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------
// Dynamics: structure + fluid + excitation, first-order form
// ---------------------------------------------------------------------------------

/// Largest number of mechanical degrees of freedom (model No. 1).
const MAX_DOF: usize = 13;

/// Local Jacobian of one mount's fluid: `∂ṡ/∂s`, `∂ṡ/∂ẋ_e`, `∂F_u/∂s`, `∂F_T/∂s`.
#[derive(Debug, Clone, Copy, Default)]
struct FluidJacobian {
    s: [[f64; HEM_STATES]; HEM_STATES],
    e: [f64; HEM_STATES],
    dfu: [f64; HEM_STATES],
    dft: [f64; HEM_STATES],
}

/// Block factorization of `W = I − γ J`: the three fluid blocks `I − γ ∂ṡ/∂s` and
/// the mechanical Schur complement.
#[derive(Debug, Clone, Copy, Default)]
struct WFactor {
    gamma: f64,
    hydraulic: [bool; MOUNTS],
    fj: [FluidJacobian; MOUNTS],
    b_lu: [[[f64; HEM_STATES]; HEM_STATES]; MOUNTS],
    b_piv: [[usize; HEM_STATES]; MOUNTS],
    c: [[f64; HEM_STATES]; MOUNTS],
    mv_lu: [[f64; MAX_DOF]; MAX_DOF],
    mv_piv: [usize; MAX_DOF],
}

/// Per-mount quantities of the first-order system.
#[derive(Debug, Clone)]
struct FluidLink {
    /// `M⁻¹ b_upper`.
    g_upper: Vec<f64>,
    /// `M⁻¹ b_base`.
    g_base: Vec<f64>,
    /// Seat-row projections of the two.
    seat_upper: f64,
    seat_base: f64,
}

/// The first-order system `y = [q, v, fluid₁, fluid₂, fluid₃]` shared by both models.
#[derive(Debug, Clone)]
pub(crate) struct Dynamics {
    pub st: Structure,
    pub hem: HemParams<f64>,
    pub forcing: EngineCoefficients,
    pub profile: SpeedProfile<f64>,
    a_q: Vec<f64>,
    a_v: Vec<f64>,
    /// `M⁻¹` columns of the six engine coordinates (n×6).
    ext_gain: Vec<f64>,
    inertia_inv: [[f64; 3]; 3],
    fl: Vec<FluidLink>,
    seat_q: Vec<f64>,
    seat_v: Vec<f64>,
    /// Constant part of the Jacobian (ns×ns, row-major).
    jac_const: Vec<f64>,
    /// Perturbation scales of the fluid states for the local finite differences.
    fd_scale: [f64; HEM_STATES],
}

/// Fluid energy `½ Σ C P² + ½ Σ I Q²` of one mount (J).
pub(crate) fn fluid_energy(hem: &HemParams<f64>, s: &[f64; HEM_STATES]) -> f64 {
    let p = hem.raw();
    let mut e = 0.5 * (p.c_1 * s[P_1] * s[P_1] + p.c_2 * s[P_2] * s[P_2]);
    e += 0.5 * p.i_i * s[Q_I] * s[Q_I];
    if p.decoupler != Decoupler::Locked {
        e += 0.5 * p.i_d * s[Q_D] * s[Q_D];
    }
    if p.bell {
        e += 0.5 * (p.c_b * s[P_B] * s[P_B] + p.i_b * s[Q_B] * s[Q_B]);
    }
    e
}

impl Dynamics {
    pub fn new(
        st: Structure,
        hem: HemParams<f64>,
        forcing: EngineCoefficients,
        profile: SpeedProfile<f64>,
    ) -> Result<Self, VehicleError> {
        let n = st.n;
        let minv = invert(&st.mass, n).ok_or(VehicleError::NotPositiveDefinite {
            what: "mass matrix",
        })?;
        let a_q: Vec<f64> = matmul(&minv, &st.stiffness, n).iter().map(|x| -x).collect();
        let a_v: Vec<f64> = matmul(&minv, &st.damping, n).iter().map(|x| -x).collect();
        let mut ext_gain = vec![0.0; n * 6];
        for i in 0..n {
            for k in 0..6 {
                ext_gain[i * 6 + k] = minv[i * n + k];
            }
        }
        let mut i3 = [0.0; 9];
        for a in 0..3 {
            for b in 0..3 {
                i3[a * 3 + b] = st.inertia[a][b];
            }
        }
        let inv3 = invert(&i3, 3).ok_or(VehicleError::NotPositiveDefinite {
            what: "engine inertia tensor",
        })?;
        let mut inertia_inv = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                inertia_inv[a][b] = inv3[a * 3 + b];
            }
        }
        let zero_row = vec![0.0; n];
        let seat_row = st.seat_row.clone().unwrap_or(zero_row);
        let fl: Vec<FluidLink> = st
            .links
            .iter()
            .map(|l| {
                let g_upper = matvec(&minv, &l.b_upper, n);
                let g_base = matvec(&minv, &l.b_base, n);
                FluidLink {
                    seat_upper: dot(&seat_row, &g_upper),
                    seat_base: dot(&seat_row, &g_base),
                    g_upper,
                    g_base,
                }
            })
            .collect();
        let seat_q: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|r| seat_row[r] * a_q[r * n + j]).sum())
            .collect();
        let seat_v: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|r| seat_row[r] * a_v[r * n + j]).sum())
            .collect();
        let ns = 2 * n + FLUID_STATES;
        let mut jac_const = vec![0.0; ns * ns];
        for i in 0..n {
            jac_const[i * ns + n + i] = 1.0;
            for j in 0..n {
                jac_const[(n + i) * ns + j] = a_q[i * n + j];
                jac_const[(n + i) * ns + n + j] = a_v[i * n + j];
            }
        }
        let fd_scale = hem.fluid_atol(1e-3, 1.0);
        Ok(Dynamics {
            st,
            hem,
            forcing,
            profile,
            a_q,
            a_v,
            ext_gain,
            inertia_inv,
            fl,
            seat_q,
            seat_v,
            jac_const,
            fd_scale,
        })
    }

    fn fluid_state(&self, y: &[f64], i: usize) -> [f64; HEM_STATES] {
        let o = 2 * self.st.n + i * HEM_STATES;
        let mut s = [0.0; HEM_STATES];
        s.copy_from_slice(&y[o..o + HEM_STATES]);
        s
    }

    /// `(F_u, F_T)` of every mount (zero for mounts without fluid).
    fn fluid_forces(&self, y: &[f64]) -> [(f64, f64); MOUNTS] {
        let mut out = [(0.0, 0.0); MOUNTS];
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if l.hydraulic {
                let s = self.fluid_state(y, i);
                out[i] = (
                    self.hem.fluid_upper_force(&s),
                    self.hem.fluid_transmitted_force(&s),
                );
            }
        }
        out
    }

    /// Engine force/torque of eq. (11) at time `t`, paper frame.
    pub fn excitation(&self, t: f64) -> [f64; 6] {
        self.forcing
            .eval(self.profile.crank_angle(t), self.profile.omega(t))
    }

    pub fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.st.n;
        let (q, rest) = y.split_at(n);
        let v = &rest[..n];
        dydt[..n].copy_from_slice(v);
        let ext = self.excitation(t);
        let mut ff = [(0.0, 0.0); MOUNTS];
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            let o = 2 * n + i * HEM_STATES;
            if l.hydraulic {
                let s = self.fluid_state(y, i);
                let xe_dot = dot(&l.w, v);
                let mut ds = [0.0; HEM_STATES];
                self.hem.fluid_derivatives(&s, xe_dot, &mut ds);
                dydt[o..o + HEM_STATES].copy_from_slice(&ds);
                ff[i] = (
                    self.hem.fluid_upper_force(&s),
                    self.hem.fluid_transmitted_force(&s),
                );
            } else {
                dydt[o..o + HEM_STATES].fill(0.0);
            }
        }
        for r in 0..n {
            let mut acc = dot(&self.a_q[r * n..(r + 1) * n], q)
                + dot(&self.a_v[r * n..(r + 1) * n], v)
                + dot(&self.ext_gain[r * 6..(r + 1) * 6], &ext);
            for (fl, (fu, ft)) in self.fl.iter().zip(ff.iter()) {
                acc += fl.g_upper[r] * fu + fl.g_base[r] * ft;
            }
            dydt[n + r] = acc;
        }
        // Gyroscopic term of the engine: I ω̇ = T − ω × (I ω)
        let om = [v[3], v[4], v[5]];
        let h = mat3_vec(&self.st.inertia, om);
        let g = cross(om, h);
        let dg = mat3_vec(&self.inertia_inv, g);
        for a in 0..3 {
            dydt[n + 3 + a] -= dg[a];
        }
    }

    /// `∂(ω̇)/∂ω` of the gyroscopic term `−I⁻¹ ω × (I ω)`:
    /// `−I⁻¹ ([ω]ₓ I − [Iω]ₓ)`.
    fn gyro_jacobian(&self, y: &[f64]) -> [[f64; 3]; 3] {
        let n = self.st.n;
        let om = [y[n + 3], y[n + 4], y[n + 5]];
        let h = mat3_vec(&self.st.inertia, om);
        let so = skew(om);
        let sh = skew(h);
        let mut m = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] = (0..3)
                    .map(|k| so[a][k] * self.st.inertia[k][b])
                    .sum::<f64>()
                    - sh[a][b];
            }
        }
        let mut g = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                g[a][b] = -(0..3)
                    .map(|k| self.inertia_inv[a][k] * m[k][b])
                    .sum::<f64>();
            }
        }
        g
    }

    /// Local Jacobian of mount `i`'s fluid by forward differences of the core's
    /// functions (no full-RHS calls).
    fn fluid_jacobian(&self, y: &[f64], i: usize) -> FluidJacobian {
        let n = self.st.n;
        let mut out = FluidJacobian::default();
        let Some(l) = self.st.links.get(i) else {
            return out;
        };
        if !l.hydraulic {
            return out;
        }
        let s0 = self.fluid_state(y, i);
        let xd = dot(&l.w, &y[n..2 * n]);
        let mut d0 = [0.0; HEM_STATES];
        self.hem.fluid_derivatives(&s0, xd, &mut d0);
        let fu0 = self.hem.fluid_upper_force(&s0);
        let ft0 = self.hem.fluid_transmitted_force(&s0);
        let sq = f64::EPSILON.sqrt();
        for j in 0..HEM_STATES {
            let mut sp = s0;
            sp[j] += sq * s0[j].abs().max(self.fd_scale[j]);
            let dj = sp[j] - s0[j];
            let mut d1 = [0.0; HEM_STATES];
            self.hem.fluid_derivatives(&sp, xd, &mut d1);
            for k in 0..HEM_STATES {
                out.s[k][j] = (d1[k] - d0[k]) / dj;
            }
            out.dfu[j] = (self.hem.fluid_upper_force(&sp) - fu0) / dj;
            out.dft[j] = (self.hem.fluid_transmitted_force(&sp) - ft0) / dj;
        }
        let p = self.hem.raw();
        let xscale = self.fd_scale[P_1] * p.c_1 / p.a_p * (2.0 * std::f64::consts::PI * 50.0);
        let xp = xd + sq * xd.abs().max(xscale);
        let dx = xp - xd;
        let mut d1 = [0.0; HEM_STATES];
        self.hem.fluid_derivatives(&s0, xp, &mut d1);
        for k in 0..HEM_STATES {
            out.e[k] = (d1[k] - d0[k]) / dx;
        }
        out
    }

    /// Analytic Jacobian (dense): the constant linear part, the exact gyroscopic
    /// block and local finite differences of each mount's fluid model.
    pub fn jacobian<const N: usize>(&self, y: &[f64; N], jac: &mut [[f64; N]; N]) {
        let n = self.st.n;
        for (r, row) in jac.iter_mut().enumerate() {
            row.copy_from_slice(&self.jac_const[r * N..(r + 1) * N]);
        }
        let g = self.gyro_jacobian(y);
        for a in 0..3 {
            for b in 0..3 {
                jac[n + 3 + a][n + 3 + b] += g[a][b];
            }
        }
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if !l.hydraulic {
                continue;
            }
            let o = 2 * n + i * HEM_STATES;
            let fj = self.fluid_jacobian(y, i);
            let fl = &self.fl[i];
            for j in 0..HEM_STATES {
                for k in 0..HEM_STATES {
                    jac[o + k][o + j] = fj.s[k][j];
                }
                if fj.dfu[j] != 0.0 || fj.dft[j] != 0.0 {
                    for r in 0..n {
                        jac[n + r][o + j] = fl.g_upper[r] * fj.dfu[j] + fl.g_base[r] * fj.dft[j];
                    }
                }
            }
            for k in 0..HEM_STATES {
                if fj.e[k] != 0.0 {
                    for c in 0..n {
                        jac[o + k][n + c] = fj.e[k] * l.w[c];
                    }
                }
            }
        }
    }

    /// `∂f/∂t`: only the excitation depends on time explicitly.
    fn time_derivative(&self, t: f64, out: &mut [f64]) {
        out.fill(0.0);
        let n = self.st.n;
        let th = self.profile.crank_angle(t);
        let w = self.profile.omega(t);
        let w_dot = match self.profile {
            SpeedProfile::RunUp {
                rpm_start,
                rpm_end,
                t_settle,
                t_ramp,
            } if t >= t_settle && t < t_settle + t_ramp => {
                (rpm_end - rpm_start) * std::f64::consts::PI / 30.0 / t_ramp
            }
            _ => 0.0,
        };
        let (s1, c1) = th.sin_cos();
        let (s2, c2) = (2.0 * th).sin_cos();
        let comps = self.forcing.components();
        let mut df = [0.0; 6];
        for (d, a) in df.iter_mut().zip(comps.iter()) {
            let val = a.a1 * s1 + a.a2 * c1 + a.a3 * c2 + a.a4 * s2;
            let dval = a.a1 * c1 - a.a2 * s1 - 2.0 * a.a3 * s2 + 2.0 * a.a4 * c2;
            *d = 2.0 * w * w_dot * val + w * w * w * dval;
        }
        for r in 0..n {
            out[n + r] = dot(&self.ext_gain[r * 6..(r + 1) * 6], &df);
        }
    }

    /// Factor `W = I − γ J(y)` through the model's block structure.
    fn factor_w(&self, y: &[f64], gamma: f64, f: &mut WFactor) -> bool {
        let n = self.st.n;
        f.gamma = gamma;
        let g = self.gyro_jacobian(y);
        let g2 = gamma * gamma;
        // Mv = I − γ J_vv − γ² A_q − γ² Σ u_i w_iᵀ (padded to MAX_DOF with identity)
        let mut mv = [[0.0; MAX_DOF]; MAX_DOF];
        for (r, row) in mv.iter_mut().enumerate() {
            row[r] = 1.0;
        }
        for r in 0..n {
            for c in 0..n {
                mv[r][c] -= gamma * self.a_v[r * n + c] + g2 * self.a_q[r * n + c];
            }
        }
        for a in 0..3 {
            for b in 0..3 {
                mv[3 + a][3 + b] -= gamma * g[a][b];
            }
        }
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            f.hydraulic[i] = l.hydraulic;
            if !l.hydraulic {
                continue;
            }
            let fj = self.fluid_jacobian(y, i);
            let mut b = [[0.0; HEM_STATES]; HEM_STATES];
            for k in 0..HEM_STATES {
                for j in 0..HEM_STATES {
                    b[k][j] = if k == j { 1.0 } else { 0.0 } - gamma * fj.s[k][j];
                }
            }
            if !lu_factor(&mut b, &mut f.b_piv[i]) {
                return false;
            }
            let mut c = fj.e;
            lu_solve(&b, &f.b_piv[i], &mut c);
            let cu = dot(&fj.dfu, &c);
            let ct = dot(&fj.dft, &c);
            let fl = &self.fl[i];
            for r in 0..n {
                let u = fl.g_upper[r] * cu + fl.g_base[r] * ct;
                if u != 0.0 {
                    for (cc, wc) in l.w.iter().enumerate() {
                        mv[r][cc] -= g2 * u * wc;
                    }
                }
            }
            f.b_lu[i] = b;
            f.c[i] = c;
            f.fj[i] = fj;
        }
        if !lu_factor(&mut mv, &mut f.mv_piv) {
            return false;
        }
        f.mv_lu = mv;
        true
    }

    /// Solve `W x = b` in place with a factorization from [`Self::factor_w`].
    fn solve_w(&self, f: &WFactor, b: &mut [f64]) {
        let n = self.st.n;
        let gamma = f.gamma;
        let mut z = [[0.0; HEM_STATES]; MOUNTS];
        let mut rv = [0.0; MAX_DOF];
        for r in 0..n {
            rv[r] = b[n + r] + gamma * dot(&self.a_q[r * n..(r + 1) * n], &b[..n]);
        }
        for i in 0..MOUNTS {
            if !f.hydraulic[i] {
                continue;
            }
            let o = 2 * n + i * HEM_STATES;
            z[i].copy_from_slice(&b[o..o + HEM_STATES]);
            lu_solve(&f.b_lu[i], &f.b_piv[i], &mut z[i]);
            let zu = dot(&f.fj[i].dfu, &z[i]);
            let zt = dot(&f.fj[i].dft, &z[i]);
            let fl = &self.fl[i];
            for r in 0..n {
                rv[r] += gamma * (fl.g_upper[r] * zu + fl.g_base[r] * zt);
            }
        }
        lu_solve(&f.mv_lu, &f.mv_piv, &mut rv);
        b[n..2 * n].copy_from_slice(&rv[..n]);
        for (br, vr) in b[..n].iter_mut().zip(&rv) {
            *br += gamma * vr;
        }
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if !f.hydraulic[i] {
                continue;
            }
            let o = 2 * n + i * HEM_STATES;
            let wx = gamma * dot(&l.w, &rv[..n]);
            for k in 0..HEM_STATES {
                b[o + k] = z[i][k] + wx * f.c[i][k];
            }
        }
    }

    /// The forces of every mount.
    pub fn mount_forces(&self, y: &[f64]) -> [MountForce; MOUNTS] {
        let n = self.st.n;
        let q = &y[..n];
        let v = &y[n..2 * n];
        let ff = self.fluid_forces(y);
        let mut out = [MountForce {
            on_base_n: [0.0; 3],
            compression_m: 0.0,
            fluid_transmitted_n: 0.0,
            fluid_upper_n: 0.0,
        }; MOUNTS];
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            let mut f = [0.0; 3];
            for a in 0..3 {
                let row = &l.d_map[a * n..(a + 1) * n];
                f[a] = l.k[a] * dot(row, q) + l.c[a] * dot(row, v) - ff[i].1 * l.axis[a];
            }
            out[i] = MountForce {
                on_base_n: f,
                compression_m: dot(&l.w, q),
                fluid_transmitted_n: ff[i].1,
                fluid_upper_n: ff[i].0,
            };
        }
        out
    }

    /// Seat vertical acceleration (model No. 1; 0 without a seat row), m/s².
    pub fn seat_acceleration(&self, y: &[f64]) -> f64 {
        if self.st.seat_row.is_none() {
            return 0.0;
        }
        let n = self.st.n;
        let ff = self.fluid_forces(y);
        let mut a = dot(&self.seat_q, &y[..n]) + dot(&self.seat_v, &y[n..2 * n]);
        for (fl, (fu, ft)) in self.fl.iter().zip(ff.iter()) {
            a += fl.seat_upper * fu + fl.seat_base * ft;
        }
        a
    }

    /// Total energy: kinetic + elastic (rubber, suspension, tyres) + fluid (J).
    pub fn energy(&self, y: &[f64]) -> f64 {
        let n = self.st.n;
        let q = &y[..n];
        let v = &y[n..2 * n];
        let kin = 0.5 * dot(v, &matvec(&self.st.mass, v, n));
        let pot = 0.5 * dot(q, &matvec(&self.st.stiffness, q, n));
        let mut fl = 0.0;
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if l.hydraulic {
                fl += fluid_energy(&self.hem, &self.fluid_state(y, i));
            }
        }
        kin + pot + fl
    }

    /// Absolute tolerances for a stroke `x_ref` (m): translations `x_ref`, rotations
    /// `x_ref / 0.3 m`, velocities times 2π·50 Hz, fluid per the core, all × `frac`.
    pub fn atol(&self, x_ref: f64, frac: f64, out: &mut [f64]) {
        let n = self.st.n;
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let rot = |j: usize| {
            self.st.dof_names[j].contains('θ')
                || self.st.dof_names[j] == "body roll"
                || self.st.dof_names[j] == "body pitch"
        };
        for j in 0..n {
            let s = if rot(j) { x_ref / 0.3 } else { x_ref };
            out[j] = s * frac;
            out[n + j] = s * w * frac;
        }
        let f = self.hem.fluid_atol(x_ref, frac);
        for i in 0..MOUNTS {
            let o = 2 * n + i * HEM_STATES;
            out[o..o + HEM_STATES].copy_from_slice(&f);
        }
    }
}

/// The mount fluid after the design ratios (`HemParams::with_design`) and the
/// rubber scale `K_r` for the per-direction rubber.
pub(crate) fn design(
    hem: &HemParams<f64>,
    ratios: &hemopt_core::hem::DesignRatios<f64>,
) -> Result<(HemParams<f64>, f64), VehicleError> {
    let fluid = hem.with_design(ratios)?;
    Ok((fluid, ratios.values()[0]))
}

// ---------------------------------------------------------------------------------
// Rosenbrock 2(3) with the structured linear solve
// ---------------------------------------------------------------------------------

/// The modified Rosenbrock triple of Shampine & Reichelt (MATLAB `ode23s`) with the
/// coefficients, error estimate and step control of the core's
/// [`Rosenbrock23`](hemopt_core::ode::Rosenbrock23), but with the linear systems
/// `W x = b`, `W = I − h d J`, solved through the model's structure instead of a
/// dense LU of all 33 or 47 states:
///
/// - `q`-rows: `x_q = b_q + γ x_v` (`γ = h d`);
/// - fluid rows of mount `i`: `(I − γ ∂ṡ/∂s) x_s = b_s + γ (∂ṡ/∂ẋ_e)(w_i·x_v)`, a 7×7
///   solve;
/// - `v`-rows: the Schur complement
///   `(I − γ J_vv − γ² A_q − γ² Σ_i u_i w_iᵀ) x_v = b_v + γ A_q b_q + γ Σ_i G_i z_i`,
///   a 13×13 (or 6×6) solve, with `u_i = G_i (I − γ ∂ṡ/∂s)⁻¹ ∂ṡ/∂ẋ_e` and
///   `G_i = ∂v̇/∂s_i` of rank two (the fluid acts only through `F_u` and `F_T`).
///
/// `∂f/∂t` is exact (only the excitation depends on time). The integrator is
/// bound to the model that made it: `advance` evaluates the right-hand side of the
/// system it is given, and forms `W` from the bound model, so give it that model.
#[derive(Debug, Clone)]
pub struct VehicleRosenbrock<'m, const N: usize> {
    dynamics: &'m Dynamics,
    /// Tolerances and step limits.
    pub tol: Tolerances<f64, N>,
    h: f64,
    fsal: Option<[f64; N]>,
    stats: Stats,
}

impl<'m, const N: usize> VehicleRosenbrock<'m, N> {
    pub(crate) fn new(dynamics: &'m Dynamics, tol: Tolerances<f64, N>) -> Self {
        VehicleRosenbrock {
            dynamics,
            tol,
            h: 0.0,
            fsal: None,
            stats: Stats::default(),
        }
    }
}

fn err_norm<const N: usize>(
    tol: &Tolerances<f64, N>,
    err: &[f64; N],
    y0: &[f64; N],
    y1: &[f64; N],
) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let scale = tol.atol[i] + tol.rtol * y0[i].abs().max(y1[i].abs());
        let r = err[i] / scale;
        s += r * r;
    }
    (s / N.max(1) as f64).sqrt()
}

fn first_non_finite(y: &[f64]) -> Option<usize> {
    y.iter().position(|v| !v.is_finite())
}

impl<const N: usize> Integrator<f64, N> for VehicleRosenbrock<'_, N> {
    fn advance<S: System<f64, N>>(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64; N],
        t_end: f64,
    ) -> Result<(), OdeError> {
        if !t.is_finite() || !t_end.is_finite() || t_end < *t {
            return Err(OdeError::InvalidSpan);
        }
        let dy = self.dynamics;
        let d = 1.0 / (2.0 + std::f64::consts::SQRT_2);
        let e32 = 6.0 + std::f64::consts::SQRT_2;
        let tol = self.tol;
        let mut f0 = match self.fsal {
            Some(f) => f,
            None => {
                let mut f = [0.0; N];
                sys.rhs(*t, y, &mut f);
                self.stats.rhs_evals += 1;
                f
            }
        };
        if self.h <= 0.0 {
            let zero = [0.0; N];
            let d0 = err_norm(&tol, y, &zero, y);
            let d1 = err_norm(&tol, &f0, &zero, y);
            let h = if d0 < 1e-5 || d1 < 1e-5 {
                1e-6
            } else {
                0.01 * d0 / d1
            };
            self.h = h
                .min(t_end - *t)
                .min(tol.h_min.max(tol.h_max))
                .max(tol.h_min);
        }
        let mut fac = WFactor::default();
        let mut dfdt = [0.0; N];
        let (mut k1, mut k2, mut k3) = ([0.0; N], [0.0; N], [0.0; N]);
        let (mut f1, mut f2, mut yt, mut err) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut need_jac = true;
        let mut w_h: Option<f64> = None;
        let mut attempts: u64 = 0;
        while *t < t_end {
            attempts += 1;
            if attempts > tol.max_steps {
                self.fsal = Some(f0);
                return Err(OdeError::StepBudgetExhausted {
                    t: *t,
                    steps: attempts - 1,
                });
            }
            let remaining = t_end - *t;
            let mut h = self.h.min(remaining);
            let last = h >= remaining || remaining - h < 1e-3 * h;
            if last {
                h = remaining;
            }
            let t0 = *t;
            if need_jac {
                dy.time_derivative(t0, &mut dfdt);
                self.stats.jacobians += 1;
                need_jac = false;
                w_h = None;
            }
            if w_h != Some(h) {
                self.stats.lu_decompositions += 1;
                if !dy.factor_w(y, h * d, &mut fac) {
                    self.fsal = Some(f0);
                    return Err(OdeError::SingularMatrix { t: t0 });
                }
                w_h = Some(h);
            }
            // k1 = W⁻¹ (f0 + h d T)
            for i in 0..N {
                k1[i] = f0[i] + h * d * dfdt[i];
            }
            dy.solve_w(&fac, &mut k1);
            for i in 0..N {
                yt[i] = y[i] + 0.5 * h * k1[i];
            }
            sys.rhs(t0 + 0.5 * h, &yt, &mut f1);
            // k2 = W⁻¹ (f1 − k1) + k1
            for i in 0..N {
                k2[i] = f1[i] - k1[i];
            }
            dy.solve_w(&fac, &mut k2);
            for i in 0..N {
                k2[i] += k1[i];
                yt[i] = y[i] + h * k2[i];
            }
            let t1 = if last { t_end } else { t0 + h };
            sys.rhs(t1, &yt, &mut f2);
            self.stats.rhs_evals += 2;
            // k3 = W⁻¹ [f2 − e32 (k2 − f1) − 2 (k1 − f0) + h d T]
            for i in 0..N {
                k3[i] = f2[i] - e32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i]) + h * d * dfdt[i];
            }
            dy.solve_w(&fac, &mut k3);
            for i in 0..N {
                err[i] = h / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
            }
            let en = err_norm(&tol, &err, y, &yt);
            if !en.is_finite() {
                self.stats.rejected += 1;
                if h <= tol.h_min {
                    self.fsal = None;
                    return Err(OdeError::NonFinite {
                        t: t1,
                        index: first_non_finite(&yt).unwrap_or(0),
                    });
                }
                self.h = (h * 0.1).max(tol.h_min);
                continue;
            }
            let fac_h = if en == 0.0 {
                5.0
            } else {
                (0.9 * en.powf(-1.0 / 3.0)).clamp(0.2, 5.0)
            };
            if en <= 1.0 {
                if let Some(index) = first_non_finite(&yt) {
                    self.fsal = None;
                    return Err(OdeError::NonFinite { t: t1, index });
                }
                if !last || h >= self.h {
                    self.h = (h * fac_h).min(tol.h_max);
                }
                *y = yt;
                *t = t1;
                f0 = f2;
                self.stats.steps += 1;
                need_jac = true;
            } else {
                self.stats.rejected += 1;
                if h <= tol.h_min {
                    self.fsal = Some(f0);
                    return Err(OdeError::StepSizeTooSmall { t: t0, h });
                }
                self.h = (h * fac_h.min(1.0)).max(tol.h_min);
            }
        }
        self.fsal = Some(f0);
        Ok(())
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn reset(&mut self) {
        self.h = 0.0;
        self.fsal = None;
        self.stats = Stats::default();
    }
}
