//! # hemopt-fmu
//!
//! hemopt's mount as an FMI 2.0 FMU, Model Exchange and Co-Simulation in one:
//! the shared library an importer loads (this crate as a `cdylib`) and, as an
//! `rlib` for `hemopt fmu`, the model description and the resource file that go
//! into the FMU beside it. The mount itself is the core's ([`hemopt_core::hem`]);
//! nothing of it is written again here.
//!
//! ## Modules, bottom to top
//!
//! - [`vars`]: the variables (value references, names, kinds), the solver's
//!   parameters, the layout fingerprint a library and a description share;
//! - [`values`]: the validated values of an instance (as the `[hem]` table is
//!   validated), the resource file they travel in, the states' nominal values;
//! - [`model`]: forces, derivatives, their analytic partials, the inputs' paths
//!   and the system Co-Simulation integrates;
//! - [`describe`]: the model description, `modelDescription.xml`;
//! - [`instance`]: one instance and FMI 2.0's state machine, in safe Rust (its
//!   Model Exchange and Co-Simulation operations in `instance/exchange.rs` and
//!   `instance/cosim.rs`);
//! - [`state`]: a saved state as bytes;
//! - [`ffi`]: the C functions, the only `unsafe` code of hemopt (see its
//!   module documentation for what keeps the importer safe).

pub mod describe;
pub mod ffi;
pub mod instance;
pub mod model;
pub mod state;
pub mod values;
pub mod vars;
