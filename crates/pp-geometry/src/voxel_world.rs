//! A voxel world for continuous robots: the union of occupied unit cubes of a 3D voxel map,
//! with exact point and sphere-swept segment tests (no sampling).
//!
//! ```text
//! voxel (x, y, z)   the closed cube [x, x+1] × [y, y+1] × [z, z+1] (so its centre is
//!                   (x + ½, y + ½, z + ½), the convention of Moving AI voxel maps)
//! outside           counts as occupied, as on the voxel grid: a centre must stay strictly
//!                   inside (r, dim − r) on every axis
//! collision         a sphere of radius r at p collides when its distance to an occupied
//!                   cube is at most r (the rule of World2 and World3)
//! broad phase       the segment is cut into pieces of at most ½ voxel; each piece's box,
//!                   grown by r, names the voxels to look at (at most (3 + 2r)³ per piece),
//!                   so only voxels near the segment are read, never the whole map
//! narrow phase      the exact squared distance from the whole segment to each occupied
//!                   cube found: `segment_box_distance_sq`, a convex piecewise quadratic in
//!                   the segment parameter, minimised in closed form between its at most six
//!                   breakpoints (where the segment crosses a face plane of the cube)
//! ```

use crate::GeometryError;

/// The largest number of voxels a [`VoxelWorld`] holds (2³², the index range of a voxel map).
pub const MAX_VOXELS: u64 = 1 << 32;

/// Occupied voxels of a 3D map as closed unit cubes, for a sphere (or point) robot.
///
/// # Examples
/// ```
/// use pp_geometry::VoxelWorld;
/// // A 5 × 3 × 3 map with its middle column x = 2 occupied but for the voxel (2, 1, 1).
/// let world = VoxelWorld::new([5, 3, 3], |x, y, z| x == 2 && (y, z) != (1, 1)).unwrap();
/// assert!(world.segment_valid([0.5, 1.5, 1.5], [4.5, 1.5, 1.5], 0.0)); // through the hole
/// assert!(world.segment_valid([0.5, 1.5, 1.5], [4.5, 1.5, 1.5], 0.49));
/// assert!(!world.segment_valid([0.5, 1.5, 1.5], [4.5, 1.5, 1.5], 0.5)); // touches its rim
/// assert!(!world.segment_valid([0.5, 0.5, 0.5], [4.5, 0.5, 0.5], 0.0));
/// assert!(!world.point_valid([0.1, 1.5, 1.5], 0.2)); // too near the map's edge
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VoxelWorld {
    dims: [u32; 3],
    /// One bit per voxel, index `(z · dim_y + y) · dim_x + x`.
    occupied: Vec<u64>,
}

impl VoxelWorld {
    /// The world of a `dims[0] × dims[1] × dims[2]` map whose voxel `(x, y, z)` is occupied
    /// when `occupied(x, y, z)`.
    ///
    /// # Errors
    /// [`GeometryError::InvalidParameter`] for a zero dimension, [`GeometryError::OutOfRange`]
    /// for more than [`MAX_VOXELS`] voxels (checked before allocating).
    ///
    /// ```
    /// use pp_geometry::VoxelWorld;
    /// assert!(VoxelWorld::new([0, 1, 1], |_, _, _| false).is_err());
    /// assert!(VoxelWorld::new([1 << 20, 1 << 20, 1], |_, _, _| false).is_err());
    /// assert_eq!(VoxelWorld::new([2, 2, 2], |x, _, _| x == 0).unwrap().n_occupied(), 4);
    /// ```
    pub fn new(dims: [u32; 3], occupied: impl Fn(u32, u32, u32) -> bool) -> Result<Self, GeometryError> {
        if let Some(&d) = dims.iter().find(|&&d| d == 0) {
            return Err(GeometryError::InvalidParameter {
                what: "voxel world dimension",
                expected: "at least 1",
                value: f64::from(d),
            });
        }
        let n = dims.iter().map(|&d| u64::from(d)).product::<u64>();
        if MAX_VOXELS < n {
            return Err(GeometryError::OutOfRange {
                what: "voxel world size".into(),
                value: n as f64,
                limit: MAX_VOXELS as f64,
            });
        }
        let mut bits = vec![0u64; (n as usize).div_ceil(64)];
        let mut i = 0usize;
        for z in 0..dims[2] {
            for y in 0..dims[1] {
                for x in 0..dims[0] {
                    if occupied(x, y, z) {
                        bits[i / 64] |= 1 << (i % 64);
                    }
                    i += 1;
                }
            }
        }
        Ok(VoxelWorld { dims, occupied: bits })
    }

