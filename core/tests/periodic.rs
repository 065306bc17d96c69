//! The periodic steady state by shooting (`hemopt_core::periodic`): closed
//! forms (a linear forced oscillator, the mount's linear limit), an
//! independent long transient (a hardening Duffing oscillator), the variational
//! columns against differences, and every answer without a stable orbit on a
//! system built to give it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code may fail loudly

use hemopt_core::hem::{Decoupler, HemParams, HemRaw, Shaker, HEM_STATES};
use hemopt_core::ode::{
    Dopri5, Integrator, Rosenbrock, RosenbrockMethod, System, Tolerances, Unforced,
};
use hemopt_core::periodic::{NoOrbit, PeriodObserver, Shooter, Shooting};
use hemopt_core::Real;

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// `x'' + 2ζω₀x' + ω₀²x + βx³ = F cos ωt + k·x·cos ωt` — the linear oscillator
/// (β = k = 0), the hardening Duffing oscillator (β > 0), a parametrically
/// excited one (k ≠ 0).
#[derive(Clone, Copy)]
struct Oscillator {
    w0: f64,
    zeta: f64,
    beta: f64,
    force: f64,
    omega: f64,
    pump: f64,
}

impl<R: Real> System<R, 2> for Oscillator {
    fn rhs(&self, t: R, y: &[R; 2], d: &mut [R; 2]) {
        let c = (R::of(self.omega) * t).cos();
        let x = y[0];
        d[0] = y[1];
        d[1] = R::of(self.force) * c
            - R::of(2.0 * self.zeta * self.w0) * y[1]
            - (R::of(self.w0 * self.w0) - R::of(self.pump) * c) * x
            - R::of(self.beta) * x * x * x;
    }
    fn jacobian(&self, t: R, y: &[R; 2], j: &mut [[R; 2]; 2], dt: &mut [R; 2]) -> bool {
        let (s, c) = (R::of(self.omega) * t).sin_cos();
        let x = y[0];
        *j = [
            [R::ZERO, R::ONE],
            [
                -(R::of(self.w0 * self.w0) - R::of(self.pump) * c) - R::of(3.0 * self.beta) * x * x,
                -R::of(2.0 * self.zeta * self.w0),
            ],
        ];
        let w = R::of(self.omega);
        *dt = [R::ZERO, -(R::of(self.force) + R::of(self.pump) * x) * w * s];
        true
    }
}

fn linear(w0: f64, zeta: f64, omega: f64) -> Oscillator {
    Oscillator {
        w0,
        zeta,
        beta: 0.0,
        force: 1.0,
        omega,
        pump: 0.0,
    }
}

fn integrator<R: Real, const N: usize>(rtol: f64, atol: f64, period: f64) -> Rosenbrock<R, N> {
    let tol = Tolerances::new(
        R::of(rtol),
        [R::of(atol); N],
        R::of(1e-12),
        R::of(period / 8.0),
    )
    .unwrap();
    Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol)
}

fn shooting<R: Real, const N: usize>(rtol: f64, atol: f64) -> Shooting<R, N> {
    Shooting::new([R::of(atol); N], R::of(rtol))
}

