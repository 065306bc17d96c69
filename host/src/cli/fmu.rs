//! `hemopt fmu`: the configured mount as an FMI 2.0 FMU, Model Exchange and
//! Co-Simulation in one file, written whole or not at all (`docs/fmu.md`).
//!
//! The FMU is a zip of `modelDescription.xml` and `resources/hemopt-mount.txt`
//! (both written by `hemopt_fmu` from the configured values) and the shared
//! library `binaries/linux64/hemopt_mount.so`, which is `libhemopt_fmu.so`
//! (the `hemopt-fmu` crate as a `cdylib`) found so:
//!
//! 1. `--library FILE`, when given;
//! 2. otherwise `libhemopt_fmu.so` beside the running `hemopt`; when `hemopt`
//!    runs from a cargo target folder of hemopt's source (`<source>/target/
//!    <profile>/hemopt`), `cargo build -p hemopt-fmu` for the same profile
//!    first, so the library is there and current.
//!
//! Either way it must be an ELF shared library (not an executable) carrying
//! the layout marker of this build ([`hemopt_fmu::vars::LAYOUT_MARKER`]): one
//! built from other sources is refused, with the command that builds the right
//! one. (The marker is put together here at run time, so that the hemopt
//! executable, which links the same crate, does not carry it.)

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use serde_json::json;

use super::{args, Ctx};
use crate::error::HemoptError;
use crate::output::stdout::{emit, emit_json, note};
use hemopt_fmu::describe::{model_description, MODEL_IDENTIFIER};
use hemopt_fmu::values::{resource_body, resource_text, Values, RESOURCE_FILE};
use hemopt_fmu::vars::{layout_hex, LAYOUT_MARKER_PREFIX, N_VARS};

/// The shared library's file name as cargo builds it.
pub const LIBRARY_FILE: &str = "libhemopt_fmu.so";
/// The command that builds it, as messages give it.
const BUILD_COMMAND: &str = "cargo build --release -p hemopt-fmu";

/// `hemopt fmu`.
#[derive(Debug, Args)]
pub struct FmuArgs {
    /// The FMU to write (a `.fmu` file).
    #[arg(
        long,
        default_value = "hemopt-out/mount.fmu",
        allow_hyphen_values = true
    )]
    pub out: PathBuf,
    /// The shared library to pack (`libhemopt_fmu.so` of `cargo build --release
    /// -p hemopt-fmu`); by default the one beside the hemopt executable.
    #[arg(long, value_name = "FILE", allow_hyphen_values = true)]
    pub library: Option<PathBuf>,
}

/// The FMI 2.0 platform folder of the machine hemopt runs on, whose library it
/// packs.
fn platform() -> Result<&'static str, HemoptError> {
    if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        Ok("linux64")
    } else {
        Err(args::input(
            "fmu",
            "hemopt builds FMUs on x86_64 Linux (FMI platform linux64) only: run it there",
        ))
    }
}

