//! The hydraulic engine mount (HEM) with inertia track, decoupler and bell plate:
//! seed paper eqs. (1)–(9), after Geisberger, Khajepour & Golnaraghi (2002) with the
//! bell plate of Ohadi & Fakhari.
//!
//! Sign convention: `x_e` (m) is the displacement of the mount's upper end *into*
//! the mount (compression positive), so that `ẋ_e > 0` pumps fluid into the upper
//! chamber as in eq. (2). Pressures are gauge pressures about the static
//! equilibrium (Pa), flows are volume flows (m³/s), `x_d` is the decoupler disc
//! displacement (m) with `ẋ_d = Q_d / A_d`.
//!
//! The fluid state is `[P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]` (indices [`P_B`] …
//! [`X_D`]). With the bell plate disabled, `P_b` and `Q_b` stay zero and the model
//! is the classical inertia-track-and-decoupler mount.

use crate::error::ParamError;
use crate::real::Real;
use crate::system::System;

/// Number of fluid states of one mount.
pub const HEM_STATES: usize = 7;
/// Index of the bell-chamber pressure `P_b` (Pa).
pub const P_B: usize = 0;
/// Index of the upper-chamber pressure `P_1` (Pa).
pub const P_1: usize = 1;
/// Index of the lower-chamber pressure `P_2` (Pa).
pub const P_2: usize = 2;
/// Index of the bell-passage flow `Q_b` (m³/s).
pub const Q_B: usize = 3;
/// Index of the inertia-track flow `Q_i` (m³/s).
pub const Q_I: usize = 4;
/// Index of the decoupler flow `Q_d` (m³/s).
pub const Q_D: usize = 5;
/// Index of the decoupler displacement `X_d` (m).
pub const X_D: usize = 6;

/// Names of the fluid states, for error messages.
pub const HEM_STATE_NAMES: [&str; HEM_STATES] = ["p_b", "p_1", "p_2", "q_b", "q_i", "q_d", "x_d"];

/// Partial derivatives of one mount's equations at a fluid state and upper-end
/// velocity: of the fluid derivatives, eqs. (1)–(6), with respect to the fluid state
/// (`ds_ds[row][column]`, indices [`P_B`] … [`X_D`]) and to `ẋ_e` (`ds_dv`), and of
/// the fluid parts of the forces on the upper end, eq. (9) (`upper`), and on the
/// base, eq. (7) (`transmitted`). The rubber's are `K_r` and `C_r`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FluidPartials<R: Real> {
    /// `∂ṡ/∂s` (row = equation).
    pub ds_ds: [[R; HEM_STATES]; HEM_STATES],
    /// `∂ṡ/∂ẋ_e`.
    pub ds_dv: [R; HEM_STATES],
    /// `∂F_u/∂s` of eq. (9).
    pub upper: [R; HEM_STATES],
    /// `∂F_T/∂s` of eq. (7), filled by
    /// [`HemParams::transmitted_force_partials`] where a model needs it.
    pub transmitted: [R; HEM_STATES],
}

/// How the decoupler is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Decoupler {
    /// Eqs. (5) and (8) as published: end-stop resistance and switching area.
    Nonlinear,
    /// Disc held at its seat: `Q_d ≡ 0`, `A_d-fnc = 0` (the large-amplitude limit).
    Locked,
    /// Disc floating freely and linearly: no end-stop term, `A_d-fnc = A_d`.
    Free,
}

