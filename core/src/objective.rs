//! Streaming, buffer-free objectives.
//!
//! [`BandLimitedMeanSquare`]: the output signal, sampled on a uniform grid, passes a
//! second-order Butterworth low-pass (bilinear transform with pre-warping at the
//! cut-off, 200 Hz by default) and its square is averaged over a time window:
//!
//! ```text
//! J = (1/M) · Σ_{k : t_a ≤ t_k ≤ t_b} y_f(t_k)²
//! ```
//!
//! [`simulate_sampled`] drives any [`Model`] with any [`Integrator`] from sample to
//! sample and hands each sample to a callback, so objectives and time series use
//! one loop.

use crate::error::{OdeError, ParamError};
use crate::ode::Integrator;
use crate::real::Real;
pub use crate::system::Model;

/// A second-order section (transposed direct form II): a low-pass here, any
/// analog second-order section through [`Biquad::bilinear`].
#[derive(Debug, Clone, Copy)]
pub struct Biquad<R: Real> {
    b0: R,
    b1: R,
    b2: R,
    a1: R,
    a2: R,
    z1: R,
    z2: R,
}

impl<R: Real> Biquad<R> {
    /// The analog section `H(s) = (n2 s² + n1 s + n0) / (d2 s² + d1 s + d0)`
    /// (`n = [n0, n1, n2]`, `d = [d0, d1, d2]`, `s` in rad/s) at sample rate `fs`
    /// (Hz) by the bilinear transform pre-warped at `f_warp` (Hz, below
    /// 0.46·`fs`): `s = K (1 − z⁻¹)/(1 + z⁻¹)`, `K = ω_w / tan(ω_w / 2 f_s)`, so
    /// that the digital response equals the analog one at `f_warp`.
    pub fn bilinear(n: [R; 3], d: [R; 3], f_warp: R, fs: R) -> Self {
        let two = R::of(2.0);
        let w = two * R::PI * f_warp;
        let k = w / tan_series(R::PI * f_warp / fs);
        let k2 = k * k;
        let [n0, n1, n2] = n;
        let [d0, d1, d2] = d;
        let norm = R::ONE / (d2 * k2 + d1 * k + d0);
        Biquad {
            b0: (n2 * k2 + n1 * k + n0) * norm,
            b1: two * (n0 - n2 * k2) * norm,
            b2: (n2 * k2 - n1 * k + n0) * norm,
            a1: two * (d0 - d2 * k2) * norm,
            a2: (d2 * k2 - d1 * k + d0) * norm,
            z1: R::ZERO,
            z2: R::ZERO,
        }
    }
    /// The gain `|H(e^{iωT})|` of the section at `f` (Hz) for sample rate `fs`.
    pub fn gain(&self, f: R, fs: R) -> R {
        let (s1, c1) = (R::of(2.0) * R::PI * f / fs).sin_cos();
        let (s2, c2) = (R::of(4.0) * R::PI * f / fs).sin_cos();
        // H = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²), z⁻ᵏ = cos kθ − i sin kθ.
        let (nr, ni) = (
            self.b0 + self.b1 * c1 + self.b2 * c2,
            -(self.b1 * s1 + self.b2 * s2),
        );
        let (dr, di) = (
            R::ONE + self.a1 * c1 + self.a2 * c2,
            -(self.a1 * s1 + self.a2 * s2),
        );
        ((nr * nr + ni * ni) / (dr * dr + di * di)).sqrt()
    }
    /// Butterworth low-pass with cut-off `fc` (Hz) at sample rate `fs` (Hz): the
    /// bilinear transform, pre-warped at `fc`, of `ω_c² / (s² + √2 ω_c s + ω_c²)`.
    pub fn butterworth_lowpass(fc: R, fs: R) -> Self {
        let w = R::of(2.0) * R::PI * fc;
        Self::bilinear(
            [w * w, R::ZERO, R::ZERO],
            [w * w, R::of(2.0).sqrt() * w, R::ONE],
            fc,
            fs,
        )
    }
    /// Filter one sample.
    pub fn push(&mut self, x: R) -> R {
        let y = self.b0 * x + self.z1;
        self.z1 = self.b1 * x - self.a1 * y + self.z2;
        self.z2 = self.b2 * x - self.a2 * y;
        y
    }
}

