//! The evidence when there is no stable orbit of period `T`: the Floquet
//! multiplier that repels, and the response itself over several periods from
//! the start — whether it repeats after 1, 2, 3 or 4 periods
//! (`docs/model.md`, (P5)).

use super::{Multiplier, NoOrbit, Shooter};
use crate::ode::{LinearSolve, Rosenbrock, Unforced};
use crate::real::Real;
use crate::system::System;

/// The response over several periods from the start of a search.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Response<R: Real> {
    /// Periods integrated.
    pub periods: u32,
    /// Weighted RMS distance of the state after the last period from the
    /// states 1, 2, 3 and 4 periods before (in the norm's units).
    pub closure: [R; 4],
    /// Weighted RMS of the state after the last period (its size in the same
    /// units, to read `closure` against).
    pub size: R,
}

impl<R: Real> Response<R> {
    /// The fewest periods `m` (1 to 4) after which the response repeats —
    /// its distance below 5 % of the largest of the four — with that
    /// distance; `None` when it repeats after none of them.
    pub fn repeat(&self) -> Option<(u32, R)> {
        let top = self.closure.iter().fold(R::ZERO, |a, &b| R::max_of(a, b));
        self.closure
            .iter()
            .enumerate()
            .find(|(_, &d)| d <= R::of(REPEAT) * top)
            .map(|(m, &d)| (m as u32 + 1, d))
    }
}

/// A repeat counts when its distance is below this share of the largest
/// distance over the four spans (the response's own scale of change).
const REPEAT: f64 = 0.05;

/// A response that repeats after one period to this share of its size has
/// settled on an orbit (Newton's method converges from there).
const SETTLED: f64 = 1e-3;

/// `μ` within `margin` of `+1`: neutral, a family of orbits.
pub(crate) fn is_neutral<R: Real>(mu: &Multiplier<R>, margin: R) -> bool {
    let d = Multiplier {
        re: mu.re - R::ONE,
        im: mu.im,
    };
    d.modulus() <= margin
}

/// Inside the unit circle by more than `margin`, or neutral.
pub(crate) fn is_stable_or_neutral<R: Real>(mu: &Multiplier<R>, margin: R) -> bool {
    mu.modulus() < R::ONE - margin || is_neutral(mu, margin)
}

/// Whether the response repeats after one period: settled on an orbit.
pub(crate) fn repeats_every_period<R: Real>(r: &Response<R>) -> bool {
    let d1 = r.closure.first().copied().unwrap_or(R::of(f64::INFINITY));
    d1 <= R::of(SETTLED) * r.size || r.repeat().is_some_and(|(m, _)| m == 1)
}

/// The answer for an orbit that a multiplier `mu` repels from.
pub(crate) fn unstable<R: Real>(mu: Multiplier<R>, margin: R, response: Response<R>) -> NoOrbit<R> {
    if mu.im.abs() > margin * mu.modulus() {
        NoOrbit::Beating {
            multiplier: Multiplier {
                re: mu.re,
                im: mu.im.abs(),
            },
            response,
        }
    } else if mu.re < R::ZERO {
        NoOrbit::PeriodDoubling {
            multiplier: mu.re,
            response,
        }
    } else {
        NoOrbit::Saddle {
            multiplier: mu.re,
            response,
        }
    }
}

/// The answer when Newton's method made no progress.
pub(crate) fn stalled<R: Real>(correction: R, response: Response<R>) -> NoOrbit<R> {
    if let Some((order @ 2.., _)) = response.repeat() {
        NoOrbit::Subharmonic { order, response }
    } else {
        NoOrbit::Aperiodic {
            correction,
            response,
        }
    }
}

/// The response over the evidence periods and the state it ended in.
pub(crate) type Evidence<R, const N: usize> = (Response<R>, Option<[R; N]>);

/// Integrate the response from `start` over the evidence periods (at least
/// 5); return it with the state it ended in.
pub(crate) fn response<R, S, L, const N: usize>(
    shooter: &mut Shooter<'_, R, N>,
    integ: &mut Rosenbrock<R, N, L>,
    sys: &S,
    period: R,
    start: &[R; N],
) -> Result<Evidence<R, N>, NoOrbit<R>>
where
    R: Real,
    S: System<R, N>,
    L: LinearSolve<R, N, S>,
{
    let set = shooter.settings;
    let periods = set.evidence_periods.max(5);
    // The last five states after a whole period, newest first.
    let mut ring = [*start; 5];
    let mut s = *start;
    for _ in 0..periods {
        let p = shooter.pass(
            integ,
            sys,
            period,
            &s,
            true,
            &Unforced,
            &mut [],
            false,
            &mut (),
        )?;
        s = p.end;
        for k in (1..ring.len()).rev() {
            if let Some(prev) = ring.get(k - 1).copied() {
                if let Some(slot) = ring.get_mut(k) {
                    *slot = prev;
                }
            }
        }
        if let Some(first) = ring.first_mut() {
            *first = s;
        }
    }
    let mut closure = [R::ZERO; 4];
    for (m, c) in closure.iter_mut().enumerate() {
        if let Some(old) = ring.get(m + 1) {
            let mut d = s;
            for (x, &o) in d.iter_mut().zip(old.iter()) {
                *x -= o;
            }
            *c = set.norm(&d, &s, old);
        }
    }
    let size = set.norm(&s, &s, &s);
    Ok((
        Response {
            periods,
            closure,
            size,
        },
        Some(s),
    ))
}
