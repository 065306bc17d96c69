//! The bookkeeping of the current batch: which phase the machine is in, how many
//! of the batch's points are asked and told, where each value goes, and the
//! transition once the last value is in. Also the map between the box and the
//! machine's normalised coordinates, and the random draws.
//!
//! Every phase hands out its points as one batch of mutually independent
//! points (the start or a diversification point: 1; the coordinate trial points
//! or the new vertices of a simplex: `n`; APS: 2; a Nelder–Mead trial point: 1).
//! A point is computed from the state when it is asked, and a value only stored
//! when it is told, so asking a batch at once or point by point gives the same
//! run.

use super::intensify::NmStage;
use super::memory::Point;
use super::{Dts, Termination};
use crate::error::ParamError;
use crate::real::Real;
use rand_core::RngCore;

/// The phase of the machine, finer than the public [`super::Stage`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Phase {
    Start,
    Explore,
    Aps,
    Diversify,
    Nm(NmStage),
    Done(Termination),
}

/// The current batch and the evaluation count.
#[derive(Debug, Clone, Copy)]
pub(super) struct Round {
    pub phase: Phase,
    /// Points in the batch.
    pub len: u16,
    /// Points of the batch asked so far.
    pub asked: u16,
    /// Values of the batch told so far (`told ≤ asked`).
    pub told: u16,
    /// Points asked over the whole run (every asked point is an evaluation).
    pub evals: u64,
}

impl Round {
    pub fn new() -> Self {
        Round {
            phase: Phase::Start,
            len: 1,
            asked: 0,
            told: 0,
            evals: 0,
        }
    }
}

/// The box `[lower, upper]` and its map to `[0, 1]^n`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Space<R: Real, const N: usize> {
    lower: [R; N],
    upper: [R; N],
    /// `upper − lower`, positive.
    pub scale: [R; N],
}

impl<R: Real, const N: usize> Space<R, N> {
    /// The box, each `lower_i < upper_i`, finite.
    pub fn new(lower: [R; N], upper: [R; N]) -> Result<Self, ParamError> {
        let mut scale = [R::ZERO; N];
        for ((s, &l), &u) in scale.iter_mut().zip(lower.iter()).zip(upper.iter()) {
            ParamError::check("dts.lower", l.to_f64(), f64::MIN, f64::MAX, false)?;
            ParamError::check("dts.upper", u.to_f64(), l.to_f64(), f64::MAX, true)?;
            *s = u - l;
            ParamError::check("dts.upper - dts.lower", s.to_f64(), 0.0, f64::MAX, true)?;
        }
        Ok(Space {
            lower,
            upper,
            scale,
        })
    }

    /// The normalised point of the design point `x`, which must lie in the box
    /// (`field` names it in the error).
    pub fn normalised(&self, field: &'static str, x: &[R; N]) -> Result<[R; N], ParamError> {
        let mut z = [R::ZERO; N];
        for ((zi, &xi), ((&l, &u), &s)) in z.iter_mut().zip(x.iter()).zip(
            self.lower
                .iter()
                .zip(self.upper.iter())
                .zip(self.scale.iter()),
        ) {
            ParamError::check(field, xi.to_f64(), l.to_f64(), u.to_f64(), false)?;
            *zi = clamp01((xi - l) / s);
        }
        Ok(z)
    }

    /// The design point of the normalised point `z`, inside the box.
    pub fn design(&self, z: &[R; N]) -> [R; N] {
        let mut out = [R::ZERO; N];
        for ((o, &zi), ((&l, &u), &s)) in out.iter_mut().zip(z.iter()).zip(
            self.lower
                .iter()
                .zip(self.upper.iter())
                .zip(self.scale.iter()),
        ) {
            *o = R::clamp_to(l + clamp01(zi) * s, l, u);
        }
        out
    }
}

/// `v` clamped to `[0, 1]`.
pub(super) fn clamp01<R: Real>(v: R) -> R {
    R::clamp_to(v, R::ZERO, R::ONE)
}

/// A uniform draw in `[0, 1)`: 53 random bits, rounded once to `R`.
pub(super) fn uniform<R: Real, G: RngCore>(rng: &mut G) -> R {
    R::of_u53_fraction(rng.next_u64() >> 11)
}

