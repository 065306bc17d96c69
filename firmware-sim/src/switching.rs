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
//! and `f64` against the firmware's output.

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
    let mut out = Commands {
        changes: [(0, false); CHANGES_CAPACITY],
        len: 0,
        seen: 0,
        open_periods: 0,
    };
    let mut last = false;
    for k in 0..TRACE_PERIODS {
        let (n, a) = sample(k);
        let open = decide(n, a);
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
    out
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
