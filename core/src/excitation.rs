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

/// The `sin²` fade-in `g(t) = sin²(π t / (2 T))` for `0 < t < T` (0 before, 1
/// from `T` on) and its rate `dg/dt` (1/s): the forcing's fade-in of
/// [`SpeedProfile`], and the taper of a road profile over its first metres
/// (with `t` a distance).
pub fn fade_in_gain<R: Real>(t: R, t_fade: R) -> (R, R) {
    if t >= t_fade {
        return (R::ONE, R::ZERO);
    }
    if t <= R::ZERO {
        return (R::ZERO, R::ZERO);
    }
    // g = sin²(πt/(2T)) = (1 − cos(πt/T))/2, g' = π/(2T)·sin(πt/T)
    let w = R::PI / t_fade;
    let (s, c) = (w * t).sin_cos();
    (R::of(0.5) * (R::ONE - c), R::of(0.5) * w * s)
}

/// Engine speed versus time, and the fade-in of the forcing.
///
/// A run-up holds `rpm_start` for `t_settle` s, ramps linearly to `rpm_end` over
/// `t_ramp` s, then holds `rpm_end`. The forcing's amplitude rises from zero over
/// the first `fade_in` s as `g(t) = sin²(π t / (2 T_f))` (1 afterwards), so that
/// switching the engine on does not ring the model's slow modes into the averaging
/// window (`docs/model.md`, the start transient). Fields are private: a profile that
/// exists is valid.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpeedProfile<R: Real> {
    schedule: Schedule<R>,
    fade_in: R,
}

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
enum Schedule<R: Real> {
    Constant {
        rpm: R,
    },
    RunUp {
        rpm_start: R,
        rpm_end: R,
        t_settle: R,
        t_ramp: R,
    },
}

/// The state of the engine at one instant: what every component of eq. (11) needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase<R: Real> {
    /// ω (rad/s).
    pub omega: R,
    /// dω/dt (rad/s²).
    pub omega_rate: R,
    /// Fade-in gain g(t) (1).
    pub gain: R,
    /// dg/dt (1/s).
    pub gain_rate: R,
    /// sin θ, cos θ, sin 2θ, cos 2θ of the crank angle θ.
    pub sin1: R,
    /// cos θ.
    pub cos1: R,
    /// sin 2θ.
    pub sin2: R,
    /// cos 2θ.
    pub cos2: R,
}

impl<R: Real> SpeedProfile<R> {
    /// A validated constant-speed profile (rpm in (0, 20000]), no fade-in.
    pub fn constant(rpm: R) -> Result<Self, ParamError> {
        ParamError::check("excitation.rpm", rpm.to_f64(), 0.0, 20_000.0, true)?;
        Ok(SpeedProfile {
            schedule: Schedule::Constant { rpm },
            fade_in: R::ZERO,
        })
    }

    /// A validated run-up, no fade-in.
    pub fn run_up(rpm_start: R, rpm_end: R, t_settle: R, t_ramp: R) -> Result<Self, ParamError> {
        ParamError::check("run_up.rpm_start", rpm_start.to_f64(), 0.0, 20_000.0, true)?;
        ParamError::check("run_up.rpm_end", rpm_end.to_f64(), 0.0, 20_000.0, true)?;
        ParamError::check("run_up.t_settle", t_settle.to_f64(), 0.0, 3600.0, false)?;
        ParamError::check("run_up.t_ramp", t_ramp.to_f64(), 0.0, 3600.0, true)?;
        Ok(SpeedProfile {
            schedule: Schedule::RunUp {
                rpm_start,
                rpm_end,
                t_settle,
                t_ramp,
            },
            fade_in: R::ZERO,
        })
    }

    /// The same profile with the forcing faded in over `fade_in` s (in [0, 60]).
    pub fn with_fade_in(self, fade_in: R) -> Result<Self, ParamError> {
        ParamError::check("excitation.fade_in_s", fade_in.to_f64(), 0.0, 60.0, false)?;
        Ok(SpeedProfile { fade_in, ..self })
    }

    /// The fade-in duration (s).
    pub fn fade_in(&self) -> R {
        self.fade_in
    }

