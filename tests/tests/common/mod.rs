//! What the firmware and property tests share: the host configuration their
//! references run with.

use hemopt::config::{Config, Method};

/// The host configuration of the references: defaults, with the adaptive
/// Rosenbrock 2(3) at tight tolerances.
pub fn reference_config() -> Config {
    Config::default()
        .edited(|cfg| {
            cfg.integrator.method = Method::Rosenbrock23;
            cfg.integrator.rtol = 1e-7;
            cfg.integrator.atol_frac = 1e-7;
        })
        .expect("the reference configuration is valid")
}
