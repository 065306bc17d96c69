//! Asks and tells paired by the type, for drivers that evaluate whole batches.
//!
//! [`Dts::next_batch`] asks every point that can be handed out now and returns
//! them as a [`Batch`], which borrows the machine until its values are told:
//! between the two nothing else can ask or tell, and the run cannot end, so
//! telling a batch cannot be refused. [`Batch::tell_all`] takes values computed
//! apart (for instance in parallel); [`Batch::evaluate`] computes them one by
//! one. The points and the order their values arrive in are those of the
//! [`Dts::ask`]/[`Dts::tell`] loop; only a [`DtsConfig::target`] is checked
//! between batches rather than between points.
//!
//! [`DtsConfig::target`]: super::DtsConfig::target

use super::phase::Phase;
use super::{Dts, Termination};
use crate::real::Real;
use rand_core::RngCore;

/// The answer of [`Dts::next_batch`].
#[derive(Debug)]
pub enum Next<'a, R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G>
where
    G: RngCore,
{
    /// Evaluate these points and tell their values through the batch.
    Batch(Batch<'a, R, N, L, V, K, G>),
    /// The run is over.
    Done(Termination),
}

/// The points whose values the machine waits for, in ask order.
///
/// Dropping a batch without telling its values leaves them outstanding: the
/// next [`Dts::next_batch`] hands the same points out again (they were counted
/// as evaluations once, when first asked).
#[derive(Debug)]
#[must_use = "a batch's values must be told for the search to go on"]
pub struct Batch<'a, R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G>
where
    G: RngCore,
{
    dts: &'a mut Dts<R, N, L, V, K, G>,
    len: usize,
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    /// Every point that can be handed out now, as one [`Batch`]: the points
    /// asked earlier through [`Dts::ask`] whose values are outstanding, then
    /// the rest of the current batch of mutually independent points
    /// ([`Dts::batch_remaining`]); or [`Next::Done`].
    pub fn next_batch(&mut self) -> Next<'_, R, N, L, V, K, G> {
        if let Phase::Done(t) = self.round.phase {
            return Next::Done(t);
        }
        if self.round.asked == self.round.told {
            if let Some(t) = self.stop_reason() {
                self.finish(t);
                return Next::Done(t);
            }
        }
        let more = self.batch_remaining();
        // `more` ≤ the batch length (a u16) and ≤ the budget left (a u64).
        self.round.asked = self
            .round
            .asked
            .saturating_add(u16::try_from(more).unwrap_or(u16::MAX));
        self.round.evals = self.round.evals.saturating_add(more as u64);
        let len = usize::from(self.round.asked.saturating_sub(self.round.told));
        Next::Batch(Batch { dts: self, len })
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Batch<'_, R, N, L, V, K, G>
{
    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the batch holds no point.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The points (design coordinates), in ask order.
    pub fn points(&self) -> impl ExactSizeIterator<Item = [R; N]> + '_ {
        let first = usize::from(self.dts.round.told);
        (first..first + self.len).map(|i| self.dts.space.design(&self.dts.batch_point(i)))
    }

    /// Tell the values of the points, in ask order. NaN and ±∞ count as the
    /// worst value, and so does a point left without a value when `values`
    /// runs out; values beyond the points are not used.
    pub fn tell_all(self, values: impl IntoIterator<Item = R>) {
        let mut values = values.into_iter();
        for _ in 0..self.len {
            self.dts.record(values.next().unwrap_or(R::MAX));
        }
    }

    /// Evaluate the points one by one with `f`, telling each value before the
    /// next point is evaluated.
    pub fn evaluate(self, mut f: impl FnMut(&[R; N]) -> R) {
        for _ in 0..self.len {
            let i = usize::from(self.dts.round.told);
            let x = self.dts.space.design(&self.dts.batch_point(i));
            self.dts.record(f(&x));
        }
    }
}
