//! The joint space of a `pp_geometry::PlanarArm` in a `World2` (D = number of joints).

use std::sync::atomic::{AtomicU64, Ordering};

use crate::{SamplingError, StateSpace};
use pp_geometry::{ArmCheckCounts, CertifiedConfig, PlanarArm, World2};

/// How an [`ArmSpace`] checks a motion (a straight joint-space segment).
#[derive(Debug, Clone, PartialEq)]
pub enum ArmMotionCheck {
    /// Certified: every pose along the segment proven free by clearance bounds and bisection
    /// ([`PlanarArm::motion_certified`]). The default, with [`CertifiedConfig::default`].
    Certified(CertifiedConfig),
    /// Discretised: poses such that no joint moves more than this many radians between two
    /// checked poses, both ends included ([`PlanarArm::motion_at_resolution`]). The far end is
    /// checked first, as OMPL's `DiscreteMotionValidator` does (a planner's new state is where
    /// most of its motions collide), then the poses from the near end. A thin obstacle can slip
    /// between two checked poses; kept as an explicit option for comparison.
    Resolution(f64),
}

impl Default for ArmMotionCheck {
    fn default() -> Self {
        ArmMotionCheck::Certified(CertifiedConfig::default())
    }
}

/// The joint space of a planar `N`-link arm among the obstacles of a [`World2`]: states are
/// joint angles in radians, bounded by the arm's joint limits.
///
/// A state is valid when [`PlanarArm::config_valid`] says so (limits, link capsules against
/// the obstacles, optional self-collision). A motion is the straight joint-space segment,
/// checked by default with the certified check ([`ArmMotionCheck::Certified`]): valid only if
/// every pose along it is proven free, with no sampling gap. The resolution form
/// ([`ArmSpace::with_resolution`]) checks poses every `resolution` radians instead.
///
/// # Counting
/// `SamplingStats::collision_checks` counts calls; what one call costs differs between the two
/// forms. [`ArmSpace::counts`] adds up what every `is_valid` and `motion_valid` call ran: poses
/// evaluated, link queries (boolean capsule tests for poses and the resolution form, clearance
/// queries for the certified form) and link-pair queries. Relaxed atomics: a space may be
/// shared between threads.
///
/// # Examples
/// ```
/// use pp_geometry::{JointLimits, PlanarArm, World2};
/// use pp_sampling::{ArmSpace, StateSpace};
/// use std::f64::consts::{FRAC_PI_2, PI};
/// let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::All([-PI, PI]), 0.05, false).unwrap();
/// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).rect([1.5, -0.5], [2.0, 0.5]).build().unwrap();
/// let space = ArmSpace::<2>::new(&arm, &world).unwrap(); // certified
/// assert_eq!(space.bounds(), ([-PI, -PI], [PI, PI]));
/// assert!(!space.is_valid(&[0.0, 0.0])); // stretched into the box
/// assert!(!space.motion_valid(&[FRAC_PI_2, 0.0], &[-FRAC_PI_2, 0.0])); // sweeps through it
/// assert!(space.motion_valid(&[FRAC_PI_2, 0.0], &[PI - 0.1, 0.0])); // swings away from it
/// assert!(space.counts().link_queries > 0);
/// assert!(ArmSpace::<3>::new(&arm, &world).is_err()); // the arm has 2 joints
/// let coarse = ArmSpace::<2>::with_resolution(&arm, &world, PI / 100.0).unwrap();
/// assert!(!coarse.motion_valid(&[FRAC_PI_2, 0.0], &[-FRAC_PI_2, 0.0]));
/// ```
#[derive(Debug)]
pub struct ArmSpace<'a, const N: usize> {
    arm: &'a PlanarArm,
    world: &'a World2,
    check: ArmMotionCheck,
    poses: AtomicU64,
    link_queries: AtomicU64,
    pair_queries: AtomicU64,
}

impl<const N: usize> Clone for ArmSpace<'_, N> {
    fn clone(&self) -> Self {
        let space = Self::unchecked(self.arm, self.world, self.check.clone());
        space.record(&self.counts());
        space
    }
}

impl<'a, const N: usize> ArmSpace<'a, N> {
    /// The joint space of `arm` (which must have `N` joints) in `world`, motions certified
    /// with [`CertifiedConfig::default`].
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if the arm has not `N` joints.
    pub fn new(arm: &'a PlanarArm, world: &'a World2) -> Result<Self, SamplingError> {
        Self::with_check(arm, world, ArmMotionCheck::default())
    }

    /// The joint space with motions checked every `resolution` radians (> 0), the discretised
    /// form ([`ArmMotionCheck::Resolution`]).
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if the arm has not `N` joints or `resolution` is not
    /// positive and finite.
    pub fn with_resolution(arm: &'a PlanarArm, world: &'a World2, resolution: f64) -> Result<Self, SamplingError> {
        Self::with_check(arm, world, ArmMotionCheck::Resolution(resolution))
    }

