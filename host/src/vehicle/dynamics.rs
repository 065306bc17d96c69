//! The first-order system `y = [q, q̇, fluid₁, fluid₂, fluid₃]` that models No. 1
//! and No. 2 share: the linear mechanical part of [`Structure`] (as `M⁻¹K`, `M⁻¹C`),
//! each mount's fluid through the core's eqs. (1)–(9), the engine excitation of
//! eq. (11), the road under the tyres of eq. (12) (model No. 1, when it has one)
//! and the gyroscopic term of the engine's full inertia tensor; and the outputs
//! read from it (mount forces, seat acceleration, energy).

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

use hemopt_core::excitation::SpeedProfile;
use hemopt_core::hem::{HemParams, HEM_STATES};
use serde::Serialize;

use super::algebra::{cross, dot, invert, mat3_vec, matmul, matvec};
use super::config::MountConfig;
use super::structure::Structure;
use super::{VehicleError, FLUID_STATES, MOUNTS};
use crate::engine::EngineCoefficients;
use crate::road::{WheelInput, WHEELS};

/// The forces of one mount at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MountForce {
    /// Force of the mount on the base (body or ground), paper frame (N): rubber
    /// `K d + C ḋ` plus the fluid's `−F_T n`.
    pub on_base_n: [f64; 3],
    /// Axial compression `x_e = −n·d` (m).
    pub compression_m: f64,
    /// Fluid part of the transmitted force, eq. (7) (N, compression positive).
    pub fluid_transmitted_n: f64,
    /// Fluid part of the force on the engine side, eq. (9) (N, compression positive).
    pub fluid_upper_n: f64,
}

impl MountForce {
    /// Vertical force pushing the base down (N): `−on_base_n[0]`, the sense of a
    /// static engine weight and of model No. 3's eq. (7) force.
    pub fn vertical_down_n(&self) -> f64 {
        -self.on_base_n[0]
    }
}

/// Per-mount quantities of the first-order system.
#[derive(Debug, Clone)]
pub(crate) struct FluidLink {
    /// `M⁻¹ b_upper`.
    pub g_upper: Vec<f64>,
    /// `M⁻¹ b_base`.
    pub g_base: Vec<f64>,
    /// Seat-row projections of the two.
    seat_upper: f64,
    seat_base: f64,
}

/// The road under the tyres: eq. (12)'s `k_tj x_tj` on each wheel's row.
#[derive(Debug, Clone)]
pub(crate) struct RoadLink {
    input: std::sync::Arc<dyn WheelInput>,
    /// `M⁻¹ e_j k_tj` of each wheel `j` (n×4, row-major).
    gain: Vec<f64>,
}

/// The first-order system `y = [q, v, fluid₁, fluid₂, fluid₃]` shared by both models.
#[derive(Debug, Clone)]
pub struct Dynamics {
    pub(crate) st: Structure,
    /// The fluid of each mount (the shared `[hem]` with the mount's own values,
    /// after the design).
    pub(crate) hems: [HemParams<f64>; MOUNTS],
    pub(crate) forcing: EngineCoefficients,
    pub(crate) profile: SpeedProfile<f64>,
    pub(crate) a_q: Vec<f64>,
    pub(crate) a_v: Vec<f64>,
    /// `M⁻¹` columns of the six engine coordinates (n×6).
    pub(crate) ext_gain: Vec<f64>,
    pub(crate) inertia_inv: [[f64; 3]; 3],
    pub(crate) fl: Vec<FluidLink>,
    seat_q: Vec<f64>,
    seat_v: Vec<f64>,
    /// Constant part of the Jacobian (ns×ns, row-major).
    pub(crate) jac_const: Vec<f64>,
    /// The road (none: the tyres stand on a still ground).
    road: Option<RoadLink>,
    /// The base's motion (model No. 2 on a moving base; none: the ground).
    pub(crate) base: Option<super::base::BaseLink>,
}

