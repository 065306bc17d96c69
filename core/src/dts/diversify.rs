//! Diversification: after a main iteration, a new start far from the visited
//! regions. Uniform samples are drawn until one lies outside every region's
//! exclusion radius (which depends on the region's visit count through the
//! [`FrequencyRule`]); after `diversification_attempts` draws the best-spread
//! sample is taken.

use super::config::FrequencyRule;
use super::memory::{dist2, Point, Size, Vrl};
use super::phase::{uniform, Phase};
use super::Dts;
use crate::real::Real;
use rand_core::RngCore;

/// The state of diversification.
#[derive(Debug, Clone)]
pub(super) struct Diversification<R: Real, const N: usize, const V: usize> {
    /// Visited regions (filled by exploration's moves).
    pub vrl: Vrl<R, N, V>,
}

impl<R: Real, const N: usize, const V: usize> Diversification<R, N, V> {
    pub fn new(vrl_size: Size<V>) -> Self {
        Diversification {
            vrl: Vrl::new(vrl_size),
        }
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    /// Exclusion radius of a region visited `phi` times.
    fn region_radius(&self, phi: u32) -> R {
        let g = self.cfg.gamma;
        let big_phi = g * (R::ONE - (-g * R::of(f64::from(phi.saturating_sub(1)))).exp());
        match self.cfg.frequency_rule {
            FrequencyRule::Shrink => self.cfg.vrl_radius / (R::ONE + big_phi),
            FrequencyRule::Grow => self.cfg.vrl_radius * (R::ONE + big_phi),
        }
    }

    /// Smallest `‖z − v‖ / radius(φ)` over the regions (≥ 1: outside all).
    fn spread(&self, z: &[R; N]) -> R {
        let mut s = R::MAX;
        for r in self.diversify.vrl.items.iter() {
            let d = dist2(z, &r.c).sqrt() / self.region_radius(r.phi);
            s = R::min_of(s, d);
        }
        s
    }

    /// Ask a new start away from the visited regions.
    pub(super) fn diversify(&mut self) {
        let mut best_z = [R::ZERO; N];
        let mut best_s = -R::ONE;
        for _ in 0..self.cfg.diversification_attempts {
            let mut z = [R::ZERO; N];
            for v in z.iter_mut() {
                *v = uniform(&mut self.rng);
            }
            let s = self.spread(&z);
            if s > best_s {
                best_s = s;
                best_z = z;
            }
            if s >= R::ONE {
                break;
            }
        }
        self.explore.x = Point {
            x: best_z,
            f: R::MAX,
        };
        self.set_batch(Phase::Diversify, 1);
    }
}
