//! One sample type for the time series of every model ([`Sample`]) and the
//! columns a model's series has ([`columns`], each named with its unit,
//! `docs/outputs.md`): what is common to the three models (time, engine speed,
//! the objective's signal and its `W_k`-weighted value, each mount's force on its
//! base and its relative motion) and what only one has (model No. 1's body and
//! the road under its wheels; model No. 3's excitation and whole state).

use hemopt_core::single::SINGLE_STATES;

use super::ModelKind;
use crate::road::WHEELS;
use crate::vehicle::MOUNTS;

/// One sample of a time series.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// Time (s).
    pub t_s: f64,
    /// Engine speed (rpm; 0 with the engine off).
    pub rpm: f64,
    /// The objective's signal: model No. 1's driver-seat vertical acceleration
    /// (m/s²), models No. 2 and No. 3's vertical force on the ground or base,
    /// positive down (N).
    pub signal: f64,
    /// The signal weighted by ISO 2631-1's `W_k` (same unit).
    pub signal_wk: f64,
    /// Each mount's vertical force on its base, positive down (N; model No. 3:
    /// the first).
    pub mount_forces_n: [f64; MOUNTS],
    /// Each mount's relative motion along its axis, engine against base (m).
    pub compressions_m: [f64; MOUNTS],
    /// The engine's vertical displacement (m; model No. 3: the mass's, upward).
    pub engine_vertical_m: f64,
    /// Model No. 1's body heave (m), roll and pitch (rad) in ISO 8855: roll
    /// about x (forward) positive right side down, pitch about y (left)
    /// positive nose down.
    pub body: [f64; 3],
    /// Model No. 1's road under each wheel (m), front-left, rear-left,
    /// rear-right, front-right.
    pub road_m: [f64; WHEELS],
    /// Model No. 3's excitation along the compression (N).
    pub excitation_n: f64,
    /// Model No. 3's state.
    pub states: [f64; SINGLE_STATES],
}

/// A column: its name (quantity and unit) and its value in a sample.
struct Column {
    name: &'static str,
    value: fn(&Sample) -> f64,
}

macro_rules! col {
    ($name:literal, $s:ident => $e:expr) => {
        Column {
            name: $name,
            value: |$s: &Sample| $e,
        }
    };
}

const TIME: [Column; 2] = [
    col!("t_s", s => s.t_s),
    col!("engine_speed_rpm", s => s.rpm),
];

const MOUNT_FORCES: [Column; 3] = [
    col!("mount1_vertical_force_n", s => s.mount_forces_n[0]),
    col!("mount2_vertical_force_n", s => s.mount_forces_n[1]),
    col!("mount3_vertical_force_n", s => s.mount_forces_n[2]),
];

const MOUNT_MOTION: [Column; 3] = [
    col!("mount1_relative_motion_mm", s => 1e3 * s.compressions_m[0]),
    col!("mount2_relative_motion_mm", s => 1e3 * s.compressions_m[1]),
    col!("mount3_relative_motion_mm", s => 1e3 * s.compressions_m[2]),
];

const ENGINE: Column = col!("engine_vertical_m", s => s.engine_vertical_m);

const BODY: [Column; 3] = [
    col!("body_heave_m", s => s.body[0]),
    col!("body_roll_rad", s => s.body[1]),
    col!("body_pitch_rad", s => s.body[2]),
];

const ROAD: [Column; WHEELS] = [
    col!("road_front_left_m", s => s.road_m[0]),
    col!("road_rear_left_m", s => s.road_m[1]),
    col!("road_rear_right_m", s => s.road_m[2]),
    col!("road_front_right_m", s => s.road_m[3]),
];

