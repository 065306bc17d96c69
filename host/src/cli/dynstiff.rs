//! `hemopt dynstiff`: the mount's dynamic stiffness and loss angle against
//! frequency, as a table and as an SVG with its CSV beside it (published
//! together).

use std::path::PathBuf;

use clap::Args;

use super::{args, Ctx};
use crate::error::{bound, num, HemoptError};
use crate::output::stdout::{emit, emit_json};
use crate::work;

/// `hemopt dynstiff`.
#[derive(Debug, Args)]
pub struct DynstiffArgs {
    /// Displacement amplitude of the upper end (mm).
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude_mm: f64,
    /// Lowest frequency (Hz).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub fmin: f64,
    /// Highest frequency (Hz).
    #[arg(long, default_value_t = 250.0, allow_hyphen_values = true)]
    pub fmax: f64,
    /// Number of frequencies (log-spaced).
    #[arg(long, default_value_t = 60, allow_hyphen_values = true, value_parser = args::whole)]
    pub points: u64,
    /// SVG plot to write (the CSV goes beside it).
    #[arg(
        long,
        default_value = "hemopt-out/dynstiff.svg",
        allow_hyphen_values = true
    )]
    pub out: PathBuf,
}

/// Run `hemopt dynstiff`.
pub fn run(ctx: &Ctx, a: &DynstiffArgs) -> Result<(), HemoptError> {
    use crate::dynstiff::MAX_AMPLITUDE_MM;
    crate::plot::check_svg_path("--out", &a.out)?;
    let amp_mm = args::open_closed("--amplitude-mm", a.amplitude_mm, 0.0, MAX_AMPLITUDE_MM)?;
    let (fmin, fmax) = frequency_range(a)?;
    let points = args::count_in("--points", a.points, 1, 2000)?;
    let hem = ctx.cfg.hem.params()?;
    let csv_path = a.out.with_extension("csv");
    let settings = crate::dynstiff::DynStiffSettings::default();
    ctx.admit(&work::dynstiff(points, &settings))?;
    // Both files are checked and locked before the sweep, and published together.
    let mut stage = ctx.outputs.files("--out", &[&a.out, &csv_path])?;
    let freqs = crate::dynstiff::log_frequencies(fmin, fmax, points as usize);
    let bar = ctx
        .progress()
        .count("dynamic stiffness", points, "frequencies");
    let swept = crate::dynstiff::sweep_with_progress(&hem, amp_mm * 1e-3, &freqs, &settings, &bar);
    drop(bar);
    let pts = swept.map_err(|e| {
        HemoptError::sim(e, &hemopt_core::hem::HEM_STATE_NAMES).in_run(
            format!(
                "dynamic stiffness of the mount at {} mm, {}–{} Hz",
                num(amp_mm),
                bound(fmin),
                bound(fmax)
            ),
            None,
            Some("check the mount's parameters".into()),
        )
    })?;
    let svg_name = args::file_name(&a.out);
    let csv_name = args::file_name(&csv_path);
    stage.write(&svg_name, &crate::report::dynstiff::svg(amp_mm, &pts)?)?;
    stage.write(&csv_name, &crate::report::dynstiff::csv(amp_mm, &pts)?)?;
    stage.publish()?;
    let files = (a.out.as_path(), csv_path.as_path());
    if ctx.json {
        emit_json(&crate::report::dynstiff::json(amp_mm, &pts, files))
    } else {
        emit(&crate::report::dynstiff::text(amp_mm, &pts, files))
    }
}

/// `--fmin` and `--fmax`, checked (Hz).
fn frequency_range(a: &DynstiffArgs) -> Result<(f64, f64), HemoptError> {
    use crate::dynstiff::{MAX_FREQUENCY_HZ, MIN_FREQUENCY_HZ};
    let fmin = args::closed("--fmin", a.fmin, MIN_FREQUENCY_HZ, 1000.0)?;
    let fmax = args::open_closed("--fmax", a.fmax, fmin, MAX_FREQUENCY_HZ).map_err(|_| {
        args::input(
            "--fmax",
            format!(
                "{} must exceed --fmin {} and be at most {}",
                num(a.fmax),
                num(fmin),
                num(MAX_FREQUENCY_HZ)
            ),
        )
    })?;
    Ok((fmin, fmax))
}
