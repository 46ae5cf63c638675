//! Exact clearance of a capsule (an arm link) to the obstacles of a [`World2`].
//!
//! ```text
//! segment_distance(a, b) = min over obstacles O of  min { |x − y| : x ∈ [a, b], y ∈ O }
//! capsule clearance      = segment_distance(a, b) − r      (≤ 0: the capsule touches O)
//! ```
//! Every obstacle kind is solid and measured in closed form (no GJK, no sampling):
//! - rectangle: the piecewise-quadratic segment–box distance;
//! - circle: point–segment distance from the centre, minus the radius;
//! - polygon, convex or concave: 0 if an end of the segment lies inside or the segment crosses an
//!   edge, otherwise the least segment–segment distance to an edge (outside a polygon the nearest
//!   point of the solid lies on its boundary).
//!
//! The world's bounds are not obstacles for links (they limit a disc robot's centre; see the
//! [`arm`](crate::arm) module docs), so they play no part here.
//!
//! # Broad phase
//! A best-first descent of the world's parry [`Bvh`](parry2d_f64::partitioning::Bvh): a node is
//! entered only when the exact distance from the segment to its box is below the best distance
//! found so far, and below `max_distance`. Callers that only need to know whether the clearance
//! exceeds some bound (the certified arm motion check) pass that bound as `max_distance`, so far
//! obstacles are never visited.
//!
//! # Tolerance
//! Exact up to f64 rounding: a few ulps of the coordinates (about 1e-13 at coordinates around 100).

use glam::DVec2;
use parry2d_f64::partitioning::BvhNode;

use crate::primitives::{point_segment_distance, point_segment_t, segment_segment_distance_sq};
use crate::world2::{Obstacle2, World2};

impl Obstacle2 {
    /// Exact distance from the closed segment `a`–`b` to the solid obstacle (0 when they meet).
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::Obstacle2;
    /// let rect = Obstacle2::Rect { min: [0.0, 0.0], max: [1.0, 1.0] };
    /// assert_eq!(rect.segment_distance([-1.0, 3.0], [2.0, 3.0]), 2.0);
    /// assert_eq!(rect.segment_distance([-1.0, 0.5], [2.0, 0.5]), 0.0); // crosses it
    /// let disc = Obstacle2::Circle { center: [0.0, 0.0], radius: 1.0 };
    /// assert_eq!(disc.segment_distance([-5.0, 3.0], [5.0, 3.0]), 2.0);
    /// ```
    pub fn segment_distance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        self.segment_distance_below(a, b, f64::INFINITY)
    }

    /// [`Obstacle2::segment_distance`] when it is below `best`; otherwise some value `≥ best`
    /// (polygon edges whose boxes lie `best` or more away from the segment's box are skipped).
    fn segment_distance_below(&self, a: [f64; 2], b: [f64; 2], best: f64) -> f64 {
        match self {
            Obstacle2::Rect { min, max } => rect_distance_sq(a, b, *min, *max, best * best).sqrt(),
            Obstacle2::Circle { center, radius } => (point_segment_distance(*center, a, b) - radius).max(0.0),
            Obstacle2::Polygon(poly) => {
                // A segment that crosses no edge lies wholly inside or wholly outside, so one
                // end decides; outside, the nearest point of the solid is on an edge.
                let (pa, pb) = (DVec2::from_array(a), DVec2::from_array(b));
                let (lo, hi) = (pa.min(pb), pa.max(pb));
                let mut sq = best * best;
                for (p, q) in poly.edges() {
                    let gap = (p.min(q) - hi).max(lo - p.max(q)).max(DVec2::ZERO);
                    if gap.length_squared() < sq {
                        sq = sq.min(segment_segment_distance_sq(pa, pb, p, q));
                    }
                }
                if sq == 0.0 || poly.contains(a) { 0.0 } else { sq.sqrt() }
            }
        }
    }
}

