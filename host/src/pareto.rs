//! Pareto fronts of designs with several objectives (all minimised), and the
//! ε-constraint levels that trace them.
//!
//! A design *dominates* another when it is no worse in every objective and better
//! in one. The front is the feasible designs no feasible design dominates
//! (duplicates kept once, the first: equal in every objective, or one design
//! found twice — ratios equal to [`SAME_DESIGN`] — whose measures differ by the
//! integrator's noise). Its *knee* is the
//! design closest to the ideal point (each objective's best on the front) after
//! each objective is scaled to [0, 1] over the front: the design that gives up least
//! in every duty at once. The ε-constraint method (Haimes, Lasdon & Wismer 1971)
//! minimises one objective with the others bounded by a level ε; a sweep of levels
//! traces the front, concave parts included, which a weighted sum cannot reach.

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its design variables (ratios, in the order of `[design] variables`).
    pub ratios: Vec<f64>,
    /// Its objectives (lower is better), one per duty, in a fixed order.
    pub objectives: Vec<f64>,
    /// Whether it meets every constraint.
    pub feasible: bool,
}

/// Whether `a` dominates `b` (no worse in every objective, better in one).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| x <= y)
        && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Two ratios closer than this (relative) are one design: the duty study's
/// files print ten significant digits, and two searches that end within them
/// ended on the same design.
pub const SAME_DESIGN: f64 = 1e-9;

/// Whether two designs' ratios agree to [`SAME_DESIGN`] in every variable.
fn same_design(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= SAME_DESIGN * x.abs().max(y.abs()))
}

/// Indices of the feasible, finite candidates no other feasible candidate
/// dominates, in the order of the first objective (ties by the next).
pub fn front(cands: &[Candidate]) -> Vec<usize> {
    let ok = |c: &Candidate| c.feasible && c.objectives.iter().all(|v| v.is_finite());
    let mut idx: Vec<usize> = (0..cands.len())
        .filter(|&i| ok(&cands[i]))
        .filter(|&i| {
            !cands
                .iter()
                .any(|o| ok(o) && dominates(&o.objectives, &cands[i].objectives))
        })
        .collect();
    // Equal objectives, or one design twice: keep the first.
    let mut kept: Vec<usize> = Vec::with_capacity(idx.len());
    for &i in &idx {
        if !kept.iter().any(|&k| {
            cands[k].objectives == cands[i].objectives
                || same_design(&cands[k].ratios, &cands[i].ratios)
        }) {
            kept.push(i);
        }
    }
    idx = kept;
    idx.sort_by(|&a, &b| lexicographic(&cands[a].objectives, &cands[b].objectives));
    idx
}

/// The order of two vectors by their first differing entry (`f64::total_cmp`).
pub fn lexicographic(a: &[f64], b: &[f64]) -> std::cmp::Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| o.is_ne())
        .unwrap_or(std::cmp::Ordering::Equal)
}

/// The knee of a front (indices into `cands`, as [`front`] returns): the member
/// nearest the ideal point with every objective scaled to [0, 1] over the front.
/// `None` for an empty front.
pub fn knee(cands: &[Candidate], front: &[usize]) -> Option<usize> {
    let first = cands.get(*front.first()?)?;
    let k = first.objectives.len();
    let mut lo = vec![f64::INFINITY; k];
    let mut hi = vec![f64::NEG_INFINITY; k];
    for &i in front {
        for (j, &v) in cands[i].objectives.iter().enumerate().take(k) {
            lo[j] = lo[j].min(v);
            hi[j] = hi[j].max(v);
        }
    }
    let dist = |i: usize| -> f64 {
        cands[i]
            .objectives
            .iter()
            .enumerate()
            .take(k)
            .map(|(j, &v)| {
                let span = hi[j] - lo[j];
                let s = if span > 0.0 { (v - lo[j]) / span } else { 0.0 };
                s * s
            })
            .sum()
    };
    front
        .iter()
        .copied()
        .min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
}

/// The violation of the ε-constraint `value ≤ level` as a fraction of the level
/// (0 when met; `level` > 0), for [`crate::constrained`].
pub fn epsilon_violation(value: f64, level: f64) -> f64 {
    ((value - level) / level).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(o: &[f64], feasible: bool) -> Candidate {
        Candidate {
            ratios: o.to_vec(),
            objectives: o.to_vec(),
            feasible,
        }
    }

    #[test]
    fn one_design_found_twice_is_on_the_front_once() {
        let design = |r: f64, o: &[f64]| Candidate {
            ratios: vec![r, 1.0],
            objectives: o.to_vec(),
            feasible: true,
        };
        // The same ratios to ten digits, measures apart by noise in opposite
        // directions (neither dominates): one design, the first kept.
        let cands = [
            design(0.7, &[1.0, 2.0 + 1e-9]),
            design(0.7 * (1.0 + 1e-12), &[1.0 + 1e-9, 2.0]),
            design(0.8, &[1.5, 1.5]),
        ];
        assert_eq!(front(&cands), vec![0, 2]);
        // Ratios apart by more than the files' digits: two designs.
        let apart = [
            cands[0].clone(),
            design(0.7 * (1.0 + 1e-6), &[1.0 + 1e-9, 2.0]),
        ];
        assert_eq!(front(&apart), vec![0, 1]);
    }

    #[test]
    fn the_front_is_the_non_dominated_feasible_set() {
        let cands = [
            c(&[1.0, 5.0], true),
            c(&[2.0, 3.0], true),
            c(&[3.0, 3.0], true), // dominated by [2, 3]
            c(&[4.0, 1.0], true),
            c(&[0.5, 0.5], false), // infeasible: dominates all, not on the front
            c(&[2.0, 3.0], true),  // duplicate of index 1
            c(&[5.0, f64::NAN], true),
        ];
        assert_eq!(front(&cands), vec![0, 1, 3]);
        assert!(dominates(&[2.0, 3.0], &[3.0, 3.0]));
        assert!(!dominates(&[2.0, 3.0], &[2.0, 3.0]));
        assert!(!dominates(&[1.0, 5.0], &[4.0, 1.0]));
    }

    #[test]
    fn the_knee_is_nearest_the_scaled_ideal() {
        // A convex front: the middle member is nearest (0, 0) after scaling.
        let cands = [
            c(&[0.0, 10.0], true),
            c(&[1.0, 2.0], true),
            c(&[10.0, 0.0], true),
        ];
        let f = front(&cands);
        assert_eq!(knee(&cands, &f), Some(1));
        assert_eq!(knee(&cands, &[]), None);
    }

    #[test]
    fn epsilon_violation_is_relative_to_the_level() {
        assert_eq!(epsilon_violation(0.9, 1.0), 0.0);
        assert!((epsilon_violation(1.5, 1.0) - 0.5).abs() < 1e-15);
    }
}
