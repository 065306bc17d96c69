//! Progress a person can read: one labelled line per job on standard error,
//! drawn only when standard error is a terminal and the run is not `--json`
//! ([`wanted`]); otherwise nothing is drawn and a bar costs two atomic
//! operations per tick.
//!
//! - [`Progress`]: the bars of one run, drawn together (indicatif's
//!   `MultiProgress`), so that concurrent jobs — the three optimizations of
//!   `reproduce` — each keep their own line instead of overwriting one another;
//! - [`Bar`]: one job's line. An optimization ([`Progress::optimization`]) shows
//!   its model, the evaluations done of the budget, the best objective so far
//!   with its unit and its improvement over the baseline, and the time left at
//!   that pace; a count ([`Progress::count`]) shows independent points done of
//!   their total (steady-state runs, frequencies, benchmark runs) and the time
//!   left. A bar is cleared when it is dropped, finished or not.
//!
//! The command line makes the [`Progress`] of a run; domain modules take a
//! `&Progress` or a `&Bar` and tick it, never asking whether anyone watches.
//! Notes between stages go through [`Progress::note`], above the bars.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use hemopt_core::objective::improvement_percent;
use indicatif::{
    HumanDuration, MultiProgress, ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle,
};

/// How often a bar is redrawn when nothing moves, so that the elapsed time and
/// the time left stay current during long evaluations.
const STEADY_TICK: Duration = Duration::from_secs(1);

/// The line of an optimization: `model No. 2 [====>    ] 120/300 evaluations,
/// best 1.234e2 N^2, improvement 12.3 %, 40s left`.
const OPTIMIZATION_TEMPLATE: &str = "{prefix} [{bar:16}] {pos}/{len} evaluations, {msg}, {left}";

/// The line of a count: `parameter study [====>    ] 12/66 steady-state runs,
/// 20s elapsed, 1m left`.
const COUNT_TEMPLATE: &str = "{prefix} [{bar:16}] {pos}/{len} {msg}, {elapsed} elapsed, {left}";

/// The time left at the pace so far; unknown before the first point is done.
fn time_left(state: &ProgressState, w: &mut dyn std::fmt::Write) {
    let _ = if state.pos() == 0 {
        w.write_str("time left unknown")
    } else {
        write!(w, "{:#} left", HumanDuration(state.eta()))
    };
}

/// Whether a run shows progress: standard error is a terminal and the run is
/// not `--json`.
pub fn wanted(json: bool) -> bool {
    !json && std::io::stderr().is_terminal()
}

/// The progress display of one run.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    multi: Option<MultiProgress>,
}

impl Progress {
    /// Nothing drawn.
    pub fn hidden() -> Self {
        Progress { multi: None }
    }

    /// The display of a run: bars on standard error when [`wanted`], hidden
    /// otherwise.
    pub fn for_run(json: bool) -> Self {
        if wanted(json) {
            Self::to(ProgressDrawTarget::stderr())
        } else {
            Self::hidden()
        }
    }

    /// Bars drawn to `target`.
    pub fn to(target: ProgressDrawTarget) -> Self {
        Progress {
            multi: Some(MultiProgress::with_draw_target(target)),
        }
    }

    /// Whether anything is drawn.
    pub fn is_shown(&self) -> bool {
        self.multi.is_some()
    }

    /// A note on standard error above the bars (nothing when hidden).
    pub fn note(&self, text: &str) {
        if let Some(m) = &self.multi {
            m.suspend(|| crate::output::stdout::note(text));
        }
    }

    /// The bar of an optimization of model No. `model` with `budget`
    /// evaluations, whose objective is in `unit`; fed by [`Bar::baseline`] and
    /// [`Bar::evaluated`]. Bars are drawn in the order they are made.
    pub fn optimization(&self, model: u8, budget: u64, unit: &'static str) -> Bar {
        let mut bar = self.bar(
            format!("model No. {model}"),
            budget,
            OPTIMIZATION_TEMPLATE,
            "best -".to_string(),
        );
        bar.unit = unit;
        bar
    }

    /// The bar of `total` independent points of a job named `label`, each one
    /// of `items` (e.g. "steady-state runs"); fed by [`Bar::inc`].
    pub fn count(&self, label: &str, total: u64, items: &str) -> Bar {
        self.bar(label.to_string(), total, COUNT_TEMPLATE, items.to_string())
    }

