//! RRT (LaValle 1998) for a car: the tree grows along Dubins or Reeds–Shepp curves of a
//! [`CurveSpace`].

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::car::{
    CurveIndex, CurveSpace, Toward, car_path, certify_car, resolve_car_step, sample_state, steer_forward,
    validate_car_problem,
};
use crate::tree::{NO_PARENT, trace_to_root, tree_edges};
use crate::{
    Budget, SamplingError, SamplingResult, SamplingStats, Termination, record_cost, validate_goal_bias,
    validate_tolerance,
};

/// Parameters of [`car_rrt()`].
#[derive(Debug, Clone, PartialEq)]
pub struct CarRrtConfig {
    /// Longest curve added in one extension, in world units (arc length). Default (`None`):
    /// 0.2 × the diagonal of the `(x, y)` bounds ([`car_default_step`](crate::car_default_step)).
    pub step: Option<f64>,
    /// Probability of sampling the goal instead of a uniform state, in [0, 1]. Default 0.05.
    pub goal_bias: f64,
    /// A vertex whose curve to the goal is at most this long (world units) tries that curve;
    /// `None`: the step. Capped at the step. Default `None`.
    pub goal_tolerance: Option<f64>,
    /// When to give up (one iteration = one sample). Default:
    /// [`Termination::default_first_solution`] (10⁶ samples or 10 s).
    pub termination: Termination,
    /// Copy the tree's (parent, child) edges into [`SamplingResult::tree_edges`]. Default false.
    pub record_tree: bool,
}

impl Default for CarRrtConfig {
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

/// Plans a car path from `start` to `goal` with RRT and returns the first one found.
///
/// Each iteration samples the goal (probability `goal_bias`) or a uniform `[x, y, θ]`, finds
/// the vertex whose curve **to** the sample is shortest (exact, see the
/// [`CarSpace`](crate::CarSpace) docs), drives at most `step` along that curve and adds the
/// state reached if the curve up to it is valid. A new vertex whose curve to the goal is at most
/// `goal_tolerance` long and valid ends the search with the goal appended. Consecutive states
/// of the path are joined by [`CurveSpace::curve`] (forward only for Dubins); the cost is the
/// sum of those curves' lengths. The path is checked again before it is returned.
///
/// # Complexity
/// O(n log n) nearest queries for n iterations (plus the curve evaluations of the exact
/// search), one motion check per iteration; O(n) memory.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, a bad step, goal
/// bias or tolerance.
///
/// # Examples
/// ```
/// use pp_geometry::{footprint::Footprint, World2};
/// use pp_sampling::{car_rrt, CarRrtConfig, CarSpace, CurveKind, CurveSpace};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([9.0, 0.0], [11.0, 14.0]).build().unwrap();
/// let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
/// let space = CarSpace::new(&world, world.bounds(), car, 1.5, CurveKind::Dubins).unwrap();
/// let (start, goal) = ([3.0, 3.0, 0.0], [17.0, 3.0, -1.57]);
/// let r = car_rrt(&space, start, goal, &CarRrtConfig::default(), 3).unwrap();
/// let path = r.path.expect("over the wall");
/// assert_eq!((path.states[0], *path.states.last().unwrap()), (start, goal));
/// assert!(path.states.windows(2).all(|w| space.motion_valid(&w[0], &w[1])));
/// ```
pub fn car_rrt<S: CurveSpace + ?Sized>(
    space: &S,
    start: [f64; 3],
    goal: [f64; 3],
    config: &CarRrtConfig,
    seed: u64,
) -> Result<SamplingResult<3>, SamplingError> {
    validate_goal_bias(config.goal_bias)?;
    config.termination.validate()?;
    let (lo, hi) = validate_car_problem(space, &start, &goal)?;
    let step = resolve_car_step(config.step, &lo, &hi)?;
    let tolerance = config.goal_tolerance.unwrap_or(step);
    validate_tolerance(tolerance)?;
    let tolerance = tolerance.min(step);
    let budget = Budget::new(&config.termination);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut checks = 0u64;
    let mut stats = SamplingStats::default();

    let mut pos: Vec<[f64; 3]> = vec![start];
    let mut parent: Vec<u32> = vec![NO_PARENT];
    let mut index = CurveIndex::new();
    index.add(&start, 0);
    let mut goal_vertex = None;

    let try_goal = |from: &[f64; 3], checks: &mut u64| {
        space.distance(from, &goal) <= tolerance && {
            *checks += 1;
            space.motion_valid(from, &goal)
        }
    };
    if start == goal {
        goal_vertex = Some(0);
    } else if try_goal(&start, &mut checks) {
        pos.push(goal);
        parent.push(0);
        goal_vertex = Some(1);
    }

    let mut it = 0;
    while goal_vertex.is_none() && budget.allows(it) {
        it += 1;
        let target = if rng.random::<f64>() < config.goal_bias { goal } else { sample_state(&mut rng, &lo, &hi) };
        let Some((near, d)) = index.nearest(space, &pos, &target, Toward::Query) else { break };
        if d == 0.0 || !d.is_finite() {
            continue;
        }
        let from = pos[near as usize];
        let Some((new, _)) = steer_forward(space, &from, &target, step) else { continue };
        checks += 1;
        if !space.motion_valid(&from, &new) {
            continue;
        }
        let id = pos.len() as u32;
        pos.push(new);
        parent.push(near);
        index.add(&new, id);
        if new == goal {
            goal_vertex = Some(id);
        } else if try_goal(&new, &mut checks) {
            pos.push(goal);
            parent.push(id);
            goal_vertex = Some(id + 1);
        }
    }

    let path = goal_vertex.map(|g| car_path(space, trace_to_root(&pos, &parent, g)));
    if let Some(p) = &path {
        certify_car("car-rrt", space, &mut checks, p, &start, &goal)?;
        record_cost(&mut stats, &budget, it, p.cost);
        stats.final_cost = Some(p.cost);
    }
    stats.iterations = it;
    stats.tree_size = pos.len();
    stats.collision_checks = checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { tree_edges(&pos, &parent) } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}
