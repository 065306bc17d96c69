//! # hemopt-firmware-sim
//!
//! hemopt's core as Cortex-M4F firmware, run under QEMU (`-machine mps2-an386`).
//! The programs (`src/bin/`) share this support library:
//!
//! - `mount-loop`: model No. 3 in `f32` with the ECU integrator at a fixed step,
//!   under a constant-speed and a run-up excitation;
//! - `tuning`: Directed Tabu Search in `f32` tuning model No. 3 on board;
//! - `integrators`: instructions per step of the candidate integrators;
//! - `switch-control`: the switchable mount's valve controller in `f32` over a
//!   drive-away trace ([`switching`]);
//! - `switch-loop`: the same controller in lock step with a plant on the host,
//!   speed and acceleration in and the command out each period over semihosting;
//! - `defmt-smoke`: the core's `defmt` derives, linked.
//!
//! Each prints machine-readable `key=value` lines over semihosting and leaves
//! through [`semihosting::process::exit`], whose status reaches the shell. Real
//! numbers are printed as eight significant digits followed by their exact IEEE
//! bits (`7.6432568e2/0x443f14d8`), so a checker compares them bit for bit.
//!
//! [`setup`] (the inputs and the ECU objective), [`tuning`] (the DTS loop) and
//! [`switching`] (the controller's trace and replay) compile
//! on every target: the host runs them for the reference. The hardware modules
//! ([`clock`], [`stack`], [`report`]) exist only on the firmware target; on a host
//! each program is an empty `main`, so the workspace builds and lints everywhere.

#![cfg_attr(target_os = "none", no_std)]

pub mod setup;
pub mod switching;
pub mod tuning;

#[cfg(target_os = "none")]
pub mod clock;
#[cfg(target_os = "none")]
pub mod report;
#[cfg(target_os = "none")]
pub mod stack;
