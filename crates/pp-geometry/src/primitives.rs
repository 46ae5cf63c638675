//! Exact closed-form distance primitives shared by the worlds, the arm and the visibility graph.
//!
//! Everything here is plain f64 arithmetic with no iteration (no GJK), so the only error is
//! floating-point rounding: a few ulps of the coordinates involved (about 1e-14 at coordinates
//! around 100).

use glam::DVec2;

/// Squared distance from `p` to the segment `a`–`b`, and the parameter `t ∈ [0, 1]` of the
/// closest point `a + t (b - a)`.
#[inline]
pub(crate) fn point_segment_t<const D: usize>(p: [f64; D], a: [f64; D], b: [f64; D]) -> (f64, f64) {
    let mut dd = 0.0;
    let mut pd = 0.0;
    for i in 0..D {
        let d = b[i] - a[i];
        dd += d * d;
        pd += (p[i] - a[i]) * d;
    }
    let t = if dd > 0.0 { (pd / dd).clamp(0.0, 1.0) } else { 0.0 };
    let mut s = 0.0;
    for i in 0..D {
        let q = a[i] + t * (b[i] - a[i]);
        s += (p[i] - q) * (p[i] - q);
    }
    (s, t)
}

/// Distance from `p` to the segment `a`–`b`.
#[inline]
pub(crate) fn point_segment_distance<const D: usize>(p: [f64; D], a: [f64; D], b: [f64; D]) -> f64 {
    point_segment_t(p, a, b).0.sqrt()
}

/// Distance from `p` to the closed axis-aligned box `[lo, hi]` (0 inside).
#[inline]
pub(crate) fn point_box_distance<const D: usize>(p: [f64; D], lo: [f64; D], hi: [f64; D]) -> f64 {
    let mut s = 0.0;
    for i in 0..D {
        let e = if p[i] < lo[i] {
            lo[i] - p[i]
        } else if p[i] > hi[i] {
            p[i] - hi[i]
        } else {
            0.0
        };
        s += e * e;
    }
    s.sqrt()
}

