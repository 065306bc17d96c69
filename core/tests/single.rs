//! Model No. 3: its analytic Jacobian against central differences, the structured
//! solve against a dense LU, its power balance with the mount's fluid energy, and
//! the ECU path (f32, fixed step, structured solve) against the f64
//! error-controlled reference.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)] // test code may fail loudly

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{Decoupler, DesignRatios, HemParams, HemRaw};
use hemopt_core::linalg::{lu_factor, lu_solve};
use hemopt_core::objective::{band_limited_mean_square, Window};
use hemopt_core::ode::{
    Integrator, LinearSolve, Rosenbrock, RosenbrockMethod, StepMode, System, Tolerances, Work,
};
use hemopt_core::single::{ecu_integrator, SingleMount, SingleSolve, SINGLE_STATES};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn forcing() -> OrderCoeffs<f64> {
    OrderCoeffs {
        a1: 1e-3,
        a2: -0.02365 / 3.0,
        a3: -0.01267 / 3.0,
        a4: 2e-3,
    }
}

fn model(raw: HemRaw<f64>, ratios: [f64; 5]) -> SingleMount<f64> {
    let hem = HemParams::new(raw)
        .unwrap()
        .with_design(&DesignRatios::new(ratios).unwrap())
        .unwrap();
    let profile = SpeedProfile::run_up(1000.0, 5000.0, 0.1, 1.0)
        .unwrap()
        .with_fade_in(0.05)
        .unwrap();
    SingleMount::new(hem, 46.5, forcing(), profile).unwrap()
}

fn uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

fn random_state(rng: &mut Xoshiro256PlusPlus) -> [f64; SINGLE_STATES] {
    let mut y = [0.0; SINGLE_STATES];
    let scale = [2e-3, 0.5, 2e5, 2e5, 2e4, 2e-5, 2e-5, 2e-5, 5.5e-4];
    for (o, s) in y.iter_mut().zip(scale) {
        *o = uniform(rng, -s, s);
    }
    y
}

fn variants() -> [HemRaw<f64>; 4] {
    let b = HemRaw::<f64>::baseline();
    [
        b,
        HemRaw { bell: false, ..b },
        HemRaw {
            decoupler: Decoupler::Free,
            ..b
        },
        HemRaw {
            decoupler: Decoupler::Locked,
            ..b
        },
    ]
}

#[test]
fn analytic_jacobian_matches_central_differences_for_every_mount_variant() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    for raw in variants() {
        for ratios in [
            [1.0; 5],
            [0.5, 0.5, 2.0, 0.5, 0.5],
            [2.0, 2.0, 0.5, 2.0, 2.0],
        ] {
            let m = model(raw, ratios);
            for _ in 0..60 {
                let y = random_state(&mut rng);
                let t = uniform(&mut rng, 0.0, 1.2);
                let mut dense = [[0.0; SINGLE_STATES]; SINGLE_STATES];
                let mut dfdt = [0.0; SINGLE_STATES];
                assert!(m.jacobian(t, &y, &mut dense, &mut dfdt));
                for col in 0..SINGLE_STATES {
                    let hcol = 1e-6 * y[col].abs().max(1e-12);
                    let (mut yp, mut ym) = (y, y);
                    yp[col] += hcol;
                    ym[col] -= hcol;
                    let (mut fp, mut fm) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
                    m.rhs(t, &yp, &mut fp);
                    m.rhs(t, &ym, &mut fm);
                    for row in 0..SINGLE_STATES {
                        let fd = (fp[row] - fm[row]) / (yp[col] - ym[col]);
                        let an = dense[row][col];
                        // A difference of a row loses the digits of its largest
                        // terms: allow 1e4 roundings of their size over the step.
                        let row_size: f64 = dense[row]
                            .iter()
                            .zip(y.iter())
                            .map(|(a, v)| (a * v).abs())
                            .sum::<f64>()
                            + fp[row].abs();
                        let tol = 1e-4 * an.abs().max(fd.abs()) + 1e-12 * row_size / hcol;
                        assert!(
                            (fd - an).abs() <= tol,
                            "{raw:?} ratios {ratios:?}: J[{row}][{col}] = {an:e}, differences {fd:e}"
                        );
                    }
                }
                // ∂f/∂t
                let ht = 1e-7;
                let (mut fp, mut fm) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
                m.rhs(t + ht, &y, &mut fp);
                m.rhs(t - ht, &y, &mut fm);
                for row in 0..SINGLE_STATES {
                    let fd = (fp[row] - fm[row]) / (2.0 * ht);
                    assert!(
                        (fd - dfdt[row]).abs() <= 1e-5 * dfdt[row].abs().max(1.0),
                        "T[{row}]: {fd} vs {}",
                        dfdt[row]
                    );
                }
            }
        }
    }
}

