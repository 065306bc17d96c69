//! The errors the command line reports, each shown on one line and each with its
//! exit status:
//!
//! | status | what |
//! |---|---|
//! | 2 | bad input: an argument, a configuration value, an output path that cannot or must not be written, a run whose estimated work is over the ceiling, a second run into the same output |
//! | 1 | a computation that failed mid-run (in the user's terms: model, design, time and engine speed), or an output that could not be written (a full disk, an I/O error) |
//! | 141 | standard output closed early (a pipe whose reader quit): nothing more is said |
//!
//! Numbers in messages are written as a person writes them ([`num`]): `1e308`,
//! not 309 digits.

use hemopt_core::{OdeError, ParamError};

/// The exit status of a run whose standard output went away (128 + SIGPIPE, as
/// a shell reports a program that a closed pipe ended).
pub const EXIT_BROKEN_PIPE: i32 = 141;

/// An error of hemopt's host side.
#[derive(Debug, thiserror::Error)]
pub enum HemoptError {
    /// A parameter out of its allowed range.
    #[error("{}", param_text(.0))]
    Param(#[from] ParamError),
    /// A configuration file that does not parse or has unknown keys. Shown on one
    /// line: the key (from the text at the span), the parser's message, the line
    /// number.
    #[error("configuration: {}", describe(message, span, source_text))]
    Config {
        /// The parser's message.
        message: String,
        /// Byte span of the offending text.
        span: Option<(usize, usize)>,
        /// The whole file, to name the line.
        source_text: String,
    },
    /// A bad command-line value.
    #[error("{field}: {message}")]
    Input {
        /// The argument or field.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A simulation that failed.
    #[error("simulation failed: {}", ode_text(error, names))]
    Simulation {
        /// The integrator's error.
        error: OdeError,
        /// Names of the model's states.
        names: &'static [&'static str],
    },
    /// A vehicle or engine configuration value, or a vehicle simulation.
    #[error("{}", vehicle_text(.0))]
    Vehicle(crate::vehicle::VehicleError),
    /// A computation that failed mid-run, with what was being computed.
    #[error("{context}: {}{}", failure_text(error, *rpm_at), hint_text(hint))]
    Failed {
        /// What was computed: the model and the design, e.g. `model No. 3, design
        /// K_r,C_1,I_i,R_i,C_b = 1, 1, 1, 1, 1`.
        context: String,
        /// The engine speed at a time (rpm), when the run followed a known profile.
        rpm_at: Option<SpeedAt>,
        /// What to change, in the configuration's words.
        hint: Option<String>,
        /// The failure itself.
        error: Box<HemoptError>,
    },
    /// A result that has no meaning (e.g. an objective of zero to improve on).
    #[error("{context}: {message}")]
    Numerical {
        /// What was computed.
        context: String,
        /// What came out and why it cannot be used.
        message: String,
    },
    /// An output destination that must not or cannot be written: refused before
    /// any work.
    #[error("{option}: cannot write {path}: {message}")]
    Destination {
        /// The option that named it (`--out`).
        option: &'static str,
        /// The path as given.
        path: String,
        /// Why not, and what to give instead.
        message: String,
    },
    /// An output that could not be written while writing it (a full disk, an
    /// I/O error, a closed standard output other than a pipe).
    #[error("cannot write {path}: {message}")]
    Output {
        /// The path (or `standard output`).
        path: String,
        /// The reason.
        message: String,
    },
    /// Standard output was closed by its reader.
    #[error("standard output closed")]
    BrokenPipe,
    /// The caller asked the run to stop (a library caller's cancel flag).
    #[error("interrupted: the run was asked to stop")]
    Interrupted,
}

/// An engine-speed profile and a way to read it at a time: lets a failure say
/// "at t = 2.1 s (2867 rpm)".
#[derive(Debug, Clone, Copy)]
pub struct SpeedAt(pub hemopt_core::excitation::SpeedProfile<f64>);

/// A number as a person writes it: plain for ordinary magnitudes, scientific
/// notation (shortest form that reads back to the same value) for the rest,
/// `NaN`, `inf`, `-inf` as such.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A bound of an allowed range: as [`num`], rounded to six significant digits so
/// that a derived bound (`0.5 − 1/2000 − …`) does not show rounding noise.
pub fn bound(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return num(x);
    }
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    num(rounded)
}

