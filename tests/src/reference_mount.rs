//! An independent reference mount for the tests: the classical inertia-track and
//! decoupler mount (Geisberger et al. 2002, the paper's eqs (1)–(9) without the bell
//! plate), written from `docs/model.md` and not from `hemopt_core::hem`, on the
//! shaker: upper end driven with `x_e = X·sin(ωt)`, base fixed. Its state is
//! `[P_1, P_2, Q_i, Q_d, X_d]`.

use std::f64::consts::PI;

use hemopt_core::hem::HemRaw;
use hemopt_core::ode::System;

/// The classical inertia-track + decoupler mount (Geisberger et al. 2002), written
/// independently of `hem.rs`: state [P_1, P_2, Q_i, Q_d, X_d].
pub struct Classical {
    /// The mount's parameters (the bell plate's are not used).
    pub p: HemRaw<f64>,
    /// Stroke amplitude X (m).
    pub amp: f64,
    /// Angular frequency ω (rad/s).
    pub w: f64,
}

impl Classical {
    /// The upper end's displacement and velocity at `t` (m, m/s).
    pub fn xe(&self, t: f64) -> (f64, f64) {
        (
            self.amp * (self.w * t).sin(),
            self.amp * self.w * (self.w * t).cos(),
        )
    }
    /// The force on the upper end at `t` (N).
    pub fn force(&self, t: f64, s: &[f64; 5]) -> f64 {
        let p = &self.p;
        let (x, v) = self.xe(t);
        let dp = s[0] - s[1];
        let arg = ((2.0 / PI) * s[4] * (dp / p.p_0).atan() - p.x_dmax) / p.x_1;
        let a_dfnc = p.a_d / PI * (PI / 2.0 - arg.atan());
        p.c_r * v
            + p.k_r * x
            + (p.a_p - a_dfnc) * dp
            + p.a_p * s[1]
            + p.a_d * (p.r_d + p.r_d_turb * s[3].abs()) * s[3]
    }
}

impl System<f64, 5> for Classical {
    fn rhs(&self, t: f64, s: &[f64; 5], d: &mut [f64; 5]) {
        let p = &self.p;
        let (_, v) = self.xe(t);
        let (p1, p2, qi, qd, xd) = (s[0], s[1], s[2], s[3], s[4]);
        let expo = ((xd / p.x_0) * (qd / p.q_0).atan()).min(60.0);
        let stop = p.r_0 * expo.exp();
        d[0] = (p.a_p * v - qi - qd) / p.c_1;
        d[1] = (qi + qd) / p.c_2;
        d[2] = (p1 - p2 - (p.r_i + p.r_i_turb * qi.abs()) * qi) / p.i_i;
        d[3] = (p1 - p2 - (p.r_d + p.r_d_turb * qd.abs() + stop) * qd) / p.i_d;
        d[4] = qd / p.a_d;
    }
}
