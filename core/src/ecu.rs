//! The embedded path of model No. 3: what a mount controller (ECU) integrates.
//!
//! Model No. 3 is stiff: against the decoupler end stop the resistance of eq. (5)
//! reaches ~1e11 N·s/m⁵, and with `I_d = 5e4 kg/m⁴` the decoupler flow has an
//! eigenvalue near −2e6 /s. Fixed-step RK4 then needs sub-µs steps; a linearly
//! implicit method runs at 1e-5 … 1e-4 s. This module makes that method cheap enough
//! for a Cortex-M4F:
//!
//! - [`EcuModel`] is model No. 3 with an analytic Jacobian ([`Partials`]) and an
//!   analytic `∂f/∂t`, and with the engine order terms of eq. (11) evaluated from
//!   one sine–cosine pair of the crank angle ([`sin_cos`]: single-precision range
//!   reduction and polynomials for `f32`, where `libm`'s `sinf` works in
//!   software-emulated `f64` on the M4F). The fluid equations are the core's own
//!   ([`HemParams::fluid_derivatives`](crate::hem::HemParams::fluid_derivatives)).
//! - [`EcuStepper`] is the fixed-step formula of
//!   [`Rosenbrock23::fixed`](crate::ode::Rosenbrock23::fixed) (Shampine &
//!   Reichelt's second-order formula, after Wolfbrandt):
//!
//!   ```text
//!   W = I − h d J,  d = 1/(2 + √2)
//!   W k1 = f(t, y) + h d ∂f/∂t
//!   W (k2 − k1) = f(t + h/2, y + h/2 k1) − k1
//!   y ← y + h k2
//!   ```
//!
//!   with `J` evaluated analytically at the start of every step and the linear
//!   systems solved by the structured elimination of [`EcuStepper`] instead of a
//!   dense 9×9 LU. The formula is of order 2 for any `W` (it is a W-method), so the
//!   elimination only has to be exact enough for stability, and it is exact up to
//!   rounding.
//!
//! Everything here is generic over [`Real`]; the tests compare the analytic
//! Jacobian with finite differences and the structured solve with a dense LU.

use core::any::Any;

use crate::error::{OdeError, ParamError};
use crate::excitation::SpeedProfile;
use crate::hem::{Decoupler, HemParams, END_STOP_EXPONENT_CAP};
use crate::objective::{BandLimitedMeanSquare, Model, Window};
use crate::ode::{Stats, System};
use crate::real::Real;
use crate::single::{SingleMount, SINGLE_STATES};

// ---------------------------------------------------------------------------------
// Sine and cosine
// ---------------------------------------------------------------------------------

/// Largest |x| (rad) of the all-single-precision path of [`sin_cos`]; beyond it
/// the reduction runs in `f64`.
pub const SIN_COS_F32_LIMIT: f32 = 8192.0;

/// `(sin x, cos x)`. For `f32`: reduction by π/4 with a three-part constant (Cody
/// & Waite) and the minimax polynomials of Cephes' `sinf`/`cosf`, in single
/// precision up to |x| < [`SIN_COS_F32_LIMIT`] (error below 2e-7 absolute,
/// measured in the tests), with the reduction in `f64` beyond (rare, and
/// software-emulated on the M4F). `libm`'s `sinf` reduces through `f64` at every
/// call, which costs ~2,000 instructions there. For every other type, `libm`'s
/// `sin` and `cos`.
pub fn sin_cos<R: Real>(x: R) -> (R, R) {
    let any: &dyn Any = &x;
    if let Some(&x32) = any.downcast_ref::<f32>() {
        let (s, c) = sin_cos_f32(x32);
        let (s_any, c_any): (&dyn Any, &dyn Any) = (&s, &c);
        if let (Some(&s), Some(&c)) = (s_any.downcast_ref::<R>(), c_any.downcast_ref::<R>()) {
            return (s, c);
        }
    }
    (x.sin(), x.cos())
}

fn sin_cos_f32(x: f32) -> (f32, f32) {
    const FOUR_OVER_PI: f32 = 1.273_239_5;
    // π/4 = DP1 + DP2 + DP3, DP1 and DP2 short enough that y·DP1 and y·DP2 are exact.
    const DP1: f32 = 0.785_156_25;
    const DP2: f32 = 2.418_756_5e-4;
    const DP3: f32 = 3.774_895e-8;
    let ax = f32::from_bits(x.to_bits() & 0x7fff_ffff);
    let (j, z) = if ax < SIN_COS_F32_LIMIT {
        let mut j = (ax * FOUR_OVER_PI) as u32;
        j += j & 1;
        let y = j as f32;
        (j, ((ax - y * DP1) - y * DP2) - y * DP3)
    } else {
        reduce_f64(ax)
    };
    let zz = z * z;
    let sp = ((-1.951_529_6e-4 * zz + 8.332_161e-3) * zz - 1.666_665_5e-1) * zz * z + z;
    let cp =
        ((2.443_315_7e-5 * zz - 1.388_731_6e-3) * zz + 4.166_664_6e-2) * zz * zz - 0.5 * zz + 1.0;
    let (s, c) = match j & 7 {
        0 => (sp, cp),
        2 => (cp, -sp),
        4 => (-sp, -cp),
        _ => (-cp, sp),
    };
    (if x < 0.0 { -s } else { s }, c)
}

