//! A random road profile after ISO 8608: the displacement PSD
//! `G_d(n) = G_d(n0)·(n/n0)^(−w)` (`n0 = 0.1 cycles/m`, `w = 2`) over the band
//! 0.01–10 cycles/m, realized as a sum of sinusoids with seeded random phases
//! (`docs/model.md`, §19, eqs. (R1)–(R3)).
//!
//! The band is cut into [`COMPONENTS`] bins of equal width in `ln n`; bin `k`
//! gives one sinusoid at its geometric centre `n_k` whose mean square `A_k²/2`
//! is the PSD's exact integral over the bin, so the profile's variance is the
//! PSD's integral over the band exactly. A [`Track`] is tabulated at
//! [`NODES_PER_WAVELENGTH`] nodes per shortest wavelength (value and slope,
//! exact) and read by cubic Hermite interpolation, so that the value and its
//! derivative cost the same whatever the number of sinusoids.

use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// The reference spatial frequency `n0` (cycles/m).
pub const N0_CYCLES_PER_M: f64 = 0.1;
/// The waviness `w` of the classification.
pub const WAVINESS: f64 = 2.0;
/// The lowest spatial frequency of the profile (cycles/m).
pub const N_MIN_CYCLES_PER_M: f64 = 0.01;
/// The highest (cycles/m): the tyre's enveloping filters out shorter waves.
pub const N_MAX_CYCLES_PER_M: f64 = 10.0;
/// Sinusoids of a profile (bins of equal width in `ln n`, 1.3 % wide).
pub const COMPONENTS: usize = 512;
/// Table nodes per shortest wavelength: cubic Hermite with exact slopes is
/// then within `(2π/16)⁴/384 ≈ 6e-5` of the shortest wave's amplitude.
pub const NODES_PER_WAVELENGTH: f64 = 16.0;
/// The most nodes a table holds (beyond it the sum is evaluated directly).
pub const MAX_NODES: usize = 1 << 22;

/// The road classes of ISO 8608 by their `G_d(n0)`, or no random profile.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
pub enum RoadClass {
    /// `G_d(n0) = 16e-6 m³`: very good (motorways, first-class roads).
    #[default]
    A,
    /// `64e-6 m³`: good.
    B,
    /// `256e-6 m³`: average.
    C,
    /// `1024e-6 m³`: poor.
    D,
    /// `4096e-6 m³`: very poor.
    E,
    /// A flat road: no random profile (the obstacle alone, when it is given).
    #[serde(rename = "smooth")]
    Smooth,
}

impl RoadClass {
    /// `G_d(n0)` (m³), the geometric mean of the class; 0 for a smooth road.
    pub fn gd_n0(self) -> f64 {
        match self {
            RoadClass::A => 16e-6,
            RoadClass::B => 64e-6,
            RoadClass::C => 256e-6,
            RoadClass::D => 1024e-6,
            RoadClass::E => 4096e-6,
            RoadClass::Smooth => 0.0,
        }
    }
}

/// `G_d(n)` (m³) of a class with `G_d(n0) = gd0` (eq. (R1)).
pub fn psd(gd0: f64, n: f64) -> f64 {
    gd0 * (n / N0_CYCLES_PER_M).powf(-WAVINESS)
}

/// `∫_a^b G_d(n) dn` (m²) for `w = 2`: `G_d(n0)·n0²·(1/a − 1/b)`.
pub fn psd_integral(gd0: f64, a: f64, b: f64) -> f64 {
    gd0 * N0_CYCLES_PER_M * N0_CYCLES_PER_M * (1.0 / a - 1.0 / b)
}

/// One sinusoid of a profile: `amp·cos(k x + phase)`, `k = 2π n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Component {
    /// Wavenumber `2π n` (rad/m).
    pub k: f64,
    /// Amplitude (m).
    pub amp: f64,
    /// Phase (rad).
    pub phase: f64,
}

/// The sinusoids of a class over the band, with the phases drawn from `rng`
/// (uniform in `[0, 2π)`).
pub fn components(gd0: f64, rng: &mut Xoshiro256PlusPlus) -> Vec<Component> {
    let ratio = (N_MAX_CYCLES_PER_M / N_MIN_CYCLES_PER_M).ln() / COMPONENTS as f64;
    (0..COMPONENTS)
        .map(|i| {
            let lo = N_MIN_CYCLES_PER_M * (ratio * i as f64).exp();
            let hi = N_MIN_CYCLES_PER_M * (ratio * (i + 1) as f64).exp();
            let n = (lo * hi).sqrt();
            Component {
                k: 2.0 * std::f64::consts::PI * n,
                amp: (2.0 * psd_integral(gd0, lo, hi)).sqrt(),
                phase: uniform(rng) * 2.0 * std::f64::consts::PI,
            }
        })
        .collect()
}

