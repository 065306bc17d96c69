//! Rendering: the documents hemopt writes, made from computed results, as bytes
//! (Markdown, CSV, JSON, SVG). Nothing here computes a model or touches the
//! file system; [`crate::output`] publishes what these functions return.
//!
//! - [`table1`]: Table I as JSON, CSV and Markdown;
//! - [`fig3`]: the parameter study (one SVG per parameter, its CSV, the ranking);
//! - [`fig4`]: the run-up response of the optimized designs (SVG, CSV);
//! - [`markdown`]: `report.md`, the reproduction against the paper;
//! - [`dynstiff`]: the dynamic-stiffness sweep (SVG, CSV);
//! - [`assessment`]: one design against the baseline (`hemopt objective`);
//! - [`optimization`]: an optimization's outcome (`hemopt optimize`);
//! - [`dts_bench`]: DTS on a test function (`hemopt dts-bench`);
//! - [`design`]: a design as text, each variable with its value and bounds;
//! - [`campbell`]: the Campbell diagram of the damped modes (SVG);
//! - [`modes`]: the modal analysis (`hemopt modes`) as text and JSON;
//! - [`fit`]: the mount fitted to measured dynamic stiffness (`[hem]` TOML,
//!   Markdown, CSV, SVG, JSON);
//! - [`duty`]: every duty of the mount at once (the Pareto front, the dynamic
//!   stiffness of its designs, the report) and, in [`duty_models`], the paper's
//!   question under every duty;
//! - [`fidelity`]: the multi-fidelity study (JSON, CSV, SVG, Markdown);
//! - [`switchable`]: the switchable mount against the best passive one (JSON,
//!   SVG, Markdown);
//! - [`simulation`]: what `hemopt simulate` prints;
//! - [`studies`]: what the study commands and `reproduce` print (a typed
//!   summary and its text);
//! - [`csv`]: CSV documents of numbers;
//! - [`reproduction_files`]: every document of `hemopt reproduce` as one set.

pub mod assessment;
pub mod campbell;
pub mod csv;
pub mod design;
pub mod dts_bench;
pub mod duty;
pub mod duty_models;
pub mod dynstiff;
pub mod fidelity;
pub mod fig3;
pub mod fig4;
pub mod fit;
pub mod markdown;
pub mod modes;
pub mod optimization;
pub mod simulation;
pub mod studies;
pub mod switchable;
pub mod table1;

use crate::config::Config;
use crate::error::HemoptError;
use crate::reproduce::Reproduction;

/// Files to publish: name and contents.
pub type FileSet = Vec<(String, Vec<u8>)>;

/// Every file name a reproduction may write (checked at the destination first).
pub fn reproduction_file_names() -> Vec<String> {
    let mut v = fig3::names();
    v.extend(table1::names());
    v.extend(fig4::names());
    v.push("report.md".into());
    v
}

/// The documents of a reproduction: Fig. 3, Table I, Fig. 4 and `report.md`.
pub fn reproduction_files(cfg: &Config, r: &Reproduction) -> Result<FileSet, HemoptError> {
    let cfg = cfg.quick_if(r.quick)?;
    let mut out = fig3::files(&r.curves, &r.ranking)?;
    out.extend(table1::files(&r.table1)?);
    out.extend(fig4::files(&r.fig4)?);
    out.push(("report.md".into(), markdown::report(&cfg, r).into_bytes()));
    Ok(out)
}
