//! The mount as the FMU computes it, all through the core ([`HemParams`]): the
//! forces, the fluid derivatives, their analytic partial derivatives with
//! respect to the knowns `(x, v, s)`, and the system Co-Simulation integrates
//! between two communication points.

use hemopt_core::hem::{FluidPartials, HemParams, HEM_STATES};
use hemopt_core::ode::System;

use crate::vars::{Var, N_FORCES};

/// Number of knowns: the inputs `x`, `v` and the fluid states.
pub const N_KNOWN: usize = 2 + HEM_STATES;

/// Where the mount is: its inputs and its fluid state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Compression `x_e` (m).
    pub x: f64,
    /// Compression rate `ẋ_e` (m/s).
    pub v: f64,
    /// Fluid state `[P_b, P_1, P_2, Q_b, Q_i, Q_d, X_d]`.
    pub s: [f64; HEM_STATES],
}

/// The forces of [`crate::vars::FORCE_NAMES`] (N).
pub fn forces(hem: &HemParams<f64>, p: &Point) -> [f64; N_FORCES] {
    [
        hem.transmitted_force(&p.s, p.x, p.v),
        hem.upper_force(&p.s, p.x, p.v),
        hem.fluid_transmitted_force(&p.s),
        hem.fluid_upper_force(&p.s),
    ]
}

/// The fluid derivatives, eqs. (1)–(6).
pub fn derivatives(hem: &HemParams<f64>, p: &Point) -> [f64; HEM_STATES] {
    let mut ds = [0.0; HEM_STATES];
    hem.fluid_derivatives(&p.s, p.v, &mut ds);
    ds
}

/// The value of a real variable that the equations compute (`None` for the
/// inputs and parameters, which are not computed).
pub fn computed(hem: &HemParams<f64>, p: &Point, var: Var) -> Option<f64> {
    match var {
        Var::Force(i) => forces(hem, p).get(i).copied(),
        Var::State(i) => p.s.get(i).copied(),
        Var::Derivative(i) => derivatives(hem, p).get(i).copied(),
        _ => None,
    }
}

/// The partial derivatives of every computed variable with respect to the
/// knowns `(x, v, s)`, analytic: the core's [`FluidPartials`] (`ds_ds`, `ds_dv`,
/// the upper force's) and [`HemParams::transmitted_force_partials`], with the
/// rubber's `K_r`, `C_r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gradients {
    forces: [[f64; N_KNOWN]; N_FORCES],
    derivatives: [[f64; N_KNOWN]; HEM_STATES],
}

impl Gradients {
    /// The partials at `p`.
    pub fn at(hem: &HemParams<f64>, p: &Point) -> Self {
        let mut ds = [0.0; HEM_STATES];
        let mut jp = FluidPartials::default();
        hem.fluid_derivatives_and_partials(&p.s, p.v, &mut ds, &mut jp);
        let transmitted = hem.transmitted_force_partials(&p.s);
        let raw = hem.raw();
        let row = |dx: f64, dv: f64, ds: &[f64; HEM_STATES]| {
            let mut r = [0.0; N_KNOWN];
            r[0] = dx;
            r[1] = dv;
            r[2..].copy_from_slice(ds);
            r
        };
        let forces = [
            row(raw.k_r, raw.c_r, &transmitted),
            row(raw.k_r, raw.c_r, &jp.upper),
            row(0.0, 0.0, &transmitted),
            row(0.0, 0.0, &jp.upper),
        ];
        let mut derivatives = [[0.0; N_KNOWN]; HEM_STATES];
        for ((d, dss), dsv) in derivatives.iter_mut().zip(jp.ds_ds.iter()).zip(jp.ds_dv) {
            *d = row(0.0, dsv, dss);
        }
        Gradients {
            forces,
            derivatives,
        }
    }

    /// `∂var/∂(x, v, s)` for a computed variable (`None` for the others).
    pub fn of(&self, var: Var) -> Option<[f64; N_KNOWN]> {
        match var {
            Var::Force(i) => self.forces.get(i).copied(),
            Var::Derivative(i) => self.derivatives.get(i).copied(),
            Var::State(i) => {
                let mut r = [0.0; N_KNOWN];
                *r.get_mut(2 + i)? = 1.0;
                Some(r)
            }
            _ => None,
        }
    }
}

