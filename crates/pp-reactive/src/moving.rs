//! Moving obstacles and a local planner that follows a global path among them.
//!
//! Moving obstacles are discs moving linearly at constant velocity (the delivery seed's
//! assumption): centre `c(t) = c₀ + v t`. Runs advance a clock by
//! [`MovingConfig::time_step`] seconds per step, and the field uses the obstacles' positions at
//! the current time, each moving disc adding its own repulsion (same gains and radius as the
//! static obstacles) to that of the nearest static obstacle.
//!
//! The reported `min_clearance` is exact along every move: the closest approach of the robot's
//! straight move and each obstacle's straight move during the same time step (a relative linear
//! motion), and the segment distance to the static obstacles. Steps are shortened to half the
//! static clearance, so static obstacles are never reached; a moving obstacle faster than the
//! robot can still catch it, and then `min_clearance ≤ 0` says so (the run goes on).
//!
//! [`follow_path()`] is a local planner: the attracting point is a carrot `lookahead` ahead of
//! the robot's projection on a global path (from A*, RRT, …), so the robot tracks the path and
//! swerves around moving obstacles. When it stalls ([`Outcome::Stuck`]), the caller may plan
//! again from there: [`follow_with_replanning()`] does that loop with a closure.

use glam::DVec2;
use pp_geometry::World2;

use crate::potential_field::{Aim, Scene, descend, goal_aim};
use crate::{Outcome, PotentialFieldConfig, ReactiveError, ReactiveRun, Trace, finite_point, non_negative, positive};

/// A disc moving linearly at constant velocity: centre `center + velocity · t` at time `t`
/// seconds.
///
/// # Examples
/// ```
/// use pp_reactive::MovingCircle;
/// let m = MovingCircle { center: [0.0, 0.0], radius: 1.0, velocity: [2.0, -1.0] };
/// assert_eq!(m.center_at(1.5), [3.0, -1.5]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingCircle {
    /// Centre at time 0 (world units).
    pub center: [f64; 2],
    /// Radius (world units, `≥ 0`).
    pub radius: f64,
    /// Velocity (world units per second).
    pub velocity: [f64; 2],
}

impl MovingCircle {
    /// The centre at time `t` seconds.
    #[must_use]
    pub fn center_at(&self, t: f64) -> [f64; 2] {
        self.position(t).to_array()
    }

    pub(crate) fn position(&self, t: f64) -> DVec2 {
        DVec2::from_array(self.center) + DVec2::from_array(self.velocity) * t
    }

    /// Distance from a robot of radius `r` at `p` to the disc at time `t` (negative when they
    /// overlap).
    pub(crate) fn clearance(&self, p: DVec2, t: f64, r: f64) -> f64 {
        p.distance(self.position(t)) - self.radius - r
    }

