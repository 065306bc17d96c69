//! Outputs published whole or not at all.
//!
//! A [`Stage`] is made before any work, through the run's
//! [`Policy`], from the paths a command will write:
//!
//! 1. every destination is checked ([`crate::output::target`]): never an input
//!    of the run, never over anything but a regular file, never a file hemopt
//!    did not write or a write-protected one without `--force`, never into a
//!    folder this user cannot write. Refusals are exit status 2 and name the
//!    option (`--out`);
//! 2. folders missing above the destination are created (and removed again if
//!    the run fails or is interrupted);
//! 3. the lock of each destination is taken ([`crate::output::lock`]);
//! 4. what gone runs left in that folder is taken away ([`crate::output::recover`]);
//! 5. a staging folder `.<name>.hemopt-staging-<pid>-<start>-<n>` is made in
//!    the destination's parent (same file system, so publishing is a rename).
//!
//! The command then writes its files into the staging folder. [`Stage::publish`]
//! checks every destination again (something may have appeared meanwhile),
//! writes the folder's record of the files hemopt wrote
//! ([`crate::output::ledger`]) and puts the files in place, holding off the
//! signals for the few renames:
//!
//! - **files** (`simulate`'s CSV, `dynstiff`'s SVG and CSV): the record, then
//!   each staged file renamed onto its destination, replacing an earlier file
//!   atomically;
//! - **a folder of results** (`reproduce`, `study …`, `fit`): a new folder is
//!   the staging folder renamed into place, whole, with its `manifest.json` and
//!   record; into an existing folder the record comes first, then the earlier
//!   `manifest.json` is removed, the files are renamed in, and the new
//!   `manifest.json`, listing the complete set, is written last. A folder whose
//!   `manifest.json` is present holds the complete set it lists; other files in
//!   it are not part of that set.
//!
//! A run that fails or is interrupted before publishing removes its staging
//! folder, the folders it created and its locks: earlier outputs stay as they
//! were and nothing new is left. Files are created with the usual mode under
//! the user's umask (0666 and 0777 before the umask, as `touch` and `mkdir`);
//! a write-protected file replaced under `--force` keeps its mode.

use std::fs::OpenOptions;
use std::io::Write;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::HemoptError;
use crate::output::cleanup::{self, Entry, Token};
use crate::output::input::kind;
use crate::output::ledger::{self, Ledger, Record};
use crate::output::lock::{self, Lock};
use crate::output::policy::Policy;
use crate::output::recover;
use crate::output::target::{self, refuse};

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
    policy: Policy,
    shape: Shape,
    /// The folder the outputs go into (for files) or beside (for a folder).
    parent: PathBuf,
    /// The staging folder and its registration, once made.
    staging: Option<(PathBuf, Token)>,
    /// Folders this run created, outermost first.
    created: Vec<(PathBuf, Token)>,
    /// Staged files: name and size.
    staged: Vec<(String, u64)>,
    /// The run's estimated and measured work, for the manifest.
    work: Option<crate::cpu_time::WorkFigures>,
    done: bool,
    /// The locks of the destinations, released last on success and first on
    /// failure.
    locks: Vec<Lock>,
}

fn write_err(path: &Path, e: impl std::fmt::Display) -> HemoptError {
    HemoptError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

static SERIAL: AtomicU64 = AtomicU64::new(0);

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

fn is_dir(p: &Path) -> bool {
    std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_dir())
}

impl Stage {
    fn new(policy: &Policy, option: &'static str, shape: Shape, parent: PathBuf) -> Stage {
        Stage {
            option,
            policy: policy.clone(),
            shape,
            parent,
            staging: None,
            created: Vec::new(),
            staged: Vec::new(),
            work: None,
            done: false,
            locks: Vec::new(),
        }
    }