/// Octant (even) and remainder of `ax ≥ 0` by π/4, in `f64`. Beyond 2^40 rad,
/// where neighbouring `f32` values lie more than 2^16 rad apart, the value is first
/// taken modulo 2π.
#[inline(never)]
fn reduce_f64(ax: f32) -> (u32, f32) {
    const PI_4_HI: f64 = core::f64::consts::FRAC_PI_4;
    const PI_4_LO: f64 = 3.061_616_997_868_383e-17;
    const TAU: f64 = core::f64::consts::TAU;
    let mut a = f64::from(ax);
    if a >= 1.099_511_627_776e12 {
        a -= libm::floor(a / TAU) * TAU;
    }
    if !a.is_finite() {
        return (0, f32::NAN);
    }
    let mut n = (a / PI_4_HI) as u64;
    n += n & 1;
    let j = n as f64;
    let z = (a - j * PI_4_HI) - j * PI_4_LO;
    ((n & 7) as u32, z as f32)
}

// ---------------------------------------------------------------------------------
// The model
// ---------------------------------------------------------------------------------

/// The non-zero entries of the Jacobian `∂f/∂y` of model No. 3, `j<row><column>`
/// over the state `[x_e, ẋ_e, P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]` (indices 0 … 8),
/// and `t1 = ∂f_1/∂t`, the only explicit time dependence (the excitation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[allow(missing_docs)]
pub struct Partials<R: Real> {
    pub j01: R,
    pub j10: R,
    pub j11: R,
    pub j12: R,
    pub j13: R,
    pub j21: R,
    pub j25: R,
    pub j31: R,
    pub j35: R,
    pub j36: R,
    pub j37: R,
    pub j46: R,
    pub j47: R,
    pub j51: R,
    pub j52: R,
    pub j53: R,
    pub j55: R,
    pub j63: R,
    pub j64: R,
    pub j66: R,
    pub j73: R,
    pub j74: R,
    pub j77: R,
    pub j78: R,
    pub j87: R,
    pub t1: R,
}

impl<R: Real> Partials<R> {
    /// The dense Jacobian (row = equation).
    pub fn dense(&self) -> [[R; SINGLE_STATES]; SINGLE_STATES] {
        let z = R::ZERO;
        let p = self;
        [
            [z, p.j01, z, z, z, z, z, z, z],
            [p.j10, p.j11, p.j12, p.j13, z, z, z, z, z],
            [z, p.j21, z, z, z, p.j25, z, z, z],
            [z, p.j31, z, z, z, p.j35, p.j36, p.j37, z],
            [z, z, z, z, z, z, p.j46, p.j47, z],
            [z, p.j51, p.j52, p.j53, z, p.j55, z, z, z],
            [z, z, z, p.j63, p.j64, z, p.j66, z, z],
            [z, z, z, p.j73, p.j74, z, z, p.j77, p.j78],
            [z, z, z, z, z, z, z, p.j87, z],
        ]
    }
}

/// Constants of model No. 3 computed once: reciprocals and pumping areas.
#[derive(Debug, Clone, Copy)]
struct Consts<R: Real> {
    inv_m: R,
    au: R,
    ab: R,
    inv_c1: R,
    inv_c2: R,
    inv_cb: R,
    inv_ii: R,
    inv_id: R,
    inv_ib: R,
    inv_ad: R,
    inv_q0: R,
    inv_x0: R,
}

/// Model No. 3 prepared for the ECU: the equations of [`SingleMount`] (eq. (10)
/// and the mount's eqs. (1)–(6)) evaluated in one pass with their Jacobian, with
/// reciprocals computed once. The tests hold its right-hand side against the
/// core's [`SingleMount`].
#[derive(Debug, Clone, Copy)]
pub struct EcuModel<R: Real> {
    single: SingleMount<R>,
    k: Consts<R>,
    /// Constant Jacobian entries (all but the flow-dependent diagonals of rows 5,
    /// 6 and 7, the end stop's `j78`, `j51` and `∂f/∂t`).
    base: Partials<R>,
}

