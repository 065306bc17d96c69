//! Model No. 1 on switchable mounts (`docs/model.md` §24): the full vehicle of
//! `full.rs` with each hydraulic mount's second inertia track and valve, the
//! core's eqs. (S1)–(S5) ([`Track`]), all three valves on one command held
//! between control periods.
//!
//! State (53): model No. 1's 47, then `[Q_s, u]` of mounts 1, 2, 3. Model No. 1's
//! equations are evaluated by [`FullVehicleModel`] itself; this file adds only the
//! tracks: (S4) into each mount's `P_1`, `P_2` rows, (S1) and (S3) into the track's
//! own rows. The seat acceleration and the mounts' forces are model No. 1's (S5).
//! [`SwitchableFullSolve`] solves the Rosenbrock systems through model No. 1's own
//! [`VehicleSolve`] bordered three times by the core's [`TrackBorder`] (mount 1's
//! track around model No. 1, mount 2's around that, mount 3's around that). With
//! the valves sealed every operation on the first 47 states is model No. 1's.

use hemopt_core::error::OdeError;
use hemopt_core::hem::{
    HemParams, Track, TrackBorder, TrackPartials, HEM_STATES, P_1, P_2, TRACK_STATES,
};
use hemopt_core::objective::Model;
use hemopt_core::ode::{LinearSolve, System};

use super::full::{FullVehicleModel, FULL_DOF, FULL_STATES};
use super::{VehicleSolve, MOUNTS};

/// States of model No. 1 on switchable mounts: 47 + 3 × 2.
pub const SWITCHABLE_FULL_STATES: usize = FULL_STATES + MOUNTS * TRACK_STATES;

/// Names of its states: model No. 1's, then each mount's track.
pub const SWITCHABLE_FULL_STATE_NAMES: [&str; SWITCHABLE_FULL_STATES] = {
    let base = super::full::FULL_STATE_NAMES;
    let tracks = ["m1_q_s", "m1_u_v", "m2_q_s", "m2_u_v", "m3_q_s", "m3_u_v"];
    let mut out = [""; SWITCHABLE_FULL_STATES];
    let mut i = 0;
    while i < FULL_STATES {
        out[i] = base[i];
        i += 1;
    }
    while i < SWITCHABLE_FULL_STATES {
        out[i] = tracks[i - FULL_STATES];
        i += 1;
    }
    out
};

/// Index of mount `i`'s `P_1` and `P_2` in model No. 1's state.
fn pressures(i: usize) -> (usize, usize) {
    let o = 2 * FULL_DOF + i * HEM_STATES;
    (o + P_1, o + P_2)
}

/// Index of mount `i`'s track states in the whole state.
fn track_at(i: usize) -> usize {
    FULL_STATES + i * TRACK_STATES
}

/// Model No. 1 on switchable mounts with the valve command it holds.
#[derive(Debug, Clone)]
pub struct SwitchableFull {
    model: FullVehicleModel,
    /// Each mount's second track (none: a mount without fluid).
    tracks: [Option<Track<f64>>; MOUNTS],
    command: f64,
}

/// The first 47 states of `y` (model No. 1's).
pub fn vehicle_state(y: &[f64; SWITCHABLE_FULL_STATES]) -> [f64; FULL_STATES] {
    std::array::from_fn(|j| y[j])
}

impl SwitchableFull {
    /// Model No. 1 `model` with the second tracks `tracks`, the valves commanded
    /// closed.
    pub fn new(model: FullVehicleModel, tracks: [Option<Track<f64>>; MOUNTS]) -> Self {
        SwitchableFull {
            model,
            tracks,
            command: 0.0,
        }
    }

    /// The valve command held (clamped to `[0, 1]` by (S1)).
    pub fn command(&self) -> f64 {
        self.command
    }

    /// Hold the valve command `c`.
    pub fn set_command(&mut self, c: f64) {
        self.command = c;
    }

    /// Model No. 1 without the tracks.
    pub fn vehicle(&self) -> &FullVehicleModel {
        &self.model
    }

