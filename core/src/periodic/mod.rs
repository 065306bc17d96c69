//! The periodic steady state of a system forced with period `T`, by Newton's
//! method on the period map (shooting), with its Floquet multipliers; and a
//! typed answer when there is no stable orbit of period `T`.
//!
//! The orbit is the fixed point of `P(s) = s(T)` for `s(0) = s`
//! (`docs/model.md`, (P1)–(P5)). From a start, each step integrates one period
//! (`pass`) with the monodromy matrix `M = ∂s(T)/∂s(0)` from the variational
//! equations (`ode/variational.rs`) and solves
//!
//! ```text
//! (M − I)·Δ = −(P(s) − s),    s ← s + λΔ
//! ```
//!
//! in the weighted units of the integrator's tolerances (`Δ̂_i = Δ_i / w_i`,
//! `w_i = atol_i + rtol·|s_i|`), with `λ` backtracked (halved, down to
//! 1/64) when the residual does not fall by `λ/4` or the trial's integration
//! fails. `M` is recomputed on a pass after any step that did not reduce the
//! residual fourfold; otherwise the last one is kept (a chord step). Far from
//! the orbit each pass is error-controlled and records its steps ([`Grid`]);
//! once the correction is below [`Shooting::replay_below`] the passes replay
//! that sequence, so that the period map is smooth and Newton's method
//! converges to the fixed point of one discrete map — unless a replayed step
//! errs by more than [`Shooting::replay_error`] times the tolerance, when the
//! steps are recorded again. Converged: the weighted RMS of `Δ̂` at most
//! [`Shooting::tolerance`].
//!
//! Then the Floquet multipliers (`floquet.rs`, the eigenvalues of `M`) decide:
//! all within the unit circle (or within [`Shooting::margin`] of `+1`, a
//! family of orbits along a conserved quantity) is an [`Orbit`]; one beyond it
//! is a [`NoOrbit`] that names the instability — below `−1` a period doubling,
//! a complex pair a beating (quasi-periodic) response, above `+1` a saddle. The
//! response itself over [`Shooting::evidence_periods`] periods from the start
//! (`classify.rs`) gives the evidence, and when that response has settled on
//! another orbit of period `T` (a jump) the search starts again from it. When
//! Newton's method makes no progress, the response alone decides: it repeats
//! after `m ≥ 2` periods (a subharmonic) or it does not repeat at all.

mod classify;
mod floquet;
mod newton;
mod pass;
mod shooter;

pub use classify::Response;
pub use floquet::{eigenvalues, Multiplier};
pub use pass::Grid;
pub use shooter::Shooter;

use crate::error::OdeError;
use crate::real::Real;

/// What the search hands out while it integrates: each pass begins with
/// [`begin`](Self::begin), then gives the state at `t_k = kT/n`, `k = 1 … n`
/// (`n` = [`Shooting::samples`]) and, on a pass with columns, each column at
/// each sample. The last complete pass before [`Shooter::orbit`] returns an
/// orbit is the pass from the orbit's state.
pub trait PeriodObserver<R: Real, const N: usize> {
    /// A pass begins from `start`.
    fn begin(&mut self, _start: &[R; N]) {}
    /// The state at sample `k` (time `t`).
    fn state(&mut self, _k: usize, _t: R, _y: &[R; N]) {}
    /// Column `j` of the variational equations at sample `k` (after
    /// [`state`](Self::state) for that sample).
    fn column(&mut self, _k: usize, _j: usize, _z: &[R; N]) {}
}

impl<R: Real, const N: usize> PeriodObserver<R, N> for () {}

