//! The coefficients of eq. (11) from the engine's geometry: the slider-crank
//! forces and torques of every cylinder and counterweight summed about the CG
//! (the derivation is in the parent module's documentation).

use hemopt_core::excitation::{OrderCoeffs, Phase};

use super::{cross, EngineConfig, EngineConfigError};

/// The six components of eq. (11) in the paper's frame, acting at the engine CG.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineCoefficients {
    /// Force `F_Ex, F_Ey, F_Ez` (paper frame; N·s², amplitude `a·ω²` in N).
    pub force: [OrderCoeffs<f64>; 3],
    /// Torque `T_Ex, T_Ey, T_Ez` (paper frame; N·m·s²).
    pub torque: [OrderCoeffs<f64>; 3],
}

impl EngineCoefficients {
    /// No excitation.
    pub fn zero() -> Self {
        EngineCoefficients::default()
    }

    /// A purely vertical force (paper `x`) with the given coefficients.
    pub fn vertical(c: OrderCoeffs<f64>) -> Self {
        let mut e = EngineCoefficients::default();
        e.force[0] = c;
        e
    }

    /// The six components `[F_x, F_y, F_z, T_x, T_y, T_z]`.
    pub fn components(&self) -> [OrderCoeffs<f64>; 6] {
        let [f0, f1, f2] = self.force;
        let [t0, t1, t2] = self.torque;
        [f0, f1, f2, t0, t1, t2]
    }

    /// The vertical force component (paper `x`), e.g. for model No. 3.
    pub fn vertical_force(&self) -> OrderCoeffs<f64> {
        self.force[0]
    }

    /// `[F_x, F_y, F_z, T_x, T_y, T_z]` at the engine's `phase`: N and N·m.
    pub fn eval(&self, phase: &Phase<f64>) -> [f64; 6] {
        self.components().map(|a| a.value(phase))
    }

    /// [`eval`](Self::eval) and its time derivative (N/s, N·m/s).
    pub fn eval_with_rate(&self, phase: &Phase<f64>) -> ([f64; 6], [f64; 6]) {
        let mut v = [0.0; 6];
        let mut r = [0.0; 6];
        for ((a, vo), ro) in self.components().iter().zip(v.iter_mut()).zip(r.iter_mut()) {
            (*vo, *ro) = a.value_and_rate(phase);
        }
        (v, r)
    }

    /// Every coefficient multiplied by `k`.
    pub fn scaled(&self, k: f64) -> Self {
        EngineCoefficients {
            force: self.force.map(|c| c.scaled(k)),
            torque: self.torque.map(|c| c.scaled(k)),
        }
    }
}

/// A vector quantity `(s1 sin θ + c1 cos θ + c2 cos 2θ + s2 sin 2θ) ω²`, NVHteam frame.
#[derive(Debug, Clone, Copy, Default)]
struct Harmonic {
    s1: [f64; 3],
    c1: [f64; 3],
    c2: [f64; 3],
    s2: [f64; 3],
}

impl Harmonic {
    fn add(&mut self, o: &Harmonic) {
        for k in 0..3 {
            self.s1[k] += o.s1[k];
            self.c1[k] += o.c1[k];
            self.c2[k] += o.c2[k];
            self.s2[k] += o.s2[k];
        }
    }
    /// `p × self` for a fixed point `p`.
    fn moment(&self, p: [f64; 3]) -> Harmonic {
        Harmonic {
            s1: cross(p, self.s1),
            c1: cross(p, self.c1),
            c2: cross(p, self.c2),
            s2: cross(p, self.s2),
        }
    }
    /// `dir · (a cos(θ + β) + b cos 2(θ + β) + c sin(θ + β) + d sin 2(θ + β))`.
    fn along(dir: [f64; 3], beta: f64, a: f64, b: f64, c: f64, d: f64) -> Harmonic {
        let (sb, cb) = beta.sin_cos();
        let (s2b, c2b) = (2.0 * beta).sin_cos();
        // cos(θ+β) = cosθ cosβ − sinθ sinβ;  sin(θ+β) = sinθ cosβ + cosθ sinβ
        let s1 = -a * sb + c * cb;
        let c1 = a * cb + c * sb;
        let c2 = b * c2b + d * s2b;
        let s2 = -b * s2b + d * c2b;
        Harmonic {
            s1: dir.map(|x| x * s1),
            c1: dir.map(|x| x * c1),
            c2: dir.map(|x| x * c2),
            s2: dir.map(|x| x * s2),
        }
    }
    fn component(&self, k: usize) -> OrderCoeffs<f64> {
        OrderCoeffs {
            a1: self.s1[k],
            a2: self.c1[k],
            a3: self.c2[k],
            a4: self.s2[k],
        }
    }
}

