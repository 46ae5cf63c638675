//! [`World3`]: axis-aligned boxes and spheres inside 3D bounds, queried for a sphere robot.
//!
//! Same rules as [`crate::World2`]: a sphere robot of radius `r ≥ 0` at `p` collides when its
//! distance to an obstacle is at most `r` or when `p` leaves the bounds; a straight move sweeps
//! a capsule and is valid when the segment's distance to every obstacle exceeds `r`. The narrow
//! phase is closed form (segment–box distance as a piecewise quadratic, segment–point distance
//! for spheres), exact up to rounding; the broad phase is a parry3d [`Bvh`].

use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode, TraversalAction};

use crate::error::{GeometryError, coordinate};
use crate::primitives::{
    boxes_overlap, point_box_distance, point_segment_distance, segment_box_distance, segment_meets_grown_box,
};
use crate::world2::valid_radius;

/// One obstacle of a [`World3`]. Interiors are solid.
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle3 {
    /// Axis-aligned box `[min, max]`.
    Box {
        /// Minimum corner.
        min: [f64; 3],
        /// Maximum corner.
        max: [f64; 3],
    },
    /// Ball.
    Sphere {
        /// Centre.
        center: [f64; 3],
        /// Radius, `≥ 0`.
        radius: f64,
    },
}

impl Obstacle3 {
    /// Bounding box `[xmin, ymin, zmin, xmax, ymax, zmax]`.
    pub fn aabb(&self) -> [f64; 6] {
        match self {
            Obstacle3::Box { min, max } => [min[0], min[1], min[2], max[0], max[1], max[2]],
            Obstacle3::Sphere { center: c, radius: r } => [c[0] - r, c[1] - r, c[2] - r, c[0] + r, c[1] + r, c[2] + r],
        }
    }

    /// Distance from `p` to the solid obstacle (0 inside).
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::Obstacle3;
    /// let b = Obstacle3::Box { min: [0.0; 3], max: [1.0; 3] };
    /// assert!((b.distance([2.0, 2.0, 0.5]) - 2f64.sqrt()).abs() < 1e-12);
    /// ```
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        match self {
            Obstacle3::Box { min, max } => point_box_distance(p, *min, *max),
            Obstacle3::Sphere { center, radius } => {
                (DVec3::from_array(p).distance(DVec3::from_array(*center)) - radius).max(0.0)
            }
        }
    }

    /// Whether the segment `a`–`b` comes within distance `r` of the obstacle.
    pub fn segment_within(&self, a: [f64; 3], b: [f64; 3], r: f64) -> bool {
        match self {
            Obstacle3::Box { min, max } => segment_box_distance(a, b, *min, *max) <= r,
            Obstacle3::Sphere { center, radius } => point_segment_distance(*center, a, b) <= radius + r,
        }
    }

    fn signed_clearance(&self, p: DVec3) -> (f64, DVec3, DVec3) {
        match self {
            Obstacle3::Box { min, max } => {
                let (lo, hi) = (DVec3::from_array(*min), DVec3::from_array(*max));
                let q = p.clamp(lo, hi);
                let d = p.distance(q);
                if d > 0.0 {
                    return (d, q, (p - q) / d);
                }
                let mut best = (f64::INFINITY, q, DVec3::X);
                for axis in 0..3 {
                    for (depth, bound, sign) in
                        [(p[axis] - lo[axis], lo[axis], -1.0), (hi[axis] - p[axis], hi[axis], 1.0)]
                    {
                        if depth < best.0 {
                            let mut point = p;
                            point[axis] = bound;
                            let mut n = DVec3::ZERO;
                            n[axis] = sign;
                            best = (depth, point, n);
                        }
                    }
                }
                (-best.0, best.1, best.2)
            }
            Obstacle3::Sphere { center, radius } => {
                let c = DVec3::from_array(*center);
                let v = p - c;
                let len = v.length();
                let n = if len > 0.0 { v / len } else { DVec3::X };
                (len - radius, c + n * *radius, n)
            }
        }
    }
}

/// Nearest obstacle of a point in a [`World3`]; fields as in [`crate::Clearance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance3 {
    /// Distance to the nearest obstacle (0 inside, `f64::INFINITY` without obstacles).
    pub distance: f64,
    /// Negative inside an obstacle (minus the depth), otherwise `distance`.
    pub signed_distance: f64,
    /// Nearest obstacle boundary point (the query point when there is no obstacle).
    pub point: [f64; 3],
    /// Unit outward normal at `point` (the direction that increases clearance); zero without obstacles.
    pub normal: [f64; 3],
    /// Index of the nearest obstacle.
    pub obstacle: Option<usize>,
}

