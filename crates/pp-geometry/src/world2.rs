//! [`World2`]: a planar world of obstacles inside bounds, queried for a disc robot.
//!
//! Collision rule (issue 4): a disc robot of radius `r ≥ 0` centred at `p` collides when its
//! distance to some obstacle is **at most** `r` (touching collides), or when `p` lies outside
//! the bounds (the bounds limit the robot's centre; obstacles may overlap each other and stick
//! out of the bounds).
//!
//! A straight move from `a` to `b` sweeps a capsule (for `r = 0` a segment); it is valid when
//! the distance from the segment `a`–`b` to every obstacle is greater than `r`.
//!
//! # Tolerance
//! The narrow phase is closed-form f64 math of this crate (point–segment, segment–segment,
//! segment–box as a piecewise quadratic, point in polygon), not GJK, so the computed distance
//! differs from the true one by rounding only: a few ulps of the coordinates, about 1e-13 at
//! coordinates around 100. A query whose true distance is within that of `r` may go either way;
//! inflate `r` by a margin if you need a guaranteed gap.
//!
//! # Broad phase
//! A parry [`Bvh`] over the obstacles' bounding boxes. A node is entered only when the segment
//! meets its box grown by `r` (a slab test, conservative: it contains every point within `r`
//! of the box), so long diagonal segments do not visit every obstacle whose box overlaps the
//! segment's box; the exact narrow phase of each obstacle decides.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec2;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Pose;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode, TraversalAction};
use parry2d_f64::shape::SharedShape;

use crate::error::{GeometryError, coordinate};

/// Largest magnitude of any coordinate or radius of a world (bounds, obstacles), in world
/// units: spans, squared distances and BVH boxes then stay finite, and a world's numbers
/// keep at least 1e-4 absolute precision. Larger values are input errors
/// ([`GeometryError::OutOfRange`]).
pub const MAX_COORDINATE: f64 = 1e12;

/// Most vertices a polygon obstacle may have. Every collision query visits a polygon's
/// edges, triangulating a concave one (visibility graphs) is quadratic, so a 100 000-vertex
/// polygon from a file would make planning crawl; it is refused before any of that.
pub const MAX_POLYGON_VERTICES: usize = 4096;
use crate::polygon::Polygon;
use crate::primitives::{
    GrownBoxProbe, boxes_overlap, point_box_distance, point_segment_distance, segment_box_distance,
    segment_meets_grown_box,
};

/// One obstacle of a [`World2`]. Interiors are solid.
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle2 {
    /// Axis-aligned rectangle `[min, max]` (`min ≤ max` per axis; zero width makes a wall segment).
    Rect {
        /// Lower-left corner.
        min: [f64; 2],
        /// Upper-right corner.
        max: [f64; 2],
    },
    /// Disc.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius, `≥ 0`.
        radius: f64,
    },
    /// Simple polygon, convex or concave.
    Polygon(Polygon),
}

impl Obstacle2 {
    /// Bounding box `[xmin, ymin, xmax, ymax]`.
    pub fn aabb(&self) -> [f64; 4] {
        match self {
            Obstacle2::Rect { min, max } => [min[0], min[1], max[0], max[1]],
            Obstacle2::Circle { center, radius } => {
                [center[0] - radius, center[1] - radius, center[0] + radius, center[1] + radius]
            }
            Obstacle2::Polygon(p) => [p.min.x, p.min.y, p.max.x, p.max.y],
        }
    }

    /// [`Obstacle2::segment_within`], a rectangle by its 2D closed-form distance (callers
    /// test the bounding boxes first).
    #[inline]
    fn capsule_touches(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        match self {
            Obstacle2::Rect { min, max } => crate::capsule_clearance::segment_rect_distance(a, b, *min, *max) <= r,
            _ => self.segment_within(a, b, r),
        }
    }

