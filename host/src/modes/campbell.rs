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

/// A mode in a few words for the diagram: its natural frequency, damping ratio
/// and dominant coordinate (or, when the fluid holds most of its energy, its
/// dominant mount's fluid), e.g. `30.15 Hz, ζ 2.8 %: engine roll (about x)`.
pub fn label(m: &DampedMode) -> String {
    let named = if m.fluid_energy_share > 0.5 {
        &m.fluid_shares
    } else {
        &m.kinetic_shares
    };
    let what = named.first().map_or("—", |(n, _)| n.as_str());
    format!(
        "{:.2} Hz, ζ {:.1} %: {what}",
        m.frequency_hz,
        100.0 * m.damping_ratio
    )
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
    fn a_label_names_the_dominant_coordinate_or_the_dominant_fluid() {
        let mut m = mode(30.149);
        m.damping_ratio = 0.0281;
        m.kinetic_shares = vec![("engine roll (about x)".into(), 0.9), ("x".into(), 0.1)];
        m.fluid_shares = vec![("fluid of mount 2".into(), 1.0)];
        m.fluid_energy_share = 0.4;
        assert_eq!(label(&m), "30.15 Hz, ζ 2.8 %: engine roll (about x)");
        m.fluid_energy_share = 0.6;
        assert_eq!(label(&m), "30.15 Hz, ζ 2.8 %: fluid of mount 2");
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
