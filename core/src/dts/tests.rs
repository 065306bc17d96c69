//! Tests of the DTS state machine: box, budget, memory bounds, determinism,
//! separation of the local optima, non-finite values and a blocking
//! statistical check on easy functions.

extern crate std;

use std::vec::Vec;

use super::*;
use crate::testfns;
use rand_xoshiro::Xoshiro256PlusPlus;

type D64<const N: usize> = Dts<f64, N, 24, 64, 8, Xoshiro256PlusPlus>;

/// Drive `dts` serially with `f`; every asked point goes to `seen`.
fn drive<R, const N: usize, const L: usize, const V: usize, const K: usize, G>(
    dts: &mut Dts<R, N, L, V, K, G>,
    f: impl Fn(&[R; N]) -> R,
    mut seen: impl FnMut(&[R; N], &Dts<R, N, L, V, K, G>),
) -> Termination
where
    R: Real,
    G: RngCore,
{
    loop {
        match dts.ask() {
            Ask::Point(x) => {
                seen(&x, dts);
                dts.tell(f(&x)).unwrap();
            }
            Ask::Done(t) => return t,
            Ask::Wait => panic!("Wait with nothing outstanding"),
        }
    }
}

fn bounds<const N: usize>(t: &testfns::TestFunction) -> ([f64; N], [f64; N]) {
    let mut lo = [0.0; N];
    let mut hi = [0.0; N];
    lo.copy_from_slice(t.lower);
    hi.copy_from_slice(t.upper);
    (lo, hi)
}

fn run64<const N: usize>(name: &str, seed: u64, cfg: DtsConfig<f64>) -> (D64<N>, Vec<[f64; N]>) {
    let t = testfns::by_name(name).unwrap();
    let (lo, hi) = bounds::<N>(t);
    let mut dts = D64::<N>::with_seed(lo, hi, cfg, seed).unwrap();
    let mut pts = Vec::new();
    drive(&mut dts, |x| t.value(x), |x, _| pts.push(*x));
    (dts, pts)
}

#[test]
fn asked_points_never_leave_the_box() {
    for seed in 0..5 {
        let (_, pts) = run64::<2>("branin", seed, DtsConfig::for_dimension(2));
        let t = testfns::by_name("branin").unwrap();
        for p in &pts {
            for ((&v, &l), &u) in p.iter().zip(t.lower).zip(t.upper) {
                assert!(l <= v && v <= u, "{p:?} outside the box");
            }
        }
        let (_, pts) = run64::<4>("shekel5", seed, DtsConfig::for_dimension(4));
        assert!(pts
            .iter()
            .all(|p| p.iter().all(|&v| (0.0..=10.0).contains(&v))));
    }
    // f32 on an odd, narrow box whose optimum sits on a corner.
    let lo = [1.0f32, -3.0, 0.5];
    let hi = [1.5f32, -2.9, 7.0];
    let mut dts: Dts<f32, 3> = Dts::with_seed(lo, hi, DtsConfig::for_dimension(3), 9).unwrap();
    drive(
        &mut dts,
        |x| -(x[0] + x[1] + x[2]),
        |x, _| {
            for i in 0..3 {
                assert!(lo[i] <= x[i] && x[i] <= hi[i], "{x:?}");
            }
        },
    );
}

#[test]
fn memories_never_exceed_their_capacity() {
    let mut cfg = DtsConfig::<f64>::for_dimension(3);
    cfg.tabu_size = 4; // the capacities below: every list fills and evicts
    cfg.vrl_size = 3;
    cfg.main_iterations = 30;
    let t = testfns::by_name("hartmann3").unwrap();
    let (lo, hi) = bounds::<3>(t);
    let mut dts: Dts<f64, 3, 4, 3, 2, Xoshiro256PlusPlus> = Dts::with_seed(lo, hi, cfg, 3).unwrap();
    let mut full = (false, false);
    drive(
        &mut dts,
        |x| t.value(x),
        |_, d| {
            let m = d.memory();
            assert!(m.tabu <= 4 && m.vrl <= 3 && m.optima <= 2, "{m:?}");
            full.0 |= m.tabu == 4;
            full.1 |= m.vrl == 3;
        },
    );
    assert!(
        full.0 && full.1,
        "the lists never filled: eviction untested"
    );
    assert!(dts.local_optima().len() <= 2);
}

