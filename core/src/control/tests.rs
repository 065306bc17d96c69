//! The controller's switching points, hysteresis, dwell and road detection, and
//! its decisions in `f32` against `f64` on the same inputs.

#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use super::*;
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn speed_only(dwell_s: f64) -> Schedule {
    Schedule {
        dwell_s,
        road: None,
        ..Schedule::baseline()
    }
}

/// The commands for a trace of `(rpm, accel)`.
fn run<R: Real>(s: &Schedule, trace: &[(R, R)]) -> [u8; 512] {
    let mut c = SwitchController::<R>::new(s).unwrap();
    let mut out = [0u8; 512];
    for (o, &(n, a)) in out.iter_mut().zip(trace) {
        *o = u8::from(c.step(n, a) == R::ONE);
    }
    out
}

/// The periods at which the command changes.
fn changes(cmd: &[u8]) -> heapless::Vec<(usize, u8), 64> {
    let mut v = heapless::Vec::new();
    let mut last = 0;
    for (k, &c) in cmd.iter().enumerate() {
        if c != last {
            v.push((k, c)).unwrap();
            last = c;
        }
    }
    v
}

#[test]
fn switching_points_are_the_band_s_edges() {
    // 700 → 1200 rpm in 5 rpm steps and back: opens at once (700 ≤ 900), closes
    // at the first speed ≥ 1000, opens again at the first speed ≤ 900.
    let mut trace = [(0.0f64, 0.0f64); 512];
    for (k, t) in trace.iter_mut().enumerate().take(201) {
        let up = if k <= 100 { k } else { 200 - k };
        t.0 = 700.0 + 5.0 * up as f64;
    }
    let cmd = run(&speed_only(0.0), &trace[..201]);
    let ch = changes(&cmd[..201]);
    // k = 60: 700 + 300 = 1000; k = 160 on the way down: 700 + 5·40 = 900.
    assert_eq!(ch.as_slice(), &[(0, 1), (60, 0), (160, 1)]);
    // The hysteresis band: the rise passes 900..1000 open, the fall 1000..900 closed.
    assert_eq!(trace[59].0, 995.0);
    assert_eq!(cmd[59], 1);
    assert_eq!(trace[159].0, 905.0);
    assert_eq!(cmd[159], 0);
}

#[test]
fn inside_the_band_the_command_holds() {
    for start in [800.0, 1100.0] {
        let mut trace = [(0.0f64, 0.0); 200];
        trace[0].0 = start;
        for (k, t) in trace.iter_mut().enumerate().skip(1) {
            t.0 = 920.0 + 60.0 * ((k % 7) as f64 / 6.0);
        }
        let mut c = SwitchController::<f64>::new(&speed_only(0.0)).unwrap();
        let first = c.step(trace[0].0, 0.0);
        for &(n, a) in &trace[1..] {
            assert!((920.0..=980.0).contains(&n));
            assert_eq!(c.step(n, a), first, "at {n} rpm");
        }
    }
}

#[test]
fn the_dwell_delays_a_change_by_exactly_what_is_left_of_it() {
    // 0.3 s at 10 ms: 30 periods. Speed: idle, then 1100 rpm from k = 5, idle
    // again from k = 12, 1100 from k = 80.
    let s = speed_only(0.3);
    let mut c = SwitchController::<f64>::new(&s).unwrap();
    assert_eq!(c.dwell_periods(), 30);
    let mut cmd = [0u8; 512];
    for (k, o) in cmd.iter_mut().enumerate().take(200) {
        let n = match k {
            5..=11 => 1100.0,
            80.. => 1100.0,
            _ => 800.0,
        };
        *o = u8::from(c.step(n, 0.0) == 1.0);
    }
    let ch = changes(&cmd[..200]);
    // Opens at 0 (free), may close at 30 at the earliest, but by then the speed
    // is idle again: no change; closes at 80 (50 periods after the opening).
    assert_eq!(ch.as_slice(), &[(0, 1), (80, 0)]);
    // A request that stays is served when the dwell ends.
    let mut c = SwitchController::<f64>::new(&s).unwrap();
    let mut cmd = [0u8; 512];
    for (k, o) in cmd.iter_mut().enumerate().take(100) {
        let n = if k >= 3 { 1100.0 } else { 800.0 };
        *o = u8::from(c.step(n, 0.0) == 1.0);
    }
    assert_eq!(changes(&cmd[..100]).as_slice(), &[(0, 1), (30, 0)]);
}

