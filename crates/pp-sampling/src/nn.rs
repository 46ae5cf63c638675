//! Nearest-neighbour index over tree vertices: a kiddo `MutableKdTree` over the points in a
//! fixed, slightly rotated frame, plus a linear-scan overflow list.
//!
//! kiddo 6's `MutableKdTree::add` fails for good (`UnsplittableBucket`) when a full bucket holds
//! points that all share the coordinate of the split axis. In the planners' own frame that is
//! common: a CONNECT chain between a start and goal with equal y, states clamped to a face of
//! the bounds, lattice-like samples. Every such point went to the overflow list that every
//! query scans, so with bounds of ±10⁶ and a step of 1 (chains of 10⁶ collinear vertices)
//! 100 000 RRT-Connect iterations took minutes (issue 17). So the tree indexes each point
//! rotated by a fixed orthogonal matrix `R`, the product of Givens rotations by small distinct
//! angles (about 10⁻³ rad) in every coordinate plane: `R` keeps distances, and tilts
//! axis-parallel lines and faces just enough that their points differ in every coordinate
//! (by step × 10⁻³, far above rounding at any extent the step floor of 10⁻⁹ × the extent
//! allows). The tilt is kept small on purpose: a k-d tree over a line at a generic angle has
//! cells as wide as they are long, and a query far from the line visits thousands of them; a
//! line tilted by 10⁻³ keeps its cells thin. Only repeated points (and lines tilted by exactly
//! `R`'s own angles) still reach the overflow list.
//!
//! Answers are exact in the caller's frame: the tree finds candidates in the rotated frame,
//! and the distances returned are recomputed from the points as given (kept in `points`).
//! Radius queries widen the rotated-frame radius by a bound on the rotation's rounding, then
//! filter by the exact distance.

use kiddo::{MutableKdTree, SquaredEuclidean};

pub(crate) struct NearIndex<const D: usize> {
    tree: MutableKdTree<f64, D>,
    overflow: Vec<(u32, [f64; D])>,
    /// The points as given, by id (the planners' ids are dense vertex or sample indices;
    /// ids never stored are NaN).
    points: Vec<[f64; D]>,
    /// `R`, row-major.
    frame: [[f64; D]; D],
    /// The largest |coordinate| added, for the rounding bound of radius queries.
    max_abs: f64,
    len: usize,
}

/// The rotation `R`: Givens rotations by `10⁻³ · √p` rad (p the k-th prime) in every
/// coordinate plane `(i, j)`, `i < j`, applied in turn; every axis direction then has a nonzero
/// component (about 10⁻³) along every other axis.
fn rotation<const D: usize>() -> [[f64; D]; D] {
    const PRIMES: [f64; 16] = [2., 3., 5., 7., 11., 13., 17., 19., 23., 29., 31., 37., 41., 43., 47., 53.];
    let mut r = [[0.0; D]; D];
    for (i, row) in r.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let mut k = 0;
    for i in 0..D {
        for j in i + 1..D {
            let (s, c) = (1e-3 * PRIMES[k % PRIMES.len()].sqrt() * (1.0 + (k / PRIMES.len()) as f64)).sin_cos();
            k += 1;
            let (ri, rj) = (r[i], r[j]);
            for (col, (a, b)) in ri.into_iter().zip(rj).enumerate() {
                r[i][col] = c * a - s * b;
                r[j][col] = s * a + c * b;
            }
        }
    }
    r
}

impl<const D: usize> NearIndex<D> {
    pub(crate) fn new() -> Self {
        Self {
            tree: MutableKdTree::default(),
            overflow: Vec::new(),
            points: Vec::new(),
            frame: rotation::<D>(),
            max_abs: 0.0,
            len: 0,
        }
    }

    /// `p` in the tree's (rotated) frame.
    fn rotate(&self, p: &[f64; D]) -> [f64; D] {
        let mut out = [0.0; D];
        for (o, row) in out.iter_mut().zip(&self.frame) {
            *o = row.iter().zip(p).map(|(h, x)| h * x).sum();
        }
        out
    }

    /// The exact squared distance from point `id` to `q`.
    fn exact(&self, id: u32, q: &[f64; D]) -> f64 {
        crate::space::squared_euclidean(&self.points[id as usize], q)
    }

    pub(crate) fn add(&mut self, p: &[f64; D], id: u32) {
        if self.tree.add(&self.rotate(p), id).is_err() {
            self.overflow.push((id, *p));
        }
        let i = id as usize;
        if self.points.len() <= i {
            self.points.resize(i + 1, [f64::NAN; D]);
        }
        self.points[i] = *p;
        self.max_abs = p.iter().fold(self.max_abs, |m, x| m.max(x.abs()));
        self.len += 1;
    }

