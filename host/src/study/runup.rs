//! The run-up response of Fig. 4: a model's band-limited output over the
//! run-up, reduced to peak and RMS in speed bins.

use hemopt_core::hem::Design;
use hemopt_core::objective::BandLimitedMeanSquare;
use hemopt_core::ode::Integrator;
use serde::Serialize;

use crate::config::Config;
use crate::error::HemoptError;
use crate::models::{self, ModelKind, Plant, Visitor};
use crate::scenario::Scenario;

/// Band-limited output of a model over the run-up, reduced to speed bins.
#[derive(Debug, Clone, Serialize)]
pub struct RunUpCurve {
    /// Bin centres (rpm).
    pub rpm: Vec<f64>,
    /// Peak |signal| in each bin.
    pub peak: Vec<f64>,
    /// RMS of the signal in each bin.
    pub rms: Vec<f64>,
    /// Band-limited mean square over the run-up (the objective).
    pub objective: f64,
}

struct RunUpVisitor<'a> {
    cfg: &'a Config,
    scenario: &'a Scenario,
    bin_rpm: f64,
}

impl Visitor for RunUpVisitor<'_> {
    type Out = RunUpCurve;
    fn visit<M: Plant<N>, I: Integrator<f64, N, M>, const N: usize>(
        self,
        model: &M,
        integ: I,
        names: &'static [&'static str],
    ) -> Result<RunUpCurve, HemoptError> {
        let rc = &self.cfg.run_up;
        let nb = (((rc.rpm_end - rc.rpm_start) / self.bin_rpm).ceil() as usize).max(1);
        let mut peak = vec![0.0f64; nb];
        let mut sum = vec![0.0f64; nb];
        let mut cnt = vec![0usize; nb];
        let window = self.scenario.window();
        let mut acc = BandLimitedMeanSquare::new(window);
        let profile = self.scenario.profile();
        let t_settle = window.t_start();
        models::run_samples(model, integ, window, names, |t, y| {
            let v = acc.push(t, model.output(t, y));
            if t >= t_settle {
                let b = ((profile.rpm(t) - rc.rpm_start) / self.bin_rpm) as usize;
                let b = b.min(nb - 1);
                peak[b] = peak[b].max(v.abs());
                sum[b] += v * v;
                cnt[b] += 1;
            }
        })?;
        Ok(RunUpCurve {
            rpm: (0..nb)
                .map(|b| rc.rpm_start + (b as f64 + 0.5) * self.bin_rpm)
                .collect(),
            peak,
            rms: sum
                .iter()
                .zip(&cnt)
                .map(|(s, &c)| if c > 0 { (s / c as f64).sqrt() } else { 0.0 })
                .collect(),
            objective: acc.mean_square(),
        })
    }
}

/// The run-up response of model `kind` with `design`, binned by `bin_rpm`.
pub fn run_up_curve(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    bin_rpm: f64,
) -> Result<RunUpCurve, HemoptError> {
    let scenario = Scenario::run_up(cfg)?;
    models::run(
        cfg,
        kind,
        design,
        &scenario,
        RunUpVisitor {
            cfg,
            scenario: &scenario,
            bin_rpm,
        },
    )
}
