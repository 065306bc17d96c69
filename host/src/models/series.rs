//! Time series of any of the three models, streamed: each sample becomes a row
//! handed to a sink as soon as it is computed, so memory does not grow with the
//! length of a run.

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::Design;
use hemopt_core::objective::{Model, Window};
use hemopt_core::ode::Integrator;
use hemopt_core::single::{SingleSolve, SINGLE_STATES, SINGLE_STATE_NAMES};

use super::{
    full_model, powertrain_model, run_samples, single_model, AnyIntegrator, ModelKind, X_REF,
};
use crate::config::Config;
use crate::error::HemoptError;
use crate::vehicle::full::{FULL_STATES, FULL_STATE_NAMES};
use crate::vehicle::powertrain::{POWERTRAIN_STATES, POWERTRAIN_STATE_NAMES};
use crate::vehicle::VehicleSolve;

/// Columns of a model No. 3 time series (its states follow,
/// [`SINGLE_STATE_COLUMNS`]).
const SINGLE_COLUMNS: [&str; 4] = [
    "t_s",
    "engine_speed_rpm",
    "excitation_n",
    "transmitted_force_n",
];

/// The states of model No. 3 as columns: the state's name
/// ([`SINGLE_STATE_NAMES`], in its order) and its unit. Pressures are gauge
/// pressures about the static state.
const SINGLE_STATE_COLUMNS: [&str; SINGLE_STATES] = [
    "x_e_m", "v_e_m_s", "p_b_pa", "p_1_pa", "p_2_pa", "q_b_m3_s", "q_i_m3_s", "q_d_m3_s", "x_d_m",
];

/// Columns of a model No. 2 time series.
const POWERTRAIN_COLUMNS: [&str; 7] = [
    "t_s",
    "engine_speed_rpm",
    "ground_vertical_force_n",
    "mount1_vertical_force_n",
    "mount2_vertical_force_n",
    "mount3_vertical_force_n",
    "engine_vertical_m",
];

/// Columns of a model No. 1 time series.
const FULL_COLUMNS: [&str; 10] = [
    "t_s",
    "engine_speed_rpm",
    "seat_acceleration_m_s2",
    "mount1_vertical_force_n",
    "mount2_vertical_force_n",
    "mount3_vertical_force_n",
    "engine_vertical_m",
    "body_heave_m",
    "body_roll_rad",
    "body_pitch_rad",
];

/// The header of model `kind`'s time series (names with units).
pub fn columns(kind: ModelKind) -> Vec<&'static str> {
    match kind {
        ModelKind::Single => {
            let mut h = SINGLE_COLUMNS.to_vec();
            h.extend(SINGLE_STATE_COLUMNS);
            h
        }
        ModelKind::Powertrain => POWERTRAIN_COLUMNS.to_vec(),
        ModelKind::Full => FULL_COLUMNS.to_vec(),
    }
}

/// Run `model` and hand each sample's row to `sink`; the first sink error stops
/// the rows and is returned.
fn stream<M, I, R, S, const N: usize>(
    model: &M,
    integ: I,
    window: &Window<f64>,
    names: &'static [&'static str],
    mut row: R,
    mut sink: S,
) -> Result<u64, HemoptError>
where
    M: Model<f64, N>,
    I: Integrator<f64, N, M>,
    R: FnMut(f64, &[f64; N]) -> Vec<f64>,
    S: FnMut(&[f64]) -> Result<(), HemoptError>,
{
    let mut failed: Option<HemoptError> = None;
    let mut rows = 0u64;
    run_samples(model, integ, window, names, |t, y| {
        if failed.is_none() {
            match sink(&row(t, y)) {
                Ok(()) => rows += 1,
                Err(e) => failed = Some(e),
            }
        }
    })?;
    match failed {
        Some(e) => Err(e),
        None => Ok(rows),
    }
}

/// Simulate model `kind` for `design` over `profile`, sampled on `window`, and
/// hand each row (in the order of [`columns`]) to `sink`. Returns the rows written.
pub fn simulate<S: FnMut(&[f64]) -> Result<(), HemoptError>>(
    cfg: &Config,
    kind: ModelKind,
    design: &dyn Design<f64>,
    profile: SpeedProfile<f64>,
    window: &Window<f64>,
    sink: S,
) -> Result<u64, HemoptError> {
    let frac = cfg.integrator.atol_frac;
    match kind {
        ModelKind::Single => {
            let m = single_model(cfg, design, profile)?;
            let integ = AnyIntegrator::<SINGLE_STATES, SingleSolve<f64>>::from_config(
                cfg,
                m.atol(X_REF, frac),
            )?;
            let row = |t: f64, y: &[f64; SINGLE_STATES]| {
                let mut r = vec![t, profile.rpm(t), m.force(t), m.transmitted_force(y)];
                r.extend_from_slice(y);
                r
            };
            stream(&m, integ, window, &SINGLE_STATE_NAMES, row, sink)
        }
        ModelKind::Powertrain => {
            let m = powertrain_model(cfg, design, profile)?;
            let integ = AnyIntegrator::<POWERTRAIN_STATES, VehicleSolve>::from_config(
                cfg,
                m.atol(X_REF, frac),
            )?;
            let row = |t: f64, y: &[f64; POWERTRAIN_STATES]| {
                let s = m.sample(t, y);
                vec![
                    s.t_s,
                    s.rpm,
                    s.ground_vertical_force_n,
                    s.mount1_vertical_force_n,
                    s.mount2_vertical_force_n,
                    s.mount3_vertical_force_n,
                    s.engine_vertical_m,
                ]
            };
            stream(&m, integ, window, &POWERTRAIN_STATE_NAMES, row, sink)
        }
        ModelKind::Full => {
            let m = full_model(cfg, design, profile)?;
            let integ =
                AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(cfg, m.atol(X_REF, frac))?;
            let row = |t: f64, y: &[f64; FULL_STATES]| {
                let s = m.sample(t, y);
                vec![
                    s.t_s,
                    s.rpm,
                    s.seat_acceleration_m_s2,
                    s.mount1_vertical_force_n,
                    s.mount2_vertical_force_n,
                    s.mount3_vertical_force_n,
                    s.engine_vertical_m,
                    s.body_heave_m,
                    s.body_roll_rad,
                    s.body_pitch_rad,
                ]
            };
            stream(&m, integ, window, &FULL_STATE_NAMES, row, sink)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_3_state_columns_are_its_state_names_with_a_unit_in_order() {
        for (c, n) in SINGLE_STATE_COLUMNS.iter().zip(SINGLE_STATE_NAMES) {
            let unit = c.strip_prefix(n).and_then(|u| u.strip_prefix('_'));
            assert!(
                matches!(unit, Some("m" | "m_s" | "pa" | "m3_s")),
                "{c} is not {n}_<unit>"
            );
        }
    }

    #[test]
    fn every_column_of_every_model_is_named_once() {
        for kind in [ModelKind::Single, ModelKind::Powertrain, ModelKind::Full] {
            let h = columns(kind);
            let mut seen = std::collections::BTreeSet::new();
            assert!(h.iter().all(|c| seen.insert(*c)), "{kind:?}: {h:?}");
        }
    }
}
