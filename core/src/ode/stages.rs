//! The stages of one Rosenbrock trial step (`rosenbrock.rs`), in the
//! transformed form of `tableau.rs`, and the scratch they write.

use super::control::Tolerances;
use super::linsolve::LinearSolve;
use super::tableau::{Tableau, MAX_STAGES};
use super::Stats;
use crate::real::Real;
use crate::system::System;

/// The work arrays of a step: the stage vectors `u_i`, the last stage's `f` and
/// `∂f/∂t`. Kept in the integrator rather than cleared on the stack at every step
/// (each step writes what it reads; on a Cortex-M4F the clearing cost a tenth of
/// the step).
#[derive(Debug, Clone, Copy)]
pub(super) struct Scratch<R: Real, const N: usize> {
    pub(super) u: [[R; N]; MAX_STAGES],
    pub(super) f: [R; N],
    pub(super) dfdt: [R; N],
}

/// The outcome of the stages of one trial step.
pub(super) struct Trial<R: Real, const N: usize> {
    pub(super) y1: [R; N],
    /// Error norm (adaptive only).
    pub(super) en: R,
    /// `f(t + h, y₁)` when the method's last stage computed it.
    pub(super) f1: Option<[R; N]>,
}

/// The stages of one trial step of length `h` from `(t0, y0)`, with `f0 = f(t0, y0)`,
/// `work.dfdt` and the factorization of `W = I − hγJ` current in `solver`; the
/// stage vectors are left in `work.u`.
#[allow(clippy::too_many_arguments)] // the pieces of one step, borrowed apart
pub(super) fn run_stages<R, S, L, const N: usize>(
    tab: &Tableau<R>,
    tol: Option<&Tolerances<R, N>>,
    t0: R,
    y0: &[R; N],
    sys: &S,
    solver: &L,
    f0: &[R; N],
    h: R,
    work: &mut Scratch<R, N>,
    stats: &mut Stats,
) -> Trial<R, N>
where
    R: Real,
    S: System<R, N>,
    L: LinearSolve<R, N, S>,
{
    let n_stages = if tol.is_some() {
        tab.stages
    } else {
        tab.main_stages
    };
    let hg = h * tab.gamma;
    let inv_h = R::ONE / h;
    let mut yi;
    let Scratch { u, f: fi, dfdt } = work;
    let mut f_last = None;
    for i in 0..n_stages.min(MAX_STAGES) {
        let (done, rest) = u.split_at_mut(i);
        let (Some(ui), Some(a), Some(c)) = (rest.first_mut(), tab.a.get(i), tab.c.get(i)) else {
            break;
        };
        let alpha = tab.alpha.get(i).copied().unwrap_or(R::ZERO);
        let gi = tab.gamma_i.get(i).copied().unwrap_or(R::ZERO);
        let f = if i == 0 {
            f0
        } else {
            yi = *y0;
            for (uj, &aij) in done.iter().zip(a.iter()) {
                if aij != R::ZERO {
                    for (o, &v) in yi.iter_mut().zip(uj.iter()) {
                        *o += aij * v;
                    }
                }
            }
            sys.rhs(t0 + alpha * h, &yi, fi);
            stats.rhs_evals += 1;
            &*fi
        };
        // u_i = hγ·(f_i + γ_i h ∂f/∂t + Σ (c_ij/h) u_j), scaled in the same pass.
        let gt = hg * gi * h;
        if gt != R::ZERO {
            for ((o, &fk), &tk) in ui.iter_mut().zip(f.iter()).zip(dfdt.iter()) {
                *o = hg * fk + gt * tk;
            }
        } else {
            for (o, &fk) in ui.iter_mut().zip(f.iter()) {
                *o = hg * fk;
            }
        }
        for (uj, &cij) in done.iter().zip(c.iter()) {
            if cij != R::ZERO {
                let w = hg * cij * inv_h;
                for (o, &v) in ui.iter_mut().zip(uj.iter()) {
                    *o += w * v;
                }
            }
        }
        solver.solve(sys, ui);
        if tab.fsal && i + 1 == tab.stages {
            f_last = Some(*fi);
        }
    }
    let mut y1 = *y0;
    for (ui, &m) in u.iter().zip(tab.m.iter()).take(n_stages) {
        if m != R::ZERO {
            for (o, &v) in y1.iter_mut().zip(ui.iter()) {
                *o += m * v;
            }
        }
    }
    let en = match tol {
        Some(tol) => {
            let mut err = [R::ZERO; N];
            for (ui, &e) in u.iter().zip(tab.e.iter()).take(n_stages) {
                if e != R::ZERO {
                    for (o, &v) in err.iter_mut().zip(ui.iter()) {
                        *o += e * v;
                    }
                }
            }
            tol.err_norm(&err, y0, &y1)
        }
        None => R::ZERO,
    };
    Trial { y1, en, f1: f_last }
}
