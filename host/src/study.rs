//! The paper's studies: the optimization of each model (Section IV), the
//! parameter study of Fig. 3 (Section III), Table I and Fig. 4 (Section V).

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{Design, DesignRatios};
use hemopt_core::objective::{improvement_percent, BandLimitedMeanSquare, Biquad, Model, Window};
use hemopt_core::ode::Integrator;
use rayon::prelude::*;
use serde::Serialize;

use crate::config::design::MAX_VARIABLES;
use crate::config::{Config, DesignSpace};
use crate::dts_driver::{minimize_fallible_observed, DriverOptions};
use crate::error::HemoptError;
use crate::models::{self, ModelKind, ModelVisitor};
use crate::progress::{Bar, Progress};

/// A design with its objective and improvement over the baseline.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DesignResult {
    /// Ratios, in the order of `[design] variables` (default K_r, C_1, I_i, R_i, C_b).
    pub ratios: Vec<f64>,
    /// The objective in the model it was optimized in.
    pub objective: f64,
    /// Improvement over the baseline in that model (%).
    pub improvement_percent: f64,
}

/// The outcome of `hemopt optimize`.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    /// Model number.
    pub model: u8,
    /// Objective of the baseline design.
    pub baseline_objective: f64,
    /// The global optimum found.
    pub global: DesignResult,
    /// Distinct local optima, best first, pairwise ≥ `d_min` apart (the first is
    /// the global optimum).
    pub local_optima: Vec<DesignResult>,
    /// Objective evaluations.
    pub evaluations: u64,
    /// Why DTS stopped.
    pub termination: &'static str,
    /// Evaluations that failed (counted as worst).
    pub failed_evaluations: u64,
    /// Seed of the run.
    pub seed: u64,
    /// Minimum distance between reported optima (ratio units, eq. (32)).
    pub d_min: f64,
}

/// Run DTS on model `kind` with `budget` evaluations, telling them to `bar`
/// (made by [`Progress::optimization`]).
pub fn optimize(
    cfg: &Config,
    kind: ModelKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
) -> Result<OptimizeReport, HemoptError> {
    let space = cfg.design_space()?;
    space.check_box(&cfg.hem)?;
    // DTS works on arrays of a fixed length: one search per number of variables.
    macro_rules! by_dimension {
        ($($n:literal)*) => {
            match space.len() {
                $($n => optimize_in::<$n>(cfg, &space, kind, budget, seed, bar),)*
                n => Err(HemoptError::Input {
                    field: "design.variables".into(),
                    message: format!("{n} variables: allowed 1 to {MAX_VARIABLES}"),
                }),
            }
        };
    }
    by_dimension!(1 2 3 4 5 6 7 8 9 10 11 12)
}

/// [`optimize`] over the `N` variables of `space`.
fn optimize_in<const N: usize>(
    cfg: &Config,
    space: &DesignSpace,
    kind: ModelKind,
    budget: u64,
    seed: u64,
    bar: &Bar,
) -> Result<OptimizeReport, HemoptError> {
    let base = models::evaluate(cfg, kind, &space.baseline())?.objective;
    bar.baseline(base);
    let mut opts = DriverOptions::for_dimension(N);
    opts.config.budget = budget;
    let d_min = opts.config.d_min;
    let f = |x: &[f64; N]| -> Result<f64, HemoptError> {
        let d = space.point("design", x)?;
        Ok(models::evaluate(cfg, kind, &d)?.objective)
    };
    let (lo, hi) = (space.lower(), space.upper());
    let lower: [f64; N] = std::array::from_fn(|i| lo.get(i).copied().unwrap_or(f64::NAN));
    let upper: [f64; N] = std::array::from_fn(|i| hi.get(i).copied().unwrap_or(f64::NAN));
    let out = minimize_fallible_observed(f, lower, upper, &opts, seed, |done, _, j| {
        bar.evaluated(done, j)
    })?;
    let result = |x: [f64; N], j: f64| DesignResult {
        ratios: x.to_vec(),
        objective: j,
        improvement_percent: improvement_percent(base, j),
    };
    Ok(OptimizeReport {
        model: kind.number(),
        baseline_objective: base,
        global: result(out.best.x, out.best.f),
        local_optima: out.local_optima.iter().map(|p| result(p.x, p.f)).collect(),
        evaluations: out.evaluations,
        termination: out.termination.as_str(),
        failed_evaluations: out.non_finite,
        seed,
        d_min,
    })
}

// ---------------------------------------------------------------------------------
// Steady state at constant speed (Fig. 3)
// ---------------------------------------------------------------------------------

/// The steady-state peak of a model's band-limited output at constant speed.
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

impl ModelVisitor for SteadyVisitor<'_> {
    type Out = SteadyPeak;
    fn visit<M: Model<f64, N> + Sync, I: Integrator<f64, N, M>, const N: usize>(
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
    models::visit_model(
        cfg,
        kind,
        design,
        profile,
        SteadyVisitor { cfg, rpm, settings },
    )
}

