//! A design as text: each variable with its ratio and its physical value in the
//! model, and a sentence for each variable on a bound.

use std::fmt::Write as _;

use crate::design::{bound_notes, DesignVariable};

/// `K_r = 0.5 × baseline (each mount's rubber)`, one line per variable, then
/// the bound notes.
pub fn text(vars: &[DesignVariable]) -> String {
    let mut s = String::from("design (ratio to the baseline, value in this model):\n");
    for v in vars {
        let value = match v.value {
            Some(x) => format!("{x:.4e} {}", v.unit),
            None => "scales each mount's rubber stiffness".into(),
        };
        let _ = writeln!(s, "  {:<4} ratio {:<8.4} {value}", v.symbol, v.ratio);
    }
    for note in bound_notes(vars) {
        let _ = writeln!(s, "  note: {note}");
    }
    s
}

/// `static check: largest mount deflection 3.1 mm (mount 1; limit 8 mm): within
/// the travel` — or `beyond the travel: the engine would sit on its snubbers`.
pub fn static_line(c: &crate::modes::StaticCheck) -> String {
    format!(
        "static check ({}): largest mount deflection {:.2} mm (mount {}; limit {} mm): {}\n",
        if c.cases.len() > 1 {
            "weight and ± drive torque"
        } else {
            "weight"
        },
        c.max_deflection_mm,
        c.worst_mount,
        c.travel_limit_mm,
        if c.feasible {
            "within the travel"
        } else {
            "beyond the travel: the engine would sit on its snubbers"
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::config::DesignSpace;
    use crate::models::ModelKind;

    #[test]
    fn every_variable_has_a_line_and_a_bound_has_a_note() {
        let d = [0.5, 1.0, 1.0, 1.0, 1.0];
        let t = text(&crate::design::describe(
            &Config::default(),
            ModelKind::Single,
            &DesignSpace::paper(),
            &d,
        ));
        assert_eq!(t.lines().filter(|l| l.contains("ratio")).count(), 6, "{t}");
        assert!(t.contains("C_1  ratio 1.0000   2.0600e-11 m⁵/N"), "{t}");
        assert!(t.contains("note: K_r at its lower bound 0.5"), "{t}");
    }
}
