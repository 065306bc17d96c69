//! Classical global-optimization test functions (the benchmark set of Hedar &
//! Fukushima's DTS paper, §5 of the reference notes).
//!
//! Not part of the optimizer: the module exists only with the core's `testfns`
//! feature (off by default; the host enables it for `dts-bench`) and in the
//! core's own tests, so the firmware and other users of the core never see it.
//!
//! Each function is written once, generic over [`Real`] and over a slice of any
//! length, so that the same formula serves the f64 benchmark on the host and the
//! f32 checks of the core's tests. [`TestFunction`] bundles a function with its
//! box, its known optimum `f*` and its name; [`by_name`] looks one up by the
//! names of the `dts-bench` command.
//!
//! Coordinates are read through iterators and `get` (never `x[i]`) so that a
//! slice shorter than the function's dimension gives a wrong value, not a panic.

use crate::real::Real;

#[inline(always)]
fn c<R: Real>(x: f64) -> R {
    R::of(x)
}

#[inline(always)]
fn get<R: Real>(x: &[R], i: usize) -> R {
    x.get(i).copied().unwrap_or(R::ZERO)
}

/// Branin RC, `x1 ∈ [−5, 10]`, `x2 ∈ [0, 15]`, `f* = 0.397887…` at three points.
pub fn branin<R: Real>(x: &[R]) -> R {
    let (x1, x2) = (get(x, 0), get(x, 1));
    let pi = R::PI;
    let a =
        x2 - c::<R>(5.1) / (c::<R>(4.0) * pi * pi) * x1 * x1 + c::<R>(5.0) / pi * x1 - c::<R>(6.0);
    a * a + c::<R>(10.0) * (R::ONE - R::ONE / (c::<R>(8.0) * pi)) * x1.cos() + c::<R>(10.0)
}

/// Goldstein–Price, `[−2, 2]²`, `f* = 3` at `(0, −1)`.
pub fn goldstein_price<R: Real>(x: &[R]) -> R {
    let (x1, x2) = (get(x, 0), get(x, 1));
    let s = x1 + x2 + R::ONE;
    let a = R::ONE
        + s * s
            * (c::<R>(19.0) - c::<R>(14.0) * x1 + c::<R>(3.0) * x1 * x1 - c::<R>(14.0) * x2
                + c::<R>(6.0) * x1 * x2
                + c::<R>(3.0) * x2 * x2);
    let d = c::<R>(2.0) * x1 - c::<R>(3.0) * x2;
    let b = c::<R>(30.0)
        + d * d
            * (c::<R>(18.0) - c::<R>(32.0) * x1 + c::<R>(12.0) * x1 * x1 + c::<R>(48.0) * x2
                - c::<R>(36.0) * x1 * x2
                + c::<R>(27.0) * x2 * x2);
    a * b
}

/// Easom, `[−100, 100]²`, `f* = −1` at `(π, π)`; flat (exactly 0 in floating
/// point) over most of the box.
pub fn easom<R: Real>(x: &[R]) -> R {
    let (x1, x2) = (get(x, 0), get(x, 1));
    let d1 = x1 - R::PI;
    let d2 = x2 - R::PI;
    -(x1.cos() * x2.cos() * (-(d1 * d1) - d2 * d2).exp())
}

/// Shubert, `[−10, 10]²`, `f* = −186.7309088` at 18 points.
pub fn shubert<R: Real>(x: &[R]) -> R {
    let term = |v: R| {
        let mut s = R::ZERO;
        for i in 1..=5u32 {
            let fi = R::of(f64::from(i));
            s += fi * ((fi + R::ONE) * v + fi).cos();
        }
        s
    };
    term(get(x, 0)) * term(get(x, 1))
}

/// De Joung (sphere), `[−5.12, 5.12]ⁿ`, `f* = 0` at the origin.
pub fn de_joung<R: Real>(x: &[R]) -> R {
    x.iter().fold(R::ZERO, |s, &v| s + v * v)
}