/// The position in `(x, v, s)` of a known variable (`None`: not a known).
pub fn known_index(var: Var) -> Option<usize> {
    match var {
        Var::Input(i) if i < 2 => Some(i),
        Var::State(i) if i < HEM_STATES => Some(2 + i),
        _ => None,
    }
}

/// The knowns of every computed variable: the inputs and states its partials
/// can make non-zero, for `ModelStructure`. Taken from the partials at a few
/// generic points of a mount with every term present: the built-in one (bell
/// plate fitted, nonlinear decoupler) with `A_m ≠ A_p` (else eq. (7) loses its
/// `P_b` term) and a turbulent inertia-track resistance, so that it holds for
/// any mount the FMU may be given.
pub fn dependencies(var: Var) -> Vec<usize> {
    let mut raw = hemopt_core::hem::HemRaw::<f64>::baseline();
    raw.a_m = 1.1 * raw.a_p;
    raw.r_i_turb = 1e12;
    let Ok(hem) = HemParams::new(raw) else {
        return (0..N_KNOWN).collect();
    };
    let n = hem.fluid_atol(1e-4, 1.0);
    let mut any = [false; N_KNOWN];
    for (k, shape) in [
        [0.3, 0.5, -0.2, 0.4, -0.6, 0.7, 0.2],
        [-0.7, 0.1, 0.9, -0.3, 0.2, -0.4, -0.6],
    ]
    .iter()
    .enumerate()
    {
        let mut s = [0.0; HEM_STATES];
        for ((o, f), m) in s.iter_mut().zip(shape).zip(n) {
            *o = f * m;
        }
        let p = Point {
            x: 1e-4,
            v: if k == 0 { 0.03 } else { -0.05 },
            s,
        };
        if let Some(g) = Gradients::at(&hem, &p).of(var) {
            for (a, d) in any.iter_mut().zip(g) {
                *a |= d != 0.0;
            }
        }
    }
    (0..N_KNOWN)
        .filter(|&i| any.get(i) == Some(&true))
        .collect()
}

/// An input held or moving between communication points: its value at the
/// step's start and its first three time derivatives there (zero: not set).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InputPath {
    /// Value at the start of the step.
    pub value: f64,
    /// `d^n/dt^n` at the start, `n = 1, 2, 3`.
    pub der: [f64; 3],
}

impl InputPath {
    /// The value `tau` seconds into the step: the Taylor polynomial.
    pub fn at(&self, tau: f64) -> f64 {
        let [d1, d2, d3] = self.der;
        self.value + tau * (d1 + tau * (d2 / 2.0 + tau * d3 / 6.0))
    }
    /// The rate `tau` seconds into the step.
    pub fn rate(&self, tau: f64) -> f64 {
        let [d1, d2, d3] = self.der;
        d1 + tau * (d2 + tau * d3 / 2.0)
    }
}

/// The fluid driven by `v` along its path from `t0`: the system Co-Simulation
/// integrates over one communication step.
#[derive(Debug, Clone, Copy)]
pub struct Driven<'a> {
    /// The mount.
    pub hem: &'a HemParams<f64>,
    /// The step's start (s).
    pub t0: f64,
    /// The compression rate's path.
    pub v: InputPath,
}