impl World2 {
    /// Exact distance from the closed segment `a`–`b` to the nearest obstacle, or `max_distance`
    /// if no obstacle is nearer than that (`f64::INFINITY` as `max_distance` gives the plain
    /// distance; a world without obstacles then returns infinity). The bounds are ignored (they
    /// are not obstacles for arm links). A non-finite end returns 0 (treated as touching).
    ///
    /// The clearance of a capsule of radius `r` around the segment is this minus `r`. Does not
    /// touch [`World2::collision_checks`]; callers count their own queries.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::World2;
    /// let w = World2::builder([0.0, 0.0, 10.0, 10.0])
    ///     .rect([4.0, 4.0], [6.0, 6.0])
    ///     .circle([1.0, 9.0], 0.5)
    ///     .polygon(&[[8.0, 0.0], [10.0, 0.0], [10.0, 3.0], [9.0, 1.0]]) // concave
    ///     .build()
    ///     .unwrap();
    /// assert_eq!(w.segment_distance([0.0, 2.0], [5.0, 2.0], f64::INFINITY), 2.0);
    /// assert_eq!(w.segment_distance([0.0, 2.0], [5.0, 2.0], 0.5), 0.5); // capped: nothing nearer
    /// assert_eq!(w.segment_distance([5.0, 0.0], [5.0, 10.0], f64::INFINITY), 0.0); // through the box
    /// assert!((w.segment_distance([1.0, 7.0], [1.0, 7.5], f64::INFINITY) - 1.0).abs() < 1e-12);
    /// ```
    pub fn segment_distance(&self, a: [f64; 2], b: [f64; 2], max_distance: f64) -> f64 {
        if !a.iter().chain(&b).all(|v| v.is_finite()) {
            return 0.0;
        }
        let max_distance = if max_distance.is_nan() { f64::INFINITY } else { max_distance.max(0.0) };
        let obstacles = self.obstacles();
        if obstacles.is_empty() || max_distance == 0.0 {
            return max_distance;
        }
        // parry's find_best compares with `<` against the running best and skips nodes whose
        // cost equals f64::MAX, so an infinite cap is passed as f64::MAX.
        let cap = max_distance.min(f64::MAX);
        // Node cost: the distance between the segment's bounding box and the node's box, a
        // lower bound of the distance to anything inside the node, for a few flops.
        let (lo, hi) = (DVec2::from_array(a).min(DVec2::from_array(b)), DVec2::from_array(a).max(DVec2::from_array(b)));
        let gap = |min: DVec2, max: DVec2| (min - hi).max(lo - max).max(DVec2::ZERO).length();
        if obstacles.len() <= LINEAR_SCAN_MAX {
            // A few obstacles: the same bound and the same exact distances, without the tree;
            // the bound's axis gaps first (two comparisons reject most far obstacles), then
            // squared (no square root per obstacle).
            let (mut best, mut best_sq) = (cap, cap * cap);
            for (o, &[x0, y0, x1, y1]) in obstacles.iter().zip(&self.boxes) {
                let gx = (x0 - hi.x).max(lo.x - x1).max(0.0);
                let gy = (y0 - hi.y).max(lo.y - y1).max(0.0);
                if gx >= best || gy >= best {
                    continue;
                }
                let gap_sq = gx * gx + gy * gy;
                if gap_sq >= best_sq {
                    continue;
                }
                let d = o.segment_distance_below(a, b, best);
                if d < best {
                    (best, best_sq) = (d, d * d);
                }
            }
            return if best < cap { best } else { max_distance };
        }
        let best = self.bvh.find_best(
            cap,
            |node: &BvhNode, _best: f64| gap(node.mins(), node.maxs()),
            |leaf: u32, best: f64| Some(obstacles[leaf as usize].segment_distance_below(a, b, best)),
        );
        match best {
            Some((_, d)) => d,
            None => max_distance,
        }
    }
}

