//! The state machine, the validation of values, and Co-Simulation's step
//! against independent checks (convergence order of the inputs' paths, the
//! output derivatives against differences in time).

use super::*;
use hemopt_core::hem::{HemParams, HemRaw};

use crate::vars::{VR_DERIVATIVES, VR_FORCES, VR_HEM, VR_STATES, VR_V, VR_X};

fn values() -> Values {
    Values::new(HemRaw::baseline(), [1e-6, 1e-7]).unwrap()
}

fn started(kind: Kind) -> Instance {
    let mut i = Instance::new(kind, values());
    i.setup_experiment(None, 0.0).unwrap();
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    if kind == Kind::ModelExchange {
        i.new_discrete_states().unwrap();
        i.enter_continuous_time_mode().unwrap();
    }
    i
}

fn vr_of(name: &str) -> u32 {
    crate::vars::VARIABLES
        .iter()
        .find(|v| v.name() == name)
        .map(|v| v.vr())
        .unwrap()
}

#[test]
fn model_exchange_gives_the_cores_derivatives_and_forces() {
    let mut i = started(Kind::ModelExchange);
    let s = [10.0, 2e4, -3e3, 1e-5, -2e-5, 3e-6, 1e-4];
    i.set_states(&s).unwrap();
    i.set_reals(&[VR_X, VR_V], &[2e-4, 0.03]).unwrap();
    let hem = HemParams::new(HemRaw::<f64>::baseline()).unwrap();
    let mut ds = [0.0; HEM_STATES];
    hem.fluid_derivatives(&s, 0.03, &mut ds);
    assert_eq!(i.derivatives(HEM_STATES).unwrap(), ds);
    for (k, d) in ds.iter().enumerate() {
        assert_eq!(i.get_real(VR_DERIVATIVES + k as u32).unwrap(), *d);
        assert_eq!(i.get_real(VR_STATES + k as u32).unwrap(), s[k]);
    }
    assert_eq!(
        i.get_real(VR_FORCES).unwrap(),
        hem.transmitted_force(&s, 2e-4, 0.03)
    );
    assert_eq!(
        i.get_real(VR_FORCES + 1).unwrap(),
        hem.upper_force(&s, 2e-4, 0.03)
    );
    assert_eq!(i.nominals(HEM_STATES).unwrap(), hem.fluid_atol(1e-3, 1.0));
    assert!(i.states(6).is_err());
    assert!(i.set_states(&[0.0; 6]).is_err());
    assert!(i.event_indicators(0).is_ok());
    assert!(i.event_indicators(1).is_err());
}

#[test]
fn parameters_are_validated_as_the_hem_table_is() {
    let mut i = Instance::new(Kind::CoSimulation, values());
    let c_1 = vr_of("c_1");
    let e = i.set_reals(&[c_1], &[-2e-11]).unwrap_err();
    assert_eq!(
        e.0,
        HemParams::new(HemRaw {
            c_1: -2e-11,
            ..HemRaw::baseline()
        })
        .unwrap_err()
        .to_string()
    );
    assert!(e.0.contains("hem.c_1"), "{e}");
    assert_eq!(i.values(), &values(), "a refused call changes nothing");
    // a_b must stay below A_m: one call that moves both is taken whole
    let (a_m, a_b) = (vr_of("a_m"), vr_of("a_b"));
    assert!(i
        .set_reals(&[a_m], &[1.0e-3])
        .unwrap_err()
        .0
        .contains("hem.a_b"));
    i.set_reals(&[a_b, a_m, VR_HEM], &[0.5e-3, 2.0e-3, 4e5])
        .unwrap();
    assert_eq!(i.values().raw().a_m, 2.0e-3);
    assert_eq!(i.values().raw().k_r, 4e5);
    // NaN, outputs and unknown references
    assert!(i
        .set_reals(&[VR_X], &[f64::NAN])
        .unwrap_err()
        .0
        .contains("finite"));
    assert!(i
        .set_reals(&[VR_FORCES], &[1.0])
        .unwrap_err()
        .0
        .contains("computed"));
    assert!(i.set_reals(&[999], &[1.0]).is_err());
    assert!(i.get_real(999).is_err());
    // the switches, the solver's tolerances
    assert!(i.set_integer(VR_DECOUPLER, 4).is_err());
    i.set_integer(VR_DECOUPLER, 2).unwrap();
    assert_eq!(i.get_integer(VR_DECOUPLER).unwrap(), 2);
    i.set_boolean(VR_BELL, false).unwrap();
    assert!(!i.get_boolean(VR_BELL).unwrap());
    assert!(i.set_reals(&[vr_of("cs_rtol")], &[0.0]).is_err());
    // fixed after initialization
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    assert!(i
        .set_reals(&[VR_HEM], &[5e5])
        .unwrap_err()
        .0
        .contains("cannot be set"));
    assert!(i.set_boolean(VR_BELL, true).is_err());
    i.set_reals(&[VR_X, VR_V], &[1e-4, 0.0]).unwrap();
    i.reset();
    assert_eq!(i.values(), &values());
    assert_eq!(i.mode(), Mode::Instantiated);
}