    /// Distance from `p` to the solid obstacle (0 inside or on the boundary).
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::Obstacle2;
    /// let c = Obstacle2::Circle { center: [0.0, 0.0], radius: 1.0 };
    /// assert!((c.distance([3.0, 4.0]) - 4.0).abs() < 1e-12);
    /// assert_eq!(c.distance([0.5, 0.0]), 0.0);
    /// ```
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        match self {
            Obstacle2::Rect { min, max } => point_box_distance(p, *min, *max),
            Obstacle2::Circle { center, radius } => {
                (DVec2::from_array(p).distance(DVec2::from_array(*center)) - radius).max(0.0)
            }
            Obstacle2::Polygon(poly) => poly.distance_to_point(DVec2::from_array(p)),
        }
    }

    /// Whether the closed segment `a`–`b` comes within distance `r` of the obstacle
    /// (i.e. the capsule of radius `r` around it touches or overlaps the obstacle).
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::Obstacle2;
    /// let r = Obstacle2::Rect { min: [0.0, 0.0], max: [1.0, 1.0] };
    /// assert!(r.segment_within([-1.0, 1.5], [2.0, 1.5], 0.5)); // touches the top at distance 0.5
    /// assert!(!r.segment_within([-1.0, 1.5], [2.0, 1.5], 0.499));
    /// ```
    pub fn segment_within(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        match self {
            Obstacle2::Rect { min, max } => segment_box_distance(a, b, *min, *max) <= r,
            Obstacle2::Circle { center, radius } => point_segment_distance(*center, a, b) <= radius + r,
            Obstacle2::Polygon(poly) => poly.segment_within(DVec2::from_array(a), DVec2::from_array(b), r),
        }
    }

    /// Signed distance (negative inside: minus the depth to the nearest boundary point), the
    /// nearest boundary point and the unit outward normal there.
    fn signed_clearance(&self, p: DVec2) -> (f64, DVec2, DVec2) {
        match self {
            Obstacle2::Rect { min, max } => {
                let (lo, hi) = (DVec2::from_array(*min), DVec2::from_array(*max));
                let q = p.clamp(lo, hi);
                let d = p.distance(q);
                if d > 0.0 {
                    return (d, q, (p - q) / d);
                }
                // Inside or on the boundary: nearest face.
                let faces = [
                    (p.x - lo.x, DVec2::new(lo.x, p.y), DVec2::NEG_X),
                    (hi.x - p.x, DVec2::new(hi.x, p.y), DVec2::X),
                    (p.y - lo.y, DVec2::new(p.x, lo.y), DVec2::NEG_Y),
                    (hi.y - p.y, DVec2::new(p.x, hi.y), DVec2::Y),
                ];
                let best = faces.iter().min_by(|x, y| x.0.total_cmp(&y.0)).copied().unwrap_or(faces[0]);
                (-best.0, best.1, best.2)
            }
            Obstacle2::Circle { center, radius } => {
                let c = DVec2::from_array(*center);
                let v = p - c;
                let len = v.length();
                let n = if len > 0.0 { v / len } else { DVec2::X };
                (len - radius, c + n * *radius, n)
            }
            Obstacle2::Polygon(poly) => {
                let (d, q, edge) = poly.boundary_nearest(p);
                let inside = poly.contains(p.to_array());
                let n = if d > 0.0 {
                    if inside { (q - p) / d } else { (p - q) / d }
                } else {
                    let (a, b) = poly.edges().nth(edge).unwrap_or((q, q + DVec2::Y));
                    let e = (b - a).normalize_or_zero();
                    DVec2::new(e.y, -e.x)
                };
                (if inside { -d } else { d }, q, n)
            }
        }
    }

    /// The obstacle as a parry shape and its pose (rect → cuboid, circle → ball, convex polygon
    /// → convex polygon, concave polygon → triangle mesh of an ear-clipping triangulation).
    ///
    /// # Examples
    /// ```
    /// use parry2d_f64::query::PointQuery;
    /// use pp_geometry::Obstacle2;
    /// let (pose, shape) = Obstacle2::Rect { min: [0.0, 0.0], max: [2.0, 1.0] }.to_parry();
    /// assert!((shape.distance_to_point(&pose, glam::DVec2::new(4.0, 0.5), true) - 2.0).abs() < 1e-12);
    /// ```
    pub fn to_parry(&self) -> (Pose, SharedShape) {
        match self {
            Obstacle2::Rect { min, max } => (
                Pose::translation(0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])),
                SharedShape::cuboid(0.5 * (max[0] - min[0]), 0.5 * (max[1] - min[1])),
            ),
            Obstacle2::Circle { center, radius } => {
                (Pose::translation(center[0], center[1]), SharedShape::ball(*radius))
            }
            Obstacle2::Polygon(poly) => {
                let convex = if poly.convex { SharedShape::convex_polyline(poly.vertices.clone()) } else { None };
                let shape = convex.unwrap_or_else(|| {
                    let tris: Vec<[u32; 3]> =
                        poly.triangulate().iter().map(|t| [t[0] as u32, t[1] as u32, t[2] as u32]).collect();
                    // Cannot fail: a validated simple polygon triangulates into >= 1 triangle.
                    SharedShape::trimesh(poly.vertices.clone(), tris).expect("valid triangulation")
                });
                (Pose::identity(), shape)
            }
        }
    }
}

