//! Vehicle models No. 1 and No. 2 of the seed paper.
//!
//! - [`powertrain`]: model No. 2, the 6-DOF engine on three inclined HEMs to the
//!   ground (seed eqs. (17)–(31) with the body held still);
//! - [`full`]: model No. 1, the 13-DOF vehicle: the engine on three HEMs on a body
//!   that heaves, rolls and pitches on four suspensions and wheels (eqs. (12)–(31)),
//!   on a still ground or on a road ([`crate::road`]);
//! - [`switchable`]: model No. 1 on switchable mounts (the core's second track
//!   and valve in every hydraulic mount) and its structured solve;
//! - [`base`]: model No. 2 on a base moving as model No. 1's body on a road,
//!   and the maps that carry the body's motion to models No. 2 and No. 3;
//! - [`config`]: the mechanical data (masses, inertias, mount positions and rubber,
//!   suspension, seat) with the baseline as default, and its validation;
//! - [`structure`]: the linear mechanical part (mass, stiffness, damping, mount
//!   geometry), built from the configuration;
//! - [`dynamics`]: the first-order system both models share, and its outputs;
//! - [`model`]: the one model type over it, [`VehicleModel`] of the state
//!   size (models No. 1 and No. 2 are its two sizes);
//! - [`solve`]: its analytic Jacobian and the structured Rosenbrock solve, with
//!   `schur.rs` the mechanical complement's factorization (leaf coordinates first);
//! - [`frame`], [`algebra`], [`error`]: the three frames (data, equations, ISO
//!   8855 for the reader), small dense helpers, the error type.
//!
//! Both models share one assembly: the mechanical part is linear, written once as
//! mass, stiffness and damping matrices over the mechanical coordinates; each mount
//! adds its fluid state (core [`HemParams`](hemopt_core::hem::HemParams), eqs. (1)–(9)) driven by the axial
//! compression. The engine's rotational equations keep the gyroscopic term of the
//! full inertia tensor.
//!
//! ## Frames
//!
//! The equations use the paper's frame: `x` vertical (up), `y` longitudinal
//! (rearward), `z` lateral (right): a cyclic relabelling of the NVHteam data frame
//! (`x` rearward, `y` right, `z` up), so `paper (x, y, z) = NVHteam (z, x, y)` and
//! both frames are right-handed. Roll is `θ_y`, pitch `θ_z`, yaw `θ_x`. What a
//! reader gets (mode names, static displacements, the body's roll and pitch in
//! time series) is in ISO 8855 (`x` forward, `y` left, `z` up; [`frame`]).
//!
//! ## Mount force convention (passive)
//!
//! For mount `i` with engine-side point `r_i` (about the engine CG) and base point
//! `r'_i` (about the body CG), `d_i` is the displacement of the engine point minus
//! that of the base point. The rubber acts per global direction, `f = K_i d_i + C_i
//! ḋ_i` on the base and `−f` on the engine (eqs. (17)–(22) with `K_i` diagonal in the
//! paper frame). The fluid sees the axial compression `x_e = −n_i·d_i` along the
//! mount axis `n_i = (sin α_i, cos α_i, 0)` (base to engine); its force
//! `F_u` (eq. (9), fluid part) pushes the engine along `+n_i` and its transmitted
//! force `F_T` (eq. (7), fluid part) pushes the base along `−n_i`.
//!
//! Motion is about the static equilibrium: gravity and the static deflection cancel,
//! pressures are gauge pressures about the static state.

pub mod algebra;
pub mod base;
pub mod config;
pub mod dynamics;
pub mod error;
pub mod frame;
pub mod full;
pub mod model;
pub mod powertrain;
mod schur;
pub mod solve;
pub mod structure;
pub mod switchable;

use hemopt_core::hem::HEM_STATES;

pub use dynamics::MountForce;
pub use error::VehicleError;
pub use frame::{nvh_to_paper, paper_to_nvh, tensor_nvh_to_paper};
pub use model::VehicleModel;
pub use solve::{rosenbrock, VehicleSolve, VehicleSystem};

/// Number of mounts (all three are HEMs by default).
pub const MOUNTS: usize = 3;
/// Fluid states of the three mounts.
pub const FLUID_STATES: usize = MOUNTS * HEM_STATES;