/// How to search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shooting<R: Real, const N: usize> {
    /// Absolute weights of the norm (each state's unit): the integrator's.
    pub atol: [R; N],
    /// Relative weight of the norm: the integrator's.
    pub rtol: R,
    /// Converged when the weighted RMS of the Newton correction is at most this.
    pub tolerance: R,
    /// Passes from which on the steps are replayed, in units of the norm.
    pub replay_below: R,
    /// The largest error norm of a replayed step before the steps are recorded
    /// again (the controller accepts up to 1).
    pub replay_error: R,
    /// The most one-period integrations of one Newton search (there are at
    /// most two, the second from where the evidence's response settled: a
    /// search costs at most `2·max_periods + evidence_periods` periods).
    pub max_periods: u32,
    /// Periods of the response integrated for the evidence when there is no
    /// stable orbit.
    pub evidence_periods: u32,
    /// A multiplier of modulus above `1 + margin` is unstable; one within
    /// `margin` of `+1` neutral.
    pub margin: R,
    /// Samples per period handed to the observer (0: none).
    pub samples: usize,
    /// Passes that bring a monodromy matrix take it over every `coarse`-th
    /// step of the pass (1: every step, on the pass itself): a matrix for
    /// Newton's steps at a fraction of the work, in a pass of its own.
    pub coarse: usize,
    /// The monodromy matrix of the search's passes exact to the method's
    /// order (`true`), or first-order in the step at half the work (`false`,
    /// the default: enough for Newton's steps and for the multipliers;
    /// `ode/variational.rs`).
    pub exact_monodromy: bool,
    /// Keep the monodromy matrix far from the orbit too, while the residual
    /// falls fourfold a step (a chord method); `false`: a fresh one on every
    /// pass while the correction exceeds [`replay_below`](Self::replay_below).
    pub chord: bool,
}

impl<R: Real, const N: usize> Shooting<R, N> {
    /// The defaults for the integrator's tolerances `atol`, `rtol`:
    /// correction `1e-2`, replay below `10`, replayed step error `2`, 40
    /// periods per search, evidence over 24, margin `1e-3`, no samples.
    pub fn new(atol: [R; N], rtol: R) -> Self {
        Shooting {
            atol,
            rtol,
            tolerance: R::of(1e-2),
            replay_below: R::of(10.0),
            replay_error: R::of(2.0),
            max_periods: 40,
            evidence_periods: 24,
            margin: R::of(1e-3),
            samples: 0,
            chord: false,
            exact_monodromy: false,
            coarse: 1,
        }
    }

    /// Weighted RMS of `d` against the larger of two states.
    pub fn norm(&self, d: &[R; N], a: &[R; N], b: &[R; N]) -> R {
        let mut s = R::ZERO;
        for (((d, w), a), b) in d.iter().zip(self.atol.iter()).zip(a.iter()).zip(b.iter()) {
            let scale = *w + self.rtol * R::max_of(a.abs(), b.abs());
            let r = if scale > R::ZERO { *d / scale } else { *d };
            s += r * r;
        }
        (s / R::of_usize(N.max(1))).sqrt()
    }

    /// The weights of the norm, `atol_i + rtol·max(|a_i|, |b_i|)`.
    pub fn weights(&self, a: &[R; N], b: &[R; N]) -> [R; N] {
        let mut w = [R::ONE; N];
        for (((o, &at), &x), &y) in w
            .iter_mut()
            .zip(self.atol.iter())
            .zip(a.iter())
            .zip(b.iter())
        {
            let s = at + self.rtol * R::max_of(x.abs(), y.abs());
            *o = if s > R::ZERO { s } else { R::ONE };
        }
        w
    }
}

/// The work of one search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Work {
    /// One-period integrations.
    pub periods: u32,
    /// Of them, with the monodromy matrix.
    pub monodromies: u32,
    /// Of them, error-controlled with their steps recorded.
    pub recorded: u32,
    /// Newton steps taken (accepted iterates).
    pub newton: u32,
    /// Backtracked trials.
    pub backtracks: u32,
}

/// A stable periodic orbit of period `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit<R: Real, const N: usize> {
    /// `s(0)` on the orbit: the start of the last pass.
    pub state: [R; N],
    /// `s(T)` of that pass.
    pub end: [R; N],
    /// The monodromy matrix (row = component of `s(T)`).
    pub monodromy: [[R; N]; N],
    /// Its eigenvalues, by decreasing modulus.
    pub multipliers: [Multiplier<R>; N],
    /// Multipliers within the margin of `+1` (neutral: a family of orbits).
    pub neutral: usize,
    /// Weighted RMS of `s(T) − s(0)` of the last pass.
    pub residual: R,
    /// Weighted RMS of the last Newton correction: the estimated distance of
    /// `state` from the fixed point.
    pub correction: R,
    /// What the search took.
    pub work: Work,
}