#[test]
fn same_seed_gives_bit_identical_points_and_other_seeds_differ() {
    let cfg = DtsConfig::for_dimension(4);
    let (a, pa) = run64::<4>("shekel7", 42, cfg);
    let (b, pb) = run64::<4>("shekel7", 42, cfg);
    let (_, pc) = run64::<4>("shekel7", 43, cfg);
    assert_eq!(pa.len(), pb.len());
    for (x, y) in pa.iter().zip(pb.iter()) {
        for (u, v) in x.iter().zip(y.iter()) {
            assert_eq!(u.to_bits(), v.to_bits());
        }
    }
    assert_eq!(a.best(), b.best());
    assert_eq!(a.local_optima(), b.local_optima());
    assert_ne!(pa.first(), pc.first());
}

#[test]
fn batch_asking_gives_the_same_run_as_one_by_one() {
    let t = testfns::by_name("hartmann3").unwrap();
    let (lo, hi) = bounds::<3>(t);
    let cfg = DtsConfig::for_dimension(3);
    let (serial, ps) = run64::<3>("hartmann3", 5, cfg);
    let mut dts = D64::<3>::with_seed(lo, hi, cfg, 5).unwrap();
    let mut pb = Vec::new();
    let mut biggest = 0;
    loop {
        let k = dts.batch_remaining();
        biggest = biggest.max(k);
        let mut batch = Vec::new();
        for _ in 0..k {
            match dts.ask() {
                Ask::Point(x) => batch.push(x),
                other => panic!("{other:?} inside a batch"),
            }
        }
        if batch.is_empty() {
            match dts.ask() {
                Ask::Done(_) => break,
                Ask::Point(x) => batch.push(x),
                Ask::Wait => panic!("Wait with nothing outstanding"),
            }
        } else {
            assert_eq!(dts.ask(), Ask::Wait, "more than batch_remaining handed out");
        }
        for x in &batch {
            pb.push(*x);
        }
        for x in &batch {
            dts.tell(t.value(x)).unwrap();
        }
    }
    assert!(biggest >= 3, "no batch of independent points");
    assert_eq!(ps, pb);
    assert_eq!(serial.best(), dts.best());
}

#[test]
fn budget_is_respected_exactly_in_every_phase() {
    for budget in [1u64, 2, 7, 50, 333, 1200, 2500] {
        let mut cfg = DtsConfig::<f64>::for_dimension(3);
        cfg.budget = budget;
        let (dts, pts) = run64::<3>("hartmann3", budget, cfg);
        assert!(pts.len() as u64 <= budget, "{} > {budget}", pts.len());
        assert_eq!(dts.evaluations(), pts.len() as u64);
        match dts.termination() {
            Some(Termination::BudgetExhausted) => assert_eq!(pts.len() as u64, budget),
            Some(Termination::Completed) => {}
            other => panic!("{other:?}"),
        }
    }
    // Budgets that end inside intensification still report the best point.
    let mut cut_in_nm = 0;
    for budget in (150..=400).step_by(25) {
        let mut cfg = DtsConfig::<f64>::for_dimension(3);
        cfg.budget = budget;
        cfg.intensification_starts = 0; // one run, from the global best
        let t = testfns::by_name("hartmann3").unwrap();
        let (lo, hi) = bounds::<3>(t);
        let mut dts = D64::<3>::with_seed(lo, hi, cfg, 1).unwrap();
        let mut last = Stage::Start;
        drive(&mut dts, |x| t.value(x), |_, d| last = d.stage());
        assert!(dts.evaluations() <= budget);
        if dts.termination() == Some(Termination::BudgetExhausted) && last == Stage::Intensification
        {
            cut_in_nm += 1;
            assert_eq!(dts.evaluations(), budget);
            assert_eq!(
                dts.local_optima().first().map(|p| p.f),
                dts.best().map(|p| p.f)
            );
        }
    }
    assert!(cut_in_nm > 0, "no budget ended inside intensification");
}

