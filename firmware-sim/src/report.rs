//! Machine-readable output lines and the fault handlers shared by the programs.
//!
//! Every line is `key=value`. Real numbers are printed as a decimal and the exact
//! IEEE bits, `1.234e2/0x42f6e979`, so that a checker compares them bit for bit;
//! lists separate their items with spaces.

use core::fmt::Display;

use semihosting::{print, println};

use hemopt_core::OdeError;

use crate::clock::Clock;
use crate::setup::{self, CaseError};

/// Exit statuses of the programs.
pub mod status {
    /// Every step ran.
    pub const OK: i32 = 0;
    /// A model or integrator error (the line `error=` names it).
    pub const FAILED: i32 = 2;
    /// A hard fault.
    pub const HARD_FAULT: i32 = 3;
    /// An unexpected exception or interrupt.
    pub const EXCEPTION: i32 = 4;
}

/// `1.234000e2/0x42f6e979`: seven significant digits and the exact bits. The
/// decimal is for a reader and is found in `f32` arithmetic (each scaling by ten
/// rounds, so the last digit may be off by a few units); a checker compares the
/// bits. Written here rather than with `{:e}`, whose exact decimal conversion
/// would more than double the program's code, and in `f32` so that the program
/// links no software double-precision arithmetic.
struct Bits(f32);

impl Display for Bits {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let x = self.0;
        let bits = x.to_bits();
        if x == 0.0 || !x.is_finite() {
            let name = if x == 0.0 {
                "0"
            } else if x.is_nan() {
                "nan"
            } else {
                "inf"
            };
            let sign = if bits >> 31 == 1 && !x.is_nan() {
                "-"
            } else {
                ""
            };
            return write!(f, "{sign}{name}/0x{bits:08x}");
        }
        let sign = if x < 0.0 { "-" } else { "" };
        let mut d = if x < 0.0 { -x } else { x };
        let mut e: i32 = 0;
        // Subnormals first brought into the normal range, where 1/10 scalings
        // stay exact to half an ulp each.
        while d < 1e-30 {
            d *= 1e10;
            e -= 10;
        }
        while d >= 10.0 {
            d /= 10.0;
            e += 1;
        }
        while d < 1.0 {
            d *= 10.0;
            e -= 1;
        }
        let mut digits = (d * 1e6 + 0.5) as u32;
        if digits >= 10_000_000 {
            digits /= 10;
            e += 1;
        }
        write!(
            f,
            "{sign}{}.{:06}e{e}/0x{bits:08x}",
            digits / 1_000_000,
            digits % 1_000_000
        )
    }
}

/// Print `key=<real>`.
pub fn real(key: &str, x: f32) {
    println!("{key}={}", Bits(x));
}

/// Print `key=<real> <real> …`.
pub fn reals(key: &str, xs: &[f32]) {
    print!("{key}=");
    for (i, x) in xs.iter().enumerate() {
        let sep = if i == 0 { "" } else { " " };
        print!("{sep}{}", Bits(*x));
    }
    println!();
}

/// Print `key=<integer>`.
pub fn int(key: &str, n: u64) {
    println!("{key}={n}");
}

/// Print `key=<text>`.
pub fn text(key: &str, s: &str) {
    println!("{key}={s}");
}

/// Print `<case>.<key>=<real>`.
pub fn case_line(case: &str, key: &str, x: f32) {
    println!("{case}.{key}={}", Bits(x));
}

/// Print `<case>.<key>=<integer>`.
pub fn case_int(case: &str, key: &str, n: u64) {
    println!("{case}.{key}={n}");
}

/// Print `error.<what>=<description>` and exit with [`status::FAILED`]. Numbers
/// in the description are the f32 renderings of the error's values.
pub fn fail(what: &str, e: CaseError) -> ! {
    print!("error.{what}=");
    match e {
        CaseError::Param(p) => println!(
            "parameter {} = {} allowed {} .. {}",
            p.field,
            Bits(p.value as f32),
            Bits(p.min as f32),
            Bits(p.max as f32)
        ),
        CaseError::Ode(o) => match o {
            OdeError::NonFinite { t, index } => {
                println!("non-finite state {index} at t = {}", Bits(t as f32))
            }
            OdeError::SingularMatrix { t } => {
                println!("singular iteration matrix at t = {}", Bits(t as f32))
            }
            OdeError::StepSizeTooSmall { t, .. } => {
                println!("step size too small at t = {}", Bits(t as f32))
            }
            OdeError::StepBudgetExhausted { t, .. } => {
                println!("step budget spent at t = {}", Bits(t as f32))
            }
            _ => println!("invalid integration span"),
        },
    }
    semihosting::process::exit(status::FAILED)
}

/// Print `error.<what>=<message>` and exit with [`status::FAILED`].
pub fn fail_text(what: &str, message: &str) -> ! {
    println!("error.{what}={message}");
    semihosting::process::exit(status::FAILED)
}