#[test]
fn a_rough_road_closes_the_valve_and_its_hold_reopens_it() {
    let s = Schedule {
        dwell_s: 0.0,
        ..Schedule::baseline()
    };
    let mut c = SwitchController::<f64>::new(&s).unwrap();
    assert_eq!(c.hold_periods(), 100);
    let mut cmd = [0u8; 512];
    for (k, o) in cmd.iter_mut().enumerate().take(400) {
        // Idle throughout; a burst of road at k = 50..=59 (every other period
        // above the threshold, the last at 58); exactly the threshold at 300.
        let a = match k {
            50..=59 if k % 2 == 0 => -1.5 - 0.1 * (k % 3) as f64,
            50..=59 => 0.2,
            300 => 1.5,
            _ => 0.1,
        };
        *o = u8::from(c.step(800.0, a) == 1.0);
    }
    // Rough for 100 periods from each mark: 50 → 149 … the last mark 58 → 157.
    assert_eq!(
        changes(&cmd[..400]).as_slice(),
        &[(0, 1), (50, 0), (158, 1), (300, 0)]
    );
    assert!(c.road_is_rough());
    // A non-finite speed or acceleration closes.
    let mut c = SwitchController::<f32>::new(&s).unwrap();
    assert_eq!(c.step(800.0, 0.0), 1.0);
    assert_eq!(c.step(f32::NAN, 0.0), 0.0);
    assert_eq!(c.step(800.0, 0.0), 1.0);
    assert_eq!(c.step(800.0, f32::INFINITY), 0.0);
}

#[test]
fn f32_and_f64_decide_alike_on_the_same_inputs() {
    // Thresholds that f32 does not hold exactly, inputs that hit them exactly
    // (in f32), a dwell and a hold that are not whole in f32.
    let s = Schedule {
        open_below_rpm: 950.1,
        hysteresis_rpm: 49.7,
        dwell_s: 0.07,
        period_s: 0.01,
        road: Some(RoadDetect {
            accel_m_s2: 1.3,
            hold_s: 0.33,
        }),
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let mut total_changes = 0;
    for _ in 0..50 {
        let mut t32 = [(0.0f32, 0.0f32); 512];
        for t in t32.iter_mut() {
            let r = rng.next_u64();
            // Slow: a new speed every 16 periods on average, so the dwell passes.
            if (r >> 40) % 16 == 0 {
                t.0 = match r % 4 {
                    0 => 950.1f32,
                    1 => 999.8f32,
                    _ => 850.0 + (r >> 12) as f32 % 200.0,
                };
            } else {
                t.0 = f32::NAN; // filled below: the last speed held
            }
            t.1 = match (r >> 3) % 97 {
                0 => 1.3f32,
                1 => -1.3f32,
                _ => ((r >> 20) % 1000) as f32 / 1000.0,
            };
        }
        let mut last = 900.0f32;
        for t in t32.iter_mut() {
            if t.0.is_nan() {
                t.0 = last;
            }
            last = t.0;
        }
        let t64 = t32.map(|(n, a)| (f64::from(n), f64::from(a)));
        let a = run(&s, &t32);
        let b = run(&s, &t64);
        assert_eq!(a, b);
        total_changes += changes(&a).len();
    }
    assert!(total_changes > 100, "the traces switch: {total_changes}");
}

#[test]
fn validation_names_the_field() {
    let mut s = Schedule::baseline();
    s.period_s = 0.0;
    assert_eq!(
        SwitchController::<f32>::new(&s).unwrap_err().field,
        "switch.period_s"
    );
    let mut s = Schedule::baseline();
    s.road = Some(RoadDetect {
        accel_m_s2: f64::NAN,
        hold_s: 1.0,
    });
    assert_eq!(
        SwitchController::<f64>::new(&s).unwrap_err().field,
        "switch.road_accel_m_s2"
    );
}
