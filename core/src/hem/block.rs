//! One mount's block `I − γ ∂ṡ/∂s` of a Rosenbrock matrix `W = I − γJ`, factored
//! and solved along the sparsity of eqs. (1)–(6).
//!
//! The pressures change only through the flows (eqs. (1)–(3)) and the disc only
//! through `Q_d` (eq. (6)'s `Ẋ_d = Q_d/A_d`), so the unknowns `P_b`, `P_2` and `X_d`
//! drop out of the flow rows. What remains is `Q_b` against `P_1` (a scalar),
//! `(Q_i, Q_d)` against `P_1` (a 2×2 in closed form) and one scalar equation for
//! `P_1`: about forty operations per solve instead of a dense 7×7 LU. The pattern
//! holds for every decoupler and with the bell plate on or off (absent couplings
//! are zeros in [`FluidPartials`](super::FluidPartials)).
//!
//! No pivoting: the `Q_b` pivot is at least 1 (`R_b > 0`), and the 2×2 and the
//! scalar are solved exactly; a zero or non-finite pivot (or one so small that its
//! reciprocal overflows) is reported as a singular block, as a dense LU would.
//! Written here rather than taken from a crate because it is this mount's own
//! sparsity, in `no_std` without allocation.

use super::{HEM_STATES, P_1, P_2, P_B, Q_B, Q_D, Q_I, X_D};
use crate::real::Real;

// The destructurings below name the states in index order.
const _: () =
    assert!(P_B == 0 && P_1 == 1 && P_2 == 2 && Q_B == 3 && Q_I == 4 && Q_D == 5 && X_D == 6);

/// The factors of one mount's `I − γ ∂ṡ/∂s`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FluidBlock<R: Real> {
    /// `γ` and the couplings of the eliminated rows: `γ∂Ṗ_b/∂Q_b`,
    /// `γ∂Ṗ_2/∂Q_i`, `γ∂Ṗ_2/∂Q_d`, `γ∂Ẋ_d/∂Q_d`.
    g: R,
    e03: R,
    e24: R,
    e25: R,
    e65: R,
    /// `γ` times the partials the right-hand sides of the kept rows take.
    e30: R,
    e42: R,
    e52: R,
    e56: R,
    /// Kept rows: `Q_b` pivot, `(Q_i, Q_d)` 2×2 inverse, `P_1` row.
    inv33: R,
    a31: R,
    m44: R,
    m45: R,
    m54: R,
    m55: R,
    a41: R,
    a51: R,
    a13: R,
    a14: R,
    a15: R,
    /// `x_3 = α_3 + β_3 x_1` etc.: the `β`s, and the inverse of the `P_1` pivot.
    b3: R,
    b4: R,
    b5: R,
    inv_s: R,
}