/// A number in `[0, 1)` from the top 53 bits.
fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// The random number generator of a road's phases (Xoshiro256++, as every
/// seeded draw of hemopt).
pub fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// One wheel track: its sinusoids, tabulated from `x0` at step `h`.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    comps: Vec<Component>,
    x0: f64,
    h: f64,
    /// `(z, dz/dx)` at the nodes `x0 + j h`.
    nodes: Vec<(f64, f64)>,
}

impl Track {
    /// The track of `comps`, tabulated over `[x_from, x_to]` (m) (at most
    /// [`MAX_NODES`] nodes; beyond the table it is summed directly).
    pub fn new(comps: Vec<Component>, x_from: f64, x_to: f64) -> Self {
        let h = 1.0 / (NODES_PER_WAVELENGTH * N_MAX_CYCLES_PER_M);
        let len = ((x_to - x_from) / h)
            .ceil()
            .clamp(1.0, (MAX_NODES - 2) as f64) as usize
            + 2;
        let mut nodes = vec![(0.0, 0.0); len];
        // Each sinusoid by the rotation e^{ik(x+h)} = e^{ikx}·e^{ikh}, restarted
        // from sin_cos every 1024 nodes so that rounding cannot build up.
        for c in &comps {
            let (sh, ch) = (c.k * h).sin_cos();
            for (block, chunk) in nodes.chunks_mut(1024).enumerate() {
                let x = x_from + (block * 1024) as f64 * h;
                let (mut s, mut co) = (c.k * x + c.phase).sin_cos();
                for node in chunk {
                    node.0 += c.amp * co;
                    node.1 -= c.amp * c.k * s;
                    (s, co) = (s * ch + co * sh, co * ch - s * sh);
                }
            }
        }
        Track {
            comps,
            x0: x_from,
            h,
            nodes,
        }
    }

    /// `a·self + b·other` (the same table grid), for a partly coherent track.
    pub fn combine(&self, a: f64, other: &Track, b: f64) -> Track {
        let scaled = |t: &Track, f: f64| {
            t.comps
                .iter()
                .map(|c| Component {
                    amp: f * c.amp,
                    ..*c
                })
                .collect::<Vec<_>>()
        };
        let mut comps = scaled(self, a);
        comps.extend(scaled(other, b));
        let nodes = self
            .nodes
            .iter()
            .zip(&other.nodes)
            .map(|(p, q)| (a * p.0 + b * q.0, a * p.1 + b * q.1))
            .collect();
        Track {
            comps,
            x0: self.x0,
            h: self.h,
            nodes,
        }
    }

    /// The sinusoids.
    pub fn components(&self) -> &[Component] {
        &self.comps
    }

    /// The mean square of the track, `Σ A_k²/2` (m²).
    pub fn variance(&self) -> f64 {
        self.comps.iter().map(|c| 0.5 * c.amp * c.amp).sum()
    }

    /// `(z, dz/dx)` at `x` (m) from the sum itself (eq. (R2)).
    pub fn exact(&self, x: f64) -> (f64, f64) {
        self.comps.iter().fold((0.0, 0.0), |(z, dz), c| {
            let (s, co) = (c.k * x + c.phase).sin_cos();
            (z + c.amp * co, dz - c.amp * c.k * s)
        })
    }

    /// `(z, dz/dx)` at `x` (m): cubic Hermite between the table's nodes (the
    /// slope is the interpolant's own, continuous), the sum outside the table.
    pub fn at(&self, x: f64) -> (f64, f64) {
        let u = (x - self.x0) / self.h;
        let j = u.floor();
        if !(j >= 0.0 && j + 1.0 < self.nodes.len() as f64) {
            return self.exact(x);
        }
        let i = j as usize;
        let (Some(&(y0, m0)), Some(&(y1, m1))) = (self.nodes.get(i), self.nodes.get(i + 1)) else {
            return self.exact(x);
        };
        let t = u - j;
        let h = self.h;
        let (t2, t3) = (t * t, t * t * t);
        let z = (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * h * m0
            + (3.0 * t2 - 2.0 * t3) * y1
            + (t3 - t2) * h * m1;
        let dz = ((6.0 * t2 - 6.0 * t) * (y0 - y1)
            + (3.0 * t2 - 4.0 * t + 1.0) * h * m0
            + (3.0 * t2 - 2.0 * t) * h * m1)
            / h;
        (z, dz)
    }
}