#[test]
fn local_optima_are_pairwise_at_least_d_min_apart_in_design_units() {
    for (seed, d_min) in [(1u64, 0.2), (2, 1.0), (3, 3.0)] {
        let mut cfg = DtsConfig::<f64>::for_dimension(2);
        cfg.d_min = d_min;
        let (dts, _) = run64::<2>("shubert", seed, cfg);
        let opt = dts.local_optima();
        assert!(opt.len() >= 2, "only {} optima", opt.len());
        assert_eq!(opt.first().map(|p| p.f), dts.best().map(|p| p.f));
        for w in opt.windows(2) {
            assert!(w[0].f <= w[1].f);
        }
        for (i, a) in opt.iter().enumerate() {
            for b in opt.iter().skip(i + 1) {
                let d = ((a.x[0] - b.x[0]).powi(2) + (a.x[1] - b.x[1]).powi(2)).sqrt();
                assert!(d >= d_min, "{a:?} and {b:?} are {d} apart");
            }
        }
    }
}

#[test]
fn table_one_gets_a_global_and_four_local_optima_in_five_variables() {
    // Five design ratios in [0.5, 2] (the HEM study's box); a tilted egg-crate
    // with minima about 0.5 apart along every axis.
    let lo = [0.5f32; 5];
    let hi = [2.0f32; 5];
    let f = |x: &[f32; 5]| -> f32 {
        x.iter()
            .map(|&v| 0.2 * (v - 1.25) * (v - 1.25) - 0.1 * (4.0 * core::f32::consts::PI * v).cos())
            .sum()
    };
    for seed in 0..3 {
        let mut dts: Dts<f32, 5> =
            Dts::with_seed(lo, hi, DtsConfig::for_dimension(5), seed).unwrap();
        drive(&mut dts, f, |_, _| {});
        let opt = dts.local_optima();
        assert!(opt.len() >= 5, "seed {seed}: only {} optima", opt.len());
        for (i, a) in opt.iter().enumerate() {
            for b in opt.iter().skip(i + 1) {
                let d2: f32 =
                    a.x.iter()
                        .zip(b.x.iter())
                        .map(|(p, q)| (p - q) * (p - q))
                        .sum();
                assert!(d2.sqrt() >= 0.2);
            }
        }
    }
}

#[test]
fn non_finite_values_are_treated_as_worst() {
    let t = testfns::by_name("branin").unwrap();
    let (lo, hi) = bounds::<2>(t);
    let values = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for (k, bad) in values.into_iter().enumerate() {
        let mut dts = D64::<2>::with_seed(lo, hi, DtsConfig::for_dimension(2), k as u64).unwrap();
        // Non-finite on the left third of the box.
        drive(
            &mut dts,
            |x| if x[0] < 0.0 { bad } else { t.value(x) },
            |_, _| {},
        );
        let b = dts.best().unwrap();
        assert!(b.f.is_finite() && b.x[0] >= 0.0, "{b:?}");
        assert!(t.is_success(b.f) || b.f < 1.0, "{b:?}");
        for p in dts.local_optima() {
            assert!(p.f.is_finite());
        }
    }
    // Everywhere non-finite: the run still ends, with the worst value.
    let mut dts = D64::<2>::with_seed(lo, hi, DtsConfig::for_dimension(2), 0).unwrap();
    assert_eq!(
        drive(&mut dts, |_| f64::NAN, |_, _| {}),
        Termination::Completed
    );
    assert_eq!(dts.best().map(|p| p.f), Some(f64::MAX));
}

#[test]
fn misuse_of_tell_is_an_error_not_a_panic() {
    let mut dts: Dts<f64, 2> =
        Dts::with_seed([0.0; 2], [1.0; 2], DtsConfig::for_dimension(2), 0).unwrap();
    assert_eq!(dts.tell(1.0), Err(TellError::NothingAsked));
    let mut cfg = DtsConfig::for_dimension(2);
    cfg.budget = 1;
    let mut dts: Dts<f64, 2> = Dts::with_seed([0.0; 2], [1.0; 2], cfg, 0).unwrap();
    assert!(matches!(dts.ask(), Ask::Point(_)));
    assert_eq!(dts.ask(), Ask::Wait);
    dts.tell(1.0).unwrap();
    assert_eq!(dts.ask(), Ask::Done(Termination::BudgetExhausted));
    assert_eq!(dts.tell(1.0), Err(TellError::Finished));
}

#[test]
fn target_value_stops_the_run() {
    let mut cfg = DtsConfig::<f64>::for_dimension(2);
    cfg.target = Some(0.5);
    let (dts, _) = run64::<2>("branin", 4, cfg);
    assert_eq!(dts.termination(), Some(Termination::TargetReached));
    assert!(dts.best().unwrap().f <= 0.5);
}

