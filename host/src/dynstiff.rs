//! Mount characterization as in the laboratory: the upper end is driven with
//! `x_e = X·sin(2πft)`, the base is fixed, and the dynamic stiffness is the first
//! harmonic of the transmitted force (eq. (7)) over the displacement amplitude, on
//! the periodic steady state:
//!
//! ```text
//! F_T ≈ X (K' sin ωt + K'' cos ωt),   |K| = √(K'² + K''²),   loss angle = atan2(K'', K')
//! ```
//!
//! The steady state is the periodic orbit of the forcing's period, found by
//! shooting (`hemopt_core::periodic`): Newton's method on `s(T) = s(0)` from a
//! start, the same orbit whatever the start (`docs/model.md`, (P1)–(P7)); a
//! point without a stable orbit of that period carries why
//! ([`Response`]). A sweep runs in chunks of consecutive frequencies, each
//! point starting from the orbit of the point before it (`warm` below).

use hemopt_core::hem::{HemParams, Shaker, ShakerSolve, HEM_STATES, X_D};
use hemopt_core::ode::{Rosenbrock, RosenbrockMethod, StepMode, Tolerances};
use hemopt_core::periodic::{NoOrbit, PeriodObserver, Shooter, Shooting};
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

/// Consecutive frequencies of a sweep that one chain of warm starts covers (a
/// fixed number, so that the chains, and the results, do not depend on the
/// number of threads).
pub const CHAIN: usize = 8;

/// Settings of a dynamic-stiffness measurement.
#[derive(Debug, Clone, Copy)]
pub struct DynStiffSettings {
    /// Samples per excitation cycle for the Fourier projection.
    pub samples_per_cycle: usize,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Absolute tolerances as a fraction of the state scales of the stroke.
    pub atol_frac: f64,
    /// The orbit is found when Newton's correction is at most this, in units
    /// of the integrator's tolerances (weighted RMS).
    pub tolerance: f64,
    /// The most periods of one search for the orbit.
    pub max_periods: u32,
}

impl Default for DynStiffSettings {
    fn default() -> Self {
        DynStiffSettings {
            samples_per_cycle: 64,
            rtol: 1e-5,
            atol_frac: 1e-6,
            tolerance: 10.0,
            max_periods: 40,
        }
    }
}

/// What the response at a point is.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Response {
    /// A stable periodic orbit of the forcing's period: the steady state.
    Periodic {
        /// The largest modulus of its Floquet multipliers other than the
        /// neutral ones (below 1: how fast a disturbance dies per period).
        multiplier: f64,
    },
    /// The orbit of the forcing's period repels through a multiplier below −1:
    /// the response doubles its period.
    PeriodDoubling {
        /// That multiplier.
        multiplier: f64,
    },
    /// A complex pair of multipliers on or outside the unit circle: the
    /// response beats.
    Beating {
        /// Their modulus.
        modulus: f64,
        /// The beat frequency, `arg μ / (2πT)` (Hz).
        beat_hz: f64,
    },
    /// The orbit repels through a real multiplier above +1.
    Saddle {
        /// That multiplier.
        multiplier: f64,
    },
    /// No orbit of the period: the response repeats every `order` periods.
    Subharmonic {
        /// The period of the response in periods of the forcing.
        order: u32,
    },
    /// No orbit of the period and no repetition within 4 periods.
    Aperiodic,
}

