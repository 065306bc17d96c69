//! The modal analysis of `hemopt modes` as one typed report: the undamped modes
//! of the mechanics (rubber only, or with the locked fluid as a static stiffness),
//! the damped modes of the whole linearized model under both linearizations of the
//! decoupler, and the engine orders crossing them within the run-up.
//! [`crate::report::modes`] renders it as text and JSON.

use hemopt_core::hem::Design;
use serde::Serialize;

use super::campbell::{crossings, Crossing};
use super::damped::{damped_modes, DampedMode, Linearization};
use super::{modes_with_design, FluidTreatment, Mode};
use crate::config::Config;
use crate::error::HemoptError;
use crate::models::ModelKind;

/// The frame the modes' coordinates are named in.
pub const FRAME: &str = "ISO 8855: x forward, y left, z up";

/// The damped modes under one linearization of the decoupler.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DampedSet {
    /// The linearization.
    pub linearization: Linearization,
    /// Its modes, by rising frequency.
    pub modes: Vec<DampedMode>,
}

/// What `hemopt modes` reports (its JSON document, the Campbell diagram's file
/// added by the command).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalAnalysis {
    /// Model number (1 or 2).
    pub model: u8,
    /// The frame of the coordinates' names.
    pub frame: &'static str,
    /// How the fluid enters the undamped modes.
    pub fluid: &'static str,
    /// The undamped modes, by rising frequency.
    pub modes: Vec<Mode>,
    /// The damped modes, decoupler locked, then free.
    pub damped: Vec<DampedSet>,
    /// The engine orders crossing a damped mode within the run-up, by rising speed.
    pub crossings: Vec<Crossing>,
    /// The run-up's speed range (rpm, low to high).
    #[serde(skip)]
    pub run_up_rpm: (f64, f64),
}

impl ModalAnalysis {
    /// The damped modes as `(linearization, modes)` pairs.
    pub fn damped_pairs(&self) -> Vec<(Linearization, Vec<DampedMode>)> {
        self.damped
            .iter()
            .map(|d| (d.linearization, d.modes.clone()))
            .collect()
    }
}

/// The modal analysis of model `kind` (No. 1 or 2) for `design`.
pub fn analyse(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    fluid: FluidTreatment,
) -> Result<ModalAnalysis, HemoptError> {
    let hem = cfg.hem.params()?;
    let modes =
        modes_with_design(kind, &cfg.vehicle, &hem, design, fluid).map_err(HemoptError::Vehicle)?;
    let damped: Vec<(Linearization, Vec<DampedMode>)> = Linearization::BOTH
        .iter()
        .map(|&lin| Ok((lin, damped_modes(cfg, kind, design, lin)?)))
        .collect::<Result<_, HemoptError>>()?;
    let (a, b) = (cfg.run_up.rpm_start, cfg.run_up.rpm_end);
    let run_up_rpm = (a.min(b), a.max(b));
    let crossings = crossings(&damped, run_up_rpm.0, run_up_rpm.1);
    Ok(ModalAnalysis {
        model: kind.number(),
        frame: FRAME,
        fluid: match fluid {
            FluidTreatment::RubberOnly => "rubber only",
            FluidTreatment::LockedStatic => "decoupler locked",
        },
        modes,
        damped: damped
            .into_iter()
            .map(|(linearization, modes)| DampedSet {
                linearization,
                modes,
            })
            .collect(),
        crossings,
        run_up_rpm,
    })
}
