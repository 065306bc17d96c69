//! One run at a time per output: an advisory lock (`flock`, through `fs4`) on a
//! lock file beside the destination, `.<name>.hemopt-lock`.
//!
//! The lock is taken before any work; a second run into the same output finds
//! it held and is refused with exit status 2 (after waiting half a second, the
//! time another run takes to look at a leftover lock, [`crate::output::recover`]).
//! The lock file is removed when the run ends (also on the signals of
//! [`crate::output::cleanup`]); after a `kill -9` it stays behind, harmless: the
//! lock died with the process, the next run takes it, and the next run into
//! the same folder removes the file.
//!
//! A lock file is made readable by everyone (0644 whatever the umask) and an
//! existing one is opened for reading only, which is all `flock` needs: a lock
//! file another user left behind in a shared folder never blocks it. A lock a
//! live process of another user holds is respected like any other.
//!
//! Removing a lock file is safe against a run that opened it just before:
//! after taking the lock, a run checks that the path still names the file it
//! locked, and starts over if not.

use std::fs::{File, OpenOptions};
use std::os::unix::fs::{MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::error::HemoptError;
use crate::output::cleanup::{self, Entry, Token};

/// The end of a lock file's name.
pub const SUFFIX: &str = ".hemopt-lock";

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

/// Open (or create) the lock file `path`, never through a link, never
/// blocking on something that is not a regular file.
fn open(path: &Path) -> std::io::Result<File> {
    let flags = libc::O_NOFOLLOW | libc::O_NONBLOCK;
    let file = match OpenOptions::new()
        .read(true)
        .write(true)
        .create_new(true)
        .custom_flags(flags)
        .open(path)
    {
        Ok(f) => {
            // Readable by every user, so that none is blocked by it later.
            let _ = f.set_permissions(std::fs::Permissions::from_mode(0o644));
            f
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => OpenOptions::new()
            .read(true)
            .custom_flags(flags)
            .open(path)?,
        Err(e) => return Err(e),
    };
    if file.metadata()?.file_type().is_file() {
        Ok(file)
    } else {
        Err(std::io::Error::other("not a regular file"))
    }
}

/// Why a lock could not be taken.
enum Refused {
    /// Another process holds it.
    Held,
    /// The file cannot be made, opened or locked.
    Io(std::io::Error),
    /// The file was replaced under us again and again.
    Unstable,
}

fn take(dir: &Path, name: &str) -> Result<Lock, Refused> {
    let path = dir.join(format!(".{name}{SUFFIX}"));
    for _ in 0..16 {
        let file = open(&path).map_err(Refused::Io)?;
        match fs4::FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(fs4::TryLockError::WouldBlock) => return Err(Refused::Held),
            Err(fs4::TryLockError::Error(e)) => return Err(Refused::Io(e)),
        }
        let held = file.metadata().map_err(Refused::Io)?;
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
    Err(Refused::Unstable)
}

/// The lock of output `name` in folder `dir` if it is free now (`None` if a
/// process holds it); an error if it cannot be taken at all.
pub fn try_take(dir: &Path, name: &str) -> std::io::Result<Option<Lock>> {
    match take(dir, name) {
        Ok(l) => Ok(Some(l)),
        Err(Refused::Held) => Ok(None),
        Err(Refused::Io(e)) => Err(e),
        Err(Refused::Unstable) => Err(std::io::Error::other("the lock file keeps changing")),
    }
}

/// Take the lock of output `name` in folder `dir`, for `option` writing `shown`.
pub fn acquire(
    dir: &Path,
    name: &str,
    option: &'static str,
    shown: &Path,
) -> Result<Lock, HemoptError> {
    let path = dir.join(format!(".{name}{SUFFIX}"));
    let refuse = |message: String| HemoptError::Destination {
        option,
        path: shown.display().to_string(),
        message,
    };
    let start = Instant::now();
    loop {
        match take(dir, name) {
            Ok(l) => return Ok(l),
            // A run looking at leftovers holds a free lock for a moment.
            Err(Refused::Held) if start.elapsed() < Duration::from_millis(500) => {
                std::thread::sleep(Duration::from_millis(10));
            }
            Err(Refused::Held) => {
                return Err(refuse(format!(
                    "another hemopt run is writing it now (lock {}): wait for it to end or choose another output",
                    path.display()
                )))
            }
            Err(Refused::Io(e)) => {
                return Err(refuse(format!("cannot lock {}: {e}", path.display())))
            }
            Err(Refused::Unstable) => {
                return Err(refuse(format!(
                    "the lock file {} keeps changing: is another program removing it?",
                    path.display()
                )))
            }
        }
    }
}
