//! Model No. 1 on switchable mounts with the valve's controller in the loop
//! (`docs/model.md` §24): the model of [`build::switchable_full_model`], the
//! configured integrator through its structured solve, and the core's
//! [`SwitchController`] deciding the valve command once per control period from
//! the engine speed and the seat's vertical acceleration at that instant.
//!
//! What decides the command is pluggable ([`run_with`]): [`run`] puts the
//! core's controller in `f64` there; [`in_f32`] gives a decision the ECU's view,
//! its inputs rounded to `f32` and its answer open or closed, through which the
//! core's controller in `f32` ([`f32_controller`]) or the firmware's, in lock
//! step over a link, closes the same loop.
//!
//! The run samples as every run does (the window's sample times `k/f_s`, the
//! same [`Meter`]); the control instants `j·T` are extra stops, taken before a
//! sample at or after them. A change of the command restarts the integrator
//! from the state at the control instant (the valve's rate (S1) jumps there).
//! The switch's transient is the largest `W_k`-weighted seat acceleration in
//! `[t_c, t_c + transient_s]` after each change `t_c` inside the window.

use hemopt_core::control::SwitchController;
use hemopt_core::hem::Design;
use hemopt_core::objective::Model;
use hemopt_core::ode::{Integrator, Stats, Work};

use super::build;
use super::integrator::AnyIntegrator;
use super::measures::{Measures, Meter};
use super::X_REF;
use crate::config::{Config, SwitchConfig};
use crate::error::HemoptError;
use crate::scenario::Scenario;
use crate::vehicle::switchable::{
    SwitchableFullSolve, SWITCHABLE_FULL_STATES, SWITCHABLE_FULL_STATE_NAMES,
};
use crate::vehicle::MOUNTS;

/// One sample of a switched run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SwitchedSample {
    /// Time (s).
    pub t_s: f64,
    /// Engine speed (rpm).
    pub rpm: f64,
    /// Seat vertical acceleration (m/s²).
    pub seat_m_s2: f64,
    /// Its `W_k`-weighted value (m/s²).
    pub seat_wk_m_s2: f64,
    /// The valve command (0 closed, 1 open).
    pub command: f64,
    /// Mount 1's valve opening `u` (1).
    pub opening: f64,
}

/// What a switched run gives.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchedRun {
    /// The run's measures, as an unswitched run's.
    pub measures: Measures,
    /// Each change of the command: time (s) and whether it opened.
    pub changes: Vec<(f64, bool)>,
    /// The largest `W_k`-weighted seat acceleration within `transient_s` after a
    /// change inside the window (m/s²; 0 without one).
    pub transient_peak_m_s2: f64,
}

/// Run `design` with the switchable mounts of `switch` in model No. 1 under
/// `scenario`, the core's controller (`f64`) in the loop; every sample to `sink`
/// when given.
pub fn run(
    cfg: &Config,
    design: &dyn Design<f64>,
    switch: &SwitchConfig,
    scenario: &Scenario,
    sink: Option<&mut dyn FnMut(&SwitchedSample)>,
) -> Result<SwitchedRun, HemoptError> {
    let mut ctl = SwitchController::<f64>::new(&switch.schedule())?;
    run_with(
        cfg,
        design,
        switch,
        scenario,
        &mut |rpm, accel| ctl.step(rpm, accel),
        sink,
    )
}

/// A decision in the ECU's view: `decide` gets the engine speed (rpm) and the
/// seat's vertical acceleration (m/s²) rounded to `f32` (to nearest) and answers
/// whether the valve is open; the command is 1 or 0.
pub fn in_f32(mut decide: impl FnMut(f32, f32) -> bool) -> impl FnMut(f64, f64) -> f64 {
    move |rpm, accel| {
        if decide(rpm as f32, accel as f32) {
            1.0
        } else {
            0.0
        }
    }
}

