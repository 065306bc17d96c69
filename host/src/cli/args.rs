//! Values of the command line (and of the environment it runs in): range
//! checks whose messages name the option and say what is allowed, with numbers
//! written as a person writes them.

use crate::error::{bound, num, HemoptError};
use crate::models::ModelKind;

/// An input error for `field`.
pub fn input(field: &str, message: impl Into<String>) -> HemoptError {
    HemoptError::Input {
        field: field.into(),
        message: message.into(),
    }
}

/// The refusal of `v` outside `open lo, hi]`, each number as written.
fn out_of_range(field: &str, v: String, open: char, lo: String, hi: String) -> HemoptError {
    input(
        field,
        format!("{v} is out of range: allowed {open}{lo}, {hi}]"),
    )
}

/// `v` in `(lo, hi]`, finite.
pub fn open_closed(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, HemoptError> {
    if v.is_finite() && v > lo && v <= hi {
        Ok(v)
    } else {
        Err(out_of_range(field, num(v), '(', bound(lo), bound(hi)))
    }
}

/// `v` in `[lo, hi]`, finite.
pub fn closed(field: &str, v: f64, lo: f64, hi: f64) -> Result<f64, HemoptError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(out_of_range(field, num(v), '[', bound(lo), bound(hi)))
    }
}

/// A count `v` in `[lo, hi]`.
pub fn count_in(field: &str, v: u64, lo: u64, hi: u64) -> Result<u64, HemoptError> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(out_of_range(
            field,
            num(v as f64),
            '[',
            num(lo as f64),
            num(hi as f64),
        ))
    }
}

/// A whole number for clap: the message says what the text is not.
pub fn whole(text: &str) -> Result<u64, String> {
    if let Ok(v) = text.trim().parse::<u64>() {
        return Ok(v);
    }
    match text.trim().parse::<f64>() {
        Ok(v) if v < 0.0 => Err(format!("{} is negative: give a whole number", num(v))),
        Ok(v) if v.is_finite() && v.fract() == 0.0 => Err(format!(
            "{} is too large: give a whole number below 1.8e19",
            num(v)
        )),
        Ok(v) => Err(format!("{} is not a whole number", num(v))),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// The model named by `--model`.
pub fn model(n: i64) -> Result<ModelKind, HemoptError> {
    match u8::try_from(n) {
        Ok(m) => ModelKind::from_number(m),
        Err(_) => Err(input(
            "--model",
            format!("{n} is not a model: allowed 1, 2 or 3"),
        )),
    }
}

/// The file name of `p` (empty when it has none: the stage refuses it).
pub fn file_name(p: &std::path::Path) -> String {
    p.file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default()
        .to_string()
}

/// The most threads rayon's pool gets per core: enough for any gain from
/// more threads than cores, far from the thousands that spend a run's time
/// starting and scheduling them.
pub const THREADS_PER_CORE: usize = 4;

/// The pool for `RAYON_NUM_THREADS` = `asked` on `cores` cores: `None` to
/// leave it to rayon (unset, not a number, or within the cap), else the capped
/// size and the note that says so.
pub fn thread_cap(asked: Option<&str>, cores: usize) -> Option<(usize, String)> {
    let n: usize = asked?.trim().parse().ok()?;
    let cores = cores.max(1);
    let cap = THREADS_PER_CORE * cores;
    (n > cap).then(|| {
        (
            cap,
            format!(
                "RAYON_NUM_THREADS={n} is more than {THREADS_PER_CORE} threads per core ({cores} cores here): using {cap}"
            ),
        )
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_thread_count_beyond_four_per_core_is_lowered_and_said() {
        assert_eq!(thread_cap(None, 2), None);
        assert_eq!(thread_cap(Some("8"), 2), None);
        assert_eq!(thread_cap(Some("many"), 2), None);
        let (n, why) = thread_cap(Some("10000"), 2).unwrap();
        assert_eq!(n, 8);
        assert_eq!(
            why,
            "RAYON_NUM_THREADS=10000 is more than 4 threads per core (2 cores here): using 8"
        );
        assert_eq!(thread_cap(Some("5"), 0).map(|c| c.0), Some(4));
    }
}
