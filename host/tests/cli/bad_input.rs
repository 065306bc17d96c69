//! Every command-line and configuration error path, through the real binary: exit
//! status 2, exactly one line on stderr that names the field and the value,
//! nothing on stdout, and no file created where the output would have gone.
//!
//! The test also writes the table of what was tried and what it gave into
//! `docs/reliability.md`, between `<!-- bad-input-table:begin -->` and
//! `<!-- bad-input-table:end -->`; it fails when the committed table is out of
//! date, unless `HEMOPT_UPDATE_DOCS=1` is set, in which case it rewrites it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One bad input.
struct Case {
    /// What is wrong, for the table.
    what: &'static str,
    /// The command line (without `--config c.toml`, added when `config` is set).
    args: &'static [&'static str],
    /// A configuration file, written to `c.toml` in the working directory.
    config: Option<&'static str>,
    /// Text the message must contain: the field.
    field: &'static str,
    /// Text the message must contain: the value (empty: nothing more).
    value: &'static str,
}

const fn cli(
    what: &'static str,
    args: &'static [&'static str],
    field: &'static str,
    value: &'static str,
) -> Case {
    Case {
        what,
        args,
        config: None,
        field,
        value,
    }
}

const fn toml(
    what: &'static str,
    config: &'static str,
    field: &'static str,
    value: &'static str,
) -> Case {
    Case {
        what,
        args: &["objective", "--model", "3"],
        config: Some(config),
        field,
        value,
    }
}

