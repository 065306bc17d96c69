//! The searches and studies: DTS and its driver, constraints, the duty and fidelity
//! studies, the fit's round trip.
//!
//! One test binary of the host crate (each links the whole crate once); its
//! modules are the former test files.

hemopt_tests::cli_helpers!();

mod constrained_dts;
mod dts_driver;
mod fidelity;
mod fit_roundtrip;
mod study_duty;
mod switchable;
mod two_duty;
