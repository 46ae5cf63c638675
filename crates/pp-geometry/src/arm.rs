//! [`PlanarArm`]: a planar N-link serial arm with revolute joints and a fixed base.
//!
//! Kinematics (angles in radians, counter-clockwise):
//! ```text
//! θ_i = q_0 + q_1 + … + q_i          absolute direction of link i (each joint angle is
//!                                    relative to the previous link; q_0 to the +x axis)
//! p_0 = base,  p_{i+1} = p_i + L_i (cos θ_i, sin θ_i)
//! ```
//! Link `i` is the capsule of radius `link_radius` around the segment `p_i`–`p_{i+1}`. A
//! configuration is valid when every joint is within its limits, no link capsule touches an
//! obstacle of the [`World2`] (distance ≤ `link_radius` collides; the world's bounds, a limit
//! on a disc robot's centre, do not apply to links), and, with self-collision on, no two
//! non-adjacent links' capsules touch (segment distance ≤ 2 · `link_radius` collides).
//!
//! # Motion along a joint-space segment: two forms
//! - **Certified** ([`PlanarArm::motion_certified`], in the `certified_motion` module; the
//!   default of pp-sampling's `ArmSpace`): every pose along the segment is proven free by
//!   clearance bounds and bisection (Schwarzer, Saha and Latombe 2005). No sampling gap.
//! - **Resolution** ([`PlanarArm::motion_valid`], [`PlanarArm::motion_at_resolution`]):
//!   configurations at equal steps such that no joint moves more than `resolution` between
//!   checks (default [`DEFAULT_RESOLUTION`] = π/100), both ends included. This is
//!   discretised, not exact: a thin obstacle can slip between two checks when links sweep fast
//!   (with N links of length L, a base turn of `resolution` moves the tip by about
//!   N · L · `resolution`). Kept as an explicit option for comparison. Between its two ends
//!   (sin and cos of their angles) the poses' link directions are rotated from the previous
//!   pose's by the constant per-step turn, not recomputed with sin and cos.
//!
//! Both report what they did in an [`ArmCheckCounts`] (poses evaluated, link–obstacle and
//! link–link queries), so their costs can be compared.

use crate::error::{GeometryError, finite};
use crate::primitives::segment_segment_distance;
use crate::world2::World2;

/// Default joint-space check resolution: π/100 rad (the seeds check edges every π/100).
pub const DEFAULT_RESOLUTION: f64 = std::f64::consts::PI / 100.0;

/// What an arm validity check did: poses evaluated (forward kinematics) and the queries run
/// on them. Plain counters that add up over many checks.
///
/// For the resolution form a link query is one boolean capsule-versus-obstacles test (it stops
/// at the first collision); for the certified form it is one capsule clearance (distance)
/// query. A pair query is one link-versus-link test or distance (self-collision only).
///
/// # Examples
/// ```
/// use pp_geometry::{ArmCheckCounts, JointLimits, PlanarArm, World2};
/// let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::All([-3.0, 3.0]), 0.05, false).unwrap();
/// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).build().unwrap();
/// let check = arm.motion_at_resolution(&world, &[0.0, 0.0], &[0.1, 0.0], 0.05);
/// assert!(check.is_valid());
/// assert_eq!(check.counts, ArmCheckCounts { poses: 3, link_queries: 6, pair_queries: 0 });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ArmCheckCounts {
    /// Configurations whose forward kinematics were evaluated.
    pub poses: u64,
    /// Link-versus-obstacles queries (boolean tests or clearance queries, see above).
    pub link_queries: u64,
    /// Link-versus-link queries (self-collision).
    pub pair_queries: u64,
}

impl ArmCheckCounts {
    /// Adds `other` into `self`.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::ArmCheckCounts;
    /// let mut a = ArmCheckCounts { poses: 1, link_queries: 2, pair_queries: 3 };
    /// a.add(&a.clone());
    /// assert_eq!(a, ArmCheckCounts { poses: 2, link_queries: 4, pair_queries: 6 });
    /// ```
    pub fn add(&mut self, other: &ArmCheckCounts) {
        self.poses += other.poses;
        self.link_queries += other.link_queries;
        self.pair_queries += other.pair_queries;
    }

