//! The public surface of the machine: construction from a [`DtsConfig`] and a
//! box, the ask/tell protocol ([`Ask`], [`TellError`]), why a run ended
//! ([`Termination`]), and what it holds ([`Stage`], [`MemoryUsage`], the best
//! point, the local optima).

use super::config::DtsConfig;
use super::diversify::Diversification;
use super::explore::Exploration;
use super::intensify::Intensification;
use super::memory::Point;
use super::phase::{uniform, Phase, Round, Space};
use super::Dts;
use crate::error::ParamError;
use crate::real::Real;
use rand_core::{RngCore, SeedableRng};

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Termination {
    /// All main iterations and the intensification finished by their own rules.
    Completed,
    /// The evaluation budget was spent.
    BudgetExhausted,
    /// The best value reached [`DtsConfig::target`].
    TargetReached,
}

impl Termination {
    /// A short stable name (`"completed"`, `"budget"`, `"target"`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::Completed => "completed",
            Termination::BudgetExhausted => "budget",
            Termination::TargetReached => "target",
        }
    }
}

/// The answer of [`Dts::ask`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ask<R: Real, const N: usize> {
    /// Evaluate this point (design coordinates) and [`Dts::tell`] its value;
    /// values are told in the order the points were asked.
    Point([R; N]),
    /// Every point that can be handed out now is out: tell their values first.
    Wait,
    /// The run is over.
    Done(Termination),
}

/// Misuse of [`Dts::tell`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TellError {
    /// No asked point is waiting for its value.
    NothingAsked,
    /// The run is over.
    Finished,
}

impl core::fmt::Display for TellError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TellError::NothingAsked => write!(f, "tell without an outstanding ask"),
            TellError::Finished => write!(f, "tell after the run ended"),
        }
    }
}

/// The phase the machine is in (for progress reports).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Stage {
    /// Evaluating the random start.
    Start,
    /// Coordinate and APS trial points.
    Exploration,
    /// Evaluating a diversification start.
    Diversification,
    /// Nelder–Mead runs.
    Intensification,
    /// Finished.
    Done,
}

/// Occupancy of the bounded memories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MemoryUsage {
    /// Tabu-list entries held.
    pub tabu: usize,
    /// Tabu-list capacity `L`.
    pub tabu_capacity: usize,
    /// Visited regions held.
    pub vrl: usize,
    /// Visited-regions capacity `V`.
    pub vrl_capacity: usize,
    /// Local optima held.
    pub optima: usize,
    /// Local-optima capacity `K`.
    pub optima_capacity: usize,
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G>
    Dts<R, N, L, V, K, G>
