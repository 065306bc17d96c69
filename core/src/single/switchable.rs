//! Model No. 3 on the switchable mount (`docs/model.md` §22): the paper's model
//! No. 3 ([`SingleMount`], eq. (10)) with the mount's second track and valve,
//! eqs. (S1)–(S5), and the valve command as an input held between control periods.
//!
//! State `[x_e, ẋ_e, P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d, Q_s, u]`: model No. 3's nine,
//! then the track's two. Eq. (10) and the mount's eqs. (1)–(9) are evaluated by
//! [`SingleMount`] itself; this file adds only the track. [`SwitchableSolve`]
//! solves the Rosenbrock systems through model No. 3's own [`SingleSolve`]
//! bordered by the track ([`TrackBorder`]). With the valve sealed (`u = 0`,
//! command 0) every operation on the first nine states is the paper model's, so a
//! fixed-step Rosenbrock run reproduces it bit for bit.

use super::{BaseMotion, SingleMount, SingleSolve, StillBase, SINGLE_STATES};
use crate::error::OdeError;
use crate::hem::{Track, TrackBorder, TrackPartials, HEM_STATES, P_1, P_2, TRACK_STATES};
use crate::ode::{LinearSolve, Rosenbrock, RosenbrockMethod, StepMode};
use crate::real::Real;
use crate::system::{Model, System};

/// Number of states of model No. 3 on the switchable mount.
pub const SWITCHABLE_STATES: usize = SINGLE_STATES + TRACK_STATES;

/// Where `P_1` and `P_2` sit in model No. 3's state.
const Y_P1: usize = 2 + P_1;
const Y_P2: usize = 2 + P_2;

/// Model No. 3 on the switchable mount, with the valve command `c` it holds.
#[derive(Debug, Clone, Copy)]
pub struct SwitchableSingle<R: Real, B = StillBase> {
    single: SingleMount<R, B>,
    track: Track<R>,
    command: R,
}

/// Split a state into model No. 3's and the track's.
pub fn split<R: Real>(y: &[R; SWITCHABLE_STATES]) -> ([R; SINGLE_STATES], [R; TRACK_STATES]) {
    let [a, b, c, d, e, f, g, h, i, q, u] = *y;
    ([a, b, c, d, e, f, g, h, i], [q, u])
}

/// Join model No. 3's state and the track's.
pub fn join<R: Real>(y: &[R; SINGLE_STATES], q: &[R; TRACK_STATES]) -> [R; SWITCHABLE_STATES] {
    let [a, b, c, d, e, f, g, h, i] = *y;
    let [qs, u] = *q;
    [a, b, c, d, e, f, g, h, i, qs, u]
}

impl<R: Real, B: BaseMotion<R>> SwitchableSingle<R, B> {
    /// Model No. 3 `single` with the second track `track`, the valve commanded
    /// closed.
    pub fn new(single: SingleMount<R, B>, track: Track<R>) -> Self {
        SwitchableSingle {
            single,
            track,
            command: R::ZERO,
        }
    }

    /// The same model with the valve command `c` (clamped to `[0, 1]` by (S1)).
    pub fn with_command(self, c: R) -> Self {
        SwitchableSingle { command: c, ..self }
    }

    /// The valve command held.
    pub fn command(&self) -> R {
        self.command
    }

    /// Model No. 3 without the track.
    pub fn single(&self) -> &SingleMount<R, B> {
        &self.single
    }

    /// The second track.
    pub fn track(&self) -> &Track<R> {
        &self.track
    }

    /// The track's rates into `f` (S1), (S3), and (S4) into its fluid rows.
    fn add_track(
        &self,
        y: &[R; SINGLE_STATES],
        q: &[R; TRACK_STATES],
        f: &mut [R; SINGLE_STATES],
    ) -> [R; TRACK_STATES] {
        let [_, _, fluid @ ..] = f;
        let mut ds: [R; HEM_STATES] = *fluid;
        let dq = self.track.derivatives(
            self.single.hem(),
            &SingleMount::<R, B>::fluid(y),
            q,
            self.command,
            &mut ds,
        );
        *fluid = ds;
        dq
    }

    /// Force transmitted to the ground, eq. (7) (N): the paper's (S5).
    pub fn transmitted_force(&self, y: &[R; SWITCHABLE_STATES]) -> R {
        self.single.transmitted_force(&split(y).0)
    }

    /// Absolute tolerances, model No. 3's and the track's.
    pub fn atol(&self, x_ref: R, frac: R) -> [R; SWITCHABLE_STATES] {
        let a = self.single.atol(x_ref, frac);
        let fluid = SingleMount::<R, B>::fluid(&a);
        join(&a, &self.track.atol(&fluid, frac))
    }
}

impl<R: Real, B: BaseMotion<R>> System<R, SWITCHABLE_STATES> for SwitchableSingle<R, B> {
    fn rhs(&self, t: R, y: &[R; SWITCHABLE_STATES], dydt: &mut [R; SWITCHABLE_STATES]) {
        let (y9, q) = split(y);
        let mut f = [R::ZERO; SINGLE_STATES];
        self.single.rhs(t, &y9, &mut f);
        let dq = self.add_track(&y9, &q, &mut f);
        *dydt = join(&f, &dq);
    }

