//! The linear mechanical part of models No. 1 and No. 2: coordinates, mass,
//! stiffness and damping matrices, and each mount's geometry and rubber (seed
//! eqs. (12)–(31) without the fluid).

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

use super::algebra::skew;
use super::config::{MountConfig, PowertrainConfig, VehicleConfig};
use super::frame::{nvh_to_paper, tensor_nvh_to_paper};
use super::VehicleError;
use hemopt_core::hem::{hem_index, Design};

/// Factors on the rubber of every mount: the design's ratios on K_r and C_r
/// (each mount's stiffness and damping per direction, `[[vehicle.powertrain.mounts]]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RubberScale {
    /// Factor on every rubber stiffness.
    pub stiffness: f64,
    /// Factor on every rubber damping.
    pub damping: f64,
}

impl RubberScale {
    /// The rubber as configured.
    pub const ONE: RubberScale = RubberScale {
        stiffness: 1.0,
        damping: 1.0,
    };
    /// The design's ratios on K_r and C_r.
    pub fn of(design: &(impl Design<f64> + ?Sized)) -> Self {
        RubberScale {
            stiffness: design.ratio(hem_index("k_r")),
            damping: design.ratio(hem_index("c_r")),
        }
    }
}

/// The first of the body's coordinates (heave, roll, pitch) in model No. 1's
/// `q`, after the engine's six ([`Structure::full`]).
pub const FULL_BODY: usize = 6;

/// Geometry and rubber of one mount in the mechanical coordinates.
#[derive(Debug, Clone)]
pub struct MountLink {
    /// `d = D q`: relative displacement engine point − base point (3×n, paper).
    pub(crate) d_map: Vec<f64>,
    /// Rubber stiffness per paper direction (N/m), after the K_r ratio.
    pub(crate) k: [f64; 3],
    /// Rubber damping per paper direction (N·s/m), after the C_r ratio.
    pub(crate) c: [f64; 3],
    /// Mount axis `n` (paper frame, base → engine).
    pub(crate) axis: [f64; 3],
    /// `x_e = w·q` (compression).
    pub(crate) w: Vec<f64>,
    /// Generalized force per unit `F_u` (fluid force on the engine along `+n`).
    pub(crate) b_upper: Vec<f64>,
    /// Generalized force per unit `F_T` (fluid force on the base along `−n`).
    pub(crate) b_base: Vec<f64>,
    /// Whether the mount carries fluid.
    pub(crate) hydraulic: bool,
}

/// The linear mechanical part of a model: coordinates, matrices, mounts.
#[derive(Debug, Clone)]
pub struct Structure {
    /// Mechanical degrees of freedom.
    pub(crate) n: usize,
    /// Names of the degrees of freedom (for mode descriptions).
    pub(crate) dof_names: Vec<&'static str>,
    /// Mass matrix (n×n).
    pub(crate) mass: Vec<f64>,
    /// Stiffness matrix (rubber, suspension, tyres).
    pub(crate) stiffness: Vec<f64>,
    /// Damping matrix.
    pub(crate) damping: Vec<f64>,
    /// The mounts.
    pub(crate) links: Vec<MountLink>,
    /// Engine inertia tensor about its CG, paper frame (kg·m²).
    pub(crate) inertia: [[f64; 3]; 3],
    /// Seat vertical acceleration as a row over the accelerations (model No. 1).
    pub(crate) seat_row: Option<Vec<f64>>,
    /// Each tyre's wheel coordinate and stiffness (N/m), in the wheels' order
    /// (model No. 1; the road acts through them, eq. (12)).
    pub(crate) tyres: Vec<(usize, f64)>,
}

/// The engine DOF names (paper frame).
const ENGINE_DOFS: [&str; 6] = [
    "engine vertical (x)",
    "engine fore-aft (y)",
    "engine lateral (z)",
    "engine yaw (θx)",
    "engine roll (θy)",
    "engine pitch (θz)",
];

impl Structure {
    fn new_empty(n: usize, names: Vec<&'static str>) -> Self {
        Structure {
            n,
            dof_names: names,
            mass: vec![0.0; n * n],
            stiffness: vec![0.0; n * n],
            damping: vec![0.0; n * n],
            links: Vec::new(),
            inertia: [[0.0; 3]; 3],
            seat_row: None,
            tyres: Vec::new(),
        }
    }

    fn add_engine_mass(&mut self, pt: &PowertrainConfig) {
        let n = self.n;
        for k in 0..3 {
            self.mass[k * n + k] = pt.mass_kg;
        }
        self.inertia = tensor_nvh_to_paper(pt.inertia_kg_m2);
        for a in 0..3 {
            for b in 0..3 {
                self.mass[(3 + a) * n + 3 + b] = self.inertia[a][b];
            }
        }
    }

