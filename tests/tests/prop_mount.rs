//! Properties of the mount on the shaker (upper end driven with
//! `x_e = X·sin(ωt)`, base fixed), for random strokes:
//!
//! - passivity: the work the shaker does on the mount over a steady cycle,
//!   `∮ F·ẋ_e dt` with `F` the force on the upper end (eq. (9)), is positive;
//! - the linear limit (decoupler locked, no bell plate, no turbulent terms) equals
//!   the closed-form dynamic stiffness at any amplitude;
//! - with the bell plate off, the mount equals an independent implementation of
//!   the classical inertia-track-and-decoupler mount.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::f64::consts::PI;

use hemopt::dynstiff::{measure, DynStiffSettings};
use hemopt_core::hem::{Decoupler, HemParams, HemRaw, Shaker, HEM_STATES, P_1, P_2, Q_D, Q_I, X_D};
use hemopt_core::ode::{Dopri5, Integrator, Rosenbrock, RosenbrockMethod, System, Tolerances};
use hemopt_tests::reference_mount::Classical;
use num_complex::Complex64 as C;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    // PROPTEST_CASES and PROPTEST_RNG_SEED override the defaults here.
    let d = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            d.cases
        } else {
            cases
        },
        failure_persistence: None,
        rng_seed: match d.rng_seed {
            RngSeed::Random => RngSeed::Fixed(seed),
            s => s,
        },
        ..d
    }
}

// ---------------------------------------------------------------------------------
// Passivity
// ---------------------------------------------------------------------------------

/// The shaker with two more states: the work done on the upper end,
/// `W = ∫ F·ẋ_e dt` (eq. (9)), and `W_T = ∫ F_T·ẋ_e dt` (eq. (7)).
struct Powered(Shaker<f64>);

impl System<f64, 9> for Powered {
    fn rhs(&self, t: f64, y: &[f64; 9], d: &mut [f64; 9]) {
        let (x, v) = self.0.input(t);
        let mut s = [0.0; HEM_STATES];
        s.copy_from_slice(&y[..HEM_STATES]);
        let mut ds = [0.0; HEM_STATES];
        self.0.hem.fluid_derivatives(&s, v, &mut ds);
        d[..HEM_STATES].copy_from_slice(&ds);
        d[7] = self.0.hem.upper_force(&s, x, v) * v;
        d[8] = self.0.hem.transmitted_force(&s, x, v) * v;
    }

    fn jacobian(&self, t: f64, y: &[f64; 9], j: &mut [[f64; 9]; 9], dt: &mut [f64; 9]) -> bool {
        let (x, v) = self.0.input(t);
        let a = -self.0.amplitude * self.0.omega * self.0.omega * (self.0.omega * t).sin();
        let mut s = [0.0; HEM_STATES];
        s.copy_from_slice(&y[..HEM_STATES]);
        let mut ds = [0.0; HEM_STATES];
        let mut p = hemopt_core::hem::FluidPartials::default();
        self.0
            .hem
            .fluid_derivatives_and_partials(&s, v, &mut ds, &mut p);
        p.transmitted = self.0.hem.transmitted_force_partials(&s);
        *j = [[0.0; 9]; 9];
        for k in 0..HEM_STATES {
            j[k][..HEM_STATES].copy_from_slice(&p.ds_ds[k]);
            j[7][k] = p.upper[k] * v;
            j[8][k] = p.transmitted[k] * v;
            dt[k] = p.ds_dv[k] * a;
        }
        // d/dt of F(s, x(t), v(t))·v(t) at fixed s: (K_r v + C_r a) v + F a
        let raw = self.0.hem.raw();
        let rubber_rate = raw.k_r * v + raw.c_r * a;
        dt[7] = rubber_rate * v + self.0.hem.upper_force(&s, x, v) * a;
        dt[8] = rubber_rate * v + self.0.hem.transmitted_force(&s, x, v) * a;
        true
    }
}

