//! Output files that are never left half-written: each is written to a temporary
//! file in the destination folder and renamed into place when complete.

use std::io::Write;
use std::path::Path;

use crate::error::HemoptError;

fn out_err(path: &Path, e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), HemoptError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(|e| out_err(path, e))?;
    tmp.write_all(bytes).map_err(|e| out_err(path, e))?;
    tmp.flush().map_err(|e| out_err(path, e))?;
    tmp.persist(path).map_err(|e| out_err(path, e.error))?;
    Ok(())
}

/// Create a directory (and parents) or report why not.
pub fn ensure_dir(dir: &Path) -> Result<(), HemoptError> {
    std::fs::create_dir_all(dir).map_err(|e| out_err(dir, e))?;
    let probe = tempfile::NamedTempFile::new_in(dir).map_err(|e| out_err(dir, e))?;
    drop(probe);
    Ok(())
}

/// Rows of CSV (a header and records) as bytes.
pub fn csv_bytes(header: &[&str], rows: &[Vec<f64>]) -> Result<Vec<u8>, HemoptError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let conv = |e: csv::Error| HemoptError::Output {
        path: "csv".into(),
        message: e.to_string(),
    };
    w.write_record(header).map_err(conv)?;
    for r in rows {
        w.write_record(r.iter().map(|v| format!("{v:.9e}")))
            .map_err(conv)?;
    }
    w.into_inner().map_err(|e| HemoptError::Output {
        path: "csv".into(),
        message: e.to_string(),
    })
}
