//! Integrators: convergence order, stiff accuracy, error paths.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code may fail loudly

use hemopt_core::hem::{HemParams, HemRaw, Shaker, HEM_STATES};
use hemopt_core::ode::{
    Dopri5, Integrator, Rk4, Rosenbrock, RosenbrockMethod, System, Tolerances, Work,
};
use hemopt_core::OdeError;

/// A forced, damped oscillator with a closed-form solution: y'' + 2ζω y' + ω² y = 0,
/// y(0) = 1, y'(0) = 0.
struct Oscillator {
    w: f64,
    z: f64,
}
impl System<f64, 2> for Oscillator {
    fn rhs(&self, _t: f64, y: &[f64; 2], d: &mut [f64; 2]) {
        d[0] = y[1];
        d[1] = -2.0 * self.z * self.w * y[1] - self.w * self.w * y[0];
    }
    fn jacobian(&self, _t: f64, _y: &[f64; 2], j: &mut [[f64; 2]; 2], dt: &mut [f64; 2]) -> bool {
        *j = [[0.0, 1.0], [-self.w * self.w, -2.0 * self.z * self.w]];
        *dt = [0.0; 2];
        true
    }
}
impl Oscillator {
    fn exact(&self, t: f64) -> f64 {
        let wd = self.w * (1.0 - self.z * self.z).sqrt();
        let a = self.z * self.w;
        (-a * t).exp() * ((wd * t).cos() + a / wd * (wd * t).sin())
    }
}

fn error_at_step<I: Integrator<f64, 2, Oscillator>>(mut integ: I) -> f64 {
    let sys = Oscillator { w: 7.0, z: 0.1 };
    let mut y = [1.0, 0.0];
    let mut t = 0.0;
    // Largest error over the trajectory (a single end point can sit near a zero of
    // the oscillating error and fake a higher order).
    let mut worst: f64 = 0.0;
    for k in 1..=10 {
        let tk = 0.2 * k as f64;
        integ.advance(&sys, &mut t, &mut y, tk).unwrap();
        worst = worst.max((y[0] - sys.exact(tk)).abs());
    }
    worst
}

fn observed_order(e_h: f64, e_h2: f64) -> f64 {
    (e_h / e_h2).log2()
}

#[test]
fn rk4_converges_at_fourth_order() {
    let e1 = error_at_step(Rk4::new(0.01));
    let e2 = error_at_step(Rk4::new(0.005));
    let p = observed_order(e1, e2);
    assert!((p - 4.0).abs() < 0.15, "observed order {p}");
}

fn fixed_dopri(h: f64) -> Dopri5<f64, 2> {
    // Tolerances so loose every step is accepted, h_min = h_max = h: a fixed step.
    let tol = Tolerances::new(1e9, [1e9; 2], h, h)
        .unwrap()
        .with_max_steps(1_000_000);
    Dopri5::new(tol)
}

#[test]
fn dormand_prince_converges_at_fifth_order() {
    let e1 = error_at_step(fixed_dopri(0.05));
    let e2 = error_at_step(fixed_dopri(0.025));
    let p = observed_order(e1, e2);
    assert!((p - 5.0).abs() < 0.3, "observed order {p}");
}

#[test]
fn rosenbrock_fixed_step_converges_at_second_order() {
    let e1 = error_at_step(Rosenbrock::fixed(RosenbrockMethod::Ros23, 0.004));
    let e2 = error_at_step(Rosenbrock::fixed(RosenbrockMethod::Ros23, 0.002));
    let p = observed_order(e1, e2);
    assert!((p - 2.0).abs() < 0.15, "observed order {p}");
}

#[test]
fn rodas4_fixed_step_converges_at_fourth_order() {
    let e1 = error_at_step(Rosenbrock::fixed(RosenbrockMethod::Rodas4, 0.02));
    let e2 = error_at_step(Rosenbrock::fixed(RosenbrockMethod::Rodas4, 0.01));
    let p = observed_order(e1, e2);
    assert!((p - 4.0).abs() < 0.3, "observed order {p}");
}

/// y' = −(y − sin t) + cos t with y(0) = 0 has y = sin t: the explicit time
/// dependence enters through ∂f/∂t, so a wrong γ_i shows here (non-stiff, so that
/// no order reduction hides it).
struct NonAutonomous;
impl System<f64, 1> for NonAutonomous {
    fn rhs(&self, t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = -(y[0] - t.sin()) + t.cos();
    }
    fn jacobian(&self, t: f64, _y: &[f64; 1], j: &mut [[f64; 1]; 1], dt: &mut [f64; 1]) -> bool {
        j[0][0] = -1.0;
        dt[0] = t.cos() - t.sin();
        true
    }
}