/// Raw mount parameters as given (SI units). Turn them into [`HemParams`] with
/// [`HemParams::new`], which validates every field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemRaw<R: Real> {
    /// Rubber stiffness K_r (N/m).
    pub k_r: R,
    /// Rubber damping C_r (N·s/m).
    pub c_r: R,
    /// Mount area A_m (m²), eqs. (1), (2), (7), (9).
    pub a_m: R,
    /// Effective pumping area A_p (m²).
    pub a_p: R,
    /// Bell-plate area A_b (m²).
    pub a_b: R,
    /// Decoupler area A_d (m²).
    pub a_d: R,
    /// Upper-chamber compliance C_1 (m⁵/N).
    pub c_1: R,
    /// Lower-chamber compliance C_2 (m⁵/N).
    pub c_2: R,
    /// Bell-chamber compliance C_b (m⁵/N).
    pub c_b: R,
    /// Inertia-track inertia I_i (kg/m⁴).
    pub i_i: R,
    /// Inertia-track laminar resistance R_i (N·s/m⁵).
    pub r_i: R,
    /// Inertia-track turbulent resistance R'_i (N·s²/m⁸).
    pub r_i_turb: R,
    /// Decoupler inertia I_d (kg/m⁴).
    pub i_d: R,
    /// Decoupler laminar resistance R_d (N·s/m⁵).
    pub r_d: R,
    /// Decoupler turbulent resistance R'_d (N·s²/m⁸).
    pub r_d_turb: R,
    /// Bell-passage inertia I_b (kg/m⁴).
    pub i_b: R,
    /// Bell-passage laminar resistance R_b (N·s/m⁵).
    pub r_b: R,
    /// Bell-passage turbulent resistance R'_b (N·s²/m⁸).
    pub r_b_turb: R,
    /// Decoupler free travel X_d-max (m, each way).
    pub x_dmax: R,
    /// End-stop resistance scale R_0 (N·s/m⁵), eq. (5).
    pub r_0: R,
    /// End-stop displacement scale X_0 (m), eq. (5).
    pub x_0: R,
    /// End-stop flow scale Q_0 (m³/s), eq. (5).
    pub q_0: R,
    /// Switching pressure scale P_0 (Pa), eq. (8).
    pub p_0: R,
    /// Switching smoothing width X_1 (m), eq. (8).
    pub x_1: R,
    /// Whether the bell plate is fitted.
    pub bell: bool,
    /// Decoupler model.
    pub decoupler: Decoupler,
}

impl<R: Real> HemRaw<R> {
    /// hemopt's built-in baseline mount (provenance of each value in
    /// `docs/parameters.md`): NVHteam analogue mapped to the lumped form
    /// (variant A, A_p = 3e-3 m²), calibrated decoupler end stop, estimated bell
    /// plate with a stiff bell chamber (C_b = 1e-12 m⁵/N).
    pub fn baseline() -> Self {
        let c = R::of;
        HemRaw {
            k_r: c(512.95e3),
            c_r: c(198.0),
            a_m: c(3.0e-3),
            a_p: c(3.0e-3),
            a_b: c(1.59e-3),
            a_d: c(1.0e-3),
            c_1: c(2.06e-11),
            c_2: c(2.0e-9),
            c_b: c(1.0e-12),
            i_i: c(6.98e6),
            r_i: c(2.96e8),
            r_i_turb: c(0.0),
            i_d: c(5.0e4),
            r_d: c(2.0e7),
            r_d_turb: c(5.0e9),
            i_b: c(2.3e4),
            r_b: c(1.0e6),
            r_b_turb: c(4.0e10),
            x_dmax: c(0.5e-3),
            r_0: c(1.0e-3),
            x_0: c(2.5e-5),
            q_0: c(1.0e-9),
            p_0: c(1.0e3),
            x_1: c(5.0e-6),
            bell: true,
            decoupler: Decoupler::Nonlinear,
        }
    }
}

/// Number of real-valued mount parameters in [`HemRaw::values`].
pub const HEM_VALUES: usize = 24;

/// Names of [`HemRaw::values`], in order, as in the configuration.
pub const HEM_VALUE_NAMES: [&str; HEM_VALUES] = [
    "k_r", "c_r", "a_m", "a_p", "a_b", "a_d", "c_1", "c_2", "c_b", "i_i", "r_i", "r_i_turb", "i_d",
    "r_d", "r_d_turb", "i_b", "r_b", "r_b_turb", "x_dmax", "r_0", "x_0", "q_0", "p_0", "x_1",
];

impl<R: Real> HemRaw<R> {
    /// The real-valued parameters in the order of [`HEM_VALUE_NAMES`] (for reports
    /// and for comparing two parameter sets field by field).
    pub fn values(&self) -> [R; HEM_VALUES] {
        [
            self.k_r,
            self.c_r,
            self.a_m,
            self.a_p,
            self.a_b,
            self.a_d,
            self.c_1,
            self.c_2,
            self.c_b,
            self.i_i,
            self.r_i,
            self.r_i_turb,
            self.i_d,
            self.r_d,
            self.r_d_turb,
            self.i_b,
            self.r_b,
            self.r_b_turb,
            self.x_dmax,
            self.r_0,
            self.x_0,
            self.q_0,
            self.p_0,
            self.x_1,
        ]
    }
}

