//! On-board tuning: the core's Directed Tabu Search, with its const capacities,
//! driven one evaluation at a time (each batch of independent points evaluated
//! in ask order) over the five design ratios in `[0.5, 2]`.
//!
//! The same function runs in the firmware and, on the host, in the cross-check
//! test: with the same seed, the same inputs and the same `f32` arithmetic the two
//! runs ask the same points and find the same best, bit for bit.

use hemopt_core::dts::{Dts, DtsConfig, Next, Tally, Termination};
use hemopt_core::hem::{N_DESIGN, RATIO_MAX, RATIO_MIN};
use hemopt_core::{ParamError, Real};

/// The search the firmware runs: default capacities and generator.
pub type OnBoardDts<R> = Dts<R, N_DESIGN>;

/// What a tuning run found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuned<R: Real> {
    /// The best ratios `[K_r, C_1, I_i, R_i, C_b]`.
    pub ratios: [R; N_DESIGN],
    /// Their objective.
    pub objective: R,
    /// Objective evaluations made.
    pub evaluations: u64,
    /// Evaluations that failed (taken as the worst value).
    pub failures: u64,
    /// Why the search stopped.
    pub termination: Termination,
}

/// The search parameters: core defaults for five variables with `budget`.
pub fn config<R: Real>(budget: u64) -> DtsConfig<R> {
    DtsConfig {
        budget,
        ..DtsConfig::for_dimension(N_DESIGN)
    }
}

/// Minimise `f` over the design box with DTS seeded by `seed`. `f` returns `None`
/// when an evaluation fails; the search takes that as the worst value.
pub fn tune<R, F>(mut f: F, budget: u64, seed: u64) -> Result<Tuned<R>, ParamError>
where
    R: Real,
    F: FnMut(&[R; N_DESIGN]) -> Option<R>,
{
    // The search is used where it was built, inside its `Result`: moving it out
    // would put a second copy of its 2.6 KiB state on the firmware's stack.
    let mut built = OnBoardDts::<R>::with_seed(
        [R::of(RATIO_MIN); N_DESIGN],
        [R::of(RATIO_MAX); N_DESIGN],
        config(budget),
        seed,
    );
    let dts = match &mut built {
        Ok(dts) => dts,
        Err(e) => return Err(*e),
    };
    // The core's count of evaluations and failures, as every driver keeps it.
    let mut tally = Tally::<()>::new();
    let termination = loop {
        match dts.next_batch() {
            Next::Batch(batch) => batch.evaluate(|x| tally.record(f(x).ok_or(()))),
            Next::Done(t) => break t,
        }
    };
    let best = dts.best();
    Ok(Tuned {
        ratios: best.map(|p| p.x).unwrap_or([R::ONE; N_DESIGN]),
        objective: best.map(|p| p.f).unwrap_or(R::MAX),
        evaluations: dts.evaluations(),
        failures: tally.failures(),
        termination,
    })
}

/// `size_of` the on-board search state for five `f32` variables (bytes).
pub fn state_bytes() -> usize {
    core::mem::size_of::<OnBoardDts<f32>>()
}
