//! A validated simple polygon (convex or concave), stored counter-clockwise.

use glam::DVec2;

use crate::error::{GeometryError, coordinate};
use crate::primitives::{
    orient, point_in_polygon, point_segment_t, polygon_area2, segment_segment_distance, segments_intersect,
};

/// A simple polygon (no self-intersections), convex or concave, whose interior is solid.
///
/// Vertices are stored counter-clockwise whatever order they were given in.
///
/// # Examples
/// ```
/// use pp_geometry::Polygon;
/// // An L shape given clockwise: it is stored counter-clockwise.
/// let l = Polygon::new(&[[0.0, 0.0], [0.0, 2.0], [1.0, 2.0], [1.0, 1.0], [2.0, 1.0], [2.0, 0.0]]).unwrap();
/// assert!(!l.is_convex());
/// assert!((l.area() - 3.0).abs() < 1e-12);
/// assert!(l.contains([0.5, 1.5]));
/// assert!(!l.contains([1.5, 1.5])); // the notch
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    pub(crate) vertices: Vec<DVec2>,
    pub(crate) min: DVec2,
    pub(crate) max: DVec2,
    pub(crate) convex: bool,
}

impl Polygon {
    /// Validates and stores a polygon.
    ///
    /// # Errors
    /// [`GeometryError::NonFinite`], [`GeometryError::DegeneratePolygon`] (fewer than 3 vertices,
    /// a zero-length edge, zero area) or [`GeometryError::SelfIntersectingPolygon`]. The obstacle
    /// index in the error is 0; [`crate::World2Builder`] reports the real index.
    pub fn new(vertices: &[[f64; 2]]) -> Result<Polygon, GeometryError> {
        Polygon::with_index(vertices, 0)
    }

    pub(crate) fn with_index(vertices: &[[f64; 2]], index: usize) -> Result<Polygon, GeometryError> {
        let limit = crate::world2::MAX_POLYGON_VERTICES;
        if limit < vertices.len() {
            return Err(GeometryError::OutOfRange {
                what: format!("obstacle {index} (polygon) vertex count"),
                value: vertices.len() as f64,
                limit: limit as f64,
            });
        }
        for (k, v) in vertices.iter().enumerate() {
            coordinate(|| format!("obstacle {index} vertex {k} x"), v[0])?;
            coordinate(|| format!("obstacle {index} vertex {k} y"), v[1])?;
        }
        let degenerate = |reason: String| GeometryError::DegeneratePolygon { index, reason };
        let n = vertices.len();
        if n < 3 {
            return Err(degenerate(format!("{n} vertices, need at least 3")));
        }
        let mut pts: Vec<DVec2> = vertices.iter().map(|v| DVec2::from_array(*v)).collect();
        for i in 0..n {
            if pts[i] == pts[(i + 1) % n] {
                return Err(degenerate(format!("vertices {i} and {} coincide", (i + 1) % n)));
            }
        }
        let area2 = polygon_area2(&pts);
        let scale = pts.iter().fold(0.0f64, |m, p| m.max(p.abs().max_element())).max(1.0);
        if area2.abs() <= 1e-12 * scale * scale {
            return Err(degenerate(format!("zero area ({})", area2 / 2.0)));
        }
        if area2 < 0.0 {
            pts.reverse();
        }
        // Simplicity: adjacent edges must not fold back, non-adjacent edges must not meet.
        for i in 0..n {
            let (a, b, c) = (pts[i], pts[(i + 1) % n], pts[(i + 2) % n]);
            if orient(a, b, c) == 0.0 && (b - a).dot(c - b) < 0.0 {
                let (ea, eb) = original_edges(i, (i + 1) % n, n, area2 < 0.0);
                return Err(GeometryError::SelfIntersectingPolygon { index, edge_a: ea, edge_b: eb });
            }
        }
        if let Some((i, j)) = first_crossing(&pts) {
            let (ea, eb) = original_edges(i, j, n, area2 < 0.0);
            return Err(GeometryError::SelfIntersectingPolygon { index, edge_a: ea, edge_b: eb });
        }
        let convex = (0..n).all(|i| orient(pts[i], pts[(i + 1) % n], pts[(i + 2) % n]) >= 0.0);
        let min = pts.iter().fold(DVec2::splat(f64::INFINITY), |m, p| m.min(*p));
        let max = pts.iter().fold(DVec2::splat(f64::NEG_INFINITY), |m, p| m.max(*p));
        Ok(Polygon { vertices: pts, min, max, convex })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> Vec<[f64; 2]> {
        self.vertices.iter().map(|v| v.to_array()).collect()
    }

    /// Whether every interior angle is at most π.
    pub fn is_convex(&self) -> bool {
        self.convex
    }

    /// The enclosed area.
    pub fn area(&self) -> f64 {
        polygon_area2(&self.vertices) / 2.0
    }

    /// Whether `p` lies inside the polygon or on its boundary.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let p = DVec2::from_array(p);
        p.cmpge(self.min).all() && p.cmple(self.max).all() && point_in_polygon(p, &self.vertices)
    }