/// Validated mount parameters: a `HemParams` that exists is physically valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemParams<R: Real> {
    raw: HemRaw<R>,
}

/// The largest exponent the end-stop term of eq. (5) may reach; beyond it the term
/// is held (e^60 ≈ 1.1e26 keeps `R_0·e^x·Q_d` finite in f32 and f64).
pub const END_STOP_EXPONENT_CAP: f64 = 60.0;

impl<R: Real> HemParams<R> {
    /// Validate raw parameters. The error names the first offending field
    /// (`hem.<field>`) and its allowed range.
    pub fn new(raw: HemRaw<R>) -> Result<Self, ParamError> {
        let f = |x: R| x.to_f64();
        let pos = |name: &'static str, x: R, hi: f64| ParamError::check(name, f(x), 0.0, hi, true);
        let nonneg =
            |name: &'static str, x: R, hi: f64| ParamError::check(name, f(x), 0.0, hi, false);
        pos("hem.k_r", raw.k_r, 1e9)?;
        nonneg("hem.c_r", raw.c_r, 1e7)?;
        pos("hem.a_m", raw.a_m, 1.0)?;
        pos("hem.a_p", raw.a_p, 1.0)?;
        nonneg("hem.a_b", raw.a_b, 1.0)?;
        pos("hem.a_d", raw.a_d, 1.0)?;
        pos("hem.c_1", raw.c_1, 1e-3)?;
        pos("hem.c_2", raw.c_2, 1e-3)?;
        pos("hem.c_b", raw.c_b, 1e-3)?;
        pos("hem.i_i", raw.i_i, 1e12)?;
        nonneg("hem.r_i", raw.r_i, 1e14)?;
        nonneg("hem.r_i_turb", raw.r_i_turb, 1e18)?;
        pos("hem.i_d", raw.i_d, 1e12)?;
        nonneg("hem.r_d", raw.r_d, 1e14)?;
        nonneg("hem.r_d_turb", raw.r_d_turb, 1e18)?;
        pos("hem.i_b", raw.i_b, 1e12)?;
        nonneg("hem.r_b", raw.r_b, 1e14)?;
        nonneg("hem.r_b_turb", raw.r_b_turb, 1e18)?;
        pos("hem.x_dmax", raw.x_dmax, 0.1)?;
        nonneg("hem.r_0", raw.r_0, 1e16)?;
        pos("hem.x_0", raw.x_0, 0.1)?;
        pos("hem.q_0", raw.q_0, 1.0)?;
        pos("hem.p_0", raw.p_0, 1e9)?;
        pos("hem.x_1", raw.x_1, 0.1)?;
        if raw.bell {
            // The upper end must pump into the upper chamber: A_m − A_b > 0, and into
            // the bell chamber no negative volume: A_p − (A_m − A_b) ≥ 0.
            let am = f(raw.a_m);
            // A relative slack of 1e-12 absorbs the rounding of A_m − A_p.
            let lo = (am - f(raw.a_p) - 1e-12 * am).max(0.0);
            let ab = f(raw.a_b);
            if !(ab >= lo && ab < am) {
                return Err(ParamError {
                    field: "hem.a_b",
                    value: ab,
                    min: lo,
                    max: am,
                    min_exclusive: false,
                });
            }
        } else {
            ParamError::check("hem.a_m", f(raw.a_m), f(raw.a_d), 1.0, true)?;
        }
        Ok(HemParams { raw })
    }

    /// The validated values.
    pub fn raw(&self) -> &HemRaw<R> {
        &self.raw
    }

    /// Area pumping into the upper chamber, `A_m − A_b` (m²) (eq. (2)); `A_m` with
    /// the bell plate disabled.
    pub fn upper_pumping_area(&self) -> R {
        if self.raw.bell {
            self.raw.a_m - self.raw.a_b
        } else {
            self.raw.a_m
        }
    }

    /// Area pumping into the bell chamber, `A_p − (A_m − A_b)` (m²) (eqs. (1), (9)).
    pub fn bell_pumping_area(&self) -> R {
        if self.raw.bell {
            self.raw.a_p - (self.raw.a_m - self.raw.a_b)
        } else {
            R::ZERO
        }
    }

