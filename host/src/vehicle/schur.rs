//! The mechanical Schur complement of the vehicle's `W` (see [`solve`](super::solve)),
//! factored with its leaf coordinates eliminated first.
//!
//! A *leaf* is a coordinate that only its own row and column and the *hub*
//! couple to: no mount acts on it, it is not an engine rotation (the gyroscopic
//! block), and its rows and columns of `M⁻¹K` and `M⁻¹C` are zero except at
//! itself and at hub coordinates. Model No. 1's four wheels are leaves on the
//! body's heave, roll and pitch, and in both models the engine's lateral
//! translation is one (the mounts' fluid acts in the vertical–longitudinal
//! plane; its rubber couples it only to the hub). A leaf's pivot is a
//! scalar, so the complement is factored as the hub's dense LU after a rank-one
//! update per leaf (8×8 instead of 13×13 for model No. 1, 5×5 instead of 6×6 for
//! model No. 2), and solved by
//! elimination and back-substitution through the leaves.
//!
//! The partition follows the pattern of the constant matrices and the mount
//! geometry, never the values at one step: it is found once per model.

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

use hemopt_core::linalg::{lu_factor_leading, lu_solve_leading};

use super::dynamics::Dynamics;
use super::MOUNTS;

/// Largest number of mechanical degrees of freedom (model No. 1).
pub(crate) const MAX_DOF: usize = 13;

/// Which coordinates are leaves, and the hub the rest form.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Partition {
    n: usize,
    hub: [usize; MAX_DOF],
    n_hub: usize,
    leaves: [usize; MAX_DOF],
    n_leaves: usize,
}

impl Partition {
    /// The leaves of `d`'s mechanics (none when the model has more coordinates than
    /// [`MAX_DOF`]: the caller refuses such a model before).
    pub fn of(d: &Dynamics) -> Self {
        let n = d.st.n.min(MAX_DOF);
        let acted = |j: usize| {
            (3..6).contains(&j)
                || d.st.links.iter().zip(&d.fl).take(MOUNTS).any(|(l, fl)| {
                    l.w.get(j).is_some_and(|&w| w != 0.0)
                        || fl.g_upper.get(j).is_some_and(|&g| g != 0.0)
                        || fl.g_base.get(j).is_some_and(|&g| g != 0.0)
                })
        };
        let coupled = |a: usize, b: usize| {
            let nz = |m: &[f64], r: usize, c: usize| m.get(r * n + c).is_some_and(|&x| x != 0.0);
            nz(&d.a_q, a, b) || nz(&d.a_q, b, a) || nz(&d.a_v, a, b) || nz(&d.a_v, b, a)
        };
        let mut p = Partition {
            n,
            ..Partition::default()
        };
        let mut is_leaf = [false; MAX_DOF];
        for j in 0..n {
            // A leaf couples to no earlier leaf; later candidates check against it.
            let candidate = !acted(j) && (0..n).all(|k| k == j || !is_leaf[k] || !coupled(j, k));
            if candidate {
                is_leaf[j] = true;
            }
        }
        for j in 0..n {
            if is_leaf[j] {
                p.leaves[p.n_leaves] = j;
                p.n_leaves += 1;
            } else {
                p.hub[p.n_hub] = j;
                p.n_hub += 1;
            }
        }
        p
    }
}

/// The factored complement: the leaves' rows and columns (their couplings and
/// pivots) and the hub's LU.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct SchurFactor {
    part: Partition,
    m: [[f64; MAX_DOF]; MAX_DOF],
    hub_lu: [[f64; MAX_DOF]; MAX_DOF],
    hub_piv: [usize; MAX_DOF],
}