/// What [`World2::clearance`] returns: the nearest obstacle and the way out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Distance from the point to the nearest obstacle, `0` inside an obstacle,
    /// `f64::INFINITY` in a world without obstacles.
    pub distance: f64,
    /// Signed distance: negative inside an obstacle (minus the depth to that obstacle's
    /// nearest boundary point), otherwise equal to `distance`.
    pub signed_distance: f64,
    /// The nearest obstacle boundary point (the query point itself when there is no obstacle).
    pub point: [f64; 2],
    /// Unit vector along which moving the point increases its clearance: the obstacle's outward
    /// normal at `point` (outside, it equals `(p - point) / distance`; the direction *to* the
    /// obstacle is its negation). `[0, 0]` when there is no obstacle.
    pub normal: [f64; 2],
    /// Index of the nearest obstacle in [`World2::obstacles`], `None` without obstacles.
    pub obstacle: Option<usize>,
}

/// Builder for [`World2`]; validation happens in [`World2Builder::build`].
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0])
///     .rect([4.0, 0.0], [5.0, 8.0])
///     .circle([8.0, 8.0], 1.0)
///     .polygon(&[[1.0, 6.0], [3.0, 6.0], [2.0, 9.0]])
///     .build()
///     .unwrap();
/// assert_eq!(world.obstacles().len(), 3);
/// assert!(world.point_valid([2.0, 2.0], 0.5));
/// assert!(!world.segment_valid([2.0, 2.0], [7.0, 2.0], 0.5)); // through the wall
/// assert!(world.segment_valid([2.0, 9.5], [7.0, 9.5], 0.2)); // over it
/// ```
#[derive(Debug, Clone)]
pub struct World2Builder {
    bounds: [f64; 4],
    items: Vec<RawObstacle>,
}

#[derive(Debug, Clone)]
enum RawObstacle {
    Rect([f64; 2], [f64; 2]),
    Circle([f64; 2], f64),
    Polygon(Vec<[f64; 2]>),
    Ready(Obstacle2),
}

impl World2Builder {
    /// Adds an axis-aligned rectangle with corners `min` and `max`.
    pub fn rect(mut self, min: [f64; 2], max: [f64; 2]) -> Self {
        self.items.push(RawObstacle::Rect(min, max));
        self
    }

    /// Adds a disc.
    pub fn circle(mut self, center: [f64; 2], radius: f64) -> Self {
        self.items.push(RawObstacle::Circle(center, radius));
        self
    }

    /// Adds a simple polygon (convex or concave, either orientation).
    pub fn polygon(mut self, vertices: &[[f64; 2]]) -> Self {
        self.items.push(RawObstacle::Polygon(vertices.to_vec()));
        self
    }

    /// Adds an obstacle value (validated again in `build`).
    pub fn obstacle(mut self, obstacle: Obstacle2) -> Self {
        self.items.push(RawObstacle::Ready(obstacle));
        self
    }

