//! Directed Tabu Search (Hedar & Fukushima 2006) as an ask/tell state machine.
//!
//! The caller owns the loop: [`Dts::ask`] hands out the next point to evaluate,
//! [`Dts::tell`] takes its objective value back. The machine never calls the
//! objective itself, so firmware can drive it from its own control loop and a
//! host can evaluate independent points in parallel ([`Dts::batch_remaining`]
//! says how many points can be asked before the next value is needed).
//!
//! ## The search, as built (details and measurements in `docs/dts.md`)
//!
//! The box is mapped to `[0, 1]^n`; every length below is in those units.
//!
//! 1. **Start**: one uniform random point.
//! 2. **Main loop** (`main_iterations` times):
//!    - **exploration**, `inner_iterations` steps from the current point `x`:
//!      one trial point per coordinate, `x ± δ_i e_i`, δ_i a random step in
//!      `[step_min, step_max]` times the step factor, pushed out of the Tabu
//!      Regions (radius `r_tabu`) and, when `x` lies in Semi-Tabu Regions
//!      (radius `r_semi_tabu`), directed away from those tabu points. When no
//!      coordinate point improves on `x`, APS adds two points along the
//!      approximate descent direction built from the coordinate differences.
//!      The search moves to the best trial point even when it is worse; the old
//!      point enters the tabu list and the visited regions list;
//!    - the step factor is multiplied by `step_shrink` (down to `step_floor`)
//!      after a main iteration that did not improve the global best;
//!    - **diversification**: a new start sampled away from the visited regions.
//! 3. **Intensification**: Kelley's Nelder–Mead with oriented restarts from the
//!    global best, then from the best tabu-list points (skipping starts close to
//!    earlier starts or found optima), each run capped from the shared budget.
//!
//! ## Memory
//!
//! Every memory has a const capacity: tabu list `L`, visited regions `V`,
//! distinct local optima `K`, the simplex (`n + 1` vertices) and the trial
//! points of one exploration step (`n` coordinate values and two APS points).
//! [`DTS_F32_5_SIZE_BOUND`] bounds the size of the whole machine for five
//! variables in f32 with the default capacities; a test holds it.
//!
//! ## Guarantees
//!
//! - Every asked point lies in the box (normalised points are clamped to
//!   `[0, 1]`, design points to `[lower, upper]`).
//! - Never more than `budget` points are asked, in every phase.
//! - Non-finite values are taken as `R::MAX` (worst).
//! - The same seed and the same told values give the same asked points, bit
//!   for bit.
//! - The reported local optima are pairwise at least `d_min` apart in
//!   design-variable units.

mod config;
mod memory;

pub use config::{DtsConfig, FrequencyRule, RestartTest, StartSource};
pub use memory::Point;

use memory::{dist2, Optima, TabuList, Vrl};

use crate::error::ParamError;
use crate::linalg::{at, lu_factor, lu_solve};
use crate::real::Real;
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro128PlusPlus;

/// Default tabu-list capacity `L` (the default tabu size `max(16, 2n + 2)` up to n = 7).
pub const DEFAULT_TABU_CAPACITY: usize = 16;
/// Default visited-regions-list capacity `V`.
pub const DEFAULT_VRL_CAPACITY: usize = 32;
/// Default capacity `K` of the list of distinct local optima (the global best
/// is its first entry).
pub const DEFAULT_OPTIMA_CAPACITY: usize = 8;
/// Upper bound on `size_of::<Dts<f32, 5>>()` in bytes (default capacities,
/// default generator). Measured value: see `docs/dts.md`.
pub const DTS_F32_5_SIZE_BOUND: usize = 2816;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Termination {
    /// All main iterations and the intensification finished by their own rules.
    Completed,
    /// The evaluation budget was spent.
    BudgetExhausted,
    /// The best value reached [`DtsConfig::target`].
    TargetReached,
}

impl Termination {
    /// A short stable name (`"completed"`, `"budget"`, `"target"`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::Completed => "completed",
            Termination::BudgetExhausted => "budget",
            Termination::TargetReached => "target",
        }
    }
}

/// The answer of [`Dts::ask`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ask<R: Real, const N: usize> {
    /// Evaluate this point (design coordinates) and [`Dts::tell`] its value;
    /// values are told in the order the points were asked.
    Point([R; N]),
    /// Every point that can be handed out now is out: tell their values first.
    Wait,
    /// The run is over.
    Done(Termination),
}

