//! The road under model No. 1 (`hemopt::road`): the ISO 8608 profile against its
//! class's PSD (its variance, its slope's variance and a periodogram, each from
//! samples of the profile, against the PSD's own integrals), the rear wheels on
//! the front wheels' track a wheelbase later, the seed, the coherence, the
//! obstacle's shape; and the vehicle on it: a zero road changes nothing, a slow
//! rise of the ground lifts the whole vehicle by as much, `∂f/∂t` is the road's.

#![allow(clippy::unwrap_used, clippy::panic, clippy::expect_used)]

use std::sync::Arc;

use hemopt::config::Config;
use hemopt::engine::{EngineCoefficients, EngineConfig};
use hemopt::models::{measure, run_samples, AnyIntegrator, ModelKind, X_REF};
use hemopt::road::iso8608::{psd, psd_integral, N_MAX_CYCLES_PER_M, N_MIN_CYCLES_PER_M};
use hemopt::road::{Road, RoadClass, RoadConfig, Side, WheelInput, WHEELS};
use hemopt::scenario::{Duty, Scenario};
use hemopt::vehicle::config::VehicleConfig;
use hemopt::vehicle::full::{FullVehicleModel, FULL_STATES, FULL_STATE_NAMES};
use hemopt::vehicle::VehicleSolve;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};
use hemopt_core::objective::Window;
use hemopt_core::objective::{BandLimitedMeanSquare, Model};
use hemopt_core::ode::System;

const WHEELBASE: f64 = 2.8;

fn road(cfg: &RoadConfig) -> Road {
    Road::new(cfg, WHEELBASE).unwrap()
}

/// A long class-C road (2 km at 100 km/h over 72 s), no taper.
fn long_road(class: RoadClass, seed: u64) -> Road {
    road(&RoadConfig {
        class,
        speed_kmh: 100.0,
        settle_s: 0.0,
        duration_s: 72.0,
        seed,
        ..RoadConfig::default()
    })
}

#[test]
fn the_profile_has_the_variance_and_slope_variance_of_its_class() {
    // Sampled every 1 cm over 2 km: the sample moments against the PSD's
    // integrals, ∫G dn and ∫(2πn)² G dn = (2π)² G_d(n0) n0² (n_max − n_min).
    let r = long_road(RoadClass::C, 7);
    let gd0 = RoadClass::C.gd_n0();
    let (a, b) = (N_MIN_CYCLES_PER_M, N_MAX_CYCLES_PER_M);
    let var = psd_integral(gd0, a, b);
    let slope_var = (2.0 * std::f64::consts::PI).powi(2) * gd0 * 0.01 * (b - a);
    for left in [true, false] {
        let (mut s2, mut d2, mut n) = (0.0, 0.0, 0.0);
        for k in 0..200_000 {
            let (z, dz) = r.profile(k as f64 * 0.01, left);
            s2 += z * z;
            d2 += dz * dz;
            n += 1.0;
        }
        // The variance lives in the longest waves (100 m), of which 2 km holds
        // 20: its estimate scatters by tens of per cent; the slope's, spread
        // over all the band, to a few.
        let (v, dv) = (s2 / n, d2 / n);
        assert!(
            (v / var - 1.0).abs() < 0.5,
            "variance {v:.3e} against {var:.3e}"
        );
        assert!(
            (dv / slope_var - 1.0).abs() < 0.05,
            "slope variance {dv:.4e} against {slope_var:.4e}"
        );
        // The sinusoids' own mean squares sum to the integral exactly.
        let t = &r.tracks().unwrap()[usize::from(!left)];
        assert!((t.variance() / var - 1.0).abs() < 1e-9);
    }
}

