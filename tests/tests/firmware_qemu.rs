//! The firmware under QEMU against the host.
//!
//! Builds `hemopt-firmware-sim` for `thumbv7em-none-eabihf` (release, fat LTO, one
//! codegen unit, into `target/firmware`), runs its programs under
//! `qemu-system-arm -machine mps2-an386 -icount shift=0` and checks:
//!
//! - the inputs the firmware prints equal the host's (bit for bit in `f32`);
//! - the mount loop's objectives lie within [`OBJECTIVE_REL_TOL`] of the host's
//!   `f64` adaptive reference (Rosenbrock 2(3), rtol 1e-7), its decimated force
//!   series within [`SERIES_REL_RMS_TOL`], and both equal the host's `f32` run of
//!   the same ECU path bit for bit;
//! - on-board tuning equals the host's `f32` run of the same DTS bit for bit, and
//!   its best design is within [`TUNING_REL_TOL`] of the host `f64` run's best,
//!   both judged by the `f64` reference;
//! - the valve controller on board writes the host's commands over the same
//!   drive-away trace, the host's `f32` and `f64` controllers alike, at the
//!   periods where the trace crosses the switching band's edges; in lock step
//!   with model No. 3 on the switchable mount as the host's plant (`switch-loop`,
//!   over named pipes and semihosting), its commands and the plant's forces equal
//!   the host-only loop's bit for bit; in lock step with model No. 1 on
//!   switchable mounts through a short drive-away (`full_loop`), its commands
//!   equal the host's `f32` controller's in every period and the seat's
//!   acceleration equals the host-only loop's bit for bit;
//! - every budget of `firmware-sim/budgets.toml`.
//!
//! A missing QEMU or thumb target is installed (`apt-get`, `rustup`); if that fails
//! the tests fail and say what is missing.

// A test file: its helpers fail by panicking, with a message that says what.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

mod common;
#[path = "firmware_qemu/full_loop.rs"]
mod full_loop;

use common::reference_config;
use hemopt::config::Config;
use hemopt::models;
use hemopt::scenario::Scenario;
use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{DesignRatios, HemRaw, HEM_VALUE_NAMES};
use hemopt_core::objective::Window;
use hemopt_core::single::{SINGLE_STATES, SINGLE_STATE_NAMES};
use hemopt_firmware_sim::{setup, switching, tuning};

/// Relative tolerance of a mount-loop objective against the f64 adaptive
/// reference. Measured: below 6e-5 over the design box and both forcings studied
/// (f32 ECU path at 20 µs, docs/embedded.md); 1e-3 leaves room for a changed
/// forcing while catching any error of the embedded path.
const OBJECTIVE_REL_TOL: f64 = 1e-3;
/// Relative rms error of the decimated force series against the reference
/// (measured: below 4e-4, the f32 rounding floor of the output force).
const SERIES_REL_RMS_TOL: f64 = 3e-3;
/// The f32 on-board tuning's best design, judged by the f64 reference, against
/// the f64 run's best: relative excess allowed. The two searches see values that
/// differ by ~1e-4 and may branch differently (measured: the same path, best
/// within 1e-7).
const TUNING_REL_TOL: f64 = 0.01;

const TARGET: &str = "thumbv7em-none-eabihf";

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(".."))
}

fn ensure_tools() {
    let qemu_ok = Command::new("qemu-system-arm")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !qemu_ok {
        let _ = Command::new("apt-get").args(["update", "-q"]).status();
        let st = Command::new("apt-get")
            .args([
                "install",
                "-y",
                "--no-install-recommends",
                "qemu-system-arm",
            ])
            .status();
        assert!(
            st.map(|s| s.success()).unwrap_or(false),
            "qemu-system-arm is missing and `apt-get install qemu-system-arm` failed"
        );
    }
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).contains(TARGET))
        .unwrap_or(false);
    if !installed {
        let st = Command::new("rustup")
            .args(["target", "add", TARGET])
            .status();
        assert!(
            st.map(|s| s.success()).unwrap_or(false),
            "the Rust target {TARGET} is missing and `rustup target add {TARGET}` failed"
        );
    }
}