#[test]
fn a_linear_forced_oscillator_has_its_closed_form_orbit_and_multipliers() {
    let sys = linear(3.0, 0.05, 2.0);
    let period = TAU / sys.omega;
    let mut integ = integrator::<f64, 2>(1e-8, 1e-10, period);
    let mut buf = vec![0.0; 4096];
    let mut set = shooting(1e-8, 1e-10);
    set.exact_monodromy = true;
    let mut sh = Shooter::new(set, &mut buf);
    let orbit = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap();
    // x = A cos ωt + B sin ωt
    let (w0, w, z) = (sys.w0, sys.omega, sys.zeta);
    let d = (w0 * w0 - w * w).powi(2) + (2.0 * z * w0 * w).powi(2);
    let a = (w0 * w0 - w * w) / d;
    let b = 2.0 * z * w0 * w / d;
    assert!(
        (orbit.state[0] - a).abs() < 1e-7 * a.abs(),
        "{} vs {a}",
        orbit.state[0]
    );
    assert!(
        (orbit.state[1] - b * w).abs() < 1e-7 * a.abs(),
        "{} vs {}",
        orbit.state[1],
        b * w
    );
    // One Newton step solves a linear problem (the variational columns are the
    // discrete step's own derivative): a recorded pass, a step, a replayed
    // pass that confirms.
    assert!(orbit.work.newton <= 2, "{:?}", orbit.work);
    assert!(orbit.work.periods <= 4, "{:?}", orbit.work);
    // μ = exp(λT), λ = −ζω₀ ± jω₀√(1 − ζ²)
    let decay = (-z * w0 * period).exp();
    let angle = (w0 * (1.0 - z * z).sqrt() * period).rem_euclid(TAU);
    let angle = if angle > std::f64::consts::PI {
        angle - TAU
    } else {
        angle
    };
    for m in orbit.multipliers {
        assert!((m.modulus() - decay).abs() < 1e-6, "{m:?}");
        assert!(
            (m.angle().abs() - angle.abs()).abs() < 1e-6,
            "{m:?} vs {angle}"
        );
    }
    assert_eq!(orbit.neutral, 0);
    // With the default, cheaper monodromy matrix (the steps' transitions with
    // their Jacobian held) Newton's steps are not exact but converge, and the
    // multipliers agree to 1e-4.
    let mut sh = Shooter::new(shooting(1e-8, 1e-10), &mut buf);
    let cheap = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap();
    assert!((cheap.state[0] - a).abs() < 1e-7 * a.abs());
    assert!(cheap.work.periods <= 6, "{:?}", cheap.work);
    for (c, e) in cheap.multipliers.iter().zip(orbit.multipliers.iter()) {
        assert!((c.modulus() - e.modulus()).abs() < 1e-4, "{c:?} vs {e:?}");
    }
}

#[test]
fn the_same_orbit_in_single_precision() {
    let sys = linear(3.0, 0.05, 2.0);
    let period = TAU / sys.omega;
    let mut integ = integrator::<f32, 2>(1e-4, 1e-6, period as f64);
    let mut buf = vec![0.0f32; 4096];
    let mut sh = Shooter::new(shooting(1e-4, 1e-6), &mut buf);
    let orbit = sh
        .orbit(&mut integ, &sys, period as f32, &[0.0, 0.0], None, &mut ())
        .unwrap();
    let (w0, w, z) = (sys.w0, sys.omega, sys.zeta);
    let d = (w0 * w0 - w * w).powi(2) + (2.0 * z * w0 * w).powi(2);
    let a = (w0 * w0 - w * w) / d;
    assert!(
        (orbit.state[0] as f64 - a).abs() < 1e-3 * a.abs(),
        "{}",
        orbit.state[0]
    );
}

/// The state after `periods` periods of a plain error-controlled integration.
fn transient<S: System<f64, N>, const N: usize>(
    sys: &S,
    period: f64,
    start: [f64; N],
    periods: usize,
) -> [f64; N] {
    let tol = Tolerances::new(1e-11, [1e-13; N], 1e-14, period / 16.0).unwrap();
    let mut integ = Dopri5::new(tol);
    let (mut t, mut y) = (0.0, start);
    for k in 1..=periods {
        integ
            .advance(sys, &mut t, &mut y, k as f64 * period)
            .unwrap();
    }
    y
}

/// A hardening Duffing oscillator forced at 1.4 times its linear frequency:
/// one stable orbit, far from the jump.
fn hardening_duffing() -> Oscillator {
    Oscillator {
        w0: 1.0,
        zeta: 0.1,
        beta: 1.0,
        force: 0.5,
        omega: 1.4,
        pump: 0.0,
    }
}