    /// End-stop resistance `R_0·exp((X_d/X_0)·atan(Q_d/Q_0))` of eq. (5) (N·s/m⁵).
    pub fn end_stop_resistance(&self, x_d: R, q_d: R) -> R {
        let p = &self.raw;
        let expo = (x_d / p.x_0) * (q_d / p.q_0).atan();
        let expo = R::min_of(expo, R::of(END_STOP_EXPONENT_CAP));
        p.r_0 * expo.exp()
    }

    /// Equivalent decoupler area `A_d-fnc` of eq. (8) (m²).
    pub fn a_d_fnc(&self, s: &[R; HEM_STATES]) -> R {
        self.a_d_fnc_and_partials(s).0
    }

    /// `A_d-fnc` of eq. (8) with `∂A_d-fnc/∂(P_1 − P_2)` (m²/Pa) and `∂A_d-fnc/∂X_d`
    /// (m).
    fn a_d_fnc_and_partials(&self, s: &[R; HEM_STATES]) -> (R, R, R) {
        let p = &self.raw;
        match p.decoupler {
            Decoupler::Locked => (R::ZERO, R::ZERO, R::ZERO),
            Decoupler::Free => (p.a_d, R::ZERO, R::ZERO),
            Decoupler::Nonlinear => {
                let [_, p_1, p_2, _, _, _, x_d] = *s;
                let u = (p_1 - p_2) / p.p_0;
                let au = u.atan();
                let two_over_pi = R::of(2.0) / R::PI;
                let arg = (two_over_pi * x_d * au - p.x_dmax) / p.x_1;
                let a = p.a_d / R::PI * (R::PI * R::of(0.5) - arg.atan());
                let da_darg = -(p.a_d / R::PI) / (R::ONE + arg * arg);
                let darg_ddp = two_over_pi * x_d / (p.p_0 * (R::ONE + u * u)) / p.x_1;
                let darg_dx = two_over_pi * au / p.x_1;
                (a, da_darg * darg_ddp, da_darg * darg_dx)
            }
        }
    }

    /// Time derivatives of the fluid state, eqs. (1)–(6), for an upper-end velocity
    /// `xe_dot` (m/s).
    pub fn fluid_derivatives(&self, s: &[R; HEM_STATES], xe_dot: R, ds: &mut [R; HEM_STATES]) {
        *ds = self.fluid_eval(s, xe_dot, None);
    }

    /// Time derivatives of the fluid state, eqs. (1)–(6), and their analytic partial
    /// derivatives ([`FluidPartials`], with those of the force of eq. (9); the
    /// `transmitted` partials of eq. (7) stay zero: they cost two arc tangents that
    /// a model whose Jacobian does not hold `F_T` should not pay, see
    /// [`transmitted_force_partials`](Self::transmitted_force_partials)).
    ///
    /// The partials are written into `jp` in place: every entry that can be non-zero
    /// for this mount is written, the others are left as they are, so pass a
    /// [`FluidPartials::default`] or one last used with the same mount.
    pub fn fluid_derivatives_and_partials(
        &self,
        s: &[R; HEM_STATES],
        xe_dot: R,
        ds: &mut [R; HEM_STATES],
        jp: &mut FluidPartials<R>,
    ) {
        *ds = self.fluid_eval(s, xe_dot, Some((jp, true)));
    }

    /// [`fluid_derivatives_and_partials`](Self::fluid_derivatives_and_partials)
    /// rewriting only the partials that depend on the state (the flow-dependent
    /// diagonals of eqs. (4)–(6), the end stop's `∂Q̇_d/∂X_d` and the bell passage's
    /// `∂Q̇_b/∂ẋ_e`) in a `jp` that the full function filled before for this mount:
    /// the others are constants of the parameters. What a fixed-step ECU loop runs.
    pub fn fluid_derivatives_and_varying_partials(
        &self,
        s: &[R; HEM_STATES],
        xe_dot: R,
        ds: &mut [R; HEM_STATES],
        jp: &mut FluidPartials<R>,
    ) {
        *ds = self.fluid_eval(s, xe_dot, Some((jp, false)));
    }

