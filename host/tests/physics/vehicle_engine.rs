//! The V-4 coefficients of eq. (11) against an exact slider-crank evaluation:
//! piston positions from the crank-pin geometry, accelerations by finite
//! differences, the wall and bearing reactions on the block, summed over cylinders
//! and counterweights at many crank angles and Fourier-projected on orders 1 and 2.

#![allow(clippy::unwrap_used, clippy::panic)]

use hemopt::engine::{CounterweightConfig, CrankRotation, CylinderConfig, EngineConfig};
use hemopt::vehicle::nvh_to_paper;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// Direction in the crank plane at angle `g` from the vertical, turning with the
/// crank (NVHteam frame).
fn plane(rot: CrankRotation, g: f64) -> [f64; 3] {
    let sgn = if rot == CrankRotation::PositiveY {
        1.0
    } else {
        -1.0
    };
    // rotate ẑ about sgn·ŷ by g
    [sgn * g.sin(), 0.0, g.cos()]
}

/// Exact force on the block and moment about the engine CG at crank angle `th`
/// and unit speed (ω = 1), NVHteam frame.
fn exact(e: &EngineConfig, th: f64) -> ([f64; 3], [f64; 3]) {
    let (m, r, l) = (e.reciprocating_mass_kg, e.crank_radius_m, e.rod_length_m);
    let mut f_tot = [0.0; 3];
    let mut m_tot = [0.0; 3];
    for c in &e.cylinders {
        let psi = (e.tilt_deg + c.bank_angle_deg).to_radians();
        let bore = plane(e.crank_rotation, psi);
        let pin = |t: f64| {
            scale(
                plane(e.crank_rotation, t + c.crank_phase_deg.to_radians()),
                r,
            )
        };
        // piston distance from the crank axis: |P − s e| = l
        let s_of = |t: f64| {
            let p = pin(t);
            let pe = dot(p, bore);
            pe + (l * l - dot(p, p) + pe * pe).sqrt()
        };
        let h = 1e-4;
        let s = s_of(th);
        let s_dd = (s_of(th + h) - 2.0 * s + s_of(th - h)) / (h * h);
        // piston: m s̈ e = F_r u_r + N, rod from piston pin to crank pin
        let p = pin(th);
        let pist = scale(bore, s);
        let d = add(p, scale(pist, -1.0));
        let u_r = scale(d, 1.0 / dot(d, d).sqrt());
        let f_r = m * s_dd / dot(u_r, bore);
        let n_wall = add(scale(bore, m * s_dd), scale(u_r, -f_r));
        let o = add(e.crank_centre_m, [0.0, c.axial_position_m, 0.0]);
        // block: −N at the piston, −F_r u_r at the main bearing
        let wall = scale(n_wall, -1.0);
        let bearing = scale(u_r, -f_r);
        f_tot = add(f_tot, add(wall, bearing));
        m_tot = add(m_tot, add(cross(add(o, pist), wall), cross(o, bearing)));
    }
    for w in &e.counterweights {
        let u = plane(e.crank_rotation, th + w.phase_deg.to_radians());
        let f = scale(u, w.balance * m * r);
        let o = add(e.crank_centre_m, [0.0, w.axial_position_m, 0.0]);
        f_tot = add(f_tot, f);
        m_tot = add(m_tot, cross(o, f));
    }
    (f_tot, m_tot)
}

/// Fourier coefficients `[a1, a2, a3, a4]` (sin θ, cos θ, cos 2θ, sin 2θ) of the six
/// components in the paper frame.
fn projected(e: &EngineConfig) -> [[f64; 4]; 6] {
    let n = 3600;
    let mut a = [[0.0; 4]; 6];
    for k in 0..n {
        let th = 2.0 * std::f64::consts::PI * (k as f64) / (n as f64);
        let (f, m) = exact(e, th);
        let comps = [nvh_to_paper(f), nvh_to_paper(m)].concat();
        let basis = [th.sin(), th.cos(), (2.0 * th).cos(), (2.0 * th).sin()];
        for (c, v) in comps.iter().enumerate() {
            for (b, s) in basis.iter().enumerate() {
                a[c][b] += 2.0 / (n as f64) * v * s;
            }
        }
    }
    a
}

fn check(e: &EngineConfig) {
    e.validate().unwrap();
    let lam = e.lambda();
    let got = e.coefficients().components();
    let want = projected(e);
    // finite-difference noise of the exact evaluation
    let floor = 1e-6 * e.reciprocating_mass_kg * e.crank_radius_m;
    for (c, (g, w)) in got.iter().zip(want.iter()).enumerate() {
        let g = [g.a1, g.a2, g.a3, g.a4];
        let scale = w.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        for b in 0..4 {
            let err = (g[b] - w[b]).abs();
            // first-order forces are exact; everything else within the truncation
            // error of the expansion (second order: λ²/4 relative)
            let tol = if c < 3 && b < 2 {
                1e-7 * scale + floor
            } else {
                0.3 * lam * lam * scale + floor
            };
            assert!(
                err <= tol,
                "component {c} coefficient a{}: closed form {} vs exact {} (scale {scale})",
                b + 1,
                g[b],
                w[b]
            );
        }
    }
}

