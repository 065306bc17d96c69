//! The switchable mount: a second inertia track in parallel with the first, closed
//! or opened by a valve with a first-order lag (`docs/model.md` §22, eqs. (S1)–(S5)).
//!
//! The track's two states follow the mount's seven: `[Q_s, u]` (indices [`Q_S`],
//! [`U_V`]): `Q_s` (m³/s) is the flow from the upper into the lower chamber through
//! the second track, `u ∈ [0, 1]` the valve's relative opening.
//!
//! - (S1) `u̇ = (c − u)/τ_v`, `c` the valve command clamped to `[0, 1]`;
//! - (S2) `R_v(u) = R_v0/max(u, u_min)²` for `u > 0`: an orifice whose area is `u`
//!   times the open port's, linearized; `u ≤ 0` is the sealed valve;
//! - (S3) `I_s Q̇_s = P_1 − P_2 − (R_s + R_v(u)) Q_s` while open, `Q̇_s = 0` sealed;
//! - (S4) eqs. (2) and (3) gain `−Q_s/C_1` and `+Q_s/C_2` while open;
//! - (S5) the forces of eqs. (7) and (9) are the paper's: the track is a passage in
//!   the partition, as the first one.
//!
//! With the valve sealed (`u = 0`, command 0) nothing here writes into the mount's
//! derivatives and `u` stays 0: the mount is exactly the paper's. [`TrackBorder`]
//! solves a Rosenbrock matrix bordered by the track's two rows and columns
//! through the solve of the matrix without them (the mount's [`FluidBlock`]
//! (super::FluidBlock), or a whole model's), by the Sherman–Morrison formula.

use super::{HemParamSpec, HemParams, HEM_STATES, P_1, P_2};
use crate::error::ParamError;
use crate::real::Real;

/// Number of states of the second track.
pub const TRACK_STATES: usize = 2;
/// Index of the second track's flow `Q_s` (m³/s) among the track's states.
pub const Q_S: usize = 0;
/// Index of the valve's relative opening `u` among the track's states.
pub const U_V: usize = 1;
/// Names of the track's states.
pub const TRACK_STATE_NAMES: [&str; TRACK_STATES] = ["q_s", "u_v"];

/// The opening below which the valve's resistance (S2) is held at `R_v0/u_min²`:
/// its reciprocal squared stays finite in `f32`, and at the baseline the branch's
/// relaxation time `I_s u²/R_v0` is then below a picosecond.
pub const VALVE_OPENING_MIN: f64 = 1e-6;

/// The valve is open at the opening `u`: `u > 0` (NaN: sealed).
fn is_open<R: Real>(u: R) -> bool {
    u.partial_cmp(&R::ZERO) == Some(core::cmp::Ordering::Greater)
}

/// Raw parameters of the second track and its valve (SI units); validate them
/// with [`Track::new`] against [`TRACK_PARAMETERS`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackRaw<R: Real> {
    /// Inertance of the second track `I_s` (kg/m⁴).
    pub i_s: R,
    /// Laminar resistance of the second track `R_s` (N·s/m⁵).
    pub r_s: R,
    /// Resistance of the fully open valve `R_v0` (N·s/m⁵).
    pub r_v: R,
    /// Time constant of the valve's opening `τ_v` (s).
    pub tau_v: R,
}

/// Number of real-valued track parameters.
pub const TRACK_VALUES: usize = 4;

/// The track's parameters, in the order of [`TrackRaw::values`].
pub const TRACK_PARAMETERS: [HemParamSpec; TRACK_VALUES] = [
    HemParamSpec {
        name: "i_s",
        path: "switch.i_s",
        symbol: "I_s",
        unit: "kg/m⁴",
        min: 0.0,
        min_exclusive: true,
        max: 1e12,
        default: 1.745e6,
        meaning: "Second (switched) track inertance",
        source: "choice: 0.25·I_i, a short wide track",
    },
    HemParamSpec {
        name: "r_s",
        path: "switch.r_s",
        symbol: "R_s",
        unit: "N·s/m⁵",
        min: 0.0,
        min_exclusive: false,
        max: 1e14,
        default: 2.96e7,
        meaning: "Second track laminar resistance",
        source: "choice: 0.1·R_i, a short wide track",
    },
    HemParamSpec {
        name: "r_v",
        path: "switch.r_v",
        symbol: "R_v0",
        unit: "N·s/m⁵",
        min: 0.0,
        min_exclusive: true,
        max: 1e14,
        default: 3.4e6,
        meaning: "Resistance of the fully open valve",
        source: "estimate: linearized orifice, 12 mm port, C_d 0.7",
    },
    HemParamSpec {
        name: "tau_v",
        path: "switch.tau_v",
        symbol: "τ_v",
        unit: "s",
        min: 0.0,
        min_exclusive: true,
        max: 10.0,
        default: 0.03,
        meaning: "Time constant of the valve's opening",
        source: "estimate: solenoid valve, 10–50 ms",
    },
];

