//! Exploration: the tabu-guided local search of the main loop. Each step asks
//! one trial point per coordinate (directed away from the touched Semi-Tabu
//! Regions, pushed out of the Tabu Regions), then, when none improves, the two
//! APS points along the approximate descent direction; the search moves to the
//! best trial point even when it is worse, and the old point enters the tabu
//! list and the visited regions. After `inner_iterations` steps a main
//! iteration ends: the step factor may shrink, and diversification or
//! intensification follows.

use super::memory::{dist2, Point, Size, TabuList};
use super::phase::{clamp01, random_sign, uniform, Phase};
use super::Dts;
use crate::real::Real;
use rand_core::RngCore;

/// The state of exploration.
#[derive(Debug, Clone)]
pub(super) struct Exploration<R: Real, const N: usize, const L: usize> {
    /// Current point (normalised); during Start/Diversify, the point being
    /// evaluated.
    pub x: Point<R, N>,
    /// Coordinate trial points: `ycoord[i]` replaces coordinate `i` of `x`.
    pub ycoord: [R; N],
    /// Their values.
    pub yf: [R; N],
    /// The two APS points.
    pub aps: [Point<R, N>; 2],
    /// Step factor (1 at the start).
    pub step: R,
    /// Steps made in this main iteration.
    pub inner: u32,
    /// Main iterations made.
    pub main: u32,
    /// The global best improved in this main iteration.
    pub improved: bool,
    /// Evaluation count beyond which exploration gives way to intensification
    /// (the budget less the intensification share).
    pub limit: u64,
    /// Recent and elite points.
    pub tabu: TabuList<R, N, L>,
}