impl<R: Real> FluidBlock<R> {
    /// Factor `I − γ d` for the partials `d = ∂ṡ/∂s` (row = equation) of
    /// eqs. (1)–(6); `None` when the block is singular or not finite.
    pub fn factor(d: &[[R; HEM_STATES]; HEM_STATES], g: R) -> Option<Self> {
        let one = R::ONE;
        let [rb, r1, r2, rqb, rqi, rqd, rx] = d;
        let e03 = g * rb[Q_B];
        let e24 = g * r2[Q_I];
        let e25 = g * r2[Q_D];
        let e65 = g * rx[Q_D];
        let e30 = g * rqb[P_B];
        let e42 = g * rqi[P_2];
        let e52 = g * rqd[P_2];
        let e56 = g * rqd[X_D];
        // Q_b row: (1 − γd33 − γ²d30 d03) x3 − γ d31 x1 = c3
        let a33 = one - g * rqb[Q_B] - e30 * e03;
        let a31 = -g * rqb[P_1];
        // Q_i, Q_d rows after P_2 and X_d
        let a44 = one - g * rqi[Q_I] - e42 * e24;
        let a45 = -e42 * e25;
        let a41 = -g * rqi[P_1];
        let a54 = -e52 * e24;
        let a55 = one - g * rqd[Q_D] - e52 * e25 - e56 * e65;
        let a51 = -g * rqd[P_1];
        let det = a44 * a55 - a45 * a54;
        let inv33 = one / a33;
        let inv_det = one / det;
        let (m44, m45, m54, m55) = (a55 * inv_det, -a45 * inv_det, -a54 * inv_det, a44 * inv_det);
        let b3 = -a31 * inv33;
        let b4 = -(m44 * a41 + m45 * a51);
        let b5 = -(m54 * a41 + m55 * a51);
        let (a13, a14, a15) = (-g * r1[Q_B], -g * r1[Q_I], -g * r1[Q_D]);
        let s = one + a13 * b3 + a14 * b4 + a15 * b5;
        let inv_s = one / s;
        if !regular_pivots([a33, det, s], [inv33, inv_det, inv_s]) {
            return None;
        }
        Some(FluidBlock {
            g,
            e03,
            e24,
            e25,
            e65,
            e30,
            e42,
            e52,
            e56,
            inv33,
            a31,
            m44,
            m45,
            m54,
            m55,
            a41,
            a51,
            a13,
            a14,
            a15,
            b3,
            b4,
            b5,
            inv_s,
        })
    }

    /// `γ` of the factorization.
    pub fn gamma(&self) -> R {
        self.g
    }

    /// Solve `(I − γ ∂ṡ/∂s) x = b` in place.
    pub fn solve(&self, b: &mut [R; HEM_STATES]) {
        let f = self;
        let [b0, b1, b2, b3, b4, b5, b6] = *b;
        // Kept rows' right-hand sides after P_b, P_2, X_d.
        let c3 = b3 + f.e30 * b0;
        let c4 = b4 + f.e42 * b2;
        let c5 = b5 + f.e52 * b2 + f.e56 * b6;
        let al3 = c3 * f.inv33;
        let al4 = f.m44 * c4 + f.m45 * c5;
        let al5 = f.m54 * c4 + f.m55 * c5;
        let x1 = (b1 - f.a13 * al3 - f.a14 * al4 - f.a15 * al5) * f.inv_s;
        let x3 = al3 + f.b3 * x1;
        let x4 = al4 + f.b4 * x1;
        let x5 = al5 + f.b5 * x1;
        let x0 = b0 + f.e03 * x3;
        let x2 = b2 + f.e24 * x4 + f.e25 * x5;
        let x6 = b6 + f.e65 * x5;
        *b = [x0, x1, x2, x3, x4, x5, x6];
    }
}

/// Whether every pivot and its reciprocal are finite: the pivots are neither zero
/// nor so small that the reciprocal overflows, nor infinite or NaN. In one pass
/// without branches (`x·0` is zero for a finite `x`, NaN otherwise), which on a
/// Cortex-M4F costs a third of testing each value.
pub(crate) fn regular_pivots<R: Real, const K: usize>(pivots: [R; K], inverses: [R; K]) -> bool {
    let z = R::ZERO;
    let probe = pivots
        .iter()
        .zip(inverses.iter())
        .fold(z, |acc, (&p, &q)| acc + p * z + q * z);
    probe == z
}

