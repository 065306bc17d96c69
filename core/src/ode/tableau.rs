//! Coefficients of the Rosenbrock methods, in the transformed form of Hairer &
//! Wanner (*Solving ODEs II*, IV.7, eq. (7.4')) that the engine runs:
//!
//! ```text
//! (1/(hγ) I − J) u_i = f(t + α_i h, y + Σ_{j<i} a_ij u_j) + Σ_{j<i} (c_ij/h) u_j + γ_i h ∂f/∂t
//! y₁ = y + Σ m_i u_i,   err = Σ e_i u_i,
//! y(t + s h) = (1 − s) y + s y₁ + s (1 − s) (Σ d2_i u_i + s Σ d3_i u_i)   (dense output)
//! ```
//!
//! - [`RosenbrockMethod::Ros23`]: the modified Rosenbrock triple of Shampine &
//!   Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18 (1997) (`ode23s`):
//!   L-stable, order 2, error estimate of order 3, its third stage at the new point
//!   (first same as last). Written in the form above with `d = 1/(2 + √2)`,
//!   `e32 = 6 + √2`: `Γ = [[d], [−d, d], [d(e32 − 2), −e32 d, d]]`, `a = αΓ⁻¹`,
//!   `c = −Γ⁻¹` below the diagonal, `m = bΓ⁻¹`; its interpolant is ode23s's
//!   `y + h[s(1−s)/(1−2d) k1 + s(s−2d)/(1−2d) k2]`, which is `d2 = −1/(d(1−2d))` on
//!   `u_2`. The first two stages make the step; a fixed-step run skips the third.
//! - [`RosenbrockMethod::Rodas4`]: Hairer & Wanner's RODAS (`rodas.f`, `ROCOE` with
//!   `METH = 1`): six stages, L-stable, stiffly accurate, order 4 with an embedded
//!   order-3 solution (`err = u_6`) and an order-3 continuous extension.

use crate::real::Real;

/// The Rosenbrock methods hemopt has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RosenbrockMethod {
    /// Shampine & Reichelt's L-stable 2(3), `ode23s`.
    Ros23,
    /// Hairer & Wanner's L-stable Rodas4, 4(3), with dense output.
    Rodas4,
}

/// Largest number of stages.
pub(crate) const MAX_STAGES: usize = 6;

/// One method's coefficients in the precision it runs in (converted once, at
/// construction: the conversion from `f64` is software on a Cortex-M4F).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tableau<R: Real> {
    /// Stages of an error-controlled step.
    pub stages: usize,
    /// Stages a fixed step needs (the last ones may serve the error estimate only).
    pub main_stages: usize,
    /// The diagonal γ.
    pub gamma: R,
    /// `α_i`: stage times as fractions of the step.
    pub alpha: [R; MAX_STAGES],
    /// `γ_i = Σ_j γ_ij`: weights of `h ∂f/∂t`.
    pub gamma_i: [R; MAX_STAGES],
    /// `a_ij` (strictly lower).
    pub a: [[R; MAX_STAGES]; MAX_STAGES],
    /// `c_ij` (strictly lower).
    pub c: [[R; MAX_STAGES]; MAX_STAGES],
    /// Weights of the solution.
    pub m: [R; MAX_STAGES],
    /// Weights of the error estimate.
    pub e: [R; MAX_STAGES],
    /// Dense output weights `d2`, `d3`.
    pub d2: [R; MAX_STAGES],
    /// See `d2`.
    pub d3: [R; MAX_STAGES],
    /// The last stage evaluates `f` at `(t + h, y₁)`: the next step's first `f`.
    pub fsal: bool,
    /// Order of the error estimate + 1 (the exponent of step control).
    pub q: u8,
}

/// A tableau in `f64`, as published.
struct Published {
    stages: usize,
    main_stages: usize,
    gamma: f64,
    alpha: [f64; MAX_STAGES],
    gamma_i: [f64; MAX_STAGES],
    a: [[f64; MAX_STAGES]; MAX_STAGES],
    c: [[f64; MAX_STAGES]; MAX_STAGES],
    m: [f64; MAX_STAGES],
    e: [f64; MAX_STAGES],
    d2: [f64; MAX_STAGES],
    d3: [f64; MAX_STAGES],
    fsal: bool,
    q: u8,
}

/// `d = 1/(2 + √2)` of Ros23.
const D: f64 = 1.0 / (2.0 + core::f64::consts::SQRT_2);
/// `e32 = 6 + √2` of Ros23.
const E32: f64 = 6.0 + core::f64::consts::SQRT_2;

