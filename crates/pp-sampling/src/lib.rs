//! Sampling-based motion planners over a generic state space of const dimension `D`:
//! [`rrt()`], [`rrt_star()`], [`rrt_connect()`], [`informed_rrt_star()`], [`bit_star()`] and
//! [`abit_star()`]; for car-like robots on Dubins and Reeds–Shepp curves, [`car_rrt()`],
//! [`car_rrt_star()`], [`car_rrt_connect()`] and [`car_bit_star()`] over a [`CurveSpace`] such
//! as [`CarSpace`].
//!
//! Every planner is a function `planner(space, start, goal, &config, seed)` that returns a
//! [`SamplingResult`]: the path (or `None` when the budget ran out), a [`SamplingStats`] with public
//! fields, and the tree edges when `config.record_tree` is set. Randomness comes from a
//! `ChaCha8Rng` seeded from `seed` inside the call, so the same inputs give the same path on
//! every machine. Nearest and radius queries use kiddo k-d trees.
//!
//! State spaces on pp-geometry: [`DiscSpace`] (disc robot in a `World2`, D = 2),
//! [`SphereSpace`] (sphere robot in a `World3`, D = 3), [`VoxelSpace`] (sphere or point
//! robot among the occupied voxels of a `VoxelWorld`, D = 3) and [`ArmSpace`] (joint space of a
//! planar N-link arm, D = N); [`shortcut`] shortens a path re-checking every new edge.
//!
//! Every planner takes a [`Termination`] (iteration cap, time budget, cost threshold, cancel
//! flag, callback). The anytime planners (RRT*, Informed RRT*, BIT*, ABIT*) use all of it and
//! return their best path; RRT and RRT-Connect stop at their first. Steps default to OMPL's
//! range, 0.2 × the longest extent of the space (the diagonal of the bounds,
//! [`default_step`]), in every space.
//!
//! Every returned path is checked again before it is returned, in release builds too: every
//! state inside the bounds and valid by [`StateSpace::is_valid`], every edge valid by
//! [`StateSpace::motion_valid`] (counted in [`SamplingStats::collision_checks`]); a failure is
//! a bug and comes back as [`SamplingError::UncertifiedPath`], never as a path. Paths start
//! exactly at `start` and end exactly at `goal` (the goal tolerance only says from how far away
//! a vertex may try the final straight connection).
//!
//! # Nearest neighbours
//! Nearest and radius queries use a kiddo 6 `MutableKdTree` (Euclidean metric). kiddo's `add`
//! fails for good (`UnsplittableBucket`) when a full bucket holds points that all share the
//! split coordinate (repeated or clamped states); such a point goes to a small overflow list
//! that every query also scans linearly, so no vertex is lost and answers stay exact (a unit
//! test adds a lattice column by column, the worst case, and compares with brute force).
//!
//! # Examples
//! A disc robot of radius 0.3 in a `pp_geometry::World2` with a wall and a gap, planned by
//! RRT-Connect with its defaults (step 0.2 × the diagonal of the world, exact swept-disc
//! motion checks):
//! ```
//! use pp_geometry::World2;
//! use pp_sampling::{DiscSpace, RrtConnectConfig, rrt_connect};
//! let world = World2::builder([0.0, 0.0, 10.0, 10.0])
//!     .rect([4.5, 0.0], [5.5, 4.0]).rect([4.5, 6.0], [5.5, 10.0]).build().unwrap();
//! let space = DiscSpace::new(&world, 0.3).unwrap();
//! let result = rrt_connect(&space, [1.0, 5.0], [9.0, 1.0], &RrtConnectConfig::default(), 7).unwrap();
//! let path = result.path.expect("the gap is wide enough");
//! assert_eq!((path.states[0], *path.states.last().unwrap()), ([1.0, 5.0], [9.0, 1.0]));
//! assert!(path.states.windows(2).all(|w| world.segment_valid(w[0], w[1], 0.3)));
//! ```
//!
//! Your own robot implements [`StateSpace`] in a few lines:
//! ```
//! use pp_sampling::{rrt_connect, RrtConnectConfig, StateSpace};
//! /// 10 x 10 square with the wall x in [4, 6], y < 8: the robot must go around its top.
//! struct Wall;
//! impl StateSpace<2> for Wall {
//!     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
//!     fn is_valid(&self, s: &[f64; 2]) -> bool { !(s[0] >= 4.0 && s[0] <= 6.0 && s[1] <= 8.0) }
//!     fn motion_valid(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
//!         // dense enough for this example; real spaces use exact swept checks
//!         (0..=100).all(|k| self.is_valid(&self.interpolate(a, b, k as f64 / 100.0)))
//!     }
//! }
//! let result = rrt_connect(&Wall, [1.0, 1.0], [9.0, 1.0], &RrtConnectConfig::default(), 7).unwrap();
//! let path = result.path.expect("solvable");
//! assert_eq!(path.states[0], [1.0, 1.0]);
//! assert_eq!(*path.states.last().unwrap(), [9.0, 1.0]);
//! assert!(path.cost >= 2.0 * (3.0f64.hypot(7.0))); // cannot be shorter than going over the wall top
//! ```