#[test]
fn a_hardening_duffing_oscillator_settles_where_shooting_says() {
    let sys = hardening_duffing();
    let period = TAU / sys.omega;
    let mut integ = integrator::<f64, 2>(1e-9, 1e-11, period);
    let mut buf = vec![0.0; 8192];
    let mut sh = Shooter::new(shooting(1e-9, 1e-11), &mut buf);
    let orbit = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap();
    // An independent integrator, 200 periods from rest (the transient decays
    // as e^{−ζω₀t}: below 1e-30 by then).
    let settled = transient(&sys, period, [0.0, 0.0], 200);
    for (a, b) in orbit.state.iter().zip(settled.iter()) {
        assert!((a - b).abs() < 1e-7, "{:?} vs {settled:?}", orbit.state);
    }
    assert!(orbit.multipliers[0].modulus() < 1.0);
    // Where the upper and lower branches coexist (ω = 1.4) Newton's method from
    // rest wanders; below the resonance (ω = 0.8) it takes a few periods.
    let below = Oscillator { omega: 0.8, ..sys };
    let period = TAU / below.omega;
    let mut integ = integrator::<f64, 2>(1e-9, 1e-11, period);
    let orbit = sh
        .orbit(&mut integ, &below, period, &[0.0, 0.0], None, &mut ())
        .unwrap();
    let settled = transient(&below, period, [0.0, 0.0], 200);
    for (a, b) in orbit.state.iter().zip(settled.iter()) {
        assert!((a - b).abs() < 1e-7, "{:?} vs {settled:?}", orbit.state);
    }
    assert!(orbit.work.periods <= 8, "{:?}", orbit.work);
}

/// The first harmonic of the force on the shaker's base over the last pass.
#[derive(Default)]
struct Harmonic {
    shaker: Option<Shaker<f64>>,
    n: usize,
    sums: (f64, f64),
}

impl PeriodObserver<f64, HEM_STATES> for Harmonic {
    fn begin(&mut self, _: &[f64; HEM_STATES]) {
        self.sums = (0.0, 0.0);
    }
    fn state(&mut self, _k: usize, t: f64, y: &[f64; HEM_STATES]) {
        let sh = self.shaker.unwrap();
        let f = sh.transmitted_force(t, y);
        let (s, c) = (sh.omega * t).sin_cos();
        self.sums.0 += f * s;
        self.sums.1 += f * c;
    }
}

#[test]
fn the_mount_locked_without_its_bell_has_the_closed_form_stiffness() {
    let mut raw = HemRaw::<f64>::baseline();
    raw.bell = false;
    raw.decoupler = Decoupler::Locked;
    raw.r_i_turb = 0.0;
    let hem = HemParams::new(raw).unwrap();
    for f in [2.0, 11.0, 60.0, 250.0] {
        let omega = TAU * f;
        let amp = 1e-3;
        let sh = Shaker {
            hem,
            amplitude: amp,
            omega,
        };
        let period = 1.0 / f;
        let rtol = 1e-8;
        let atol = hem.fluid_atol(amp, 1e-9);
        let tol = Tolerances::new(rtol, atol, 1e-14, period / 8.0).unwrap();
        let mut integ = Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol);
        let mut buf = vec![0.0; 8192];
        let mut set = Shooting::new(atol, rtol);
        set.samples = 64;
        let mut sh_ = Shooter::new(set, &mut buf);
        let mut h = Harmonic {
            shaker: Some(sh),
            n: 64,
            ..Default::default()
        };
        let orbit = sh_
            .orbit(
                &mut integ,
                &sh,
                period,
                &sh.linear_start().unwrap(),
                None,
                &mut h,
            )
            .unwrap();
        let n = h.n as f64;
        let (k1, k2) = (2.0 * h.sums.0 / n / amp, 2.0 * h.sums.1 / n / amp);
        // K(ω) = K_r + jωC_r + jω·A_p·A_m / (jωC_1 + 1/(R_i + jωI_i + 1/(jωC_2)))
        type C = (f64, f64);
        let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let inv = |a: C| {
            let d = a.0 * a.0 + a.1 * a.1;
            (a.0 / d, -a.1 / d)
        };
        let p = hem.raw();
        let track = (p.r_i, omega * p.i_i);
        let branch = inv((
            track.0 + inv((0.0, omega * p.c_2)).0,
            track.1 + inv((0.0, omega * p.c_2)).1,
        ));
        let denom = (branch.0, omega * p.c_1 + branch.1);
        let fluid = mul((0.0, omega * p.a_p * p.a_m), inv(denom));
        let k = (p.k_r + fluid.0, omega * p.c_r + fluid.1);
        let mag = (k.0 * k.0 + k.1 * k.1).sqrt();
        let got = (k1 * k1 + k2 * k2).sqrt();
        assert!((got - mag).abs() < 1e-6 * mag, "{f} Hz: |K| {got} vs {mag}");
        assert!(
            (k2.atan2(k1) - k.1.atan2(k.0)).abs() < 1e-6,
            "{f} Hz: loss angle"
        );
        // The bell's and the locked disc's states do not move, and a common
        // shift of the pressures leaves the mount as it is (the sealed fluid's
        // volume is conserved): five neutral multipliers, the rest inside the
        // unit circle.
        assert_eq!(orbit.neutral, 5, "{f} Hz: {:?}", orbit.multipliers);
        assert!(orbit.work.newton <= 2, "{f} Hz: {:?}", orbit.work);
    }
}

