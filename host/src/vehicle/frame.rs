//! The two frames of the vehicle data: the NVHteam data frame (`x` rearward, `y`
//! right, `z` up) and the paper's frame (`x` up, `y` rearward, `z` right), a cyclic
//! relabelling, so `paper (x, y, z) = NVHteam (z, x, y)`.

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