mod abit_star;
mod arm;
mod bit_star;
mod car;
mod car_bit_star;
mod car_rrt;
mod car_rrt_connect;
mod car_rrt_star;
mod disc2;
mod error;
mod informed;
mod informed_rrt_star;
mod nn;
mod rrt;
mod rrt_connect;
mod rrt_star;
mod shortcut;
mod space;
mod sphere3;
mod termination;
mod tree;
mod voxel3;

pub use abit_star::{AbitStarConfig, abit_star};
pub use arm::{ArmMotionCheck, ArmSpace};
pub use bit_star::{BitStarConfig, bit_star};
pub use car::{CarSpace, CurveKind, CurveSpace, car_default_step, car_path_curves};
pub use car_bit_star::car_bit_star;
pub use car_rrt::{CarRrtConfig, car_rrt};
pub use car_rrt_connect::{CarRrtConnectConfig, car_rrt_connect};
pub use car_rrt_star::{CarRrtStarConfig, car_rrt_star};
pub use disc2::DiscSpace;
pub use error::SamplingError;
pub use informed::{prolate_hyperspheroid_frame, sample_unit_ball};
pub use informed_rrt_star::{InformedRrtStarConfig, informed_rrt_star};
pub use rrt::{RrtConfig, rrt};
pub use rrt_connect::{RrtConnectConfig, rrt_connect};
pub use rrt_star::{Neighbourhood, RrtStarConfig, rrt_star, rrt_star_k, rrt_star_radius};
pub use shortcut::shortcut;
pub use space::{StateSpace, euclidean};
pub use sphere3::SphereSpace;
pub use termination::{StopCallback, Termination};
pub use voxel3::VoxelSpace;

pub(crate) use termination::Budget;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// A path through a state space: the states in order and the summed edge cost.
#[derive(Debug, Clone, PartialEq)]
pub struct StatePath<const D: usize> {
    /// The states, from start to goal. Consecutive states are joined by straight motions that
    /// passed [`StateSpace::motion_valid`].
    pub states: Vec<[f64; D]>,
    /// Sum of [`StateSpace::distance`] over the edges (world units, or radians for joint space).
    pub cost: f64,
}

impl<const D: usize> StatePath<D> {
    /// Builds a path from its states, summing `space.distance` over consecutive pairs.
    ///
    /// # Examples
    /// ```
    /// use pp_sampling::{StatePath, StateSpace};
    /// struct Open;
    /// impl StateSpace<2> for Open {
    ///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [9.0, 9.0]) }
    ///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
    ///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
    /// }
    /// let p = StatePath::from_states(&Open, vec![[0.0, 0.0], [3.0, 4.0], [3.0, 6.0]]);
    /// assert_eq!(p.cost, 7.0);
    /// ```
    pub fn from_states<S: StateSpace<D> + ?Sized>(space: &S, states: Vec<[f64; D]>) -> Self {
        let cost = states.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        Self { states, cost }
    }
}