fn cases() -> Vec<Case> {
    vec![
        // ----- command line: arguments and models
        cli("required argument missing", &["objective"], "--model", ""),
        cli(
            "unknown model number",
            &["objective", "--model", "4"],
            "--model",
            "4",
        ),
        cli(
            "model not a number",
            &["objective", "--model", "x"],
            "--model",
            "'x'",
        ),
        cli(
            "model out of the integer type",
            &["objective", "--model", "300"],
            "--model",
            "300",
        ),
        cli(
            "model without modes",
            &["modes", "--model", "3"],
            "--model",
            "3",
        ),
        cli("unknown subcommand", &["frobnicate"], "frobnicate", ""),
        cli(
            "unknown option",
            &["objective", "--model", "3", "--frobnicate"],
            "--frobnicate",
            "",
        ),
        cli(
            "conflicting options",
            &[
                "simulate", "--model", "3", "--rpm", "3000", "--run-up", "--out", "s.csv",
            ],
            "--run-up",
            "--rpm",
        ),
        cli("nothing to do", &["config"], "--print-default", ""),
        // ----- design ratios
        cli(
            "four ratios",
            &["objective", "--model", "3", "--ratios", "1,1,1,1"],
            "--ratios",
            "got 4",
        ),
        cli(
            "six ratios",
            &["objective", "--model", "3", "--ratios", "1,1,1,1,1,1"],
            "--ratios",
            "got 6",
        ),
        cli(
            "empty ratios",
            &["objective", "--model", "3", "--ratios", ""],
            "--ratios",
            "got 1",
        ),
        cli(
            "ratio below 0.5",
            &["objective", "--model", "3", "--ratios", "0.4,1,1,1,1"],
            "K_r",
            "0.4",
        ),
        cli(
            "ratio above 2",
            &["objective", "--model", "3", "--ratios", "1,1,1,1,2.5"],
            "C_b",
            "2.5",
        ),
        cli(
            "ratio zero",
            &["objective", "--model", "3", "--ratios", "1,0,1,1,1"],
            "C_1",
            "0",
        ),
        cli(
            "ratio negative",
            &["objective", "--model", "3", "--ratios", "-1,1,1,1,1"],
            "K_r",
            "-1",
        ),
        cli(
            "ratio NaN",
            &["objective", "--model", "3", "--ratios", "1,NaN,1,1,1"],
            "C_1",
            "NaN",
        ),
        cli(
            "ratio +inf",
            &["objective", "--model", "3", "--ratios", "1,1,inf,1,1"],
            "I_i",
            "inf",
        ),
        cli(
            "ratio -inf",
            &["objective", "--model", "3", "--ratios", "1,1,1,-inf,1"],
            "R_i",
            "-inf",
        ),
        cli(
            "ratio not a number",
            &["objective", "--model", "3", "--ratios", "1,1,x,1,1"],
            "I_i",
            "`x`",
        ),
        // ----- numeric options
        cli(
            "amplitude zero",
            &["dynstiff", "--amplitude-mm", "0"],
            "--amplitude-mm",
            "0",
        ),
        cli(
            "amplitude negative",
            &["dynstiff", "--amplitude-mm", "-1"],
            "--amplitude-mm",
            "-1",
        ),
        cli(
            "amplitude NaN",
            &["dynstiff", "--amplitude-mm", "NaN"],
            "--amplitude-mm",
            "NaN",
        ),
        cli(
            "amplitude +inf",
            &["dynstiff", "--amplitude-mm", "inf"],
            "--amplitude-mm",
            "inf",
        ),
        cli(
            "amplitude not a number",
            &["dynstiff", "--amplitude-mm", "big"],
            "--amplitude-mm",
            "'big'",
        ),
        cli(
            "lowest frequency zero",
            &["dynstiff", "--amplitude-mm", "1", "--fmin", "0"],
            "--fmin",
            "0",
        ),
        cli(
            "lowest frequency below a millihertz",
            &["dynstiff", "--amplitude-mm", "1", "--fmin", "1e-300"],
            "--fmin",
            "1e-300",
        ),
        cli(
            "highest below lowest frequency",
            &[
                "dynstiff",
                "--amplitude-mm",
                "1",
                "--fmin",
                "100",
                "--fmax",
                "10",
            ],
            "--fmax",
            "10",
        ),
        cli(
            "no frequencies",
            &["dynstiff", "--amplitude-mm", "1", "--points", "0"],
            "--points",
            "0",
        ),
        cli(
            "speed zero",
            &["simulate", "--model", "3", "--rpm", "0", "--out", "s.csv"],
            "--rpm",
            "0",
        ),
        cli(
            "speed -inf",
            &[
                "simulate", "--model", "3", "--rpm", "-inf", "--out", "s.csv",
            ],
            "--rpm",
            "-inf",
        ),
        cli(
            "speed above 20000 rpm",
            &[
                "simulate", "--model", "3", "--rpm", "25000", "--out", "s.csv",
            ],
            "--rpm",
            "25000",
        ),
        cli(
            "duration negative",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "-1",
                "--out",
                "s.csv",
            ],
            "--duration",
            "-1",
        ),
        cli(
            "duration NaN",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "NaN",
                "--out",
                "s.csv",
            ],
            "--duration",
            "NaN",
        ),
        cli(
            "duration below one sample",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "0.0001",
                "--out",
                "s.csv",
            ],
            "--duration",
            "0.0001",
        ),
        cli(
            "budget zero",
            &["optimize", "--model", "3", "--budget", "0"],
            "--budget",
            "0",
        ),
        cli(
            "budget negative",
            &["optimize", "--model", "3", "--budget", "-5"],
            "--budget",
            "-5",
        ),
        cli(
            "unknown strategy",
            &["optimize", "--model", "1", "--strategy", "greedy"],
            "--strategy",
            "greedy",
        ),
        cli(
            "multi-fidelity on a model other than No. 1",
            &["optimize", "--model", "3", "--strategy", "multi-fidelity"],
            "--strategy",
            "--model 1",
        ),
        cli(
            "unknown objective",
            &["optimize", "--model", "3", "--objective", "comfort"],
            "--objective",
            "two-duty",
        ),
        cli(
            "unknown objective of the fidelity study",
            &["study", "fidelity", "--quick", "--objective", ""],
            "--objective",
            "paper, two-duty",
        ),
        cli(
            "cheap model without multi-fidelity",
            &["optimize", "--model", "1", "--via", "3"],
            "--via",
            "multi-fidelity",
        ),
        cli(
            "cheap model No. 1",
            &[
                "optimize",
                "--model",
                "1",
                "--strategy",
                "multi-fidelity",
                "--via",
                "1",
            ],
            "--via",
            "allowed 2 or 3",
        ),
        cli(
            "multi-fidelity budget zero",
            &[
                "optimize",
                "--model",
                "1",
                "--strategy",
                "multi-fidelity",
                "--budget",
                "0",
            ],
            "--budget",
            "0",
        ),
        cli(
            "study seeds zero",
            &["study", "fidelity", "--quick", "--seeds", "0"],
            "--seeds",
            "0",
        ),
        cli(
            "study seeds not whole",
            &["study", "fidelity", "--seeds", "2.5"],
            "--seeds",
            "2.5",
        ),
        cli(
            "fidelity study over the work ceiling",
            &["--work-limit", "0.01", "study", "fidelity"],
            "--work-limit",
            "ceiling",
        ),
        cli(
            "fidelity study folder under a regular file",
            &["study", "fidelity", "--quick", "--out", "blocker/out"],
            "blocker/out",
            "not a folder",
        ),
        cli(
            "unknown test function",
            &["dts-bench", "--function", "nosuch"],
            "--function",
            "nosuch",
        ),
        cli(
            "no runs",
            &["dts-bench", "--function", "branin", "--runs", "0"],
            "--runs",
            "0",
        ),
        // ----- the configuration file
        cli(
            "configuration file missing",
            &["--config", "missing.toml", "objective", "--model", "3"],
            "--config",
            "missing.toml",
        ),
        toml("empty configuration", "", "--config", "c.toml"),
        toml("blank configuration", "  \n\n", "--config", "c.toml"),
        toml(
            "malformed table header",
            "[hem\nk_r = 1\n",
            "hem",
            "invalid table header",
        ),
        toml("malformed value", "[hem]\nk_r = \n", "hem.k_r", "line 2"),
        toml(
            "unterminated string",
            "[integrator]\nmethod = \"rk4\n",
            "integrator.method",
            "line 2",
        ),
        toml(
            "duplicate key",
            "[hem]\nk_r = 1\nk_r = 2\n",
            "hem.k_r",
            "line 3",
        ),
        toml("unknown key", "[hem]\nk_rr = 1\n", "hem.k_rr", "k_rr"),
        toml("unknown table", "[hemm]\nk_r = 1\n", "hemm", "hemm"),
        toml("unknown top-level key", "seed = 3\n", "seed", "seed"),
        toml(
            "string for a number",
            "[hem]\nk_r = \"big\"\n",
            "hem.k_r",
            "\"big\"",
        ),
        toml(
            "integer for a boolean",
            "[hem]\nbell = 1\n",
            "hem.bell",
            "1",
        ),
        toml(
            "float for an integer",
            "[reproduce]\nbudget = 1.5\n",
            "reproduce.budget",
            "1.5",
        ),
        toml(
            "negative count",
            "[reproduce]\nbudget = -1\n",
            "reproduce.budget",
            "-1",
        ),
        toml("number for a table", "hem = 3\n", "hem", "3"),
        toml(
            "array of the wrong length",
            "[vehicle.body]\nengine_cg_m = [0.1, 0.2]\n",
            "vehicle.body.engine_cg_m",
            "2",
        ),
        toml(
            "unknown integrator",
            "[integrator]\nmethod = \"euler\"\n",
            "integrator.method",
            "euler",
        ),
        Case {
            what: "[hem] rubber for a vehicle model (set per mount there)",
            args: &["objective", "--model", "2"],
            config: Some("[hem]\nk_r = 6e5\n"),
            field: "hem.k_r",
            value: "[[vehicle.powertrain.mounts]]",
        },
        Case {
            what: "[hem] rubber damping for the full vehicle",
            args: &["optimize", "--model", "1", "--budget", "5"],
            config: Some("[hem]\nc_r = 300\n"),
            field: "hem.c_r",
            value: "model No. 3",
        },
        toml(
            "design variable not a mount parameter",
            "[design]\nvariables = [\"k_r\", \"stiffness\"]\n",
            "design.variables",
            "stiffness",
        ),
        toml(
            "design variable given twice",
            "[design]\nvariables = [\"c_1\", \"c_1\"]\n",
            "design.variables",
            "twice",
        ),
        Case {
            what: "design variable whose value is zero, searched",
            args: &["optimize", "--model", "3", "--budget", "5"],
            config: Some("[design]\nvariables = [\"r_i_turb\"]\n"),
            field: "design.variables",
            value: "hem.r_i_turb = 0",
        },
        Case {
            what: "design bound taking a parameter out of its range, searched",
            args: &["optimize", "--model", "3", "--budget", "5"],
            config: Some("[hem]\nk_r = 1e9\n"),
            field: "design.bounds.k_r",
            value: "2e9",
        },
        toml(
            "no design variables",
            "[design]\nvariables = []\n",
            "design.variables",
            "0 variables",
        ),
        toml(
            "design bounds reversed",
            "[design.bounds]\nc_1 = [2.0, 0.5]\n",
            "design.bounds.c_1",
            "[2, 0.5]",
        ),
        toml(
            "design bounds for a parameter that is not a variable",
            "[design.bounds]\ni_d = [0.5, 2.0]\n",
            "design.bounds.i_d",
            "not a design variable",
        ),
        Case {
            what: "--ratios outside a configured bound",
            args: &["objective", "--model", "3", "--ratios", "5,1"],
            config: Some(
                "[design]\nvariables = [\"i_d\", \"k_r\"]\n[design.bounds]\ni_d = [0.25, 4.0]\n",
            ),
            field: "--ratios",
            value: "I_d = 5",
        },
        toml(
            "unknown decoupler model",
            "[hem]\ndecoupler = \"stuck\"\n",
            "hem.decoupler",
            "stuck",
        ),
        toml(
            "physical parameter NaN",
            "[hem]\nk_r = nan\n",
            "hem.k_r",
            "NaN",
        ),
        toml(
            "physical parameter +inf",
            "[hem]\nc_1 = inf\n",
            "hem.c_1",
            "inf",
        ),
        toml(
            "physical parameter -inf",
            "[hem]\ni_i = -inf\n",
            "hem.i_i",
            "-inf",
        ),
        toml(
            "physical parameter zero",
            "[hem]\nk_r = 0.0\n",
            "hem.k_r",
            "0",
        ),
        toml(
            "physical parameter negative",
            "[hem]\nc_2 = -2e-9\n",
            "hem.c_2",
            "-2e-9",
        ),
        toml("damping negative", "[hem]\nc_r = -1.0\n", "hem.c_r", "-1"),
        toml(
            "resistance negative",
            "[hem]\nr_i = -1.0\n",
            "hem.r_i",
            "-1",
        ),
        toml(
            "bell plate larger than the mount",
            "[hem]\na_b = 0.01\n",
            "hem.a_b",
            "0.01",
        ),
        toml(
            "mass zero",
            "[single]\nmass_kg = 0.0\n",
            "single.mass_kg",
            "0",
        ),
        toml(
            "force fraction above 1",
            "[single]\nforce_fraction = 1.5\n",
            "single.force_fraction",
            "1.5",
        ),
        toml(
            "tolerance zero",
            "[integrator]\nrtol = 0.0\n",
            "integrator.rtol",
            "0",
        ),
        toml(
            "RK4 step too long",
            "[integrator]\nrk4_step_s = 1.0\n",
            "integrator.rk4_step_s",
            "1",
        ),
        toml(
            "run-up ramp zero",
            "[run_up]\nt_ramp_s = 0.0\n",
            "run_up.t_ramp_s",
            "0",
        ),
        toml(
            "run-up speed above 20000 rpm",
            "[run_up]\nrpm_end = 30000.0\n",
            "run_up.rpm_end",
            "30000",
        ),
        toml(
            "run-up shorter than one sample",
            "[run_up]\nt_ramp_s = 1e-5\n",
            "run_up.t_settle_s",
            "1.46",
        ),
        toml(
            "cut-off above 0.45 of the sample rate",
            "[objective]\ncutoff_hz = 1500.0\n",
            "objective.cutoff_hz",
            "1500",
        ),
        toml(
            "sample rate zero",
            "[objective]\nsample_rate_hz = 0.0\n",
            "objective.sample_rate_hz",
            "0",
        ),
        toml(
            "too many local optima",
            "[reproduce]\nlocal_points = 9\n",
            "reproduce.local_points",
            "9",
        ),
        toml(
            "engine crank radius negative",
            "[engine]\ncrank_radius_m = -0.04\n",
            "engine.crank_radius_m",
            "-0.04",
        ),
        toml(
            "body mass zero",
            "[vehicle.body]\nmass_kg = 0.0\n",
            "vehicle.body.mass_kg",
            "0",
        ),
        // ----- outputs that cannot be written (`blocker` is a regular file,
        // `folder` a directory)
        cli(
            "CSV under a regular file",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "0.01",
                "--out",
                "blocker/s.csv",
            ],
            "blocker",
            "not a folder",
        ),
        cli(
            "CSV onto a directory",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "0.01",
                "--out",
                "folder",
            ],
            "folder",
            "",
        ),
        cli(
            "plot under a regular file",
            &[
                "dynstiff",
                "--amplitude-mm",
                "1",
                "--points",
                "2",
                "--out",
                "blocker/d.svg",
            ],
            "blocker",
            "not a folder",
        ),
        cli(
            "study folder under a regular file",
            &["study", "params", "--quick", "--out", "blocker/out"],
            "blocker/out",
            "not a folder",
        ),
        cli(
            "reproduce folder under a regular file",
            &["reproduce", "--quick", "--out", "blocker/out"],
            "blocker/out",
            "not a folder",
        ),
        cli(
            "CSV onto a symbolic link",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "0.01",
                "--out",
                "link",
            ],
            "--out",
            "symbolic link",
        ),
        cli(
            "CSV onto a dangling symbolic link",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "0.01",
                "--out",
                "dangling",
            ],
            "--out",
            "symbolic link",
        ),
        cli(
            "CSV onto a device",
            &[
                "simulate",
                "--model",
                "3",
                "--rpm",
                "3000",
                "--duration",
                "0.01",
                "--out",
                "/dev/null",
            ],
            "--out",
            "character device",
        ),
        cli(
            "plot onto a symbolic link",
            &[
                "dynstiff",
                "--amplitude-mm",
                "1",
                "--points",
                "2",
                "--out",
                "link.svg",
            ],
            "--out",
            "symbolic link",
        ),
        cli(
            "plot named .png",
            &[
                "dynstiff",
                "--amplitude-mm",
                "1",
                "--points",
                "2",
                "--out",
                "p.png",
            ],
            "--out",
            "p.png does not end in .svg",
        ),
        cli(
            "Campbell diagram named .png",
            &["modes", "--model", "2", "--campbell", "--out", "p.png"],
            "--out",
            "p.png does not end in .svg",
        ),
        cli(
            "Campbell diagram without an extension",
            &["modes", "--model", "1", "--campbell", "--out", "campbell"],
            "--out",
            "campbell does not end in .svg",
        ),
        cli(
            "plot named .csv",
            &[
                "dynstiff",
                "--amplitude-mm",
                "1",
                "--points",
                "2",
                "--out",
                "d.csv",
            ],
            "--out",
            ".csv",
        ),
        cli(
            "reproduce folder a symbolic link",
            &["reproduce", "--quick", "--out", "dirlink"],
            "--out",
            "symbolic link",
        ),
        cli(
            "study folder a regular file",
            &["study", "params", "--quick", "--out", "blocker"],
            "--out",
            "regular file",
        ),
        cli(
            "duty study budget zero",
            &["study", "duty", "--quick", "--budget", "0"],
            "--budget",
            "0",
        ),
        cli(
            "duty study seed negative",
            &["study", "duty", "--quick", "--seed", "-3"],
            "--seed",
            "-3",
        ),
        cli(
            "duty study folder under a regular file",
            &["study", "duty", "--quick", "--out", "blocker/out"],
            "blocker/out",
            "not a folder",
        ),
        Case {
            what: "duty study with an idle speed out of range",
            args: &["study", "duty", "--quick"],
            config: Some("[idle]\nrpm = -800\n"),
            field: "idle.rpm",
            value: "-800",
        },
        // ----- one grammar
        cli("no arguments", &[], "a command is required", "dynstiff"),
        cli(
            "group without its subcommand",
            &["study"],
            "study",
            "params",
        ),
        cli(
            "model negative",
            &["objective", "--model", "-1"],
            "--model",
            "-1",
        ),
        cli(
            "option where a value belongs",
            &["objective", "--model", "--json"],
            "--model",
            "--json",
        ),
        cli(
            "duration with the run-up",
            &[
                "simulate",
                "--model",
                "3",
                "--run-up",
                "--duration",
                "5",
                "--out",
                "s.csv",
            ],
            "--duration",
            "--run-up",
        ),
        cli(
            "duration without a speed",
            &[
                "simulate",
                "--model",
                "3",
                "--duration",
                "5",
                "--out",
                "s.csv",
            ],
            "--duration",
            "--rpm",
        ),
        Case {
            what: "configuration given twice",
            args: &["objective", "--model", "3", "--config", "c.toml"],
            config: Some("[hem]\n"),
            field: "--config",
            value: "2 times",
        },
        cli(
            "seed negative",
            &["optimize", "--model", "3", "--seed", "-1"],
            "--seed",
            "-1",
        ),
        cli(
            "budget not whole",
            &["optimize", "--model", "3", "--budget", "1.5"],
            "--budget",
            "1.5",
        ),
        cli(
            "huge amplitude",
            &["dynstiff", "--amplitude-mm", "1e308"],
            "--amplitude-mm",
            "1e308",
        ),
        cli(
            "huge speed",
            &[
                "simulate", "--model", "3", "--rpm", "1e300", "--out", "s.csv",
            ],
            "--rpm",
            "1e300",
        ),
        cli(
            "work over the ceiling",
            &["optimize", "--model", "1", "--budget", "1000000"],
            "--work-limit",
            "ceiling",
        ),
        cli(
            "work limit zero",
            &["--work-limit", "0", "objective", "--model", "3"],
            "--work-limit",
            "0",
        ),
        // ----- fit: measured data and parameters
        cli(
            "fit data without a loss-angle column",
            &["fit", "--data", "noloss.csv"],
            "--data",
            "noloss.csv has no loss angle column",
        ),
        cli(
            "fit data column in an unknown unit",
            &["fit", "--data", "rpm.csv"],
            "--data",
            "rpm.csv line 1, column 1 (frequency_rpm)",
        ),
        cli(
            "fit data cell not a number",
            &["fit", "--data", "good.csv", "--data", "cell.csv"],
            "--data",
            "cell.csv line 3, column stiffness_n_per_m: `abc`",
        ),
        cli(
            "fit data frequency negative",
            &["fit", "--data", "negative.csv"],
            "--data",
            "negative.csv line 2, column frequency_hz: -5",
        ),
        cli(
            "fit data file empty",
            &["fit", "--data", "empty.csv"],
            "--data",
            "empty.csv is empty",
        ),
        cli(
            "fit data file missing",
            &["fit", "--data", "nowhere.csv"],
            "--data",
            "nowhere.csv",
        ),
        cli(
            "fit data file given twice",
            &["fit", "--data", "good.csv", "--data", "good.csv"],
            "--data",
            "given twice",
        ),
        cli(
            "fit data file given twice under two spellings",
            &["fit", "--data", "good.csv", "--data", "./good.csv@1"],
            "--data",
            "are the same file",
        ),
        cli(
            "fit parameter unknown",
            &["fit", "--data", "good.csv", "--params", "k_r,k_x"],
            "--params",
            "`k_x` is not a key of [hem]",
        ),
        cli(
            "fit parameter repeated",
            &["fit", "--data", "good.csv", "--params", "k_r,c_r,k_r"],
            "--params",
            "`k_r` is given twice",
        ),
        cli(
            "fit with more parameters than data",
            &["fit", "--data", "good.csv"],
            "--data",
            "2 measured points",
        ),
        cli("fit without data", &["fit"], "--data", ""),
        toml(
            "table given twice",
            "[hem]\nk_r = 1e5\n[hem]\nc_r = 1.0\n",
            "hem",
            "given twice",
        ),
        toml(
            "huge physical parameter",
            "[hem]\nk_r = 1e308\n",
            "hem.k_r",
            "1e308",
        ),
        toml(
            "huge vehicle parameter",
            "[vehicle.body]\nmass_kg = 1e300\n",
            "vehicle.body.mass_kg",
            "1e300",
        ),
        // ----- duties: [road], [road.obstacle], [idle], --duty
        toml(
            "unknown road class",
            "[road]\nclass = \"F\"\n",
            "road.class",
            "F",
        ),
        toml(
            "road speed zero",
            "[road]\nspeed_kmh = 0.0\n",
            "road.speed_kmh",
            "0",
        ),
        toml(
            "road speed too high",
            "[road]\nspeed_kmh = 400.0\n",
            "road.speed_kmh",
            "400",
        ),
        toml(
            "road settle negative",
            "[road]\nsettle_s = -1.0\n",
            "road.settle_s",
            "-1",
        ),
        toml(
            "road duration zero",
            "[road]\nduration_s = 0.0\n",
            "road.duration_s",
            "0",
        ),
        toml("road seed negative", "[road]\nseed = -3\n", "road.seed", ""),
        toml(
            "road coherence above 1",
            "[road]\ncoherence = 1.5\n",
            "road.coherence",
            "1.5",
        ),
        toml(
            "obstacle too high",
            "[road.obstacle]\nheight_mm = 300.0\n",
            "road.obstacle.height_mm",
            "300",
        ),
        toml(
            "obstacle too short",
            "[road.obstacle]\nheight_mm = 20.0\nlength_m = 0.01\n",
            "road.obstacle.length_m",
            "0.01",
        ),
        toml(
            "obstacle on an unknown side",
            "[road.obstacle]\nside = \"middle\"\n",
            "road.obstacle.side",
            "middle",
        ),
        toml(
            "obstacle after the run",
            "[road.obstacle]\nheight_mm = 20.0\nat_s = 30.0\n",
            "road.obstacle.at_s",
            "30",
        ),
        toml(
            "unknown obstacle key",
            "[road.obstacle]\nwidth_m = 1.0\n",
            "width_m",
            "",
        ),
        toml("idle speed zero", "[idle]\nrpm = 0.0\n", "idle.rpm", "0"),
        toml(
            "idle settle too long",
            "[idle]\nsettle_s = 100.0\n",
            "idle.settle_s",
            "100",
        ),
        toml(
            "idle duration negative",
            "[idle]\nduration_s = -2.0\n",
            "idle.duration_s",
            "-2",
        ),
        cli(
            "unknown duty",
            &["objective", "--model", "1", "--duty", "highway"],
            "--duty",
            "highway",
        ),
        cli(
            "duty with a constant speed",
            &[
                "simulate", "--model", "1", "--duty", "idle", "--rpm", "900", "--out", "d.csv",
            ],
            "--duty",
            "--rpm",
        ),
        cli(
            "unknown duty to simulate",
            &[
                "simulate",
                "--model",
                "1",
                "--duty",
                "idle-road",
                "--out",
                "d.csv",
            ],
            "--duty",
            "idle-road",
        ),
    ]
}

