//! The FMU's variables: one table of value references, names and kinds, read by
//! the shared library (which value a reference means) and by the model
//! description (what an importer is told), and hashed into [`LAYOUT`] so that a
//! library and a description from different builds refuse each other.

use hemopt_core::hem::{HEM_PARAMETERS, HEM_STATES, HEM_STATE_NAMES, HEM_VALUES};

/// Value reference of the input `x`, the mount's compression (m).
pub const VR_X: u32 = 0;
/// Value reference of the input `v`, the compression rate (m/s).
pub const VR_V: u32 = 1;
/// First value reference of the forces ([`FORCE_NAMES`], in that order).
pub const VR_FORCES: u32 = 2;
/// First value reference of the fluid states ([`HEM_STATE_NAMES`], in order).
pub const VR_STATES: u32 = 10;
/// First value reference of the fluid states' derivatives.
pub const VR_DERIVATIVES: u32 = 20;
/// First value reference of the mount's real parameters ([`HEM_PARAMETERS`]).
pub const VR_HEM: u32 = 100;
/// First value reference of the solver's parameters ([`SOLVER_PARAMETERS`]).
pub const VR_SOLVER: u32 = 150;
/// Value reference of the Boolean parameter `bell`.
pub const VR_BELL: u32 = 200;
/// Value reference of the enumeration parameter `decoupler` (an Integer).
pub const VR_DECOUPLER: u32 = 201;

/// Number of force outputs.
pub const N_FORCES: usize = 4;
/// The force outputs (N): eq. (7) on the lower end, eq. (9) on the upper end,
/// and their fluid parts (without the rubber's `K_r x + C_r v`).
pub const FORCE_NAMES: [&str; N_FORCES] = ["F_T", "F_upper", "F_T_fluid", "F_upper_fluid"];
/// What each force is, for the model description.
pub const FORCE_DESCRIPTIONS: [&str; N_FORCES] = [
    "Force on the lower end (the base), eq. (7), positive along the compression",
    "Force with which the mount resists the motion of its upper end, eq. (9)",
    "Fluid part of F_T (eq. (7) without the rubber's K_r x + C_r v)",
    "Fluid part of F_upper (eq. (9) without the rubber's K_r x + C_r v)",
];
/// The names of the fluid states' derivatives, `der(<state>)`.
pub const DERIVATIVE_NAMES: [&str; HEM_STATES] = [
    "der(p_b)", "der(p_1)", "der(p_2)", "der(q_b)", "der(q_i)", "der(q_d)", "der(x_d)",
];
/// Units of the fluid states, as FMI unit names.
pub const STATE_UNITS: [&str; HEM_STATES] = ["Pa", "Pa", "Pa", "m3/s", "m3/s", "m3/s", "m"];
/// Units of the fluid states' derivatives.
pub const DERIVATIVE_UNITS: [&str; HEM_STATES] =
    ["Pa/s", "Pa/s", "Pa/s", "m3/s2", "m3/s2", "m3/s2", "m/s"];
/// What each fluid state is.
pub const STATE_DESCRIPTIONS: [&str; HEM_STATES] = [
    "Bell-chamber pressure P_b (gauge, about the static equilibrium)",
    "Upper-chamber pressure P_1 (gauge)",
    "Lower-chamber pressure P_2 (gauge)",
    "Bell-passage flow Q_b",
    "Inertia-track flow Q_i",
    "Decoupler flow Q_d",
    "Decoupler displacement X_d",
];

/// One parameter of the Co-Simulation solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverParam {
    /// Its name in the FMU and in the resource file.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Smallest allowed value (excluded).
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// Value in every FMU `hemopt fmu` writes.
    pub default: f64,
}