/// Build every firmware program; returns the directory of the ELF files.
fn build() -> PathBuf {
    let root = workspace();
    let target_dir = root.join("target").join("firmware");
    let mut cmd = Command::new(env!("CARGO"));
    cmd.current_dir(&root)
        .args([
            "build",
            "--release",
            "-p",
            "hemopt-firmware-sim",
            "--target",
            TARGET,
        ])
        .env("CARGO_TARGET_DIR", &target_dir)
        .env("CARGO_PROFILE_RELEASE_LTO", "fat")
        .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "1")
        // The thumb target's linker arguments come from .cargo/config.toml; flags
        // of the outer build would replace them.
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env_remove("CARGO_BUILD_TARGET");
    let out = cmd.output().expect("cannot run cargo");
    assert!(
        out.status.success(),
        "firmware build failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    target_dir.join(TARGET).join("release")
}

/// One program's output lines as `key → value`.
#[derive(Debug, Clone)]
struct Run {
    lines: HashMap<String, String>,
}

impl Run {
    fn get(&self, key: &str) -> &str {
        self.lines
            .get(key)
            .unwrap_or_else(|| panic!("the firmware printed no `{key}=` line"))
    }
    fn int(&self, key: &str) -> u64 {
        self.get(key)
            .parse()
            .unwrap_or_else(|_| panic!("`{key}` is not an integer"))
    }
    /// The exact `f32` values of a `<decimal>/0x<bits>` list.
    fn reals(&self, key: &str) -> Vec<f32> {
        self.get(key).split_whitespace().map(parse_real).collect()
    }
    fn real(&self, key: &str) -> f32 {
        let v = self.reals(key);
        assert_eq!(v.len(), 1, "`{key}` holds {} values", v.len());
        v[0]
    }
}

fn parse_real(item: &str) -> f32 {
    let hex = item
        .rsplit_once("/0x")
        .map(|(_, h)| h)
        .unwrap_or_else(|| panic!("`{item}` has no /0x bits"));
    f32::from_bits(u32::from_str_radix(hex, 16).expect("hex bits"))
}

fn run(elf: &Path) -> Run {
    parse_run(
        elf,
        run_qemu(elf).output().expect("cannot run qemu-system-arm"),
    )
}

/// QEMU on `elf`, under a two-minute timeout, ready to run.
fn run_qemu(elf: &Path) -> Command {
    let mut cmd = Command::new("timeout");
    cmd.arg("120")
        .arg("qemu-system-arm")
        .args(["-machine", "mps2-an386", "-cpu", "cortex-m4", "-nographic"])
        .args(["-semihosting-config", "enable=on,target=native"])
        .args(["-icount", "shift=0", "-kernel"])
        .arg(elf);
    cmd
}

/// A finished program's output lines, its exit status and `status=ok` checked.
fn parse_run(elf: &Path, out: std::process::Output) -> Run {
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{} exited with {:?}:\n{text}\n{}",
        elf.display(),
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: HashMap<String, String> = text
        .lines()
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    assert_eq!(
        lines.get("status").map(String::as_str),
        Some("ok"),
        "{} did not finish:\n{text}",
        elf.display()
    );
    Run { lines }
}

struct Firmware {
    dir: PathBuf,
    mount_loop: Run,
    tuning: Run,
    integrators: Run,
    switch_control: Run,
    /// `switch-loop` in lock step with the host's plant, and what it printed.
    switch_loop: (switching::LoopRun, Run),
    /// `switch-loop` in lock step with model No. 1, the host-only loop, and
    /// what the firmware printed.
    switch_loop_full: (full_loop::FullLoop, full_loop::FullLoop, Run),
}

fn firmware() -> &'static Firmware {
    static FW: OnceLock<Firmware> = OnceLock::new();
    FW.get_or_init(|| {
        ensure_tools();
        let dir = build();
        Firmware {
            mount_loop: run(&dir.join("mount-loop")),
            tuning: run(&dir.join("tuning")),
            integrators: run(&dir.join("integrators")),
            switch_control: run(&dir.join("switch-control")),
            switch_loop: switch_loop_on_board(&dir.join("switch-loop")),
            switch_loop_full: full_loop::on_board(&dir.join("switch-loop")),
            dir,
        }
    })
}

// ---------------------------------------------------------------------------------
// Host reference
// ---------------------------------------------------------------------------------

fn reference_window(t_start: f64, t_end: f64) -> Window<f64> {
    Window::new(setup::SAMPLE_RATE_HZ, setup::CUTOFF_HZ, t_start, t_end).unwrap()
}

