//! The Newton correction `(M − I)·Δ = −g`, solved in the weighted units of the
//! norm through the singular value decomposition of `M̂ − I`: directions whose
//! singular value is below [`NEUTRAL`] of the largest are neutral (a state that
//! does not move, a conserved quantity such as the sealed fluid's volume) and
//! get no correction; the rest is the minimum-norm solution. What the
//! correction cannot remove is returned with it: a residual along a neutral
//! direction is a drift, not an orbit (`docs/model.md`, (P4)).
//!
//! The SVD is Hestenes' one-sided Jacobi method: rotations of column pairs
//! until all are orthogonal; the column norms are the singular values.
//! Written here because the core has no allocation and `N` is a const generic
//! (see `floquet.rs`); 7×7 converges in a few sweeps.

use crate::real::Real;

/// Singular values below this share of the largest count as zero.
pub const NEUTRAL: f64 = 1e-7;

/// The most Jacobi sweeps.
const SWEEPS: usize = 40;

fn col<R: Real, const N: usize>(a: &[[R; N]; N], j: usize) -> [R; N] {
    let mut c = [R::ZERO; N];
    for (o, row) in c.iter_mut().zip(a.iter()) {
        *o = row.get(j).copied().unwrap_or(R::ZERO);
    }
    c
}

/// A singular value decomposition: `a·V` (columns `σ_j u_j`), `V`, `σ`.
type Svd<R, const N: usize> = ([[R; N]; N], [[R; N]; N], [R; N]);