    /// Edges as `(start, end)` pairs, counter-clockwise.
    pub(crate) fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// Distance from `p` to the solid polygon (0 inside).
    pub(crate) fn distance_to_point(&self, p: DVec2) -> f64 {
        if self.contains(p.to_array()) {
            return 0.0;
        }
        self.boundary_nearest(p).0
    }

    /// Nearest boundary point: (distance, point, index of the edge).
    pub(crate) fn boundary_nearest(&self, p: DVec2) -> (f64, DVec2, usize) {
        let mut best = (f64::INFINITY, p, 0);
        for (k, (a, b)) in self.edges().enumerate() {
            let (d2, t) = point_segment_t(p.to_array(), a.to_array(), b.to_array());
            if d2 < best.0 {
                best = (d2, a + t * (b - a), k);
            }
        }
        (best.0.sqrt(), best.1, best.2)
    }

    /// Whether the closed segment `a`–`b` comes within distance `r` of the solid polygon.
    pub(crate) fn segment_within(&self, a: DVec2, b: DVec2, r: f64) -> bool {
        if self.contains(a.to_array()) || self.contains(b.to_array()) {
            return true;
        }
        self.edges().any(|(p, q)| segment_segment_distance(a, b, p, q) <= r)
    }

    /// Ear-clipping triangulation (indices into [`Polygon::vertices`], counter-clockwise triangles).
    ///
    /// O(n³) worst case, O(n²) typical; polygons here are small.
    pub(crate) fn triangulate(&self) -> Vec<[usize; 3]> {
        let v = &self.vertices;
        let mut idx: Vec<usize> = (0..v.len()).collect();
        let mut tris = Vec::with_capacity(v.len().saturating_sub(2));
        while idx.len() > 3 {
            let m = idx.len();
            let mut clipped = false;
            for k in 0..m {
                let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
                let (a, b, c) = (v[ia], v[ib], v[ic]);
                if orient(a, b, c) <= 0.0 {
                    continue;
                }
                let blocked = idx.iter().any(|&j| {
                    j != ia && j != ib && j != ic && {
                        let p = v[j];
                        orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0
                    }
                });
                if !blocked {
                    tris.push([ia, ib, ic]);
                    idx.remove(k);
                    clipped = true;
                    break;
                }
            }
            if !clipped {
                // Only reachable through rounding on nearly collinear vertices: clip the
                // flattest corner so the loop ends. The triangle has (near) zero area.
                let k = (0..m)
                    .min_by(|&x, &y| {
                        let o = |k: usize| orient(v[idx[(k + m - 1) % m]], v[idx[k]], v[idx[(k + 1) % m]]).abs();
                        o(x).total_cmp(&o(y))
                    })
                    .unwrap_or(0);
                tris.push([idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]]);
                idx.remove(k);
            }
        }
        tris.push([idx[0], idx[1], idx[2]]);
        tris
    }
}

