//! # hemopt-core
//!
//! The `no_std`, allocation-free heart of hemopt, a toolkit for designing hydraulic
//! engine mounts (HEMs). Everything here runs unchanged on a Cortex-M4F mount
//! controller and on a workstation; it is generic over `f32` and `f64` ([`Real`]).
//!
//! ## Layers, bottom to top
//!
//! - [`real`]: the scalar trait, every transcendental function through `libm`
//!   (or `micromath` for fast `f32`);
//! - [`error`]: typed `Copy` errors; nothing in the core panics;
//! - [`hem`]: the mount of seed eqs. (1)–(9): validated parameters, fluid state,
//!   derivatives, forces on the upper end and on the base;
//! - [`excitation`]: engine-order forcing of eq. (11) over a speed profile;
//! - [`ode`] (with [`linalg`]): RK4, Dormand–Prince 5(4) and an L-stable Rosenbrock
//!   2(3) over fixed-size arrays;
//! - [`single`]: model No. 3, a mass on one mount, eq. (10);
//! - [`objective`]: streaming band-limited mean square and the sampling loop;
//! - [`dts`]: Directed Tabu Search as an ask/tell state machine with const-capacity
//!   memories; `testfns` (feature `testfns`, off by default): its benchmark
//!   functions, for the host's benchmark and the tests.
//!
//! Data flows one way: parameters → model → integrator → signal → objective →
//! optimizer. Nothing lower imports anything higher.

#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod dts;
pub mod ecu;
pub mod error;
pub mod excitation;
pub mod hem;
pub mod linalg;
pub mod objective;
pub mod ode;
pub mod real;
pub mod single;
#[cfg(any(test, feature = "testfns"))]
pub mod testfns;

pub use error::{OdeError, ParamError};
pub use real::Real;
