//! Directed Tabu Search (Hedar & Fukushima 2006) as an ask/tell state machine.
//!
//! The caller owns the loop: [`Dts::ask`] hands out the next point to evaluate,
//! [`Dts::tell`] takes its objective value back. The machine never calls the
//! objective itself, so firmware can drive it from its own control loop and a
//! host can evaluate independent points in parallel ([`Dts::batch_remaining`]
//! says how many points can be asked before the next value is needed;
//! [`Dts::next_batch`] hands them out together and takes their values back).
//!
//! ## The search, as built (details and measurements in `docs/dts.md`)
//!
//! The box is mapped to `[0, 1]^n`; every length below is in those units.
//!
//! 1. **Start**: one uniform random point, or the caller's ([`Dts::starting_at`]).
//! 2. **Main loop** (`main_iterations` times):
//!    - **exploration**, `inner_iterations` steps from the current point `x`:
//!      one trial point per coordinate, `x ± δ_i e_i`, δ_i a random step in
//!      `[step_min, step_max]` times the step factor, pushed out of the Tabu
//!      Regions (radius `r_tabu`) and, when `x` lies in Semi-Tabu Regions
//!      (radius `r_semi_tabu`), directed away from those tabu points. When no
//!      coordinate point improves on `x`, APS adds two points along the
//!      approximate descent direction built from the coordinate differences.
//!      The search moves to the best trial point even when it is worse; the old
//!      point enters the tabu list and the visited regions list;
//!    - the step factor is multiplied by `step_shrink` (down to `step_floor`)
//!      after a main iteration that did not improve the global best;
//!    - **diversification**: a new start sampled away from the visited regions.
//! 3. **Intensification**: Kelley's Nelder–Mead with oriented restarts from the
//!    global best, then from the elite set (or the best tabu-list points, as
//!    `start_source` says), skipping starts close to earlier starts or found
//!    optima, each run capped from the shared budget.
//!
//! ## Files
//!
//! One machine, [`Dts`] (defined here), with one `impl` block per file and its
//! state grouped by phase, each group defined beside the code that uses it:
//!
//! - `api.rs`: the public surface: construction from a [`DtsConfig`], [`Ask`],
//!   [`Dts::tell`], [`Termination`], [`Stage`], [`MemoryUsage`] and the
//!   read-only accessors;
//! - `batch.rs`: [`Dts::next_batch`] and [`Batch`], asks and tells paired by
//!   the type, for drivers that evaluate whole batches;
//! - `phase.rs`: the bookkeeping of the current batch (which points are out,
//!   where their values go, the transition when the last value is in), the
//!   box mapping and the random draws;
//! - `explore.rs`: coordinate trial points, APS, the tabu move and the end of a
//!   main iteration;
//! - `diversify.rs`: new starts away from the visited regions;
//! - `intensify.rs`: the choice of starts and the Nelder–Mead runs;
//! - `simplex.rs`: the Nelder–Mead simplex and its geometry (centroid, edges,
//!   simplex gradient);
//! - `memory.rs`: the bounded memories (tabu list, visited regions, distinct
//!   optima) and their used sizes;
//! - `config.rs`: every parameter, its default and its validation;
//! - `tally.rs`: [`Tally`], the count of evaluations and failures (with the
//!   first error) that every driver of the machine keeps;
//! - `tests.rs`: the machine's tests.
//!
//! ## Memory
//!
//! Every memory has a const capacity: tabu list `L`, visited regions `V`,
//! distinct local optima `K`, the simplex (`n + 1` vertices) and the trial
//! points of one exploration step (`n` coordinate values and two APS points).
//! A configured size above its capacity is rejected by [`Dts::new`].
//! [`DTS_F32_5_SIZE_BOUND`] bounds the size of the whole machine for five
//! variables in f32 with the default capacities; a test holds it.
//!
//! ## Guarantees
//!
//! - Every asked point lies in the box (normalised points are clamped to
//!   `[0, 1]`, design points to `[lower, upper]`).
//! - Never more than `budget` points are asked, in every phase.
//! - Non-finite values are taken as `R::MAX` (worst).
//! - The same seed and the same told values give the same asked points, bit
//!   for bit.
//! - The reported local optima are pairwise at least `d_min` apart in
//!   design-variable units.

mod api;
mod batch;
mod config;
mod diversify;
mod explore;
mod intensify;
mod memory;
mod phase;
mod simplex;
mod tally;

pub use api::{Ask, MemoryUsage, Stage, TellError, Termination};
pub use batch::{Batch, Next};
pub use config::{DtsConfig, FrequencyRule, RestartTest, StartSource};
pub use memory::Point;
pub use tally::Tally;

use crate::real::Real;
use diversify::Diversification;
use explore::Exploration;
use intensify::Intensification;
use phase::{Round, Space};
use rand_core::RngCore;
use rand_xoshiro::Xoshiro128PlusPlus;

/// Default tabu-list capacity `L` (the default tabu size `max(16, 2n + 2)` up to n = 7).
pub const DEFAULT_TABU_CAPACITY: usize = 16;
/// Default visited-regions-list capacity `V`.
pub const DEFAULT_VRL_CAPACITY: usize = 32;
/// Default capacity `K` of the list of distinct local optima (the global best
/// is its first entry).
pub const DEFAULT_OPTIMA_CAPACITY: usize = 8;
/// Upper bound on `size_of::<Dts<f32, 5>>()` in bytes (default capacities,
/// default generator). Measured value: see `docs/dts.md`.
pub const DTS_F32_5_SIZE_BOUND: usize = 2816;

/// Directed Tabu Search over `N` variables, with tabu-list capacity `L`,
/// visited-regions capacity `V`, `K` distinct local optima and the generator `G`.
#[derive(Debug, Clone)]
pub struct Dts<
    R: Real,
    const N: usize,
    const L: usize = DEFAULT_TABU_CAPACITY,
    const V: usize = DEFAULT_VRL_CAPACITY,
    const K: usize = DEFAULT_OPTIMA_CAPACITY,
    G: RngCore = Xoshiro128PlusPlus,
> {
    cfg: DtsConfig<R>,
    /// The box and its map to `[0, 1]^n`.
    space: Space<R, N>,
    rng: G,
    /// The current batch of points and the evaluation count.
    round: Round,
    /// The best point told so far (normalised), meaningful once `has_best`.
    best: Point<R, N>,
    has_best: bool,
    /// Current point, trial points, step factor, tabu list.
    explore: Exploration<R, N, L>,
    /// Visited regions.
    diversify: Diversification<R, N, V>,
    /// Elite starts, the simplex, the distinct local optima.
    intensify: Intensification<R, N, L, K>,
}

#[cfg(test)]
mod tests;