    /// Smallest clearance while the robot moves `a → b` from `t0` to `t0 + dt`.
    pub(crate) fn move_clearance(&self, a: DVec2, b: DVec2, t0: f64, dt: f64, r: f64) -> f64 {
        let start = a - self.position(t0);
        let motion = (b - a) - DVec2::from_array(self.velocity) * dt;
        let len2 = motion.length_squared();
        let s = if 0.0 < len2 { (-start.dot(motion) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (start + motion * s).length() - self.radius - r
    }

    fn validate(&self) -> Result<(), ReactiveError> {
        finite_point("moving obstacle center", self.center)?;
        finite_point("moving obstacle velocity", self.velocity)?;
        non_negative("moving obstacle radius", self.radius)
    }
}

/// Parameters of [`potential_field_moving()`].
///
/// # Examples
/// ```
/// let c = pp_reactive::MovingConfig::default();
/// assert_eq!(c.time_step, 0.1);
/// assert_eq!(c.field.step_size / c.time_step, 5.0); // top speed, world units per second
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingConfig {
    /// The field's gains, radius, step, tolerance and limits. Default:
    /// [`PotentialFieldConfig::default()`].
    pub field: PotentialFieldConfig,
    /// Seconds per step (`> 0`): the robot's top speed is `field.step_size / time_step`.
    /// Default: 0.1 (5 world units per second with the default step).
    pub time_step: f64,
}

impl Default for MovingConfig {
    fn default() -> Self {
        MovingConfig { field: PotentialFieldConfig::default(), time_step: 0.1 }
    }
}

impl MovingConfig {
    fn validate(&self) -> Result<(), ReactiveError> {
        self.field.validate()?;
        positive("time_step", self.time_step)
    }
}

/// Parameters of [`follow_path()`] and [`follow_with_replanning()`].
///
/// # Examples
/// ```
/// let c = pp_reactive::FollowConfig::default();
/// assert_eq!((c.lookahead, c.max_replans), (2.0, 10));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowConfig {
    /// Field, time step and limits. `max_steps` counts over the whole run, replans included.
    /// Default: [`MovingConfig::default()`].
    pub moving: MovingConfig,
    /// Distance along the path (world units, `> 0`) from the robot's projection on it to the
    /// attracting carrot. Default: 2.0.
    pub lookahead: f64,
    /// How many times [`follow_with_replanning()`] may call the global planner again after the
    /// first plan. Default: 10.
    pub max_replans: usize,
}

impl Default for FollowConfig {
    fn default() -> Self {
        FollowConfig { moving: MovingConfig::default(), lookahead: 2.0, max_replans: 10 }
    }
}

/// What [`follow_with_replanning()`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanRun {
    /// The whole run, across every global plan.
    pub run: ReactiveRun,
    /// How many times the global planner was called (the first plan included).
    pub plans: usize,
    /// Whether the last call of the global planner found no path (the run then ends
    /// [`Outcome::Stuck`] where the robot was).
    pub plan_failed: bool,
}

/// The artificial potential field among static obstacles and moving circles: as
/// [`potential_field()`](crate::potential_field()), with each moving circle repelling from its
/// position at the current time (see the [module docs](self)).
///
/// # Errors
/// As [`potential_field()`](crate::potential_field()) (the start must also be clear of the
/// moving circles at time 0); [`ReactiveError::InvalidParameter`] for a zero or negative time
/// step or a negative circle radius; [`ReactiveError::NonFinite`] for a NaN circle.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{potential_field_moving, MovingCircle, MovingConfig};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).build().unwrap();
/// // A disc crossing the straight line from (1, 10) to (19, 10), coming down from above.
/// let disc = MovingCircle { center: [10.0, 16.0], radius: 1.0, velocity: [0.0, -3.0] };
/// let run = potential_field_moving(&world, &[disc], [1.0, 10.0], [19.0, 10.0], 0.5, &MovingConfig::default()).unwrap();
/// assert!(run.outcome.is_reached());
/// assert!(run.min_clearance > 0.0);
/// ```
pub fn potential_field_moving(
    world: &World2,
    moving: &[MovingCircle],
    start: [f64; 2],
    goal: [f64; 2],
    radius: f64,
    config: &MovingConfig,
) -> Result<ReactiveRun, ReactiveError> {
    config.validate()?;
    moving.iter().try_for_each(MovingCircle::validate)?;
    let scene = Scene { world, moving, radius };
    let (mut trace, goal) = scene.begin(start, goal)?;
    let outcome =
        descend(&scene, &config.field, &mut trace, config.time_step, goal_aim(goal, config.field.goal_tolerance));
    Ok(trace.finish(outcome))
}