#[test]
fn calls_out_of_order_are_refused() {
    let mut i = Instance::new(Kind::CoSimulation, values());
    assert!(i.do_step(0.0, 1e-3).unwrap_err().0.contains("not allowed"));
    assert!(i.exit_initialization().is_err());
    assert!(i.terminate().is_err());
    assert!(i.set_time(0.0).unwrap_err().0.contains("Model Exchange"));
    let mut m = Instance::new(Kind::ModelExchange, values());
    assert!(m
        .do_step(0.0, 1e-3)
        .unwrap_err()
        .0
        .contains("Co-Simulation"));
    assert!(
        m.set_states(&[0.0; HEM_STATES]).is_err(),
        "before initialization"
    );
    m.enter_initialization().unwrap();
    assert!(m.enter_initialization().is_err());
    let mut c = started(Kind::CoSimulation);
    assert!(c
        .do_step(0.5, 1e-3)
        .unwrap_err()
        .0
        .contains("not the FMU's time"));
    assert!(c.do_step(0.0, -1e-3).is_err());
    assert!(c.do_step(0.0, f64::NAN).is_err());
    assert!(c.set_input_derivative(VR_V, 4, 1.0).is_err());
    assert!(c.set_input_derivative(VR_FORCES, 1, 1.0).is_err());
    assert!(c.output_derivative(VR_FORCES, 2).is_err());
    c.fail();
    assert!(c.do_step(0.0, 1e-3).unwrap_err().0.contains("error mode"));
    assert!(c.get_real(VR_FORCES).is_ok(), "reading stays possible");
    c.reset();
    assert_eq!(c.mode(), Mode::Instantiated);
}

/// Run a sine of `f` Hz in `x` (`v = ẋ`) through Co-Simulation for `cycles`
/// with `n` steps a cycle, giving the inputs' derivatives up to `order`; the
/// force at the end.
fn sine_run(f: f64, cycles: usize, n: usize, order: usize) -> f64 {
    let mut i = Instance::new(
        Kind::CoSimulation,
        Values::new(HemRaw::baseline(), [1e-11, 1e-12]).unwrap(),
    );
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    let (a, w) = (1e-3, 2.0 * std::f64::consts::PI * f);
    let h = 1.0 / (f * n as f64);
    for k in 0..cycles * n {
        let t = k as f64 * h;
        let (s, c) = (w * t).sin_cos();
        i.set_reals(&[VR_X, VR_V], &[a * s, a * w * c]).unwrap();
        // derivatives of v = aω cos ωt: −aω² sin, −aω³ cos, aω⁴ sin
        let dv = [-a * w * w * s, -a * w.powi(3) * c, a * w.powi(4) * s];
        for (o, d) in dv.iter().enumerate().take(order) {
            i.set_input_derivative(VR_V, o as i32 + 1, *d).unwrap();
        }
        i.do_step(t, h).unwrap();
    }
    let t = (cycles * n) as f64 * h;
    i.set_reals(&[VR_X, VR_V], &[a * (w * t).sin(), a * w * (w * t).cos()])
        .unwrap();
    i.get_real(VR_FORCES).unwrap()
}

/// The inputs' paths converge at their order: a held `v` with error O(h), one
/// derivative O(h²), two O(h³).
#[test]
fn input_derivatives_raise_the_order_of_the_step() {
    // (Coarser steps than 1/128 of the cycle ring the bell passage's 1 kHz
    // mode with a held input, before the order shows.)
    let reference = sine_run(20.0, 1, 512, 3);
    for order in 0..3 {
        let e1 = (sine_run(20.0, 1, 128, order) - reference).abs();
        let e2 = (sine_run(20.0, 1, 256, order) - reference).abs();
        let p = (e1 / e2).log2();
        assert!(
            p > order as f64 + 0.7 && p < order as f64 + 1.5,
            "order {order}: errors {e1:e}, {e2:e}, observed order {p:.2}"
        );
    }
}