    /// Link plus pair queries: the number of elementary geometric queries.
    ///
    /// # Examples
    /// ```
    /// let c = pp_geometry::ArmCheckCounts { poses: 1, link_queries: 2, pair_queries: 3 };
    /// assert_eq!(c.queries(), 5);
    /// ```
    pub fn queries(&self) -> u64 {
        self.link_queries + self.pair_queries
    }
}

/// The outcome of an arm motion check ([`PlanarArm::motion_certified`] or
/// [`PlanarArm::motion_at_resolution`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionVerdict {
    /// Valid: certified free (certified form) or every checked pose free (resolution form).
    Valid,
    /// Wrong number of angles, a non-finite angle, or a bad resolution / config value.
    BadInput,
    /// An end of the segment is outside the joint limits. The limits are a box in joint space
    /// and the segment is straight, so the ends within limits means every pose is.
    OutOfLimits,
    /// A pose at fraction `t` of the segment collides (an obstacle, or itself).
    Collision {
        /// Fraction of the segment, in `[0, 1]`.
        t: f64,
    },
    /// Certified form only: a sub-segment around `t` could not be certified before reaching
    /// the bisection floor (`CertifiedConfig::min_step`): the arm passes within the bound of
    /// contact there. Declared invalid (conservative).
    Unresolved {
        /// Fraction of the segment at the middle of the unresolved sub-segment.
        t: f64,
    },
    /// Certified form only: the query budget (`CertifiedConfig::max_queries`) ran out.
    /// Declared invalid (conservative).
    BudgetExhausted,
}

/// What an arm motion check returns: the verdict and what it cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionCheck {
    /// The outcome.
    pub verdict: MotionVerdict,
    /// Poses and queries the check ran.
    pub counts: ArmCheckCounts,
}

impl MotionCheck {
    /// Whether the verdict is [`MotionVerdict::Valid`].
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::{ArmCheckCounts, MotionCheck, MotionVerdict};
    /// let c = MotionCheck { verdict: MotionVerdict::Collision { t: 0.5 }, counts: ArmCheckCounts::default() };
    /// assert!(!c.is_valid());
    /// ```
    pub fn is_valid(&self) -> bool {
        self.verdict == MotionVerdict::Valid
    }
}

/// Joint limits: one `[lo, hi]` pair for every joint, or one pair per joint.
#[derive(Debug, Clone, PartialEq)]
pub enum JointLimits {
    /// The same `[lo, hi]` for all joints.
    All([f64; 2]),
    /// One `[lo, hi]` per joint.
    PerJoint(Vec<[f64; 2]>),
}

/// A planar N-link arm; see the [module docs](self).
///
/// # Examples
/// ```
/// use pp_geometry::{JointLimits, PlanarArm, World2};
/// use std::f64::consts::{FRAC_PI_2, PI};
/// let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::All([-PI, PI]), 0.05, true).unwrap();
/// // Arms built alike are equal (their identities, used by the certified check's pose table, differ).
/// assert_eq!(arm, PlanarArm::new([0.0, 0.0], &[1.0, 1.0], JointLimits::All([-PI, PI]), 0.05, true).unwrap());
/// let p = arm.forward_kinematics(&[FRAC_PI_2, -FRAC_PI_2]);
/// assert!((p[1][0] - 0.0).abs() < 1e-12 && (p[1][1] - 1.0).abs() < 1e-12);
/// assert!((p[2][0] - 1.0).abs() < 1e-12 && (p[2][1] - 1.0).abs() < 1e-12);
/// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).rect([1.5, -0.5], [2.0, 0.5]).build().unwrap();
/// assert!(!arm.config_valid(&world, &[0.0, 0.0])); // stretched along +x into the box
/// assert!(arm.config_valid(&world, &[FRAC_PI_2, 0.0]));
/// assert!(!arm.motion_valid(&world, &[FRAC_PI_2, 0.0], &[-FRAC_PI_2, 0.0], None)); // sweeps through it
/// ```
#[derive(Debug, Clone)]
pub struct PlanarArm {
    base: [f64; 2],
    links: Vec<f64>,
    limits: Vec<[f64; 2]>,
    link_radius: f64,
    self_collision: bool,
    /// Unique per built arm (clones share it; the fields never change after `new`), so the
    /// certified check's pose table can recognise its arm without comparing every field.
    pub(crate) id: u64,
}

