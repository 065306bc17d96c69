//! The CPU time of one second of Co-Simulation: a 1 mm, 50 Hz sine in `x`
//! (`v = ẋ`; `x` and `v` with their first two derivatives given at each
//! communication point), from the fluid at rest, at 64, 128 and 256 communication steps a
//! cycle, through the FMU's instance (what `fmi2DoStep` runs, without an
//! importer's overhead). The figures are in `docs/fmu.md`.
//!
//! ```sh
//! cargo run --release -p hemopt-fmu --example cosim_second
//! ```

use hemopt_core::hem::{HemParams, HemRaw};
use hemopt_fmu::instance::{Instance, Kind};
use hemopt_fmu::values::Values;
use hemopt_fmu::vars::{VR_FORCES, VR_V, VR_X};

/// CPU time of this thread so far (s), from `/proc/thread-self/schedstat`
/// (nanoseconds on the CPU).
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn main() -> Result<(), String> {
    let hem = HemParams::new(HemRaw::baseline()).map_err(|e| e.to_string())?;
    let (f, a) = (50.0_f64, 1e-3);
    let w = 2.0 * std::f64::consts::PI * f;
    println!("one Co-Simulation second, 1 mm at 50 Hz, Rodas4 at cs_rtol 1e-6, cs_atol 1e-7");
    for n in [64usize, 128, 256] {
        let mut best = f64::INFINITY;
        let mut force = 0.0;
        for _ in 0..5 {
            let mut i = Instance::new(Kind::CoSimulation, Values::with_default_solver(hem));
            let t0 = cpu_s();
            i.enter_initialization().map_err(|e| e.0)?;
            i.exit_initialization().map_err(|e| e.0)?;
            let h = 1.0 / (f * n as f64);
            for k in 0..(f as usize * n) {
                let t = k as f64 * h;
                let (s, c) = (w * t).sin_cos();
                i.set_reals(&[VR_X, VR_V], &[a * s, a * w * c])
                    .map_err(|e| e.0)?;
                i.set_input_derivative(VR_X, 1, a * w * c)
                    .map_err(|e| e.0)?;
                i.set_input_derivative(VR_X, 2, -a * w * w * s)
                    .map_err(|e| e.0)?;
                i.set_input_derivative(VR_V, 1, -a * w * w * s)
                    .map_err(|e| e.0)?;
                i.set_input_derivative(VR_V, 2, -a * w * w * w * c)
                    .map_err(|e| e.0)?;
                i.do_step(t, h).map_err(|e| e.0)?;
                force = i.get_real(VR_FORCES).map_err(|e| e.0)?;
            }
            best = best.min(cpu_s() - t0);
        }
        println!(
            "  {n:>3} steps a cycle ({:>5} fmi2DoStep): {:.1} ms CPU (best of 5); F_T at 1 s {force:.3} N",
            f as usize * n,
            best * 1e3
        );
    }
    Ok(())
}
