//! The bounded memories of DTS: tabu list, visited regions list and the list of
//! distinct local optima. Each has a const capacity (a `heapless::Vec`) and a
//! documented replacement rule for when it is full, so nothing grows or fails at
//! run time.
//!
//! Written here rather than with `heapless::HistoryBuf` because neither list
//! evicts plainly the oldest entry: the tabu list keeps elite points, the
//! visited regions list drops the least visited region.
//!
//! The size a list uses is a [`Size`], which holds `1 ≤ size ≤ capacity` by
//! construction; a larger size in the configuration is an error, not a clamp.

use crate::error::ParamError;
use crate::real::Real;

/// The used size of a memory of capacity `CAP`: `1 ≤ size ≤ CAP`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Size<const CAP: usize>(usize);

impl<const CAP: usize> Size<CAP> {
    /// `size` if `1 ≤ size ≤ CAP`, else an error naming `field` with the
    /// allowed range `[1, CAP]`.
    pub fn new(field: &'static str, size: usize) -> Result<Self, ParamError> {
        ParamError::check(field, size as f64, 1.0, CAP as f64, false)?;
        Ok(Size(size))
    }

    pub fn get(self) -> usize {
        self.0
    }
}

/// A point with its objective value (normalised or design coordinates, as the
/// owner says).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Point<R: Real, const N: usize> {
    /// Coordinates.
    pub x: [R; N],
    /// Objective value (non-finite values were replaced by `R::MAX`).
    pub f: R,
}

/// Squared Euclidean distance.
pub(crate) fn dist2<R: Real, const N: usize>(a: &[R; N], b: &[R; N]) -> R {
    a.iter().zip(b.iter()).fold(R::ZERO, |s, (&p, &q)| {
        let d = p - q;
        s + d * d
    })
}