    /// The joint space with the given motion check.
    ///
    /// # Errors
    /// [`SamplingError::InvalidParameter`] if the arm has not `N` joints, a resolution is not
    /// positive and finite, or a certified config has a margin that is negative or not finite, a
    /// `min_step` that is not positive and finite, or `max_queries` 0.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::{CertifiedConfig, JointLimits, PlanarArm, World2};
    /// use pp_sampling::{ArmMotionCheck, ArmSpace};
    /// let arm = PlanarArm::new([0.0, 0.0], &[1.0], JointLimits::All([-3.0, 3.0]), 0.0, false).unwrap();
    /// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).build().unwrap();
    /// let tight = CertifiedConfig { min_step: 1e-4, ..CertifiedConfig::default() };
    /// assert!(ArmSpace::<1>::with_check(&arm, &world, ArmMotionCheck::Certified(tight)).is_ok());
    /// let bad = CertifiedConfig { margin: -1.0, ..CertifiedConfig::default() };
    /// assert!(ArmSpace::<1>::with_check(&arm, &world, ArmMotionCheck::Certified(bad)).is_err());
    /// assert!(ArmSpace::<1>::with_check(&arm, &world, ArmMotionCheck::Resolution(0.0)).is_err());
    /// ```
    pub fn with_check(arm: &'a PlanarArm, world: &'a World2, check: ArmMotionCheck) -> Result<Self, SamplingError> {
        if arm.n_joints() != N {
            return Err(SamplingError::InvalidParameter {
                name: "arm joints",
                value: arm.n_joints() as f64,
                expected: "equal to the space's dimension N",
            });
        }
        let bad = |name: &'static str, value: f64, expected: &'static str| {
            Err(SamplingError::InvalidParameter { name, value, expected })
        };
        match &check {
            ArmMotionCheck::Resolution(r) if !(r.is_finite() && *r > 0.0) => {
                return bad("resolution", *r, "finite and > 0");
            }
            ArmMotionCheck::Certified(c) => {
                if !(c.margin.is_finite() && c.margin >= 0.0) {
                    return bad("certified margin", c.margin, "finite and >= 0");
                }
                if !(c.min_step.is_finite() && c.min_step > 0.0) {
                    return bad("certified min_step", c.min_step, "finite and > 0");
                }
                if c.max_queries == 0 {
                    return bad("certified max_queries", 0.0, "> 0");
                }
            }
            ArmMotionCheck::Resolution(_) => {}
        }
        Ok(Self::unchecked(arm, world, check))
    }

    fn unchecked(arm: &'a PlanarArm, world: &'a World2, check: ArmMotionCheck) -> Self {
        Self {
            arm,
            world,
            check,
            poses: AtomicU64::new(0),
            link_queries: AtomicU64::new(0),
            pair_queries: AtomicU64::new(0),
        }
    }

    /// How motions are checked.
    pub fn motion_check(&self) -> &ArmMotionCheck {
        &self.check
    }

    /// What every `is_valid` and `motion_valid` call ran since creation or the last
    /// [`ArmSpace::reset_counts`] (see the type docs).
    pub fn counts(&self) -> ArmCheckCounts {
        ArmCheckCounts {
            poses: self.poses.load(Ordering::Relaxed),
            link_queries: self.link_queries.load(Ordering::Relaxed),
            pair_queries: self.pair_queries.load(Ordering::Relaxed),
        }
    }

    /// Sets the counts back to zero.
    pub fn reset_counts(&self) {
        self.poses.store(0, Ordering::Relaxed);
        self.link_queries.store(0, Ordering::Relaxed);
        self.pair_queries.store(0, Ordering::Relaxed);
    }

    fn record(&self, c: &ArmCheckCounts) {
        self.poses.fetch_add(c.poses, Ordering::Relaxed);
        self.link_queries.fetch_add(c.link_queries, Ordering::Relaxed);
        self.pair_queries.fetch_add(c.pair_queries, Ordering::Relaxed);
    }
}

impl<const N: usize> StateSpace<N> for ArmSpace<'_, N> {
    fn bounds(&self) -> ([f64; N], [f64; N]) {
        let l = self.arm.limits();
        (std::array::from_fn(|i| l[i][0]), std::array::from_fn(|i| l[i][1]))
    }

    fn is_valid(&self, s: &[f64; N]) -> bool {
        let mut counts = ArmCheckCounts::default();
        let valid = self.arm.config_valid_counted(self.world, s, &mut counts);
        self.record(&counts);
        valid
    }

    fn motion_valid(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        // The far end first, as OMPL's DiscreteMotionValidator: a planner's new state is where
        // most motions collide, and one pose there saves the poses leading up to it.
        if matches!(self.check, ArmMotionCheck::Resolution(_)) && !self.is_valid(b) {
            return false;
        }
        let check = match &self.check {
            ArmMotionCheck::Certified(config) => self.arm.motion_certified(self.world, a, b, config),
            ArmMotionCheck::Resolution(r) => self.arm.motion_at_resolution(self.world, a, b, *r),
        };
        self.record(&check.counts);
        check.is_valid()
    }
}