    /// The tracks.
    pub fn tracks(&self) -> &[Option<Track<f64>>; MOUNTS] {
        &self.tracks
    }

    /// The seat's vertical acceleration (m/s²): model No. 1's (S5).
    pub fn seat_acceleration(&self, y: &[f64; SWITCHABLE_FULL_STATES]) -> f64 {
        self.model.seat_acceleration(&vehicle_state(y))
    }

    /// Absolute tolerances: model No. 1's, then each track's (the core's).
    pub fn atol(&self, x_ref: f64, frac: f64) -> [f64; SWITCHABLE_FULL_STATES] {
        let a = self.model.atol(x_ref, frac);
        let mut out = [0.0; SWITCHABLE_FULL_STATES];
        out[..FULL_STATES].copy_from_slice(&a);
        for (i, t) in self.tracks.iter().enumerate() {
            let o = 2 * FULL_DOF + i * HEM_STATES;
            let fluid: [f64; HEM_STATES] = std::array::from_fn(|k| a[o + k]);
            let at = match t {
                Some(t) => t.atol(&fluid, frac),
                None => [frac; TRACK_STATES],
            };
            out[track_at(i)..track_at(i) + TRACK_STATES].copy_from_slice(&at);
        }
        out
    }

    /// Each mount's fluid (after the design) and fluid state at `y`.
    fn mount(&self, i: usize, y: &[f64]) -> (&HemParams<f64>, [f64; HEM_STATES]) {
        let o = 2 * FULL_DOF + i * HEM_STATES;
        (&self.model.hems()[i], std::array::from_fn(|k| y[o + k]))
    }

    /// Each track's partials at `y`.
    fn partials(&self, y: &[f64; SWITCHABLE_FULL_STATES]) -> [TrackPartials<f64>; MOUNTS] {
        std::array::from_fn(|i| match &self.tracks[i] {
            Some(t) => {
                let q = [y[track_at(i)], y[track_at(i) + 1]];
                t.partials(self.mount(i, y).0, &q)
            }
            None => TrackPartials::default(),
        })
    }
}

impl System<f64, SWITCHABLE_FULL_STATES> for SwitchableFull {
    fn rhs(
        &self,
        t: f64,
        y: &[f64; SWITCHABLE_FULL_STATES],
        dydt: &mut [f64; SWITCHABLE_FULL_STATES],
    ) {
        let y47 = vehicle_state(y);
        let mut f = [0.0; FULL_STATES];
        self.model.rhs(t, &y47, &mut f);
        dydt[..FULL_STATES].copy_from_slice(&f);
        for (i, track) in self.tracks.iter().enumerate() {
            let o = track_at(i);
            let Some(track) = track else {
                dydt[o..o + TRACK_STATES].fill(0.0);
                continue;
            };
            let (hem, s) = self.mount(i, y);
            let fo = 2 * FULL_DOF + i * HEM_STATES;
            let mut ds: [f64; HEM_STATES] = std::array::from_fn(|k| dydt[fo + k]);
            let q = [y[o], y[o + 1]];
            let dq = track.derivatives(hem, &s, &q, self.command, &mut ds);
            dydt[fo..fo + HEM_STATES].copy_from_slice(&ds);
            dydt[o..o + TRACK_STATES].copy_from_slice(&dq);
        }
    }
}

impl Model<f64, SWITCHABLE_FULL_STATES> for SwitchableFull {
    fn output(&self, _t: f64, y: &[f64; SWITCHABLE_FULL_STATES]) -> f64 {
        self.seat_acceleration(y)
    }
}

/// Sizes of the nested borders: model No. 1, then one track more at each.
const N1: usize = FULL_STATES + TRACK_STATES;
const N2: usize = N1 + TRACK_STATES;

/// The first `A` entries of `x` and the `TRACK_STATES` after them.
fn split<const A: usize, const B: usize>(x: &[f64; B]) -> ([f64; A], [f64; TRACK_STATES]) {
    (std::array::from_fn(|j| x[j]), [x[A], x[A + 1]])
}