    /// Validates everything and builds the world with its broad phase.
    ///
    /// # Errors
    /// [`GeometryError::NonFinite`] (NaN or infinite number), [`GeometryError::OutOfRange`]
    /// (a coordinate or radius beyond [`MAX_COORDINATE`], a polygon with more than
    /// [`MAX_POLYGON_VERTICES`] vertices), [`GeometryError::EmptyBounds`],
    /// [`GeometryError::InvertedBox`], [`GeometryError::NegativeRadius`],
    /// [`GeometryError::DegeneratePolygon`], [`GeometryError::SelfIntersectingPolygon`].
    ///
    /// ```
    /// use pp_geometry::{GeometryError, World2};
    /// // The span 2e308 of these bounds overflows f64: refused, not accepted and then useless.
    /// let e = World2::builder([-1e308, 0.0, 1e308, 1.0]).build().unwrap_err();
    /// assert!(matches!(e, GeometryError::OutOfRange { .. }), "{e}");
    /// assert_eq!(e.to_string(), "bounds[0] is -1e308, beyond the limit of 1000000000000");
    /// ```
    pub fn build(self) -> Result<World2, GeometryError> {
        let b = self.bounds;
        for (k, v) in b.iter().enumerate() {
            coordinate(|| format!("bounds[{k}]"), *v)?;
        }
        if b[0] >= b[2] || b[1] >= b[3] {
            return Err(GeometryError::EmptyBounds { bounds: b.to_vec() });
        }
        let mut obstacles = Vec::with_capacity(self.items.len());
        for (index, item) in self.items.into_iter().enumerate() {
            let item = match item {
                RawObstacle::Ready(Obstacle2::Rect { min, max }) => RawObstacle::Rect(min, max),
                RawObstacle::Ready(Obstacle2::Circle { center, radius }) => RawObstacle::Circle(center, radius),
                RawObstacle::Ready(Obstacle2::Polygon(p)) => RawObstacle::Polygon(p.vertices()),
                other => other,
            };
            obstacles.push(match item {
                RawObstacle::Rect(min, max) => {
                    for k in 0..2 {
                        coordinate(|| format!("obstacle {index} (rect) min[{k}]"), min[k])?;
                        coordinate(|| format!("obstacle {index} (rect) max[{k}]"), max[k])?;
                    }
                    if min[0] > max[0] || min[1] > max[1] {
                        return Err(GeometryError::InvertedBox { index, min: min.to_vec(), max: max.to_vec() });
                    }
                    Obstacle2::Rect { min, max }
                }
                RawObstacle::Circle(center, radius) => {
                    coordinate(|| format!("obstacle {index} (circle) center x"), center[0])?;
                    coordinate(|| format!("obstacle {index} (circle) center y"), center[1])?;
                    coordinate(|| format!("obstacle {index} (circle) radius"), radius)?;
                    if radius < 0.0 {
                        return Err(GeometryError::NegativeRadius {
                            what: format!("obstacle {index} (circle)"),
                            value: radius,
                        });
                    }
                    Obstacle2::Circle { center, radius }
                }
                RawObstacle::Polygon(v) => Obstacle2::Polygon(Polygon::with_index(&v, index)?),
                RawObstacle::Ready(_) => unreachable!("converted above"),
            });
        }
        Ok(World2::from_validated(b, obstacles))
    }
}

