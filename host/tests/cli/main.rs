//! The command line as a user meets it: bad input, outputs that appear whole or not at
//! all and never replace what the user made, recovery after signals, extreme values,
//! determinism and threads, the quick reproduction.
//!
//! One test binary of the host crate (each links the whole crate once); its
//! modules are the former test files.

hemopt_tests::cli_helpers!();

mod bad_input;
mod cli_mount_and_model3;
mod cli_properties;
mod design_space;
mod determinism;
mod divergence;
mod extreme_values;
mod outputs;
mod readme_example;
mod reproduce_quick;
mod reproduce_threads;