fn param_text(e: &ParamError) -> String {
    let open = if e.min_exclusive { "(" } else { "[" };
    let (mut lo, mut hi) = (bound(e.min), bound(e.max));
    if lo == hi && e.min != e.max {
        // Rounding would hide the difference: give both in full.
        (lo, hi) = (num(e.min), num(e.max));
    }
    format!(
        "{} = {} is out of range: allowed {open}{lo}, {hi}]",
        e.field,
        num(e.value)
    )
}

fn vehicle_text(e: &crate::vehicle::VehicleError) -> String {
    match e {
        crate::vehicle::VehicleError::Config {
            field,
            value,
            allowed,
        } => format!(
            "{field} = {} is out of range: allowed {allowed}",
            num(*value)
        ),
        crate::vehicle::VehicleError::Param(p) => param_text(p),
        crate::vehicle::VehicleError::Engine(e) => format!(
            "{} = {} is out of range: allowed {}",
            e.field,
            num(e.value),
            e.allowed
        ),
        crate::vehicle::VehicleError::Ode(o) => format!("simulation failed: {}", ode_text(o, &[])),
        other => other.to_string(),
    }
}

/// An integrator's error in the user's words: what happened to the response, at
/// what time, in which state.
fn ode_text(e: &OdeError, names: &[&str]) -> String {
    match *e {
        OdeError::NonFinite { t, index } => {
            let state = match names.get(index) {
                Some(n) => format!(" (state `{n}`)"),
                None => String::new(),
            };
            format!("the response became non-finite at t = {}{state}", secs(t))
        }
        OdeError::StepSizeTooSmall { t, .. } => format!(
            "the response changes faster than the integrator can follow at t = {}",
            secs(t)
        ),
        OdeError::StepBudgetExhausted { t, steps } => format!(
            "the integrator needed more than {} steps for one sample interval at t = {}",
            num(steps as f64),
            secs(t)
        ),
        OdeError::SingularMatrix { t } => format!(
            "the implicit integrator could not take a step at t = {}",
            secs(t)
        ),
        _ => "the integration could not start (empty or non-finite time span)".to_string(),
    }
}

/// `0.006 s`, `2.5 s`, `1.7e33 s`: seconds with at most six significant digits.
fn secs(t: f64) -> String {
    format!("{} s", bound(t))
}

/// The failure of a [`HemoptError::Failed`], with the engine speed put in after
/// the time when it is known.
fn failure_text(e: &HemoptError, rpm_at: Option<SpeedAt>) -> String {
    let time = match e {
        HemoptError::Simulation { error, .. } => ode_time(error),
        HemoptError::Vehicle(crate::vehicle::VehicleError::Ode(error)) => ode_time(error),
        _ => None,
    };
    let text = e.to_string();
    let text = text.strip_prefix("simulation failed: ").unwrap_or(&text);
    match (time, rpm_at) {
        (Some(t), Some(SpeedAt(p))) => {
            let at = secs(t);
            let rpm = p.rpm(t);
            if rpm.is_finite() {
                text.replacen(&at, &format!("{at}, {} rpm", bound(rpm.round())), 1)
            } else {
                text.to_string()
            }
        }
        _ => text.to_string(),
    }
}

fn hint_text(h: &Option<String>) -> String {
    match h {
        Some(h) => format!("; {h}"),
        None => String::new(),
    }
}

fn ode_time(e: &OdeError) -> Option<f64> {
    match *e {
        OdeError::NonFinite { t, .. }
        | OdeError::StepSizeTooSmall { t, .. }
        | OdeError::StepBudgetExhausted { t, .. }
        | OdeError::SingularMatrix { t } => Some(t),
        _ => None,
    }
}