/// Host f64 adaptive reference: objective and the transmitted force at every sample.
fn reference(
    ratios: [f64; 5],
    profile: SpeedProfile<f64>,
    window: &Window<f64>,
) -> (f64, Vec<f64>) {
    let cfg = reference_config();
    let design = DesignRatios::new(ratios).unwrap();
    let scenario = Scenario::driven(&cfg, profile, window.t_end()).unwrap();
    let m = models::single_model(&cfg, &design, &scenario).unwrap();
    let atol = m.atol(models::X_REF, cfg.integrator.atol_frac);
    let j = models::band_limited_objective(
        &m,
        models::AnyIntegrator::<SINGLE_STATES, hemopt_core::single::SingleSolve<f64>>::from_config(
            &cfg, atol,
        )
        .unwrap(),
        window,
        &SINGLE_STATE_NAMES,
    )
    .unwrap();
    let mut series = Vec::new();
    models::run_samples(
        &m,
        models::AnyIntegrator::<SINGLE_STATES, hemopt_core::single::SingleSolve<f64>>::from_config(
            &cfg, atol,
        )
        .unwrap(),
        window,
        &SINGLE_STATE_NAMES,
        |_, y| series.push(m.transmitted_force(y)),
    )
    .unwrap();
    (j, series)
}

fn reference_objective(ratios: [f64; 5], profile: SpeedProfile<f64>, window: &Window<f64>) -> f64 {
    let cfg = reference_config();
    let design = DesignRatios::new(ratios).unwrap();
    let scenario = Scenario::driven(&cfg, profile, window.t_end()).unwrap();
    let m = models::single_model(&cfg, &design, &scenario).unwrap();
    let atol = m.atol(models::X_REF, cfg.integrator.atol_frac);
    models::band_limited_objective(
        &m,
        models::AnyIntegrator::<SINGLE_STATES, hemopt_core::single::SingleSolve<f64>>::from_config(
            &cfg, atol,
        )
        .unwrap(),
        window,
        &SINGLE_STATE_NAMES,
    )
    .unwrap()
}

fn run_up_f64(p: (f64, f64, f64, f64)) -> (SpeedProfile<f64>, Window<f64>) {
    let (r0, r1, ts, tr) = p;
    (
        SpeedProfile::run_up(r0, r1, ts, tr).unwrap(),
        reference_window(ts, ts + tr),
    )
}

// ---------------------------------------------------------------------------------
// Inputs
// ---------------------------------------------------------------------------------

#[test]
fn firmware_inputs_equal_the_host_inputs() {
    let fw = &firmware().mount_loop;
    let cfg = Config::default();
    let f32of = |x: f64| x as f32;
    assert_eq!(
        fw.real("input.mass_kg").to_bits(),
        f32of(cfg.single.mass_kg).to_bits(),
        "mass: firmware-sim/src/setup.rs MASS_KG must equal the host's single.mass_kg = {}",
        cfg.single.mass_kg
    );
    let host = models::build::single_forcing(&cfg, &Scenario::run_up(&cfg).unwrap());
    let host = [host.a1, host.a2, host.a3, host.a4];
    let fw_forcing = fw.reals("input.forcing");
    for (i, (a, b)) in fw_forcing.iter().zip(host.iter()).enumerate() {
        assert_eq!(
            a.to_bits(),
            f32of(*b).to_bits(),
            "forcing a{}: firmware {a:e}, host {b:e}. The host's vertical engine force is now {:?}: \
             set VERTICAL_FORCE in firmware-sim/src/setup.rs to it",
            i + 1,
            models::vertical_engine_force(&cfg)
        );
    }
    let raw = cfg.hem.raw();
    let host_hem = raw.values();
    let fw_hem = fw.reals("input.hem");
    assert_eq!(fw_hem.len(), host_hem.len());
    for ((a, b), name) in fw_hem.iter().zip(host_hem.iter()).zip(HEM_VALUE_NAMES) {
        assert_eq!(
            a.to_bits(),
            f32of(*b).to_bits(),
            "mount parameter hem.{name}: {a:e} vs {b:e}"
        );
    }
    assert_eq!(
        raw,
        HemRaw::<f64>::baseline(),
        "host mount defaults are the core baseline"
    );
    assert_eq!(
        fw.real("input.sample_rate_hz"),
        f32of(cfg.objective.sample_rate_hz)
    );
    assert_eq!(fw.real("input.cutoff_hz"), f32of(cfg.objective.cutoff_hz));
    for key in ["input.run_up", "input.tuning_run_up"] {
        let v = fw.reals(key);
        assert_eq!(v[0], f32of(cfg.run_up.rpm_start), "{key}: start speed");
        assert_eq!(v[1], f32of(cfg.run_up.rpm_end), "{key}: end speed");
    }
    // The firmware's own choices, as the host reruns them.
    let (a, b, c, d) = setup::RUN_UP;
    assert_eq!(fw.reals("input.run_up"), [a, b, c, d].map(f32of));
    let (a, b, c, d) = setup::TUNING_RUN_UP;
    assert_eq!(fw.reals("input.tuning_run_up"), [a, b, c, d].map(f32of));
    let (a, b, c) = setup::CONSTANT;
    assert_eq!(fw.reals("input.constant"), [a, b, c].map(f32of));
    assert_eq!(
        fw.int("input.steps_per_sample"),
        u64::from(setup::STEPS_PER_SAMPLE)
    );
    assert_eq!(fw.int("input.tuning_budget"), setup::TUNING_BUDGET);
    assert_eq!(fw.int("input.tuning_seed"), setup::TUNING_SEED);
    assert_eq!(fw.real("input.step_s"), f32of(setup::step_s()));
    // Both programs print the same inputs.
    let tu = &firmware().tuning;
    for (k, v) in fw.lines.iter().filter(|(k, _)| k.starts_with("input.")) {
        assert_eq!(tu.get(k), v, "tuning prints a different {k}");
    }
}

