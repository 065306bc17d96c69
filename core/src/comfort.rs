//! Ride comfort after ISO 2631-1 (1997): the frequency weighting `W_k` of seated
//! vertical acceleration, as a streaming filter ([`WkWeighting`]), and the
//! standard's measure, the weighted RMS over an exposure ([`WeightedRms`]).
//!
//! `W_k` is the product of four analog sections (the standard's Annex A and
//! Table 3 values, `docs/model.md` §4):
//!
//! ```text
//! band limit   H_h = s² / (s² + √2 ω1 s + ω1²)                 f1 = 0.4 Hz
//!              H_l = ω2² / (s² + √2 ω2 s + ω2²)                f2 = 100 Hz
//! transition   H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)     f3 = f4 = 12.5 Hz, Q4 = 0.63
//! upward step  H_s = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²) f5 = 2.37 Hz, Q5 = 0.91,
//!                                                              f6 = 3.35 Hz, Q6 = 0.91
//! ```
//!
//! The upward step is written so that its gain is `(ω5/ω6)² ≈ 0.5` below `f5` and 1
//! above `f6` (`W_k` ≈ 0.48 at 1 Hz, ≈ 1 at 4–8 Hz, as the standard tabulates). Each
//! section is discretized by the bilinear transform pre-warped at its own corner
//! ([`Biquad::bilinear`]); no buffer, one multiply-add chain per sample.

use crate::error::ParamError;
use crate::objective::{Biquad, WindowStats};
use crate::real::Real;

/// `f1`, the band limit's high-pass corner (Hz).
pub const WK_F1_HZ: f64 = 0.4;
/// `f2`, the band limit's low-pass corner (Hz).
pub const WK_F2_HZ: f64 = 100.0;
/// `f3`, the acceleration–velocity transition's numerator corner (Hz).
pub const WK_F3_HZ: f64 = 12.5;
/// `f4`, the transition's denominator corner (Hz).
pub const WK_F4_HZ: f64 = 12.5;
/// `Q4`, the transition's quality factor.
pub const WK_Q4: f64 = 0.63;
/// `f5`, the upward step's numerator corner (Hz).
pub const WK_F5_HZ: f64 = 2.37;
/// `Q5`, its quality factor.
pub const WK_Q5: f64 = 0.91;
/// `f6`, the upward step's denominator corner (Hz).
pub const WK_F6_HZ: f64 = 3.35;
/// `Q6`, its quality factor.
pub const WK_Q6: f64 = 0.91;

/// The lowest sample rate taken (Hz): the pre-warping of the 100 Hz corner needs
/// it below 0.46·`f_s`, and above ~250 Hz the weighting is below 1 %.
pub const WK_MIN_SAMPLE_RATE_HZ: f64 = 250.0;

/// The `W_k` weighting as a streaming filter.
#[derive(Debug, Clone, Copy)]
pub struct WkWeighting<R: Real> {
    sections: [Biquad<R>; 4],
}

impl<R: Real> WkWeighting<R> {
    /// The filter at sample rate `fs` (Hz), at least [`WK_MIN_SAMPLE_RATE_HZ`].
    pub fn new(fs: R) -> Result<Self, ParamError> {
        ParamError::check(
            "comfort.sample_rate_hz",
            fs.to_f64(),
            WK_MIN_SAMPLE_RATE_HZ,
            1e7,
            false,
        )?;
        let two_pi = R::of(2.0) * R::PI;
        let w = |f: f64| two_pi * R::of(f);
        let (w1, w2, w3, w4, w5, w6) = (
            w(WK_F1_HZ),
            w(WK_F2_HZ),
            w(WK_F3_HZ),
            w(WK_F4_HZ),
            w(WK_F5_HZ),
            w(WK_F6_HZ),
        );
        let (z, one, s2) = (R::ZERO, R::ONE, R::of(2.0).sqrt());
        let (q4, q5, q6) = (R::of(WK_Q4), R::of(WK_Q5), R::of(WK_Q6));
        Ok(WkWeighting {
            sections: [
                Biquad::bilinear([z, z, one], [w1 * w1, s2 * w1, one], R::of(WK_F1_HZ), fs),
                Biquad::bilinear(
                    [w2 * w2, z, z],
                    [w2 * w2, s2 * w2, one],
                    R::of(WK_F2_HZ),
                    fs,
                ),
                Biquad::bilinear(
                    [one, one / w3, z],
                    [one, one / (q4 * w4), one / (w4 * w4)],
                    R::of(WK_F4_HZ),
                    fs,
                ),
                Biquad::bilinear(
                    [w5 * w5, w5 / q5, one],
                    [w6 * w6, w6 / q6, one],
                    R::of(WK_F5_HZ),
                    fs,
                ),
            ],
        })
    }
    /// Weight one sample of acceleration (any unit; the same unit out).
    pub fn push(&mut self, x: R) -> R {
        self.sections.iter_mut().fold(x, |y, s| s.push(y))
    }
    /// The filter's gain at `f` (Hz) for its sample rate `fs` (Hz).
    pub fn gain(&self, f: R, fs: R) -> R {
        self.sections.iter().fold(R::ONE, |g, s| g * s.gain(f, fs))
    }
}

/// The `W_k`-weighted RMS of a seated vertical acceleration over a window
/// (ISO 2631-1, 6.4.2: `a_w = [(1/T) ∫ a_w(t)² dt]^½`): each sample is weighted
/// as it comes ([`WkWeighting`], from rest at `t = 0`) and averaged from
/// `t_start` on.
#[derive(Debug, Clone, Copy)]
pub struct WeightedRms<R: Real> {
    filter: WkWeighting<R>,
    stats: WindowStats<R>,
}

impl<R: Real> WeightedRms<R> {
    /// Samples at `fs` (Hz, at least [`WK_MIN_SAMPLE_RATE_HZ`]), averaged from
    /// `t_start` (s).
    pub fn new(fs: R, t_start: R) -> Result<Self, ParamError> {
        Ok(WeightedRms {
            filter: WkWeighting::new(fs)?,
            stats: WindowStats::new(t_start),
        })
    }
    /// Take the acceleration `x` at time `t`; returns the weighted value.
    pub fn push(&mut self, t: R, x: R) -> R {
        let y = self.filter.push(x);
        self.stats.push(t, y);
        y
    }
    /// The weighted RMS so far (the unit of the acceleration).
    pub fn rms(&self) -> R {
        self.stats.rms()
    }
    /// The largest weighted magnitude in the window.
    pub fn peak(&self) -> R {
        self.stats.peak()
    }
}