#[test]
fn structured_solve_equals_a_dense_lu_solve() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    for raw in variants() {
        let m = model(raw, [0.5, 0.5, 2.0, 0.5, 0.5]);
        for _ in 0..100 {
            let y = random_state(&mut rng);
            let t = uniform(&mut rng, 0.0, 1.2);
            let g = uniform(&mut rng, 1e-7, 5e-5);
            let mut solver = SingleSolve::default();
            let mut dfdt = [0.0; SINGLE_STATES];
            solver.jacobian(&m, t, &y, &mut dfdt).unwrap();
            assert!(solver.factor(&m, g));
            let b0 = random_state(&mut rng);
            let mut k = b0;
            solver.solve(&m, &mut k);
            let mut a = m.dense_jacobian(solver.linearization());
            for (i, row) in a.iter_mut().enumerate() {
                for (jj, e) in row.iter_mut().enumerate() {
                    *e = if i == jj { 1.0 } else { 0.0 } - g * *e;
                }
            }
            let a0 = a;
            let mut piv = [0usize; SINGLE_STATES];
            assert!(lu_factor(&mut a, &mut piv));
            let mut b = b0;
            lu_solve(&a, &piv, &mut b);
            // Compare residuals row by row, each against the size of its terms.
            for (i, row) in a0.iter().enumerate() {
                let (mut r, mut size) = (-b0[i], b0[i].abs());
                for (u, v) in row.iter().zip(k.iter()) {
                    r += u * v;
                    size += (u * v).abs();
                }
                assert!(
                    r.abs() <= 1e-12 * size,
                    "row {i}: residual {r:e} of {size:e}"
                );
                assert!(
                    (k[i] - b[i]).abs() <= 1e-6 * b[i].abs() + 1e-9 * size,
                    "k[{i}] = {:e} vs dense {:e}",
                    k[i],
                    b[i]
                );
            }
        }
    }
}

#[test]
fn ecu_integrator_takes_the_steps_of_the_dense_fixed_step_method() {
    // The same formula; only the linear algebra differs.
    let m = model(HemRaw::baseline(), [1.0; 5]);
    let mut ecu = ecu_integrator(2e-5);
    let mut dense = Rosenbrock::fixed(RosenbrockMethod::Ros23, 2e-5);
    let (mut ya, mut yb) = ([0.0; SINGLE_STATES], [0.0; SINGLE_STATES]);
    let (mut ta, mut tb) = (0.0, 0.0);
    for k in 1..=400 {
        let t_next = f64::from(k) * 5e-4;
        ecu.advance(&m, &mut ta, &mut ya, t_next).unwrap();
        dense.advance(&m, &mut tb, &mut yb, t_next).unwrap();
    }
    let fa = m.transmitted_force(&ya);
    let fb = m.transmitted_force(&yb);
    assert!((fa - fb).abs() < 1e-6 * fb.abs().max(1.0), "{fa} vs {fb}");
    assert_eq!(ecu.stats().steps, 400 * 25);
    assert!(matches!(ecu.mode(), StepMode::Fixed(_)));
}

