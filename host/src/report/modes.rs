//! `hemopt modes` as text and JSON, from its [`ModalAnalysis`].

use std::fmt::Write as _;

use serde_json::{json, Value};

use crate::modes::analysis::ModalAnalysis;

/// Damped modes are listed up to this frequency in the text (Hz); the JSON has
/// them all.
const MODES_SHOWN_HZ: f64 = 250.0;

/// The JSON document: the analysis and the Campbell diagram's file, if drawn.
pub fn json(m: &ModalAnalysis, campbell_svg: Option<&std::path::Path>) -> Value {
    let mut doc = json!(m);
    doc["campbell_svg"] = json!(campbell_svg.map(|p| p.display().to_string()));
    doc
}

/// The text: the undamped modes, the damped modes of each linearization up to
/// 250 Hz, the crossings, and the Campbell diagram's file, if drawn.
pub fn text(m: &ModalAnalysis, campbell_svg: Option<&std::path::Path>) -> String {
    let mut s = format!(
        "coordinates in {}\nmodel No. {} undamped natural frequencies ({}):\n",
        m.frame, m.model, m.fluid
    );
    for u in &m.modes {
        let _ = writeln!(s, "  {:>8.2} Hz  {}", u.frequency_hz, u.description);
    }
    for set in &m.damped {
        let _ = writeln!(
            s,
            "damped modes of the linearized model, fluid included ({}):\n  {:>8} {:>9} {:>7}  kinetic energy by coordinate (or fluid energy by mount)",
            set.linearization.label(),
            "f_n (Hz)",
            "zeta (%)",
            "fluid"
        );
        for d in set
            .modes
            .iter()
            .filter(|d| d.frequency_hz <= MODES_SHOWN_HZ)
        {
            let _ = writeln!(
                s,
                "  {:>8.2} {:>9.1} {:>6.0}%  {}",
                d.frequency_hz,
                100.0 * d.damping_ratio,
                100.0 * d.fluid_energy_share,
                d.description
            );
        }
    }
    if !m.crossings.is_empty() {
        let _ = writeln!(s, "engine orders crossing a damped mode within the run-up:");
        for c in &m.crossings {
            let _ = writeln!(
                s,
                "  order {} at {:>6.0} rpm: {:.2} Hz ({}, zeta {:.1} %) {}",
                c.order,
                c.rpm,
                c.frequency_hz,
                c.linearization.label(),
                100.0 * c.damping_ratio,
                c.description
            );
        }
    }
    if let Some(out) = campbell_svg {
        let _ = writeln!(s, "wrote {}", out.display());
    }
    s
}
