//! What a destination may be, checked before any work and again just before
//! publishing.
//!
//! A file hemopt is about to write (`--out FILE`, the CSV beside an SVG, each
//! file of a folder of results) is refused with exit status 2, naming the
//! option, when it
//!
//! - is the same file as an input of the run (`--config`, `--data`): by
//!   canonical path, and by device and inode (hard links, links in the path),
//!   whatever `--force` says;
//! - is not a regular file (a symbolic link, dangling or not, a device, a
//!   named pipe, a socket, a folder);
//! - is write-protected: no write permission bit, or not writable by this
//!   user — unless `--force`, and then the new file keeps the earlier mode;
//! - exists and is not hemopt's ([`crate::output::ledger`]) — unless `--force`.
//!
//! A folder hemopt writes into is refused when this user cannot write into it
//! (permissions, a read-only file system), and, unless `--force`, when it is
//! write-protected (no write permission bit).

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use crate::error::HemoptError;
use crate::output::cleanup::{self, Entry, Token};
use crate::output::input::kind;
use crate::output::ledger::Ledger;
use crate::output::policy::Policy;

/// A refusal of `path` given to `option`.
pub fn refuse(option: &'static str, path: &Path, message: impl Into<String>) -> HemoptError {
    HemoptError::Destination {
        option,
        path: path.display().to_string(),
        message: message.into(),
    }
}

/// Whether this user may write `path` (`faccessat` with the effective ids:
/// permissions, ACLs, a read-only file system); `access` adds search.
fn may_write(path: &Path, search: bool) -> Result<(), std::io::Error> {
    use rustix::fs::{Access, AtFlags, CWD};
    let mut a = Access::WRITE_OK;
    if search {
        a |= Access::EXEC_OK;
    }
    rustix::fs::accessat(CWD, path, a, AtFlags::EACCESS).map_err(std::io::Error::from)
}

/// `dest` may be written as a file, for `option`: absent, or a regular file the
/// rules of the module doc allow replacing (with the record `ledger` of its
/// folder). Returns the mode a write-protected file replaced under `--force`
/// keeps.
pub fn check_file(
    policy: &Policy,
    option: &'static str,
    dest: &Path,
    ledger: &Ledger,
) -> Result<Option<u32>, HemoptError> {
    if let Some((input_option, input)) = policy.input_at(dest) {
        return Err(refuse(
            option,
            dest,
            format!(
                "{} is the same file as {} given to {input_option}, an input of this run: give another path",
                dest.display(),
                input.display()
            ),
        ));
    }
    let m = match std::fs::symlink_metadata(dest) {
        Ok(m) => m,
        // Absent; or e.g. "Not a directory": the parents are checked next,
        // with a better message.
        Err(_) => return Ok(None),
    };
    if !m.file_type().is_file() {
        return Err(refuse(
            option,
            dest,
            format!(
                "{} is {}: hemopt writes only new or regular files, never through or over anything else; give another path",
                dest.display(),
                kind(&m)
            ),
        ));
    }
    let mode = m.permissions().mode() & 0o7777;
    let protected = mode & 0o222 == 0 || may_write(dest, false).is_err();
    if protected && !policy.force() {
        return Err(refuse(
            option,
            dest,
            format!(
                "{} is write-protected (mode {mode:04o}{}): give --force to replace it, or another path",
                dest.display(),
                if mode & 0o222 == 0 { "" } else { ", not writable by this user" }
            ),
        ));
    }
    let name = dest
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    if !policy.force() && !ledger.holds(name, &m) {
        return Err(refuse(
            option,
            dest,
            format!(
                "{} exists and hemopt did not write it (or it was changed since): give --force to replace it, or another path",
                dest.display()
            ),
        ));
    }
    Ok(protected.then_some(mode))
}

/// The record of the existing folder `dir`, for `option` writing `shown`: an
/// unreadable record is refused, or ignored under `--force`.
pub fn ledger_of(
    policy: &Policy,
    option: &'static str,
    dir: &Path,
    shown: &Path,
) -> Result<Ledger, HemoptError> {
    match Ledger::read(dir) {
        Ok(l) => Ok(l),
        Err(_) if policy.force() => Ok(Ledger::default()),
        Err(e) => Err(refuse(
            option,
            shown,
            format!("{e}: remove it, or give --force to replace it"),
        )),
    }
}

/// The existing folder `dir` may be written into, for `option` writing `shown`.
pub fn check_folder(
    policy: &Policy,
    option: &'static str,
    dir: &Path,
    shown: &Path,
) -> Result<(), HemoptError> {
    if let Err(e) = may_write(dir, true) {
        return Err(refuse(
            option,
            shown,
            format!("cannot write into the folder {}: {e}", dir.display()),
        ));
    }
    let mode = std::fs::metadata(dir)
        .map(|m| m.permissions().mode() & 0o7777)
        .unwrap_or(0o777);
    if mode & 0o222 == 0 && !policy.force() {
        return Err(refuse(
            option,
            shown,
            format!(
                "the folder {} is write-protected (mode {mode:04o}): give --force to write into it, or another path",
                dir.display()
            ),
        ));
    }
    Ok(())
}

/// The folder `dir` exists as a folder, or is created with its missing parents
/// (each registered for removal in `created`). A regular file or anything else
/// in the way is refused; an existing folder is checked ([`check_folder`]).
pub fn ensure_folder(
    policy: &Policy,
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
    if missing.is_empty() {
        check_folder(policy, option, dir, shown)?;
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
