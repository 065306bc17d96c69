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
//! (`border.rs`)
//! solves a Rosenbrock matrix bordered by the track's two rows and columns
//! through the solve of the matrix without them (the mount's
//! [`FluidBlock`](super::FluidBlock), or a whole model's), by the Sherman–Morrison
//! formula; `tests.rs` checks both files.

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
        default: 2.327e6,
        meaning: "Second (switched) track inertance",
        source: "choice: I_i/3, open in parallel with I_i as one track of 0.25·I_i",
    },
    HemParamSpec {
        name: "r_s",
        path: "switch.r_s",
        symbol: "R_s",
        unit: "N·s/m⁵",
        min: 0.0,
        min_exclusive: false,
        max: 1e14,
        default: 2.95e7,
        meaning: "Second track laminar resistance",
        source: "choice: R_i/9 − R_v0, open in parallel with R_i as 0.1·R_i",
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

mod border;
#[cfg(test)]
mod tests;

pub use border::{SwitchableBlock, TrackBorder};
