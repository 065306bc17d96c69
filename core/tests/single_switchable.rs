//! Model No. 3 on the switchable mount: with the valve sealed it is the paper's
//! model No. 3 bit for bit through the Rosenbrock path; with the valve held open
//! on a track that copies the first, it is the paper's mount with one track of
//! half the inertance and half the resistance (two equal passages in parallel);
//! the valve's opening follows its closed form; the bordered structured solve
//! gives the dense LU's trajectory while the valve moves.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)] // test code may fail loudly

use hemopt_core::excitation::{OrderCoeffs, SpeedProfile};
use hemopt_core::hem::{HemParams, HemRaw, Track, TrackRaw};
use hemopt_core::objective::{band_limited_mean_square, simulate_sampled, Model, Window};
use hemopt_core::ode::{
    DenseLu, Integrator, LinearSolve, Rosenbrock, RosenbrockMethod, StepMode, System,
};
use hemopt_core::single::{
    split, SingleMount, SingleSolve, SwitchableSingle, SwitchableSolve, SINGLE_STATES,
    SWITCHABLE_STATES,
};

const H: f64 = 2e-5;

fn forcing() -> OrderCoeffs<f64> {
    OrderCoeffs {
        a1: 1e-3,
        a2: -0.02365 / 3.0,
        a3: -0.01267 / 3.0,
        a4: 2e-3,
    }
}

fn single(raw: HemRaw<f64>, rpm: (f64, f64)) -> SingleMount<f64> {
    let profile = SpeedProfile::run_up(rpm.0, rpm.1, 0.05, 0.25)
        .unwrap()
        .with_fade_in(0.02)
        .unwrap();
    SingleMount::new(HemParams::new(raw).unwrap(), 46.5, forcing(), profile).unwrap()
}

fn window() -> Window<f64> {
    Window::new(2000.0, 200.0, 0.05, 0.3).unwrap()
}

fn fixed<L>(method: RosenbrockMethod, solver: L) -> Rosenbrock<f64, SWITCHABLE_STATES, L> {
    Rosenbrock::new(method, StepMode::Fixed(H), solver)
}

#[test]
fn a_sealed_valve_is_the_paper_model_bit_for_bit() {
    let paper = single(HemRaw::baseline(), (1000.0, 5000.0));
    let sw = SwitchableSingle::new(paper, Track::new(TrackRaw::baseline()).unwrap());
    assert_eq!(sw.initial_state(), [0.0; SWITCHABLE_STATES]);
    let w = window();
    for method in [RosenbrockMethod::Ros23, RosenbrockMethod::Rodas4] {
        let mut a = Rosenbrock::<f64, SINGLE_STATES, _>::new(
            method,
            StepMode::Fixed(H),
            SingleSolve::default(),
        );
        let mut b = fixed(method, SwitchableSolve::default());
        let mut ya = Vec::new();
        simulate_sampled(&paper, &mut a, &w, |t, y| {
            ya.push((t, *y, paper.output(t, y)));
        })
        .unwrap();
        let mut k = 0;
        simulate_sampled(&sw, &mut b, &w, |t, y| {
            let (y9, q) = split(y);
            let (ta, yp, fa) = ya[k];
            assert_eq!(t.to_bits(), ta.to_bits());
            assert_eq!(
                y9.map(f64::to_bits),
                yp.map(f64::to_bits),
                "{method:?}, sample {k}"
            );
            assert_eq!(q, [0.0, 0.0], "the track stays still");
            assert_eq!(
                sw.output(t, y).to_bits(),
                fa.to_bits(),
                "force at sample {k}"
            );
            k += 1;
        })
        .unwrap();
        assert_eq!(k, ya.len());
        assert!(ya.iter().any(|(_, y, _)| y[0] != 0.0), "the model moved");
        let ja = band_limited_mean_square(&paper, &mut a, &w).unwrap();
        let jb = band_limited_mean_square(&sw, &mut b, &w).unwrap();
        assert_eq!(ja.mean_square().to_bits(), jb.mean_square().to_bits());
        assert!(ja.mean_square() > 0.0);
    }
}

