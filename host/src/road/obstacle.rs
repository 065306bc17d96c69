//! A discrete obstacle: a bump (height > 0) or a pothole (height < 0) of
//! haversine shape, `z(s) = h·sin²(π s / ℓ)` for `0 ≤ s ≤ ℓ` (eq. (R4)): one
//! period of `(1 − cos)/2`, whose slope is continuous at both ends.

use serde::{Deserialize, Serialize};

/// Which wheels meet the obstacle.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema, Default,
)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The left wheels (front-left, then rear-left).
    Left,
    /// The right wheels.
    Right,
    /// Both tracks at once.
    #[default]
    Both,
}

impl Side {
    /// Whether the track on the left (`true`) or right side meets it.
    pub fn covers(self, left: bool) -> bool {
        match self {
            Side::Left => left,
            Side::Right => !left,
            Side::Both => true,
        }
    }
}

/// The obstacle on the road: from `start_m` to `start_m + length_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bump {
    /// Height (m): positive a bump, negative a pothole.
    pub height_m: f64,
    /// Length along the road (m).
    pub length_m: f64,
    /// Where it starts on the road (m).
    pub start_m: f64,
    /// Which tracks it lies on.
    pub side: Side,
}

impl Bump {
    /// `(z, dz/dx)` of the obstacle at road position `x` (m) on the left or
    /// right track.
    pub fn at(&self, x: f64, left: bool) -> (f64, f64) {
        let s = x - self.start_m;
        if !self.side.covers(left) || !(0.0..=self.length_m).contains(&s) {
            return (0.0, 0.0);
        }
        let w = 2.0 * std::f64::consts::PI / self.length_m;
        let (sn, c) = (w * s).sin_cos();
        // h sin²(π s/ℓ) = (h/2)(1 − cos(2π s/ℓ))
        (
            0.5 * self.height_m * (1.0 - c),
            0.5 * self.height_m * w * sn,
        )
    }
}
