//! The switchable mount's equations, their partials and the bordered block
//! against finite differences and a dense LU.

#![allow(
    clippy::unwrap_used,
    clippy::indexing_slicing,
    clippy::needless_range_loop
)]

use super::*;
use crate::hem::{FluidPartials, HemRaw};
use crate::linalg::{lu_factor, lu_solve};

const N: usize = HEM_STATES + TRACK_STATES;

fn mount() -> (HemParams<f64>, Track<f64>) {
    (
        HemParams::new(HemRaw::baseline()).unwrap(),
        Track::new(TrackRaw::baseline()).unwrap(),
    )
}

/// The full derivative of the switchable mount at `(s, q)`.
fn full_rhs(x: &[f64; N], v: f64, c: f64) -> [f64; N] {
    let (hem, track) = mount();
    let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
    let q: [f64; TRACK_STATES] = x[HEM_STATES..].try_into().unwrap();
    let mut ds = [0.0; HEM_STATES];
    hem.fluid_derivatives(&s, v, &mut ds);
    let dq = track.derivatives(&hem, &s, &q, c, &mut ds);
    let mut out = [0.0; N];
    out[..HEM_STATES].copy_from_slice(&ds);
    out[HEM_STATES..].copy_from_slice(&dq);
    out
}

/// The analytic Jacobian of the switchable mount over `[s, Q_s, u]`.
fn full_jacobian(x: &[f64; N], v: f64) -> [[f64; N]; N] {
    let (hem, track) = mount();
    let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
    let q: [f64; TRACK_STATES] = x[HEM_STATES..].try_into().unwrap();
    let mut ds = [0.0; HEM_STATES];
    let mut jp = FluidPartials::default();
    hem.fluid_derivatives_and_partials(&s, v, &mut ds, &mut jp);
    let tp = track.partials(&hem, &q);
    let mut j = [[0.0; N]; N];
    for r in 0..HEM_STATES {
        j[r][..HEM_STATES].copy_from_slice(&jp.ds_ds[r]);
    }
    let (qs, uv) = (HEM_STATES + Q_S, HEM_STATES + U_V);
    j[P_1][qs] = tp.dp1_dq;
    j[P_2][qs] = tp.dp2_dq;
    j[qs][P_1] = tp.dq_dp;
    j[qs][P_2] = -tp.dq_dp;
    j[qs][qs] = tp.dq_dq;
    j[qs][uv] = tp.dq_du;
    j[uv][uv] = tp.du_du;
    j
}

fn states() -> [[f64; N]; 4] {
    [
        [2e4, 5e4, -3e3, 1e-5, -2e-5, 3e-6, 4e-4, 3e-5, 0.6],
        [-1e4, -2e5, 1e3, -4e-5, 3e-5, -8e-9, 4.8e-4, -1e-5, 1.0],
        [3e3, 1e5, 2e3, 2e-5, 1e-5, 5e-9, -4.9e-4, 2e-9, 0.01],
        [3e3, 1e5, 2e3, 2e-5, 1e-5, 5e-9, -4.9e-4, 0.0, 0.0],
    ]
}

#[test]
fn partials_match_central_differences() {
    for x in states() {
        let j = full_jacobian(&x, 0.02);
        for c in 0..N {
            let h = 1e-7 * x[c].abs().max(1e-12);
            let (mut xp, mut xm) = (x, x);
            xp[c] += h;
            xm[c] -= h;
            if c == HEM_STATES + U_V && x[c] == 0.0 {
                continue; // the seal is a switch, not differentiable
            }
            let (fp, fm) = (full_rhs(&xp, 0.02, 0.4), full_rhs(&xm, 0.02, 0.4));
            for r in 0..N {
                let fd = (fp[r] - fm[r]) / (2.0 * h);
                let scale = fd.abs().max(j[r][c].abs()).max(1e-300);
                let tol = 1e-6 * scale + 1e-13 * (fp[r].abs() + fm[r].abs()) / h;
                assert!(
                    (fd - j[r][c]).abs() <= tol,
                    "∂f{r}/∂x{c}: analytic {} finite difference {fd}",
                    j[r][c]
                );
            }
        }
    }
}