#[test]
fn an_open_copy_of_the_track_halves_its_inertance_and_resistance() {
    let base = HemRaw::<f64>::baseline();
    assert_eq!(base.r_i_turb, 0.0, "the equivalence needs a linear track");
    let mut track = TrackRaw::<f64>::baseline();
    track.i_s = base.i_i;
    track.r_s = base.r_i - track.r_v; // R_s + R_v(1) = R_i
    let mut halved = base;
    halved.i_i = base.i_i / 2.0;
    halved.r_i = base.r_i / 2.0;
    let rpm = (700.0, 2500.0);
    let reference = single(halved, rpm);
    let sw = SwitchableSingle::new(single(base, rpm), Track::new(track).unwrap()).with_command(1.0);
    let w = window();
    let mut a = Rosenbrock::<f64, SINGLE_STATES, _>::new(
        RosenbrockMethod::Ros23,
        StepMode::Fixed(H),
        SingleSolve::default(),
    );
    let mut ya = Vec::new();
    simulate_sampled(&reference, &mut a, &w, |_, y| ya.push(*y)).unwrap();
    let mut scale = [0.0f64; SINGLE_STATES];
    for y in &ya {
        for (s, v) in scale.iter_mut().zip(y) {
            *s = s.max(v.abs());
        }
    }
    let mut b = fixed(RosenbrockMethod::Ros23, SwitchableSolve::default());
    // The valve starts open: u = 1.
    let mut y = [0.0; SWITCHABLE_STATES];
    y[SWITCHABLE_STATES - 1] = 1.0;
    let mut t = 0.0;
    let mut worst = 0.0f64;
    for (k, yr) in ya.iter().enumerate().skip(1) {
        b.advance(&sw, &mut t, &mut y, k as f64 / 2000.0).unwrap();
        let (y9, q) = split(&y);
        assert_eq!(q[1], 1.0, "the valve stays open");
        // Q_i + Q_s against the one track's flow, Q_s = Q_i.
        let mut mine = y9;
        mine[6] = y9[6] + q[0];
        for i in 0..SINGLE_STATES {
            worst = worst.max((mine[i] - yr[i]).abs() / scale[i].max(1e-300));
        }
        let dq = (q[0] - y9[6]).abs() / scale[6];
        assert!(dq < 1e-12, "the two equal tracks carry equal flows: {dq:e}");
    }
    println!("parallel tracks against the halved track: {worst:e}");
    assert!(worst < 1e-9, "largest relative difference {worst:e}");
    assert!(scale[0] > 1e-6, "the mass moved: {:e} m", scale[0]);
}

#[test]
fn the_valve_opening_follows_its_first_order_lag() {
    let sw = SwitchableSingle::new(
        single(HemRaw::baseline(), (800.0, 800.0)),
        Track::new(TrackRaw::baseline()).unwrap(),
    )
    .with_command(1.0);
    let tau = sw.track().raw().tau_v;
    let mut integ = fixed(RosenbrockMethod::Ros23, SwitchableSolve::default());
    let (mut t, mut y) = (0.0, [0.0; SWITCHABLE_STATES]);
    let mut worst = 0.0f64;
    for k in 1..=200 {
        integ.advance(&sw, &mut t, &mut y, k as f64 * 1e-3).unwrap();
        let exact = 1.0 - (-t / tau).exp();
        worst = worst.max((y[SWITCHABLE_STATES - 1] - exact).abs());
    }
    assert!(worst < 1e-6, "u against 1 − e^(−t/τ): {worst:e}");
    assert!(
        y[SWITCHABLE_STATES - 2].abs() > 0.0,
        "the open track carries flow"
    );
}

/// Run `sw` opening at 0.06 s and closing at 0.16 s; the state at every ms.
fn switching_run<L>(sw: SwitchableSingle<f64>, solver: L) -> Vec<[f64; SWITCHABLE_STATES]>
where
    L: LinearSolve<f64, SWITCHABLE_STATES, SwitchableSingle<f64>>,
{
    let mut integ = fixed(RosenbrockMethod::Ros23, solver);
    let (mut t, mut y) = (0.0, [0.0; SWITCHABLE_STATES]);
    let mut out = Vec::new();
    for k in 1..=300 {
        let m = match k {
            61..=160 => sw.with_command(1.0),
            _ => sw,
        };
        if k == 61 || k == 161 {
            integ.restart();
        }
        integ.advance(&m, &mut t, &mut y, k as f64 * 1e-3).unwrap();
        out.push(y);
    }
    out
}