    /// Add a mount whose engine point is `r` (about the engine CG) and whose base
    /// point moves as `base_map` (3×n, may be all zero for the ground).
    fn add_mount(&mut self, m: &MountConfig, rubber: RubberScale, base_map: &[f64]) {
        let n = self.n;
        let r = nvh_to_paper(m.position_m);
        let sk = skew(r);
        let mut d_map = vec![0.0; 3 * n];
        for a in 0..3 {
            d_map[a * n + a] = 1.0;
            for b in 0..3 {
                // θ × r = −[r]ₓ θ
                d_map[a * n + 3 + b] = -sk[a][b];
            }
            for j in 0..n {
                d_map[a * n + j] -= base_map[a * n + j];
            }
        }
        let k = nvh_to_paper(m.stiffness_n_per_m).map(|x| x * rubber.stiffness);
        let c = nvh_to_paper(m.damping_n_s_per_m).map(|x| x * rubber.damping);
        let alpha = m.axis_angle_deg.to_radians();
        let axis = [alpha.sin(), alpha.cos(), 0.0];
        // K += Dᵀ diag(k) D, C += Dᵀ diag(c) D
        for i in 0..n {
            for j in 0..n {
                let (mut ks, mut cs) = (0.0, 0.0);
                for a in 0..3 {
                    let p = d_map[a * n + i] * d_map[a * n + j];
                    ks += k[a] * p;
                    cs += c[a] * p;
                }
                self.stiffness[i * n + j] += ks;
                self.damping[i * n + j] += cs;
            }
        }
        let mut w = vec![0.0; n];
        let mut b_upper = vec![0.0; n];
        let mut b_base = vec![0.0; n];
        for j in 0..n {
            let nd: f64 = (0..3).map(|a| axis[a] * d_map[a * n + j]).sum();
            w[j] = -nd;
            let nb: f64 = (0..3).map(|a| axis[a] * base_map[a * n + j]).sum();
            // engine part of D is the engine point map; base part is −base_map
            b_upper[j] = nd + nb; // G_eᵀ n
            b_base[j] = -nb; // −G_sᵀ n
        }
        self.links.push(MountLink {
            d_map,
            k,
            c,
            axis,
            w,
            b_upper,
            b_base,
            hydraulic: m.hydraulic,
        });
    }

    /// Model No. 2: the engine on three mounts to the ground.
    pub fn powertrain(pt: &PowertrainConfig, rubber: RubberScale) -> Result<Self, VehicleError> {
        pt.validate()?;
        let n = 6;
        let mut s = Structure::new_empty(n, ENGINE_DOFS.to_vec());
        s.add_engine_mass(pt);
        let ground = vec![0.0; 3 * n];
        for m in &pt.mounts {
            s.add_mount(m, rubber, &ground);
        }
        Ok(s)
    }

    /// Model No. 1: engine (0..6), body heave/roll/pitch (6..9), wheels (9..13).
    pub fn full(cfg: &VehicleConfig, rubber: RubberScale) -> Result<Self, VehicleError> {
        cfg.validate()?;
        let n = 13;
        let mut names = ENGINE_DOFS.to_vec();
        names.extend([
            "body heave",
            "body roll",
            "body pitch",
            "wheel hop front-left",
            "wheel hop rear-left",
            "wheel hop rear-right",
            "wheel hop front-right",
        ]);
        let mut s = Structure::new_empty(n, names);
        s.add_engine_mass(&cfg.powertrain);
        let b = &cfg.body;
        s.mass[6 * n + 6] = b.mass_kg;
        s.mass[7 * n + 7] = b.roll_inertia_kg_m2;
        s.mass[8 * n + 8] = b.pitch_inertia_kg_m2;
        let cg = nvh_to_paper(b.engine_cg_m);
        for m in &cfg.powertrain.mounts {
            // base point r' = engine CG + r (body frame, paper axes); its motion
            // (x_s, 0, 0) + θ_s × r' with θ_s = (0, θ_sy, θ_sz)  (eqs. (18), (20), (22))
            let r = nvh_to_paper(m.position_m);
            let rp = [cg[0] + r[0], cg[1] + r[1], cg[2] + r[2]];
            let mut base = vec![0.0; 3 * n];
            base[6] = 1.0; // x: x_s
            base[7] = rp[2]; // x: + z' θ_sy
            base[8] = -rp[1]; // x: − y' θ_sz
            base[n + 8] = rp[0]; // y: + x' θ_sz
            base[2 * n + 7] = -rp[0]; // z: − x' θ_sy
            s.add_mount(m, rubber, &base);
        }
        // Suspensions and tyres, eqs. (12), (16): δ = x_s + z θ_sy − y θ_sz − x_u
        let wheels = cfg.suspension.wheels();
        for (i, wh) in wheels.iter().enumerate() {
            let p = nvh_to_paper([wh.x_m, wh.y_m, 0.0]);
            let mut row = vec![0.0; n];
            row[6] = 1.0;
            row[7] = p[2];
            row[8] = -p[1];
            row[9 + i] = -1.0;
            for a in 0..n {
                for c in 0..n {
                    s.stiffness[a * n + c] += wh.spring * row[a] * row[c];
                    s.damping[a * n + c] += wh.damper * row[a] * row[c];
                }
            }
            s.stiffness[(9 + i) * n + 9 + i] += wh.tyre;
            s.tyres.push((9 + i, wh.tyre));
            s.mass[(9 + i) * n + 9 + i] = wh.unsprung_mass;
        }
        let seat = nvh_to_paper(b.seat_m);
        let mut seat_row = vec![0.0; n];
        seat_row[6] = 1.0;
        seat_row[7] = seat[2];
        seat_row[8] = -seat[1];
        s.seat_row = Some(seat_row);
        Ok(s)
    }

    /// Add the static fluid stiffness of each hydraulic mount (N/m, one per
    /// mount in order) along its axis.
    pub fn add_axial_stiffness(&mut self, k_per_mount: &[f64]) {
        let n = self.n;
        for (l, &k) in self.links.iter().zip(k_per_mount) {
            if !l.hydraulic {
                continue;
            }
            for i in 0..n {
                for j in 0..n {
                    self.stiffness[i * n + j] += k * l.w[i] * l.w[j];
                }
            }
        }
    }
}
