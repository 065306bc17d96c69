//! Constraints in the design search: feasibility first (Deb, "An efficient
//! constraint handling method for genetic algorithms", CMAME 186, 2000), written as
//! the one value per point that the core's DTS compares.
//!
//! A point is feasible when its violation is zero; its value is then its objective.
//! An infeasible point's value is `CEILING·(1 + violation)`: above every feasible
//! value (objectives at or above [`CEILING`] are refused as not finite would be) and
//! ordered by the violation. So Deb's three rules hold for every comparison DTS makes
//! — a feasible point beats an infeasible one, two feasible points compare by
//! objective, two infeasible ones by violation — and its arithmetic on values (the
//! descent direction divides differences by their largest magnitude; non-finite
//! values are its worst) stays finite. No penalty weight is tuned.
//!
//! An infeasible point's value does not need its objective: where the constraint is
//! cheap (a static deflection) and the objective is not (a run-up simulation), a
//! caller checks the constraint first and an infeasible trial costs nothing (the
//! duty study, `study/duty.rs`, does).

/// Every feasible value lies below it; infeasible values start at it (2^500 ≈ 3.3e150,
/// so `CEILING·(1 + v)` is finite for every violation `v` below 1e150).
pub const CEILING: f64 = 3.273_390_607_896_142e150;

/// The value DTS minimises for a point with `objective` and `violation` (≥ 0,
/// dimensionless; 0 when feasible). A non-finite objective of a feasible point, or
/// one at or above [`CEILING`], is +∞ (DTS's worst); a non-finite violation too.
pub fn feasibility_first(objective: f64, violation: f64) -> f64 {
    if !violation.is_finite() {
        f64::INFINITY
    } else if violation > 0.0 {
        CEILING * (1.0 + violation.min(1e150))
    } else if objective.is_finite() && objective < CEILING {
        objective
    } else {
        f64::INFINITY
    }
}

/// What a value of [`feasibility_first`] says of its point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decoded {
    /// Feasible, with its objective.
    Feasible(f64),
    /// Infeasible, with its violation.
    Infeasible(f64),
    /// The objective or violation was not finite.
    Failed,
}

/// Read a value of [`feasibility_first`] back.
pub fn decode(value: f64) -> Decoded {
    if !value.is_finite() {
        Decoded::Failed
    } else if value >= CEILING {
        Decoded::Infeasible(value / CEILING - 1.0)
    } else {
        Decoded::Feasible(value)
    }
}

/// The violation of constraints `g_i(x) ≤ 0`, each divided by its scale
/// (`Σ max(0, g_i)/s_i`, dimensionless).
pub fn violation(constraints: &[(f64, f64)]) -> f64 {
    constraints
        .iter()
        .map(|&(g, scale)| (g / scale).max(0.0))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deb_rules_hold_for_the_values() {
        let feasible_high = feasibility_first(1e120, 0.0);
        let feasible_low = feasibility_first(-5.0, 0.0);
        let barely = feasibility_first(-1e9, 1e-12);
        let far = feasibility_first(-1e9, 3.0);
        assert!(feasible_low < feasible_high);
        assert!(
            feasible_high < barely,
            "any feasible point beats an infeasible one"
        );
        assert!(barely < far, "infeasible points by violation");
        assert_eq!(decode(feasible_low), Decoded::Feasible(-5.0));
        match decode(far) {
            Decoded::Infeasible(v) => assert!((v - 3.0).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
        assert_eq!(decode(feasibility_first(f64::NAN, 0.0)), Decoded::Failed);
        assert_eq!(decode(feasibility_first(1.0, f64::NAN)), Decoded::Failed);
        assert_eq!(decode(feasibility_first(CEILING, 0.0)), Decoded::Failed);
        assert!(feasibility_first(0.0, 1e300).is_finite());
    }

    #[test]
    fn the_violation_sums_each_excess_over_its_scale() {
        assert_eq!(violation(&[(-1.0, 1.0), (2.0, 4.0), (3.0, 1.0)]), 3.5);
    }
}
