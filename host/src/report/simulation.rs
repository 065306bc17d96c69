//! What `hemopt simulate` prints, from its typed summary.

use serde::Serialize;

/// A simulation written to its CSV file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulated {
    /// Model number.
    pub model: u8,
    /// The scenario's name.
    pub scenario: String,
    /// The design's ratios, in the order of `[design] variables`.
    pub ratios: Vec<f64>,
    /// The CSV file.
    pub out: String,
    /// Rows written.
    pub samples: u64,
    /// The CSV's columns.
    pub columns: Vec<&'static str>,
    /// RMS of the W_k-weighted signal over the window (in `signal_unit`).
    pub signal_wk_rms: f64,
    /// The signal's unit.
    pub signal_unit: &'static str,
}

/// The one line of text.
pub fn text(s: &Simulated) -> String {
    format!(
        "wrote {} samples of {} to {} (signal W_k RMS {:.4e} {})\n",
        s.samples, s.scenario, s.out, s.signal_wk_rms, s.signal_unit
    )
}
