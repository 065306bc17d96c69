//! The Nelder–Mead simplex of intensification and its geometry: vertex order,
//! centroid, mean value, edge lengths and the simplex gradient that Kelley's
//! stagnation test and oriented restart use. The moves themselves (reflection,
//! expansion, contraction, shrink, restart) are in `intensify.rs`.

use super::memory::{dist2, Point};
use crate::linalg::{lu_factor, lu_solve};
use crate::real::Real;

/// Kelley's Nelder–Mead simplex: the best vertex apart, the others sorted by
/// value (best first), so that no `n + 1`-sized array is needed.
#[derive(Debug, Clone, Copy)]
pub(super) struct Simplex<R: Real, const N: usize> {
    pub best: Point<R, N>,
    /// Every vertex but the best, by ascending value.
    pub others: [Point<R, N>; N],
    /// Centroid of every vertex but the worst.
    pub xbar: [R; N],
    /// The reflected point of the current iteration.
    pub xr: Point<R, N>,
    /// The point being evaluated (reflection, expansion or contraction).
    pub trial: Point<R, N>,
    /// Mean vertex value after the previous iteration.
    pub fbar_old: R,
    /// Evaluation count when this run started.
    pub start_evals: u64,
    /// Evaluations this run may make.
    pub cap: u64,
    /// Oriented restarts made in this run.
    pub restarts: u32,
}

impl<R: Real, const N: usize> Simplex<R, N> {
    pub fn new() -> Self {
        let p = Point {
            x: [R::ZERO; N],
            f: R::MAX,
        };
        Simplex {
            best: p,
            others: [p; N],
            xbar: [R::ZERO; N],
            xr: p,
            trial: p,
            fbar_old: R::MAX,
            start_evals: 0,
            cap: 0,
            restarts: 0,
        }
    }

    /// Best vertex to `best`, the others by ascending value (stable insertion
    /// sort: deterministic on ties).
    pub fn sort(&mut self) {
        for o in self.others.iter_mut() {
            if o.f < self.best.f {
                core::mem::swap(o, &mut self.best);
            }
        }
        for i in 1..N {
            let mut j = i;
            while j > 0 {
                let (a, b) = self.others.split_at_mut(j);
                match (a.last_mut(), b.first_mut()) {
                    (Some(p), Some(q)) if q.f < p.f => core::mem::swap(p, q),
                    _ => break,
                }
                j -= 1;
            }
        }
    }

    pub fn worst(&self) -> Point<R, N> {
        self.others.last().copied().unwrap_or(self.best)
    }

    pub fn second_worst_f(&self) -> R {
        if N >= 2 {
            self.others.get(N - 2).map_or(self.best.f, |p| p.f)
        } else {
            self.best.f
        }
    }

    /// Mean vertex value, each term divided first so that `R::MAX` values
    /// cannot overflow.
    pub fn mean(&self) -> R {
        let m = R::of_usize(N + 1);
        self.others.iter().fold(self.best.f / m, |s, p| s + p.f / m)
    }

    /// Centroid of every vertex but the worst.
    pub fn centroid(&self) -> [R; N] {
        let mut c = self.best.x;
        for p in self.others.iter().take(N.saturating_sub(1)) {
            for (ci, &xi) in c.iter_mut().zip(p.x.iter()) {
                *ci += xi;
            }
        }
        let n = R::of_usize(N);
        c.map(|v| v / n)
    }

    /// Largest and smallest edge length from the best vertex.
    pub fn edges(&self) -> (R, R) {
        let mut hi = R::ZERO;
        let mut lo = R::MAX;
        for p in self.others.iter() {
            let d = dist2(&p.x, &self.best.x).sqrt();
            hi = R::max_of(hi, d);
            lo = R::min_of(lo, d);
        }
        (hi, lo)
    }

    /// Simplex gradient: solve `Vᵀ g = δf` with the edges from the best vertex.
    pub fn gradient(&self) -> Option<[R; N]> {
        let mut a = [[R::ZERO; N]; N];
        let mut g = [R::ZERO; N];
        for ((row, gi), p) in a.iter_mut().zip(g.iter_mut()).zip(self.others.iter()) {
            for ((aij, &xj), &bj) in row.iter_mut().zip(p.x.iter()).zip(self.best.x.iter()) {
                *aij = xj - bj;
            }
            *gi = p.f - self.best.f;
            if !gi.is_finite() {
                return None;
            }
        }
        let mut piv = [0usize; N];
        if !lu_factor(&mut a, &mut piv) {
            return None;
        }
        lu_solve(&a, &piv, &mut g);
        if g.iter().all(|v| v.is_finite()) {
            Some(g)
        } else {
            None
        }
    }
}