#[test]
fn rosenbrock_methods_keep_their_order_with_explicit_time_dependence() {
    for (method, order, h) in [
        (RosenbrockMethod::Ros23, 2.0, 0.02),
        (RosenbrockMethod::Rodas4, 4.0, 0.05),
    ] {
        let err = |h: f64| {
            let mut r = Rosenbrock::fixed(method, h);
            let (mut t, mut y) = (0.0, [0.0]);
            r.advance(&NonAutonomous, &mut t, &mut y, 2.0).unwrap();
            (y[0] - 2.0f64.sin()).abs()
        };
        let p = observed_order(err(h), err(h / 2.0));
        assert!((p - order).abs() < 0.35, "{method:?}: observed order {p}");
    }
}

#[test]
fn dense_output_between_steps_is_as_accurate_as_the_steps() {
    // Samples every 1 ms, steps several times longer: the samples come from the
    // interpolant.
    let sys = Oscillator { w: 7.0, z: 0.1 };
    for method in [RosenbrockMethod::Ros23, RosenbrockMethod::Rodas4] {
        let tol = Tolerances::new(1e-6, [1e-6; 2], 1e-12, 0.5).unwrap();
        let mut dense = Rosenbrock::adaptive(method, tol);
        let mut cut = Rosenbrock::adaptive(method, tol).with_dense_output(false);
        let (mut t, mut y) = (0.0, [1.0, 0.0]);
        let (mut tc, mut yc) = (0.0, [1.0, 0.0]);
        let (mut worst, mut worst_cut) = (0.0f64, 0.0f64);
        for k in 1..=2000 {
            let tk = 1e-3 * f64::from(k);
            dense.advance(&sys, &mut t, &mut y, tk).unwrap();
            cut.advance(&sys, &mut tc, &mut yc, tk).unwrap();
            assert_eq!(t, tk);
            worst = worst.max((y[0] - sys.exact(tk)).abs());
            worst_cut = worst_cut.max((yc[0] - sys.exact(tk)).abs());
        }
        let (sd, sc) = (dense.stats(), cut.stats());
        assert!(
            sd.steps * 3 < sc.steps,
            "{method:?}: dense {sd:?}, cut {sc:?}"
        );
        // The bounds of the tolerance test above (error per step control gathers
        // the local errors of all steps): the interpolant adds nothing beyond them.
        let bound = match method {
            RosenbrockMethod::Ros23 => 1000.0 * 1e-6,
            RosenbrockMethod::Rodas4 => 100.0 * 1e-6,
        };
        assert!(
            worst < bound && worst_cut < bound,
            "{method:?}: dense-output error {worst:e}, cut steps {worst_cut:e}"
        );
    }
}

#[test]
fn adaptive_methods_meet_their_tolerance_on_the_oscillator() {
    for rtol in [1e-5, 1e-8] {
        let tol = Tolerances::new(rtol, [rtol; 2], 1e-12, 0.1).unwrap();
        let e_dp = error_at_step(Dopri5::new(tol));
        let e_rb = error_at_step(Rosenbrock::adaptive(RosenbrockMethod::Ros23, tol));
        let e_r4 = error_at_step(Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol));
        assert!(e_r4 < 100.0 * rtol, "rodas4 error {e_r4} at rtol {rtol}");
        assert!(e_dp < 100.0 * rtol, "dopri5 error {e_dp} at rtol {rtol}");
        // Second order under error-per-step control: the global error gathers the
        // local errors of ~(1/rtol)^(1/3) steps.
        assert!(
            e_rb < 1000.0 * rtol,
            "rosenbrock error {e_rb} at rtol {rtol}"
        );
    }
}

/// A stiff linear test problem y' = −λ (y − cos t), λ = 1e6: explicit methods need
/// h < 2.8/λ, the L-stable method does not.
struct StiffRelaxation;
impl System<f64, 1> for StiffRelaxation {
    fn rhs(&self, t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = -1e6 * (y[0] - t.cos());
    }
    fn jacobian(&self, t: f64, _y: &[f64; 1], j: &mut [[f64; 1]; 1], dt: &mut [f64; 1]) -> bool {
        j[0][0] = -1e6;
        dt[0] = -1e6 * t.sin();
        true
    }
}

#[test]
fn rosenbrock_takes_large_steps_on_a_stiff_problem() {
    let tol = Tolerances::new(1e-6, [1e-8], 1e-14, 0.1).unwrap();
    for method in [RosenbrockMethod::Ros23, RosenbrockMethod::Rodas4] {
        let mut integ = Rosenbrock::adaptive(method, tol);
        let mut y = [1.0];
        let mut t = 0.0;
        integ
            .advance(&StiffRelaxation, &mut t, &mut y, 1.0)
            .unwrap();
        // Slow manifold: y ≈ cos t + sin t / λ.
        // Rodas4 loses an order on this Prothero–Robinson problem (its known order
        // reduction); both stay within ten times the tolerance.
        let e = (y[0] - (1.0f64.cos() + 1.0f64.sin() / 1e6)).abs();
        assert!(e < 1e-5, "{method:?}: error {e:e}, {:?}", integ.stats());
        assert!(
            integ.stats().steps < 2_000,
            "{method:?}: {:?}",
            integ.stats()
        );
    }
}