impl Dynamics {
    pub fn new(
        st: Structure,
        hems: [HemParams<f64>; MOUNTS],
        forcing: EngineCoefficients,
        profile: SpeedProfile<f64>,
    ) -> Result<Self, VehicleError> {
        let n = st.n;
        let minv = invert(&st.mass, n).ok_or(VehicleError::NotPositiveDefinite {
            what: "mass matrix",
        })?;
        let a_q: Vec<f64> = matmul(&minv, &st.stiffness, n).iter().map(|x| -x).collect();
        let a_v: Vec<f64> = matmul(&minv, &st.damping, n).iter().map(|x| -x).collect();
        let mut ext_gain = vec![0.0; n * 6];
        for i in 0..n {
            for k in 0..6 {
                ext_gain[i * 6 + k] = minv[i * n + k];
            }
        }
        let mut i3 = [0.0; 9];
        for a in 0..3 {
            for b in 0..3 {
                i3[a * 3 + b] = st.inertia[a][b];
            }
        }
        let inv3 = invert(&i3, 3).ok_or(VehicleError::NotPositiveDefinite {
            what: "engine inertia tensor",
        })?;
        let mut inertia_inv = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                inertia_inv[a][b] = inv3[a * 3 + b];
            }
        }
        let zero_row = vec![0.0; n];
        let seat_row = st.seat_row.clone().unwrap_or(zero_row);
        let fl: Vec<FluidLink> = st
            .links
            .iter()
            .map(|l| {
                let g_upper = matvec(&minv, &l.b_upper, n);
                let g_base = matvec(&minv, &l.b_base, n);
                FluidLink {
                    seat_upper: dot(&seat_row, &g_upper),
                    seat_base: dot(&seat_row, &g_base),
                    g_upper,
                    g_base,
                }
            })
            .collect();
        let seat_q: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|r| seat_row[r] * a_q[r * n + j]).sum())
            .collect();
        let seat_v: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|r| seat_row[r] * a_v[r * n + j]).sum())
            .collect();
        let ns = 2 * n + FLUID_STATES;
        let mut jac_const = vec![0.0; ns * ns];
        for i in 0..n {
            jac_const[i * ns + n + i] = 1.0;
            for j in 0..n {
                jac_const[(n + i) * ns + j] = a_q[i * n + j];
                jac_const[(n + i) * ns + n + j] = a_v[i * n + j];
            }
        }
        Ok(Dynamics {
            st,
            hems,
            forcing,
            profile,
            a_q,
            a_v,
            ext_gain,
            inertia_inv,
            fl,
            seat_q,
            seat_v,
            jac_const,
            road: None,
            base: None,
        })
    }

    /// Put the tyres on `input`, in the order of their wheels (model No. 1; a
    /// model without tyres feels nothing of it).
    pub(crate) fn set_road(
        &mut self,
        input: std::sync::Arc<dyn WheelInput>,
    ) -> Result<(), VehicleError> {
        let n = self.st.n;
        let minv = invert(&self.st.mass, n).ok_or(VehicleError::NotPositiveDefinite {
            what: "mass matrix",
        })?;
        let mut gain = vec![0.0; n * WHEELS];
        for (j, &(c, k_t)) in self.st.tyres.iter().enumerate().take(WHEELS) {
            for r in 0..n {
                gain[r * WHEELS + j] = minv[r * n + c] * k_t;
            }
        }
        self.road = Some(RoadLink { input, gain });
        Ok(())
    }

    /// The road under each wheel at `t`: `(x_t, ẋ_t)` (m, m/s); none without a road.
    pub fn road_inputs(&self, t: f64) -> Option<[(f64, f64); WHEELS]> {
        self.road.as_ref().map(|r| r.input.wheels(t))
    }

    /// Add the road's `M⁻¹ k_t x_t` (`rate`: its time derivative `M⁻¹ k_t ẋ_t`,
    /// for `∂f/∂t`) to the acceleration rows of `out`.
    pub(crate) fn add_road(&self, t: f64, rate: bool, out: &mut [f64]) {
        let Some(road) = &self.road else {
            return;
        };
        let n = self.st.n;
        let w = road.input.wheels(t);
        let x: [f64; WHEELS] = std::array::from_fn(|j| if rate { w[j].1 } else { w[j].0 });
        for r in 0..n {
            out[n + r] += dot(&road.gain[r * WHEELS..(r + 1) * WHEELS], &x);
        }
    }

    /// The axial compression `x_e = w·q` of every mount (m).
    pub fn compressions(&self, y: &[f64]) -> [f64; MOUNTS] {
        let q = &y[..self.st.n];
        let mut out = [0.0; MOUNTS];
        for (slot, l) in out.iter_mut().zip(&self.st.links) {
            *slot = dot(&l.w, q);
        }
        out
    }

    pub(crate) fn fluid_state(&self, y: &[f64], i: usize) -> [f64; HEM_STATES] {
        let o = 2 * self.st.n + i * HEM_STATES;
        let mut s = [0.0; HEM_STATES];
        s.copy_from_slice(&y[o..o + HEM_STATES]);
        s
    }

    /// `(F_u, F_T)` of every mount (zero for mounts without fluid).
    fn fluid_forces(&self, y: &[f64]) -> [(f64, f64); MOUNTS] {
        let mut out = [(0.0, 0.0); MOUNTS];
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if l.hydraulic {
                let s = self.fluid_state(y, i);
                out[i] = (
                    self.hems[i].fluid_upper_force(&s),
                    self.hems[i].fluid_transmitted_force(&s),
                );
            }
        }
        out
    }

    /// Engine force/torque of eq. (11) at time `t`, paper frame.
    pub fn excitation(&self, t: f64) -> [f64; 6] {
        self.forcing.eval(&self.profile.phase(t))
    }

    pub fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let n = self.st.n;
        let (q, rest) = y.split_at(n);
        let v = &rest[..n];
        dydt[..n].copy_from_slice(v);
        let ext = self.excitation(t);
        let mut ff = [(0.0, 0.0); MOUNTS];
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            let o = 2 * n + i * HEM_STATES;
            if l.hydraulic {
                let s = self.fluid_state(y, i);
                let xe_dot = dot(&l.w, v);
                let mut ds = [0.0; HEM_STATES];
                self.hems[i].fluid_derivatives(&s, xe_dot, &mut ds);
                dydt[o..o + HEM_STATES].copy_from_slice(&ds);
                ff[i] = (
                    self.hems[i].fluid_upper_force(&s),
                    self.hems[i].fluid_transmitted_force(&s),
                );
            } else {
                dydt[o..o + HEM_STATES].fill(0.0);
            }
        }
        for r in 0..n {
            let mut acc = dot(&self.a_q[r * n..(r + 1) * n], q)
                + dot(&self.a_v[r * n..(r + 1) * n], v)
                + dot(&self.ext_gain[r * 6..(r + 1) * 6], &ext);
            for (fl, (fu, ft)) in self.fl.iter().zip(ff.iter()) {
                acc += fl.g_upper[r] * fu + fl.g_base[r] * ft;
            }
            dydt[n + r] = acc;
        }
        // Gyroscopic term of the engine: I ω̇ = T − ω × (I ω)
        let om = [v[3], v[4], v[5]];
        let h = mat3_vec(&self.st.inertia, om);
        let g = cross(om, h);
        let dg = mat3_vec(&self.inertia_inv, g);
        for a in 0..3 {
            dydt[n + 3 + a] -= dg[a];
        }
        self.add_road(t, false, dydt);
        self.add_base(t, false, dydt);
    }

    /// The forces of every mount.
    pub fn mount_forces(&self, y: &[f64]) -> [MountForce; MOUNTS] {
        let n = self.st.n;
        let q = &y[..n];
        let v = &y[n..2 * n];
        let ff = self.fluid_forces(y);
        let mut out = [MountForce {
            on_base_n: [0.0; 3],
            compression_m: 0.0,
            fluid_transmitted_n: 0.0,
            fluid_upper_n: 0.0,
        }; MOUNTS];
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            let mut f = [0.0; 3];
            for a in 0..3 {
                let row = &l.d_map[a * n..(a + 1) * n];
                f[a] = l.k[a] * dot(row, q) + l.c[a] * dot(row, v) - ff[i].1 * l.axis[a];
            }
            out[i] = MountForce {
                on_base_n: f,
                compression_m: dot(&l.w, q),
                fluid_transmitted_n: ff[i].1,
                fluid_upper_n: ff[i].0,
            };
        }
        out
    }

    /// Seat vertical acceleration (model No. 1; 0 without a seat row), m/s². The
    /// road has no direct part in it: the tyre forces act on the wheels' rows,
    /// whose masses are apart from the body's.
    pub fn seat_acceleration(&self, y: &[f64]) -> f64 {
        if self.st.seat_row.is_none() {
            return 0.0;
        }
        let n = self.st.n;
        let ff = self.fluid_forces(y);
        let mut a = dot(&self.seat_q, &y[..n]) + dot(&self.seat_v, &y[n..2 * n]);
        for (fl, (fu, ft)) in self.fl.iter().zip(ff.iter()) {
            a += fl.seat_upper * fu + fl.seat_base * ft;
        }
        a
    }

    /// Total energy: kinetic + elastic (rubber, suspension, tyres) + fluid (J).
    pub fn energy(&self, y: &[f64]) -> f64 {
        let n = self.st.n;
        let q = &y[..n];
        let v = &y[n..2 * n];
        let kin = 0.5 * dot(v, &matvec(&self.st.mass, v, n));
        let pot = 0.5 * dot(q, &matvec(&self.st.stiffness, q, n));
        let mut fl = 0.0;
        for (i, l) in self.st.links.iter().enumerate().take(MOUNTS) {
            if l.hydraulic {
                fl += self.hems[i].fluid_energy(&self.fluid_state(y, i));
            }
        }
        kin + pot + fl
    }

    /// Absolute tolerances for a stroke `x_ref` (m): translations `x_ref`, rotations
    /// `x_ref / 0.3 m`, velocities times 2π·50 Hz, fluid per the core, all × `frac`.
    pub fn atol(&self, x_ref: f64, frac: f64, out: &mut [f64]) {
        let n = self.st.n;
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let rot = |j: usize| {
            self.st.dof_names[j].contains('θ')
                || self.st.dof_names[j] == "body roll"
                || self.st.dof_names[j] == "body pitch"
        };
        for j in 0..n {
            let s = if rot(j) { x_ref / 0.3 } else { x_ref };
            out[j] = s * frac;
            out[n + j] = s * w * frac;
        }
        for (i, hem) in self.hems.iter().enumerate() {
            let o = 2 * n + i * HEM_STATES;
            out[o..o + HEM_STATES].copy_from_slice(&hem.fluid_atol(x_ref, frac));
        }
    }
}

