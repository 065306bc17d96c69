//! The valve controller's replay: a drive-away trace of engine speed and body
//! acceleration, the core's [`SwitchController`] over it, and the commands it
//! writes, kept as the periods at which they change.
//!
//! The trace is synthetic and exact: each sample is made of `f32` additions,
//! multiplications and an integer hash, which round the same on every IEEE target,
//! so the firmware and the host replay the same inputs bit for bit without a file.
//! Its phases (10 ms periods): idle with its speed ripple and a quiet body
//! (0–2 s), a drive-away to 2400 rpm (2–4 s), cruise on a moderate road (4–7 s),
//! the return to idle (7–9 s), idle on a rough road (10–11 s), the speed wandering
//! across the switching band (13–14 s) and quiet idle to the end (15 s).
//!
//! The module compiles on every target; the host test reruns [`replay`] in `f32`
//! and `f64` against the firmware's output, and runs [`plant_loop`], model No. 3 on
//! the switchable mount in a drive-away, with the controller on the host or on the
//! firmware in lock step (`switch-loop`).

use hemopt_core::control::{Schedule, SwitchController};
use hemopt_core::{ParamError, Real};

/// Periods of the trace (10 ms each: 15 s).
pub const TRACE_PERIODS: u32 = 1500;

/// The schedule replayed: the core's baseline.
pub const SCHEDULE: Schedule = Schedule::baseline();

/// A uniform number in `[−1, 1)` from the period index (an integer hash, then an
/// exact conversion: 24 bits over 2²³).
fn noise(k: u32, salt: u32) -> f32 {
    let mut x = k.wrapping_mul(0x9E37_79B9) ^ salt;
    x ^= x >> 16;
    x = x.wrapping_mul(0x85EB_CA6B);
    x ^= x >> 13;
    x = x.wrapping_mul(0xC2B2_AE35);
    x ^= x >> 16;
    ((x >> 8) as f32) / 8_388_608.0 - 1.0
}

/// Engine speed (rpm) and body vertical acceleration (m/s²) at period `k`.
pub fn sample(k: u32) -> (f32, f32) {
    let kf = k as f32;
    let idle = 800.0 + 15.0 * noise(k, 1);
    let rpm = match k {
        0..200 => idle,
        200..400 => 800.0 + 8.0 * (kf - 200.0),
        400..700 => 2400.0 + 30.0 * noise(k, 1),
        700..900 => 2400.0 - 8.0 * (kf - 700.0),
        1300..1400 => 950.0 + 100.0 * noise(k / 8, 3),
        _ => idle,
    };
    let road = match k {
        400..700 => 0.8,
        1000..1100 => 2.5,
        _ => 0.15,
    };
    (rpm, road * noise(k, 2))
}

/// Largest number of command changes kept.
pub const CHANGES_CAPACITY: usize = 64;

/// The commands of a replay: the periods at which the command changed, and to
/// what (the first [`CHANGES_CAPACITY`]), and the periods spent open.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Commands {
    /// `(period, open)` of each change, `len` of them.
    pub changes: [(u32, bool); CHANGES_CAPACITY],
    /// Changes kept.
    pub len: usize,
    /// Changes seen (more than kept if the capacity ran out).
    pub seen: u32,
    /// Periods with the valve commanded open.
    pub open_periods: u32,
}

impl Commands {
    /// The changes kept.
    pub fn kept(&self) -> &[(u32, bool)] {
        self.changes.get(..self.len).unwrap_or(&[])
    }
}

/// The commands `decide` writes over the trace, period by period.
#[inline(always)]
fn record(mut decide: impl FnMut(f32, f32) -> bool) -> Commands {
    let r = record_periods(TRACE_PERIODS, |k| {
        let (n, a) = sample(k);
        Ok::<bool, core::convert::Infallible>(decide(n, a))
    });
    match r {
        Ok(c) => c,
        Err(never) => match never {},
    }
}

/// Run the controller of [`SCHEDULE`] in precision `R` over the trace, its
/// inputs the trace's `f32` values through `to_r` (exact: the identity for
/// `f32`, `f64::from` for `f64`).
pub fn replay<R: Real>(to_r: impl Fn(f32) -> R) -> Result<Commands, ParamError> {
    let mut c = SwitchController::<R>::new(&SCHEDULE)?;
    Ok(record(|n, a| c.step(to_r(n), to_r(a)) == R::ONE))
}

/// The same loop with a decision of one comparison instead of the controller:
/// what the firmware subtracts to count the controller's step alone.
pub fn trace_only() -> Commands {
    record(|n, a| core::hint::black_box(n) > core::hint::black_box(a) * 4000.0)
}

