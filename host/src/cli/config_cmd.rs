//! `hemopt config --print-default`: the built-in configuration as TOML (or as
//! JSON under `--json`).

use clap::Args;

use super::Ctx;
use crate::config::Config;
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json};

/// `hemopt config`.
#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// Print the built-in configuration as TOML.
    #[arg(long)]
    pub print_default: bool,
}

/// Run `hemopt config`.
pub fn run(ctx: &Ctx, a: &ConfigArgs) -> Result<(), HemoptError> {
    if !a.print_default {
        return Err(super::args::input(
            "config",
            "nothing to do: use --print-default",
        ));
    }
    let d = Config::default();
    if ctx.json {
        let v = serde_json::to_value(&d).map_err(|e| HemoptError::Output {
            path: "standard output".into(),
            message: e.to_string(),
        })?;
        emit_json(&v)
    } else {
        emit(&d.to_commented_toml())
    }
}
