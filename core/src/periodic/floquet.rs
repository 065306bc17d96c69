//! Floquet multipliers: the eigenvalues of the monodromy matrix, by reduction
//! to upper Hessenberg form (Gaussian elimination with pivoting) and the
//! Francis double-shift QR iteration, after EISPACK's `elmhes` and `hqr`
//! (Wilkinson & Reinsch, *Handbook for Automatic Computation* II, 1971).
//!
//! Written here rather than taken from a crate because the core is `no_std`
//! without allocation over `[[R; N]; N]` with `N` a const generic, which the
//! kept eigen-solvers (nalgebra's needs `N − 1` as a type) do not take. Every
//! access goes through `get`, so no path can panic; a matrix on which the
//! iteration does not converge (30 sweeps per eigenvalue) gives `None`.

use crate::real::Real;

/// A Floquet multiplier `μ = re + j·im`: a small perturbation of the orbit along
/// its eigenvector is multiplied by `μ` over each period.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Multiplier<R: Real> {
    /// Real part.
    pub re: R,
    /// Imaginary part.
    pub im: R,
}

impl<R: Real> Multiplier<R> {
    /// `|μ|`.
    pub fn modulus(&self) -> R {
        (self.re * self.re + self.im * self.im).sqrt()
    }
    /// `arg μ` in (−π, π] (rad per period).
    pub fn angle(&self) -> R {
        self.im.atan2(self.re)
    }
}

fn at<R: Real, const N: usize>(a: &[[R; N]; N], i: usize, j: usize) -> R {
    a.get(i).and_then(|r| r.get(j)).copied().unwrap_or(R::ZERO)
}

fn put<R: Real, const N: usize>(a: &mut [[R; N]; N], i: usize, j: usize, v: R) {
    if let Some(x) = a.get_mut(i).and_then(|r| r.get_mut(j)) {
        *x = v;
    }
}

fn add<R: Real, const N: usize>(a: &mut [[R; N]; N], i: usize, j: usize, v: R) {
    if let Some(x) = a.get_mut(i).and_then(|r| r.get_mut(j)) {
        *x += v;
    }
}

fn swap_rows<R: Real, const N: usize>(a: &mut [[R; N]; N], i: usize, m: usize, from: usize) {
    for j in from..N {
        let (x, y) = (at(a, i, j), at(a, m, j));
        put(a, i, j, y);
        put(a, m, j, x);
    }
}

fn swap_cols<R: Real, const N: usize>(a: &mut [[R; N]; N], i: usize, m: usize) {
    for row in a.iter_mut() {
        let (x, y) = (
            row.get(i).copied().unwrap_or(R::ZERO),
            row.get(m).copied().unwrap_or(R::ZERO),
        );
        if let Some(v) = row.get_mut(i) {
            *v = y;
        }
        if let Some(v) = row.get_mut(m) {
            *v = x;
        }
    }
}

/// Reduce `a` to upper Hessenberg form by stabilized elementary similarity
/// transformations (`elmhes`); entries below the subdiagonal are zeroed.
fn hessenberg<R: Real, const N: usize>(a: &mut [[R; N]; N]) {
    for m in 1..N.saturating_sub(1) {
        let mut x = R::ZERO;
        let mut piv = m;
        for j in m..N {
            if at(a, j, m - 1).abs() > x.abs() {
                x = at(a, j, m - 1);
                piv = j;
            }
        }
        if piv != m {
            swap_rows(a, piv, m, m - 1);
            swap_cols(a, piv, m);
        }
        if x != R::ZERO {
            for i in (m + 1)..N {
                let mut y = at(a, i, m - 1);
                if y != R::ZERO {
                    y /= x;
                    put(a, i, m - 1, y);
                    for j in m..N {
                        add(a, i, j, -y * at(a, m, j));
                    }
                    for j in 0..N {
                        add(a, j, m, y * at(a, j, i));
                    }
                }
            }
        }
    }
    for i in 0..N {
        for j in 0..i.saturating_sub(1) {
            put(a, i, j, R::ZERO);
        }
    }
}

fn sign<R: Real>(a: R, b: R) -> R {
    if b >= R::ZERO {
        a.abs()
    } else {
        -a.abs()
    }
}