/// Run `hemopt fmu`.
pub fn run(ctx: &Ctx, a: &FmuArgs) -> Result<(), HemoptError> {
    if a.out.extension().and_then(|e| e.to_str()) != Some("fmu") {
        return Err(args::input(
            "--out",
            format!(
                "{} does not end in .fmu: give the FMU's file name, e.g. mount.fmu",
                a.out.display()
            ),
        ));
    }
    let platform = platform()?;
    let values = Values::with_default_solver(ctx.cfg.hem.params()?);
    // The destination is checked and locked before the library is looked for
    // (and perhaps built).
    let mut stage = ctx.outputs.files("--out", &[&a.out])?;
    let (library, bytes) = library(a.library.as_deref(), crate::progress::wanted(ctx.json))?;
    let body = resource_body(&values);
    let guid = format!(
        "{{{}}}",
        uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, body.as_bytes())
    );
    let xml = model_description(
        &values,
        &guid,
        &format!("hemopt {}", env!("CARGO_PKG_VERSION")),
    );
    let zip = pack(platform, &xml, &resource_text(&values, &guid), &bytes).map_err(|e| {
        HemoptError::Output {
            path: a.out.display().to_string(),
            message: format!("packing the FMU: {e}"),
        }
    })?;
    stage.write(&args::file_name(&a.out), &zip)?;
    stage.publish()?;
    if ctx.json {
        emit_json(&json!({
            "fmu": a.out.display().to_string(),
            "fmi_version": "2.0",
            "interfaces": ["ModelExchange", "CoSimulation"],
            "model_identifier": MODEL_IDENTIFIER,
            "platform": platform,
            "guid": guid,
            "variables": N_VARS,
            "library": library.display().to_string(),
            "bytes": zip.len(),
        }))
    } else {
        emit(&format!(
            "wrote {}: FMI 2.0, Model Exchange and Co-Simulation, for {platform}; {N_VARS} variables, GUID {guid}\n  library {} ({:.1} MB); docs/fmu.md tells how to use it\n",
            a.out.display(),
            library.display(),
            bytes.len() as f64 / 1e6
        ))
    }
}

/// The FMU as zip bytes: its folders, the description, the library, the
/// resources; deflated, every entry dated 1980-01-01 so that the same inputs
/// give the same bytes.
fn pack(
    platform: &str,
    xml: &str,
    resource: &str,
    library: &[u8],
) -> zip::result::ZipResult<Vec<u8>> {
    use zip::write::SimpleFileOptions;
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    z.start_file("modelDescription.xml", opts)?;
    z.write_all(xml.as_bytes())?;
    for dir in ["binaries/", &format!("binaries/{platform}/"), "resources/"] {
        z.add_directory(dir, opts.unix_permissions(0o755))?;
    }
    z.start_file(
        format!("binaries/{platform}/{MODEL_IDENTIFIER}.so"),
        opts.unix_permissions(0o755),
    )?;
    z.write_all(library)?;
    z.start_file(format!("resources/{RESOURCE_FILE}"), opts)?;
    z.write_all(resource.as_bytes())?;
    Ok(z.finish()?.into_inner())
}

/// The library to pack and its bytes (see the module doc).
/// `chatty`: say so, and let cargo tell its progress, on standard error (a
/// terminal, not under `--json`); otherwise cargo speaks only of errors.
fn library(given: Option<&Path>, chatty: bool) -> Result<(PathBuf, Vec<u8>), HemoptError> {
    if let Some(p) = given {
        return checked("--library", p);
    }
    let exe = std::env::current_exe().map_err(|e| {
        args::input(
            "--library",
            format!("cannot tell where hemopt runs from ({e}): give --library FILE"),
        )
    })?;
    let dir = exe.parent().map(Path::to_path_buf).unwrap_or_default();
    let beside = dir.join(LIBRARY_FILE);
    if let Some((source, target, profile)) = cargo_target(&dir) {
        build(&source, &target, &profile, beside.is_file(), chatty)?;
    }
    if beside.is_file() {
        checked("--library", &beside)
    } else {
        Err(args::input(
            "--library",
            format!(
                "no {LIBRARY_FILE} beside hemopt ({}): build it with `{BUILD_COMMAND}` in hemopt's source and give --library <source>/target/release/{LIBRARY_FILE}, or copy it beside hemopt",
                dir.display()
            ),
        ))
    }
}

/// `<source>`, `<source>/target` and the profile's folder name when `dir` is
/// `<source>/target/<profile>` of hemopt's source (a workspace with `fmu/`).
fn cargo_target(dir: &Path) -> Option<(PathBuf, PathBuf, String)> {
    let profile = dir.file_name()?.to_str()?.to_string();
    let target = dir.parent()?;
    let source = target.parent()?;
    let manifest = std::fs::read_to_string(source.join("fmu/Cargo.toml")).ok()?;
    let workspace = std::fs::read_to_string(source.join("Cargo.toml")).ok()?;
    (manifest.contains("name = \"hemopt-fmu\"") && workspace.contains("[workspace]"))
        .then(|| (source.to_path_buf(), target.to_path_buf(), profile))
}

