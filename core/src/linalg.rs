//! Fixed-size dense LU factorization with partial pivoting.
//!
//! Written here rather than taken from a crate because the core must stay
//! `no_std`, allocation-free and panic-free over `[[R; N]; N]` arrays whose size is
//! a const generic; the stiff integrator needs nothing more than factor and solve.
//! Indexing goes through iterators and `get` so that no path can panic.

use crate::real::Real;

/// Factor `a` in place as `P·a = L·U` (unit lower `L` below the diagonal, `U` on and
/// above it). `piv[k]` is the row swapped with row `k` at step `k`.
/// Returns `false` when a pivot is zero or not finite (singular matrix).
pub fn lu_factor<R: Real, const N: usize>(a: &mut [[R; N]; N], piv: &mut [usize; N]) -> bool {
    lu_factor_leading(a, piv, N)
}

/// [`lu_factor`] of the leading `n×n` block of `a` (`n ≤ N`; the rest is left
/// as it is): one array type serves models of several sizes.
pub fn lu_factor_leading<R: Real, const N: usize>(
    a: &mut [[R; N]; N],
    piv: &mut [usize; N],
    n: usize,
) -> bool {
    let n = n.min(N);
    let Some(a) = a.get_mut(..n) else {
        return false;
    };
    for k in 0..n {
        let mut p = k;
        let mut best = R::ZERO;
        for (i, row) in a.iter().enumerate().skip(k) {
            let Some(v) = row.get(k).map(|x| x.abs()) else {
                return false;
            };
            if v > best {
                best = v;
                p = i;
            }
        }
        if best.partial_cmp(&R::ZERO) != Some(core::cmp::Ordering::Greater) || !best.is_finite() {
            return false;
        }
        a.swap(k, p);
        if let Some(pk) = piv.get_mut(k) {
            *pk = p;
        }
        let (top, bottom) = a.split_at_mut(k + 1);
        let Some(pivot_row) = top.last() else {
            return false;
        };
        let Some(&pivot) = pivot_row.get(k) else {
            return false;
        };
        for row in bottom.iter_mut() {
            let Some(lead) = row.get_mut(k) else {
                return false;
            };
            let factor = *lead / pivot;
            *lead = factor;
            if factor != R::ZERO {
                for (x, &pv) in row.iter_mut().zip(pivot_row.iter()).take(n).skip(k + 1) {
                    *x -= factor * pv;
                }
            }
        }
    }
    true
}

/// Solve `a·x = b` in place (`b` becomes `x`) with the factors from [`lu_factor`].
pub fn lu_solve<R: Real, const N: usize>(lu: &[[R; N]; N], piv: &[usize; N], b: &mut [R; N]) {
    lu_solve_leading(lu, piv, b, N);
}

/// [`lu_solve`] with the factors of [`lu_factor_leading`] for the first `n`
/// entries of `b` (the rest is left as it is).
pub fn lu_solve_leading<R: Real, const N: usize>(
    lu: &[[R; N]; N],
    piv: &[usize; N],
    b: &mut [R; N],
    n: usize,
) {
    let n = n.min(N);
    let (Some(lu), Some(piv), Some(b)) = (lu.get(..n), piv.get(..n), b.get_mut(..n)) else {
        return;
    };
    for (k, &p) in piv.iter().enumerate() {
        if p != k && p < n {
            b.swap(k, p);
        }
    }
    // Forward substitution with the unit lower factor.
    for (i, row) in lu.iter().enumerate() {
        let (done, rest) = b.split_at_mut(i);
        if let Some(bi) = rest.first_mut() {
            let mut s = R::ZERO;
            for (l, x) in row.iter().zip(done.iter()) {
                s += *l * *x;
            }
            *bi -= s;
        }
    }
    // Backward substitution with the upper factor.
    for (i, row) in lu.iter().enumerate().rev() {
        let (head, tail) = b.split_at_mut(i + 1);
        if let Some(bi) = head.last_mut() {
            let mut s = R::ZERO;
            for (u, x) in row.iter().skip(i + 1).zip(tail.iter()) {
                s += *u * *x;
            }
            if let Some(&d) = row.get(i) {
                *bi = (*bi - s) / d;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system_exactly() {
        // Needs a row swap at the first step (zero leading entry).
        let a0 = [[0.0, 2.0, 1.0], [1.0, 1.0, 1.0], [4.0, -1.0, 3.0]];
        let x_true = [1.0, -2.0, 3.0];
        let mut b = [0.0; 3];
        for (bi, row) in b.iter_mut().zip(a0.iter()) {
            *bi = row.iter().zip(x_true.iter()).map(|(a, x)| a * x).sum();
        }
        let mut a = a0;
        let mut piv = [0usize; 3];
        assert!(lu_factor(&mut a, &mut piv));
        lu_solve(&a, &piv, &mut b);
        for (x, t) in b.iter().zip(x_true.iter()) {
            assert!((x - t).abs() < 1e-12, "{x} vs {t}");
        }
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut a = [[1.0, 2.0], [2.0, 4.0]];
        let mut piv = [0usize; 2];
        assert!(!lu_factor(&mut a, &mut piv));
    }
}