/// Work per cycle on the upper end and by the transmitted force, once steady
/// (relative change of the cycle work below 1e-5 twice running, at most 600
/// cycles or 6 s); also the scale `K_r·X²` and the cycles run.
fn cycle_work(amplitude: f64, frequency: f64) -> (f64, f64, f64, usize) {
    let hem = HemParams::new(HemRaw::<f64>::baseline()).unwrap();
    let omega = 2.0 * PI * frequency;
    let sys = Powered(Shaker {
        hem,
        amplitude,
        omega,
    });
    let scale = hem.raw().k_r * amplitude * amplitude;
    let a = hem.fluid_atol(amplitude, 1e-8);
    let atol = [
        a[0],
        a[1],
        a[2],
        a[3],
        a[4],
        a[5],
        a[6],
        1e-9 * scale,
        1e-9 * scale,
    ];
    let period = 1.0 / frequency;
    let mut integ = Rosenbrock::adaptive(
        RosenbrockMethod::Ros23,
        Tolerances::new(1e-8, atol, 1e-14, period / 16.0).unwrap(),
    );
    let mut y = [0.0; 9];
    let mut t = 0.0;
    let (mut w_prev, mut steady) = (f64::NAN, 0);
    let max_cycles = ((6.0 * frequency) as usize).clamp(8, 600);
    for k in 1..=max_cycles {
        let (w0, wt0) = (y[7], y[8]);
        integ
            .advance(&sys, &mut t, &mut y, k as f64 * period)
            .unwrap();
        let (w, wt) = (y[7] - w0, y[8] - wt0);
        if (w - w_prev).abs() <= 1e-5 * w.abs() + 1e-12 * scale {
            steady += 1;
            if steady >= 2 {
                return (w, wt, scale, k);
            }
        } else {
            steady = 0;
        }
        w_prev = w;
    }
    panic!("no steady cycle at X = {amplitude:e} m, f = {frequency} Hz");
}

proptest! {
    #![proptest_config(config(24, 0x9a55))]

    #[test]
    fn the_mount_absorbs_power_over_a_steady_cycle(
        log_a in (0.02f64).ln()..(2.0f64).ln(),
        log_f in (1.0f64).ln()..(250.0f64).ln(),
    ) {
        let amplitude_mm = log_a.exp();
        let (x, f) = (amplitude_mm * 1e-3, log_f.exp());
        let (w, wt, scale, cycles) = cycle_work(x, f);
        if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
            eprintln!("passivity X {amplitude_mm:.3} mm f {f:.2} Hz: W/(K_r X²) {:.4e}, W_T/(K_r X²) {:.4e}, {cycles} cycles", w / scale, wt / scale);
        }
        // The rubber damper alone dissipates π C_r ω X² per cycle; the fluid adds
        // to it (up to the bell-passage term, see docs/reliability.md).
        let rubber = PI * HemRaw::<f64>::baseline().c_r * 2.0 * PI * f * x * x;
        prop_assert!(w > 0.0, "W = {w:e} J at X = {x:e} m, f = {f} Hz");
        prop_assert!(w > 0.9 * rubber, "W = {w:e} J below the rubber's {rubber:e} J at X = {x:e} m, f = {f} Hz");
    }
}

// ---------------------------------------------------------------------------------
// Linear limit
// ---------------------------------------------------------------------------------

fn linear_locked() -> HemParams<f64> {
    let mut r = HemRaw::<f64>::baseline();
    r.r_i_turb = 0.0;
    r.r_d_turb = 0.0;
    r.r_b_turb = 0.0;
    r.decoupler = Decoupler::Locked;
    r.bell = false;
    HemParams::new(r).unwrap()
}

/// K(ω) = K_r + jωC_r + jω A_p A_m / (jωC_1 + 1/(R_i + jωI_i + 1/(jωC_2))).
fn closed_form_locked(p: &HemRaw<f64>, f: f64) -> C {
    let w = 2.0 * PI * f;
    let j = C::new(0.0, 1.0);
    let zi = p.r_i + j * w * p.i_i;
    let branch = 1.0 / (zi + 1.0 / (j * w * p.c_2));
    p.k_r + j * w * p.c_r + j * w * p.a_p * p.a_m / (j * w * p.c_1 + branch)
}

