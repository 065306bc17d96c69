//! Synthetic rig data with a known truth and a known noise, for the fit's
//! benchmarks and for the test of its standard errors (`docs/fit.md`, *How
//! honest are the standard errors*): a mount with some `[hem]` values changed
//! from the built-in ones, measured by [`crate::dynstiff`] at chosen
//! amplitudes and frequencies, then Gaussian noise from a seeded generator
//! added to |K| (relative) and to the loss angle (degrees).

use hemopt_core::hem::{HemParams, HemRaw};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::data::Measurement;
use crate::dynstiff::{log_frequencies, sweep, DynStiffPoint, DynStiffSettings};
use crate::error::HemoptError;

/// A synthetic measurement campaign.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its name in reports.
    pub name: &'static str,
    /// The true mount: factors on the built-in value of each named `[hem]` key.
    pub truth: Vec<(&'static str, f64)>,
    /// The parameters fitted.
    pub fitted: Vec<&'static str>,
    /// Displacement amplitudes (mm).
    pub amplitudes_mm: Vec<f64>,
    /// Lowest and highest frequency (Hz) and the log-spaced count per amplitude.
    pub frequencies: (f64, f64, usize),
    /// Standard deviation of the relative noise on |K|.
    pub stiffness_noise: f64,
    /// Standard deviation of the noise on the loss angle (degrees).
    pub loss_angle_noise_deg: f64,
}

impl Case {
    /// The fit of `docs/fit.md`: eight rig parameters of a mount changed by
    /// factors 0.7 to 1.5, at 0.1, 0.5 and 1 mm, 12 frequencies from 2 to 200 Hz
    /// each (36 points), 1 % on |K| and 0.3° on the loss angle.
    pub fn default_eight() -> Case {
        Case {
            name: "default 8 parameters, 36 points",
            truth: vec![
                ("k_r", 1.3),
                ("c_r", 1.5),
                ("c_1", 0.7),
                ("c_2", 1.4),
                ("i_i", 1.2),
                ("r_i", 0.8),
                ("i_d", 0.7),
                ("r_d", 1.25),
            ],
            fitted: super::RIG_PARAMETERS.to_vec(),
            amplitudes_mm: vec![0.1, 0.5, 1.0],
            frequencies: (2.0, 200.0, 12),
            stiffness_noise: 0.01,
            loss_angle_noise_deg: 0.3,
        }
    }

    /// Nine parameters (the eight and the bell chamber's compliance C_b) of a
    /// mount with seven values changed, at 0.1 and 1 mm, 35 frequencies from
    /// 1 to 250 Hz each (70 points), 1 % on |K| and 0.3° on the loss angle.
    pub fn nine() -> Case {
        let mut fitted = super::RIG_PARAMETERS.to_vec();
        fitted.insert(4, "c_b");
        Case {
            name: "9 parameters, 70 points",
            truth: vec![
                ("k_r", 1.2),
                ("c_r", 0.8),
                ("c_1", 1.3),
                ("c_2", 0.7),
                ("c_b", 1.5),
                ("i_i", 1.1),
                ("r_i", 1.25),
            ],
            fitted,
            amplitudes_mm: vec![0.1, 1.0],
            frequencies: (1.0, 250.0, 35),
            stiffness_noise: 0.01,
            loss_angle_noise_deg: 0.3,
        }
    }

    /// The true mount.
    pub fn truth(&self) -> HemRaw<f64> {
        let mut raw = HemRaw::<f64>::baseline();
        for (name, f) in &self.truth {
            if let Some(v) = super::value_mut(&mut raw, name) {
                *v *= f;
            }
        }
        raw
    }

    /// The true mount's points, without noise: per amplitude, per frequency.
    pub fn exact(
        &self,
        settings: &DynStiffSettings,
    ) -> Result<Vec<(f64, DynStiffPoint)>, HemoptError> {
        let hem = HemParams::new(self.truth())?;
        let (lo, hi, n) = self.frequencies;
        let freqs = log_frequencies(lo, hi, n);
        let mut out = Vec::new();
        for &a in &self.amplitudes_mm {
            let pts = sweep(&hem, a * 1e-3, &freqs, settings).map_err(|e| {
                HemoptError::sim(e, &hemopt_core::hem::HEM_STATE_NAMES).in_run(
                    format!("the synthetic mount at {a} mm"),
                    None,
                    None,
                )
            })?;
            out.extend(pts.into_iter().map(|p| (a, p)));
        }
        Ok(out)
    }

    /// One noisy data set of the exact points `exact`, from `seed`.
    pub fn measured(&self, exact: &[(f64, DynStiffPoint)], seed: u64) -> Vec<Measurement> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut file = 0;
        let mut last_amp = None;
        let mut line = 1;
        exact
            .iter()
            .map(|(a, p)| {
                if last_amp != Some(*a) {
                    if last_amp.is_some() {
                        file += 1;
                    }
                    last_amp = Some(*a);
                    line = 1;
                }
                line += 1;
                Measurement {
                    file,
                    line,
                    amplitude_mm: *a,
                    frequency_hz: p.frequency_hz,
                    stiffness_n_per_m: p.stiffness_n_per_m
                        * (1.0 + self.stiffness_noise * normal(&mut rng)),
                    loss_angle_deg: p.loss_angle_deg + self.loss_angle_noise_deg * normal(&mut rng),
                }
            })
            .collect()
    }
}

/// A standard normal draw (Box–Muller).
pub fn normal(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u = |r: &mut Xoshiro256PlusPlus| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
}

/// The CSV of one amplitude's points of `data` (the columns `hemopt fit`
/// reads).
pub fn csv(data: &[Measurement], amplitude_mm: f64) -> String {
    let mut s = String::from("frequency_hz,stiffness_n_per_m,loss_angle_deg,amplitude_mm\n");
    for m in data.iter().filter(|m| m.amplitude_mm == amplitude_mm) {
        s.push_str(&format!(
            "{:e},{:e},{:e},{}\n",
            m.frequency_hz, m.stiffness_n_per_m, m.loss_angle_deg, m.amplitude_mm
        ));
    }
    s
}