#[test]
fn the_periodogram_falls_as_n_to_the_minus_2_at_the_class_level() {
    // 4096 samples 5 cm apart (204.8 m); periodogram averaged over octaves from
    // 0.04 to 5.12 cycles/m; least-squares line through log power against log n.
    let r = long_road(RoadClass::A, 3);
    let (m, dx) = (4096usize, 0.05);
    let z: Vec<f64> = (0..m).map(|k| r.profile(k as f64 * dx, true).0).collect();
    let len = m as f64 * dx;
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let mut lo = 0.04;
    while lo < 5.0 {
        let hi = 2.0 * lo;
        let (k0, k1) = ((lo * len).ceil() as usize, (hi * len).floor() as usize);
        let mut p = 0.0;
        for k in k0..k1 {
            let w = 2.0 * std::f64::consts::PI * k as f64 / m as f64;
            let (mut re, mut im) = (0.0, 0.0);
            for (j, zj) in z.iter().enumerate() {
                let (s, c) = (w * j as f64).sin_cos();
                re += zj * c;
                im -= zj * s;
            }
            // One-sided PSD estimate: 2 |Z|² Δx / M
            p += 2.0 * (re * re + im * im) * dx / m as f64;
        }
        let g = p / (k1 - k0) as f64;
        let n_mid = (lo * hi).sqrt();
        xs.push(n_mid.ln());
        ys.push(g.ln());
        // Each octave within a factor 2 of the class's line.
        let expect = psd(RoadClass::A.gd_n0(), n_mid);
        assert!(
            (0.5..2.0).contains(&(g / expect)),
            "{n_mid:.3} cycles/m: {g:.3e} against {expect:.3e}"
        );
        lo = hi;
    }
    let nx = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / nx, ys.iter().sum::<f64>() / nx);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let slope = sxy / sxx;
    assert!((slope + 2.0).abs() < 0.15, "slope {slope}");
}

#[test]
fn the_table_reads_the_sum_of_sinusoids() {
    let r = long_road(RoadClass::B, 11);
    let t = &r.tracks().unwrap()[0];
    let rms = t.variance().sqrt();
    let slope_rms = {
        let s: f64 = t
            .components()
            .iter()
            .map(|c| 0.5 * (c.amp * c.k).powi(2))
            .sum();
        s.sqrt()
    };
    for k in 0..5000 {
        let x = 0.37 + k as f64 * 0.3337;
        let (z, dz) = t.at(x);
        let (ze, dze) = t.exact(x);
        assert!((z - ze).abs() < 1e-5 * rms, "x = {x}: {z} against {ze}");
        assert!(
            (dz - dze).abs() < 3e-3 * slope_rms,
            "x = {x}: {dz} against {dze}"
        );
    }
}

#[test]
fn the_rear_wheels_follow_the_front_ones_a_wheelbase_later() {
    let cfg = RoadConfig {
        class: RoadClass::D,
        speed_kmh: 45.0,
        obstacle: hemopt::road::ObstacleConfig {
            height_mm: 40.0,
            side: Side::Left,
            ..Default::default()
        },
        ..RoadConfig::default()
    };
    let r = road(&cfg);
    let delay = WHEELBASE / (45.0 / 3.6);
    assert!((r.delay_s() - delay).abs() < 1e-12);
    for k in 0..400 {
        let t = 0.013 * k as f64;
        let now = r.wheels(t);
        let later = r.wheels(t + delay);
        // front-left → rear-left, front-right → rear-right
        for (front, rear) in [(0, 1), (3, 2)] {
            assert!(
                (later[rear].0 - now[front].0).abs() <= 1e-12 * (1.0 + now[front].0.abs()),
                "t = {t}: {} against {}",
                later[rear].0,
                now[front].0
            );
            assert!((later[rear].1 - now[front].1).abs() <= 1e-9 * (1.0 + now[front].1.abs()));
        }
    }
}

#[test]
fn one_seed_gives_one_road_and_another_seed_another() {
    let cfg = RoadConfig::default();
    let (a, b) = (road(&cfg), road(&cfg));
    let c = road(&RoadConfig { seed: 2, ..cfg });
    let (mut same, mut differ) = (true, 0.0f64);
    for k in 0..1000 {
        let t = 1.0 + 0.004 * k as f64;
        same &= a.wheels(t) == b.wheels(t);
        differ = differ.max((a.wheels(t)[0].0 - c.wheels(t)[0].0).abs());
    }
    assert!(same);
    assert!(differ > 1e-4, "{differ}");
}

#[test]
fn coherence_1_is_one_track_and_0_5_correlates_the_tracks_by_half() {
    let base = RoadConfig {
        class: RoadClass::C,
        speed_kmh: 100.0,
        settle_s: 0.0,
        duration_s: 72.0,
        ..RoadConfig::default()
    };
    let one = road(&RoadConfig {
        coherence: 1.0,
        ..base
    });
    for k in 0..100 {
        let x = 3.1 * k as f64;
        assert_eq!(one.profile(x, true), one.profile(x, false));
    }
    // The slope's correlation (its variance spread over the whole band, so its
    // estimate is tight): the coherence itself.
    for c in [0.0, 0.5] {
        let r = road(&RoadConfig {
            coherence: c,
            ..base
        });
        let (mut ll, mut rr, mut lr) = (0.0, 0.0, 0.0);
        for k in 0..200_000 {
            let x = k as f64 * 0.01;
            let (l, rt) = (r.profile(x, true).1, r.profile(x, false).1);
            ll += l * l;
            rr += rt * rt;
            lr += l * rt;
        }
        let rho = lr / (ll * rr).sqrt();
        assert!((rho - c).abs() < 0.05, "coherence {c}: correlation {rho}");
    }
}

