//! Damped modes of the linearized models against what is known without them: with
//! the fluid and every damper taken out, they are the undamped modes of the
//! symmetric eigenproblem (another algorithm: Cholesky and Jacobi rotations on
//! `K φ = ω² M φ`); with them in, they are the eigenvalues of a Jacobian made
//! by finite differences of the right-hand side; the passive model has no
//! growing mode; the energy shares are shares; the body's and wheels' modes are
//! those of a ride model assembled here from the configuration.

#![allow(clippy::unwrap_used, clippy::panic, clippy::needless_range_loop)]

use hemopt::config::{Config, DecouplerKind};
use hemopt::models::{build, ModelKind};
use hemopt::modes::damped::{damped_modes, Linearization};
use hemopt::modes::{modes, FluidTreatment};
use hemopt::scenario::Scenario;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::DesignRatios;
use hemopt_core::ode::System;
use nalgebra::DMatrix;

/// The fluid off and every damper zero: a conservative mechanical system.
fn undamped(cfg: Config) -> Config {
    cfg.edited(|cfg| {
        for m in cfg.vehicle.powertrain.mounts.iter_mut() {
            m.hydraulic = false;
            m.damping_n_s_per_m = [0.0; 3];
        }
        cfg.vehicle.suspension.front.damper_n_s_per_m = 0.0;
        cfg.vehicle.suspension.rear.damper_n_s_per_m = 0.0;
    })
    .unwrap()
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

/// The Jacobian of `model` at rest by central differences of its right-hand
/// side (not the analytic Jacobian the modes are computed from), balanced by
/// `scale`, every state kept.
fn finite_difference_jacobian<M: System<f64, N>, const N: usize>(
    model: &M,
    scale: &[f64; N],
) -> DMatrix<f64> {
    let mut a = DMatrix::<f64>::zeros(N, N);
    for j in 0..N {
        // Small against the state's scale: the turbulent terms `R'|Q|Q`, of
        // zero slope at rest, add `R'·h` to a difference.
        let h = 1e-7 * scale[j];
        let (mut up, mut down) = ([0.0; N], [0.0; N]);
        up[j] = h;
        down[j] = -h;
        let (mut fu, mut fd) = ([0.0; N], [0.0; N]);
        model.rhs(0.0, &up, &mut fu);
        model.rhs(0.0, &down, &mut fd);
        for i in 0..N {
            a[(i, j)] = (fu[i] - fd[i]) / (2.0 * h) * scale[j] / scale[i];
        }
    }
    a
}

/// `(f_n, ζ)` of every oscillating eigenvalue of `a` within the modes' band.
fn oscillating(a: DMatrix<f64>) -> Vec<(f64, f64)> {
    let band = hemopt::modes::damped::MIN_FREQUENCY_HZ..=hemopt::modes::damped::MAX_FREQUENCY_HZ;
    let mut out: Vec<(f64, f64)> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im > 1e-9 * l.norm())
        .map(|l| (l.norm() / (2.0 * std::f64::consts::PI), -l.re / l.norm()))
        .filter(|(f, _)| band.contains(f))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

#[test]
fn the_damped_modes_are_the_eigenvalues_of_the_finite_difference_jacobian() {
    for lin in Linearization::BOTH {
        let cfg = Config::default()
            .edited(|cfg| {
                cfg.hem.decoupler = match lin {
                    Linearization::DecouplerLocked => DecouplerKind::Locked,
                    Linearization::DecouplerFree => DecouplerKind::Free,
                }
            })
            .unwrap();
        let profile = SpeedProfile::constant(cfg.run_up.rpm_start).unwrap();
        let scenario = Scenario::driven(&cfg, profile, 1.0).unwrap();
        let d = DesignRatios::baseline();
        let pt = build::powertrain_model(&cfg, &d, &scenario, None).unwrap();
        let full = build::full_model(&cfg, &d, &scenario).unwrap();
        for (kind, reference) in [
            (
                ModelKind::Powertrain,
                oscillating(finite_difference_jacobian(&pt, &pt.atol(1e-3, 1.0))),
            ),
            (
                ModelKind::Full,
                oscillating(finite_difference_jacobian(&full, &full.atol(1e-3, 1.0))),
            ),
        ] {
            let modes = damped_modes(&cfg, kind, &d, lin).unwrap();
            assert_eq!(
                modes.len(),
                reference.len(),
                "{kind:?} {lin:?}: {reference:?}"
            );
            let worst =
                modes
                    .iter()
                    .zip(&reference)
                    .fold((0.0f64, 0.0f64), |(wf, wz), (m, (f, z))| {
                        (
                            wf.max((m.frequency_hz - f).abs() / f),
                            wz.max((m.damping_ratio - z).abs()),
                        )
                    });
            eprintln!(
                "{kind:?} {lin:?}: {} modes, largest differences: f_n {:.1e} (relative), ζ {:.1e}",
                modes.len(),
                worst.0,
                worst.1
            );
            for (m, (f, z)) in modes.iter().zip(&reference) {
                assert!(
                    (m.frequency_hz - f).abs() < 1e-7 * f && (m.damping_ratio - z).abs() < 1e-7,
                    "{kind:?} {lin:?}: {} Hz ζ {} against {f} Hz ζ {z}",
                    m.frequency_hz,
                    m.damping_ratio
                );
            }
        }
    }
}

/// The ride model of the body on its four wheels with the engine rigid in it
/// (7 DOF: heave, roll, pitch about the body's CG, four wheel hops), assembled
/// here from the configuration alone in the NVHteam frame: `(f_n, ζ)` of its
/// modes.
fn ride_model(cfg: &Config) -> Vec<(f64, f64)> {
    let v = &cfg.vehicle;
    let (me, r, ie) = (
        v.powertrain.mass_kg,
        v.body.engine_cg_m,
        v.powertrain.inertia_kg_m2,
    );
    let n = 7;
    let mut m = DMatrix::<f64>::zeros(n, n);
    m[(0, 0)] = v.body.mass_kg;
    m[(1, 1)] = v.body.roll_inertia_kg_m2;
    m[(2, 2)] = v.body.pitch_inertia_kg_m2;
    // The engine's CG moves with the body by (ż, θ̇x, θ̇y) through the columns
    // e_z, e_x × r, e_y × r; its own inertia turns with the body.
    let cols = [[0.0, 0.0, 1.0], [0.0, -r[2], r[1]], [r[2], 0.0, -r[0]]];
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] += me * (0..3).map(|k| cols[i][k] * cols[j][k]).sum::<f64>();
        }
    }
    for (i, j) in [(1, 1), (1, 2), (2, 1), (2, 2)] {
        m[(i, j)] += ie[i - 1][j - 1];
    }
    let (mut k, mut c) = (DMatrix::<f64>::zeros(n, n), DMatrix::<f64>::zeros(n, n));
    for (w, s) in v.suspension.wheels().iter().enumerate() {
        m[(3 + w, 3 + w)] = s.unsprung_mass;
        // Suspension stroke z + θx y − θy x − z_w at the wheel (x, y).
        let mut a = [0.0; 7];
        a[0] = 1.0;
        a[1] = s.y_m;
        a[2] = -s.x_m;
        a[3 + w] = -1.0;
        for i in 0..n {
            for j in 0..n {
                k[(i, j)] += s.spring * a[i] * a[j];
                c[(i, j)] += s.damper * a[i] * a[j];
            }
        }
        k[(3 + w, 3 + w)] += s.tyre;
    }
    let minv = m.try_inverse().unwrap();
    let (mk, mc) = (-&minv * k, -&minv * c);
    let a = DMatrix::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => mk[(i - n, j)],
        (false, false) => mc[(i - n, j - n)],
    });
    oscillating(a)
}