/// `a = U·diag(σ)·Vᵀ`: returns `(a·V` with columns `σ_j u_j`, `V`, `σ)`.
fn svd<R: Real, const N: usize>(a: &[[R; N]; N]) -> Option<Svd<R, N>> {
    let mut w = *a;
    let mut v = [[R::ZERO; N]; N];
    for (i, row) in v.iter_mut().enumerate() {
        if let Some(x) = row.get_mut(i) {
            *x = R::ONE;
        }
    }
    // Orthogonal to rounding: `|c_p·c_q| ≤ N·ε·|c_p|·|c_q|` (with `ε` alone
    // a pair of columns of very different norms can rotate for ever by
    // rounding's amounts).
    let tiny = R::EPSILON * R::of_usize(N.max(1));
    let finish = |w: &[[R; N]; N], v: [[R; N]; N]| {
        let mut sigma = [R::ZERO; N];
        for (j, s) in sigma.iter_mut().enumerate() {
            *s = col(w, j).iter().fold(R::ZERO, |a, &x| a + x * x).sqrt();
        }
        w.iter()
            .flatten()
            .all(|x| x.is_finite())
            .then_some((*w, v, sigma))
    };
    for _ in 0..SWEEPS {
        let mut rotated = false;
        for p in 0..N {
            for q in (p + 1)..N {
                let (cp, cq) = (col(&w, p), col(&w, q));
                let mut alpha = R::ZERO;
                let mut beta = R::ZERO;
                let mut gamma = R::ZERO;
                for (&x, &y) in cp.iter().zip(cq.iter()) {
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                if gamma.abs() <= tiny * (alpha * beta).sqrt() || gamma == R::ZERO {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (R::of(2.0) * gamma);
                let t = if zeta >= R::ZERO {
                    R::ONE / (zeta + (R::ONE + zeta * zeta).sqrt())
                } else {
                    -R::ONE / (-zeta + (R::ONE + zeta * zeta).sqrt())
                };
                let c = R::ONE / (R::ONE + t * t).sqrt();
                let s = c * t;
                for m in [&mut w, &mut v] {
                    for row in m.iter_mut() {
                        let (x, y) = (
                            row.get(p).copied().unwrap_or(R::ZERO),
                            row.get(q).copied().unwrap_or(R::ZERO),
                        );
                        if let Some(e) = row.get_mut(p) {
                            *e = c * x - s * y;
                        }
                        if let Some(e) = row.get_mut(q) {
                            *e = s * x + c * y;
                        }
                    }
                }
            }
        }
        if !rotated {
            return finish(&w, v);
        }
    }
    // Still rotating after the sweeps (Jacobi converges quadratically: what
    // is left is rounding's size): the columns as they are.
    finish(&w, v)
}

/// `(M − I)·Δ = −g` in the weights `w` (`Δ̂ = Δ/w`, `ĝ = g/w`, `M̂ = D⁻¹MD`):
/// `Δ` and the weighted RMS of what the linear model leaves of `ĝ`;
/// `None` when the decomposition fails.
pub(crate) fn correction<R: Real, const N: usize>(
    m: &[[R; N]; N],
    g: &[R; N],
    w: &[R; N],
) -> Option<([R; N], R)> {
    let mut a = [[R::ZERO; N]; N];
    for (i, (ar, mr)) in a.iter_mut().zip(m.iter()).enumerate() {
        let wi = w.get(i).copied().unwrap_or(R::ONE);
        for (j, (x, &mij)) in ar.iter_mut().zip(mr.iter()).enumerate() {
            let wj = w.get(j).copied().unwrap_or(R::ONE);
            *x = mij * wj / wi - if i == j { R::ONE } else { R::ZERO };
        }
    }
    let mut rhs = [R::ZERO; N];
    for ((r, &gi), &wi) in rhs.iter_mut().zip(g.iter()).zip(w.iter()) {
        *r = -gi / wi;
    }
    let (us, v, sigma) = svd(&a)?;
    let top = sigma.iter().fold(R::ZERO, |a, &b| R::max_of(a, b));
    let floor = top * R::of(NEUTRAL);
    // d = V Σ⁺ Uᵀ rhs, with σ_j u_j the columns of `us`.
    let mut coef = [R::ZERO; N];
    for (j, (c, &sj)) in coef.iter_mut().zip(sigma.iter()).enumerate() {
        if sj > floor && sj > R::ZERO {
            let uj = col(&us, j);
            let mut dot = R::ZERO;
            for (&u, &b) in uj.iter().zip(rhs.iter()) {
                dot += u * b;
            }
            *c = dot / (sj * sj);
        }
    }
    let mut d = [R::ZERO; N];
    for (di, vr) in d.iter_mut().zip(v.iter()) {
        let mut s = R::ZERO;
        for (&vij, &cj) in vr.iter().zip(coef.iter()) {
            s += vij * cj;
        }
        *di = s;
    }
    let mut left = R::ZERO;
    for (ar, &b) in a.iter().zip(rhs.iter()) {
        let mut s = -b;
        for (&x, &di) in ar.iter().zip(d.iter()) {
            s += x * di;
        }
        left += s * s;
    }
    let left = (left / R::of_usize(N.max(1))).sqrt();
    let mut out = [R::ZERO; N];
    for ((o, &di), &wi) in out.iter_mut().zip(d.iter()).zip(w.iter()) {
        *o = di * wi;
    }
    (out.iter().all(|v| v.is_finite()) && left.is_finite()).then_some((out, left))
}

/// Broyden's ("good") rank-one update of `M` so that `(M − I)·ds = dg`, in
/// the weighted units `w`: `Â ← Â + (dĝ − Â·dŝ)·dŝᵀ / (dŝᵀdŝ)` for `Â = M̂ − I`.
/// A kept monodromy matrix (a chord step's) learns what changed along the
/// direction just stepped.
pub(crate) fn broyden<R: Real, const N: usize>(
    m: &mut [[R; N]; N],
    ds: &[R; N],
    dg: &[R; N],
    w: &[R; N],
) {
    let mut dsh = [R::ZERO; N];
    let mut dgh = [R::ZERO; N];
    for (((a, b), (&x, &y)), &wi) in dsh
        .iter_mut()
        .zip(dgh.iter_mut())
        .zip(ds.iter().zip(dg.iter()))
        .zip(w.iter())
    {
        *a = x / wi;
        *b = y / wi;
    }
    let nn = dsh.iter().fold(R::ZERO, |a, &x| a + x * x);
    if !(nn > R::ZERO && nn.is_finite()) {
        return;
    }
    // r = dĝ − Â dŝ, Â_ij = M_ij w_j / w_i − δ_ij
    let mut r = dgh;
    for (i, (ri, row)) in r.iter_mut().zip(m.iter()).enumerate() {
        let wi = w.get(i).copied().unwrap_or(R::ONE);
        let mut s = R::ZERO;
        for (j, (&mij, &dj)) in row.iter().zip(dsh.iter()).enumerate() {
            let wj = w.get(j).copied().unwrap_or(R::ONE);
            s += (mij * wj / wi - if i == j { R::ONE } else { R::ZERO }) * dj;
        }
        *ri -= s;
    }
    if r.iter().any(|x| !x.is_finite()) {
        return;
    }
    // M_ij += w_i r_i dŝ_j / (w_j nn)
    for (i, row) in m.iter_mut().enumerate() {
        let wi = w.get(i).copied().unwrap_or(R::ONE);
        let ri = r.get(i).copied().unwrap_or(R::ZERO);
        for (j, mij) in row.iter_mut().enumerate() {
            let wj = w.get(j).copied().unwrap_or(R::ONE);
            *mij += wi * ri * dsh.get(j).copied().unwrap_or(R::ZERO) / (wj * nn);
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrices read best with indices
mod tests {
    use super::*;

    #[test]
    fn a_regular_system_is_solved_exactly_and_a_neutral_direction_left_alone() {
        // M − I regular.
        let m = [[0.5, 0.2, 0.0], [0.1, -0.3, 0.4], [0.0, 0.2, 0.6]];
        let g = [1.0, -2.0, 0.5];
        let w = [1.0, 10.0, 0.1];
        let (d, left) = correction(&m, &g, &w).unwrap();
        for i in 0..3 {
            let mut r = g[i];
            for j in 0..3 {
                r += (m[i][j] - if i == j { 1.0 } else { 0.0 }) * d[j];
            }
            assert!(r.abs() < 1e-12 * (1.0 + g[i].abs()), "{r}");
        }
        assert!(left < 1e-12);
        // A state that does not move (its row and column of M those of I) and
        // a residual with nothing along it.
        let m = [[0.5, 0.0, 0.2], [0.0, 1.0, 0.0], [0.1, 0.0, 0.3]];
        let (d, left) = correction(&m, &[1.0, 0.0, -1.0], &[1.0; 3]).unwrap();
        assert_eq!(d[1], 0.0);
        assert!(left < 1e-12);
        // A drift along it: left over.
        let (_, left) = correction(&m, &[0.0, 1.0, 0.0], &[1.0; 3]).unwrap();
        assert!((left - (1.0f64 / 3.0).sqrt()).abs() < 1e-12, "{left}");
    }
}
