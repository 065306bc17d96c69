//! Rendering: the documents hemopt writes, made from computed results, as bytes
//! (Markdown, CSV, JSON, SVG). Nothing here computes a model or touches the
//! file system; [`crate::output`] publishes what these functions return.
//!
//! - [`table1`]: Table I as JSON, CSV and Markdown;
//! - [`fig3`]: the parameter study (one SVG per parameter, its CSV, the ranking);
//! - [`fig4`]: the run-up response of the optimized designs (SVG, CSV);
//! - [`markdown`]: `report.md`, the reproduction against the paper;
//! - [`dynstiff`]: the dynamic-stiffness sweep (SVG, CSV);
//! - [`csv`]: CSV documents of numbers.

pub mod csv;
pub mod dynstiff;
pub mod fig3;
pub mod fig4;
pub mod markdown;
pub mod table1;

/// Files to publish: name and contents.
pub type FileSet = Vec<(String, Vec<u8>)>;
