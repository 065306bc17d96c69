//! Linear analysis of models No. 1 and No. 2: undamped natural frequencies and mode
//! shapes about the static equilibrium, and the static deflection under gravity.
//!
//! The mechanical part is linear already (mass `M`, stiffness `K` of rubber,
//! suspensions and tyres). The fluid enters in one of two ways ([`FluidTreatment`]):
//!
//! - [`FluidTreatment::RubberOnly`]: the fluid is off, as in baseline §5.2/§5.3;
//! - [`FluidTreatment::LockedStatic`]: decoupler locked, inertia track blocked
//!   (above its 13 Hz resonance) and bell passage open (below its 230 Hz resonance):
//!   each HEM adds the axial stiffness `k_m = A_p² / (C_1 + C_b)`
//!   ([`locked_fluid_stiffness`]); without a bell plate `A_m² / C_1`. For the
//!   baseline without the bell chamber this is NVHteam's `k_m = A_p²/C_1`.
//!
//! The generalized symmetric eigenproblem `K φ = ω² M φ` is reduced with the
//! Cholesky factor of `M` and solved by cyclic Jacobi rotations (13×13 at most). Each
//! mode is described by the share of its kinetic energy `φ_k (M φ)_k / φᵀMφ` in each
//! coordinate, the coordinates named in ISO 8855 (x forward, y left, z up;
//! [`crate::vehicle::frame::iso_name`]) while the models keep the paper's frame.

pub mod analysis;
pub mod campbell;
pub mod damped;
pub mod statics;

pub use statics::{static_check, static_deflection, StaticCheck, StaticDeflection};

use hemopt_core::hem::{Design, DesignRatios, HemParams};

use serde::Serialize;

use crate::models::ModelKind;
use crate::vehicle::config::VehicleConfig;
use crate::vehicle::frame::iso_name;
use crate::vehicle::structure::Structure;
use crate::vehicle::VehicleError;

/// How the mount fluid enters the linear model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum FluidTreatment {
    /// Rubber only.
    RubberOnly,
    /// Decoupler locked, fluid as its static axial stiffness.
    LockedStatic,
}

/// One natural mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Undamped natural frequency (Hz).
    pub frequency_hz: f64,
    /// The dominant coordinates and their share of the kinetic energy.
    pub description: String,
    /// Share of the kinetic energy per coordinate (name, fraction), largest first.
    #[serde(skip)]
    pub participation: Vec<(&'static str, f64)>,
}

/// Axial stiffness of a HEM's fluid with the decoupler locked and the inertia track
/// blocked, below the bell resonance (N/m): `A_p²/(C_1 + C_b)` with the bell plate,
/// `A_m²/C_1` without.
pub fn locked_fluid_stiffness(hem: &HemParams<f64>) -> f64 {
    let p = hem.raw();
    if p.bell {
        p.a_p * p.a_p / (p.c_1 + p.c_b)
    } else {
        p.a_m * p.a_m / p.c_1
    }
}

fn structure(
    kind: ModelKind,
    cfg: &VehicleConfig,
    hem: &HemParams<f64>,
    ratios: &(impl Design<f64> + ?Sized),
    fluid: FluidTreatment,
) -> Result<Structure, VehicleError> {
    let (fluids, rubber) = crate::vehicle::dynamics::design(hem, &cfg.powertrain.mounts, ratios)?;
    let mut st = crate::models::structure(kind, cfg, rubber)?;
    if fluid == FluidTreatment::LockedStatic {
        st.add_axial_stiffness(&fluids.map(|f| locked_fluid_stiffness(&f)));
    }
    Ok(st)
}

/// Natural modes of the baseline design.
pub fn modes(
    kind: ModelKind,
    cfg: &VehicleConfig,
    hem: &HemParams<f64>,
    fluid: FluidTreatment,
) -> Result<Vec<Mode>, VehicleError> {
    modes_with_design(kind, cfg, hem, &DesignRatios::baseline(), fluid)
}

