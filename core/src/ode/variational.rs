//! The variational equations along a Rosenbrock trajectory: columns `z_k` of
//!
//! ```text
//! z_k' = J(t, y(t))·z_k + b_k(t, y(t)),     J = ∂f/∂y
//! ```
//!
//! advanced with the very steps of the state and through the same
//! factorization of `W = I − hγJ₀`. With `b_k = 0` and `z_k(t₀) = e_k` the
//! columns are the state-transition matrix `Φ = ∂y(t)/∂y(t₀)` (over one period of
//! a periodic system: the monodromy matrix); with `b_k = ∂f/∂p_k` and
//! `z_k(t₀) = 0`, the sensitivity `∂y(t)/∂p_k` to a parameter.
//!
//! Each column is the derivative of the state's Rosenbrock step itself, the
//! step length held: with `Y_i = y₀ + Σ a_ij u_j` the state's stage points and
//! `J_i = J(t₀ + α_i h, Y_i)`,
//!
//! ```text
//! W·U_i = hγ·( J_i·(z + Σ a_ij U_j) + b_k(t_i, Y_i) + D_i·z + (∂J₀/∂p_k)·u_i
//!              + γ_i h (∂J₀/∂t·z + ∂b_k/∂t) ) + Σ γ c_ij U_j
//! z₁ = z + Σ m_i U_i,     D_i = ∂J/∂y (t₀, y₀) along u_i
//! ```
//!
//! (the terms with `D_i` and `∂J₀/∂p_k` are the derivative of `W` itself,
//! written with the symmetry of second derivatives, `(∂J/∂y·z)·u = (∂J/∂y·u)·z`;
//! those with `γ_i` the derivative of the `∂f/∂t` term). This is the
//! Rosenbrock method applied to the pair `(y, z_k)` with the pair's exact
//! Jacobian, so the columns are the discrete step's own derivatives, accurate
//! to the method's order; the second derivatives (`D_i`, `∂J₀/∂t`, `∂b_k/∂t`)
//! are forward differences of the Jacobian and of the forcing with steps of
//! `√ε` in relative terms. Without them (`W` treated as fixed) the columns are
//! only first-order accurate in the step: 2·10⁻⁴ relative on a Duffing
//! oscillator at `rtol = 10⁻¹⁰` (`core/tests/periodic.rs`). Why the
//! variational equations and not differences of whole trajectories
//! (`docs/model.md`, (P3)): no factorization of their own, and one pass gives
//! all columns. The cost per step: one Jacobian per stage point, one per stage
//! direction, one in time, and per forced column its forcing at each stage.

use super::hook::{AcceptedStep, StepHook};
use super::linsolve::LinearSolve;
use super::tableau::MAX_STAGES;
use super::Rosenbrock;
use crate::error::OdeError;
use crate::real::Real;
use crate::system::System;

/// The forcing `b_k(t, y) = ∂f/∂p_k` of the columns of the variational
/// equations.
pub trait ColumnForcing<R: Real, const N: usize> {
    /// Write `b_k(t, y)` into `out` and return `true`, or return `false` for an
    /// unforced column (one of `Φ`).
    fn forcing(&self, column: usize, t: R, y: &[R; N], out: &mut [R; N]) -> bool;

    /// Write `∂J/∂p_k` at `(t, y)` into `out` (`j` is `J` there) and return
    /// `true`, or `false` when `J` does not depend on the column's parameter.
    fn jacobian_partial(
        &self,
        _column: usize,
        _t: R,
        _y: &[R; N],
        _j: &[[R; N]; N],
        _out: &mut [[R; N]; N],
    ) -> bool {
        false
    }
}

/// No forcing: every column is one of the state-transition matrix.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unforced;

impl<R: Real, const N: usize> ColumnForcing<R, N> for Unforced {
    fn forcing(&self, _: usize, _: R, _: &[R; N], _: &mut [R; N]) -> bool {
        false
    }
}

/// The hook that advances the columns after each accepted step.
struct Columns<'a, R: Real, const N: usize, F: ?Sized> {
    forcing: &'a F,
    cols: &'a mut [[R; N]],
    work: ColumnWork<R, N>,
}

/// A matrix by its nonzeros, row by row: the products of the columns with a
/// Jacobian take only those (a mount's has 17 of 49).
#[derive(Debug, Clone, Copy)]
struct Sparse<R: Real, const N: usize> {
    col: [[u16; N]; N],
    val: [[R; N]; N],
    len: [u16; N],
}

impl<R: Real, const N: usize> Default for Sparse<R, N> {
    fn default() -> Self {
        Sparse {
            col: [[0; N]; N],
            val: [[R::ZERO; N]; N],
            len: [0; N],
        }
    }
}