#[test]
fn the_bump_is_a_haversine_on_its_side_and_its_rate_the_derivative() {
    let (h, len, at) = (50.0, 0.8, 2.0);
    let v = 36.0 / 3.6;
    let r = road(&RoadConfig {
        class: RoadClass::Smooth,
        speed_kmh: 36.0,
        obstacle: hemopt::road::ObstacleConfig {
            height_mm: h,
            length_m: len,
            side: Side::Right,
            at_s: at,
        },
        ..RoadConfig::default()
    });
    // front-right meets it at `at`: zero at both ends, h in the middle,
    // h·sin²(π/4) = h/2 a quarter in.
    let fr = |t: f64| r.wheels(t)[3];
    for (s, expect) in [(0.0, 0.0), (0.25, 0.5), (0.5, 1.0), (0.75, 0.5), (1.0, 0.0)] {
        let t = at + s * len / v;
        assert!(
            (fr(t).0 - expect * h * 1e-3).abs() < 1e-12,
            "{s}: {}",
            fr(t).0
        );
    }
    assert!(fr(at - 0.01).0 == 0.0 && fr(at + len / v + 0.01).0 == 0.0);
    // The rate against central differences of the displacement.
    for k in 1..20 {
        let t = at + k as f64 * 0.05 * len / v;
        let d = 1e-6;
        let fd = (fr(t + d).0 - fr(t - d).0) / (2.0 * d);
        assert!((fr(t).1 - fd).abs() < 1e-6 * (1.0 + fd.abs()), "{t}");
    }
    // The left wheels never meet it.
    for k in 0..500 {
        let w = r.wheels(0.01 * k as f64);
        assert!(w[0] == (0.0, 0.0) && w[1] == (0.0, 0.0));
    }
    // A pothole is the bump upside down.
    let p = road(&RoadConfig {
        class: RoadClass::Smooth,
        speed_kmh: 36.0,
        obstacle: hemopt::road::ObstacleConfig {
            height_mm: -h,
            length_m: len,
            side: Side::Both,
            at_s: at,
        },
        ..RoadConfig::default()
    });
    let t = at + 0.5 * len / v;
    assert!((p.wheels(t)[0].0 + h * 1e-3).abs() < 1e-12);
}

/// A road given as a function of time, for the vehicle tests.
#[derive(Debug)]
struct Ground(fn(f64) -> (f64, f64));

impl WheelInput for Ground {
    fn wheels(&self, t: f64) -> [(f64, f64); WHEELS] {
        [(self.0)(t); WHEELS]
    }
}

fn vehicle(forcing: EngineCoefficients) -> FullVehicleModel {
    FullVehicleModel::new(
        &VehicleConfig::default(),
        &HemParams::new(HemRaw::baseline()).unwrap(),
        &DesignRatios::baseline(),
        forcing,
        SpeedProfile::constant(2000.0).unwrap(),
    )
    .unwrap()
}

#[test]
fn a_zero_road_reproduces_the_still_ground_bit_for_bit() {
    let cfg = Config::default();
    let window = Window::new(2000.0, 200.0, 0.1, 0.4).unwrap();
    let eval = |m: &FullVehicleModel| {
        let integ = AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(
            &cfg,
            m.atol(X_REF, cfg.integrator.atol_frac),
        )
        .unwrap();
        let mut acc = BandLimitedMeanSquare::new(&window);
        let stats = run_samples(m, integ, &window, &FULL_STATE_NAMES, |t, y| {
            acc.push(t, m.output(t, y));
        })
        .unwrap();
        (acc.mean_square(), stats)
    };
    let still = vehicle(EngineConfig::default().coefficients());
    let on_zero = vehicle(EngineConfig::default().coefficients())
        .with_road(Arc::new(Ground(|_| (0.0, 0.0))))
        .unwrap();
    let (a, b) = (eval(&still), eval(&on_zero));
    assert_eq!(a.0.to_bits(), b.0.to_bits());
    assert_eq!(a.1.steps, b.1.steps);
}

