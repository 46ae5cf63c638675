//! Reactive planning: artificial potential fields, their local minima and two ways out of them,
//! moving obstacles, and a local planner that follows a global path.
//!
//! | planner | command-line name | function (World2) | function (Grid2) |
//! |---|---|---|---|
//! | artificial potential field | `potential-field` | [`potential_field()`] | [`potential_field_grid()`] |
//! | potential field + random-walk escape | `potential-field-escape` | [`potential_field_escape()`] | [`potential_field_escape_grid()`] |
//! | navigation function (wavefront) | `navigation-function` | [`navigation_function()`] | [`navigation_function_grid()`] |
//!
//! Moving obstacles (circles moving linearly at constant speed) are handled by
//! [`potential_field_moving()`], [`follow_path()`] (a local planner tracking a global path) and
//! [`follow_with_replanning()`] (calls a global planner again whenever the local one is stuck).
//! [`force_field()`] and [`force_field_grid()`] sample the force on a lattice for drawing.
//!
//! Every run returns a [`ReactiveRun`]: the trajectory, an [`Outcome`] (`reached`, `stuck` at a
//! point, `step-limit`), the number of steps, the minimum clearance met and the path length.
//! Not reaching the goal is an outcome, never an error; errors ([`ReactiveError`]) are for bad
//! input. Every run ends: each loop is bounded by a step limit.
//!
//! # The field
//! ```text
//! ρ = |p − goal|,  d = distance from p to the nearest obstacle point − robot radius
//! F_att = −k_att (p − goal)                      ρ ≤ d*
//!       = −d* k_att (p − goal) / ρ               ρ > d*      (conic: |F_att| ≤ d* k_att)
//! F_rep = k_rep (1/d − 1/d0) (1/d²) n            d < d0      (n: the obstacle's outward normal)
//!       = 0                                      d ≥ d0
//! U_att = ½ k_att ρ²  (ρ ≤ d*),   d* k_att ρ − ½ k_att d*²  (ρ > d*)
//! U_rep = ½ k_rep (1/d − 1/d0)²  (d < d0),   0  (d ≥ d0)        F = −∇(U_att + U_rep)
//! ```
//! On a [`World2`](pp_geometry::World2) the nearest obstacle point repels (from
//! [`World2::clearance`](pp_geometry::World2::clearance), exact), on a grid the nearest blocked
//! cell centre (exact distance transform); each moving disc adds its own repulsion.
//!
//! Khatib, "Real-time obstacle avoidance for manipulators and mobile robots", IJRR 5(1), 1986;
//! the conic/quadratic split as in Choset et al., "Principles of Robot Motion", ch. 4.
//!
//! # Examples
//! ```
//! use pp_geometry::World2;
//! use pp_reactive::{navigation_function, potential_field, NavigationConfig, Outcome, PotentialFieldConfig};
//! let world = World2::builder([0.0, 0.0, 30.0, 30.0]).circle([15.0, 15.0], 2.0).build().unwrap();
//! let run = potential_field(&world, [2.0, 2.0], [28.0, 27.0], 0.5, &PotentialFieldConfig::default()).unwrap();
//! assert_eq!(run.outcome, Outcome::Reached);
//! assert!(run.min_clearance > 0.0);
//! let nav = navigation_function(&world, [2.0, 2.0], [28.0, 27.0], 0.5, &NavigationConfig::default()).unwrap();
//! assert_eq!(nav.outcome.name(), "reached");
//! ```

mod error;
pub mod escape;
pub mod force_field;
pub mod moving;
pub mod navigation_function;
pub mod potential_field;

pub use error::ReactiveError;
pub use escape::{EscapeConfig, potential_field_escape, potential_field_escape_grid};
pub use force_field::{ForceField, ForceSample, force_field, force_field_grid};
pub use moving::{
    FollowConfig, MovingCircle, MovingConfig, ReplanRun, follow_path, follow_with_replanning, potential_field_moving,
};
pub use navigation_function::{MAX_FIELD_CELLS, NavigationConfig, navigation_function, navigation_function_grid};
pub use potential_field::{PotentialFieldConfig, potential_field, potential_field_grid};

use glam::DVec2;