/// Local planner: follows the global path `path` (waypoints joined by straight lines, from the
/// robot's start `path[0]` to the goal `path[last]`) with the potential field, attracted by a
/// carrot [`FollowConfig::lookahead`] ahead of the robot's projection on the path and repelled
/// by the static and moving obstacles. The path need not be collision-free: the field keeps the
/// robot off the obstacles.
///
/// Progress is the distance left along the path (plus the distance to the path); the run is
/// `stuck` when it stalls ([`PotentialFieldConfig::stall_window`]), which is the moment to plan
/// globally again ([`follow_with_replanning()`]).
///
/// # Errors
/// [`ReactiveError::EmptyPath`] for no waypoint; [`ReactiveError::NonFinite`] for a NaN
/// waypoint; otherwise as [`potential_field_moving()`] with start `path[0]` and goal `path[last]`.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{follow_path, FollowConfig, MovingCircle};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([8.0, 0.0], [12.0, 12.0]).build().unwrap();
/// // Around the top of the wall, as a global planner would say.
/// let path = [[2.0, 2.0], [6.0, 15.0], [14.0, 15.0], [18.0, 2.0]];
/// let run = follow_path(&world, &[], &path, 0.5, &FollowConfig::default()).unwrap();
/// assert!(run.outcome.is_reached());
/// assert!(run.min_clearance > 0.0);
/// ```
pub fn follow_path(
    world: &World2,
    moving: &[MovingCircle],
    path: &[[f64; 2]],
    radius: f64,
    config: &FollowConfig,
) -> Result<ReactiveRun, ReactiveError> {
    let (first, last) = match (path.first(), path.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return Err(ReactiveError::EmptyPath),
    };
    validate_follow(config, moving)?;
    let scene = Scene { world, moving, radius };
    let (mut trace, _) = scene.begin(first, last)?;
    let path = path_points(path)?;
    let outcome = follow(&scene, &mut trace, &path, config);
    Ok(trace.finish(outcome))
}

/// Global + local planning: asks `replan(position)` for a global path from the robot's
/// position to `goal`, follows it with [`follow_path()`]'s local planner, and whenever the local
/// planner is stuck asks again from where it stopped (the moving obstacles keep moving: the
/// clock runs on), at most [`FollowConfig::max_replans`] times after the first plan. A path that
/// does not start at the position or end at `goal` is extended by straight lines to them.
///
/// Ends `reached`, `step-limit` (over the whole run), `stuck` after the last allowed replan, or
/// `stuck` with [`ReplanRun::plan_failed`] when `replan` returns `None`.
///
/// # Errors
/// As [`follow_path()`] for the config, `start` and `goal`; [`ReactiveError::EmptyPath`] or
/// [`ReactiveError::NonFinite`] when `replan` returns an empty path or a NaN waypoint.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{follow_with_replanning, FollowConfig};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([8.0, 0.0], [12.0, 12.0]).build().unwrap();
/// let mut calls = Vec::new();
/// let result = follow_with_replanning(&world, &[], [2.0, 2.0], [18.0, 2.0], 0.5, &FollowConfig::default(), |from| {
///     calls.push(from);
///     Some(vec![from, [6.0, 15.0], [14.0, 15.0], [18.0, 2.0]]) // a stand-in for A* or RRT
/// })
/// .unwrap();
/// assert!(result.run.outcome.is_reached());
/// assert_eq!((result.plans, calls[0]), (1, [2.0, 2.0]));
/// ```
pub fn follow_with_replanning(
    world: &World2,
    moving: &[MovingCircle],
    start: [f64; 2],
    goal: [f64; 2],
    radius: f64,
    config: &FollowConfig,
    mut replan: impl FnMut([f64; 2]) -> Option<Vec<[f64; 2]>>,
) -> Result<ReplanRun, ReactiveError> {
    validate_follow(config, moving)?;
    let scene = Scene { world, moving, radius };
    let (mut trace, goal) = scene.begin(start, goal)?;
    let mut plans = 0;
    loop {
        let here = trace.position();
        plans += 1;
        let Some(global) = replan(here.to_array()) else {
            let outcome = Outcome::Stuck { at: here.to_array(), step: trace.steps };
            return Ok(ReplanRun { run: trace.finish(outcome), plans, plan_failed: true });
        };
        let mut path = path_points(&global)?;
        if path.is_empty() {
            return Err(ReactiveError::EmptyPath);
        }
        if path[0] != here {
            path.insert(0, here);
        }
        if path[path.len() - 1] != goal {
            path.push(goal);
        }
        let outcome = follow(&scene, &mut trace, &path, config);
        if !matches!(outcome, Outcome::Stuck { .. }) || config.max_replans < plans {
            return Ok(ReplanRun { run: trace.finish(outcome), plans, plan_failed: false });
        }
    }
}

