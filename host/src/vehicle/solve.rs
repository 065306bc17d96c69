//! The Rosenbrock linear algebra of models No. 1 and No. 2: the analytic Jacobian
//! (constant mechanical part, exact gyroscopic block, each mount's fluid through the
//! core's analytic partials of eqs. (1)–(9)) and the structured solve of
//! `W = I − γJ` as a [`LinearSolve`] for the core's Rosenbrock engine.
//!
//! Instead of a dense LU of all 33 or 47 states:
//!
//! - `q`-rows: `x_q = b_q + γ x_v`;
//! - fluid rows of mount `i`: `(I − γ ∂ṡ/∂s) x_s = b_s + γ (∂ṡ/∂ẋ_e)(w_i·x_v)`,
//!   solved along the mount's sparsity by the core's `FluidBlock`;
//! - `v`-rows: the Schur complement
//!   `(I − γ J_vv − γ² A_q − γ² Σ_i u_i w_iᵀ) x_v = b_v + γ A_q b_q + γ Σ_i G_i z_i`,
//!   with `u_i = G_i (I − γ ∂ṡ/∂s)⁻¹ ∂ṡ/∂ẋ_e` and `G_i = ∂v̇/∂s_i` of rank two (the
//!   fluid acts only through `F_u` and `F_T`): a dense 8×8 (model No. 1) or 5×5
//!   (No. 2) solve after the coordinates no mount acts on are eliminated
//!   (`schur.rs`).
//!
//! `∂f/∂t` is exact: only the excitation, the road and a moving base depend on
//! time.

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

use hemopt_core::error::OdeError;
use hemopt_core::hem::{FluidBlock, FluidPartials, HEM_STATES};
use hemopt_core::ode::{LinearSolve, Rosenbrock, RosenbrockMethod, StepMode, System, Tolerances};

use super::algebra::{dot, mat3_vec, skew};
use super::dynamics::Dynamics;
use super::schur::{Partition, SchurFactor, MAX_DOF};
use super::MOUNTS;

/// A model built on [`Dynamics`]: what the structured solve needs of it.
pub trait VehicleSystem {
    /// The shared first-order system.
    fn dynamics(&self) -> &Dynamics;
}

/// The Jacobian of every mount's fluid at one state.
#[derive(Debug, Clone, Copy, Default)]
struct FluidBlocks {
    hydraulic: [bool; MOUNTS],
    partials: [FluidPartials<f64>; MOUNTS],
}

impl Dynamics {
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

    /// The core's analytic partials of every hydraulic mount at `y`.
    fn fluid_blocks(&self, y: &[f64]) -> FluidBlocks {
        let n = self.st.n;
        let mut out = FluidBlocks::default();
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if !l.hydraulic {
                continue;
            }
            let s = self.fluid_state(y, i);
            let xe_dot = dot(&l.w, &y[n..2 * n]);
            let mut ds = [0.0; HEM_STATES];
            out.hydraulic[i] = true;
            let jp = &mut out.partials[i];
            let hem = &self.hems[i];
            hem.fluid_derivatives_and_partials(&s, xe_dot, &mut ds, jp);
            jp.transmitted = hem.transmitted_force_partials(&s);
        }
        out
    }

    /// The dense analytic Jacobian (row = equation): the constant linear part, the
    /// gyroscopic block and the mounts' fluid partials.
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
        let blocks = self.fluid_blocks(y);
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if !blocks.hydraulic[i] {
                continue;
            }
            let o = 2 * n + i * HEM_STATES;
            let fj = &blocks.partials[i];
            let fl = &self.fl[i];
            for j in 0..HEM_STATES {
                for k in 0..HEM_STATES {
                    jac[o + k][o + j] = fj.ds_ds[k][j];
                }
                for r in 0..n {
                    jac[n + r][o + j] =
                        fl.g_upper[r] * fj.upper[j] + fl.g_base[r] * fj.transmitted[j];
                }
            }
            for k in 0..HEM_STATES {
                for c in 0..n {
                    jac[o + k][n + c] = fj.ds_dv[k] * l.w[c];
                }
            }
        }
    }

    /// `∂f/∂t`: only the excitation, the road and the base's motion depend on time
    /// explicitly.
    pub fn time_derivative(&self, t: f64, out: &mut [f64]) {
        out.fill(0.0);
        let n = self.st.n;
        let (_, df) = self.forcing.eval_with_rate(&self.profile.phase(t));
        for r in 0..n {
            out[n + r] = dot(&self.ext_gain[r * 6..(r + 1) * 6], &df);
        }
        self.add_road(t, true, out);
        self.add_base(t, true, out);
    }
}

