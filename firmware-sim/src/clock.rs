//! Instruction counting through SysTick.
//!
//! SysTick runs from the core clock. Under QEMU with `-icount shift=0` one
//! instruction advances virtual time by exactly 1 ns, and the mps2-an386 core clock
//! is 25 MHz, so one SysTick tick is 40 instructions; [`Clock::calibrate`]
//! measures that ratio against a loop of known length instead of assuming it.
//! The 24-bit counter wraps every 2^24 ticks; the SysTick exception counts wraps.
//!
//! On real silicon the same ticks are core cycles, not instructions.

use core::sync::atomic::{AtomicU32, Ordering};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;

/// SysTick reload value: the full 24-bit range.
const RELOAD: u32 = 0x00FF_FFFF;

static WRAPS: AtomicU32 = AtomicU32::new(0);

/// Count one wrap of the counter (called from the SysTick exception).
pub fn on_wrap() {
    WRAPS.fetch_add(1, Ordering::Relaxed);
}

/// A free-running tick counter.
pub struct Clock {
    _syst: SYST,
}

impl Clock {
    /// Start SysTick from the core clock, with its exception counting wraps.
    pub fn start(mut syst: SYST) -> Self {
        syst.disable_counter();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
        // The counter reads 0 until its first reload.
        while SYST::get_current() == 0 {}
        Clock { _syst: syst }
    }

    /// Ticks since [`Clock::start`].
    pub fn now(&self) -> u64 {
        loop {
            let w0 = WRAPS.load(Ordering::Relaxed);
            let cur = SYST::get_current();
            let w1 = WRAPS.load(Ordering::Relaxed);
            if w0 == w1 {
                return u64::from(w0) * (u64::from(RELOAD) + 1) + u64::from(RELOAD - cur);
            }
        }
    }

    /// Ticks taken by a loop of `2·(n + 1)` instructions (`n + 1` iterations of
    /// `subs; bne`), returned with that instruction count.
    pub fn calibrate(&self, n: u32) -> (u64, u64) {
        let t0 = self.now();
        cortex_m::asm::delay(n);
        let t1 = self.now();
        (t1 - t0, 2 * (u64::from(n) + 1))
    }
}