/// Exact distance from the segment `a`–`b` to the closed axis-aligned box `[lo, hi]`.
///
/// ```text
/// f(t)² = Σᵢ excessᵢ(aᵢ + t dᵢ)²,  excess(x) = max(lo − x, 0, x − hi)
/// ```
/// is a piecewise quadratic in `t` whose pieces change where a coordinate crosses `lo` or `hi`
/// (at most 2·D breakpoints). On each piece the quadratic is minimised in closed form.
pub(crate) fn segment_box_distance<const D: usize>(a: [f64; D], b: [f64; D], lo: [f64; D], hi: [f64; D]) -> f64 {
    let mut d = [0.0; D];
    for i in 0..D {
        d[i] = b[i] - a[i];
    }
    // Breakpoints.
    let mut ts = [0.0f64; 16];
    let mut n = 0;
    ts[n] = 0.0;
    n += 1;
    ts[n] = 1.0;
    n += 1;
    for i in 0..D {
        if d[i] != 0.0 {
            for bound in [lo[i], hi[i]] {
                let t = (bound - a[i]) / d[i];
                if t > 0.0 && t < 1.0 && n < ts.len() {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    let ts = &mut ts[..n];
    ts.sort_by(f64::total_cmp);
    let mut best = f64::INFINITY;
    let eval = |t: f64| {
        let mut p = [0.0; D];
        for i in 0..D {
            p[i] = a[i] + t * d[i];
        }
        point_box_distance(p, lo, hi)
    };
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        best = best.min(eval(t0)).min(eval(t1));
        if best == 0.0 {
            return 0.0;
        }
        if t1 <= t0 {
            continue;
        }
        // Active axes on this piece: decided at the midpoint.
        let tm = 0.5 * (t0 + t1);
        let mut num = 0.0;
        let mut den = 0.0;
        let mut active = false;
        for i in 0..D {
            let x = a[i] + tm * d[i];
            let c = if x < lo[i] {
                lo[i]
            } else if x > hi[i] {
                hi[i]
            } else {
                continue;
            };
            active = true;
            num += d[i] * (a[i] - c);
            den += d[i] * d[i];
        }
        if !active {
            // No axis is outside the box at the piece's midpoint: that point is in the box.
            // (The piece's ends, computed as a + t·d, may round to just outside it.)
            return 0.0;
        }
        if den > 0.0 {
            let t = (-num / den).clamp(t0, t1);
            best = best.min(eval(t));
        }
    }
    best
}

/// Cheap prefilter: whether the bounding box of segment `a`–`b` grown by `r` overlaps `[lo, hi]`.
#[inline]
pub(crate) fn boxes_overlap<const D: usize>(a: [f64; D], b: [f64; D], lo: [f64; D], hi: [f64; D], r: f64) -> bool {
    (0..D).all(|i| a[i].min(b[i]) - r <= hi[i] && a[i].max(b[i]) + r >= lo[i])
}

/// Conservative broad-phase test: whether the segment `a`–`b` meets the box `[lo, hi]` grown
/// by `r` on every side with square corners (slab clipping), widened further by a slack of
/// `1e-9 · (1 + r + max |coordinate|)` so that rounding never turns a true contact into a
/// miss. The grown box contains every point within `r` of `[lo, hi]`, so
/// `segment_box_distance(a, b, lo, hi) <= r` implies `true`; near the corners it may say
/// `true` when the distance is a little above `r` (the exact test decides). About a tenth of
/// [`segment_box_distance`]'s cost, which sorts breakpoints and evaluates every piece. One
/// segment against many boxes: [`GrownBoxProbe`].
#[inline]
pub(crate) fn segment_meets_grown_box<const D: usize>(
    a: [f64; D],
    b: [f64; D],
    lo: [f64; D],
    hi: [f64; D],
    r: f64,
) -> bool {
    GrownBoxProbe::new(a, b, r).meets(lo, hi)
}

/// [`segment_meets_grown_box`] of one segment and radius against many boxes (a broad phase's
/// nodes): what depends on `a`, `b` and `r` alone, the segment's share of the slack's scale
/// and the inverse of its direction, is computed once. The same values and operations, so the
/// same answers (the scale is a maximum, whatever the order).
#[derive(Debug, Clone, Copy)]
pub(crate) struct GrownBoxProbe<const D: usize> {
    a: [f64; D],
    r: f64,
    /// `max(1 + r, |a_i|, |b_i|)`.
    scale: f64,
    d: [f64; D],
    /// `1 / d_i` (unused where `d_i = 0`).
    inv: [f64; D],
}

impl<const D: usize> GrownBoxProbe<D> {
    /// The probe of segment `a`–`b` with radius `r`.
    #[inline]
    pub(crate) fn new(a: [f64; D], b: [f64; D], r: f64) -> Self {
        let mut scale = 1.0 + r;
        let (mut d, mut inv) = ([0.0; D], [0.0; D]);
        for i in 0..D {
            scale = scale.max(a[i].abs()).max(b[i].abs());
            d[i] = b[i] - a[i];
            inv[i] = 1.0 / d[i];
        }
        GrownBoxProbe { a, r, scale, d, inv }
    }

    /// Whether the segment meets `[lo, hi]` grown as in [`segment_meets_grown_box`].
    #[inline]
    pub(crate) fn meets(&self, lo: [f64; D], hi: [f64; D]) -> bool {
        let mut scale = self.scale;
        for i in 0..D {
            scale = scale.max(lo[i].abs()).max(hi[i].abs());
        }
        let grow = self.r + 1e-9 * scale;
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for i in 0..D {
            let (l, h) = (lo[i] - grow, hi[i] + grow);
            let a = self.a[i];
            if self.d[i] == 0.0 {
                if a < l || a > h {
                    return false;
                }
                continue;
            }
            let inv = self.inv[i];
            let (ta, tb) = ((l - a) * inv, (h - a) * inv);
            let (enter, leave) = if ta <= tb { (ta, tb) } else { (tb, ta) };
            t0 = t0.max(enter);
            t1 = t1.min(leave);
            if t0 > t1 {
                return false;
            }
        }
        true
    }
}

/// Twice the signed area of the triangle `a, b, c` (positive when counter-clockwise).
#[inline]
pub(crate) fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Whether the closed segments `p1`–`p2` and `q1`–`q2` share at least one point.
#[inline]
pub(crate) fn segments_intersect(p1: DVec2, p2: DVec2, q1: DVec2, q2: DVec2) -> bool {
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)) {
        return true;
    }
    let on = |a: DVec2, b: DVec2, p: DVec2, o: f64| {
        o == 0.0 && p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

/// Distance between the closed segments `p1`–`p2` and `q1`–`q2` (0 when they intersect).
pub(crate) fn segment_segment_distance(p1: DVec2, p2: DVec2, q1: DVec2, q2: DVec2) -> f64 {
    // The square root is monotone and correctly rounded, so the root of the least square is
    // the least of the roots, bit for bit.
    segment_segment_distance_sq(p1, p2, q1, q2).sqrt()
}

/// Squared distance between the closed segments `p1`–`p2` and `q1`–`q2` (0 when they
/// intersect): the least of the four endpoint-to-segment squared distances otherwise.
pub(crate) fn segment_segment_distance_sq(p1: DVec2, p2: DVec2, q1: DVec2, q2: DVec2) -> f64 {
    if segments_intersect(p1, p2, q1, q2) {
        return 0.0;
    }
    let a = point_segment_t(p1.to_array(), q1.to_array(), q2.to_array()).0;
    let b = point_segment_t(p2.to_array(), q1.to_array(), q2.to_array()).0;
    let c = point_segment_t(q1.to_array(), p1.to_array(), p2.to_array()).0;
    let d = point_segment_t(q2.to_array(), p1.to_array(), p2.to_array()).0;
    a.min(b).min(c).min(d)
}

/// Closest points between two 3D or N-D segments (no intersection shortcut; exact closed form
/// of the clamped two-parameter problem). Returns the squared distance.
#[allow(dead_code)] // used by the 3D world and the arm, added next
pub(crate) fn segment_segment_distance_sq_nd<const D: usize>(
    p1: [f64; D],
    p2: [f64; D],
    q1: [f64; D],
    q2: [f64; D],
) -> f64 {
    // Candidates: the four endpoint-to-segment distances and the interior critical point.
    let mut best = point_segment_t(p1, q1, q2).0;
    best = best.min(point_segment_t(p2, q1, q2).0);
    best = best.min(point_segment_t(q1, p1, p2).0);
    best = best.min(point_segment_t(q2, p1, p2).0);
    let mut d1 = [0.0; D];
    let mut d2 = [0.0; D];
    let mut r = [0.0; D];
    for i in 0..D {
        d1[i] = p2[i] - p1[i];
        d2[i] = q2[i] - q1[i];
        r[i] = p1[i] - q1[i];
    }
    let dot = |x: &[f64; D], y: &[f64; D]| (0..D).map(|i| x[i] * y[i]).sum::<f64>();
    let a = dot(&d1, &d1);
    let e = dot(&d2, &d2);
    let b = dot(&d1, &d2);
    let c = dot(&d1, &r);
    let f = dot(&d2, &r);
    let den = a * e - b * b;
    if den > 1e-300 * a.max(1.0) * e.max(1.0) {
        let s = (b * f - c * e) / den;
        let t = (a * f - b * c) / den;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            let mut sq = 0.0;
            for i in 0..D {
                let x = p1[i] + s * d1[i] - q1[i] - t * d2[i];
                sq += x * x;
            }
            best = best.min(sq);
        }
    }
    best
}

/// Whether `p` lies inside or on the simple polygon `poly` (any orientation).
///
/// Crossing number with half-open edge rule, plus an explicit on-boundary test so that
/// boundary points count as inside.
pub(crate) fn point_in_polygon(p: DVec2, poly: &[DVec2]) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[j], poly[i]);
        if orient(a, b, p) == 0.0
            && p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y)
        {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Twice the signed area of a polygon (positive when counter-clockwise).
pub(crate) fn polygon_area2(poly: &[DVec2]) -> f64 {
    let n = poly.len();
    (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense_segment_box(a: [f64; 3], b: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
        (0..=20000)
            .map(|k| {
                let t = k as f64 / 20000.0;
                point_box_distance([0, 1, 2].map(|i| a[i] + t * (b[i] - a[i])), lo, hi)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn segment_box_matches_dense_minimum() {
        let cases = [
            ([-3.0, 0.5, 0.2], [3.0, 2.5, 0.7], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            ([-3.0, 2.0, 2.0], [2.0, 3.0, -1.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            ([5.0, 5.0, 5.0], [6.0, 7.0, 5.5], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            ([0.5, 0.5, 0.5], [0.6, 0.6, 0.6], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
            ([2.0, -1.0, 0.5], [2.0, -1.0, 0.5], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]),
        ];
        for (a, b, lo, hi) in cases {
            let exact = segment_box_distance(a, b, lo, hi);
            let dense = dense_segment_box(a, b, lo, hi);
            assert!(exact <= dense + 1e-12, "{exact} > {dense}");
            assert!(dense - exact < 1e-3, "{exact} vs {dense}");
        }
    }

    proptest::proptest! {
        /// The broad phase never misses a contact: whenever the exact segment-box distance is
        /// at most `r` (including segments that graze the grown box, with `r` set to the
        /// exact distance itself), the grown-box test says the segment meets it.
        #[test]
        fn grown_box_test_is_conservative(
            a in proptest::array::uniform3(-50.0f64..50.0),
            b in proptest::array::uniform3(-50.0f64..50.0),
            lo in proptest::array::uniform3(-20.0f64..20.0),
            size in proptest::array::uniform3(0.0f64..10.0),
            r in 0.0f64..5.0,
            axis_aligned in 0usize..4,
        ) {
            let hi = [lo[0] + size[0], lo[1] + size[1], lo[2] + size[2]];
            let mut b = b;
            if axis_aligned < 3 {
                b[axis_aligned] = a[axis_aligned]; // a zero component of the direction
            }
            let exact = segment_box_distance(a, b, lo, hi);
            for radius in [r, exact, exact * (1.0 + 1e-15)] {
                if exact <= radius {
                    proptest::prop_assert!(segment_meets_grown_box(a, b, lo, hi, radius), "{a:?} {b:?} {lo:?} {hi:?} {radius}");
                }
            }
            let (a2, b2, lo2, hi2) = ([a[0], a[1]], [b[0], b[1]], [lo[0], lo[1]], [hi[0], hi[1]]);
            let exact2 = segment_box_distance(a2, b2, lo2, hi2);
            if exact2 <= r {
                proptest::prop_assert!(segment_meets_grown_box(a2, b2, lo2, hi2, r));
            }
            proptest::prop_assert!(segment_meets_grown_box(a2, b2, lo2, hi2, exact2));
            // Far from the box in every direction: refused.
            if exact > r * 3.0_f64.sqrt() + 1e-6 {
                proptest::prop_assert!(!segment_meets_grown_box(a, b, lo, hi, r));
            }
        }
    }

    /// A segment that passes through a box is at distance 0 from it, even when both ends of
    /// the piece inside the box round to points just outside it (a piece with no active axis
    /// is inside the box). The cases are the lattice of a grid scenario: integer boxes,
    /// endpoints at cell centres.
    #[test]
    fn segments_through_a_box_are_at_distance_zero() {
        let mut s = 99u64;
        let mut rnd = |n: u64| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 33) % n
        };
        let mut crossing = 0;
        for _ in 0..200_000 {
            let lo = [rnd(60) as f64, rnd(60) as f64];
            let hi = [lo[0] + 1.0 + rnd(20) as f64, lo[1] + 1.0 + rnd(20) as f64];
            let a = [rnd(64) as f64 + 0.5, rnd(64) as f64 + 0.5];
            let b = [rnd(64) as f64 + 0.5, rnd(64) as f64 + 0.5];
            // Independent: some sample of the segment strictly inside the box.
            let inside = (0..=512).any(|k| {
                let t = k as f64 / 512.0;
                let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                (0..2).all(|i| lo[i] < p[i] && p[i] < hi[i])
            });
            if inside {
                crossing += 1;
                assert_eq!(segment_box_distance(a, b, lo, hi), 0.0, "{a:?} {b:?} {lo:?} {hi:?}");
            }
        }
        assert!(crossing > 10_000);
    }

    #[test]
    fn grown_box_test_cases() {
        let (lo, hi) = ([0.0, 0.0], [1.0, 1.0]);
        // Passes 0.5 above the box: meets it grown by 0.5, not by 0.49.
        assert!(segment_meets_grown_box([-2.0, 1.5], [3.0, 1.5], lo, hi, 0.5));
        assert!(!segment_meets_grown_box([-2.0, 1.5], [3.0, 1.5], lo, hi, 0.49));
        // Ends short of the box.
        assert!(!segment_meets_grown_box([-3.0, 0.5], [-1.0, 0.5], lo, hi, 0.9));
        // A corner: distance sqrt(2) * 0.3 = 0.42 > 0.4, yet inside the square-cornered grown box.
        assert!(segment_box_distance([1.3, 1.3], [1.3, 1.3], lo, hi) > 0.4);
        assert!(segment_meets_grown_box([1.3, 1.3], [1.3, 1.3], lo, hi, 0.4));
    }

    #[test]
    fn segment_segment_3d_against_dense() {
        let p1 = [0.0, 0.0, 0.0];
        let p2 = [1.0, 0.0, 0.0];
        let q1 = [0.5, -1.0, 1.0];
        let q2 = [0.5, 1.0, 1.0];
        assert!((segment_segment_distance_sq_nd(p1, p2, q1, q2).sqrt() - 1.0).abs() < 1e-12);
        let q1 = [2.0, 1.0, 0.0];
        let q2 = [3.0, 1.0, 0.0];
        assert!((segment_segment_distance_sq_nd(p1, p2, q1, q2).sqrt() - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn point_in_polygon_counts_boundary() {
        let sq = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.0, 1.0)];
        assert!(point_in_polygon(DVec2::new(0.5, 0.5), &sq));
        assert!(point_in_polygon(DVec2::new(1.0, 0.5), &sq));
        assert!(point_in_polygon(DVec2::new(0.0, 0.0), &sq));
        assert!(!point_in_polygon(DVec2::new(1.5, 0.5), &sq));
    }
}
