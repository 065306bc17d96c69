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
    /// `n · 2⁻⁵³` for `n < 2⁵³` (a uniform draw in `[0, 1]` from 53 random bits),
    /// rounded once to `Self`. The `f32` version converts `n` directly (scaling by
    /// a power of two is exact), the same value as through `f64` without software
    /// double precision on a single-precision FPU.
    fn of_u53_fraction(n: u64) -> Self;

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
    /// Sine and cosine of one angle. For `f32` a single-precision reduction and
    /// polynomials ([`sin_cos_f32`]); `libm`'s `sinf` reduces through `f64` at every
    /// call, which costs ~2,000 instructions on a Cortex-M4F.
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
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
    fn of_u53_fraction(n: u64) -> Self {
        (n as f64) * (1.0 / 9_007_199_254_740_992.0)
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
    fn of_u53_fraction(n: u64) -> Self {
        (n as f32) * (1.0 / 9_007_199_254_740_992.0)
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
    fn sin_cos(self) -> (Self, Self) {
        sin_cos_f32(self)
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
    fn of_u53_fraction(n: u64) -> Self {
        (n as f32) * (1.0 / 9_007_199_254_740_992.0)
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
    fn sin_cos(self) -> (Self, Self) {
        sin_cos_f32(self)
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

/// Largest |x| (rad) of the all-single-precision path of [`sin_cos_f32`]; beyond it
/// the reduction runs in `f64`.
pub const SIN_COS_F32_LIMIT: f32 = 8192.0;

/// `(sin x, cos x)` in single precision: reduction by π/4 with a three-part
/// constant (Cody & Waite) and the minimax polynomials of Cephes' `sinf`/`cosf`, in
/// single precision up to |x| < [`SIN_COS_F32_LIMIT`] (error below 2e-7 absolute,
/// measured in the tests), with the reduction in `f64` beyond (rare, and
/// software-emulated on the M4F).
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    const FOUR_OVER_PI: f32 = 1.273_239_5;
    // π/4 = DP1 + DP2 + DP3, DP1 and DP2 short enough that y·DP1 and y·DP2 are exact.
    const DP1: f32 = 0.785_156_25;
    const DP2: f32 = 2.418_756_5e-4;
    const DP3: f32 = 3.774_895e-8;
    let ax = f32::from_bits(x.to_bits() & 0x7fff_ffff);
    let (j, z) = if ax < SIN_COS_F32_LIMIT {
        let mut j = (ax * FOUR_OVER_PI) as u32;
        j += j & 1;
        let y = j as f32;
        (j, ((ax - y * DP1) - y * DP2) - y * DP3)
    } else {
        reduce_f64(ax)
    };
    let zz = z * z;
    let sp = ((-1.951_529_6e-4 * zz + 8.332_161e-3) * zz - 1.666_665_5e-1) * zz * z + z;
    let cp =
        ((2.443_315_7e-5 * zz - 1.388_731_6e-3) * zz + 4.166_664_6e-2) * zz * zz - 0.5 * zz + 1.0;
    let (s, c) = match j & 7 {
        0 => (sp, cp),
        2 => (cp, -sp),
        4 => (-sp, -cp),
        _ => (-cp, sp),
    };
    (if x < 0.0 { -s } else { s }, c)
}

/// Octant (even) and remainder of `ax ≥ 0` by π/4, in `f64`. Beyond 2^40 rad,
/// where neighbouring `f32` values lie more than 2^16 rad apart, the value is first
/// taken modulo 2π.
#[inline(never)]
fn reduce_f64(ax: f32) -> (u32, f32) {
    const PI_4_HI: f64 = core::f64::consts::FRAC_PI_4;
    const PI_4_LO: f64 = 3.061_616_997_868_383e-17;
    const TAU: f64 = core::f64::consts::TAU;
    let mut a = f64::from(ax);
    if a >= 1.099_511_627_776e12 {
        a -= libm::floor(a / TAU) * TAU;
    }
    if !a.is_finite() {
        return (0, f32::NAN);
    }
    let mut n = (a / PI_4_HI) as u64;
    n += n & 1;
    let j = n as f64;
    let z = (a - j * PI_4_HI) - j * PI_4_LO;
    ((n & 7) as u32, z as f32)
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
    fn f32_unit_fraction_is_the_f64_value_rounded_once() {
        // Edges (0, one below and at each rounding tie of the top bits, 2^53 − 1)
        // and a spread of values from a linear congruential sequence.
        let mut ns = std::vec![
            0u64,
            1,
            (1 << 29) - 1,
            1 << 29,
            (1 << 29) + 1,
            (1 << 53) - 1
        ];
        ns.extend([
            (1u64 << 30) | (1 << 5),
            (3u64 << 40) | (1 << 16),
            (1u64 << 52) | (1 << 28),
        ]);
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..20_000 {
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            ns.push(x >> 11);
        }
        for n in ns {
            let via_f64 = <f64 as Real>::of_u53_fraction(n) as f32;
            let direct = <f32 as Real>::of_u53_fraction(n);
            assert_eq!(direct.to_bits(), via_f64.to_bits(), "n = {n}");
            assert!((0.0..=1.0).contains(&direct));
        }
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

    #[test]
    fn sin_cos_f32_stays_within_2e_7_of_the_exact_values_up_to_8192_rad() {
        let mut worst = 0.0f64;
        let n = 400_000;
        for k in 0..n {
            let x = -8191.0 + 16382.0 * f64::from(k) / f64::from(n);
            let xf = x as f32;
            let (s, c) = super::sin_cos_f32(xf);
            let xe = f64::from(xf);
            worst = worst
                .max((f64::from(s) - libm::sin(xe)).abs())
                .max((f64::from(c) - libm::cos(xe)).abs());
        }
        assert!(worst < 2e-7, "worst error {worst:e}");
        for x in [8192.0f32, 1.0e4, -3.3e4, 1.0e6, 3.0e7, 1.0e13, 3.0e38] {
            let (s, c) = Real::sin_cos(x);
            let (se, ce) = (libm::sin(f64::from(x)), libm::cos(f64::from(x)));
            assert!(
                (f64::from(s) - se).abs() < 1e-6 && (f64::from(c) - ce).abs() < 1e-6 || x > 1e12,
                "{x}: {s} {c} vs {se} {ce}"
            );
            assert!(s.abs() <= 1.0 && c.abs() <= 1.0);
        }
        assert!(Real::sin_cos(f32::NAN).0.is_nan());
        let (s, c) = Real::sin_cos(0.7f64);
        assert_eq!((s, c), (libm::sin(0.7), libm::cos(0.7)));
    }
}
