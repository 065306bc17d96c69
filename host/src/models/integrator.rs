//! The integrator the configuration asks for, for any of the three models: the
//! Rosenbrock methods through the model's own structured [`LinearSolve`], the
//! explicit methods as they are.

use hemopt_core::ode::{
    Dopri5, Integrator, LinearSolve, Rk4, Rosenbrock, RosenbrockMethod, Stats, StepMode, System,
    Tolerances, Work,
};
use hemopt_core::OdeError;

use crate::config::{Config, Method};
use crate::error::HemoptError;

/// The configured integrator of an `N`-state model whose structured solver is `L`.
// One integrator per evaluation, built once and moved into the run: its size is
// not worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
pub enum AnyIntegrator<const N: usize, L> {
    /// A Rosenbrock method (Ros23 or Rodas4) with dense output.
    Rosenbrock(Rosenbrock<f64, N, L>),
    /// Dormand–Prince 5(4).
    Dopri5(Dopri5<f64, N>),
    /// RK4.
    Rk4(Rk4<f64>),
}

impl<const N: usize, L: Default> AnyIntegrator<N, L> {
    /// The integrator `cfg` asks for, with absolute tolerances `atol`.
    pub fn from_config(cfg: &Config, atol: [f64; N]) -> Result<Self, HemoptError> {
        let ic = &cfg.integrator;
        let tol = Tolerances::new(ic.rtol, atol, 1e-14, ic.h_max_s)?;
        let rosenbrock = |m| {
            AnyIntegrator::Rosenbrock(Rosenbrock::new(m, StepMode::Adaptive(tol), L::default()))
        };
        Ok(match ic.method {
            Method::Rosenbrock23 => rosenbrock(RosenbrockMethod::Ros23),
            Method::Rodas4 => rosenbrock(RosenbrockMethod::Rodas4),
            Method::Dopri5 => AnyIntegrator::Dopri5(Dopri5::new(tol)),
            Method::Rk4 => AnyIntegrator::Rk4(Rk4::new(ic.rk4_step_s)),
        })
    }
}

impl<const N: usize, L> Work for AnyIntegrator<N, L> {
    fn stats(&self) -> Stats {
        match self {
            AnyIntegrator::Rosenbrock(i) => i.stats(),
            AnyIntegrator::Dopri5(i) => i.stats(),
            AnyIntegrator::Rk4(i) => i.stats(),
        }
    }
    fn reset(&mut self) {
        match self {
            AnyIntegrator::Rosenbrock(i) => i.reset(),
            AnyIntegrator::Dopri5(i) => i.reset(),
            AnyIntegrator::Rk4(i) => i.reset(),
        }
    }
}

impl<S: System<f64, N>, L: LinearSolve<f64, N, S>, const N: usize> Integrator<f64, N, S>
    for AnyIntegrator<N, L>
{
    fn advance(
        &mut self,
        sys: &S,
        t: &mut f64,
        y: &mut [f64; N],
        t_end: f64,
    ) -> Result<(), OdeError> {
        match self {
            AnyIntegrator::Rosenbrock(i) => i.advance(sys, t, y, t_end),
            AnyIntegrator::Dopri5(i) => i.advance(sys, t, y, t_end),
            AnyIntegrator::Rk4(i) => i.advance(sys, t, y, t_end),
        }
    }
}