/// Misuse of [`Dts::tell`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TellError {
    /// No asked point is waiting for its value.
    NothingAsked,
    /// The run is over.
    Finished,
}

impl core::fmt::Display for TellError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TellError::NothingAsked => write!(f, "tell without an outstanding ask"),
            TellError::Finished => write!(f, "tell after the run ended"),
        }
    }
}

/// The phase the machine is in (for progress reports).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Stage {
    /// Evaluating the random start.
    Start,
    /// Coordinate and APS trial points.
    Exploration,
    /// Evaluating a diversification start.
    Diversification,
    /// Nelder–Mead runs.
    Intensification,
    /// Finished.
    Done,
}

/// Occupancy of the bounded memories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MemoryUsage {
    /// Tabu-list entries held.
    pub tabu: usize,
    /// Tabu-list capacity `L`.
    pub tabu_capacity: usize,
    /// Visited regions held.
    pub vrl: usize,
    /// Visited-regions capacity `V`.
    pub vrl_capacity: usize,
    /// Local optima held.
    pub optima: usize,
    /// Local-optima capacity `K`.
    pub optima_capacity: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum NmStage {
    Build,
    Reflect,
    Expand,
    OutsideContract,
    InsideContract,
    Shrink,
    Restart,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Start,
    Explore,
    Aps,
    Diversify,
    Nm(NmStage),
    Done(Termination),
}

/// Kelley's Nelder–Mead simplex: the best vertex apart, the others sorted by
/// value (best first), so that no `n + 1`-sized array is needed.
#[derive(Debug, Clone, Copy)]
struct Simplex<R: Real, const N: usize> {
    best: Point<R, N>,
    others: [Point<R, N>; N],
    xbar: [R; N],
    xr: Point<R, N>,
    trial: Point<R, N>,
    fbar_old: R,
    start_evals: u64,
    cap: u64,
    restarts: u32,
}