/// The parser's message on one line: its lines joined, the first line being
/// the kind of error and the others its detail (e.g. `invalid table header:
/// duplicate key `hem` in document root`).
fn one_line(message: &str) -> String {
    let parts: Vec<&str> = message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    if parts.is_empty() {
        "invalid TOML".to_string()
    } else {
        parts.join(": ")
    }
}

/// `key: message (line N)`, each part when known.
fn describe(message: &str, span: &Option<(usize, usize)>, text: &str) -> String {
    let mut first = one_line(message);
    // toml reports a table given twice as an invalid header; say it plainly.
    if let Some(rest) = first.strip_prefix("invalid table header: duplicate key `") {
        if let Some((name, _)) = rest.split_once('`') {
            first = format!("table [{name}] is given twice: give each table once");
        }
    }
    let Some((start, _)) = *span else {
        return first;
    };
    let start = (0..=start.min(text.len()))
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let before = text.get(..start).unwrap_or("");
    let mut line_no = before.matches('\n').count() + 1;
    // A table read key by key (`[hem]`) reports an unknown key at its header:
    // point at the key's own line.
    if let Some(name) = first
        .strip_prefix("unknown field `")
        .and_then(|r| r.split_once('`'))
        .map(|(n, _)| n)
    {
        if let Some(l) = key_line_below(text, line_no, name) {
            line_no = l;
        }
    }
    match key_at(text, line_no) {
        Some(key) => format!("{key}: {first} (line {line_no})"),
        None => format!("{first} (line {line_no})"),
    }
}

/// The line (from 1) after the header on line `header_line` that sets `name`,
/// before the next header.
fn key_line_below(text: &str, header_line: usize, name: &str) -> Option<usize> {
    let header = text.lines().nth(header_line.checked_sub(1)?)?.trim();
    if !header.starts_with('[') {
        return None;
    }
    text.lines()
        .enumerate()
        .skip(header_line)
        .take_while(|(_, l)| !l.trim_start().starts_with('['))
        .find(|(_, l)| {
            l.split_once('=')
                .is_some_and(|(k, _)| k.trim().trim_matches('"') == name)
        })
        .map(|(i, _)| i + 1)
}

