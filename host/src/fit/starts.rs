//! The fit's starts: the configuration first, then seeded draws around it,
//! and when a start reached the best fit.

use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Starts after the first are drawn with log-ratios uniform in
/// `[−ln SPREAD, ln SPREAD]` (within the bounds).
pub const START_SPREAD: f64 = 2.0;

/// A start reached the best fit when each of its determined parameters is
/// within this many standard errors of the best.
const SAME_OPTIMUM: f64 = 3.0;

/// Whether the log-ratios `theta` agree with `best`'s within [`SAME_OPTIMUM`]
/// standard errors (those the data determine).
pub(super) fn same_optimum(theta: &[f64], best: &[f64], std_theta: &[Option<f64>]) -> bool {
    theta
        .iter()
        .zip(best)
        .zip(std_theta)
        .all(|((t, b), se)| se.is_none_or(|se| (t - b).abs() <= SAME_OPTIMUM * se))
}

/// A draw uniform in [0, 1) from the top 53 bits of one 64-bit output.
fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// The starting log-ratios: the configuration, then seeded draws.
pub fn starts(n: usize, count: usize, seed: u64, half_width: f64) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let spread = START_SPREAD.ln().min(0.9 * half_width);
    (0..count.max(1))
        .map(|k| {
            (0..n)
                .map(|_| {
                    if k == 0 {
                        0.0
                    } else {
                        spread * (2.0 * uniform(&mut rng) - 1.0)
                    }
                })
                .collect()
        })
        .collect()
}