/// The command-line names of this crate's planners, in the order of the table above:
/// `potential-field`, `potential-field-escape`, `navigation-function`.
///
/// # Examples
/// ```
/// assert_eq!(pp_reactive::PLANNER_NAMES, ["potential-field", "potential-field-escape", "navigation-function"]);
/// ```
pub const PLANNER_NAMES: [&str; 3] = ["potential-field", "potential-field-escape", "navigation-function"];

/// How a reactive run ended.
///
/// # Examples
/// ```
/// use pp_reactive::Outcome;
/// let stuck = Outcome::Stuck { at: [1.0, 2.0], step: 40 };
/// assert_eq!(stuck.name(), "stuck");
/// assert_eq!(stuck.stuck_at(), Some([1.0, 2.0]));
/// assert_eq!(Outcome::Reached.name(), "reached");
/// assert_eq!(Outcome::StepLimit.name(), "step-limit");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The robot came within the goal tolerance of the goal.
    Reached,
    /// The robot is caught in a local minimum: the progress test failed (no improvement over
    /// the stall window, which also catches oscillation) or the force vanished; or, for the
    /// navigation function and the replanning loop, no path exists.
    Stuck {
        /// Where the robot was when the run stopped (cell coordinates `[x, y]` on a grid).
        at: [f64; 2],
        /// The step count at that moment.
        step: usize,
    },
    /// The step limit ran out before the goal was reached or a minimum was detected.
    StepLimit,
}

impl Outcome {
    /// The stable name used on the command line and in jsonl records: `reached`, `stuck`,
    /// `step-limit`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Stuck { .. } => "stuck",
            Outcome::StepLimit => "step-limit",
        }
    }

    /// Where the robot got stuck, if it did.
    #[must_use]
    pub fn stuck_at(&self) -> Option<[f64; 2]> {
        match self {
            Outcome::Stuck { at, .. } => Some(*at),
            _ => None,
        }
    }

    /// Whether the goal was reached.
    #[must_use]
    pub fn is_reached(&self) -> bool {
        matches!(self, Outcome::Reached)
    }
}

/// The result of a reactive run. Plain data.
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{potential_field, PotentialFieldConfig};
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).build().unwrap();
/// let run = potential_field(&world, [1.0, 1.0], [9.0, 1.0], 0.0, &PotentialFieldConfig::default()).unwrap();
/// assert!(run.outcome.is_reached());
/// assert_eq!(run.trajectory.len(), run.steps + 1);
/// assert!((run.path_length - 7.5).abs() < 1e-9); // straight on, stopping 0.5 short (the tolerance)
/// assert_eq!(run.min_clearance, f64::INFINITY);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ReactiveRun {
    /// Positions from the start, one per step (`steps + 1` points). World coordinates, or cell
    /// coordinates `[x, y]` (cell centres) for the grid planners.
    pub trajectory: Vec<[f64; 2]>,
    /// How the run ended.
    pub outcome: Outcome,
    /// Number of moves made (random-walk moves included).
    pub steps: usize,
    /// Smallest distance from the robot's boundary to an obstacle met along the run (distance
    /// from the centre minus the robot radius), in world units (cells on a grid). On a
    /// [`World2`](pp_geometry::World2) it is exact along every straight move (continuous, not only at the
    /// visited points); moving obstacles are included at their positions during each move. On a
    /// grid it is taken at the visited cell centres (distance to the nearest blocked cell centre).
    /// `f64::INFINITY` when there is no obstacle.
    pub min_clearance: f64,
    /// Sum of the lengths of the moves (world units, cells on a grid).
    pub path_length: f64,
}

/// The trajectory being built, with its running statistics.
#[derive(Debug, Clone)]
pub(crate) struct Trace {
    trajectory: Vec<[f64; 2]>,
    steps: usize,
    min_clearance: f64,
    path_length: f64,
    /// Simulated time in seconds (moving obstacles only).
    time: f64,
}

impl Trace {
    fn new(start: DVec2, clearance: f64) -> Self {
        Trace { trajectory: vec![start.to_array()], steps: 0, min_clearance: clearance, path_length: 0.0, time: 0.0 }
    }