impl<R: Real> TrackRaw<R> {
    /// The built-in second track (the `default` of each [`TRACK_PARAMETERS`]).
    pub fn baseline() -> Self {
        let [i_s, r_s, r_v, tau_v] = TRACK_PARAMETERS.map(|p| R::of(p.default));
        TrackRaw {
            i_s,
            r_s,
            r_v,
            tau_v,
        }
    }

    /// The values in the order of [`TRACK_PARAMETERS`].
    pub fn values(&self) -> [R; TRACK_VALUES] {
        [self.i_s, self.r_s, self.r_v, self.tau_v]
    }
}

/// The validated second track and valve: a `Track` that exists is valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track<R: Real> {
    raw: TrackRaw<R>,
}

/// Partial derivatives of (S1), (S3) and (S4) at one state (`open`: the valve is
/// not sealed; sealed, every entry but `du_du` is zero).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackPartials<R: Real> {
    /// The valve is open (`u > 0`).
    pub open: bool,
    /// `∂Q̇_s/∂P_1 = −∂Q̇_s/∂P_2 = 1/I_s`.
    pub dq_dp: R,
    /// `∂Q̇_s/∂Q_s = −(R_s + R_v(u))/I_s`.
    pub dq_dq: R,
    /// `∂Q̇_s/∂u = 2 R_v(u) Q_s/(u I_s)` (zero where (S2) is held at `u_min`).
    pub dq_du: R,
    /// `∂u̇/∂u = −1/τ_v`.
    pub du_du: R,
    /// `∂Ṗ_1/∂Q_s = −1/C_1`.
    pub dp1_dq: R,
    /// `∂Ṗ_2/∂Q_s = 1/C_2`.
    pub dp2_dq: R,
}

impl<R: Real> Track<R> {
    /// Validate raw values; the error names the first offending field
    /// (`switch.<field>`) and its allowed range.
    pub fn new(raw: TrackRaw<R>) -> Result<Self, ParamError> {
        for (spec, v) in TRACK_PARAMETERS.iter().zip(raw.values()) {
            spec.check(v.to_f64())?;
        }
        Ok(Track { raw })
    }

    /// The validated values.
    pub fn raw(&self) -> &TrackRaw<R> {
        &self.raw
    }

    /// The valve command clamped to `[0, 1]` (NaN: closed).
    pub fn command(c: R) -> R {
        R::clamp_to(c, R::ZERO, R::ONE)
    }

    /// The valve's resistance (S2) at an open valve `u > 0`, and whether the
    /// opening is above `u_min` (where `R_v` depends on `u`).
    fn valve_resistance(&self, u: R) -> (R, bool) {
        let u_min = R::of(VALVE_OPENING_MIN);
        let above = u > u_min;
        let ue = if above { u } else { u_min };
        (self.raw.r_v / (ue * ue), above)
    }

    /// Time derivatives of the track's states, (S1) and (S3), at the mount's fluid
    /// state `s`, the track's state `q` and the valve command `c`; (S4) is added to
    /// the mount's derivatives `ds` (eqs. (2), (3)) while the valve is open.
    pub fn derivatives(
        &self,
        hem: &HemParams<R>,
        s: &[R; HEM_STATES],
        q: &[R; TRACK_STATES],
        c: R,
        ds: &mut [R; HEM_STATES],
    ) -> [R; TRACK_STATES] {
        let p = &self.raw;
        let [q_s, u] = *q;
        let du = (Self::command(c) - u) / p.tau_v;
        if is_open(u) {
            let [_, p_1, p_2, ..] = *s;
            let (r_v, _) = self.valve_resistance(u);
            let dq_s = (p_1 - p_2 - (p.r_s + r_v) * q_s) / p.i_s;
            let raw = hem.raw();
            if let Some(d) = ds.get_mut(P_1) {
                *d -= q_s / raw.c_1;
            }
            if let Some(d) = ds.get_mut(P_2) {
                *d += q_s / raw.c_2;
            }
            [dq_s, du]
        } else {
            [R::ZERO, du]
        }
    }