/// The dotted key that line `line_no` (from 1) of a TOML text sets or opens:
/// `table.key` for `key = …` under `[table]`, `table` for a header.
fn key_at(text: &str, line_no: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let line = lines.get(line_no.checked_sub(1)?)?.trim();
    let header = |l: &str| -> Option<String> {
        let l = l.trim();
        if !l.starts_with('[') {
            return None;
        }
        let name = l.trim_start_matches('[');
        let name = name.split(']').next().unwrap_or("").trim();
        (!name.is_empty()).then(|| name.to_string())
    };
    if line.starts_with('[') {
        return header(line);
    }
    let key = line.split('=').next()?.trim().trim_matches('"');
    if key.is_empty() || !line.contains('=') {
        return None;
    }
    let table = lines
        .iter()
        .take(line_no.saturating_sub(1))
        .rev()
        .find_map(|l| header(l));
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

/// What to change when an integration fails, in the configuration's words.
pub fn integrator_hint(fixed_step: bool, rtol: f64, h_max_s: f64, rk4_step_s: f64) -> String {
    if fixed_step {
        format!(
            "the fixed RK4 step integrator.rk4_step_s = {} s is too long for this mount: shorten it or use integrator.method = \"rosenbrock23\"",
            num(rk4_step_s)
        )
    } else {
        format!(
            "check the mount's parameters, or change integrator.rtol = {} or integrator.h_max_s = {} s",
            num(rtol),
            num(h_max_s)
        )
    }
}

/// An improvement needs a positive baseline objective: one of zero (no
/// excitation reaches the output) or below the smallest normal number is a
/// failure of the run (exit status 1), not `NaN %`.
pub fn check_baseline(model: u8, j0: f64) -> Result<(), HemoptError> {
    check_reference(
        format!("model No. {model}"),
        "objective",
        j0,
        "",
        "single.force_fraction and the engine's configuration",
    )
}

/// A ratio or an improvement needs a positive reference: the baseline design's
/// `what` (in `unit`) of zero or below the smallest normal number — nothing
/// excites it — is a failure of the run (exit status 1) that names what to
/// `check`, not `NaN`.
pub fn check_reference(
    context: String,
    what: &str,
    value: f64,
    unit: &str,
    check: &str,
) -> Result<(), HemoptError> {
    if value.is_finite() && value >= f64::MIN_POSITIVE {
        return Ok(());
    }
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    Err(HemoptError::Numerical {
        context,
        message: format!(
            "the baseline design's {what} is {}{unit}: no excitation reaches it (check {check}), so no improvement or ratio can be given",
            num(value)
        ),
    })
}

impl HemoptError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            HemoptError::Param(_)
            | HemoptError::Config { .. }
            | HemoptError::Input { .. }
            | HemoptError::Destination { .. } => 2,
            HemoptError::Simulation { .. }
            | HemoptError::Failed { .. }
            | HemoptError::Numerical { .. } => 1,
            HemoptError::Output { .. } => 1,
            HemoptError::Vehicle(crate::vehicle::VehicleError::Ode(_)) => 1,
            HemoptError::Vehicle(_) => 2,
            HemoptError::BrokenPipe => EXIT_BROKEN_PIPE,
            // 128 + SIGINT, as a shell reports an interrupted program.
            HemoptError::Interrupted => 130,
        }
    }
    /// A simulation error with the names of the states.
    pub fn sim(e: OdeError, names: &'static [&'static str]) -> Self {
        HemoptError::Simulation { error: e, names }
    }
    /// Whether this is a failure of the computation (exit status 1) that
    /// [`HemoptError::in_run`] can put in context.
    pub fn is_numerical(&self) -> bool {
        matches!(
            self,
            HemoptError::Simulation { .. }
                | HemoptError::Vehicle(crate::vehicle::VehicleError::Ode(_))
        )
    }
    /// A numerical failure put in the user's terms: `context` says what was
    /// computed, `rpm_at` lets the message give the engine speed at the time of
    /// the failure, `hint` what to change. Other errors pass unchanged.
    pub fn in_run(self, context: String, rpm_at: Option<SpeedAt>, hint: Option<String>) -> Self {
        if self.is_numerical() {
            HemoptError::Failed {
                context,
                rpm_at,
                hint,
                error: Box::new(self),
            }
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_as_a_person_writes_them() {
        assert_eq!(num(1e308), "1e308");
        assert_eq!(num(-2e-9), "-2e-9");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(25000.0), "25000");
        assert_eq!(num(0.0001), "0.0001");
        assert_eq!(num(1e6), "1e6");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(num(f64::NEG_INFINITY), "-inf");
        assert_eq!(bound(0.499_509_999_999_999_95), "0.49951");
        assert_eq!(bound(1e9), "1e9");
        assert_eq!(bound(0.001), "0.001");
    }

    #[test]
    fn a_parser_message_of_several_lines_is_joined_and_a_twice_given_table_is_named() {
        let e = HemoptError::Config {
            message: "invalid table header\nduplicate key `hem` in document root\n".into(),
            span: Some((17, 20)),
            source_text: "[hem]\nk_r = 1.0\n[hem]\nc_r = 1.0\n".into(),
        };
        let text = e.to_string();
        assert_eq!(
            text,
            "configuration: hem: table [hem] is given twice: give each table once (line 3)"
        );
    }

    #[test]
    fn a_failure_in_context_gives_the_engine_speed_after_the_time() {
        let p = hemopt_core::excitation::SpeedProfile::run_up(1000.0, 5000.0, 0.5, 4.0).unwrap();
        let e = HemoptError::sim(OdeError::NonFinite { t: 2.5, index: 1 }, &["a", "b"]).in_run(
            "model No. 3, design 1".into(),
            Some(SpeedAt(p)),
            Some("try a shorter step".into()),
        );
        assert_eq!(
            e.to_string(),
            "model No. 3, design 1: the response became non-finite at t = 2.5 s, 3000 rpm (state `b`); try a shorter step"
        );
        assert_eq!(e.exit_code(), 1);
    }
}