fn validate_follow(config: &FollowConfig, moving: &[MovingCircle]) -> Result<(), ReactiveError> {
    config.moving.validate()?;
    positive("lookahead", config.lookahead)?;
    moving.iter().try_for_each(MovingCircle::validate)
}

fn path_points(path: &[[f64; 2]]) -> Result<Vec<DVec2>, ReactiveError> {
    path.iter().enumerate().map(|(i, p)| finite_point(&format!("waypoint {i}"), *p)).collect()
}

fn follow(scene: &Scene, trace: &mut Trace, path: &[DVec2], config: &FollowConfig) -> Outcome {
    let mut tracker = Tracker::new(path, config.lookahead, config.moving.field.goal_tolerance);
    descend(scene, &config.moving.field, trace, config.moving.time_step, |p| tracker.aim(p))
}

/// Carrot on a polyline: the robot's projection advances monotonically along the path.
struct Tracker<'a> {
    points: &'a [DVec2],
    /// Arc length at each vertex.
    arc: Vec<f64>,
    /// Segment of the current projection.
    segment: usize,
    /// Arc length of the current projection.
    along: f64,
    lookahead: f64,
    tolerance: f64,
}

impl<'a> Tracker<'a> {
    fn new(points: &'a [DVec2], lookahead: f64, tolerance: f64) -> Self {
        let mut arc = Vec::with_capacity(points.len());
        let mut total = 0.0;
        arc.push(0.0);
        for w in points.windows(2) {
            total += w[0].distance(w[1]);
            arc.push(total);
        }
        Tracker { points, arc, segment: 0, along: 0.0, lookahead, tolerance }
    }

    fn total(&self) -> f64 {
        self.arc[self.arc.len() - 1]
    }

    /// The point at arc length `s` (clamped to the path).
    fn point_at(&self, s: f64) -> DVec2 {
        let s = s.clamp(0.0, self.total());
        let k = self.arc.partition_point(|&a| a <= s).clamp(1, self.points.len()) - 1;
        if k + 1 == self.points.len() {
            return self.points[k];
        }
        let len = self.arc[k + 1] - self.arc[k];
        let t = if 0.0 < len { (s - self.arc[k]) / len } else { 0.0 };
        self.points[k].lerp(self.points[k + 1], t)
    }

    fn aim(&mut self, p: DVec2) -> Aim {
        // Project on the segments from the current one up to two lookaheads ahead, keeping the
        // nearest (the earliest on ties) so that a path passing near itself is not skipped.
        let mut best = (p.distance(self.point_at(self.along)), self.segment, self.along);
        for k in self.segment..self.points.len().saturating_sub(1) {
            if self.along + 2.0 * self.lookahead < self.arc[k] {
                break;
            }
            let (a, b) = (self.points[k], self.points[k + 1]);
            let ab = b - a;
            let len2 = ab.length_squared();
            let t = if 0.0 < len2 { ((p - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
            let d = p.distance(a + ab * t);
            let s = self.arc[k] + t * (self.arc[k + 1] - self.arc[k]);
            if d < best.0 && self.along <= s {
                best = (d, k, s);
            }
        }
        (self.segment, self.along) = (best.1, best.2);
        let goal = self.points[self.points.len() - 1];
        let to_goal = p.distance(goal);
        let carrot_at = self.along + self.lookahead;
        let final_leg = self.total() <= carrot_at;
        Aim {
            point: self.point_at(carrot_at),
            remaining: self.total() - self.along + best.0,
            done: to_goal <= self.tolerance,
            max_step: if final_leg { to_goal } else { f64::INFINITY },
        }
    }
}
