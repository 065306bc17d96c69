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

/// One real-valued mount parameter: everything the configuration, validation,
/// reports and documentation say about it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HemParamSpec {
    /// Key in the configuration's `[hem]` table and field of [`HemRaw`].
    pub name: &'static str,
    /// Path in messages, `hem.<name>`.
    pub path: &'static str,
    /// The symbol of the paper.
    pub symbol: &'static str,
    /// SI unit.
    pub unit: &'static str,
    /// Smallest allowed value.
    pub min: f64,
    /// Whether `min` itself is excluded (the parameter must be positive).
    pub min_exclusive: bool,
    /// Largest allowed value.
    pub max: f64,
    /// The built-in baseline value.
    pub default: f64,
    /// What it is.
    pub meaning: &'static str,
    /// Where the default comes from (tag and basis; `docs/parameters.md`).
    pub source: &'static str,
}

impl HemParamSpec {
    /// Check `value` against the allowed range; the error names `hem.<name>`.
    pub fn check(&self, value: f64) -> Result<f64, ParamError> {
        ParamError::check(self.path, value, self.min, self.max, self.min_exclusive)
    }
}

/// Defines [`HemRaw`], its baseline, [`HEM_PARAMETERS`] and the accessors by
/// index from one list: each parameter's name, symbol, unit, range, default,
/// meaning and source are written once, below.
macro_rules! hem_parameters {
    ($(
        $name:ident: $symbol:literal, $unit:literal,
        $lo_kind:ident $lo:literal ..= $hi:literal, default $default:literal,
        $meaning:literal, $source:literal;
    )*) => {
        /// Raw mount parameters as given (SI units). Turn them into [`HemParams`]
        /// with [`HemParams::new`], which validates every field against
        /// [`HEM_PARAMETERS`].
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct HemRaw<R: Real> {
            $(
                #[doc = concat!($meaning, " ", $symbol, " (", $unit, ").")]
                pub $name: R,
            )*
            /// Whether the bell plate is fitted.
            pub bell: bool,
            /// Decoupler model.
            pub decoupler: Decoupler,
        }

        /// Number of real-valued mount parameters.
        pub const HEM_VALUES: usize = [$(stringify!($name)),*].len();

        /// Every real-valued mount parameter, in the order of [`HemRaw::values`].
        pub const HEM_PARAMETERS: [HemParamSpec; HEM_VALUES] = [$(
            HemParamSpec {
                name: stringify!($name),
                path: concat!("hem.", stringify!($name)),
                symbol: $symbol,
                unit: $unit,
                min: $lo,
                min_exclusive: hem_parameters!(@exclusive $lo_kind),
                max: $hi,
                default: $default,
                meaning: $meaning,
                source: $source,
            },
        )*];

        /// Names of [`HemRaw::values`], in order, as in the configuration.
        pub const HEM_VALUE_NAMES: [&str; HEM_VALUES] = [$(stringify!($name)),*];

        impl<R: Real> HemRaw<R> {
            /// hemopt's built-in baseline mount (the `default` of each entry of
            /// [`HEM_PARAMETERS`]; provenance in `docs/parameters.md`), with the
            /// bell plate fitted and the nonlinear decoupler.
            pub fn baseline() -> Self {
                HemRaw {
                    $($name: R::of($default),)*
                    bell: true,
                    decoupler: Decoupler::Nonlinear,
                }
            }
            /// The real-valued parameters in the order of [`HEM_PARAMETERS`].
            pub fn values(&self) -> [R; HEM_VALUES] {
                [$(self.$name),*]
            }
            /// Mutable references to the real-valued parameters, in the order of
            /// [`HEM_PARAMETERS`].
            pub fn values_mut(&mut self) -> [&mut R; HEM_VALUES] {
                [$(&mut self.$name),*]
            }
        }
    };
    (@exclusive positive) => { true };
    (@exclusive nonneg) => { false };
}

