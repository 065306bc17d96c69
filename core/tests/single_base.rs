//! Model No. 3 on a moving base (`docs/model.md` §21) is model No. 3 seen from the
//! moving frame: integrated in the ground's frame instead (the mass's absolute
//! displacement as state, the compression `x_e = z + u_b(t)` formed from it), the
//! compression must come out the same; and the production path (Rosenbrock with
//! the structured solve, whose `∂f/∂t` carries the base's jerk) agrees with both.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)] // test code may fail loudly

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{HemParams, HemRaw, HEM_STATES};
use hemopt_core::ode::{Dopri5, Integrator, Rosenbrock, RosenbrockMethod, System, Tolerances};
use hemopt_core::single::{BaseMotion, SingleMount, SINGLE_STATES};

/// Upward base displacement `U sin ωt`.
#[derive(Debug, Clone, Copy)]
struct Sine {
    u: f64,
    w: f64,
}

impl Sine {
    fn displacement(&self, t: f64) -> (f64, f64) {
        (
            self.u * (self.w * t).sin(),
            self.u * self.w * (self.w * t).cos(),
        )
    }
}

impl BaseMotion<f64> for Sine {
    fn acceleration(&self, t: f64) -> (f64, f64) {
        let w = self.w;
        (
            -self.u * w * w * (w * t).sin(),
            -self.u * w * w * w * (w * t).cos(),
        )
    }
}

/// The same mass and mount in the ground's frame: state `[z, ż, fluid]`, `z` the
/// mass's absolute displacement downward, into the mount.
struct Absolute {
    m: SingleMount<f64>,
    base: Sine,
}

impl System<f64, SINGLE_STATES> for Absolute {
    fn rhs(&self, t: f64, y: &[f64; SINGLE_STATES], dydt: &mut [f64; SINGLE_STATES]) {
        let (u, du) = self.base.displacement(t);
        // Upward base motion compresses the mount.
        let (x, v) = (y[0] + u, y[1] + du);
        let s = SingleMount::<f64>::fluid(y);
        let hem = self.m.hem();
        let mut ds = [0.0; HEM_STATES];
        hem.fluid_derivatives(&s, v, &mut ds);
        dydt[0] = y[1];
        dydt[1] = (self.m.force(t) - hem.upper_force(&s, x, v)) / self.m.mass();
        dydt[2..].copy_from_slice(&ds);
    }
}

fn still_model() -> SingleMount<f64> {
    let hem = HemParams::new(HemRaw::<f64>::baseline()).unwrap();
    let forcing = OrderCoeffs {
        a1: 1e-3,
        a2: -0.02365 / 3.0,
        a3: -0.01267 / 3.0,
        a4: 2e-3,
    };
    SingleMount::new(hem, 46.5, forcing, SpeedProfile::constant(800.0).unwrap()).unwrap()
}

#[test]
fn model_three_on_a_moving_base_is_model_three_in_the_ground_s_frame() {
    // 2 mm at 9 Hz: the decoupler reaches its stops, the bell plate works.
    let base = Sine {
        u: 2e-3,
        w: 2.0 * std::f64::consts::PI * 9.0,
    };
    let still = still_model();
    let moving = still.on_base(base);
    let abs = Absolute { m: still, base };
    let atol = still.atol(1e-3, 1e-9);
    let tol = Tolerances::new(1e-10, atol, 1e-14, 1e-4).unwrap();
    let mut rel_int = Dopri5::new(tol);
    let mut abs_int = Dopri5::new(tol);
    let mut ros = Rosenbrock::adaptive(RosenbrockMethod::Rodas4, tol);
    let (mut tr, mut ta, mut tp) = (0.0, 0.0, 0.0);
    let mut yr = [0.0; SINGLE_STATES];
    let mut yp = [0.0; SINGLE_STATES];
    let mut ya = [0.0; SINGLE_STATES];
    // At rest in the mount's frame: the mass moves down as fast as the base rises.
    ya[1] = -base.displacement(0.0).1;
    let mut peak = 0.0f64;
    for k in 1..=300 {
        let t = k as f64 * 1e-3;
        rel_int.advance(&moving, &mut tr, &mut yr, t).unwrap();
        abs_int.advance(&abs, &mut ta, &mut ya, t).unwrap();
        ros.advance(&moving, &mut tp, &mut yp, t).unwrap();
        let x_abs = ya[0] + base.displacement(t).0;
        peak = peak.max(yr[0].abs());
        assert!((yr[0] - x_abs).abs() < 1e-8, "t {t}: {} vs {x_abs}", yr[0]);
        assert!(
            (yp[0] - yr[0]).abs() < 1e-8,
            "t {t}: {} vs {}",
            yp[0],
            yr[0]
        );
        for j in 2..SINGLE_STATES {
            let scale = atol[j] * 1e9;
            assert!((yr[j] - ya[j]).abs() < 1e-5 * scale, "t {t}, state {j}");
        }
    }
    assert!(peak > 2e-4, "the base moves the mount: {peak}");
}

#[test]
fn the_time_derivative_carries_the_base_s_jerk() {
    let base = Sine {
        u: 2e-3,
        w: 2.0 * std::f64::consts::PI * 9.0,
    };
    let moving = still_model().on_base(base);
    let mut y = [0.0; SINGLE_STATES];
    y[0] = 3e-4;
    y[1] = -0.02;
    let mut jac = [[0.0; SINGLE_STATES]; SINGLE_STATES];
    let mut dfdt = [0.0; SINGLE_STATES];
    for t in [0.013, 0.052, 0.1] {
        assert!(moving.jacobian(t, &y, &mut jac, &mut dfdt));
        let h = 1e-6;
        let (mut fp, mut fm) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
        moving.rhs(t + h, &y, &mut fp);
        moving.rhs(t - h, &y, &mut fm);
        let fd = (fp[1] - fm[1]) / (2.0 * h);
        let jerk = base.acceleration(t).1;
        assert!(jerk.abs() > 1.0, "the base jerks at {t}: {jerk}");
        assert!(
            (dfdt[1] - fd).abs() < 1e-5 * fd.abs(),
            "t {t}: {} vs {fd}",
            dfdt[1]
        );
    }
}
