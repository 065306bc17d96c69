//! [`RawConfig::validate`]: every field of the configuration checked, the
//! first bad one named with its table and its allowed range.

use hemopt_core::ParamError;

use super::RawConfig;
use crate::error::HemoptError;

impl RawConfig {
    /// Check every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), HemoptError> {
        self.hem.params()?;
        self.design_space()?;
        self.run_up.profile()?;
        ParamError::check("single.mass_kg", self.single.mass_kg, 0.0, 1e4, true)?;
        ParamError::check(
            "single.force_fraction",
            self.single.force_fraction,
            0.0,
            1.0,
            true,
        )?;
        self.run_up.window(&self.objective)?;
        ParamError::check("integrator.rtol", self.integrator.rtol, 1e-14, 0.1, false)?;
        ParamError::check(
            "integrator.atol_frac",
            self.integrator.atol_frac,
            1e-14,
            0.1,
            false,
        )?;
        ParamError::check(
            "integrator.h_max_s",
            self.integrator.h_max_s,
            0.0,
            0.1,
            true,
        )?;
        ParamError::check(
            "integrator.rk4_step_s",
            self.integrator.rk4_step_s,
            1e-9,
            1e-2,
            false,
        )?;
        self.engine
            .validate()
            .map_err(|e| HemoptError::Vehicle(e.into()))?;
        let shared = self.hem.params()?;
        self.vehicle
            .validate()
            .and_then(|()| {
                // Each mount's own fluid with the shared one, as the models build it.
                for (i, m) in self.vehicle.powertrain.mounts.iter().enumerate() {
                    m.fluid(i, &shared)?;
                }
                Ok(())
            })
            .map_err(|e| {
                // Name the field with its table, as the configuration spells it.
                HemoptError::Vehicle(match e {
                    crate::vehicle::VehicleError::Config {
                        field,
                        value,
                        allowed,
                    } => crate::vehicle::VehicleError::Config {
                        field: format!("vehicle.{field}"),
                        value,
                        allowed,
                    },
                    e => e,
                })
            })?;
        self.road.validate()?;
        self.idle.validate()?;
        if let Some(s) = &self.switch {
            s.validate(self.idle.rpm)?;
        }
        let r = &self.reproduce;
        let count = |name: &'static str, v: u64, lo: f64, hi: f64| {
            ParamError::check(name, v as f64, lo, hi, false)
        };
        count("reproduce.budget", r.budget, 1.0, 1e6)?;
        count("reproduce.quick_budget", r.quick_budget, 1.0, 1e6)?;
        ParamError::check(
            "reproduce.study_rpm_min",
            r.study_rpm_min,
            0.0,
            20_000.0,
            true,
        )?;
        ParamError::check(
            "reproduce.study_rpm_max",
            r.study_rpm_max,
            r.study_rpm_min,
            20_000.0,
            false,
        )?;
        count("reproduce.study_points", r.study_points as u64, 1.0, 1000.0)?;
        count(
            "reproduce.quick_study_points",
            r.quick_study_points as u64,
            1.0,
            1000.0,
        )?;
        ParamError::check("reproduce.steady_tol", r.steady_tol, 0.0, 0.5, true)?;
        count(
            "reproduce.steady_revolutions",
            r.steady_revolutions as u64,
            1.0,
            1000.0,
        )?;
        ParamError::check(
            "reproduce.steady_t_max_s",
            r.steady_t_max_s,
            0.0,
            600.0,
            true,
        )?;
        ParamError::check(
            "reproduce.quick_t_ramp_s",
            r.quick_t_ramp_s,
            0.0,
            3600.0,
            true,
        )?;
        ParamError::check(
            "reproduce.quick_t_settle_s",
            r.quick_t_settle_s,
            0.0,
            3600.0,
            false,
        )?;
        // At least 1 rpm: Fig. 4 holds one bin per width over the run-up's
        // speed range (at most 20 000 bins), never a number that overflows.
        ParamError::check("reproduce.fig4_bin_rpm", r.fig4_bin_rpm, 1.0, 5000.0, false)?;
        count("reproduce.local_points", r.local_points as u64, 0.0, 7.0)?;
        Ok(())
    }
}
