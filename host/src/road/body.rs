//! The road as the engine's base feels it: the motion of model No. 1's body
//! (heave, roll, pitch), recorded at uniform samples and read back by quintic
//! Hermite interpolation (`docs/model.md` §21). Models No. 2 and No. 3, whose base
//! is the ground, take it as their base motion on the road.
//!
//! Each interval `[t_k, t_k + h]` is the quintic that matches the recorded
//! displacement, velocity and acceleration at both ends (eq. (B1)): the motion is
//! twice continuously differentiable, its acceleration continuous, and its jerk
//! (for the Rosenbrock methods' `∂f/∂t`) the quintic's third derivative. Written
//! here rather than taken from a crate: it is six coefficients per interval, and
//! the interpolation crates offer the cubic Hermite form only.

use hemopt_core::ParamError;

/// Coordinates of the body's motion: heave (m, up), roll and pitch (rad), in
/// model No. 1's order.
pub const BODY_DOF: usize = 3;

/// One sample of the body's motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodySample {
    /// Displacement (m, rad).
    pub q: [f64; BODY_DOF],
    /// Velocity (m/s, rad/s).
    pub v: [f64; BODY_DOF],
    /// Acceleration (m/s², rad/s²).
    pub a: [f64; BODY_DOF],
}

/// The body's motion over `[0, (len − 1) h]`, at rest outside it.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyMotion {
    h: f64,
    samples: Vec<BodySample>,
}

impl BodyMotion {
    /// From samples at `t = k h`, `k = 0, 1, …` (`h` in s, at least two samples).
    pub fn new(h: f64, samples: Vec<BodySample>) -> Result<Self, ParamError> {
        ParamError::check("body_motion.interval_s", h, 0.0, 1.0, true)?;
        if samples.len() < 2 {
            return Err(ParamError {
                field: "body_motion.samples",
                value: samples.len() as f64,
                min: 2.0,
                max: f64::INFINITY,
                min_exclusive: false,
            });
        }
        let finite = samples
            .iter()
            .all(|s| s.q.iter().chain(&s.v).chain(&s.a).all(|x| x.is_finite()));
        if !finite {
            return Err(ParamError {
                field: "body_motion.samples",
                value: f64::NAN,
                min: f64::NEG_INFINITY,
                max: f64::INFINITY,
                min_exclusive: false,
            });
        }
        Ok(BodyMotion { h, samples })
    }

    /// The sample interval (s).
    pub fn interval_s(&self) -> f64 {
        self.h
    }

    /// The recorded samples.
    pub fn samples(&self) -> &[BodySample] {
        &self.samples
    }

    /// The end of the record (s).
    pub fn t_end(&self) -> f64 {
        self.h * (self.samples.len() - 1) as f64
    }

    /// Acceleration and jerk of each coordinate at `t` (s): eq. (B1)'s second and
    /// third derivatives; zero outside the record.
    pub fn acceleration(&self, t: f64) -> ([f64; BODY_DOF], [f64; BODY_DOF]) {
        let zero = ([0.0; BODY_DOF], [0.0; BODY_DOF]);
        if !(t >= 0.0 && t <= self.t_end()) {
            return zero;
        }
        let x = t / self.h;
        let k = (x.floor() as usize).min(self.samples.len() - 2);
        let (Some(s0), Some(s1)) = (self.samples.get(k), self.samples.get(k + 1)) else {
            return zero;
        };
        let s = x - k as f64;
        let h = self.h;
        let mut acc = [0.0; BODY_DOF];
        let mut jerk = [0.0; BODY_DOF];
        for j in 0..BODY_DOF {
            let c = quintic(
                [s0.q[j], h * s0.v[j], h * h * s0.a[j]],
                [s1.q[j], h * s1.v[j], h * h * s1.a[j]],
            );
            acc[j] =
                (2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]))) / (h * h);
            jerk[j] = (6.0 * c[3] + s * (24.0 * c[4] + s * 60.0 * c[5])) / (h * h * h);
        }
        (acc, jerk)
    }
}