impl<R: Real> EcuModel<R> {
    /// Prepare `single` for the ECU path.
    pub fn new(single: SingleMount<R>) -> Self {
        let hem = &single.hem;
        let p = hem.raw();
        let bell = p.bell;
        let moving = p.decoupler != Decoupler::Locked;
        let on = |c: bool, x: R| if c { x } else { R::ZERO };
        let (au, ab) = (hem.upper_pumping_area(), hem.bell_pumping_area());
        let m = single.mass;
        let one = R::ONE;
        let k = Consts {
            inv_m: one / m,
            au,
            ab,
            inv_c1: one / p.c_1,
            inv_c2: one / p.c_2,
            inv_cb: one / p.c_b,
            inv_ii: one / p.i_i,
            inv_id: one / p.i_d,
            inv_ib: one / p.i_b,
            inv_ad: one / p.a_d,
            inv_q0: one / p.q_0,
            inv_x0: one / p.x_0,
        };
        let base = Partials {
            j01: one,
            j10: -p.k_r / m,
            j11: -p.c_r / m,
            j12: on(bell, -ab / m),
            j13: -au / m,
            j21: on(bell, ab / p.c_b),
            j25: on(bell, one / p.c_b),
            j31: au / p.c_1,
            j35: on(bell, -one / p.c_1),
            j36: -one / p.c_1,
            j37: on(moving, -one / p.c_1),
            j46: one / p.c_2,
            j47: on(moving, one / p.c_2),
            j51: R::ZERO,
            j52: on(bell, -one / p.i_b),
            j53: on(bell, one / p.i_b),
            j55: R::ZERO,
            j63: one / p.i_i,
            j64: -one / p.i_i,
            j66: R::ZERO,
            j73: on(moving, one / p.i_d),
            j74: on(moving, -one / p.i_d),
            j77: R::ZERO,
            j78: R::ZERO,
            j87: on(moving, one / p.a_d),
            t1: R::ZERO,
        };
        EcuModel { single, k, base }
    }

    /// The model of seed eq. (10) underneath.
    pub fn single(&self) -> &SingleMount<R> {
        &self.single
    }

    /// Excitation force `F(t)` (N) and its rate `dF/dt` (N/s), eq. (11) with the
    /// order terms from one sine–cosine pair.
    pub fn force_and_rate(&self, t: R) -> (R, R) {
        let m = &self.single;
        let c = &m.forcing;
        let theta = m.profile.crank_angle(t);
        let w = m.profile.omega(t);
        let (s1, c1) = sin_cos(theta);
        let two = R::of(2.0);
        let s2 = two * s1 * c1;
        let c2 = (c1 - s1) * (c1 + s1);
        let g = c.a1 * s1 + c.a2 * c1 + c.a3 * c2 + c.a4 * s2;
        let dg = c.a1 * c1 - c.a2 * s1 - two * c.a3 * s2 + two * c.a4 * c2;
        let w_dot = omega_rate(&m.profile, t);
        (w * w * g, two * w * w_dot * g + w * w * w * dg)
    }

    /// Jacobian entries and `∂f/∂t` at `(t, y)`.
    pub fn partials(&self, t: R, y: &[R; SINGLE_STATES]) -> Partials<R> {
        self.rhs_and_partials(t, y).1
    }

    /// `f(t, y)` and the Jacobian entries at `(t, y)` in one pass.
    pub fn rhs_and_partials(
        &self,
        t: R,
        y: &[R; SINGLE_STATES],
    ) -> ([R; SINGLE_STATES], Partials<R>) {
        let (force, dforce) = self.force_and_rate(t);
        let mut j = self.base;
        let f = self.eval(force, y, Some(&mut j));
        j.t1 = dforce * self.k.inv_m;
        (f, j)
    }

    /// Eq. (10) and eqs. (1)–(6) for the excitation force `force` (N); with `jac`,
    /// also the state-dependent Jacobian entries.
    fn eval(
        &self,
        force: R,
        y: &[R; SINGLE_STATES],
        jac: Option<&mut Partials<R>>,
    ) -> [R; SINGLE_STATES] {
        let p = self.single.hem.raw();
        let k = &self.k;
        let two = R::of(2.0);
        let [x, v, p_b, p_1, p_2, q_b, q_i, q_d, x_d] = *y;
        let (q_b, p_b) = if p.bell {
            (q_b, p_b)
        } else {
            (R::ZERO, R::ZERO)
        };
        // (4) inertia track
        let dq_i = (p_1 - p_2 - (p.r_i + p.r_i_turb * q_i.abs()) * q_i) * k.inv_ii;
        // (5) decoupler; `d_dq`, `d_dx`: ∂(R·Q_d)/∂Q_d and ∂(R·Q_d)/∂X_d
        let (dq_d, dx_d, q_d, d_dq, d_dx) = match p.decoupler {
            Decoupler::Locked => (R::ZERO, R::ZERO, R::ZERO, R::ZERO, R::ZERO),
            Decoupler::Free => (
                (p_1 - p_2 - p.r_d * q_d) * k.inv_id,
                q_d * k.inv_ad,
                q_d,
                p.r_d,
                R::ZERO,
            ),
            Decoupler::Nonlinear => {
                // R = r_d + r_d'|Q_d| + R_0 e^E,  E = min((X_d/X_0)·atan(Q_d/Q_0), cap)
                let u = q_d * k.inv_q0;
                let a = u.atan();
                let xr = x_d * k.inv_x0;
                let e_raw = xr * a;
                let cap = R::of(END_STOP_EXPONENT_CAP);
                let r_end = p.r_0 * R::min_of(e_raw, cap).exp();
                let r = p.r_d + p.r_d_turb * q_d.abs() + r_end;
                let (de_dq, de_dx) = if e_raw < cap {
                    (xr * k.inv_q0 / (R::ONE + u * u), a * k.inv_x0)
                } else {
                    (R::ZERO, R::ZERO)
                };
                (
                    (p_1 - p_2 - r * q_d) * k.inv_id,
                    q_d * k.inv_ad,
                    q_d,
                    p.r_d + two * p.r_d_turb * q_d.abs() + r_end * (R::ONE + q_d * de_dq),
                    q_d * r_end * de_dx,
                )
            }
        };
        // (6) bell passage and (1) bell chamber
        let (dp_b, dq_b, d_rel) = if p.bell {
            let q_rel = q_b + p.a_b * v;
            let dq_b = (p_1 - p_b - (p.r_b + p.r_b_turb * q_rel.abs()) * q_rel) * k.inv_ib;
            let dp_b = (q_b + k.ab * v) * k.inv_cb;
            (dp_b, dq_b, p.r_b + two * p.r_b_turb * q_rel.abs())
        } else {
            (R::ZERO, R::ZERO, R::ZERO)
        };
        // (2), (3)
        let dp_1 = (k.au * v - q_b - q_i - q_d) * k.inv_c1;
        let dp_2 = (q_i + q_d) * k.inv_c2;
        // (10)
        let upper = p.c_r * v + p.k_r * x + (k.au * p_1 + k.ab * p_b);
        let a = (force - upper) * k.inv_m;
        if let Some(j) = jac {
            if p.bell {
                j.j55 = -d_rel * k.inv_ib;
                j.j51 = j.j55 * p.a_b;
            }
            j.j66 = -(p.r_i + two * p.r_i_turb * q_i.abs()) * k.inv_ii;
            j.j77 = -d_dq * k.inv_id;
            j.j78 = -d_dx * k.inv_id;
        }
        [v, a, dp_b, dp_1, dp_2, dq_b, dq_i, dq_d, dx_d]
    }
}

