//! Whether the data can be a mount at all, and whether the fit is one
//! (`docs/fit.md`, *Sanity*).
//!
//! - Scale: before the search, the measured |K| against the configuration's
//!   mount at the same points. Each fitted parameter stays within `×/÷F` of
//!   its configured value (`F` = the bound factor, 10 by default), and |K|
//!   is a sum of terms each at most linear in one parameter or its inverse,
//!   so within the bounds |K| moves by about `F` either way; data whose
//!   median ratio to the configured mount lies beyond `F²` (100) either way
//!   cannot be fitted, and most likely have a unit slip: refused, with the
//!   unit its factor suggests.
//! - Residual: a fit whose |K| residual RMS exceeds
//!   [`POOR_STIFFNESS_RMS_PERCENT`] or whose loss-angle residual RMS exceeds
//!   [`POOR_LOSS_ANGLE_RMS_DEG`] (several times the noise of a rig) is a poor
//!   one: published, with a warning saying so.
//! - Weak direction: a fit of both `c_1` and `c_b` whose estimates are
//!   correlated by [`WEAK_PAIR_CORRELATION`] or more (either sign) cannot
//!   separate them: a warning names the direction.

use super::data::Measurement;
use crate::dynstiff::DynStiffPoint;
use crate::error::{num, HemoptError};

/// |K| residual RMS (%) above which a fit is poor.
pub const POOR_STIFFNESS_RMS_PERCENT: f64 = 10.0;
/// Loss-angle residual RMS (degrees) above which a fit is poor.
pub const POOR_LOSS_ANGLE_RMS_DEG: f64 = 5.0;

/// The median of `measured |K| / model |K|` over the points.
fn median_ratio(data: &[Measurement], model: &[DynStiffPoint]) -> Option<f64> {
    let mut logs: Vec<f64> = data
        .iter()
        .zip(model)
        .map(|(m, p)| (m.stiffness_n_per_m / p.stiffness_n_per_m).ln())
        .filter(|x| x.is_finite())
        .collect();
    if logs.is_empty() {
        return None;
    }
    logs.sort_by(f64::total_cmp);
    let k = logs.len() / 2;
    let mid = if logs.len() % 2 == 1 {
        logs.get(k).copied()
    } else {
        Some(0.5 * (logs.get(k - 1).copied()? + logs.get(k).copied()?))
    };
    mid.map(f64::exp)
}

/// What a ratio of measured to modelled |K| suggests of the unit.
fn unit_hint(ratio: f64) -> String {
    let thousands = (ratio.log10() / 3.0).round() as i32;
    match thousands {
        -1 => "the values look like kN/m (or N/mm) in a N/m column: name the column stiffness_kn_per_m (or stiffness_n_per_mm), or multiply by 1000".into(),
        -2 => "the values look like MN/m (or kN/mm) in a N/m column: multiply them by 10^6".into(),
        1 => "the values look like N/m in a column named for kN/m or N/mm (or mN/m in a N/m column): name it stiffness_n_per_m, or divide by 1000".into(),
        _ => "check the unit of the stiffness column, and that the data are of this mount".into(),
    }
}

/// Refuse data whose |K| is beyond what the bounds let the configuration's
/// mount (`model`, at the same points) reach, naming the likely unit.
pub fn check_scale(
    data: &[Measurement],
    model: &[DynStiffPoint],
    bound_factor: f64,
) -> Result<(), HemoptError> {
    let Some(ratio) = median_ratio(data, model) else {
        return Ok(());
    };
    let limit = bound_factor * bound_factor;
    if ratio <= limit && ratio >= 1.0 / limit {
        return Ok(());
    }
    Err(HemoptError::Input {
        field: "--data".into(),
        message: format!(
            "the measured |K| is {} times the configuration's mount's at the same points (median), beyond the ×/÷{} that any mount within the fit's bounds (each parameter ×/÷{}) reaches: {}",
            num(crate::work::two_digits(ratio)),
            num(limit),
            num(bound_factor),
            unit_hint(ratio)
        ),
    })
}

/// The warning of a poor fit, if it is one.
pub fn poor_fit(stiffness_rms_percent: f64, loss_angle_rms_deg: f64) -> Option<String> {
    let poor = !(stiffness_rms_percent <= POOR_STIFFNESS_RMS_PERCENT
        && loss_angle_rms_deg <= POOR_LOSS_ANGLE_RMS_DEG);
    poor.then(|| {
        format!(
            "a poor fit: the residual RMS is {} % on |K| and {} deg on the loss angle (above {} % or {} deg, several times a rig's noise); the model with these values does not describe the data: check the data, the amplitudes, and the fitted parameters",
            num(crate::work::two_digits(stiffness_rms_percent)),
            num(crate::work::two_digits(loss_angle_rms_deg)),
            num(POOR_STIFFNESS_RMS_PERCENT),
            num(POOR_LOSS_ANGLE_RMS_DEG)
        )
    })
}

/// The pair of compliances the rig's curves separate worst: the upper
/// chamber's `c_1` and the bellows' `c_b` (the curves fix mostly their sum).
pub const WEAK_PAIR: [&str; 2] = ["c_1", "c_b"];

/// |correlation| of the [`WEAK_PAIR`]'s estimates from which the fit warns
/// that the data cannot separate them (`docs/fit.md`).
pub const WEAK_PAIR_CORRELATION: f64 = 0.9;