/// Coefficients `c_0 … c_5` of the quintic on `s ∈ [0, 1]` with value, first and
/// second derivative `e0` at 0 and `e1` at 1 (derivatives in `s`).
fn quintic(e0: [f64; 3], e1: [f64; 3]) -> [f64; 6] {
    let (c0, c1, c2) = (e0[0], e0[1], 0.5 * e0[2]);
    let x = e1[0] - (c0 + c1 + c2);
    let v = e1[1] - (c1 + 2.0 * c2);
    let a = e1[2] - 2.0 * c2;
    [
        c0,
        c1,
        c2,
        10.0 * x - 4.0 * v + 0.5 * a,
        -15.0 * x + 7.0 * v - a,
        6.0 * x - 3.0 * v + 0.5 * a,
    ]
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::indexing_slicing)]
    use super::*;

    fn record(h: f64, n: usize, f: impl Fn(f64) -> [f64; 4]) -> BodyMotion {
        let samples = (0..n)
            .map(|k| {
                let [q, v, a, _] = f(k as f64 * h);
                BodySample {
                    q: [q, 2.0 * q, -q],
                    v: [v, 2.0 * v, -v],
                    a: [a, 2.0 * a, -a],
                }
            })
            .collect();
        BodyMotion::new(h, samples).unwrap()
    }

    #[test]
    fn a_quintic_is_reproduced_exactly() {
        // q = t⁵ − 2 t³ + t: every derivative up to the fifth is the quintic's own.
        let f = |t: f64| {
            [
                t.powi(5) - 2.0 * t.powi(3) + t,
                5.0 * t.powi(4) - 6.0 * t * t + 1.0,
                20.0 * t.powi(3) - 12.0 * t,
                60.0 * t * t - 12.0,
            ]
        };
        let m = record(0.1, 11, f);
        for i in 0..=97 {
            let t = i as f64 * 0.0103;
            let (a, j) = m.acceleration(t);
            let e = f(t);
            assert!((a[0] - e[2]).abs() < 1e-9, "t {t}: {} vs {}", a[0], e[2]);
            assert!((j[0] - e[3]).abs() < 1e-8, "t {t}: {} vs {}", j[0], e[3]);
            assert!((a[1] - 2.0 * e[2]).abs() < 2e-9 && (a[2] + e[2]).abs() < 1e-9);
        }
    }

    #[test]
    fn the_acceleration_of_a_sinusoid_converges_at_fourth_order() {
        let w = 2.0 * std::f64::consts::PI * 7.0;
        let f = |t: f64| {
            let (s, c) = (w * t).sin_cos();
            [s, w * c, -w * w * s, -w * w * w * c]
        };
        let err = |h: f64| {
            let m = record(h, (1.0 / h) as usize + 1, f);
            (0..1000)
                .map(|i| {
                    let t = 0.0003 + i as f64 * 0.000_997;
                    (m.acceleration(t).0[0] - f(t)[2]).abs()
                })
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (err(0.004), err(0.002));
        let order = (e1 / e2).log2();
        assert!(order > 3.7 && order < 4.5, "order {order} ({e1:e}, {e2:e})");
    }

    #[test]
    fn outside_the_record_the_body_is_at_rest() {
        let m = record(0.01, 5, |t| [t, 1.0, 3.0, 0.0]);
        assert_eq!(m.acceleration(-0.001), ([0.0; 3], [0.0; 3]));
        assert_eq!(m.acceleration(0.0401), ([0.0; 3], [0.0; 3]));
        assert_eq!(m.acceleration(f64::NAN), ([0.0; 3], [0.0; 3]));
        assert!((m.acceleration(0.04).0[0] - 3.0).abs() < 1e-9);
    }

    #[test]
    fn a_record_without_two_finite_samples_is_refused() {
        assert!(BodyMotion::new(0.01, vec![BodySample::default()]).is_err());
        let mut s = vec![BodySample::default(); 3];
        s[1].a[2] = f64::NAN;
        assert!(BodyMotion::new(0.01, s).is_err());
        assert!(BodyMotion::new(0.0, vec![BodySample::default(); 3]).is_err());
    }
}
