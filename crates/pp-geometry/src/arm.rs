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
//! Motion along a joint-space segment is checked at a stated resolution: configurations at
//! equal steps such that no joint moves more than `resolution` between checks (default
//! [`DEFAULT_RESOLUTION`] = π/100), both ends included. This is discretised, not exact: a thin
//! obstacle can slip between two checks when links sweep fast (a link of length L sweeps at
//! most about N · L · resolution at its tip between checks).

use crate::error::{GeometryError, finite};
use crate::primitives::segment_segment_distance;
use crate::world2::World2;

/// Default joint-space check resolution: π/100 rad (the seeds check edges every π/100).
pub const DEFAULT_RESOLUTION: f64 = std::f64::consts::PI / 100.0;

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
/// let p = arm.forward_kinematics(&[FRAC_PI_2, -FRAC_PI_2]);
/// assert!((p[1][0] - 0.0).abs() < 1e-12 && (p[1][1] - 1.0).abs() < 1e-12);
/// assert!((p[2][0] - 1.0).abs() < 1e-12 && (p[2][1] - 1.0).abs() < 1e-12);
/// let world = World2::builder([-3.0, -3.0, 3.0, 3.0]).rect([1.5, -0.5], [2.0, 0.5]).build().unwrap();
/// assert!(!arm.config_valid(&world, &[0.0, 0.0])); // stretched along +x into the box
/// assert!(arm.config_valid(&world, &[FRAC_PI_2, 0.0]));
/// assert!(!arm.motion_valid(&world, &[FRAC_PI_2, 0.0], &[-FRAC_PI_2, 0.0], None)); // sweeps through it
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarArm {
    base: [f64; 2],
    links: Vec<f64>,
    limits: Vec<[f64; 2]>,
    link_radius: f64,
    self_collision: bool,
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
        Ok(PlanarArm { base, links: links.to_vec(), limits, link_radius, self_collision })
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
        let mut buf = Vec::with_capacity(self.links.len() + 1);
        self.config_valid_with(world, q, &mut buf)
    }

    fn config_valid_with(&self, world: &World2, q: &[f64], p: &mut Vec<[f64; 2]>) -> bool {
        if !self.within_limits(q) {
            return false;
        }
        self.forward_kinematics_into(q, p);
        let r = self.link_radius;
        if !(0..self.links.len()).all(|i| world.segment_obstacle_free(p[i], p[i + 1], r)) {
            return false;
        }
        if self.self_collision {
            let v = |k: usize| glam::DVec2::from_array(p[k]);
            for i in 0..self.links.len() {
                for j in i + 2..self.links.len() {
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
    /// `n = ceil(max_i |qb_i − qa_i| / resolution)`, both ends included.
    pub fn motion_valid(&self, world: &World2, qa: &[f64], qb: &[f64], resolution: Option<f64>) -> bool {
        let res = resolution.unwrap_or(DEFAULT_RESOLUTION);
        if res.is_nan() || res <= 0.0 || qa.len() != self.links.len() || qb.len() != self.links.len() {
            return false;
        }
        let max_step = qa.iter().zip(qb).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
        if !max_step.is_finite() {
            return false;
        }
        let n = (max_step / res).ceil().max(1.0) as usize;
        let mut q = vec![0.0; qa.len()];
        let mut buf = Vec::with_capacity(self.links.len() + 1);
        (0..=n).all(|k| {
            let t = k as f64 / n as f64;
            for ((qi, a), b) in q.iter_mut().zip(qa).zip(qb) {
                *qi = a + t * (b - a);
            }
            self.config_valid_with(world, &q, &mut buf)
        })
    }
}
