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
//!
//! Files: this one holds the state, the validated parameters, eqs. (1)–(9) with
//! their partial derivatives and the fluid's energy; `block.rs` the mount's block
//! of a Rosenbrock matrix,
//! solved along its sparsity; `params.rs` the raw parameters, their baseline and
//! their validation; `design.rs` the paper's design ratios; `shaker.rs` the mount on
//! a test rig; `switchable/` the second, valve-switched inertia track and the
//! border it adds to the block; `sensitivity.rs` the equations' partial
//! derivatives in the parameters.

use crate::real::Real;

mod block;
mod design;
mod params;
mod sensitivity;
mod shaker;
mod switchable;

pub(crate) use block::regular_pivots;
pub use block::FluidBlock;
pub use design::{
    Design, DesignRatios, DESIGN_INDICES, DESIGN_NAMES, N_DESIGN, RATIO_MAX, RATIO_MIN,
};
pub use params::{
    hem_index, hem_parameter, Decoupler, HemParamSpec, HemRaw, HEM_PARAMETERS, HEM_VALUES,
    HEM_VALUE_NAMES,
};
pub use shaker::{Shaker, ShakerSolve};
pub use switchable::{
    SwitchableBlock, Track, TrackBorder, TrackPartials, TrackRaw, Q_S, TRACK_PARAMETERS,
    TRACK_STATES, TRACK_STATE_NAMES, TRACK_VALUES, U_V, VALVE_OPENING_MIN,
};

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

/// Validated mount parameters: a `HemParams` that exists is physically valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemParams<R: Real> {
    raw: HemRaw<R>,
    areas: Areas<R>,
}

/// The pumping areas of eqs. (1), (2) and (9), computed once at validation:
/// `A_m − A_b` (`A_m` without the bell plate) and `A_p − (A_m − A_b)` (zero).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Areas<R: Real> {
    a_u: R,
    a_bp: R,
}

impl<R: Real> Areas<R> {
    fn of(p: &HemRaw<R>) -> Self {
        if p.bell {
            Areas {
                a_u: p.a_m - p.a_b,
                a_bp: p.a_p - (p.a_m - p.a_b),
            }
        } else {
            Areas {
                a_u: p.a_m,
                a_bp: R::ZERO,
            }
        }
    }
}

/// The end-stop term of eq. (5) at one disc state: the resistance `R_0·e^E`,
/// `E = min((X_d/X_0)·atan(Q_d/Q_0), cap)`, and what the partial derivatives of `E`
/// take ([`EndStop::exponent_partials`], computed only where a Jacobian needs them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndStop<R: Real> {
    /// `R_0·e^E` (N·s/m⁵).
    pub resistance: R,
    /// `Q_d/Q_0`, `X_d/X_0`, `atan(Q_d/Q_0)`, `Q_0`, `X_0`.
    u: R,
    xr: R,
    atan_u: R,
    q_0: R,
    x_0: R,
    /// The exponent is held at the cap.
    held: bool,
}

impl<R: Real> EndStop<R> {
    /// `∂E/∂Q_d = (X_d/X_0)/(Q_0·(1 + (Q_d/Q_0)²))` (s/m³) and
    /// `∂E/∂X_d = atan(Q_d/Q_0)/X_0` (1/m); both zero where the cap holds.
    pub fn exponent_partials(&self) -> (R, R) {
        if self.held {
            (R::ZERO, R::ZERO)
        } else {
            let u = self.u;
            (
                self.xr / (self.q_0 * (R::ONE + u * u)),
                self.atan_u / self.x_0,
            )
        }
    }
}

/// The largest exponent the end-stop term of eq. (5) may reach; beyond it the term
/// is held (e^60 ≈ 1.1e26 keeps `R_0·e^x·Q_d` finite in f32 and f64).
pub const END_STOP_EXPONENT_CAP: f64 = 60.0;
impl<R: Real> HemParams<R> {
    /// Validated raw values into parameters (see [`HemParams::new`]).
    fn of_valid(raw: HemRaw<R>) -> Self {
        HemParams {
            raw,
            areas: Areas::of(&raw),
        }
    }

