//! The Campbell diagram's content: the modes' natural frequencies against engine
//! speed, the engine orders `f = k · rpm / 60`, and where an order crosses a mode
//! within the run-up (the speeds at which the engine drives that mode at
//! resonance). The modes of the linear models do not depend on the speed: each is
//! a horizontal line.

use serde::Serialize;

use super::damped::{DampedMode, Linearization};

/// The engine orders drawn: the first (crank speed, the unbalance of a V-4) and
/// the second (the reciprocating masses).
pub const ORDERS: [f64; 2] = [1.0, 2.0];

/// An order meeting a mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// The engine order (1 = once per revolution).
    pub order: f64,
    /// Engine speed at the crossing (rpm).
    pub rpm: f64,
    /// The mode's natural frequency (Hz).
    pub frequency_hz: f64,
    /// The mode's damping ratio (1).
    pub damping_ratio: f64,
    /// The linearization the mode belongs to.
    pub linearization: Linearization,
    /// The mode in words.
    pub description: String,
}

/// The crossings of [`ORDERS`] with `modes` between `rpm_min` and `rpm_max`, by
/// rising speed.
pub fn crossings(
    modes: &[(Linearization, Vec<DampedMode>)],
    rpm_min: f64,
    rpm_max: f64,
) -> Vec<Crossing> {
    let mut out = Vec::new();
    for (lin, list) in modes {
        for m in list {
            for k in ORDERS {
                let rpm = 60.0 * m.frequency_hz / k;
                if (rpm_min..=rpm_max).contains(&rpm) {
                    out.push(Crossing {
                        order: k,
                        rpm,
                        frequency_hz: m.frequency_hz,
                        damping_ratio: m.damping_ratio,
                        linearization: *lin,
                        description: m.description.clone(),
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(f: f64) -> DampedMode {
        DampedMode {
            frequency_hz: f,
            damped_frequency_hz: f,
            damping_ratio: 0.1,
            fluid_energy_share: 0.0,
            description: format!("{f} Hz"),
            kinetic_shares: vec![],
            fluid_shares: vec![],
        }
    }

    #[test]
    fn an_order_crosses_a_mode_at_sixty_times_its_frequency_over_the_order() {
        let modes = vec![(
            Linearization::DecouplerLocked,
            vec![mode(10.0), mode(25.0), mode(120.0)],
        )];
        let c = crossings(&modes, 1000.0, 5000.0);
        let got: Vec<(f64, f64)> = c.iter().map(|c| (c.order, c.rpm)).collect();
        // 10 Hz: order 1 at 600 rpm (outside), order 2 at 300 (outside);
        // 25 Hz: order 1 at 1500, order 2 at 750 (outside);
        // 120 Hz: order 1 at 7200 (outside), order 2 at 3600.
        assert_eq!(got, [(1.0, 1500.0), (2.0, 3600.0)]);
    }
}