    /// The partial derivatives of (S1), (S3) and (S4) at the track's state `q`.
    pub fn partials(&self, hem: &HemParams<R>, q: &[R; TRACK_STATES]) -> TrackPartials<R> {
        let p = &self.raw;
        let [q_s, u] = *q;
        let du_du = -R::ONE / p.tau_v;
        if !is_open(u) {
            return TrackPartials {
                du_du,
                ..TrackPartials::default()
            };
        }
        let (r_v, above) = self.valve_resistance(u);
        let raw = hem.raw();
        TrackPartials {
            open: true,
            dq_dp: R::ONE / p.i_s,
            dq_dq: -(p.r_s + r_v) / p.i_s,
            dq_du: if above {
                R::of(2.0) * r_v * q_s / (u * p.i_s)
            } else {
                R::ZERO
            },
            du_du,
            dp1_dq: -R::ONE / raw.c_1,
            dp2_dq: R::ONE / raw.c_2,
        }
    }

    /// Energy of the fluid in the second track (J), `½ I_s Q_s²`, to add to the
    /// mount's [`HemParams::fluid_energy`].
    pub fn energy(&self, q: &[R; TRACK_STATES]) -> R {
        let [q_s, _] = *q;
        R::of(0.5) * self.raw.i_s * q_s * q_s
    }

    /// Absolute tolerances of the track's states: the mount's flow scale for
    /// `Q_s` (the inertia track's entry of `fluid_atol`) and `frac` for `u`.
    pub fn atol(&self, fluid_atol: &[R; HEM_STATES], frac: R) -> [R; TRACK_STATES] {
        let flow = fluid_atol.get(super::Q_I).copied().unwrap_or(frac);
        [flow, frac]
    }
}

/// The factors of a Rosenbrock matrix `W = I − γJ` over `[y, Q_s, u]` bordered by
/// the second track, given a solve of the matrix `M` over `y` alone: the rows of
/// `y` couple to `Q_s` through `P_1` and `P_2` only (S4), the row of `Q_s` to `y`
/// through `P_1 − P_2` only (S3), and the row of `u` to nothing else (S1). With
/// `col = ∂ẏ/∂Q_s` and `w = e_P1 − e_P2`, eliminating `Q_s` leaves
/// `(M − γβ·col·wᵀ) x = …`, a rank-one change of `M`, solved by the
/// Sherman–Morrison formula from one solve by `M` per right-hand side and one at
/// factoring (`z = M⁻¹ col`). Sealed, the border is the identity and `y` is
/// solved by `M` alone, bit for bit as without the track.
///
/// `N` is the size of `y`; `p1`, `p2` the indices of `P_1`, `P_2` in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackBorder<R: Real, const N: usize> {
    open: bool,
    p1: usize,
    p2: usize,
    /// `γ`, `1/(1 + γ/τ_v)`, `γ ∂Q̇_s/∂u`.
    g: R,
    inv_uu: R,
    g_qu: R,
    /// `1/(1 − γ ∂Q̇_s/∂Q_s)` and `β = γ (1/I_s)` times it.
    inv_ss: R,
    beta: R,
    /// `z = M⁻¹ col`, `w·z`, and `1/(1 − γβ w·z)`.
    z: [R; N],
    wz: R,
    inv_sigma: R,
}

impl<R: Real, const N: usize> Default for TrackBorder<R, N> {
    fn default() -> Self {
        TrackBorder {
            open: false,
            p1: 0,
            p2: 0,
            g: R::ZERO,
            inv_uu: R::ONE,
            g_qu: R::ZERO,
            inv_ss: R::ONE,
            beta: R::ZERO,
            z: [R::ZERO; N],
            wz: R::ZERO,
            inv_sigma: R::ONE,
        }
    }
}