/// The weak `c_1`–`c_b` direction of a fit whose data cannot separate them.
#[derive(Debug, Clone, PartialEq)]
pub struct WeakDirection {
    /// The two parameters.
    pub parameters: [&'static str; 2],
    /// The correlation of their estimates.
    pub correlation: f64,
}

impl WeakDirection {
    /// The warning.
    pub fn warning(&self) -> String {
        let (a, b) = (self.parameters[0], self.parameters[1]);
        let along = if self.correlation < 0.0 {
            format!("{a} up and {b} down together")
        } else {
            format!("{a} and {b} up together")
        };
        format!(
            "the data cannot separate {a} and {b} (correlation {:.3}): along the weak direction ({along}, in relative terms) the curves hardly change, so their standard errors understate the error of each; the combination is determined, not {a} and {b} apart: measure at more amplitudes or frequencies, or hold one of them",
            self.correlation
        )
    }
}

/// The weak `c_1`–`c_b` direction of a fit of `names` with the estimates'
/// `correlation`: `Some` when both are fitted and their |correlation| is at
/// least [`WEAK_PAIR_CORRELATION`].
pub fn weak_direction(names: &[&str], correlation: &[Vec<Option<f64>>]) -> Option<WeakDirection> {
    let i = names.iter().position(|n| *n == WEAK_PAIR[0])?;
    let j = names.iter().position(|n| *n == WEAK_PAIR[1])?;
    let c = correlation.get(i)?.get(j).copied().flatten()?;
    (c.abs() >= WEAK_PAIR_CORRELATION).then_some(WeakDirection {
        parameters: WEAK_PAIR,
        correlation: c,
    })
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test code may fail loudly
    use super::*;
    use crate::dynstiff::Response;

    /// The statistics of a fit of `names` whose Jacobian (in log-ratios) has
    /// the column of `c_b` equal to that of `c_1` times `mix`, plus `own`
    /// times a column of its own (`own = 0`: the curves see only their
    /// combination), over 20 residuals with noise-like values.
    fn weak_of(own: f64) -> Option<WeakDirection> {
        let names = ["k_r", "c_1", "c_b"];
        let m = 20;
        let jac = nalgebra::DMatrix::from_fn(m, 3, |i, j| {
            let x = i as f64 / m as f64;
            let c1 = (3.0 * x).sin() + 0.2;
            match j {
                0 => 1.0 + x * x,
                1 => c1,
                _ => 0.8 * c1 + own * (7.0 * x).cos(),
            }
        });
        let r: Vec<f64> = (0..m)
            .map(|i| 1e-3 * ((i * 37 % 11) as f64 - 5.0))
            .collect();
        let st = super::super::stats::statistics(&jac, &r);
        weak_direction(&names, &st.correlation)
    }

    #[test]
    fn data_that_cannot_separate_c_1_and_c_b_get_the_warning_and_data_that_can_do_not() {
        // Nearly the same column (a little of its own): the estimates are
        // anticorrelated beyond the threshold, the warning names the pair.
        let w = weak_of(0.02).expect("the weak direction");
        assert_eq!(w.parameters, ["c_1", "c_b"]);
        assert!(w.correlation < -WEAK_PAIR_CORRELATION, "{}", w.correlation);
        assert!(w.warning().contains("cannot separate c_1 and c_b"));
        assert!(w.warning().contains("c_1 up and c_b down"));
        // A column of its own as large as the shared one: separated.
        assert_eq!(weak_of(1.0), None);
        // Only one of them fitted: nothing to separate.
        let corr = vec![vec![Some(1.0), Some(-0.99)], vec![Some(-0.99), Some(1.0)]];
        assert!(weak_direction(&["c_1", "c_2"], &corr).is_none());
        assert!(weak_direction(&["c_1", "c_b"], &corr).is_some());
    }

    fn point(k: f64) -> DynStiffPoint {
        DynStiffPoint {
            frequency_hz: 10.0,
            stiffness_n_per_m: k,
            loss_angle_deg: 5.0,
            storage_n_per_m: k,
            loss_n_per_m: 0.0,
            cycles: 2,
            steady: true,
            response: Response::Periodic { multiplier: 0.1 },
            x_d_peak_m: 0.0,
        }
    }

    fn measured(k: f64) -> Measurement {
        Measurement {
            file: 0,
            line: 2,
            amplitude_mm: 1.0,
            frequency_hz: 10.0,
            stiffness_n_per_m: k,
            loss_angle_deg: 5.0,
        }
    }

    #[test]
    fn a_kilonewton_slip_is_refused_naming_the_unit_and_a_near_mount_passes() {
        let model = vec![point(5e5); 3];
        let kn = vec![measured(520.0), measured(480.0), measured(500.0)];
        let e = check_scale(&kn, &model, 10.0).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        let text = e.to_string();
        assert!(text.contains("kN/m") && text.contains("--data"), "{text}");
        let near = vec![measured(2e6), measured(3e5), measured(6e5)];
        assert!(check_scale(&near, &model, 10.0).is_ok());
        // A bound factor of 2 leaves the mount within ×/÷4.
        assert!(check_scale(&[measured(2.5e6)], &[point(5e5)], 2.0).is_err());
    }

    #[test]
    fn a_poor_residual_is_a_warning_and_a_good_one_is_not() {
        assert!(poor_fit(1.0, 0.3).is_none());
        assert!(poor_fit(27_000.0, 0.3).unwrap().contains("poor fit"));
        assert!(poor_fit(1.0, 12.0).is_some());
        assert!(poor_fit(f64::NAN, 0.3).is_some());
    }
}