impl<R: Real, const N: usize> Simplex<R, N> {
    fn new() -> Self {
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
    fn sort(&mut self) {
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

    fn worst(&self) -> Point<R, N> {
        self.others.last().copied().unwrap_or(self.best)
    }

    fn second_worst_f(&self) -> R {
        if N >= 2 {
            self.others.get(N - 2).map_or(self.best.f, |p| p.f)
        } else {
            self.best.f
        }
    }

    /// Mean vertex value, each term divided first so that `R::MAX` values
    /// cannot overflow.
    fn mean(&self) -> R {
        let m = R::of_usize(N + 1);
        self.others.iter().fold(self.best.f / m, |s, p| s + p.f / m)
    }

    /// Centroid of every vertex but the worst.
    fn centroid(&self) -> [R; N] {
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
    fn edges(&self) -> (R, R) {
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
    fn gradient(&self) -> Option<[R; N]> {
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

fn clamp01<R: Real>(v: R) -> R {
    R::clamp_to(v, R::ZERO, R::ONE)
}

/// Directed Tabu Search over `N` variables, with tabu-list capacity `L`,
/// visited-regions capacity `V`, `K` distinct local optima and the generator `G`.
#[derive(Debug, Clone)]
pub struct Dts<
    R: Real,
    const N: usize,
    const L: usize = DEFAULT_TABU_CAPACITY,
    const V: usize = DEFAULT_VRL_CAPACITY,
    const K: usize = DEFAULT_OPTIMA_CAPACITY,
    G: RngCore = Xoshiro128PlusPlus,
> {
    cfg: DtsConfig<R>,
    lower: [R; N],
    upper: [R; N],
    scale: [R; N],
    rng: G,
    phase: Phase,
    batch_len: u16,
    asked: u16,
    told: u16,
    evals: u64,
    explore_limit: u64,
    /// Current point (normalised); during Start/Diversify, the point being evaluated.
    x: Point<R, N>,
    best: Point<R, N>,
    has_best: bool,
    improved: bool,
    /// Coordinate trial points: `ycoord[i]` replaces coordinate `i` of `x`.
    ycoord: [R; N],
    yf: [R; N],
    aps: [Point<R, N>; 2],
    step: R,
    inner: u32,
    main: u32,
    tabu: TabuList<R, N, L>,
    vrl: Vrl<R, N, V>,
    optima: Optima<R, N, K>,
    /// The best exploration points, pairwise `elite_separation` apart
    /// (normalised), capacity `L`: intensification starts.
    elites: Optima<R, N, L>,
    elite_used: [bool; L],
    nm: Simplex<R, N>,
    best_started: bool,
    starts_done: usize,
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G>
    Dts<R, N, L, V, K, G>
where
    G: RngCore + SeedableRng,
{
    /// [`Dts::new`] with the generator seeded from `seed`.
    pub fn with_seed(
        lower: [R; N],
        upper: [R; N],
        config: DtsConfig<R>,
        seed: u64,
    ) -> Result<Self, ParamError> {
        Self::new(lower, upper, config, G::seed_from_u64(seed))
    }
}

impl<R: Real, const N: usize, const L: usize, const V: usize, const K: usize, G: RngCore>
    Dts<R, N, L, V, K, G>
{
    /// A search over the box `[lower, upper]` (each `lower_i < upper_i`, finite).
    /// The first random draw (the start point) happens here.
    pub fn new(
        lower: [R; N],
        upper: [R; N],
        config: DtsConfig<R>,
        rng: G,
    ) -> Result<Self, ParamError> {
        config.validate(N)?;
        let mut scale = [R::ZERO; N];
        for ((s, &l), &u) in scale.iter_mut().zip(lower.iter()).zip(upper.iter()) {
            ParamError::check("dts.lower", l.to_f64(), f64::MIN, f64::MAX, false)?;
            ParamError::check("dts.upper", u.to_f64(), l.to_f64(), f64::MAX, true)?;
            *s = u - l;
            ParamError::check("dts.upper - dts.lower", s.to_f64(), 0.0, f64::MAX, true)?;
        }
        let reserve = (config.budget as f64 * config.intensification_share.to_f64()) as u64;
        let p = Point {
            x: [R::ZERO; N],
            f: R::MAX,
        };
        let mut dts = Dts {
            cfg: config,
            lower,
            upper,
            scale,
            rng,
            phase: Phase::Start,
            batch_len: 1,
            asked: 0,
            told: 0,
            evals: 0,
            explore_limit: config.budget.saturating_sub(reserve),
            x: p,
            best: p,
            has_best: false,
            improved: false,
            ycoord: [R::ZERO; N],
            yf: [R::MAX; N],
            aps: [p; 2],
            step: R::ONE,
            inner: 0,
            main: 0,
            tabu: TabuList::new(config.tabu_size, 2 * N),
            vrl: Vrl::new(config.vrl_size),
            optima: Optima::new(),
            elites: Optima::new(),
            elite_used: [false; L],
            nm: Simplex::new(),
            best_started: false,
            starts_done: 0,
        };
        let mut x0 = [R::ZERO; N];
        for v in x0.iter_mut() {
            *v = dts.uniform();
        }
        dts.x.x = x0;
        Ok(dts)
    }

    /// The next point to evaluate, [`Ask::Wait`] when the outstanding values are
    /// needed first, or [`Ask::Done`].
    pub fn ask(&mut self) -> Ask<R, N> {
        if let Phase::Done(t) = self.phase {
            return Ask::Done(t);
        }
        let outstanding = self.asked > self.told;
        let stop = if self.target_met() {
            Some(Termination::TargetReached)
        } else if self.evals >= self.cfg.budget {
            Some(Termination::BudgetExhausted)
        } else {
            None
        };
        if let Some(t) = stop {
            if outstanding {
                return Ask::Wait;
            }
            self.finish(t);
            return Ask::Done(t);
        }
        if self.asked >= self.batch_len {
            return Ask::Wait;
        }
        let p = self.batch_point(usize::from(self.asked));
        self.asked += 1;
        self.evals += 1;
        Ask::Point(self.to_design(&p))
    }

    /// The objective value of the oldest asked point whose value is outstanding.
    /// NaN and ±∞ count as the worst value.
    pub fn tell(&mut self, value: R) -> Result<(), TellError> {
        if let Phase::Done(_) = self.phase {
            return Err(TellError::Finished);
        }
        if self.told >= self.asked {
            return Err(TellError::NothingAsked);
        }
        let f = if value.is_finite() { value } else { R::MAX };
        let i = usize::from(self.told);
        let p = self.batch_point(i);
        self.store_value(i, f);
        self.told += 1;
        if matches!(
            self.phase,
            Phase::Start | Phase::Explore | Phase::Aps | Phase::Diversify
        ) {
            let ones = [R::ONE; N];
            self.elites
                .offer(Point { x: p, f }, &ones, self.cfg.elite_separation);
        }
        if !self.has_best || f < self.best.f {
            self.best = Point { x: p, f };
            self.has_best = true;
            self.improved = true;
        }
        if self.told >= self.batch_len {
            self.advance();
        }
        Ok(())
    }

    /// How many points [`Dts::ask`] hands out now before it needs a value: the
    /// rest of the current batch of mutually independent points (the `n`
    /// coordinate trial points, the two APS points, the `n` new vertices of a
    /// simplex), within the budget.
    pub fn batch_remaining(&self) -> usize {
        if let Phase::Done(_) = self.phase {
            return 0;
        }
        if self.target_met() {
            return 0;
        }
        let left = usize::from(self.batch_len.saturating_sub(self.asked));
        let budget_left = self.cfg.budget.saturating_sub(self.evals);
        left.min(usize::try_from(budget_left).unwrap_or(usize::MAX))
    }

    /// The best point so far (design coordinates) and its value.
    pub fn best(&self) -> Option<Point<R, N>> {
        if self.has_best {
            Some(Point {
                x: self.to_design(&self.best.x),
                f: self.best.f,
            })
        } else {
            None
        }
    }

    /// The distinct local optima found (design coordinates), best first, pairwise
    /// at least `d_min` apart. Complete once the run is [`Ask::Done`]; its first
    /// entry is then the global best.
    pub fn local_optima(&self) -> heapless::Vec<Point<R, N>, K> {
        self.optima
            .items
            .iter()
            .map(|p| Point {
                x: self.to_design(&p.x),
                f: p.f,
            })
            .collect()
    }

    /// Points asked so far (every asked point counts as an evaluation).
    pub fn evaluations(&self) -> u64 {
        self.evals
    }

    /// Why the run ended, once it has.
    pub fn termination(&self) -> Option<Termination> {
        match self.phase {
            Phase::Done(t) => Some(t),
            _ => None,
        }
    }

    /// The current phase.
    pub fn stage(&self) -> Stage {
        match self.phase {
            Phase::Start => Stage::Start,
            Phase::Explore | Phase::Aps => Stage::Exploration,
            Phase::Diversify => Stage::Diversification,
            Phase::Nm(_) => Stage::Intensification,
            Phase::Done(_) => Stage::Done,
        }
    }

    /// Occupancy of the bounded memories.
    pub fn memory(&self) -> MemoryUsage {
        MemoryUsage {
            tabu: self.tabu.len(),
            tabu_capacity: L,
            vrl: self.vrl.len(),
            vrl_capacity: V,
            optima: self.optima.items.len(),
            optima_capacity: K,
        }
    }

    /// The parameters in use.
    pub fn config(&self) -> &DtsConfig<R> {
        &self.cfg
    }

    /// The current exploration step factor (1 at the start).
    pub fn step_factor(&self) -> R {
        self.step
    }

    // ----- internals -------------------------------------------------------

    fn uniform(&mut self) -> R {
        // 53 random bits → [0, 1) in f64, then rounded to R.
        let u = (self.rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0);
        R::of(u)
    }

    fn random_sign(&mut self) -> R {
        if self.rng.next_u32() & 1 == 0 {
            R::ONE
        } else {
            -R::ONE
        }
    }

    fn to_design(&self, z: &[R; N]) -> [R; N] {
        let mut out = [R::ZERO; N];
        for ((o, &zi), ((&l, &u), &s)) in out.iter_mut().zip(z.iter()).zip(
            self.lower
                .iter()
                .zip(self.upper.iter())
                .zip(self.scale.iter()),
        ) {
            *o = R::clamp_to(l + clamp01(zi) * s, l, u);
        }
        out
    }

    fn target_met(&self) -> bool {
        match self.cfg.target {
            Some(t) => self.has_best && self.best.f <= t,
            None => false,
        }
    }

    fn set_batch(&mut self, phase: Phase, len: usize) {
        self.phase = phase;
        self.batch_len = u16::try_from(len).unwrap_or(u16::MAX);
        self.asked = 0;
        self.told = 0;
    }

    fn batch_point(&self, i: usize) -> [R; N] {
        match self.phase {
            Phase::Start | Phase::Diversify => self.x.x,
            Phase::Explore => {
                let mut p = self.x.x;
                if let Some(c) = p.get_mut(i) {
                    *c = at(&self.ycoord, i);
                }
                p
            }
            Phase::Aps => self.aps.get(i).map_or(self.x.x, |p| p.x),
            Phase::Nm(NmStage::Build | NmStage::Shrink | NmStage::Restart) => {
                self.nm.others.get(i).map_or(self.nm.best.x, |p| p.x)
            }
            Phase::Nm(_) => self.nm.trial.x,
            Phase::Done(_) => self.best.x,
        }
    }

    fn store_value(&mut self, i: usize, f: R) {
        match self.phase {
            Phase::Start | Phase::Diversify => self.x.f = f,
            Phase::Explore => {
                if let Some(v) = self.yf.get_mut(i) {
                    *v = f;
                }
            }
            Phase::Aps => {
                if let Some(p) = self.aps.get_mut(i) {
                    p.f = f;
                }
            }
            Phase::Nm(NmStage::Build | NmStage::Shrink | NmStage::Restart) => {
                if let Some(p) = self.nm.others.get_mut(i) {
                    p.f = f;
                }
            }
            Phase::Nm(_) => self.nm.trial.f = f,
            Phase::Done(_) => {}
        }
    }

    fn finish(&mut self, t: Termination) {
        if self.has_best {
            self.optima.offer(self.best, &self.scale, self.cfg.d_min);
        }
        self.set_batch(Phase::Done(t), 0);
    }

    /// All values of the current batch are in: take the next transition.
    fn advance(&mut self) {
        match self.phase {
            Phase::Start | Phase::Diversify => {
                self.inner = 0;
                self.improved = false;
                self.begin_step();
            }
            Phase::Explore => self.after_coordinates(),
            Phase::Aps => self.after_aps(),
            Phase::Nm(stage) => self.nm_after(stage),
            Phase::Done(_) => {}
        }
    }

    // ----- exploration ------------------------------------------------------

    fn begin_step(&mut self) {
        if self.inner >= self.cfg.inner_iterations {
            self.end_main();
            return;
        }
        if self.evals.saturating_add(N as u64) > self.explore_limit {
            self.begin_intensification();
            return;
        }
        let rs = if self.cfg.scale_regions_with_step {
            self.step
        } else {
            R::ONE
        };
        let r_tr = self.cfg.r_tabu * rs;
        let r_str = self.cfg.r_semi_tabu * rs;
        // Semi-Tabu Regions touched by x: centroid and farthest distance.
        let mut centroid = [R::ZERO; N];
        let mut count = 0usize;
        let mut d_max = R::ZERO;
        for e in self.tabu.items.iter() {
            let d2 = dist2(&e.x, &self.x.x);
            if d2 < r_str * r_str {
                count += 1;
                for (c, &v) in centroid.iter_mut().zip(e.x.iter()) {
                    *c += v;
                }
                d_max = R::max_of(d_max, d2.sqrt());
            }
        }
        let span = self.cfg.step_max - self.cfg.step_min;
        for i in 0..N {
            let xi = at(&self.x.x, i);
            let mut d = if count > 0 {
                (xi - at(&centroid, i) / R::of_usize(count)).signum0()
            } else {
                R::ZERO
            };
            if d == R::ZERO {
                d = self.random_sign();
            }
            let u = self.uniform();
            let mut delta = self.step * (self.cfg.step_min + span * u);
            if delta < d_max + r_tr {
                delta += r_tr;
                if delta < d_max + r_tr {
                    delta += d_max;
                }
            }
            let mut y = clamp01(xi + d * delta);
            if y == xi {
                // On a bound with the step pointing out: step inwards instead.
                y = clamp01(xi - d * delta);
            }
            if let Some(c) = self.ycoord.get_mut(i) {
                *c = y;
            }
        }
        self.yf = [R::MAX; N];
        self.set_batch(Phase::Explore, N);
    }

    fn coordinate_point(&self, i: usize) -> [R; N] {
        let mut p = self.x.x;
        if let Some(c) = p.get_mut(i) {
            *c = at(&self.ycoord, i);
        }
        p
    }

    fn best_coordinate(&self) -> (usize, R) {
        let mut k = 0;
        let mut fk = R::MAX;
        for (i, &f) in self.yf.iter().enumerate() {
            if i == 0 || f < fk {
                k = i;
                fk = f;
            }
        }
        (k, fk)
    }

    fn after_coordinates(&mut self) {
        let (k, fk) = self.best_coordinate();
        if fk < self.x.f {
            let p = Point {
                x: self.coordinate_point(k),
                f: fk,
            };
            self.move_to(p);
            return;
        }
        if self.cfg.aps && self.evals.saturating_add(2) <= self.explore_limit {
            self.build_aps();
            self.set_batch(Phase::Aps, 2);
            return;
        }
        let p = Point {
            x: self.coordinate_point(k),
            f: fk,
        };
        self.move_to(p);
    }

    /// APS along the approximate descent direction (ADD): `v = Σ w_i u_i` with
    /// `u_i = −(y_i − x)/‖y_i − x‖` and `w_i ∝ Δf_i`. Only the direction of `v`
    /// is used, so the positive normaliser (`Σ Δf_j` or `Σ |Δf_j|`, equal in this
    /// branch where every `Δf_j ≥ 0`) drops out; the differences are divided by
    /// their largest magnitude so that `R::MAX` values cannot overflow.
    fn build_aps(&mut self) {
        let mut df = [R::ZERO; N];
        let mut m = R::ZERO;
        for (d, &f) in df.iter_mut().zip(self.yf.iter()) {
            let mut v = f - self.x.f;
            if !v.is_finite() {
                v = R::MAX;
            }
            *d = v;
            m = R::max_of(m, v.abs());
        }
        let mut dir = [R::ZERO; N];
        let mut norm2 = R::ZERO;
        if m > R::ZERO && m.is_finite() {
            for (i, (v, &d)) in dir.iter_mut().zip(df.iter()).enumerate() {
                let s = (at(&self.ycoord, i) - at(&self.x.x, i)).signum0();
                *v = -s * (d / m);
                norm2 += *v * *v;
            }
        }
        if norm2 <= R::ZERO || !norm2.is_finite() {
            // Flat or degenerate: a random direction.
            norm2 = R::ZERO;
            for v in dir.iter_mut() {
                *v = self.uniform() - R::of(0.5);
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
        let base = self.step * self.cfg.step_min;
        let s1 = self.uniform();
        let s2 = R::ONE + self.uniform();
        for (p, sigma) in self.aps.iter_mut().zip([s1, s2]) {
            let alpha = base * sigma;
            for ((c, &xi), &v) in p.x.iter_mut().zip(self.x.x.iter()).zip(dir.iter()) {
                *c = clamp01(xi + alpha * v / norm);
            }
            p.f = R::MAX;
        }
    }

    fn after_aps(&mut self) {
        let (k, fk) = self.best_coordinate();
        let mut next = Point {
            x: self.coordinate_point(k),
            f: fk,
        };
        for p in self.aps.iter() {
            if p.f < next.f {
                next = *p;
            }
        }
        self.move_to(next);
    }

    /// Record the old point in the tabu list and the visited regions, move to `p`
    /// (even when worse) and take the next step.
    fn move_to(&mut self, p: Point<R, N>) {
        self.tabu.insert(self.x.x, self.x.f);
        self.vrl.visit(&self.x.x, self.cfg.vrl_radius);
        self.x = p;
        self.inner = self.inner.saturating_add(1);
        self.begin_step();
    }

    fn end_main(&mut self) {
        self.main = self.main.saturating_add(1);
        if !self.improved {
            self.step = R::max_of(self.step * self.cfg.step_shrink, self.cfg.step_floor);
        }
        if self.main >= self.cfg.main_iterations
            || self.evals.saturating_add(1) > self.explore_limit
        {
            self.begin_intensification();
            return;
        }
        self.diversify();
    }

    // ----- diversification ---------------------------------------------------

    /// Exclusion radius of a region visited `phi` times.
    fn region_radius(&self, phi: u32) -> R {
        let g = self.cfg.gamma;
        let big_phi = g * (R::ONE - (-g * R::of(f64::from(phi.saturating_sub(1)))).exp());
        match self.cfg.frequency_rule {
            FrequencyRule::Shrink => self.cfg.vrl_radius / (R::ONE + big_phi),
            FrequencyRule::Grow => self.cfg.vrl_radius * (R::ONE + big_phi),
        }
    }

    /// Smallest `‖z − v‖ / radius(φ)` over the regions (≥ 1: outside all).
    fn spread(&self, z: &[R; N]) -> R {
        let mut s = R::MAX;
        for r in self.vrl.items.iter() {
            let d = dist2(z, &r.c).sqrt() / self.region_radius(r.phi);
            s = R::min_of(s, d);
        }
        s
    }

    fn diversify(&mut self) {
        let mut best_z = [R::ZERO; N];
        let mut best_s = -R::ONE;
        for _ in 0..self.cfg.diversification_attempts {
            let mut z = [R::ZERO; N];
            for v in z.iter_mut() {
                *v = self.uniform();
            }
            let s = self.spread(&z);
            if s > best_s {
                best_s = s;
                best_z = z;
            }
            if s >= R::ONE {
                break;
            }
        }
        self.x = Point {
            x: best_z,
            f: R::MAX,
        };
        self.set_batch(Phase::Diversify, 1);
    }

    // ----- intensification ---------------------------------------------------

    fn begin_intensification(&mut self) {
        self.next_start();
    }

    fn near_known(&self, x: &[R; N]) -> bool {
        let s2 = self.cfg.start_separation * self.cfg.start_separation;
        dist2(x, &self.best.x) < s2
            || self.optima.items.iter().any(|p| dist2(x, &p.x) < s2)
            || self
                .tabu
                .items
                .iter()
                .any(|e| e.used && e.x != *x && dist2(x, &e.x) < s2)
            || self
                .elites
                .items
                .iter()
                .zip(self.elite_used.iter())
                .any(|(e, &u)| u && e.x != *x && dist2(x, &e.x) < s2)
    }

    /// The best unused start of the configured source, marked used.
    fn pick_start(&mut self) -> Option<Point<R, N>> {
        match self.cfg.start_source {
            StartSource::TabuList => {
                let mut pick: Option<usize> = None;
                let mut pf = R::MAX;
                for (i, e) in self.tabu.items.iter().enumerate() {
                    if !e.used && (pick.is_none() || e.f < pf) {
                        pick = Some(i);
                        pf = e.f;
                    }
                }
                let slot = self.tabu.items.get_mut(pick?)?;
                slot.used = true;
                Some(Point {
                    x: slot.x,
                    f: slot.f,
                })
            }
            StartSource::Elite => {
                // Elites are sorted best first.
                let (i, used) = self
                    .elite_used
                    .iter_mut()
                    .enumerate()
                    .take(self.elites.items.len())
                    .find(|(_, u)| !**u)?;
                *used = true;
                self.elites.items.get(i).copied()
            }
        }
    }

    fn next_start(&mut self) {
        if !self.best_started && self.has_best {
            self.best_started = true;
            let b = self.best;
            self.begin_nm(b, true);
            return;
        }
        while self.starts_done < self.cfg.intensification_starts {
            let Some(e) = self.pick_start() else {
                break;
            };
            if self.near_known(&e.x) {
                continue;
            }
            self.starts_done += 1;
            self.begin_nm(e, false);
            return;
        }
        let t = if self.evals >= self.cfg.budget {
            Termination::BudgetExhausted
        } else {
            Termination::Completed
        };
        self.finish(t);
    }

    fn begin_nm(&mut self, start: Point<R, N>, first: bool) {
        let remaining = self.cfg.budget.saturating_sub(self.evals);
        if remaining == 0 {
            self.finish(Termination::BudgetExhausted);
            return;
        }
        let runs_left = 1 + self
            .cfg
            .intensification_starts
            .saturating_sub(self.starts_done) as u64;
        let mut share = remaining / runs_left.max(1);
        if first {
            share = share.max(remaining / 2);
        }
        let max_run = u64::from(self.cfg.nm_evals_per_dim).saturating_mul(N as u64);
        let cap = share.min(max_run).max(N as u64 + 1);
        let h = R::max_of(
            self.cfg.nm_size_min,
            self.cfg.nm_size * self.step * self.cfg.step_min,
        );
        self.nm.best = start;
        for (j, o) in self.nm.others.iter_mut().enumerate() {
            o.x = start.x;
            o.f = R::MAX;
            if let Some(c) = o.x.get_mut(j) {
                let up = *c + h;
                *c = if up <= R::ONE { up } else { clamp01(*c - h) };
            }
        }
        self.nm.start_evals = self.evals;
        self.nm.cap = cap;
        self.nm.restarts = 0;
        self.set_batch(Phase::Nm(NmStage::Build), N);
    }

    fn nm_evals(&self) -> u64 {
        self.evals.saturating_sub(self.nm.start_evals)
    }

    fn nm_room(&self, k: u64) -> bool {
        self.nm_evals().saturating_add(k) <= self.nm.cap
    }

    fn end_nm(&mut self) {
        self.optima.offer(self.nm.best, &self.scale, self.cfg.d_min);
        self.next_start();
    }

    fn nm_trial(&mut self, coef: R, stage: NmStage) {
        let w = self.nm.worst();
        for ((t, &c), &wi) in self
            .nm
            .trial
            .x
            .iter_mut()
            .zip(self.nm.xbar.iter())
            .zip(w.x.iter())
        {
            *t = clamp01(c + coef * (c - wi));
        }
        self.nm.trial.f = R::MAX;
        self.set_batch(Phase::Nm(stage), 1);
    }

    /// Termination test, then a reflection.
    fn nm_iterate(&mut self) {
        let frange = self.nm.worst().f - self.nm.best.f;
        let ftol = self.cfg.nm_ftol_abs
            + R::max_of(self.cfg.nm_ftol_rel, R::of(4.0) * R::EPSILON) * self.nm.best.f.abs();
        let xtol = R::max_of(self.cfg.nm_xtol, R::of(8.0) * R::EPSILON);
        let (sigma_plus, _) = self.nm.edges();
        if frange <= ftol || sigma_plus <= xtol || !self.nm_room(1) {
            self.end_nm();
            return;
        }
        self.nm.xbar = self.nm.centroid();
        self.nm_trial(R::ONE, NmStage::Reflect);
    }

    fn nm_accept(&mut self, p: Point<R, N>) {
        if let Some(w) = self.nm.others.last_mut() {
            *w = p;
        }
        self.nm.sort();
        self.nm_after_iteration();
    }

    fn nm_shrink(&mut self) {
        if !self.nm_room(N as u64) {
            self.end_nm();
            return;
        }
        let b = self.nm.best.x;
        for o in self.nm.others.iter_mut() {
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
        let fbar = self.nm.mean();
        if self.nm.restarts < self.cfg.nm_max_restarts && self.nm_room(N as u64 + 1) {
            let g = self.nm.gradient();
            let g2 = g.map_or(R::ZERO, |g| g.iter().fold(R::ZERO, |s, &v| s + v * v));
            let stalled = match g {
                Some(_) => {
                    let need = match self.cfg.nm_restart_test {
                        RestartTest::Kelley => self.cfg.nm_alpha * g2,
                        RestartTest::Scaled => {
                            let (sigma_plus, _) = self.nm.edges();
                            self.cfg.nm_alpha * g2.sqrt() * sigma_plus
                        }
                    };
                    fbar - self.nm.fbar_old >= -need
                }
                None => true,
            };
            if stalled && g2.is_finite() {
                self.nm_restart(g);
                return;
            }
        }
        self.nm.fbar_old = fbar;
        self.nm_iterate();
    }

    /// Oriented restart: keep the best vertex, new vertices
    /// `x1 − (σ_min/2)·sign(g_i)·e_i` (sign(0) = +).
    fn nm_restart(&mut self, g: Option<[R; N]>) {
        let (_, sigma_min) = self.nm.edges();
        let xtol = R::max_of(self.cfg.nm_xtol, R::of(8.0) * R::EPSILON);
        let beta = R::max_of(sigma_min * R::of(0.5), R::of(4.0) * xtol);
        let g = g.unwrap_or([R::ZERO; N]);
        let b = self.nm.best.x;
        for (j, o) in self.nm.others.iter_mut().enumerate() {
            o.x = b;
            o.f = R::MAX;
            let s = if at(&g, j) < R::ZERO { -R::ONE } else { R::ONE };
            if let Some(c) = o.x.get_mut(j) {
                let bj = *c;
                let mut y = clamp01(bj - beta * s);
                if y == bj {
                    y = clamp01(bj + beta * s);
                }
                *c = y;
            }
        }
        self.nm.restarts += 1;
        self.set_batch(Phase::Nm(NmStage::Restart), N);
    }

    fn nm_after(&mut self, stage: NmStage) {
        match stage {
            NmStage::Build | NmStage::Restart => {
                self.nm.sort();
                self.nm.fbar_old = self.nm.mean();
                self.nm_iterate();
            }
            NmStage::Shrink => {
                self.nm.sort();
                self.nm_after_iteration();
            }
            NmStage::Reflect => {
                let r = self.nm.trial;
                self.nm.xr = r;
                let worst = self.nm.worst().f;
                if r.f < self.nm.best.f {
                    if self.nm_room(1) {
                        self.nm_trial(R::of(2.0), NmStage::Expand);
                    } else {
                        self.nm_accept(r);
                    }
                } else if r.f < self.nm.second_worst_f() {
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
                let e = self.nm.trial;
                let r = self.nm.xr;
                self.nm_accept(if e.f < r.f { e } else { r });
            }
            NmStage::OutsideContract => {
                let c = self.nm.trial;
                if c.f <= self.nm.xr.f {
                    self.nm_accept(c);
                } else {
                    self.nm_shrink();
                }
            }
            NmStage::InsideContract => {
                let c = self.nm.trial;
                if c.f < self.nm.worst().f {
                    self.nm_accept(c);
                } else {
                    self.nm_shrink();
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