/// Model No. 1's modes that are mostly the body's and the wheels' motion.
fn ride_modes(cfg: &Config) -> Vec<(f64, f64)> {
    damped_modes(
        cfg,
        ModelKind::Full,
        &DesignRatios::baseline(),
        Linearization::DecouplerLocked,
    )
    .unwrap()
    .iter()
    .filter(|m| {
        let ride: f64 = m
            .kinetic_shares
            .iter()
            .filter(|(n, _)| n.starts_with("body") || n.starts_with("wheel"))
            .map(|(_, s)| s)
            .sum();
        ride > 0.5
    })
    .map(|m| (m.frequency_hz, m.damping_ratio))
    .collect()
}

/// The body's and wheels' heavy damping (ζ ≈ 45 % heave, 75–78 % roll and
/// pitch, 71–74 % front wheel hop in model No. 1) is the suspension dampers'
/// of the configuration (3200 and 1700 N·s/m): a ride model built here from
/// the same data with the engine rigid in the body gives the same modes
/// (within 3 % in frequency and 3 points in ζ), with the dampers at zero they
/// have none, and with dampers of a typical car (1290 and 1620 N·s/m) both
/// give the typical 20–45 %.
#[test]
fn the_body_and_wheel_damping_is_the_suspension_dampers() {
    let typical = Config::default()
        .edited(|c| {
            c.vehicle.suspension.front.damper_n_s_per_m = 1290.0;
            c.vehicle.suspension.rear.damper_n_s_per_m = 1620.0;
        })
        .unwrap();
    for cfg in [Config::default(), typical.clone()] {
        let (hemopt, ride) = (ride_modes(&cfg), ride_model(&cfg));
        assert_eq!(hemopt.len(), 7, "{hemopt:?}");
        assert_eq!(ride.len(), 7, "{ride:?}");
        for ((f, z), (fr, zr)) in hemopt.iter().zip(&ride) {
            assert!(
                (f - fr).abs() < 0.03 * fr && (z - zr).abs() < 0.03,
                "{f} Hz ζ {z} against the ride model's {fr} Hz ζ {zr}: {hemopt:?} {ride:?}"
            );
        }
    }
    let defaults = ride_modes(&Config::default());
    assert!(defaults[1].1 > 0.7 && defaults[2].1 > 0.7, "{defaults:?}");
    assert!(ride_modes(&typical)
        .iter()
        .all(|&(_, z)| (0.2..0.45).contains(&z)));
    let none = Config::default()
        .edited(|c| {
            c.vehicle.suspension.front.damper_n_s_per_m = 0.0;
            c.vehicle.suspension.rear.damper_n_s_per_m = 0.0;
        })
        .unwrap();
    let undamped = ride_modes(&none);
    assert_eq!(undamped.len(), 7, "{undamped:?}");
    assert!(undamped.iter().all(|&(_, z)| z < 1e-3), "{undamped:?}");
}