/// `cargo build -p hemopt-fmu` for `profile` in `source`, its output on
/// standard error. Without cargo, a library already there is taken as it is.
fn build(
    source: &Path,
    target: &Path,
    profile: &str,
    present: bool,
    chatty: bool,
) -> Result<(), HemoptError> {
    let mut cmd = std::process::Command::new(std::env::var_os("CARGO").unwrap_or("cargo".into()));
    cmd.args(["build", "-p", "hemopt-fmu"]);
    if !chatty {
        cmd.arg("--quiet");
    }
    match profile {
        "debug" => {}
        "release" => {
            cmd.arg("--release");
        }
        other => {
            cmd.args(["--profile", other]);
        }
    }
    let shown = format!(
        "cargo build -p hemopt-fmu{}",
        match profile {
            "debug" => String::new(),
            "release" => " --release".into(),
            other => format!(" --profile {other}"),
        }
    );
    note(&format!(
        "the FMU's library: {shown} (in {})",
        source.display()
    ));
    cmd.current_dir(source)
        .env("CARGO_TARGET_DIR", target)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::from(std::io::stderr()));
    match cmd.status() {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(args::input(
            "--library",
            format!("`{shown}` in {} failed ({s}): fix the build, or give --library FILE", source.display()),
        )),
        Err(_) if present => Ok(()),
        Err(e) => Err(args::input(
            "--library",
            format!("cannot run cargo ({e}) to build the FMU's library: run `{shown}` in {}, or give --library FILE", source.display()),
        )),
    }
}

/// The marker a library of this build carries.
fn marker() -> Vec<u8> {
    let mut m = LAYOUT_MARKER_PREFIX.to_vec();
    m.extend_from_slice(layout_hex().as_bytes());
    m
}

/// Whether `b` is a 64-bit little-endian ELF shared object: type `ET_DYN`
/// and no program interpreter (`PT_INTERP`), which every executable, even a
/// position-independent one, has.
fn is_shared_library(b: &[u8]) -> bool {
    let u16_at = |o: usize| b.get(o..o + 2).map(|s| u16::from_le_bytes([s[0], s[1]]));
    let u32_at = |o: usize| {
        b.get(o..o + 4)
            .map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    };
    let u64_at = |o: usize| {
        b.get(o..o + 8).map(|s| {
            let mut a = [0u8; 8];
            a.copy_from_slice(s);
            u64::from_le_bytes(a)
        })
    };
    // e_ident: magic, ELFCLASS64, ELFDATA2LSB
    if !b.starts_with(b"\x7fELF\x02\x01") || u16_at(16) != Some(3) {
        return false;
    }
    let (Some(phoff), Some(size), Some(count)) = (u64_at(32), u16_at(54), u16_at(56)) else {
        return false;
    };
    let Ok(phoff) = usize::try_from(phoff) else {
        return false;
    };
    (0..usize::from(count))
        .all(|i| u32_at(phoff + i * usize::from(size)).is_some_and(|p_type| p_type != 3))
}

/// The bytes of the library at `p`, refused unless it is a shared library
/// carrying this build's layout marker.
fn checked(option: &str, p: &Path) -> Result<(PathBuf, Vec<u8>), HemoptError> {
    let bytes = std::fs::read(p)
        .map_err(|e| args::input(option, format!("cannot read {}: {e}", p.display())))?;
    if !is_shared_library(&bytes) {
        return Err(args::input(
            option,
            format!(
                "{} is not a shared library (64-bit ELF, no interpreter): give {LIBRARY_FILE}",
                p.display()
            ),
        ));
    }
    if !contains(&bytes, &marker()) {
        return Err(args::input(
            option,
            format!(
                "{} is not the FMU library of this hemopt (built from other sources, or another library): rebuild it with `{BUILD_COMMAND}`",
                p.display()
            ),
        ));
    }
    Ok((p.to_path_buf(), bytes))
}