    /// The dimensions `[x, y, z]`, in voxels.
    #[must_use]
    pub fn dims(&self) -> [u32; 3] {
        self.dims
    }

    /// The bounds `[0, 0, 0, x, y, z]` (as [`crate::World3::bounds`]).
    #[must_use]
    pub fn bounds(&self) -> [f64; 6] {
        let [x, y, z] = self.dims.map(f64::from);
        [0.0, 0.0, 0.0, x, y, z]
    }

    /// Number of occupied voxels.
    #[must_use]
    pub fn n_occupied(&self) -> usize {
        self.occupied.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether voxel `(x, y, z)` is occupied; voxels outside the map are.
    ///
    /// ```
    /// let w = pp_geometry::VoxelWorld::new([2, 1, 1], |x, _, _| x == 1).unwrap();
    /// assert!(!w.is_occupied(0, 0, 0) && w.is_occupied(1, 0, 0) && w.is_occupied(2, 0, 0));
    /// ```
    #[must_use]
    pub fn is_occupied(&self, x: u32, y: u32, z: u32) -> bool {
        let [dx, dy, dz] = self.dims;
        if dx <= x || dy <= y || dz <= z {
            return true;
        }
        let i = (z as usize * dy as usize + y as usize) * dx as usize + x as usize;
        self.occupied[i / 64] >> (i % 64) & 1 == 1
    }

    /// Whether a sphere of radius `r` centred at `p` is free: strictly inside the map by more
    /// than `r` and farther than `r` from every occupied voxel. NaN is never valid.
    ///
    /// ```
    /// let w = pp_geometry::VoxelWorld::new([3, 1, 1], |x, _, _| x == 2).unwrap();
    /// assert!(w.point_valid([1.5, 0.5, 0.5], 0.4));
    /// assert!(!w.point_valid([1.7, 0.5, 0.5], 0.4)); // within 0.4 of the occupied voxel
    /// assert!(!w.point_valid([1.5, 0.5, 0.5], 0.5)); // touches the map's sides y = 0 and y = 1
    /// ```
    #[must_use]
    pub fn point_valid(&self, p: [f64; 3], r: f64) -> bool {
        self.segment_valid(p, p, r)
    }

    /// Whether a sphere of radius `r` moving in a straight line from `a` to `b` stays free:
    /// both ends valid ([`VoxelWorld::point_valid`]; the map's box is convex, so the whole
    /// segment stays inside) and the segment farther than `r` from every occupied voxel,
    /// exactly (the closed-form segment-to-cube distance, see the module notes).
    ///
    /// ```
    /// let w = pp_geometry::VoxelWorld::new([3, 3, 1], |x, y, _| (x, y) == (1, 1)).unwrap();
    /// assert!(!w.segment_valid([0.5, 0.5, 0.5], [2.5, 2.5, 0.5], 0.0)); // through the voxel
    /// assert!(w.segment_valid([0.5, 0.5, 0.5], [2.5, 0.5, 0.5], 0.49));
    /// ```
    #[must_use]
    pub fn segment_valid(&self, a: [f64; 3], b: [f64; 3], r: f64) -> bool {
        if !(r >= 0.0 && r.is_finite() && self.inside(a, r) && self.inside(b, r)) {
            return false;
        }
        let len = (0..3).map(|i| (b[i] - a[i]).powi(2)).sum::<f64>().sqrt();
        let pieces = (len / 0.5).ceil().max(1.0) as usize;
        let r2 = r * r;
        // A hair of slack so that rounding of the piece ends never drops a voxel.
        let slack = 1e-9 * (1.0 + len);
        let at = |k: usize| -> [f64; 3] {
            let t = k as f64 / pieces as f64;
            std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
        };
        let mut from = at(0);
        for k in 1..=pieces {
            let to = if k == pieces { b } else { at(k) };
            let mut range = [(0u32, 0u32); 3];
            for i in 0..3 {
                let lo = from[i].min(to[i]) - r - slack;
                let hi = from[i].max(to[i]) + r + slack;
                // Voxels j whose closed cube [j, j + 1] meets [lo, hi].
                let first = (lo.ceil() - 1.0).max(0.0) as u32;
                let last = hi.floor().min(f64::from(self.dims[i] - 1)) as u32;
                range[i] = (first, last);
            }
            for z in range[2].0..=range[2].1 {
                for y in range[1].0..=range[1].1 {
                    for x in range[0].0..=range[0].1 {
                        if self.is_occupied(x, y, z) {
                            let lo = [f64::from(x), f64::from(y), f64::from(z)];
                            let hi = lo.map(|c| c + 1.0);
                            if segment_box_distance_sq(a, b, lo, hi) <= r2 {
                                return false;
                            }
                        }
                    }
                }
            }
            from = to;
        }
        true
    }

    /// Whether `p` lies strictly inside `(r, dim − r)` on every axis (false for NaN).
    fn inside(&self, p: [f64; 3], r: f64) -> bool {
        (0..3).all(|i| r < p[i] && p[i] < f64::from(self.dims[i]) - r)
    }
}

/// The squared Euclidean distance from the segment `a`–`b` to the closed box `[lo, hi]`
/// (`lo ≤ hi` on every axis), exact up to rounding.
///
/// ```text
/// d²(t) = Σᵢ (max(loᵢ − pᵢ(t), 0, pᵢ(t) − hiᵢ))²,  p(t) = a + t (b − a),  t ∈ [0, 1]
/// ```
/// `d²` is convex and, between the parameters where `p(t)` crosses a face plane of the box
/// (at most six), a quadratic with a fixed set of active axes: each piece is minimised in
/// closed form and the least value returned.
///
/// ```
/// use pp_geometry::voxel_world::segment_box_distance_sq;
/// let d2 = segment_box_distance_sq([-1.0, 2.0, 0.5], [2.0, 2.0, 0.5], [0.0; 3], [1.0; 3]);
/// assert!((d2 - 1.0).abs() < 1e-12); // passes one unit above the top face
/// assert_eq!(segment_box_distance_sq([0.5; 3], [0.5; 3], [0.0; 3], [1.0; 3]), 0.0);
/// ```
#[must_use]
pub fn segment_box_distance_sq(a: [f64; 3], b: [f64; 3], lo: [f64; 3], hi: [f64; 3]) -> f64 {
    let d: [f64; 3] = std::array::from_fn(|i| b[i] - a[i]);
    let mut ts = [0.0f64; 8];
    let mut n = 0;
    ts[n] = 0.0;
    n += 1;
    for i in 0..3 {
        if d[i] != 0.0 {
            for c in [lo[i], hi[i]] {
                let t = (c - a[i]) / d[i];
                if 0.0 < t && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    ts[n] = 1.0;
    n += 1;
    let ts = &mut ts[..n];
    ts.sort_unstable_by(f64::total_cmp);
    let mut best = f64::INFINITY;
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let mid = 0.5 * (t0 + t1);
        // Active axes on this piece: the target face coordinate, or none inside the slab.
        let mut num = 0.0;
        let mut den = 0.0;
        let mut face = [None; 3];
        for i in 0..3 {
            let p = a[i] + d[i] * mid;
            let c = if p < lo[i] {
                lo[i]
            } else if hi[i] < p {
                hi[i]
            } else {
                continue;
            };
            face[i] = Some(c);
            num += (a[i] - c) * d[i];
            den += d[i] * d[i];
        }
        let t = if 0.0 < den { (-num / den).clamp(t0, t1) } else { t0 };
        let v: f64 = (0..3).filter_map(|i| face[i].map(|c| (a[i] + d[i] * t - c).powi(2))).sum();
        best = best.min(v);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A segment lying in a face plane of an occupied voxel touches it: with radius 0 that is
    /// a collision (distance 0 ≤ r), found although the segment runs between two voxels.
    #[test]
    fn a_segment_in_a_face_plane_touches() {
        let w = VoxelWorld::new([4, 4, 4], |x, y, z| (x, y, z) == (2, 1, 1)).unwrap();
        assert!(!w.segment_valid([0.5, 2.0, 1.5], [3.5, 2.0, 1.5], 0.0));
        assert!(w.segment_valid([0.5, 2.01, 1.5], [3.5, 2.01, 1.5], 0.0));
        assert!(!w.segment_valid([0.5, 2.01, 1.5], [3.5, 2.01, 1.5], 0.01));
    }

    /// Bad radii and NaN points are never valid.
    #[test]
    fn nan_and_bad_radius_are_invalid() {
        let w = VoxelWorld::new([2, 2, 2], |_, _, _| false).unwrap();
        assert!(w.point_valid([1.0; 3], 0.0));
        assert!(!w.point_valid([f64::NAN, 1.0, 1.0], 0.0));
        assert!(!w.point_valid([1.0; 3], -1.0));
        assert!(!w.point_valid([1.0; 3], f64::INFINITY));
        assert!(!w.segment_valid([1.0; 3], [1.0, 1.0, f64::NAN], 0.0));
    }
}
