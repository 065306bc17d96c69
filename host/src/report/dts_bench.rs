//! What `hemopt dts-bench` prints, from its [`BenchReport`].

use std::fmt::Write as _;

use crate::dtsbench::BenchReport;

/// The text: the runs, the success rate, the evaluations and the mean error.
pub fn text(r: &BenchReport) -> String {
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.1}"));
    let mut s = String::new();
    let _ = writeln!(
        s,
        "DTS on {} ({}, {} variables): {} runs from seed {}{}",
        r.function,
        r.label,
        r.dimension,
        r.runs,
        r.seed,
        r.budget
            .map_or(String::new(), |b| format!(", budget {b} per run"))
    );
    let _ = writeln!(
        s,
        "  success rate             {:.1} % ({} runs)",
        100.0 * r.success_rate,
        r.successes
    );
    let _ = writeln!(
        s,
        "  evaluations to success   mean {}, median {}",
        opt(r.mean_evaluations),
        opt(r.median_evaluations)
    );
    let _ = writeln!(
        s,
        "  evaluations per run      mean {:.1}",
        r.mean_total_evaluations
    );
    let _ = writeln!(s, "  error |f_best - f*|      mean {:.3e}", r.mean_error);
    s
}
