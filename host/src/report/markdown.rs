//! `report.md`: what the reproduction found, against the paper's published
//! figures, with Table I, the ranking of Fig. 3 and the figures linked.

use std::fmt::Write as _;

use hemopt_core::hem::DESIGN_NAMES;

use crate::config::Config;
use crate::error::bound;
use crate::reproduce::Reproduction;
use crate::study;

/// The paper's published figures (Table I) for the comparison in `report.md`.
const PAPER_MODEL1: f64 = 71.09;
const PAPER_MODEL2_G: f64 = 67.74;
const PAPER_MODEL2_AVG: f64 = 68.0;
const PAPER_MODEL3_G: f64 = 66.72;
const PAPER_MODEL3_AVG: f64 = 62.1;

/// `report.md`: the reproduction against the paper, in words and tables.
pub fn report(cfg: &Config, r: &Reproduction) -> String {
    let t = &r.table1;
    let g = |m: u8| {
        t.rows
            .iter()
            .find(|x| x.model == m && x.point == "G")
            .map_or(f64::NAN, |x| x.improvement_reference_percent)
    };
    let avg = |m: u8| {
        t.averages
            .iter()
            .find(|a| a.model == m)
            .map_or(f64::NAN, |a| a.improvement_reference_percent)
    };
    let count = |m: u8| {
        t.averages
            .iter()
            .find(|a| a.model == m)
            .map_or(0, |a| a.designs)
    };
    let (g1, g2, g3, a2, a3) = (g(1), g(2), g(3), avg(2), avg(3));
    let (n2, n3) = (count(2), count(3));
    let mut s = String::new();
    let _ = writeln!(s, "# hemopt reproduction of \"Optimization of Hydraulic Engine Mounts through Simplified and Full Vehicle models\"\n");
    let _ = writeln!(
        s,
        "Command: `hemopt reproduce{} --seed {}` (hemopt {}). Wall time {:.0} s on this machine ({} threads).\n",
        if r.quick { " --quick" } else { "" },
        r.seed,
        env!("CARGO_PKG_VERSION"),
        r.seconds,
        rayon::current_num_threads()
    );
    let rc = &cfg.run_up;
    let space = cfg
        .design_space()
        .unwrap_or_else(|_| crate::config::DesignSpace::paper());
    let bounds: Vec<String> = space
        .variables()
        .iter()
        .map(|v| {
            format!(
                "{} in [{}, {}]",
                v.spec.symbol,
                bound(v.lower),
                bound(v.upper)
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "Run-up {:.0} → {:.0} rpm over {} s after {} s at the start speed; objective: band-limited (0–{} Hz) mean square of the driver-seat vertical acceleration (model No. 1) or of the vertical force transmitted to the ground (models No. 2 and 3); design ratios {}; DTS budget {} evaluations per model ({} / {} / {} made).\n",
        rc.rpm_start, rc.rpm_end, rc.t_ramp_s, rc.t_settle_s, cfg.objective.cutoff_hz,
        bounds.join(", "),
        cfg.reproduce.budget, t.evaluations[0], t.evaluations[1], t.evaluations[2]
    );
    let _ = writeln!(
        s,
        "Baseline objectives (all ratios 1): model No. 1 {:.4e} (m/s²)², model No. 2 {:.4e} N², model No. 3 {:.4e} N².\n",
        t.baseline_objectives[0], t.baseline_objectives[1], t.baseline_objectives[2]
    );
    let _ = writeln!(s, "## Table I\n");
    s.push_str(&crate::report::table1::markdown(t));
    let _ = writeln!(s, "\n## Comparison with the paper\n");
    let _ = writeln!(s, "| quantity | paper | hemopt |\n|---|---|---|");
    let _ = writeln!(
        s,
        "| model No. 1, G, improvement | {PAPER_MODEL1:.2} % | {g1:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 2, G, in model No. 1 | {PAPER_MODEL2_G:.2} % | {g2:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 2, average (paper: of 5; here of {n2}), in model No. 1 | {PAPER_MODEL2_AVG:.1} % | {a2:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 3, G, in model No. 1 | {PAPER_MODEL3_G:.2} % | {g3:.2} % |"
    );
    let _ = writeln!(
        s,
        "| model No. 3, average (paper: of 5; here of {n3}), in model No. 1 | {PAPER_MODEL3_AVG:.1} % | {a3:.2} % |"
    );
    let _ = writeln!(
        s,
        "| loss against model No. 1 (model 2 / model 3 averages) | ≈ 3 % / ≈ 9 % | {:.2} % / {:.2} % |\n",
        g1 - a2,
        g1 - a3
    );
    // Plain statements, derived from the numbers.
    let _ = writeln!(s, "### What agrees and what does not\n");
    let verdict = |ok: bool| if ok { "agrees" } else { "does not agree" };
    let _ = writeln!(
        s,
        "- Optimizing the full vehicle improves its ride-comfort objective by {g1:.1} % (paper {PAPER_MODEL1:.1} %): the finding that optimization pays {}.",
        verdict(g1 > 10.0)
    );
    let order_ok = a2 >= a3;
    let _ = writeln!(
        s,
        "- The ordering model No. 2 ≥ model No. 3 as a stand-in for model No. 1 (paper: 68.0 % vs 62.1 %) {}: hemopt gives {a2:.1} % vs {a3:.1} %.",
        verdict(order_ok)
    );
    let _ = writeln!(
        s,
        "- The losses of the simplified models against model No. 1 are {:.1} % (model No. 2) and {:.1} % (model No. 3), against the paper's ≈ 3 % and ≈ 9 %.",
        g1 - a2,
        g1 - a3
    );
    if let Some(k) = t.variables.iter().position(|v| *v == "k_r") {
        let kr: Vec<String> = t
            .rows
            .iter()
            .filter(|x| x.point == "G")
            .filter_map(|x| x.ratios.get(k))
            .map(|r| format!("{r:.2}"))
            .collect();
        let _ = writeln!(
            s,
            "- The global optima put K_r at {} (paper: 0.51, 0.57, 0.51): a softer rubber is what every model asks for first.",
            kr.join(", ")
        );
    }
    for row in t.rows.iter().filter(|x| x.point == "G") {
        let Ok(kind) = crate::models::ModelKind::from_number(row.model) else {
            continue;
        };
        let notes =
            crate::design::bound_notes(&crate::design::describe(cfg, kind, &space, &row.ratios));
        if !notes.is_empty() {
            let _ = writeln!(
                s,
                "- Model No. {}'s global optimum: {}.",
                row.model,
                notes.join("; ")
            );
        }
    }
    let best_transfer = t
        .rows
        .iter()
        .filter(|x| x.model != 1)
        .map(|x| x.improvement_reference_percent)
        .fold(f64::NEG_INFINITY, f64::max);
    if best_transfer > g1 {
        let _ = writeln!(
            s,
            "- A transferred design beats model No. 1's own optimum in model No. 1 by {:.2} points: model No. 1's DTS run, with its budget of {} evaluations, did not find the global optimum of its own objective; the transferred point shows where it lies.",
            best_transfer - g1,
            cfg.reproduce.budget
        );
    } else {
        let _ = writeln!(
            s,
            "- No transferred design beats model No. 1's own optimum in model No. 1 (best transferred {best_transfer:.2} % vs {g1:.2} %)."
        );
    }
    let _ = writeln!(
        s,
        "\nWhy the numbers differ from the paper's: the paper publishes no parameter values; hemopt's mount, vehicle and V-4 engine are the documented baseline of `docs/parameters.md` (public NVHteam data and estimates), the run-up duration, band limit and decoupler end-stop constants are hemopt's documented choices (`docs/model.md`), and DTS is stochastic with a finite budget. The question the paper asks — does a simplified model deliver most of the full-vehicle optimum — is answered by the last column of Table I for this vehicle.\n"
    );
    let _ = writeln!(
        s,
        "## Fig. 3: parameter study (model No. 1, steady-state peak driver-seat acceleration)\n"
    );
    let (total, unsteady) = r
        .curves
        .iter()
        .flat_map(|c| &c.points)
        .fold((0, 0), |(t, u), p| (t + 1, u + usize::from(!p.steady)));
    let _ = writeln!(
        s,
        "Ranking by influence (mean |peak(×2) − peak(×0.5)| / peak(×1) over the speeds at which the three runs reached steady state; {unsteady} of {total} plotted points did not within the time limit: they are marked in the plots and left out here):\n"
    );
    let _ = writeln!(
        s,
        "| rank | parameter | influence | speeds used | speeds left out (unsteady) |\n|---|---|---|---|---|"
    );
    for (k, i) in r.ranking.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {} | {} |",
            k + 1,
            i.parameter,
            i.influence,
            i.speeds,
            i.unsteady_speeds
        );
    }
    for i in &r.infeasible {
        let _ = writeln!(
            s,
            "\n{} × {} is left out: {}.",
            i.parameter, i.factor, i.reason
        );
    }
    let design_set: Vec<&str> = DESIGN_NAMES.to_vec();
    let top5: Vec<&str> = r
        .ranking
        .iter()
        .take(5)
        .map(|i| i.parameter.as_str())
        .collect();
    let common = top5.iter().filter(|p| design_set.contains(p)).count();
    let _ = writeln!(
        s,
        "\nThe paper chose K_r, C_1, I_i, R_i and C_b as design variables; {common} of them are among hemopt's five most influential parameters ({}).\n",
        top5.join(", ")
    );
    for p in study::STUDY_PARAMETERS {
        let _ = writeln!(s, "![{p}](fig3-{p}.svg)");
    }
    let _ = writeln!(
        s,
        "\n## Fig. 4: driver-seat acceleration versus engine speed (model No. 1)\n"
    );
    let _ = writeln!(s, "![Fig. 4](fig4.svg)\n");
    let _ = writeln!(
        s,
        "Stage times: parameter study {:.0} s, optimizations {:.0} s, transfer to model No. 1 {:.0} s, Fig. 4 {:.0} s.",
        r.stage_seconds[0], r.stage_seconds[1], r.stage_seconds[2], r.stage_seconds[3]
    );
    s
}