    /// Eqs. (1)–(6), each beside its partial derivatives (written into `jp` when
    /// given: all of them, or with `false` only those that depend on the state).
    fn fluid_eval(
        &self,
        s: &[R; HEM_STATES],
        xe_dot: R,
        jp: Option<(&mut FluidPartials<R>, bool)>,
    ) -> [R; HEM_STATES] {
        let p = &self.raw;
        let two = R::of(2.0);
        let [p_b, p_1, p_2, q_b, q_i, q_d, x_d] = *s;
        let (q_b, p_b) = if p.bell {
            (q_b, p_b)
        } else {
            (R::ZERO, R::ZERO)
        };
        let moving = p.decoupler != Decoupler::Locked;
        let q_d = if moving { q_d } else { R::ZERO };
        // (4) inertia track; ∂(R Q_i)/∂Q_i = R_i + 2 R'_i |Q_i|
        let dq_i = (p_1 - p_2 - (p.r_i + p.r_i_turb * q_i.abs()) * q_i) / p.i_i;
        let r_qi = p.r_i + two * p.r_i_turb * q_i.abs();
        // (5) decoupler: R = R_d + R'_d |Q_d| + R_0 e^E, E = min((X_d/X_0)·atan(Q_d/Q_0), cap);
        // `r_qd`, `r_xd`: ∂(R·Q_d)/∂Q_d and ∂(R·Q_d)/∂X_d.
        let (dq_d, dx_d, r_qd, r_xd) = match p.decoupler {
            Decoupler::Locked => (R::ZERO, R::ZERO, R::ZERO, R::ZERO),
            Decoupler::Free => (
                (p_1 - p_2 - p.r_d * q_d) / p.i_d,
                q_d / p.a_d,
                p.r_d,
                R::ZERO,
            ),
            Decoupler::Nonlinear => {
                let u = q_d / p.q_0;
                let a = u.atan();
                let xr = x_d / p.x_0;
                let e_raw = xr * a;
                let cap = R::of(END_STOP_EXPONENT_CAP);
                let r_end = p.r_0 * R::min_of(e_raw, cap).exp();
                let r = p.r_d + p.r_d_turb * q_d.abs() + r_end;
                let (de_dq, de_dx) = if e_raw < cap {
                    (xr / (p.q_0 * (R::ONE + u * u)), a / p.x_0)
                } else {
                    (R::ZERO, R::ZERO)
                };
                (
                    (p_1 - p_2 - r * q_d) / p.i_d,
                    q_d / p.a_d,
                    p.r_d + two * p.r_d_turb * q_d.abs() + r_end * (R::ONE + q_d * de_dq),
                    q_d * r_end * de_dx,
                )
            }
        };
        // (6) bell passage, relative flow through the gap Q_b + A_b ẋ_e; (1) bell chamber
        let a_u = self.upper_pumping_area();
        let a_bp = self.bell_pumping_area();
        let (dp_b, dq_b, r_qb) = if p.bell {
            let q_rel = q_b + p.a_b * xe_dot;
            let dq_b = (p_1 - p_b - (p.r_b + p.r_b_turb * q_rel.abs()) * q_rel) / p.i_b;
            let dp_b = (q_b + a_bp * xe_dot) / p.c_b;
            (dp_b, dq_b, p.r_b + two * p.r_b_turb * q_rel.abs())
        } else {
            (R::ZERO, R::ZERO, R::ZERO)
        };
        // (2) upper chamber, (3) lower chamber
        let dp_1 = (a_u * xe_dot - q_b - q_i - q_d) / p.c_1;
        let dp_2 = (q_i + q_d) / p.c_2;
        if let Some((j, constants)) = jp {
            let one = R::ONE;
            let d = &mut j.ds_ds;
            // rows [P_B, P_1, P_2, Q_B, Q_I, Q_D, X_D], columns likewise
            // State-dependent: the flow-dependent diagonals and the end stop.
            if p.bell {
                d[Q_B][Q_B] = -r_qb / p.i_b;
                j.ds_dv[Q_B] = -r_qb * p.a_b / p.i_b;
            }
            d[Q_I][Q_I] = -r_qi / p.i_i;
            if moving {
                d[Q_D][Q_D] = -r_qd / p.i_d;
                d[Q_D][X_D] = -r_xd / p.i_d;
            }
            if constants {
                if p.bell {
                    d[P_B][Q_B] = one / p.c_b;
                    j.ds_dv[P_B] = a_bp / p.c_b;
                    d[P_1][Q_B] = -one / p.c_1;
                    d[Q_B][P_B] = -one / p.i_b;
                    d[Q_B][P_1] = one / p.i_b;
                }
                d[P_1][Q_I] = -one / p.c_1;
                j.ds_dv[P_1] = a_u / p.c_1;
                d[P_2][Q_I] = one / p.c_2;
                d[Q_I][P_1] = one / p.i_i;
                d[Q_I][P_2] = -one / p.i_i;
                if moving {
                    d[P_1][Q_D] = -one / p.c_1;
                    d[P_2][Q_D] = one / p.c_2;
                    d[Q_D][P_1] = one / p.i_d;
                    d[Q_D][P_2] = -one / p.i_d;
                    d[X_D][Q_D] = one / p.a_d;
                }
                // (9) F_u = A_u P_1 + A_bp P_b
                j.upper[P_1] = a_u;
                if p.bell {
                    j.upper[P_B] = a_bp;
                }
            }
        }
        [dp_b, dp_1, dp_2, dq_b, dq_i, dq_d, dx_d]
    }