/// Print the inputs both programs share, in the order of `setup`.
pub fn inputs() {
    let f = setup::forcing::<f32>();
    real("input.mass_kg", setup::MASS_KG as f32);
    reals("input.forcing", &[f.a1, f.a2, f.a3, f.a4]);
    real("input.sample_rate_hz", setup::SAMPLE_RATE_HZ as f32);
    real("input.cutoff_hz", setup::CUTOFF_HZ as f32);
    int("input.steps_per_sample", u64::from(setup::STEPS_PER_SAMPLE));
    real("input.step_s", setup::step_s() as f32);
    let (rpm, t0, t1) = setup::CONSTANT;
    reals("input.constant", &[rpm as f32, t0 as f32, t1 as f32]);
    let (a, b, c, d) = setup::RUN_UP;
    reals("input.run_up", &[a as f32, b as f32, c as f32, d as f32]);
    let (a, b, c, d) = setup::TUNING_RUN_UP;
    reals(
        "input.tuning_run_up",
        &[a as f32, b as f32, c as f32, d as f32],
    );
    int("input.tuning_budget", setup::TUNING_BUDGET);
    int("input.tuning_seed", setup::TUNING_SEED);
    let raw = hemopt_core::hem::HemRaw::<f32>::baseline();
    reals("input.hem", &raw.values());
}

/// SysTick ticks against instructions, from a loop of known length.
pub struct Calibration {
    ticks: u64,
    insns: u64,
}

impl Calibration {
    /// Instructions in `ticks` SysTick ticks.
    pub fn insns(&self, ticks: u64) -> u64 {
        ticks * self.insns / self.ticks.max(1)
    }
}

/// Measure and print the calibration.
pub fn calibration(clock: &Clock) -> Calibration {
    let (ticks, insns) = clock.calibrate(1_000_000);
    int("calibration.ticks", ticks);
    int("calibration.insns", insns);
    Calibration { ticks, insns }
}

/// Largest number of values a [`Series`] keeps.
pub const SERIES_CAPACITY: usize = 128;

/// Keeps every `every`-th value of a signal (up to [`SERIES_CAPACITY`]) and
/// prints them afterwards as `<name>.series=<real> <real> …`, so that printing does
/// not run inside a timed loop.
pub struct Series {
    every: u64,
    k: u64,
    len: usize,
    values: [f32; SERIES_CAPACITY],
}

impl Series {
    /// Keep every `every`-th value (`every` ≥ 1), starting with the first.
    pub fn new(every: u64) -> Self {
        Series {
            every: every.max(1),
            k: 0,
            len: 0,
            values: [0.0; SERIES_CAPACITY],
        }
    }
    /// Take the next sample.
    pub fn push(&mut self, x: f32) {
        if self.k.is_multiple_of(self.every) {
            if let Some(slot) = self.values.get_mut(self.len) {
                *slot = x;
                self.len += 1;
            }
        }
        self.k += 1;
    }
    /// Print `<name>.series_every=…` and `<name>.series=…`.
    pub fn print(&self, name: &str) {
        int_line(name, "series_every", self.every);
        let kept = self.values.get(..self.len).unwrap_or(&[]);
        print!("{name}.series=");
        for (i, x) in kept.iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            print!("{sep}{}", Bits(*x));
        }
        println!();
    }
}

fn int_line(case: &str, key: &str, n: u64) {
    println!("{case}.{key}={n}");
}

/// The exception handlers every program needs: SysTick counts clock wraps; a hard
/// fault or an unexpected exception prints a line and exits non-zero
/// (cortex-m-rt's defaults would loop for ever).
#[macro_export]
macro_rules! handlers {
    () => {
        #[cortex_m_rt::exception]
        fn SysTick() {
            $crate::clock::on_wrap();
        }

        #[cortex_m_rt::exception]
        unsafe fn HardFault(frame: &cortex_m_rt::ExceptionFrame) -> ! {
            semihosting::println!("fault=hard pc=0x{:08x} lr=0x{:08x}", frame.pc(), frame.lr());
            semihosting::process::exit($crate::report::status::HARD_FAULT)
        }

        #[cortex_m_rt::exception]
        unsafe fn DefaultHandler(irqn: i16) {
            semihosting::println!("fault=exception irqn={}", irqn);
            semihosting::process::exit($crate::report::status::EXCEPTION)
        }
    };
}

/// Capacity of a [`Key`] (bytes).
pub const KEY_CAPACITY: usize = 64;

/// A line key assembled from parts in a fixed buffer (cut at [`KEY_CAPACITY`]).
pub struct Key {
    buf: [u8; KEY_CAPACITY],
    len: usize,
}

impl Key {
    /// The concatenation of `parts`.
    pub fn new(parts: &[&str]) -> Self {
        let mut k = Key {
            buf: [0; KEY_CAPACITY],
            len: 0,
        };
        for b in parts.iter().flat_map(|p| p.bytes()) {
            if let Some(slot) = k.buf.get_mut(k.len) {
                *slot = b;
                k.len += 1;
            }
        }
        k
    }
}

impl core::ops::Deref for Key {
    type Target = str;
    fn deref(&self) -> &str {
        let bytes = self.buf.get(..self.len).unwrap_or(&[]);
        core::str::from_utf8(bytes).unwrap_or("key")
    }
}
