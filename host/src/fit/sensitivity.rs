//! The derivatives of a point's residuals (F1) in the fitted log-ratios `θ`,
//! from the parameter sensitivities of its periodic orbit (`docs/model.md`,
//! (F5)).
//!
//! One pass over the orbit (its recorded steps replayed) carries the seven
//! columns of `Φ(t) = ∂s(t)/∂s(0)` and one column `Z_j(t) = ∂s(t)/∂θ_j` per
//! parameter from `Z_j(0) = 0`, forced by `∂ṡ/∂θ_j` (`hemopt_core::ode`'s
//! variational columns, exact to the method's order). The orbit's own
//! sensitivity starts at `S_j(0) = (I − M)⁻¹ Z_j(T)` (`M = Φ(T)`), and
//! `S_j(t) = Φ(t) S_j(0) + Z_j(t)`, so the first harmonic of the transmitted
//! force moves by
//!
//! ```text
//! ∂K'_j = (2/(nX)) Σ_k sin ωt_k (∂F_T/∂s·S_j(t_k) + ∂F_T/∂θ_j),   K'' likewise with cos,
//! ```
//!
//! accumulated over the samples as `A·S_j(0) + B_j` without keeping `Φ(t_k)`.
//! `∂ṡ/∂θ_j` is the core's analytic `HemParams::fluid_log_partial`;
//! `∂J/∂θ_j` and `∂F_T/∂θ_j` are forward differences in `θ_j` (step [`EPS`]):
//! the mount's equations are smooth in their parameters, and the difference of
//! two evaluations at one state carries no integration error.

use std::cell::RefCell;

use hemopt_core::hem::{HemParams, Shaker, HEM_STATES};
use hemopt_core::ode::{ColumnForcing, System};
use hemopt_core::periodic::{periodic_start, PeriodObserver, Shooter};
use hemopt_core::OdeError;

use crate::dynstiff::{rig, CycleState, DynStiffPoint, DynStiffSettings, Orbit};

const N: usize = HEM_STATES;

/// Step of the forward differences in `θ` (a relative change of 10⁻⁷ of the
/// parameter): truncation and rounding both near 10⁻⁸ relative.
pub const EPS: f64 = 1e-7;

/// The mount at `θ_j + ε` for each fitted parameter, and whether the fluid's
/// equations depend on it (K_r and C_r enter the forces only).
pub struct Perturbed {
    /// The shakers of the perturbed mounts.
    pub shakers: Vec<Shaker<f64>>,
    /// Whether `ṡ` depends on the parameter.
    pub in_fluid: Vec<bool>,
    /// The step in `θ_j` of each (`EPS`, or `−EPS` where `+EPS` leaves the
    /// parameter's allowed range).
    pub eps: Vec<f64>,
    /// The index of each in `[hem]`'s values.
    pub index: Vec<usize>,
}

/// `∂ṡ/∂θ_j` (analytic) and `∂J/∂θ_j` (differences, all parameters at once
/// for one state: the columns ask one at a time, for the same state).
struct Forcing<'a> {
    base: &'a Shaker<f64>,
    p: &'a Perturbed,
    jac: RefCell<Cache<[[f64; N]; N]>>,
}

struct Cache<T> {
    at: Option<(f64, CycleState)>,
    values: Vec<T>,
}

impl Forcing<'_> {
    fn jac_at(&self, t: f64, y: &CycleState, j0: &[[f64; N]; N]) {
        let mut c = self.jac.borrow_mut();
        if c.at == Some((t, *y)) {
            return;
        }
        c.values.clear();
        let mut dfdt = [0.0; N];
        for ((sh, &dep), &e) in self.p.shakers.iter().zip(&self.p.in_fluid).zip(&self.p.eps) {
            let mut j = [[0.0; N]; N];
            if dep && sh.jacobian(t, y, &mut j, &mut dfdt) {
                for (jr, j0r) in j.iter_mut().zip(j0) {
                    for (x, &b) in jr.iter_mut().zip(j0r) {
                        *x = (*x - b) / e;
                    }
                }
            } else {
                j = [[0.0; N]; N];
            }
            c.values.push(j);
        }
        c.at = Some((t, *y));
    }
}

impl ColumnForcing<f64, N> for Forcing<'_> {
    fn forcing(&self, column: usize, t: f64, y: &CycleState, out: &mut [f64; N]) -> bool {
        let Some(j) = column.checked_sub(N) else {
            return false;
        };
        let (Some(true), Some(&index)) = (self.p.in_fluid.get(j).copied(), self.p.index.get(j))
        else {
            return false;
        };
        let (_, v) = self.base.input(t);
        self.base.hem.fluid_log_partial(y, v, index, out)
    }

    fn jacobian_partial(
        &self,
        column: usize,
        t: f64,
        y: &CycleState,
        j0: &[[f64; N]; N],
        out: &mut [[f64; N]; N],
    ) -> bool {
        let Some(j) = column.checked_sub(N) else {
            return false;
        };
        if !self.p.in_fluid.get(j).copied().unwrap_or(false) {
            return false;
        }
        self.jac_at(t, y, j0);
        match self.jac.borrow().values.get(j) {
            Some(v) => {
                *out = *v;
                true
            }
            None => false,
        }
    }
}