/// `dω/dt` of a speed profile (rad/s²).
fn omega_rate<R: Real>(profile: &SpeedProfile<R>, t: R) -> R {
    match *profile {
        SpeedProfile::Constant { .. } => R::ZERO,
        SpeedProfile::RunUp {
            rpm_start,
            rpm_end,
            t_settle,
            t_ramp,
        } => {
            if t > t_settle && t < t_settle + t_ramp {
                crate::excitation::rpm_to_rad_s(rpm_end - rpm_start) / t_ramp
            } else {
                R::ZERO
            }
        }
    }
}

impl<R: Real> System<R, SINGLE_STATES> for EcuModel<R> {
    fn rhs(&self, t: R, y: &[R; SINGLE_STATES], dydt: &mut [R; SINGLE_STATES]) {
        let (force, _) = self.force_and_rate(t);
        *dydt = self.eval(force, y, None);
    }

    fn jacobian(
        &self,
        t: R,
        y: &[R; SINGLE_STATES],
        jac: &mut [[R; SINGLE_STATES]; SINGLE_STATES],
    ) -> bool {
        *jac = self.partials(t, y).dense();
        true
    }
}

impl<R: Real> Model<R, SINGLE_STATES> for EcuModel<R> {
    fn output(&self, _t: R, y: &[R; SINGLE_STATES]) -> R {
        self.single.transmitted_force(y)
    }
}

// ---------------------------------------------------------------------------------
// The stepper
// ---------------------------------------------------------------------------------

/// `W = I − γJ` of model No. 3, prepared for solves.
///
/// The unknowns `{0, 2, 4, 8}` (`x_e`, `P_b`, `P_2`, `X_d`) have rows `k_e − γ Σ
/// J_ej k_j = b_e` with no other eliminated unknown in them, so they drop out; the
/// remaining five split into the blocks `(ẋ_e, Q_b)` and `(Q_i, Q_d)`, which couple
/// only through `P_1`. Each solve is then two 2×2 systems (solved in closed form),
/// one scalar equation for `k_3` and back-substitution: about forty operations. The
/// matrices stay diagonally dominant over the design range (the end stop only
/// enlarges the `Q_d` diagonal), so no pivoting is needed; the factors are checked
/// for zero and non-finite values.
#[derive(Debug, Clone, Copy)]
struct WSolver<'a, R: Real> {
    g: R,
    p: &'a Partials<R>,
    a15: R,
    a51: R,
    a11: R,
    a55: R,
    inv_x: R,
    a31: R,
    a35: R,
    a36: R,
    a37: R,
    a66: R,
    a67: R,
    a76: R,
    a77: R,
    inv_y: R,
    b1: R,
    b5: R,
    b6: R,
    b7: R,
    inv_s: R,
}

