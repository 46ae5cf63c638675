//! SE(2) poses and the curve paths of a car with a minimum turning radius: the shared types of
//! [`dubins`](crate::dubins) and [`reeds_shepp`](crate::reeds_shepp).
//!
//! A [`CurvePath`] is a start pose, a turning radius `R > 0` and a list of [`CurveSegment`]s,
//! each an arc of radius `R` turning left or right, or a straight line, driven forward or in
//! reverse. The reference point is the one the curvature bound applies to (the rear-axle
//! centre of a car); its heading `θ` is the car's heading, also when it drives in reverse.
//!
//! ```text
//! forward (gear +1), reverse (gear -1), κ = +1/R (left), 0 (straight), -1/R (right):
//!   dx/ds = gear · cos θ,   dy/ds = gear · sin θ,   dθ/ds = gear · κ
//! (s is the arc length driven, always increasing)
//! ```
//!
//! ```
//! use pp_geometry::se2::{CurvePath, CurveSegment, Gear, Pose2, Steer};
//! let quarter = CurveSegment { steer: Steer::Left, gear: Gear::Forward, length: std::f64::consts::FRAC_PI_2 };
//! let path = CurvePath::new(Pose2::new(0.0, 0.0, 0.0), 1.0, vec![quarter]).unwrap();
//! let end = path.end();
//! assert!((end.x - 1.0).abs() < 1e-12 && (end.y - 1.0).abs() < 1e-12);
//! assert!((end.theta - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
//! ```

use std::f64::consts::{PI, TAU};

/// A pose in the plane: position `(x, y)` and heading `theta` (radians, counter-clockwise
/// from the x axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    /// x coordinate.
    pub x: f64,
    /// y coordinate.
    pub y: f64,
    /// Heading in radians; [`CurvePath`] states keep it in `(-π, π]`.
    pub theta: f64,
}

impl Pose2 {
    /// A pose from its three numbers.
    ///
    /// ```
    /// let p = pp_geometry::se2::Pose2::new(1.0, 2.0, 0.5);
    /// assert_eq!((p.x, p.y, p.theta), (1.0, 2.0, 0.5));
    /// ```
    pub const fn new(x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2 { x, y, theta }
    }

    /// `[x, y, theta]`.
    ///
    /// ```
    /// assert_eq!(pp_geometry::se2::Pose2::new(1.0, 2.0, 3.0).to_array(), [1.0, 2.0, 3.0]);
    /// ```
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.theta]
    }

    /// Whether all three numbers are finite.
    ///
    /// ```
    /// assert!(!pp_geometry::se2::Pose2::new(f64::NAN, 0.0, 0.0).is_finite());
    /// ```
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }

    /// Position distance plus the absolute heading difference (wrapped), a simple pose error.
    ///
    /// ```
    /// use pp_geometry::se2::Pose2;
    /// let d = Pose2::new(0.0, 0.0, 3.1).error(Pose2::new(3.0, 4.0, -3.1));
    /// assert!((d - (5.0 + (std::f64::consts::TAU - 6.2))).abs() < 1e-12);
    /// ```
    pub fn error(self, other: Pose2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y) + wrap_angle(self.theta - other.theta).abs()
    }

    /// The pose after driving `distance` (negative: in reverse) with curvature `kappa`
    /// (`1/R` left, `0` straight, `-1/R` right); closed form, no integration error.
    ///
    /// ```
    /// use pp_geometry::se2::Pose2;
    /// let p = Pose2::new(0.0, 0.0, 0.0).drive(-2.0, 0.0);
    /// assert_eq!((p.x, p.y, p.theta), (-2.0, 0.0, 0.0));
    /// ```
    pub fn drive(self, distance: f64, kappa: f64) -> Pose2 {
        let (sin0, cos0) = self.theta.sin_cos();
        if kappa == 0.0 {
            return Pose2::new(self.x + distance * cos0, self.y + distance * sin0, self.theta);
        }
        let dtheta = distance * kappa;
        let theta1 = self.theta + dtheta;
        let (sin1, cos1) = theta1.sin_cos();
        Pose2::new(self.x + (sin1 - sin0) / kappa, self.y + (cos0 - cos1) / kappa, wrap_angle(theta1))
    }
}

