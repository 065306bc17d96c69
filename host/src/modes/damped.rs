//! Damped modes of models No. 1 and No. 2: the eigenvalues of the whole first-order
//! system — mechanics and the three mounts' fluid, `docs/model.md` §15 — linearized
//! about rest, with the decoupler locked or free (the two linear limits of eqs. (5)
//! and (8)).
//!
//! The Jacobian is the models' own analytic one at `y = 0`, without the states
//! that take no part in the motion (`dynamic_states`). It is balanced by the
//! state scales of the integrator's absolute tolerances (a similarity transform,
//! which leaves the eigenvalues as they are), its eigenvalues come from nalgebra's
//! real Schur form, and each eigenvector from two steps of inverse iteration with a
//! complex LU. A mode `λ = σ + iω_d` (ω_d > 0) has the natural frequency `|λ|/2π`,
//! the damped frequency `ω_d/2π` and the damping ratio `ζ = −σ/|λ|`; its energy
//! shares are those of the time-averaged energy of the real motion
//! `Re(φ e^{λt})`: `E(Re φ) + E(Im φ)` for the quadratic energy `E` of the model
//! (kinetic per coordinate, named in ISO 8855; the fluid of each mount).

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::Design;
use nalgebra::{Complex, DMatrix, DVector, Schur};
use serde::Serialize;

use crate::config::{Config, DecouplerKind};
use crate::error::HemoptError;
use crate::models::{self, ModelKind};
use crate::vehicle::dynamics::Dynamics;
use crate::vehicle::frame::iso_name;
use crate::vehicle::VehicleSystem;

/// Which linearization of the decoupler.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Linearization {
    /// Disc held at its seat (large amplitudes).
    DecouplerLocked,
    /// Disc floating freely (small amplitudes).
    DecouplerFree,
}

impl Linearization {
    /// Both, locked first.
    pub const BOTH: [Linearization; 2] =
        [Linearization::DecouplerLocked, Linearization::DecouplerFree];
    /// In words.
    pub fn label(self) -> &'static str {
        match self {
            Linearization::DecouplerLocked => "decoupler locked",
            Linearization::DecouplerFree => "decoupler free",
        }
    }
}

/// One damped mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DampedMode {
    /// Undamped natural frequency `|λ|/2π` (Hz).
    pub frequency_hz: f64,
    /// Damped frequency `Im λ/2π` (Hz).
    pub damped_frequency_hz: f64,
    /// Damping ratio `−Re λ/|λ|` (1).
    pub damping_ratio: f64,
    /// Share of the mode's energy in the mounts' fluid (1).
    pub fluid_energy_share: f64,
    /// The dominant coordinates and their shares of the kinetic energy, or,
    /// when the fluid holds most of the energy, the mounts and their shares of
    /// the fluid's.
    pub description: String,
    /// Share of the kinetic energy per coordinate, largest first (1).
    pub kinetic_shares: Vec<(String, f64)>,
    /// Share of the fluid's energy per mount, largest first (1).
    pub fluid_shares: Vec<(String, f64)>,
}

/// Modes slower than this are left out (Hz): with the decoupler locked the
/// closed fluid of each mount keeps a volume balance, a zero eigenvalue per
/// mount that no single state carries (so `dynamic_states` cannot take it
/// out); rounding splits the three into a spurious pair of millihertz. The
/// slowest physical mode, the body's heave, is above 1 Hz.
pub const MIN_FREQUENCY_HZ: f64 = 0.1;

/// Modes faster than this are left out (Hz): far above the 200 Hz band of the
/// objective, they are the fluid's own passages.
pub const MAX_FREQUENCY_HZ: f64 = 2000.0;

