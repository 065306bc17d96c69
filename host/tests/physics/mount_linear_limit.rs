//! The time-domain dynamic stiffness against closed forms in the linear limit.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code may fail loudly

use hemopt::dynstiff::{measure, DynStiffSettings};
use hemopt_core::hem::{Decoupler, HemParams, HemRaw};
use num_complex::Complex64 as C;

fn linear(decoupler: Decoupler, bell: bool) -> HemParams<f64> {
    let mut r = HemRaw::<f64>::baseline();
    r.r_i_turb = 0.0;
    r.r_d_turb = 0.0;
    r.r_b_turb = 0.0;
    r.decoupler = decoupler;
    r.bell = bell;
    HemParams::new(r).unwrap()
}

fn tight() -> DynStiffSettings {
    DynStiffSettings {
        rtol: 1e-11,
        atol_frac: 1e-12,
        ..DynStiffSettings::default()
    }
}

/// Closed form, decoupler locked, no bell plate:
/// K(ω) = K_r + jωC_r + jω A_p² / (jωC_1 + 1/(Z_i + 1/(jωC_2))), Z_i = R_i + jωI_i.
fn closed_form_locked(p: &HemRaw<f64>, f: f64) -> C {
    let w = 2.0 * std::f64::consts::PI * f;
    let j = C::new(0.0, 1.0);
    let zi = p.r_i + j * w * p.i_i;
    let branch = 1.0 / (zi + 1.0 / (j * w * p.c_2));
    p.k_r + j * w * p.c_r + j * w * p.a_p * p.a_m / (j * w * p.c_1 + branch)
}

/// Independent frequency-domain solution of the linearized eqs. (1)–(7) with a
/// free linear decoupler and the bell plate: unknowns [P_b, P_1, P_2, Q_b, Q_i, Q_d]
/// for X_e = 1, by complex Gaussian elimination.
#[allow(clippy::needless_range_loop)] // elimination reads best with indices
fn phasor_free_with_bell(p: &HemRaw<f64>, f: f64) -> C {
    let w = 2.0 * std::f64::consts::PI * f;
    let j = C::new(0.0, 1.0);
    let jw = j * w;
    let up = p.a_m - p.a_b; // pumping into the upper chamber
    let bp = p.a_p - up; // pumping into the bell chamber
    let z = C::new(0.0, 0.0);
    let o = C::new(1.0, 0.0);
    // Rows: (1) bell chamber, (2) upper, (3) lower, (4) track, (5) decoupler, (6) bell passage.
    let mut a = [
        [jw * p.c_b, z, z, -o, z, z],
        [z, jw * p.c_1, z, o, o, o],
        [z, z, jw * p.c_2, z, -o, -o],
        [z, -o, o, z, p.r_i + jw * p.i_i, z],
        [z, -o, o, z, z, p.r_d + jw * p.i_d],
        [o, -o, z, p.r_b + jw * p.i_b, z, z],
    ];
    let mut b = [bp * jw, up * jw, z, z, z, -(p.r_b * p.a_b * jw)];
    // Gaussian elimination with partial pivoting.
    for k in 0..6 {
        let piv = (k..6)
            .max_by(|&x, &y| a[x][k].norm().total_cmp(&a[y][k].norm()))
            .unwrap();
        a.swap(k, piv);
        b.swap(k, piv);
        for i in k + 1..6 {
            let m = a[i][k] / a[k][k];
            for jj in k..6 {
                let v = a[k][jj];
                a[i][jj] -= m * v;
            }
            let v = b[k];
            b[i] -= m * v;
        }
    }
    let mut x = [z; 6];
    for i in (0..6).rev() {
        let mut s = b[i];
        for jj in i + 1..6 {
            s -= a[i][jj] * x[jj];
        }
        x[i] = s / a[i][i];
    }
    let (pb, p1, p2, _qb, _qi, qd) = (x[0], x[1], x[2], x[3], x[4], x[5]);
    // Eq. (7) with A_d-fnc = A_d (free) and no turbulent terms.
    p.k_r + jw * p.c_r + (p.a_m - p.a_d) * (p1 - p2) + p.a_m * p2 + p.a_d * p.r_d * qd
        - (p.a_m - p.a_p) * pb
}

fn assert_close(k_time: (f64, f64), k_ref: C, f: f64, what: &str) {
    let kt = C::new(k_time.0, k_time.1);
    let rel = (kt - k_ref).norm() / k_ref.norm();
    assert!(
        rel < 1e-6,
        "{what} at {f} Hz: time domain {kt}, closed form {k_ref}, relative {rel:e}"
    );
}

#[test]
fn locked_linear_dynamic_stiffness_equals_the_closed_form_transfer_function() {
    let hem = linear(Decoupler::Locked, false);
    for f in [2.0, 6.9, 11.1, 15.0, 40.0, 120.0] {
        let p = measure(&hem, 1e-3, f, &tight()).unwrap();
        assert!(p.steady, "no steady state at {f} Hz");
        assert_close(
            (p.storage_n_per_m, p.loss_n_per_m),
            closed_form_locked(hem.raw(), f),
            f,
            "locked",
        );
    }
}

#[test]
fn free_linear_decoupler_with_bell_plate_equals_the_phasor_solution() {
    let hem = linear(Decoupler::Free, true);
    for f in [5.0, 30.0, 157.0, 230.0] {
        let p = measure(&hem, 1e-5, f, &tight()).unwrap();
        assert!(p.steady, "no steady state at {f} Hz");
        assert_close(
            (p.storage_n_per_m, p.loss_n_per_m),
            phasor_free_with_bell(hem.raw(), f),
            f,
            "free + bell",
        );
    }
}

#[test]
fn locked_curve_matches_the_baseline_reference_figures() {
    // Baseline §5.1, lumped model variant A, decoupler locked (no bell plate):
    // notch 469 kN/m at 6.9 Hz, loss peak 56° at 11.1 Hz, |K| peak 1397 kN/m at 15 Hz.
    let p = HemRaw::<f64>::baseline();
    let at = |f: f64| closed_form_locked(&p, f);
    let notch = at(6.9).norm() / 1e3;
    let peak = at(15.0).norm() / 1e3;
    let loss = at(11.1).arg().to_degrees();
    assert!((notch - 469.0).abs() < 0.02 * 469.0, "notch {notch}");
    assert!((peak - 1397.0).abs() < 0.02 * 1397.0, "peak {peak}");
    assert!((loss - 56.0).abs() < 2.0, "loss {loss}");
}
