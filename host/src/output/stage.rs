//! Outputs published whole or not at all.
//!
//! A [`Stage`] is made before any work, from the paths a command will write:
//!
//! 1. every destination is checked: an existing one must be a regular file (or,
//!    for a folder of results, a real folder), never a symbolic link, a device,
//!    a pipe or a socket; a path under a regular file is refused. Refusals are
//!    exit status 2 and name the option (`--out`);
//! 2. folders missing above the destination are created (and removed again if
//!    the run fails or is interrupted);
//! 3. the lock of each destination is taken ([`crate::output::lock`]);
//! 4. a staging folder `.<name>.hemopt-staging-<pid>-<n>` is made in the
//!    destination's parent (same file system, so publishing is a rename).
//!
//! The command then writes its files into the staging folder. [`Stage::publish`]
//! puts them in place, holding off SIGINT/SIGTERM for the few renames:
//!
//! - **files** (`simulate`'s CSV, `dynstiff`'s SVG and CSV): each staged file is
//!   renamed onto its destination, replacing an earlier regular file atomically;
//! - **a folder of results** (`reproduce`, `study params`): a new folder is the
//!   staging folder renamed into place, whole, with its `manifest.json`; into an
//!   existing folder the earlier `manifest.json` is removed first, the files are
//!   renamed in, and the new `manifest.json`, listing the complete set, is
//!   written last. A folder whose `manifest.json` is present holds the complete
//!   set it lists; other files in it are not part of that set.
//!
//! A run that fails or is interrupted before publishing removes its staging
//! folder, the folders it created and its locks: earlier outputs stay as they
//! were and nothing new is left. Files are created with the usual mode under
//! the user's umask (0666 and 0777 before the umask, as `touch` and `mkdir`).

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::HemoptError;
use crate::output::cleanup::{self, Entry, Token};
use crate::output::lock::{self, Lock};

/// The name of the list of a published folder's files, written last.
pub const MANIFEST: &str = "manifest.json";

/// What a stage publishes.
#[derive(Debug)]
enum Shape {
    /// Files in one folder, each under its own name.
    Files,
    /// A folder of results.
    Folder {
        /// The folder as given.
        dir: PathBuf,
        /// The command, for the manifest.
        command: String,
    },
}

/// Outputs being written: checked, locked, staged; see the module doc.
#[derive(Debug)]
pub struct Stage {
    option: &'static str,
    shape: Shape,
    /// The folder the outputs go into (for files) or beside (for a folder).
    parent: PathBuf,
    staging: PathBuf,
    staging_token: Token,
    /// Folders this run created, outermost first.
    created: Vec<(PathBuf, Token)>,
    /// Staged files: name and size.
    staged: Vec<(String, u64)>,
    done: bool,
    /// The locks of the destinations, released last on success and first on
    /// failure.
    _locks: Vec<Lock>,
}

fn refuse(option: &'static str, path: &Path, message: impl Into<String>) -> HemoptError {
    HemoptError::Destination {
        option,
        path: path.display().to_string(),
        message: message.into(),
    }
}