#[test]
fn a_given_start_is_the_first_point_and_is_checked() {
    let t = testfns::by_name("branin").unwrap();
    let (lo, hi) = bounds::<2>(t);
    let cfg = DtsConfig::<f64>::for_dimension(2);
    let start = [9.0, 2.5];
    let mut dts = D64::<2>::with_seed(lo, hi, cfg, 3)
        .unwrap()
        .starting_at(start)
        .unwrap();
    let mut pts = Vec::new();
    drive(&mut dts, |x| t.value(x), |x, _| pts.push(*x));
    let first = pts[0];
    assert!((first[0] - start[0]).abs() < 1e-12 && (first[1] - start[1]).abs() < 1e-12);
    // The run without the start begins elsewhere and both respect the budget.
    let (_, free) = run64::<2>("branin", 3, cfg);
    assert_ne!(free[0], pts[0]);
    let e = D64::<2>::with_seed(lo, hi, cfg, 3)
        .unwrap()
        .starting_at([hi[0] + 1.0, 2.5])
        .unwrap_err();
    assert_eq!(e.field, "dts.start");
    let mut running = D64::<2>::with_seed(lo, hi, cfg, 3).unwrap();
    assert!(matches!(running.ask(), Ask::Point(_)));
    assert_eq!(running.starting_at(start).unwrap_err().field, "dts.start");
}

#[test]
fn invalid_boxes_and_parameters_are_rejected() {
    let cfg = DtsConfig::<f64>::for_dimension(2);
    let e = Dts::<f64, 2>::with_seed([0.0, 1.0], [1.0, 1.0], cfg, 0).unwrap_err();
    assert_eq!(e.field, "dts.upper");
    let e = Dts::<f64, 2>::with_seed([0.0, f64::NAN], [1.0, 1.0], cfg, 0).unwrap_err();
    assert_eq!(e.field, "dts.lower");
    let mut bad = cfg;
    bad.budget = 0;
    assert_eq!(
        Dts::<f64, 2>::with_seed([0.0; 2], [1.0; 2], bad, 0)
            .unwrap_err()
            .field,
        "dts.budget"
    );
    let mut bad = cfg;
    bad.step_max = 0.01;
    assert_eq!(
        Dts::<f64, 2>::with_seed([0.0; 2], [1.0; 2], bad, 0)
            .unwrap_err()
            .field,
        "dts.step_max"
    );
}

#[test]
fn memory_sizes_above_their_capacity_are_rejected_not_clamped() {
    type Small = Dts<f64, 3, 4, 3, 2>;
    let mut cfg = DtsConfig::<f64>::for_dimension(3);
    cfg.tabu_size = 4;
    cfg.vrl_size = 3;
    assert!(Small::with_seed([0.0; 3], [1.0; 3], cfg, 0).is_ok());
    for (tabu, vrl, field, capacity) in [
        (5, 3, "dts.tabu_size", 4.0),
        (100, 3, "dts.tabu_size", 4.0),
        (4, 4, "dts.vrl_size", 3.0),
        (4, 1_000_000_000, "dts.vrl_size", 3.0),
        (0, 3, "dts.tabu_size", 4.0),
    ] {
        cfg.tabu_size = tabu;
        cfg.vrl_size = vrl;
        let e = Small::with_seed([0.0; 3], [1.0; 3], cfg, 0).unwrap_err();
        assert_eq!((e.field, e.min, e.max), (field, 1.0, capacity), "{e}");
    }
    // The defaults for eight variables ask for a tabu list of 18: more than the
    // default capacity of 16.
    let e =
        Dts::<f64, 8>::with_seed([0.0; 8], [1.0; 8], DtsConfig::for_dimension(8), 0).unwrap_err();
    assert_eq!((e.field, e.value, e.max), ("dts.tabu_size", 18.0, 16.0));
}