/// Ros23 (constants evaluated at compile time: no `f64` arithmetic on a target).
const ROS23: Published = Published {
    stages: 3,
    main_stages: 2,
    gamma: D,
    alpha: [0.0, 0.5, 1.0, 0.0, 0.0, 0.0],
    gamma_i: [D, 0.0, -D, 0.0, 0.0, 0.0],
    a: [
        [0.0; MAX_STAGES],
        [1.0 / (2.0 * D), 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0 / D, 1.0 / D, 0.0, 0.0, 0.0, 0.0],
        [0.0; MAX_STAGES],
        [0.0; MAX_STAGES],
        [0.0; MAX_STAGES],
    ],
    c: [
        [0.0; MAX_STAGES],
        [-1.0 / D, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-2.0 / D, -E32 / D, 0.0, 0.0, 0.0, 0.0],
        [0.0; MAX_STAGES],
        [0.0; MAX_STAGES],
        [0.0; MAX_STAGES],
    ],
    m: [1.0 / D, 1.0 / D, 0.0, 0.0, 0.0, 0.0],
    e: [
        1.0 / (6.0 * D),
        (E32 - 2.0) / (6.0 * D),
        1.0 / (6.0 * D),
        0.0,
        0.0,
        0.0,
    ],
    d2: [0.0, -1.0 / (D * (1.0 - 2.0 * D)), 0.0, 0.0, 0.0, 0.0],
    d3: [0.0; MAX_STAGES],
    fsal: true,
    q: 3,
};

const A51: f64 = 1.221_224_509_226_641;
const A52: f64 = 6.019_134_481_288_629;
const A53: f64 = 12.537_083_329_320_87;
const A54: f64 = -0.687_886_036_105_895;

/// Rodas4.
const RODAS4: Published = Published {
    stages: 6,
    main_stages: 6,
    gamma: 0.25,
    alpha: [0.0, 0.386, 0.21, 0.63, 1.0, 1.0],
    gamma_i: [0.25, -0.1043, 0.1035, -0.036_200_000_000_000_23, 0.0, 0.0],
    a: [
        [0.0; MAX_STAGES],
        [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            0.946_678_528_081_582_6,
            0.255_701_169_898_328_4,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            3.314_825_187_068_521,
            2.896_124_015_972_201,
            0.998_641_913_997_781_7,
            0.0,
            0.0,
            0.0,
        ],
        [A51, A52, A53, A54, 0.0, 0.0],
        [A51, A52, A53, A54, 1.0, 0.0],
    ],
    c: [
        [0.0; MAX_STAGES],
        [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            -2.430_093_356_833_875,
            -0.206_359_915_709_191_5,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            -0.107_352_905_815_137_5,
            -9.594_562_251_023_355,
            -20.470_286_148_096_16,
            0.0,
            0.0,
            0.0,
        ],
        [
            7.496_443_313_967_647,
            -10.246_804_314_643_52,
            -33.999_903_528_199_05,
            11.708_908_932_061_6,
            0.0,
            0.0,
        ],
        [
            8.083_246_795_921_522,
            -7.981_132_988_064_893,
            -31.521_594_328_743_71,
            16.319_305_431_231_36,
            -6.058_818_238_834_054,
            0.0,
        ],
    ],
    m: [A51, A52, A53, A54, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    d2: [
        10.126_235_083_445_86,
        -7.487_995_877_610_167,
        -34.800_918_615_557_47,
        -7.992_771_707_568_823,
        1.025_137_723_295_662,
        0.0,
    ],
    d3: [
        -0.676_280_339_280_125_3,
        6.087_714_651_680_015,
        16.430_843_208_924_78,
        24.767_225_114_183_86,
        -6.594_389_125_716_872,
        0.0,
    ],
    fsal: false,
    q: 4,
};

fn conv<R: Real>(v: &[f64; MAX_STAGES]) -> [R; MAX_STAGES] {
    let mut o = [R::ZERO; MAX_STAGES];
    for (o, &x) in o.iter_mut().zip(v.iter()) {
        *o = R::of(x);
    }
    o
}

impl<R: Real> Tableau<R> {
    /// The coefficients of `method` in precision `R`.
    pub fn of(method: RosenbrockMethod) -> Self {
        let p = match method {
            RosenbrockMethod::Ros23 => &ROS23,
            RosenbrockMethod::Rodas4 => &RODAS4,
        };
        let mut a = [[R::ZERO; MAX_STAGES]; MAX_STAGES];
        let mut c = [[R::ZERO; MAX_STAGES]; MAX_STAGES];
        for (o, v) in a.iter_mut().zip(p.a.iter()) {
            *o = conv(v);
        }
        for (o, v) in c.iter_mut().zip(p.c.iter()) {
            *o = conv(v);
        }
        Tableau {
            stages: p.stages,
            main_stages: p.main_stages,
            gamma: R::of(p.gamma),
            alpha: conv(&p.alpha),
            gamma_i: conv(&p.gamma_i),
            a,
            c,
            m: conv(&p.m),
            e: conv(&p.e),
            d2: conv(&p.d2),
            d3: conv(&p.d3),
            fsal: p.fsal,
            q: p.q,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stages that re-use `f` or end the step sit where the tableau says (the
    /// orders themselves are measured in `tests/integrators.rs`).
    #[test]
    fn stage_arguments_of_the_stiffly_accurate_and_fsal_stages_are_the_solution() {
        let r = &ROS23;
        // Third stage of ode23s at y₁ = y + Σ m u.
        for j in 0..2 {
            assert!((r.a[2][j] - r.m[j]).abs() < 1e-15);
        }
        let p = &RODAS4;
        // Rodas4: the sixth stage at the embedded solution, y₁ = that + u₆.
        for j in 0..5 {
            assert!((p.a[5][j] - p.m[j]).abs() < 1e-15);
        }
        assert_eq!(p.m[5], 1.0);
        assert_eq!(p.e, [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    }
}