impl SchurFactor {
    /// Factor the complement `m` (its leading `n×n` block) on `part` in place;
    /// `false` when it is singular.
    pub fn factor(&mut self, part: Partition, m: &[[f64; MAX_DOF]; MAX_DOF]) -> bool {
        let (hub, leaves) = (&part.hub[..part.n_hub], &part.leaves[..part.n_leaves]);
        let h = &mut self.hub_lu;
        for (a, &ra) in hub.iter().enumerate() {
            for (b, &cb) in hub.iter().enumerate() {
                h[a][b] = m[ra][cb];
            }
        }
        for &k in leaves {
            let d = m[k][k];
            if d == 0.0 || !d.is_finite() {
                return false;
            }
            for (a, &ra) in hub.iter().enumerate() {
                let f = m[ra][k] / d;
                if f != 0.0 {
                    for (b, &cb) in hub.iter().enumerate() {
                        h[a][b] -= f * m[k][cb];
                    }
                }
            }
        }
        self.part = part;
        for &k in leaves {
            self.m[k] = m[k];
            for &ra in hub {
                self.m[ra][k] = m[ra][k];
            }
        }
        lu_factor_leading(h, &mut self.hub_piv, part.n_hub)
    }

    /// Solve the complement's system for the first `n` entries of `r` in place.
    pub fn solve(&self, r: &mut [f64; MAX_DOF]) {
        let p = &self.part;
        let (hub, leaves) = (&p.hub[..p.n_hub], &p.leaves[..p.n_leaves]);
        let m = &self.m;
        let mut rh = [0.0; MAX_DOF];
        for (a, &ra) in hub.iter().enumerate() {
            rh[a] = r[ra]
                - leaves
                    .iter()
                    .map(|&k| m[ra][k] * r[k] / m[k][k])
                    .sum::<f64>();
        }
        lu_solve_leading(&self.hub_lu, &self.hub_piv, &mut rh, p.n_hub);
        let mut x = [0.0; MAX_DOF];
        for (a, &ra) in hub.iter().enumerate() {
            x[ra] = rh[a];
        }
        for &k in leaves {
            let s: f64 = hub.iter().map(|&cb| m[k][cb] * x[cb]).sum();
            x[k] = (r[k] - s) / m[k][k];
        }
        r[..p.n].copy_from_slice(&x[..p.n]);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]

    use super::*;
    use hemopt_core::linalg::lu_factor;

    /// A 13×13 arrow matrix: a dense 9×9 hub, four leaves on hub rows 6–8.
    fn arrow() -> (Partition, [[f64; MAX_DOF]; MAX_DOF]) {
        let mut m = [[0.0; MAX_DOF]; MAX_DOF];
        for r in 0..9 {
            for c in 0..9 {
                m[r][c] = ((r * 7 + c * 3) % 11) as f64 * 0.1 - 0.4;
            }
            m[r][r] += 5.0;
        }
        for k in 9..13 {
            m[k][k] = 3.0 + k as f64 * 0.1;
            for h in 6..9 {
                m[k][h] = 0.3 * (k + h) as f64 / 20.0;
                m[h][k] = -0.2 * (k as f64 - h as f64) / 5.0;
            }
        }
        let mut part = Partition {
            n: 13,
            ..Partition::default()
        };
        for j in 0..9 {
            part.hub[j] = j;
        }
        part.n_hub = 9;
        for (i, k) in (9..13).enumerate() {
            part.leaves[i] = k;
        }
        part.n_leaves = 4;
        (part, m)
    }

    #[test]
    fn leaf_elimination_solves_as_the_dense_lu() {
        let (part, m) = arrow();
        let b: [f64; MAX_DOF] = std::array::from_fn(|i| (i as f64 - 6.0) * 0.7 + 1.0);
        let mut dense = b;
        let mut lu = m;
        let mut piv = [0; MAX_DOF];
        assert!(lu_factor(&mut lu, &mut piv));
        hemopt_core::linalg::lu_solve(&lu, &piv, &mut dense);
        let mut x = b;
        let mut f = SchurFactor::default();
        assert!(f.factor(part, &m));
        f.solve(&mut x);
        for (a, e) in x.iter().zip(&dense) {
            assert!((a - e).abs() <= 1e-12 * (1.0 + e.abs()), "{a} against {e}");
        }
    }

    use crate::vehicle::config::VehicleConfig;
    use crate::vehicle::full::{FullVehicleModel, FULL_STATES};
    use crate::vehicle::powertrain::{PowertrainModel, POWERTRAIN_STATES};
    use crate::vehicle::solve::{VehicleSolve, VehicleSystem};
    use hemopt_core::excitation::SpeedProfile;
    use hemopt_core::hem::{DesignRatios, HemParams, HemRaw};
    use hemopt_core::ode::{LinearSolve, System};