#[test]
fn bordered_block_solves_as_the_dense_lu() {
    let (hem, track) = mount();
    for x in states() {
        let jac = full_jacobian(&x, -0.01);
        let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
        let q: [f64; TRACK_STATES] = x[HEM_STATES..].try_into().unwrap();
        let mut ds = [0.0; HEM_STATES];
        let mut jp = FluidPartials::default();
        hem.fluid_derivatives_and_partials(&s, -0.01, &mut ds, &mut jp);
        let tp = track.partials(&hem, &q);
        for g in [1e-7, 1e-5, 1e-4, 3e-3] {
            let mut w = [[0.0; N]; N];
            for r in 0..N {
                for c in 0..N {
                    w[r][c] = f64::from(u8::from(r == c)) - g * jac[r][c];
                }
            }
            let b0 = [1e3, -2e4, 5e2, 1e-5, -3e-6, 2e-7, 1e-5, 4e-6, 0.3];
            let mut dense = b0;
            let mut piv = [0; N];
            assert!(lu_factor(&mut w, &mut piv));
            lu_solve(&w, &piv, &mut dense);
            let f = SwitchableBlock::factor(&jp.ds_ds, &tp, g).unwrap();
            let mut xs: [f64; HEM_STATES] = b0[..HEM_STATES].try_into().unwrap();
            let mut xt: [f64; TRACK_STATES] = b0[HEM_STATES..].try_into().unwrap();
            f.solve(&mut xs, &mut xt);
            let mut got = [0.0; N];
            got[..HEM_STATES].copy_from_slice(&xs);
            got[HEM_STATES..].copy_from_slice(&xt);
            for k in 0..N {
                let scale = dense[k].abs().max(1e-12 * (1.0 + b0[k].abs()));
                assert!(
                    (got[k] - dense[k]).abs() <= 1e-9 * scale,
                    "state {k}, γ = {g}, u = {}: {} against {}",
                    x[N - 1],
                    got[k],
                    dense[k]
                );
            }
        }
    }
}

#[test]
fn a_sealed_valve_leaves_the_mount_alone_bit_for_bit() {
    let (hem, track) = mount();
    let x = states()[3];
    let s: [f64; HEM_STATES] = x[..HEM_STATES].try_into().unwrap();
    let mut ds = [0.0; HEM_STATES];
    let mut jp = FluidPartials::default();
    hem.fluid_derivatives_and_partials(&s, 0.01, &mut ds, &mut jp);
    let paper = ds;
    let dq = track.derivatives(&hem, &s, &[0.0, 0.0], 0.0, &mut ds);
    assert_eq!(dq, [0.0, 0.0]);
    assert_eq!(paper.map(f64::to_bits), ds.map(f64::to_bits));
    let tp = track.partials(&hem, &[0.0, 0.0]);
    assert!(!tp.open);
    let g = 1e-4;
    let f = SwitchableBlock::factor(&jp.ds_ds, &tp, g).unwrap();
    let p = crate::hem::FluidBlock::factor(&jp.ds_ds, g).unwrap();
    let b = [1e3, -2e4, -0.0, 1e-5, -3e-6, 0.0, 1e-5];
    let (mut a, mut t) = (b, [0.0, 0.0]);
    f.solve(&mut a, &mut t);
    let mut c = b;
    p.solve(&mut c);
    assert_eq!(a.map(f64::to_bits), c.map(f64::to_bits));
    assert_eq!(t, [0.0, 0.0]);
}

#[test]
fn the_valve_opening_follows_its_lag_and_the_command_is_clamped() {
    let (hem, track) = mount();
    let s = [0.0; HEM_STATES];
    let mut ds = [0.0; HEM_STATES];
    let tau = track.raw().tau_v;
    for (c, u, want) in [
        (1.0, 0.25, 0.75 / tau),
        (7.0, 0.25, 0.75 / tau),
        (-1.0, 0.5, -0.5 / tau),
    ] {
        let [_, du] = track.derivatives(&hem, &s, &[0.0, u], c, &mut ds);
        assert_eq!(du, want);
    }
    let [_, du] = track.derivatives(&hem, &s, &[0.0, 0.5], f64::NAN, &mut ds);
    assert_eq!(du, -0.5 / tau, "a NaN command closes");
}

#[test]
fn validation_names_the_field() {
    let mut raw = TrackRaw::<f64>::baseline();
    raw.r_v = 0.0;
    assert_eq!(Track::new(raw).unwrap_err().field, "switch.r_v");
    let mut raw = TrackRaw::<f64>::baseline();
    raw.tau_v = f64::NAN;
    assert_eq!(Track::new(raw).unwrap_err().field, "switch.tau_v");
}