/// Differences of the period map along the recorded steps against the
/// variational columns.
#[test]
fn the_monodromy_matrix_matches_differences_of_the_period_map() {
    let sys = hardening_duffing();
    let period = TAU / sys.omega;
    let mut integ = integrator::<f64, 2>(1e-10, 1e-12, period);
    let mut buf = vec![0.0; 8192];
    let mut sh = Shooter::new(shooting(1e-10, 1e-12), &mut buf);
    let orbit = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap();
    let mut cols = [[1.0, 0.0], [0.0, 1.0]];
    let end = sh
        .columns(
            &mut integ,
            &sys,
            period,
            &orbit.state,
            &Unforced,
            &mut cols,
            &mut (),
        )
        .unwrap();
    for j in 0..2 {
        let e = 1e-6;
        let mut sp = orbit.state;
        sp[j] += e;
        let mut sm = orbit.state;
        sm[j] -= e;
        let mut none: [[f64; 2]; 0] = [];
        let yp = sh
            .columns(&mut integ, &sys, period, &sp, &Unforced, &mut none, &mut ())
            .unwrap();
        let ym = sh
            .columns(&mut integ, &sys, period, &sm, &Unforced, &mut none, &mut ())
            .unwrap();
        for i in 0..2 {
            let fd = (yp[i] - ym[i]) / (2.0 * e);
            println!("M[{i}][{j}] {} vs {fd}", cols[j][i]);
            assert!(
                (cols[j][i] - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                "M[{i}][{j}] {} vs {fd}",
                cols[j][i]
            );
        }
    }
    for (a, b) in end.iter().zip(orbit.end.iter()) {
        assert!((a - b).abs() < 1e-12);
    }
}

#[test]
fn a_parametrically_pumped_oscillator_doubles_its_period() {
    // x'' + c x' + (1/4 + ε cos t) x + x³ = 0: inside the principal tongue the
    // rest state, an orbit of period 2π, repels through a multiplier below −1,
    // and the response settles on an orbit of period 4π.
    let sys = Oscillator {
        w0: 0.5,
        zeta: 0.05,
        beta: 1.0,
        force: 0.0,
        omega: 1.0,
        pump: 0.4,
    };
    let period = TAU;
    let mut integ = integrator::<f64, 2>(1e-8, 1e-10, period);
    let mut buf = vec![0.0; 8192];
    let mut set = shooting(1e-8, 1e-10);
    set.evidence_periods = 60;
    let mut sh = Shooter::new(set, &mut buf);
    let err = sh
        .orbit(&mut integ, &sys, period, &[0.01, 0.0], None, &mut ())
        .unwrap_err();
    let NoOrbit::PeriodDoubling {
        multiplier,
        response,
    } = err.why
    else {
        panic!("{:?}", err.why)
    };
    assert!(multiplier < -1.1, "{multiplier}");
    // The response repeats after two periods, not after one.
    assert_eq!(response.repeat().map(|r| r.0), Some(2), "{response:?}");
    assert!(
        response.closure[1] < 1e-2 * response.closure[0],
        "{response:?}"
    );
    // And the orbit of period 4π is there, stable.
    let mut integ2 = integrator::<f64, 2>(1e-8, 1e-10, 2.0 * period);
    let settled = transient(&sys, period, [0.01, 0.0], 60);
    let mut buf2 = vec![0.0; 8192];
    let mut sh2 = Shooter::new(shooting(1e-8, 1e-10), &mut buf2);
    let double = sh2
        .orbit(&mut integ2, &sys, 2.0 * period, &settled, None, &mut ())
        .unwrap();
    assert!(
        double.state[0].abs() + double.state[1].abs() > 0.1,
        "{double:?}"
    );
    assert!(double.multipliers[0].modulus() < 1.0);
}

/// van der Pol's oscillator, forced away from its own frequency:
/// `x'' − μ(1 − x²)x' + x = F cos ωt`.
struct VanDerPol {
    mu: f64,
    force: f64,
    omega: f64,
}

impl System<f64, 2> for VanDerPol {
    fn rhs(&self, t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
        d[0] = y[1];
        d[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0] + self.force * (self.omega * t).cos();
    }
    fn jacobian(&self, t: f64, y: &[f64; 2], j: &mut [[f64; 2]; 2], dt: &mut [f64; 2]) -> bool {
        *j = [
            [0.0, 1.0],
            [
                -2.0 * self.mu * y[0] * y[1] - 1.0,
                self.mu * (1.0 - y[0] * y[0]),
            ],
        ];
        *dt = [0.0, -self.force * self.omega * (self.omega * t).sin()];
        true
    }
}

#[test]
fn a_self_excited_oscillator_forced_off_its_frequency_beats() {
    let sys = VanDerPol {
        mu: 0.2,
        force: 0.2,
        omega: 1.7,
    };
    let period = TAU / sys.omega;
    let mut integ = integrator::<f64, 2>(1e-8, 1e-10, period);
    let mut buf = vec![0.0; 8192];
    let mut sh = Shooter::new(shooting(1e-8, 1e-10), &mut buf);
    let err = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap_err();
    let NoOrbit::Beating {
        multiplier,
        response,
    } = err.why
    else {
        panic!("{:?}", err.why)
    };
    assert!(
        multiplier.modulus() > 1.0 && multiplier.im > 0.0,
        "{multiplier:?}"
    );
    // The response repeats after none of 1 … 4 periods.
    let largest = response.closure.iter().cloned().fold(0.0, f64::max);
    assert!(
        response.closure.iter().all(|&d| d > 0.05 * largest),
        "{response:?}"
    );
}

#[test]
fn an_undamped_oscillator_forced_off_resonance_beats_around_its_orbit() {
    // The orbit exists (x = cos t / (ω₀² − 1)) but its multipliers lie on the
    // unit circle: from rest the response beats for ever.
    let sys = linear(2f64.sqrt(), 0.0, 1.0);
    let period = TAU;
    let mut integ = integrator::<f64, 2>(1e-9, 1e-11, period);
    let mut buf = vec![0.0; 8192];
    let mut sh = Shooter::new(shooting(1e-9, 1e-11), &mut buf);
    let err = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap_err();
    assert!(matches!(err.why, NoOrbit::Beating { .. }), "{:?}", err.why);
    // The pair's modulus and angle, from the exact monodromy matrix.
    let mut set = shooting(1e-9, 1e-11);
    set.exact_monodromy = true;
    let mut sh = Shooter::new(set, &mut buf);
    let err = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap_err();
    let NoOrbit::Beating { multiplier, .. } = err.why else {
        panic!("{:?}", err.why)
    };
    assert!((multiplier.modulus() - 1.0).abs() < 1e-6, "{multiplier:?}");
    let angle = (2f64.sqrt() * TAU).rem_euclid(TAU);
    let angle = if angle > std::f64::consts::PI {
        TAU - angle
    } else {
        angle
    };
    assert!(
        (multiplier.angle() - angle).abs() < 1e-6,
        "{multiplier:?} vs {angle}"
    );
}

/// `x' = x − x³ + ε cos t` (bistable) or `x' = x + ε cos t` (unstable).
struct Bistable {
    cubic: bool,
    eps: f64,
}

impl System<f64, 1> for Bistable {
    fn rhs(&self, t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        let c = if self.cubic { y[0] * y[0] * y[0] } else { 0.0 };
        d[0] = y[0] - c + self.eps * t.cos();
    }
    fn jacobian(&self, t: f64, y: &[f64; 1], j: &mut [[f64; 1]; 1], dt: &mut [f64; 1]) -> bool {
        let c = if self.cubic { 3.0 * y[0] * y[0] } else { 0.0 };
        j[0][0] = 1.0 - c;
        dt[0] = -self.eps * t.sin();
        true
    }
}

#[test]
fn a_repelling_orbit_is_left_for_the_stable_one_the_response_finds() {
    let sys = Bistable {
        cubic: true,
        eps: 0.1,
    };
    let mut integ = integrator::<f64, 1>(1e-9, 1e-11, TAU);
    let mut buf = vec![0.0; 8192];
    let mut sh = Shooter::new(shooting(1e-9, 1e-11), &mut buf);
    // From the repelling orbit's linear approximation, x(0) = −ε/2, Newton's
    // method finds that orbit first.
    let orbit = sh
        .orbit(&mut integ, &sys, TAU, &[-0.05], None, &mut ())
        .unwrap();
    assert!((orbit.state[0].abs() - 1.0).abs() < 0.1, "{orbit:?}");
    assert!(orbit.multipliers[0].modulus() < 1.0);
    assert!(
        orbit.work.periods > 24,
        "the evidence ran: {:?}",
        orbit.work
    );
}

#[test]
fn a_repelling_orbit_with_nowhere_to_go_is_a_saddle() {
    let sys = Bistable {
        cubic: false,
        eps: 0.1,
    };
    let mut integ = integrator::<f64, 1>(1e-9, 1e-11, TAU);
    let mut buf = vec![0.0; 8192];
    let mut set = shooting(1e-9, 1e-11);
    set.evidence_periods = 8;
    let mut sh = Shooter::new(set, &mut buf);
    let err = sh
        .orbit(&mut integ, &sys, TAU, &[0.0], None, &mut ())
        .unwrap_err();
    let NoOrbit::Saddle {
        multiplier,
        response,
    } = err.why
    else {
        panic!("{:?}", err.why)
    };
    assert!(
        (multiplier - TAU.exp()).abs() < 1e-4 * TAU.exp(),
        "{multiplier}"
    );
    assert!(response.closure[0] > 1e6, "{response:?}");
}

/// `x' = 1`: no orbit of any period.
struct Drift;

impl System<f64, 1> for Drift {
    fn rhs(&self, _t: f64, _y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = 1.0;
    }
    fn jacobian(&self, _t: f64, _y: &[f64; 1], j: &mut [[f64; 1]; 1], dt: &mut [f64; 1]) -> bool {
        j[0][0] = 0.0;
        dt[0] = 0.0;
        true
    }
}

#[test]
fn a_drift_has_no_orbit_and_says_so() {
    let mut integ = integrator::<f64, 1>(1e-9, 1e-11, 1.0);
    let mut buf = vec![0.0; 1024];
    let mut set = shooting(1e-9, 1e-11);
    set.evidence_periods = 6;
    set.max_periods = 6;
    let mut sh = Shooter::new(set, &mut buf);
    let err = sh
        .orbit(&mut integ, &Drift, 1.0, &[0.0], None, &mut ())
        .unwrap_err();
    assert!(
        matches!(err.why, NoOrbit::Aperiodic { .. }),
        "{:?}",
        err.why
    );
    assert!(err.work.periods <= 2 * 6 + 6, "{:?}", err.work);
}

#[test]
fn a_grid_too_small_for_a_period_is_a_typed_error() {
    let sys = linear(3.0, 0.05, 2.0);
    let period = TAU / sys.omega;
    let mut integ = integrator::<f64, 2>(1e-8, 1e-10, period);
    let mut buf = vec![0.0; 3];
    let mut sh = Shooter::new(shooting(1e-8, 1e-10), &mut buf);
    let err = sh
        .orbit(&mut integ, &sys, period, &[0.0, 0.0], None, &mut ())
        .unwrap_err();
    let NoOrbit::Workspace { steps } = err.why else {
        panic!("{:?}", err.why)
    };
    assert!(steps > 3);
}
