//! The least-squares problem of a fit and its solution from one start.
//!
//! The unknowns are the log-ratios `θ_j = ln(p_j / p_j⁰)` of the fitted
//! parameters to the configuration's values, each held in `[−L, L]`,
//! `L = ln(bound_factor)`, through `θ = L·tanh(u / L)`: the Levenberg–Marquardt
//! solver (MINPACK's, from the `levenberg-marquardt` crate) moves `u` freely,
//! positivity and bounds hold by construction, and near the start `θ ≈ u`.
//!
//! Each evaluation is the mount on the shaker ([`crate::dynstiff::measure_from`])
//! at every measured amplitude and frequency, in parallel: each point's
//! periodic orbit found by shooting, starting from the orbit of the last
//! accepted parameters (fewer periods; the orbit is the same from any start).
//! The Jacobian comes from the parameter sensitivities of each orbit
//! ([`super::sensitivity`]).

use std::cell::{Cell, RefCell};

use hemopt_core::hem::{HemParams, HemRaw, Shaker};
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;

use super::data::Measurement;
use super::sensitivity::{harmonic_derivatives, Perturbed, EPS};
use crate::dynstiff::{measure_from, DynStiffPoint, DynStiffSettings, Orbit};

/// Why an evaluation has no residuals.
#[derive(Debug, Clone)]
pub enum EvalFailure {
    /// The parameters are outside what the mount accepts (the message names
    /// the field and its range).
    Invalid(String),
    /// The simulation failed at a point.
    Simulation {
        /// The point's index.
        point: usize,
        /// The integrator's error.
        error: hemopt_core::OdeError,
    },
    /// The mount has no stable periodic response of the forcing's period at a
    /// point.
    NotPeriodic {
        /// The point's index.
        point: usize,
        /// What the response is instead.
        response: crate::dynstiff::Response,
    },
}

/// The forward model: the configuration's mount, the fitted parameters, the
/// data.
#[derive(Debug, Clone, Copy)]
pub struct Forward<'a> {
    /// The mount of the configuration (the starting values).
    pub base: &'a HemRaw<f64>,
    /// The fitted parameters, as named in `[hem]`.
    pub names: &'a [&'static str],
    /// The measured points.
    pub data: &'a [Measurement],
    /// The dynamic-stiffness settings of every evaluation.
    pub settings: &'a DynStiffSettings,
}

/// One evaluation: the model's points, the residuals (two per point, see
/// [`residual_pair`]) and each point's periodic orbit.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The model at each measured point.
    pub points: Vec<DynStiffPoint>,
    /// `[r_K, r_φ]` of each point, flattened.
    pub residuals: Vec<f64>,
    /// The periodic orbit of each point.
    pub orbits: Vec<Orbit>,
}

impl Evaluation {
    /// Half the sum of squared residuals.
    pub fn cost(&self) -> f64 {
        0.5 * self.residuals.iter().map(|r| r * r).sum::<f64>()
    }
}

/// The residuals of one point: the relative error of |K| and the error of the
/// loss angle in radians (wrapped into (−π, π]), model minus measurement.
/// Together they are, to first order, the real and imaginary parts of
/// `ln(K*_model / K*_measured)`, so one weight suits both.
pub fn residual_pair(m: &Measurement, p: &DynStiffPoint) -> [f64; 2] {
    let rk = (p.stiffness_n_per_m - m.stiffness_n_per_m) / m.stiffness_n_per_m;
    let d = (p.loss_angle_deg - m.loss_angle_deg).to_radians();
    let tau = 2.0 * std::f64::consts::PI;
    let wrapped = d - tau * ((d + std::f64::consts::PI) / tau).floor();
    [rk, wrapped]
}