/// Why there is no stable orbit of period `T` (or no search).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NoOrbit<R: Real> {
    /// The integration from the start failed.
    Integration(OdeError),
    /// A period needs more steps than the grid's buffer holds.
    Workspace {
        /// Steps it needed.
        steps: usize,
    },
    /// An orbit of period `T` exists but a real multiplier below `−1` repels
    /// from it: the response doubles its period (a subharmonic of `2T`).
    PeriodDoubling {
        /// That multiplier.
        multiplier: R,
        /// The response from the start.
        response: Response<R>,
    },
    /// An orbit of period `T` exists but a complex pair of multipliers of
    /// modulus above 1 (or on the unit circle, undamped) repels from it or
    /// circles it: the response beats, quasi-periodic, at `angle / (2πT)`.
    Beating {
        /// The multiplier of the pair with positive angle.
        multiplier: Multiplier<R>,
        /// The response from the start.
        response: Response<R>,
    },
    /// An orbit of period `T` exists but a real multiplier above `+1` repels
    /// from it, and the response did not settle on another.
    Saddle {
        /// That multiplier.
        multiplier: R,
        /// The response from the start.
        response: Response<R>,
    },
    /// No orbit of period `T` found; the response repeats after `order`
    /// periods.
    Subharmonic {
        /// The period of the response in periods of the forcing (2 … 4).
        order: u32,
        /// The response from the start.
        response: Response<R>,
    },
    /// No orbit of period `T` found and the response does not repeat within
    /// 4 periods: quasi-periodic, irregular or still drifting.
    Aperiodic {
        /// The last Newton correction (weighted RMS).
        correction: R,
        /// The response from the start.
        response: Response<R>,
    },
}

/// A search that ended without a stable orbit: why, and what it took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicError<R: Real> {
    /// Why.
    pub why: NoOrbit<R>,
    /// The work done.
    pub work: Work,
}

impl<R: Real> core::fmt::Display for NoOrbit<R> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            NoOrbit::Integration(e) => write!(f, "the integration failed: {e:?}"),
            NoOrbit::Workspace { steps } => {
                write!(f, "one period needs {steps} steps, more than the buffer holds")
            }
            NoOrbit::PeriodDoubling { multiplier, .. } => write!(
                f,
                "no stable response of the forcing's period: a Floquet multiplier of {:.4} (below −1) doubles the period",
                multiplier.to_f64()
            ),
            NoOrbit::Beating { multiplier, .. } => write!(
                f,
                "no stable response of the forcing's period: a pair of Floquet multipliers of modulus {:.4} at ±{:.4} rad per period makes it beat",
                multiplier.modulus().to_f64(),
                multiplier.angle().to_f64()
            ),
            NoOrbit::Saddle { multiplier, .. } => write!(
                f,
                "the response of the forcing's period is unstable (a Floquet multiplier of {:.4} above +1)",
                multiplier.to_f64()
            ),
            NoOrbit::Subharmonic { order, .. } => write!(
                f,
                "no response of the forcing's period: the response repeats every {order} periods"
            ),
            NoOrbit::Aperiodic { .. } => write!(
                f,
                "no response of the forcing's period: the response does not repeat within 4 periods"
            ),
        }
    }
}

/// The start `S(0)` of the periodic solution of the variational equations,
/// `S(0) = (I − M)⁻¹·Z(T)`, for the column `z_end = Z(T)` of a pass from
/// `Z(0) = 0` with the monodromy matrix `m` (`docs/model.md`, (F5)): the
/// sensitivity of the orbit's start to the column's parameter. Solved in the
/// weights `w` as Newton's corrections are, neutral directions (a conserved
/// quantity, which a parameter does not move along the orbit) left out;
/// `None` when the decomposition fails.
pub fn periodic_start<R: Real, const N: usize>(
    m: &[[R; N]; N],
    z_end: &[R; N],
    w: &[R; N],
) -> Option<[R; N]> {
    newton::correction(m, z_end, w).map(|(s, _)| s)
}
