//! The road under the four wheels of model No. 1: a random profile after
//! ISO 8608 ([`iso8608`]), a discrete obstacle ([`obstacle`]), the `[road]`
//! table ([`config`]), and what the vehicle reads of them: [`WheelInput`], the
//! road displacement under each tyre and its rate at a time (eq. (12)'s `x_t`,
//! `docs/model.md` §19); and [`body`], the body's motion recorded from model No. 1
//! on a road, the base of models No. 2 and No. 3 there (§21).
//!
//! The vehicle drives at a constant speed `v` along two tracks, left and right.
//! A front wheel is at road position `x = v t`, a rear wheel a wheelbase `L`
//! behind it, so it reads the same track `L / v` later (eq. (R3)). Each track is
//! its random profile, tapered from zero over its first `v·settle/2` metres
//! (`sin²`, the fade-in of eq. (11) along the road), plus the obstacle where it
//! lies on that side.

pub mod body;
pub mod config;
pub mod iso8608;
pub mod obstacle;

use hemopt_core::excitation::fade_in_gain;
use hemopt_core::ParamError;

pub use config::{ObstacleConfig, RoadConfig};
pub use iso8608::{RoadClass, Track};
pub use obstacle::{Bump, Side};

/// Wheels in model No. 1's order: front-left, rear-left, rear-right, front-right.
pub const WHEELS: usize = 4;
/// Whether each wheel runs on the left track.
pub const WHEEL_LEFT: [bool; WHEELS] = [true, true, false, false];
/// Whether each wheel is a rear wheel.
pub const WHEEL_REAR: [bool; WHEELS] = [false, true, true, false];

/// What the vehicle reads of a road: under each wheel (in the order of
/// [`WHEELS`]) the road's upward displacement (m) and its rate (m/s) at time `t`.
pub trait WheelInput: std::fmt::Debug + Send + Sync {
    /// `(x_t, ẋ_t)` of each wheel at `t` (s).
    fn wheels(&self, t: f64) -> [(f64, f64); WHEELS];
}

/// A road driven at constant speed: two tracks and an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    speed_m_s: f64,
    wheelbase_m: f64,
    taper_m: f64,
    /// Left and right random profiles (none on a smooth road).
    tracks: Option<[Track; 2]>,
    bump: Option<Bump>,
}

impl Road {
    /// The road of `cfg` for a vehicle of wheelbase `wheelbase_m` (m), its
    /// profile tabulated over the run `[0, settle_s + duration_s]`.
    pub fn new(cfg: &RoadConfig, wheelbase_m: f64) -> Result<Self, ParamError> {
        cfg.validate()?;
        let v = cfg.speed_m_s();
        let t_end = cfg.settle_s + cfg.duration_s;
        let tracks = if cfg.class == RoadClass::Smooth {
            None
        } else {
            let gd0 = cfg.class.gd_n0();
            let mut rng = iso8608::rng(cfg.seed);
            let left_comps = iso8608::components(gd0, &mut rng);
            let own_comps = iso8608::components(gd0, &mut rng);
            // From a wheelbase behind the start to a second past the end (the
            // integrator's last step may look past it).
            let (from, to) = (-wheelbase_m.abs() - 1.0, v * (t_end + 1.0) + 1.0);
            let left = Track::new(left_comps, from, to);
            let c = cfg.coherence;
            let right = if c >= 1.0 {
                left.clone()
            } else {
                let own = Track::new(own_comps, from, to);
                if c > 0.0 {
                    left.combine(c, &own, (1.0 - c * c).sqrt())
                } else {
                    own
                }
            };
            Some([left, right])
        };
        let o = &cfg.obstacle;
        let bump = (o.height_mm != 0.0).then_some(Bump {
            height_m: o.height_mm * 1e-3,
            length_m: o.length_m,
            start_m: v * o.at_s,
            side: o.side,
        });
        Ok(Road {
            speed_m_s: v,
            wheelbase_m,
            taper_m: v * cfg.settle_s * 0.5,
            tracks,
            bump,
        })
    }

    /// The speed (m/s).
    pub fn speed_m_s(&self) -> f64 {
        self.speed_m_s
    }

    /// The rear wheels' delay behind the front ones, wheelbase / speed (s).
    pub fn delay_s(&self) -> f64 {
        self.wheelbase_m / self.speed_m_s
    }

    /// The random profiles, left and right (none on a smooth road).
    pub fn tracks(&self) -> Option<&[Track; 2]> {
        self.tracks.as_ref()
    }

    /// `(z, dz/dx)` of the left (`true`) or right track at road position `x` (m).
    pub fn profile(&self, x: f64, left: bool) -> (f64, f64) {
        let (mut z, mut dz) = (0.0, 0.0);
        if let Some(tracks) = &self.tracks {
            let (p, dp) = tracks[usize::from(!left)].at(x);
            if self.taper_m > 0.0 {
                let (g, dg) = fade_in_gain(x, self.taper_m);
                z += g * p;
                dz += dg * p + g * dp;
            } else {
                z += p;
                dz += dp;
            }
        }
        if let Some(b) = &self.bump {
            let (p, dp) = b.at(x, left);
            z += p;
            dz += dp;
        }
        (z, dz)
    }
}

impl WheelInput for Road {
    fn wheels(&self, t: f64) -> [(f64, f64); WHEELS] {
        let v = self.speed_m_s;
        let mut out = [(0.0, 0.0); WHEELS];
        for (j, slot) in out.iter_mut().enumerate() {
            let x = v * t - if WHEEL_REAR[j] { self.wheelbase_m } else { 0.0 };
            let (z, dz) = self.profile(x, WHEEL_LEFT[j]);
            *slot = (z, v * dz);
        }
        out
    }
}
