//! Mount characterization as in the laboratory: the upper end is driven with
//! `x_e = X·sin(2πft)`, the base is fixed, and the dynamic stiffness is the first
//! harmonic of the transmitted force (eq. (7)) over the displacement amplitude, at
//! steady state:
//!
//! ```text
//! F_T ≈ X (K' sin ωt + K'' cos ωt),   |K| = √(K'² + K''²),   loss angle = atan2(K'', K')
//! ```
//!
//! Steady state is detected, not assumed: the first harmonic of consecutive cycles
//! must agree to a relative tolerance.

use hemopt_core::hem::{HemParams, Shaker, HEM_STATES};
use hemopt_core::ode::{Integrator, Rosenbrock, RosenbrockMethod, Tolerances};
use hemopt_core::OdeError;
use serde::Serialize;

use crate::progress::Bar;

/// The lowest frequency of a measurement (Hz): down to a quasi-static 1 mHz;
/// below, the first harmonic is the static stiffness, and periods of 1e300 s
/// only overflow the integrator's time.
pub const MIN_FREQUENCY_HZ: f64 = 1e-3;
/// The highest frequency of a measurement (Hz).
pub const MAX_FREQUENCY_HZ: f64 = 2000.0;
/// The largest displacement amplitude of a measurement (mm).
pub const MAX_AMPLITUDE_MM: f64 = 10.0;

/// Settings of a dynamic-stiffness measurement.
#[derive(Debug, Clone, Copy)]
pub struct DynStiffSettings {
    /// Samples per excitation cycle for the Fourier projection.
    pub samples_per_cycle: usize,
    /// Relative change of the first harmonic between cycles that counts as steady.
    pub steady_tol: f64,
    /// Consecutive steady cycles required.
    pub steady_cycles: usize,
    /// Most cycles simulated before giving up on steadiness.
    pub max_cycles: usize,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerances as a fraction of the state scales of the stroke.
    pub atol_frac: f64,
}

impl Default for DynStiffSettings {
    fn default() -> Self {
        DynStiffSettings {
            samples_per_cycle: 64,
            steady_tol: 1e-4,
            steady_cycles: 3,
            max_cycles: 400,
            rtol: 1e-6,
            atol_frac: 1e-7,
        }
    }
}

/// One point of a dynamic-stiffness curve.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct DynStiffPoint {
    /// Excitation frequency (Hz).
    pub frequency_hz: f64,
    /// |K| (N/m).
    pub stiffness_n_per_m: f64,
    /// Loss angle (degrees).
    pub loss_angle_deg: f64,
    /// Storage stiffness K' (N/m).
    pub storage_n_per_m: f64,
    /// Loss stiffness K'' (N/m).
    pub loss_n_per_m: f64,
    /// Cycles simulated until steady.
    pub cycles: usize,
    /// Whether steady state was reached within the cycle limit.
    pub steady: bool,
    /// Largest decoupler displacement over the last cycle (m).
    pub x_d_peak_m: f64,
}

/// A fluid state at the start of an excitation cycle (`ωt` a multiple of 2π).
pub type CycleState = [f64; HEM_STATES];

/// Measure the dynamic stiffness of `hem` at `frequency_hz` and displacement
/// amplitude `amplitude_m`, from the fluid at rest.
pub fn measure(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequency_hz: f64,
    settings: &DynStiffSettings,
) -> Result<DynStiffPoint, OdeError> {
    measure_from(hem, amplitude_m, frequency_hz, settings, &[0.0; HEM_STATES]).map(|(p, _)| p)
}

