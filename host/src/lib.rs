//! # hemopt
//!
//! The host side of hemopt. The mount, the integrators, model No. 3, the objectives
//! and the optimizer's state machine live in [`hemopt_core`]; this crate adds what
//! needs `std`.
//!
//! ## Modules, bottom to top
//!
//! - [`engine`]: the V-4 engine's excitation coefficients of eq. (11) from geometry;
//! - [`road`]: the road under model No. 1's wheels: an ISO 8608 random profile
//!   and a discrete obstacle, read as each tyre's displacement and its rate; and
//!   model No. 1's body motion on it, recorded, the base of models No. 2 and 3;
//! - [`vehicle`]: models No. 1 and No. 2 (structure, dynamics, analytic Jacobian and
//!   the structured Rosenbrock solve; model No. 2 on a moving base);
//! - [`error`]: the host's error type, exit statuses and messages in the user's terms;
//! - [`output`]: output files checked (never over an input, nor over a file
//!   hemopt did not write without `--force`), locked, staged and published
//!   whole, with the leftovers of killed runs taken away; input files read
//!   only when regular and bounded; stdout that a closed pipe cannot break;
//! - [`progress`]: progress bars on a terminal's standard error, one labelled
//!   line per concurrent job (handed down by the command line);
//! - [`cpu_time`]: the process's CPU time, every thread, for the cost of a stage;
//! - [`config`]: the TOML configuration over the built-in defaults, validated;
//! - [`models`]: the model registry — configuration × model × design → a model with
//!   its integrator; objectives, the cached baseline, streamed time series; the
//!   duties of model No. 1 and the low-speed duties of models No. 2 and No. 3;
//! - [`design`]: designs in the user's terms (each variable named, with its
//!   physical value and unit, and the bound it sits on); the `[hem]` values a
//!   model does not use, refused;
//! - [`dynstiff`], [`modes`]: the mount on a shaker; the undamped modes of the
//!   vehicle models' mechanics, the damped modes of the whole linearized models
//!   (fluid included) and their Campbell diagram;
//! - [`fit`]: mount parameters fitted to measured dynamic stiffness (the mount
//!   on the shaker as the forward model);
//! - [`dts_driver`], [`constrained`], [`pareto`], [`dtsbench`]: the core's DTS
//!   driven in parallel batches; constraints as feasibility first; Pareto fronts,
//!   their knee and ε-constraint levels; DTS on the classical test functions;
//! - [`study`], [`reproduce`]: the paper's parameter study, optimizations (of
//!   one model, or multi-fidelity through a cheap one), Table I and Fig. 4
//!   (computation only);
//! - [`plot`], [`report`]: SVG plots; Markdown/CSV/JSON rendering of every document;
//! - [`cli`]: the `hemopt` command line, one file per command (parse → call the
//!   domain → render).
//!
//! Each module imports only modules above it in this list (and the core).

pub mod assess;
pub mod batch;
pub mod cli;
pub mod config;
pub mod constrained;
pub mod cpu_time;
pub mod design;
pub mod dtsbench;
pub mod dynstiff;
pub mod engine;
pub mod error;
pub mod fit;
pub mod models;
pub mod modes;
pub mod output;
pub mod pareto;
pub mod plan;
pub mod plot;
pub mod progress;
pub mod report;
pub mod reproduce;
pub mod road;
pub mod scenario;
pub mod search;
pub mod study;
pub mod vehicle;
pub mod work;