impl<R: Real, const N: usize> Sparse<R, N> {
    fn set(&mut self, a: &[[R; N]; N]) {
        for (((cr, vr), l), ar) in self
            .col
            .iter_mut()
            .zip(self.val.iter_mut())
            .zip(self.len.iter_mut())
            .zip(a.iter())
        {
            let mut n = 0usize;
            for (j, &x) in ar.iter().enumerate() {
                if x != R::ZERO {
                    if let (Some(c), Some(v)) = (cr.get_mut(n), vr.get_mut(n)) {
                        *c = j as u16;
                        *v = x;
                        n += 1;
                    }
                }
            }
            *l = n as u16;
        }
    }

    /// `y += a·(A x)`.
    fn add_apply(&self, a: R, x: &[R; N], y: &mut [R; N]) {
        for (((o, cr), vr), &l) in y
            .iter_mut()
            .zip(self.col.iter())
            .zip(self.val.iter())
            .zip(self.len.iter())
        {
            let mut s = R::ZERO;
            for (&c, &v) in cr.iter().zip(vr.iter()).take(usize::from(l)) {
                s += v * x.get(usize::from(c)).copied().unwrap_or(R::ZERO);
            }
            *o += a * s;
        }
    }
}

/// What [`propagate`] keeps between steps (its matrices, so that a step
/// clears none of them).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ColumnWork<R: Real, const N: usize> {
    jac: [Sparse<R, N>; MAX_STAGES],
    dir: [Sparse<R, N>; MAX_STAGES],
    jt: Sparse<R, N>,
    jp: Sparse<R, N>,
    j0: [[R; N]; N],
    dense: [[R; N]; N],
    diff: [[R; N]; N],
}

impl<R: Real, const N: usize> Default for ColumnWork<R, N> {
    fn default() -> Self {
        ColumnWork {
            jac: [Sparse::default(); MAX_STAGES],
            dir: [Sparse::default(); MAX_STAGES],
            jt: Sparse::default(),
            jp: Sparse::default(),
            j0: [[R::ZERO; N]; N],
            dense: [[R::ZERO; N]; N],
            diff: [[R::ZERO; N]; N],
        }
    }
}

fn axpy<R: Real, const N: usize>(y: &mut [R; N], a: R, x: &[R; N]) {
    if a != R::ZERO {
        for (o, &v) in y.iter_mut().zip(x.iter()) {
            *o += a * v;
        }
    }
}

/// `out = (a − b) / eps`.
fn difference<R: Real, const N: usize>(
    out: &mut [[R; N]; N],
    a: &[[R; N]; N],
    b: &[[R; N]; N],
    eps: R,
) {
    for ((o, ar), br) in out.iter_mut().zip(a.iter()).zip(b.iter()) {
        for ((x, &p), &q) in o.iter_mut().zip(ar.iter()).zip(br.iter()) {
            *x = (p - q) / eps;
        }
    }
}

/// Advance the columns `cols` over the accepted `step` by the step's own
/// linear transition with the Jacobian `J₀` of its start held, through the
/// step's factorization `W = I − hγJ₀`:
///
/// ```text
/// z₁ = (I − hγJ₀)⁻³ (I + a·hJ₀ + b·(hJ₀)²) z,   a = 1 − 3γ,   b = ½ − 3γ + 3γ²
/// ```
///
/// a rational approximation of `exp(hJ₀)` that is second-order accurate and
/// L-stable (it vanishes for stiff modes as the step's own does), at three
/// solves and two products per column. With `J` held over the step the
/// columns are first-order accurate in it: enough for the steps of Newton's
/// method and for the multipliers near the unit circle (slow modes, whose
/// `hλ` is small), not for sensitivities (`propagate`, exact). `each(k, z₀, z₁)`
/// sees every column before and after.
pub(crate) fn transition<R, S, L, E, const N: usize>(
    sys: &S,
    solver: &L,
    step: &AcceptedStep<'_, R, N>,
    cols: &mut [[R; N]],
    work: &mut ColumnWork<R, N>,
    mut each: E,
) -> Result<(), OdeError>
where
    R: Real,
    S: System<R, N> + ?Sized,
    L: LinearSolve<R, N, S>,
    E: FnMut(usize, &[R; N], &[R; N]),
{
    if cols.is_empty() {
        return Ok(());
    }
    let mut dfdt = [R::ZERO; N];
    if !sys.jacobian(step.t0, step.y0, &mut work.j0, &mut dfdt) {
        return Err(OdeError::NoJacobian);
    }
    let Some(j0) = work.jac.first_mut() else {
        return Ok(());
    };
    j0.set(&work.j0);
    let g = step.tab.gamma;
    let three = R::of(3.0);
    let a = R::ONE - three * g;
    let b = R::of(0.5) - three * g + three * g * g;
    let h = step.h;
    for (k, z) in cols.iter_mut().enumerate() {
        let z0 = *z;
        // x z and x (x z), x = h J₀
        let mut xz = [R::ZERO; N];
        j0.add_apply(h, &z0, &mut xz);
        let mut xxz = [R::ZERO; N];
        j0.add_apply(h, &xz, &mut xxz);
        axpy(z, a, &xz);
        axpy(z, b, &xxz);
        for _ in 0..3 {
            solver.solve(sys, z);
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NonFinite {
                t: step.t1().to_f64(),
                index: k,
            });
        }
        each(k, &z0, z);
    }
    Ok(())
}

