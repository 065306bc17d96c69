//! The mount: validation, the bell-plate-off reduction, physical sanity.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code may fail loudly

use hemopt_core::hem::{
    DesignRatios, HemParams, HemRaw, Shaker, HEM_STATES, P_1, P_2, Q_D, Q_I, X_D,
};
use hemopt_core::ode::{Dopri5, Integrator, System, Tolerances};

/// The baseline mount with the turbulent inertia-track loss of variant B, so that
/// every nonlinear term of eqs. (4)–(6) is active.
fn raw() -> HemRaw<f64> {
    HemRaw {
        r_i: 1.5e8,
        r_i_turb: 8e11,
        ..HemRaw::baseline()
    }
}

/// The classical inertia-track + decoupler mount (Geisberger et al. 2002), written
/// here independently of `hem.rs`: state [P_1, P_2, Q_i, Q_d, X_d].
struct Classical {
    p: HemRaw<f64>,
    amp: f64,
    w: f64,
}
impl Classical {
    fn xe(&self, t: f64) -> (f64, f64) {
        (
            self.amp * (self.w * t).sin(),
            self.amp * self.w * (self.w * t).cos(),
        )
    }
    fn force(&self, t: f64, s: &[f64; 5]) -> f64 {
        let p = &self.p;
        let (x, v) = self.xe(t);
        let dp = s[0] - s[1];
        let arg = ((2.0 / std::f64::consts::PI) * s[4] * (dp / p.p_0).atan() - p.x_dmax) / p.x_1;
        let a_dfnc = p.a_d / std::f64::consts::PI * (std::f64::consts::FRAC_PI_2 - arg.atan());
        p.c_r * v
            + p.k_r * x
            + (p.a_p - a_dfnc) * dp
            + p.a_p * s[1]
            + p.a_d * (p.r_d + p.r_d_turb * s[3].abs()) * s[3]
    }
}
impl System<f64, 5> for Classical {
    fn rhs(&self, t: f64, s: &[f64; 5], d: &mut [f64; 5]) {
        let p = &self.p;
        let (_, v) = self.xe(t);
        let (p1, p2, qi, qd, xd) = (s[0], s[1], s[2], s[3], s[4]);
        let stop = p.r_0 * ((xd / p.x_0) * (qd / p.q_0).atan()).exp();
        d[0] = (p.a_p * v - qi - qd) / p.c_1;
        d[1] = (qi + qd) / p.c_2;
        d[2] = (p1 - p2 - (p.r_i + p.r_i_turb * qi.abs()) * qi) / p.i_i;
        d[3] = (p1 - p2 - (p.r_d + p.r_d_turb * qd.abs() + stop) * qd) / p.i_d;
        d[4] = qd / p.a_d;
    }
}

#[test]
fn bell_plate_off_reduces_to_the_classical_mount() {
    let mut r = raw();
    r.bell = false;
    let hem = HemParams::new(r).unwrap();
    let w = 2.0 * std::f64::consts::PI * 23.0;
    let amp = 0.4e-3;
    let shaker = Shaker {
        hem,
        amplitude: amp,
        omega: w,
    };
    let classical = Classical { p: r, amp, w };
    let tol7 = Tolerances::new(1e-10, hem.fluid_atol(amp, 1e-10), 1e-15, 1e-4).unwrap();
    let a = hem.fluid_atol(amp, 1e-10);
    let tol5 =
        Tolerances::new(1e-10, [a[P_1], a[P_2], a[Q_I], a[Q_D], a[X_D]], 1e-15, 1e-4).unwrap();
    let mut i7 = Dopri5::new(tol7);
    let mut i5 = Dopri5::new(tol5);
    let (mut y7, mut y5) = ([0.0; HEM_STATES], [0.0; 5]);
    let (mut t7, mut t5) = (0.0, 0.0);
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for k in 1..=200 {
        let tk = k as f64 * 1e-3;
        i7.advance(&shaker, &mut t7, &mut y7, tk).unwrap();
        i5.advance(&classical, &mut t5, &mut y5, tk).unwrap();
        let f7 = shaker.transmitted_force(tk, &y7);
        let f5 = classical.force(tk, &y5);
        worst = worst.max((f7 - f5).abs());
        scale = scale.max(f5.abs());
        assert_eq!(y7[0], 0.0, "P_b must stay zero without the bell plate");
        assert_eq!(y7[3], 0.0, "Q_b must stay zero without the bell plate");
    }
    assert!(worst < 1e-7 * scale, "worst {worst}, scale {scale}");
}

#[test]
fn the_bell_plate_changes_the_high_frequency_force() {
    // Same stroke, bell on and off: at 200 Hz the bell passage must matter.
    let on = HemParams::new(raw()).unwrap();
    let mut r = raw();
    r.bell = false;
    let off = HemParams::new(r).unwrap();
    let run = |hem: HemParams<f64>| {
        let sh = Shaker {
            hem,
            amplitude: 0.05e-3,
            omega: 2.0 * std::f64::consts::PI * 200.0,
        };
        let mut i =
            Dopri5::new(Tolerances::new(1e-8, hem.fluid_atol(5e-5, 1e-8), 1e-15, 1e-4).unwrap());
        let mut y = [0.0; HEM_STATES];
        let mut t = 0.0;
        let mut peak: f64 = 0.0;
        for k in 1..=400 {
            let tk = k as f64 * 5e-5;
            i.advance(&sh, &mut t, &mut y, tk).unwrap();
            if k > 200 {
                peak = peak.max(sh.transmitted_force(tk, &y).abs());
            }
        }
        peak
    };
    let (a, b) = (run(on), run(off));
    assert!((a - b).abs() > 0.02 * b, "bell on {a} vs off {b}");
}

