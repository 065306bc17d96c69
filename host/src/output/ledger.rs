//! Which files hemopt wrote: the record `.hemopt-files.json` in every folder
//! hemopt publishes into (in a folder owned by another user, a shared one,
//! each user's own `.hemopt-files-<uid>.json`: a user cannot replace another's
//! file there, and another's outputs are not this user's to replace).
//!
//! A file is hemopt's when the record of its folder lists its name with its
//! current size and modification time (to the nanosecond): a file hemopt wrote
//! and nobody changed since. Anything else that is there — a file of the
//! user's, a file hemopt wrote and the user edited, a file copied in — is not,
//! and is replaced only with `--force`. The record is written with the files it
//! lists, before they are renamed into place (renaming keeps a file's size and
//! modification time), so that it is true at every instant: after a crash
//! between the renames both the earlier and the new file of a name are listed.
//! Each update keeps the entries of the files still there and unchanged, drops
//! the others, and adds the new ones; updates are one at a time per folder
//! (`flock` on the folder).
//!
//! ```json
//! {"hemopt": "0.1.0", "files": [{"name": "d.svg", "bytes": 5120, "mtime_s": 1734520000, "mtime_ns": 123456789}]}
//! ```

use std::os::unix::fs::MetadataExt;
use std::path::Path;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use crate::output::input;

/// The record's file name in each folder.
pub const LEDGER: &str = ".hemopt-files.json";

/// The name of this user's record in `folder`: [`LEDGER`] in a folder this
/// user owns (or that does not exist yet: this run makes it), else
/// `.hemopt-files-<uid>.json`.
pub fn name_in(folder: &Path) -> String {
    let me = rustix::process::geteuid().as_raw();
    match std::fs::metadata(folder) {
        Ok(m) if m.uid() != me => format!(".hemopt-files-{me}.json"),
        _ => LEDGER.to_string(),
    }
}

/// The largest record read.
const MAX_BYTES: u64 = 16 << 20;

/// One file hemopt wrote, as it left it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Record {
    /// The file name in the folder.
    pub name: String,
    /// Its size (bytes).
    pub bytes: u64,
    /// Its modification time: seconds since 1970 …
    pub mtime_s: i64,
    /// … and nanoseconds.
    pub mtime_ns: i64,
}

impl Record {
    /// The record of the file `name` as `m` describes it.
    pub fn of(name: &str, m: &std::fs::Metadata) -> Record {
        Record {
            name: name.to_string(),
            bytes: m.len(),
            mtime_s: m.mtime(),
            mtime_ns: m.mtime_nsec(),
        }
    }
}

#[derive(Debug, Serialize, Deserialize)]
struct Doc {
    hemopt: String,
    files: Vec<Record>,
}

/// The record of one folder.
#[derive(Debug, Default, Clone)]
pub struct Ledger {
    records: Vec<Record>,
}

impl Ledger {
    /// The record of `folder`: empty when there is none; an error (in words)
    /// when `.hemopt-files.json` is there but is not such a record.
    pub fn read(folder: &Path) -> Result<Ledger, String> {
        let path = folder.join(name_in(folder));
        match std::fs::symlink_metadata(&path) {
            Err(_) => return Ok(Ledger::default()),
            Ok(m) if !m.file_type().is_file() => {
                return Err(format!(
                    "{} is {}, not hemopt's record of the files it wrote",
                    path.display(),
                    input::kind(&m)
                ))
            }
            Ok(_) => {}
        }
        let bytes = input::read_bounded("--out", &path, MAX_BYTES).map_err(|e| e.to_string())?;
        match serde_json::from_slice::<Doc>(&bytes) {
            Ok(d) => Ok(Ledger { records: d.files }),
            Err(_) => Err(format!(
                "{} is not hemopt's record of the files it wrote",
                path.display()
            )),
        }
    }

    /// Whether the file `name`, as `m` describes it now, is one hemopt wrote.
    pub fn holds(&self, name: &str, m: &std::fs::Metadata) -> bool {
        let now = Record::of(name, m);
        self.records.contains(&now)
    }

    /// The record after adding `new`: the entries of files in `folder` still
    /// as they were recorded, then `new`.
    pub fn updated(&self, folder: &Path, new: &[Record]) -> Vec<u8> {
        let mut files: Vec<Record> = self
            .records
            .iter()
            .filter(|r| {
                !new.contains(r)
                    && std::fs::symlink_metadata(folder.join(&r.name))
                        .is_ok_and(|m| m.file_type().is_file() && Record::of(&r.name, &m) == **r)
            })
            .cloned()
            .collect();
        files.extend(new.iter().cloned());
        let doc = Doc {
            hemopt: env!("CARGO_PKG_VERSION").into(),
            files,
        };
        let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
        text.push('\n');
        text.into_bytes()
    }
}

/// Hold `folder` while its record changes: an exclusive `flock` on the folder
/// itself, released when the returned file closes. A folder that cannot be
/// locked (a file system without `flock`) is not held; one another program
/// holds for more than ten seconds is reported.
pub fn hold_folder(folder: &Path) -> Result<Option<std::fs::File>, String> {
    let Ok(f) = std::fs::File::open(folder) else {
        return Ok(None);
    };
    let start = Instant::now();
    loop {
        match fs4::FileExt::try_lock(&f) {
            Ok(()) => return Ok(Some(f)),
            Err(fs4::TryLockError::WouldBlock) if start.elapsed() < Duration::from_secs(10) => {
                std::thread::sleep(Duration::from_millis(5));
            }
            Err(fs4::TryLockError::WouldBlock) => {
                return Err(format!(
                    "the folder {} has been locked by another program for 10 s",
                    folder.display()
                ))
            }
            Err(fs4::TryLockError::Error(_)) => return Ok(None),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_hemopts_while_its_size_and_time_are_as_recorded() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        std::fs::write(&p, "1\n").unwrap();
        let rec = Record::of("a.csv", &std::fs::metadata(&p).unwrap());
        let bytes = Ledger::default().updated(dir.path(), std::slice::from_ref(&rec));
        std::fs::write(dir.path().join(LEDGER), bytes).unwrap();
        let l = Ledger::read(dir.path()).unwrap();
        assert!(l.holds("a.csv", &std::fs::metadata(&p).unwrap()));
        assert!(!l.holds("b.csv", &std::fs::metadata(&p).unwrap()));
        // Edited (same size, a later time): no longer hemopt's; dropped on update.
        std::thread::sleep(Duration::from_millis(10));
        std::fs::write(&p, "2\n").unwrap();
        assert!(!l.holds("a.csv", &std::fs::metadata(&p).unwrap()));
        let again: Doc = serde_json::from_slice(&l.updated(dir.path(), &[])).unwrap();
        assert!(again.files.is_empty());
        // Something else under the record's name is refused in words.
        std::fs::write(dir.path().join(LEDGER), "mine").unwrap();
        assert!(Ledger::read(dir.path())
            .unwrap_err()
            .contains("not hemopt's record"));
    }
}