// ---------------------------------------------------------------------------------
// Mount loop
// ---------------------------------------------------------------------------------

fn host_f32_case(name: &str) -> (f32, Vec<f32>) {
    let case = match name {
        "constant" => setup::constant_case::<f32>().unwrap(),
        _ => setup::run_up_case::<f32>(setup::RUN_UP).unwrap(),
    };
    let m = setup::model(&[1.0f32; 5], &case).unwrap();
    let mut st = setup::integrator::<f32>();
    let mut acc = hemopt_core::objective::BandLimitedMeanSquare::new(&case.window);
    let mut series = Vec::new();
    let mut k = 0u64;
    hemopt_core::objective::simulate_sampled(&m, &mut st, &case.window, |t, y| {
        let f = hemopt_core::objective::Model::output(&m, t, y);
        acc.push(t, f);
        if k.is_multiple_of(setup::SERIES_EVERY) {
            series.push(f);
        }
        k += 1;
    })
    .unwrap();
    (acc.mean_square(), series)
}

fn case_reference(name: &str) -> (f64, Vec<f64>) {
    match name {
        "constant" => {
            let (rpm, t0, t1) = setup::CONSTANT;
            reference(
                [1.0; 5],
                SpeedProfile::constant(rpm).unwrap(),
                &reference_window(t0, t1),
            )
        }
        _ => {
            let (p, w) = run_up_f64(setup::RUN_UP);
            reference([1.0; 5], p, &w)
        }
    }
}

#[test]
fn mount_loop_objectives_track_the_host_f64_adaptive_reference() {
    let fw = &firmware().mount_loop;
    for name in ["constant", "run_up"] {
        let j = f64::from(fw.real(&format!("{name}.objective")));
        let (j_ref, series_ref) = case_reference(name);
        let rel = (j - j_ref) / j_ref;
        assert!(
            rel.abs() < OBJECTIVE_REL_TOL,
            "{name}: firmware J = {j:e}, host f64 reference {j_ref:e}, relative {rel:e}"
        );
        let series = fw.reals(&format!("{name}.series"));
        let every = fw.int(&format!("{name}.series_every")) as usize;
        let (mut e2, mut r2) = (0.0, 0.0);
        for (k, f) in series.iter().enumerate() {
            let r = series_ref[k * every];
            e2 += (f64::from(*f) - r).powi(2);
            r2 += r * r;
        }
        let rel_rms = (e2 / r2).sqrt();
        assert!(
            rel_rms < SERIES_REL_RMS_TOL,
            "{name}: force series relative rms error {rel_rms:e}"
        );
        println!("{name}: J = {j:e} (reference {j_ref:e}, {rel:+.2e}); series rms {rel_rms:.2e}");
    }
}