/// A planar world: bounds `[xmin, ymin, xmax, ymax]` for the robot's centre plus obstacles,
/// with a BVH broad phase. Queries are for a disc robot of radius `r ≥ 0`; see the
/// [module docs](self) for the collision rule and tolerance.
///
/// Every [`World2::point_valid`] and [`World2::segment_valid`] call adds one to a counter
/// readable with [`World2::collision_checks`] (relaxed atomic, so a world can be shared
/// between threads).
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 1.0).build().unwrap();
/// assert!(world.point_valid([5.0, 7.0], 0.9));
/// assert!(!world.point_valid([5.0, 7.0], 1.0)); // touching collides
/// assert!(!world.point_valid([10.5, 5.0], 0.0)); // centre outside the bounds
/// let c = world.clearance([5.0, 8.0]);
/// assert!((c.distance - 2.0).abs() < 1e-12);
/// assert_eq!(c.normal, [0.0, 1.0]);
/// assert_eq!(world.collision_checks(), 3);
/// ```
#[derive(Debug)]
pub struct World2 {
    bounds: [f64; 4],
    obstacles: Vec<Obstacle2>,
    /// `obstacles[i].aabb()`, kept for the linear scans of small worlds.
    pub(crate) boxes: Vec<[f64; 4]>,
    /// Read by the capsule clearance query (`capsule_clearance.rs`).
    pub(crate) bvh: Bvh,
    checks: AtomicU64,
    /// Unique per built world (clones share it): keys the certified arm check's pose cache.
    pub(crate) id: u64,
}

impl Clone for World2 {
    fn clone(&self) -> Self {
        World2 {
            bounds: self.bounds,
            obstacles: self.obstacles.clone(),
            boxes: self.boxes.clone(),
            bvh: self.bvh.clone(),
            checks: AtomicU64::new(self.checks.load(Ordering::Relaxed)),
            id: self.id,
        }
    }
}

impl World2 {
    /// Starts a builder with the given bounds `[xmin, ymin, xmax, ymax]`.
    pub fn builder(bounds: [f64; 4]) -> World2Builder {
        World2Builder { bounds, items: Vec::new() }
    }

    /// Builds a world from obstacle values (validated as by [`World2Builder::build`]).
    ///
    /// # Errors
    /// As [`World2Builder::build`].
    pub fn new(bounds: [f64; 4], obstacles: Vec<Obstacle2>) -> Result<World2, GeometryError> {
        obstacles.into_iter().fold(World2::builder(bounds), World2Builder::obstacle).build()
    }