/// Each mount's fluid (the shared `hem` with the mount's own values) after the
/// design's ratios (`HemParams::with_design`), and the scale of the
/// per-direction rubber (the design's ratios on K_r and C_r).
pub(crate) fn design(
    hem: &HemParams<f64>,
    mounts: &[MountConfig; MOUNTS],
    design: &(impl hemopt_core::hem::Design<f64> + ?Sized),
) -> Result<([HemParams<f64>; MOUNTS], super::structure::RubberScale), VehicleError> {
    let mut fluids = [*hem; MOUNTS];
    for (i, (slot, m)) in fluids.iter_mut().zip(mounts).enumerate() {
        *slot = m.fluid(i, hem)?.with_design(design)?;
    }
    Ok((fluids, super::structure::RubberScale::of(design)))
}

impl Dynamics {
    /// Put the engine's mounts on a moving base (model No. 2).
    pub(crate) fn set_base(&mut self, link: super::base::BaseLink) {
        self.base = Some(link);
    }

    /// Add the moving base's term (`rate`: its time derivative, for `∂f/∂t`) to
    /// the engine's acceleration rows of `out`; nothing on a fixed base.
    pub(crate) fn add_base(&self, t: f64, rate: bool, out: &mut [f64]) {
        if let Some(base) = &self.base {
            base.add(t, rate, self.st.n, out);
        }
    }
}