/// Relative error allowed between the time-domain and the closed-form stiffness
/// (measured: at most 2.5e-7 over 100 cases).
const LINEAR_REL_TOL: f64 = 2e-6;

proptest! {
    #![proptest_config(config(16, 0x11ea))]

    #[test]
    fn the_linear_limit_equals_the_closed_form_at_any_frequency_and_amplitude(
        log_f in (1.0f64).ln()..(250.0f64).ln(),
        log_a in (0.01f64).ln()..(3.0f64).ln(),
    ) {
        let (f, amplitude_mm) = (log_f.exp(), log_a.exp());
        let hem = linear_locked();
        let settings = DynStiffSettings {
            rtol: 1e-10,
            atol_frac: 1e-11,
            ..DynStiffSettings::default()
        };
        let p = measure(&hem, amplitude_mm * 1e-3, f, &settings).unwrap();
        prop_assert!(p.steady, "no steady state at {f} Hz");
        let kt = C::new(p.storage_n_per_m, p.loss_n_per_m);
        let kr = closed_form_locked(hem.raw(), f);
        let rel = (kt - kr).norm() / kr.norm();
        if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
            eprintln!("linear f {f:.2} Hz X {amplitude_mm:.3} mm: rel {rel:.3e}, {} cycles", p.cycles);
        }
        prop_assert!(rel < LINEAR_REL_TOL, "at {f} Hz, {amplitude_mm} mm: {kt} vs {kr}, relative {rel:e}");
    }
}

// ---------------------------------------------------------------------------------
// Bell plate off
// ---------------------------------------------------------------------------------

/// Largest force difference relative to the largest force (measured: at most 6.6e-9 over 100 cases).
const BELL_OFF_REL_TOL: f64 = 1e-7;

proptest! {
    #![proptest_config(config(32, 0xbe11))]

    #[test]
    fn bell_plate_off_equals_the_classical_mount_for_random_strokes(
        log_a in (0.02f64).ln()..(2.0f64).ln(),
        log_f in (2.0f64).ln()..(200.0f64).ln(),
        r_i_turb in 0.0f64..2e12,
    ) {
        let amplitude_mm = log_a.exp();
        let (amp, f) = (amplitude_mm * 1e-3, log_f.exp());
        let mut r = HemRaw::<f64>::baseline();
        r.bell = false;
        r.r_i_turb = r_i_turb;
        let hem = HemParams::new(r).unwrap();
        let w = 2.0 * PI * f;
        let shaker = Shaker { hem, amplitude: amp, omega: w };
        let classical = Classical { p: r, amp, w };
        let a = hem.fluid_atol(amp, 1e-10);
        let h_max = (0.05 / f).min(1e-3);
        let mut i7 = Dopri5::new(Tolerances::new(1e-10, a, 1e-15, h_max).unwrap());
        let mut i5 = Dopri5::new(Tolerances::new(1e-10, [a[P_1], a[P_2], a[Q_I], a[Q_D], a[X_D]], 1e-15, h_max).unwrap());
        let (mut y7, mut y5) = ([0.0; HEM_STATES], [0.0; 5]);
        let (mut t7, mut t5) = (0.0, 0.0);
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        // Three cycles, 40 samples each.
        let n = 120;
        for k in 1..=n {
            let tk = 3.0 * k as f64 / (n as f64 * f);
            i7.advance(&shaker, &mut t7, &mut y7, tk).unwrap();
            i5.advance(&classical, &mut t5, &mut y5, tk).unwrap();
            let f7 = shaker.transmitted_force(tk, &y7);
            let f5 = classical.force(tk, &y5);
            worst = worst.max((f7 - f5).abs());
            scale = scale.max(f5.abs());
            prop_assert_eq!(y7[0], 0.0);
            prop_assert_eq!(y7[3], 0.0);
        }
        if std::env::var_os("HEMOPT_PROP_REPORT").is_some() {
            eprintln!("bell-off X {amplitude_mm:.3} mm f {f:.2} Hz: rel {:.3e}", worst / scale);
        }
        prop_assert!(worst < BELL_OFF_REL_TOL * scale, "worst {worst:e}, scale {scale:e}");
    }
}