/// Wraps an angle into `(-π, π]`.
///
/// ```
/// use pp_geometry::se2::wrap_angle;
/// assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    let mut v = a.rem_euclid(TAU);
    if v > PI {
        v -= TAU;
    }
    if v <= -PI { v + TAU } else { v }
}

/// Which way the wheels point on a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Steer {
    /// Full left: an arc of the minimum radius, counter-clockwise when driving forward.
    Left,
    /// Straight line.
    Straight,
    /// Full right: an arc of the minimum radius, clockwise when driving forward.
    Right,
}

impl Steer {
    /// The signed curvature in units of `1/R`: `+1` left, `0` straight, `-1` right.
    ///
    /// ```
    /// assert_eq!(pp_geometry::se2::Steer::Right.sign(), -1.0);
    /// ```
    pub const fn sign(self) -> f64 {
        match self {
            Steer::Left => 1.0,
            Steer::Straight => 0.0,
            Steer::Right => -1.0,
        }
    }

    /// One letter: `L`, `S` or `R`.
    ///
    /// ```
    /// assert_eq!(pp_geometry::se2::Steer::Straight.letter(), 'S');
    /// ```
    pub const fn letter(self) -> char {
        match self {
            Steer::Left => 'L',
            Steer::Straight => 'S',
            Steer::Right => 'R',
        }
    }
}

/// Driving direction on a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Gear {
    /// Driving forward.
    Forward,
    /// Driving in reverse.
    Reverse,
}

impl Gear {
    /// `+1` forward, `-1` reverse.
    ///
    /// ```
    /// assert_eq!(pp_geometry::se2::Gear::Reverse.sign(), -1.0);
    /// ```
    pub const fn sign(self) -> f64 {
        match self {
            Gear::Forward => 1.0,
            Gear::Reverse => -1.0,
        }
    }
}

/// One piece of a [`CurvePath`]: steering, gear and the length driven (metres, `≥ 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSegment {
    /// Left, straight or right.
    pub steer: Steer,
    /// Forward or reverse.
    pub gear: Gear,
    /// Arc length driven on this segment, `≥ 0`, in the units of the poses.
    pub length: f64,
}

/// Bad input to a curve constructor or solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CurveError {
    /// A pose coordinate, heading, radius or length is NaN or infinite.
    #[error("{what} is not finite: {value}")]
    NonFinite {
        /// Which number, e.g. "goal theta".
        what: String,
        /// The offending value.
        value: f64,
    },
    /// The turning radius is not positive.
    #[error("the minimum turning radius must be > 0, got {value}")]
    NonPositiveRadius {
        /// The offending value.
        value: f64,
    },
    /// A length, width, cell size or margin is not positive.
    #[error("{what} must be > 0, got {value}")]
    NonPositive {
        /// Which number.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A footprint's reference point would lie outside it (`rear_offset` not in `[0, length]`).
    #[error("footprint rear offset {value} must lie in [0, {length}] (the reference point inside the car)")]
    RearOffsetOutside {
        /// The offending offset.
        value: f64,
        /// The footprint's length.
        length: f64,
    },
    /// A grid's cell list does not have `width · height` entries.
    #[error("the grid needs {expected} cells, got {got}")]
    GridSize {
        /// `width · height`.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A segment length is negative.
    #[error("segment {index} has a negative length {value}")]
    NegativeLength {
        /// Segment index.
        index: usize,
        /// The offending value.
        value: f64,
    },
}

pub(crate) fn check_pose(what: &str, p: Pose2) -> Result<(), CurveError> {
    for (name, v) in [("x", p.x), ("y", p.y), ("theta", p.theta)] {
        if !v.is_finite() {
            return Err(CurveError::NonFinite { what: format!("{what} {name}"), value: v });
        }
    }
    Ok(())
}

pub(crate) fn check_radius(radius: f64) -> Result<(), CurveError> {
    if !radius.is_finite() {
        return Err(CurveError::NonFinite { what: "turning radius".into(), value: radius });
    }
    if radius <= 0.0 {
        return Err(CurveError::NonPositiveRadius { value: radius });
    }
    Ok(())
}

/// A path of arcs of one radius and straight lines, forward and reverse.
///
/// Built by [`CurvePath::new`] (validated) or by the solvers in [`dubins`](crate::dubins)
/// and [`reeds_shepp`](crate::reeds_shepp). The states along it are continuous in `(x, y, θ)`
/// and every arc has curvature exactly `1/R`.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvePath {
    start: Pose2,
    radius: f64,
    segments: Vec<CurveSegment>,
    /// Pose at the start of each segment, plus the end pose.
    knots: Vec<Pose2>,
    length: f64,
}