impl<'a, R: Real> WSolver<'a, R> {
    fn new(p: &'a Partials<R>, g: R) -> Option<Self> {
        let one = R::ONE;
        let g2 = g * g;
        let a11 = one - g * p.j11 - g2 * p.j10 - g2 * p.j12 * p.j21;
        let a13 = -g * p.j13;
        let a15 = -g2 * p.j12 * p.j25;
        let a51 = -g * p.j51 - g2 * p.j52 * p.j21;
        let a53 = -g * p.j53;
        let a55 = one - g * p.j55 - g2 * p.j52 * p.j25;
        let det_x = a11 * a55 - a15 * a51;
        let a63 = -g * p.j63;
        let a66 = one - g * p.j66 - g2 * p.j64 * p.j46;
        let a67 = -g2 * p.j64 * p.j47;
        let a73 = -g * p.j73;
        let a76 = -g2 * p.j74 * p.j46;
        let a77 = one - g * p.j77 - g2 * p.j74 * p.j47 - g2 * p.j78 * p.j87;
        let det_y = a66 * a77 - a67 * a76;
        if !(det_x != R::ZERO && det_x.is_finite() && det_y != R::ZERO && det_y.is_finite()) {
            return None;
        }
        let inv_x = one / det_x;
        let inv_y = one / det_y;
        // k1 = α1 + β1 k3, k5 = α5 + β5 k3, k6 = α6 + β6 k3, k7 = α7 + β7 k3
        let b1 = (a15 * a53 - a55 * a13) * inv_x;
        let b5 = (a51 * a13 - a11 * a53) * inv_x;
        let b6 = (a67 * a73 - a77 * a63) * inv_y;
        let b7 = (a76 * a63 - a66 * a73) * inv_y;
        let (a31, a35, a36, a37) = (-g * p.j31, -g * p.j35, -g * p.j36, -g * p.j37);
        let s = one + a31 * b1 + a35 * b5 + a36 * b6 + a37 * b7;
        if !(s != R::ZERO && s.is_finite()) {
            return None;
        }
        Some(WSolver {
            g,
            p,
            a15,
            a51,
            a11,
            a55,
            inv_x,
            a31,
            a35,
            a36,
            a37,
            a66,
            a67,
            a76,
            a77,
            inv_y,
            b1,
            b5,
            b6,
            b7,
            inv_s: one / s,
        })
    }

    /// Solve `W k = b`.
    fn solve(&self, b: &[R; SINGLE_STATES]) -> [R; SINGLE_STATES] {
        let [b0, b1, b2, b3, b4, b5, b6, b7, b8] = *b;
        let (g, p) = (self.g, self.p);
        // Right-hand sides of the kept rows after eliminating k0, k2, k4, k8.
        let c1 = b1 + g * (p.j10 * b0 + p.j12 * b2);
        let c5 = b5 + g * p.j52 * b2;
        let c6 = b6 + g * p.j64 * b4;
        let c7 = b7 + g * (p.j74 * b4 + p.j78 * b8);
        let al1 = (self.a55 * c1 - self.a15 * c5) * self.inv_x;
        let al5 = (self.a11 * c5 - self.a51 * c1) * self.inv_x;
        let al6 = (self.a77 * c6 - self.a67 * c7) * self.inv_y;
        let al7 = (self.a66 * c7 - self.a76 * c6) * self.inv_y;
        let k3 =
            (b3 - self.a31 * al1 - self.a35 * al5 - self.a36 * al6 - self.a37 * al7) * self.inv_s;
        let k1 = al1 + self.b1 * k3;
        let k5 = al5 + self.b5 * k3;
        let k6 = al6 + self.b6 * k3;
        let k7 = al7 + self.b7 * k3;
        let k0 = b0 + g * p.j01 * k1;
        let k2 = b2 + g * (p.j21 * k1 + p.j25 * k5);
        let k4 = b4 + g * (p.j46 * k6 + p.j47 * k7);
        let k8 = b8 + g * p.j87 * k7;
        [k0, k1, k2, k3, k4, k5, k6, k7, k8]
    }
}

/// The ECU integrator: the fixed-step linearly implicit formula of
/// [`Rosenbrock23::fixed`](crate::ode::Rosenbrock23::fixed) with the analytic
/// Jacobian of [`EcuModel`] and the structured solve of `W`, at a fixed number of
/// steps per output sample. Per step: one right-hand side, one right-hand side
/// with its Jacobian, two solves; no dense factorization.
#[derive(Debug, Clone, Copy)]
pub struct EcuStepper<R: Real> {
    steps_per_sample: u32,
    n: R,
    /// `f` and the Jacobian at the start of the next step, when `primed`.
    f0: [R; SINGLE_STATES],
    p0: Partials<R>,
    primed: bool,
    stats: Stats,
}

impl<R: Real> EcuStepper<R> {
    /// A stepper taking `steps_per_sample` equal steps per sample interval
    /// (1 … 10 000).
    pub fn new(steps_per_sample: u32) -> Result<Self, ParamError> {
        ParamError::check(
            "ecu.steps_per_sample",
            f64::from(steps_per_sample),
            1.0,
            10_000.0,
            false,
        )?;
        Ok(EcuStepper {
            steps_per_sample,
            n: R::of(f64::from(steps_per_sample)),
            f0: [R::ZERO; SINGLE_STATES],
            p0: Partials::default(),
            primed: false,
            stats: Stats::default(),
        })
    }

    /// Steps per sample interval.
    pub fn steps_per_sample(&self) -> u32 {
        self.steps_per_sample
    }

