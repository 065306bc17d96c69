//! Damped modes of the linearized models against what is known without them: with
//! the fluid and every damper taken out, they are the undamped modes of the
//! symmetric eigenproblem (another algorithm: Cholesky and Jacobi rotations on
//! `K φ = ω² M φ`); with them in, the passive model has no growing mode; the
//! energy shares are shares.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::config::Config;
use hemopt::models::ModelKind;
use hemopt::modes::damped::{damped_modes, Linearization};
use hemopt::modes::{modes, FluidTreatment};
use hemopt_core::hem::DesignRatios;

/// The fluid off and every damper zero: a conservative mechanical system.
fn undamped(mut cfg: Config) -> Config {
    for m in cfg.vehicle.powertrain.mounts.iter_mut() {
        m.hydraulic = false;
        m.damping_n_s_per_m = [0.0; 3];
    }
    cfg.vehicle.suspension.front.damper_n_s_per_m = 0.0;
    cfg.vehicle.suspension.rear.damper_n_s_per_m = 0.0;
    cfg
}

#[test]
fn without_fluid_and_dampers_the_damped_modes_are_the_undamped_ones() {
    let cfg = undamped(Config::default());
    let hem = cfg.hem.params().unwrap();
    for kind in [ModelKind::Powertrain, ModelKind::Full] {
        let reference = modes(kind, &cfg.vehicle, &hem, FluidTreatment::RubberOnly).unwrap();
        for lin in Linearization::BOTH {
            let d = damped_modes(&cfg, kind, &DesignRatios::baseline(), lin).unwrap();
            assert_eq!(d.len(), reference.len(), "{kind:?} {lin:?}: {d:#?}");
            for (m, r) in d.iter().zip(&reference) {
                let rel = (m.frequency_hz - r.frequency_hz).abs() / r.frequency_hz;
                assert!(
                    rel < 1e-9,
                    "{kind:?}: {} vs {} Hz",
                    m.frequency_hz,
                    r.frequency_hz
                );
                assert!(
                    m.damping_ratio.abs() < 1e-9,
                    "{kind:?}: ζ = {}",
                    m.damping_ratio
                );
                assert_eq!(m.fluid_energy_share, 0.0);
            }
        }
    }
}

#[test]
fn the_passive_model_has_no_growing_mode_and_its_shares_add_up() {
    let cfg = Config::default();
    for kind in [ModelKind::Powertrain, ModelKind::Full] {
        for lin in Linearization::BOTH {
            let d = damped_modes(&cfg, kind, &DesignRatios::baseline(), lin).unwrap();
            assert!(!d.is_empty());
            for m in &d {
                assert!(
                    m.damping_ratio > 0.0 && m.damping_ratio < 1.0,
                    "{kind:?} {lin:?}: {} Hz, ζ = {}",
                    m.frequency_hz,
                    m.damping_ratio
                );
                assert!(m.damped_frequency_hz <= m.frequency_hz * (1.0 + 1e-12));
                assert!((0.0..=1.0).contains(&m.fluid_energy_share));
                let kin: f64 = m.kinetic_shares.iter().map(|(_, s)| s).sum();
                assert!(
                    (kin - 1.0).abs() < 1e-9,
                    "{kind:?}: kinetic shares sum to {kin}"
                );
                let fl: f64 = m.fluid_shares.iter().map(|(_, s)| s).sum();
                assert!(
                    (fl - 1.0).abs() < 1e-9,
                    "{kind:?}: fluid shares sum to {fl}"
                );
            }
        }
        // The free decoupler's fluid modes: the disc's resonance with C_1 (the
        // baseline's estimate puts it near 157 Hz), one per mount.
        let free = damped_modes(
            &cfg,
            kind,
            &DesignRatios::baseline(),
            Linearization::DecouplerFree,
        )
        .unwrap();
        let disc = free
            .iter()
            .filter(|m| m.fluid_energy_share > 0.9 && (100.0..250.0).contains(&m.frequency_hz))
            .count();
        assert_eq!(disc, 3, "{kind:?}: {free:#?}");
    }
}