/// Hartmann H3,4 constants (Hedar's `hart3.m`; `p41 = 0.03815`).
const H3_A: [[f64; 3]; 4] = [
    [3.0, 10.0, 30.0],
    [0.1, 10.0, 35.0],
    [3.0, 10.0, 30.0],
    [0.1, 10.0, 35.0],
];
const H3_P: [[f64; 3]; 4] = [
    [0.3689, 0.1170, 0.2673],
    [0.4699, 0.4387, 0.7470],
    [0.1091, 0.8732, 0.5547],
    [0.03815, 0.5743, 0.8828],
];
/// Hartmann H6,4 constants (Hedar's `hart6.m`).
const H6_A: [[f64; 6]; 4] = [
    [10.0, 3.0, 17.0, 3.5, 1.7, 8.0],
    [0.05, 10.0, 17.0, 0.1, 8.0, 14.0],
    [3.0, 3.5, 1.7, 10.0, 17.0, 8.0],
    [17.0, 8.0, 0.05, 10.0, 0.1, 14.0],
];
const H6_P: [[f64; 6]; 4] = [
    [0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886],
    [0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991],
    [0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650],
    [0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381],
];
const HARTMANN_C: [f64; 4] = [1.0, 1.2, 3.0, 3.2];

fn hartmann<R: Real, const D: usize>(x: &[R], a: &[[f64; D]; 4], p: &[[f64; D]; 4]) -> R {
    let mut s = R::ZERO;
    for ((ai, pi), &ci) in a.iter().zip(p.iter()).zip(HARTMANN_C.iter()) {
        let mut e = R::ZERO;
        for ((&aij, &pij), &xj) in ai.iter().zip(pi.iter()).zip(x.iter()) {
            let d = xj - R::of(pij);
            e += R::of(aij) * d * d;
        }
        s += R::of(ci) * (-e).exp();
    }
    -s
}

/// Hartmann H3,4, `[0, 1]³`, `f* = −3.8627821478`.
pub fn hartmann3<R: Real>(x: &[R]) -> R {
    hartmann(x, &H3_A, &H3_P)
}

/// Hartmann H6,4, `[0, 1]⁶`, `f* = −3.3223680114`.
pub fn hartmann6<R: Real>(x: &[R]) -> R {
    hartmann(x, &H6_A, &H6_P)
}

/// Shekel centres `a_i` (Hedar's `shekel.m`).
const SHEKEL_A: [[f64; 4]; 10] = [
    [4.0, 4.0, 4.0, 4.0],
    [1.0, 1.0, 1.0, 1.0],
    [8.0, 8.0, 8.0, 8.0],
    [6.0, 6.0, 6.0, 6.0],
    [3.0, 7.0, 3.0, 7.0],
    [2.0, 9.0, 2.0, 9.0],
    [5.0, 5.0, 3.0, 3.0],
    [8.0, 1.0, 8.0, 1.0],
    [6.0, 2.0, 6.0, 2.0],
    [7.0, 3.6, 7.0, 3.6],
];
const SHEKEL_C: [f64; 10] = [0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5];

/// Shekel S4,m over the first `m` centres, `[0, 10]⁴`.
pub fn shekel<R: Real>(x: &[R], m: usize) -> R {
    let mut s = R::ZERO;
    for (ai, &ci) in SHEKEL_A.iter().zip(SHEKEL_C.iter()).take(m) {
        let mut d2 = R::ZERO;
        for (&aij, &xj) in ai.iter().zip(x.iter()) {
            let d = xj - R::of(aij);
            d2 += d * d;
        }
        s += R::ONE / (d2 + R::of(ci));
    }
    -s
}

/// Rosenbrock R_n, `[−5, 10]ⁿ`, `f* = 0` at `(1, …, 1)`.
pub fn rosenbrock<R: Real>(x: &[R]) -> R {
    let mut s = R::ZERO;
    for w in x.windows(2) {
        let (a, b) = (get(w, 0), get(w, 1));
        let t = a * a - b;
        s += c::<R>(100.0) * t * t + (a - R::ONE) * (a - R::ONE);
    }
    s
}

/// Zakharov Z_n, `[−5, 10]ⁿ`, `f* = 0` at the origin.
pub fn zakharov<R: Real>(x: &[R]) -> R {
    let mut s1 = R::ZERO;
    let mut s2 = R::ZERO;
    for (j, &v) in x.iter().enumerate() {
        s1 += v * v;
        s2 += c::<R>(0.5) * R::of_usize(j + 1) * v;
    }
    let s22 = s2 * s2;
    s1 + s22 + s22 * s22
}

/// A test function with its box and known optimum.
#[derive(Debug, Clone, Copy)]
pub struct TestFunction {
    /// The `dts-bench` name.
    pub name: &'static str,
    /// The paper's short label (`RC`, `GP`, `H3,4`, …).
    pub label: &'static str,
    /// Number of variables.
    pub dimension: usize,
    /// Lower bounds, one per variable.
    pub lower: &'static [f64],
    /// Upper bounds, one per variable.
    pub upper: &'static [f64],
    /// The global minimum value.
    pub f_star: f64,
    /// The function in f64.
    pub eval: fn(&[f64]) -> f64,
}