    /// Work done so far (`rhs_evals` counts right-hand sides, `jacobians` analytic
    /// Jacobians; there are no LU factorizations).
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Forget the cached derivative (call after changing the state from outside)
    /// and the counters.
    pub fn reset(&mut self) {
        self.primed = false;
        self.stats = Stats::default();
    }

    /// One step of length `h` from `(t, y)`.
    pub fn step(
        &mut self,
        m: &EcuModel<R>,
        t: R,
        y: &mut [R; SINGLE_STATES],
        h: R,
    ) -> Result<(), OdeError> {
        if !self.primed {
            (self.f0, self.p0) = m.rhs_and_partials(t, y);
            self.primed = true;
            self.stats.rhs_evals += 1;
            self.stats.jacobians += 1;
        }
        let d = R::ONE / (R::of(2.0) + R::of(2.0).sqrt());
        let g = h * d;
        let Some(w) = WSolver::new(&self.p0, g) else {
            self.primed = false;
            return Err(OdeError::SingularMatrix { t: t.to_f64() });
        };
        let mut b = self.f0;
        if let Some(b1) = b.get_mut(1) {
            *b1 += g * self.p0.t1;
        }
        let k1 = w.solve(&b);
        let half = R::of(0.5) * h;
        let mut yt = *y;
        for (o, &ki) in yt.iter_mut().zip(k1.iter()) {
            *o += half * ki;
        }
        let mut f1 = [R::ZERO; SINGLE_STATES];
        m.rhs(t + half, &yt, &mut f1);
        for (o, &ki) in f1.iter_mut().zip(k1.iter()) {
            *o -= ki;
        }
        let k2 = w.solve(&f1);
        for ((yi, &a), &b) in y.iter_mut().zip(k2.iter()).zip(k1.iter()) {
            *yi += h * (a + b);
        }
        if let Some(index) = y.iter().position(|v| !v.is_finite()) {
            self.primed = false;
            return Err(OdeError::NonFinite {
                t: (t + h).to_f64(),
                index,
            });
        }
        (self.f0, self.p0) = m.rhs_and_partials(t + h, y);
        self.stats.steps += 1;
        self.stats.rhs_evals += 2;
        self.stats.jacobians += 1;
        Ok(())
    }

    /// Advance from `*t` to `t_end` in [`steps_per_sample`](Self::steps_per_sample)
    /// equal steps, landing exactly on `t_end`.
    pub fn advance(
        &mut self,
        m: &EcuModel<R>,
        t: &mut R,
        y: &mut [R; SINGLE_STATES],
        t_end: R,
    ) -> Result<(), OdeError> {
        if !t.is_finite() || !t_end.is_finite() || t_end < *t {
            return Err(OdeError::InvalidSpan);
        }
        let h = (t_end - *t) / self.n;
        let mut tk = *t;
        for _ in 0..self.steps_per_sample {
            self.step(m, tk, y, h)?;
            tk += h;
        }
        *t = t_end;
        Ok(())
    }
}

/// [`simulate_sampled`](crate::objective::simulate_sampled) for the ECU path:
/// integrate from `t = 0` to `window.t_end`, calling `on_sample(t, y)` at every
/// sample time (including `t = 0`).
pub fn simulate_sampled<R, F>(
    model: &EcuModel<R>,
    stepper: &mut EcuStepper<R>,
    window: &Window<R>,
    mut on_sample: F,
) -> Result<[R; SINGLE_STATES], OdeError>
where
    R: Real,
    F: FnMut(R, &[R; SINGLE_STATES]),
{
    let mut y = model.initial_state();
    let mut t = R::ZERO;
    let dt = R::ONE / window.sample_rate_hz;
    on_sample(t, &y);
    for k in 1..=window.n_samples() {
        let t_next = R::of(k as f64) * dt;
        stepper.advance(model, &mut t, &mut y, t_next)?;
        on_sample(t, &y);
    }
    Ok(y)
}

/// The band-limited mean square of the transmitted force over `window`, ECU path.
pub fn band_limited_mean_square<R: Real>(
    model: &EcuModel<R>,
    stepper: &mut EcuStepper<R>,
    window: &Window<R>,
) -> Result<BandLimitedMeanSquare<R>, OdeError> {
    let mut acc = BandLimitedMeanSquare::new(window);
    simulate_sampled(model, stepper, window, |t, y| {
        acc.push(t, model.output(t, y));
    })?;
    Ok(acc)
}

