//! The track's border of a Rosenbrock matrix (`docs/model.md` §22, (S6)): the rows
//! and columns of `Q_s` and `u` around a matrix whose own solve is given (the
//! mount's `FluidBlock`, or a whole model's), by the Sherman–Morrison formula.

use super::TrackPartials;
use crate::hem::TRACK_STATES;
use crate::hem::{regular_pivots, FluidBlock, HEM_STATES, P_1, P_2};
use crate::real::Real;

/// The factors of a Rosenbrock matrix `W = I − γJ` over `[y, Q_s, u]` bordered by
/// the second track, given a solve of the matrix `M` over `y` alone: the rows of
/// `y` couple to `Q_s` through `P_1` and `P_2` only (S4), the row of `Q_s` to `y`
/// through `P_1 − P_2` only (S3), and the row of `u` to nothing else (S1). With
/// `col = ∂ẏ/∂Q_s` and `w = e_P1 − e_P2`, eliminating `Q_s` leaves
/// `(M − γβ·col·wᵀ) x = …`, a rank-one change of `M`, solved by the
/// Sherman–Morrison formula from one solve by `M` per right-hand side and one at
/// factoring (`z = M⁻¹ col`). Sealed, the border is the identity and `y` is
/// solved by `M` alone, bit for bit as without the track.
///
/// `N` is the size of `y`; `p1`, `p2` the indices of `P_1`, `P_2` in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackBorder<R: Real, const N: usize> {
    open: bool,
    p1: usize,
    p2: usize,
    /// `γ`, `1/(1 + γ/τ_v)`, `γ ∂Q̇_s/∂u`.
    g: R,
    inv_uu: R,
    g_qu: R,
    /// `1/(1 − γ ∂Q̇_s/∂Q_s)` and `β = γ (1/I_s)` times it.
    inv_ss: R,
    beta: R,
    /// `z = M⁻¹ col`, `w·z`, and `1/(1 − γβ w·z)`.
    z: [R; N],
    wz: R,
    inv_sigma: R,
}

impl<R: Real, const N: usize> Default for TrackBorder<R, N> {
    fn default() -> Self {
        TrackBorder {
            open: false,
            p1: 0,
            p2: 0,
            g: R::ZERO,
            inv_uu: R::ONE,
            g_qu: R::ZERO,
            inv_ss: R::ONE,
            beta: R::ZERO,
            z: [R::ZERO; N],
            wz: R::ZERO,
            inv_sigma: R::ONE,
        }
    }
}

impl<R: Real, const N: usize> TrackBorder<R, N> {
    /// Factor the border for the track's partials `tp` at `γ = g`, with `P_1`,
    /// `P_2` at `p1`, `p2` of `y`; `solve_m` solves by `M` (factored already).
    /// `None` when a pivot is zero or not finite.
    pub fn factor(
        tp: &TrackPartials<R>,
        g: R,
        p1: usize,
        p2: usize,
        solve_m: impl FnOnce(&mut [R; N]),
    ) -> Option<Self> {
        let one = R::ONE;
        let a_uu = one - g * tp.du_du;
        let inv_uu = one / a_uu;
        let mut b = TrackBorder {
            p1,
            p2,
            g,
            inv_uu,
            ..Self::default()
        };
        if !tp.open {
            return regular_pivots([a_uu], [inv_uu]).then_some(b);
        }
        let a_ss = one - g * tp.dq_dq;
        let inv_ss = one / a_ss;
        let mut z = [R::ZERO; N];
        if let Some(v) = z.get_mut(p1) {
            *v = tp.dp1_dq;
        }
        if let Some(v) = z.get_mut(p2) {
            *v = tp.dp2_dq;
        }
        solve_m(&mut z);
        let beta = g * tp.dq_dp * inv_ss;
        let wz = b.w(&z);
        let sigma = one - g * beta * wz;
        let inv_sigma = one / sigma;
        if !regular_pivots([a_uu, a_ss, sigma], [inv_uu, inv_ss, inv_sigma]) {
            return None;
        }
        b.open = true;
        b.g_qu = g * tp.dq_du;
        b.inv_ss = inv_ss;
        b.beta = beta;
        b.z = z;
        b.wz = wz;
        b.inv_sigma = inv_sigma;
        Some(b)
    }

    /// `P_1 − P_2` of `x`.
    fn w(&self, x: &[R; N]) -> R {
        let at = |i: usize| x.get(i).copied().unwrap_or(R::ZERO);
        at(self.p1) - at(self.p2)
    }

    /// Solve `W x = b` in place: `y` (the first `N` rows) and the track's `t`;
    /// `solve_m` solves by `M`.
    pub fn solve(
        &self,
        y: &mut [R; N],
        t: &mut [R; TRACK_STATES],
        solve_m: impl FnOnce(&mut [R; N]),
    ) {
        let [b_q, b_u] = *t;
        let x_u = b_u * self.inv_uu;
        solve_m(y);
        if !self.open {
            *t = [b_q, x_u];
            return;
        }
        // Q_s row: a_ss x_q = b_q + γ ∂Q̇_s/∂u x_u + γ/I_s (x_P1 − x_P2)
        let alpha = (b_q + self.g_qu * x_u) * self.inv_ss;
        let wy = self.w(y);
        let k = self.g * (alpha + self.beta * wy) * self.inv_sigma;
        for (v, &z) in y.iter_mut().zip(self.z.iter()) {
            *v += k * z;
        }
        let x_q = alpha + self.beta * (wy + k * self.wz);
        *t = [x_q, x_u];
    }
}

/// The switchable mount's block of a Rosenbrock matrix over `[s, Q_s, u]`: the
/// paper mount's [`FluidBlock`](FluidBlock) bordered by the track
/// ([`TrackBorder`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SwitchableBlock<R: Real> {
    block: FluidBlock<R>,
    border: TrackBorder<R, HEM_STATES>,
}

impl<R: Real> SwitchableBlock<R> {
    /// Factor `I − γJ` for the mount's partials `d` (as
    /// [`FluidBlock::factor`](FluidBlock::factor)) and the track's `tp`;
    /// `None` when singular or not finite.
    pub fn factor(d: &[[R; HEM_STATES]; HEM_STATES], tp: &TrackPartials<R>, g: R) -> Option<Self> {
        let block = FluidBlock::factor(d, g)?;
        let border = TrackBorder::factor(tp, g, P_1, P_2, |z| block.solve(z))?;
        Some(SwitchableBlock { block, border })
    }

    /// Solve in place: the mount's fluid rows `s` and the track's `t`.
    pub fn solve(&self, s: &mut [R; HEM_STATES], t: &mut [R; TRACK_STATES]) {
        self.border.solve(s, t, |y| self.block.solve(y));
    }
}
