//! The integrators compared at the stiff end of the run-up (5000 rpm, the
//! decoupler against its end stop), in `f32` on the Cortex-M4F: instructions per
//! step of each, from the same state. Accuracy against the host reference is the
//! cross-check test's part (`docs/embedded.md` has both).
//!
//! - `ecu`: `hemopt_core::single::ecu_integrator` (fixed-step Rosenbrock 2(3)
//!   through model No. 3's structured solve; the mount loop's);
//! - `ros23_dense`: the same method through a dense 9×9 LU of the analytic
//!   Jacobian every step;
//! - `rodas4_dense`: fixed-step Rodas4 through the dense LU, at twice the step;
//! - `rk4`: `Rk4` at 0.5 µs, the largest step that is stable and accurate over
//!   the design box.

#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod fw {
    use cortex_m_rt::entry;
    use hemopt_core::objective::simulate_sampled;
    use hemopt_core::ode::{Integrator, Rk4, Rosenbrock, RosenbrockMethod};
    use hemopt_core::single::SingleMount;
    use hemopt_core::single::SINGLE_STATES;
    use hemopt_core::OdeError;
    use hemopt_firmware_sim::clock::Clock;
    use hemopt_firmware_sim::report::{self, status, Calibration};
    use hemopt_firmware_sim::setup::{self, CaseError};
    use hemopt_firmware_sim::stack;

    hemopt_firmware_sim::handlers!();

    type State = [f32; SINGLE_STATES];

    #[entry]
    fn main() -> ! {
        report::text("program", "integrators");
        let Some(p) = cortex_m::Peripherals::take() else {
            report::fail_text("peripherals", "taken twice")
        };
        let clock = Clock::start(p.SYST);
        let cal = report::calibration(&clock);
        if let Err(e) = benches(&clock, &cal) {
            report::fail("bench", e);
        }
        report::int("stack.size", u64::from(stack::size()));
        report::int("stack.high_water", u64::from(stack::high_water()));
        report::text("status", "ok");
        semihosting::process::exit(status::OK)
    }

    fn benches(clock: &Clock, cal: &Calibration) -> Result<(), CaseError> {
        let ratios = [1.0f32; 5];
        let case = setup::run_up_case::<f32>(setup::RUN_UP)?;
        let m = setup::model(&ratios, &case)?;
        // The stiff state: the end of the run-up on the ECU path.
        let y0 = simulate_sampled(&m, &mut setup::integrator(), &case.window, |_, _| {})?;
        let t0 = case.window.t_end();
        let h = setup::step_s() as f32;
        let dt = 1.0 / case.window.sample_rate_hz();
        run(
            clock,
            cal,
            "ecu",
            &m,
            setup::integrator,
            (t0, 20.0 * dt),
            y0,
            h,
        );
        let dense = |method, h| move || Rosenbrock::<f32, SINGLE_STATES>::fixed(method, h);
        let ros23 = dense(RosenbrockMethod::Ros23, h);
        run(clock, cal, "ros23_dense", &m, ros23, (t0, 10.0 * dt), y0, h);
        let rodas4 = dense(RosenbrockMethod::Rodas4, 2.0 * h);
        run(
            clock,
            cal,
            "rodas4_dense",
            &m,
            rodas4,
            (t0, 10.0 * dt),
            y0,
            2.0 * h,
        );
        run(
            clock,
            cal,
            "rk4",
            &m,
            || Rk4::new(5e-7),
            (t0, 2.0 * dt),
            y0,
            5e-7,
        );
        Ok(())
    }

    /// One bench: the integrator `make` builds (here, so that one integrator at a
    /// time is on the stack) from `(t0, y0)` over `span`.
    #[allow(clippy::too_many_arguments)]
    fn run<I: Integrator<f32, SINGLE_STATES, SingleMount<f32>>>(
        clock: &Clock,
        cal: &Calibration,
        name: &str,
        sys: &SingleMount<f32>,
        make: impl FnOnce() -> I,
        (t0, span): (f32, f32),
        y0: State,
        h: f32,
    ) {
        let mut integ = make();
        let (mut t, mut y) = (t0, y0);
        let c0 = clock.now();
        let r = integ.advance(sys, &mut t, &mut y, t0 + span);
        let ticks = clock.now() - c0;
        line(cal, name, h, integ.stats().steps, ticks, &r);
    }

    fn line(
        cal: &Calibration,
        name: &str,
        h: f32,
        steps: u64,
        ticks: u64,
        r: &Result<(), OdeError>,
    ) {
        report::real(&bench_key(name, "step_s"), h);
        report::int(&bench_key(name, "steps"), steps);
        report::int(
            &bench_key(name, "insns_per_step"),
            cal.insns(ticks) / steps.max(1),
        );
        report::int(&bench_key(name, "finite"), u64::from(r.is_ok()));
    }

    /// `bench.<name>.<what>` in a fixed buffer.
    fn bench_key(name: &str, what: &str) -> report::Key {
        report::Key::new(&["bench.", name, ".", what])
    }
}