/// The damped modes of `kind` for `design`, by rising natural frequency.
pub fn damped_modes(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    lin: Linearization,
) -> Result<Vec<DampedMode>, HemoptError> {
    let c = cfg.edited(|c| {
        c.hem.decoupler = match lin {
            Linearization::DecouplerLocked => DecouplerKind::Locked,
            Linearization::DecouplerFree => DecouplerKind::Free,
        }
    })?;
    let profile = SpeedProfile::constant(c.run_up.rpm_start)?;
    let scenario = crate::scenario::Scenario::driven(&c, profile, 1.0)?;
    models::vehicle(&c, kind, design, &scenario, "--model", Linearize)
}

/// The damped modes of a vehicle model, as the registry builds it.
struct Linearize;

impl models::VehicleVisitor for Linearize {
    type Out = Vec<DampedMode>;
    fn visit<M, const N: usize>(
        self,
        model: &M,
        scales: &[f64; N],
    ) -> Result<Self::Out, HemoptError>
    where
        M: VehicleSystem + hemopt_core::ode::System<f64, N>,
    {
        modes_of(model, scales)
    }
}

fn numerical(message: impl Into<String>) -> HemoptError {
    HemoptError::Numerical {
        context: "damped modes".into(),
        message: message.into(),
    }
}

fn modes_of<M, const N: usize>(model: &M, scale: &[f64; N]) -> Result<Vec<DampedMode>, HemoptError>
where
    M: VehicleSystem + hemopt_core::ode::System<f64, N>,
{
    let y0 = [0.0; N];
    let mut jac = [[0.0; N]; N];
    let mut dfdt = [0.0; N];
    model.jacobian(0.0, &y0, &mut jac, &mut dfdt);
    let keep = dynamic_states(&jac);
    // Balanced: A_s = D⁻¹ A D with D = diag(scale), over the states kept.
    let entry = |r: usize, c: usize| -> f64 {
        let v = jac
            .get(r)
            .and_then(|row| row.get(c))
            .copied()
            .unwrap_or(0.0);
        v * scale.get(c).copied().unwrap_or(1.0) / scale.get(r).copied().unwrap_or(1.0)
    };
    let k = keep.len();
    let a = DMatrix::from_fn(k, k, |r, c| match (keep.get(r), keep.get(c)) {
        (Some(&i), Some(&j)) => entry(i, j),
        _ => 0.0,
    });
    if a.iter().any(|x| !x.is_finite()) {
        return Err(numerical("the linearized model is not finite"));
    }
    let schur = Schur::try_new(a.clone(), 1e-14, 100_000)
        .ok_or_else(|| numerical("the eigenvalue iteration did not converge"))?;
    let dynamics = model.dynamics();
    let mut out = Vec::new();
    for lambda in schur.complex_eigenvalues().iter() {
        let f_n = lambda.norm() / (2.0 * std::f64::consts::PI);
        if lambda.im <= 1e-9 * lambda.norm()
            || !(MIN_FREQUENCY_HZ..=MAX_FREQUENCY_HZ).contains(&f_n)
        {
            continue;
        }
        let phi_s = eigenvector(&a, *lambda)?;
        let (mut re, mut im) = (vec![0.0; N], vec![0.0; N]);
        for (x, &i) in phi_s.iter().zip(&keep) {
            let s = scale.get(i).copied().unwrap_or(1.0);
            if let (Some(r), Some(m)) = (re.get_mut(i), im.get_mut(i)) {
                *r = x.re * s;
                *m = x.im * s;
            }
        }
        out.push(describe(dynamics, &re, &im, *lambda));
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(out)
}

/// The states that take part in the dynamics: repeatedly leave out a state
/// whose row of `jac` is zero (it stays constant: the locked decoupler's flow)
/// or whose column is zero (nothing depends on it: the free decoupler's
/// position, a pure integral). Each left out adds an exact zero eigenvalue and
/// nothing else; kept, a cluster of them only blurs the Schur form near zero.
fn dynamic_states<const N: usize>(jac: &[[f64; N]; N]) -> Vec<usize> {
    let mut keep: Vec<usize> = (0..N).collect();
    loop {
        let at = |r: usize, c: usize| {
            jac.get(r)
                .and_then(|row| row.get(c))
                .copied()
                .unwrap_or(0.0)
        };
        let idle = keep.iter().position(|&i| {
            keep.iter().all(|&j| at(i, j) == 0.0) || keep.iter().all(|&j| at(j, i) == 0.0)
        });
        match idle {
            Some(p) => {
                keep.remove(p);
            }
            None => return keep,
        }
    }
}

/// The eigenvector of `a` for `lambda`, by inverse iteration from a fixed start.
fn eigenvector(
    a: &DMatrix<f64>,
    lambda: Complex<f64>,
) -> Result<DVector<Complex<f64>>, HemoptError> {
    let n = a.nrows();
    // A shift just off λ keeps the LU regular; its error decays as (shift/gap)².
    let shift = lambda * Complex::new(1.0 + 1e-10, 1e-10);
    let m = DMatrix::from_fn(n, n, |r, c| {
        let v = Complex::new(a[(r, c)], 0.0);
        if r == c {
            v - shift
        } else {
            v
        }
    });
    let lu = m.lu();
    let mut x = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        x = lu
            .solve(&x)
            .ok_or_else(|| numerical("a mode's eigenvector could not be solved for"))?;
        let norm = x.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(numerical("a mode's eigenvector is not finite"));
        }
        x.unscale_mut(norm);
    }
    Ok(x)
}