where
    G: RngCore + SeedableRng,
{
    /// [`Dts::new`] with the generator seeded from `seed`.
    pub fn with_seed(
        lower: [R; N],
        upper: [R; N],
        config: DtsConfig<R>,
        seed: u64,
    ) -> Result<Self, ParamError> {
        Self::new(lower, upper, config, G::seed_from_u64(seed))
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    /// A search over the box `[lower, upper]` (each `lower_i < upper_i`, finite).
    /// Every parameter is checked; `tabu_size` above the capacity `L` or
    /// `vrl_size` above `V` is an error naming the field, with the capacity as
    /// the largest allowed value. The first random draw (the start point)
    /// happens here.
    pub fn new(
        lower: [R; N],
        upper: [R; N],
        config: DtsConfig<R>,
        rng: G,
    ) -> Result<Self, ParamError> {
        let sizes = config.validate::<L, V>(N)?;
        let space = Space::new(lower, upper)?;
        let reserve = (config.budget as f64 * config.intensification_share.to_f64()) as u64;
        let mut dts = Dts {
            cfg: config,
            space,
            rng,
            round: Round::new(),
            best: Point {
                x: [R::ZERO; N],
                f: R::MAX,
            },
            has_best: false,
            explore: Exploration::new(config.budget.saturating_sub(reserve), sizes.tabu),
            diversify: Diversification::new(sizes.vrl),
            intensify: Intensification::new(),
        };
        for v in dts.explore.x.x.iter_mut() {
            *v = uniform(&mut dts.rng);
        }
        Ok(dts)
    }

    /// The same search started from `start` (design coordinates, inside the box)
    /// instead of its random start point: how a caller refines a known design
    /// (a DTS run over a small box round it). Only a machine that has not asked a
    /// point yet can be given a start; a start outside the box or a machine
    /// already running is an error (field `dts.start`).
    pub fn starting_at(mut self, start: [R; N]) -> Result<Self, ParamError> {
        // The evaluations already made: none allowed.
        ParamError::check("dts.start", self.round.evals as f64, 0.0, 0.0, false)?;
        self.explore.x.x = self.space.normalised("dts.start", &start)?;
        Ok(self)
    }

    /// The next point to evaluate, [`Ask::Wait`] when the outstanding values are
    /// needed first, or [`Ask::Done`].
    pub fn ask(&mut self) -> Ask<R, N> {
        if let Phase::Done(t) = self.round.phase {
            return Ask::Done(t);
        }
        let outstanding = self.round.asked > self.round.told;
        if let Some(t) = self.stop_reason() {
            if outstanding {
                return Ask::Wait;
            }
            self.finish(t);
            return Ask::Done(t);
        }
        if self.round.asked >= self.round.len {
            return Ask::Wait;
        }
        Ask::Point(self.hand_out())
    }

    /// The objective value of the oldest asked point whose value is outstanding.
    /// NaN and ±∞ count as the worst value.
    pub fn tell(&mut self, value: R) -> Result<(), TellError> {
        if let Phase::Done(_) = self.round.phase {
            return Err(TellError::Finished);
        }
        if self.round.told >= self.round.asked {
            return Err(TellError::NothingAsked);
        }
        self.record(value);
        Ok(())
    }

    /// How many points [`Dts::ask`] hands out now before it needs a value: the
    /// rest of the current batch of mutually independent points (the `n`
    /// coordinate trial points, the two APS points, the `n` new vertices of a
    /// simplex), within the budget.
    pub fn batch_remaining(&self) -> usize {
        if let Phase::Done(_) = self.round.phase {
            return 0;
        }
        if self.target_met() {
            return 0;
        }
        let left = usize::from(self.round.len.saturating_sub(self.round.asked));
        let budget_left = self.cfg.budget.saturating_sub(self.round.evals);
        left.min(usize::try_from(budget_left).unwrap_or(usize::MAX))
    }

    /// The best point so far (design coordinates) and its value.
    pub fn best(&self) -> Option<Point<R, N>> {
        if self.has_best {
            Some(Point {
                x: self.space.design(&self.best.x),
                f: self.best.f,
            })
        } else {
            None
        }
    }

    /// The distinct local optima found (design coordinates), best first, pairwise
    /// at least `d_min` apart. Complete once the run is [`Ask::Done`]; its first
    /// entry is then the global best.
    pub fn local_optima(&self) -> heapless::Vec<Point<R, N>, K> {
        self.intensify
            .optima
            .items
            .iter()
            .map(|p| Point {
                x: self.space.design(&p.x),
                f: p.f,
            })
            .collect()
    }

    /// Points asked so far (every asked point counts as an evaluation).
    pub fn evaluations(&self) -> u64 {
        self.round.evals
    }

    /// Why the run ended, once it has.
    pub fn termination(&self) -> Option<Termination> {
        match self.round.phase {
            Phase::Done(t) => Some(t),
            _ => None,
        }
    }

    /// The current phase.
    pub fn stage(&self) -> Stage {
        match self.round.phase {
            Phase::Start => Stage::Start,
            Phase::Explore | Phase::Aps => Stage::Exploration,
            Phase::Diversify => Stage::Diversification,
            Phase::Nm(_) => Stage::Intensification,
            Phase::Done(_) => Stage::Done,
        }
    }

    /// Occupancy of the bounded memories.
    pub fn memory(&self) -> MemoryUsage {
        MemoryUsage {
            tabu: self.explore.tabu.len(),
            tabu_capacity: L,
            vrl: self.diversify.vrl.len(),
            vrl_capacity: V,
            optima: self.intensify.optima.items.len(),
            optima_capacity: K,
        }
    }

    /// The parameters in use.
    pub fn config(&self) -> &DtsConfig<R> {
        &self.cfg
    }

    /// The current exploration step factor (1 at the start).
    pub fn step_factor(&self) -> R {
        self.explore.step
    }
}