/// `tan x` for `0 ≤ x ≤ 1.45` (the pre-warping of a cut-off below 0.46·f_s) from
/// the Taylor series of sine and cosine to the 25th and 24th power (relative error
/// below 1e-12). Written out because libm's single-precision sine and cosine evaluate in
/// f64, which on a Cortex-M4F links several KiB of software f64 into firmware for a
/// value computed once per filter.
fn tan_series<R: Real>(x: R) -> R {
    let x2 = x * x;
    let (mut s, mut ts) = (x, x);
    let (mut c, mut tc) = (R::ONE, R::ONE);
    for k in 1..=12u32 {
        let a = R::of(f64::from(2 * k));
        ts = -ts * x2 / (a * (a + R::ONE));
        tc = -tc * x2 / ((a - R::ONE) * a);
        s += ts;
        c += tc;
    }
    s / c
}

/// Where and how a signal is sampled and averaged.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Window<R: Real> {
    sample_rate_hz: R,
    cutoff_hz: R,
    t_start: R,
    t_end: R,
}

impl<R: Real> Window<R> {
    /// Validate: the cut-off must lie below the Nyquist frequency, the window must
    /// not be empty.
    pub fn new(sample_rate_hz: R, cutoff_hz: R, t_start: R, t_end: R) -> Result<Self, ParamError> {
        let fs = sample_rate_hz.to_f64();
        ParamError::check("objective.sample_rate_hz", fs, 0.0, 1e7, true)?;
        ParamError::check(
            "objective.cutoff_hz",
            cutoff_hz.to_f64(),
            0.0,
            0.45 * fs,
            true,
        )?;
        ParamError::check("objective.t_end", t_end.to_f64(), 0.0, 3600.0, true)?;
        ParamError::check(
            "objective.t_start",
            t_start.to_f64(),
            0.0,
            t_end.to_f64() - 1.0 / fs,
            false,
        )?;
        Ok(Window {
            sample_rate_hz,
            cutoff_hz,
            t_start,
            t_end,
        })
    }
    /// Sample rate of the output signal (Hz).
    pub fn sample_rate_hz(&self) -> R {
        self.sample_rate_hz
    }
    /// Low-pass cut-off (Hz); the band of the objective is 0 … cutoff.
    pub fn cutoff_hz(&self) -> R {
        self.cutoff_hz
    }
    /// Start of the averaging window (s).
    pub fn t_start(&self) -> R {
        self.t_start
    }
    /// End of the simulation and of the averaging window (s).
    pub fn t_end(&self) -> R {
        self.t_end
    }

    /// Number of sample intervals from 0 to `t_end`.
    pub fn n_samples(&self) -> u64 {
        let n = (self.t_end * self.sample_rate_hz).to_f64();
        if n.is_finite() && n > 0.0 {
            (n + 0.5) as u64
        } else {
            0
        }
    }
}

/// Mean square and peak magnitude of the samples from `t_start` on: what every
/// streaming measure averages (the band-limited objective, the `W_k`-weighted
/// RMS, a mount's relative motion).
#[derive(Debug, Clone, Copy)]
pub struct WindowStats<R: Real> {
    t_start: R,
    sum: R,
    count: u64,
    peak: R,
}

impl<R: Real> WindowStats<R> {
    /// Nothing taken yet; samples before `t_start` (s) will not count.
    pub fn new(t_start: R) -> Self {
        WindowStats {
            t_start,
            sum: R::ZERO,
            count: 0,
            peak: R::ZERO,
        }
    }
    /// Take the sample `y` at time `t` (counted from `t_start` on).
    pub fn push(&mut self, t: R, y: R) {
        if t >= self.t_start {
            self.sum += y * y;
            self.count += 1;
            self.peak = R::max_of(self.peak, y.abs());
        }
    }
    /// The mean square so far (units of the signal squared; 0 before a sample).
    pub fn mean_square(&self) -> R {
        if self.count == 0 {
            R::ZERO
        } else {
            self.sum / R::of(self.count as f64)
        }
    }
    /// The root mean square so far (units of the signal).
    pub fn rms(&self) -> R {
        self.mean_square().sqrt()
    }
    /// The largest magnitude taken.
    pub fn peak(&self) -> R {
        self.peak
    }
    /// Samples taken.
    pub fn count(&self) -> u64 {
        self.count
    }
}

