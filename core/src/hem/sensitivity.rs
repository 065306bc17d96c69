//! The partial derivatives of the mount's fluid equations (1)–(6) with
//! respect to its parameters, in relative form `p·∂ṡ/∂p` (the derivative in
//! `ln p`, what a fit in log-ratios needs: `docs/model.md`, (F5)).
//!
//! Most parameters enter one equation as a divisor (the compliances and
//! inertias: `p·∂ṡ_row/∂p = −ṡ_row`) or a resistance times a flow; the areas
//! enter the pumping terms; the end-stop constants `R_0`, `X_0`, `Q_0` the
//! decoupler's resistance of eq. (5). `K_r`, `C_r`, `X_d-max`, `P_0` and `X_1`
//! enter only the forces (7) and (9) (through the rubber and eq. (8)).

use super::{hem_index, Decoupler, HemParams, END_STOP_EXPONENT_CAP, HEM_STATES};
use super::{P_1, P_2, P_B, Q_B, Q_D, Q_I, X_D};
use crate::real::Real;

const A_M: usize = hem_index("a_m");
const A_P: usize = hem_index("a_p");
const A_B: usize = hem_index("a_b");
const A_D: usize = hem_index("a_d");
const C_1: usize = hem_index("c_1");
const C_2: usize = hem_index("c_2");
const C_B: usize = hem_index("c_b");
const I_I: usize = hem_index("i_i");
const R_I: usize = hem_index("r_i");
const R_I_TURB: usize = hem_index("r_i_turb");
const I_D: usize = hem_index("i_d");
const R_D: usize = hem_index("r_d");
const R_D_TURB: usize = hem_index("r_d_turb");
const I_B: usize = hem_index("i_b");
const R_B: usize = hem_index("r_b");
const R_B_TURB: usize = hem_index("r_b_turb");
const R_0: usize = hem_index("r_0");
const X_0: usize = hem_index("x_0");
const Q_0: usize = hem_index("q_0");

fn set<R: Real>(out: &mut [R; HEM_STATES], i: usize, v: R) {
    if let Some(x) = out.get_mut(i) {
        *x = v;
    }
}