impl Forward<'_> {
    /// The mount at log-ratios `theta`.
    pub fn mount(&self, theta: &[f64]) -> Result<HemParams<f64>, EvalFailure> {
        let mut raw = *self.base;
        for (name, t) in self.names.iter().zip(theta) {
            let slot = super::value_mut(&mut raw, name)
                .ok_or_else(|| EvalFailure::Invalid(format!("hem.{name} is not a value")))?;
            *slot *= t.exp();
        }
        HemParams::new(raw).map_err(|e| EvalFailure::Invalid(e.field.to_string()))
    }

    /// The fitted parameters' values at `theta` (SI units).
    pub fn values(&self, theta: &[f64]) -> Vec<f64> {
        self.names
            .iter()
            .zip(theta)
            .map(|(name, t)| super::value_of(self.base, name).map_or(f64::NAN, |v| v * t.exp()))
            .collect()
    }

    /// Evaluate at `theta`, each point starting from the orbit `warm` holds
    /// for it (or from the mount's linear response).
    pub fn evaluate(
        &self,
        theta: &[f64],
        warm: Option<&[Orbit]>,
    ) -> Result<Evaluation, EvalFailure> {
        let hem = self.mount(theta)?;
        let runs: Vec<Result<(DynStiffPoint, Orbit), EvalFailure>> = self
            .data
            .par_iter()
            .enumerate()
            .map(|(i, m)| self.point(&hem, i, m, warm.and_then(|w| w.get(i))))
            .collect();
        let mut ev = Evaluation {
            points: Vec::with_capacity(self.data.len()),
            residuals: Vec::with_capacity(2 * self.data.len()),
            orbits: Vec::with_capacity(self.data.len()),
        };
        for (run, m) in runs.into_iter().zip(self.data) {
            let (p, o) = run?;
            ev.residuals.extend(residual_pair(m, &p));
            ev.points.push(p);
            ev.orbits.push(o);
        }
        Ok(ev)
    }

    fn point(
        &self,
        hem: &HemParams<f64>,
        i: usize,
        m: &Measurement,
        warm: Option<&Orbit>,
    ) -> Result<(DynStiffPoint, Orbit), EvalFailure> {
        let (p, orbit) = measure_from(
            hem,
            m.amplitude_mm * 1e-3,
            m.frequency_hz,
            self.settings,
            warm.map(|o| (&o.state, Some(&o.monodromy))),
        )
        .map_err(|error| EvalFailure::Simulation { point: i, error })?;
        match orbit {
            Some(o) if p.steady => Ok((p, o)),
            _ => Err(EvalFailure::NotPeriodic {
                point: i,
                response: p.response,
            }),
        }
    }

    /// The mounts `θ_j + ε` (or `− ε` where `+` leaves the allowed range)
    /// of [`super::sensitivity`].
    fn perturbed(
        &self,
        theta: &[f64],
        amplitude_m: f64,
        omega: f64,
    ) -> Result<Perturbed, EvalFailure> {
        let mut shakers = Vec::with_capacity(theta.len());
        let mut eps = Vec::with_capacity(theta.len());
        for j in 0..theta.len() {
            let mut found = None;
            for e in [EPS, -EPS] {
                let mut t = theta.to_vec();
                if let Some(x) = t.get_mut(j) {
                    *x += e;
                }
                if let Ok(h) = self.mount(&t) {
                    found = Some((h, e));
                    break;
                }
            }
            let (h, e) = found.ok_or_else(|| {
                EvalFailure::Invalid(format!("hem.{}", self.names.get(j).copied().unwrap_or("?")))
            })?;
            shakers.push(Shaker {
                hem: h,
                amplitude: amplitude_m,
                omega,
            });
            eps.push(e);
        }
        let in_fluid = self
            .names
            .iter()
            .map(|n| !matches!(*n, "k_r" | "c_r"))
            .collect();
        let index = self
            .names
            .iter()
            .map(|n| hemopt_core::hem::hem_parameter(n).map_or(usize::MAX, |(i, _)| i))
            .collect();
        Ok(Perturbed {
            shakers,
            in_fluid,
            eps,
            index,
        })
    }

    /// The Jacobian of the residuals in `theta` at `at` (evaluated at
    /// `theta`), from the sensitivities of each point's orbit.
    pub fn jacobian(&self, theta: &[f64], at: &Evaluation) -> Result<DMatrix<f64>, EvalFailure> {
        let hem = self.mount(theta)?;
        let n = theta.len();
        let rows: Vec<Result<[Vec<f64>; 2], EvalFailure>> = self
            .data
            .par_iter()
            .enumerate()
            .map(|(i, m)| {
                let (Some(p), Some(o)) = (at.points.get(i), at.orbits.get(i)) else {
                    return Err(EvalFailure::Invalid(String::new()));
                };
                let amp = m.amplitude_mm * 1e-3;
                let pert =
                    self.perturbed(theta, amp, 2.0 * std::f64::consts::PI * m.frequency_hz)?;
                let d = harmonic_derivatives(&hem, &pert, amp, p, o, self.settings)
                    .map_err(|error| EvalFailure::Simulation { point: i, error })?;
                // r_K = |K|/|K|_m − 1, r_φ = atan2(K'', K') − φ_m
                let (k1, k2) = (p.storage_n_per_m, p.loss_n_per_m);
                let mag2 = k1 * k1 + k2 * k2;
                let mag = mag2.sqrt();
                let rk = d
                    .iter()
                    .map(|(a, b)| (k1 * a + k2 * b) / (mag * m.stiffness_n_per_m))
                    .collect();
                let rphi = d.iter().map(|(a, b)| (k1 * b - k2 * a) / mag2).collect();
                Ok([rk, rphi])
            })
            .collect();
        let mut jac = DMatrix::zeros(2 * self.data.len(), n);
        for (i, r) in rows.into_iter().enumerate() {
            let [rk, rphi] = r?;
            for (j, (a, b)) in rk.into_iter().zip(rphi).enumerate() {
                if let Some(x) = jac.get_mut((2 * i, j)) {
                    *x = a;
                }
                if let Some(x) = jac.get_mut((2 * i + 1, j)) {
                    *x = b;
                }
            }
        }
        Ok(jac)
    }
}