impl EngineConfig {
    /// Force on the block at the CG and moment about the CG, NVHteam frame.
    fn harmonics(&self) -> (Harmonic, Harmonic) {
        let m = self.reciprocating_mass_kg;
        let r = self.crank_radius_m;
        let lam = self.lambda();
        let c = self.crank_axis();
        let y_hat = [0.0, 1.0, 0.0];
        let at_axial = |a: f64| {
            [
                self.crank_centre_m[0] + a * y_hat[0],
                self.crank_centre_m[1] + a * y_hat[1],
                self.crank_centre_m[2] + a * y_hat[2],
            ]
        };
        let mut force = Harmonic::default();
        let mut moment = Harmonic::default();
        for cyl in &self.cylinders {
            let psi = (self.tilt_deg + cyl.bank_angle_deg).to_radians();
            let beta = cyl.crank_phase_deg.to_radians() - psi;
            let e = self.plane_direction(psi);
            // F_j = m r ω² (cos θ_j + λ cos 2θ_j) e_j
            let f = Harmonic::along(e, beta, m * r, m * r * lam, 0.0, 0.0);
            moment.add(&f.moment(at_axial(cyl.axial_position_m)));
            force.add(&f);
            // T_j = m r² ω² (−(λ/4) sin θ_j + ½ sin 2θ_j) about the crank axis
            let t = Harmonic::along(c, beta, 0.0, 0.0, -m * r * r * lam / 4.0, 0.5 * m * r * r);
            moment.add(&t);
        }
        for cw in &self.counterweights {
            // b m r ω² u(θ + φ): u = ẑ cos γ + (c × ẑ) sin γ
            let phi = cw.phase_deg.to_radians();
            let mr = cw.balance * m * r;
            let zdir = [0.0, 0.0, 1.0];
            let sdir = cross(c, zdir);
            let mut f = Harmonic::along(zdir, phi, mr, 0.0, 0.0, 0.0);
            f.add(&Harmonic::along(sdir, phi, 0.0, 0.0, mr, 0.0));
            moment.add(&f.moment(at_axial(cw.axial_position_m)));
            force.add(&f);
        }
        let gt = &self.gas_torque;
        if gt.amplitude_n_m != 0.0 {
            let w_ref = gt.reference_rpm * std::f64::consts::PI / 30.0;
            let a = gt.amplitude_n_m / (w_ref * w_ref);
            // sin(2θ + φ) = sin 2(θ + φ/2)
            let half = 0.5 * gt.phase_deg.to_radians();
            moment.add(&Harmonic::along(c, half, 0.0, 0.0, 0.0, a));
        }
        (force, moment)
    }

    /// The coefficients of eq. (11) for the six components, paper frame.
    pub fn coefficients(&self) -> EngineCoefficients {
        let (f, t) = self.harmonics();
        // paper (x, y, z) = NVHteam (z, x, y)
        let map = |h: &Harmonic| [h.component(2), h.component(0), h.component(1)];
        EngineCoefficients {
            force: map(&f),
            torque: map(&t),
        }
    }

    /// Validate, then compute the coefficients.
    pub fn checked_coefficients(&self) -> Result<EngineCoefficients, EngineConfigError> {
        self.validate()?;
        Ok(self.coefficients())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_engine_shakes_vertically_at_first_and_second_order() {
        let e = EngineConfig::default();
        e.validate().unwrap();
        let c = e.coefficients();
        let mr = 0.55 * 0.043;
        let fx = c.vertical_force();
        assert!((fx.a2 - mr).abs() < 1e-12 * mr, "{fx:?}");
        assert!(fx.a1.abs() < 1e-15);
        let lam = 0.043 / 0.139;
        assert!((fx.a3 - 3f64.sqrt() * mr * lam).abs() < 1e-12, "{fx:?}");
    }

    #[test]
    fn rejects_a_rod_shorter_than_twice_the_crank_radius() {
        let e = EngineConfig {
            rod_length_m: 0.05,
            ..EngineConfig::default()
        };
        let err = e.validate().unwrap_err();
        assert_eq!(err.field, "engine.rod_length_m");
    }
}