/// Exact distance from the segment `a`–`b` to the closed rectangle `[lo, hi]`, specialised to
/// 2D: 0 if the segment meets the rectangle ([`segment_meets_rect`]), otherwise the least of the two
/// endpoint-to-rectangle and four corner-to-segment distances (two disjoint convex polygons in
/// the plane have a closest pair with a vertex of one of them).
pub(crate) fn segment_rect_distance(a: [f64; 2], b: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> f64 {
    rect_distance_sq(a, b, lo, hi, f64::INFINITY).sqrt()
}

/// The square of [`segment_rect_distance`] when it is below `best_sq`, else some value at
/// least `best_sq`: a corner is measured only when its squared distance to the segment's
/// line could beat the best so far.
#[inline]
fn rect_distance_sq(a: [f64; 2], b: [f64; 2], lo: [f64; 2], hi: [f64; 2], best_sq: f64) -> f64 {
    if segment_meets_rect(a, b, lo, hi) {
        return 0.0;
    }
    // Squared distances, one square root at the end.
    let box_sq = |p: [f64; 2]| {
        let e = |k: usize| (lo[k] - p[k]).max(p[k] - hi[k]).max(0.0);
        e(0) * e(0) + e(1) * e(1)
    };
    let mut best = box_sq(a).min(box_sq(b)).min(best_sq);
    // A corner is the box's nearest point only to points of its own closed quadrant (beyond
    // both of its sides), so only corners whose quadrant the segment's bounding box reaches
    // can give the least distance: if the nearest pair has a box point inside an edge, the
    // segment is parallel to that edge there or the pair has an end of the segment, and a
    // parallel stretch runs on to an end of the segment or to a corner it reaches. Exact
    // comparisons of the inputs. A corner's distance to the segment is at least its distance
    // to the segment's line, `|cross(c − a, b − a)| / |b − a|`, and at least an end's to the
    // box when the nearest point is an end: measured only when the first is below the best.
    let (x0, x1) = (a[0].min(b[0]), a[0].max(b[0]));
    let (y0, y1) = (a[1].min(b[1]), a[1].max(b[1]));
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let dd = dx * dx + dy * dy;
    let mut corner = |c: [f64; 2]| {
        let cross = (c[0] - a[0]) * dy - (c[1] - a[1]) * dx;
        if cross * cross < best * dd || dd == 0.0 {
            best = best.min(point_segment_t(c, a, b).0);
        }
    };
    if x0 <= lo[0] {
        if y0 <= lo[1] {
            corner(lo);
        }
        if y1 >= hi[1] {
            corner([lo[0], hi[1]]);
        }
    }
    if x1 >= hi[0] {
        if y0 <= lo[1] {
            corner([hi[0], lo[1]]);
        }
        if y1 >= hi[1] {
            corner(hi);
        }
    }
    best
}

/// Whether the closed segment `a`–`b` meets the closed box `[lo, hi]`, without divisions (a
/// slab test takes two): the bounding boxes must meet, and the box's corners must not lie all
/// strictly on one side of the segment's line (the separating axes of a segment and a box in
/// the plane are the box's two and the segment's normal). A point segment meets the box when
/// it lies in it.
#[inline]
fn segment_meets_rect(a: [f64; 2], b: [f64; 2], lo: [f64; 2], hi: [f64; 2]) -> bool {
    if a[0].min(b[0]) > hi[0] || a[0].max(b[0]) < lo[0] || a[1].min(b[1]) > hi[1] || a[1].max(b[1]) < lo[1] {
        return false;
    }
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let side = |x: f64, y: f64| dx * (y - a[1]) - dy * (x - a[0]);
    let s = [side(lo[0], lo[1]), side(hi[0], lo[1]), side(lo[0], hi[1]), side(hi[0], hi[1])];
    !(s.iter().all(|&v| v > 0.0) || s.iter().all(|&v| v < 0.0))
}

/// Worlds with at most this many obstacles are scanned in a loop (each behind the same box
/// bound the tree uses) rather than through the BVH, whose traversal costs more than it saves
/// there (instruction counts of the arm motion benchmark, `benches/arm_motion.rs`).
pub(crate) const LINEAR_SCAN_MAX: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::segment_box_distance;

    #[test]
    fn rect_distance_matches_the_general_form() {
        let (lo, hi) = ([0.0, 0.0], [2.0, 1.0]);
        let segs = [
            ([-1.0, -1.0], [3.0, 2.0]),
            ([-1.0, 2.0], [3.0, 3.0]),
            ([0.5, 0.5], [0.7, 0.6]),
            ([3.0, -2.0], [3.0, 5.0]),
            ([-1.0, 1.0], [3.0, 1.0]),
            ([5.0, 5.0], [5.0, 5.0]),
            ([2.5, 0.5], [4.0, -3.0]),
        ];
        for (a, b) in segs {
            let fast = segment_rect_distance(a, b, lo, hi);
            let general = segment_box_distance(a, b, lo, hi);
            assert!((fast - general).abs() < 1e-12, "{a:?}-{b:?}: {fast} vs {general}");
        }
    }

    /// The meeting test with the distances after it against the piecewise quadratic of
    /// `segment_box_distance`, on random segments and boxes, half of them on a
    /// grid of quarters (so that segments touch corners and edges exactly, run along edges or
    /// are axis-parallel or single points): equal to rounding, and zero exactly where the
    /// general form is zero.
    #[test]
    fn rect_distance_meeting_test_matches_the_general_form() {
        let mut next = crate::unit_stream(0xbb67_ae85_84ca_a73b);
        let (mut met, mut missed) = (0, 0);
        for case in 0..200_000 {
            let grid = case % 2 == 0;
            let mut v = || if grid { (16.0 * next()).floor() / 4.0 - 2.0 } else { 4.0 * next() - 2.0 };
            let (x0, x1, y0, y1) = (v(), v(), v(), v());
            let (lo, hi) = ([x0.min(x1), y0.min(y1)], [x0.max(x1), y0.max(y1)]);
            let a = [v(), v()];
            let mut b = [v(), v()];
            match case % 7 {
                0 => b[0] = a[0],
                1 => b[1] = a[1],
                2 => b = a,
                _ => {}
            }
            let fast = segment_rect_distance(a, b, lo, hi);
            let general = segment_box_distance(a, b, lo, hi);
            assert!((fast - general).abs() <= 1e-12, "{a:?}-{b:?} [{lo:?}, {hi:?}]: {fast} vs {general}");
            assert_eq!(fast == 0.0, general == 0.0, "{a:?}-{b:?} [{lo:?}, {hi:?}]: {fast} vs {general}");
            met += usize::from(fast == 0.0);
            missed += usize::from(fast > 0.0 && fast < 0.1);
        }
        assert!(met > 20_000 && missed > 5_000, "{met} meeting, {missed} near");
    }

    /// The corners left out by their quadrants never held the least distance: against all
    /// four corners and both ends, on random segments and boxes (many of them disjoint and
    /// close, some axis-parallel or degenerate), the same value to rounding, never below.
    #[test]
    fn rect_distance_corner_quadrants_lose_nothing() {
        let mut next = crate::unit_stream(0x2545_f491_4f6c_dd1d);
        let mut far = 0;
        for case in 0..100_000 {
            let lo = [4.0 * next() - 2.0, 4.0 * next() - 2.0];
            let hi = [lo[0] + 2.0 * next() * f64::from(u8::from(case % 7 != 0)), lo[1] + 2.0 * next()];
            let a = [8.0 * next() - 4.0, 8.0 * next() - 4.0];
            let mut b = [8.0 * next() - 4.0, 8.0 * next() - 4.0];
            match case % 5 {
                0 => b[0] = a[0],
                1 => b[1] = a[1],
                2 => b = a,
                _ => {}
            }
            let fast = segment_rect_distance(a, b, lo, hi);
            let full = if fast == 0.0 {
                0.0
            } else {
                let box_sq = |p: [f64; 2]| {
                    let e = |k: usize| (lo[k] - p[k]).max(p[k] - hi[k]).max(0.0);
                    e(0) * e(0) + e(1) * e(1)
                };
                let corners = [lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
                corners.iter().fold(box_sq(a).min(box_sq(b)), |m, c| m.min(point_segment_t(*c, a, b).0)).sqrt()
            };
            assert!(fast >= full && fast - full <= 1e-14, "{a:?}-{b:?} [{lo:?}, {hi:?}]: {fast} vs {full}");
            far += usize::from(fast > 0.0);
        }
        assert!(far > 50_000, "{far}");
    }

    /// The linear scan of small worlds (each obstacle behind its box gap) gives exactly the
    /// least of the obstacles' own distances, or the cap: random segments among up to 8 random
    /// rectangles, circles and polygons (many of them close to the segment), random caps.
    #[test]
    fn linear_scan_gives_the_least_obstacle_distance() {
        let mut next = crate::unit_stream(0x6a09_e667_f3bc_c909);
        let (mut capped, mut exact, mut zero) = (0, 0, 0);
        for case in 0..20_000 {
            let mut b = World2::builder([-10.0, -10.0, 10.0, 10.0]);
            for k in 0..1 + case % LINEAR_SCAN_MAX {
                let (x, y, w) = (6.0 * next() - 3.0, 6.0 * next() - 3.0, 0.05 + next());
                b = match (case + k) % 4 {
                    0 | 1 => b.rect([x - w, y - 0.5 * w], [x + w, y + w]),
                    2 => b.circle([x, y], 0.5 * w),
                    _ => b.polygon(&[[x - w, y], [x + w, y - w], [x, y + w]]),
                };
            }
            let world = b.build().unwrap();
            assert!(world.obstacles().len() <= LINEAR_SCAN_MAX);
            let a = [8.0 * next() - 4.0, 8.0 * next() - 4.0];
            let e = [a[0] + 2.0 * next() - 1.0, a[1] + 2.0 * next() - 1.0];
            let cap = [f64::INFINITY, 3.0 * next(), 0.3 * next()][case % 3];
            let least = world.obstacles().iter().map(|o| o.segment_distance(a, e)).fold(f64::INFINITY, f64::min);
            let want = if least < cap { least } else { cap };
            let got = world.segment_distance(a, e, cap);
            assert_eq!(got.to_bits(), want.to_bits(), "case {case}: {a:?}-{e:?} cap {cap}: {got} vs {want}");
            capped += usize::from(least >= cap);
            exact += usize::from(least < cap && least > 0.0);
            zero += usize::from(least == 0.0);
        }
        assert!(capped > 2000 && exact > 5000 && zero > 1000, "{capped} capped, {exact} exact, {zero} zero");
    }

    #[test]
    fn single_obstacle_world_and_caps() {
        let w = World2::builder([0.0, 0.0, 1.0, 1.0]).circle([5.0, 0.0], 1.0).build().unwrap();
        assert_eq!(w.segment_distance([0.0, 3.0], [10.0, 3.0], f64::INFINITY), 2.0);
        assert_eq!(w.segment_distance([0.0, 3.0], [10.0, 3.0], 1.5), 1.5);
        assert_eq!(w.segment_distance([0.0, 3.0], [10.0, 3.0], 2.5), 2.0);
        assert_eq!(w.segment_distance([f64::NAN, 3.0], [10.0, 3.0], 2.5), 0.0);
        let empty = World2::builder([0.0, 0.0, 1.0, 1.0]).build().unwrap();
        assert_eq!(empty.segment_distance([0.0, 0.0], [1.0, 1.0], f64::INFINITY), f64::INFINITY);
        assert_eq!(empty.segment_distance([0.0, 0.0], [1.0, 1.0], 3.0), 3.0);
    }
}