/// Number of solver parameters.
pub const N_SOLVER: usize = 2;
/// The tolerances of Co-Simulation's Rodas4 (Model Exchange leaves the
/// integration to the importer).
pub const SOLVER_PARAMETERS: [SolverParam; N_SOLVER] = [
    SolverParam {
        name: "cs_rtol",
        description: "Co-Simulation: relative tolerance of Rodas4 (a tolerance given to fmi2SetupExperiment replaces it)",
        min: 0.0,
        max: 0.1,
        default: 1e-6,
    },
    SolverParam {
        name: "cs_atol",
        description: "Co-Simulation: absolute tolerance of Rodas4 for each fluid state, as a fraction of the state's nominal value",
        min: 0.0,
        max: 1.0,
        default: 1e-7,
    },
];

/// The decoupler models in the order of the enumeration's items (values 1, 2,
/// 3), named as in the `[hem]` table.
pub const DECOUPLER_NAMES: [&str; 3] = ["nonlinear", "locked", "free"];
/// What each decoupler model is.
pub const DECOUPLER_DESCRIPTIONS: [&str; 3] = [
    "Eqs. (5) and (8): end-stop resistance and switching area",
    "Disc held at its seat: Q_d = 0, A_d-fnc = 0",
    "Disc floating freely and linearly",
];

/// One variable of the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    /// Input `x` (0) or `v` (1).
    Input(usize),
    /// Force output, index in [`FORCE_NAMES`].
    Force(usize),
    /// Fluid state (an output too), index in [`HEM_STATE_NAMES`].
    State(usize),
    /// Derivative of a fluid state.
    Derivative(usize),
    /// A mount parameter, index in [`HEM_PARAMETERS`].
    Hem(usize),
    /// A solver parameter, index in [`SOLVER_PARAMETERS`].
    Solver(usize),
    /// Whether the bell plate is fitted (Boolean).
    Bell,
    /// The decoupler model (enumeration).
    Decoupler,
}

/// Number of variables.
pub const N_VARS: usize = 2 + N_FORCES + 2 * HEM_STATES + HEM_VALUES + N_SOLVER + 2;

/// Every variable, in the order of the model description's `ModelVariables`
/// (so `index` there is the position here plus one).
pub const VARIABLES: [Var; N_VARS] = {
    let mut all = [Var::Bell; N_VARS];
    let mut n = 0;
    all[n] = Var::Input(0);
    all[n + 1] = Var::Input(1);
    n += 2;
    let mut i = 0;
    while i < N_FORCES {
        all[n] = Var::Force(i);
        n += 1;
        i += 1;
    }
    i = 0;
    while i < HEM_STATES {
        all[n] = Var::State(i);
        n += 1;
        i += 1;
    }
    i = 0;
    while i < HEM_STATES {
        all[n] = Var::Derivative(i);
        n += 1;
        i += 1;
    }
    i = 0;
    while i < HEM_VALUES {
        all[n] = Var::Hem(i);
        n += 1;
        i += 1;
    }
    i = 0;
    while i < N_SOLVER {
        all[n] = Var::Solver(i);
        n += 1;
        i += 1;
    }
    all[n] = Var::Bell;
    all[n + 1] = Var::Decoupler;
    all
};

impl Var {
    /// The variable's value reference.
    pub const fn vr(self) -> u32 {
        match self {
            Var::Input(i) => VR_X + i as u32,
            Var::Force(i) => VR_FORCES + i as u32,
            Var::State(i) => VR_STATES + i as u32,
            Var::Derivative(i) => VR_DERIVATIVES + i as u32,
            Var::Hem(i) => VR_HEM + i as u32,
            Var::Solver(i) => VR_SOLVER + i as u32,
            Var::Bell => VR_BELL,
            Var::Decoupler => VR_DECOUPLER,
        }
    }