impl<R: Real, const N: usize> TrackBorder<R, N> {
    /// Factor the border for the track's partials `tp` at `γ = g`, with `P_1`,
    /// `P_2` at `p1`, `p2` of `y`; `solve_m` solves by `M` (factored already).
    /// `None` when a pivot is zero or not finite.
    pub fn factor(
        tp: &TrackPartials<R>,
        g: R,
        p1: usize,
        p2: usize,
        solve_m: impl FnOnce(&mut [R; N]),
    ) -> Option<Self> {
        let one = R::ONE;
        let a_uu = one - g * tp.du_du;
        let inv_uu = one / a_uu;
        let mut b = TrackBorder {
            p1,
            p2,
            g,
            inv_uu,
            ..Self::default()
        };
        if !tp.open {
            return super::regular_pivots([a_uu], [inv_uu]).then_some(b);
        }
        let a_ss = one - g * tp.dq_dq;
        let inv_ss = one / a_ss;
        let mut z = [R::ZERO; N];
        if let Some(v) = z.get_mut(p1) {
            *v = tp.dp1_dq;
        }
        if let Some(v) = z.get_mut(p2) {
            *v = tp.dp2_dq;
        }
        solve_m(&mut z);
        let beta = g * tp.dq_dp * inv_ss;
        let wz = b.w(&z);
        let sigma = one - g * beta * wz;
        let inv_sigma = one / sigma;
        if !super::regular_pivots([a_uu, a_ss, sigma], [inv_uu, inv_ss, inv_sigma]) {
            return None;
        }
        b.open = true;
        b.g_qu = g * tp.dq_du;
        b.inv_ss = inv_ss;
        b.beta = beta;
        b.z = z;
        b.wz = wz;
        b.inv_sigma = inv_sigma;
        Some(b)
    }

    /// `P_1 − P_2` of `x`.
    fn w(&self, x: &[R; N]) -> R {
        let at = |i: usize| x.get(i).copied().unwrap_or(R::ZERO);
        at(self.p1) - at(self.p2)
    }

    /// Solve `W x = b` in place: `y` (the first `N` rows) and the track's `t`;
    /// `solve_m` solves by `M`.
    pub fn solve(
        &self,
        y: &mut [R; N],
        t: &mut [R; TRACK_STATES],
        solve_m: impl FnOnce(&mut [R; N]),
    ) {
        let [b_q, b_u] = *t;
        let x_u = b_u * self.inv_uu;
        solve_m(y);
        if !self.open {
            *t = [b_q, x_u];
            return;
        }
        // Q_s row: a_ss x_q = b_q + γ ∂Q̇_s/∂u x_u + γ/I_s (x_P1 − x_P2)
        let alpha = (b_q + self.g_qu * x_u) * self.inv_ss;
        let wy = self.w(y);
        let k = self.g * (alpha + self.beta * wy) * self.inv_sigma;
        for (v, &z) in y.iter_mut().zip(self.z.iter()) {
            *v += k * z;
        }
        let x_q = alpha + self.beta * (wy + k * self.wz);
        *t = [x_q, x_u];
    }
}

/// The switchable mount's block of a Rosenbrock matrix over `[s, Q_s, u]`: the
/// paper mount's [`FluidBlock`](super::FluidBlock) bordered by the track
/// ([`TrackBorder`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwitchableBlock<R: Real> {
    block: super::FluidBlock<R>,
    border: TrackBorder<R, HEM_STATES>,
}

impl<R: Real> SwitchableBlock<R> {
    /// Factor `I − γJ` for the mount's partials `d` (as
    /// [`FluidBlock::factor`](super::FluidBlock::factor)) and the track's `tp`;
    /// `None` when singular or not finite.
    pub fn factor(d: &[[R; HEM_STATES]; HEM_STATES], tp: &TrackPartials<R>, g: R) -> Option<Self> {
        let block = super::FluidBlock::factor(d, g)?;
        let border = TrackBorder::factor(tp, g, P_1, P_2, |z| block.solve(z))?;
        Some(SwitchableBlock { block, border })
    }

    /// Solve in place: the mount's fluid rows `s` and the track's `t`.
    pub fn solve(&self, s: &mut [R; HEM_STATES], t: &mut [R; TRACK_STATES]) {
        self.border.solve(s, t, |y| self.block.solve(y));
    }
}

