//! The `[road]` table (with `[road.obstacle]`): the road a duty drives over,
//! validated; the error names the key as the configuration spells it.

use hemopt_core::ParamError;
use serde::{Deserialize, Serialize};

use super::iso8608::RoadClass;
use super::obstacle::Side;

/// The road of the road duties (`objective --duty road|idle+road`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RoadConfig {
    /// ISO 8608 class of the random profile, by its G_d(0.1 cycles/m):
    /// "A" 16e-6 m³ (the default: typical good roads), "B" 64e-6, "C" 256e-6,
    /// "D" 1024e-6, "E" 4096e-6; "smooth": no random profile (the obstacle alone).
    pub class: RoadClass,
    /// Vehicle speed (km/h), allowed (0, 250].
    pub speed_kmh: f64,
    /// Time before the measures are averaged (s), allowed [0, 60]: the random
    /// profile rises from zero over the first half of it (a sin² taper along the
    /// road), and the start transient decays in the rest.
    pub settle_s: f64,
    /// Time over which the measures are averaged (s), allowed (0, 600].
    pub duration_s: f64,
    /// Seed of the profile's random phases (a whole number); one seed, one road.
    pub seed: u64,
    /// Coherence of the right track with the left, allowed [0, 1], the same at
    /// every spatial frequency: 0 independent tracks (the default), 1 the same
    /// track under both sides.
    pub coherence: f64,
    /// A discrete obstacle on the road (none while its height is 0).
    pub obstacle: ObstacleConfig,
}

impl Default for RoadConfig {
    fn default() -> Self {
        RoadConfig {
            class: RoadClass::A,
            speed_kmh: 60.0,
            settle_s: 1.0,
            duration_s: 4.0,
            seed: 1,
            coherence: 0.0,
            obstacle: ObstacleConfig::default(),
        }
    }
}

/// A bump or pothole of haversine shape, h·sin²(π s/ℓ) over its length ℓ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ObstacleConfig {
    /// Height (mm), allowed [-150, 150]: positive a bump, negative a pothole,
    /// 0 no obstacle (the default).
    pub height_mm: f64,
    /// Length along the road (m), allowed [0.05, 50].
    pub length_m: f64,
    /// Which wheels meet it: "left", "right" or "both".
    pub side: Side,
    /// When the front wheels reach it (s from the start of the run), allowed
    /// [0, road.settle_s + road.duration_s] (checked when there is an
    /// obstacle); the rear wheels follow a wheelbase later.
    pub at_s: f64,
}

impl Default for ObstacleConfig {
    fn default() -> Self {
        ObstacleConfig {
            height_mm: 0.0,
            length_m: 0.5,
            side: Side::Both,
            at_s: 2.0,
        }
    }
}

/// The fastest road run (km/h).
pub const MAX_SPEED_KMH: f64 = 250.0;

impl RoadConfig {
    /// The speed (m/s).
    pub fn speed_m_s(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// Check every key; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::check("road.speed_kmh", self.speed_kmh, 0.0, MAX_SPEED_KMH, true)?;
        ParamError::check("road.settle_s", self.settle_s, 0.0, 60.0, false)?;
        ParamError::check("road.duration_s", self.duration_s, 0.0, 600.0, true)?;
        ParamError::check("road.coherence", self.coherence, 0.0, 1.0, false)?;
        let o = &self.obstacle;
        ParamError::check("road.obstacle.height_mm", o.height_mm, -150.0, 150.0, false)?;
        ParamError::check("road.obstacle.length_m", o.length_m, 0.05, 50.0, false)?;
        if o.height_mm != 0.0 {
            ParamError::check(
                "road.obstacle.at_s",
                o.at_s,
                0.0,
                self.settle_s + self.duration_s,
                false,
            )?;
        }
        Ok(())
    }
}