/// Equal arms have equal fields; the identity plays no part.
impl PartialEq for PlanarArm {
    fn eq(&self, other: &Self) -> bool {
        self.base == other.base
            && self.links == other.links
            && self.limits == other.limits
            && self.link_radius == other.link_radius
            && self.self_collision == other.self_collision
    }
}

impl PlanarArm {
    /// Builds an arm.
    ///
    /// # Errors
    /// [`GeometryError::InvalidArm`] (no links, a link length ≤ 0, `lo > hi`, a per-joint list
    /// of the wrong length), [`GeometryError::NonFinite`], [`GeometryError::NegativeRadius`].
    pub fn new(
        base: [f64; 2],
        links: &[f64],
        limits: JointLimits,
        link_radius: f64,
        self_collision: bool,
    ) -> Result<PlanarArm, GeometryError> {
        finite(|| "arm base x".into(), base[0])?;
        finite(|| "arm base y".into(), base[1])?;
        if links.is_empty() {
            return Err(GeometryError::InvalidArm { reason: "no links".into() });
        }
        for (i, &l) in links.iter().enumerate() {
            finite(|| format!("arm link {i} length"), l)?;
            if l <= 0.0 {
                return Err(GeometryError::InvalidArm { reason: format!("link {i} has length {l}, must be > 0") });
            }
        }
        finite(|| "arm link radius".into(), link_radius)?;
        if link_radius < 0.0 {
            return Err(GeometryError::NegativeRadius { what: "arm link radius".into(), value: link_radius });
        }
        let limits = match limits {
            JointLimits::All(l) => vec![l; links.len()],
            JointLimits::PerJoint(v) => {
                if v.len() != links.len() {
                    return Err(GeometryError::InvalidArm {
                        reason: format!("{} joint limits for {} joints", v.len(), links.len()),
                    });
                }
                v
            }
        };
        for (i, l) in limits.iter().enumerate() {
            finite(|| format!("joint {i} lower limit"), l[0])?;
            finite(|| format!("joint {i} upper limit"), l[1])?;
            if l[0] > l[1] {
                return Err(GeometryError::InvalidArm { reason: format!("joint {i} limits {l:?} have lo > hi") });
            }
        }
        let id = crate::certified_motion::next_world_id();
        Ok(PlanarArm { base, links: links.to_vec(), limits, link_radius, self_collision, id })
    }

    /// Number of joints (= links).
    pub fn n_joints(&self) -> usize {
        self.links.len()
    }

    /// Link lengths.
    pub fn links(&self) -> &[f64] {
        &self.links
    }

    /// Joint limits `[lo, hi]`, one per joint.
    pub fn limits(&self) -> &[[f64; 2]] {
        &self.limits
    }

    /// Base position.
    pub fn base(&self) -> [f64; 2] {
        self.base
    }

    /// Link capsule radius.
    pub fn link_radius(&self) -> f64 {
        self.link_radius
    }

    /// Whether non-adjacent links are checked against each other.
    pub fn self_collision(&self) -> bool {
        self.self_collision
    }

    /// Joint positions `p_0 = base, …, p_N = tip` for joint angles `q` (N + 1 points). Extra
    /// angles are ignored; missing ones count as 0.
    pub fn forward_kinematics(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let mut out = Vec::with_capacity(self.links.len() + 1);
        self.forward_kinematics_into(q, &mut out);
        out
    }