#[test]
fn ecu_path_tracks_the_adaptive_reference_in_f32() {
    let m64 = model(HemRaw::baseline(), [1.0; 5]);
    let window = Window::new(2000.0, 200.0, 0.1, 0.4).unwrap();
    let atol = m64.atol(1e-3, 1e-7);
    let mut adaptive = Rosenbrock::adaptive(
        RosenbrockMethod::Rodas4,
        Tolerances::new(1e-8, atol, 1e-14, 5e-4).unwrap(),
    );
    let j_ref = band_limited_mean_square(&m64, &mut adaptive, &window)
        .unwrap()
        .mean_square();
    let f = forcing();
    let hem = HemParams::new(HemRaw::<f32>::baseline()).unwrap();
    let profile = SpeedProfile::run_up(1000.0f32, 5000.0, 0.1, 1.0)
        .unwrap()
        .with_fade_in(0.05)
        .unwrap();
    let c = OrderCoeffs {
        a1: f.a1 as f32,
        a2: f.a2 as f32,
        a3: f.a3 as f32,
        a4: f.a4 as f32,
    };
    let m32 = SingleMount::new(hem, 46.5f32, c, profile).unwrap();
    let w32 = Window::new(2000.0f32, 200.0, 0.1, 0.4).unwrap();
    let mut ecu = ecu_integrator(2e-5f32);
    let j = band_limited_mean_square(&m32, &mut ecu, &w32)
        .unwrap()
        .mean_square();
    let rel = (f64::from(j) - j_ref) / j_ref;
    assert!(rel.abs() < 1e-3, "J = {j} vs {j_ref}: {rel:e}");
}

#[test]
fn the_energy_of_mass_rubber_and_fluid_changes_by_the_power_balance() {
    // E = ½ m v² + ½ K_r x² + the mount's fluid energy; along f, eqs. (1)–(10) give
    // dE/dt = F v − C_r v² − R_i,e Q_i² − R_d,e Q_d² − R_b,e q_rel (q_rel − A_b v),
    // with q_rel = Q_b + A_b v and each R,e the resistance at the state (written
    // here from the equations, not from the code). E is quadratic: the central
    // difference along f is exact up to rounding.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    for raw in variants() {
        let m = model(raw, [0.7, 1.4, 0.8, 1.6, 1.2]);
        let hem = m.hem();
        let p = *hem.raw();
        let energy = |y: &[f64; SINGLE_STATES]| {
            let [x, v, ..] = *y;
            0.5 * m.mass() * v * v
                + 0.5 * p.k_r * x * x
                + hem.fluid_energy(&SingleMount::<f64>::fluid(y))
        };
        for _ in 0..50 {
            let y = random_state(&mut rng);
            let t = uniform(&mut rng, 0.0, 1.2);
            let mut f = [0.0; SINGLE_STATES];
            m.rhs(t, &y, &mut f);
            let eps = 1e-4;
            let (mut yp, mut ym) = (y, y);
            for k in 0..SINGLE_STATES {
                yp[k] += eps * f[k];
                ym[k] -= eps * f[k];
            }
            let de = (energy(&yp) - energy(&ym)) / (2.0 * eps);
            let [x_e, v, p_b, p_1, p_2, q_b, q_i, q_d, x_d] = y;
            let r_i = p.r_i + p.r_i_turb * q_i.abs();
            let mut power = m.force(t) * v - p.c_r * v * v - r_i * q_i * q_i;
            power -= match raw.decoupler {
                Decoupler::Locked => 0.0,
                Decoupler::Free => p.r_d * q_d * q_d,
                Decoupler::Nonlinear => {
                    let stop = p.r_0 * ((x_d / p.x_0) * (q_d / p.q_0).atan()).exp();
                    (p.r_d + p.r_d_turb * q_d.abs() + stop) * q_d * q_d
                }
            };
            if raw.bell {
                let q_rel = q_b + p.a_b * v;
                power -= (p.r_b + p.r_b_turb * q_rel.abs()) * q_rel * q_b;
            }
            // The size of the balance: the power flows into each store.
            let mut flows = [
                p.k_r * x_e,
                m.mass() * v,
                p.c_1 * p_1,
                p.c_2 * p_2,
                p.i_i * q_i,
                p.i_d * q_d,
                0.0,
                p.c_b * p_b,
                p.i_b * q_b,
            ];
            for (w, k) in flows.iter_mut().zip([0, 1, 3, 4, 6, 7, 8, 2, 5]) {
                *w = (*w * f[k]).abs();
            }
            let size: f64 = flows.iter().sum();
            assert!(
                (de - power).abs() <= 1e-9 * size,
                "{raw:?}: dE/dt {de:e} against the power balance {power:e}"
            );
        }
    }
}