#[test]
fn the_road_s_time_derivative_is_the_rhs_s() {
    // ∂f/∂t of model No. 1 on a class-D road against central differences of the
    // right-hand side in time, at a state away from rest.
    let r = Arc::new(road(&RoadConfig {
        class: RoadClass::D,
        ..RoadConfig::default()
    }));
    let m = vehicle(EngineConfig::default().coefficients())
        .with_road(r)
        .unwrap();
    let mut y = [0.0; FULL_STATES];
    for (j, v) in y.iter_mut().enumerate().take(26) {
        *v = 1e-4 * ((j as f64) * 0.7).sin();
    }
    let mut jac = vec![[0.0; FULL_STATES]; FULL_STATES];
    let jac: &mut [[f64; FULL_STATES]; FULL_STATES] = (&mut jac[..]).try_into().unwrap();
    let mut dfdt = [0.0; FULL_STATES];
    for t in [0.7, 1.9, 3.3] {
        assert!(m.jacobian(t, &y, jac, &mut dfdt));
        let (mut fp, mut fm) = ([0.0; FULL_STATES], [0.0; FULL_STATES]);
        let d = 1e-6;
        m.rhs(t + d, &y, &mut fp);
        m.rhs(t - d, &y, &mut fm);
        for i in 0..FULL_STATES {
            let fd = (fp[i] - fm[i]) / (2.0 * d);
            assert!(
                (dfdt[i] - fd).abs() <= 1e-4 * (1.0 + fd.abs()),
                "t = {t}, row {i}: {} against {fd}",
                dfdt[i]
            );
        }
    }
}

#[test]
fn a_slow_rise_of_the_ground_lifts_the_whole_vehicle_by_as_much() {
    // The ground rises 10 mm over 2 s (sin² ramp) under all four wheels, then
    // holds; after 5 s more the springs are at their static length again:
    // wheels, body and engine 10 mm up, no roll, no pitch, mounts unstrained.
    fn ramp(t: f64) -> (f64, f64) {
        let (g, dg) = hemopt_core::excitation::fade_in_gain(t, 2.0);
        (0.01 * g, 0.01 * dg)
    }
    let cfg = Config::default();
    let m = vehicle(EngineCoefficients::zero())
        .with_road(Arc::new(Ground(ramp)))
        .unwrap();
    let window = Window::new(200.0, 50.0, 6.9, 7.0).unwrap();
    let integ = AnyIntegrator::<FULL_STATES, VehicleSolve>::from_config(
        &cfg,
        m.atol(X_REF, cfg.integrator.atol_frac),
    )
    .unwrap();
    let mut last = [0.0; FULL_STATES];
    hemopt::models::run_samples(&m, integ, &window, &FULL_STATE_NAMES, |_, y| last = *y).unwrap();
    for (j, name) in FULL_STATE_NAMES.iter().enumerate().take(13) {
        let expect = if [0, 6, 9, 10, 11, 12].contains(&j) {
            0.01
        } else {
            0.0
        };
        // Translations to 0.1 % of the rise, rotations to 1e-5 rad.
        assert!(
            (last[j] - expect).abs() < 1e-5,
            "{name}: {} against {expect}",
            last[j]
        );
    }
    for x in m.mount_compressions(&last) {
        assert!(x.abs() < 1e-5, "{x}");
    }
}

#[test]
fn the_duties_measure_what_their_inputs_drive() {
    // Idle on a still ground and the road with the engine off, each against
    // itself with its input removed: no input, no motion.
    let cfg = Config::default();
    let d = DesignRatios::baseline();
    let quiet = cfg
        .edited(|c| {
            c.idle = hemopt::config::IdleConfig {
                duration_s: 0.5,
                settle_s: 0.5,
                ..cfg.idle
            };
            c.road = RoadConfig {
                class: RoadClass::Smooth,
                duration_s: 0.5,
                settle_s: 0.5,
                ..cfg.road
            };
        })
        .unwrap();
    let duty = |duty| {
        measure(
            &quiet,
            ModelKind::Full,
            &d,
            &Scenario::new(&quiet, duty).unwrap(),
        )
        .unwrap()
    };
    let road_only = duty(Duty::Road);
    assert_eq!(road_only.wk_rms, 0.0);
    let idle = duty(Duty::Idle);
    let both = duty(Duty::IdleRoad);
    assert!(idle.wk_rms > 0.0 && idle.mounts.iter().all(|m| m.rms_mm > 0.0));
    // Idle on a smooth road is idle (the same window).
    assert_eq!(idle, both);
}
