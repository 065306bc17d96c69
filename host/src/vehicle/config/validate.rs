//! Validation of the mechanical data: every field named as the configuration
//! spells it, with its range.

use super::super::error::config_err;
use super::super::VehicleError;
use super::{MountConfig, PowertrainConfig, VehicleConfig};

fn validate_mount(i: usize, m: &MountConfig) -> Result<(), VehicleError> {
    let name = |s: &str| format!("powertrain.mounts[{i}].{s}");
    for (k, v) in m.position_m.iter().enumerate() {
        if !v.is_finite() || v.abs() > 3.0 {
            return Err(config_err(
                name(&format!("position_m[{k}]")),
                *v,
                "[-3, 3] m",
            ));
        }
    }
    for (k, v) in m.stiffness_n_per_m.iter().enumerate() {
        if !v.is_finite() || *v < 0.0 || *v > 1e9 {
            return Err(config_err(
                name(&format!("stiffness_n_per_m[{k}]")),
                *v,
                "[0, 1e9] N/m",
            ));
        }
    }
    for (k, v) in m.damping_n_s_per_m.iter().enumerate() {
        if !v.is_finite() || *v < 0.0 || *v > 1e7 {
            return Err(config_err(
                name(&format!("damping_n_s_per_m[{k}]")),
                *v,
                "[0, 1e7] N·s/m",
            ));
        }
    }
    let a = m.axis_angle_deg;
    if !a.is_finite() || !(0.0..=180.0).contains(&a) {
        return Err(config_err(name("axis_angle_deg"), a, "[0, 180] deg"));
    }
    m.own_fluid(i)?;
    Ok(())
}

fn check_positive(field: &str, v: f64, hi: f64, unit: &str) -> Result<(), VehicleError> {
    if !v.is_finite() || v <= 0.0 || v > hi {
        Err(config_err(
            field.to_string(),
            v,
            &format!("(0, {hi:e}] {unit}"),
        ))
    } else {
        Ok(())
    }
}

fn check_inertia(field: &str, t: &[[f64; 3]; 3]) -> Result<(), VehicleError> {
    for a in 0..3 {
        for b in 0..3 {
            let v = t[a][b];
            if !v.is_finite() || v.abs() > 1e5 {
                return Err(config_err(
                    format!("{field}[{a}][{b}]"),
                    v,
                    "[-1e5, 1e5] kg·m²",
                ));
            }
            if (v - t[b][a]).abs() > 1e-9 * (1.0 + v.abs()) {
                return Err(config_err(
                    format!("{field}[{a}][{b}]"),
                    v,
                    &format!("symmetric: equal to [{b}][{a}] = {}", t[b][a]),
                ));
            }
        }
    }
    // Leading principal minors positive (Sylvester).
    let m1 = t[0][0];
    let m2 = t[0][0] * t[1][1] - t[0][1] * t[1][0];
    let m3 = t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1])
        - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0])
        + t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
    if !(m1 > 0.0 && m2 > 0.0 && m3 > 0.0) {
        return Err(VehicleError::NotPositiveDefinite {
            what: "powertrain.inertia_kg_m2",
        });
    }
    Ok(())
}

impl PowertrainConfig {
    /// Check every field; the error names the field and its range.
    pub fn validate(&self) -> Result<(), VehicleError> {
        check_positive("powertrain.mass_kg", self.mass_kg, 1e4, "kg")?;
        check_inertia("powertrain.inertia_kg_m2", &self.inertia_kg_m2)?;
        for (i, m) in self.mounts.iter().enumerate() {
            validate_mount(i, m)?;
        }
        Ok(())
    }
}

impl VehicleConfig {
    /// Check every field; the error names the field and its range.
    pub fn validate(&self) -> Result<(), VehicleError> {
        self.powertrain.validate()?;
        let t = self.static_check.drive_torque_n_m;
        if !t.is_finite() || !(0.0..=1e5).contains(&t) {
            return Err(config_err(
                "static_check.drive_torque_n_m".into(),
                t,
                "[0, 1e5] N·m",
            ));
        }
        check_positive(
            "static_check.travel_limit_mm",
            self.static_check.travel_limit_mm,
            1e3,
            "mm",
        )?;
        let b = &self.body;
        check_positive("body.mass_kg", b.mass_kg, 1e12, "kg")?;
        check_positive(
            "body.roll_inertia_kg_m2",
            b.roll_inertia_kg_m2,
            1e13,
            "kg·m²",
        )?;
        check_positive(
            "body.pitch_inertia_kg_m2",
            b.pitch_inertia_kg_m2,
            1e13,
            "kg·m²",
        )?;
        for (k, v) in b.engine_cg_m.iter().enumerate() {
            if !v.is_finite() || v.abs() > 5.0 {
                return Err(config_err(
                    format!("body.engine_cg_m[{k}]"),
                    *v,
                    "[-5, 5] m",
                ));
            }
        }
        for (k, v) in b.seat_m.iter().enumerate() {
            if !v.is_finite() || v.abs() > 5.0 {
                return Err(config_err(format!("body.seat_m[{k}]"), *v, "[-5, 5] m"));
            }
        }
        for (name, a) in [
            ("front", &self.suspension.front),
            ("rear", &self.suspension.rear),
        ] {
            let f = |s: &str| format!("suspension.{name}.{s}");
            if !a.position_x_m.is_finite() || a.position_x_m.abs() > 5.0 {
                return Err(config_err(f("position_x_m"), a.position_x_m, "[-5, 5] m"));
            }
            check_positive(&f("half_track_m"), a.half_track_m, 3.0, "m")?;
            check_positive(&f("unsprung_mass_kg"), a.unsprung_mass_kg, 1e4, "kg")?;
            check_positive(&f("spring_n_per_m"), a.spring_n_per_m, 1e8, "N/m")?;
            check_positive(&f("tyre_n_per_m"), a.tyre_n_per_m, 1e9, "N/m")?;
            if !a.damper_n_s_per_m.is_finite()
                || a.damper_n_s_per_m < 0.0
                || a.damper_n_s_per_m > 1e7
            {
                return Err(config_err(
                    f("damper_n_s_per_m"),
                    a.damper_n_s_per_m,
                    "[0, 1e7] N·s/m",
                ));
            }
        }
        Ok(())
    }
}
