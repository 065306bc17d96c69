//! Model No. 2 on a moving base (`docs/model.md` §21): the engine's three mounts on
//! a base that moves as model No. 1's body, recorded on a road
//! ([`BodyMotion`]), instead of on the still ground.
//!
//! The base points all sit on the body, a rigid body, so their motion is that of
//! a frame: the engine moved rigidly with the body, `q_e = T q_s`, would leave
//! every mount undeflected ([`BaseMaps::follow`], eq. (B2), found from the mounts'
//! maps of model No. 1 and checked to leave no residual). Model No. 2 on the moving
//! base keeps its state in that frame, `q = q_e − T q_s`, so the mounts' deflections
//! `d_i = D_i q`, their rubber, the fluid's `ẋ_e` and eq. (7) are model No. 2's own,
//! and the moving frame adds one term to the accelerations: `q̈ = … − T q̈_s(t)`
//! (eq. (B3)), and `−T q⃛_s(t)` to `∂f/∂t`. The gyroscopic term keeps the
//! relative rate, a product of two vibration amplitudes.
//!
//! Model No. 3's mount stands under the engine: its base moves as the mean
//! vertical motion of the three base points ([`BaseMaps::vertical`], eq. (B4)).

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use hemopt_core::single::BaseMotion;

use super::algebra::invert;
use super::config::VehicleConfig;
use super::structure::{RubberScale, Structure, FULL_BODY};
use super::{VehicleError, MOUNTS};
use crate::road::body::{BodyMotion, BODY_DOF};

/// Engine coordinates.
const ENGINE_DOF: usize = 6;

/// Model No. 1's body on a road and the maps that carry it to models No. 2 and
/// No. 3 (recorded by `models::base::record`).
#[derive(Debug, Clone)]
pub struct BodyBase {
    /// The body's motion.
    pub motion: Arc<BodyMotion>,
    /// The maps to model No. 2's mounts and model No. 3's mount.
    pub maps: BaseMaps,
}

/// How the body's motion reaches the base of models No. 2 and No. 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseMaps {
    /// `T`: the engine's motion (paper frame: 3 translations, 3 rotations) when it
    /// follows the body's heave, roll and pitch rigidly (eq. (B2)).
    pub follow: [[f64; BODY_DOF]; ENGINE_DOF],
    /// The mean vertical motion of the three mounts' base points per body
    /// coordinate (eq. (B4)).
    pub vertical: [f64; BODY_DOF],
}

impl BaseMaps {
    /// The maps of the configured vehicle: `T` solves `D_e T = B` in least squares
    /// (`D_e` the mounts' engine-side maps, `B` their base points' motion per body
    /// coordinate, both 9 rows); refused unless it leaves every mount undeflected.
    pub fn of(cfg: &VehicleConfig) -> Result<Self, VehicleError> {
        let st = Structure::full(cfg, RubberScale::ONE)?;
        let n = st.n;
        // Rows: (mount, direction); d = D q, so the base points move as −D's body columns.
        let mut de = Vec::with_capacity(3 * MOUNTS);
        let mut b = Vec::with_capacity(3 * MOUNTS);
        for l in &st.links {
            for a in 0..3 {
                let row = &l.d_map[a * n..(a + 1) * n];
                de.push(<[f64; ENGINE_DOF]>::try_from(&row[..ENGINE_DOF]).unwrap_or_default());
                b.push(std::array::from_fn::<f64, BODY_DOF, _>(|j| {
                    -row[FULL_BODY + j]
                }));
            }
        }
        let singular = VehicleError::NotPositiveDefinite {
            what: "engine-follow map of the base motion (mount points in a line)",
        };
        let mut ata = vec![0.0; ENGINE_DOF * ENGINE_DOF];
        for r in 0..de.len() {
            for i in 0..ENGINE_DOF {
                for j in 0..ENGINE_DOF {
                    ata[i * ENGINE_DOF + j] += de[r][i] * de[r][j];
                }
            }
        }
        let inv = invert(&ata, ENGINE_DOF).ok_or(singular.clone())?;
        let mut follow = [[0.0; BODY_DOF]; ENGINE_DOF];
        for i in 0..ENGINE_DOF {
            for j in 0..BODY_DOF {
                follow[i][j] = (0..ENGINE_DOF)
                    .map(|k| {
                        inv[i * ENGINE_DOF + k]
                            * (0..de.len()).map(|r| de[r][k] * b[r][j]).sum::<f64>()
                    })
                    .sum();
            }
        }
        // Rigid: D_e T = B to rounding.
        let scale = b.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        for (dr, br) in de.iter().zip(&b) {
            for j in 0..BODY_DOF {
                let fit: f64 = (0..ENGINE_DOF).map(|k| dr[k] * follow[k][j]).sum();
                if (fit - br[j]).abs() > 1e-9 * scale.max(1.0) {
                    return Err(singular);
                }
            }
        }
        let mut vertical = [0.0; BODY_DOF];
        for m in 0..MOUNTS {
            for j in 0..BODY_DOF {
                vertical[j] += b[3 * m][j] / MOUNTS as f64;
            }
        }
        Ok(BaseMaps { follow, vertical })
    }
}

/// The body's motion as model No. 2's base: `−T q̈_s` on the engine's rows.
#[derive(Debug, Clone)]
pub(crate) struct BaseLink {
    motion: Arc<BodyMotion>,
    follow: [[f64; BODY_DOF]; ENGINE_DOF],
}

impl BaseLink {
    /// The engine's mounts on a base moving as `motion` (model No. 2).
    pub(crate) fn new(motion: Arc<BodyMotion>, maps: &BaseMaps) -> Self {
        BaseLink {
            motion,
            follow: maps.follow,
        }
    }

    /// Add the moving frame's `−T q̈_s` (`rate`: its time derivative `−T q⃛_s`,
    /// for `∂f/∂t`) to the engine's acceleration rows of `out`, which start at `n`.
    pub(crate) fn add(&self, t: f64, rate: bool, n: usize, out: &mut [f64]) {
        let (acc, jerk) = self.motion.acceleration(t);
        let a = if rate { jerk } else { acc };
        for (r, row) in self.follow.iter().enumerate() {
            out[n + r] -= row.iter().zip(&a).map(|(f, x)| f * x).sum::<f64>();
        }
    }
}

/// The body's motion as model No. 3's base: the mean vertical motion of the
/// mounts' base points.
#[derive(Debug, Clone)]
pub struct VerticalBase {
    motion: Arc<BodyMotion>,
    vertical: [f64; BODY_DOF],
}

impl VerticalBase {
    /// Model No. 3's base under `motion`.
    pub fn new(motion: Arc<BodyMotion>, maps: &BaseMaps) -> Self {
        VerticalBase {
            motion,
            vertical: maps.vertical,
        }
    }
}

impl BaseMotion<f64> for VerticalBase {
    fn acceleration(&self, t: f64) -> (f64, f64) {
        let (a, j) = self.motion.acceleration(t);
        let dot = |x: [f64; BODY_DOF]| x.iter().zip(&self.vertical).map(|(p, q)| p * q).sum();
        (dot(a), dot(j))
    }
}