/// What a planner run did. Plain data for the comparison harness and convergence plots.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SamplingStats {
    /// Iterations run: samples drawn (RRT, RRT*, Informed RRT*, RRT-Connect) or edges taken from
    /// the edge queue (BIT*).
    pub iterations: u64,
    /// Vertices in the tree(s) at the end (both trees for RRT-Connect; BIT* counts connected
    /// vertices only).
    pub tree_size: usize,
    /// Calls to [`StateSpace::is_valid`] plus calls to [`StateSpace::motion_valid`].
    pub collision_checks: u64,
    /// Wall-clock time of the whole call, in microseconds.
    pub time_us: u64,
    /// Wall-clock time until the first solution was found, in microseconds (`None`: never).
    pub first_solution_us: Option<u64>,
    /// Iteration at which the first solution was found (`None`: never).
    pub first_solution_iteration: Option<u64>,
    /// Every change of the best solution cost, with the iteration and the time it happened,
    /// in order. For the optimising planners the costs never increase, and neither the
    /// iterations nor the times decrease.
    pub cost_history: Vec<CostPoint>,
    /// Cost of the returned path (`None` when no path was found).
    pub final_cost: Option<f64>,
    /// Vertices freed by pruning (Informed RRT*, BIT*, ABIT*; 0 for the others).
    pub pruned_vertices: u64,
}

/// One change of the best solution cost during a run (an entry of
/// [`SamplingStats::cost_history`]), for cost-against-time and cost-against-iteration plots.
///
/// # Examples
/// ```
/// use pp_sampling::{rrt_star, RrtStarConfig, StateSpace, Termination};
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, a: &[f64; 2], _b: &[f64; 2]) -> bool { a[1] > 6.0 || a[0] < 1.5 }
/// }
/// let config = RrtStarConfig { termination: Termination::iterations(500), ..Default::default() };
/// let r = rrt_star(&Open, [1.0, 1.0], [9.0, 1.0], &config, 1).unwrap();
/// let h = &r.stats.cost_history;
/// assert!(!h.is_empty());
/// assert!(h.windows(2).all(|w| w[1].cost < w[0].cost && w[1].time_us >= w[0].time_us && w[1].iteration >= w[0].iteration));
/// assert_eq!(h.last().map(|p| p.cost), r.stats.final_cost);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CostPoint {
    /// Iterations run when the cost changed.
    pub iteration: u64,
    /// Wall-clock time since the call started, in microseconds.
    pub time_us: u64,
    /// The new best cost.
    pub cost: f64,
}

/// Result of one planner call.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplingResult<const D: usize> {
    /// The path found, or `None` if the budget ran out first.
    pub path: Option<StatePath<D>>,
    /// Counters and the convergence history.
    pub stats: SamplingStats,
    /// Every (parent, child) edge of the final tree(s); empty unless the config's `record_tree`
    /// is set.
    pub tree_edges: Vec<([f64; D], [f64; D])>,
}

/// Checks the start, goal and bounds shared by all planners; returns the bounds.
pub(crate) fn validate_problem<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: &[f64; D],
    goal: &[f64; D],
) -> Result<([f64; D], [f64; D]), SamplingError> {
    let (lo, hi) = space.bounds();
    validate_states(&lo, &hi, start, goal, D, |s| space.is_valid(s))?;
    Ok((lo, hi))
}

