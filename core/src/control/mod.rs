//! The valve's controller (`docs/model.md` §23): engine speed, and optionally the
//! body's vertical acceleration, to the switchable mount's valve command, with
//! hysteresis and a minimum dwell. What an engine ECU runs once per control period.
//!
//! Per period `k` with engine speed `n_k` (rpm) and vertical acceleration `a_k`
//! (m/s²):
//!
//! - (C1) speed: a closed valve is asked to open when `n_k ≤ n_open`; an open one to
//!   close when `n_k ≥ n_close = n_open + Δn` (between the two the command holds:
//!   the hysteresis band). A speed that is not finite asks to close;
//! - (C2) road (when configured): `|a_k| ≥ a_road` (or `a_k` not finite) marks the
//!   road rough for `N_hold` periods, this one the first (at least this one); a
//!   rough road asks to close;
//! - (C3) dwell: the command changes only when `N_dwell` periods or more have
//!   passed since its last change (a change at period `k`, the next at `k + N_dwell`
//!   at the earliest); the request is kept until then. The first change is free.
//!
//! `N_dwell = ⌈t_dwell/T⌉` and `N_hold = ⌈t_hold/T⌉` are counted in `f64` at
//! construction, and the thresholds are rounded to `f32` for every precision, so
//! an `f32` and an `f64` controller take the same decisions on the same
//! `f32`-representable inputs. Time and memory per period are constant: three
//! comparisons, two saturating counters, no loop.

use crate::error::ParamError;
use crate::real::Real;

#[cfg(test)]
mod tests;

/// Road detection from the body's vertical acceleration, (C2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadDetect {
    /// `a_road` (m/s²): a body acceleration at or above it in magnitude marks the
    /// road rough.
    pub accel_m_s2: f64,
    /// `t_hold` (s): how long a rough road is remembered after its last mark.
    pub hold_s: f64,
}

/// The controller's parameters (SI units but the speeds, in rpm as an ECU reads
/// them). Validated by [`SwitchController::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// `n_open` (rpm): at or below it a closed valve opens (the soft mount).
    pub open_below_rpm: f64,
    /// `Δn` (rpm): an open valve closes at or above `n_open + Δn`.
    pub hysteresis_rpm: f64,
    /// `t_dwell` (s): the shortest time between two changes of the command.
    pub dwell_s: f64,
    /// `T` (s): the control period.
    pub period_s: f64,
    /// Road detection, or none.
    pub road: Option<RoadDetect>,
}

impl Schedule {
    /// hemopt's built-in schedule: open at or below 900 rpm, closed again at
    /// 1000 rpm (soft below about 950 rpm, hard above), 0.3 s of dwell, a 10 ms
    /// period, and the road told by 1.5 m/s² of body acceleration held for 1 s
    /// (`docs/model.md` §23 says why).
    pub const fn baseline() -> Self {
        Schedule {
            open_below_rpm: 900.0,
            hysteresis_rpm: 100.0,
            dwell_s: 0.3,
            period_s: 0.01,
            road: Some(RoadDetect {
                accel_m_s2: 1.5,
                hold_s: 1.0,
            }),
        }
    }

    fn validate(&self) -> Result<(), ParamError> {
        ParamError::check(
            "switch.open_below_rpm",
            self.open_below_rpm,
            0.0,
            2e4,
            false,
        )?;
        ParamError::check(
            "switch.hysteresis_rpm",
            self.hysteresis_rpm,
            0.0,
            5e3,
            false,
        )?;
        ParamError::check("switch.dwell_s", self.dwell_s, 0.0, 60.0, false)?;
        ParamError::check("switch.period_s", self.period_s, 1e-5, 1.0, false)?;
        if let Some(r) = self.road {
            ParamError::check("switch.road_accel_m_s2", r.accel_m_s2, 0.0, 1e3, true)?;
            ParamError::check("switch.road_hold_s", r.hold_s, 0.0, 60.0, false)?;
        }
        Ok(())
    }
}

/// Periods of length `period` that cover `span` (both s, validated): `⌈span/T⌉`,
/// a ratio within 1e-9 of an integer taken as that integer.
fn periods(span: f64, period: f64) -> u32 {
    let r = span / period;
    // ⌈x⌉ = −⌊−x⌋, through `Real` as every float function of the core.
    let n = -Real::floor(-(r - 1e-9 * <f64 as Real>::max_of(r, 1.0)));
    // At most 60 s / 10 µs = 6e6: within u32.
    n as u32
}

/// A threshold in `f32`, then in `R`.
fn threshold<R: Real>(x: f64) -> R {
    R::of(f64::from(x as f32))
}

/// The valve's controller: (C1)–(C3) and its state between periods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchController<R: Real> {
    n_open: R,
    n_close: R,
    a_road: Option<R>,
    dwell: u32,
    hold: u32,
    /// The valve is commanded open.
    open: bool,
    /// Periods since the last change of the command (saturating).
    since: u32,
    /// Periods the road stays marked rough.
    rough: u32,
}

impl<R: Real> SwitchController<R> {
    /// A controller for `s`, commanding the valve closed and free to change at
    /// its first period. The error names the offending `switch.*` field.
    pub fn new(s: &Schedule) -> Result<Self, ParamError> {
        s.validate()?;
        let dwell = periods(s.dwell_s, s.period_s);
        Ok(SwitchController {
            n_open: threshold(s.open_below_rpm),
            n_close: threshold(s.open_below_rpm + s.hysteresis_rpm),
            a_road: s.road.map(|r| threshold(r.accel_m_s2)),
            dwell,
            hold: s.road.map_or(0, |r| periods(r.hold_s, s.period_s).max(1)),
            open: false,
            since: dwell,
            rough: 0,
        })
    }

    /// One control period: the engine speed `rpm` and the body's vertical
    /// acceleration `accel` (m/s²; ignored without road detection) to the valve
    /// command, 1 (open) or 0 (closed).
    pub fn step(&mut self, rpm: R, accel: R) -> R {
        // (C2) road
        if let Some(a_road) = self.a_road {
            let marked = !accel.is_finite() || accel.abs() >= a_road;
            self.rough = if marked {
                self.hold
            } else {
                self.rough.saturating_sub(1)
            };
        }
        // (C1) speed, with its hysteresis band
        let finite = rpm.is_finite();
        let by_speed = if self.open {
            finite && rpm < self.n_close
        } else {
            finite && rpm <= self.n_open
        };
        let want = by_speed && self.rough == 0;
        // (C3) dwell: `since` periods have passed since the last change
        self.since = self.since.saturating_add(1);
        if want != self.open && self.since >= self.dwell {
            self.open = want;
            self.since = 0;
        }
        self.command()
    }

    /// The command: 1 (open) or 0 (closed).
    pub fn command(&self) -> R {
        if self.open {
            R::ONE
        } else {
            R::ZERO
        }
    }

    /// Whether the valve is commanded open.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// Whether the road is marked rough.
    pub fn road_is_rough(&self) -> bool {
        self.rough > 0
    }

    /// `N_dwell`, the periods of dwell.
    pub fn dwell_periods(&self) -> u32 {
        self.dwell
    }

    /// `N_hold`, the periods a rough road is held.
    pub fn hold_periods(&self) -> u32 {
        self.hold
    }
}
