//! # hemopt
//!
//! The host side of hemopt: vehicle models No. 1 and No. 2, the V-4 engine
//! excitation, configuration, the Directed Tabu Search driver, the paper's studies
//! and reports. The mount, integrators, model No. 3 and the optimizer's state
//! machine live in [`hemopt_core`].

pub mod cli;
pub mod config;
pub mod dts_driver;
pub mod dtsbench;
pub mod dynstiff;
pub mod engine;
pub mod error;
pub mod models;
pub mod modes;
pub mod output;
pub mod plot;
pub mod report;
pub mod reproduce;
pub mod study;
pub mod vehicle;