#[test]
fn next_batch_gives_the_run_of_the_ask_tell_loop() {
    for (seed, budget) in [(5u64, 50_000u64), (6, 333), (7, 1)] {
        let mut cfg = DtsConfig::for_dimension(3);
        cfg.budget = budget;
        let t = testfns::by_name("hartmann3").unwrap();
        let (serial, ps) = run64::<3>("hartmann3", seed, cfg);
        let (lo, hi) = bounds::<3>(t);
        // Whole batches told at once, and batches evaluated point by point.
        for by_point in [false, true] {
            let mut dts = D64::<3>::with_seed(lo, hi, cfg, seed).unwrap();
            let mut pb = Vec::new();
            let termination = loop {
                match dts.next_batch() {
                    Next::Batch(b) => {
                        assert!(!b.is_empty());
                        let xs: Vec<[f64; 3]> = b.points().collect();
                        assert_eq!(xs.len(), b.len());
                        if by_point {
                            let mut k = 0;
                            b.evaluate(|x| {
                                assert_eq!(*x, xs[k]);
                                k += 1;
                                t.value(x)
                            });
                        } else {
                            b.tell_all(xs.iter().map(|x| t.value(x)));
                        }
                        pb.extend(xs);
                    }
                    Next::Done(t) => break t,
                }
            };
            assert_eq!(ps, pb);
            assert_eq!(Some(termination), serial.termination());
            assert_eq!(serial.best(), dts.best());
            assert_eq!(serial.local_optima(), dts.local_optima());
            assert_eq!(serial.evaluations(), dts.evaluations());
        }
    }
}

#[test]
fn an_untold_batch_is_handed_out_again_and_missing_values_count_as_worst() {
    let cfg = DtsConfig::for_dimension(2);
    let mut dts = D64::<2>::with_seed([0.0; 2], [1.0; 2], cfg, 3).unwrap();
    // The start point, then the two coordinate points of the first step.
    match dts.next_batch() {
        Next::Batch(b) => b.tell_all([1.0]),
        Next::Done(t) => panic!("{t:?}"),
    }
    let first: Vec<[f64; 2]> = match dts.next_batch() {
        Next::Batch(b) => b.points().collect(),
        Next::Done(t) => panic!("{t:?}"),
    };
    assert_eq!(first.len(), 2);
    assert_eq!(dts.evaluations(), 3);
    assert_eq!(dts.ask(), Ask::Wait);
    match dts.next_batch() {
        Next::Batch(b) => {
            assert_eq!(b.points().collect::<Vec<_>>(), first);
            // One value for two points: the second counts as the worst.
            b.tell_all([0.5]);
        }
        Next::Done(t) => panic!("{t:?}"),
    }
    assert_eq!(dts.evaluations(), 3);
    assert_eq!(dts.best().map(|p| (p.x, p.f)), Some((first[0], 0.5)));
    // An asked point is answered through the next batch.
    let Ask::Point(x) = dts.ask() else {
        panic!("no point")
    };
    match dts.next_batch() {
        Next::Batch(b) => {
            assert_eq!(b.points().next(), Some(x));
            assert_eq!(b.len(), 2);
            b.tell_all([f64::NAN; 8]);
        }
        Next::Done(t) => panic!("{t:?}"),
    }
}

#[test]
fn the_f32_five_variable_machine_fits_its_documented_size() {
    let size = core::mem::size_of::<Dts<f32, 5>>();
    assert!(
        size <= DTS_F32_5_SIZE_BOUND,
        "{size} > {DTS_F32_5_SIZE_BOUND}"
    );
    const { assert!(DTS_F32_5_SIZE_BOUND < 4096) };
}

#[test]
fn easy_functions_succeed_in_nine_of_ten_seeds() {
    for name in ["branin", "goldstein-price", "zakharov2"] {
        let t = testfns::by_name(name).unwrap();
        let mut ok = 0;
        for seed in 0..30 {
            let (dts, _) = run64::<2>(name, 1000 + seed, DtsConfig::for_dimension(2));
            ok += usize::from(t.is_success(dts.best().unwrap().f));
        }
        assert!(ok >= 27, "{name}: {ok}/30");
    }
}

#[test]
fn f32_search_finds_the_branin_optimum() {
    let t = testfns::by_name("branin").unwrap();
    let lo = [-5.0f32, 0.0];
    let hi = [10.0f32, 15.0];
    let mut ok = 0;
    for seed in 0..10 {
        let mut dts: Dts<f32, 2> =
            Dts::with_seed(lo, hi, DtsConfig::for_dimension(2), seed).unwrap();
        drive(&mut dts, |x| testfns::branin(x), |_, _| {});
        let b = dts.best().unwrap();
        let f64_value = t.value(&[f64::from(b.x[0]), f64::from(b.x[1])]);
        ok += usize::from((f64_value - t.f_star).abs() < 1e-3);
    }
    assert!(ok >= 9, "{ok}/10");
}