#[test]
fn mount_loop_equals_the_host_f32_ecu_path_bit_for_bit() {
    let fw = &firmware().mount_loop;
    for name in ["constant", "run_up"] {
        let (j, series) = host_f32_case(name);
        assert_eq!(
            fw.real(&format!("{name}.objective")).to_bits(),
            j.to_bits(),
            "{name}: objective"
        );
        let fw_series = fw.reals(&format!("{name}.series"));
        assert_eq!(fw_series.len(), series.len(), "{name}: series length");
        for (k, (a, b)) in fw_series.iter().zip(series.iter()).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{name}: series value {k}: {a:e} vs {b:e}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------
// Tuning
// ---------------------------------------------------------------------------------

fn host_f32_tuning() -> tuning::Tuned<f32> {
    let case = setup::run_up_case::<f32>(setup::TUNING_RUN_UP).unwrap();
    tuning::tune(
        |x: &[f32; 5]| setup::objective(x, &case).ok(),
        setup::TUNING_BUDGET,
        setup::TUNING_SEED,
    )
    .unwrap()
}

#[test]
fn on_board_tuning_equals_the_host_f32_run_bit_for_bit() {
    let fw = &firmware().tuning;
    let host = host_f32_tuning();
    let ratios = fw.reals("tuning.ratios");
    for (i, (a, b)) in ratios.iter().zip(host.ratios.iter()).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "ratio {i}: firmware {a} host {b}");
    }
    assert_eq!(
        fw.real("tuning.objective").to_bits(),
        host.objective.to_bits()
    );
    assert_eq!(fw.int("tuning.evaluations"), host.evaluations);
    assert_eq!(fw.int("tuning.failures"), host.failures);
    assert_eq!(fw.get("tuning.termination"), host.termination.as_str());
    let base = setup::objective(
        &[1.0f32; 5],
        &setup::run_up_case(setup::TUNING_RUN_UP).unwrap(),
    );
    assert_eq!(
        fw.real("tuning.baseline_objective").to_bits(),
        base.unwrap().to_bits()
    );
}

#[test]
fn on_board_tuning_is_within_tolerance_of_the_host_f64_run() {
    let fw = &firmware().tuning;
    let (profile, window) = run_up_f64(setup::TUNING_RUN_UP);
    let host64 = tuning::tune(
        |x: &[f64; 5]| Some(reference_objective(*x, profile, &window)),
        setup::TUNING_BUDGET,
        setup::TUNING_SEED,
    )
    .unwrap();
    let x_fw = fw.reals("tuning.ratios");
    let x_fw = [0, 1, 2, 3, 4].map(|i| f64::from(x_fw[i]));
    let j_fw = reference_objective(x_fw, profile, &window);
    let j0 = reference_objective([1.0; 5], profile, &window);
    let excess = (j_fw - host64.objective) / host64.objective;
    println!(
        "f32 on board: {x_fw:?} J_ref = {j_fw:e}; f64 run: {:?} J = {:e}; baseline {j0:e}",
        host64.ratios, host64.objective
    );
    assert!(
        excess < TUNING_REL_TOL,
        "firmware best {x_fw:?} has J = {j_fw:e} by the f64 reference, the f64 run found \
         {:?} with J = {:e} ({excess:+.3e})",
        host64.ratios,
        host64.objective
    );
    assert!(j_fw < j0, "tuning did not improve on the baseline");
    // The f32 value the firmware reports for its best design agrees with the f64
    // reference at that design.
    let j_fw32 = f64::from(fw.real("tuning.objective"));
    assert!(
        ((j_fw32 - j_fw) / j_fw).abs() < OBJECTIVE_REL_TOL,
        "{j_fw32} vs {j_fw}"
    );
}

// ---------------------------------------------------------------------------------
// Valve controller
// ---------------------------------------------------------------------------------

fn parse_changes(text: &str) -> Vec<(u32, bool)> {
    text.split_whitespace()
        .map(|item| {
            let (k, c) = item.split_once(':').expect("`period:command`");
            (k.parse().expect("period"), c == "1")
        })
        .collect()
}

#[test]
fn the_valve_controller_on_board_writes_the_host_s_commands() {
    let fw = &firmware().switch_control;
    let s = switching::SCHEDULE;
    let road = s.road.expect("the replayed schedule tells the road");
    assert_eq!(
        fw.reals("input.schedule"),
        [
            s.open_below_rpm,
            s.hysteresis_rpm,
            s.dwell_s,
            s.period_s,
            road.accel_m_s2,
            road.hold_s
        ]
        .map(|x| x as f32)
    );
    assert_eq!(fw.int("input.periods"), u64::from(switching::TRACE_PERIODS));
    let on_board = parse_changes(fw.get("switch.changes"));
    let host32 = switching::replay::<f32>(|x| x).unwrap();
    let host64 = switching::replay::<f64>(f64::from).unwrap();
    assert_eq!(on_board, host32.kept(), "firmware against host f32");
    assert_eq!(host32, host64, "host f32 against host f64");
    assert_eq!(fw.int("switch.changes_seen"), u64::from(host32.seen));
    assert_eq!(
        fw.int("switch.open_periods"),
        u64::from(host32.open_periods)
    );
    // Where the trace leaves the band: the drive-away closes the valve at the
    // first period at or above n_open + Δn, the return to idle opens it at the
    // first at or below n_open (both long after the dwell).
    let first = |from: u32, f: &dyn Fn(f32) -> bool| {
        (from..switching::TRACE_PERIODS)
            .find(|&k| f(switching::sample(k).0))
            .unwrap()
    };
    let n_close = (s.open_below_rpm + s.hysteresis_rpm) as f32;
    let n_open = s.open_below_rpm as f32;
    let close = first(200, &|n| n >= n_close);
    let reopen = first(700, &|n| n <= n_open);
    assert!(
        on_board.contains(&(close, false)),
        "closes at {close}: {on_board:?}"
    );
    assert!(
        on_board.contains(&(reopen, true)),
        "opens at {reopen}: {on_board:?}"
    );
    assert_eq!(on_board.first(), Some(&(0, true)), "idle opens at once");
    assert!(
        on_board.len() >= 6,
        "road and wander switch too: {on_board:?}"
    );
    println!(
        "on board: {on_board:?}; {} instructions per controller step",
        fw.int("switch.insns_per_step")
    );
}