impl<R: Real, const N: usize, const L: usize> Exploration<R, N, L> {
    /// The state before the start point is drawn.
    pub fn new(limit: u64, tabu_size: Size<L>) -> Self {
        let p = Point {
            x: [R::ZERO; N],
            f: R::MAX,
        };
        Exploration {
            x: p,
            ycoord: [R::ZERO; N],
            yf: [R::MAX; N],
            aps: [p; 2],
            step: R::ONE,
            inner: 0,
            main: 0,
            improved: false,
            limit,
            tabu: TabuList::new(tabu_size, 2 * N),
        }
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    /// A main iteration starts from the point just evaluated.
    pub(super) fn begin_main(&mut self) {
        self.explore.inner = 0;
        self.explore.improved = false;
        self.begin_step();
    }

    /// The coordinate trial points of the next step, or the end of the main
    /// iteration, or intensification when the exploration budget is spent.
    fn begin_step(&mut self) {
        let ex = &self.explore;
        if ex.inner >= self.cfg.inner_iterations {
            self.end_main();
            return;
        }
        if self.round.evals.saturating_add(N as u64) > ex.limit {
            self.begin_intensification();
            return;
        }
        let rs = if self.cfg.scale_regions_with_step {
            ex.step
        } else {
            R::ONE
        };
        let r_tr = self.cfg.r_tabu * rs;
        let r_str = self.cfg.r_semi_tabu * rs;
        // Semi-Tabu Regions touched by x: centroid and farthest distance.
        let mut centroid = [R::ZERO; N];
        let mut count = 0usize;
        let mut d_max = R::ZERO;
        for e in ex.tabu.items.iter() {
            let d2 = dist2(&e.x, &ex.x.x);
            if d2 < r_str * r_str {
                count += 1;
                for (c, &v) in centroid.iter_mut().zip(e.x.iter()) {
                    *c += v;
                }
                d_max = R::max_of(d_max, d2.sqrt());
            }
        }
        let span = self.cfg.step_max - self.cfg.step_min;
        let ex = &mut self.explore;
        for ((y, &xi), &ci) in ex.ycoord.iter_mut().zip(ex.x.x.iter()).zip(centroid.iter()) {
            let mut d = if count > 0 {
                (xi - ci / R::of_usize(count)).signum0()
            } else {
                R::ZERO
            };
            if d == R::ZERO {
                d = random_sign(&mut self.rng);
            }
            let u: R = uniform(&mut self.rng);
            let mut delta = ex.step * (self.cfg.step_min + span * u);
            if delta < d_max + r_tr {
                delta += r_tr;
                if delta < d_max + r_tr {
                    delta += d_max;
                }
            }
            *y = clamp01(xi + d * delta);
            if *y == xi {
                // On a bound with the step pointing out: step inwards instead.
                *y = clamp01(xi - d * delta);
            }
        }
        ex.yf = [R::MAX; N];
        self.set_batch(Phase::Explore, N);
    }

    /// `x` with coordinate `i` replaced by its trial value.
    pub(super) fn coordinate_point(&self, i: usize) -> [R; N] {
        let mut p = self.explore.x.x;
        if let (Some(c), Some(&y)) = (p.get_mut(i), self.explore.ycoord.get(i)) {
            *c = y;
        }
        p
    }

    /// The best coordinate trial point: its index and value (the first on ties).
    fn best_coordinate(&self) -> Point<R, N> {
        let mut k = 0;
        let mut fk = R::MAX;
        for (i, &f) in self.explore.yf.iter().enumerate() {
            if i == 0 || f < fk {
                k = i;
                fk = f;
            }
        }
        Point {
            x: self.coordinate_point(k),
            f: fk,
        }
    }

    /// The coordinate values are in: move to an improving point, or ask the APS
    /// points, or move to the best coordinate point.
    pub(super) fn after_coordinates(&mut self) {
        let p = self.best_coordinate();
        if p.f < self.explore.x.f {
            self.move_to(p);
            return;
        }
        if self.cfg.aps && self.round.evals.saturating_add(2) <= self.explore.limit {
            self.build_aps();
            self.set_batch(Phase::Aps, 2);
            return;
        }
        self.move_to(p);
    }

    /// APS along the approximate descent direction (ADD): `v = Σ w_i u_i` with
    /// `u_i = −(y_i − x)/‖y_i − x‖` and `w_i ∝ Δf_i`. Only the direction of `v`
    /// is used, so the positive normaliser (`Σ Δf_j` or `Σ |Δf_j|`, equal in this
    /// branch where every `Δf_j ≥ 0`) drops out; the differences are divided by
    /// their largest magnitude so that `R::MAX` values cannot overflow.
    fn build_aps(&mut self) {
        let ex = &mut self.explore;
        let mut df = [R::ZERO; N];
        let mut m = R::ZERO;
        for (d, &f) in df.iter_mut().zip(ex.yf.iter()) {
            let mut v = f - ex.x.f;
            if !v.is_finite() {
                v = R::MAX;
            }
            *d = v;
            m = R::max_of(m, v.abs());
        }
        let mut dir = [R::ZERO; N];
        let mut norm2 = R::ZERO;
        if m > R::ZERO && m.is_finite() {
            for ((v, &d), (&y, &xi)) in dir
                .iter_mut()
                .zip(df.iter())
                .zip(ex.ycoord.iter().zip(ex.x.x.iter()))
            {
                let s = (y - xi).signum0();
                *v = -s * (d / m);
                norm2 += *v * *v;
            }
        }
        if norm2 <= R::ZERO || !norm2.is_finite() {
            // Flat or degenerate: a random direction.
            norm2 = R::ZERO;
            for v in dir.iter_mut() {
                *v = uniform::<R, G>(&mut self.rng) - R::of(0.5);
                norm2 += *v * *v;
            }
            if norm2 <= R::ZERO {
                dir = [R::ZERO; N];
                if let Some(v) = dir.first_mut() {
                    *v = R::ONE;
                }
                norm2 = R::ONE;
            }
        }
        let norm = norm2.sqrt();
        let base = ex.step * self.cfg.step_min;
        let s1: R = uniform(&mut self.rng);
        let s2 = R::ONE + uniform::<R, G>(&mut self.rng);
        for (p, sigma) in ex.aps.iter_mut().zip([s1, s2]) {
            let alpha = base * sigma;
            for ((c, &xi), &v) in p.x.iter_mut().zip(ex.x.x.iter()).zip(dir.iter()) {
                *c = clamp01(xi + alpha * v / norm);
            }
            p.f = R::MAX;
        }
    }

    /// The APS values are in: move to the best of the `n + 2` trial points.
    pub(super) fn after_aps(&mut self) {
        let mut next = self.best_coordinate();
        for p in self.explore.aps.iter() {
            if p.f < next.f {
                next = *p;
            }
        }
        self.move_to(next);
    }

    /// Record the old point in the tabu list and the visited regions, move to `p`
    /// (even when worse) and take the next step.
    fn move_to(&mut self, p: Point<R, N>) {
        let ex = &mut self.explore;
        ex.tabu.insert(ex.x.x, ex.x.f);
        self.diversify.vrl.visit(&ex.x.x, self.cfg.vrl_radius);
        ex.x = p;
        ex.inner = ex.inner.saturating_add(1);
        self.begin_step();
    }

    /// The end of a main iteration: shrink the step when the global best did not
    /// improve, then diversify, or intensify after the last main iteration.
    fn end_main(&mut self) {
        let ex = &mut self.explore;
        ex.main = ex.main.saturating_add(1);
        if !ex.improved {
            ex.step = R::max_of(ex.step * self.cfg.step_shrink, self.cfg.step_floor);
        }
        if ex.main >= self.cfg.main_iterations || self.round.evals.saturating_add(1) > ex.limit {
            self.begin_intensification();
            return;
        }
        self.diversify();
    }
}
