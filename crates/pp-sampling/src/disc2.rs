//! A disc robot in a `pp_geometry::World2` (D = 2).

use crate::{SamplingError, StateSpace};
use pp_geometry::World2;

/// The state space of a disc robot of radius `radius` translating in a [`World2`]: states are
/// centre positions `[x, y]`, bounded by the world's bounds.
///
/// Validity is the world's own exact test: a state collides when its distance to an obstacle
/// is at most `radius`; a motion is checked as the swept capsule (no sampling).
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_sampling::{DiscSpace, StateSpace};
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 0.0], [6.0, 7.0]).build().unwrap();
/// let space = DiscSpace::new(&world, 0.5).unwrap();
/// assert!(!space.motion_valid(&[1.0, 1.0], &[9.0, 1.0]));
/// assert!(space.motion_valid(&[1.0, 8.0], &[9.0, 8.0]));
/// assert!(DiscSpace::new(&world, -1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct DiscSpace<'w> {
    world: &'w World2,
    radius: f64,
}

impl<'w> DiscSpace<'w> {
    /// A disc of `radius` (world units, ≥ 0) in `world`.
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if `radius` is negative or not finite.
    pub fn new(world: &'w World2, radius: f64) -> Result<Self, SamplingError> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(SamplingError::InvalidParameter { name: "radius", value: radius, expected: "finite and >= 0" });
        }
        Ok(Self { world, radius })
    }

    /// The world.
    pub fn world(&self) -> &'w World2 {
        self.world
    }

    /// The robot's radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl StateSpace<2> for DiscSpace<'_> {
    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let b = self.world.bounds();
        ([b[0], b[1]], [b[2], b[3]])
    }

    fn is_valid(&self, s: &[f64; 2]) -> bool {
        self.world.point_valid(*s, self.radius)
    }

    fn motion_valid(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
        // The far end first, as OMPL's motion validators: a planner's new state is where most
        // motions collide, and a point query is cheaper than a swept one. The same verdict: a
        // disc that collides at `b` collides on the segment.
        self.world.point_valid(*b, self.radius) && self.world.segment_valid(*a, *b, self.radius)
    }
}