impl CurvePath {
    /// A validated path. Zero-length segments are dropped.
    ///
    /// # Errors
    /// [`CurveError::NonFinite`], [`CurveError::NonPositiveRadius`],
    /// [`CurveError::NegativeLength`].
    ///
    /// ```
    /// use pp_geometry::se2::{CurvePath, CurveSegment, Gear, Pose2, Steer};
    /// let back = CurveSegment { steer: Steer::Straight, gear: Gear::Reverse, length: 2.0 };
    /// let p = CurvePath::new(Pose2::new(0.0, 0.0, 0.0), 1.0, vec![back]).unwrap();
    /// assert_eq!(p.end().x, -2.0);
    /// assert!(CurvePath::new(Pose2::new(0.0, 0.0, 0.0), 0.0, vec![]).is_err());
    /// ```
    pub fn new(start: Pose2, radius: f64, segments: Vec<CurveSegment>) -> Result<CurvePath, CurveError> {
        check_pose("start", start)?;
        check_radius(radius)?;
        for (index, s) in segments.iter().enumerate() {
            if !s.length.is_finite() {
                return Err(CurveError::NonFinite { what: format!("segment {index} length"), value: s.length });
            }
            if s.length < 0.0 {
                return Err(CurveError::NegativeLength { index, value: s.length });
            }
        }
        Ok(CurvePath::from_valid(start, radius, segments))
    }

    pub(crate) fn from_valid(start: Pose2, radius: f64, segments: Vec<CurveSegment>) -> CurvePath {
        let segments: Vec<CurveSegment> = segments.into_iter().filter(|s| s.length > 0.0).collect();
        let start = Pose2::new(start.x, start.y, wrap_angle(start.theta));
        let mut knots = Vec::with_capacity(segments.len() + 1);
        let mut pose = start;
        knots.push(pose);
        let mut length = 0.0;
        for s in &segments {
            pose = pose.drive(s.gear.sign() * s.length, s.steer.sign() / radius);
            knots.push(pose);
            length += s.length;
        }
        CurvePath { start, radius, segments, knots, length }
    }

    /// The start pose (heading wrapped into `(-π, π]`).
    pub fn start(&self) -> Pose2 {
        self.start
    }

    /// The end pose.
    pub fn end(&self) -> Pose2 {
        *self.knots.last().unwrap_or(&self.start)
    }

    /// The turning radius of every arc.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The segments, none of zero length.
    pub fn segments(&self) -> &[CurveSegment] {
        &self.segments
    }

    /// Total arc length driven (forward and reverse both count).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The word, e.g. `"L+S+R-"` (steering letter, `+` forward, `-` reverse, per segment).
    ///
    /// ```
    /// use pp_geometry::{reeds_shepp::reeds_shepp_path, se2::Pose2};
    /// let p = reeds_shepp_path(Pose2::new(0.0, 0.0, 0.0), Pose2::new(-3.0, 0.0, 0.0), 1.0).unwrap();
    /// assert_eq!(p.word(), "S-");
    /// ```
    pub fn word(&self) -> String {
        self.segments.iter().flat_map(|s| [s.steer.letter(), if s.gear == Gear::Forward { '+' } else { '-' }]).collect()
    }