    fn jacobian(
        &self,
        t: R,
        y: &[R; SWITCHABLE_STATES],
        jac: &mut [[R; SWITCHABLE_STATES]; SWITCHABLE_STATES],
        dfdt: &mut [R; SWITCHABLE_STATES],
    ) -> bool {
        let (y9, q) = split(y);
        let mut j9 = [[R::ZERO; SINGLE_STATES]; SINGLE_STATES];
        let mut d9 = [R::ZERO; SINGLE_STATES];
        if !self.single.jacobian(t, &y9, &mut j9, &mut d9) {
            return false;
        }
        let tp = self.track.partials(self.single.hem(), &q);
        let z = [R::ZERO; TRACK_STATES];
        let mut rows = [[R::ZERO; SWITCHABLE_STATES]; SWITCHABLE_STATES];
        for (r, row9) in rows.iter_mut().zip(j9.iter()) {
            *r = join(row9, &z);
        }
        let (qs, uv) = (SINGLE_STATES, SINGLE_STATES + 1);
        let mut set = |r: usize, c: usize, v: R| {
            if let Some(e) = rows.get_mut(r).and_then(|row| row.get_mut(c)) {
                *e = v;
            }
        };
        set(Y_P1, qs, tp.dp1_dq);
        set(Y_P2, qs, tp.dp2_dq);
        set(qs, Y_P1, tp.dq_dp);
        set(qs, Y_P2, -tp.dq_dp);
        set(qs, qs, tp.dq_dq);
        set(qs, uv, tp.dq_du);
        set(uv, uv, tp.du_du);
        *jac = rows;
        *dfdt = join(&d9, &z);
        true
    }
}

impl<R: Real, B: BaseMotion<R>> Model<R, SWITCHABLE_STATES> for SwitchableSingle<R, B> {
    fn output(&self, _t: R, y: &[R; SWITCHABLE_STATES]) -> R {
        self.transmitted_force(y)
    }
}

/// [`LinearSolve`] of model No. 3 on the switchable mount: [`SingleSolve`]
/// bordered by the track ([`TrackBorder`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct SwitchableSolve<R: Real> {
    inner: SingleSolve<R>,
    tp: TrackPartials<R>,
    border: TrackBorder<R, SINGLE_STATES>,
}

impl<R: Real> SwitchableSolve<R> {
    fn track_partials<B: BaseMotion<R>>(
        &mut self,
        sys: &SwitchableSingle<R, B>,
        q: &[R; TRACK_STATES],
    ) {
        self.tp = sys.track.partials(sys.single.hem(), q);
    }
}

impl<R: Real, B: BaseMotion<R>> LinearSolve<R, SWITCHABLE_STATES, SwitchableSingle<R, B>>
    for SwitchableSolve<R>
{
    fn jacobian(
        &mut self,
        sys: &SwitchableSingle<R, B>,
        t: R,
        y: &[R; SWITCHABLE_STATES],
        dfdt: &mut [R; SWITCHABLE_STATES],
    ) -> Result<(), OdeError> {
        let (y9, q) = split(y);
        let mut d9 = [R::ZERO; SINGLE_STATES];
        self.inner.jacobian(&sys.single, t, &y9, &mut d9)?;
        self.track_partials(sys, &q);
        *dfdt = join(&d9, &[R::ZERO; TRACK_STATES]);
        Ok(())
    }

    fn rhs_and_jacobian(
        &mut self,
        sys: &SwitchableSingle<R, B>,
        t: R,
        y: &[R; SWITCHABLE_STATES],
        f: &mut [R; SWITCHABLE_STATES],
        dfdt: &mut [R; SWITCHABLE_STATES],
    ) -> Result<(), OdeError> {
        let (y9, q) = split(y);
        let (mut f9, mut d9) = ([R::ZERO; SINGLE_STATES], [R::ZERO; SINGLE_STATES]);
        self.inner
            .rhs_and_jacobian(&sys.single, t, &y9, &mut f9, &mut d9)?;
        let dq = sys.add_track(&y9, &q, &mut f9);
        self.track_partials(sys, &q);
        *f = join(&f9, &dq);
        *dfdt = join(&d9, &[R::ZERO; TRACK_STATES]);
        Ok(())
    }

    fn restart(&mut self) {
        LinearSolve::<R, SINGLE_STATES, SingleMount<R, B>>::restart(&mut self.inner);
    }

    fn factor(&mut self, sys: &SwitchableSingle<R, B>, gamma: R) -> bool {
        if !self.inner.factor(&sys.single, gamma) {
            return false;
        }
        let inner = &self.inner;
        match TrackBorder::factor(&self.tp, gamma, Y_P1, Y_P2, |z| inner.solve(&sys.single, z)) {
            Some(b) => {
                self.border = b;
                true
            }
            None => false,
        }
    }

    fn solve(&self, sys: &SwitchableSingle<R, B>, b: &mut [R; SWITCHABLE_STATES]) {
        let (mut y9, mut q) = split(b);
        self.border
            .solve(&mut y9, &mut q, |y| self.inner.solve(&sys.single, y));
        *b = join(&y9, &q);
    }
}

/// The ECU integrator of model No. 3 on the switchable mount: as
/// [`ecu_integrator`](super::ecu_integrator), Rosenbrock 2(3) at the fixed step
/// `h` (s), through [`SwitchableSolve`].
pub fn switchable_ecu_integrator<R: Real>(
    h: R,
) -> Rosenbrock<R, SWITCHABLE_STATES, SwitchableSolve<R>> {
    Rosenbrock::new(
        RosenbrockMethod::Ros23,
        StepMode::Fixed(h),
        SwitchableSolve::default(),
    )
}
