//! The physics of the host's models against independent checks: the mount's linear
//! limit, the vehicles' dynamics, energy, symmetry, modes, limits, the engine, the road
//! and the moving base.
//!
//! One test binary of the host crate (each links the whole crate once); its
//! modules are the former test files.

mod base_motion;
mod mount_linear_limit;
mod road;
mod vehicle_config;
mod vehicle_damped_modes;
mod vehicle_dynamics;
mod vehicle_energy;
mod vehicle_engine;
mod vehicle_limit;
mod vehicle_modes;
mod vehicle_mount_fluid;
mod vehicle_objective;
mod vehicle_symmetry;
