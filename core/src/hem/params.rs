//! The mount's raw parameters (SI units), the built-in baseline, and their
//! validation into [`HemParams`].

use super::HemParams;
use crate::error::ParamError;
use crate::real::Real;

/// How the decoupler is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Decoupler {
    /// Eqs. (5) and (8) as published: end-stop resistance and switching area.
    Nonlinear,
    /// Disc held at its seat: `Q_d ≡ 0`, `A_d-fnc = 0` (the large-amplitude limit).
    Locked,
    /// Disc floating freely and linearly: no end-stop term, `A_d-fnc = A_d`.
    Free,
}

/// Raw mount parameters as given (SI units). Turn them into [`HemParams`] with
/// [`HemParams::new`], which validates every field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemRaw<R: Real> {
    /// Rubber stiffness K_r (N/m).
    pub k_r: R,
    /// Rubber damping C_r (N·s/m).
    pub c_r: R,
    /// Mount area A_m (m²), eqs. (1), (2), (7), (9).
    pub a_m: R,
    /// Effective pumping area A_p (m²).
    pub a_p: R,
    /// Bell-plate area A_b (m²).
    pub a_b: R,
    /// Decoupler area A_d (m²).
    pub a_d: R,
    /// Upper-chamber compliance C_1 (m⁵/N).
    pub c_1: R,
    /// Lower-chamber compliance C_2 (m⁵/N).
    pub c_2: R,
    /// Bell-chamber compliance C_b (m⁵/N).
    pub c_b: R,
    /// Inertia-track inertia I_i (kg/m⁴).
    pub i_i: R,
    /// Inertia-track laminar resistance R_i (N·s/m⁵).
    pub r_i: R,
    /// Inertia-track turbulent resistance R'_i (N·s²/m⁸).
    pub r_i_turb: R,
    /// Decoupler inertia I_d (kg/m⁴).
    pub i_d: R,
    /// Decoupler laminar resistance R_d (N·s/m⁵).
    pub r_d: R,
    /// Decoupler turbulent resistance R'_d (N·s²/m⁸).
    pub r_d_turb: R,
    /// Bell-passage inertia I_b (kg/m⁴).
    pub i_b: R,
    /// Bell-passage laminar resistance R_b (N·s/m⁵).
    pub r_b: R,
    /// Bell-passage turbulent resistance R'_b (N·s²/m⁸).
    pub r_b_turb: R,
    /// Decoupler free travel X_d-max (m, each way).
    pub x_dmax: R,
    /// End-stop resistance scale R_0 (N·s/m⁵), eq. (5).
    pub r_0: R,
    /// End-stop displacement scale X_0 (m), eq. (5).
    pub x_0: R,
    /// End-stop flow scale Q_0 (m³/s), eq. (5).
    pub q_0: R,
    /// Switching pressure scale P_0 (Pa), eq. (8).
    pub p_0: R,
    /// Switching smoothing width X_1 (m), eq. (8).
    pub x_1: R,
    /// Whether the bell plate is fitted.
    pub bell: bool,
    /// Decoupler model.
    pub decoupler: Decoupler,
}

impl<R: Real> HemRaw<R> {
    /// hemopt's built-in baseline mount (provenance of each value in
    /// `docs/parameters.md`): NVHteam analogue mapped to the lumped form
    /// (variant A, A_p = 3e-3 m²), calibrated decoupler end stop, estimated bell
    /// plate with a stiff bell chamber (C_b = 1e-12 m⁵/N).
    pub fn baseline() -> Self {
        let c = R::of;
        HemRaw {
            k_r: c(512.95e3),
            c_r: c(198.0),
            a_m: c(3.0e-3),
            a_p: c(3.0e-3),
            a_b: c(1.59e-3),
            a_d: c(1.0e-3),
            c_1: c(2.06e-11),
            c_2: c(2.0e-9),
            c_b: c(1.0e-12),
            i_i: c(6.98e6),
            r_i: c(2.96e8),
            r_i_turb: c(0.0),
            i_d: c(5.0e4),
            r_d: c(2.0e7),
            r_d_turb: c(5.0e9),
            i_b: c(2.3e4),
            r_b: c(1.0e6),
            r_b_turb: c(4.0e10),
            x_dmax: c(0.5e-3),
            r_0: c(1.0e-3),
            x_0: c(2.5e-5),
            q_0: c(1.0e-9),
            p_0: c(1.0e3),
            x_1: c(5.0e-6),
            bell: true,
            decoupler: Decoupler::Nonlinear,
        }
    }
}

