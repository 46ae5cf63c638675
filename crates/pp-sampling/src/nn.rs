//! Nearest-neighbour index over tree vertices: a kiddo `MutableKdTree` plus a linear-scan
//! overflow list.
//!
//! kiddo 6's `MutableKdTree::add` fails for good (`UnsplittableBucket`) when a full bucket holds
//! points that all share the coordinate of the split axis (repeated or clamped coordinates).
//! Such a point is kept in `overflow` and every query also scans that list, so no point is ever
//! lost and answers stay exact. With continuous random samples the list stays empty or tiny.

use kiddo::{MutableKdTree, SquaredEuclidean};

pub(crate) struct NearIndex<const D: usize> {
    tree: MutableKdTree<f64, D>,
    overflow: Vec<(u32, [f64; D])>,
    len: usize,
}

impl<const D: usize> NearIndex<D> {
    pub(crate) fn new() -> Self {
        Self { tree: MutableKdTree::default(), overflow: Vec::new(), len: 0 }
    }

    pub(crate) fn add(&mut self, p: &[f64; D], id: u32) {
        if self.tree.add(p, id).is_err() {
            self.overflow.push((id, *p));
        }
        self.len += 1;
    }

    /// The nearest point's id and squared distance, or `None` when empty.
    pub(crate) fn nearest(&self, q: &[f64; D]) -> Option<(u32, f64)> {
        let mut best: Option<(u32, f64)> = None;
        if self.len > self.overflow.len() {
            let nn = self.tree.query(q).nearest_one::<SquaredEuclidean<f64>>().execute();
            if nn.distance.is_finite() {
                best = Some((nn.item, nn.distance));
            }
        }
        for (id, p) in &self.overflow {
            let d2 = crate::space::squared_euclidean(p, q);
            if best.is_none_or(|(_, b)| d2 < b) {
                best = Some((*id, d2));
            }
        }
        best
    }

