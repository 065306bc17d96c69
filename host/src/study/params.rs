//! The parameter study of Fig. 3 (seed Section III): each of twelve mount
//! parameters at ×0.5, ×1, ×2, the steady peaks over the speeds, the ranking.

use hemopt_core::hem::DesignRatios;
use rayon::prelude::*;
use serde::Serialize;

use super::steady::{steady_peak, SteadyPeak, SteadySettings};
use crate::config::Config;
use crate::error::HemoptError;
use crate::models::ModelKind;
use crate::progress::Progress;
use crate::study::Through;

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
    let mut c = cfg.clone().into_raw();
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
    c.vehicle.scale_rubber(key.unwrap_or_default(), factor);
    Config::new(c)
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

/// Influence of one parameter: mean over the speeds of |peak(×2) − peak(×0.5)| /
/// peak(×1), over the speeds at which all three runs reached steady state.
#[derive(Debug, Clone, Serialize)]
pub struct Influence {
    /// Parameter name.
    pub parameter: String,
    /// Mean relative change of the peak between ×0.5 and ×2.
    pub influence: f64,
    /// Speeds it is the mean over.
    pub speeds: usize,
    /// Speeds left out: one of the runs there did not reach steady state.
    pub unsteady_speeds: usize,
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
    parameter_study_through(cfg, s, &|e| e())
}

/// [`parameter_study`] with each steady-state run run through `through` (as an
/// optimization's evaluations, [`Through`]).
pub fn parameter_study_through(
    cfg: &Config,
    s: &StudySettings,
    through: &Through<'_, SteadyPeak>,
) -> Result<StudyOutcome, HemoptError> {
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
    // The baseline's speeds first (`None`), then each variation's.
    let jobs: Vec<(Option<usize>, f64)> = s
        .rpms
        .iter()
        .map(|&r| (None, r))
        .chain((0..variants.len()).flat_map(|v| s.rpms.iter().map(move |&r| (Some(v), r))))
        .collect();
    let design = DesignRatios::baseline();
    let bar = s
        .progress
        .count("parameter study", jobs.len() as u64, "steady-state runs");
    let n = s.rpms.len();
    let mut all = paced_map(&jobs, |&(v, r)| {
        let c = v.and_then(|v| variants.get(v)).map_or(cfg, |v| &v.2);
        let out = through(&|| steady_peak(c, ModelKind::Full, &design, r, s.steady));
        bar.inc();
        out
    })?;
    drop(bar);
    let results = all.split_off(n.min(all.len()));
    let base = all;
    let mut curves = Vec::new();
    let mut ranking = Vec::new();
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
        let spread = |a: &[SteadyPeak], b: &[SteadyPeak]| spread(a, b, &base);
        let (influence, speeds, unsteady_speeds) = match (lo, hi) {
            (Some((fa, a)), Some((fb, b))) if fa != fb => spread(a, b),
            // One variation only: its distance from the baseline, doubled to
            // compare with a two-sided spread.
            (Some((_, a)), _) => {
                let (m, k, u) = spread(a, &base);
                (2.0 * m, k, u)
            }
            _ => (0.0, 0, 0),
        };
        ranking.push(Influence {
            parameter: p.clone(),
            influence,
            speeds,
            unsteady_speeds,
        });
        for (f, pts) in by_factor {
            curves.push(StudyCurve {
                parameter: p.clone(),
                factor: f,
                points: pts,
            });
        }
    }
    // Largest first; a parameter with no steady speed at all (NaN) last.
    ranking.sort_by(|a, b| match (a.influence.is_nan(), b.influence.is_nan()) {
        (false, false) => b.influence.total_cmp(&a.influence),
        (x, y) => x.cmp(&y),
    });
    Ok(StudyOutcome {
        curves,
        ranking,
        infeasible,
    })
}

