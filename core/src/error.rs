//! Typed, `Copy` errors of the core. Nothing in the core panics: every failure is
//! one of these values, with enough payload to name what went wrong.

/// A parameter failed validation: which field, the value given, and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ParamError {
    /// The field's name as in the configuration (e.g. `"hem.c_1"`).
    pub field: &'static str,
    /// The rejected value (as f64; NaN and ±∞ are reported as given).
    pub value: f64,
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// True when `min` itself is excluded (e.g. "positive").
    pub min_exclusive: bool,
}

impl ParamError {
    /// Check `lo <= value <= hi` (or `lo < value` when `lo_exclusive`) and finiteness.
    pub fn check(
        field: &'static str,
        value: f64,
        lo: f64,
        hi: f64,
        lo_exclusive: bool,
    ) -> Result<f64, ParamError> {
        let below = if lo_exclusive {
            value <= lo
        } else {
            value < lo
        };
        if !value.is_finite() || below || value > hi {
            Err(ParamError {
                field,
                value,
                min: lo,
                max: hi,
                min_exclusive: lo_exclusive,
            })
        } else {
            Ok(value)
        }
    }
}

impl ParamError {
    /// The allowed range, as messages write it: `(0, 1e9]`.
    pub fn allowed(&self) -> AllowedRange {
        AllowedRange {
            min: self.min,
            max: self.max,
            min_exclusive: self.min_exclusive,
        }
    }
}

/// The allowed range of a [`ParamError`], displayed `[min, max]` or `(min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllowedRange {
    min: f64,
    max: f64,
    min_exclusive: bool,
}

impl core::fmt::Display for AllowedRange {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(if self.min_exclusive { "(" } else { "[" })?;
        write_num(f, self.min)?;
        f.write_str(", ")?;
        write_num(f, self.max)?;
        f.write_str("]")
    }
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} = ", self.field)?;
        write_num(f, self.value)?;
        write!(f, " is out of range: allowed {}", self.allowed())
    }
}

/// Plain notation for ordinary magnitudes, scientific notation for the rest.
fn write_num(f: &mut core::fmt::Formatter<'_>, x: f64) -> core::fmt::Result {
    let a = if x < 0.0 { -x } else { x };
    if x == 0.0 || !x.is_finite() || (1e-3..1e5).contains(&a) {
        write!(f, "{x}")
    } else {
        write!(f, "{x:e}")
    }
}

/// Names of the state variables an integration error can point at.
pub type StateName = &'static str;

/// Failure of an integration.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum OdeError {
    /// A state or derivative became NaN or ±∞ at time `t` (s), in state `index`.
    NonFinite {
        /// Time at which the non-finite value appeared (s).
        t: f64,
        /// Index of the first offending state variable.
        index: usize,
    },
    /// The adaptive step fell below the minimum step at time `t` (s).
    StepSizeTooSmall {
        /// Time (s).
        t: f64,
        /// The step that was refused (s).
        h: f64,
    },
    /// The step budget was spent before the end time.
    StepBudgetExhausted {
        /// Time reached (s).
        t: f64,
        /// Steps taken.
        steps: u64,
    },
    /// The iteration matrix `I − hγJ` was singular.
    SingularMatrix {
        /// Time (s).
        t: f64,
    },
    /// The requested span was empty, reversed or not finite.
    InvalidSpan,
    /// A stiff method was given a system without an analytic Jacobian.
    NoJacobian,
}

impl core::fmt::Display for OdeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            OdeError::NonFinite { t, index } => {
                write!(f, "state {index} became non-finite at t = {t:.6} s")
            }
            OdeError::StepSizeTooSmall { t, h } => {
                write!(f, "step size {h:e} s below the minimum at t = {t:.6} s")
            }
            OdeError::StepBudgetExhausted { t, steps } => {
                write!(f, "step budget of {steps} spent at t = {t:.6} s")
            }
            OdeError::SingularMatrix { t } => {
                write!(f, "singular iteration matrix at t = {t:.6} s")
            }
            OdeError::InvalidSpan => write!(f, "invalid integration span"),
            OdeError::NoJacobian => write!(f, "the system has no analytic Jacobian"),
        }
    }
}

impl core::error::Error for ParamError {}
impl core::error::Error for OdeError {}
