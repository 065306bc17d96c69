//! A design measured under every duty ([`DutyDesign`]), the baseline's
//! measures its ratios are taken against ([`DutyBaseline`]), and the value a
//! constrained search minimises over them ([`duty_value`]).

use serde::Serialize;

use crate::constrained::feasibility_first;
use crate::pareto::{epsilon_violation, Candidate};

/// The baseline design's measures, the reference of every ratio.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct DutyBaseline {
    /// The run-up objective `J₀` (in `objective_unit`).
    pub runup_objective: f64,
    /// Its unit.
    pub objective_unit: &'static str,
    /// The idle measure: model No. 1's seat `W_k` RMS (m/s²), models No. 2 and
    /// No. 3's transmitted force's (N).
    pub idle_seat_wk_rms_m_s2: f64,
    /// The shake under the road (mm).
    pub road_shake_rms_mm: f64,
    /// The largest static mount deflection (mm).
    pub static_deflection_mm: f64,
    /// The travel limit (mm).
    pub travel_limit_mm: f64,
}

/// One design measured under every duty.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DutyDesign {
    /// Ratios, in the order of `[design] variables`.
    pub ratios: Vec<f64>,
    /// `J/J₀` of the run-up (NaN when not simulated: infeasible).
    pub runup_ratio: f64,
    /// The idle measure over the baseline's.
    pub idle_ratio: f64,
    /// The road shake over the baseline's.
    pub road_ratio: f64,
    /// The largest static mount deflection (mm).
    pub static_deflection_mm: f64,
    /// Within the travel limit.
    pub feasible: bool,
}

impl DutyDesign {
    /// The worse of the two low-speed ratios.
    pub fn low_ratio(&self) -> f64 {
        self.idle_ratio.max(self.road_ratio)
    }
    /// Improvements over the baseline (%): run-up, idle, road.
    pub fn improvements_percent(&self) -> [f64; 3] {
        [self.runup_ratio, self.idle_ratio, self.road_ratio].map(|r| 100.0 * (1.0 - r))
    }
    /// Whether it meets the problem of level `level` (the static travel, and
    /// both low-speed ratios at most `level`; ∞: the static travel alone).
    pub fn meets(&self, level: f64) -> bool {
        self.feasible && (!level.is_finite() || self.low_ratio() <= level)
    }
    /// It as a candidate of the three-duty front (run-up, idle, road ratios).
    pub fn candidate(&self) -> Candidate {
        Candidate {
            ratios: self.ratios.clone(),
            objectives: vec![self.runup_ratio, self.idle_ratio, self.road_ratio],
            feasible: self.feasible,
        }
    }
}

/// The value a search minimises at level `level`: the run-up ratio,
/// feasibility first (the static travel `limit_mm`, then the level).
pub fn duty_value(d: &DutyDesign, level: f64, limit_mm: f64) -> f64 {
    if !d.feasible {
        let over = epsilon_violation(d.static_deflection_mm, limit_mm);
        // Beyond the travel by a rounding: still infeasible.
        return feasibility_first(f64::NAN, over.max(f64::MIN_POSITIVE));
    }
    let v = if level.is_finite() {
        epsilon_violation(d.low_ratio(), level)
    } else {
        0.0
    };
    feasibility_first(d.runup_ratio, v)
}