    /// Number of points stored.
    /// Removes the point `p` with id `id` (a no-op when absent).
    pub(crate) fn remove(&mut self, p: &[f64; D], id: u32) {
        let before = self.tree.size();
        self.tree.remove(p, id);
        if self.tree.size() < before {
            self.len -= before - self.tree.size();
        } else if let Some(i) = self.overflow.iter().position(|o| o.0 == id) {
            self.overflow.swap_remove(i);
            self.len -= 1;
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Calls `f(id, squared distance)` for the `k` points nearest to `q` (fewer when the index
    /// holds fewer), in no particular order.
    pub(crate) fn nearest_k(&self, q: &[f64; D], k: usize, out: &mut Vec<(u32, f64)>) {
        out.clear();
        let Some(k_nz) = std::num::NonZero::new(k) else { return };
        if self.len > self.overflow.len() {
            let found = self.tree.query(q).nearest_n::<SquaredEuclidean<f64>>(k_nz).execute();
            out.extend(found.iter().map(|r| (r.item, r.distance)));
        }
        if !self.overflow.is_empty() {
            out.extend(self.overflow.iter().map(|(id, p)| (*id, crate::space::squared_euclidean(p, q))));
            out.sort_unstable_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            out.truncate(k);
        }
    }

    /// Calls `f(id, squared distance)` for every point within distance `radius` of `q`.
    pub(crate) fn within(&self, q: &[f64; D], radius: f64, mut f: impl FnMut(u32, f64)) {
        let r2 = radius * radius;
        if self.len > self.overflow.len() {
            self.tree.query(q).within::<SquaredEuclidean<f64>>(r2).unsorted().visit(|r| f(r.item, r.distance));
        }
        for (id, p) in &self.overflow {
            let d2 = crate::space::squared_euclidean(p, q);
            if d2 <= r2 {
                f(*id, d2);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_nearest(pts: &[[f64; 2]], q: &[f64; 2]) -> f64 {
        pts.iter().map(|p| crate::space::squared_euclidean(p, q)).fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn lattice_in_column_order_loses_no_point() {
        // Column-by-column lattice: the case where kiddo's add fails with UnsplittableBucket.
        let mut idx = NearIndex::<2>::new();
        let mut pts = Vec::new();
        for x in 0..40 {
            for y in 0..40 {
                let p = [x as f64, y as f64];
                idx.add(&p, pts.len() as u32);
                pts.push(p);
            }
        }
        assert!(!idx.overflow.is_empty(), "the lattice should have triggered kiddo's unsplittable bucket");
        for (k, q) in [[3.3, 7.9], [39.5, -2.0], [20.0, 20.0], [-5.0, 45.0]].iter().enumerate() {
            let (id, d2) = idx.nearest(q).unwrap();
            assert!((d2 - brute_nearest(&pts, q)).abs() < 1e-12, "query {k}");
            assert!((crate::space::squared_euclidean(&pts[id as usize], q) - d2).abs() < 1e-12);
            let mut got = Vec::new();
            idx.within(q, 3.5, |i, _| got.push(i));
            got.sort_unstable();
            let want: Vec<u32> = (0..pts.len() as u32)
                .filter(|&i| crate::space::squared_euclidean(&pts[i as usize], q) <= 3.5 * 3.5)
                .collect();
            assert_eq!(got, want, "query {k}");
        }
    }

    #[test]
    fn nearest_k_matches_brute_force_with_overflow() {
        let mut idx = NearIndex::<2>::new();
        let mut pts = Vec::new();
        for x in 0..30 {
            for y in 0..30 {
                let p = [x as f64 * 0.5, y as f64 * 0.25 + 0.01 * x as f64];
                idx.add(&p, pts.len() as u32);
                pts.push(p);
            }
        }
        let mut out = Vec::new();
        for q in [[3.3, 2.9], [20.0, -1.0], [7.0, 4.0]] {
            for k in [1, 7, 40] {
                idx.nearest_k(&q, k, &mut out);
                let mut got: Vec<f64> = out.iter().map(|r| r.1).collect();
                got.sort_by(f64::total_cmp);
                let mut want: Vec<f64> = pts.iter().map(|p| crate::space::squared_euclidean(p, &q)).collect();
                want.sort_by(f64::total_cmp);
                want.truncate(k);
                assert_eq!(got.len(), k);
                for (g, w) in got.iter().zip(&want) {
                    assert!((g - w).abs() < 1e-12, "k {k} q {q:?}");
                }
            }
        }
        assert_eq!(idx.len(), 900);
    }

    #[test]
    fn removed_points_are_never_returned() {
        // A lattice (some points in the overflow list) with every third point removed.
        let mut idx = NearIndex::<2>::new();
        let mut pts = Vec::new();
        for x in 0..30 {
            for y in 0..30 {
                let p = [x as f64, y as f64];
                idx.add(&p, pts.len() as u32);
                pts.push(p);
            }
        }
        for i in (0..pts.len()).step_by(3) {
            idx.remove(&pts[i], i as u32);
        }
        idx.remove(&[0.5, 0.5], 7); // absent: no change
        assert_eq!(idx.len(), 600);
        let mut out = Vec::new();
        for q in [[3.3, 2.9], [29.0, 0.0], [14.5, 14.5]] {
            idx.nearest_k(&q, 12, &mut out);
            assert!(out.iter().all(|o| o.0 % 3 != 0), "{out:?}");
            let mut want: Vec<f64> =
                (0..pts.len()).filter(|i| i % 3 != 0).map(|i| crate::space::squared_euclidean(&pts[i], &q)).collect();
            want.sort_by(f64::total_cmp);
            assert!(out.iter().zip(&want).all(|(o, w)| (o.1 - w).abs() < 1e-12));
            let (id, _) = idx.nearest(&q).unwrap();
            assert!(id % 3 != 0);
        }
    }

    #[test]
    fn empty_index_has_no_nearest() {
        let idx = NearIndex::<3>::new();
        assert_eq!(idx.nearest(&[0.0; 3]), None);
    }
}