/// Validated model No. 3 on the ECU path for the mount `hem`.
pub fn ecu_model<R: Real>(
    hem: HemParams<R>,
    mass: R,
    forcing: crate::excitation::OrderCoeffs<R>,
    profile: SpeedProfile<R>,
) -> Result<EcuModel<R>, ParamError> {
    Ok(EcuModel::new(SingleMount::new(
        hem, mass, forcing, profile,
    )?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::excitation::OrderCoeffs;
    use crate::hem::{DesignRatios, HemRaw};
    use crate::linalg::{lu_factor, lu_solve};
    use crate::ode::{Integrator, Rosenbrock23};
    use rand_core::{RngCore, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn forcing() -> OrderCoeffs<f64> {
        OrderCoeffs {
            a1: 1e-3,
            a2: -0.02365 / 3.0,
            a3: -0.01267 / 3.0,
            a4: 2e-3,
        }
    }

    fn model(raw: HemRaw<f64>, ratios: [f64; 5]) -> EcuModel<f64> {
        let hem = HemParams::new(raw)
            .unwrap()
            .with_design(&DesignRatios::new(ratios).unwrap())
            .unwrap();
        let profile = SpeedProfile::run_up(1000.0, 5000.0, 0.1, 1.0).unwrap();
        ecu_model(hem, 46.5, forcing(), profile).unwrap()
    }

    fn uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_state(rng: &mut Xoshiro256PlusPlus) -> [f64; SINGLE_STATES] {
        let mut y = [0.0; SINGLE_STATES];
        let scale = [2e-3, 0.5, 2e5, 2e5, 2e4, 2e-5, 2e-5, 2e-5, 5.5e-4];
        for (o, s) in y.iter_mut().zip(scale) {
            *o = uniform(rng, -s, s);
        }
        y
    }

    fn variants() -> [HemRaw<f64>; 4] {
        let b = HemRaw::<f64>::baseline();
        [
            b,
            HemRaw { bell: false, ..b },
            HemRaw {
                decoupler: Decoupler::Free,
                ..b
            },
            HemRaw {
                decoupler: Decoupler::Locked,
                ..b
            },
        ]
    }

    #[test]
    fn sin_cos_f32_stays_within_2e_7_of_the_exact_values_up_to_8192_rad() {
        let mut worst = 0.0f64;
        let n = 400_000;
        for k in 0..n {
            let x = -8191.0 + 16382.0 * f64::from(k) / f64::from(n);
            let xf = x as f32;
            let (s, c) = sin_cos(xf);
            let xe = f64::from(xf);
            worst = worst
                .max((f64::from(s) - xe.sin()).abs())
                .max((f64::from(c) - xe.cos()).abs());
        }
        assert!(worst < 2e-7, "worst error {worst:e}");
        for x in [8192.0f32, 1.0e4, -3.3e4, 1.0e6, 3.0e7, 1.0e13, 3.0e38] {
            let (s, c) = sin_cos(x);
            let (se, ce) = (f64::from(x).sin(), f64::from(x).cos());
            assert!(
                (f64::from(s) - se).abs() < 1e-6 && (f64::from(c) - ce).abs() < 1e-6 || x > 1e12,
                "{x}: {s} {c} vs {se} {ce}"
            );
            assert!(s.abs() <= 1.0 && c.abs() <= 1.0);
        }
        assert!(sin_cos(f32::NAN).0.is_nan());
        let (s, c) = sin_cos(0.7f64);
        assert_eq!((s, c), (libm::sin(0.7), libm::cos(0.7)));
    }

    #[test]
    fn ecu_right_hand_side_is_model_no_3_for_every_mount_variant() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        for raw in variants() {
            let m = model(raw, [0.7, 1.3, 1.9, 0.6, 1.1]);
            for _ in 0..200 {
                let y = random_state(&mut rng);
                let t = uniform(&mut rng, 0.0, 1.2);
                let (mut a, mut b) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
                m.rhs(t, &y, &mut a);
                m.single().rhs(t, &y, &mut b);
                for (x, z) in a.iter().zip(b.iter()) {
                    assert!((x - z).abs() <= 1e-9 * z.abs().max(1.0), "{a:?} vs {b:?}");
                }
                let (f, _) = m.rhs_and_partials(t, &y);
                assert_eq!(f, a);
            }
        }
    }

    #[test]
    fn analytic_jacobian_matches_central_differences_for_every_mount_variant() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        for raw in variants() {
            for ratios in [
                [1.0; 5],
                [0.5, 0.5, 2.0, 0.5, 0.5],
                [2.0, 2.0, 0.5, 2.0, 2.0],
            ] {
                let m = model(raw, ratios);
                for _ in 0..60 {
                    let y = random_state(&mut rng);
                    let t = uniform(&mut rng, 0.0, 1.2);
                    let j = m.partials(t, &y);
                    let dense = j.dense();
                    for col in 0..SINGLE_STATES {
                        let hcol = 1e-6 * y[col].abs().max(1e-12);
                        let (mut yp, mut ym) = (y, y);
                        yp[col] += hcol;
                        ym[col] -= hcol;
                        let (mut fp, mut fm) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
                        m.rhs(t, &yp, &mut fp);
                        m.rhs(t, &ym, &mut fm);
                        for row in 0..SINGLE_STATES {
                            let fd = (fp[row] - fm[row]) / (yp[col] - ym[col]);
                            let an = dense[row][col];
                            // A difference of a row loses the digits of its largest
                            // terms: allow 1e4 roundings of their size over the step.
                            let row_size: f64 = dense[row]
                                .iter()
                                .zip(y.iter())
                                .map(|(a, v)| (a * v).abs())
                                .sum::<f64>()
                                + fp[row].abs();
                            let tol = 1e-4 * an.abs().max(fd.abs()) + 1e-12 * row_size / hcol;
                            assert!(
                                (fd - an).abs() <= tol,
                                "{raw:?} ratios {ratios:?}: J[{row}][{col}] = {an:e}, differences {fd:e}"
                            );
                        }
                    }
                    // ∂f/∂t
                    let ht = 1e-7;
                    let (mut fp, mut fm) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
                    m.rhs(t + ht, &y, &mut fp);
                    m.rhs(t - ht, &y, &mut fm);
                    let fd = (fp[1] - fm[1]) / (2.0 * ht);
                    assert!(
                        (fd - j.t1).abs() <= 1e-5 * j.t1.abs().max(1.0),
                        "T: {fd} vs {}",
                        j.t1
                    );
                }
            }
        }
    }

    #[test]
    fn structured_solve_equals_a_dense_lu_solve() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        for raw in variants() {
            let m = model(raw, [0.5, 0.5, 2.0, 0.5, 0.5]);
            for _ in 0..100 {
                let y = random_state(&mut rng);
                let t = uniform(&mut rng, 0.0, 1.2);
                let p = m.partials(t, &y);
                let g = uniform(&mut rng, 1e-7, 5e-5);
                let w = WSolver::new(&p, g).unwrap();
                let mut b = random_state(&mut rng);
                let b0 = b;
                let k = w.solve(&b);
                let mut a = p.dense();
                for (i, row) in a.iter_mut().enumerate() {
                    for (jj, e) in row.iter_mut().enumerate() {
                        *e = if i == jj { 1.0 } else { 0.0 } - g * *e;
                    }
                }
                let a0 = a;
                let mut piv = [0usize; SINGLE_STATES];
                assert!(lu_factor(&mut a, &mut piv));
                lu_solve(&a, &piv, &mut b);
                // Compare residuals row by row, each against the size of its terms.
                for (i, row) in a0.iter().enumerate() {
                    let (mut r, mut size) = (-b0[i], b0[i].abs());
                    for (u, v) in row.iter().zip(k.iter()) {
                        r += u * v;
                        size += (u * v).abs();
                    }
                    assert!(
                        r.abs() <= 1e-12 * size,
                        "row {i}: residual {r:e} of {size:e}"
                    );
                    assert!(
                        (k[i] - b[i]).abs() <= 1e-6 * b[i].abs() + 1e-9 * size,
                        "k[{i}] = {:e} vs dense {:e}",
                        k[i],
                        b[i]
                    );
                }
            }
        }
    }

    #[test]
    fn ecu_stepper_takes_the_same_steps_as_rosenbrock23_fixed_with_the_analytic_jacobian() {
        // The same formula; only ∂f/∂t (analytic here, differences there) and the
        // linear algebra differ.
        let m = model(HemRaw::baseline(), [1.0; 5]);
        let mut st = EcuStepper::new(25).unwrap();
        let mut ro = Rosenbrock23::<f64, SINGLE_STATES>::fixed(2e-5);
        let (mut ya, mut yb) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
        let (mut ta, mut tb) = (0.0, 0.0);
        for k in 1..=400 {
            let t_next = f64::from(k) * 5e-4;
            st.advance(&m, &mut ta, &mut ya, t_next).unwrap();
            ro.advance(&m, &mut tb, &mut yb, t_next).unwrap();
        }
        let fa = m.output(ta, &ya);
        let fb = m.output(tb, &yb);
        assert!((fa - fb).abs() < 1e-3 * fb.abs().max(1.0), "{fa} vs {fb}");
        assert_eq!(st.stats().steps, 400 * 25);
        assert_eq!(st.stats().lu_decompositions, 0);
    }

    #[test]
    fn ecu_path_tracks_the_adaptive_reference_in_f32() {
        use crate::objective::band_limited_mean_square as reference_objective;
        use crate::ode::Tolerances;
        let m64 = model(HemRaw::baseline(), [1.0; 5]);
        let window = Window::new(2000.0, 200.0, 0.1, 0.4).unwrap();
        let atol = m64.single().atol(1e-3, 1e-7);
        let mut adaptive = Rosenbrock23::adaptive(Tolerances::new(1e-7, atol, 1e-14, 5e-4));
        let j_ref = reference_objective(m64.single(), &mut adaptive, &window)
            .unwrap()
            .mean_square();
        let f = forcing();
        let hem = HemParams::new(HemRaw::<f32>::baseline()).unwrap();
        let profile = SpeedProfile::run_up(1000.0f32, 5000.0, 0.1, 1.0).unwrap();
        let c = OrderCoeffs {
            a1: f.a1 as f32,
            a2: f.a2 as f32,
            a3: f.a3 as f32,
            a4: f.a4 as f32,
        };
        let m32 = ecu_model(hem, 46.5f32, c, profile).unwrap();
        let w32 = Window::new(2000.0f32, 200.0, 0.1, 0.4).unwrap();
        let mut st = EcuStepper::new(25).unwrap();
        let j = band_limited_mean_square(&m32, &mut st, &w32)
            .unwrap()
            .mean_square();
        let rel = (f64::from(j) - j_ref) / j_ref;
        assert!(rel.abs() < 1e-3, "J = {j} vs {j_ref}: {rel:e}");
    }
}
