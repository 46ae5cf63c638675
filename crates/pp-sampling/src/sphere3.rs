//! A sphere robot in a `pp_geometry::World3` (D = 3).

use crate::{SamplingError, StateSpace};
use pp_geometry::World3;

/// The state space of a sphere robot of radius `radius` translating in a [`World3`]: states
/// are centre positions `[x, y, z]`, bounded by the world's bounds.
///
/// Validity is the world's own exact test: a state collides when its distance to an obstacle
/// is at most `radius`; a motion is checked as the swept capsule (no sampling).
///
/// # Examples
/// ```
/// use pp_geometry::World3;
/// use pp_sampling::{SphereSpace, StateSpace};
/// let world = World3::builder([0.0, 0.0, 0.0, 10.0, 10.0, 10.0]).sphere([5.0, 5.0, 5.0], 2.0).build().unwrap();
/// let space = SphereSpace::new(&world, 0.5).unwrap();
/// assert!(!space.motion_valid(&[1.0, 5.0, 5.0], &[9.0, 5.0, 5.0]));
/// assert!(space.motion_valid(&[1.0, 5.0, 8.0], &[9.0, 5.0, 8.0]));
/// assert!(SphereSpace::new(&world, f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct SphereSpace<'w> {
    world: &'w World3,
    radius: f64,
}

impl<'w> SphereSpace<'w> {
    /// A sphere of `radius` (world units, ≥ 0) in `world`.
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if `radius` is negative or not finite.
    pub fn new(world: &'w World3, radius: f64) -> Result<Self, SamplingError> {
        Ok(Self { world, radius: checked_radius(radius)? })
    }

    /// The world.
    pub fn world(&self) -> &'w World3 {
        self.world
    }

    /// The robot's radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl StateSpace<3> for SphereSpace<'_> {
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

/// `radius` if it is a valid sphere radius (finite and ≥ 0): the one check of the sphere
/// spaces ([`SphereSpace`], [`crate::VoxelSpace`]).
pub(crate) fn checked_radius(radius: f64) -> Result<f64, SamplingError> {
    if radius.is_finite() && radius >= 0.0 {
        Ok(radius)
    } else {
        Err(SamplingError::InvalidParameter { name: "radius", value: radius, expected: "finite and >= 0" })
    }
}