    fn from_validated(bounds: [f64; 4], obstacles: Vec<Obstacle2>) -> World2 {
        let aabbs: Vec<Aabb> = obstacles
            .iter()
            .map(|o| {
                let b = o.aabb();
                Aabb::new(DVec2::new(b[0], b[1]), DVec2::new(b[2], b[3]))
            })
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs);
        let boxes = obstacles.iter().map(Obstacle2::aabb).collect();
        World2 {
            bounds,
            obstacles,
            boxes,
            bvh,
            checks: AtomicU64::new(0),
            id: crate::certified_motion::next_world_id(),
        }
    }

    /// The bounds `[xmin, ymin, xmax, ymax]` of the robot's centre.
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// The obstacles in insertion order.
    pub fn obstacles(&self) -> &[Obstacle2] {
        &self.obstacles
    }

    /// Whether `p` lies in the closed bounds (NaN is outside).
    pub fn in_bounds(&self, p: [f64; 2]) -> bool {
        let b = self.bounds;
        p[0] >= b[0] && p[0] <= b[2] && p[1] >= b[1] && p[1] <= b[3]
    }

    /// Number of `point_valid` + `segment_valid` calls since creation or the last reset.
    pub fn collision_checks(&self) -> u64 {
        self.checks.load(Ordering::Relaxed)
    }

    /// Sets the collision-check counter back to zero.
    pub fn reset_collision_checks(&self) {
        self.checks.store(0, Ordering::Relaxed);
    }

    /// Whether a disc of radius `r` centred at `p` is collision-free: `p` in bounds and the
    /// distance to every obstacle `> r`. A negative or NaN `r`, or a NaN `p`, is never valid.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::World2;
    /// let w = World2::builder([0.0, 0.0, 4.0, 4.0]).rect([1.0, 1.0], [2.0, 2.0]).build().unwrap();
    /// assert!(w.point_valid([3.0, 1.5], 0.99));
    /// assert!(!w.point_valid([3.0, 1.5], 1.0));
    /// assert!(!w.point_valid([1.5, 1.5], 0.0));
    /// ```
    pub fn point_valid(&self, p: [f64; 2], r: f64) -> bool {
        self.checks.fetch_add(1, Ordering::Relaxed);
        if !valid_radius(r) || !self.in_bounds(p) {
            return false;
        }
        !self.any_obstacle(|lo, hi| point_box_distance(p, lo, hi) <= r, |o| o.distance(p) <= r)
    }

    /// Whether a disc of radius `r` moving in a straight line from `a` to `b` stays
    /// collision-free: both ends in bounds (the bounds are convex, so the whole segment is) and
    /// the segment's distance to every obstacle `> r` (the swept capsule misses every obstacle).
    /// Exact up to rounding (see the module docs); no sampling.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::World2;
    /// let w = World2::builder([0.0, 0.0, 10.0, 10.0]).circle([5.0, 5.0], 1.0).build().unwrap();
    /// assert!(w.segment_valid([0.0, 6.5], [10.0, 6.5], 0.49));
    /// assert!(!w.segment_valid([0.0, 6.5], [10.0, 6.5], 0.5)); // the capsule touches the disc
    /// ```
    pub fn segment_valid(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        self.checks.fetch_add(1, Ordering::Relaxed);
        if !valid_radius(r) || !self.in_bounds(a) || !self.in_bounds(b) {
            return false;
        }
        let hit = |o: &Obstacle2| o.segment_within(a, b, r);
        if self.obstacles.len() <= crate::capsule_clearance::LINEAR_SCAN_MAX {
            // A few boxes, most refused by `boxes_overlap`: no probe set up for them.
            return !self.any_obstacle(
                |lo, hi| boxes_overlap(a, b, lo, hi, r) && segment_meets_grown_box(a, b, lo, hi, r),
                hit,
            );
        }
        // The tree's nodes: the segment's part of the grown-box test once per query.
        let probe = GrownBoxProbe::new(a, b, r);
        !self.any_obstacle(|lo, hi| boxes_overlap(a, b, lo, hi, r) && probe.meets(lo, hi), hit)
    }

    /// Like [`World2::segment_valid`] but ignoring the bounds: whether the capsule of radius `r`
    /// around `a`–`b` misses every obstacle. Used for arm links, which the bounds (a limit on a
    /// disc robot's centre) do not constrain. Counts as one collision check.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::World2;
    /// let w = World2::builder([0.0, 0.0, 1.0, 1.0]).circle([5.0, 0.0], 1.0).build().unwrap();
    /// assert!(w.segment_obstacle_free([0.0, 3.0], [10.0, 3.0], 1.9)); // far outside the bounds
    /// assert!(!w.segment_obstacle_free([0.0, 3.0], [10.0, 3.0], 2.0));
    /// ```
    pub fn segment_obstacle_free(&self, a: [f64; 2], b: [f64; 2], r: f64) -> bool {
        self.checks.fetch_add(1, Ordering::Relaxed);
        if !valid_radius(r) || !a.iter().chain(&b).all(|v| v.is_finite()) {
            return false;
        }
        if self.obstacles.len() <= crate::capsule_clearance::LINEAR_SCAN_MAX {
            // A few obstacles (an arm's pose checks): the segment's box grown by `r` against
            // each obstacle's box (outside it on an axis, the segment is farther than `r`),
            // then one exact test per kind, without computing a rectangle's distance twice
            // (once for its box, once for itself, as the tree's node and leaf tests would).
            let (x0, x1) = (a[0].min(b[0]) - r, a[0].max(b[0]) + r);
            let (y0, y1) = (a[1].min(b[1]) - r, a[1].max(b[1]) + r);
            return !self
                .obstacles
                .iter()
                .zip(&self.boxes)
                .any(|(o, q)| x0 <= q[2] && x1 >= q[0] && y0 <= q[3] && y1 >= q[1] && o.capsule_touches(a, b, r));
        }
        let probe = GrownBoxProbe::new(a, b, r);
        !self
            .any_obstacle(|lo, hi| boxes_overlap(a, b, lo, hi, r) && probe.meets(lo, hi), |o| o.segment_within(a, b, r))
    }

    /// Distance from the segment `a`–`b` to the nearest obstacle (0 if it touches one,
    /// `f64::INFINITY` without obstacles). Ignores the bounds. Brute force over obstacles;
    /// meant for reporting path clearance, not for inner loops.
    pub fn segment_clearance(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        let (pa, pb) = (DVec2::from_array(a), DVec2::from_array(b));
        self.obstacles
            .iter()
            .map(|o| match o {
                Obstacle2::Rect { min, max } => segment_box_distance(a, b, *min, *max),
                Obstacle2::Circle { center, radius } => (point_segment_distance(*center, a, b) - radius).max(0.0),
                Obstacle2::Polygon(poly) => {
                    if poly.segment_within(pa, pb, 0.0) {
                        0.0
                    } else {
                        poly.edges()
                            .map(|(p, q)| crate::primitives::segment_segment_distance(pa, pb, p, q))
                            .fold(f64::INFINITY, f64::min)
                    }
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance to the nearest obstacle, its nearest point and the outward normal there.
    /// Ignores the bounds (they limit the centre, they are not obstacles).
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::World2;
    /// let w = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([2.0, 2.0], [4.0, 4.0]).build().unwrap();
    /// let c = w.clearance([7.0, 3.0]);
    /// assert_eq!((c.distance, c.point, c.normal, c.obstacle), (3.0, [4.0, 3.0], [1.0, 0.0], Some(0)));
    /// let inside = w.clearance([2.5, 3.0]);
    /// assert_eq!((inside.distance, inside.signed_distance, inside.normal), (0.0, -0.5, [-1.0, 0.0]));
    /// ```
    pub fn clearance(&self, p: [f64; 2]) -> Clearance {
        let q = DVec2::from_array(p);
        let best = self.bvh.find_best(
            f64::MAX,
            |node: &BvhNode, _best: f64| {
                let d = point_box_distance(p, node.mins().to_array(), node.maxs().to_array());
                if d > 0.0 { d } else { -(node.maxs() - node.mins()).length() }
            },
            |leaf: u32, _best: f64| {
                let (sd, point, normal) = self.obstacles[leaf as usize].signed_clearance(q);
                Some((sd, (point, normal)))
            },
        );
        match best {
            Some((leaf, (sd, (point, normal)))) => Clearance {
                distance: sd.max(0.0),
                signed_distance: sd,
                point: point.to_array(),
                normal: normal.to_array(),
                obstacle: Some(leaf as usize),
            },
            None => Clearance {
                distance: f64::INFINITY,
                signed_distance: f64::INFINITY,
                point: p,
                normal: [0.0, 0.0],
                obstacle: None,
            },
        }
    }

    /// Broad phase + narrow phase: whether some obstacle satisfies `hit`, visiting only BVH
    /// nodes whose box passes `enter`.
    ///
    /// A world of at most `LINEAR_SCAN_MAX` obstacles is scanned in order instead: each
    /// obstacle's own box takes the place of its leaf's, so the verdict is the same, without
    /// the tree walk (the arm's pose checks in a four-rectangle world spent most of their
    /// time there).
    fn any_obstacle(&self, enter: impl Fn([f64; 2], [f64; 2]) -> bool, hit: impl Fn(&Obstacle2) -> bool) -> bool {
        if self.obstacles.len() <= crate::capsule_clearance::LINEAR_SCAN_MAX {
            return self.obstacles.iter().zip(&self.boxes).any(|(o, b)| enter([b[0], b[1]], [b[2], b[3]]) && hit(o));
        }
        let mut found = false;
        self.bvh.traverse(|node: &BvhNode| {
            if !enter(node.mins().to_array(), node.maxs().to_array()) {
                return TraversalAction::Prune;
            }
            if let Some(leaf) = node.leaf_data()
                && hit(&self.obstacles[leaf as usize])
            {
                found = true;
                return TraversalAction::EarlyExit;
            }
            TraversalAction::Continue
        });
        found
    }
}

/// A robot radius is usable when it is a non-negative number (NaN is not).
#[inline]
pub(crate) fn valid_radius(r: f64) -> bool {
    r >= 0.0
}