/// The sums of the harmonic's derivatives over one pass.
struct Sums<'a> {
    base: &'a Shaker<f64>,
    p: &'a Perturbed,
    /// `∂F_T/∂s` at each sample (index k − 1).
    dfds: Vec<[f64; N]>,
    /// `Σ (sin, cos)·∂F_T/∂s·Φ(t_k)` per column of Φ.
    a: [(f64, f64); N],
    /// `Σ (sin, cos)·(∂F_T/∂s·Z_j(t_k) + ∂F_T/∂θ_j)` per parameter.
    b: Vec<(f64, f64)>,
}

impl PeriodObserver<f64, N> for Sums<'_> {
    fn state(&mut self, k: usize, t: f64, y: &CycleState) {
        let (x, v) = self.base.input(t);
        let f0 = self.base.hem.transmitted_force(y, x, v);
        let (s, c) = (self.base.omega * t).sin_cos();
        for ((bj, sh), &e) in self.b.iter_mut().zip(&self.p.shakers).zip(&self.p.eps) {
            let d = (sh.hem.transmitted_force(y, x, v) - f0) / e;
            bj.0 += s * d;
            bj.1 += c * d;
        }
        if let Some(slot) = self.dfds.get_mut(k.wrapping_sub(1)) {
            *slot = self.base.hem.transmitted_force_partials(y);
        }
    }
    fn column(&mut self, k: usize, j: usize, z: &CycleState) {
        let Some(g) = self.dfds.get(k.wrapping_sub(1)) else {
            return;
        };
        let d: f64 = g.iter().zip(z).map(|(a, b)| a * b).sum();
        let t = k as f64 / self.dfds.len() as f64 * 2.0 * std::f64::consts::PI;
        let (s, c) = t.sin_cos();
        let slot = if j < N {
            self.a.get_mut(j)
        } else {
            self.b.get_mut(j - N)
        };
        if let Some(slot) = slot {
            slot.0 += s * d;
            slot.1 += c * d;
        }
    }
}

/// `∂K'/∂θ_j` and `∂K''/∂θ_j` (N/m) at the point `p` of `hem` on its orbit
/// `orbit`, for the perturbed mounts `perturbed`.
pub fn harmonic_derivatives(
    hem: &HemParams<f64>,
    perturbed: &Perturbed,
    amplitude_m: f64,
    p: &DynStiffPoint,
    orbit: &Orbit,
    settings: &DynStiffSettings,
) -> Result<Vec<(f64, f64)>, OdeError> {
    let (shaker, mut integ, shooting) = rig(hem, amplitude_m, p.frequency_hz, settings)?;
    let period = 1.0 / p.frequency_hz;
    let n = perturbed.shakers.len();
    let mut buf = vec![0.0; orbit.steps.len().max(1)];
    let mut sh = Shooter::new(shooting, &mut buf);
    if !sh.grid_mut().load(&orbit.steps) {
        return Err(OdeError::InvalidSpan);
    }
    let forcing = Forcing {
        base: &shaker,
        p: perturbed,
        jac: RefCell::new(Cache {
            at: None,
            values: Vec::with_capacity(n),
        }),
    };
    let mut cols = vec![[0.0; N]; N + n];
    for (k, c) in cols.iter_mut().enumerate().take(N) {
        c[k] = 1.0;
    }
    let mut sums = Sums {
        base: &shaker,
        p: perturbed,
        dfds: vec![[0.0; N]; shooting.samples],
        a: [(0.0, 0.0); N],
        b: vec![(0.0, 0.0); n],
    };
    sh.columns(
        &mut integ,
        &shaker,
        period,
        &orbit.state,
        &forcing,
        &mut cols,
        &mut sums,
    )
    .map_err(|e| match e {
        hemopt_core::periodic::NoOrbit::Integration(e) => e,
        _ => OdeError::InvalidSpan,
    })?;
    let mut m = [[0.0; N]; N];
    for (j, c) in cols.iter().enumerate().take(N) {
        for (i, &v) in c.iter().enumerate() {
            m[i][j] = v;
        }
    }
    let w = shooting.weights(&orbit.state, &orbit.state);
    let scale = 2.0 / (shooting.samples as f64 * amplitude_m);
    let mut out = Vec::with_capacity(n);
    for (j, bj) in sums.b.iter().enumerate() {
        let z_end = cols.get(N + j).copied().unwrap_or([0.0; N]);
        let s0 = periodic_start(&m, &z_end, &w).ok_or(OdeError::InvalidSpan)?;
        let (mut ds, mut dc) = *bj;
        for (a, &x) in sums.a.iter().zip(&s0) {
            ds += a.0 * x;
            dc += a.1 * x;
        }
        out.push((scale * ds, scale * dc));
    }
    Ok(out)
}