    /// [`PlanarArm::forward_kinematics`] into a reused buffer.
    pub fn forward_kinematics_into(&self, q: &[f64], out: &mut Vec<[f64; 2]>) {
        out.clear();
        let mut p = self.base;
        let mut theta = 0.0;
        out.push(p);
        for (i, &l) in self.links.iter().enumerate() {
            theta += q.get(i).copied().unwrap_or(0.0);
            p = [p[0] + l * theta.cos(), p[1] + l * theta.sin()];
            out.push(p);
        }
    }

    /// Whether `q` has one finite angle per joint, each within its limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.links.len() && q.iter().zip(&self.limits).all(|(&a, l)| a >= l[0] && a <= l[1])
    }

    /// Whether configuration `q` is valid (limits, obstacles, optional self-collision).
    pub fn config_valid(&self, world: &World2, q: &[f64]) -> bool {
        self.config_valid_counted(world, q, &mut ArmCheckCounts::default())
    }

    /// [`PlanarArm::config_valid`] that adds what it ran to `counts` (one pose unless the
    /// limits already fail; the link and pair tests up to the first collision).
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::{ArmCheckCounts, JointLimits, PlanarArm, World2};
    /// let arm = PlanarArm::new([0.0, 0.0], &[1.0, 1.0, 1.0], JointLimits::All([-3.0, 3.0]), 0.05, true).unwrap();
    /// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).build().unwrap();
    /// let mut counts = ArmCheckCounts::default();
    /// assert!(arm.config_valid_counted(&world, &[0.0, 0.5, 0.5], &mut counts));
    /// assert_eq!(counts, ArmCheckCounts { poses: 1, link_queries: 3, pair_queries: 1 });
    /// ```
    pub fn config_valid_counted(&self, world: &World2, q: &[f64], counts: &mut ArmCheckCounts) -> bool {
        let mut buf = Vec::with_capacity(self.links.len() + 1);
        self.config_valid_with(world, q, &mut buf, counts)
    }

    fn config_valid_with(&self, world: &World2, q: &[f64], p: &mut Vec<[f64; 2]>, counts: &mut ArmCheckCounts) -> bool {
        if !self.within_limits(q) {
            return false;
        }
        self.forward_kinematics_into(q, p);
        self.pose_free(world, p, counts)
    }

    /// Whether the pose with joint positions `p` (`n + 1` points) is free of obstacles and,
    /// with self-collision on, of itself; counts one pose and the queries run.
    fn pose_free(&self, world: &World2, p: &[[f64; 2]], counts: &mut ArmCheckCounts) -> bool {
        counts.poses += 1;
        let r = self.link_radius;
        for i in 0..self.links.len() {
            counts.link_queries += 1;
            if !world.segment_obstacle_free(p[i], p[i + 1], r) {
                return false;
            }
        }
        if self.self_collision {
            let v = |k: usize| glam::DVec2::from_array(p[k]);
            for i in 0..self.links.len() {
                for j in i + 2..self.links.len() {
                    counts.pair_queries += 1;
                    if segment_segment_distance(v(i), v(i + 1), v(j), v(j + 1)) <= 2.0 * r {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Whether the straight joint-space motion from `qa` to `qb` is valid at `resolution`
    /// (radians per joint between checks; `None` = [`DEFAULT_RESOLUTION`]; a non-positive or
    /// NaN resolution is invalid and returns false). Checks `n + 1` configurations with
    /// `n = ceil(max_i |qb_i − qa_i| / resolution)`, both ends included. The discretised form:
    /// prefer [`PlanarArm::motion_certified`], which has no sampling gap.
    pub fn motion_valid(&self, world: &World2, qa: &[f64], qb: &[f64], resolution: Option<f64>) -> bool {
        self.motion_at_resolution(world, qa, qb, resolution.unwrap_or(DEFAULT_RESOLUTION)).is_valid()
    }

    /// The resolution form with its verdict and counts: as [`PlanarArm::motion_valid`] with an
    /// explicit `resolution`. Poses are checked from `qa` to `qb` in order; the first colliding
    /// one ends the check.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::{JointLimits, MotionVerdict, PlanarArm, World2};
    /// let arm = PlanarArm::new([0.0, 0.0], &[1.0], JointLimits::All([-3.0, 3.0]), 0.0, false).unwrap();
    /// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).circle([0.0, 0.5], 0.1).build().unwrap();
    /// let check = arm.motion_at_resolution(&world, &[0.0], &[3.0], 0.5);
    /// assert_eq!(check.verdict, MotionVerdict::Collision { t: 0.5 }); // the pose q = 1.5 of 0, 0.5, …, 3
    /// assert_eq!(arm.motion_at_resolution(&world, &[0.0], &[4.0], 0.5).verdict, MotionVerdict::OutOfLimits);
    /// ```
    pub fn motion_at_resolution(&self, world: &World2, qa: &[f64], qb: &[f64], resolution: f64) -> MotionCheck {
        let mut counts = ArmCheckCounts::default();
        let verdict = self.resolution_verdict(world, qa, qb, resolution, &mut counts);
        MotionCheck { verdict, counts }
    }

    fn resolution_verdict(
        &self,
        world: &World2,
        qa: &[f64],
        qb: &[f64],
        res: f64,
        counts: &mut ArmCheckCounts,
    ) -> MotionVerdict {
        if res.is_nan() || res <= 0.0 || qa.len() != self.links.len() || qb.len() != self.links.len() {
            return MotionVerdict::BadInput;
        }
        let max_step = qa.iter().zip(qb).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
        if !max_step.is_finite() {
            return MotionVerdict::BadInput;
        }
        if !self.within_limits(qa) || !self.within_limits(qb) {
            return MotionVerdict::OutOfLimits;
        }
        let n = (max_step / res).ceil().max(1.0) as usize;
        let links = self.links.len();
        // Link i's direction turns at a constant rate along the segment, θ_i(t) = θ_i(0) +
        // t D_i with D_i = Σ_{j ≤ i} (qb_j − qa_j), so pose k's directions are pose k − 1's
        // turned by D_i / n: one rotation (four products) per link and pose instead of a sin
        // and a cos. The ends take sin and cos of their own angles; in between, the rounding
        // of the rotations adds a few ulps per pose (about 1e-12 rad, and a relative 1e-12 of
        // the link lengths, after 1000 poses), far below any resolution. The limits are a box
        // and the segment is straight, so its ends within limits (checked above) means every
        // pose is.
        let mut dirs = vec![[0.0; 2]; 2 * links];
        let (dir, step) = dirs.split_at_mut(links);
        let (mut theta, mut turn) = (0.0, 0.0);
        for i in 0..links {
            theta += qa[i];
            turn += qb[i] - qa[i];
            let (s, c) = theta.sin_cos();
            dir[i] = [c, s];
            let (s, c) = (turn / n as f64).sin_cos();
            step[i] = [c, s];
        }
        let mut p = vec![self.base; links + 1];
        let mut q = Vec::new();
        for k in 0..=n {
            let t = k as f64 / n as f64;
            if k == n {
                // The last pose is `qb` itself (its own sin and cos).
                q.clear();
                q.extend_from_slice(qb);
                self.forward_kinematics_into(&q, &mut p);
            } else {
                if k > 0 {
                    for (u, w) in dir.iter_mut().zip(step.iter()) {
                        *u = [u[0] * w[0] - u[1] * w[1], u[0] * w[1] + u[1] * w[0]];
                    }
                }
                let mut at = self.base;
                for ((l, u), o) in self.links.iter().zip(dir.iter()).zip(&mut p[1..]) {
                    at = [at[0] + l * u[0], at[1] + l * u[1]];
                    *o = at;
                }
            }
            if !self.pose_free(world, &p, counts) {
                return MotionVerdict::Collision { t };
            }
        }
        MotionVerdict::Valid
    }
}
