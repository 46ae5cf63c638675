//! Sampling-based motion planners over a generic state space of const dimension `D`:
//! [`rrt()`], [`rrt_star()`], [`rrt_connect()`], [`informed_rrt_star()`] and [`bit_star()`].
//!
//! Every planner is a function `planner(space, start, goal, &config, seed)` that returns a
//! [`SamplingResult`]: the path (or `None` when the budget ran out), a [`SamplingStats`] with public
//! fields, and the tree edges when `config.record_tree` is set. Randomness comes from a
//! `ChaCha8Rng` seeded from `seed` inside the call, so the same inputs give the same path on
//! every machine. Nearest and radius queries use kiddo k-d trees.
//!
//! State spaces on pp-geometry: [`DiscSpace`] (disc robot in a `World2`, D = 2),
//! [`SphereSpace`] (sphere robot in a `World3`, D = 3) and [`ArmSpace`] (joint space of a
//! planar N-link arm, D = N); [`shortcut`] shortens a path re-checking every new edge.
//!
//! Every edge of a returned path passed [`StateSpace::motion_valid`]; paths start exactly at
//! `start` and end exactly at `goal` (the goal tolerance only says from how far away a vertex may
//! try the final straight connection).
//!
//! # Nearest neighbours
//! Nearest and radius queries use a kiddo 6 `MutableKdTree` (Euclidean metric). kiddo's `add`
//! fails for good (`UnsplittableBucket`) when a full bucket holds points that all share the
//! split coordinate (repeated or clamped states); such a point goes to a small overflow list
//! that every query also scans linearly, so no vertex is lost and answers stay exact (a unit
//! test adds a lattice column by column, the worst case, and compares with brute force).
//!
//! # Examples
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

mod arm;
mod bit_star;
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
mod tree;

pub use arm::{ArmMotionCheck, ArmSpace};
pub use bit_star::{BitStarConfig, bit_star};
pub use disc2::DiscSpace;
pub use error::SamplingError;
pub use informed::{prolate_hyperspheroid_frame, sample_unit_ball};
pub use informed_rrt_star::{InformedRrtStarConfig, informed_rrt_star};
pub use rrt::{RrtConfig, rrt};
pub use rrt_connect::{RrtConnectConfig, rrt_connect};
pub use rrt_star::{RrtStarConfig, rrt_star, rrt_star_radius};
pub use shortcut::shortcut;
pub use space::{StateSpace, euclidean};
pub use sphere3::SphereSpace;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// A path through a state space: the states in order and the summed edge cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Path<const D: usize> {
    /// The states, from start to goal. Consecutive states are joined by straight motions that
    /// passed [`StateSpace::motion_valid`].
    pub states: Vec<[f64; D]>,
    /// Sum of [`StateSpace::distance`] over the edges (world units, or radians for joint space).
    pub cost: f64,
}

impl<const D: usize> Path<D> {
    /// Builds a path from its states, summing `space.distance` over consecutive pairs.
    ///
    /// # Examples
    /// ```
    /// use pp_sampling::{Path, StateSpace};
    /// struct Open;
    /// impl StateSpace<2> for Open {
    ///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [9.0, 9.0]) }
    ///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
    ///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
    /// }
    /// let p = Path::from_states(&Open, vec![[0.0, 0.0], [3.0, 4.0], [3.0, 6.0]]);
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
    /// Every change of the best solution cost, as `(iteration, cost)`, in order. For the
    /// optimising planners the costs never increase.
    pub cost_history: Vec<(u64, f64)>,
    /// Cost of the returned path (`None` when no path was found).
    pub final_cost: Option<f64>,
}

/// Result of one planner call.
#[derive(Debug, Clone, PartialEq)]
pub struct SamplingResult<const D: usize> {
    /// The path found, or `None` if the budget ran out first.
    pub path: Option<Path<D>>,
    /// Counters and the convergence history.
    pub stats: SamplingStats,
    /// Every (parent, child) edge of the final tree(s); empty unless the config's `record_tree`
    /// is set.
    pub tree_edges: Vec<([f64; D], [f64; D])>,
}

/// Iteration and time budget shared by the planners' loops.
pub(crate) struct Budget {
    started: Instant,
    max_time: Option<Duration>,
    max_iterations: u64,
    calls: std::cell::Cell<u32>,
}

impl Budget {
    pub(crate) fn new(max_iterations: u64, max_time: Option<Duration>) -> Self {
        Self { started: Instant::now(), max_time, max_iterations, calls: std::cell::Cell::new(0) }
    }

    /// Whether iteration `it` (0-based) may run. The clock is read on every 32nd call (not
    /// every 32nd iteration: BIT* may loop over batches without counting an iteration).
    #[inline]
    pub(crate) fn allows(&self, it: u64) -> bool {
        if it >= self.max_iterations {
            return false;
        }
        let calls = self.calls.get();
        self.calls.set(calls.wrapping_add(1));
        match self.max_time {
            Some(t) if calls.is_multiple_of(32) => self.started.elapsed() < t,
            _ => true,
        }
    }

    pub(crate) fn elapsed_us(&self) -> u64 {
        self.started.elapsed().as_micros() as u64
    }
}

/// Checks the start, goal and bounds shared by all planners; returns the bounds.
pub(crate) fn validate_problem<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: &[f64; D],
    goal: &[f64; D],
) -> Result<([f64; D], [f64; D]), SamplingError> {
    let (lo, hi) = space.bounds();
    for (what, v) in [("lower bound", &lo), ("upper bound", &hi), ("start", start), ("goal", goal)] {
        if let Some(axis) = v.iter().position(|x| !x.is_finite()) {
            return Err(SamplingError::NonFinite { what, axis, value: v[axis] });
        }
    }
    if let Some(axis) = (0..D).find(|&i| lo[i] >= hi[i]) {
        return Err(SamplingError::EmptyBounds { axis, lo: lo[axis], hi: hi[axis] });
    }
    for (what, s) in [("start", start), ("goal", goal)] {
        if let Some(axis) = (0..D).find(|&i| s[i] < lo[i] || s[i] > hi[i]) {
            return Err(SamplingError::OutOfBounds { what, state: s.to_vec(), axis, lo: lo[axis], hi: hi[axis] });
        }
        if !space.is_valid(s) {
            return Err(SamplingError::InCollision { what, state: s.to_vec() });
        }
    }
    Ok((lo, hi))
}

pub(crate) fn validate_step(step: f64) -> Result<(), SamplingError> {
    if step.is_finite() && step > 0.0 { Ok(()) } else { Err(SamplingError::InvalidStep(step)) }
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

/// Records the first solution and every change of the best cost.
pub(crate) fn record_cost(stats: &mut SamplingStats, budget: &Budget, it: u64, cost: f64) {
    if stats.first_solution_us.is_none() {
        stats.first_solution_us = Some(budget.elapsed_us());
        stats.first_solution_iteration = Some(it);
    }
    if stats.cost_history.last().is_none_or(|&(_, c)| c != cost) {
        stats.cost_history.push((it, cost));
    }
}