    /// The variable's name.
    pub const fn name(self) -> &'static str {
        match self {
            Var::Input(0) => "x",
            Var::Input(_) => "v",
            Var::Force(i) => FORCE_NAMES[i],
            Var::State(i) => HEM_STATE_NAMES[i],
            Var::Derivative(i) => DERIVATIVE_NAMES[i],
            Var::Hem(i) => HEM_PARAMETERS[i].name,
            Var::Solver(i) => SOLVER_PARAMETERS[i].name,
            Var::Bell => "bell",
            Var::Decoupler => "decoupler",
        }
    }

    /// The Real variable with value reference `vr` (`None`: no Real has it).
    pub fn real(vr: u32) -> Option<Var> {
        let found = VARIABLES.iter().copied().find(|v| v.vr() == vr)?;
        match found {
            Var::Bell | Var::Decoupler => None,
            v => Some(v),
        }
    }

    /// The position of this variable in [`VARIABLES`].
    pub fn position(self) -> usize {
        VARIABLES.iter().position(|&v| v == self).unwrap_or(0)
    }
}

/// FNV-1a over `bytes`, continuing from `h`.
const fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// A fingerprint of the variable table, the parameter list it follows (names,
/// ranges) and the crate version: equal in a library and a model description
/// built from the same source.
pub const LAYOUT: u64 = {
    let mut h = fnv1a(0xcbf2_9ce4_8422_2325, env!("CARGO_PKG_VERSION").as_bytes());
    let mut i = 0;
    while i < N_VARS {
        let v = VARIABLES[i];
        h = fnv1a(h, &v.vr().to_le_bytes());
        h = fnv1a(h, v.name().as_bytes());
        i += 1;
    }
    i = 0;
    while i < HEM_VALUES {
        let p = &HEM_PARAMETERS[i];
        h = fnv1a(h, &p.min.to_bits().to_le_bytes());
        h = fnv1a(h, &p.max.to_bits().to_le_bytes());
        h = fnv1a(h, &[p.min_exclusive as u8]);
        i += 1;
    }
    i = 0;
    while i < N_SOLVER {
        let p = &SOLVER_PARAMETERS[i];
        h = fnv1a(h, &p.min.to_bits().to_le_bytes());
        h = fnv1a(h, &p.max.to_bits().to_le_bytes());
        i += 1;
    }
    h
};

/// The prefix of [`LAYOUT_MARKER`].
pub const LAYOUT_MARKER_PREFIX: &[u8; 18] = b"hemopt-fmu-layout:";
/// `hemopt-fmu-layout:` and [`LAYOUT`] in 16 hexadecimal digits: the bytes a
/// library carries and `hemopt fmu` looks for before it packs the library.
pub const LAYOUT_MARKER: [u8; 34] = {
    let mut m = [0u8; 34];
    let mut i = 0;
    while i < 18 {
        m[i] = LAYOUT_MARKER_PREFIX[i];
        i += 1;
    }
    let digits = b"0123456789abcdef";
    let mut k = 0;
    while k < 16 {
        m[18 + k] = digits[((LAYOUT >> (60 - 4 * k)) & 0xf) as usize];
        k += 1;
    }
    m
};

/// [`LAYOUT`] as the resource file writes it (16 hexadecimal digits).
pub fn layout_hex() -> String {
    format!("{LAYOUT:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_and_names_are_unique_and_found_back() {
        for (i, a) in VARIABLES.iter().enumerate() {
            for b in VARIABLES.iter().skip(i + 1) {
                assert_ne!(a.vr(), b.vr(), "{a:?} {b:?}");
                assert_ne!(a.name(), b.name(), "{a:?} {b:?}");
            }
            assert_eq!(a.position(), i);
            match a {
                Var::Bell | Var::Decoupler => assert_eq!(Var::real(a.vr()), None),
                _ => assert_eq!(Var::real(a.vr()), Some(*a)),
            }
        }
        assert_eq!(Var::real(9999), None);
        for (i, n) in HEM_STATE_NAMES.iter().enumerate() {
            assert_eq!(DERIVATIVE_NAMES[i], format!("der({n})"));
        }
    }

    #[test]
    fn the_marker_spells_the_layout() {
        let text = String::from_utf8(LAYOUT_MARKER.to_vec()).unwrap();
        assert_eq!(text, format!("hemopt-fmu-layout:{}", layout_hex()));
    }
}