/// Advance the columns `cols` over the accepted `step` (module doc), calling
/// `each(k, z₀, U, z₁)` with every column's value before and after the step and
/// its stage vectors (for dense output: [`AcceptedStep::interpolate`]). With
/// `exact` off the Jacobian of the step's start serves every stage and the
/// derivative of `W` and of the `∂f/∂t` term are left out: one Jacobian per
/// step instead of thirteen, columns first-order accurate in the step (enough
/// for the steps of Newton's method, not for sensitivities).
#[allow(clippy::too_many_arguments)] // one step's pieces
pub(crate) fn propagate<R, S, L, F, E, const N: usize>(
    sys: &S,
    solver: &L,
    step: &AcceptedStep<'_, R, N>,
    forcing: &F,
    cols: &mut [[R; N]],
    exact: bool,
    work: &mut ColumnWork<R, N>,
    mut each: E,
) -> Result<(), OdeError>
where
    R: Real,
    S: System<R, N> + ?Sized,
    L: LinearSolve<R, N, S>,
    F: ColumnForcing<R, N> + ?Sized,
    E: FnMut(usize, &[R; N], &[[R; N]; MAX_STAGES], &[R; N]),
{
    if cols.is_empty() {
        return Ok(());
    }
    let tab = step.tab;
    let used = step.used_stages();
    let hg = step.h * tab.gamma;
    let root = R::EPSILON.sqrt();
    let mut dfdt = [R::ZERO; N];
    // The stage points Y_i = y₀ + Σ a_ij u_j, and the Jacobian at each
    // (at the first only, to first order).
    let mut times = [R::ZERO; MAX_STAGES];
    let mut points = [[R::ZERO; N]; MAX_STAGES];
    for (i, (ti, yi)) in times
        .iter_mut()
        .zip(points.iter_mut())
        .enumerate()
        .take(used)
    {
        *yi = *step.y0;
        if let Some(a) = tab.a.get(i) {
            for (uj, &aij) in step.u.iter().zip(a.iter()).take(i) {
                axpy(yi, aij, uj);
            }
        }
        *ti = step.t0 + tab.alpha.get(i).copied().unwrap_or(R::ZERO) * step.h;
        if i == 0 || exact {
            let target = if i == 0 {
                &mut work.j0
            } else {
                &mut work.dense
            };
            if !sys.jacobian(*ti, yi, target, &mut dfdt) {
                return Err(OdeError::NoJacobian);
            }
            let source = if i == 0 { work.j0 } else { work.dense };
            if let Some(ji) = work.jac.get_mut(i) {
                ji.set(&source);
            }
        }
    }
    if exact {
        // D_i = ∂J/∂y (t₀, y₀) along u_i, by a forward difference.
        for (di, ui) in work.dir.iter_mut().zip(step.u.iter()).take(used) {
            let rho = ui.iter().zip(step.y0.iter()).fold(R::ZERO, |m, (&u, &y)| {
                let d = u.abs() + y.abs();
                if d > R::ZERO {
                    R::max_of(m, u.abs() / d)
                } else {
                    m
                }
            });
            if rho > R::ZERO {
                let eps = root / rho;
                let mut yp = *step.y0;
                axpy(&mut yp, eps, ui);
                if !sys.jacobian(step.t0, &yp, &mut work.dense, &mut dfdt) {
                    return Err(OdeError::NoJacobian);
                }
                difference(&mut work.diff, &work.dense, &work.j0, eps);
                di.set(&work.diff);
            } else {
                di.set(&[[R::ZERO; N]; N]);
            }
        }
    }
    // ∂J/∂t (t₀, y₀) where a stage takes the time derivative.
    let timed = exact && tab.gamma_i.iter().take(used).any(|&g| g != R::ZERO);
    let eps_t = root * R::max_of(step.t0.abs(), step.h.abs());
    let t_eps = step.t0 + eps_t;
    let eps_t = t_eps - step.t0;
    let timed = timed && eps_t > R::ZERO;
    if timed {
        if !sys.jacobian(t_eps, step.y0, &mut work.dense, &mut dfdt) {
            return Err(OdeError::NoJacobian);
        }
        difference(&mut work.diff, &work.dense, &work.j0, eps_t);
        work.jt.set(&work.diff);
    }
    let mut b = [R::ZERO; N];
    let mut bt = [R::ZERO; N];
    for (k, z) in cols.iter_mut().enumerate() {
        // This column's parameter in W and in the ∂/∂t term.
        let has_jp =
            exact && forcing.jacobian_partial(k, step.t0, step.y0, &work.j0, &mut work.dense);
        if has_jp {
            work.jp.set(&work.dense);
        }
        let mut jt_z = [R::ZERO; N];
        if timed {
            work.jt.add_apply(R::ONE, z, &mut jt_z);
            if forcing.forcing(k, t_eps, step.y0, &mut bt)
                && forcing.forcing(k, step.t0, step.y0, &mut b)
            {
                for ((o, &x), &y) in jt_z.iter_mut().zip(bt.iter()).zip(b.iter()) {
                    *o += (x - y) / eps_t;
                }
            }
        }
        let mut du = [[R::ZERO; N]; MAX_STAGES];
        for i in 0..used {
            let (done, rest) = du.split_at_mut(i);
            let stage_jac = if exact { i } else { 0 };
            let (Some(ui), Some(a), Some(c), Some(ji), Some(&ti), Some(yi), Some(di), Some(us)) = (
                rest.first_mut(),
                tab.a.get(i),
                tab.c.get(i),
                work.jac.get(stage_jac),
                times.get(i),
                points.get(i),
                work.dir.get(i),
                step.u.get(i),
            ) else {
                break;
            };
            let mut zi = *z;
            for (uj, &aij) in done.iter().zip(a.iter()) {
                axpy(&mut zi, aij, uj);
            }
            let mut g = [R::ZERO; N];
            ji.add_apply(hg, &zi, &mut g);
            if forcing.forcing(k, ti, yi, &mut b) {
                axpy(&mut g, hg, &b);
            }
            if exact {
                di.add_apply(hg, z, &mut g);
            }
            if has_jp {
                work.jp.add_apply(hg, us, &mut g);
            }
            if timed {
                let gi = tab.gamma_i.get(i).copied().unwrap_or(R::ZERO);
                axpy(&mut g, hg * gi * step.h, &jt_z);
            }
            *ui = g;
            for (uj, &cij) in done.iter().zip(c.iter()) {
                axpy(ui, tab.gamma * cij, uj);
            }
            solver.solve(sys, ui);
        }
        let z0 = *z;
        for (ui, &m) in du.iter().zip(tab.m.iter()).take(used) {
            axpy(z, m, ui);
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NonFinite {
                t: step.t1().to_f64(),
                index: k,
            });
        }
        each(k, &z0, &du, z);
    }
    Ok(())
}