/// Number of real-valued mount parameters in [`HemRaw::values`].
pub const HEM_VALUES: usize = 24;

/// Names of [`HemRaw::values`], in order, as in the configuration.
pub const HEM_VALUE_NAMES: [&str; HEM_VALUES] = [
    "k_r", "c_r", "a_m", "a_p", "a_b", "a_d", "c_1", "c_2", "c_b", "i_i", "r_i", "r_i_turb", "i_d",
    "r_d", "r_d_turb", "i_b", "r_b", "r_b_turb", "x_dmax", "r_0", "x_0", "q_0", "p_0", "x_1",
];

impl<R: Real> HemRaw<R> {
    /// The real-valued parameters in the order of [`HEM_VALUE_NAMES`] (for reports
    /// and for comparing two parameter sets field by field).
    pub fn values(&self) -> [R; HEM_VALUES] {
        [
            self.k_r,
            self.c_r,
            self.a_m,
            self.a_p,
            self.a_b,
            self.a_d,
            self.c_1,
            self.c_2,
            self.c_b,
            self.i_i,
            self.r_i,
            self.r_i_turb,
            self.i_d,
            self.r_d,
            self.r_d_turb,
            self.i_b,
            self.r_b,
            self.r_b_turb,
            self.x_dmax,
            self.r_0,
            self.x_0,
            self.q_0,
            self.p_0,
            self.x_1,
        ]
    }
}

impl<R: Real> HemParams<R> {
    /// Validate raw parameters. The error names the first offending field
    /// (`hem.<field>`) and its allowed range.
    pub fn new(raw: HemRaw<R>) -> Result<Self, ParamError> {
        let f = |x: R| x.to_f64();
        let pos = |name: &'static str, x: R, hi: f64| ParamError::check(name, f(x), 0.0, hi, true);
        let nonneg =
            |name: &'static str, x: R, hi: f64| ParamError::check(name, f(x), 0.0, hi, false);
        pos("hem.k_r", raw.k_r, 1e9)?;
        nonneg("hem.c_r", raw.c_r, 1e7)?;
        pos("hem.a_m", raw.a_m, 1.0)?;
        pos("hem.a_p", raw.a_p, 1.0)?;
        nonneg("hem.a_b", raw.a_b, 1.0)?;
        pos("hem.a_d", raw.a_d, 1.0)?;
        pos("hem.c_1", raw.c_1, 1e-3)?;
        pos("hem.c_2", raw.c_2, 1e-3)?;
        pos("hem.c_b", raw.c_b, 1e-3)?;
        pos("hem.i_i", raw.i_i, 1e12)?;
        nonneg("hem.r_i", raw.r_i, 1e14)?;
        nonneg("hem.r_i_turb", raw.r_i_turb, 1e18)?;
        pos("hem.i_d", raw.i_d, 1e12)?;
        nonneg("hem.r_d", raw.r_d, 1e14)?;
        nonneg("hem.r_d_turb", raw.r_d_turb, 1e18)?;
        pos("hem.i_b", raw.i_b, 1e12)?;
        nonneg("hem.r_b", raw.r_b, 1e14)?;
        nonneg("hem.r_b_turb", raw.r_b_turb, 1e18)?;
        pos("hem.x_dmax", raw.x_dmax, 0.1)?;
        nonneg("hem.r_0", raw.r_0, 1e16)?;
        pos("hem.x_0", raw.x_0, 0.1)?;
        pos("hem.q_0", raw.q_0, 1.0)?;
        pos("hem.p_0", raw.p_0, 1e9)?;
        pos("hem.x_1", raw.x_1, 0.1)?;
        if raw.bell {
            // The upper end must pump into the upper chamber: A_m − A_b > 0, and into
            // the bell chamber no negative volume: A_p − (A_m − A_b) ≥ 0.
            let am = f(raw.a_m);
            // A relative slack of 1e-12 absorbs the rounding of A_m − A_p.
            let lo = (am - f(raw.a_p) - 1e-12 * am).max(0.0);
            let ab = f(raw.a_b);
            if !(ab >= lo && ab < am) {
                return Err(ParamError {
                    field: "hem.a_b",
                    value: ab,
                    min: lo,
                    max: am,
                    min_exclusive: false,
                });
            }
        } else {
            ParamError::check("hem.a_m", f(raw.a_m), f(raw.a_d), 1.0, true)?;
        }
        Ok(HemParams { raw })
    }
}