    /// Arc lengths at which the gear changes (cusps), in order.
    ///
    /// ```
    /// use pp_geometry::se2::{CurvePath, CurveSegment, Gear, Pose2, Steer};
    /// let seg = |gear, length| CurveSegment { steer: Steer::Straight, gear, length };
    /// let p = CurvePath::new(Pose2::new(0.0, 0.0, 0.0), 1.0,
    ///     vec![seg(Gear::Forward, 2.0), seg(Gear::Reverse, 1.0), seg(Gear::Reverse, 1.0)]).unwrap();
    /// assert_eq!(p.cusps(), vec![2.0]);
    /// ```
    pub fn cusps(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let mut s = 0.0;
        for w in self.segments.windows(2) {
            s += w[0].length;
            if w[0].gear != w[1].gear {
                out.push(s);
            }
        }
        out
    }

    /// The state after driving arc length `s` (clamped to `[0, length]`; NaN gives the start).
    ///
    /// ```
    /// use pp_geometry::{dubins::dubins_path, se2::Pose2};
    /// let p = dubins_path(Pose2::new(0.0, 0.0, 0.0), Pose2::new(10.0, 0.0, 0.0), 2.0).unwrap();
    /// let mid = p.state_at(4.0);
    /// assert!((mid.x - 4.0).abs() < 1e-12 && mid.y.abs() < 1e-12);
    /// ```
    pub fn state_at(&self, s: f64) -> Pose2 {
        let mut rest = if s > 0.0 { s.min(self.length) } else { 0.0 };
        for (i, seg) in self.segments.iter().enumerate() {
            if rest <= seg.length {
                return self.knots[i].drive(seg.gear.sign() * rest, seg.steer.sign() / self.radius);
            }
            rest -= seg.length;
        }
        self.end()
    }

    /// The segment index and the arc length into it at path arc length `s` (clamped), or
    /// `None` for a path without segments.
    ///
    /// ```
    /// use pp_geometry::{dubins::dubins_path, se2::Pose2};
    /// let p = dubins_path(Pose2::new(0.0, 0.0, 0.0), Pose2::new(10.0, 0.0, 0.0), 2.0).unwrap();
    /// assert_eq!(p.segment_at(4.0), Some((0, 4.0)));
    /// ```
    pub fn segment_at(&self, s: f64) -> Option<(usize, f64)> {
        let mut rest = if s > 0.0 { s.min(self.length) } else { 0.0 };
        let last = self.segments.len().checked_sub(1)?;
        for (i, seg) in self.segments.iter().enumerate() {
            if rest <= seg.length || i == last {
                return Some((i, rest.min(seg.length)));
            }
            rest -= seg.length;
        }
        None
    }

    /// Poses at most `step` apart in arc length, including both ends and every segment
    /// boundary (so cusps are sampled exactly). `step` is clamped to at least `length / 1e6`.
    ///
    /// ```
    /// use pp_geometry::{dubins::dubins_path, se2::Pose2};
    /// let p = dubins_path(Pose2::new(0.0, 0.0, 0.0), Pose2::new(10.0, 0.0, 0.0), 2.0).unwrap();
    /// let poses = p.sample(1.0);
    /// assert_eq!(poses.len(), 11);
    /// assert_eq!(poses[10], p.end());
    /// ```
    pub fn sample(&self, step: f64) -> Vec<Pose2> {
        let step = if step > 0.0 { step.max(self.length * 1e-6) } else { self.length.max(1e-300) };
        let mut out = vec![self.start];
        for (i, seg) in self.segments.iter().enumerate() {
            let n = ((seg.length / step).ceil() as usize).max(1);
            for k in 1..=n {
                let d = seg.length * (k as f64 / n as f64);
                out.push(if k == n {
                    self.knots[i + 1]
                } else {
                    self.knots[i].drive(seg.gear.sign() * d, seg.steer.sign() / self.radius)
                });
            }
        }
        out
    }

    /// The pose at the start of each segment followed by the end pose.
    pub fn knots(&self) -> &[Pose2] {
        &self.knots
    }
}

/// The goal expressed in the start's frame and scaled by `1 / radius`: `(x, y, φ)`.
pub(crate) fn normalized_goal(start: Pose2, goal: Pose2, radius: f64) -> (f64, f64, f64) {
    let (dx, dy) = (goal.x - start.x, goal.y - start.y);
    let (s, c) = start.theta.sin_cos();
    ((c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, wrap_angle(goal.theta - start.theta))
}
