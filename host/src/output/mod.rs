//! The user's files: what hemopt reads, and where results go and how they get
//! there — whole or not at all, never through or over something that is not a
//! regular file, never over an input or a file hemopt did not write, one run at
//! a time, with what interrupted runs left taken away.
//!
//! - [`stdout`]: standard output and error without panics; a closed pipe ends
//!   the run quietly with status 141.
//! - [`input`]: input files read only when regular and of bounded size.
//! - [`identity`]: whether two paths name one file.
//! - [`policy`]: what a run may replace (its inputs never; with `--force`,
//!   files hemopt did not write and write-protected ones); every output is
//!   opened through it ([`open`]).
//! - [`target`]: the checks of a destination, before the work and before
//!   publishing.
//! - [`ledger`]: the record, in each folder, of the files hemopt wrote there.
//! - [`stage`]: outputs staged beside their destination and published by
//!   rename (a folder of results with its `manifest.json` written last).
//! - [`sink`]: a CSV time series streamed row by row into a staged file.
//! - [`lock`]: the lock that refuses a second run into the same output.
//! - [`recover`]: staging folders and locks of gone runs taken away.
//! - [`cleanup`]: what the signals that end a process take away before it
//!   ends.

pub mod cleanup;
pub mod identity;
pub mod input;
pub mod ledger;
pub mod lock;
pub mod open;
pub mod policy;
pub mod recover;
pub mod sink;
pub mod stage;
pub mod stdout;
pub mod target;

pub use policy::Policy;
pub use sink::RowSink;
pub use stage::Stage;
