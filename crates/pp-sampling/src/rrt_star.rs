//! RRT* (Karaman & Frazzoli 2011, "Sampling-based algorithms for optimal motion planning"), and
//! the loop it shares with Informed RRT*.

use crate::informed::{InformedSampler, unit_ball_volume};
use crate::nn::NearIndex;
use crate::tree::{CostTree, NO_PARENT};
use crate::{
    Budget, Checker, Path, SamplingError, SamplingResult, SamplingStats, StateSpace, record_cost, sample_box, steer,
    validate_goal_bias, validate_positive, validate_problem, validate_step, validate_tolerance,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// Parameters of [`rrt_star()`] and [`informed_rrt_star()`](crate::informed_rrt_star).
#[derive(Debug, Clone, PartialEq)]
pub struct RrtStarConfig {
    /// Longest edge added in one extension (η in Karaman & Frazzoli), in state units (metres,
    /// or radians for joint space). Must be > 0. Default: 1.0.
    pub step: f64,
    /// Probability in [0, 1] that a sample is the goal itself. Default: 0.1.
    pub goal_bias: f64,
    /// A vertex within this distance of the goal tries a straight connection to the goal, in
    /// state units; ≥ 0. Default: 1.0.
    pub goal_tolerance: f64,
    /// Most samples drawn. Default: 10 000.
    pub max_iterations: u64,
    /// Wall-clock budget (`None`: unlimited). Default: `None`.
    pub max_time: Option<Duration>,
    /// Factor (> 0) on the smallest γ of the radius formula that guarantees asymptotic
    /// optimality, see [`rrt_star_radius`]. Default: 1.1 (OMPL's `rewire_factor`).
    pub rewire_factor: f64,
    /// Cap on the rewiring radius as a multiple of `step` (> 0). Default: 1.0, the cap η of
    /// Karaman & Frazzoli (and OMPL).
    pub radius_cap_steps: f64,
    /// Return as soon as a first solution exists instead of optimising until the budget is
    /// spent. Default: false.
    pub stop_at_first_solution: bool,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for RrtStarConfig {
    fn default() -> Self {
        Self {
            step: 1.0,
            goal_bias: 0.1,
            goal_tolerance: 1.0,
            max_iterations: 10_000,
            max_time: None,
            rewire_factor: 1.1,
            radius_cap_steps: 1.0,
            stop_at_first_solution: false,
            record_tree: false,
        }
    }
}

/// The RRT* rewiring radius for a tree of `n_vertices` vertices in dimension `dimension`:
///
/// ```text
/// r(n) = min(max_radius, γ · (ln n / n)^(1/d)),
/// γ    = rewire_factor · 2 · (1 + 1/d)^(1/d) · (μ(X_free) / ζ_d)^(1/d)
/// ```
///
/// where μ(X_free) is `free_measure` (the free-space volume) and ζ_d the volume of the unit
/// d-ball. With `rewire_factor > 1` this γ exceeds γ*_RRT* of Karaman & Frazzoli (2011, Thm. 38),
/// which makes RRT* asymptotically optimal; it is also OMPL's formula. For n < 2 the result is
/// `max_radius`.
///
/// # Examples
/// ```
/// // 100 vertices in a 10 x 10 square: γ = 1.1 · 2 · √1.5 · √(100/π) ≈ 15.2, r ≈ 15.2 · √(ln 100 / 100) ≈ 3.26
/// let r = pp_sampling::rrt_star_radius(100, 2, 100.0, 1.1, 10.0);
/// assert!((r - 3.2627).abs() < 1e-3);
/// assert_eq!(pp_sampling::rrt_star_radius(100, 2, 100.0, 1.1, 2.0), 2.0); // capped
/// ```
pub fn rrt_star_radius(
    n_vertices: usize,
    dimension: usize,
    free_measure: f64,
    rewire_factor: f64,
    max_radius: f64,
) -> f64 {
    if n_vertices < 2 || dimension == 0 {
        return max_radius;
    }
    let d = dimension as f64;
    let gamma = rewire_factor
        * 2.0
        * (1.0 + 1.0 / d).powf(1.0 / d)
        * (free_measure / unit_ball_volume(dimension)).powf(1.0 / d);
    let n = n_vertices as f64;
    (gamma * (n.ln() / n).powf(1.0 / d)).min(max_radius)
}

/// Plans a path from `start` to `goal` with RRT* and keeps improving it until the budget is
/// spent (or until the first solution with `stop_at_first_solution`, or until the solution
/// costs `distance(start, goal)`, a lower bound on every path: it first tries the straight
/// motion from start to goal).
///
/// Each iteration steers at most `step` from the nearest vertex towards a sample (the goal
/// with probability `goal_bias`, else uniform), then, among the vertices within the radius of
/// [`rrt_star_radius`] (n = vertices + 1, max radius `step · radius_cap_steps`, μ from
/// [`StateSpace::free_measure`]), picks the parent that gives the cheapest valid connection
/// (choose-parent) and reconnects every neighbour that becomes cheaper through the new vertex
/// (rewire; descendants' costs follow). Vertices within `goal_tolerance` of the goal whose
/// straight motion to the goal is valid are goal candidates; the best solution is the cheapest
/// candidate plus its final edge, re-evaluated after every rewire, so the recorded costs
/// ([`SamplingStats::cost_history`]) never increase.
///
/// # Input contract
/// `start` and `goal` must be finite, inside the bounds and valid states.
///
/// # Complexity
/// O(n log n) expected time for n iterations (k-d tree queries with O(log n) neighbours); each
/// iteration does O(log n) motion checks. O(n) memory.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, empty bounds, a
/// non-positive step, goal bias outside [0, 1], negative tolerance, or a non-positive
/// `rewire_factor` / `radius_cap_steps`.
///
/// # Examples
/// ```
/// use pp_sampling::{rrt_star, RrtStarConfig, StateSpace};
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
/// }
/// let config = RrtStarConfig { max_iterations: 2000, ..RrtStarConfig::default() };
/// let r = rrt_star(&Open, [1.0, 1.0], [9.0, 1.0], &config, 3).unwrap();
/// let cost = r.path.unwrap().cost;
/// assert!(cost >= 8.0 && cost < 8.5); // close to the straight line of length 8
/// assert!(r.stats.cost_history.windows(2).all(|w| w[1].1 <= w[0].1));
/// ```
pub fn rrt_star<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &RrtStarConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    rrt_star_loop(space, start, goal, config, seed, false)
}

/// The RRT* loop; `informed` switches sampling to the informed set once a solution exists.
pub(crate) fn rrt_star_loop<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &RrtStarConfig,
    seed: u64,
    informed: bool,
) -> Result<SamplingResult<D>, SamplingError> {
    validate_step(config.step)?;
    validate_goal_bias(config.goal_bias)?;
    validate_tolerance(config.goal_tolerance)?;
    validate_positive("rewire_factor", config.rewire_factor)?;
    validate_positive("radius_cap_steps", config.radius_cap_steps)?;
    let (lo, hi) = validate_problem(space, &start, &goal)?;
    let budget = Budget::new(config.max_iterations, config.max_time);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut check = Checker::new(space);
    let mut stats = SamplingStats::default();
    let sampler = InformedSampler::new(start, goal, lo, hi);
    let free_measure = space.free_measure();
    let max_radius = config.step * config.radius_cap_steps;

    let mut tree = CostTree::new();
    tree.push(start, NO_PARENT, 0.0);
    let mut index = NearIndex::new();
    index.add(&start, 0);
    // Vertices with a valid straight motion to the goal, and the length of that motion.
    let mut candidates: Vec<(u32, f64)> = Vec::new();
    let mut best: Option<(u32, f64)> = None;
    let mut near: Vec<(u32, f64)> = Vec::new();

    // Any path costs at least distance(start, goal) (triangle inequality); once the best
    // solution costs that, nothing can improve it. The straight motion is tried first.
    let lower_bound = space.distance(&start, &goal);
    if start == goal {
        candidates.push((0, 0.0));
    } else if check.motion(&start, &goal) {
        candidates.push((0, lower_bound));
    }
    let mut it = 0;
    let mut candidates_changed = !candidates.is_empty();
    loop {
        if candidates_changed {
            let new_best =
                candidates.iter().map(|&(v, d)| (v, tree.cost[v as usize] + d)).min_by(|a, b| a.1.total_cmp(&b.1));
            if new_best.map(|b| b.1) != best.map(|b| b.1) {
                record_cost(&mut stats, &budget, it, new_best.map_or(f64::INFINITY, |b| b.1));
            }
            best = new_best;
        }
        let optimal = best.is_some_and(|b| b.1 <= lower_bound);
        if optimal || (config.stop_at_first_solution && best.is_some()) || !budget.allows(it) {
            break;
        }
        it += 1;
        candidates_changed = false;
        let c_best = best.map_or(f64::INFINITY, |b| b.1);
        let target = if rng.random::<f64>() < config.goal_bias {
            goal
        } else if informed {
            sampler.sample(&mut rng, c_best)
        } else {
            sample_box(&mut rng, &lo, &hi)
        };
        let Some((nearest, d2)) = index.nearest(&target) else { break };
        if d2 == 0.0 {
            continue;
        }
        let from = tree.pos[nearest as usize];
        let new = steer(&from, &target, d2.sqrt(), config.step);
        if !check.motion(&from, &new) {
            continue;
        }
        let radius = rrt_star_radius(tree.len() + 1, D, free_measure, config.rewire_factor, max_radius);
        near.clear();
        index.within(&new, radius, |v, _| near.push((v, space.distance(&tree.pos[v as usize], &new))));
        // Choose parent: the cheapest valid connection, trying neighbours in order of cost.
        let mut parent = nearest;
        let mut cost = tree.cost[nearest as usize] + space.distance(&from, &new);
        near.sort_unstable_by(|a, b| (tree.cost[a.0 as usize] + a.1).total_cmp(&(tree.cost[b.0 as usize] + b.1)));
        for &(v, d) in &near {
            let c = tree.cost[v as usize] + d;
            if c >= cost {
                break;
            }
            if v != nearest && check.motion(&tree.pos[v as usize], &new) {
                parent = v;
                cost = c;
                break;
            }
        }
        let id = tree.push(new, parent, cost);
        index.add(&new, id);
        // Rewire.
        for &(v, d) in &near {
            if v != parent && cost + d < tree.cost[v as usize] && check.motion(&new, &tree.pos[v as usize]) {
                tree.reparent(v, id, cost + d);
                candidates_changed = true;
            }
        }
        if new == goal {
            candidates.push((id, 0.0));
            candidates_changed = true;
        } else {
            let dg = space.distance(&new, &goal);
            if dg <= config.goal_tolerance && check.motion(&new, &goal) {
                candidates.push((id, dg));
                candidates_changed = true;
            }
        }
    }

    let path = best.map(|(v, _)| {
        let mut states = tree.path_to(v);
        if states.last() != Some(&goal) {
            states.push(goal);
        }
        Path::from_states(space, states)
    });
    stats.final_cost = path.as_ref().map(|p| p.cost);
    stats.iterations = it;
    stats.tree_size = tree.len();
    stats.collision_checks = check.checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { tree.edges() } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}