/// Model No. 3's states: the state's name (`SINGLE_STATE_NAMES`, in its order)
/// and its unit. Pressures are gauge pressures about the static state.
const SINGLE_STATE_COLUMNS: [Column; SINGLE_STATES] = [
    col!("x_e_m", s => s.states[0]),
    col!("v_e_m_s", s => s.states[1]),
    col!("p_b_pa", s => s.states[2]),
    col!("p_1_pa", s => s.states[3]),
    col!("p_2_pa", s => s.states[4]),
    col!("q_b_m3_s", s => s.states[5]),
    col!("q_i_m3_s", s => s.states[6]),
    col!("q_d_m3_s", s => s.states[7]),
    col!("x_d_m", s => s.states[8]),
];

/// The columns of model `kind`'s series, `on_road` when model No. 1's wheels
/// are on a road.
fn layout(kind: ModelKind, on_road: bool) -> Vec<&'static Column> {
    let mut c: Vec<&'static Column> = TIME.iter().collect();
    match kind {
        ModelKind::Full => {
            const SIGNAL: [Column; 2] = [
                col!("seat_acceleration_m_s2", s => s.signal),
                col!("seat_acceleration_wk_m_s2", s => s.signal_wk),
            ];
            c.extend(&SIGNAL);
            c.extend(&MOUNT_FORCES);
            c.extend(&MOUNT_MOTION);
            c.push(&ENGINE);
            c.extend(&BODY);
            if on_road {
                c.extend(&ROAD);
            }
        }
        ModelKind::Powertrain => {
            const SIGNAL: [Column; 2] = [
                col!("ground_vertical_force_n", s => s.signal),
                col!("ground_vertical_force_wk_n", s => s.signal_wk),
            ];
            c.extend(&SIGNAL);
            c.extend(&MOUNT_FORCES);
            c.extend(&MOUNT_MOTION);
            c.push(&ENGINE);
        }
        ModelKind::Single => {
            const SIGNAL: [Column; 3] = [
                col!("excitation_n", s => s.excitation_n),
                col!("transmitted_force_n", s => s.signal),
                col!("transmitted_force_wk_n", s => s.signal_wk),
            ];
            c.extend(&SIGNAL);
            c.extend(&SINGLE_STATE_COLUMNS);
        }
    }
    c
}

/// The header of model `kind`'s series (names with units).
pub fn columns(kind: ModelKind, on_road: bool) -> Vec<&'static str> {
    layout(kind, on_road).iter().map(|c| c.name).collect()
}

/// The row of `s` in the order of [`columns`].
pub fn row(kind: ModelKind, on_road: bool, s: &Sample) -> Vec<f64> {
    layout(kind, on_road).iter().map(|c| (c.value)(s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use hemopt_core::single::SINGLE_STATE_NAMES;

    #[test]
    fn model_3_state_columns_are_its_state_names_with_a_unit_in_order() {
        for (c, n) in SINGLE_STATE_COLUMNS.iter().zip(SINGLE_STATE_NAMES) {
            let unit = c.name.strip_prefix(n).and_then(|u| u.strip_prefix('_'));
            assert!(
                matches!(unit, Some("m" | "m_s" | "pa" | "m3_s")),
                "{} is not {n}_<unit>",
                c.name
            );
        }
        // And each reads its own state.
        let mut s = Sample::default();
        for (k, v) in s.states.iter_mut().enumerate() {
            *v = k as f64;
        }
        let r: Vec<f64> = SINGLE_STATE_COLUMNS.iter().map(|c| (c.value)(&s)).collect();
        assert_eq!(r, (0..SINGLE_STATES).map(|k| k as f64).collect::<Vec<_>>());
    }

    #[test]
    fn every_column_of_every_model_is_named_once() {
        for kind in [ModelKind::Single, ModelKind::Powertrain, ModelKind::Full] {
            for road in [false, true] {
                let h = columns(kind, road);
                let mut seen = std::collections::BTreeSet::new();
                assert!(h.iter().all(|c| seen.insert(*c)), "{kind:?}: {h:?}");
                assert_eq!(row(kind, road, &Sample::default()).len(), h.len());
            }
        }
    }
}