/// `y` and `t` joined.
fn join<const A: usize, const B: usize>(y: &[f64; A], t: &[f64; TRACK_STATES], out: &mut [f64; B]) {
    out[..A].copy_from_slice(y);
    out[A..A + TRACK_STATES].copy_from_slice(t);
}

/// [`LinearSolve`] of [`SwitchableFull`]: [`VehicleSolve`] of model No. 1 bordered
/// by mount 1's track, that by mount 2's, that by mount 3's (each a
/// [`TrackBorder`]: one solve of the inner matrix per right-hand side and one at
/// factoring). Sealed, each border is the identity on its inner rows.
#[derive(Debug, Clone, Copy, Default)]
pub struct SwitchableFullSolve {
    inner: VehicleSolve,
    tp: [TrackPartials<f64>; MOUNTS],
    b0: TrackBorder<f64, FULL_STATES>,
    b1: TrackBorder<f64, N1>,
    b2: TrackBorder<f64, N2>,
}

impl SwitchableFullSolve {
    fn solve0(&self, sys: &SwitchableFull, y: &mut [f64; FULL_STATES]) {
        LinearSolve::<f64, FULL_STATES, FullVehicleModel>::solve(&self.inner, &sys.model, y);
    }
    fn solve1(&self, sys: &SwitchableFull, x: &mut [f64; N1]) {
        let (mut y, mut t) = split::<FULL_STATES, N1>(x);
        self.b0.solve(&mut y, &mut t, |v| self.solve0(sys, v));
        join(&y, &t, x);
    }
    fn solve2(&self, sys: &SwitchableFull, x: &mut [f64; N2]) {
        let (mut y, mut t) = split::<N1, N2>(x);
        self.b1.solve(&mut y, &mut t, |v| self.solve1(sys, v));
        join(&y, &t, x);
    }
}

impl LinearSolve<f64, SWITCHABLE_FULL_STATES, SwitchableFull> for SwitchableFullSolve {
    fn jacobian(
        &mut self,
        sys: &SwitchableFull,
        t: f64,
        y: &[f64; SWITCHABLE_FULL_STATES],
        dfdt: &mut [f64; SWITCHABLE_FULL_STATES],
    ) -> Result<(), OdeError> {
        let y47 = vehicle_state(y);
        let mut d = [0.0; FULL_STATES];
        self.inner.jacobian(&sys.model, t, &y47, &mut d)?;
        self.tp = sys.partials(y);
        dfdt.fill(0.0);
        dfdt[..FULL_STATES].copy_from_slice(&d);
        Ok(())
    }

    fn restart(&mut self) {
        LinearSolve::<f64, FULL_STATES, FullVehicleModel>::restart(&mut self.inner);
    }

    fn factor(&mut self, sys: &SwitchableFull, gamma: f64) -> bool {
        if !LinearSolve::<f64, FULL_STATES, FullVehicleModel>::factor(
            &mut self.inner,
            &sys.model,
            gamma,
        ) {
            return false;
        }
        let (p1, p2) = pressures(0);
        let Some(b0) = TrackBorder::factor(&self.tp[0], gamma, p1, p2, |z| self.solve0(sys, z))
        else {
            return false;
        };
        self.b0 = b0;
        let (p1, p2) = pressures(1);
        let Some(b1) = TrackBorder::factor(&self.tp[1], gamma, p1, p2, |z| self.solve1(sys, z))
        else {
            return false;
        };
        self.b1 = b1;
        let (p1, p2) = pressures(2);
        let Some(b2) = TrackBorder::factor(&self.tp[2], gamma, p1, p2, |z| self.solve2(sys, z))
        else {
            return false;
        };
        self.b2 = b2;
        true
    }

    fn solve(&self, sys: &SwitchableFull, b: &mut [f64; SWITCHABLE_FULL_STATES]) {
        let (mut y, mut t) = split::<N2, SWITCHABLE_FULL_STATES>(b);
        self.b2.solve(&mut y, &mut t, |v| self.solve2(sys, v));
        join(&y, &t, b);
    }
}