/// The eigenvalues of `m`, by decreasing modulus; `None` when the QR
/// iteration does not converge or the matrix is not finite.
pub fn eigenvalues<R: Real, const N: usize>(m: &[[R; N]; N]) -> Option<[Multiplier<R>; N]> {
    if m.iter().flatten().any(|v| !v.is_finite()) {
        return None;
    }
    let mut a = *m;
    hessenberg(&mut a);
    let mut out = [Multiplier::default(); N];
    let mut wr = [R::ZERO; N];
    let mut wi = [R::ZERO; N];
    let set = |w: &mut [R; N], i: usize, v: R| {
        if let Some(x) = w.get_mut(i) {
            *x = v;
        }
    };
    let mut anorm = R::ZERO;
    for i in 0..N {
        for j in i.saturating_sub(1)..N {
            anorm += at(&a, i, j).abs();
        }
    }
    // 0-based translation of `hqr`: `nn` is the last row still active.
    let mut nn = N as isize - 1;
    let mut t = R::ZERO;
    let (mut p, mut q, mut r);
    let (mut x, mut y, mut z, mut w);
    while nn >= 0 {
        let mut its = 0u32;
        loop {
            let n = nn as usize;
            // Look for a small subdiagonal element.
            let mut l = n;
            while l >= 1 {
                let mut s = at(&a, l - 1, l - 1).abs() + at(&a, l, l).abs();
                if s == R::ZERO {
                    s = anorm;
                }
                if at(&a, l, l - 1).abs() + s == s {
                    put(&mut a, l, l - 1, R::ZERO);
                    break;
                }
                l -= 1;
            }
            x = at(&a, n, n);
            if l == n {
                // One root found.
                set(&mut wr, n, x + t);
                set(&mut wi, n, R::ZERO);
                nn -= 1;
                break;
            }
            y = at(&a, n - 1, n - 1);
            w = at(&a, n, n - 1) * at(&a, n - 1, n);
            if l + 1 == n {
                // Two roots found.
                p = R::of(0.5) * (y - x);
                q = p * p + w;
                z = q.abs().sqrt();
                x += t;
                if q >= R::ZERO {
                    z = p + sign(z, p);
                    set(&mut wr, n - 1, x + z);
                    set(&mut wr, n, if z != R::ZERO { x - w / z } else { x + z });
                    set(&mut wi, n - 1, R::ZERO);
                    set(&mut wi, n, R::ZERO);
                } else {
                    set(&mut wr, n - 1, x + p);
                    set(&mut wr, n, x + p);
                    set(&mut wi, n - 1, -z);
                    set(&mut wi, n, z);
                }
                nn -= 2;
                break;
            }
            if its == 30 {
                return None;
            }
            if its == 10 || its == 20 {
                // Exceptional shift.
                t += x;
                for i in 0..=n {
                    add(&mut a, i, i, -x);
                }
                let s = at(&a, n, n - 1).abs() + at(&a, n - 1, n - 2).abs();
                x = R::of(0.75) * s;
                y = x;
                w = R::of(-0.4375) * s * s;
            }
            its += 1;
            // Form the shift and look for two consecutive small subdiagonals.
            let mut m = n - 2;
            loop {
                z = at(&a, m, m);
                let r0 = x - z;
                let s0 = y - z;
                p = (r0 * s0 - w) / at(&a, m + 1, m) + at(&a, m, m + 1);
                q = at(&a, m + 1, m + 1) - z - r0 - s0;
                r = at(&a, m + 2, m + 1);
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = at(&a, m, m - 1).abs() * (q.abs() + r.abs());
                let v =
                    p.abs() * (at(&a, m - 1, m - 1).abs() + z.abs() + at(&a, m + 1, m + 1).abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in (m + 2)..=n {
                put(&mut a, i, i - 2, R::ZERO);
                if i != m + 2 {
                    put(&mut a, i, i - 3, R::ZERO);
                }
            }
            // Double QR step on rows l..=n and columns m..=n.
            for k in m..n {
                if k != m {
                    p = at(&a, k, k - 1);
                    q = at(&a, k + 1, k - 1);
                    r = if k + 1 != n {
                        at(&a, k + 2, k - 1)
                    } else {
                        R::ZERO
                    };
                    x = p.abs() + q.abs() + r.abs();
                    if x != R::ZERO {
                        p /= x;
                        q /= x;
                        r /= x;
                    }
                }
                let s = sign((p * p + q * q + r * r).sqrt(), p);
                if s != R::ZERO {
                    if k == m {
                        if l != m {
                            let v = -at(&a, k, k - 1);
                            put(&mut a, k, k - 1, v);
                        }
                    } else {
                        put(&mut a, k, k - 1, -s * x);
                    }
                    p += s;
                    x = p / s;
                    y = q / s;
                    z = r / s;
                    q /= p;
                    r /= p;
                    for j in k..=n {
                        let mut pp = at(&a, k, j) + q * at(&a, k + 1, j);
                        if k + 1 != n {
                            pp += r * at(&a, k + 2, j);
                            add(&mut a, k + 2, j, -pp * z);
                        }
                        add(&mut a, k + 1, j, -pp * y);
                        add(&mut a, k, j, -pp * x);
                    }
                    let mmin = if n < k + 3 { n } else { k + 3 };
                    for i in l..=mmin {
                        let mut pp = x * at(&a, i, k) + y * at(&a, i, k + 1);
                        if k + 1 != n {
                            pp += z * at(&a, i, k + 2);
                            add(&mut a, i, k + 2, -pp * r);
                        }
                        add(&mut a, i, k + 1, -pp * q);
                        add(&mut a, i, k, -pp);
                    }
                }
            }
        }
    }
    for ((o, &re), &im) in out.iter_mut().zip(wr.iter()).zip(wi.iter()) {
        *o = Multiplier { re, im };
    }
    if out.iter().any(|m| !(m.re.is_finite() && m.im.is_finite())) {
        return None;
    }
    // Decreasing modulus (insertion sort: N is small, no allocation).
    for i in 1..N {
        let mut j = i;
        while j > 0 {
            let (Some(prev), Some(cur)) = (out.get(j - 1).copied(), out.get(j).copied()) else {
                break;
            };
            if cur.modulus() > prev.modulus() {
                out.swap(j - 1, j);
                j -= 1;
            } else {
                break;
            }
        }
    }
    Some(out)
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrices read best with indices
mod tests {
    use super::*;

    fn sorted(mut v: [(f64, f64); 4]) -> [(f64, f64); 4] {
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    }

    #[test]
    fn a_rotation_and_a_triangular_block_have_their_textbook_eigenvalues() {
        // Block diagonal: a scaled rotation (0.9 e^{±0.3j}) and [[2, 1], [0, −0.5]],
        // mixed by a similarity so that no entry is zero.
        let (c, s) = (0.9 * 0.3f64.cos(), 0.9 * 0.3f64.sin());
        let d = [
            [c, -s, 0.0, 0.0],
            [s, c, 0.0, 0.0],
            [0.0, 0.0, 2.0, 1.0],
            [0.0, 0.0, 0.0, -0.5],
        ];
        // T = I + 0.3·ones·e₁ᵀ-like mix, T⁻¹ by hand for a lower unitriangular T.
        let t = [
            [1.0, 0.0, 0.0, 0.0],
            [0.5, 1.0, 0.0, 0.0],
            [-0.25, 0.3, 1.0, 0.0],
            [0.1, -0.2, 0.7, 1.0],
        ];
        let mut tinv = [[0.0; 4]; 4];
        for col in 0..4 {
            let mut e = [0.0; 4];
            e[col] = 1.0;
            for i in 0..4 {
                let mut v = e[i];
                for k in 0..i {
                    v -= t[i][k] * tinv[k][col];
                }
                tinv[i][col] = v;
            }
        }
        let mut a = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..4 {
                    for l in 0..4 {
                        a[i][j] += t[i][k] * d[k][l] * tinv[l][j];
                    }
                }
            }
        }
        let ev = eigenvalues(&a).unwrap();
        assert!((ev[0].re - 2.0).abs() < 1e-12 && ev[0].im.abs() < 1e-12);
        let got = sorted(ev.map(|m| (m.re, m.im)));
        let want = sorted([(2.0, 0.0), (-0.5, 0.0), (c, s), (c, -s)]);
        for (g, w) in got.iter().zip(want.iter()) {
            assert!(
                (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
                "{g:?} {w:?}"
            );
        }
        assert!((ev[1].modulus() - 0.9).abs() < 1e-12);
        assert!((ev[1].angle().abs() - 0.3).abs() < 1e-12);
    }

    #[test]
    fn a_companion_matrix_gives_the_roots_of_its_polynomial() {
        // (x − 1)(x − 2)(x − 3)(x + 4)(x − 0.5) = x⁵ − 2.5x⁴ − 12x³ + 44.5x² − 43x + 12
        let c = [-2.5, -12.0, 44.5, -43.0, 12.0];
        let mut a = [[0.0; 5]; 5];
        for j in 0..5 {
            a[0][j] = -c[j];
        }
        for i in 1..5 {
            a[i][i - 1] = 1.0;
        }
        let ev = eigenvalues(&a).unwrap();
        let want = [-4.0, 3.0, 2.0, 1.0, 0.5];
        for (m, w) in ev.iter().zip(want.iter()) {
            assert!((m.re - w).abs() < 1e-9 && m.im.abs() < 1e-9, "{m:?} vs {w}");
        }
        assert!(eigenvalues(&[[f64::NAN, 0.0], [0.0, 1.0]]).is_none());
        // f32 as well.
        let ev = eigenvalues(&[[0.0f32, -1.0], [1.0, 0.0]]).unwrap();
        assert!((ev[0].modulus() - 1.0).abs() < 1e-6 && (ev[0].im.abs() - 1.0).abs() < 1e-6);
    }
}
