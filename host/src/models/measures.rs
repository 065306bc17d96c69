//! What a run measures, in one pass over its samples, for every model and
//! scenario (`docs/model.md` §2 and §19):
//!
//! - the band-limited mean square of the model's signal over the window, and
//!   the largest filtered magnitude: the run-up's objective (seed Section IV.B);
//! - the signal's ISO 2631-1 `W_k`-weighted RMS over the window and its largest
//!   weighted magnitude: the low-speed duties' objective (model No. 1: the
//!   driver seat's vertical acceleration; models No. 2 and No. 3: the vertical
//!   force they transmit);
//! - each mount's relative motion along its axis, RMS and peak (mm): the shake.

use hemopt_core::comfort::WeightedRms;
use hemopt_core::objective::{BandLimitedMeanSquare, Window, WindowStats};
use hemopt_core::ode::Stats;
use hemopt_core::ParamError;
use serde::{Deserialize, Serialize};

use crate::error::HemoptError;
use crate::vehicle::MOUNTS;

/// The relative motion of one mount, engine against its base along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MountMotion {
    /// RMS over the window (mm).
    pub rms_mm: f64,
    /// Largest magnitude in the window (mm).
    pub peak_mm: f64,
}

/// The measures of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measures {
    /// Band-limited mean square of the signal over the window (the run-up's
    /// objective; the signal's unit squared).
    pub objective: f64,
    /// Largest band-limited magnitude of the signal in the window.
    pub peak: f64,
    /// The signal's `W_k`-weighted RMS over the window (the duties' objective).
    pub wk_rms: f64,
    /// Its largest weighted magnitude in the window.
    pub wk_peak: f64,
    /// Each mount's relative motion (one for model No. 3).
    pub mounts: Vec<MountMotion>,
    /// Integrator statistics.
    #[serde(skip)]
    pub stats: Stats,
}

impl Measures {
    /// The shake: the RMS over the mounts of each one's RMS motion (mm).
    pub fn shake_mm(&self) -> f64 {
        shake_mm(&self.mounts)
    }
}

/// The RMS over `mounts` of each one's RMS motion (mm).
pub fn shake_mm(mounts: &[MountMotion]) -> f64 {
    let n = mounts.len().max(1) as f64;
    (mounts.iter().map(|x| x.rms_mm * x.rms_mm).sum::<f64>() / n).sqrt()
}

/// The measures being taken during a run of `mounts` mounts.
#[derive(Debug, Clone)]
pub struct Meter {
    blms: BandLimitedMeanSquare<f64>,
    wk: WeightedRms<f64>,
    motion: [WindowStats<f64>; MOUNTS],
    mounts: usize,
}

impl Meter {
    /// A meter over `window` for `mounts` mounts (at most three).
    pub fn new(window: &Window<f64>, mounts: usize) -> Result<Self, ParamError> {
        let t0 = window.t_start();
        let wk = WeightedRms::new(window.sample_rate_hz(), t0).map_err(|e| ParamError {
            field: "objective.sample_rate_hz",
            ..e
        })?;
        Ok(Meter {
            blms: BandLimitedMeanSquare::new(window),
            wk,
            motion: [WindowStats::new(t0); MOUNTS],
            mounts: mounts.min(MOUNTS),
        })
    }

    /// Take the sample at `t`: the signal and each mount's compression (m).
    /// Returns the `W_k`-weighted signal.
    pub fn push(&mut self, t: f64, signal: f64, compressions: &[f64; MOUNTS]) -> f64 {
        self.blms.push(t, signal);
        for (s, x) in self.motion.iter_mut().zip(compressions).take(self.mounts) {
            s.push(t, 1e3 * x);
        }
        self.wk.push(t, signal)
    }

    /// The measures, refused when one is not finite (the response diverged
    /// without the integrator seeing it).
    pub fn finish(
        &self,
        stats: Stats,
        t_end: f64,
        names: &'static [&'static str],
    ) -> Result<Measures, HemoptError> {
        let m = Measures {
            objective: self.blms.mean_square(),
            peak: self.blms.peak(),
            wk_rms: self.wk.rms(),
            wk_peak: self.wk.peak(),
            mounts: self
                .motion
                .iter()
                .take(self.mounts)
                .map(|s| MountMotion {
                    rms_mm: s.rms(),
                    peak_mm: s.peak(),
                })
                .collect(),
            stats,
        };
        let finite = m.objective.is_finite()
            && m.wk_rms.is_finite()
            && m.mounts.iter().all(|x| x.rms_mm.is_finite());
        if !finite {
            return Err(HemoptError::sim(
                hemopt_core::OdeError::NonFinite { t: t_end, index: 0 },
                names,
            ));
        }
        Ok(m)
    }
}