/// `θ = L·tanh(u / L)` and its derivative.
pub fn theta_of(u: f64, half_width: f64) -> (f64, f64) {
    let t = (u / half_width).tanh();
    (half_width * t, 1.0 - t * t)
}

/// The inverse of [`theta_of`], for a `θ` strictly inside the bounds.
pub fn u_of(theta: f64, half_width: f64) -> f64 {
    half_width * (theta / half_width).clamp(-0.999_999, 0.999_999).atanh()
}

/// What stopped a start.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The solver's convergence tests were met.
    Converged,
    /// The iteration limit was reached.
    IterationLimit,
    /// The solver could not improve further (tolerances at machine precision,
    /// or too many evaluations).
    Stalled(String),
    /// An evaluation of the Jacobian failed.
    Failed(String),
}

impl Stop {
    /// In words, for reports.
    pub fn describe(&self) -> String {
        match self {
            Stop::Converged => "converged".into(),
            Stop::IterationLimit => "iteration limit".into(),
            Stop::Stalled(why) => format!("no further improvement ({why})"),
            Stop::Failed(why) => format!("stopped: {why}"),
        }
    }
}

/// The outcome of one start.
#[derive(Debug, Clone)]
pub struct StartOutcome {
    /// Log-ratios at the end.
    pub theta: Vec<f64>,
    /// The evaluation there.
    pub evaluation: Evaluation,
    /// Jacobian evaluations (iterations).
    pub iterations: usize,
    /// Residual evaluations, the Jacobians' included.
    pub evaluations: usize,
    /// What stopped it.
    pub stop: Stop,
}

/// Settings of the solver.
#[derive(Debug, Clone, Copy)]
pub struct SolverSettings {
    /// `L`: each `θ` in `[−L, L]`.
    pub half_width: f64,
    /// The most iterations (Jacobians) of one start.
    pub max_iterations: usize,
}

struct Problem<'a> {
    fwd: Forward<'a>,
    settings: SolverSettings,
    u: DVector<f64>,
    /// The last evaluation, at `u` of the time.
    last: RefCell<Option<(DVector<f64>, Evaluation)>>,
    /// The evaluation of least cost so far, at `u` of the time: where a
    /// start ends when the solver stops on parameters that fail to evaluate.
    best: RefCell<Option<(DVector<f64>, Evaluation)>>,
    /// The orbits of the last accepted parameters (where the last Jacobian
    /// was taken, or the start).
    accepted: RefCell<Vec<Orbit>>,
    iterations: Cell<usize>,
    evaluations: Cell<usize>,
    failure: RefCell<Option<String>>,
    limit_hit: Cell<bool>,
}

impl Problem<'_> {
    fn theta(&self, u: &DVector<f64>) -> (Vec<f64>, Vec<f64>) {
        u.iter()
            .map(|&x| theta_of(x, self.settings.half_width))
            .unzip()
    }

    /// The evaluation at the current `u`, cached.
    fn current(&self) -> Option<Evaluation> {
        if let Some((u, ev)) = self.last.borrow().as_ref() {
            if *u == self.u {
                return Some(ev.clone());
            }
        }
        let (theta, _) = self.theta(&self.u);
        let warm = self.accepted.borrow().clone();
        self.evaluations.set(self.evaluations.get() + 1);
        let ev = self.fwd.evaluate(&theta, Some(&warm)).ok()?;
        *self.last.borrow_mut() = Some((self.u.clone(), ev.clone()));
        let better = self
            .best
            .borrow()
            .as_ref()
            .is_none_or(|(_, b)| ev.cost() < b.cost());
        if better {
            *self.best.borrow_mut() = Some((self.u.clone(), ev.clone()));
        }
        Some(ev)
    }
}

