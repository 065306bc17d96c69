//! The mount loop: model No. 3 in `f32` on the ECU path (analytic Jacobian, fixed
//! 20 µs linearly implicit steps, `hemopt_core::single::ecu_integrator`) under a constant-speed and a
//! run-up excitation. Prints its inputs, each case's objective with a decimated
//! series of the transmitted force and the instructions per integration step, and
//! the stack high-water mark.

#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod fw {
    use cortex_m_rt::entry;
    use hemopt_core::objective::{simulate_sampled, BandLimitedMeanSquare, Model};
    use hemopt_core::ode::Work;
    use hemopt_firmware_sim::clock::Clock;
    use hemopt_firmware_sim::report::{self, status, Calibration, Series};
    use hemopt_firmware_sim::setup::{self, Case, CaseError};
    use hemopt_firmware_sim::stack;

    hemopt_firmware_sim::handlers!();

    #[entry]
    fn main() -> ! {
        report::text("program", "mount-loop");
        let Some(p) = cortex_m::Peripherals::take() else {
            report::fail_text("peripherals", "taken twice")
        };
        let clock = Clock::start(p.SYST);
        let cal = report::calibration(&clock);
        report::inputs();
        if let Err(e) = run_cases(&clock, &cal) {
            report::fail("case", e);
        }
        report::int("stack.size", u64::from(stack::size()));
        report::int("stack.high_water", u64::from(stack::high_water()));
        report::text("status", "ok");
        semihosting::process::exit(status::OK)
    }

    fn run_cases(clock: &Clock, cal: &Calibration) -> Result<(), CaseError> {
        let ratios = [1.0f32; 5];
        run_case("constant", clock, cal, &ratios, &setup::constant_case()?)?;
        run_case(
            "run_up",
            clock,
            cal,
            &ratios,
            &setup::run_up_case(setup::RUN_UP)?,
        )
    }

    /// One case: the timed loop integrates, takes the transmitted force at every
    /// sample, filters and averages it, and keeps the decimated series.
    fn run_case(
        name: &str,
        clock: &Clock,
        cal: &Calibration,
        ratios: &[f32; 5],
        case: &Case<f32>,
    ) -> Result<(), CaseError> {
        let m = setup::model(ratios, case)?;
        let mut stepper = setup::integrator::<f32>();
        let mut acc = BandLimitedMeanSquare::new(&case.window);
        let mut series = Series::new(setup::SERIES_EVERY);
        let t0 = clock.now();
        simulate_sampled(&m, &mut stepper, &case.window, |t, y| {
            let f = m.output(t, y);
            acc.push(t, f);
            series.push(f);
        })?;
        let insns = cal.insns(clock.now() - t0);
        let steps = stepper.stats().steps;
        series.print(name);
        report::case_line(name, "objective", acc.mean_square());
        report::case_line(name, "peak", acc.peak());
        report::case_int(name, "samples", acc.count());
        report::case_int(name, "steps", steps);
        report::case_int(name, "insns", insns);
        report::case_int(name, "insns_per_step", insns / steps.max(1));
        Ok(())
    }
}