    /// The nearest point's id and squared distance, or `None` when empty.
    pub(crate) fn nearest(&self, q: &[f64; D]) -> Option<(u32, f64)> {
        let mut best: Option<(u32, f64)> = None;
        if self.len > self.overflow.len() {
            let nn = self.tree.query(&self.rotate(q)).nearest_one::<SquaredEuclidean<f64>>().execute();
            if nn.distance.is_finite() {
                best = Some((nn.item, self.exact(nn.item, q)));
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

    /// Removes the point `p` with id `id` (a no-op when absent).
    pub(crate) fn remove(&mut self, p: &[f64; D], id: u32) {
        let before = self.tree.size();
        self.tree.remove(&self.rotate(p), id);
        if self.tree.size() < before {
            self.len -= before - self.tree.size();
        } else if let Some(i) = self.overflow.iter().position(|o| o.0 == id) {
            self.overflow.swap_remove(i);
            self.len -= 1;
        }
    }

    /// Number of points stored.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Calls `f(id, squared distance)` for the `k` points nearest to `q` (fewer when the index
    /// holds fewer), in no particular order.
    pub(crate) fn nearest_k(&self, q: &[f64; D], k: usize, out: &mut Vec<(u32, f64)>) {
        out.clear();
        let Some(k_nz) = std::num::NonZero::new(k) else { return };
        if self.len > self.overflow.len() {
            let found = self.tree.query(&self.rotate(q)).nearest_n::<SquaredEuclidean<f64>>(k_nz).execute();
            out.extend(found.iter().map(|r| (r.item, self.exact(r.item, q))));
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
            // Each rotated coordinate is a sum of D products: off by at most about
            // D · ε · max|x| from the exact one, for the points and for q.
            let scale = q.iter().fold(self.max_abs, |m, x| m.max(x.abs()));
            let slack = 4.0 * D as f64 * f64::EPSILON * scale * (D as f64).sqrt();
            let wide = (radius + 2.0 * slack).powi(2);
            self.tree.query(&self.rotate(q)).within::<SquaredEuclidean<f64>>(wide).unsorted().visit(|r| {
                let d2 = self.exact(r.item, q);
                if d2 <= r2 {
                    f(r.item, d2);
                }
            });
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
        // Column-by-column lattice: in the caller's frame the case where kiddo's add fails
        // with UnsplittableBucket; the rotated frame makes every coordinate distinct.
        let mut idx = NearIndex::<2>::new();
        let mut pts = Vec::new();
        for x in 0..40 {
            for y in 0..40 {
                let p = [x as f64, y as f64];
                idx.add(&p, pts.len() as u32);
                pts.push(p);
            }
        }
        assert!(idx.overflow.is_empty(), "{} lattice points overflowed", idx.overflow.len());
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

    /// Issue 17: a CONNECT chain along y = 0 at ±10⁶ (step 1) is a line of points sharing a
    /// coordinate; it used to go to the overflow list nearly whole, every query scanning it.
    /// In the rotated frame it stays in the tree, and answers match brute force exactly.
    #[test]
    fn a_long_axis_parallel_chain_stays_in_the_tree() {
        let mut idx = NearIndex::<2>::new();
        let pts: Vec<[f64; 2]> = (0..20_000).map(|i| [-1e6 + f64::from(i), 0.0]).collect();
        for (i, p) in pts.iter().enumerate() {
            idx.add(p, i as u32);
        }
        assert!(idx.overflow.is_empty(), "{} of the chain overflowed", idx.overflow.len());
        for q in [[-999_000.4, 3.0], [-1e6 - 5.0, -1.0], [5e5, 2e5], [-990_000.0, 0.0]] {
            let (id, d2) = idx.nearest(&q).unwrap();
            assert_eq!(d2, brute_nearest(&pts, &q), "{q:?}");
            assert_eq!(d2, crate::space::squared_euclidean(&pts[id as usize], &q));
            // Radius queries: exactly the points within, boundary included.
            for r in [0.0, 1.0, 2.5, 40.0] {
                let mut got = Vec::new();
                idx.within(&q, r, |i, d| got.push((i, d)));
                got.sort_unstable_by_key(|g| g.0);
                let want: Vec<(u32, f64)> = (0..pts.len() as u32)
                    .map(|i| (i, crate::space::squared_euclidean(&pts[i as usize], &q)))
                    .filter(|&(_, d)| d <= r * r)
                    .collect();
                assert_eq!(got, want, "{q:?} r {r}");
            }
        }
    }

    /// Repeated points cannot be split in any frame: they still go to the overflow list, and
    /// none is lost.
    #[test]
    fn repeated_points_overflow_and_are_still_found() {
        let mut idx = NearIndex::<3>::new();
        for i in 0..100 {
            idx.add(&[1.0, 2.0, 3.0], i);
        }
        idx.add(&[5.0, 5.0, 5.0], 100);
        assert!(!idx.overflow.is_empty());
        assert_eq!(idx.len(), 101);
        let mut out = Vec::new();
        idx.nearest_k(&[1.0, 2.0, 3.5], 100, &mut out);
        assert_eq!(out.len(), 100);
        assert!(out.iter().all(|&(id, d)| id < 100 && d == 0.25), "{out:?}");
        let mut n = 0;
        idx.within(&[1.0, 2.0, 3.0], 0.0, |_, d| {
            assert_eq!(d, 0.0);
            n += 1;
        });
        assert_eq!(n, 100);
        assert_eq!(idx.nearest(&[5.0, 5.0, 6.0]), Some((100, 1.0)));
    }

    #[test]
    fn the_rotation_keeps_lengths() {
        let idx = NearIndex::<7>::new();
        let p = [1.0, -2.0, 3.5, 0.0, 7.0, -1e6, 2.0];
        let r = idx.rotate(&p);
        let n = |v: &[f64; 7]| v.iter().map(|x| x * x).sum::<f64>();
        assert!((n(&r) - n(&p)).abs() <= 1e-9 * n(&p));
        assert_eq!(idx.rotate(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).iter().filter(|x| **x == 0.0).count(), 0);
    }

    #[test]
    fn empty_index_has_no_nearest() {
        let idx = NearIndex::<3>::new();
        assert_eq!(idx.nearest(&[0.0; 3]), None);
    }
}
