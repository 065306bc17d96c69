//! Intensification: Kelley's Nelder–Mead with oriented restarts, first from the
//! global best, then from the elite set or the best tabu-list points
//! ([`StartSource`]), skipping starts close to the best, to earlier starts or to
//! found optima. Each run takes its cap from the shared budget, and its end
//! point is offered to the distinct local optima.
//!
//! Coefficients: reflection 1, expansion 2, outside contraction ½, inside
//! contraction −½, shrink ½, with Kelley's order of tests. After every iteration
//! the sufficient-decrease test on the mean vertex value ([`RestartTest`])
//! decides whether the run stalled; a stalled run restarts with an oriented
//! simplex along the simplex gradient.

use super::config::{RestartTest, StartSource};
use super::memory::{dist2, Optima, Point};
use super::phase::{clamp01, Phase};
use super::simplex::Simplex;
use super::{Dts, Termination};
use crate::real::Real;
use rand_core::RngCore;

/// The Nelder–Mead batch being evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum NmStage {
    /// The `n` vertices of a new simplex.
    Build,
    Reflect,
    Expand,
    OutsideContract,
    InsideContract,
    /// The `n` vertices moved halfway to the best one.
    Shrink,
    /// The `n` vertices of an oriented restart.
    Restart,
}

/// The state of intensification.
#[derive(Debug, Clone)]
pub(super) struct Intensification<R: Real, const N: usize, const L: usize, const K: usize> {
    /// The best exploration points, pairwise `elite_separation` apart
    /// (normalised), capacity `L`: intensification starts.
    pub elites: Optima<R, N, L>,
    /// `elite_used[i]`: elite `i` was a start.
    pub elite_used: [bool; L],
    pub nm: Simplex<R, N>,
    /// The run from the global best has begun.
    pub best_started: bool,
    /// Runs begun besides the one from the global best.
    pub starts_done: usize,
    /// The distinct local optima found.
    pub optima: Optima<R, N, K>,
}