/// Two non-adjacent edges `(i, j)`, `i < j`, that intersect, if any (edge `i` joins vertex
/// `i` and `i + 1`); the pair with the smallest `i`, then `j`.
///
/// Sweep over x: edges sorted by their left end, each tested only against the edges whose
/// x-interval overlaps its own (an active list, pruned as the sweep passes their right
/// end). `O(n log n + k)` for `k` overlapping pairs, which is small for polygons whose
/// edges are short compared with their extent; the exact test per pair is unchanged.
fn first_crossing(pts: &[DVec2]) -> Option<(usize, usize)> {
    let n = pts.len();
    let span = |e: usize| {
        let (a, b) = (pts[e], pts[(e + 1) % n]);
        (a.x.min(b.x), a.x.max(b.x))
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| span(a).0.total_cmp(&span(b).0));
    let mut active: Vec<usize> = Vec::new();
    let mut best: Option<(usize, usize)> = None;
    for &e in &order {
        let (lo, _) = span(e);
        active.retain(|&f| lo <= span(f).1);
        for &f in &active {
            let (i, j) = (e.min(f), e.max(f));
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if !adjacent
                && best.is_none_or(|b| (i, j) < b)
                && segments_intersect(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
            {
                best = Some((i, j));
            }
        }
        active.push(e);
    }
    best
}

/// Maps stored (possibly reversed) edge indices back to the caller's numbering.
fn original_edges(i: usize, j: usize, n: usize, reversed: bool) -> (usize, usize) {
    if !reversed {
        return (i.min(j), i.max(j));
    }
    // Stored vertex k is original vertex n-1-k; stored edge k (k → k+1) is original edge n-2-k (mod n).
    let map = |k: usize| (2 * n - 2 - k) % n;
    let (a, b) = (map(i), map(j));
    (a.min(b), a.max(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bow_tie_and_degenerate() {
        let bow = Polygon::new(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 1.0]]);
        assert!(matches!(bow, Err(GeometryError::SelfIntersectingPolygon { edge_a: 0, edge_b: 2, .. })), "{bow:?}");
        let line = Polygon::new(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]);
        assert!(matches!(line, Err(GeometryError::DegeneratePolygon { .. })));
        let two = Polygon::new(&[[0.0, 0.0], [1.0, 1.0]]);
        assert!(matches!(two, Err(GeometryError::DegeneratePolygon { .. })));
        let nan = Polygon::new(&[[0.0, 0.0], [f64::NAN, 1.0], [1.0, 0.0]]);
        assert!(matches!(nan, Err(GeometryError::NonFinite { .. })));
        let spike = Polygon::new(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
        assert!(matches!(spike, Err(GeometryError::SelfIntersectingPolygon { .. })), "{spike:?}");
    }

    /// The sweep finds exactly the pairs the quadratic scan found, first pair first.
    #[test]
    fn sweep_matches_the_quadratic_scan() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % 1000) as f64 / 100.0
        };
        for _ in 0..300 {
            let n = 4 + (rnd() as usize) % 9;
            let pts: Vec<DVec2> = (0..n).map(|_| DVec2::new(rnd(), rnd())).collect();
            let mut quadratic = None;
            'scan: for i in 0..n {
                for j in i + 2..n {
                    if !(i == 0 && j == n - 1) && segments_intersect(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])
                    {
                        quadratic = Some((i, j));
                        break 'scan;
                    }
                }
            }
            assert_eq!(first_crossing(&pts), quadratic, "{pts:?}");
        }
    }

    #[test]
    fn many_vertices_validate_fast_and_too_many_are_refused() {
        // A 4096-gon (the limit) validates through the sweep; a 100 000-gon is refused
        // before any work (issue 17: validation looked quadratic).
        let circle = |k: usize| -> Vec<[f64; 2]> {
            (0..k).map(|j| (std::f64::consts::TAU * j as f64 / k as f64).sin_cos()).map(|(s, c)| [c, s]).collect()
        };
        let p = Polygon::new(&circle(crate::world2::MAX_POLYGON_VERTICES)).unwrap();
        assert!(p.is_convex());
        let e = Polygon::new(&circle(100_000)).unwrap_err();
        assert_eq!(e.to_string(), "obstacle 0 (polygon) vertex count is 100000, beyond the limit of 4096");
    }

    #[test]
    fn triangulation_covers_the_area() {
        let comb = Polygon::new(&[
            [0.0, 0.0],
            [5.0, 0.0],
            [5.0, 3.0],
            [4.0, 3.0],
            [4.0, 1.0],
            [3.0, 1.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ])
        .unwrap();
        let tris = comb.triangulate();
        assert_eq!(tris.len(), 10);
        let v = &comb.vertices;
        let sum: f64 = tris.iter().map(|t| orient(v[t[0]], v[t[1]], v[t[2]]) / 2.0).sum();
        assert!((sum - comb.area()).abs() < 1e-12);
        assert!(tris.iter().all(|t| orient(v[t[0]], v[t[1]], v[t[2]]) > 0.0));
    }
}
