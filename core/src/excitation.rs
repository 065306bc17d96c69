//! Engine excitation, seed eq. (11): each force or torque component is
//! `a1·ω²·sin θ + a2·ω²·cos θ + a3·ω²·cos 2θ (+ a4·ω²·sin 2θ)`, with the crank
//! angle `θ(t)` integrated exactly from a piecewise-linear speed profile.
//!
//! Eq. (11) writes `ωt` for the crank angle; during a run-up the speed changes, so
//! hemopt uses the integrated angle `θ = ∫ω dt` and the instantaneous `ω`. The `a4`
//! term (second order in quadrature) is absent from eq. (11); it is kept so that
//! engines whose second order is not phase-aligned can be represented (it is zero
//! for the default engine).

use crate::error::ParamError;
use crate::real::Real;

/// Revolutions per minute to rad/s.
pub fn rpm_to_rad_s<R: Real>(rpm: R) -> R {
    rpm * R::of(2.0 * core::f64::consts::PI / 60.0)
}

/// Engine speed versus time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SpeedProfile<R: Real> {
    /// Constant speed (rpm).
    Constant {
        /// Engine speed (rpm).
        rpm: R,
    },
    /// Hold `rpm_start` for `t_settle` s, then ramp linearly to `rpm_end` over
    /// `t_ramp` s, then hold `rpm_end`.
    RunUp {
        /// Start speed (rpm).
        rpm_start: R,
        /// End speed (rpm).
        rpm_end: R,
        /// Settle time at the start speed (s).
        t_settle: R,
        /// Ramp duration (s).
        t_ramp: R,
    },
}

impl<R: Real> SpeedProfile<R> {
    /// A validated constant-speed profile (rpm in (0, 20000]).
    pub fn constant(rpm: R) -> Result<Self, ParamError> {
        ParamError::check("excitation.rpm", rpm.to_f64(), 0.0, 20_000.0, true)?;
        Ok(SpeedProfile::Constant { rpm })
    }

    /// A validated run-up.
    pub fn run_up(rpm_start: R, rpm_end: R, t_settle: R, t_ramp: R) -> Result<Self, ParamError> {
        ParamError::check("run_up.rpm_start", rpm_start.to_f64(), 0.0, 20_000.0, true)?;
        ParamError::check("run_up.rpm_end", rpm_end.to_f64(), 0.0, 20_000.0, true)?;
        ParamError::check("run_up.t_settle", t_settle.to_f64(), 0.0, 3600.0, false)?;
        ParamError::check("run_up.t_ramp", t_ramp.to_f64(), 0.0, 3600.0, true)?;
        Ok(SpeedProfile::RunUp {
            rpm_start,
            rpm_end,
            t_settle,
            t_ramp,
        })
    }

    /// Engine speed at time `t` (rpm).
    pub fn rpm(&self, t: R) -> R {
        match *self {
            SpeedProfile::Constant { rpm } => rpm,
            SpeedProfile::RunUp {
                rpm_start,
                rpm_end,
                t_settle,
                t_ramp,
            } => {
                if t <= t_settle {
                    rpm_start
                } else if t >= t_settle + t_ramp {
                    rpm_end
                } else {
                    rpm_start + (rpm_end - rpm_start) * (t - t_settle) / t_ramp
                }
            }
        }
    }

    /// Angular speed ω(t) (rad/s).
    pub fn omega(&self, t: R) -> R {
        rpm_to_rad_s(self.rpm(t))
    }

    /// Crank angle θ(t) = ∫₀ᵗ ω dt (rad), exact for the piecewise-linear profile.
    pub fn crank_angle(&self, t: R) -> R {
        match *self {
            SpeedProfile::Constant { rpm } => rpm_to_rad_s(rpm) * t,
            SpeedProfile::RunUp {
                rpm_start,
                rpm_end,
                t_settle,
                t_ramp,
            } => {
                let w0 = rpm_to_rad_s(rpm_start);
                let w1 = rpm_to_rad_s(rpm_end);
                if t <= t_settle {
                    w0 * t
                } else {
                    let tr = R::min_of(t - t_settle, t_ramp);
                    let alpha = (w1 - w0) / t_ramp;
                    let ramp = w0 * tr + R::of(0.5) * alpha * tr * tr;
                    let hold = if t > t_settle + t_ramp {
                        w1 * (t - t_settle - t_ramp)
                    } else {
                        R::ZERO
                    };
                    w0 * t_settle + ramp + hold
                }
            }
        }
    }

    /// The time at which the profile has reached its end (s); `0` for constant speed.
    pub fn duration(&self) -> R {
        match *self {
            SpeedProfile::Constant { .. } => R::ZERO,
            SpeedProfile::RunUp {
                t_settle, t_ramp, ..
            } => t_settle + t_ramp,
        }
    }
}

/// Coefficients of one component of eq. (11) (N·s² for a force, N·m·s² for a
/// torque: the amplitude is `a·ω²`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OrderCoeffs<R: Real> {
    /// First order, sine: `a1·ω²·sin θ`.
    pub a1: R,
    /// First order, cosine: `a2·ω²·cos θ`.
    pub a2: R,
    /// Second order, cosine: `a3·ω²·cos 2θ`.
    pub a3: R,
    /// Second order, sine: `a4·ω²·sin 2θ` (not in eq. (11); zero by default).
    pub a4: R,
}

impl<R: Real> OrderCoeffs<R> {
    /// Value of the component at crank angle `theta` and speed `omega`.
    pub fn eval(&self, theta: R, omega: R) -> R {
        let w2 = omega * omega;
        let two = R::of(2.0);
        w2 * (self.a1 * theta.sin()
            + self.a2 * theta.cos()
            + self.a3 * (two * theta).cos()
            + self.a4 * (two * theta).sin())
    }

    /// Every coefficient multiplied by `k`.
    pub fn scaled(&self, k: R) -> Self {
        OrderCoeffs {
            a1: self.a1 * k,
            a2: self.a2 * k,
            a3: self.a3 * k,
            a4: self.a4 * k,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crank_angle_is_the_integral_of_speed() {
        let p = SpeedProfile::<f64>::run_up(1000.0, 5000.0, 0.5, 4.0).unwrap();
        // Trapezoid integration of ω over a fine grid against the closed form.
        let n = 200_000;
        let t_end = 5.2;
        let dt = t_end / f64::from(n);
        let mut theta = 0.0;
        for k in 0..n {
            let t = f64::from(k) * dt;
            theta += 0.5 * dt * (p.omega(t) + p.omega(t + dt));
        }
        let exact = p.crank_angle(t_end);
        assert!((theta - exact).abs() < 1e-6 * exact, "{theta} vs {exact}");
        assert_eq!(p.rpm(0.2), 1000.0);
        assert!((p.rpm(2.5) - 3000.0).abs() < 1e-9);
        assert_eq!(p.rpm(10.0), 5000.0);
    }

    #[test]
    fn order_coefficients_give_the_published_form() {
        let c = OrderCoeffs {
            a1: 1.0,
            a2: 2.0,
            a3: 3.0,
            a4: 0.0,
        };
        let (th, w) = (0.3f64, 100.0f64);
        let expect = w * w * (th.sin() + 2.0 * th.cos() + 3.0 * (2.0 * th).cos());
        assert!((c.eval(th, w) - expect).abs() < 1e-9 * expect.abs());
    }

    #[test]
    fn rejects_a_negative_speed() {
        let e = SpeedProfile::<f64>::constant(-5.0).unwrap_err();
        assert_eq!(e.field, "excitation.rpm");
    }
}