fn describe(d: &Dynamics, re: &[f64], im: &[f64], lambda: Complex<f64>) -> DampedMode {
    let n = d.st.n;
    let kinetic = |v: &[f64], k: usize| -> f64 {
        // ½ v_k (M v)_k: the coordinate's share of ½ vᵀ M v.
        let mv: f64 = (0..n)
            .map(|j| {
                d.st.mass.get(k * n + j).copied().unwrap_or(0.0)
                    * v.get(n + j).copied().unwrap_or(0.0)
            })
            .sum();
        0.5 * v.get(n + k).copied().unwrap_or(0.0) * mv
    };
    let mut kin: Vec<(String, f64)> =
        d.st.dof_names
            .iter()
            .enumerate()
            .map(|(k, name)| (iso_name(name).to_string(), kinetic(re, k) + kinetic(im, k)))
            .collect();
    let mut fl: Vec<(String, f64)> = Vec::new();
    for (i, (l, hem)) in d.st.links.iter().zip(&d.hems).enumerate() {
        if l.hydraulic {
            let e =
                hem.fluid_energy(&d.fluid_state(re, i)) + hem.fluid_energy(&d.fluid_state(im, i));
            fl.push((format!("fluid of mount {}", i + 1), e));
        }
    }
    let total = d.energy(re) + d.energy(im);
    let fluid: f64 = fl.iter().map(|(_, e)| e).sum();
    let fluid_share = if total > 0.0 { fluid / total } else { 0.0 };
    let normalize = |v: &mut Vec<(String, f64)>| {
        let sum: f64 = v.iter().map(|(_, e)| e).sum();
        for s in v.iter_mut() {
            s.1 = if sum > 0.0 { s.1 / sum } else { 0.0 };
        }
        v.sort_by(|a, b| b.1.total_cmp(&a.1));
    };
    normalize(&mut kin);
    normalize(&mut fl);
    // A mode whose energy is mostly in the fluid is named by its mounts, the
    // others by their coordinates.
    let named = if fluid_share > 0.5 { &fl } else { &kin };
    let norm = lambda.norm();
    DampedMode {
        frequency_hz: norm / (2.0 * std::f64::consts::PI),
        damped_frequency_hz: lambda.im / (2.0 * std::f64::consts::PI),
        damping_ratio: -lambda.re / norm,
        fluid_energy_share: fluid_share,
        description: super::dominant(named),
        kinetic_shares: kin,
        fluid_shares: fl,
    }
}