    /// Engine speed at time `t` (rpm).
    pub fn rpm(&self, t: R) -> R {
        match self.schedule {
            Schedule::Constant { rpm } => rpm,
            Schedule::RunUp {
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

    /// dω/dt (rad/s²): the ramp's slope on `[t_settle, t_settle + t_ramp)` (the
    /// right-hand derivative at the kinks), zero elsewhere.
    pub fn omega_rate(&self, t: R) -> R {
        match self.schedule {
            Schedule::Constant { .. } => R::ZERO,
            Schedule::RunUp {
                rpm_start,
                rpm_end,
                t_settle,
                t_ramp,
            } => {
                if t >= t_settle && t < t_settle + t_ramp {
                    rpm_to_rad_s(rpm_end - rpm_start) / t_ramp
                } else {
                    R::ZERO
                }
            }
        }
    }

    /// Crank angle θ(t) = ∫₀ᵗ ω dt (rad), exact for the piecewise-linear profile.
    pub fn crank_angle(&self, t: R) -> R {
        match self.schedule {
            Schedule::Constant { rpm } => rpm_to_rad_s(rpm) * t,
            Schedule::RunUp {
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

    /// Fade-in gain `g(t)` and its rate `dg/dt` (1/s).
    pub fn gain(&self, t: R) -> (R, R) {
        fade_in_gain(t, self.fade_in)
    }

    /// Everything eq. (11) needs at time `t`, with one sine–cosine pair.
    pub fn phase(&self, t: R) -> Phase<R> {
        let (sin1, cos1) = self.crank_angle(t).sin_cos();
        let (gain, gain_rate) = self.gain(t);
        Phase {
            omega: self.omega(t),
            omega_rate: self.omega_rate(t),
            gain,
            gain_rate,
            sin1,
            cos1,
            sin2: R::of(2.0) * sin1 * cos1,
            cos2: (cos1 - sin1) * (cos1 + sin1),
        }
    }

    /// The time at which the profile has reached its end (s); `0` for constant speed.
    pub fn duration(&self) -> R {
        match self.schedule {
            Schedule::Constant { .. } => R::ZERO,
            Schedule::RunUp {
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
    /// The component at `phase`: `g·ω²·(a1 sin θ + a2 cos θ + a3 cos 2θ + a4 sin 2θ)`.
    pub fn value(&self, phase: &Phase<R>) -> R {
        phase.gain * (phase.omega * phase.omega) * self.shape(phase)
    }

    /// The component and its time derivative at `phase` (unit, unit/s).
    pub fn value_and_rate(&self, phase: &Phase<R>) -> (R, R) {
        let p = phase;
        let two = R::of(2.0);
        let s = self.shape(p);
        let ds =
            self.a1 * p.cos1 - self.a2 * p.sin1 - two * self.a3 * p.sin2 + two * self.a4 * p.cos2;
        let w2 = p.omega * p.omega;
        let rate =
            p.gain_rate * w2 * s + p.gain * (two * p.omega * p.omega_rate * s + w2 * p.omega * ds);
        (p.gain * w2 * s, rate)
    }

    fn shape(&self, p: &Phase<R>) -> R {
        self.a1 * p.sin1 + self.a2 * p.cos1 + self.a3 * p.cos2 + self.a4 * p.sin2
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
        let p = SpeedProfile::<f64>::constant(1000.0).unwrap();
        let t = 0.0123;
        let (th, w) = (p.crank_angle(t), p.omega(t));
        let expect = w * w * (th.sin() + 2.0 * th.cos() + 3.0 * (2.0 * th).cos());
        assert!((c.value(&p.phase(t)) - expect).abs() < 1e-9 * expect.abs());
    }

    #[test]
    fn rate_of_the_faded_run_up_forcing_is_its_time_derivative() {
        let c = OrderCoeffs {
            a1: 0.3,
            a2: -1.0,
            a3: 0.5,
            a4: 0.2,
        };
        let p = SpeedProfile::<f64>::run_up(1000.0, 5000.0, 0.5, 4.0)
            .unwrap()
            .with_fade_in(0.3)
            .unwrap();
        for t in [0.01, 0.17, 0.29, 0.31, 0.6, 2.0, 4.4, 4.7] {
            let ht = 1e-7;
            let fd = (c.value(&p.phase(t + ht)) - c.value(&p.phase(t - ht))) / (2.0 * ht);
            let (v, r) = c.value_and_rate(&p.phase(t));
            assert_eq!(v, c.value(&p.phase(t)));
            assert!(
                (fd - r).abs() <= 1e-6 * r.abs().max(1.0),
                "t = {t}: {r} vs {fd}"
            );
        }
        assert_eq!(p.gain(0.0), (0.0, 0.0));
        assert_eq!(p.gain(0.3), (1.0, 0.0));
        assert!((p.gain(0.15).0 - 0.5).abs() < 1e-15);
    }

    #[test]
    fn rejects_a_negative_speed() {
        let e = SpeedProfile::<f64>::constant(-5.0).unwrap_err();
        assert_eq!(e.field, "excitation.rpm");
    }
}
