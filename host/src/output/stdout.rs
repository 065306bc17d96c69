//! Standard output and standard error without panics.
//!
//! `println!` panics when standard output has gone away (a closed pipe, a full
//! device). hemopt writes each document once through [`emit`], which turns a
//! closed pipe into [`HemoptError::BrokenPipe`] (exit status 141, nothing more
//! said) and any other failure into an exit-1 error naming standard output.
//! Notes to the user go to standard error through [`note`], which ignores a
//! standard error that cannot be written: there is no one left to tell.

use std::io::Write;

use crate::error::HemoptError;

fn stdout_err(e: &std::io::Error) -> HemoptError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        HemoptError::BrokenPipe
    } else {
        HemoptError::Output {
            path: "standard output".into(),
            message: e.to_string(),
        }
    }
}

/// Write `text` to standard output and flush it.
pub fn emit(text: &str) -> Result<(), HemoptError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| stdout_err(&e))
}

/// Write `value` as one pretty-printed JSON document and a newline.
pub fn emit_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<(), HemoptError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| HemoptError::Output {
        path: "standard output".into(),
        message: e.to_string(),
    })?;
    text.push('\n');
    emit(&text)
}

/// One line `hemopt: {text}` on standard error; a failure to write it is
/// ignored.
pub fn note(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "hemopt: {text}");
    let _ = err.flush();
}
