//! Parameters of Directed Tabu Search, with the defaults that `docs/dts.md`
//! measured and justifies. Lengths are in the optimizer's normalised
//! coordinates (the box mapped to `[0, 1]^n`, so Δ = 1) except
//! [`DtsConfig::d_min`], which is in design-variable units.

use super::memory::Size;
use crate::error::ParamError;
use crate::real::Real;

/// How a region's visit count φ changes its exclusion radius during
/// diversification (`Φ(φ) = γ(1 − e^{−γ(φ−1)})`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FrequencyRule {
    /// The public re-implementation's rule: reject `z` when `(1 + Φ)·‖z − v‖ < ρ`,
    /// i.e. the radius shrinks to `ρ/(1 + Φ)` as visits accumulate.
    Shrink,
    /// The intuitive rule: reject `z` when `‖z − v‖ < ρ·(1 + Φ)`, so frequently
    /// visited regions repel more.
    Grow,
}

/// When Nelder–Mead counts as stalled and makes an oriented restart; `f̄` is the
/// mean vertex value, `g` the simplex gradient, σ₊ the largest edge from the
/// best vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RestartTest {
    /// Kelley's test `f̄_{k+1} − f̄_k ≥ −α‖g‖²` (depends on the scale of `f`).
    Kelley,
    /// The same test made scale-free: `f̄_{k+1} − f̄_k ≥ −α‖g‖σ₊`.
    Scaled,
}

/// Where intensification takes its starts (after the global best).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum StartSource {
    /// The best tabu-list entries (the re-implementation's choice).
    TabuList,
    /// The elite set: the best exploration points, pairwise at least
    /// [`DtsConfig::elite_separation`] apart.
    Elite,
}

/// Every parameter of the search. Build with [`DtsConfig::for_dimension`] and
/// change fields as needed; [`crate::dts::Dts::new`] validates them.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DtsConfig<R: Real> {
    /// Hard cap on objective evaluations over all phases (asked points).
    pub budget: u64,
    /// Main iterations `l_main` (exploration + diversification rounds) before
    /// intensification.
    pub main_iterations: u32,
    /// Exploration steps `l_inner` per main iteration.
    pub inner_iterations: u32,
    /// Tabu-list size used, at most the capacity `L` (a larger size is rejected).
    pub tabu_size: usize,
    /// Visited-regions-list size used, at most the capacity `V` (a larger size is
    /// rejected).
    pub vrl_size: usize,
    /// Tabu Region radius `r_TR`.
    pub r_tabu: R,
    /// Semi-Tabu Region radius `r_STR`.
    pub r_semi_tabu: R,
    /// Visited-region radius ρ.
    pub vrl_radius: R,
    /// Visit-frequency weight γ.
    pub gamma: R,
    /// Effect of the visit count in diversification.
    pub frequency_rule: FrequencyRule,
    /// Diversification samples tried before taking the best-spread one.
    pub diversification_attempts: u32,
    /// Shortest initial exploration step (fraction of the box edge).
    pub step_min: R,
    /// Longest initial exploration step (fraction of the box edge).
    pub step_max: R,
    /// Factor applied to the step after a main iteration that did not improve the
    /// global best (1: a fixed step, the measured best).
    pub step_shrink: R,
    /// Floor of the step factor.
    pub step_floor: R,
    /// Scale `r_TR` and `r_STR` with the step factor.
    pub scale_regions_with_step: bool,
    /// Use APS (two points along the approximate descent direction) when no
    /// coordinate trial point improves.
    pub aps: bool,
    /// Source of the intensification starts.
    pub start_source: StartSource,
    /// Least distance between two elite points (normalised units).
    pub elite_separation: R,
    /// Intensification starts besides the global best (taken from the tabu list,
    /// best first).
    pub intensification_starts: usize,
    /// A tabu-list start closer than this to the global best, to an earlier start
    /// or to a found local optimum is skipped.
    pub start_separation: R,
    /// Edge of the initial Nelder–Mead simplex, as a multiple of the current
    /// exploration step factor times `step_min`.
    pub nm_size: R,
    /// Smallest edge of the initial simplex.
    pub nm_size_min: R,
    /// Nelder–Mead stops when `f_worst − f_best ≤ nm_ftol_abs + nm_ftol_rel·|f_best|`…
    pub nm_ftol_rel: R,
    /// … (absolute part of the value tolerance) …
    pub nm_ftol_abs: R,
    /// … or when every vertex lies within this distance of the best one.
    pub nm_xtol: R,
    /// Evaluations per Nelder–Mead run, per variable (Kelley's default: 200).
    pub nm_evals_per_dim: u32,
    /// Oriented restarts allowed per Nelder–Mead run.
    pub nm_max_restarts: u32,
    /// Sufficient-decrease constant α of the stagnation test.
    pub nm_alpha: R,
    /// The stagnation test that triggers an oriented restart.
    pub nm_restart_test: RestartTest,
    /// Share of `budget` kept back for intensification when the budget binds.
    pub intensification_share: R,
    /// Least distance between two reported local optima, in design-variable units.
    pub d_min: R,
    /// Stop as soon as the best value is at or below this (`None`: never).
    pub target: Option<R>,
}