/// The core's controller of `switch`'s schedule in `f32`, through [`in_f32`]:
/// what the ECU runs, on the host.
pub fn f32_controller(switch: &SwitchConfig) -> Result<impl FnMut(f64, f64) -> f64, HemoptError> {
    let mut ctl = SwitchController::<f32>::new(&switch.schedule())?;
    Ok(in_f32(move |rpm, accel| ctl.step(rpm, accel) == 1.0))
}

/// [`run`] with `decide` in the loop: once per control period `j·T` it gets the
/// engine speed (rpm) and the seat's vertical acceleration (m/s²) at that
/// instant and answers the valve command (0 closed, 1 open).
pub fn run_with(
    cfg: &Config,
    design: &dyn Design<f64>,
    switch: &SwitchConfig,
    scenario: &Scenario,
    decide: &mut dyn FnMut(f64, f64) -> f64,
    mut sink: Option<&mut dyn FnMut(&SwitchedSample)>,
) -> Result<SwitchedRun, HemoptError> {
    const N: usize = SWITCHABLE_FULL_STATES;
    let names: &'static [&'static str] = &SWITCHABLE_FULL_STATE_NAMES;
    let mut model = build::switchable_full_model(cfg, design, switch, scenario)?;
    let mut integ = AnyIntegrator::<N, SwitchableFullSolve>::from_config(
        cfg,
        model.atol(X_REF, cfg.integrator.atol_frac),
    )?;
    let window = *scenario.window();
    let profile = *scenario.profile();
    let engine_on = scenario.engine_on();
    let mut meter = Meter::new(&window, MOUNTS)?;
    let sim = |e| HemoptError::sim(e, names);
    let period = switch.period_s;
    let (t0, t_end) = (window.t_start(), window.t_end());
    let mut changes = Vec::new();
    let mut stats = Stats::default();
    let add = |s: &mut Stats, d: Stats| {
        s.steps += d.steps;
        s.rejected += d.rejected;
        s.rhs_evals += d.rhs_evals;
        s.jacobians += d.jacobians;
        s.lu_decompositions += d.lu_decompositions;
    };
    let mut transient = 0.0f64;
    let mut since_change: Option<f64> = None;
    let mut t = 0.0;
    let mut y = model.initial_state();
    let mut j: u64 = 0;
    let n = window.n_samples();
    let dt = 1.0 / window.sample_rate_hz();
    for k in 0..=n {
        let t_next = k as f64 * dt;
        // The control instants up to this sample, each decided on its state.
        loop {
            let t_c = j as f64 * period;
            if t_c > t_next || t_c > t_end {
                break;
            }
            integ.advance(&model, &mut t, &mut y, t_c).map_err(sim)?;
            let rpm = profile.rpm(t_c);
            let c = decide(rpm, model.output(t_c, &y));
            if c != model.command() {
                add(&mut stats, integ.stats());
                integ.reset();
                model.set_command(c);
                changes.push((t_c, c > 0.0));
                if t_c >= t0 {
                    since_change = Some(t_c);
                }
            }
            j += 1;
        }
        integ.advance(&model, &mut t, &mut y, t_next).map_err(sim)?;
        let signal = model.output(t, &y);
        let comps = model.vehicle().mount_compressions(&vehicle_part(&y));
        let wk = meter.push(t, signal, &comps);
        if let Some(tc) = since_change {
            if t <= tc + switch.transient_s {
                transient = transient.max(wk.abs());
            }
        }
        if let Some(s) = sink.as_mut() {
            s(&SwitchedSample {
                t_s: t,
                rpm: if engine_on { profile.rpm(t) } else { 0.0 },
                seat_m_s2: signal,
                seat_wk_m_s2: wk,
                command: model.command(),
                opening: y[crate::vehicle::full::FULL_STATES + 1],
            });
        }
    }
    add(&mut stats, integ.stats());
    let measures = meter.finish(stats, t_end, names)?;
    Ok(SwitchedRun {
        measures,
        changes,
        transient_peak_m_s2: transient,
    })
}

fn vehicle_part(y: &[f64; SWITCHABLE_FULL_STATES]) -> [f64; crate::vehicle::full::FULL_STATES] {
    crate::vehicle::switchable::vehicle_state(y)
}
