//! The three frames of the vehicle: the NVHteam data frame of the configuration
//! (`x` rearward, `y` right, `z` up), the paper's frame of the equations (`x` up,
//! `y` rearward, `z` right) and ISO 8855 (`x` forward, `y` left, `z` up), the
//! frame of everything a reader gets (mode names, static deflections, time
//! series of the body).
//!
//! All three are right-handed and each map is a proper rotation, so vectors and
//! pseudo-vectors (rotations, torques) map alike:
//!
//! - `paper (x, y, z) = NVHteam (z, x, y)`, a cyclic relabelling;
//! - `ISO (x, y, z) = NVHteam (−x, −y, z)`, a half turn about the vertical;
//! - `ISO (x, y, z) = paper (−y, −z, x)`, the two composed.
//!
//! Rotations in ISO 8855: roll about `x` (positive: the right side down), pitch
//! about `y` (positive: the nose down), yaw about `z` (positive: to the left).

// Matrix code indexes rows and columns as the equations do.
#![allow(clippy::needless_range_loop)]

/// A vector in the NVHteam frame (x rearward, y right, z up) in the paper's frame
/// (x up, y rearward, z right).
pub fn nvh_to_paper(v: [f64; 3]) -> [f64; 3] {
    [v[2], v[0], v[1]]
}

/// A vector in the paper's frame in the NVHteam frame.
pub fn paper_to_nvh(v: [f64; 3]) -> [f64; 3] {
    [v[1], v[2], v[0]]
}

/// A vector (or a small rotation) in the paper's frame in ISO 8855 (x forward,
/// y left, z up).
pub fn paper_to_iso(v: [f64; 3]) -> [f64; 3] {
    [-v[1], -v[2], v[0]]
}

/// A rigid body's six coordinates `[x, y, z, θx, θy, θz]` of the paper's frame
/// (m, rad) in ISO 8855: `[x, y, z, roll, pitch, yaw]`.
pub fn paper_to_iso6(q: [f64; 6]) -> [f64; 6] {
    let u = paper_to_iso([q[0], q[1], q[2]]);
    let r = paper_to_iso([q[3], q[4], q[5]]);
    [u[0], u[1], u[2], r[0], r[1], r[2]]
}

/// The models' coordinates (named in the paper's frame, as `vehicle::structure`
/// names them) as ISO 8855 names them. Index k of the paper's axes (x, y, z)
/// is the ISO axis `["z", "x", "y"][k]`; the direction of a name does not
/// carry the sign, which the energy shares it serves do not need.
const ISO_NAMES: [(&str, &str); 9] = [
    ("engine vertical (x)", "engine vertical (z)"),
    ("engine fore-aft (y)", "engine fore-aft (x)"),
    ("engine lateral (z)", "engine lateral (y)"),
    ("engine yaw (θx)", "engine yaw (about z)"),
    ("engine roll (θy)", "engine roll (about x)"),
    ("engine pitch (θz)", "engine pitch (about y)"),
    ("body heave", "body heave (z)"),
    ("body roll", "body roll (about x)"),
    ("body pitch", "body pitch (about y)"),
];

/// The ISO 8855 name of the model coordinate `paper_name`; a name without an
/// axis (a wheel's hop) is its own.
pub fn iso_name(paper_name: &'static str) -> &'static str {
    ISO_NAMES
        .iter()
        .find(|(p, _)| *p == paper_name)
        .map_or(paper_name, |(_, iso)| iso)
}

/// A second-order tensor (e.g. an inertia tensor) from the NVHteam frame to the
/// paper's frame: `T'_ab = T_σ(a)σ(b)` with `σ = (z, x, y)`.
pub fn tensor_nvh_to_paper(t: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let s = [2usize, 0, 1];
    let mut o = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            o[a][b] = t[s[a]][s[b]];
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn det(m: [[f64; 3]; 3]) -> f64 {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    }

    fn matrix(f: fn([f64; 3]) -> [f64; 3]) -> [[f64; 3]; 3] {
        let cols = [f([1.0, 0.0, 0.0]), f([0.0, 1.0, 0.0]), f([0.0, 0.0, 1.0])];
        std::array::from_fn(|r| std::array::from_fn(|c| cols[c][r]))
    }

    #[test]
    fn each_map_is_a_proper_rotation_and_iso_is_the_composition() {
        for f in [nvh_to_paper, paper_to_nvh, paper_to_iso] {
            assert_eq!(det(matrix(f)), 1.0);
        }
        let v = [0.3, -1.7, 2.9];
        // NVHteam rearward x, right y, up z: ISO forward, left, up.
        assert_eq!(paper_to_iso(nvh_to_paper(v)), [-0.3, 1.7, 2.9]);
        assert_eq!(paper_to_nvh(nvh_to_paper(v)), v);
        // The paper's up (x), rearward (y) and right (z) in ISO.
        assert_eq!(paper_to_iso([1.0, 0.0, 0.0]), [0.0, 0.0, 1.0]);
        assert_eq!(paper_to_iso([0.0, 1.0, 0.0]), [-1.0, 0.0, 0.0]);
        assert_eq!(paper_to_iso([0.0, 0.0, 1.0]), [0.0, -1.0, 0.0]);
    }

    #[test]
    fn the_names_follow_the_axes_of_the_map() {
        let axes = ["x", "y", "z"];
        for (k, (paper, iso)) in ISO_NAMES.iter().take(6).enumerate() {
            let mut e = [0.0; 3];
            e[k % 3] = 1.0;
            let to = paper_to_iso(e);
            let a = (0..3).position(|i| to[i] != 0.0).unwrap_or(3);
            let axis = axes.get(a).copied().unwrap_or("?");
            let paper_axis = axes.get(k % 3).copied().unwrap_or("?");
            assert!(paper.ends_with(&format!("{paper_axis})")), "{paper}");
            if k < 3 {
                assert!(iso.ends_with(&format!("({axis})")), "{iso}");
            } else {
                assert!(iso.ends_with(&format!("(about {axis})")), "{iso}");
            }
            assert_eq!(iso_name(paper), *iso);
        }
        assert_eq!(iso_name("wheel hop front-left"), "wheel hop front-left");
    }
}