#[cfg(test)]
mod tests {
    #![allow(
        clippy::unwrap_used,
        clippy::indexing_slicing,
        clippy::needless_range_loop
    )]

    use super::*;
    use crate::hem::{FluidPartials, HemRaw};
    use crate::linalg::{lu_factor, lu_solve};

    const N: usize = HEM_STATES + TRACK_STATES;

    fn mount() -> (HemParams<f64>, Track<f64>) {
        (
            HemParams::new(HemRaw::baseline()).unwrap(),
            Track::new(TrackRaw::baseline()).unwrap(),
        )
    }

    /// The full derivative of the switchable mount at `(s, q)`.
    fn full_rhs(x: &[f64; N], v: f64, c: f64) -> [f64; N] {
        let (hem, track) = mount();
        let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
        let q: [f64; TRACK_STATES] = x[HEM_STATES..].try_into().unwrap();
        let mut ds = [0.0; HEM_STATES];
        hem.fluid_derivatives(&s, v, &mut ds);
        let dq = track.derivatives(&hem, &s, &q, c, &mut ds);
        let mut out = [0.0; N];
        out[..HEM_STATES].copy_from_slice(&ds);
        out[HEM_STATES..].copy_from_slice(&dq);
        out
    }

    /// The analytic Jacobian of the switchable mount over `[s, Q_s, u]`.
    fn full_jacobian(x: &[f64; N], v: f64) -> [[f64; N]; N] {
        let (hem, track) = mount();
        let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
        let q: [f64; TRACK_STATES] = x[HEM_STATES..].try_into().unwrap();
        let mut ds = [0.0; HEM_STATES];
        let mut jp = FluidPartials::default();
        hem.fluid_derivatives_and_partials(&s, v, &mut ds, &mut jp);
        let tp = track.partials(&hem, &q);
        let mut j = [[0.0; N]; N];
        for r in 0..HEM_STATES {
            j[r][..HEM_STATES].copy_from_slice(&jp.ds_ds[r]);
        }
        let (qs, uv) = (HEM_STATES + Q_S, HEM_STATES + U_V);
        j[P_1][qs] = tp.dp1_dq;
        j[P_2][qs] = tp.dp2_dq;
        j[qs][P_1] = tp.dq_dp;
        j[qs][P_2] = -tp.dq_dp;
        j[qs][qs] = tp.dq_dq;
        j[qs][uv] = tp.dq_du;
        j[uv][uv] = tp.du_du;
        j
    }

    fn states() -> [[f64; N]; 4] {
        [
            [2e4, 5e4, -3e3, 1e-5, -2e-5, 3e-6, 4e-4, 3e-5, 0.6],
            [-1e4, -2e5, 1e3, -4e-5, 3e-5, -8e-9, 4.8e-4, -1e-5, 1.0],
            [3e3, 1e5, 2e3, 2e-5, 1e-5, 5e-9, -4.9e-4, 2e-9, 0.01],
            [3e3, 1e5, 2e3, 2e-5, 1e-5, 5e-9, -4.9e-4, 0.0, 0.0],
        ]
    }

    #[test]
    fn partials_match_central_differences() {
        for x in states() {
            let j = full_jacobian(&x, 0.02);
            for c in 0..N {
                let h = 1e-7 * x[c].abs().max(1e-12);
                let (mut xp, mut xm) = (x, x);
                xp[c] += h;
                xm[c] -= h;
                if c == HEM_STATES + U_V && x[c] == 0.0 {
                    continue; // the seal is a switch, not differentiable
                }
                let (fp, fm) = (full_rhs(&xp, 0.02, 0.4), full_rhs(&xm, 0.02, 0.4));
                for r in 0..N {
                    let fd = (fp[r] - fm[r]) / (2.0 * h);
                    let scale = fd.abs().max(j[r][c].abs()).max(1e-300);
                    let tol = 1e-6 * scale + 1e-13 * (fp[r].abs() + fm[r].abs()) / h;
                    assert!(
                        (fd - j[r][c]).abs() <= tol,
                        "∂f{r}/∂x{c}: analytic {} finite difference {fd}",
                        j[r][c]
                    );
                }
            }
        }
    }

    #[test]
    fn bordered_block_solves_as_the_dense_lu() {
        let (hem, track) = mount();
        for x in states() {
            let jac = full_jacobian(&x, -0.01);
            let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
            let q: [f64; TRACK_STATES] = x[HEM_STATES..].try_into().unwrap();
            let mut ds = [0.0; HEM_STATES];
            let mut jp = FluidPartials::default();
            hem.fluid_derivatives_and_partials(&s, -0.01, &mut ds, &mut jp);
            let tp = track.partials(&hem, &q);
            for g in [1e-7, 1e-5, 1e-4, 3e-3] {
                let mut w = [[0.0; N]; N];
                for r in 0..N {
                    for c in 0..N {
                        w[r][c] = f64::from(u8::from(r == c)) - g * jac[r][c];
                    }
                }
                let b0 = [1e3, -2e4, 5e2, 1e-5, -3e-6, 2e-7, 1e-5, 4e-6, 0.3];
                let mut dense = b0;
                let mut piv = [0; N];
                assert!(lu_factor(&mut w, &mut piv));
                lu_solve(&w, &piv, &mut dense);
                let f = SwitchableBlock::factor(&jp.ds_ds, &tp, g).unwrap();
                let mut xs: [f64; HEM_STATES] = b0[..HEM_STATES].try_into().unwrap();
                let mut xt: [f64; TRACK_STATES] = b0[HEM_STATES..].try_into().unwrap();
                f.solve(&mut xs, &mut xt);
                let mut got = [0.0; N];
                got[..HEM_STATES].copy_from_slice(&xs);
                got[HEM_STATES..].copy_from_slice(&xt);
                for k in 0..N {
                    let scale = dense[k].abs().max(1e-12 * (1.0 + b0[k].abs()));
                    assert!(
                        (got[k] - dense[k]).abs() <= 1e-9 * scale,
                        "state {k}, γ = {g}, u = {}: {} against {}",
                        x[N - 1],
                        got[k],
                        dense[k]
                    );
                }
            }
        }
    }

    #[test]
    fn a_sealed_valve_leaves_the_mount_alone_bit_for_bit() {
        let (hem, track) = mount();
        let x = states()[3];
        let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
        let mut ds = [0.0; HEM_STATES];
        let mut jp = FluidPartials::default();
        hem.fluid_derivatives_and_partials(&s, 0.01, &mut ds, &mut jp);
        let paper = ds;
        let dq = track.derivatives(&hem, &s, &[0.0, 0.0], 0.0, &mut ds);
        assert_eq!(dq, [0.0, 0.0]);
        assert_eq!(paper.map(f64::to_bits), ds.map(f64::to_bits));
        let tp = track.partials(&hem, &[0.0, 0.0]);
        assert!(!tp.open);
        let g = 1e-4;
        let f = SwitchableBlock::factor(&jp.ds_ds, &tp, g).unwrap();
        let p = crate::hem::FluidBlock::factor(&jp.ds_ds, g).unwrap();
        let b = [1e3, -2e4, -0.0, 1e-5, -3e-6, 0.0, 1e-5];
        let (mut a, mut t) = (b, [0.0, 0.0]);
        f.solve(&mut a, &mut t);
        let mut c = b;
        p.solve(&mut c);
        assert_eq!(a.map(f64::to_bits), c.map(f64::to_bits));
        assert_eq!(t, [0.0, 0.0]);
    }

    #[test]
    fn the_valve_opening_follows_its_lag_and_the_command_is_clamped() {
        let (hem, track) = mount();
        let s = [0.0; HEM_STATES];
        let mut ds = [0.0; HEM_STATES];
        let tau = track.raw().tau_v;
        for (c, u, want) in [
            (1.0, 0.25, 0.75 / tau),
            (7.0, 0.25, 0.75 / tau),
            (-1.0, 0.5, -0.5 / tau),
        ] {
            let [_, du] = track.derivatives(&hem, &s, &[0.0, u], c, &mut ds);
            assert_eq!(du, want);
        }
        let [_, du] = track.derivatives(&hem, &s, &[0.0, 0.5], f64::NAN, &mut ds);
        assert_eq!(du, -0.5 / tau, "a NaN command closes");
    }

    #[test]
    fn validation_names_the_field() {
        let mut raw = TrackRaw::<f64>::baseline();
        raw.r_v = 0.0;
        assert_eq!(Track::new(raw).unwrap_err().field, "switch.r_v");
        let mut raw = TrackRaw::<f64>::baseline();
        raw.tau_v = f64::NAN;
        assert_eq!(Track::new(raw).unwrap_err().field, "switch.tau_v");
    }
}