    fn position(&self) -> DVec2 {
        // Cannot fail: a trace starts with one point and only grows.
        DVec2::from_array(*self.trajectory.last().expect("a trace is never empty"))
    }

    /// Appends a move to `next` whose minimum clearance along the way is `clearance`, taking
    /// `dt` seconds.
    fn push(&mut self, next: DVec2, clearance: f64, dt: f64) {
        self.path_length += self.position().distance(next);
        self.trajectory.push(next.to_array());
        self.steps += 1;
        self.min_clearance = self.min_clearance.min(clearance);
        self.time += dt;
    }

    fn finish(self, outcome: Outcome) -> ReactiveRun {
        ReactiveRun {
            trajectory: self.trajectory,
            outcome,
            steps: self.steps,
            min_clearance: self.min_clearance,
            path_length: self.path_length,
        }
    }
}

/// Stalled-progress detector: fires when `window` consecutive checks pass without the progress
/// measure (smaller is better) dropping below its best by at least `min_progress`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Stall {
    best: f64,
    checks_since_best: usize,
    window: usize,
    min_progress: f64,
}

impl Stall {
    fn new(window: usize, min_progress: f64) -> Self {
        Stall { best: f64::INFINITY, checks_since_best: 0, window, min_progress }
    }

    /// Records the current measure; returns `true` when progress has stalled.
    fn stalled(&mut self, measure: f64) -> bool {
        if measure <= self.best - self.min_progress || self.best == f64::INFINITY {
            self.best = measure;
            self.checks_since_best = 0;
            return false;
        }
        self.checks_since_best += 1;
        self.window <= self.checks_since_best
    }
}

/// Attractive force towards `goal` (quadratic within `d*`, conic beyond).
fn attraction(p: DVec2, goal: DVec2, gain: f64, conic_distance: f64) -> DVec2 {
    let v = p - goal;
    let rho = v.length();
    if rho <= conic_distance { -gain * v } else { -conic_distance * gain * v / rho }
}

/// Attractive potential, the integral of [`attraction`].
fn attraction_potential(rho: f64, gain: f64, conic_distance: f64) -> f64 {
    if rho <= conic_distance {
        0.5 * gain * rho * rho
    } else {
        conic_distance * gain * rho - 0.5 * gain * conic_distance * conic_distance
    }
}

/// Magnitude of the repulsive force at clearance `d > 0`: `k (1/d − 1/d0) / d²` within `d0`.
fn repulsion(d: f64, gain: f64, radius: f64) -> f64 {
    if d < radius { gain * (1.0 / d - 1.0 / radius) / (d * d) } else { 0.0 }
}

/// Repulsive potential `½ k (1/d − 1/d0)²` within `d0` (infinite at `d ≤ 0`).
fn repulsion_potential(d: f64, gain: f64, radius: f64) -> f64 {
    if d <= 0.0 {
        f64::INFINITY
    } else if d < radius {
        let s = 1.0 / d - 1.0 / radius;
        0.5 * gain * s * s
    } else {
        0.0
    }
}

/// Checks that both coordinates of a point are finite.
fn finite_point(what: &str, p: [f64; 2]) -> Result<DVec2, ReactiveError> {
    match p.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(ReactiveError::NonFinite { what: what.to_string(), value }),
        None => Ok(DVec2::from_array(p)),
    }
}

/// Checks that a parameter is a finite number `> 0`.
fn positive(name: &'static str, value: f64) -> Result<(), ReactiveError> {
    if value.is_finite() && 0.0 < value {
        Ok(())
    } else {
        Err(ReactiveError::InvalidParameter { name, value, expected: "a finite number > 0" })
    }
}

/// Checks that a parameter is a finite number `≥ 0`.
fn non_negative(name: &'static str, value: f64) -> Result<(), ReactiveError> {
    if value.is_finite() && 0.0 <= value {
        Ok(())
    } else {
        Err(ReactiveError::InvalidParameter { name, value, expected: "a finite number >= 0" })
    }
}

/// Checks that a count is at least 1.
fn at_least_one(name: &'static str, value: usize) -> Result<(), ReactiveError> {
    if value == 0 { Err(ReactiveError::InvalidParameter { name, value: 0.0, expected: "at least 1" }) } else { Ok(()) }
}
