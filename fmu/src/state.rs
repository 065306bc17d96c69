//! A saved FMU state as bytes (`fmi2SerializeFMUstate`): a fixed layout, every
//! number little-endian, checked whole when read back.
//!
//! | bytes | what |
//! |---|---|
//! | 16 | `hemopt-fmu-state` |
//! | 8 | [`LAYOUT`] (the variable table it was written with) |
//! | 1 each | interface (0 Model Exchange, 1 Co-Simulation), mode, tolerance given (0/1), bell (0/1), decoupler (1–3) |
//! | 8 each | time, tolerance, `x` and its three derivatives, `v` and its three, the 7 fluid states, the mount's real parameters, the solver's |
//!
//! The Co-Simulation integrator's step size is not kept: a state read back
//! starts Rodas4 with a new first step (the results agree to the tolerance,
//! not to the last bit, with those of the state it was written from).

use hemopt_core::hem::{HEM_STATES, HEM_VALUES};

use crate::instance::{Kind, Mode, Snapshot};
use crate::model::InputPath;
use crate::values::{decoupler_item, decoupler_of_item, Values};
use crate::vars::{LAYOUT, N_SOLVER};

const MAGIC: &[u8; 16] = b"hemopt-fmu-state";
const N_REALS: usize = 2 + 4 + 4 + HEM_STATES + HEM_VALUES + N_SOLVER;
/// The size of a serialized state (bytes).
pub const SERIALIZED_SIZE: usize = 16 + 8 + 5 + 8 * N_REALS;

/// `snap` of an instance of `kind` as bytes.
pub fn serialize(kind: Kind, snap: &Snapshot) -> Vec<u8> {
    let mut out = Vec::with_capacity(SERIALIZED_SIZE);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&LAYOUT.to_le_bytes());
    let raw = snap.values.raw();
    out.push(match kind {
        Kind::ModelExchange => 0,
        Kind::CoSimulation => 1,
    });
    out.push(snap.mode.code());
    out.push(u8::from(snap.tolerance.is_some()));
    out.push(u8::from(raw.bell));
    out.push(decoupler_item(raw.decoupler) as u8);
    let mut reals = vec![snap.time, snap.tolerance.unwrap_or(0.0)];
    for p in [&snap.x, &snap.v] {
        reals.push(p.value);
        reals.extend_from_slice(&p.der);
    }
    reals.extend_from_slice(&snap.s);
    reals.extend_from_slice(&raw.values());
    reals.extend_from_slice(&snap.values.solver());
    for r in reals {
        out.extend_from_slice(&r.to_le_bytes());
    }
    out
}

/// Read back a state written by [`serialize`] for an instance of `kind`; the
/// error says what does not fit.
pub fn deserialize(kind: Kind, bytes: &[u8]) -> Result<Snapshot, String> {
    if bytes.len() != SERIALIZED_SIZE {
        return Err(format!(
            "{} bytes: a serialized state of this FMU has {SERIALIZED_SIZE}",
            bytes.len()
        ));
    }
    let (head, rest) = bytes.split_at(16);
    if head != MAGIC {
        return Err("not a state serialized by this FMU".into());
    }
    let (layout, rest) = rest.split_at(8);
    if layout != LAYOUT.to_le_bytes() {
        return Err("serialized by another build of the FMU (its variables differ)".into());
    }
    let (flags, rest) = rest.split_at(5);
    let &[k, mode, tol_given, bell, decoupler] = flags else {
        return Err("truncated".into());
    };
    let expected = match kind {
        Kind::ModelExchange => 0,
        Kind::CoSimulation => 1,
    };
    if k != expected {
        return Err("serialized by an instance of the other interface".into());
    }
    let mode = Mode::of_code(mode).ok_or("an unknown mode")?;
    let decoupler = decoupler_of_item(i32::from(decoupler)).ok_or("an unknown decoupler model")?;
    let reals: Vec<f64> = rest
        .chunks_exact(8)
        .map(|c| {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            f64::from_le_bytes(b)
        })
        .collect();
    if let Some(i) = reals.iter().position(|r| !r.is_finite()) {
        return Err(format!("number {i} of the state is not finite"));
    }
    let mut it = reals.into_iter();
    let mut next = || it.next().unwrap_or(0.0);
    let time = next();
    let tolerance = next();
    let mut path = || InputPath {
        value: next(),
        der: [next(), next(), next()],
    };
    let x = path();
    let v = path();
    let s: [f64; HEM_STATES] = std::array::from_fn(|_| next());
    let mut raw = hemopt_core::hem::HemRaw::<f64>::baseline();
    for slot in raw.values_mut() {
        *slot = next();
    }
    raw.bell = bell != 0;
    raw.decoupler = decoupler;
    let solver: [f64; N_SOLVER] = std::array::from_fn(|_| next());
    let values = Values::new(raw, solver).map_err(|e| e.to_string())?;
    Ok(Snapshot {
        mode,
        time,
        tolerance: (tol_given != 0).then_some(tolerance),
        values,
        x,
        v,
        s,
        integrator: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use hemopt_core::hem::HemRaw;

    fn instance() -> Instance {
        let values = Values::new(HemRaw::baseline(), [1e-6, 1e-7]).unwrap();
        let mut i = Instance::new(Kind::CoSimulation, values);
        i.setup_experiment(Some(1e-5), 0.25).unwrap();
        i.set_reals(&[0, 1, 100], &[1e-4, 0.02, 6e5]).unwrap();
        i.enter_initialization().unwrap();
        i.exit_initialization().unwrap();
        i.set_input_derivative(1, 1, -3.0).unwrap();
        i.do_step(0.25, 1e-3).unwrap();
        i
    }

    #[test]
    fn a_state_reads_back_to_the_same_values() {
        let i = instance();
        let snap = i.snapshot();
        let bytes = serialize(Kind::CoSimulation, &snap);
        assert_eq!(bytes.len(), SERIALIZED_SIZE);
        let back = deserialize(Kind::CoSimulation, &bytes).unwrap();
        assert_eq!(back.mode, snap.mode);
        assert_eq!(back.time, snap.time);
        assert_eq!(back.tolerance, Some(1e-5));
        assert_eq!(back.values, snap.values);
        assert_eq!(back.x, snap.x);
        assert_eq!(back.v, snap.v);
        assert_eq!(back.s, snap.s);
        assert!(back.s.iter().any(|&s| s != 0.0));
    }

    #[test]
    fn foreign_or_damaged_bytes_are_refused() {
        let bytes = serialize(Kind::CoSimulation, &instance().snapshot());
        assert!(deserialize(Kind::ModelExchange, &bytes).is_err());
        assert!(deserialize(Kind::CoSimulation, &bytes[..100]).is_err());
        let mut bad = bytes.clone();
        bad[0] = b'H';
        assert!(deserialize(Kind::CoSimulation, &bad).is_err());
        let mut bad = bytes.clone();
        bad[17] ^= 1;
        assert!(deserialize(Kind::CoSimulation, &bad)
            .unwrap_err()
            .contains("another build"));
        // a NaN in the fluid state, a negative compliance
        let mut bad = bytes.clone();
        let at = 16 + 8 + 5 + 8 * 10;
        bad[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(deserialize(Kind::CoSimulation, &bad).is_err());
        let mut bad = bytes;
        let c_1 = 16 + 8 + 5 + 8 * (10 + HEM_STATES + 6);
        bad[c_1..c_1 + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
        assert!(deserialize(Kind::CoSimulation, &bad)
            .unwrap_err()
            .contains("hem.c_1"));
    }
}
