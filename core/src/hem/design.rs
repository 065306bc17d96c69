//! Designs: ratios on some of the mount's parameters ([`Design`]), and the
//! paper's five — K_r, C_1, I_i, R_i, C_b, each in `[0.5, 2]` ([`DesignRatios`]).

use super::params::hem_index;
use super::HemParams;
use crate::error::ParamError;
use crate::real::Real;

/// Number of design variables of the paper (K_r, C_1, I_i, R_i, C_b).
pub const N_DESIGN: usize = 5;
/// Names of the paper's design variables in messages.
pub const DESIGN_NAMES: [&str; N_DESIGN] = ["K_r", "C_1", "I_i", "R_i", "C_b"];
/// Indices in [`HEM_PARAMETERS`](super::HEM_PARAMETERS) of the paper's design
/// variables.
pub const DESIGN_INDICES: [usize; N_DESIGN] = [
    hem_index("k_r"),
    hem_index("c_1"),
    hem_index("i_i"),
    hem_index("r_i"),
    hem_index("c_b"),
];
/// Smallest design ratio of the paper.
pub const RATIO_MIN: f64 = 0.5;
/// Largest design ratio of the paper.
pub const RATIO_MAX: f64 = 2.0;

/// A design: a ratio on each of the mount's parameters (1 where the parameter is
/// not a design variable).
pub trait Design<R: Real> {
    /// The ratio on parameter `index` of [`HEM_PARAMETERS`](super::HEM_PARAMETERS).
    fn ratio(&self, index: usize) -> R;

    /// `hem` with every parameter multiplied by its ratio, validated.
    fn apply(&self, hem: &HemParams<R>) -> Result<HemParams<R>, ParamError> {
        let mut raw = *hem.raw();
        for (i, v) in raw.values_mut().into_iter().enumerate() {
            *v *= self.ratio(i);
        }
        HemParams::new(raw)
    }
}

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

impl<R: Real> Design<R> for DesignRatios<R> {
    fn ratio(&self, index: usize) -> R {
        DESIGN_INDICES
            .iter()
            .zip(self.0)
            .find(|(i, _)| **i == index)
            .map_or(R::ONE, |(_, r)| r)
    }
}

impl<R: Real> HemParams<R> {
    /// A copy with the design's ratios applied (validated).
    pub fn with_design(&self, design: &(impl Design<R> + ?Sized)) -> Result<Self, ParamError> {
        design.apply(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hem::{HEM_VALUES, HEM_VALUE_NAMES};

    #[test]
    fn the_paper_s_design_indices_name_its_five_variables() {
        let names = DESIGN_INDICES.map(|i| HEM_VALUE_NAMES.get(i).copied());
        assert_eq!(
            names,
            [
                Some("k_r"),
                Some("c_1"),
                Some("i_i"),
                Some("r_i"),
                Some("c_b")
            ]
        );
        assert_eq!(hem_index("no_such"), HEM_VALUES);
    }
}