impl<R, S, L, F, const N: usize> StepHook<R, N, S, L> for Columns<'_, R, N, F>
where
    R: Real,
    S: System<R, N> + ?Sized,
    L: LinearSolve<R, N, S>,
    F: ColumnForcing<R, N> + ?Sized,
{
    fn accepted(
        &mut self,
        sys: &S,
        solver: &L,
        step: &AcceptedStep<'_, R, N>,
    ) -> Result<(), OdeError> {
        propagate(
            sys,
            solver,
            step,
            self.forcing,
            self.cols,
            true,
            &mut self.work,
            |_, _, _, _| {},
        )
    }
}

impl<R: Real, const N: usize, L> Rosenbrock<R, N, L> {
    /// Advance `y` from `*t` to `t_end` as [`advance_with`](Self::advance_with)
    /// does, and with it the columns `cols` of the variational equations with
    /// the forcing `forcing` (module doc), over exactly the same steps. The last
    /// step lands on `t_end` (no dense output for this call), so the columns
    /// hold at `t_end`. The system needs an analytic Jacobian
    /// ([`System::jacobian`]).
    pub fn advance_variational<S, F>(
        &mut self,
        sys: &S,
        forcing: &F,
        t: &mut R,
        y: &mut [R; N],
        cols: &mut [[R; N]],
        t_end: R,
    ) -> Result<(), OdeError>
    where
        S: System<R, N>,
        L: LinearSolve<R, N, S>,
        F: ColumnForcing<R, N> + ?Sized,
    {
        let dense = self.dense_output();
        let mut hook = Columns {
            forcing,
            cols,
            work: ColumnWork::default(),
        };
        self.set_dense_output(false);
        let out = self.advance_hooked(sys, t, y, t_end, &mut hook);
        self.set_dense_output(dense);
        out
    }
}