/// Whether `needle` occurs in `hay`.
fn contains(hay: &[u8], needle: &[u8]) -> bool {
    let Some((&first, rest)) = needle.split_first() else {
        return true;
    };
    hay.iter()
        .enumerate()
        .any(|(i, &b)| b == first && hay.get(i + 1..i + needle.len()).is_some_and(|w| w == rest))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_marker_is_found_where_it_is() {
        let m = marker();
        assert_eq!(m, hemopt_fmu::vars::LAYOUT_MARKER);
        let mut hay = b"\x7fELF..........".to_vec();
        assert!(!contains(&hay, &m));
        hay.extend_from_slice(&m[..20]);
        hay.extend_from_slice(b"xx");
        hay.extend_from_slice(&m);
        assert!(contains(&hay, &m));
        assert!(!contains(&hay[..hay.len() - 1], &m));
    }

    /// An ELF header of type `ET_DYN` with one program header of `p_type`.
    fn elf(p_type: u32) -> Vec<u8> {
        let mut b = vec![0u8; 64 + 56];
        b[..6].copy_from_slice(b"\x7fELF\x02\x01");
        b[16] = 3;
        b[32] = 64; // e_phoff
        b[54] = 56; // e_phentsize
        b[56] = 1; // e_phnum
        b[64..68].copy_from_slice(&p_type.to_le_bytes());
        b
    }

    #[test]
    fn executables_are_told_from_shared_libraries() {
        assert!(is_shared_library(&elf(1)), "PT_LOAD only");
        assert!(!is_shared_library(&elf(3)), "PT_INTERP: an executable");
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        assert!(!is_shared_library(&exe), "this test binary");
        assert!(!is_shared_library(b"\x7fELF"));
    }

    #[test]
    fn a_library_without_the_marker_is_refused() {
        let dir = std::env::temp_dir().join(format!("hemopt-fmu-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let lib = dir.join(LIBRARY_FILE);
        std::fs::write(&lib, elf(1)).unwrap();
        let e = checked("--library", &lib).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains(BUILD_COMMAND), "{e}");
        std::fs::write(&lib, b"not a library").unwrap();
        assert!(checked("--library", &lib)
            .unwrap_err()
            .to_string()
            .contains("ELF"));
        let mut good = elf(1);
        good.extend_from_slice(&marker());
        std::fs::write(&lib, &good).unwrap();
        assert!(checked("--library", &lib).is_ok());
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn the_fmu_holds_its_four_parts() {
        let values = Values::with_default_solver(
            hemopt_core::hem::HemParams::new(hemopt_core::hem::HemRaw::baseline()).unwrap(),
        );
        let zip = pack(
            "linux64",
            "<xml/>",
            &resource_text(&values, "{g}"),
            b"\x7fELF",
        )
        .unwrap();
        let again = pack(
            "linux64",
            "<xml/>",
            &resource_text(&values, "{g}"),
            b"\x7fELF",
        )
        .unwrap();
        assert_eq!(zip, again, "the same inputs, the same bytes");
        let mut z = zip::ZipArchive::new(std::io::Cursor::new(zip)).unwrap();
        let names: Vec<String> = z.file_names().map(|n| n.unwrap().to_string()).collect();
        for n in [
            "modelDescription.xml",
            "binaries/linux64/hemopt_mount.so",
            "resources/hemopt-mount.txt",
        ] {
            assert!(names.iter().any(|m| m == n), "{n} in {names:?}");
        }
        let mut text = String::new();
        std::io::Read::read_to_string(
            &mut z.by_name("resources/hemopt-mount.txt").unwrap(),
            &mut text,
        )
        .unwrap();
        assert_eq!(
            hemopt_fmu::values::parse_resource(&text).unwrap().values,
            values
        );
    }
}
