//! The `[switch]` table: the switchable mount of model No. 1 (the second track of
//! every hydraulic mount, its valve), the valve's controller and the drive-away
//! (`docs/model.md` §24), validated; the errors name the key. The table is
//! optional: without it, the built-in values below hold.

use hemopt_core::control::{RoadDetect, Schedule};
use hemopt_core::hem::{HemParams, HemRaw, Track, TrackRaw, TRACK_PARAMETERS};
use hemopt_core::ParamError;
use serde::{Deserialize, Serialize};

/// The switchable mount, its controller and the drive-away.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SwitchConfig {
    /// The second track's inertance over the mount's own `I_i` (before the
    /// design), allowed (0, 100]; built in: the core's track over the core's
    /// baseline `I_i` (1/3).
    pub i_ratio: f64,
    /// The second track's laminar resistance over the mount's own `R_i`,
    /// allowed [0, 100]; built in: the core's (R_i/9 − R_v0 at the baseline).
    pub r_ratio: f64,
    /// Resistance of the fully open valve `R_v0` (N·s/m⁵), allowed (0, 1e14].
    pub r_v: f64,
    /// Time constant of the valve's opening `τ_v` (s), allowed (0, 10].
    pub tau_v: f64,
    /// The valve opens at or below this engine speed (rpm), allowed [0, 20000].
    pub open_below_rpm: f64,
    /// It closes at or above `open_below_rpm` plus this (rpm), allowed [0, 5000].
    pub hysteresis_rpm: f64,
    /// Shortest time between two changes of the command (s), allowed [0, 60].
    pub dwell_s: f64,
    /// The controller's period (s), allowed [1e-5, 1].
    pub period_s: f64,
    /// Tell the road from the seat's vertical acceleration (a rough road closes
    /// the valve).
    pub road_detect: bool,
    /// The seat acceleration that marks the road rough (m/s²), allowed (0, 1000].
    pub road_accel_m_s2: f64,
    /// How long a rough road is remembered (s), allowed [0, 60].
    pub road_hold_s: f64,
    /// Drive-away: the idle before the engine speeds up (s), allowed (0, 60].
    pub drive_idle_s: f64,
    /// Drive-away: the time from idle to `drive_rpm` (s), allowed (0, 60].
    pub drive_ramp_s: f64,
    /// Drive-away: the speed it ends at (rpm), allowed (`[idle] rpm`, 20000].
    pub drive_rpm: f64,
    /// Drive-away: the time held at `drive_rpm` after the ramp (s), allowed [0, 60].
    pub drive_hold_s: f64,
    /// Drive-away: the measures start here (s), allowed [0, `drive_idle_s`].
    pub drive_settle_s: f64,
    /// The switch's transient: how long after a change of the command the
    /// seat's acceleration counts as the transient's (s), allowed (0, 10].
    pub transient_s: f64,
}

impl Default for SwitchConfig {
    fn default() -> Self {
        let [i_s, r_s, r_v, tau_v] = TRACK_PARAMETERS.map(|p| p.default);
        let base = HemRaw::<f64>::baseline();
        let s = Schedule::baseline();
        let road = s.road.unwrap_or(RoadDetect {
            accel_m_s2: 1.5,
            hold_s: 1.0,
        });
        SwitchConfig {
            i_ratio: i_s / base.i_i,
            r_ratio: r_s / base.r_i,
            r_v,
            tau_v,
            open_below_rpm: s.open_below_rpm,
            hysteresis_rpm: s.hysteresis_rpm,
            dwell_s: s.dwell_s,
            period_s: s.period_s,
            road_detect: true,
            road_accel_m_s2: road.accel_m_s2,
            road_hold_s: road.hold_s,
            drive_idle_s: 2.0,
            drive_ramp_s: 2.0,
            drive_rpm: 2000.0,
            drive_hold_s: 1.0,
            drive_settle_s: 1.0,
            transient_s: 0.5,
        }
    }
}

impl SwitchConfig {
    /// The controller's schedule.
    pub fn schedule(&self) -> Schedule {
        Schedule {
            open_below_rpm: self.open_below_rpm,
            hysteresis_rpm: self.hysteresis_rpm,
            dwell_s: self.dwell_s,
            period_s: self.period_s,
            road: self.road_detect.then_some(RoadDetect {
                accel_m_s2: self.road_accel_m_s2,
                hold_s: self.road_hold_s,
            }),
        }
    }

    /// The second track of a mount whose own fluid (before the design) is
    /// `own`: `I_s = i_ratio·I_i`, `R_s = r_ratio·R_i`, validated (the error
    /// names `switch.<key>`).
    pub fn track(&self, own: &HemParams<f64>) -> Result<Track<f64>, ParamError> {
        let raw = own.raw();
        Track::new(TrackRaw {
            i_s: self.i_ratio * raw.i_i,
            r_s: self.r_ratio * raw.r_i,
            r_v: self.r_v,
            tau_v: self.tau_v,
        })
    }

    /// Check every key (`idle_rpm`: the `[idle]` speed the drive-away starts
    /// from); the error names the first bad one.
    pub fn validate(&self, idle_rpm: f64) -> Result<(), ParamError> {
        ParamError::check("switch.i_ratio", self.i_ratio, 0.0, 100.0, true)?;
        ParamError::check("switch.r_ratio", self.r_ratio, 0.0, 100.0, false)?;
        ParamError::check("switch.r_v", self.r_v, 0.0, 1e14, true)?;
        ParamError::check("switch.tau_v", self.tau_v, 0.0, 10.0, true)?;
        hemopt_core::control::SwitchController::<f64>::new(&self.schedule())?;
        ParamError::check("switch.drive_idle_s", self.drive_idle_s, 0.0, 60.0, true)?;
        ParamError::check("switch.drive_ramp_s", self.drive_ramp_s, 0.0, 60.0, true)?;
        ParamError::check("switch.drive_rpm", self.drive_rpm, idle_rpm, 20_000.0, true)?;
        ParamError::check("switch.drive_hold_s", self.drive_hold_s, 0.0, 60.0, false)?;
        ParamError::check(
            "switch.drive_settle_s",
            self.drive_settle_s,
            0.0,
            self.drive_idle_s,
            false,
        )?;
        ParamError::check("switch.transient_s", self.transient_s, 0.0, 10.0, true)?;
        // The track at the baseline mount: the ratios' products in range.
        self.track(&HemParams::new(HemRaw::baseline())?)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_switch_is_valid_and_is_the_core_s_track_at_the_baseline() {
        let s = SwitchConfig::default();
        assert!(s.validate(800.0).is_ok());
        let hem = HemParams::new(HemRaw::<f64>::baseline());
        let track = hem.ok().and_then(|h| s.track(&h).ok());
        let raw = track.map(|t| *t.raw());
        let core = TrackRaw::<f64>::baseline();
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(raw.is_some_and(|r| rel(r.i_s, core.i_s) < 1e-15
            && rel(r.r_s, core.r_s) < 1e-15
            && r.r_v == core.r_v
            && r.tau_v == core.tau_v));
        assert_eq!(s.schedule(), Schedule::baseline());
        // A drive-away that ends below idle is refused, named.
        let low = SwitchConfig {
            drive_rpm: 700.0,
            ..s
        };
        assert!(matches!(low.validate(800.0), Err(e) if e.field == "switch.drive_rpm"));
    }
}