/// [`measure`] from the fluid state `start` at the start of a cycle; also
/// returns the state at the end of the last cycle simulated. A start near the
/// periodic response (e.g. that of a mount with nearly the same parameters, as
/// in a fit) reaches steady state in fewer cycles and leaves a smaller transient
/// in the result than a start from rest.
pub fn measure_from(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequency_hz: f64,
    settings: &DynStiffSettings,
    start: &CycleState,
) -> Result<(DynStiffPoint, CycleState), OdeError> {
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let shaker = Shaker {
        hem: *hem,
        amplitude: amplitude_m,
        omega,
    };
    let period = 1.0 / frequency_hz;
    let atol = hem.fluid_atol(amplitude_m, settings.atol_frac);
    // The tolerances come validated from the configuration; what can still fail is
    // a step limit (an eighth of the period) that is not a positive number.
    let tol = Tolerances::new(settings.rtol, atol, 1e-14, period / 8.0)
        .map_err(|_| OdeError::InvalidSpan)?;
    let mut integ = Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol);
    let mut y = *start;
    let mut t = 0.0;
    let n = settings.samples_per_cycle.max(8);
    let dt = period / n as f64;
    let mut prev: Option<(f64, f64)> = None;
    let mut steady_run = 0;
    let mut last = (0.0, 0.0);
    let mut cycles = 0;
    let mut x_d_peak = 0.0f64;
    let mut steady = false;
    while cycles < settings.max_cycles {
        let t0 = cycles as f64 * period;
        let (mut s, mut c) = (0.0, 0.0);
        x_d_peak = 0.0;
        for k in 1..=n {
            let tk = t0 + k as f64 * dt;
            integ.advance(&shaker, &mut t, &mut y, tk)?;
            let f = shaker.transmitted_force(tk, &y);
            let ph = omega * tk;
            s += f * ph.sin();
            c += f * ph.cos();
            x_d_peak = x_d_peak.max(y[hemopt_core::hem::X_D].abs());
        }
        cycles += 1;
        let a = (2.0 * s / n as f64, 2.0 * c / n as f64);
        if let Some(p) = prev {
            let d = ((a.0 - p.0).powi(2) + (a.1 - p.1).powi(2)).sqrt();
            let m = (a.0 * a.0 + a.1 * a.1).sqrt().max(f64::MIN_POSITIVE);
            if d / m < settings.steady_tol {
                steady_run += 1;
            } else {
                steady_run = 0;
            }
        }
        prev = Some(a);
        last = a;
        if steady_run >= settings.steady_cycles {
            steady = true;
            break;
        }
    }
    let k1 = last.0 / amplitude_m;
    let k2 = last.1 / amplitude_m;
    let point = DynStiffPoint {
        frequency_hz,
        stiffness_n_per_m: (k1 * k1 + k2 * k2).sqrt(),
        loss_angle_deg: k2.atan2(k1).to_degrees(),
        storage_n_per_m: k1,
        loss_n_per_m: k2,
        cycles,
        steady,
        x_d_peak_m: x_d_peak,
    };
    Ok((point, y))
}

/// Logarithmically spaced frequencies from `fmin` to `fmax` (Hz), `points` of them.
pub fn log_frequencies(fmin: f64, fmax: f64, points: usize) -> Vec<f64> {
    if points <= 1 {
        return vec![fmin];
    }
    let (a, b) = (fmin.ln(), fmax.ln());
    (0..points)
        .map(|k| (a + (b - a) * k as f64 / (points - 1) as f64).exp())
        .collect()
}

/// A sweep, in parallel over frequencies (each point is independent).
pub fn sweep(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequencies: &[f64],
    settings: &DynStiffSettings,
) -> Result<Vec<DynStiffPoint>, OdeError> {
    sweep_with_progress(hem, amplitude_m, frequencies, settings, &Bar::hidden())
}

/// [`sweep`], ticking `bar` once per frequency done.
pub fn sweep_with_progress(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequencies: &[f64],
    settings: &DynStiffSettings,
    bar: &Bar,
) -> Result<Vec<DynStiffPoint>, OdeError> {
    use rayon::prelude::*;
    frequencies
        .par_iter()
        .map(|&f| measure(hem, amplitude_m, f, settings))
        .inspect(|_| bar.inc())
        .collect()
}