#[test]
fn output_derivatives_match_differences_in_time() {
    let tight = Values::new(HemRaw::baseline(), [1e-12, 1e-13]).unwrap();
    let mut i = Instance::new(Kind::CoSimulation, tight);
    i.enter_initialization().unwrap();
    i.exit_initialization().unwrap();
    let (a, w) = (1e-3, 2.0 * std::f64::consts::PI * 30.0);
    // x = a sin ωt and its first two derivatives, v = ẋ and its first two
    let at = |t: f64| {
        let (s, c) = (w * t).sin_cos();
        (
            [a * s, a * w * c, -a * w * w * s],
            [a * w * c, -a * w * w * s, -a * w.powi(3) * c],
        )
    };
    let set = |i: &mut Instance, t: f64| {
        let (x, v) = at(t);
        i.set_reals(&[VR_X, VR_V], &[x[0], v[0]]).unwrap();
        for o in 1..3 {
            i.set_input_derivative(VR_X, o as i32, x[o]).unwrap();
            i.set_input_derivative(VR_V, o as i32, v[o]).unwrap();
        }
    };
    let (t0, steps) = (0.0123, 40);
    let h = t0 / steps as f64;
    for k in 0..steps {
        set(&mut i, k as f64 * h);
        i.do_step(k as f64 * h, h).unwrap();
    }
    set(&mut i, t0);
    let vrs = [
        VR_FORCES,
        VR_FORCES + 1,
        VR_FORCES + 2,
        VR_STATES + 1,
        VR_DERIVATIVES + 4,
    ];
    let rates: Vec<f64> = vrs
        .iter()
        .map(|&r| i.output_derivative(r, 1).unwrap())
        .collect();
    let mut f = vec![vrs
        .iter()
        .map(|&r| i.get_real(r).unwrap())
        .collect::<Vec<f64>>()];
    let d = 1e-6;
    for k in 0..2 {
        let t = t0 + k as f64 * d;
        set(&mut i, t);
        i.do_step(t, d).unwrap();
        set(&mut i, t + d);
        f.push(vrs.iter().map(|&r| i.get_real(r).unwrap()).collect());
    }
    for (j, r) in rates.iter().enumerate() {
        // second-order one-sided difference
        let fd = (-3.0 * f[0][j] + 4.0 * f[1][j] - f[2][j]) / (2.0 * d);
        assert!(
            (fd - r).abs() <= 1e-5 * r.abs(),
            "{}: {r:e} against {fd:e}",
            vrs[j]
        );
    }
}

#[test]
fn a_step_that_fails_leaves_the_state_at_its_start() {
    let mut i = started(Kind::CoSimulation);
    // a velocity path that explodes within the step: the fluid becomes
    // non-finite and Rodas4 gives up
    i.set_reals(&[VR_V], &[1e300]).unwrap();
    i.set_input_derivative(VR_V, 3, 1e308).unwrap();
    let before = i.snapshot();
    let e = i.do_step(0.0, 1.0).unwrap_err();
    assert!(e.0.contains("Rodas4 failed"), "{e}");
    assert_eq!(i.snapshot().s, before.s);
    assert_eq!(i.time(), 0.0);
}

#[test]
fn directional_derivatives_are_the_partials_times_the_seed() {
    let mut i = started(Kind::ModelExchange);
    i.set_states(&[5.0, 1e4, 2e3, 1e-5, 2e-5, -1e-6, 2e-5])
        .unwrap();
    i.set_reals(&[VR_X, VR_V], &[1e-4, 0.01]).unwrap();
    let k_r = i.values().raw().k_r;
    let c_r = i.values().raw().c_r;
    let d = i
        .directional_derivative(&[VR_FORCES], &[VR_X, VR_V], &[2.0, 3.0])
        .unwrap();
    assert!((d[0] - (2.0 * k_r + 3.0 * c_r)).abs() <= 1e-9 * d[0].abs());
    let d = i
        .directional_derivative(&[VR_STATES + 2], &[VR_STATES + 2], &[1.5])
        .unwrap();
    assert_eq!(d, vec![1.5]);
    assert!(i
        .directional_derivative(&[VR_HEM], &[VR_X], &[1.0])
        .is_err());
    assert!(i
        .directional_derivative(&[VR_FORCES], &[VR_HEM], &[1.0])
        .is_err());
}