#[test]
fn the_bordered_solve_gives_the_dense_lu_trajectory_while_the_valve_moves() {
    let sw = SwitchableSingle::new(
        single(HemRaw::baseline(), (800.0, 1200.0)),
        Track::new(TrackRaw::baseline()).unwrap(),
    );
    // The dense Jacobian is the one the structured solve takes apart.
    let mut jac = [[0.0; SWITCHABLE_STATES]; SWITCHABLE_STATES];
    let mut dfdt = [0.0; SWITCHABLE_STATES];
    assert!(sw.jacobian(0.0, &[0.0; SWITCHABLE_STATES], &mut jac, &mut dfdt));
    let a = switching_run(sw, SwitchableSolve::default());
    let b = switching_run(sw, DenseLu::<f64, SWITCHABLE_STATES>::default());
    let mut scale = [0.0f64; SWITCHABLE_STATES];
    for y in &b {
        for (s, v) in scale.iter_mut().zip(y) {
            *s = s.max(v.abs());
        }
    }
    let mut worst = 0.0f64;
    for (ya, yb) in a.iter().zip(&b) {
        for i in 0..SWITCHABLE_STATES {
            worst = worst.max((ya[i] - yb[i]).abs() / scale[i].max(1e-300));
        }
    }
    println!("structured against dense: {worst:e}");
    assert!(worst < 1e-9, "structured against dense: {worst:e}");
    // The valve opened and closed again, and the track carried flow meanwhile.
    let u = |k: usize| b[k][SWITCHABLE_STATES - 1];
    assert!(
        u(159) > 0.95 && u(299) < 0.02,
        "u = {} then {}",
        u(159),
        u(299)
    );
    assert!(
        scale[SWITCHABLE_STATES - 2] > 1e-7,
        "Q_s peak {:e}",
        scale[9]
    );
}

#[test]
fn the_parameter_table_of_the_docs_is_the_code_s() {
    use hemopt_core::hem::TRACK_PARAMETERS;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/parameters.md"
    ))
    .expect("docs/parameters.md");
    let track_rows = text
        .lines()
        .filter(|l| {
            TRACK_PARAMETERS
                .iter()
                .any(|p| l.starts_with(&format!("| `{}` ", p.path)))
        })
        .count();
    assert_eq!(track_rows, TRACK_PARAMETERS.len(), "one row per parameter");
    let rows: Vec<Vec<&str>> = TRACK_PARAMETERS
        .iter()
        .map(|p| {
            let line = text
                .lines()
                .find(|l| l.starts_with(&format!("| `{}` ", p.path)))
                .unwrap_or_else(|| panic!("no row for {}", p.path));
            line.trim_matches('|').split('|').map(str::trim).collect()
        })
        .collect();
    for (p, row) in TRACK_PARAMETERS.iter().zip(&rows) {
        assert_eq!(row[0], format!("`{}`", p.path));
        assert_eq!(row[1], p.symbol, "{}", p.path);
        assert_eq!(row[2].parse::<f64>().unwrap(), p.default, "{}", p.path);
        assert_eq!(row[3], p.unit, "{}", p.path);
        let open = if p.min_exclusive { '(' } else { '[' };
        let (lo, hi) = row[4][1..row[4].len() - 1].split_once(", ").unwrap();
        assert!(row[4].starts_with(open), "{}: {}", p.path, row[4]);
        assert_eq!(lo.parse::<f64>().unwrap(), p.min, "{}", p.path);
        assert_eq!(hi.parse::<f64>().unwrap(), p.max, "{}", p.path);
        assert_eq!(row[5], p.meaning, "{}", p.path);
        assert_eq!(row[6], p.source, "{}", p.path);
    }
}

