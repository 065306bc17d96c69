//! `Real`: the floating-point scalar the core is generic over (`f32` or `f64`).
//!
//! Every transcendental function goes through [`libm`] explicitly, never through
//! method syntax, so that the same code compiles and gives the same numbers in a
//! `no_std` firmware and in host unit tests (where `std` would otherwise shadow
//! them). With the `micromath` feature, `f32` uses micromath's fast approximations
//! for `exp`, `atan`, `atan2`, `sin` and `cos` instead (their error against libm is
//! measured in a test); `sqrt`, `ln` and `powf` stay on libm.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar: `f32` or `f64`.
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Send
    + Sync
    + 'static
{
    /// Machine epsilon.
    const EPSILON: Self;
    /// The largest finite value.
    const MAX: Self;
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// π.
    const PI: Self;

    /// Conversion from `f64` (rounds for `f32`).
    fn of(x: f64) -> Self;
    /// Conversion to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Conversion from a count.
    fn of_usize(n: usize) -> Self {
        Self::of(n as f64)
    }

    /// Absolute value.
    fn abs(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Arc tangent.
    fn atan(self) -> Self;
    /// Two-argument arc tangent `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// `self^p`.
    fn powf(self, p: Self) -> Self;
    /// Largest integer not above `self`.
    fn floor(self) -> Self;
    /// True for neither NaN nor ±∞.
    fn is_finite(self) -> bool;

    /// The larger of two values (NaN-unaware; `b` wins ties).
    fn max_of(a: Self, b: Self) -> Self {
        if a > b {
            a
        } else {
            b
        }
    }
    /// The smaller of two values (NaN-unaware; `b` wins ties).
    fn min_of(a: Self, b: Self) -> Self {
        if a < b {
            a
        } else {
            b
        }
    }
    /// `x` clamped to `[lo, hi]`.
    fn clamp_to(x: Self, lo: Self, hi: Self) -> Self {
        Self::min_of(Self::max_of(x, lo), hi)
    }
    /// +1 for positive, −1 for negative, 0 for zero.
    fn signum0(self) -> Self {
        if self > Self::ZERO {
            Self::ONE
        } else if self < Self::ZERO {
            -Self::ONE
        } else {
            Self::ZERO
        }
    }
}

impl Real for f64 {
    const EPSILON: Self = f64::EPSILON;
    const MAX: Self = f64::MAX;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const PI: Self = core::f64::consts::PI;
    fn of(x: f64) -> Self {
        x
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn abs(self) -> Self {
        libm::fabs(self)
    }
    fn sqrt(self) -> Self {
        libm::sqrt(self)
    }
    fn exp(self) -> Self {
        libm::exp(self)
    }
    fn ln(self) -> Self {
        libm::log(self)
    }
    fn atan(self) -> Self {
        libm::atan(self)
    }
    fn atan2(self, x: Self) -> Self {
        libm::atan2(self, x)
    }
    fn sin(self) -> Self {
        libm::sin(self)
    }
    fn cos(self) -> Self {
        libm::cos(self)
    }
    fn powf(self, p: Self) -> Self {
        libm::pow(self, p)
    }
    fn floor(self) -> Self {
        libm::floor(self)
    }
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

#[cfg(not(feature = "micromath"))]
impl Real for f32 {
    const EPSILON: Self = f32::EPSILON;
    const MAX: Self = f32::MAX;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const PI: Self = core::f32::consts::PI;
    fn of(x: f64) -> Self {
        x as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn abs(self) -> Self {
        libm::fabsf(self)
    }
    fn sqrt(self) -> Self {
        libm::sqrtf(self)
    }
    fn exp(self) -> Self {
        libm::expf(self)
    }
    fn ln(self) -> Self {
        libm::logf(self)
    }
    fn atan(self) -> Self {
        libm::atanf(self)
    }
    fn atan2(self, x: Self) -> Self {
        libm::atan2f(self, x)
    }
    fn sin(self) -> Self {
        libm::sinf(self)
    }
    fn cos(self) -> Self {
        libm::cosf(self)
    }
    fn powf(self, p: Self) -> Self {
        libm::powf(self, p)
    }
    fn floor(self) -> Self {
        libm::floorf(self)
    }
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

#[cfg(feature = "micromath")]
impl Real for f32 {
    const EPSILON: Self = f32::EPSILON;
    const MAX: Self = f32::MAX;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const PI: Self = core::f32::consts::PI;
    fn of(x: f64) -> Self {
        x as f32
    }
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn abs(self) -> Self {
        libm::fabsf(self)
    }
    fn sqrt(self) -> Self {
        // micromath's sqrt is a bit trick with ~6 % error; the FPU's VSQRT is exact.
        libm::sqrtf(self)
    }
    fn exp(self) -> Self {
        micromath::F32Ext::exp(self)
    }
    fn ln(self) -> Self {
        libm::logf(self)
    }
    fn atan(self) -> Self {
        micromath::F32Ext::atan(self)
    }
    fn atan2(self, x: Self) -> Self {
        micromath::F32Ext::atan2(self, x)
    }
    fn sin(self) -> Self {
        micromath::F32Ext::sin(self)
    }
    fn cos(self) -> Self {
        micromath::F32Ext::cos(self)
    }
    fn powf(self, p: Self) -> Self {
        // Step-size control only: keep it exact.
        libm::powf(self, p)
    }
    fn floor(self) -> Self {
        libm::floorf(self)
    }
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::Real;

    /// Largest error of the f32 path against f64 libm over a grid: relative to
    /// max(|exact|, `floor`), so `floor = 1` gives the absolute error near zero.
    fn worst_err(f32f: fn(f32) -> f32, f64f: fn(f64) -> f64, lo: f64, hi: f64, floor: f64) -> f64 {
        let mut worst: f64 = 0.0;
        for k in 0..=4000 {
            let x = lo + (hi - lo) * f64::from(k) / 4000.0;
            let a = f64::from(f32f(x as f32));
            let b = f64f(f64::from(x as f32));
            worst = worst.max((a - b).abs() / b.abs().max(floor));
        }
        worst
    }

    #[test]
    fn f32_functions_track_f64_libm_within_the_documented_error() {
        // (function, range, error floor, bound with libm, bound with micromath).
        // The micromath bounds are the measured errors rounded up (docs/model.md).
        type Case = (fn(f32) -> f32, fn(f64) -> f64, f64, f64, f64, f64, f64);
        let cases: [Case; 4] = [
            (
                <f32 as Real>::exp,
                <f64 as Real>::exp,
                -20.0,
                20.0,
                0.0,
                1e-6,
                1e-2,
            ),
            (
                <f32 as Real>::atan,
                <f64 as Real>::atan,
                -50.0,
                50.0,
                1.0,
                1e-6,
                5e-3,
            ),
            (
                <f32 as Real>::sin,
                <f64 as Real>::sin,
                -10.0,
                10.0,
                1.0,
                1e-6,
                2e-3,
            ),
            (
                <f32 as Real>::sqrt,
                <f64 as Real>::sqrt,
                1e-3,
                1e4,
                0.0,
                1e-6,
                1e-6,
            ),
        ];
        for (a, b, lo, hi, floor, tol_libm, tol_micro) in cases {
            let tol = if cfg!(feature = "micromath") {
                tol_micro
            } else {
                tol_libm
            };
            let e = worst_err(a, b, lo, hi, floor);
            if std::env::var_os("HEMOPT_REAL_REPORT").is_some() {
                std::println!("[{lo}, {hi}] floor {floor}: error {e:e}");
            }
            assert!(e < tol, "error {e} over [{lo}, {hi}] exceeds {tol}");
        }
    }

    #[test]
    fn clamp_and_sign_behave() {
        assert_eq!(f64::clamp_to(3.0, 0.0, 2.0), 2.0);
        assert_eq!(f64::clamp_to(-3.0, 0.0, 2.0), 0.0);
        assert_eq!((-2.5f64).signum0(), -1.0);
        assert_eq!(0.0f64.signum0(), 0.0);
    }
}
