//! Files hemopt reads (`--config`, `--data`, its own records): only regular
//! files of bounded size.
//!
//! A path is looked at before it is opened, so a device or a named pipe is
//! never opened at all (opening a FIFO waits for a writer; reading `/dev/zero`
//! never ends); it is opened without blocking and looked at again through the
//! open file, so a path swapped meanwhile is caught too; and at most the bound
//! plus one byte is read, so a file that grows while it is read is refused
//! rather than read for ever. Each refusal names the option.

use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use crate::error::HemoptError;

/// The largest configuration file read (`--config`): 1 MiB, a hundred times
/// the largest configuration hemopt knows.
pub const CONFIG_MAX_BYTES: u64 = 1 << 20;

/// The largest file of measured data read (`fit --data`): 64 MiB, about a
/// million rows.
pub const DATA_MAX_BYTES: u64 = 64 << 20;

fn refuse(option: &str, message: String) -> HemoptError {
    HemoptError::Input {
        field: option.into(),
        message,
    }
}

/// A size in words: `2.5 MiB`, `812 bytes`.
fn size(bytes: u64) -> String {
    const KIB: f64 = 1024.0;
    let b = bytes as f64;
    if b < KIB {
        format!("{bytes} bytes")
    } else if b < KIB * KIB {
        format!("{:.1} KiB", b / KIB)
    } else if b < KIB * KIB * KIB {
        format!("{:.1} MiB", b / (KIB * KIB))
    } else {
        format!("{:.1} GiB", b / (KIB * KIB * KIB))
    }
}

/// What a path that is not a regular file is, in words.
pub fn kind(m: &std::fs::Metadata) -> &'static str {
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

fn check(option: &str, path: &Path, m: &std::fs::Metadata, max: u64) -> Result<(), HemoptError> {
    let shown = path.display();
    if !m.is_file() {
        return Err(refuse(
            option,
            format!("{shown} is not a regular file ({}): give a file", kind(m)),
        ));
    }
    if m.len() > max {
        return Err(refuse(
            option,
            format!("{shown} is {}: allowed up to {}", size(m.len()), size(max)),
        ));
    }
    Ok(())
}

/// The bytes of the regular file `path` (a symbolic link to one is followed),
/// at most `max` bytes; see the module doc. `option` names the path in the
/// refusal (exit status 2).
pub fn read_bounded(option: &str, path: &Path, max: u64) -> Result<Vec<u8>, HemoptError> {
    let shown = path.display();
    let cannot = |e: std::io::Error| refuse(option, format!("cannot read {shown}: {e}"));
    check(option, path, &std::fs::metadata(path).map_err(cannot)?, max)?;
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
        .map_err(cannot)?;
    check(option, path, &file.metadata().map_err(cannot)?, max)?;
    let mut bytes = Vec::new();
    file.take(max + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > max {
        return Err(refuse(
            option,
            format!("{shown} grew beyond {} while it was read", size(max)),
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_file_within_the_bound_is_read_and_others_are_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.toml");
        std::fs::write(&p, "[hem]\n").unwrap();
        assert_eq!(read_bounded("--config", &p, 6).unwrap(), b"[hem]\n");
        let e = read_bounded("--config", &p, 5).unwrap_err().to_string();
        assert!(
            e.starts_with("--config: ") && e.contains("allowed up to 5 bytes"),
            "{e}"
        );
        let e = read_bounded("--config", Path::new("/dev/zero"), 1 << 20)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/dev/zero is not a regular file (a character device)"),
            "{e}"
        );
        let e = read_bounded("--data", dir.path(), 1 << 20)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("--data: ") && e.contains("(a folder)"), "{e}");
    }

    #[test]
    fn sizes_read_as_a_person_writes_them() {
        assert_eq!(size(812), "812 bytes");
        assert_eq!(size(1 << 20), "1.0 MiB");
        assert_eq!(size(5 << 30), "5.0 GiB");
    }
}
