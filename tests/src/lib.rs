//! Shared pieces of hemopt's test suites (the cross-crate tests in `tests/tests/`
//! and the host's integration tests in `host/tests/`):
//!
//! - [`cli`]: run the `hemopt` binary in a folder, snapshot a folder, wait with a
//!   time limit, send a signal; [`cli_helpers!`] binds them to a host test binary;
//! - [`reference_mount`]: the classical mount written independently of
//!   `hemopt_core::hem`, the reference of the mount's property tests.

pub mod cli;
pub mod reference_mount;