/// Measured dynamic stiffness for `hemopt fit`, good and bad, written into
/// every case's working directory.
const FIT_DATA: [(&str, &str); 6] = [
    (
        "good.csv",
        "frequency_hz,amplitude_mm,stiffness_n_per_m,loss_angle_deg\n10,1,5e5,10\n20,1,6e5,20\n",
    ),
    (
        "noloss.csv",
        "frequency_hz,amplitude_mm,stiffness_n_per_m\n10,1,5e5\n",
    ),
    (
        "rpm.csv",
        "frequency_rpm,amplitude_mm,stiffness_n_per_m,loss_angle_deg\n600,1,5e5,10\n",
    ),
    (
        "cell.csv",
        "frequency_hz,amplitude_mm,stiffness_n_per_m,loss_angle_deg\n10,1,5e5,10\n20,1,abc,20\n",
    ),
    (
        "negative.csv",
        "frequency_hz,amplitude_mm,stiffness_n_per_m,loss_angle_deg\n-5,1,5e5,10\n",
    ),
    ("empty.csv", ""),
];

/// Every path under `dir` (relative), files and folders.
fn tree(dir: &Path) -> BTreeSet<PathBuf> {
    let mut out = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.insert(p.strip_prefix(dir).unwrap().to_path_buf());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out
}

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    created: Vec<PathBuf>,
}