/// Run `switch-loop` in lock step with model No. 3 on the switchable mount
/// ([`switching::plant_loop`]). Returns the loop and the firmware's output.
fn switch_loop_on_board(elf: &Path) -> (switching::LoopRun, Run) {
    lock_step(elf, "single", switching::LOOP_PERIODS, |ask| {
        switching::plant_loop(ask).unwrap()
    })
}

/// Run `switch-loop` in lock step with a plant on the host: two named pipes in a
/// fresh directory (named by `tag`), QEMU started in it, the period count
/// `periods` written, then `plant` run with `ask`, which writes a period's speed
/// and acceleration and reads the command back. Returns what `plant` gave and
/// the firmware's output.
fn lock_step<T>(
    elf: &Path,
    tag: &str,
    periods: u32,
    plant: impl FnOnce(&mut dyn FnMut(u32, f32, f32) -> bool) -> T,
) -> (T, Run) {
    use std::io::{Read, Write};
    let dir = std::env::temp_dir().join(format!("hemopt-switch-loop-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (to_fw, from_fw) = (dir.join("plant.out"), dir.join("plant.in"));
    for p in [&to_fw, &from_fw] {
        let st = Command::new("mkfifo").arg(p).status().expect("mkfifo");
        assert!(st.success(), "mkfifo {}", p.display());
    }
    let child = run_qemu(elf)
        .current_dir(&dir)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("cannot run qemu-system-arm");
    // Should QEMU end before it opened the pipes, open the other ends here so
    // that the opens below return (and the reads then fail) instead of blocking.
    let watchdog = {
        let (to_fw, from_fw) = (to_fw.clone(), from_fw.clone());
        std::thread::spawn(move || {
            use std::os::unix::fs::OpenOptionsExt;
            let out = child.wait_with_output().expect("qemu-system-arm");
            const O_NONBLOCK: i32 = 0o4000;
            let _a = std::fs::OpenOptions::new()
                .read(true)
                .custom_flags(O_NONBLOCK)
                .open(&to_fw);
            let _b = std::fs::OpenOptions::new()
                .write(true)
                .custom_flags(O_NONBLOCK)
                .open(&from_fw);
            out
        })
    };
    let mut tx = std::fs::OpenOptions::new()
        .write(true)
        .open(&to_fw)
        .unwrap();
    let mut rx = std::fs::File::open(&from_fw).unwrap();
    tx.write_all(&periods.to_le_bytes()).unwrap();
    let out = plant(&mut |k, rpm, accel| {
        let mut msg = [0u8; 8];
        msg[..4].copy_from_slice(&rpm.to_le_bytes());
        msg[4..].copy_from_slice(&accel.to_le_bytes());
        tx.write_all(&msg)
            .unwrap_or_else(|e| panic!("period {k}: cannot write to the firmware: {e}"));
        let mut c = [0u8; 1];
        rx.read_exact(&mut c)
            .unwrap_or_else(|e| panic!("period {k}: no command from the firmware: {e}"));
        c[0] == 1
    });
    drop((tx, rx));
    let printed = watchdog.join().expect("watchdog");
    let _ = std::fs::remove_dir_all(&dir);
    (out, parse_run(elf, printed))
}

#[test]
fn the_valve_controller_in_lock_step_with_the_host_plant_equals_the_host_only_loop() {
    use hemopt_core::control::SwitchController;
    let (on_board, printed) = &firmware().switch_loop;
    let mut ctl = SwitchController::<f32>::new(&switching::SCHEDULE).unwrap();
    let host = switching::plant_loop(|_, rpm, accel| ctl.step(rpm, accel) == 1.0).unwrap();
    assert_eq!(on_board.commands, host.commands, "commands");
    for (k, (a, b)) in on_board
        .peak_force
        .iter()
        .zip(host.peak_force.iter())
        .enumerate()
    {
        assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "period {k}: peak force {a} vs {b}"
        );
    }
    assert_eq!(
        parse_changes(printed.get("loop.changes")),
        host.commands.kept(),
        "what the firmware says it wrote"
    );
    assert_eq!(
        printed.int("loop.periods"),
        u64::from(switching::LOOP_PERIODS)
    );
    // Opened at idle, closed at the first period at or above 1000 rpm:
    // 800 + 600 (t − 1) ≥ 1000 from t = 1.34 s.
    assert_eq!(host.commands.kept(), [(0, true), (134, false)]);
    let sealed = switching::plant_loop(|_, _, _| false).unwrap();
    let peak = |r: &switching::LoopRun, from: usize| {
        r.peak_force[from..].iter().copied().fold(0.0f64, f64::max)
    };
    let idle =
        |r: &switching::LoopRun| r.peak_force[50..100].iter().copied().fold(0.0f64, f64::max);
    println!(
        "lock step: commands {:?}; peak |F_T| over 1–3 s {:.1} N switched, {:.1} N sealed; \
         over 0.5–1 s (idle) {:.1} N switched, {:.1} N sealed; stack {} B",
        host.commands.kept(),
        peak(&host, 100),
        peak(&sealed, 100),
        idle(&host),
        idle(&sealed),
        printed.int("stack.high_water")
    );
}

#[test]
fn the_valve_controller_in_lock_step_with_model_one_equals_the_host_only_loop() {
    let (board, host, printed) = &firmware().switch_loop_full;
    // The firmware's schedule is the one the host loop configures.
    assert_eq!(full_loop::config().switch().schedule(), switching::SCHEDULE);
    assert_eq!(board.commands.len(), host.commands.len(), "control periods");
    for (k, (a, b)) in board.commands.iter().zip(&host.commands).enumerate() {
        assert_eq!(a, b, "period {k}: command on board against the host's f32");
    }
    // Same commands, same f64 plant on the same host: the seat's acceleration,
    // the signal the controller reads, is the host-only loop's bit for bit
    // (which holds it within 1e-6 m/s² too, absolute or relative).
    assert_eq!(board.seat_m_s2.len(), host.seat_m_s2.len(), "samples");
    for (i, (a, b)) in board.seat_m_s2.iter().zip(&host.seat_m_s2).enumerate() {
        assert_eq!(a.to_bits(), b.to_bits(), "sample {i}: seat {a} vs {b} m/s²");
    }
    assert_eq!(board.run, host.run);
    assert_eq!(
        parse_changes(printed.get("loop.changes")),
        host.changes(),
        "what the firmware says it wrote"
    );
    assert_eq!(printed.int("loop.periods"), host.commands.len() as u64);
    // Opened at idle, closed at the first period at or above 1000 rpm:
    // 800 + 1200 (t − 0.5)/0.5 ≥ 1000 from t = 0.5833 s, period 59.
    assert_eq!(host.changes(), [(0, true), (59, false)]);
    // The loop carries a signal, not zeros.
    let peak = host.seat_m_s2.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(peak > 1e-3, "peak seat acceleration {peak} m/s²");
    // The core's controller in f64 (the study's loop) decides the same here.
    let f64_run = full_loop::closed_loop(&mut {
        let mut c =
            hemopt_core::control::SwitchController::<f64>::new(&switching::SCHEDULE).unwrap();
        move |rpm, accel| c.step(rpm, accel)
    });
    assert_eq!(
        f64_run.commands, host.commands,
        "f64 against f32 controller"
    );
    println!(
        "lock step with model No. 1: {} periods, {} samples, changes {:?}, peak |seat| {:.4} m/s², \
         transient {:.4} m/s² (W_k); closed loop {:.2} s on board, {:.2} s host only; stack {} B",
        host.commands.len(),
        host.seat_m_s2.len(),
        host.changes(),
        peak,
        host.run.transient_peak_m_s2,
        board.host_s,
        host.host_s,
        printed.int("stack.high_water")
    );
}

// ---------------------------------------------------------------------------------
// Budgets
// ---------------------------------------------------------------------------------

/// Sizes of the named sections of a 32-bit little-endian ELF file.
fn section_sizes(elf: &Path) -> HashMap<String, u64> {
    let b = std::fs::read(elf).expect("read ELF");
    assert!(
        b.len() > 52 && &b[..4] == b"\x7fELF" && b[4] == 1,
        "not an ELF32 file"
    );
    let u16at = |o: usize| u16::from_le_bytes([b[o], b[o + 1]]) as usize;
    let u32at = |o: usize| u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as usize;
    let (shoff, shentsize, shnum, shstrndx) = (u32at(32), u16at(46), u16at(48), u16at(50));
    let sh = |i: usize| shoff + i * shentsize;
    let strtab = u32at(sh(shstrndx) + 16);
    let mut out = HashMap::new();
    for i in 0..shnum {
        let name_off = strtab + u32at(sh(i));
        let end = b[name_off..].iter().position(|&c| c == 0).unwrap_or(0);
        let name = String::from_utf8_lossy(&b[name_off..name_off + end]).to_string();
        out.insert(name, u32at(sh(i) + 20) as u64);
    }
    out
}

#[test]
fn firmware_stays_within_its_budgets() {
    let fw = firmware();
    let text = std::fs::read_to_string(workspace().join("firmware-sim").join("budgets.toml"))
        .expect("firmware-sim/budgets.toml");
    let budgets: toml::Table = text.parse().expect("budgets.toml is TOML");
    let mut report = Vec::new();
    let mut over = Vec::new();
    for (program, run) in [
        ("mount-loop", &fw.mount_loop),
        ("tuning", &fw.tuning),
        ("integrators", &fw.integrators),
        ("switch-control", &fw.switch_control),
        ("switch-loop", &fw.switch_loop.1),
        ("switch-loop", &fw.switch_loop_full.2),
    ] {
        let sizes = section_sizes(&fw.dir.join(program));
        let size = |s: &str| sizes.get(s).copied().unwrap_or(0);
        let mut measured = vec![
            ("text_bytes", size(".text")),
            (
                "static_ram_bytes",
                size(".data") + size(".bss") + size(".uninit"),
            ),
            ("stack_bytes", run.int("stack.high_water")),
        ];
        if program == "mount-loop" {
            let per_step = run
                .int("constant.insns_per_step")
                .max(run.int("run_up.insns_per_step"));
            measured.push(("insns_per_step", per_step));
        }
        if program == "tuning" {
            measured.push(("dts_state_bytes", run.int("dts.state_bytes")));
        }
        if program == "switch-control" {
            measured.push(("insns_per_step", run.int("switch.insns_per_step")));
            measured.push(("state_bytes", run.int("switch.state_bytes")));
        }
        let table = budgets
            .get(program)
            .and_then(|v| v.as_table())
            .unwrap_or_else(|| panic!("budgets.toml has no [{program}.*] budgets"));
        for (name, value) in measured {
            let Some(b) = table.get(name).and_then(|v| v.as_table()) else {
                report.push(format!("{program}.{name} = {value} (no budget)"));
                continue;
            };
            let max = b.get("max").and_then(|v| v.as_integer()).expect("max") as u64;
            let reason = b.get("reason").and_then(|v| v.as_str()).unwrap_or("");
            assert!(
                !reason.trim().is_empty(),
                "{program}.{name}: a budget needs a reason"
            );
            report.push(format!("{program}.{name} = {value} (budget {max})"));
            if value > max {
                over.push(format!("{program}.{name} = {value} > {max} ({reason})"));
            }
        }
    }
    println!("{}", report.join("\n"));
    assert!(over.is_empty(), "over budget:\n{}", over.join("\n"));
    // The defmt program links (it exists only if the build linked it).
    assert!(
        fw.dir.join("defmt-smoke").is_file(),
        "defmt-smoke did not link"
    );
}

#[test]
fn the_ecu_integrator_is_the_cheapest_that_holds_the_stiff_end_stop() {
    let b = &firmware().integrators;
    let per = |n: &str| b.int(&format!("bench.{n}.insns_per_step"));
    let step = |n: &str| f64::from(b.real(&format!("bench.{n}.step_s")));
    for n in ["ecu", "ros23_dense", "rodas4_dense", "rk4"] {
        assert_eq!(
            b.int(&format!("bench.{n}.finite")),
            1,
            "{n} did not stay finite"
        );
    }
    // Instructions per second of simulated time.
    let cost = |n: &str| per(n) as f64 / step(n);
    for n in ["ros23_dense", "rodas4_dense", "rk4"] {
        assert!(
            cost("ecu") < cost(n),
            "ecu costs {:e} instructions per simulated second, {n} {:e}",
            cost("ecu"),
            cost(n)
        );
    }
}
