//! A batch of designs against the baseline, and the mount on the shaker.

use std::sync::atomic::AtomicBool;

use hemopt::cli::args::{closed, count_in, open_closed};
use hemopt::error::{bound, num, HemoptError};
use hemopt::models::ModelKind;
use hemopt::scenario::Duty;

use super::{input, unix_now, Config, Result};

/// The outcome of [`evaluate`], one entry per design in the order given.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The duty's objective of each design (`objective_unit`).
    pub objective: Vec<f64>,
    /// `100 (J₀ − J) / J₀` of each against the baseline (%).
    pub improvement_percent: Vec<f64>,
    /// The largest band-limited magnitude of the signal (its unit).
    pub peak: Vec<f64>,
    /// The signal's `W_k`-weighted RMS (its unit).
    pub wk_rms: Vec<f64>,
    /// The signal's largest `W_k`-weighted magnitude (its unit).
    pub wk_peak: Vec<f64>,
    /// The RMS over the mounts of each one's RMS relative motion (mm).
    pub shake_rms_mm: Vec<f64>,
    /// Each mount's RMS relative motion (mm), a row per design.
    pub mount_rms_mm: Vec<Vec<f64>>,
    /// Each mount's largest relative motion (mm), a row per design.
    pub mount_peak_mm: Vec<Vec<f64>>,
    /// Mounts of the model (3, or 1 for model No. 3).
    pub mounts: usize,
    /// The baseline design's objective (`objective_unit`).
    pub baseline_objective: f64,
    /// The objective's unit.
    pub objective_unit: &'static str,
    /// What the objective measures.
    pub signal: &'static str,
    /// When the work began and ended (s since the Unix epoch).
    pub started_unix_s: f64,
    /// See `started_unix_s`.
    pub finished_unix_s: f64,
}

/// Check `designs` as [`evaluate`] does before it runs them (the model
/// applies to `cfg`, each row is a design of its space, named `designs[i]`),
/// without running them.
pub fn check_designs(
    cfg: &Config,
    kind: ModelKind,
    designs: &[Vec<f64>],
    columns: usize,
) -> Result<()> {
    hemopt::design::check_applies(cfg, kind)?;
    let space = cfg.design_space()?;
    if designs.is_empty() && columns != space.len() {
        // No row to name: say what the columns are.
        return Err(input(
            "designs",
            format!(
                "an array of shape (0, {columns}): give {} columns, the ratios of {}",
                space.len(),
                space.symbols()
            ),
        ));
    }
    for (i, x) in designs.iter().enumerate() {
        space.point(&format!("designs[{i}]"), x)?;
    }
    Ok(())
}

/// Each of `designs` (ratios in the order of `[design] variables`) in model
/// `kind` under `duty`, against the baseline, on rayon's pool of the calling
/// thread; a set `cancel` stops it between designs. `columns`: the columns
/// of the caller's array (checked when it has no rows).
pub fn evaluate(
    cfg: &Config,
    kind: ModelKind,
    duty: Duty,
    designs: &[Vec<f64>],
    columns: usize,
    cancel: Option<&AtomicBool>,
) -> Result<Batch> {
    check_designs(cfg, kind, designs, columns)?;
    let started_unix_s = unix_now();
    let out = hemopt::batch::evaluate_designs(cfg, kind, duty, designs, cancel)?;
    let finished_unix_s = unix_now();
    let d = &out.designs;
    let col = |f: fn(&hemopt::batch::DesignOutcome) -> f64| d.iter().map(f).collect::<Vec<f64>>();
    Ok(Batch {
        objective: col(|o| o.objective),
        improvement_percent: col(|o| o.improvement_percent),
        peak: col(|o| o.measures.peak),
        wk_rms: col(|o| o.measures.wk_rms),
        wk_peak: col(|o| o.measures.wk_peak),
        shake_rms_mm: col(|o| o.measures.shake_mm()),
        mount_rms_mm: d
            .iter()
            .map(|o| o.measures.mounts.iter().map(|m| m.rms_mm).collect())
            .collect(),
        mount_peak_mm: d
            .iter()
            .map(|o| o.measures.mounts.iter().map(|m| m.peak_mm).collect())
            .collect(),
        mounts: kind.mount_names(cfg).len(),
        baseline_objective: out.baseline_objective,
        objective_unit: out.objective_unit,
        signal: out.signal,
        started_unix_s,
        finished_unix_s,
    })
}

// ---------------------------------------------------------------- the mount on the shaker

/// One point of a dynamic-stiffness curve.
pub use hemopt::dynstiff::DynStiffPoint as StiffnessPoint;

/// The mount of `cfg` on the shaker at `amplitude_m` (m, `(0, 10 mm]`) and
/// each of `frequencies_hz` (each in `[1 mHz, 2 kHz]`), as `hemopt dynstiff`
/// measures it, in parallel over the frequencies.
pub fn dynamic_stiffness(
    cfg: &Config,
    frequencies_hz: &[f64],
    amplitude_m: f64,
) -> Result<Vec<StiffnessPoint>> {
    use hemopt::dynstiff::{MAX_AMPLITUDE_MM, MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ};
    let amp = open_closed("amplitude_m", amplitude_m, 0.0, MAX_AMPLITUDE_MM * 1e-3)?;
    for (i, &f) in frequencies_hz.iter().enumerate() {
        closed(
            &format!("frequencies_hz[{i}]"),
            f,
            MIN_FREQUENCY_HZ,
            MAX_FREQUENCY_HZ,
        )?;
    }
    let hem = cfg.hem.params()?;
    let settings = hemopt::dynstiff::DynStiffSettings::default();
    hemopt::dynstiff::sweep(&hem, amp, frequencies_hz, &settings).map_err(|e| {
        let lo = frequencies_hz.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = frequencies_hz.iter().copied().fold(0.0, f64::max);
        HemoptError::sim(e, &hemopt_core::hem::HEM_STATE_NAMES).in_run(
            format!(
                "dynamic stiffness of the mount at {} mm, {}–{} Hz",
                num(amp * 1e3),
                bound(lo),
                bound(hi)
            ),
            None,
            Some("check the mount's parameters".into()),
        )
    })
}

/// `points` frequencies from `fmin` to `fmax` (Hz), evenly spaced in their
/// logarithm: the grid of `hemopt dynstiff --fmin --fmax --points`.
pub fn log_frequencies(fmin: f64, fmax: f64, points: u64) -> Result<Vec<f64>> {
    use hemopt::dynstiff::{MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ};
    let fmin = closed("fmin", fmin, MIN_FREQUENCY_HZ, MAX_FREQUENCY_HZ)?;
    let fmax = closed("fmax", fmax, fmin, MAX_FREQUENCY_HZ)?;
    let points = count_in("points", points, 1, 100_000)?;
    Ok(hemopt::dynstiff::log_frequencies(
        fmin,
        fmax,
        points as usize,
    ))
}