impl<R: Real> HemParams<R> {
    /// `p·∂ṡ/∂p` of eqs. (1)–(6) at the fluid state `s` and upper-end velocity
    /// `xe_dot` for the real parameter of index `index` (the order of
    /// [`HEM_VALUE_NAMES`](super::HEM_VALUE_NAMES)), into `out`; `false` (and
    /// `out` zero) when the equations do not depend on it.
    pub fn fluid_log_partial(
        &self,
        s: &[R; HEM_STATES],
        xe_dot: R,
        index: usize,
        out: &mut [R; HEM_STATES],
    ) -> bool {
        *out = [R::ZERO; HEM_STATES];
        let p = &self.raw;
        let bell = p.bell;
        let moving = p.decoupler != Decoupler::Locked;
        let nonlinear = p.decoupler == Decoupler::Nonlinear;
        let f = self.fluid_eval(s, xe_dot, None);
        let row = |i: usize| f.get(i).copied().unwrap_or(R::ZERO);
        let [_, _, _, q_b, q_i, q_d, x_d] = *s;
        let q_b = if bell { q_b } else { R::ZERO };
        let q_d = if moving { q_d } else { R::ZERO };
        let q_rel = q_b + p.a_b * xe_dot;
        // The end stop of eq. (5): R_end = R_0·e^E, E = (X_d/X_0)·atan(Q_d/Q_0).
        let end_stop = || {
            let u = q_d / p.q_0;
            let e = (x_d / p.x_0) * u.atan();
            let capped = e >= R::of(END_STOP_EXPONENT_CAP);
            let r_end = p.r_0 * R::min_of(e, R::of(END_STOP_EXPONENT_CAP)).exp();
            (u, e, capped, r_end)
        };
        match index {
            C_1 => set(out, P_1, -row(P_1)),
            C_2 => set(out, P_2, -row(P_2)),
            C_B if bell => set(out, P_B, -row(P_B)),
            I_I => set(out, Q_I, -row(Q_I)),
            I_D if moving => set(out, Q_D, -row(Q_D)),
            I_B if bell => set(out, Q_B, -row(Q_B)),
            A_D if moving => set(out, X_D, -row(X_D)),
            R_I => set(out, Q_I, -p.r_i * q_i / p.i_i),
            R_I_TURB => set(out, Q_I, -p.r_i_turb * q_i.abs() * q_i / p.i_i),
            R_D if moving => set(out, Q_D, -p.r_d * q_d / p.i_d),
            R_D_TURB if nonlinear => set(out, Q_D, -p.r_d_turb * q_d.abs() * q_d / p.i_d),
            R_0 if nonlinear => {
                let (_, _, _, r_end) = end_stop();
                set(out, Q_D, -r_end * q_d / p.i_d);
            }
            X_0 if nonlinear => {
                // X_0·∂E/∂X_0 = −E (below the cap)
                let (_, e, capped, r_end) = end_stop();
                if !capped {
                    set(out, Q_D, r_end * e * q_d / p.i_d);
                }
            }
            Q_0 if nonlinear => {
                // Q_0·∂E/∂Q_0 = −(X_d/X_0)·u/(1 + u²), u = Q_d/Q_0 (below the cap)
                let (u, _, capped, r_end) = end_stop();
                if !capped {
                    let de = -(x_d / p.x_0) * u / (R::ONE + u * u);
                    set(out, Q_D, -r_end * de * q_d / p.i_d);
                }
            }
            R_B if bell => set(out, Q_B, -p.r_b * q_rel / p.i_b),
            R_B_TURB if bell => set(out, Q_B, -p.r_b_turb * q_rel.abs() * q_rel / p.i_b),
            A_B if bell => {
                let d = p.a_b * xe_dot;
                let two = R::of(2.0);
                set(
                    out,
                    Q_B,
                    -(p.r_b + two * p.r_b_turb * q_rel.abs()) * d / p.i_b,
                );
                set(out, P_1, -d / p.c_1);
                set(out, P_B, d / p.c_b);
            }
            A_M => {
                set(out, P_1, p.a_m * xe_dot / p.c_1);
                if bell {
                    set(out, P_B, -p.a_m * xe_dot / p.c_b);
                }
            }
            A_P if bell => set(out, P_B, p.a_p * xe_dot / p.c_b),
            _ => return false,
        }
        true
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrices read best with indices
mod tests {
    use super::super::{HemRaw, HEM_VALUES, HEM_VALUE_NAMES};
    use super::*;

    /// Against central differences of eqs. (1)–(6) in `ln p`, for every
    /// parameter, every decoupler model, the bell on and off, at states with
    /// the disc at rest, moving and near a seat.
    #[test]
    fn the_parameter_partials_are_the_differences_of_the_equations() {
        let states = [
            [120.0, 2.1e4, -3.0e3, 2.0e-7, -4.0e-6, 1.5e-6, 1.0e-4],
            [-50.0, -8.0e3, 1.0e3, -1.0e-6, 2.0e-6, -3.0e-7, -4.2e-4],
            [10.0, 1.0e2, 5.0e1, 3.0e-8, 1.0e-8, 2.0e-10, 2.0e-5],
        ];
        for decoupler in [Decoupler::Nonlinear, Decoupler::Free, Decoupler::Locked] {
            for bell in [true, false] {
                let mut raw = HemRaw::<f64>::baseline();
                raw.decoupler = decoupler;
                raw.bell = bell;
                raw.r_i_turb = 3.0e11;
                for s in &states {
                    for v in [0.02, -0.05] {
                        for j in 0..HEM_VALUES {
                            let hem = HemParams::new(raw).unwrap();
                            let mut got = [0.0; HEM_STATES];
                            let depends = hem.fluid_log_partial(s, v, j, &mut got);
                            let h = 1e-6;
                            let eval = |sign: f64| {
                                let mut r = raw;
                                if let Some(x) = r.values_mut().into_iter().nth(j) {
                                    *x *= (sign * h).exp();
                                }
                                let mut d = [0.0; HEM_STATES];
                                HemParams::new(r).unwrap().fluid_derivatives(s, v, &mut d);
                                d
                            };
                            let (a, b) = (eval(1.0), eval(-1.0));
                            for i in 0..HEM_STATES {
                                let fd = (a[i] - b[i]) / (2.0 * h);
                                let scale = a[i].abs().max(b[i].abs()).max(1e-30);
                                assert!(
                                    (got[i] - fd).abs() <= 1e-6 * scale + 1e-9 * fd.abs(),
                                    "{} row {i} ({decoupler:?}, bell {bell}): {} vs {fd}",
                                    HEM_VALUE_NAMES[j],
                                    got[i]
                                );
                                if !depends {
                                    assert!(
                                        fd.abs() <= 1e-9 * scale,
                                        "{} moves row {i}",
                                        HEM_VALUE_NAMES[j]
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}