impl TestFunction {
    /// `f(x)` in f64.
    pub fn value(&self, x: &[f64]) -> f64 {
        (self.eval)(x)
    }
    /// The benchmark success criterion `|f − f*| < 1e-4·|f*| + 1e-6`.
    pub fn is_success(&self, f: f64) -> bool {
        (f - self.f_star).abs() < 1e-4 * self.f_star.abs() + 1e-6
    }
}

const ONES_LO: [f64; 6] = [0.0; 6];
const ONES_HI: [f64; 6] = [1.0; 6];
const RZ_LO: [f64; 10] = [-5.0; 10];
const RZ_HI: [f64; 10] = [10.0; 10];

/// All sixteen benchmark functions, in the order of the results tables.
pub const ALL: [TestFunction; 16] = [
    TestFunction {
        name: "branin",
        label: "RC",
        dimension: 2,
        lower: &[-5.0, 0.0],
        upper: &[10.0, 15.0],
        f_star: 0.397_887_357_729_738,
        eval: branin::<f64>,
    },
    TestFunction {
        name: "easom",
        label: "ES",
        dimension: 2,
        lower: &[-100.0, -100.0],
        upper: &[100.0, 100.0],
        f_star: -1.0,
        eval: easom::<f64>,
    },
    TestFunction {
        name: "goldstein-price",
        label: "GP",
        dimension: 2,
        lower: &[-2.0, -2.0],
        upper: &[2.0, 2.0],
        f_star: 3.0,
        eval: goldstein_price::<f64>,
    },
    TestFunction {
        name: "shubert",
        label: "SH",
        dimension: 2,
        lower: &[-10.0, -10.0],
        upper: &[10.0, 10.0],
        f_star: -186.730_908_831_024,
        eval: shubert::<f64>,
    },
    TestFunction {
        name: "de-joung",
        label: "DJ",
        dimension: 3,
        lower: &[-5.12, -5.12, -5.12],
        upper: &[5.12, 5.12, 5.12],
        f_star: 0.0,
        eval: de_joung::<f64>,
    },
    TestFunction {
        name: "hartmann3",
        label: "H3,4",
        dimension: 3,
        lower: &[0.0, 0.0, 0.0],
        upper: &[1.0, 1.0, 1.0],
        f_star: -3.862_782_147_8,
        eval: hartmann3::<f64>,
    },
    TestFunction {
        name: "shekel5",
        label: "S4,5",
        dimension: 4,
        lower: &[0.0; 4],
        upper: &[10.0; 4],
        f_star: -10.153_199_679_1,
        eval: |x| shekel::<f64>(x, 5),
    },
    TestFunction {
        name: "shekel7",
        label: "S4,7",
        dimension: 4,
        lower: &[0.0; 4],
        upper: &[10.0; 4],
        f_star: -10.402_940_566_8,
        eval: |x| shekel::<f64>(x, 7),
    },
    TestFunction {
        name: "shekel10",
        label: "S4,10",
        dimension: 4,
        lower: &[0.0; 4],
        upper: &[10.0; 4],
        f_star: -10.536_409_816_7,
        eval: |x| shekel::<f64>(x, 10),
    },
    TestFunction {
        name: "hartmann6",
        label: "H6,4",
        dimension: 6,
        lower: &ONES_LO,
        upper: &ONES_HI,
        f_star: -3.322_368_011_4,
        eval: hartmann6::<f64>,
    },
    TestFunction {
        name: "rosenbrock2",
        label: "R2",
        dimension: 2,
        lower: &[-5.0; 2],
        upper: &[10.0; 2],
        f_star: 0.0,
        eval: rosenbrock::<f64>,
    },
    TestFunction {
        name: "zakharov2",
        label: "Z2",
        dimension: 2,
        lower: &[-5.0; 2],
        upper: &[10.0; 2],
        f_star: 0.0,
        eval: zakharov::<f64>,
    },
    TestFunction {
        name: "rosenbrock5",
        label: "R5",
        dimension: 5,
        lower: &[-5.0; 5],
        upper: &[10.0; 5],
        f_star: 0.0,
        eval: rosenbrock::<f64>,
    },
    TestFunction {
        name: "zakharov5",
        label: "Z5",
        dimension: 5,
        lower: &[-5.0; 5],
        upper: &[10.0; 5],
        f_star: 0.0,
        eval: zakharov::<f64>,
    },
    TestFunction {
        name: "rosenbrock10",
        label: "R10",
        dimension: 10,
        lower: &RZ_LO,
        upper: &RZ_HI,
        f_star: 0.0,
        eval: rosenbrock::<f64>,
    },
    TestFunction {
        name: "zakharov10",
        label: "Z10",
        dimension: 10,
        lower: &RZ_LO,
        upper: &RZ_HI,
        f_star: 0.0,
        eval: zakharov::<f64>,
    },
];