    /// A stage for files `paths` (all in one folder), named by `option`.
    pub fn files(
        policy: &Policy,
        option: &'static str,
        paths: &[&Path],
    ) -> Result<Stage, HemoptError> {
        let first = paths
            .first()
            .ok_or_else(|| refuse(option, Path::new(""), "no file to write"))?;
        let parent = parent_of(first);
        let ledger = if is_dir(&parent) {
            target::ledger_of(policy, option, &parent, first)?
        } else {
            Ledger::default()
        };
        let mut names = Vec::new();
        for p in paths {
            if parent_of(p) != parent {
                return Err(refuse(option, p, "the files must go into one folder"));
            }
            names.push(file_name(option, p)?);
            target::check_file(policy, option, p, &ledger)?;
        }
        let mut s = Stage::new(policy, option, Shape::Files, parent.clone());
        target::ensure_folder(policy, option, &parent, first, &mut s.created)?;
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        for n in &sorted {
            s.locks
                .push(lock::acquire(&parent, n, option, &parent.join(n))?);
        }
        let ours: Vec<&str> = sorted.iter().map(String::as_str).collect();
        recover::sweep(&parent, &ours);
        s.make_staging(&parent, &names[0], first)?;
        Ok(s)
    }

    /// A stage for the folder of results `dir`, written by `command`; `names` are
    /// the files it may hold (checked now, before any work).
    pub fn folder(
        policy: &Policy,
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
                target::check_folder(policy, option, dir, dir)?;
                let ledger = target::ledger_of(policy, option, dir, dir)?;
                for f in names.iter().map(String::as_str).chain([MANIFEST]) {
                    target::check_file(policy, option, &dir.join(f), &ledger)?;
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
                        kind(&m)
                    ),
                ))
            }
            Err(_) => (parent_of(dir), file_name(option, dir)?, None),
        };
        let mut s = Stage::new(policy, option, shape, parent.clone());
        target::ensure_folder(policy, option, &parent, dir, &mut s.created)?;
        s.locks.push(lock::acquire(&parent, &name, option, dir)?);
        recover::sweep(&parent, &[&name]);
        if let Some(b) = &base {
            recover::sweep(b, &[&name]);
        }
        s.make_staging(base.as_deref().unwrap_or(&parent), &name, dir)?;
        Ok(s)
    }

    /// Make the staging folder in `base`, named after the output `name`.
    fn make_staging(&mut self, base: &Path, name: &str, shown: &Path) -> Result<(), HemoptError> {
        for _ in 0..64 {
            let n = SERIAL.fetch_add(1, Ordering::Relaxed);
            let p = base.join(recover::staging_name(name, n));
            match std::fs::create_dir(&p) {
                Ok(()) => {
                    let t = cleanup::register(Entry::Tree(p.clone()));
                    self.staging = Some((p, t));
                    return Ok(());
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(refuse(
                        self.option,
                        shown,
                        format!("cannot create a staging folder in {}: {e}", base.display()),
                    ))
                }
            }
        }
        Err(refuse(self.option, shown, "cannot name a staging folder"))
    }

    fn staging(&self) -> &Path {
        self.staging.as_ref().map_or(Path::new(""), |(p, _)| p)
    }

    /// The path a staged file `name` will be published to.
    pub fn destination(&self, name: &str) -> PathBuf {
        self.target_dir().join(name)
    }

    /// The folder the files go into.
    fn target_dir(&self) -> PathBuf {
        match &self.shape {
            Shape::Files => self.parent.clone(),
            Shape::Folder { dir, .. } => dir.clone(),
        }
    }

    /// Create the staged file `name` (new, mode 0666 under the umask).
    pub fn create(&self, name: &str) -> Result<std::fs::File, HemoptError> {
        OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(self.staging().join(name))
            .map_err(|e| write_err(&self.destination(name), e))
    }

    /// Record that the staged file `name` is complete with `bytes` bytes.
    pub fn staged(&mut self, name: &str, bytes: u64) {
        self.staged.retain(|(n, _)| n != name);
        self.staged.push((name.to_string(), bytes));
    }

    /// Record the run's estimated and measured work in the manifest (a folder's).
    pub fn record_work(&mut self, work: crate::cpu_time::WorkFigures) {
        self.work = Some(work);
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
        let mut doc = serde_json::json!({
            "hemopt": env!("CARGO_PKG_VERSION"),
            "command": command,
            "complete": true,
            "files": files,
        });
        if let (Some(w), Some(o)) = (&self.work, doc.as_object_mut()) {
            o.insert("work".into(), serde_json::json!(w));
        }
        let mut text = serde_json::to_string_pretty(&doc).unwrap_or_default();
        text.push('\n');
        text.into_bytes()
    }

    /// The names published: the staged files, and the manifest of a folder.
    fn published(&self) -> Vec<String> {
        let mut names: Vec<String> = self.staged.iter().map(|(n, _)| n.clone()).collect();
        if matches!(self.shape, Shape::Folder { .. }) {
            names.push(MANIFEST.into());
        }
        names
    }

    /// Check every destination in the folder `into` again (it exists: its
    /// record is read; else nothing is there to check), give a write-protected
    /// file replaced under `--force` its mode, and stage the folder's record.
    fn prepare(&self, into: &Path) -> Result<(), HemoptError> {
        let old = if is_dir(into) {
            target::ledger_of(&self.policy, self.option, into, into)?
        } else {
            Ledger::default()
        };
        let mut records = Vec::new();
        for n in self.published() {
            let staged = self.staging().join(&n);
            if let Some(mode) = target::check_file(&self.policy, self.option, &into.join(&n), &old)?
            {
                std::fs::set_permissions(&staged, std::fs::Permissions::from_mode(mode))
                    .map_err(|e| write_err(&into.join(&n), e))?;
            }
            let m = std::fs::metadata(&staged).map_err(|e| write_err(&into.join(&n), e))?;
            records.push(Record::of(&n, &m));
        }
        let name = ledger::name_in(into);
        let _ = std::fs::remove_file(self.staging().join(&name));
        let bytes = old.updated(into, &records);
        let mut f = self.create(&name)?;
        f.write_all(&bytes)
            .and_then(|()| f.sync_all())
            .map_err(|e| write_err(&into.join(&name), e))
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
        let into = self.target_dir();
        // One update of a folder's record at a time.
        let _held = if is_dir(&into) {
            ledger::hold_folder(&into).map_err(|e| write_err(&into, e))?
        } else {
            None
        };
        self.prepare(&into)?;
        let mut reg = cleanup::hold();
        let result = self.put_in_place();
        if result.is_ok() {
            self.done = true;
            if let Some((p, t)) = self.staging.take() {
                let _ = std::fs::remove_dir_all(&p);
                reg.forget(t);
            }
            for (_, t) in self.created.drain(..) {
                reg.forget(t);
            }
        }
        drop(reg);
        result
    }

    fn rename_in(&self, name: &str, into: &Path) -> Result<(), HemoptError> {
        let dest = into.join(name);
        std::fs::rename(self.staging().join(name), &dest).map_err(|e| write_err(&dest, e))
    }

    fn put_in_place(&self) -> Result<(), HemoptError> {
        let option = self.option;
        let Shape::Folder { dir, .. } = &self.shape else {
            self.rename_in(&ledger::name_in(&self.parent), &self.parent)?;
            for (n, _) in &self.staged {
                self.rename_in(n, &self.parent)?;
            }
            return Ok(());
        };
        match std::fs::symlink_metadata(dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                // A new folder: the staging folder, whole, with its manifest.
                match std::fs::rename(self.staging(), dir) {
                    Ok(()) => return Ok(()),
                    // Someone made the folder meanwhile (e.g. another
                    // command's file into it): publish into it instead.
                    Err(e)
                        if matches!(
                            e.kind(),
                            std::io::ErrorKind::DirectoryNotEmpty
                                | std::io::ErrorKind::AlreadyExists
                        ) && is_dir(dir) =>
                    {
                        self.prepare(dir)?;
                    }
                    Err(e) => return Err(write_err(dir, e)),
                }
            }
            Ok(m) if m.file_type().is_dir() => {}
            Ok(m) => {
                return Err(refuse(
                    option,
                    dir,
                    format!("{} is {}", dir.display(), kind(&m)),
                ))
            }
            Err(e) => return Err(write_err(dir, e)),
        }
        self.rename_in(&ledger::name_in(dir), dir)?;
        // The earlier set is no longer complete from here on: say so first.
        match std::fs::remove_file(dir.join(MANIFEST)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(write_err(&dir.join(MANIFEST), e)),
        }
        for (n, _) in &self.staged {
            self.rename_in(n, dir)?;
        }
        self.rename_in(MANIFEST, dir)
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
        self.locks.clear();
        let mut reg = cleanup::hold();
        if let Some((p, t)) = self.staging.take() {
            let _ = std::fs::remove_dir_all(&p);
            reg.forget(t);
        }
        for (p, t) in self.created.drain(..).rev() {
            let _ = std::fs::remove_dir(&p);
            reg.forget(t);
        }
    }
}
