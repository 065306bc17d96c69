//! The inputs of both programs, and how they turn into model No. 3 on the ECU path.
//!
//! Every value here is one the host also has: the mount is the core's
//! [`HemRaw::baseline`], the mass and the forcing are the host defaults of model
//! No. 3 (`single.mass_kg`, and `−single.force_fraction` times the vertical
//! engine force), and the programs print them at start so that the cross-check
//! test (`tests/tests/firmware_qemu.rs`) can hold them against the host bit for
//! bit. What is the firmware's own choice (the shortened run-ups, the step, the
//! budget) is printed too, and the host reruns exactly that.
//!
//! The module compiles on every target; the host uses it for the reference runs.

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw, N_DESIGN};
use hemopt_core::objective::{band_limited_mean_square, Window};
use hemopt_core::ode::Rosenbrock;
use hemopt_core::single::{
    ecu_integrator, SingleMount, SingleSolve, BASELINE_FORCE_FRACTION, BASELINE_MASS_KG,
    SINGLE_STATES,
};
use hemopt_core::{OdeError, ParamError, Real};

/// Supported mass m of model No. 3 (kg): the core's baseline, as the host's
/// `single.mass_kg` default.
pub const MASS_KG: f64 = BASELINE_MASS_KG;

/// Vertical engine force, eq. (11) coefficients `[a1, a2, a3, a4]` (N·s²), as the
/// host derives it (`hemopt::models::vertical_engine_force` with the default
/// configuration): the default 60° V-4 of `docs/model.md` (vehicle part) (first order `a2`,
/// second order `a3`; `a1` is the host's rounding residue, kept so that the
/// firmware's inputs equal the host's bit for bit).
pub const VERTICAL_FORCE: [f64; 4] = [
    -5.792579359966981e-18,
    0.023650000000000008,
    0.012672007688900503,
    0.0,
];

/// Fraction of the vertical engine force that drives the mass (the core's
/// baseline, as the host's `single.force_fraction`); its sign turns an upward engine
/// force into mount extension.
pub const FORCE_FRACTION: f64 = BASELINE_FORCE_FRACTION;

/// Output sample rate (Hz), also the objective's sample rate.
pub const SAMPLE_RATE_HZ: f64 = 2000.0;
/// Band limit of the objective (Hz).
pub const CUTOFF_HZ: f64 = 200.0;
/// ECU steps per output sample: h = 1/(2000·25) s = 20 µs, a 50 kHz loop.
pub const STEPS_PER_SAMPLE: u32 = 25;

/// The constant-speed case: engine speed (rpm), start and end of the averaging
/// window (s).
pub const CONSTANT: (f64, f64, f64) = (3000.0, 0.1, 0.3);
/// The run-up case of the mount loop: `(rpm_start, rpm_end, t_settle, t_ramp)`;
/// the window spans the ramp.
pub const RUN_UP: (f64, f64, f64, f64) = (1000.0, 5000.0, 0.1, 1.0);
/// The shortened run-up that on-board tuning evaluates each design on.
pub const TUNING_RUN_UP: (f64, f64, f64, f64) = (1000.0, 5000.0, 0.05, 0.3);
/// Objective evaluations of on-board tuning.
pub const TUNING_BUDGET: u64 = 100;
/// Seed of on-board tuning.
pub const TUNING_SEED: u64 = 2024;
/// Every `SERIES_EVERY`-th sample of the transmitted force is printed.
pub const SERIES_EVERY: u64 = 20;

/// The step of the ECU integrator (s).
pub fn step_s() -> f64 {
    1.0 / (SAMPLE_RATE_HZ * f64::from(STEPS_PER_SAMPLE))
}

/// The forcing of model No. 3 along the compression direction.
pub fn forcing<R: Real>() -> OrderCoeffs<R> {
    let k = -FORCE_FRACTION;
    let [a1, a2, a3, a4] = VERTICAL_FORCE;
    OrderCoeffs {
        a1: R::of(a1 * k),
        a2: R::of(a2 * k),
        a3: R::of(a3 * k),
        a4: R::of(a4 * k),
    }
}

/// A failure while setting up or running a case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CaseError {
    /// An input failed validation.
    Param(ParamError),
    /// The integration failed.
    Ode(OdeError),
}

impl From<ParamError> for CaseError {
    fn from(e: ParamError) -> Self {
        CaseError::Param(e)
    }
}

impl From<OdeError> for CaseError {
    fn from(e: OdeError) -> Self {
        CaseError::Ode(e)
    }
}

impl core::fmt::Display for CaseError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CaseError::Param(e) => write!(f, "{e}"),
            CaseError::Ode(e) => write!(f, "{e}"),
        }
    }
}

/// The baseline mount scaled by the design ratios `[K_r, C_1, I_i, R_i, C_b]`.
pub fn mount<R: Real>(ratios: &[R; N_DESIGN]) -> Result<HemParams<R>, ParamError> {
    HemParams::new(HemRaw::<R>::baseline())?.with_design(&DesignRatios::new(*ratios)?)
}

/// A speed profile and its averaging window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case<R: Real> {
    /// Engine speed versus time.
    pub profile: SpeedProfile<R>,
    /// Sampling and averaging.
    pub window: Window<R>,
}

fn window<R: Real>(t_start: f64, t_end: f64) -> Result<Window<R>, ParamError> {
    Window::new(
        R::of(SAMPLE_RATE_HZ),
        R::of(CUTOFF_HZ),
        R::of(t_start),
        R::of(t_end),
    )
}

/// The constant-speed case.
pub fn constant_case<R: Real>() -> Result<Case<R>, ParamError> {
    let (rpm, t0, t1) = CONSTANT;
    Ok(Case {
        profile: SpeedProfile::constant(R::of(rpm))?,
        window: window(t0, t1)?,
    })
}

/// A run-up case `(rpm_start, rpm_end, t_settle, t_ramp)`, averaged over the ramp.
pub fn run_up_case<R: Real>(p: (f64, f64, f64, f64)) -> Result<Case<R>, ParamError> {
    let (r0, r1, ts, tr) = p;
    Ok(Case {
        profile: SpeedProfile::run_up(R::of(r0), R::of(r1), R::of(ts), R::of(tr))?,
        window: window(ts, ts + tr)?,
    })
}

/// Model No. 3 for `ratios` over `case`.
pub fn model<R: Real>(
    ratios: &[R; N_DESIGN],
    case: &Case<R>,
) -> Result<SingleMount<R>, ParamError> {
    SingleMount::new(mount(ratios)?, R::of(MASS_KG), forcing(), case.profile)
}

/// The ECU integrator at the step [`step_s`]: the core's fixed-step Rosenbrock
/// 2(3) through the structured solve of model No. 3.
pub fn integrator<R: Real>() -> Rosenbrock<R, SINGLE_STATES, SingleSolve<R>> {
    ecu_integrator(R::of(step_s()))
}

/// The objective (band-limited mean square of the transmitted force, N²) of
/// `ratios` over `case`, ECU integrator at [`STEPS_PER_SAMPLE`].
pub fn objective<R: Real>(ratios: &[R; N_DESIGN], case: &Case<R>) -> Result<R, CaseError> {
    let m = model(ratios, case)?;
    let mut integ = integrator();
    Ok(band_limited_mean_square(&m, &mut integ, &case.window)?.mean_square())
}