    /// `∂F_T/∂s` of the fluid part of eq. (7):
    /// `F_T = (A_m − A_d-fnc)(P_1 − P_2) + A_m P_2 + A_d R_d(Q_d) Q_d − (A_m − A_p) P_b`.
    pub fn transmitted_force_partials(&self, s: &[R; HEM_STATES]) -> [R; HEM_STATES] {
        let p = &self.raw;
        let [_, p_1, p_2, _, _, q_d, _] = *s;
        let (a_fnc, da_ddp, da_dx) = self.a_d_fnc_and_partials(s);
        let dp = p_1 - p_2;
        let mut t = [R::ZERO; HEM_STATES];
        t[P_1] = p.a_m - a_fnc - dp * da_ddp;
        t[P_2] = a_fnc + dp * da_ddp;
        t[X_D] = -dp * da_dx;
        if p.decoupler != Decoupler::Locked {
            t[Q_D] = p.a_d * (p.r_d + R::of(2.0) * p.r_d_turb * q_d.abs());
        }
        if p.bell {
            t[P_B] = -(p.a_m - p.a_p);
        }
        t
    }

    /// Rubber force `C_r ẋ_e + K_r x_e` (N), common to eqs. (7) and (9).
    pub fn rubber_force(&self, xe: R, xe_dot: R) -> R {
        self.raw.c_r * xe_dot + self.raw.k_r * xe
    }

    /// Fluid part of the force transmitted to the base, eq. (7) without the rubber
    /// terms (N).
    pub fn fluid_transmitted_force(&self, s: &[R; HEM_STATES]) -> R {
        let p = &self.raw;
        let [p_b, p_1, p_2, _, _, q_d, _] = *s;
        let p_b = if p.bell { p_b } else { R::ZERO };
        let q_d = if p.decoupler == Decoupler::Locked {
            R::ZERO
        } else {
            q_d
        };
        (p.a_m - self.a_d_fnc(s)) * (p_1 - p_2)
            + p.a_m * p_2
            + p.a_d * (p.r_d + p.r_d_turb * q_d.abs()) * q_d
            - (p.a_m - p.a_p) * p_b
    }

    /// Force transmitted to the base, eq. (7) (N, along the compression direction).
    pub fn transmitted_force(&self, s: &[R; HEM_STATES], xe: R, xe_dot: R) -> R {
        self.rubber_force(xe, xe_dot) + self.fluid_transmitted_force(s)
    }

    /// Fluid part of the force on the upper end, eq. (9) without the rubber terms (N).
    pub fn fluid_upper_force(&self, s: &[R; HEM_STATES]) -> R {
        let [p_b, p_1, ..] = *s;
        let p_b = if self.raw.bell { p_b } else { R::ZERO };
        self.upper_pumping_area() * p_1 + self.bell_pumping_area() * p_b
    }

    /// Force with which the mount resists the motion of its upper end, eq. (9) (N).
    pub fn upper_force(&self, s: &[R; HEM_STATES], xe: R, xe_dot: R) -> R {
        self.rubber_force(xe, xe_dot) + self.fluid_upper_force(s)
    }

    /// Absolute tolerances of the fluid states for an expected stroke `x_ref` (m):
    /// scales of pressure, flow and disc travel that stroke produces, times `frac`.
    pub fn fluid_atol(&self, x_ref: R, frac: R) -> [R; HEM_STATES] {
        let p = &self.raw;
        let pressure = p.a_p * x_ref / p.c_1; // ≈ k_m x / A_p
        let flow = p.a_p * x_ref * R::of(2.0 * core::f64::consts::PI * 50.0);
        [
            pressure * frac,
            pressure * frac,
            pressure * frac,
            flow * frac,
            flow * frac,
            flow * frac,
            p.x_dmax * frac,
        ]
    }