/// Builder for [`World3`].
///
/// # Examples
/// ```
/// use pp_geometry::World3;
/// // A wall at x in [4, 5] with a hole around (y, z) = (5, 5).
/// let w = World3::builder([0.0, 0.0, 0.0, 10.0, 10.0, 10.0])
///     .cuboid([4.0, 0.0, 0.0], [5.0, 10.0, 4.0])
///     .cuboid([4.0, 0.0, 6.0], [5.0, 10.0, 10.0])
///     .cuboid([4.0, 0.0, 4.0], [5.0, 4.0, 6.0])
///     .cuboid([4.0, 6.0, 4.0], [5.0, 10.0, 6.0])
///     .sphere([8.0, 8.0, 8.0], 1.0)
///     .build()
///     .unwrap();
/// assert!(w.segment_valid([1.0, 5.0, 5.0], [9.0, 5.0, 5.0], 0.9)); // through the hole
/// assert!(!w.segment_valid([1.0, 5.0, 5.0], [9.0, 5.0, 5.0], 1.0)); // touches its rim
/// assert!(!w.segment_valid([1.0, 2.0, 2.0], [9.0, 2.0, 2.0], 0.0));
/// ```
#[derive(Debug, Clone)]
pub struct World3Builder {
    bounds: [f64; 6],
    items: Vec<Obstacle3>,
}

impl World3Builder {
    /// Adds an axis-aligned box.
    pub fn cuboid(mut self, min: [f64; 3], max: [f64; 3]) -> Self {
        self.items.push(Obstacle3::Box { min, max });
        self
    }

    /// Adds a sphere.
    pub fn sphere(mut self, center: [f64; 3], radius: f64) -> Self {
        self.items.push(Obstacle3::Sphere { center, radius });
        self
    }

    /// Adds an obstacle value.
    pub fn obstacle(mut self, obstacle: Obstacle3) -> Self {
        self.items.push(obstacle);
        self
    }

    /// Validates and builds.
    ///
    /// # Errors
    /// [`GeometryError::NonFinite`], [`GeometryError::EmptyBounds`],
    /// [`GeometryError::InvertedBox`], [`GeometryError::NegativeRadius`].
    pub fn build(self) -> Result<World3, GeometryError> {
        let b = self.bounds;
        for (k, v) in b.iter().enumerate() {
            coordinate(|| format!("bounds[{k}]"), *v)?;
        }
        if (0..3).any(|k| b[k] >= b[k + 3]) {
            return Err(GeometryError::EmptyBounds { bounds: b.to_vec() });
        }
        for (index, o) in self.items.iter().enumerate() {
            match o {
                Obstacle3::Box { min, max } => {
                    for k in 0..3 {
                        coordinate(|| format!("obstacle {index} (box) min[{k}]"), min[k])?;
                        coordinate(|| format!("obstacle {index} (box) max[{k}]"), max[k])?;
                    }
                    if (0..3).any(|k| min[k] > max[k]) {
                        return Err(GeometryError::InvertedBox { index, min: min.to_vec(), max: max.to_vec() });
                    }
                }
                Obstacle3::Sphere { center, radius } => {
                    for (k, c) in center.iter().enumerate() {
                        coordinate(|| format!("obstacle {index} (sphere) center[{k}]"), *c)?;
                    }
                    coordinate(|| format!("obstacle {index} (sphere) radius"), *radius)?;
                    if *radius < 0.0 {
                        return Err(GeometryError::NegativeRadius {
                            what: format!("obstacle {index} (sphere)"),
                            value: *radius,
                        });
                    }
                }
            }
        }
        let aabbs: Vec<Aabb> = self
            .items
            .iter()
            .map(|o| {
                let a = o.aabb();
                Aabb::new(DVec3::new(a[0], a[1], a[2]), DVec3::new(a[3], a[4], a[5]))
            })
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::default(), &aabbs);
        Ok(World3 { bounds: b, obstacles: self.items, bvh, checks: AtomicU64::new(0) })
    }
}