    /// The validated values.
    pub fn raw(&self) -> &HemRaw<R> {
        &self.raw
    }

    /// Area pumping into the upper chamber, `A_m − A_b` (m²) (eq. (2)); `A_m` with
    /// the bell plate disabled.
    pub fn upper_pumping_area(&self) -> R {
        self.areas.a_u
    }

    /// Area pumping into the bell chamber, `A_p − (A_m − A_b)` (m²) (eqs. (1), (9));
    /// zero with the bell plate disabled.
    pub fn bell_pumping_area(&self) -> R {
        self.areas.a_bp
    }

    /// The end-stop term of eq. (5) at disc displacement `x_d` (m) and flow `q_d`
    /// (m³/s).
    pub fn end_stop(&self, x_d: R, q_d: R) -> EndStop<R> {
        let p = &self.raw;
        let u = q_d / p.q_0;
        let atan_u = u.atan();
        let xr = x_d / p.x_0;
        let e = xr * atan_u;
        let cap = R::of(END_STOP_EXPONENT_CAP);
        EndStop {
            resistance: p.r_0 * R::min_of(e, cap).exp(),
            u,
            xr,
            atan_u,
            q_0: p.q_0,
            x_0: p.x_0,
            held: e.partial_cmp(&cap) != Some(core::cmp::Ordering::Less),
        }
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
        // (5) decoupler: R = R_d + R'_d |Q_d| + the end stop
        let (dq_d, dx_d, stop) = match p.decoupler {
            Decoupler::Locked => (R::ZERO, R::ZERO, None),
            Decoupler::Free => ((p_1 - p_2 - p.r_d * q_d) / p.i_d, q_d / p.a_d, None),
            Decoupler::Nonlinear => {
                let stop = self.end_stop(x_d, q_d);
                let r = p.r_d + p.r_d_turb * q_d.abs() + stop.resistance;
                ((p_1 - p_2 - r * q_d) / p.i_d, q_d / p.a_d, Some(stop))
            }
        };
        // (6) bell passage, relative flow through the gap Q_b + A_b ẋ_e; (1) bell chamber
        let Areas { a_u, a_bp } = self.areas;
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
                // ∂(R·Q_d)/∂Q_d and ∂(R·Q_d)/∂X_d
                let (r_qd, r_xd) = match stop {
                    Some(e) => {
                        let (de_dq, de_dx) = e.exponent_partials();
                        let r_end = e.resistance;
                        (
                            p.r_d + two * p.r_d_turb * q_d.abs() + r_end * (one + q_d * de_dq),
                            q_d * r_end * de_dx,
                        )
                    }
                    None => (p.r_d, R::ZERO),
                };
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

    /// Energy stored in the fluid (J): `½ C P²` of each chamber and `½ I Q²` of each
    /// passage this mount has (the bell chamber and passage with the bell plate,
    /// the decoupler's flow unless it is locked; the disc itself stores none, eq. (6)
    /// has no spring). The models add it to the kinetic energy of their masses and
    /// the elastic energy of their springs.
    pub fn fluid_energy(&self, s: &[R; HEM_STATES]) -> R {
        let p = &self.raw;
        let half = R::of(0.5);
        let [p_b, p_1, p_2, q_b, q_i, q_d, _] = *s;
        let mut e = half * (p.c_1 * p_1 * p_1 + p.c_2 * p_2 * p_2);
        e += half * p.i_i * q_i * q_i;
        if p.decoupler != Decoupler::Locked {
            e += half * p.i_d * q_d * q_d;
        }
        if p.bell {
            e += half * (p.c_b * p_b * p_b + p.i_b * q_b * q_b);
        }
        e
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
}
