//! A sphere (or point) robot in a `pp_geometry::VoxelWorld`: a voxel map for the sampling
//! planners (D = 3).

use crate::sphere3::checked_radius;
use crate::{SamplingError, StateSpace};
use pp_geometry::VoxelWorld;

/// The state space of a sphere robot of radius `radius` translating among the occupied
/// voxels of a [`VoxelWorld`]: states are centre positions `[x, y, z]` in voxel units (voxel
/// `(x, y, z)` is the cube `[x, x+1] × [y, y+1] × [z, z+1]`), bounded by the map.
///
/// Validity is the world's exact test: a state collides when its distance to an occupied
/// voxel (or to the outside of the map) is at most `radius`; a motion is checked as the
/// swept sphere against the occupied cubes, exactly (no sampling). Radius 0 is a point robot.
///
/// # Examples
/// ```
/// use pp_geometry::VoxelWorld;
/// use pp_sampling::{StateSpace, VoxelSpace};
/// let world = VoxelWorld::new([5, 3, 3], |x, y, z| x == 2 && (y, z) != (1, 1)).unwrap();
/// let space = VoxelSpace::new(&world, 0.25).unwrap();
/// assert!(space.motion_valid(&[0.5, 1.5, 1.5], &[4.5, 1.5, 1.5])); // through the hole
/// assert!(!space.motion_valid(&[0.5, 0.5, 0.5], &[4.5, 0.5, 0.5]));
/// assert_eq!(space.bounds(), ([0.0; 3], [5.0, 3.0, 3.0]));
/// assert!(VoxelSpace::new(&world, -1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct VoxelSpace<'w> {
    world: &'w VoxelWorld,
    radius: f64,
}

impl<'w> VoxelSpace<'w> {
    /// A sphere of `radius` (voxels, ≥ 0) in `world`.
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if `radius` is negative or not finite.
    pub fn new(world: &'w VoxelWorld, radius: f64) -> Result<Self, SamplingError> {
        Ok(Self { world, radius: checked_radius(radius)? })
    }

    /// The world.
    pub fn world(&self) -> &'w VoxelWorld {
        self.world
    }

    /// The robot's radius, voxels.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl StateSpace<3> for VoxelSpace<'_> {
    fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        let b = self.world.bounds();
        ([b[0], b[1], b[2]], [b[3], b[4], b[5]])
    }

    fn is_valid(&self, s: &[f64; 3]) -> bool {
        self.world.point_valid(*s, self.radius)
    }

    fn motion_valid(&self, a: &[f64; 3], b: &[f64; 3]) -> bool {
        self.world.segment_valid(*a, *b, self.radius)
    }
}
