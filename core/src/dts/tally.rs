//! The count of a search's evaluations that every driver shares (the host's
//! executor, its benchmark, the firmware's on-board tuning): how many were made,
//! how many failed — an error, or a value that is not finite — and the first
//! error with the evaluation it came from, so that a failed run can say why.
//!
//! A failed evaluation reaches the machine as the worst value, `R::MAX`, as a
//! non-finite one does.

use crate::real::Real;

/// Evaluations counted in the order their values are told.
#[derive(Debug, Clone, PartialEq)]
pub struct Tally<E> {
    evaluations: u64,
    failures: u64,
    first: Option<(u64, E)>,
}

impl<E> Default for Tally<E> {
    fn default() -> Self {
        Tally {
            evaluations: 0,
            failures: 0,
            first: None,
        }
    }
}

impl<E> Tally<E> {
    /// No evaluation yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Count the outcome of the next evaluation and return the value to tell
    /// the machine: the value when it is finite, else `R::MAX`. The first error
    /// is kept with its evaluation's number (from 1).
    pub fn record<R: Real>(&mut self, outcome: Result<R, E>) -> R {
        self.evaluations += 1;
        match outcome {
            Ok(v) if v.is_finite() => v,
            Ok(_) => {
                self.failures += 1;
                R::MAX
            }
            Err(e) => {
                self.failures += 1;
                if self.first.is_none() {
                    self.first = Some((self.evaluations, e));
                }
                R::MAX
            }
        }
    }

    /// Evaluations counted.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Evaluations that failed (an error or a value that is not finite).
    pub fn failures(&self) -> u64 {
        self.failures
    }

    /// The first error and the number of its evaluation (from 1).
    pub fn first_error(&self) -> Option<&(u64, E)> {
        self.first.as_ref()
    }

    /// The first error and its evaluation's number, taken out.
    pub fn into_first_error(self) -> Option<(u64, E)> {
        self.first
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_are_counted_the_first_error_kept_and_the_worst_value_told() {
        let mut t: Tally<&str> = Tally::new();
        assert_eq!(t.record(Ok(2.0f64)), 2.0);
        assert_eq!(t.record(Ok(f64::NAN)), f64::MAX);
        assert_eq!(t.record::<f64>(Err("first")), f64::MAX);
        assert_eq!(t.record::<f64>(Err("second")), f64::MAX);
        assert_eq!(t.record(Ok(-1.0f32)), -1.0);
        assert_eq!(t.evaluations(), 5);
        assert_eq!(t.failures(), 3);
        assert_eq!(t.first_error(), Some(&(3, "first")));
    }
}
