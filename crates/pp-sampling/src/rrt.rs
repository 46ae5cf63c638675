//! RRT: Rapidly-exploring Random Tree (LaValle 1998, "Rapidly-exploring random trees: a new tool
//! for path planning").

use crate::nn::NearIndex;
use crate::tree::{NO_PARENT, trace_to_root, tree_edges};
use crate::{
    Budget, Checker, SamplingError, SamplingResult, SamplingStats, StatePath, StateSpace, Termination, certify,
    record_cost, resolve_step, sample_box, steer, validate_goal_bias, validate_problem, validate_tolerance,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Parameters of [`rrt()`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtConfig {
    /// Longest edge added in one extension (OMPL's range), in state units (metres, or radians
    /// for joint space); > 0 and at least 10⁻⁹ × the diagonal of the bounds.
    /// Default (`None`): 0.2 × the diagonal of the bounds, OMPL's default
    /// ([`default_step`](crate::default_step)).
    pub step: Option<f64>,
    /// Probability in [0, 1] that a sample is the goal itself. Default: 0.05 (OMPL's).
    pub goal_bias: f64,
    /// A new vertex within this distance of the goal tries a straight connection to the goal,
    /// in state units; ≥ 0, and never more than the step (goal edges obey the step).
    /// Default (`None`): the step.
    pub goal_tolerance: Option<f64>,
    /// When to give up. Default: [`Termination::default_first_solution`] (10⁶ samples or
    /// 10 s); the search also ends at the first solution.
    pub termination: Termination,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for RrtConfig {
    fn default() -> Self {
        Self {
            step: None,
            goal_bias: 0.05,
            goal_tolerance: None,
            termination: Termination::default_first_solution(),
            record_tree: false,
        }
    }
}

/// Plans a path from `start` to `goal` with RRT and returns the first one found.
///
/// Each iteration samples the goal (probability `goal_bias`) or a uniform state in the bounds,
/// finds the nearest vertex (k-d tree), steers at most `step` towards the sample and adds the
/// new state if the motion is valid. The first vertex within `goal_tolerance` (at most the step)
/// of the goal whose straight motion to the goal is valid ends the search. The path is not
/// optimised. Before it is returned, every state and edge of the path is checked again
/// ([`SamplingError::UncertifiedPath`] if that fails, a bug).
///
/// # Input contract
/// `start` and `goal` must be finite, inside the bounds and valid states.
///
/// # Complexity
/// O(n log n) time for n iterations (nearest queries), plus one motion check per iteration;
/// O(n) memory.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, empty bounds, a
/// non-positive step, a goal bias outside [0, 1] or a negative tolerance.
///
/// # Examples
/// ```
/// use pp_sampling::{rrt, RrtConfig, StateSpace};
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
/// }
/// let config = RrtConfig { termination: pp_sampling::Termination::iterations(10_000), ..Default::default() };
/// let r = rrt(&Open, [1.0, 1.0], [9.0, 9.0], &config, 1).unwrap();
/// let path = r.path.unwrap();
/// assert_eq!(path.states.first(), Some(&[1.0, 1.0]));
/// assert_eq!(path.states.last(), Some(&[9.0, 9.0]));
/// assert_eq!(r.stats.final_cost, Some(path.cost));
/// assert!(rrt(&Open, [1.0, 1.0], [11.0, 9.0], &RrtConfig::default(), 1).is_err()); // goal out of bounds
/// ```
pub fn rrt<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &RrtConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    validate_goal_bias(config.goal_bias)?;
    config.termination.validate()?;
    let (lo, hi) = validate_problem(space, &start, &goal)?;
    let step = resolve_step(config.step, &lo, &hi)?;
    let tolerance = config.goal_tolerance.unwrap_or(step);
    validate_tolerance(tolerance)?;
    let tolerance = tolerance.min(step);
    let budget = Budget::new(&config.termination);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut check = Checker::new(space);
    let mut stats = SamplingStats::default();

    let mut pos: Vec<[f64; D]> = vec![start];
    let mut parent: Vec<u32> = vec![NO_PARENT];
    let mut index = NearIndex::new();
    index.add(&start, 0);
    let mut goal_vertex = None;

    if start == goal {
        goal_vertex = Some(0);
    } else if space.distance(&start, &goal) <= tolerance && check.motion(&start, &goal) {
        pos.push(goal);
        parent.push(0);
        goal_vertex = Some(1);
    }

    let mut it = 0;
    while goal_vertex.is_none() && budget.allows(it) {
        it += 1;
        let target = if rng.random::<f64>() < config.goal_bias { goal } else { sample_box(&mut rng, &lo, &hi) };
        let Some((near, d2)) = index.nearest(&target) else { break };
        if d2 == 0.0 {
            continue;
        }
        let from = pos[near as usize];
        let new = steer(&from, &target, d2.sqrt(), step);
        if !check.motion(&from, &new) {
            continue;
        }
        let id = pos.len() as u32;
        pos.push(new);
        parent.push(near);
        index.add(&new, id);
        if new == goal {
            goal_vertex = Some(id);
        } else if space.distance(&new, &goal) <= tolerance && check.motion(&new, &goal) {
            pos.push(goal);
            parent.push(id);
            goal_vertex = Some(id + 1);
        }
    }

    let path = goal_vertex.map(|g| StatePath::from_states(space, trace_to_root(&pos, &parent, g)));
    if let Some(p) = &path {
        certify("rrt", &mut check, p, &start, &goal)?;
        record_cost(&mut stats, &budget, it, p.cost);
        stats.final_cost = Some(p.cost);
    }
    stats.iterations = it;
    stats.tree_size = pos.len();
    stats.collision_checks = check.checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { tree_edges(&pos, &parent) } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}