/// A residual vector the solver rejects: parameters the mount does not accept
/// or a simulation that failed.
const PENALTY: f64 = 1e3;

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.u.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let rows = 2 * self.fwd.data.len();
        Some(match self.current() {
            Some(ev) => DVector::from_vec(ev.residuals),
            None => DVector::from_element(rows, PENALTY),
        })
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        if self.iterations.get() >= self.settings.max_iterations {
            self.limit_hit.set(true);
            return None;
        }
        let ev = self.current()?;
        self.iterations.set(self.iterations.get() + 1);
        self.accepted.borrow_mut().clone_from(&ev.orbits);
        let (theta, dtheta) = self.theta(&self.u);
        self.evaluations.set(self.evaluations.get() + 1);
        match self.fwd.jacobian(&theta, &ev) {
            Ok(mut jac) => {
                for (j, d) in dtheta.iter().enumerate() {
                    jac.column_mut(j).scale_mut(*d);
                }
                Some(jac)
            }
            Err(e) => {
                *self.failure.borrow_mut() = Some(match e {
                    EvalFailure::Invalid(f) => format!("a difference step leaves the range of {f}"),
                    EvalFailure::Simulation { .. } => "the sensitivities' simulation failed".into(),
                    EvalFailure::NotPeriodic { .. } => "a point has no periodic response".into(),
                });
                None
            }
        }
    }
}

/// Minimize from `theta0`, whose evaluation `start` is known.
pub fn solve(
    fwd: Forward<'_>,
    settings: SolverSettings,
    theta0: &[f64],
    start: Evaluation,
) -> StartOutcome {
    let u0 = DVector::from_iterator(
        theta0.len(),
        theta0.iter().map(|&t| u_of(t, settings.half_width)),
    );
    let problem = Problem {
        fwd,
        settings,
        accepted: RefCell::new(start.orbits.clone()),
        best: RefCell::new(Some((u0.clone(), start.clone()))),
        last: RefCell::new(Some((u0.clone(), start))),
        u: u0,
        iterations: Cell::new(0),
        evaluations: Cell::new(1),
        failure: RefCell::new(None),
        limit_hit: Cell::new(false),
    };
    let (problem, report) = LevenbergMarquardt::new()
        .with_ftol(1e-6)
        .with_xtol(1e-6)
        .with_patience(8)
        .minimize(problem);
    let stop = match report.termination {
        TerminationReason::Converged { .. }
        | TerminationReason::Orthogonal
        | TerminationReason::ResidualsZero => Stop::Converged,
        TerminationReason::User(_) if problem.limit_hit.get() => Stop::IterationLimit,
        TerminationReason::User(_) => Stop::Failed(
            problem
                .failure
                .borrow()
                .clone()
                .unwrap_or_else(|| "an evaluation failed".into()),
        ),
        TerminationReason::LostPatience => Stop::Stalled("evaluation limit".into()),
        TerminationReason::NoImprovementPossible(w) => {
            Stop::Stalled(format!("{w} at machine precision"))
        }
        other => Stop::Failed(format!("{other:?}")),
    };
    let evaluation = problem.current();
    let iterations = problem.iterations.get();
    let evaluations = problem.evaluations.get();
    // The solver leaves its parameters at the best point it accepted, whose
    // evaluation is cached or repeats an earlier one; should that fail, the
    // least-cost evaluation of the start.
    let (u, evaluation) = match evaluation {
        Some(ev) => (problem.u.clone(), ev),
        None => match problem.best.borrow_mut().take() {
            Some(b) => b,
            None => (
                problem.u.clone(),
                Evaluation {
                    points: Vec::new(),
                    residuals: vec![PENALTY; 2 * fwd.data.len()],
                    orbits: Vec::new(),
                },
            ),
        },
    };
    let (theta, _) = problem.theta(&u);
    StartOutcome {
        theta,
        evaluation,
        iterations,
        evaluations,
        stop,
    }
}