    fn bar(&self, prefix: String, total: u64, template: &str, message: String) -> Bar {
        let shown = self.multi.as_ref().map(|m| {
            // Styled before it is added, so that its first frame is whole.
            let b = m.add(styled(total, template, prefix, message));
            b.enable_steady_tick(STEADY_TICK);
            (b, m.clone())
        });
        Bar {
            shown,
            best: AtomicU64::new(f64::INFINITY.to_bits()),
            baseline: AtomicU64::new(f64::NAN.to_bits()),
            unit: "",
        }
    }
}

/// A bar of `total` points drawn nowhere yet, with its line's `template`,
/// `prefix` and first `message`.
fn styled(total: u64, template: &str, prefix: String, message: String) -> ProgressBar {
    let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
    if let Ok(style) = ProgressStyle::with_template(template) {
        b.set_style(style.progress_chars("=> ").with_key("left", time_left));
    }
    b.set_prefix(prefix);
    b.set_message(message);
    b
}

/// One job's line (see [`Progress`]); cleared and removed when dropped.
#[derive(Debug)]
pub struct Bar {
    shown: Option<(ProgressBar, MultiProgress)>,
    /// The smallest finite value told so far (bits of an `f64`).
    best: AtomicU64,
    /// The baseline design's objective (bits of an `f64`; NaN before it is known).
    baseline: AtomicU64,
    unit: &'static str,
}

impl Bar {
    /// A bar that draws nothing.
    pub fn hidden() -> Self {
        Progress::hidden().count("", 0, "")
    }

    /// One more point done (any thread).
    pub fn inc(&self) {
        if let Some((b, _)) = &self.shown {
            b.inc(1);
        }
    }

    /// The objective of the baseline design, against which the best is told as
    /// an improvement.
    pub fn baseline(&self, objective: f64) {
        self.baseline.store(objective.to_bits(), Ordering::Relaxed);
    }

