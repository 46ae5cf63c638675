//! Dubins paths: the shortest forward-only paths of a car with minimum turning radius `R`
//! between two poses (Dubins 1957).
//!
//! The shortest path is one of six words, three arcs or two arcs joined by a tangent line:
//! `LSL`, `RSR`, `LSR`, `RSL`, `RLR`, `LRL` (L/R: an arc of radius `R` turning left/right,
//! S: a straight line). Each word is solved in closed form from the turning circles of the
//! start and the goal:
//!
//! ```text
//! start at the origin heading 0, R = 1, goal (x, y, φ):
//!   circles  Cₗ(start) = (0, 1), Cᵣ(start) = (0, -1),
//!            Cₗ(goal) = (x - sin φ, y + cos φ), Cᵣ(goal) = (x + sin φ, y - cos φ)
//!   LSL/RSR: the outer tangent of the two circles (always exists)
//!   LSR/RSL: the inner tangent (needs centre distance D ≥ 2)
//!   LRL/RLR: a third circle touching both (needs D ≤ 4; both solutions are tried)
//! ```
//!
//! # Examples
//! ```
//! use pp_geometry::dubins::{dubins_path, DubinsWord};
//! use pp_geometry::se2::Pose2;
//! // A U-turn to the left: half a circle.
//! let p = dubins_path(Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 2.0, std::f64::consts::PI), 1.0).unwrap();
//! assert!((p.length() - std::f64::consts::PI).abs() < 1e-12);
//! assert_eq!(p.word(), "L+");
//! ```
//!
//! # Complexity
//! O(1): six closed forms, a few dozen floating-point operations each.

use std::f64::consts::TAU;

use crate::se2::{CurveError, CurvePath, CurveSegment, Gear, Pose2, Steer, check_pose, check_radius, normalized_goal};

/// The six Dubins words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DubinsWord {
    /// Left, straight, left.
    Lsl,
    /// Right, straight, right.
    Rsr,
    /// Left, straight, right.
    Lsr,
    /// Right, straight, left.
    Rsl,
    /// Right, left, right.
    Rlr,
    /// Left, right, left.
    Lrl,
}

impl DubinsWord {
    /// All six words.
    pub const ALL: [DubinsWord; 6] =
        [DubinsWord::Lsl, DubinsWord::Rsr, DubinsWord::Lsr, DubinsWord::Rsl, DubinsWord::Rlr, DubinsWord::Lrl];

    /// The steering of the three segments.
    ///
    /// ```
    /// use pp_geometry::{dubins::DubinsWord, se2::Steer};
    /// assert_eq!(DubinsWord::Lsr.steers(), [Steer::Left, Steer::Straight, Steer::Right]);
    /// ```
    pub const fn steers(self) -> [Steer; 3] {
        use Steer::{Left as L, Right as R, Straight as S};
        match self {
            DubinsWord::Lsl => [L, S, L],
            DubinsWord::Rsr => [R, S, R],
            DubinsWord::Lsr => [L, S, R],
            DubinsWord::Rsl => [R, S, L],
            DubinsWord::Rlr => [R, L, R],
            DubinsWord::Lrl => [L, R, L],
        }
    }
}

/// Angle in `[0, 2π)`; values within 1e-12 of `2π` (rounding of a zero turn) become 0.
fn mod2pi(a: f64) -> f64 {
    let v = a.rem_euclid(TAU);
    if TAU - v < 1e-12 { 0.0 } else { v }
}

/// Heading of the tangent point on a circle of turning sign `sign` (+1 left, -1 right) when
/// the unit vector from the circle's centre to the point is `u`.
fn tangent_heading(sign: f64, u: (f64, f64)) -> f64 {
    // Left circle: p - c = (sin θ, -cos θ); right circle: p - c = (-sin θ, cos θ).
    (sign * u.0).atan2(-sign * u.1)
}

/// Solutions of one word for the normalized goal `(x, y, φ)` (start at the origin, heading
/// 0, radius 1): up to two `[t, p, q]` triples of segment lengths (all `≥ 0`).
fn solve_word(word: DubinsWord, x: f64, y: f64, phi: f64, mut emit: impl FnMut([f64; 3])) {
    let (sp, cp) = phi.sin_cos();
    let left_goal = (x - sp, y + cp);
    let right_goal = (x + sp, y - cp);
    match word {
        DubinsWord::Lsl | DubinsWord::Rsr => {
            let (c0, c1, sign) =
                if word == DubinsWord::Lsl { ((0.0, 1.0), left_goal, 1.0) } else { ((0.0, -1.0), right_goal, -1.0) };
            let (vx, vy) = (c1.0 - c0.0, c1.1 - c0.1);
            let d = vx.hypot(vy);
            // Concentric circles: the goal lies on the start circle; go straight zero.
            let psi = if d > 0.0 { vy.atan2(vx) } else { 0.0 };
            emit([mod2pi(sign * psi), d, mod2pi(sign * (phi - psi))]);
        }
        DubinsWord::Lsr | DubinsWord::Rsl => {
            let (c0, c1, sign) =
                if word == DubinsWord::Lsr { ((0.0, 1.0), right_goal, 1.0) } else { ((0.0, -1.0), left_goal, -1.0) };
            let (vx, vy) = (c1.0 - c0.0, c1.1 - c0.1);
            let d2 = vx * vx + vy * vy;
            if d2 < 4.0 {
                return;
            }
            let line = (d2 - 4.0).sqrt();
            let heading = vy.atan2(vx) + sign * 2.0f64.atan2(line);
            emit([mod2pi(sign * heading), line, mod2pi(sign * (heading - phi))]);
        }
        DubinsWord::Lrl | DubinsWord::Rlr => {
            let (c0, c2, sign) =
                if word == DubinsWord::Lrl { ((0.0, 1.0), left_goal, 1.0) } else { ((0.0, -1.0), right_goal, -1.0) };
            let (vx, vy) = (c2.0 - c0.0, c2.1 - c0.1);
            let d = vx.hypot(vy);
            if !(1e-12..=4.0).contains(&d) {
                return;
            }
            let h = (4.0 - 0.25 * d * d).max(0.0).sqrt();
            let (nx, ny) = (-vy / d, vx / d);
            for side in [1.0, -1.0] {
                let c1 = (c0.0 + 0.5 * vx + side * h * nx, c0.1 + 0.5 * vy + side * h * ny);
                let h1 = tangent_heading(sign, ((c1.0 - c0.0) / 2.0, (c1.1 - c0.1) / 2.0));
                let h2 = tangent_heading(sign, ((c1.0 - c2.0) / 2.0, (c1.1 - c2.1) / 2.0));
                emit([mod2pi(sign * h1), mod2pi(sign * (h1 - h2)), mod2pi(sign * (phi - h2))]);
            }
        }
    }
}