impl<R: Real> DtsConfig<R> {
    /// The defaults for `n` variables (see `docs/dts.md` for how each was chosen).
    /// Their `tabu_size`, `max(16, 2n + 2)`, needs a tabu-list capacity `L` at
    /// least that large (the default capacity serves up to n = 7).
    pub fn for_dimension(n: usize) -> Self {
        let n32 = u32::try_from(n).unwrap_or(u32::MAX);
        DtsConfig {
            budget: 50_000,
            main_iterations: 7,
            inner_iterations: n32.saturating_mul(5).saturating_add(1) / 2,
            tabu_size: usize::max(16, 2 * n + 2),
            vrl_size: 32,
            r_tabu: R::of(0.01),
            r_semi_tabu: R::of(0.02),
            vrl_radius: R::of(0.2),
            gamma: R::of(0.25),
            frequency_rule: FrequencyRule::Shrink,
            diversification_attempts: 100,
            step_min: R::of(0.1),
            step_max: R::of(0.2),
            step_shrink: R::ONE,
            step_floor: R::of(1e-3),
            scale_regions_with_step: false,
            aps: true,
            start_source: StartSource::Elite,
            elite_separation: R::of(0.2),
            intensification_starts: 2 * n,
            start_separation: R::of(0.05),
            nm_size: R::of(0.5),
            nm_size_min: R::of(1e-3),
            nm_ftol_rel: R::of(1e-8),
            nm_ftol_abs: R::of(1e-10),
            nm_xtol: R::of(1e-7),
            nm_evals_per_dim: 1000,
            nm_max_restarts: 3,
            nm_alpha: R::of(1e-4),
            nm_restart_test: RestartTest::Scaled,
            intensification_share: R::of(0.3),
            d_min: R::of(0.2),
            target: None,
        }
    }

    /// Check every field; the memory sizes against the capacities `L` and `V`.
    pub(crate) fn validate<const L: usize, const V: usize>(
        &self,
        n: usize,
    ) -> Result<MemorySizes<L, V>, ParamError> {
        let f = |v: R| v.to_f64();
        ParamError::check("dts.budget", self.budget as f64, 1.0, f64::INFINITY, false)?;
        ParamError::check(
            "dts.main_iterations",
            f64::from(self.main_iterations),
            1.0,
            1e9,
            false,
        )?;
        ParamError::check(
            "dts.inner_iterations",
            f64::from(self.inner_iterations),
            1.0,
            1e9,
            false,
        )?;
        let sizes = MemorySizes {
            tabu: Size::new("dts.tabu_size", self.tabu_size)?,
            vrl: Size::new("dts.vrl_size", self.vrl_size)?,
        };
        ParamError::check("dts.r_tabu", f(self.r_tabu), 0.0, 1.0, false)?;
        ParamError::check("dts.r_semi_tabu", f(self.r_semi_tabu), 0.0, 1.0, false)?;
        ParamError::check("dts.vrl_radius", f(self.vrl_radius), 0.0, 1.0, true)?;
        ParamError::check("dts.gamma", f(self.gamma), 0.0, 10.0, false)?;
        ParamError::check(
            "dts.diversification_attempts",
            f64::from(self.diversification_attempts),
            1.0,
            1e6,
            false,
        )?;
        ParamError::check("dts.step_min", f(self.step_min), 0.0, 1.0, true)?;
        ParamError::check(
            "dts.step_max",
            f(self.step_max),
            f(self.step_min),
            1.0,
            false,
        )?;
        ParamError::check("dts.step_shrink", f(self.step_shrink), 0.0, 1.0, true)?;
        ParamError::check("dts.step_floor", f(self.step_floor), 0.0, 1.0, true)?;
        ParamError::check(
            "dts.intensification_starts",
            self.intensification_starts as f64,
            0.0,
            1e9,
            false,
        )?;
        ParamError::check(
            "dts.elite_separation",
            f(self.elite_separation),
            0.0,
            2.0,
            false,
        )?;
        ParamError::check(
            "dts.start_separation",
            f(self.start_separation),
            0.0,
            2.0,
            false,
        )?;
        ParamError::check("dts.nm_size", f(self.nm_size), 0.0, 10.0, true)?;
        ParamError::check("dts.nm_size_min", f(self.nm_size_min), 0.0, 1.0, true)?;
        ParamError::check("dts.nm_ftol_rel", f(self.nm_ftol_rel), 0.0, 1.0, false)?;
        ParamError::check("dts.nm_ftol_abs", f(self.nm_ftol_abs), 0.0, f64::MAX, false)?;
        ParamError::check("dts.nm_xtol", f(self.nm_xtol), 0.0, 1.0, false)?;
        ParamError::check(
            "dts.nm_evals_per_dim",
            f64::from(self.nm_evals_per_dim),
            1.0,
            1e9,
            false,
        )?;
        ParamError::check(
            "dts.nm_max_restarts",
            f64::from(self.nm_max_restarts),
            0.0,
            1e6,
            false,
        )?;
        ParamError::check("dts.nm_alpha", f(self.nm_alpha), 0.0, 1.0, false)?;
        ParamError::check(
            "dts.intensification_share",
            f(self.intensification_share),
            0.0,
            1.0,
            false,
        )?;
        ParamError::check("dts.d_min", f(self.d_min), 0.0, f64::MAX, false)?;
        if let Some(t) = self.target {
            ParamError::check("dts.target", f(t), f64::MIN, f64::MAX, false)?;
        }
        ParamError::check("dts.dimension", n as f64, 1.0, 255.0, false)?;
        Ok(sizes)
    }
}

/// The used sizes of the tabu list (capacity `L`) and the visited regions list
/// (capacity `V`), as [`DtsConfig::validate`] found them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MemorySizes<const L: usize, const V: usize> {
    pub tabu: Size<L>,
    pub vrl: Size<V>,
}