impl System<f64, HEM_STATES> for Driven<'_> {
    fn rhs(&self, t: f64, y: &[f64; HEM_STATES], dydt: &mut [f64; HEM_STATES]) {
        self.hem.fluid_derivatives(y, self.v.at(t - self.t0), dydt);
    }

    fn jacobian(
        &self,
        t: f64,
        y: &[f64; HEM_STATES],
        jac: &mut [[f64; HEM_STATES]; HEM_STATES],
        dfdt: &mut [f64; HEM_STATES],
    ) -> bool {
        let tau = t - self.t0;
        let mut ds = [0.0; HEM_STATES];
        let mut jp = FluidPartials::default();
        self.hem
            .fluid_derivatives_and_partials(y, self.v.at(tau), &mut ds, &mut jp);
        *jac = jp.ds_ds;
        // ∂ṡ/∂t = ∂ṡ/∂ẋ_e · d(ẋ_e)/dt along the path
        let acc = self.v.rate(tau);
        for (o, g) in dfdt.iter_mut().zip(jp.ds_dv) {
            *o = g * acc;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vars::VARIABLES;
    use hemopt_core::hem::{Decoupler, HemRaw};

    fn mounts() -> Vec<HemParams<f64>> {
        let mut out = Vec::new();
        for (bell, dec) in [
            (true, Decoupler::Nonlinear),
            (false, Decoupler::Free),
            (true, Decoupler::Locked),
        ] {
            let mut raw = HemRaw::<f64>::baseline();
            raw.bell = bell;
            raw.decoupler = dec;
            raw.r_i_turb = 3e13;
            out.push(HemParams::new(raw).unwrap());
            raw.a_m = 1.05 * raw.a_p;
            out.push(HemParams::new(raw).unwrap());
        }
        out
    }

    fn value(hem: &HemParams<f64>, p: &Point, var: Var) -> f64 {
        computed(hem, p, var).unwrap()
    }

    /// The analytic partials against central differences of the equations.
    #[test]
    fn gradients_match_finite_differences() {
        for hem in mounts() {
            let n = hem.fluid_atol(1e-4, 1.0);
            let p = Point {
                x: 2e-4,
                v: 0.02,
                s: [
                    0.3 * n[0],
                    0.5 * n[1],
                    -0.2 * n[2],
                    0.4 * n[3],
                    -0.6 * n[4],
                    0.7 * n[5],
                    0.2 * n[6],
                ],
            };
            let g = Gradients::at(&hem, &p);
            let mut scales = [2e-4, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            scales[2..].copy_from_slice(&n);
            for var in VARIABLES {
                let Some(row) = g.of(var) else { continue };
                for (k, &d) in row.iter().enumerate() {
                    let h = 1e-6 * scales[k];
                    let shifted = |sign: f64| {
                        let mut q = p;
                        match k {
                            0 => q.x += sign * h,
                            1 => q.v += sign * h,
                            _ => q.s[k - 2] += sign * h,
                        }
                        value(&hem, &q, var)
                    };
                    let fd = (shifted(1.0) - shifted(-1.0)) / (2.0 * h);
                    let size = row
                        .iter()
                        .zip(scales)
                        .map(|(a, s)| (a * s).abs())
                        .fold(0.0, f64::max)
                        / scales[k];
                    assert!(
                        (fd - d).abs() <= 1e-5 * size.max(d.abs()) + 1e-300,
                        "{var:?} by known {k}: analytic {d:e}, finite difference {fd:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn dependencies_cover_every_non_zero_partial() {
        for hem in mounts() {
            let n = hem.fluid_atol(1e-3, 1.0);
            let p = Point {
                x: -3e-4,
                v: -0.1,
                s: [
                    -0.1 * n[0],
                    0.2 * n[1],
                    0.4 * n[2],
                    -0.5 * n[3],
                    0.1 * n[4],
                    -0.3 * n[5],
                    -0.4 * n[6],
                ],
            };
            let g = Gradients::at(&hem, &p);
            for var in VARIABLES {
                let Some(row) = g.of(var) else { continue };
                let deps = dependencies(var);
                for (k, &d) in row.iter().enumerate() {
                    assert!(d == 0.0 || deps.contains(&k), "{var:?} on known {k}");
                }
            }
        }
        // eq. (3): Ṗ_2 = (Q_i + Q_d)/C_2 and nothing else
        assert_eq!(dependencies(Var::Derivative(2)), vec![2 + 4, 2 + 5]);
        assert_eq!(dependencies(Var::State(3)), vec![2 + 3]);
    }

    #[test]
    fn an_input_path_is_its_taylor_polynomial() {
        let p = InputPath {
            value: 1.0,
            der: [2.0, 6.0, 12.0],
        };
        assert_eq!(p.at(0.0), 1.0);
        assert!((p.at(0.5) - (1.0 + 1.0 + 3.0 * 0.25 + 2.0 * 0.125)).abs() < 1e-15);
        assert!((p.rate(0.5) - (2.0 + 3.0 + 6.0 * 0.25)).abs() < 1e-15);
    }
}