    /// The optimization has made `done` evaluations; the last gave `value`
    /// (non-finite values, i.e. failed evaluations, are not a best).
    pub fn evaluated(&self, done: u64, value: f64) {
        let Some((b, _)) = &self.shown else {
            return;
        };
        let improved = value.is_finite()
            && self
                .best
                .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |bits| {
                    (value < f64::from_bits(bits)).then_some(value.to_bits())
                })
                .is_ok();
        if improved {
            b.set_message(self.best_text(value));
        }
        b.set_position(done);
    }

    /// The smallest finite value told by [`Bar::evaluated`] (∞ before any).
    pub fn best(&self) -> f64 {
        f64::from_bits(self.best.load(Ordering::Relaxed))
    }

    fn best_text(&self, value: f64) -> String {
        let mut s = format!("best {value:.3e} {}", self.unit);
        let base = f64::from_bits(self.baseline.load(Ordering::Relaxed));
        if base.is_finite() && base > 0.0 {
            s.push_str(&format!(
                ", improvement {:.1} %",
                improvement_percent(base, value)
            ));
        }
        s
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        if let Some((b, m)) = &self.shown {
            b.finish_and_clear();
            m.remove(b);
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use indicatif::TermLike;
    use std::sync::{Arc, Mutex};

    /// A terminal that keeps what is written to it.
    #[derive(Debug, Clone, Default)]
    struct Recorder(Arc<Mutex<String>>);

    impl TermLike for Recorder {
        fn width(&self) -> u16 {
            200
        }
        fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn write_line(&self, s: &str) -> std::io::Result<()> {
            self.write_str(s)
        }
        fn write_str(&self, s: &str) -> std::io::Result<()> {
            self.0.lock().unwrap().push_str(s);
            Ok(())
        }
        fn clear_line(&self) -> std::io::Result<()> {
            Ok(())
        }
        fn flush(&self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// The line `bar`'s style draws for its state now (on a terminal of 200
    /// columns), trailing blanks removed.
    fn line(bar: &ProgressBar) -> String {
        let term = Recorder::default();
        let b = styled(
            bar.length().unwrap(),
            if bar.message().starts_with("best") {
                OPTIMIZATION_TEMPLATE
            } else {
                COUNT_TEMPLATE
            },
            bar.prefix(),
            bar.message(),
        );
        b.set_position(bar.position());
        b.set_draw_target(ProgressDrawTarget::term_like(Box::new(term.clone())));
        b.tick();
        let text = term.0.lock().unwrap().trim_end().to_string();
        text
    }

    fn shown(bar: &Bar) -> &ProgressBar {
        &bar.shown.as_ref().unwrap().0
    }

    #[test]
    fn both_templates_are_valid() {
        for t in [OPTIMIZATION_TEMPLATE, COUNT_TEMPLATE] {
            assert!(ProgressStyle::with_template(t).is_ok(), "{t}");
        }
    }

    #[test]
    fn concurrent_optimizations_each_keep_their_line_with_model_budget_best_and_unit() {
        let p = Progress::to(ProgressDrawTarget::hidden());
        let b1 = p.optimization(1, 300, "(m/s^2)^2");
        let b2 = p.optimization(2, 200, "N^2");
        assert_eq!(
            line(shown(&b1)),
            "model No. 1 [                ] 0/300 evaluations, best -, time left unknown"
        );
        b1.baseline(2.0e-2);
        b2.baseline(4.0e2);
        std::thread::scope(|s| {
            s.spawn(|| {
                for (k, v) in [5.0e-2, 1.0e-2, f64::NAN, 3.0e-2].into_iter().enumerate() {
                    b1.evaluated(k as u64 + 1, v);
                }
            });
            s.spawn(|| {
                for (k, v) in [3.0e2, 1.0e2, f64::INFINITY, 2.0e2, 5.0e2]
                    .into_iter()
                    .enumerate()
                {
                    b2.evaluated(k as u64 + 1, v);
                }
            });
        });
        // The best is the smallest finite value told; the improvement is
        // 100·(baseline − best)/baseline: 50 % and 75 %.
        let l1 = line(shown(&b1));
        let l2 = line(shown(&b2));
        assert!(
            l1.starts_with("model No. 1 [") && l1.contains("] 4/300 evaluations, "),
            "{l1}"
        );
        assert!(
            l1.contains("evaluations, best 1.000e-2 (m/s^2)^2, improvement 50.0 %, "),
            "{l1}"
        );
        assert!(
            l2.starts_with("model No. 2 [") && l2.contains("] 5/200 evaluations, "),
            "{l2}"
        );
        assert!(
            l2.contains("evaluations, best 1.000e2 N^2, improvement 75.0 %, "),
            "{l2}"
        );
        assert!(l1.ends_with(" left") && l2.ends_with(" left"), "{l1}\n{l2}");
        assert_eq!((b1.best(), b2.best()), (1.0e-2, 1.0e2));
    }

    #[test]
    fn a_count_shows_points_done_of_their_total_from_any_thread() {
        let p = Progress::to(ProgressDrawTarget::hidden());
        let bar = p.count("parameter study", 66, "steady-state runs");
        std::thread::scope(|s| {
            for _ in 0..3 {
                s.spawn(|| (0..4).for_each(|_| bar.inc()));
            }
        });
        let l = line(shown(&bar));
        assert!(
            l.starts_with("parameter study [==") && l.contains("] 12/66 steady-state runs, "),
            "{l}"
        );
        assert!(l.contains(" elapsed, ") && l.ends_with(" left"), "{l}");
    }

    #[test]
    fn a_dropped_bar_leaves_the_display() {
        let p = Progress::to(ProgressDrawTarget::term_like(Box::new(Recorder::default())));
        let first = p.count("parameter study", 66, "steady-state runs");
        let second = p.count("Fig. 4", 4, "run-ups");
        let line_of_first = shown(&first).clone();
        assert!(!line_of_first.is_hidden());
        drop(first);
        // Finished, and no longer drawn by the display (removed from it); the
        // other bar stays.
        assert!(line_of_first.is_finished() && line_of_first.is_hidden());
        assert!(!shown(&second).is_hidden() && !shown(&second).is_finished());
    }

    #[test]
    fn hidden_bars_draw_nothing_and_keep_no_state() {
        let p = Progress::hidden();
        assert!(!p.is_shown());
        let b = p.optimization(3, 10, "N^2");
        b.baseline(1.0);
        b.evaluated(1, 0.5);
        b.inc();
        assert!(b.shown.is_none());
        // Nothing is tracked when nothing is drawn.
        assert_eq!(b.best(), f64::INFINITY);
        assert!(Bar::hidden().shown.is_none());
    }
}