/// `f` over `items` on rayon's pool, the results in the order of `items`, or an
/// error of one of them (no more items are started after an error).
///
/// Called from outside the pool (the command line's thread, or a thread of
/// `reproduce` beside the optimizations), it hands the pool one item at a time
/// and keeps no more items waiting than the pool has threads: the pool's
/// threads never wait for one another at a barrier, and work handed to the
/// pool meanwhile by other threads (an optimization's batch) waits behind at
/// most that many items instead of behind the whole study. Inside the pool it
/// is a plain parallel map.
fn paced_map<T: Sync, R: Send, E: Send>(
    items: &[T],
    f: impl Fn(&T) -> Result<R, E> + Sync,
) -> Result<Vec<R>, E> {
    if rayon::current_thread_index().is_some() {
        return items.par_iter().map(&f).collect();
    }
    let in_flight = rayon::current_num_threads().max(1);
    let mut out: Vec<Option<R>> = items.iter().map(|_| None).collect();
    let mut failed: Option<(usize, E)> = None;
    let (tx, rx) = std::sync::mpsc::channel();
    let f = &f;
    rayon::in_place_scope(|scope| {
        let mut next = items.iter().enumerate();
        let mut pending = 0usize;
        loop {
            while pending < in_flight && failed.is_none() {
                let Some((k, item)) = next.next() else { break };
                let tx = tx.clone();
                // A panic in `f` is carried back and raised here, on the
                // caller's thread, rather than leaving this loop waiting.
                scope.spawn(move |_| {
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(item)));
                    let _ = tx.send((k, r));
                });
                pending += 1;
            }
            if pending == 0 {
                break;
            }
            let Ok((k, r)) = rx.recv() else { break };
            pending -= 1;
            match r {
                Ok(Ok(r)) => {
                    if let Some(slot) = out.get_mut(k) {
                        *slot = Some(r);
                    }
                }
                // The first item in order among those that failed.
                Ok(Err(e)) => {
                    if failed.as_ref().is_none_or(|(j, _)| k < *j) {
                        failed = Some((k, e));
                    }
                }
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    match failed {
        Some((_, e)) => Err(e),
        None => Ok(out.into_iter().flatten().collect()),
    }
}

/// `(mean, speeds used, speeds left out)` of `|b − a| / base` over the speeds at
/// which all three runs reached steady state: an unsettled peak is not a
/// steady-state one.
fn spread(a: &[SteadyPeak], b: &[SteadyPeak], base: &[SteadyPeak]) -> (f64, usize, usize) {
    let used: Vec<f64> = a
        .iter()
        .zip(b)
        .zip(base)
        .filter(|((x, y), z)| x.steady && y.steady && z.steady)
        .map(|((x, y), z)| (y.peak - x.peak).abs() / z.peak.max(f64::MIN_POSITIVE))
        .collect();
    let k = used.len();
    let mean = if k == 0 {
        f64::NAN
    } else {
        used.iter().sum::<f64>() / k as f64
    };
    (mean, k, base.len().saturating_sub(k))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn the_paced_map_keeps_the_order_and_stops_at_an_error() {
        let items: Vec<usize> = (0..40).collect();
        let square = |k: &usize| Ok::<_, usize>(k * k);
        let want: Vec<usize> = items.iter().map(|k| k * k).collect();
        // From outside the pool (this test's thread) and inside it.
        assert_eq!(paced_map(&items, square), Ok(want.clone()));
        let inside = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| paced_map(&items, square));
        assert_eq!(inside, Ok(want));
        // Items 7 and 30 fail: the first of them is told, and the items after
        // the failure are not all started.
        let started = AtomicUsize::new(0);
        let r = paced_map(&items, |&k| {
            started.fetch_add(1, Ordering::Relaxed);
            std::thread::sleep(std::time::Duration::from_millis(2));
            if k == 7 || k == 30 {
                Err(k)
            } else {
                Ok(k)
            }
        });
        assert_eq!(r, Err(7));
        assert!(started.load(Ordering::Relaxed) < items.len());
    }

    #[test]
    fn the_spread_leaves_out_speeds_with_an_unsteady_run() {
        let pt = |peak: f64, steady: bool| SteadyPeak {
            rpm: 1000.0,
            peak,
            revolutions: 10,
            steady,
        };
        let base = [pt(1.0, true), pt(2.0, true), pt(4.0, false)];
        let lo = [pt(0.5, true), pt(1.0, false), pt(1.0, true)];
        let hi = [pt(1.5, true), pt(3.0, true), pt(9.0, true)];
        // Only the first speed has three steady runs: |1.5 − 0.5| / 1.
        assert_eq!(spread(&lo, &hi, &base), (1.0, 1, 2));
        let none = [pt(1.0, false); 3];
        let (m, k, u) = spread(&none, &hi, &base);
        assert!(m.is_nan() && k == 0 && u == 3);
    }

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