/// Streaming band-limited mean square.
#[derive(Debug, Clone, Copy)]
pub struct BandLimitedMeanSquare<R: Real> {
    filter: Biquad<R>,
    stats: WindowStats<R>,
}

impl<R: Real> BandLimitedMeanSquare<R> {
    /// A fresh accumulator for `window`.
    pub fn new(window: &Window<R>) -> Self {
        BandLimitedMeanSquare {
            filter: Biquad::butterworth_lowpass(window.cutoff_hz, window.sample_rate_hz),
            stats: WindowStats::new(window.t_start),
        }
    }
    /// Take the sample `x` at time `t`; returns the filtered value.
    pub fn push(&mut self, t: R, x: R) -> R {
        let y = self.filter.push(x);
        self.stats.push(t, y);
        y
    }
    /// The mean square so far (units of the signal squared).
    pub fn mean_square(&self) -> R {
        self.stats.mean_square()
    }
    /// The largest filtered magnitude in the window.
    pub fn peak(&self) -> R {
        self.stats.peak()
    }
    /// Samples averaged.
    pub fn count(&self) -> u64 {
        self.stats.count()
    }
}

/// Integrate `model` from `t = 0` to `window.t_end`, calling `on_sample(t, y)` at
/// every sample time (including `t = 0`).
pub fn simulate_sampled<R, M, I, F, const N: usize>(
    model: &M,
    integrator: &mut I,
    window: &Window<R>,
    mut on_sample: F,
) -> Result<[R; N], OdeError>
where
    R: Real,
    M: Model<R, N>,
    I: Integrator<R, N, M>,
    F: FnMut(R, &[R; N]),
{
    let mut y = model.initial_state();
    let mut t = R::ZERO;
    let n = window.n_samples();
    let dt = R::ONE / window.sample_rate_hz;
    on_sample(t, &y);
    for k in 1..=n {
        let t_next = R::of(k as f64) * dt;
        integrator.advance(model, &mut t, &mut y, t_next)?;
        on_sample(t, &y);
    }
    Ok(y)
}

/// The band-limited mean square of `model`'s output over `window`.
pub fn band_limited_mean_square<R, M, I, const N: usize>(
    model: &M,
    integrator: &mut I,
    window: &Window<R>,
) -> Result<BandLimitedMeanSquare<R>, OdeError>
where
    R: Real,
    M: Model<R, N>,
    I: Integrator<R, N, M>,
{
    let mut acc = BandLimitedMeanSquare::new(window);
    simulate_sampled(model, integrator, window, |t, y| {
        acc.push(t, model.output(t, y));
    })?;
    Ok(acc)
}

/// Improvement of `j` over the baseline `j0`, `100·(J0 − J)/J0` (%).
pub fn improvement_percent<R: Real>(j0: R, j: R) -> R {
    R::of(100.0) * (j0 - j) / j0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_passes_dc_and_halves_power_at_the_cutoff() {
        let fs = 2000.0f64;
        let fc = 200.0;
        for (f, expect) in [(20.0, 1.0), (200.0, 0.5)] {
            let mut b = Biquad::butterworth_lowpass(fc, fs);
            let mut p = 0.0;
            let mut n = 0;
            for k in 0..20_000 {
                let t = f64::from(k) / fs;
                let y = b.push((2.0 * core::f64::consts::PI * f * t).sin());
                if k >= 10_000 {
                    p += y * y;
                    n += 1;
                }
            }
            let gain2 = 2.0 * p / f64::from(n);
            assert!((gain2 - expect).abs() < 0.01, "f = {f}: |H|² = {gain2}");
        }
    }

    #[test]
    fn tangent_series_matches_libm_over_the_allowed_cutoffs() {
        for k in 0..=145 {
            let x = f64::from(k) * 0.01;
            let t = tan_series(x);
            assert!(
                (t - x.tan()).abs() <= 1e-13 * x.tan().max(1.0),
                "x = {x}: {t}"
            );
        }
    }

    #[test]
    fn window_rejects_a_cutoff_above_nyquist() {
        let e = Window::<f64>::new(400.0, 200.0, 0.0, 1.0).unwrap_err();
        assert_eq!(e.field, "objective.cutoff_hz");
    }
}