    fn models() -> (FullVehicleModel, PowertrainModel) {
        let cfg = VehicleConfig::default();
        let hem = HemParams::new(HemRaw::baseline()).unwrap();
        let profile = SpeedProfile::constant(3000.0).unwrap();
        let d = DesignRatios::new([0.7, 1.3, 0.8, 1.6, 1.1]).unwrap();
        let coeffs = crate::engine::EngineConfig::default().coefficients();
        let full = FullVehicleModel::new(&cfg, &hem, &d, coeffs, profile).unwrap();
        let pt = PowertrainModel::new(&cfg.powertrain, &hem, &d, coeffs, profile).unwrap();
        (full, pt)
    }

    #[test]
    fn the_leaves_are_the_wheels_and_the_engines_lateral_translation() {
        let (full, pt) = models();
        let p = Partition::of(full.dynamics());
        let names: Vec<&str> = p.leaves[..p.n_leaves]
            .iter()
            .map(|&j| full.dynamics().st.dof_names[j])
            .collect();
        assert_eq!(
            names.iter().filter(|n| n.contains("wheel")).count(),
            4,
            "{names:?}"
        );
        assert!(p.n_hub + p.n_leaves == 13 && p.n_hub >= 6, "{names:?}");
        // The mounts' fluid acts in the vertical–longitudinal plane: the engine's
        // lateral translation is the one leaf of model No. 2.
        let p2 = Partition::of(pt.dynamics());
        let names2: Vec<&str> = p2.leaves[..p2.n_leaves]
            .iter()
            .map(|&j| pt.dynamics().st.dof_names[j])
            .collect();
        assert_eq!(names2, ["engine lateral (z)"]);
    }

    /// A state with every fluid state and velocity away from zero, the discs near
    /// their stops.
    fn state<const N: usize>(n_dof: usize) -> [f64; N] {
        std::array::from_fn(|i| {
            let k = i as f64;
            if i < 2 * n_dof {
                1e-4 * (0.7 * k).sin()
            } else {
                let f = (i - 2 * n_dof) % 7;
                let scale = [1e4, 5e4, 2e3, 1e-5, 2e-5, 3e-6, 4.5e-4][f];
                scale * (1.3 * k).cos()
            }
        })
    }

    /// The structured solve of `I − γJ` against a dense LU of the same matrix.
    fn check<M: VehicleSystem + System<f64, N>, const N: usize>(m: &M, n_dof: usize) {
        let y: [f64; N] = state(n_dof);
        let mut jac = [[0.0; N]; N];
        m.dynamics().jacobian(&y, &mut jac);
        for g in [1e-6, 1e-4, 2e-3] {
            let mut w = [[0.0; N]; N];
            for r in 0..N {
                for c in 0..N {
                    w[r][c] = f64::from(u8::from(r == c)) - g * jac[r][c];
                }
            }
            let b: [f64; N] = std::array::from_fn(|i| 1.0 + 0.1 * i as f64);
            let mut dense = b;
            let mut piv = [0; N];
            assert!(lu_factor(&mut w, &mut piv));
            hemopt_core::linalg::lu_solve(&w, &piv, &mut dense);
            let mut s = VehicleSolve::default();
            let mut dfdt = [0.0; N];
            LinearSolve::<f64, N, M>::jacobian(&mut s, m, 0.1, &y, &mut dfdt).unwrap();
            assert!(LinearSolve::<f64, N, M>::factor(&mut s, m, g));
            let mut x = b;
            LinearSolve::<f64, N, M>::solve(&s, m, &mut x);
            let norm = dense.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (i, (a, e)) in x.iter().zip(&dense).enumerate() {
                assert!(
                    (a - e).abs() <= 1e-9 * norm,
                    "state {i}, γ = {g}: {a} against {e}"
                );
            }
        }
    }

    #[test]
    fn the_structured_solve_agrees_with_a_dense_lu() {
        let (full, pt) = models();
        check::<_, FULL_STATES>(&full, 13);
        check::<_, POWERTRAIN_STATES>(&pt, 6);
    }

    #[test]
    fn a_zero_leaf_pivot_is_singular() {
        let (part, mut m) = arrow();
        m[11][11] = 0.0;
        assert!(!SchurFactor::default().factor(part, &m));
    }
}
