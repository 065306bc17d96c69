//! Proof that the core's `defmt::Format` derives link into firmware: logs the
//! baseline design and a DTS configuration through `defmt-semihosting`. Built, not
//! run by the checks (its output is defmt's binary encoding, for a defmt decoder).

#![cfg_attr(target_os = "none", no_std, no_main)]

#[cfg(not(target_os = "none"))]
fn main() {}

#[cfg(target_os = "none")]
mod fw {
    use cortex_m_rt::entry;
    use defmt_semihosting as _;
    use hemopt_core::hem::DesignRatios;
    use hemopt_firmware_sim::{setup, tuning};

    hemopt_firmware_sim::handlers!();

    #[entry]
    fn main() -> ! {
        let ratios = DesignRatios::<f32>::baseline();
        defmt::info!("baseline design {}", ratios);
        defmt::info!("forcing {}", setup::forcing::<f32>());
        defmt::info!("dts {}", tuning::config::<f32>(setup::TUNING_BUDGET));
        semihosting::process::exit(0)
    }
}
