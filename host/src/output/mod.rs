//! Where results go, and how they get there: whole or not at all, never through
//! or over something that is not a regular file, one run at a time.
//!
//! - [`stdout`]: standard output and error without panics; a closed pipe ends
//!   the run quietly with status 141.
//! - [`stage`]: outputs checked before the work, staged beside their
//!   destination, and published by rename (a folder of results with its
//!   `manifest.json` written last).
//! - [`sink`]: a CSV time series streamed row by row into a staged file.
//! - [`lock`]: the lock that refuses a second run into the same output.
//! - [`cleanup`]: what SIGINT, SIGTERM and SIGHUP take away before the process
//!   ends.

pub mod cleanup;
pub mod lock;
pub mod sink;
pub mod stage;
pub mod stdout;

pub use sink::RowSink;
pub use stage::Stage;
