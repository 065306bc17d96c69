//! # hemopt-core
//!
//! The `no_std`, allocation-free heart of hemopt, a toolkit for designing hydraulic
//! engine mounts (HEMs). Everything here runs unchanged on a Cortex-M4F mount
//! controller and on a workstation; it is generic over `f32` and `f64` ([`Real`]).
//!
//! ## Layers, bottom to top
//!
//! - [`real`]: the scalar trait, every transcendental function through `libm`
//!   (or `micromath` for fast `f32`), and a single-precision sine–cosine pair;
//! - [`error`]: typed `Copy` errors; nothing in the core panics;
//! - [`system`]: the [`System`](system::System) (what an integrator integrates) and
//!   [`Model`](system::Model) (what an objective observes) traits;
//! - [`linalg`]: fixed-size dense LU with partial pivoting;
//! - [`hem`]: the mount of seed eqs. (1)–(9) and their analytic partial derivatives:
//!   validated parameters, fluid state, forces on the upper end and on the base, the
//!   fluid's energy, and the mount's block of a Rosenbrock matrix solved along its
//!   sparsity; the switchable mount's second track and valve, and the border they
//!   add to a Rosenbrock matrix;
//! - [`excitation`]: engine-order forcing of eq. (11) over a speed profile (speed,
//!   crank angle, speed rate, fade-in);
//! - [`ode`]: RK4, Dormand–Prince 5(4) and one Rosenbrock engine (Ros23, Rodas4 with
//!   dense output) over a linear-solve trait, with shared step control;
//! - [`periodic`]: the periodic steady state of a system forced with a period,
//!   by Newton's method on the period map with the monodromy matrix from the
//!   variational equations, its Floquet multipliers, and a typed answer
//!   (period doubling, beating, saddle, subharmonic) when there is none;
//! - [`single`]: model No. 3, a mass on one mount, eq. (10), on a still or a moving
//!   base, its structured solve (the mount's block and the complement of the two
//!   mechanical states) and the ECU integrator; the same model on the switchable
//!   mount;
//! - [`objective`]: streaming band-limited mean square and the sampling loop;
//! - [`comfort`]: the ISO 2631-1 `W_k` weighting of seated vertical acceleration,
//!   a streaming filter of the objective's second-order sections;
//! - [`control`]: the switchable mount's valve controller, engine speed and body
//!   acceleration to a valve command with hysteresis and a minimum dwell;
//! - [`dts`]: Directed Tabu Search as an ask/tell state machine with const-capacity
//!   memories; `testfns` (feature `testfns`, off by default): its benchmark
//!   functions, for the host's benchmark and the tests.
//!
//! Data flows one way: each module imports only modules above it in this list.

#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod comfort;
pub mod control;
pub mod dts;
pub mod error;
pub mod excitation;
pub mod hem;
pub mod linalg;
pub mod objective;
pub mod ode;
pub mod periodic;
pub mod real;
pub mod single;
pub mod system;
#[cfg(any(test, feature = "testfns"))]
pub mod testfns;

pub use error::{AllowedRange, OdeError, ParamError};
pub use real::Real;
