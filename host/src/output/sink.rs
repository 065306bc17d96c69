//! A CSV time series written as it is computed: rows go one at a time into a
//! staged file, so memory does not grow with the length of a run, and the file
//! appears at its destination only when complete ([`RowSink::finish`]).

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::HemoptError;
use crate::output::policy::Policy;
use crate::output::stage::Stage;

/// A streaming CSV writer into a staged file; see the module doc.
#[derive(Debug)]
pub struct RowSink {
    stage: Stage,
    name: String,
    dest: PathBuf,
    writer: BufWriter<std::fs::File>,
    columns: Option<usize>,
    rows: u64,
    bytes: u64,
}

fn write_err(path: &Path, e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// One CSV field of a value: `1.234567890e3` (nine decimals, the format of
/// every CSV hemopt writes).
pub fn field(v: f64) -> String {
    format!("{v:.9e}")
}

impl RowSink {
    /// A sink for `path` with the columns `header`: see [`RowSink::open`].
    pub fn create(
        policy: &Policy,
        option: &'static str,
        path: &Path,
        header: &[&str],
    ) -> Result<RowSink, HemoptError> {
        let mut sink = Self::open(policy, option, path)?;
        sink.header(header)?;
        Ok(sink)
    }

    /// A sink for `path`, checked and locked now, before any work; `option`
    /// names the path in messages. The header comes next ([`RowSink::header`]).
    pub fn open(
        policy: &Policy,
        option: &'static str,
        path: &Path,
    ) -> Result<RowSink, HemoptError> {
        let stage = Stage::files(policy, option, &[path])?;
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("out.csv")
            .to_string();
        let dest = stage.destination(&name);
        let file = stage.create(&name)?;
        Ok(RowSink {
            stage,
            name,
            dest,
            writer: BufWriter::with_capacity(1 << 16, file),
            columns: None,
            rows: 0,
            bytes: 0,
        })
    }

    /// Write the header: the columns every row then has.
    pub fn header(&mut self, header: &[&str]) -> Result<(), HemoptError> {
        if self.columns.is_some() {
            return Err(write_err(&self.dest, "a second header"));
        }
        self.columns = Some(header.len());
        self.line(&header.join(","))
    }

    fn line(&mut self, text: &str) -> Result<(), HemoptError> {
        self.writer
            .write_all(text.as_bytes())
            .and_then(|()| self.writer.write_all(b"\n"))
            .map_err(|e| write_err(&self.dest, e))?;
        self.bytes += text.len() as u64 + 1;
        Ok(())
    }

    /// Append one row; it must have as many values as the header has columns.
    pub fn push(&mut self, row: &[f64]) -> Result<(), HemoptError> {
        if self.columns != Some(row.len()) {
            return Err(write_err(
                &self.dest,
                format!(
                    "a row of {} values under a header of {:?} columns",
                    row.len(),
                    self.columns
                ),
            ));
        }
        let text: Vec<String> = row.iter().map(|&v| field(v)).collect();
        self.line(&text.join(","))?;
        self.rows += 1;
        Ok(())
    }

    /// Rows pushed so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Flush, and put the file in place; returns the number of rows.
    pub fn finish(self) -> Result<u64, HemoptError> {
        let RowSink {
            mut stage,
            name,
            dest,
            writer,
            rows,
            bytes,
            ..
        } = self;
        let file = writer
            .into_inner()
            .map_err(|e| write_err(&dest, e.error()))?;
        file.sync_all().map_err(|e| write_err(&dest, e))?;
        drop(file);
        stage.staged(&name, bytes);
        stage.publish()?;
        Ok(rows)
    }
}
