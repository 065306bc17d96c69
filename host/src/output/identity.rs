//! Whether two paths name one file: the same path once links and `..` are
//! resolved, or (Unix) the same device and inode, as a hard link. What an output
//! is checked against (its run's inputs) and what a fit's data files are checked
//! for (each given once) both ask it here.

use std::os::unix::fs::MetadataExt;
use std::path::Path;

/// The device and inode of what `path` names (links followed).
pub fn identity(path: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

/// Whether `a` and `b` name one existing file (or are the same path).
pub fn same_file(a: &Path, b: &Path) -> bool {
    if a == b {
        return true;
    }
    let canonical = std::fs::canonicalize(a).ok();
    (canonical.is_some() && std::fs::canonicalize(b).ok() == canonical)
        || identity(a).is_some_and(|id| identity(b) == Some(id))
}