fn run(case: &Case) -> Outcome {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("blocker"), "a regular file\n").unwrap();
    let blocker_before = std::fs::read(dir.path().join("blocker")).unwrap();
    std::fs::create_dir(dir.path().join("folder")).unwrap();
    std::os::unix::fs::symlink("blocker", dir.path().join("link")).unwrap();
    std::os::unix::fs::symlink("blocker", dir.path().join("link.svg")).unwrap();
    std::os::unix::fs::symlink("nowhere", dir.path().join("dangling")).unwrap();
    std::os::unix::fs::symlink("folder", dir.path().join("dirlink")).unwrap();
    for (name, text) in FIT_DATA {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let mut args: Vec<&str> = Vec::new();
    if let Some(text) = case.config {
        std::fs::write(dir.path().join("c.toml"), text).unwrap();
        args.extend(["--config", "c.toml"]);
    }
    args.extend(case.args);
    let before = tree(dir.path());
    let out = Command::new(env!("CARGO_BIN_EXE_hemopt"))
        .args(&args)
        .current_dir(dir.path())
        .env_remove("RUST_BACKTRACE")
        .output()
        .unwrap();
    let after = tree(dir.path());
    assert_eq!(
        std::fs::read(dir.path().join("blocker")).unwrap(),
        blocker_before,
        "{args:?} wrote through a link into `blocker`"
    );
    for l in ["link", "link.svg", "dangling", "dirlink"] {
        assert!(
            std::fs::symlink_metadata(dir.path().join(l))
                .unwrap()
                .file_type()
                .is_symlink(),
            "{args:?} replaced the link `{l}`"
        );
    }
    Outcome {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        created: after.difference(&before).cloned().collect(),
    }
}

