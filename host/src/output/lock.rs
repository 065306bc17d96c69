//! One run at a time per output: an advisory lock (`flock`, through `fs4`) on a
//! lock file beside the destination, `.<name>.hemopt-lock`.
//!
//! The lock is taken before any work; a second run into the same output finds
//! it held and is refused with exit status 2. The lock file is removed when the
//! run ends (also on SIGINT/SIGTERM/SIGHUP); after a `kill -9` it stays behind,
//! harmless: the lock died with the process and the next run takes it.
//!
//! Removing a lock file is safe against a run that opened it just before:
//! after taking the lock, a run checks that the path still names the file it
//! locked, and starts over if not.

use std::fs::{File, OpenOptions};
use std::os::unix::fs::{MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};

use crate::error::HemoptError;
use crate::output::cleanup::{self, Entry, Token};

/// A held lock; released (and its file removed) on drop.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
    token: Token,
    _file: File,
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Remove the path while still holding the lock, then let the file close.
        let _ = std::fs::remove_file(&self.path);
        cleanup::forget(self.token);
    }
}

/// Take the lock of output `name` in folder `dir`, for `option` writing `shown`.
pub fn acquire(
    dir: &Path,
    name: &str,
    option: &'static str,
    shown: &Path,
) -> Result<Lock, HemoptError> {
    let path = dir.join(format!(".{name}.hemopt-lock"));
    let refuse = |message: String| HemoptError::Destination {
        option,
        path: shown.display().to_string(),
        message,
    };
    for _ in 0..16 {
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .custom_flags(libc::O_NOFOLLOW)
            .open(&path)
            .map_err(|e| {
                refuse(format!(
                    "cannot create the lock file {}: {e}",
                    path.display()
                ))
            })?;
        match fs4::FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => {
                return Err(refuse(format!(
                    "another hemopt run is writing it now (lock {}): wait for it to end or choose another output",
                    path.display()
                )))
            }
            Err(fs4::TryLockError::Error(e)) => {
                return Err(refuse(format!("cannot lock {}: {e}", path.display())))
            }
        }
        let held = file.metadata().map_err(|e| refuse(e.to_string()))?;
        match std::fs::symlink_metadata(&path) {
            Ok(now) if now.dev() == held.dev() && now.ino() == held.ino() => {
                let token = cleanup::register(Entry::File(path.clone()));
                return Ok(Lock {
                    path,
                    token,
                    _file: file,
                });
            }
            // The previous holder removed the file after we opened it: again.
            _ => continue,
        }
    }
    Err(refuse(format!(
        "the lock file {} keeps changing: is another program removing it?",
        path.display()
    )))
}
