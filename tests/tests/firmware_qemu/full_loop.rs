//! The valve controller on board in lock step with model No. 1: `switch-loop`
//! under QEMU answers the valve command each control period of a short
//! drive-away while the host runs model No. 1 on switchable mounts
//! (`hemopt::models::switched`, the loop the study runs, with the decision
//! plugged in). The host-only loop is the same run with the core's controller in
//! `f32` on the host.

use hemopt::config::{Config, SwitchConfig};
use hemopt::models::switched::{self, SwitchedRun};
use hemopt::scenario::Scenario;

/// The drive-away of the lock step, short so that the loop costs little: 0.5 s
/// of idle at 800 rpm, 0.5 s to 2000 rpm (through the band's upper edge,
/// 1000 rpm, at 0.583 s), 0.1 s held; measured from 0.25 s. The schedule is the
/// built-in one, the firmware's.
pub fn config() -> Config {
    Config::default()
        .edited(|c| {
            c.switch = Some(SwitchConfig {
                drive_idle_s: 0.5,
                drive_ramp_s: 0.5,
                drive_hold_s: 0.1,
                drive_settle_s: 0.25,
                ..SwitchConfig::default()
            });
        })
        .expect("the lock step's configuration is valid")
}

/// What one closed loop gives: the command of every control period, the seat's
/// vertical acceleration at every sample (m/s²), and the run.
#[derive(Debug, Clone)]
pub struct FullLoop {
    /// The command of each control period (0 closed, 1 open).
    pub commands: Vec<f64>,
    /// The seat's vertical acceleration at each sample (m/s²).
    pub seat_m_s2: Vec<f64>,
    /// The run's measures and changes.
    pub run: SwitchedRun,
    /// Wall time of the closed loop (s), for the record.
    pub host_s: f64,
}

impl FullLoop {
    /// The periods at which the command changed, and to what.
    pub fn changes(&self) -> Vec<(u32, bool)> {
        let mut last = 0.0;
        let mut out = Vec::new();
        for (k, &c) in self.commands.iter().enumerate() {
            if c != last {
                out.push((k as u32, c == 1.0));
                last = c;
            }
        }
        out
    }
}

/// Model No. 1 at its baseline design on the switchable mounts of [`config`]
/// through its drive-away, `decide` in the loop.
pub fn closed_loop(decide: &mut dyn FnMut(f64, f64) -> f64) -> FullLoop {
    let cfg = config();
    let base = cfg.design_space().unwrap().baseline();
    let sw = cfg.switch();
    let sc = Scenario::drive_away(&cfg).unwrap();
    let mut commands = Vec::new();
    let mut seat_m_s2 = Vec::new();
    let t0 = std::time::Instant::now();
    let run = switched::run_with(
        &cfg,
        &base,
        &sw,
        &sc,
        &mut |rpm, accel| {
            let c = decide(rpm, accel);
            commands.push(c);
            c
        },
        Some(&mut |s| seat_m_s2.push(s.seat_m_s2)),
    )
    .unwrap();
    FullLoop {
        commands,
        seat_m_s2,
        run,
        host_s: t0.elapsed().as_secs_f64(),
    }
}

/// The host-only loop: the core's controller in `f32` on the host.
pub fn host_only() -> FullLoop {
    let mut ecu = switched::f32_controller(&config().switch()).unwrap();
    closed_loop(&mut ecu)
}

/// The host-only loop, then the same loop with `switch-loop` at `elf` deciding
/// in lock step (`lock_step` carries each period's speed and acceleration to it
/// and its command back); both, and what the firmware printed.
pub fn on_board(elf: &std::path::Path) -> (FullLoop, FullLoop, super::Run) {
    let host = host_only();
    let periods = u32::try_from(host.commands.len()).unwrap();
    let (board, printed) = super::lock_step(elf, "full", periods, |ask| {
        let mut k = 0u32;
        let mut ecu = switched::in_f32(move |rpm, accel| {
            let open = ask(k, rpm, accel);
            k += 1;
            open
        });
        closed_loop(&mut ecu)
    });
    (board, host, printed)
}