/// The twelve HEM parameters of the parameter study (seed Section III), by the
/// paper's symbols of the core's parameter list
/// ([`HEM_PARAMETERS`](hemopt_core::hem::HEM_PARAMETERS)).
pub const STUDY_PARAMETERS: [&str; 12] = [
    "K_r", "C_r", "C_1", "C_2", "I_i", "R_i", "I_d", "R_d", "C_b", "I_b", "R_b", "A_b",
];

/// The configuration key (`[hem]`) of a study parameter's symbol, or of a key.
pub fn study_parameter_key(name: &str) -> Option<&'static str> {
    hemopt_core::hem::HEM_PARAMETERS
        .iter()
        .find(|p| p.symbol == name || p.name == name)
        .map(|p| p.name)
}

/// A configuration with parameter `name` (a symbol as in [`STUDY_PARAMETERS`] or
/// a `[hem]` key) multiplied by `factor`.
pub fn scaled_parameter(cfg: &Config, name: &str, factor: f64) -> Result<Config, HemoptError> {
    let mut c = cfg.clone();
    let key = study_parameter_key(name);
    let Some(slot) = key.and_then(|k| c.hem.get_mut(k)) else {
        return Err(HemoptError::Input {
            field: "parameter".into(),
            message: format!(
                "`{name}` is not a HEM parameter; allowed: {}",
                STUDY_PARAMETERS.join(", ")
            ),
        });
    };
    *slot *= factor;
    // In models No. 1 and 2 each mount carries its own rubber (per direction);
    // K_r and C_r scale it there too, as the K_r design ratio does.
    for m in c.vehicle.powertrain.mounts.iter_mut() {
        match key.unwrap_or_default() {
            "k_r" => m.stiffness_n_per_m.iter_mut().for_each(|k| *k *= factor),
            "c_r" => m.damping_n_s_per_m.iter_mut().for_each(|k| *k *= factor),
            _ => {}
        }
    }
    c.validate()?;
    Ok(c)
}

/// One curve of Fig. 3: steady-state peak versus speed for a parameter factor.
#[derive(Debug, Clone, Serialize)]
pub struct StudyCurve {
    /// Parameter name.
    pub parameter: String,
    /// Factor on the baseline value (0.5, 1 or 2).
    pub factor: f64,
    /// Points (rpm, peak).
    pub points: Vec<SteadyPeak>,
}

/// Influence of one parameter: mean over the grid of |peak(×2) − peak(×0.5)| / peak(×1).
#[derive(Debug, Clone, Serialize)]
pub struct Influence {
    /// Parameter name.
    pub parameter: String,
    /// Mean relative change of the peak between ×0.5 and ×2.
    pub influence: f64,
}

/// Settings of the parameter study.
#[derive(Debug, Clone)]
pub struct StudySettings {
    /// Engine speeds (rpm).
    pub rpms: Vec<f64>,
    /// Factors on each parameter.
    pub factors: Vec<f64>,
    /// Steady-state detection.
    pub steady: SteadySettings,
    /// Parameters studied.
    pub parameters: Vec<String>,
    /// Where its bar goes (steady-state runs done of their total).
    pub progress: Progress,
}

/// A parameter variation the mount cannot take (e.g. a bell plate larger than the
/// mount area), left out of the study.
#[derive(Debug, Clone, Serialize)]
pub struct Infeasible {
    /// Parameter name.
    pub parameter: String,
    /// Factor on the baseline value.
    pub factor: f64,
    /// The validation message.
    pub reason: String,
}

/// The outcome of the parameter study.
#[derive(Debug, Clone, Serialize)]
pub struct StudyOutcome {
    /// One curve per feasible (parameter, factor).
    pub curves: Vec<StudyCurve>,
    /// Parameters by influence, largest first.
    pub ranking: Vec<Influence>,
    /// Variations left out.
    pub infeasible: Vec<Infeasible>,
}

