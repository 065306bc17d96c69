//! The `[idle]` table: the engine at a constant speed for the idle duties
//! (`crate::scenario`), validated; the error names the key.

use hemopt_core::ParamError;
use serde::{Deserialize, Serialize};

/// The idle duty: the engine at a constant speed (`objective --duty idle`,
/// `idle+road`), eq. (11) at that speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct IdleConfig {
    /// Idle speed (rpm), allowed (0, 20000].
    pub rpm: f64,
    /// Time before the measures are averaged (s), allowed [0, 60]: the engine
    /// starts at full forcing and the mounts' slow mean pressure settles in it.
    pub settle_s: f64,
    /// Time over which the measures are averaged (s), allowed (0, 600]; with
    /// the road (`idle+road`) the road's times hold instead.
    pub duration_s: f64,
}

impl Default for IdleConfig {
    fn default() -> Self {
        IdleConfig {
            rpm: 800.0,
            settle_s: 1.5,
            duration_s: 2.0,
        }
    }
}

impl IdleConfig {
    /// Check every key; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::check("idle.rpm", self.rpm, 0.0, 20_000.0, true)?;
        ParamError::check("idle.settle_s", self.settle_s, 0.0, 60.0, false)?;
        ParamError::check("idle.duration_s", self.duration_s, 0.0, 600.0, true)?;
        Ok(())
    }
}