/// The checks of [`validate_problem`] on given bounds: everything finite, the bounds a
/// non-empty box, start and goal inside it on the first `bounded_axes` axes (a car's heading
/// is not bounded) and valid.
pub(crate) fn validate_states<const D: usize>(
    lo: &[f64; D],
    hi: &[f64; D],
    start: &[f64; D],
    goal: &[f64; D],
    bounded_axes: usize,
    is_valid: impl Fn(&[f64; D]) -> bool,
) -> Result<(), SamplingError> {
    for (what, v) in [("lower bound", lo), ("upper bound", hi), ("start", start), ("goal", goal)] {
        if let Some(axis) = v.iter().position(|x| !x.is_finite()) {
            return Err(SamplingError::NonFinite { what, axis, value: v[axis] });
        }
    }
    if let Some(axis) = (0..D).find(|&i| lo[i] >= hi[i]) {
        return Err(SamplingError::EmptyBounds { axis, lo: lo[axis], hi: hi[axis] });
    }
    for (what, s) in [("start", start), ("goal", goal)] {
        if let Some(axis) = (0..bounded_axes).find(|&i| s[i] < lo[i] || s[i] > hi[i]) {
            return Err(SamplingError::OutOfBounds { what, state: s.to_vec(), axis, lo: lo[axis], hi: hi[axis] });
        }
        if !is_valid(s) {
            return Err(SamplingError::InCollision { what, state: s.to_vec() });
        }
    }
    Ok(())
}

/// The default steering step, OMPL's default range: 0.2 × the longest extent of the space,
/// which for a box is its diagonal `‖hi − lo‖` (OMPL's `getMaximumExtent`, the longest
/// distance between two states; `SelfConfig::configurePlannerRange` takes a fifth of it).
///
/// # Examples
/// ```
/// assert_eq!(pp_sampling::default_step(&[0.0, 0.0], &[30.0, 40.0]), 10.0);
/// ```
pub fn default_step<const D: usize>(lo: &[f64; D], hi: &[f64; D]) -> f64 {
    0.2 * longest_extent(lo, hi)
}

/// The longest distance between two states of the box: its diagonal.
pub(crate) fn longest_extent<const D: usize>(lo: &[f64; D], hi: &[f64; D]) -> f64 {
    euclidean(lo, hi)
}

/// The smallest step accepted, as a fraction of the longest extent: a smaller one would make
/// RRT-Connect's CONNECT add more than 10⁹ vertices to cross the space.
pub(crate) const MIN_STEP_FRACTION: f64 = 1e-9;

/// The step to use: the explicit one (validated: finite, > 0 and at least 10⁻⁹ × the longest
/// extent) or the default [`default_step`].
pub(crate) fn resolve_step<const D: usize>(
    step: Option<f64>,
    lo: &[f64; D],
    hi: &[f64; D],
) -> Result<f64, SamplingError> {
    let extent = longest_extent(lo, hi);
    match step {
        None => Ok(default_step(lo, hi)),
        Some(s) if s.is_finite() && s > 0.0 && s >= MIN_STEP_FRACTION * extent => Ok(s),
        Some(s) => Err(SamplingError::InvalidStep(s)),
    }
}

pub(crate) fn validate_goal_bias(bias: f64) -> Result<(), SamplingError> {
    if (0.0..=1.0).contains(&bias) { Ok(()) } else { Err(SamplingError::InvalidGoalBias(bias)) }
}

pub(crate) fn validate_tolerance(tol: f64) -> Result<(), SamplingError> {
    if tol.is_finite() && tol >= 0.0 { Ok(()) } else { Err(SamplingError::InvalidGoalTolerance(tol)) }
}

pub(crate) fn validate_positive(name: &'static str, value: f64) -> Result<(), SamplingError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SamplingError::InvalidParameter { name, value, expected: "finite and > 0" })
    }
}

/// A uniform sample in the box `[lo, hi]`.
#[inline]
pub(crate) fn sample_box<const D: usize>(rng: &mut ChaCha8Rng, lo: &[f64; D], hi: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|i| lo[i] + (hi[i] - lo[i]) * rng.random::<f64>())
}