#[test]
fn default_v4_coefficients_match_the_exact_slider_crank() {
    check(&EngineConfig::default());
}

#[test]
fn tilted_asymmetric_v4_coefficients_match_the_exact_slider_crank() {
    let e = EngineConfig {
        tilt_deg: 17.0,
        crank_rotation: CrankRotation::NegativeY,
        crank_centre_m: [0.03, 0.08, -0.06],
        cylinders: vec![
            CylinderConfig {
                bank_angle_deg: -45.0,
                crank_phase_deg: 0.0,
                axial_position_m: -0.06,
            },
            CylinderConfig {
                bank_angle_deg: 45.0,
                crank_phase_deg: 0.0,
                axial_position_m: -0.04,
            },
            CylinderConfig {
                bank_angle_deg: -45.0,
                crank_phase_deg: 180.0,
                axial_position_m: 0.04,
            },
            CylinderConfig {
                bank_angle_deg: 45.0,
                crank_phase_deg: 180.0,
                axial_position_m: 0.06,
            },
        ],
        counterweights: vec![CounterweightConfig {
            phase_deg: 90.0,
            balance: 0.7,
            axial_position_m: 0.02,
        }],
        ..EngineConfig::default()
    };
    check(&e);
}

#[test]
fn ninety_degree_v4_with_flat_crank_has_the_textbook_secondary() {
    // baseline §4: primary forces cancel, secondary 2√2·m·r·λ·ω² horizontal
    let e = EngineConfig {
        crank_centre_m: [0.0; 3],
        cylinders: vec![
            CylinderConfig {
                bank_angle_deg: -45.0,
                crank_phase_deg: 0.0,
                axial_position_m: -0.045,
            },
            CylinderConfig {
                bank_angle_deg: 45.0,
                crank_phase_deg: 0.0,
                axial_position_m: -0.045,
            },
            CylinderConfig {
                bank_angle_deg: -45.0,
                crank_phase_deg: 180.0,
                axial_position_m: 0.045,
            },
            CylinderConfig {
                bank_angle_deg: 45.0,
                crank_phase_deg: 180.0,
                axial_position_m: 0.045,
            },
        ],
        counterweights: vec![],
        ..EngineConfig::default()
    };
    let c = e.coefficients();
    let mr = e.reciprocating_mass_kg * e.crank_radius_m;
    let lam = e.lambda();
    for f in &c.force {
        assert!(f.a1.abs() < 1e-15 && f.a2.abs() < 1e-15, "{f:?}");
    }
    // horizontal (paper y = NVHteam x): 2√2 m r λ in the sin 2θ term
    let h = c.force[1];
    let amp = (h.a3 * h.a3 + h.a4 * h.a4).sqrt();
    assert!((amp - 2.0 * 2f64.sqrt() * mr * lam).abs() < 1e-12, "{h:?}");
    assert!(c.force[0].a3.abs() < 1e-15 && c.force[0].a4.abs() < 1e-15);
    // 1st- and 2nd-order inertia torques about the crank axis (paper z) cancel
    let tz = c.torque[2];
    for v in [tz.a1, tz.a2, tz.a3, tz.a4] {
        assert!(v.abs() < 1e-15, "{tz:?}");
    }
    check(&e);
}

#[test]
fn gas_torque_equals_its_amplitude_at_the_reference_speed() {
    let mut e = EngineConfig {
        reciprocating_mass_kg: 1e-9,
        counterweights: vec![],
        ..EngineConfig::default()
    };
    e.gas_torque.amplitude_n_m = 156.0;
    e.gas_torque.reference_rpm = 900.0;
    let c = e.coefficients();
    let w = 900.0 * std::f64::consts::PI / 30.0;
    let tz = c.torque[2];
    let amp = w * w * (tz.a3 * tz.a3 + tz.a4 * tz.a4).sqrt();
    assert!((amp - 156.0).abs() < 1e-3, "{amp}");
}

#[test]
fn engine_config_round_trips_through_toml_and_rejects_unknown_keys() {
    let e = EngineConfig::default();
    let text = toml::to_string(&e).unwrap();
    let back: EngineConfig = toml::from_str(&text).unwrap();
    assert_eq!(back, e);
    assert!(toml::from_str::<EngineConfig>("stroke_m = 0.1").is_err());
    let partial: EngineConfig = toml::from_str("tilt_deg = 10.0").unwrap();
    assert_eq!(partial.tilt_deg, 10.0);
    assert_eq!(partial.cylinders.len(), 4);
}

#[test]
fn validation_names_the_offending_cylinder_field() {
    let mut e = EngineConfig::default();
    e.cylinders[2].axial_position_m = f64::NAN;
    let err = e.validate().unwrap_err();
    assert_eq!(err.field, "engine.cylinders[2].axial_position_m");
    assert!(err.to_string().contains("allowed"));
}
