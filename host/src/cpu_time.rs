//! The CPU time of the whole process (every thread, the rayon pool's too), for
//! the cost of a search stage: user plus system time from `/proc/self/stat`
//! (Linux; in clock ticks of `USER_HZ` = 100 per second, so 10 ms resolution).
//! Where that file cannot be read, the wall time stands in, and the clock says
//! so ([`CpuClock::is_wall`]). The CPU time of the calling thread alone
//! ([`thread_cpu_seconds`], from `/proc/thread-self/schedstat`, in ns) meters
//! one job among others running at the same time.

use serde::Serialize;
use std::time::Instant;

/// Clock ticks per second of `/proc/self/stat` (`USER_HZ`, fixed by the
/// kernel's interface on Linux).
const USER_HZ: f64 = 100.0;

/// User plus system CPU time of this process so far (s), if readable.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: the
    // fields counted here start after its closing parenthesis, at field 3.
    let rest = stat.get(stat.rfind(')')? + 1..)?;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| fields.get(k)?.parse::<u64>().ok();
    // utime is field 14, stime field 15.
    let (utime, stime) = (ticks(14 - 3)?, ticks(15 - 3)?);
    Some((utime + stime) as f64 / USER_HZ)
}

/// CPU time of the calling thread so far (s), if readable: the first field of
/// `/proc/thread-self/schedstat`, the time it has run on a CPU in ns.
pub fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns = stat.split_whitespace().next()?.parse::<u64>().ok()?;
    Some(ns as f64 * 1e-9)
}

/// A stopwatch of process CPU time.
#[derive(Debug, Clone, Copy)]
pub struct CpuClock {
    cpu: Option<f64>,
    wall: Instant,
}

impl CpuClock {
    /// Start now.
    pub fn start() -> Self {
        CpuClock {
            cpu: process_cpu_seconds(),
            wall: Instant::now(),
        }
    }

    /// Process CPU seconds since [`CpuClock::start`] (wall seconds when the CPU
    /// time cannot be read).
    pub fn seconds(&self) -> f64 {
        match (self.cpu, process_cpu_seconds()) {
            (Some(a), Some(b)) => (b - a).max(0.0),
            _ => self.wall.elapsed().as_secs_f64(),
        }
    }

    /// The CPU time could not be read: [`CpuClock::seconds`] is wall time.
    pub fn is_wall(&self) -> bool {
        self.cpu.is_none()
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn cpu_time_grows_with_work_and_never_falls() {
        let clock = CpuClock::start();
        let mut last = clock.seconds();
        assert!(last >= 0.0);
        let mut x = 0u64;
        let t = Instant::now();
        // Busy work until the clock moves (a tick is 10 ms of CPU), at most 10 s.
        while clock.seconds() <= 0.0 && t.elapsed().as_secs_f64() < 10.0 {
            for _ in 0..100_000 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
            }
            let now = clock.seconds();
            assert!(now >= last, "the clock went back");
            last = now;
        }
        std::hint::black_box(x);
        assert!(
            clock.seconds() > 0.0,
            "10 s of busy work showed no CPU time"
        );
    }

    #[test]
    fn thread_cpu_time_grows_with_this_threads_work_only() {
        let Some(a) = thread_cpu_seconds() else {
            return; // not Linux: nothing to check
        };
        // Busy work until this thread's clock shows 30 ms, at most 10 s of wall
        // time (a loaded machine gives the thread only part of the wall time).
        let t = Instant::now();
        let mut b = a;
        while b - a < 0.03 && t.elapsed().as_secs_f64() < 10.0 {
            std::hint::black_box(t.elapsed());
            b = thread_cpu_seconds().unwrap();
        }
        assert!(b - a >= 0.03, "10 s of busy work showed {} s", b - a);
        // A thread that sleeps uses (almost) none.
        std::thread::sleep(std::time::Duration::from_millis(50));
        let c = thread_cpu_seconds().unwrap();
        assert!(c - b < 0.02, "50 ms of sleep showed {} s", c - b);
    }
}

/// A run's estimated and measured cost, as the commands record it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorkFigures {
    /// The estimate the run was admitted with (CPU seconds).
    pub estimated_cpu_s: f64,
    /// The process's CPU time it took (s).
    pub cpu_s: f64,
}