#[cfg(test)]
mod tests {
    #![allow(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::indexing_slicing,
        clippy::needless_range_loop
    )]

    use super::*;
    use crate::hem::{Decoupler, FluidPartials, HemParams, HemRaw};
    use crate::linalg::{lu_factor, lu_solve};

    /// The mount's partials at a state, for a variant of the baseline.
    fn partials(raw: HemRaw<f64>, s: &[f64; HEM_STATES], v: f64) -> FluidPartials<f64> {
        let hem = HemParams::new(raw).unwrap();
        let mut ds = [0.0; HEM_STATES];
        let mut jp = FluidPartials::default();
        hem.fluid_derivatives_and_partials(s, v, &mut ds, &mut jp);
        jp
    }

    fn variants() -> [HemRaw<f64>; 4] {
        let base = HemRaw::baseline();
        let mut no_bell = base;
        no_bell.bell = false;
        let mut locked = base;
        locked.decoupler = Decoupler::Locked;
        let mut free = base;
        free.decoupler = Decoupler::Free;
        [base, no_bell, locked, free]
    }

    /// States across the disc's travel and both flow directions, the end stop hit
    /// from either side.
    fn states() -> [[f64; HEM_STATES]; 5] {
        [
            [0.0; HEM_STATES],
            [2e4, 5e4, -3e3, 1e-5, -2e-5, 3e-6, 4e-4],
            [-1e4, -2e5, 1e3, -4e-5, 3e-5, -8e-9, 4.8e-4],
            [3e3, 1e5, 2e3, 2e-5, 1e-5, 5e-9, -4.9e-4],
            [0.0, 1e3, -1e3, 0.0, 0.0, -1e-6, -1e-4],
        ]
    }

    #[test]
    fn partials_keep_the_eliminated_pattern() {
        // Entries the elimination assumes zero (besides the diagonal of the
        // pressures and the disc) are zero for every variant and state.
        let kept: [(usize, usize); 14] = [
            (P_B, Q_B),
            (P_1, Q_B),
            (P_1, Q_I),
            (P_1, Q_D),
            (P_2, Q_I),
            (P_2, Q_D),
            (Q_B, P_B),
            (Q_B, P_1),
            (Q_B, Q_B),
            (Q_I, P_1),
            (Q_I, P_2),
            (Q_I, Q_I),
            (Q_D, P_1),
            (Q_D, P_2),
        ];
        let also = [(Q_D, Q_D), (Q_D, X_D), (X_D, Q_D)];
        for raw in variants() {
            for s in states() {
                let jp = partials(raw, &s, 0.03);
                for r in 0..HEM_STATES {
                    for c in 0..HEM_STATES {
                        if !kept.contains(&(r, c)) && !also.contains(&(r, c)) {
                            assert_eq!(jp.ds_ds[r][c], 0.0, "entry ({r}, {c})");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn solves_as_the_dense_lu() {
        for raw in variants() {
            for s in states() {
                let jp = partials(raw, &s, -0.02);
                for g in [1e-7, 1e-5, 1e-4, 3e-3] {
                    let mut w = [[0.0; HEM_STATES]; HEM_STATES];
                    for r in 0..HEM_STATES {
                        for c in 0..HEM_STATES {
                            w[r][c] = f64::from(u8::from(r == c)) - g * jp.ds_ds[r][c];
                        }
                    }
                    let b0 = [1e3, -2e4, 5e2, 1e-5, -3e-6, 2e-7, 1e-5];
                    let mut dense = b0;
                    let mut piv = [0; HEM_STATES];
                    assert!(lu_factor(&mut w, &mut piv));
                    lu_solve(&w, &piv, &mut dense);
                    let mut x = b0;
                    let f = FluidBlock::factor(&jp.ds_ds, g).expect("regular block");
                    assert_eq!(f.gamma(), g);
                    f.solve(&mut x);
                    for k in 0..HEM_STATES {
                        let scale = dense[k].abs().max(1e-12 * (1.0 + b0[k].abs()));
                        assert!(
                            (x[k] - dense[k]).abs() <= 1e-9 * scale,
                            "state {k}, γ = {g}: {} against {}",
                            x[k],
                            dense[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn reports_a_singular_block() {
        let mut d = [[0.0; HEM_STATES]; HEM_STATES];
        // A Q_i row that γ·d turns into zero: 1 − γ d44 = 0.
        d[Q_I][Q_I] = 1.0;
        assert!(FluidBlock::factor(&d, 1.0).is_none());
        d[Q_I][Q_I] = f64::NAN;
        assert!(FluidBlock::factor(&d, 1.0).is_none());
    }
}