fn to_path(start: Pose2, radius: f64, word: DubinsWord, lengths: [f64; 3]) -> CurvePath {
    let segments = word
        .steers()
        .iter()
        .zip(lengths)
        // Rounding leaves lines and arcs of about 1e-16 where the word degenerates.
        .filter(|(_, l)| *l > 1e-12)
        .map(|(&steer, l)| CurveSegment { steer, gear: Gear::Forward, length: l * radius })
        .collect();
    CurvePath::from_valid(start, radius, segments)
}

/// Every solution of every Dubins word from `start` to `goal` (LRL and RLR can have two), as
/// paths with their word; the shortest is [`dubins_path`].
///
/// # Errors
/// [`CurveError::NonFinite`] for a NaN or infinite number, [`CurveError::NonPositiveRadius`].
///
/// ```
/// use pp_geometry::{dubins::dubins_candidates, se2::Pose2};
/// let all = dubins_candidates(Pose2::new(0.0, 0.0, 0.0), Pose2::new(10.0, 0.0, 0.0), 1.0).unwrap();
/// assert_eq!(all.len(), 4); // the CSC words only: the circles are too far apart for CCC
/// for (_, p) in &all {
///     assert!(p.end().error(Pose2::new(10.0, 0.0, 0.0)) < 1e-9);
/// }
/// ```
pub fn dubins_candidates(start: Pose2, goal: Pose2, radius: f64) -> Result<Vec<(DubinsWord, CurvePath)>, CurveError> {
    check_pose("start", start)?;
    check_pose("goal", goal)?;
    check_radius(radius)?;
    let (x, y, phi) = normalized_goal(start, goal, radius);
    let mut out = Vec::new();
    for word in DubinsWord::ALL {
        solve_word(word, x, y, phi, |l| out.push((word, to_path(start, radius, word, l))));
    }
    Ok(out)
}

/// The shortest word and its normalized lengths.
fn best(x: f64, y: f64, phi: f64) -> (DubinsWord, [f64; 3]) {
    let mut best = (DubinsWord::Lsl, [f64::INFINITY; 3]);
    let mut best_len = f64::INFINITY;
    for word in DubinsWord::ALL {
        solve_word(word, x, y, phi, |l| {
            let len = l[0] + l[1] + l[2];
            if len < best_len {
                best_len = len;
                best = (word, l);
            }
        });
    }
    best
}

/// The shortest forward-only path from `start` to `goal` with turning radius `radius`.
///
/// # Errors
/// [`CurveError::NonFinite`] for a NaN or infinite number, [`CurveError::NonPositiveRadius`].
///
/// ```
/// use pp_geometry::{dubins::dubins_path, se2::Pose2};
/// // Straight ahead, then the goal behind: a loop is needed.
/// let p = dubins_path(Pose2::new(0.0, 0.0, 0.0), Pose2::new(-1.0, 0.0, 0.0), 1.0).unwrap();
/// assert!(p.length() > 2.0 * std::f64::consts::PI - 1e-9);
/// assert!(p.end().error(Pose2::new(-1.0, 0.0, 0.0)) < 1e-9);
/// ```
pub fn dubins_path(start: Pose2, goal: Pose2, radius: f64) -> Result<CurvePath, CurveError> {
    check_pose("start", start)?;
    check_pose("goal", goal)?;
    check_radius(radius)?;
    let (x, y, phi) = normalized_goal(start, goal, radius);
    let (word, lengths) = best(x, y, phi);
    Ok(to_path(start, radius, word, lengths))
}

/// The length of [`dubins_path`] without building it (no allocation). Non-finite input gives
/// NaN or infinity rather than an error, so it can sit in a heuristic's inner loop.
///
/// ```
/// use pp_geometry::{dubins::dubins_length, se2::Pose2};
/// let l = dubins_length(Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 2.0, std::f64::consts::PI), 1.0);
/// assert!((l - std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn dubins_length(start: Pose2, goal: Pose2, radius: f64) -> f64 {
    let (x, y, phi) = normalized_goal(start, goal, radius);
    let (_, l) = best(x, y, phi);
    (l[0] + l[1] + l[2]) * radius
}