/// The sixteen `dts-bench` names, in table order.
pub const NAMES: [&str; 16] = [
    "branin",
    "easom",
    "goldstein-price",
    "shubert",
    "de-joung",
    "hartmann3",
    "shekel5",
    "shekel7",
    "shekel10",
    "hartmann6",
    "rosenbrock2",
    "zakharov2",
    "rosenbrock5",
    "zakharov5",
    "rosenbrock10",
    "zakharov10",
];

/// The test function called `name` (a `dts-bench` name, exact match).
pub fn by_name(name: &str) -> Option<&'static TestFunction> {
    ALL.iter().find(|t| t.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMISERS: [(&str, &[f64]); 16] = [
        ("branin", &[core::f64::consts::PI, 2.275]),
        ("easom", &[core::f64::consts::PI, core::f64::consts::PI]),
        ("goldstein-price", &[0.0, -1.0]),
        ("shubert", &[-0.800_321, 4.858_057]),
        ("de-joung", &[0.0, 0.0, 0.0]),
        ("hartmann3", &[0.114_614, 0.555_649, 0.852_547]),
        ("shekel5", &[4.00004, 4.00013, 4.00004, 4.00013]),
        ("shekel7", &[4.00057, 4.00069, 3.99949, 3.99961]),
        ("shekel10", &[4.00075, 4.00059, 3.99966, 3.99951]),
        (
            "hartmann6",
            &[
                0.201_690, 0.150_011, 0.476_874, 0.275_332, 0.311_652, 0.657_300,
            ],
        ),
        ("rosenbrock2", &[1.0, 1.0]),
        ("zakharov2", &[0.0, 0.0]),
        ("rosenbrock5", &[1.0; 5]),
        ("zakharov5", &[0.0; 5]),
        ("rosenbrock10", &[1.0; 10]),
        ("zakharov10", &[0.0; 10]),
    ];

    #[test]
    fn every_function_meets_its_optimum_at_the_known_minimiser() {
        for (name, x) in MINIMISERS {
            let t = by_name(name).unwrap();
            assert_eq!(t.dimension, x.len(), "{name}");
            assert_eq!(t.lower.len(), t.dimension, "{name}");
            assert_eq!(t.upper.len(), t.dimension, "{name}");
            let f = t.value(x);
            assert!(t.is_success(f), "{name}: f = {f}, f* = {}", t.f_star);
        }
    }

    #[test]
    fn no_point_of_a_coarse_grid_beats_the_stated_optimum() {
        for t in ALL.iter().filter(|t| t.dimension <= 4) {
            let steps = if t.dimension <= 2 { 200 } else { 12 };
            let mut idx = [0usize; 4];
            loop {
                let x: heapless::Vec<f64, 4> = (0..t.dimension)
                    .map(|i| {
                        let (l, u) = (t.lower[i], t.upper[i]);
                        l + (u - l) * idx[i] as f64 / steps as f64
                    })
                    .collect();
                let f = t.value(&x);
                assert!(f >= t.f_star - 1e-6, "{}: f({x:?}) = {f}", t.name);
                let mut k = 0;
                while k < t.dimension {
                    idx[k] += 1;
                    if idx[k] <= steps {
                        break;
                    }
                    idx[k] = 0;
                    k += 1;
                }
                if k == t.dimension {
                    break;
                }
            }
        }
    }

    #[test]
    fn names_and_table_agree_and_lookup_rejects_unknown_names() {
        for (t, n) in ALL.iter().zip(NAMES.iter()) {
            assert_eq!(t.name, *n);
        }
        assert!(by_name("rastrigin").is_none());
    }

    #[test]
    fn f32_and_f64_formulas_agree() {
        let x = [0.3f64, 0.7, 0.2, 0.9, 0.5, 0.1];
        let x32 = x.map(|v| v as f32);
        let pairs: [(f64, f32); 4] = [
            (hartmann6(&x), hartmann6(&x32)),
            (shekel(&x[..4], 10), shekel(&x32[..4], 10)),
            (branin(&x[..2]), branin(&x32[..2])),
            (zakharov(&x), zakharov(&x32)),
        ];
        for (a, b) in pairs {
            assert!(
                (a - f64::from(b)).abs() < 1e-5 * (1.0 + a.abs()),
                "{a} vs {b}"
            );
        }
    }
}