#[test]
fn a_stiff_method_refuses_a_system_without_a_jacobian() {
    let tol = Tolerances::new(1e-6, [1e-6], 1e-12, 0.1).unwrap();
    let mut r = Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol);
    let (mut t, mut y) = (0.0, [1.0]);
    assert_eq!(
        r.advance(&BlowUp, &mut t, &mut y, 0.5),
        Err(OdeError::NoJacobian)
    );
}

fn baseline_hem() -> HemParams<f64> {
    HemParams::new(HemRaw::baseline()).unwrap()
}

/// Transmitted force sampled over three cycles of a ±1 mm, 11 Hz stroke (the
/// decoupler reaches its end stops every half cycle).
fn saturated_force_history<I: Integrator<f64, HEM_STATES, Shaker<f64>>>(integ: &mut I) -> Vec<f64> {
    let shaker = Shaker {
        hem: baseline_hem(),
        amplitude: 1e-3,
        omega: 2.0 * std::f64::consts::PI * 11.0,
    };
    let mut y = [0.0; HEM_STATES];
    let mut t = 0.0;
    let mut out = Vec::new();
    for k in 1..=300 {
        let tk = k as f64 * (3.0 / 11.0) / 300.0;
        integ.advance(&shaker, &mut t, &mut y, tk).unwrap();
        out.push(shaker.transmitted_force(tk, &y));
    }
    out
}

#[test]
fn stiff_method_on_a_decoupler_saturated_stroke_agrees_with_a_tight_reference() {
    let hem = baseline_hem();
    let atol = hem.fluid_atol(1e-3, 1e-10);
    let tol_ref = Tolerances::new(1e-10, atol, 1e-16, 1e-4).unwrap();
    let mut reference = Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol_ref);
    let f_ref = saturated_force_history(&mut reference);
    let atol = hem.fluid_atol(1e-3, 1e-6);
    let tol = Tolerances::new(1e-5, atol, 1e-14, 1e-3).unwrap();
    let scale = f_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut evals = 0;
    for method in [RosenbrockMethod::Ros23, RosenbrockMethod::Rodas4] {
        let mut working = Rosenbrock::adaptive(method, tol);
        let f = saturated_force_history(&mut working);
        let worst = f
            .iter()
            .zip(&f_ref)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(
            worst < 1e-3 * scale,
            "{method:?}: worst {worst} vs scale {scale}"
        );
        evals = working.stats().rhs_evals;
    }
    // The explicit method needs many more evaluations on the same stroke.
    let mut explicit = Dopri5::new(tol);
    let f_dp = saturated_force_history(&mut explicit);
    let worst_dp = f_dp
        .iter()
        .zip(&f_ref)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(worst_dp < 1e-3 * scale, "dopri5 worst {worst_dp}");
    let (ne, ns) = (explicit.stats().rhs_evals, evals);
    assert!(ne > ns, "explicit {ne} vs stiff {ns} evaluations");
}

/// y' = y²: blows up at t = 1 from y(0) = 1.
struct BlowUp;
impl System<f64, 1> for BlowUp {
    fn rhs(&self, _t: f64, y: &[f64; 1], d: &mut [f64; 1]) {
        d[0] = y[0] * y[0];
    }
}

#[test]
fn a_blow_up_is_a_typed_error_with_its_time() {
    let mut rk = Rk4::new(1e-3);
    let mut y = [1.0];
    let mut t = 0.0;
    match rk.advance(&BlowUp, &mut t, &mut y, 2.0) {
        Err(OdeError::NonFinite { t, index }) => {
            assert_eq!(index, 0);
            assert!(t > 0.99 && t < 1.1, "t = {t}");
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let tol = Tolerances::new(1e-6, [1e-6], 1e-12, 0.1).unwrap();
    let mut dp = Dopri5::new(tol);
    let mut y = [1.0];
    let mut t = 0.0;
    let r = dp.advance(&BlowUp, &mut t, &mut y, 2.0);
    assert!(
        matches!(
            r,
            Err(OdeError::NonFinite { .. }) | Err(OdeError::StepSizeTooSmall { .. })
        ),
        "{r:?}"
    );
    let e = r.unwrap_err();
    let t_fail = match e {
        OdeError::NonFinite { t, .. } | OdeError::StepSizeTooSmall { t, .. } => t,
        _ => f64::NAN,
    };
    assert!((0.9..1.1).contains(&t_fail), "{e:?}");
}

#[test]
fn reversed_span_and_step_budget_are_errors() {
    let sys = Oscillator { w: 1.0, z: 0.0 };
    let mut rk = Rk4::new(0.1);
    let mut y = [1.0, 0.0];
    let mut t = 1.0;
    assert_eq!(
        rk.advance(&sys, &mut t, &mut y, 0.0),
        Err(OdeError::InvalidSpan)
    );
    let tol = Tolerances::new(1e-10, [1e-10; 2], 1e-12, 1e-3)
        .unwrap()
        .with_max_steps(10);
    let mut dp = Dopri5::new(tol);
    let mut t = 0.0;
    assert!(matches!(
        dp.advance(&sys, &mut t, &mut y, 1.0),
        Err(OdeError::StepBudgetExhausted { .. })
    ));
}
