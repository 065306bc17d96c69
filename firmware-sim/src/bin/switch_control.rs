//! The valve controller on the ECU: the core's `SwitchController` in `f32` over the
//! drive-away trace of `hemopt_firmware_sim::switching`, a 10 ms period each
//! sample. Prints the schedule, the periods at which the command changes, the
//! instructions per controller step, the controller's state size and the stack
//! high-water mark.

#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod fw {
    use cortex_m_rt::entry;
    use hemopt_core::control::SwitchController;
    use hemopt_firmware_sim::clock::Clock;
    use hemopt_firmware_sim::report::{self, status};
    use hemopt_firmware_sim::setup::CaseError;
    use hemopt_firmware_sim::{stack, switching};
    use semihosting::{print, println};

    hemopt_firmware_sim::handlers!();

    #[entry]
    fn main() -> ! {
        report::text("program", "switch-control");
        let Some(p) = cortex_m::Peripherals::take() else {
            report::fail_text("peripherals", "taken twice")
        };
        let clock = Clock::start(p.SYST);
        let cal = report::calibration(&clock);
        let s = switching::SCHEDULE;
        let road = s
            .road
            .map_or([0.0, 0.0], |r| [r.accel_m_s2 as f32, r.hold_s as f32]);
        report::reals(
            "input.schedule",
            &[
                s.open_below_rpm as f32,
                s.hysteresis_rpm as f32,
                s.dwell_s as f32,
                s.period_s as f32,
                road[0],
                road[1],
            ],
        );
        report::int("input.periods", u64::from(switching::TRACE_PERIODS));
        report::int(
            "switch.state_bytes",
            core::mem::size_of::<SwitchController<f32>>() as u64,
        );
        let t0 = clock.now();
        let base = switching::trace_only();
        let t1 = clock.now();
        let cmds = match switching::replay::<f32>(|x| x) {
            Ok(c) => c,
            Err(e) => report::fail("schedule", CaseError::Param(e)),
        };
        let t2 = clock.now();
        let (i_base, i_ctl) = (cal.insns(t1 - t0), cal.insns(t2 - t1));
        let n = u64::from(switching::TRACE_PERIODS);
        report::int("switch.trace_insns", i_base);
        report::int("switch.insns", i_ctl);
        report::int("switch.insns_per_step", i_ctl.saturating_sub(i_base) / n);
        report::int("switch.trace_open_periods", u64::from(base.open_periods));
        report::int("switch.changes_seen", u64::from(cmds.seen));
        report::int("switch.open_periods", u64::from(cmds.open_periods));
        print!("switch.changes=");
        for (i, (k, open)) in cmds.kept().iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            print!("{sep}{k}:{}", u8::from(*open));
        }
        println!();
        report::int("stack.size", u64::from(stack::size()));
        report::int("stack.high_water", u64::from(stack::high_water()));
        report::text("status", "ok");
        semihosting::process::exit(status::OK)
    }
}
