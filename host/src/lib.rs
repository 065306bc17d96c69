//! # hemopt
//!
//! The host side of hemopt. The mount, the integrators, model No. 3, the objectives
//! and the optimizer's state machine live in [`hemopt_core`]; this crate adds what
//! needs `std`: the vehicle models, the configuration, the studies, the command
//! line. Its door for other programs (the command line, the FMU's packer, the
//! Python package, a user's own Rust) is a few typed calls:
//!
//! ```
//! use hemopt::config::Config;
//! use hemopt::models::ModelKind;
//! use hemopt::plan::{ObjectiveKind, Plan};
//! use hemopt::scenario::Duty;
//!
//! // A short run-up, so that the example is quick.
//! let cfg = Config::from_toml("[run_up]\nt_settle_s = 0.2\nt_ramp_s = 0.3\n")?;
//! let space = cfg.design_space()?;
//! let design = space.point("design", &[0.6, 1.4, 0.7, 1.6, 0.8])?;
//!
//! // One design's run-up objective in model No. 3 (the paper's: the band-limited
//! // mean square of the force to the ground, N²).
//! let j = hemopt::models::evaluate(&cfg, ModelKind::Single, &design)?.objective;
//! assert!(j > 0.0);
//!
//! // A search: what it minimizes is a plan (its scenarios and the baseline's
//! // references, computed once); the baseline is its incumbent.
//! let plan = Plan::new(&cfg, ModelKind::Single, ObjectiveKind::Paper)?;
//! let bar = hemopt::progress::Progress::hidden().optimization(3, 20, "N^2");
//! let found = hemopt::study::optimize(&plan, 20, 1, &bar, &|e| e())?;
//! assert!(found.global.objective <= plan.baseline_value());
//!
//! // A duty: the design against the baseline at idle, the force's W_k RMS (N).
//! let a = hemopt::assess::assess(&cfg, ModelKind::Single, Duty::Idle, &design, 0.0)?;
//! assert_eq!(a.duty, Duty::Idle);
//! assert!(a.objective > 0.0 && a.baseline_objective > 0.0);
//! # Ok::<(), hemopt::error::HemoptError>(())
//! ```
//!
//! ## Modules, bottom to top
//!
//! - [`exact`]: fixed-length arrays of the configuration read exactly (a longer
//!   or shorter TOML array refused, never cut);
//! - [`engine`]: the V-4 engine's excitation coefficients of eq. (11) from geometry;
//! - [`road`]: the road under model No. 1's wheels: an ISO 8608 random profile
//!   and a discrete obstacle, read as each tyre's displacement and its rate; and
//!   model No. 1's body motion on it, recorded;
//! - [`constrained`], [`pareto`]: constraints as feasibility first; Pareto
//!   fronts, their knee and ε-constraint levels;
//! - [`cpu_time`]: the process's and a thread's CPU time, and a run's estimated
//!   and measured work side by side;
//! - [`vehicle`]: models No. 1 and No. 2, one [`vehicle::VehicleModel`] type
//!   (structure, dynamics, analytic Jacobian and the structured Rosenbrock solve;
//!   model No. 2 on a moving base; model No. 1 on switchable mounts);
//! - [`error`]: the host's error type, exit statuses and messages in the user's terms;
//! - [`output`], [`plot`]: output files checked (never over an input, nor over a
//!   file hemopt did not write without `--force`), locked, staged and published
//!   whole, with the leftovers of killed runs taken away; input files read only
//!   when regular and bounded; stdout that a closed pipe cannot break; SVG plots;
//! - [`progress`], [`dynstiff`]: progress bars on a terminal's standard error;
//!   the mount on a shaker: dynamic stiffness and loss angle;
//! - [`search`]: the one search executor (the core's DTS over a counted problem,
//!   parallel batches, incumbent, first failure kept);
//! - [`config`]: the TOML configuration over the built-in defaults, validated;
//! - [`scenario`]: what a model runs under (a duty, a driven run or the
//!   drive-away), built once;
//! - [`fit`], [`dtsbench`]: mount parameters fitted to measured dynamic stiffness;
//!   DTS on the classical test functions;
//! - [`models`]: the model registry — configuration × model × design × scenario →
//!   a running model with its integrator, its measures and its time series
//!   (model No. 1 on switchable mounts with the valve's controller in the loop);
//! - [`design`], [`modes`]: designs in the user's terms (each variable named,
//!   with its physical value and unit, and the bound a search ran into); the
//!   undamped and damped modes of the linearized vehicle models and their
//!   Campbell diagram, the static check;
//! - [`plan`]: what a search minimizes in one model (the paper's or the
//!   two-duty objective) with its scenarios and the baseline's references;
//! - [`study`], [`reproduce`]: the paper's parameter study, optimizations (of
//!   one model, or multi-fidelity through a cheap one), the duty study, the
//!   switchable mount against the passive one, Table I and Fig. 4 (computation
//!   only);
//! - [`assess`], [`batch`], [`work`]: one design against the baseline; many
//!   designs at once; the work of a run, estimated from its plans' scenarios;
//! - [`report`]: Markdown/CSV/JSON/SVG rendering of every document and what each
//!   command prints;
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
pub mod exact;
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