/// A 3D world: bounds `[xmin, ymin, zmin, xmax, ymax, zmax]` for the robot's centre plus
/// boxes and spheres, with a BVH broad phase. See the [module docs](self).
///
/// # Examples
/// ```
/// use pp_geometry::World3;
/// let w = World3::builder([0.0, 0.0, 0.0, 10.0, 10.0, 10.0]).sphere([5.0, 5.0, 5.0], 2.0).build().unwrap();
/// assert!(w.point_valid([5.0, 5.0, 8.0], 0.5));
/// assert!(!w.point_valid([5.0, 5.0, 8.0], 1.0));
/// let c = w.clearance([5.0, 5.0, 9.0]);
/// assert_eq!((c.distance, c.normal), (2.0, [0.0, 0.0, 1.0]));
/// assert_eq!(w.collision_checks(), 2);
/// ```
#[derive(Debug)]
pub struct World3 {
    bounds: [f64; 6],
    obstacles: Vec<Obstacle3>,
    bvh: Bvh,
    checks: AtomicU64,
}

impl Clone for World3 {
    fn clone(&self) -> Self {
        World3 {
            bounds: self.bounds,
            obstacles: self.obstacles.clone(),
            bvh: self.bvh.clone(),
            checks: AtomicU64::new(self.checks.load(Ordering::Relaxed)),
        }
    }
}

impl World3 {
    /// Starts a builder with bounds `[xmin, ymin, zmin, xmax, ymax, zmax]`.
    pub fn builder(bounds: [f64; 6]) -> World3Builder {
        World3Builder { bounds, items: Vec::new() }
    }

    /// The bounds of the robot's centre.
    pub fn bounds(&self) -> [f64; 6] {
        self.bounds
    }

    /// The obstacles in insertion order.
    pub fn obstacles(&self) -> &[Obstacle3] {
        &self.obstacles
    }

    /// Whether `p` lies in the closed bounds (NaN is outside).
    pub fn in_bounds(&self, p: [f64; 3]) -> bool {
        (0..3).all(|k| p[k] >= self.bounds[k] && p[k] <= self.bounds[k + 3])
    }

    /// Number of `point_valid` + `segment_valid` calls since creation or the last reset.
    pub fn collision_checks(&self) -> u64 {
        self.checks.load(Ordering::Relaxed)
    }

    /// Sets the collision-check counter back to zero.
    pub fn reset_collision_checks(&self) {
        self.checks.store(0, Ordering::Relaxed);
    }

    /// Whether a sphere of radius `r` at `p` is collision-free (in bounds, distance > `r` to
    /// every obstacle). A negative or NaN `r` is never valid.
    pub fn point_valid(&self, p: [f64; 3], r: f64) -> bool {
        self.checks.fetch_add(1, Ordering::Relaxed);
        if !valid_radius(r) || !self.in_bounds(p) {
            return false;
        }
        !self.any_obstacle(|lo, hi| point_box_distance(p, lo, hi) <= r, |o| o.distance(p) <= r)
    }

    /// Whether a sphere of radius `r` moving straight from `a` to `b` stays collision-free
    /// (exact capsule test up to rounding).
    pub fn segment_valid(&self, a: [f64; 3], b: [f64; 3], r: f64) -> bool {
        self.checks.fetch_add(1, Ordering::Relaxed);
        if !valid_radius(r) || !self.in_bounds(a) || !self.in_bounds(b) {
            return false;
        }
        !self.any_obstacle(
            |lo, hi| boxes_overlap(a, b, lo, hi, r) && segment_meets_grown_box(a, b, lo, hi, r),
            |o| o.segment_within(a, b, r),
        )
    }

    /// Distance to the nearest obstacle, its nearest point and the outward normal there.
    pub fn clearance(&self, p: [f64; 3]) -> Clearance3 {
        let q = DVec3::from_array(p);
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
            Some((leaf, (sd, (point, normal)))) => Clearance3 {
                distance: sd.max(0.0),
                signed_distance: sd,
                point: point.to_array(),
                normal: normal.to_array(),
                obstacle: Some(leaf as usize),
            },
            None => Clearance3 {
                distance: f64::INFINITY,
                signed_distance: f64::INFINITY,
                point: p,
                normal: [0.0; 3],
                obstacle: None,
            },
        }
    }

    fn any_obstacle(&self, enter: impl Fn([f64; 3], [f64; 3]) -> bool, hit: impl Fn(&Obstacle3) -> bool) -> bool {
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