#[test]
fn every_invalid_field_is_named_with_its_range() {
    type Edit = (&'static str, fn(&mut HemRaw<f64>));
    let cases: [Edit; 8] = [
        ("hem.c_1", |r| r.c_1 = -1e-11),
        ("hem.k_r", |r| r.k_r = 0.0),
        ("hem.i_i", |r| r.i_i = f64::NAN),
        ("hem.r_i", |r| r.r_i = f64::INFINITY),
        ("hem.c_b", |r| r.c_b = -1e-12),
        ("hem.x_dmax", |r| r.x_dmax = 0.0),
        ("hem.a_b", |r| r.a_b = 4e-3),
        ("hem.r_i_turb", |r| r.r_i_turb = -1.0),
    ];
    for (field, edit) in cases {
        let mut r = raw();
        edit(&mut r);
        let e = HemParams::new(r).unwrap_err();
        assert_eq!(e.field, field);
        let msg = e.to_string();
        assert!(msg.contains(field) && msg.contains("allowed"), "{msg}");
    }
}

#[test]
fn design_ratios_outside_half_to_double_are_refused_by_name() {
    let e = DesignRatios::new([0.4, 1.0, 1.0, 1.0, 1.0]).unwrap_err();
    assert_eq!(e.field, "K_r");
    assert_eq!((e.min, e.max), (0.5, 2.0));
    let e = DesignRatios::new([1.0, 1.0, 1.0, 1.0, 2.5]).unwrap_err();
    assert_eq!(e.field, "C_b");
    let hem = HemParams::new(raw()).unwrap();
    let d = DesignRatios::new([0.5, 2.0, 1.0, 1.5, 0.8]).unwrap();
    let h2 = hem.with_design(&d).unwrap();
    assert_eq!(h2.raw().k_r, 0.5 * hem.raw().k_r);
    assert_eq!(h2.raw().c_1, 2.0 * hem.raw().c_1);
    assert_eq!(h2.raw().r_i, 1.5 * hem.raw().r_i);
    assert_eq!(h2.raw().c_b, 0.8 * hem.raw().c_b);
}

#[test]
fn the_end_stop_holds_the_decoupler_near_its_travel_at_low_frequency() {
    // A slow ±2 mm stroke at 2 Hz pushes the disc against its seats for a long time:
    // it must not leak far past X_dmax.
    let hem = HemParams::new(raw()).unwrap();
    let sh = Shaker {
        hem,
        amplitude: 2e-3,
        omega: 2.0 * std::f64::consts::PI * 2.0,
    };
    let mut i = hemopt_core::ode::Rosenbrock::adaptive(
        hemopt_core::ode::RosenbrockMethod::Ros23,
        Tolerances::new(1e-6, hem.fluid_atol(2e-3, 1e-7), 1e-15, 1e-3).unwrap(),
    );
    let mut y = [0.0; HEM_STATES];
    let mut t = 0.0;
    let mut xd_peak: f64 = 0.0;
    for k in 1..=1000 {
        let tk = k as f64 * 1e-3;
        i.advance(&sh, &mut t, &mut y, tk).unwrap();
        xd_peak = xd_peak.max(y[X_D].abs());
    }
    assert!(xd_peak < 1.25 * 5e-4, "decoupler reached {xd_peak} m");
    assert!(
        xd_peak > 0.9 * 5e-4,
        "decoupler should reach its seat, got {xd_peak}"
    );
}

#[test]
fn the_end_stop_and_its_partials_agree_with_central_differences() {
    let hem = HemParams::new(HemRaw::<f64>::baseline()).unwrap();
    let p = *hem.raw();
    for (x_d, q_d) in [
        (0.0, 0.0),
        (3e-4, 2e-9),
        (4.8e-4, 7e-9),
        (-4.9e-4, -3e-9),
        (4.9e-4, -5e-9),
        (-2e-4, 4e-8),
    ] {
        let e = hem.end_stop(x_d, q_d);
        // eq. (5), written here again
        let exact = p.r_0 * ((x_d / p.x_0) * (q_d / p.q_0).atan()).exp();
        assert!(
            (e.resistance - exact).abs() <= 1e-12 * exact,
            "{x_d} {q_d}: {} vs {exact}",
            e.resistance
        );
        let (hq, hx) = (1e-6 * p.q_0, 1e-6 * p.x_0);
        let r = |x: f64, q: f64| hem.end_stop(x, q).resistance;
        let dq = (r(x_d, q_d + hq) - r(x_d, q_d - hq)) / (2.0 * hq);
        let dx = (r(x_d + hx, q_d) - r(x_d - hx, q_d)) / (2.0 * hx);
        let (de_dq, de_dx) = e.exponent_partials();
        let (an_q, an_x) = (e.resistance * de_dq, e.resistance * de_dx);
        for (name, an, fd) in [("Q_d", an_q, dq), ("X_d", an_x, dx)] {
            assert!(
                (an - fd).abs() <= 1e-6 * an.abs().max(fd.abs()) + 1e-9 * exact / hq.min(hx),
                "∂/∂{name} at ({x_d}, {q_d}): {an:e} vs differences {fd:e}"
            );
        }
    }
    // Beyond the cap the term is held and its partials vanish.
    let held = hem.end_stop(2.0 * p.x_dmax, 1e-6);
    assert_eq!(held.resistance, p.r_0 * 60f64.exp());
    assert_eq!(held.exponent_partials(), (0.0, 0.0));
}