impl<R: Real, const N: usize, const L: usize, const K: usize> Intensification<R, N, L, K> {
    pub fn new() -> Self {
        Intensification {
            elites: Optima::new(),
            elite_used: [false; L],
            nm: Simplex::new(),
            best_started: false,
            starts_done: 0,
            optima: Optima::new(),
        }
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    pub(super) fn begin_intensification(&mut self) {
        self.next_start();
    }

    /// `x` lies within `start_separation` of the global best, a found optimum or
    /// an earlier start.
    fn near_known(&self, x: &[R; N]) -> bool {
        let s2 = self.cfg.start_separation * self.cfg.start_separation;
        let it = &self.intensify;
        dist2(x, &self.best.x) < s2
            || it.optima.items.iter().any(|p| dist2(x, &p.x) < s2)
            || self
                .explore
                .tabu
                .items
                .iter()
                .any(|e| e.used && e.x != *x && dist2(x, &e.x) < s2)
            || it
                .elites
                .items
                .iter()
                .zip(it.elite_used.iter())
                .any(|(e, &u)| u && e.x != *x && dist2(x, &e.x) < s2)
    }

    /// The best unused start of the configured source, marked used.
    fn pick_start(&mut self) -> Option<Point<R, N>> {
        match self.cfg.start_source {
            StartSource::TabuList => {
                let items = &mut self.explore.tabu.items;
                let mut pick: Option<usize> = None;
                let mut pf = R::MAX;
                for (i, e) in items.iter().enumerate() {
                    if !e.used && (pick.is_none() || e.f < pf) {
                        pick = Some(i);
                        pf = e.f;
                    }
                }
                let slot = items.get_mut(pick?)?;
                slot.used = true;
                Some(Point {
                    x: slot.x,
                    f: slot.f,
                })
            }
            StartSource::Elite => {
                // Elites are sorted best first.
                let it = &mut self.intensify;
                let (i, used) = it
                    .elite_used
                    .iter_mut()
                    .enumerate()
                    .take(it.elites.items.len())
                    .find(|(_, u)| !**u)?;
                *used = true;
                it.elites.items.get(i).copied()
            }
        }
    }

    /// The next Nelder–Mead run, or the end of the search.
    fn next_start(&mut self) {
        if !self.intensify.best_started && self.has_best {
            self.intensify.best_started = true;
            let b = self.best;
            self.begin_nm(b, true);
            return;
        }
        while self.intensify.starts_done < self.cfg.intensification_starts {
            let Some(e) = self.pick_start() else {
                break;
            };
            if self.near_known(&e.x) {
                continue;
            }
            self.intensify.starts_done += 1;
            self.begin_nm(e, false);
            return;
        }
        let t = if self.round.evals >= self.cfg.budget {
            Termination::BudgetExhausted
        } else {
            Termination::Completed
        };
        self.finish(t);
    }

    /// A run from `start` (`first`: the run from the global best, which may take
    /// up to half the remaining budget): its cap, and the initial simplex.
    fn begin_nm(&mut self, start: Point<R, N>, first: bool) {
        let remaining = self.cfg.budget.saturating_sub(self.round.evals);
        if remaining == 0 {
            self.finish(Termination::BudgetExhausted);
            return;
        }
        let runs_left = 1 + self
            .cfg
            .intensification_starts
            .saturating_sub(self.intensify.starts_done) as u64;
        let mut share = remaining / runs_left.max(1);
        if first {
            share = share.max(remaining / 2);
        }
        let max_run = u64::from(self.cfg.nm_evals_per_dim).saturating_mul(N as u64);
        let cap = share.min(max_run).max(N as u64 + 1);
        let h = R::max_of(
            self.cfg.nm_size_min,
            self.cfg.nm_size * self.explore.step * self.cfg.step_min,
        );
        let nm = &mut self.intensify.nm;
        nm.best = start;
        for (j, o) in nm.others.iter_mut().enumerate() {
            o.x = start.x;
            o.f = R::MAX;
            if let Some(c) = o.x.get_mut(j) {
                let up = *c + h;
                *c = if up <= R::ONE { up } else { clamp01(*c - h) };
            }
        }
        nm.start_evals = self.round.evals;
        nm.cap = cap;
        nm.restarts = 0;
        self.set_batch(Phase::Nm(NmStage::Build), N);
    }

    /// There is room for `k` more evaluations in this run.
    fn nm_room(&self, k: u64) -> bool {
        let nm = &self.intensify.nm;
        let used = self.round.evals.saturating_sub(nm.start_evals);
        used.saturating_add(k) <= nm.cap
    }

    /// The run's best vertex joins the local optima; the next run follows.
    fn end_nm(&mut self) {
        let it = &mut self.intensify;
        it.optima
            .offer(it.nm.best, &self.space.scale, self.cfg.d_min);
        self.next_start();
    }

    /// Ask `xbar + coef·(xbar − worst)`.
    fn nm_trial(&mut self, coef: R, stage: NmStage) {
        let nm = &mut self.intensify.nm;
        let w = nm.worst();
        for ((t, &c), &wi) in nm.trial.x.iter_mut().zip(nm.xbar.iter()).zip(w.x.iter()) {
            *t = clamp01(c + coef * (c - wi));
        }
        nm.trial.f = R::MAX;
        self.set_batch(Phase::Nm(stage), 1);
    }

    /// Termination test, then a reflection.
    fn nm_iterate(&mut self) {
        let nm = &self.intensify.nm;
        let frange = nm.worst().f - nm.best.f;
        let ftol = self.cfg.nm_ftol_abs
            + R::max_of(self.cfg.nm_ftol_rel, R::of(4.0) * R::EPSILON) * nm.best.f.abs();
        let xtol = R::max_of(self.cfg.nm_xtol, R::of(8.0) * R::EPSILON);
        let (sigma_plus, _) = nm.edges();
        if frange <= ftol || sigma_plus <= xtol || !self.nm_room(1) {
            self.end_nm();
            return;
        }
        let nm = &mut self.intensify.nm;
        nm.xbar = nm.centroid();
        self.nm_trial(R::ONE, NmStage::Reflect);
    }

    /// `p` replaces the worst vertex.
    fn nm_accept(&mut self, p: Point<R, N>) {
        let nm = &mut self.intensify.nm;
        if let Some(w) = nm.others.last_mut() {
            *w = p;
        }
        nm.sort();
        self.nm_after_iteration();
    }

    /// Ask the vertices moved halfway to the best one.
    fn nm_shrink(&mut self) {
        if !self.nm_room(N as u64) {
            self.end_nm();
            return;
        }
        let nm = &mut self.intensify.nm;
        let b = nm.best.x;
        for o in nm.others.iter_mut() {
            for (c, &bi) in o.x.iter_mut().zip(b.iter()) {
                *c = clamp01(bi + R::of(0.5) * (*c - bi));
            }
            o.f = R::MAX;
        }
        self.set_batch(Phase::Nm(NmStage::Shrink), N);
    }

    /// Kelley's sufficient-decrease test on the mean vertex value; an oriented
    /// restart when it fails.
    fn nm_after_iteration(&mut self) {
        let nm = &self.intensify.nm;
        let fbar = nm.mean();
        if nm.restarts < self.cfg.nm_max_restarts && self.nm_room(N as u64 + 1) {
            let g = nm.gradient();
            let g2 = g.map_or(R::ZERO, |g| g.iter().fold(R::ZERO, |s, &v| s + v * v));
            let stalled = match g {
                Some(_) => {
                    let need = match self.cfg.nm_restart_test {
                        RestartTest::Kelley => self.cfg.nm_alpha * g2,
                        RestartTest::Scaled => {
                            let (sigma_plus, _) = nm.edges();
                            self.cfg.nm_alpha * g2.sqrt() * sigma_plus
                        }
                    };
                    fbar - nm.fbar_old >= -need
                }
                None => true,
            };
            if stalled && g2.is_finite() {
                self.nm_restart(g);
                return;
            }
        }
        self.intensify.nm.fbar_old = fbar;
        self.nm_iterate();
    }

    /// Oriented restart: keep the best vertex, new vertices
    /// `x1 − (σ_min/2)·sign(g_i)·e_i` (sign(0) = +).
    fn nm_restart(&mut self, g: Option<[R; N]>) {
        let nm = &mut self.intensify.nm;
        let (_, sigma_min) = nm.edges();
        let xtol = R::max_of(self.cfg.nm_xtol, R::of(8.0) * R::EPSILON);
        let beta = R::max_of(sigma_min * R::of(0.5), R::of(4.0) * xtol);
        let g = g.unwrap_or([R::ZERO; N]);
        let b = nm.best.x;
        for (j, (o, &gj)) in nm.others.iter_mut().zip(g.iter()).enumerate() {
            o.x = b;
            o.f = R::MAX;
            let s = if gj < R::ZERO { -R::ONE } else { R::ONE };
            if let Some(c) = o.x.get_mut(j) {
                let bj = *c;
                let mut y = clamp01(bj - beta * s);
                if y == bj {
                    y = clamp01(bj + beta * s);
                }
                *c = y;
            }
        }
        nm.restarts += 1;
        self.set_batch(Phase::Nm(NmStage::Restart), N);
    }

    /// The values of a Nelder–Mead batch are in: the next move of the run.
    pub(super) fn nm_after(&mut self, stage: NmStage) {
        let nm = &mut self.intensify.nm;
        match stage {
            NmStage::Build | NmStage::Restart => {
                nm.sort();
                nm.fbar_old = nm.mean();
                self.nm_iterate();
            }
            NmStage::Shrink => {
                nm.sort();
                self.nm_after_iteration();
            }
            NmStage::Reflect => {
                let r = nm.trial;
                nm.xr = r;
                let worst = nm.worst().f;
                let best = nm.best.f;
                let second_worst = nm.second_worst_f();
                if r.f < best {
                    if self.nm_room(1) {
                        self.nm_trial(R::of(2.0), NmStage::Expand);
                    } else {
                        self.nm_accept(r);
                    }
                } else if r.f < second_worst {
                    self.nm_accept(r);
                } else if !self.nm_room(1) {
                    self.end_nm();
                } else if r.f < worst {
                    self.nm_trial(R::of(0.5), NmStage::OutsideContract);
                } else {
                    self.nm_trial(R::of(-0.5), NmStage::InsideContract);
                }
            }
            NmStage::Expand => {
                let (e, r) = (nm.trial, nm.xr);
                self.nm_accept(if e.f < r.f { e } else { r });
            }
            NmStage::OutsideContract => {
                let c = nm.trial;
                if c.f <= nm.xr.f {
                    self.nm_accept(c);
                } else {
                    self.nm_shrink();
                }
            }
            NmStage::InsideContract => {
                let c = nm.trial;
                if c.f < nm.worst().f {
                    self.nm_accept(c);
                } else {
                    self.nm_shrink();
                }
            }
        }
    }
}