/// Euclidean distance with each coordinate difference multiplied by `scale`.
pub(crate) fn scaled_dist<R: Real, const N: usize>(a: &[R; N], b: &[R; N], scale: &[R; N]) -> R {
    let mut s = R::ZERO;
    for ((&p, &q), &w) in a.iter().zip(b.iter()).zip(scale.iter()) {
        let d = (p - q) * w;
        s += d * d;
    }
    s.sqrt()
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct TabuEntry<R: Real, const N: usize> {
    pub x: [R; N],
    pub f: R,
    /// Insertion counter (larger = newer).
    pub stamp: u32,
    /// Already used as an intensification start.
    pub used: bool,
}

/// The tabu list: recent and elite points. When full, the entry with the smallest
/// memory value `max(M_r, M_f)` is dropped (notes §2.3): the recency score falls
/// linearly from 1 (newest) to 1/L (oldest); the fitness score falls linearly from
/// 1 (best) to 1/L over the best `elite` ranks and is 1/L below them. Ties drop
/// the oldest.
#[derive(Debug, Clone)]
pub(crate) struct TabuList<R: Real, const N: usize, const L: usize> {
    pub items: heapless::Vec<TabuEntry<R, N>, L>,
    size: usize,
    elite: usize,
    stamp: u32,
}

impl<R: Real, const N: usize, const L: usize> TabuList<R, N, L> {
    pub fn new(size: Size<L>, elite: usize) -> Self {
        TabuList {
            items: heapless::Vec::new(),
            size: size.get(),
            elite: elite.max(2),
            stamp: 0,
        }
    }

    pub fn insert(&mut self, x: [R; N], f: R) {
        self.stamp = self.stamp.saturating_add(1);
        let entry = TabuEntry {
            x,
            f,
            stamp: self.stamp,
            used: false,
        };
        // Below the used size the entry is appended; a full list (or a refused
        // push, which hands the entry back) replaces the victim.
        let rejected = if self.items.len() < self.size {
            self.items.push(entry).err()
        } else {
            Some(entry)
        };
        if let Some(entry) = rejected {
            if let Some(slot) = self.victim().and_then(|k| self.items.get_mut(k)) {
                *slot = entry;
            }
        }
    }

    /// Index of the entry to drop: the one with the smallest memory value.
    fn victim(&self) -> Option<usize> {
        let len = self.items.len();
        if len == 0 {
            return None;
        }
        let l = R::of_usize(self.size);
        let floor = R::ONE / l;
        // Linear fall from 1 at rank 1 to 1/L at rank `span`.
        let score = |rank: usize, span: usize| -> R {
            if span <= 1 {
                return if rank <= 1 { R::ONE } else { floor };
            }
            if rank > span {
                floor
            } else {
                R::ONE - R::of_usize(rank - 1) * (R::ONE - floor) / R::of_usize(span - 1)
            }
        };
        let mut best: Option<(usize, R, u32)> = None;
        for (i, e) in self.items.iter().enumerate() {
            // Ranks count the entry about to come in as the newest (it is never
            // the victim: its recency score is 1).
            let r_rank = 2 + self.items.iter().filter(|o| o.stamp > e.stamp).count();
            let f_rank = 1 + self
                .items
                .iter()
                .enumerate()
                .filter(|&(j, o)| o.f < e.f || (o.f == e.f && j < i))
                .count();
            let m = R::max_of(score(r_rank, len + 1), score(f_rank, self.elite));
            let better = match best {
                None => true,
                Some((_, bm, bs)) => m < bm || (m == bm && e.stamp < bs),
            };
            if better {
                best = Some((i, m, e.stamp));
            }
        }
        best.map(|b| b.0)
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Region<R: Real, const N: usize> {
    pub c: [R; N],
    pub phi: u32,
    pub stamp: u32,
}

/// The visited regions list: centres with visit counts. A point within ρ of
/// existing centres increments all of them; otherwise it opens a region with
/// φ = 1, replacing, when the list is full, the region with the smallest φ
/// (the oldest on ties).
#[derive(Debug, Clone)]
pub(crate) struct Vrl<R: Real, const N: usize, const V: usize> {
    pub items: heapless::Vec<Region<R, N>, V>,
    size: usize,
    stamp: u32,
}

impl<R: Real, const N: usize, const V: usize> Vrl<R, N, V> {
    pub fn new(size: Size<V>) -> Self {
        Vrl {
            items: heapless::Vec::new(),
            size: size.get(),
            stamp: 0,
        }
    }

    pub fn visit(&mut self, x: &[R; N], rho: R) {
        let rho2 = rho * rho;
        let mut hit = false;
        for r in self.items.iter_mut() {
            if dist2(&r.c, x) < rho2 {
                r.phi = r.phi.saturating_add(1);
                hit = true;
            }
        }
        if hit {
            return;
        }
        self.stamp = self.stamp.saturating_add(1);
        let region = Region {
            c: *x,
            phi: 1,
            stamp: self.stamp,
        };
        // As in the tabu list: append below the used size, else replace.
        let rejected = if self.items.len() < self.size {
            self.items.push(region).err()
        } else {
            Some(region)
        };
        if let Some(region) = rejected {
            let mut victim: Option<(usize, u32, u32)> = None;
            for (i, r) in self.items.iter().enumerate() {
                let better = match victim {
                    None => true,
                    Some((_, p, s)) => r.phi < p || (r.phi == p && r.stamp < s),
                };
                if better {
                    victim = Some((i, r.phi, r.stamp));
                }
            }
            if let Some(slot) = victim.and_then(|v| self.items.get_mut(v.0)) {
                *slot = region;
            }
        }
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }
}

/// The best local optima found, sorted by value, pairwise at least `d_min`
/// apart in design-variable units. A candidate within `d_min` of a kept point
/// that is at least as good is rejected; otherwise it replaces every kept point
/// within `d_min` (all worse). When the list is full the worst point goes, or the
/// candidate is rejected if it is the worst.
#[derive(Debug, Clone)]
pub(crate) struct Optima<R: Real, const N: usize, const K: usize> {
    pub items: heapless::Vec<Point<R, N>, K>,
}

impl<R: Real, const N: usize, const K: usize> Optima<R, N, K> {
    pub fn new() -> Self {
        Optima {
            items: heapless::Vec::new(),
        }
    }

    /// Offer `p` (normalised coordinates); `scale` maps normalised differences to
    /// design units.
    pub fn offer(&mut self, p: Point<R, N>, scale: &[R; N], d_min: R) {
        let near = |q: &Point<R, N>| scaled_dist(&q.x, &p.x, scale) < d_min;
        if self.items.iter().any(|q| near(q) && q.f <= p.f) {
            return;
        }
        self.items.retain(|q| !near(q));
        // Append `p`; when the list is full (the push hands `p` back), `p`
        // takes the worst entry's place if it is better, else it is rejected.
        if let Err(p) = self.items.push(p) {
            match self.items.last_mut() {
                Some(last) if last.f > p.f => *last = p,
                _ => return,
            }
        }
        // `p` is last: rotate it to its place among the others (sorted by value).
        let others = self.items.len().saturating_sub(1);
        let pos = self
            .items
            .iter()
            .take(others)
            .position(|q| q.f > p.f)
            .unwrap_or(others);
        if let Some(tail) = self.items.get_mut(pos..) {
            tail.rotate_right(1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabu_list_never_exceeds_its_size_and_keeps_the_elite() {
        let mut tl: TabuList<f64, 1, 8> = TabuList::new(Size::new("tabu", 6).unwrap(), 2);
        // A very good point first, then many worse ones.
        tl.insert([0.5], -100.0);
        for k in 0..50 {
            tl.insert([k as f64 / 50.0], k as f64);
            assert!(tl.len() <= 6);
        }
        assert!(tl.items.iter().any(|e| e.f == -100.0), "elite was evicted");
        // The newest is always present.
        assert!(tl.items.iter().any(|e| e.f == 49.0));
    }

    #[test]
    fn vrl_replaces_the_least_visited_oldest_region() {
        let mut v: Vrl<f64, 1, 3> = Vrl::new(Size::new("vrl", 3).unwrap());
        v.visit(&[0.0], 0.1);
        v.visit(&[0.0], 0.1); // φ = 2
        v.visit(&[0.5], 0.1);
        v.visit(&[0.9], 0.1);
        v.visit(&[0.3], 0.1); // full: replaces 0.5 (φ = 1, oldest)
        assert_eq!(v.len(), 3);
        let cs: heapless::Vec<f64, 3> = v.items.iter().map(|r| r.c[0]).collect();
        assert!(cs.contains(&0.0) && cs.contains(&0.9) && cs.contains(&0.3));
    }

    #[test]
    fn optima_stay_sorted_and_separated() {
        let mut o: Optima<f64, 1, 3> = Optima::new();
        let s = [1.0];
        for (x, f) in [
            (0.0, 5.0),
            (0.05, 4.0),
            (0.5, 3.0),
            (0.9, 6.0),
            (0.95, 1.0),
            (0.3, 7.0),
        ] {
            o.offer(Point { x: [x], f }, &s, 0.2);
            for w in o.items.windows(2) {
                assert!(w[0].f <= w[1].f);
            }
            for a in o.items.iter() {
                for b in o.items.iter() {
                    assert!(a == b || (a.x[0] - b.x[0]).abs() >= 0.2);
                }
            }
        }
        let fs: heapless::Vec<f64, 3> = o.items.iter().map(|p| p.f).collect();
        assert_eq!(fs.as_slice(), &[1.0, 3.0, 4.0]);
    }
}