/// The parameter study of Fig. 3 on model No. 1: curves and a ranking.
pub fn parameter_study(cfg: &Config, s: &StudySettings) -> Result<StudyOutcome, HemoptError> {
    // Every (parameter, factor, rpm) is independent: one flat parallel map, with
    // the baseline computed once.
    let mut variants: Vec<(String, f64, Config)> = Vec::new();
    let mut infeasible = Vec::new();
    for p in &s.parameters {
        for &f in &s.factors {
            if f == 1.0 {
                continue;
            }
            match scaled_parameter(cfg, p, f) {
                Ok(c) => variants.push((p.clone(), f, c)),
                Err(HemoptError::Input { field, message }) if field == "parameter" => {
                    return Err(HemoptError::Input { field, message })
                }
                Err(e) => infeasible.push(Infeasible {
                    parameter: p.clone(),
                    factor: f,
                    reason: e.to_string(),
                }),
            }
        }
    }
    let jobs: Vec<(usize, f64)> = (0..variants.len())
        .flat_map(|v| s.rpms.iter().map(move |&r| (v, r)))
        .collect();
    let design = DesignRatios::baseline();
    let bar = s.progress.count(
        "parameter study",
        (s.rpms.len() + jobs.len()) as u64,
        "steady-state runs",
    );
    let tick = || bar.inc();
    let base: Vec<SteadyPeak> = s
        .rpms
        .par_iter()
        .map(|&r| steady_peak(cfg, ModelKind::Full, &design, r, s.steady))
        .inspect(|_| tick())
        .collect::<Result<_, _>>()?;
    let results: Vec<SteadyPeak> = jobs
        .par_iter()
        .map(|&(v, r)| steady_peak(&variants[v].2, ModelKind::Full, &design, r, s.steady))
        .inspect(|_| tick())
        .collect::<Result<_, _>>()?;
    drop(bar);
    let mut curves = Vec::new();
    let mut ranking = Vec::new();
    let n = s.rpms.len();
    for p in &s.parameters {
        let mut by_factor: Vec<(f64, Vec<SteadyPeak>)> = Vec::new();
        for &f in &s.factors {
            if f == 1.0 {
                by_factor.push((f, base.clone()));
            } else if let Some(v) = variants.iter().position(|(q, g, _)| q == p && *g == f) {
                by_factor.push((f, results[v * n..(v + 1) * n].to_vec()));
            }
        }
        // Influence: the spread of the curves that exist, relative to the baseline.
        let lo = by_factor
            .iter()
            .filter(|(f, _)| *f != 1.0)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let hi = by_factor
            .iter()
            .filter(|(f, _)| *f != 1.0)
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let spread = |a: &[SteadyPeak], b: &[SteadyPeak]| {
            a.iter()
                .zip(b)
                .zip(&base)
                .map(|((x, y), z)| (y.peak - x.peak).abs() / z.peak.max(f64::MIN_POSITIVE))
                .sum::<f64>()
                / n.max(1) as f64
        };
        let influence = match (lo, hi) {
            (Some((fa, a)), Some((fb, b))) if fa != fb => spread(a, b),
            // One variation only: its distance from the baseline, doubled to
            // compare with a two-sided spread.
            (Some((_, a)), _) => 2.0 * spread(a, &base),
            _ => 0.0,
        };
        ranking.push(Influence {
            parameter: p.clone(),
            influence,
        });
        for (f, pts) in by_factor {
            curves.push(StudyCurve {
                parameter: p.clone(),
                factor: f,
                points: pts,
            });
        }
    }
    ranking.sort_by(|a, b| b.influence.total_cmp(&a.influence));
    Ok(StudyOutcome {
        curves,
        ranking,
        infeasible,
    })
}

// ---------------------------------------------------------------------------------
// Run-up response versus speed (Fig. 4)
// ---------------------------------------------------------------------------------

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
    profile: SpeedProfile<f64>,
    window: Window<f64>,
    bin_rpm: f64,
}

impl ModelVisitor for RunUpVisitor<'_> {
    type Out = RunUpCurve;
    fn visit<M: Model<f64, N> + Sync, I: Integrator<f64, N, M>, const N: usize>(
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
        let mut acc = BandLimitedMeanSquare::new(&self.window);
        let profile = self.profile;
        let t_settle = rc.t_settle_s;
        models::run_samples(model, integ, &self.window, names, |t, y| {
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
    let profile = cfg.run_up.profile()?;
    let window = cfg.window()?;
    models::visit_model(
        cfg,
        kind,
        design,
        profile,
        RunUpVisitor {
            cfg,
            profile,
            window,
            bin_rpm,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rubber_parameters_scale_every_mount_of_the_vehicle_too() {
        let c0 = Config::default();
        let c = scaled_parameter(&c0, "K_r", 2.0).unwrap();
        assert_eq!(c.hem.get("k_r"), c0.hem.get("k_r").map(|k| 2.0 * k));
        for (a, b) in c
            .vehicle
            .powertrain
            .mounts
            .iter()
            .zip(&c0.vehicle.powertrain.mounts)
        {
            for (x, y) in a.stiffness_n_per_m.iter().zip(&b.stiffness_n_per_m) {
                assert_eq!(*x, 2.0 * y);
            }
            assert_eq!(a.damping_n_s_per_m, b.damping_n_s_per_m);
        }
        let c = scaled_parameter(&c0, "C_r", 0.5).unwrap();
        assert_eq!(
            c.vehicle.powertrain.mounts[1].damping_n_s_per_m[2],
            0.5 * c0.vehicle.powertrain.mounts[1].damping_n_s_per_m[2]
        );
    }

    #[test]
    fn a_bell_plate_larger_than_the_mount_is_refused_and_unknown_names_are_input_errors() {
        let c0 = Config::default();
        assert!(matches!(
            scaled_parameter(&c0, "A_b", 2.0),
            Err(HemoptError::Param(e)) if e.field == "hem.a_b"
        ));
        assert!(matches!(
            scaled_parameter(&c0, "X_q", 2.0),
            Err(HemoptError::Input { .. })
        ));
    }
}
