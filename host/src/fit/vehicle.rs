//! The fitted mount in the vehicle: models No. 1 and 2 take their mounts'
//! rubber per mount and direction from `[[vehicle.powertrain.mounts]]`, not from
//! `[hem]`'s `k_r` and `c_r`, so a fit's rubber reaches them through this rule,
//! written once (docs/fit.md, "The fitted mount in the vehicle"):
//!
//! - the fitted fluid values go into `[hem]`, which every hydraulic mount shares
//!   (a mount's own `hem` values still override them for that mount);
//! - the built-in `[hem]` rubber is the vehicle's reference mount's axial rubber
//!   (mount 1 along z: NVHteam `k_l_1(3)`, `c_l_1(3)`); the fitted `k_r` over it
//!   scales every direction of every mount's rubber stiffness, the fitted `c_r`
//!   over the built-in `c_r` every direction of their damping. The rig measures one
//!   direction; the others are taken to scale with it (same compound and shape),
//!   exactly as the design ratio K_r scales them;
//! - `[hem]`'s `k_r` and `c_r` stay at their built-in values, as models No. 1
//!   and 2 require.

use crate::config::hem::HemConfig;
use crate::config::Config;
use crate::error::HemoptError;
use crate::vehicle::config::VEHICLE_RUBBER_KEYS;

/// The factor a fitted rubber value puts on the vehicle's mounts: `value` over
/// the built-in `[hem]` value of `key` (`k_r` or `c_r`).
fn factor(key: &str, value: f64) -> f64 {
    HemConfig::default()
        .get(key)
        .filter(|&b| b > 0.0)
        .map_or(1.0, |b| value / b)
}

/// `cfg` with the fitted values `fitted` (`[hem]` keys, SI units) carried into
/// models No. 1 and 2 by the rule of this module; validated.
pub fn vehicle_config(cfg: &Config, fitted: &[(&str, f64)]) -> Result<Config, HemoptError> {
    let mut out = cfg.clone().into_raw();
    let builtin = HemConfig::default();
    for &(key, value) in fitted {
        if VEHICLE_RUBBER_KEYS.contains(&key) {
            out.vehicle.scale_rubber(key, factor(key, value));
        } else if let Some(slot) = out.hem.get_mut(key) {
            *slot = value;
        }
    }
    for key in VEHICLE_RUBBER_KEYS {
        if let (Some(slot), Some(b)) = (out.hem.get_mut(key), builtin.get(key)) {
            *slot = b;
        }
    }
    Config::new(out)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::indexing_slicing)]
    use super::*;

    #[test]
    fn the_rubber_scales_every_mount_and_direction_and_the_fluid_goes_to_hem() {
        let cfg = Config::default();
        let k = cfg.hem.get("k_r").unwrap();
        let c = cfg.hem.get("c_r").unwrap();
        let fitted = [("k_r", 1.25 * k), ("c_r", 0.5 * c), ("i_i", 8e6)];
        let v = vehicle_config(&cfg, &fitted).unwrap();
        for (a, b) in cfg
            .vehicle
            .powertrain
            .mounts
            .iter()
            .zip(&v.vehicle.powertrain.mounts)
        {
            for d in 0..3 {
                assert!((b.stiffness_n_per_m[d] / a.stiffness_n_per_m[d] - 1.25).abs() < 1e-12);
                assert!((b.damping_n_s_per_m[d] / a.damping_n_s_per_m[d] - 0.5).abs() < 1e-12);
            }
        }
        assert_eq!(v.hem.get("i_i"), Some(8e6));
        assert_eq!(v.hem.get("k_r"), Some(k));
        assert_eq!(v.hem.get("c_r"), Some(c));
        // Models No. 1 and 2 accept it.
        crate::design::check_applies(&v, crate::models::ModelKind::Full).unwrap();
    }

    #[test]
    fn the_built_in_rubber_leaves_the_vehicle_as_it_is() {
        let cfg = Config::default();
        let fitted = [
            ("k_r", cfg.hem.get("k_r").unwrap()),
            ("c_r", cfg.hem.get("c_r").unwrap()),
        ];
        assert_eq!(vehicle_config(&cfg, &fitted).unwrap(), cfg);
    }
}
