//! The valve controller in lock step with a plant on the host: each control
//! period the firmware reads the engine speed and the body's vertical
//! acceleration (two little-endian `f32`) from the host file `plant.out` and writes
//! the valve command (one byte, 0 or 1) to `plant.in`, both over semihosting. The
//! host makes the two files named pipes and runs its model beside QEMU; a read
//! blocks until the host has written, so the two advance together. The first
//! four bytes read are the number of periods (little-endian `u32`).
//!
//! The controller is the core's `SwitchController<f32>` with the schedule of
//! `hemopt_firmware_sim::switching`. Prints the periods run, the periods at which
//! the command changed, and the stack high-water mark.

#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod fw {
    use cortex_m_rt::entry;
    use hemopt_core::control::SwitchController;
    use hemopt_firmware_sim::report::{self, status};
    use hemopt_firmware_sim::{stack, switching};
    use semihosting::fs::File;
    use semihosting::io::{Read, Write};
    use semihosting::{print, println};

    hemopt_firmware_sim::handlers!();

    /// Largest number of command changes printed.
    const KEPT: usize = 64;

    #[entry]
    fn main() -> ! {
        report::text("program", "switch-loop");
        let Ok(mut from_host) = File::open(c"plant.out") else {
            report::fail_text("plant", "cannot open plant.out")
        };
        let Ok(mut to_host) = File::create(c"plant.in") else {
            report::fail_text("plant", "cannot open plant.in")
        };
        let Ok(mut ctl) = SwitchController::<f32>::new(&switching::SCHEDULE) else {
            report::fail_text("schedule", "invalid")
        };
        let mut word = [0u8; 4];
        if from_host.read_exact(&mut word).is_err() {
            report::fail_text("plant", "no period count")
        }
        let periods = u32::from_le_bytes(word);
        let mut kept = [(0u32, false); KEPT];
        let (mut n_kept, mut seen, mut last) = (0usize, 0u32, false);
        let mut buf = [0u8; 8];
        for k in 0..periods {
            if from_host.read_exact(&mut buf).is_err() {
                report::fail_text("plant", "short read")
            }
            let [a0, a1, a2, a3, b0, b1, b2, b3] = buf;
            let rpm = f32::from_le_bytes([a0, a1, a2, a3]);
            let accel = f32::from_le_bytes([b0, b1, b2, b3]);
            let open = ctl.step(rpm, accel) == 1.0;
            if to_host.write_all(&[u8::from(open)]).is_err() {
                report::fail_text("plant", "short write")
            }
            if open != last {
                if let Some(slot) = kept.get_mut(n_kept) {
                    *slot = (k, open);
                    n_kept += 1;
                }
                seen += 1;
                last = open;
            }
        }
        report::int("loop.periods", u64::from(periods));
        report::int("loop.changes_seen", u64::from(seen));
        print!("loop.changes=");
        for (i, (k, open)) in kept.iter().take(n_kept).enumerate() {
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