/// `+1` or `−1` with equal probability.
pub(super) fn random_sign<R: Real, G: RngCore>(rng: &mut G) -> R {
    if rng.next_u32() & 1 == 0 {
        R::ONE
    } else {
        -R::ONE
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    /// Why the run must stop now, if it must: the target is met or the budget
    /// is spent.
    pub(super) fn stop_reason(&self) -> Option<Termination> {
        if self.target_met() {
            Some(Termination::TargetReached)
        } else if self.round.evals >= self.cfg.budget {
            Some(Termination::BudgetExhausted)
        } else {
            None
        }
    }

    pub(super) fn target_met(&self) -> bool {
        match self.cfg.target {
            Some(t) => self.has_best && self.best.f <= t,
            None => false,
        }
    }

    /// Enter `phase` with a new batch of `len` points.
    pub(super) fn set_batch(&mut self, phase: Phase, len: usize) {
        self.round.phase = phase;
        self.round.len = u16::try_from(len).unwrap_or(u16::MAX);
        self.round.asked = 0;
        self.round.told = 0;
    }

    /// Point `i` of the current batch (normalised).
    pub(super) fn batch_point(&self, i: usize) -> [R; N] {
        match self.round.phase {
            Phase::Start | Phase::Diversify => self.explore.x.x,
            Phase::Explore => self.coordinate_point(i),
            Phase::Aps => self.explore.aps.get(i).map_or(self.explore.x.x, |p| p.x),
            Phase::Nm(NmStage::Build | NmStage::Shrink | NmStage::Restart) => {
                let nm = &self.intensify.nm;
                nm.others.get(i).map_or(nm.best.x, |p| p.x)
            }
            Phase::Nm(_) => self.intensify.nm.trial.x,
            Phase::Done(_) => self.best.x,
        }
    }

    fn store_value(&mut self, i: usize, f: R) {
        match self.round.phase {
            Phase::Start | Phase::Diversify => self.explore.x.f = f,
            Phase::Explore => {
                if let Some(v) = self.explore.yf.get_mut(i) {
                    *v = f;
                }
            }
            Phase::Aps => {
                if let Some(p) = self.explore.aps.get_mut(i) {
                    p.f = f;
                }
            }
            Phase::Nm(NmStage::Build | NmStage::Shrink | NmStage::Restart) => {
                if let Some(p) = self.intensify.nm.others.get_mut(i) {
                    p.f = f;
                }
            }
            Phase::Nm(_) => self.intensify.nm.trial.f = f,
            Phase::Done(_) => {}
        }
    }

    /// Ask the next point of the batch: count it and return it in design
    /// coordinates. The caller has checked that the batch has one left.
    pub(super) fn hand_out(&mut self) -> [R; N] {
        let p = self.batch_point(usize::from(self.round.asked));
        self.round.asked += 1;
        self.round.evals += 1;
        self.space.design(&p)
    }

    /// The value of the oldest outstanding point (the caller has checked that
    /// there is one): store it, update the elite set and the best point, and
    /// take the next transition once the batch is complete.
    ///
    /// Kept out of line: every transition of the machine is reached from here,
    /// and inlined into a driver's loop they would add their locals to the frame
    /// that holds the machine (on the firmware: 424 B more stack high-water,
    /// 2.5 KiB more `.text`).
    #[inline(never)]
    pub(super) fn record(&mut self, value: R) {
        let f = if value.is_finite() { value } else { R::MAX };
        let i = usize::from(self.round.told);
        let p = self.batch_point(i);
        self.store_value(i, f);
        self.round.told += 1;
        if matches!(
            self.round.phase,
            Phase::Start | Phase::Explore | Phase::Aps | Phase::Diversify
        ) {
            let ones = [R::ONE; N];
            self.intensify
                .elites
                .offer(Point { x: p, f }, &ones, self.cfg.elite_separation);
        }
        if !self.has_best || f < self.best.f {
            self.best = Point { x: p, f };
            self.has_best = true;
            self.explore.improved = true;
        }
        if self.round.told >= self.round.len {
            self.advance();
        }
    }

    /// End the run: the global best joins the local optima.
    pub(super) fn finish(&mut self, t: Termination) {
        if self.has_best {
            self.intensify
                .optima
                .offer(self.best, &self.space.scale, self.cfg.d_min);
        }
        self.set_batch(Phase::Done(t), 0);
    }

    /// All values of the current batch are in: take the next transition.
    fn advance(&mut self) {
        match self.round.phase {
            Phase::Start | Phase::Diversify => self.begin_main(),
            Phase::Explore => self.after_coordinates(),
            Phase::Aps => self.after_aps(),
            Phase::Nm(stage) => self.nm_after(stage),
            Phase::Done(_) => {}
        }
    }
}
