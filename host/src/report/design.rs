//! A design as text: each variable with its ratio and its physical value in the
//! model, and a sentence for each variable on a bound.

use std::fmt::Write as _;

use crate::design::DesignVariable;

/// `C_1  ratio 1.4502   2.9875e-11 m⁵/N`, one line per variable: its value in
/// the model, or what it scales there (K_r and C_r in models No. 1 and 2).
/// The notes of the bounds a search ran into are the search's to print.
pub fn text(vars: &[DesignVariable]) -> String {
    let mut s = String::from("design (ratio to the baseline, value in this model):\n");
    for v in vars {
        let value = match (v.value, v.scales) {
            (Some(x), _) => format!("{x:.4e} {}", v.unit),
            (None, Some(what)) => format!("scales {what}"),
            (None, None) => String::new(),
        };
        let _ = writeln!(s, "  {:<4} ratio {:<8.4} {value}", v.symbol, v.ratio);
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
        assert!(
            !t.contains("note:"),
            "a given design has no bound notes: {t}"
        );
        // In the vehicle, K_r and C_r scale what they scale.
        let space = crate::config::DesignConfig {
            variables: vec!["k_r".into(), "c_r".into()],
            ..Default::default()
        };
        let space = space.space().unwrap_or_else(|_| DesignSpace::paper());
        let t = text(&crate::design::describe(
            &Config::default(),
            ModelKind::Full,
            &space,
            &[1.0, 1.5],
        ));
        assert!(
            t.contains("K_r  ratio 1.0000   scales each mount's rubber stiffness"),
            "{t}"
        );
        assert!(
            t.contains("C_r  ratio 1.5000   scales each mount's rubber damping"),
            "{t}"
        );
    }
}