    /// A copy with the five design variables of the paper scaled by `ratios`
    /// `[K_r, C_1, I_i, R_i, C_b]` (each validated to lie in `[0.5, 2]`).
    pub fn with_design(&self, ratios: &DesignRatios<R>) -> Result<Self, ParamError> {
        let mut raw = self.raw;
        let [k_r, c_1, i_i, r_i, c_b] = ratios.values();
        raw.k_r *= k_r;
        raw.c_1 *= c_1;
        raw.i_i *= i_i;
        raw.r_i *= r_i;
        raw.c_b *= c_b;
        HemParams::new(raw)
    }
}

/// Number of design variables (K_r, C_1, I_i, R_i, C_b).
pub const N_DESIGN: usize = 5;
/// Names of the design variables in configuration and messages.
pub const DESIGN_NAMES: [&str; N_DESIGN] = ["K_r", "C_1", "I_i", "R_i", "C_b"];
/// Smallest design ratio.
pub const RATIO_MIN: f64 = 0.5;
/// Largest design ratio.
pub const RATIO_MAX: f64 = 2.0;

/// Ratios of K_r, C_1, I_i, R_i, C_b to their baseline values, each in `[0.5, 2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DesignRatios<R: Real>([R; N_DESIGN]);

impl<R: Real> DesignRatios<R> {
    /// The baseline design (all ratios 1).
    pub fn baseline() -> Self {
        DesignRatios([R::ONE; N_DESIGN])
    }
    /// Validate ratios; the error names the design variable and the range [0.5, 2].
    pub fn new(values: [R; N_DESIGN]) -> Result<Self, ParamError> {
        for (name, v) in DESIGN_NAMES.iter().zip(values.iter()) {
            ParamError::check(name, v.to_f64(), RATIO_MIN, RATIO_MAX, false)?;
        }
        Ok(DesignRatios(values))
    }
    /// The ratios.
    pub fn values(&self) -> [R; N_DESIGN] {
        self.0
    }
}

/// A mount on a shaker: the upper end driven with `x_e = X·sin(ωt)`, base fixed.
/// The system for dynamic-stiffness measurements (seed Fig. 2 test set-up).
#[derive(Debug, Clone, Copy)]
pub struct Shaker<R: Real> {
    /// The mount.
    pub hem: HemParams<R>,
    /// Displacement amplitude X (m).
    pub amplitude: R,
    /// Angular frequency ω (rad/s).
    pub omega: R,
}

impl<R: Real> Shaker<R> {
    /// Imposed displacement and velocity at time `t`.
    pub fn input(&self, t: R) -> (R, R) {
        let (s, c) = (self.omega * t).sin_cos();
        (self.amplitude * s, self.amplitude * self.omega * c)
    }
    /// Force transmitted to the fixed base at `(t, s)` (N).
    pub fn transmitted_force(&self, t: R, s: &[R; HEM_STATES]) -> R {
        let (x, v) = self.input(t);
        self.hem.transmitted_force(s, x, v)
    }
}

impl<R: Real> System<R, HEM_STATES> for Shaker<R> {
    fn rhs(&self, t: R, y: &[R; HEM_STATES], dydt: &mut [R; HEM_STATES]) {
        let (_, v) = self.input(t);
        self.hem.fluid_derivatives(y, v, dydt);
    }

    fn jacobian(
        &self,
        t: R,
        y: &[R; HEM_STATES],
        jac: &mut [[R; HEM_STATES]; HEM_STATES],
        dfdt: &mut [R; HEM_STATES],
    ) -> bool {
        let (_, v) = self.input(t);
        let mut ds = [R::ZERO; HEM_STATES];
        let mut jp = FluidPartials::default();
        self.hem
            .fluid_derivatives_and_partials(y, v, &mut ds, &mut jp);
        *jac = jp.ds_ds;
        // ∂ṡ/∂t = ∂ṡ/∂ẋ_e · ẍ_e, ẍ_e = −X ω² sin ωt
        let (s, _) = (self.omega * t).sin_cos();
        let acc = -self.amplitude * self.omega * self.omega * s;
        for (o, &g) in dfdt.iter_mut().zip(jp.ds_dv.iter()) {
            *o = g * acc;
        }
        true
    }
}
