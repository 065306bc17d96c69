//! One design against the baseline (`hemopt objective`), for people: the
//! model and what it measures, the design, its static check, the objective
//! beside the baseline's and the improvement; under a low-speed duty, its
//! conditions and each mount's relative motion.

use std::fmt::Write as _;

use crate::assess::{Assessment, MountReport};

/// The assessment as text.
pub fn text(a: &Assessment) -> String {
    let mut s = String::new();
    let unit = a.objective_unit;
    match &a.duty_figures {
        None => {
            let _ = writeln!(s, "model No. {}: {}", a.model, a.signal);
        }
        Some(d) => {
            let _ = writeln!(
                s,
                "model No. {}, duty {}: {}",
                a.model,
                a.duty.name(),
                a.signal
            );
            let _ = writeln!(s, "  {}", d.conditions);
            if d.on_moving_base {
                let _ = writeln!(
                    s,
                    "  the base moves as model No. 1's body on this road with the baseline mounts"
                );
            }
        }
    }
    s.push_str(&super::design::text(&a.design));
    if let Some(c) = &a.static_check {
        s.push_str(&super::design::static_line(c));
    }
    let what = match &a.duty_figures {
        None => "objective (band-limited mean square)",
        Some(_) => "objective (W_k RMS)",
    };
    let w = what.len().max("baseline objective".len());
    let _ = writeln!(s, "{what:<w$} = {:.6e} {unit}", a.objective);
    let _ = writeln!(
        s,
        "{:<w$} = {:.6e} {unit}",
        "baseline objective", a.baseline_objective
    );
    let _ = writeln!(s, "{:<w$} = {:.3} %", "improvement", a.improvement_percent);
    if let Some(d) = &a.duty_figures {
        // Model No. 1's engine sits on its body; the others' on their base.
        let base = if a.model == 1 { "body" } else { "base" };
        mounts_text(&mut s, &d.mounts, base);
    }
    s
}

/// Each mount's relative motion against the baseline's, a line each.
fn mounts_text(s: &mut String, mounts: &[MountReport], base: &str) {
    let _ = writeln!(
        s,
        "mount relative motion along the axis, engine against {base} (RMS, peak):"
    );
    for m in mounts {
        let _ = writeln!(
            s,
            "  mount {} ({}): {:.4} mm, {:.4} mm (baseline {:.4} mm, {:.4} mm: {:+.1} %, {:+.1} %)",
            m.mount,
            m.name,
            m.relative_motion_rms_mm,
            m.relative_motion_peak_mm,
            m.baseline_relative_motion_rms_mm,
            m.baseline_relative_motion_peak_mm,
            m.rms_change_percent,
            m.peak_change_percent
        );
    }
}