/// Block factorization of `W = I − γ J`: the three fluid blocks `I − γ ∂ṡ/∂s` and
/// the mechanical Schur complement, with the Jacobian pieces they came from.
#[derive(Debug, Clone, Copy, Default)]
pub struct VehicleSolve {
    gamma: f64,
    gyro: [[f64; 3]; 3],
    blocks: FluidBlocks,
    b: [FluidBlock<f64>; MOUNTS],
    c: [[f64; HEM_STATES]; MOUNTS],
    /// The model's leaves, found at the first factorization after a restart.
    part: Option<Partition>,
    mv: SchurFactor,
}

impl<M: VehicleSystem + System<f64, N>, const N: usize> LinearSolve<f64, N, M> for VehicleSolve {
    fn jacobian(
        &mut self,
        sys: &M,
        t: f64,
        y: &[f64; N],
        dfdt: &mut [f64; N],
    ) -> Result<(), OdeError> {
        let d = sys.dynamics();
        self.gyro = d.gyro_jacobian(y);
        self.blocks = d.fluid_blocks(y);
        d.time_derivative(t, dfdt);
        Ok(())
    }

    fn restart(&mut self) {
        self.part = None;
    }

    fn factor(&mut self, sys: &M, gamma: f64) -> bool {
        let d = sys.dynamics();
        let n = d.st.n;
        self.gamma = gamma;
        let g2 = gamma * gamma;
        // Mv = I − γ J_vv − γ² A_q − γ² Σ u_i w_iᵀ (its leading n×n block)
        let mut mv = [[0.0; MAX_DOF]; MAX_DOF];
        for (r, row) in mv.iter_mut().enumerate() {
            row[r] = 1.0;
        }
        for r in 0..n {
            for c in 0..n {
                mv[r][c] -= gamma * d.a_v[r * n + c] + g2 * d.a_q[r * n + c];
            }
        }
        for a in 0..3 {
            for b in 0..3 {
                mv[3 + a][3 + b] -= gamma * self.gyro[a][b];
            }
        }
        for (i, l) in d.st.links.iter().enumerate().take(MOUNTS) {
            if !self.blocks.hydraulic[i] {
                continue;
            }
            let fj = &self.blocks.partials[i];
            let Some(b) = FluidBlock::factor(&fj.ds_ds, gamma) else {
                return false;
            };
            let mut c = fj.ds_dv;
            b.solve(&mut c);
            let cu = dot(&fj.upper, &c);
            let ct = dot(&fj.transmitted, &c);
            let fl = &d.fl[i];
            for r in 0..n {
                let u = fl.g_upper[r] * cu + fl.g_base[r] * ct;
                if u != 0.0 {
                    for (cc, wc) in l.w.iter().enumerate() {
                        mv[r][cc] -= g2 * u * wc;
                    }
                }
            }
            self.b[i] = b;
            self.c[i] = c;
        }
        let part = *self.part.get_or_insert_with(|| Partition::of(d));
        self.mv.factor(part, &mv)
    }

    fn solve(&self, sys: &M, b: &mut [f64; N]) {
        let d = sys.dynamics();
        let n = d.st.n;
        let gamma = self.gamma;
        let mut z = [[0.0; HEM_STATES]; MOUNTS];
        let mut rv = [0.0; MAX_DOF];
        for r in 0..n {
            rv[r] = b[n + r] + gamma * dot(&d.a_q[r * n..(r + 1) * n], &b[..n]);
        }
        for i in 0..MOUNTS {
            if !self.blocks.hydraulic[i] {
                continue;
            }
            let o = 2 * n + i * HEM_STATES;
            z[i].copy_from_slice(&b[o..o + HEM_STATES]);
            self.b[i].solve(&mut z[i]);
            let fj = &self.blocks.partials[i];
            let zu = dot(&fj.upper, &z[i]);
            let zt = dot(&fj.transmitted, &z[i]);
            let fl = &d.fl[i];
            for r in 0..n {
                rv[r] += gamma * (fl.g_upper[r] * zu + fl.g_base[r] * zt);
            }
        }
        self.mv.solve(&mut rv);
        b[n..2 * n].copy_from_slice(&rv[..n]);
        for (br, vr) in b[..n].iter_mut().zip(&rv) {
            *br += gamma * vr;
        }
        for (i, l) in d.st.links.iter().enumerate().take(MOUNTS) {
            if !self.blocks.hydraulic[i] {
                continue;
            }
            let o = 2 * n + i * HEM_STATES;
            let wx = gamma * dot(&l.w, &rv[..n]);
            for k in 0..HEM_STATES {
                b[o + k] = z[i][k] + wx * self.c[i][k];
            }
        }
    }
}

/// An error-controlled Rosenbrock `method` for a vehicle model of `N` states,
/// solving through [`VehicleSolve`].
pub fn rosenbrock<const N: usize>(
    method: RosenbrockMethod,
    tol: Tolerances<f64, N>,
) -> Rosenbrock<f64, N, VehicleSolve> {
    Rosenbrock::new(method, StepMode::Adaptive(tol), VehicleSolve::default())
}