/// The state at most `step` from `from` on the straight line towards `to`.
#[inline]
pub(crate) fn steer<const D: usize>(from: &[f64; D], to: &[f64; D], dist: f64, step: f64) -> [f64; D] {
    if dist <= step {
        *to
    } else {
        let t = step / dist;
        std::array::from_fn(|i| from[i] + (to[i] - from[i]) * t)
    }
}

/// Wraps a space and counts its collision checks.
pub(crate) struct Checker<'a, S: ?Sized> {
    pub(crate) space: &'a S,
    pub(crate) checks: u64,
}

impl<'a, S: ?Sized> Checker<'a, S> {
    pub(crate) fn new(space: &'a S) -> Self {
        Self { space, checks: 0 }
    }

    #[inline]
    pub(crate) fn state<const D: usize>(&mut self, s: &[f64; D]) -> bool
    where
        S: StateSpace<D>,
    {
        self.checks += 1;
        self.space.is_valid(s)
    }

    #[inline]
    pub(crate) fn motion<const D: usize>(&mut self, a: &[f64; D], b: &[f64; D]) -> bool
    where
        S: StateSpace<D>,
    {
        self.checks += 1;
        self.space.motion_valid(a, b)
    }
}

/// Re-checks a path before it is returned, in release builds too: every state inside the
/// bounds and valid, every edge valid by [`StateSpace::motion_valid`], the ends at `start` and
/// `goal`. A failure is a bug of the planner (or a space whose checks disagree with themselves),
/// reported as [`SamplingError::UncertifiedPath`]. The checks are counted in `check`.
pub(crate) fn certify<const D: usize, S: StateSpace<D> + ?Sized>(
    planner: &'static str,
    check: &mut Checker<'_, S>,
    path: &StatePath<D>,
    start: &[f64; D],
    goal: &[f64; D],
) -> Result<(), SamplingError> {
    certify_ending(planner, check, path, start, "the path does not end at the goal", |s| s == goal)
}

/// [`certify`] with the end tested by `ends_ok` (a goal region) instead of equality with a goal.
pub(crate) fn certify_ending<const D: usize, S: StateSpace<D> + ?Sized>(
    planner: &'static str,
    check: &mut Checker<'_, S>,
    path: &StatePath<D>,
    start: &[f64; D],
    bad_end: &'static str,
    ends_ok: impl Fn(&[f64; D]) -> bool,
) -> Result<(), SamplingError> {
    let (lo, hi) = check.space.bounds();
    let fail = |index: usize, reason: &'static str| SamplingError::UncertifiedPath { planner, index, reason };
    if path.states.first() != Some(start) {
        return Err(fail(0, "the path does not start at the start"));
    }
    if !path.states.last().is_some_and(&ends_ok) {
        return Err(fail(path.states.len().saturating_sub(1), bad_end));
    }
    for (k, s) in path.states.iter().enumerate() {
        if (0..D).any(|i| !(s[i] >= lo[i] && s[i] <= hi[i])) {
            return Err(fail(k, "a state is outside the bounds"));
        }
        if !check.state(s) {
            return Err(fail(k, "a state is in collision"));
        }
    }
    for (k, w) in path.states.windows(2).enumerate() {
        if !check.motion(&w[0], &w[1]) {
            return Err(fail(k, "an edge is in collision"));
        }
    }
    Ok(())
}

/// Records the first solution and every change of the best cost.
pub(crate) fn record_cost(stats: &mut SamplingStats, budget: &Budget, it: u64, cost: f64) {
    if stats.first_solution_us.is_none() {
        stats.first_solution_us = Some(budget.elapsed_us());
        stats.first_solution_iteration = Some(it);
    }
    if stats.cost_history.last().is_none_or(|p| p.cost != cost) {
        stats.cost_history.push(CostPoint { iteration: it, time_us: budget.elapsed_us(), cost });
    }
}
