//! The joint space of a `pp_geometry::PlanarArm` in a `World2` (D = number of joints).

use crate::{SamplingError, StateSpace};
use pp_geometry::{PlanarArm, World2};

/// The joint space of a planar `N`-link arm among the obstacles of a [`World2`]: states are
/// joint angles in radians, bounded by the arm's joint limits.
///
/// A state is valid when [`PlanarArm::config_valid`] says so (limits, link capsules against
/// the obstacles, optional self-collision). A motion is the straight joint-space segment,
/// checked by [`PlanarArm::motion_valid`] at `resolution`: poses at equal steps such that no
/// joint moves more than `resolution` between two checked poses, both ends included. This is
/// discretised, not exact (see pp-geometry's arm docs); the seeds use π/100.
///
/// # Examples
/// ```
/// use pp_geometry::{JointLimits, PlanarArm, World2};
/// use pp_sampling::{ArmSpace, StateSpace};
/// use std::f64::consts::{FRAC_PI_2, PI};
/// let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::All([-PI, PI]), 0.05, false).unwrap();
/// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).rect([1.5, -0.5], [2.0, 0.5]).build().unwrap();
/// let space = ArmSpace::<2>::new(&arm, &world, PI / 100.0).unwrap();
/// assert_eq!(space.bounds(), ([-PI, -PI], [PI, PI]));
/// assert!(!space.is_valid(&[0.0, 0.0])); // stretched into the box
/// assert!(!space.motion_valid(&[FRAC_PI_2, 0.0], &[-FRAC_PI_2, 0.0])); // sweeps through it
/// assert!(ArmSpace::<3>::new(&arm, &world, PI / 100.0).is_err()); // the arm has 2 joints
/// ```
#[derive(Debug, Clone, Copy)]
pub struct ArmSpace<'a, const N: usize> {
    arm: &'a PlanarArm,
    world: &'a World2,
    resolution: f64,
}

impl<'a, const N: usize> ArmSpace<'a, N> {
    /// The joint space of `arm` (which must have `N` joints) in `world`, motions checked every
    /// `resolution` radians (> 0).
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if the arm has not `N` joints or `resolution` is not
    /// positive and finite.
    pub fn new(arm: &'a PlanarArm, world: &'a World2, resolution: f64) -> Result<Self, SamplingError> {
        if arm.n_joints() != N {
            return Err(SamplingError::InvalidParameter {
                name: "arm joints",
                value: arm.n_joints() as f64,
                expected: "equal to the space's dimension N",
            });
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(SamplingError::InvalidParameter {
                name: "resolution",
                value: resolution,
                expected: "finite and > 0",
            });
        }
        Ok(Self { arm, world, resolution })
    }

    /// The motion-check resolution in radians.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
}

impl<const N: usize> StateSpace<N> for ArmSpace<'_, N> {
    fn bounds(&self) -> ([f64; N], [f64; N]) {
        let l = self.arm.limits();
        (std::array::from_fn(|i| l[i][0]), std::array::from_fn(|i| l[i][1]))
    }

    fn is_valid(&self, s: &[f64; N]) -> bool {
        self.arm.config_valid(self.world, s)
    }

    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        self.arm.motion_valid(self.world, a, b, Some(self.resolution))
    }
}