fn command_line(case: &Case) -> String {
    let mut parts = vec!["hemopt".to_string()];
    if case.config.is_some() {
        parts.push("--config c.toml".into());
    }
    for a in case.args {
        if a.is_empty() || a.contains(' ') {
            parts.push(format!("'{a}'"));
        } else {
            parts.push((*a).to_string());
        }
    }
    parts.join(" ")
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
        .replace('\n', "⏎")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn table(rows: &[(String, String, String, String, String)]) -> String {
    let mut t = String::from(
        "| # | bad input | command line | c.toml | exit | stderr |\n|---|---|---|---|---|---|\n",
    );
    for (k, (what, cmd, cfg, code, msg)) in rows.iter().enumerate() {
        t.push_str(&format!(
            "| {} | {} | `{}` | {} | {} | {} |\n",
            k + 1,
            cell(what),
            cell(cmd),
            if cfg.is_empty() {
                String::new()
            } else {
                format!("`{}`", cell(cfg))
            },
            code,
            cell(msg)
        ));
    }
    t
}

const BEGIN: &str = "<!-- bad-input-table:begin -->";
const END: &str = "<!-- bad-input-table:end -->";

fn doc_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("docs")
        .join("reliability.md")
}

#[test]
fn every_bad_input_exits_2_with_one_line_naming_the_field_and_leaves_no_output() {
    let mut failures = Vec::new();
    let mut rows = Vec::new();
    for case in cases() {
        let o = run(&case);
        let line = o.stderr.trim_end_matches('\n');
        let cmd = command_line(&case);
        let mut bad = |why: String| failures.push(format!("{cmd} ({}): {why}", case.what));
        if o.code != Some(2) {
            bad(format!("exit {:?}, stderr {:?}", o.code, o.stderr));
        }
        if !o.stdout.is_empty() {
            bad(format!("stdout {:?}", o.stdout));
        }
        if line.is_empty() || line.contains('\n') || !o.stderr.ends_with('\n') {
            bad(format!("stderr is not one line: {:?}", o.stderr));
        }
        if !line.starts_with("hemopt: ") {
            bad(format!("stderr does not start with `hemopt: `: {line:?}"));
        }
        if !line.contains(case.field) {
            bad(format!("does not name {:?}: {line:?}", case.field));
        }
        if !line.contains(case.value) {
            bad(format!(
                "does not give the value {:?}: {line:?}",
                case.value
            ));
        }
        let longest_digits = line
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        if longest_digits > 17 {
            bad(format!("a number of {longest_digits} digits: {line:?}"));
        }
        if line.contains("panicked") || line.contains("RUST_BACKTRACE") {
            bad(format!("panic: {line:?}"));
        }
        if !o.created.is_empty() {
            bad(format!("created {:?}", o.created));
        }
        rows.push((
            case.what.to_string(),
            cmd,
            case.config.unwrap_or("").trim_end().to_string(),
            o.code.map_or("signal".into(), |c| c.to_string()),
            line.to_string(),
        ));
    }
    assert!(
        failures.is_empty(),
        "{} bad inputs misbehave:\n{}",
        failures.len(),
        failures.join("\n")
    );

    let generated = format!("{BEGIN}\n{}{END}", table(&rows));
    let path = doc_path();
    let doc = std::fs::read_to_string(&path).unwrap_or_default();
    let (Some(b), Some(e)) = (doc.find(BEGIN), doc.find(END)) else {
        panic!("{} has no {BEGIN} … {END} section", path.display());
    };
    let current = &doc[b..e + END.len()];
    if current != generated {
        if std::env::var_os("HEMOPT_UPDATE_DOCS").is_some_and(|v| v == "1") {
            let updated = format!("{}{generated}{}", &doc[..b], &doc[e + END.len()..]);
            std::fs::write(&path, updated).unwrap();
        } else {
            panic!(
                "the bad-input table in {} is out of date: rerun with HEMOPT_UPDATE_DOCS=1",
                path.display()
            );
        }
    }
}