/// A drive-away of model No. 3 on the switchable mount with the valve controller
/// in the loop: idle at 800 rpm for 1 s, then to 2000 rpm in 2 s. The controller
/// runs every 10 ms on the engine speed; the plant steps at 20 µs. Returns the
/// RMS transmitted force over 0.5–1 s (idle), its peak over 1–3 s, and the
/// commands' change times.
fn drive_away(switchable: bool, track: TrackRaw<f64>) -> (f64, f64, Vec<(f64, f64)>) {
    use hemopt_core::control::{Schedule, SwitchController};
    let profile = SpeedProfile::run_up(800.0, 2000.0, 1.0, 2.0)
        .unwrap()
        .with_fade_in(0.1)
        .unwrap();
    let single = SingleMount::new(
        HemParams::new(HemRaw::baseline()).unwrap(),
        46.5,
        forcing(),
        profile,
    )
    .unwrap();
    let sw = SwitchableSingle::new(single, Track::new(track).unwrap());
    let schedule = Schedule {
        road: None,
        ..Schedule::baseline()
    };
    let mut ctl = SwitchController::<f64>::new(&schedule).unwrap();
    let mut integ = fixed(RosenbrockMethod::Ros23, SwitchableSolve::default());
    let (mut t, mut y) = (0.0, [0.0; SWITCHABLE_STATES]);
    let (mut idle2, mut n_idle, mut peak) = (0.0, 0u32, 0.0f64);
    let mut changes = Vec::new();
    let mut last = 0.0;
    for period in 0..300u32 {
        let t0 = f64::from(period) * 0.01;
        let c = if switchable {
            ctl.step(profile.rpm(t0), 0.0)
        } else {
            0.0
        };
        if c != last {
            changes.push((t0, c));
            integ.restart();
            last = c;
        }
        let m = sw.with_command(c);
        for k in 1..=20 {
            integ
                .advance(&m, &mut t, &mut y, t0 + f64::from(k) * 5e-4)
                .unwrap();
            let f = m.output(t, &y);
            if (0.5..=1.0).contains(&t) {
                idle2 += f * f;
                n_idle += 1;
            } else if t > 1.0 {
                peak = peak.max(f.abs());
            }
        }
    }
    ((idle2 / f64::from(n_idle)).sqrt(), peak, changes)
}

#[test]
fn in_the_loop_the_valve_opens_at_idle_and_closes_in_the_drive_away() {
    let (idle_passive, peak_passive, none) = drive_away(false, TrackRaw::baseline());
    let (idle_switch, peak_switch, changes) = drive_away(true, TrackRaw::baseline());
    // A longer track than the built-in one, for comparison.
    let b = HemRaw::<f64>::baseline();
    let longer = TrackRaw {
        i_s: 0.5 * b.i_i,
        r_s: 0.1 * b.r_i,
        ..TrackRaw::baseline()
    };
    let (idle_longer, peak_longer, _) = drive_away(true, longer);
    println!(
        "with I_s = 0.5 I_i, R_s = 0.1 R_i: idle RMS force {idle_longer:.3} N, peak 1–3 s \
         {peak_longer:.3} N"
    );
    println!(
        "model No. 3 drive-away: idle RMS force {idle_passive:.3} N sealed, {idle_switch:.3} N \
         switched; peak 1–3 s {peak_passive:.3} N sealed, {peak_switch:.3} N switched; \
         commands {changes:?}"
    );
    assert!(none.is_empty());
    // Opened at once, closed at the first period at or above 1000 rpm:
    // 800 + 600 (t − 1) ≥ 1000 from t = 1.34 s on the 10 ms grid.
    assert_eq!(changes.len(), 2, "{changes:?}");
    assert_eq!(changes[0], (0.0, 1.0));
    assert!(
        (changes[1].0 - 1.34).abs() < 1e-9 && changes[1].1 == 0.0,
        "{changes:?}"
    );
    assert!(idle_switch.is_finite() && peak_switch.is_finite());
}

#[test]
fn the_schedule_table_of_the_docs_is_the_built_in_schedule() {
    use hemopt_core::control::Schedule;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../docs/parameters.md"
    ))
    .expect("docs/parameters.md");
    let s = Schedule::baseline();
    let road = s.road.expect("the built-in schedule tells the road");
    let want = [
        ("switch.open_below_rpm", s.open_below_rpm),
        ("switch.hysteresis_rpm", s.hysteresis_rpm),
        ("switch.dwell_s", s.dwell_s),
        ("switch.period_s", s.period_s),
        ("switch.road_accel_m_s2", road.accel_m_s2),
        ("switch.road_hold_s", road.hold_s),
    ];
    for (key, value) in want {
        let row = text
            .lines()
            .find(|l| l.starts_with(&format!("| `{key}` ")))
            .unwrap_or_else(|| panic!("no row for {key}"));
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        assert_eq!(cells[2].parse::<f64>().unwrap(), value, "{key}");
    }
    // Each range: a value just outside is refused, naming the field.
    use hemopt_core::control::SwitchController;
    let mut bad = s;
    bad.open_below_rpm = 2.0e4 + 1.0;
    assert_eq!(
        SwitchController::<f32>::new(&bad).unwrap_err().field,
        "switch.open_below_rpm"
    );
    let mut bad = s;
    bad.period_s = 0.99e-5;
    assert_eq!(
        SwitchController::<f32>::new(&bad).unwrap_err().field,
        "switch.period_s"
    );
}