/// Natural modes for the design `ratios` (K_r scales the rubber, C_1 and C_b the
/// locked fluid stiffness).
pub fn modes_with_design(
    kind: ModelKind,
    cfg: &VehicleConfig,
    hem: &HemParams<f64>,
    ratios: &(impl Design<f64> + ?Sized),
    fluid: FluidTreatment,
) -> Result<Vec<Mode>, VehicleError> {
    let st = structure(kind, cfg, hem, ratios, fluid)?;
    let n = st.n;
    let (lam, phi) = generalized_eigen(&st.mass, &st.stiffness, n)?;
    let mut out = Vec::with_capacity(n);
    for (k, l) in lam.iter().enumerate() {
        let v: Vec<f64> = (0..n).map(|i| phi[i * n + k]).collect();
        let mv: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| st.mass[i * n + j] * v[j]).sum())
            .collect();
        let total: f64 = v.iter().zip(&mv).map(|(a, b)| a * b).sum();
        let mut part: Vec<(&'static str, f64)> = st
            .dof_names
            .iter()
            .zip(v.iter().zip(&mv))
            .map(|(name, (a, b))| (iso_name(name), a * b / total))
            .collect();
        part.sort_by(|a, b| b.1.total_cmp(&a.1));
        let description = dominant(&part);
        out.push(Mode {
            frequency_hz: l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
            description,
            participation: part,
        });
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(out)
}

/// A mode in words from its energy `shares` (largest first): the first entry
/// and any other of the first three with at least 15 %, `engine roll (about x)
/// 57 %, engine pitch (about y) 19 %`; `—` when there are none.
pub(crate) fn dominant<S: AsRef<str>>(shares: &[(S, f64)]) -> String {
    let words: Vec<String> = shares
        .iter()
        .take(3)
        .enumerate()
        .filter(|(i, (_, f))| *i == 0 || *f >= 0.15)
        .map(|(_, (name, f))| format!("{} {:.0} %", name.as_ref(), 100.0 * f))
        .collect();
    if words.is_empty() {
        "—".to_string()
    } else {
        words.join(", ")
    }
}

/// Eigenvalues `λ = ω²` and `M`-orthonormal eigenvectors (columns of an n×n
/// row-major matrix) of `K φ = λ M φ`.
fn generalized_eigen(m: &[f64], k: &[f64], n: usize) -> Result<(Vec<f64>, Vec<f64>), VehicleError> {
    // Cholesky M = L Lᵀ
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = m[i * n + j] - (0..j).map(|p| l[i * n + p] * l[j * n + p]).sum::<f64>();
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return Err(VehicleError::NotPositiveDefinite {
                        what: "mass matrix",
                    });
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    // Y = L⁻¹ K (column by column), A = L⁻¹ Yᵀ
    let fwd = |b: &mut [f64]| {
        for i in 0..n {
            let s: f64 = (0..i).map(|p| l[i * n + p] * b[p]).sum();
            b[i] = (b[i] - s) / l[i * n + i];
        }
    };
    let mut y = vec![0.0; n * n];
    for c in 0..n {
        let mut col: Vec<f64> = (0..n).map(|r| k[r * n + c]).collect();
        fwd(&mut col);
        for r in 0..n {
            y[r * n + c] = col[r];
        }
    }
    let mut a = vec![0.0; n * n];
    for c in 0..n {
        let mut col: Vec<f64> = (0..n).map(|r| y[c * n + r]).collect();
        fwd(&mut col);
        for r in 0..n {
            a[r * n + c] = col[r];
        }
    }
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (a[i * n + j] + a[j * n + i]);
            a[i * n + j] = s;
            a[j * n + i] = s;
        }
    }
    let (lam, v) = jacobi(a, n);
    // φ = L⁻ᵀ v
    let mut phi = vec![0.0; n * n];
    for c in 0..n {
        let mut b: Vec<f64> = (0..n).map(|r| v[r * n + c]).collect();
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|p| l[p * n + i] * b[p]).sum();
            b[i] = (b[i] - s) / l[i * n + i];
        }
        for r in 0..n {
            phi[r * n + c] = b[r];
        }
    }
    Ok((lam, phi))
}

/// Cyclic Jacobi eigenvalue iteration of a symmetric matrix.
fn jacobi(mut a: Vec<f64>, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    let scale: f64 = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i * n + j] * a[i * n + j])
            .sum::<f64>()
            .sqrt();
        if off <= 1e-15 * scale {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = a[p * n + q];
                if apq.abs() <= 1e-300 {
                    continue;
                }
                let theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for r in 0..n {
                    let (arp, arq) = (a[r * n + p], a[r * n + q]);
                    a[r * n + p] = c * arp - s * arq;
                    a[r * n + q] = s * arp + c * arq;
                }
                for r in 0..n {
                    let (apr, aqr) = (a[p * n + r], a[q * n + r]);
                    a[p * n + r] = c * apr - s * aqr;
                    a[q * n + r] = s * apr + c * aqr;
                }
                for r in 0..n {
                    let (vrp, vrq) = (v[r * n + p], v[r * n + q]);
                    v[r * n + p] = c * vrp - s * vrq;
                    v[r * n + q] = s * vrp + c * vrq;
                }
            }
        }
    }
    ((0..n).map(|i| a[i * n + i]).collect(), v)
}