impl Response {
    /// In words, for messages.
    pub fn describe(&self) -> String {
        match *self {
            Response::Periodic { .. } => "periodic".into(),
            Response::PeriodDoubling { multiplier } => {
                format!("period doubling (Floquet multiplier {multiplier:.3})")
            }
            Response::Beating { modulus, beat_hz } => {
                format!("beating at {beat_hz:.3} Hz (Floquet multipliers of modulus {modulus:.4})")
            }
            Response::Saddle { multiplier } => {
                format!("unstable (Floquet multiplier {multiplier:.3})")
            }
            Response::Subharmonic { order } => format!("a subharmonic of {order} periods"),
            Response::Aperiodic => "not periodic within 4 periods".into(),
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
    /// Periods integrated to find the steady state.
    pub cycles: usize,
    /// Whether the response is a stable periodic orbit of the forcing's period.
    pub steady: bool,
    /// The response (for a point that is not steady, the values above are the
    /// first harmonic over the last period integrated).
    pub response: Response,
    /// Largest decoupler displacement over the last period (m).
    pub x_d_peak_m: f64,
}

/// A fluid state at the start of an excitation cycle (`ωt` a multiple of 2π).
pub type CycleState = [f64; HEM_STATES];

/// A point's periodic orbit as a later search of a nearby mount or frequency
/// starts from it: the state, the monodromy matrix, the recorded steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Orbit {
    /// `s(0)` on the orbit.
    pub state: CycleState,
    /// Its monodromy matrix.
    pub monodromy: [[f64; HEM_STATES]; HEM_STATES],
    /// The end time of each step of the orbit's last pass.
    pub steps: Vec<f64>,
    /// Its Floquet multipliers `(re, im)`, by decreasing modulus.
    pub multipliers: Vec<(f64, f64)>,
}

/// One search for the orbit from `start` (with `guess` for its monodromy
/// matrix), `obs` seeing its passes, `buf` holding its steps (grown to what a
/// period needs); the orbit or why there is none, with the periods it took.
#[allow(clippy::too_many_arguments)] // one search's pieces
fn search<O: PeriodObserver<f64, HEM_STATES>>(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequency_hz: f64,
    settings: &DynStiffSettings,
    start: &CycleState,
    guess: Option<&[[f64; HEM_STATES]; HEM_STATES]>,
    buf: &mut Vec<f64>,
    obs: &mut O,
) -> Result<(Orbit, u32), (NoOrbit<f64>, u32)> {
    let (shaker, mut integ, shooting) =
        rig(hem, amplitude_m, frequency_hz, settings).map_err(|e| (NoOrbit::Integration(e), 0))?;
    let period = 1.0 / frequency_hz;
    let mut periods = 0;
    loop {
        let (out, steps) = {
            let mut sh = Shooter::new(shooting, buf.as_mut_slice());
            let out = sh.orbit(&mut integ, &shaker, period, start, guess, obs);
            (out, sh.grid().ends().to_vec())
        };
        match out {
            Ok(o) => {
                periods += o.work.periods;
                return Ok((
                    Orbit {
                        state: o.state,
                        monodromy: o.monodromy,
                        steps,
                        multipliers: o.multipliers.iter().map(|m| (m.re, m.im)).collect(),
                    },
                    periods,
                ));
            }
            Err(e) => {
                periods += e.work.periods;
                if let NoOrbit::Workspace { steps } = e.why {
                    if steps <= 1 << 24 {
                        buf.resize(2 * steps, 0.0);
                        continue;
                    }
                }
                return Err((e.why, periods));
            }
        }
    }
}

/// The first harmonic of the transmitted force over a pass, and the disc's
/// largest travel.
struct Harmonic {
    shaker: Shaker<f64>,
    n: usize,
    sums: (f64, f64),
    x_d_peak: f64,
}

impl PeriodObserver<f64, HEM_STATES> for Harmonic {
    fn begin(&mut self, _: &CycleState) {
        self.sums = (0.0, 0.0);
        self.x_d_peak = 0.0;
    }
    fn state(&mut self, _k: usize, t: f64, y: &CycleState) {
        let f = self.shaker.transmitted_force(t, y);
        let (s, c) = (self.shaker.omega * t).sin_cos();
        self.sums.0 += f * s;
        self.sums.1 += f * c;
        self.x_d_peak = self.x_d_peak.max(y[X_D].abs());
    }
}

/// A shaker, its integrator and the search's settings.
pub(crate) type Rig = (
    Shaker<f64>,
    Rosenbrock<f64, HEM_STATES, ShakerSolve<f64>>,
    Shooting<f64, HEM_STATES>,
);

/// The shaker at `amplitude_m`, `frequency_hz`, its integrator and the
/// search's settings.
pub(crate) fn rig(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequency_hz: f64,
    settings: &DynStiffSettings,
) -> Result<Rig, OdeError> {
    let shaker = Shaker {
        hem: *hem,
        amplitude: amplitude_m,
        omega: 2.0 * std::f64::consts::PI * frequency_hz,
    };
    let period = 1.0 / frequency_hz;
    let atol = hem.fluid_atol(amplitude_m, settings.atol_frac);
    // The tolerances come validated from the configuration; what can still fail
    // is a step limit (an eighth of the period) that is not a positive number.
    let tol = Tolerances::new(settings.rtol, atol, 1e-14, period / 8.0)
        .map_err(|_| OdeError::InvalidSpan)?;
    let integ = Rosenbrock::new(
        RosenbrockMethod::Rodas4,
        StepMode::Adaptive(tol),
        ShakerSolve::default(),
    );
    let mut shooting = Shooting::new(atol, settings.rtol);
    shooting.tolerance = settings.tolerance;
    shooting.max_periods = settings.max_periods;
    shooting.samples = settings.samples_per_cycle.max(8);
    shooting.chord = true;
    Ok((shaker, integ, shooting))
}

/// The most steps of one period a search records to begin with (the buffer
/// grows to what a period needs).
const STEPS: usize = 4096;

fn response(why: &NoOrbit<f64>, period: f64) -> Option<Response> {
    Some(match *why {
        NoOrbit::Integration(_) | NoOrbit::Workspace { .. } => return None,
        NoOrbit::PeriodDoubling { multiplier, .. } => Response::PeriodDoubling { multiplier },
        NoOrbit::Beating { multiplier, .. } => Response::Beating {
            modulus: multiplier.modulus(),
            beat_hz: multiplier.angle().abs() / (2.0 * std::f64::consts::PI * period),
        },
        NoOrbit::Saddle { multiplier, .. } => Response::Saddle { multiplier },
        NoOrbit::Subharmonic { order, .. } => Response::Subharmonic { order },
        NoOrbit::Aperiodic { .. } => Response::Aperiodic,
    })
}

/// Measure the dynamic stiffness of `hem` at `frequency_hz` and displacement
/// amplitude `amplitude_m`, from the mount's linear response.
pub fn measure(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequency_hz: f64,
    settings: &DynStiffSettings,
) -> Result<DynStiffPoint, OdeError> {
    measure_from(hem, amplitude_m, frequency_hz, settings, None).map(|(p, _)| p)
}

/// [`measure`] from `warm` (the orbit of a nearby mount or frequency: its
/// state and monodromy matrix start the search) or from the mount's linear
/// response (`None`, or when the search from `warm` fails to integrate);
/// also returns the orbit found, for the next search to start from.
pub fn measure_from(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequency_hz: f64,
    settings: &DynStiffSettings,
    warm: Option<(&CycleState, Option<&[[f64; HEM_STATES]; HEM_STATES]>)>,
) -> Result<(DynStiffPoint, Option<Orbit>), OdeError> {
    let (shaker, _, shooting) = rig(hem, amplitude_m, frequency_hz, settings)?;
    let period = 1.0 / frequency_hz;
    let linear = shaker.linear_start().unwrap_or([0.0; HEM_STATES]);
    let mut buf = vec![0.0; STEPS];
    let mut obs = Harmonic {
        shaker,
        n: shooting.samples,
        sums: (0.0, 0.0),
        x_d_peak: 0.0,
    };
    let mut periods = 0u32;
    let (start, guess) = match warm {
        Some((s, g)) => (*s, g.copied()),
        None => (linear, None),
    };
    let mut fine = |from: &CycleState, guess: Option<&[[f64; HEM_STATES]; HEM_STATES]>| {
        let out = search(
            hem,
            amplitude_m,
            frequency_hz,
            settings,
            from,
            guess,
            &mut buf,
            &mut obs,
        );
        let (r, w) = match out {
            Ok((o, w)) => (Ok(o), w),
            Err((e, w)) => (Err(e), w),
        };
        periods += w;
        r
    };
    let found = match fine(&start, guess.as_ref()) {
        Err(NoOrbit::Integration(_)) if start != linear => fine(&linear, None),
        other => other,
    };
    let (resp, orbit) = match found {
        Ok(Orbit {
            state,
            monodromy,
            steps,
            multipliers,
        }) => {
            let top = multipliers
                .iter()
                .filter(|m| (m.0 - 1.0).hypot(m.1) > shooting.margin)
                .map(|m| m.0.hypot(m.1))
                .fold(0.0f64, f64::max);
            (
                Response::Periodic { multiplier: top },
                Some(Orbit {
                    state,
                    monodromy,
                    steps,
                    multipliers,
                }),
            )
        }
        Err(why) => match response(&why, period) {
            Some(r) => (r, None),
            None => {
                return Err(match why {
                    NoOrbit::Integration(e) => e,
                    _ => OdeError::InvalidSpan,
                })
            }
        },
    };
    let n = obs.n as f64;
    let k1 = 2.0 * obs.sums.0 / n / amplitude_m;
    let k2 = 2.0 * obs.sums.1 / n / amplitude_m;
    let point = DynStiffPoint {
        frequency_hz,
        stiffness_n_per_m: k1.hypot(k2),
        loss_angle_deg: k2.atan2(k1).to_degrees(),
        storage_n_per_m: k1,
        loss_n_per_m: k2,
        cycles: periods as usize,
        steady: matches!(resp, Response::Periodic { .. }),
        response: resp,
        x_d_peak_m: obs.x_d_peak,
    };
    Ok((point, orbit))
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

/// A sweep over `frequencies` (in parallel over chains of [`CHAIN`]
/// consecutive frequencies).
pub fn sweep(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequencies: &[f64],
    settings: &DynStiffSettings,
) -> Result<Vec<DynStiffPoint>, OdeError> {
    sweep_with_progress(hem, amplitude_m, frequencies, settings, &Bar::hidden())
}

/// [`sweep`], ticking `bar` once per frequency done.
///
/// Within a chain each point starts from the one before: the linear response
/// at its own frequency plus the previous point's departure from its linear
/// response, extrapolated from the two points before (a secant in the
/// frequency), with the previous point's monodromy matrix left out (a fresh
/// one suits the new period better); the first point of a chain starts from
/// its linear response. The start changes the work, not the orbit.
pub fn sweep_with_progress(
    hem: &HemParams<f64>,
    amplitude_m: f64,
    frequencies: &[f64],
    settings: &DynStiffSettings,
    bar: &Bar,
) -> Result<Vec<DynStiffPoint>, OdeError> {
    use rayon::prelude::*;
    let chains: Vec<Result<Vec<DynStiffPoint>, OdeError>> = frequencies
        .par_chunks(CHAIN)
        .map(|chain| {
            let mut out = Vec::with_capacity(chain.len());
            // (orbit state − linear start) of the last two points.
            let mut before: [Option<CycleState>; 2] = [None, None];
            for &f in chain {
                let lin = Shaker {
                    hem: *hem,
                    amplitude: amplitude_m,
                    omega: 2.0 * std::f64::consts::PI * f,
                }
                .linear_start();
                let start = match (lin, before) {
                    (Some(l), [Some(d1), d2]) => {
                        let mut s = l;
                        for (k, x) in s.iter_mut().enumerate() {
                            let step = d2.map_or(0.0, |d2| d1[k] - d2[k]);
                            *x += d1[k] + step;
                        }
                        Some(s)
                    }
                    _ => None,
                };
                let (p, orbit) = measure_from(
                    hem,
                    amplitude_m,
                    f,
                    settings,
                    start.as_ref().map(|s| (s, None)),
                )?;
                before = match (orbit, lin) {
                    (Some(o), Some(l)) => {
                        let mut d = o.state;
                        for (x, &y) in d.iter_mut().zip(l.iter()) {
                            *x -= y;
                        }
                        [Some(d), before[0]]
                    }
                    _ => [None, None],
                };
                out.push(p);
                bar.inc();
            }
            Ok(out)
        })
        .collect();
    let mut out = Vec::with_capacity(frequencies.len());
    for c in chains {
        out.extend(c?);
    }
    Ok(out)
}
