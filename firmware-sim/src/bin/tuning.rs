//! On-board tuning: Directed Tabu Search (`hemopt_core::dts`, const capacities,
//! `f32`) over the five design ratios of model No. 3, each design evaluated on the
//! shortened run-up with the ECU integrator. Prints the inputs, the size of the
//! search state, the best ratios, their objective, the evaluation count, the
//! baseline's objective, and the stack high-water mark.

#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod fw {
    use cortex_m_rt::entry;
    use hemopt_firmware_sim::clock::Clock;
    use hemopt_firmware_sim::report::{self, status};
    use hemopt_firmware_sim::setup::{self, CaseError};
    use hemopt_firmware_sim::{stack, tuning};

    hemopt_firmware_sim::handlers!();

    #[entry]
    fn main() -> ! {
        report::text("program", "tuning");
        let Some(p) = cortex_m::Peripherals::take() else {
            report::fail_text("peripherals", "taken twice")
        };
        let clock = Clock::start(p.SYST);
        let cal = report::calibration(&clock);
        report::inputs();
        report::int("dts.state_bytes", tuning::state_bytes() as u64);
        let case = match setup::run_up_case::<f32>(setup::TUNING_RUN_UP) {
            Ok(c) => c,
            Err(e) => report::fail("case", CaseError::Param(e)),
        };
        let baseline = match setup::objective(&[1.0f32; 5], &case) {
            Ok(j) => j,
            Err(e) => report::fail("baseline", e),
        };
        report::real("tuning.baseline_objective", baseline);
        let t0 = clock.now();
        let tuned = tuning::tune(
            |x: &[f32; 5]| setup::objective(x, &case).ok(),
            setup::TUNING_BUDGET,
            setup::TUNING_SEED,
        );
        let insns = cal.insns(clock.now() - t0);
        let tuned = match tuned {
            Ok(t) => t,
            Err(e) => report::fail("dts", CaseError::Param(e)),
        };
        report::reals("tuning.ratios", &tuned.ratios);
        report::real("tuning.objective", tuned.objective);
        report::int("tuning.evaluations", tuned.evaluations);
        report::int("tuning.failures", tuned.failures);
        report::text("tuning.termination", tuned.termination.as_str());
        report::int("tuning.insns", insns);
        report::int("stack.size", u64::from(stack::size()));
        report::int("stack.high_water", u64::from(stack::high_water()));
        report::text("status", "ok");
        semihosting::process::exit(status::OK)
    }
}