fn write_err(path: &Path, e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// What a path that is not a regular file is, in words.
fn kind_of(m: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = m.file_type();
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a folder"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_fifo() {
        "a named pipe"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// `path` may be written as a file: absent or a regular file.
fn check_file_target(option: &'static str, path: &Path, shown: &Path) -> Result<(), HemoptError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(()),
        Ok(m) => Err(refuse(
            option,
            shown,
            format!(
                "{} is {}: hemopt writes only new or regular files, never through or over anything else; give another path",
                path.display(),
                kind_of(&m)
            ),
        )),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        // E.g. "Not a directory": the parents are checked next, with a better message.
        Err(_) => Ok(()),
    }
}

/// The folder `dir` exists as a folder, or is created with its missing parents
/// (each registered for removal). A regular file or anything else in the way is
/// refused.
fn ensure_folder(
    option: &'static str,
    dir: &Path,
    shown: &Path,
    created: &mut Vec<(PathBuf, Token)>,
) -> Result<(), HemoptError> {
    let mut missing = Vec::new();
    let mut p = dir.to_path_buf();
    loop {
        if p.as_os_str().is_empty() {
            p = PathBuf::from(".");
        }
        match std::fs::metadata(&p) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => {
                return Err(refuse(
                    option,
                    shown,
                    format!("{} is not a folder", p.display()),
                ))
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                missing.push(p.clone());
                match p.parent() {
                    Some(q) => p = q.to_path_buf(),
                    None => break,
                }
            }
            Err(e) => return Err(refuse(option, shown, format!("{}: {e}", p.display()))),
        }
    }
    for m in missing.into_iter().rev() {
        match std::fs::create_dir(&m) {
            Ok(()) => {
                let t = cleanup::register(Entry::EmptyDir(m.clone()));
                created.push((m, t));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && m.is_dir() => {}
            Err(e) => {
                return Err(refuse(
                    option,
                    shown,
                    format!("cannot create the folder {}: {e}", m.display()),
                ))
            }
        }
    }
    Ok(())
}

static SERIAL: AtomicU64 = AtomicU64::new(0);

/// Make the staging folder in `parent`.
fn make_staging(
    option: &'static str,
    parent: &Path,
    name: &str,
    shown: &Path,
) -> Result<(PathBuf, Token), HemoptError> {
    for _ in 0..64 {
        let n = SERIAL.fetch_add(1, Ordering::Relaxed);
        let p = parent.join(format!(".{name}.hemopt-staging-{}-{n}", std::process::id()));
        match std::fs::create_dir(&p) {
            Ok(()) => {
                let t = cleanup::register(Entry::Tree(p.clone()));
                return Ok((p, t));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(refuse(
                    option,
                    shown,
                    format!(
                        "cannot create a staging folder in {}: {e}",
                        parent.display()
                    ),
                ))
            }
        }
    }
    Err(refuse(option, shown, "cannot name a staging folder"))
}

fn file_name(option: &'static str, path: &Path) -> Result<String, HemoptError> {
    path.file_name()
        .and_then(|n| n.to_str())
        .filter(|n| !n.is_empty() && *n != "." && *n != "..")
        .map(str::to_string)
        .ok_or_else(|| refuse(option, path, "give a file name (UTF-8)"))
}

fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

impl Stage {
    /// A stage for files `paths` (all in one folder), named by `option`.
    pub fn files(option: &'static str, paths: &[&Path]) -> Result<Stage, HemoptError> {
        let first = paths
            .first()
            .ok_or_else(|| refuse(option, Path::new(""), "no file to write"))?;
        let parent = parent_of(first);
        let mut names = Vec::new();
        for p in paths {
            if parent_of(p) != parent {
                return Err(refuse(option, p, "the files must go into one folder"));
            }
            names.push(file_name(option, p)?);
            check_file_target(option, p, p)?;
        }
        let mut s = Self::open(option, Shape::Files, parent.clone(), None, first, &names[0])?;
        names.sort();
        for n in &names {
            s._locks
                .push(lock::acquire(&parent, n, option, &parent.join(n))?);
        }
        Ok(s)
    }

    /// A stage for the folder of results `dir`, written by `command`; `names` are
    /// the files it may hold (checked now, before any work).
    pub fn folder(
        option: &'static str,
        dir: &Path,
        command: &str,
        names: &[String],
    ) -> Result<Stage, HemoptError> {
        let shape = Shape::Folder {
            dir: dir.to_path_buf(),
            command: command.to_string(),
        };
        let (parent, name, base) = match std::fs::symlink_metadata(dir) {
            Ok(m) if m.file_type().is_dir() => {
                // An existing folder: its real name and parent (`--out .` too).
                use std::os::unix::fs::MetadataExt;
                let abs =
                    std::fs::canonicalize(dir).map_err(|e| refuse(option, dir, e.to_string()))?;
                let name = abs
                    .file_name()
                    .and_then(|n| n.to_str())
                    .map(str::to_string)
                    .ok_or_else(|| refuse(option, dir, "give a folder other than the root"))?;
                for f in names.iter().map(String::as_str).chain([MANIFEST]) {
                    check_file_target(option, &dir.join(f), dir)?;
                }
                let parent = abs.parent().map(Path::to_path_buf).unwrap_or_default();
                // Stage where a rename into the folder works: beside it, or in it
                // when it is a mount point.
                let same_fs = std::fs::metadata(&parent).map(|p| p.dev()).ok() == Some(m.dev());
                let base = (!same_fs).then(|| dir.to_path_buf());
                (parent, name, base)
            }
            Ok(m) => {
                return Err(refuse(
                    option,
                    dir,
                    format!(
                        "{} is {}: give a folder (new or holding earlier results)",
                        dir.display(),
                        kind_of(&m)
                    ),
                ))
            }
            Err(_) => (parent_of(dir), file_name(option, dir)?, None),
        };
        let mut s = Self::open(option, shape, parent.clone(), base, dir, &name)?;
        s._locks.push(lock::acquire(&parent, &name, option, dir)?);
        Ok(s)
    }

    /// Create the missing folders up to `parent` and the staging folder (in
    /// `base`, default `parent`).
    fn open(
        option: &'static str,
        shape: Shape,
        parent: PathBuf,
        base: Option<PathBuf>,
        shown: &Path,
        name: &str,
    ) -> Result<Stage, HemoptError> {
        let mut created = Vec::new();
        let made = ensure_folder(option, &parent, shown, &mut created)
            .and_then(|()| make_staging(option, base.as_deref().unwrap_or(&parent), name, shown));
        match made {
            Ok((staging, staging_token)) => Ok(Stage {
                option,
                shape,
                parent,
                staging,
                staging_token,
                created,
                staged: Vec::new(),
                done: false,
                _locks: Vec::new(),
            }),
            Err(e) => {
                for (p, t) in created.into_iter().rev() {
                    let _ = std::fs::remove_dir(&p);
                    cleanup::forget(t);
                }
                Err(e)
            }
        }
    }

    /// The path a staged file `name` will be published to.
    pub fn destination(&self, name: &str) -> PathBuf {
        match &self.shape {
            Shape::Files => self.parent.join(name),
            Shape::Folder { dir, .. } => dir.join(name),
        }
    }

    /// Create the staged file `name` (new, mode 0666 under the umask).
    pub fn create(&self, name: &str) -> Result<std::fs::File, HemoptError> {
        OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(self.staging.join(name))
            .map_err(|e| write_err(&self.destination(name), e))
    }

    /// Record that the staged file `name` is complete with `bytes` bytes.
    pub fn staged(&mut self, name: &str, bytes: u64) {
        self.staged.retain(|(n, _)| n != name);
        self.staged.push((name.to_string(), bytes));
    }

    /// Stage the file `name` with the contents `bytes`.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), HemoptError> {
        let dest = self.destination(name);
        let mut f = self.create(name)?;
        f.write_all(bytes)
            .and_then(|()| f.sync_all())
            .map_err(|e| write_err(&dest, e))?;
        self.staged(name, bytes.len() as u64);
        Ok(())
    }

    fn manifest(&self, command: &str) -> Vec<u8> {
        let files: Vec<serde_json::Value> = self
            .staged
            .iter()
            .map(|(n, b)| serde_json::json!({"name": n, "bytes": b}))
            .collect();
        let doc = serde_json::json!({
            "hemopt": env!("CARGO_PKG_VERSION"),
            "command": command,
            "complete": true,
            "files": files,
        });
        let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
        text.push('\n');
        text.into_bytes()
    }

    /// Put the staged files in place; see the module doc. Signals wait until
    /// the renames are done.
    pub fn publish(mut self) -> Result<(), HemoptError> {
        // Before taking the registry: writing the manifest registers nothing.
        if let Shape::Folder { command, .. } = &self.shape {
            let bytes = self.manifest(command);
            let dest = self.destination(MANIFEST);
            let mut f = self.create(MANIFEST)?;
            f.write_all(&bytes)
                .and_then(|()| f.sync_all())
                .map_err(|e| write_err(&dest, e))?;
        }
        let mut reg = cleanup::hold();
        let result = self.put_in_place();
        if result.is_ok() {
            self.done = true;
            let _ = std::fs::remove_dir_all(&self.staging);
            reg.forget(self.staging_token);
            for (_, t) in self.created.drain(..) {
                reg.forget(t);
            }
        }
        drop(reg);
        result
    }

    fn put_in_place(&self) -> Result<(), HemoptError> {
        let option = self.option;
        match &self.shape {
            Shape::Files => {
                for (n, _) in &self.staged {
                    let dest = self.parent.join(n);
                    check_file_target(option, &dest, &dest)?;
                    std::fs::rename(self.staging.join(n), &dest)
                        .map_err(|e| write_err(&dest, e))?;
                }
                Ok(())
            }
            Shape::Folder { dir, .. } => {
                match std::fs::symlink_metadata(dir) {
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                        // A new folder: the staging folder, whole, with its manifest.
                        match std::fs::rename(&self.staging, dir) {
                            Ok(()) => return Ok(()),
                            // Someone made the folder meanwhile (e.g. another
                            // command's file into it): publish into it instead.
                            Err(e)
                                if matches!(
                                    e.kind(),
                                    std::io::ErrorKind::DirectoryNotEmpty
                                        | std::io::ErrorKind::AlreadyExists
                                ) && std::fs::symlink_metadata(dir)
                                    .is_ok_and(|m| m.file_type().is_dir()) => {}
                            Err(e) => return Err(write_err(dir, e)),
                        }
                    }
                    Ok(m) if m.file_type().is_dir() => {}
                    Ok(m) => {
                        return Err(refuse(
                            option,
                            dir,
                            format!("{} is {}", dir.display(), kind_of(&m)),
                        ))
                    }
                    Err(e) => return Err(write_err(dir, e)),
                }
                for (n, _) in self.staged.iter().map(|(n, b)| (n.as_str(), b)) {
                    check_file_target(option, &dir.join(n), dir)?;
                }
                check_file_target(option, &dir.join(MANIFEST), dir)?;
                // The earlier set is no longer complete from here on: say so first.
                match std::fs::remove_file(dir.join(MANIFEST)) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => return Err(write_err(&dir.join(MANIFEST), e)),
                }
                for (n, _) in &self.staged {
                    let dest = dir.join(n);
                    std::fs::rename(self.staging.join(n), &dest)
                        .map_err(|e| write_err(&dest, e))?;
                }
                let dest = dir.join(MANIFEST);
                std::fs::rename(self.staging.join(MANIFEST), &dest).map_err(|e| write_err(&dest, e))
            }
        }
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        if self.done {
            return;
        }
        // Not published: take away what this run made. The locks first (their
        // files sit in the folders this run may have created), then the staging
        // folder and the created folders, newest first.
        self._locks.clear();
        let mut reg = cleanup::hold();
        let _ = std::fs::remove_dir_all(&self.staging);
        reg.forget(self.staging_token);
        for (p, t) in self.created.drain(..).rev() {
            let _ = std::fs::remove_dir(&p);
            reg.forget(t);
        }
    }
}