/// Control periods of the lock-step drive-away (10 ms each: 3 s).
pub const LOOP_PERIODS: u32 = 300;
/// Plant samples per control period (0.5 ms each).
pub const LOOP_SAMPLES: u32 = 20;
/// Plant steps per sample: 25 steps of 20 µs, the mount loop's step.
pub const LOOP_STEPS_PER_SAMPLE: u32 = 25;

/// The lock-step drive-away's plant: model No. 3 on the switchable mount (the
/// core's baseline mount and second track, the firmware's mass and forcing), idle
/// at 800 rpm for 1 s (0.1 s fade-in), then to 2000 rpm in 2 s.
pub fn drive_away_plant() -> Result<hemopt_core::single::SwitchableSingle<f64>, ParamError> {
    use hemopt_core::excitation::SpeedProfile;
    use hemopt_core::hem::{HemParams, HemRaw, Track, TrackRaw};
    use hemopt_core::single::{SingleMount, SwitchableSingle};
    let profile = SpeedProfile::run_up(800.0, 2000.0, 1.0, 2.0)?.with_fade_in(0.1)?;
    let single = SingleMount::new(
        HemParams::new(HemRaw::baseline())?,
        crate::setup::MASS_KG,
        crate::setup::forcing(),
        profile,
    )?;
    Ok(SwitchableSingle::new(
        single,
        Track::new(TrackRaw::baseline())?,
    ))
}

/// What a lock-step run gives: the commands and, per control period, the largest
/// transmitted force in magnitude (N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopRun {
    /// The commands, as [`Commands`].
    pub commands: Commands,
    /// `max |F_T|` over each period's samples (N).
    pub peak_force: [f64; LOOP_PERIODS as usize],
}

/// Run [`drive_away_plant`] with the controller `decide`: at each period `k` it
/// gets the engine speed (rpm) and the body's vertical acceleration (m/s²; model
/// No. 3 has no body, so 0) as `f32` and answers whether the valve is open. The
/// plant then runs the period at that command (f64, fixed Rosenbrock 2(3)).
pub fn plant_loop(
    mut decide: impl FnMut(u32, f32, f32) -> bool,
) -> Result<LoopRun, crate::setup::CaseError> {
    use hemopt_core::objective::Model;
    use hemopt_core::ode::Integrator;
    use hemopt_core::single::{switchable_ecu_integrator, SWITCHABLE_STATES};
    let plant = drive_away_plant()?;
    let h = 0.01 / f64::from(LOOP_SAMPLES * LOOP_STEPS_PER_SAMPLE);
    let mut integ = switchable_ecu_integrator(h);
    let (mut t, mut y) = (0.0, [0.0; SWITCHABLE_STATES]);
    let mut peak_force = [0.0; LOOP_PERIODS as usize];
    let mut last = false;
    let commands = record_periods(LOOP_PERIODS, |period| {
        let t0 = f64::from(period) * 0.01;
        let rpm = plant.single().profile().rpm(t0) as f32;
        let open = decide(period, rpm, 0.0);
        if open != last {
            integ.restart();
            last = open;
        }
        let m = plant.with_command(if open { 1.0 } else { 0.0 });
        let mut peak = 0.0f64;
        for s in 1..=LOOP_SAMPLES {
            let t_s = t0 + f64::from(s) * 0.01 / f64::from(LOOP_SAMPLES);
            integ.advance(&m, &mut t, &mut y, t_s)?;
            peak = peak.max(m.output(t, &y).abs());
        }
        if let Some(p) = peak_force.get_mut(period as usize) {
            *p = peak;
        }
        Ok::<bool, hemopt_core::OdeError>(open)
    })?;
    Ok(LoopRun {
        commands,
        peak_force,
    })
}

/// The commands `decide` writes over `periods` periods (a decision may fail).
#[inline(always)]
fn record_periods<E>(
    periods: u32,
    mut decide: impl FnMut(u32) -> Result<bool, E>,
) -> Result<Commands, E> {
    let mut out = Commands {
        changes: [(0, false); CHANGES_CAPACITY],
        len: 0,
        seen: 0,
        open_periods: 0,
    };
    let mut last = false;
    for k in 0..periods {
        let open = decide(k)?;
        if open != last {
            if let Some(slot) = out.changes.get_mut(out.len) {
                *slot = (k, open);
                out.len += 1;
            }
            out.seen += 1;
            last = open;
        }
        out.open_periods += u32::from(open);
    }
    Ok(out)
}