hem_parameters! {
    k_r: "K_r", "N/m", positive 0.0 ..= 1e9, default 512.95e3,
        "Rubber stiffness", "source: NVHteam k_l_1(3)";
    c_r: "C_r", "N·s/m", nonneg 0.0 ..= 1e7, default 198.0,
        "Rubber damping", "source: NVHteam c_l_1(3)";
    a_m: "A_m", "m²", positive 0.0 ..= 1.0, default 3.0e-3,
        "Mount area of eqs. (1), (2), (7), (9)", "choice: A_m = A_p, eqs. (7) and (17) agree";
    a_p: "A_p", "m²", positive 0.0 ..= 1.0, default 3.0e-3,
        "Effective pumping area", "estimate: pumping diameter about 62 mm";
    a_b: "A_b", "m²", nonneg 0.0 ..= 1.0, default 1.59e-3,
        "Bell-plate area", "estimate: plate of 45 mm";
    a_d: "A_d", "m²", positive 0.0 ..= 1.0, default 1.0e-3,
        "Decoupler area", "estimate: disc about 36 mm";
    c_1: "C_1", "m⁵/N", positive 0.0 ..= 1e-3, default 2.06e-11,
        "Upper-chamber compliance", "derived: A_p²/k_m, k_m = 436.95 kN/m (NVHteam)";
    c_2: "C_2", "m⁵/N", positive 0.0 ..= 1e-3, default 2.0e-9,
        "Lower-chamber compliance", "estimate: about 100·C_1";
    c_b: "C_b", "m⁵/N", positive 0.0 ..= 1e-3, default 1.0e-12,
        "Bell-chamber compliance", "estimate: 0.05·C_1 (model.md §1, item 5)";
    i_i: "I_i", "kg/m⁴", positive 0.0 ..= 1e12, default 6.98e6,
        "Inertia-track inertia", "derived: m_m/A_p², m_m = 62.8 kg (NVHteam)";
    r_i: "R_i", "N·s/m⁵", nonneg 0.0 ..= 1e14, default 2.96e8,
        "Inertia-track laminar resistance", "derived: c_m/A_p², c_m = 2666 N·s/m";
    r_i_turb: "R'_i", "N·s²/m⁸", nonneg 0.0 ..= 1e18, default 0.0,
        "Inertia-track turbulent resistance", "choice: R_i carries all track losses";
    i_d: "I_d", "kg/m⁴", positive 0.0 ..= 1e12, default 5.0e4,
        "Decoupler inertia", "estimate: resonance with C_1 about 157 Hz";
    r_d: "R_d", "N·s/m⁵", nonneg 0.0 ..= 1e14, default 2.0e7,
        "Decoupler laminar resistance", "estimate: damping ratio about 0.2";
    r_d_turb: "R'_d", "N·s²/m⁸", nonneg 0.0 ..= 1e18, default 5.0e9,
        "Decoupler turbulent resistance", "estimate: Kρ/(2A_o²)";
    i_b: "I_b", "kg/m⁴", positive 0.0 ..= 1e12, default 2.3e4,
        "Bell-passage inertia", "estimate: ρl/A_g, 1 mm radial gap, 3 mm long";
    r_b: "R_b", "N·s/m⁵", nonneg 0.0 ..= 1e14, default 1.0e6,
        "Bell-passage laminar resistance", "estimate: 12μl/(πD·h³)";
    r_b_turb: "R'_b", "N·s²/m⁸", nonneg 0.0 ..= 1e18, default 4.0e10,
        "Bell-passage turbulent resistance", "estimate: 1.5ρ/(2A_g²)";
    x_dmax: "X_d-max", "m", positive 0.0 ..= 0.1, default 0.5e-3,
        "Decoupler free travel, each way", "estimate: ±0.5 mm";
    r_0: "R_0", "N·s/m⁵", nonneg 0.0 ..= 1e16, default 1.0e-3,
        "End-stop resistance scale of eq. (5)", "estimate, calibrated (model.md §1, item 4)";
    x_0: "X_0", "m", positive 0.0 ..= 0.1, default 2.5e-5,
        "End-stop displacement scale of eq. (5)", "estimate, calibrated: 0.05·X_d-max";
    q_0: "Q_0", "m³/s", positive 0.0 ..= 1.0, default 1.0e-9,
        "End-stop flow scale of eq. (5)", "estimate, calibrated: far below a closed decoupler's leak";
    p_0: "P_0", "Pa", positive 0.0 ..= 1e9, default 1.0e3,
        "Switching pressure scale of eq. (8)", "estimate, calibrated";
    x_1: "X_1", "m", positive 0.0 ..= 0.1, default 5.0e-6,
        "Switching smoothing width of eq. (8)", "estimate, calibrated: 1 % of the gap";
}

/// The entry of [`HEM_PARAMETERS`] named `name` (a configuration key), with its
/// index.
pub fn hem_parameter(name: &str) -> Option<(usize, &'static HemParamSpec)> {
    HEM_PARAMETERS
        .iter()
        .enumerate()
        .find(|(_, p)| p.name == name)
}

/// Index in [`HEM_PARAMETERS`] of the parameter named `name`, at compile time
/// ([`HEM_VALUES`] when there is none; the constants below are checked by a test).
pub const fn hem_index(name: &str) -> usize {
    let mut rest: &[&str] = &HEM_VALUE_NAMES;
    let mut i = 0;
    while let [first, tail @ ..] = rest {
        if bytes_eq(first.as_bytes(), name.as_bytes()) {
            return i;
        }
        rest = tail;
        i += 1;
    }
    HEM_VALUES
}

const fn bytes_eq(a: &[u8], b: &[u8]) -> bool {
    match (a, b) {
        ([], []) => true,
        ([x, ra @ ..], [y, rb @ ..]) => *x == *y && bytes_eq(ra, rb),
        _ => false,
    }
}

impl<R: Real> HemParams<R> {
    /// Validate raw parameters. The error names the first offending field
    /// (`hem.<field>`) and its allowed range.
    pub fn new(raw: HemRaw<R>) -> Result<Self, ParamError> {
        let f = |x: R| x.to_f64();
        for (spec, v) in HEM_PARAMETERS.iter().zip(raw.values()) {
            spec.check(f(v))?;
        }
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
        Ok(HemParams::of_valid(raw))
    }
}
