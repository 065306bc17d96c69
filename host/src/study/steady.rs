//! The steady state of a model at constant speed (Fig. 3): the per-revolution
//! peak of its band-limited output, run until it settles.

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::Design;
use hemopt_core::objective::Biquad;
use hemopt_core::ode::Integrator;
use serde::Serialize;

use crate::config::Config;
use crate::error::HemoptError;
use crate::models::{self, ModelKind, Plant, Visitor};
use crate::scenario::Scenario;

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct SteadyPeak {
    /// Engine speed (rpm).
    pub rpm: f64,
    /// Peak |signal| over the last revolution, after the 0–cutoff band limit.
    pub peak: f64,
    /// Revolutions simulated.
    pub revolutions: usize,
    /// Whether the steadiness criterion was met before the time limit.
    pub steady: bool,
}

/// Settings of the steady-state detection.
#[derive(Debug, Clone, Copy)]
pub struct SteadySettings {
    /// Relative change of the per-revolution peak that counts as steady.
    pub tol: f64,
    /// Consecutive steady revolutions required.
    pub revolutions: usize,
    /// Longest simulated time (s).
    pub t_max: f64,
}

struct SteadyVisitor<'a> {
    cfg: &'a Config,
    rpm: f64,
    settings: SteadySettings,
}

impl Visitor for SteadyVisitor<'_> {
    type Out = SteadyPeak;
    fn visit<M: Plant<N>, I: Integrator<f64, N, M>, const N: usize>(
        self,
        model: &M,
        mut integ: I,
        names: &'static [&'static str],
    ) -> Result<SteadyPeak, HemoptError> {
        let fs = self.cfg.objective.sample_rate_hz;
        let mut filter = Biquad::butterworth_lowpass(self.cfg.objective.cutoff_hz, fs);
        let mut y = model.initial_state();
        let mut t = 0.0;
        let rev = 60.0 / self.rpm;
        // Samples per revolution: at least the configured rate, at least 32.
        let per_rev = ((rev * fs).ceil() as usize).max(32);
        let dt = rev / per_rev as f64;
        let mut prev = f64::NAN;
        let mut run = 0;
        let mut k = 0usize;
        let mut revs = 0;
        let mut peak = 0.0;
        let mut steady = false;
        while (revs as f64) * rev < self.settings.t_max {
            peak = 0.0f64;
            for _ in 0..per_rev {
                k += 1;
                let tk = k as f64 * dt;
                integ
                    .advance(model, &mut t, &mut y, tk)
                    .map_err(|e| HemoptError::sim(e, names))?;
                let v = filter.push(model.output(tk, &y));
                peak = peak.max(v.abs());
            }
            revs += 1;
            if (peak - prev).abs() <= self.settings.tol * peak.max(f64::MIN_POSITIVE) {
                run += 1;
            } else {
                run = 0;
            }
            prev = peak;
            if run >= self.settings.revolutions {
                steady = true;
                break;
            }
        }
        Ok(SteadyPeak {
            rpm: self.rpm,
            peak,
            revolutions: revs,
            steady,
        })
    }
}

/// Steady-state peak of model `kind` with `design` at `rpm`.
pub fn steady_peak(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    rpm: f64,
    settings: SteadySettings,
) -> Result<SteadyPeak, HemoptError> {
    let profile = SpeedProfile::constant(rpm)?;
    // The run is as long as the steadiness needs, up to `t_max`; the
    // scenario's window only fixes the sampling.
    let scenario = Scenario::driven(cfg, profile, settings.t_max.max(60.0 / rpm))?;
    models::run(
        cfg,
        kind,
        design,
        &scenario,
        SteadyVisitor { cfg, rpm, settings },
    )
}
