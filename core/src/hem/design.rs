//! The paper's design variables: the ratios of K_r, C_1, I_i, R_i, C_b to their
//! baseline values, each in `[0.5, 2]`.

use super::HemParams;
use crate::error::ParamError;
use crate::real::Real;

/// Number of design variables (K_r, C_1, I_i, R_i, C_b).
pub const N_DESIGN: usize = 5;
/// Names of the design variables in configuration and messages.
pub const DESIGN_NAMES: [&str; N_DESIGN] = ["K_r", "C_1", "I_i", "R_i", "C_b"];
/// Smallest design ratio.
pub const RATIO_MIN: f64 = 0.5;
/// Largest design ratio.
pub const RATIO_MAX: f64 = 2.0;

/// Ratios of K_r, C_1, I_i, R_i, C_b to their baseline values, each in `[0.5, 2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DesignRatios<R: Real>([R; N_DESIGN]);

impl<R: Real> DesignRatios<R> {
    /// The baseline design (all ratios 1).
    pub fn baseline() -> Self {
        DesignRatios([R::ONE; N_DESIGN])
    }
    /// Validate ratios; the error names the design variable and the range [0.5, 2].
    pub fn new(values: [R; N_DESIGN]) -> Result<Self, ParamError> {
        for (name, v) in DESIGN_NAMES.iter().zip(values.iter()) {
            ParamError::check(name, v.to_f64(), RATIO_MIN, RATIO_MAX, false)?;
        }
        Ok(DesignRatios(values))
    }
    /// The ratios.
    pub fn values(&self) -> [R; N_DESIGN] {
        self.0
    }
}

impl<R: Real> HemParams<R> {
    /// A copy with the five design variables of the paper scaled by `ratios`
    /// `[K_r, C_1, I_i, R_i, C_b]` (each validated to lie in `[0.5, 2]`).
    pub fn with_design(&self, ratios: &DesignRatios<R>) -> Result<Self, ParamError> {
        let mut raw = self.raw;
        let [k_r, c_1, i_i, r_i, c_b] = ratios.values();
        raw.k_r *= k_r;
        raw.c_1 *= c_1;
        raw.i_i *= i_i;
        raw.r_i *= r_i;
        raw.c_b *= c_b;
        HemParams::new(raw)
    }
}
