//! RRT* (Karaman & Frazzoli 2011) for a car: choose-parent and rewiring with exact Dubins or
//! Reeds–Shepp curve lengths of a [`CurveSpace`], in the direction each edge is driven.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::car::{
    CurveIndex, CurveSpace, Toward, car_path, certify_car, resolve_car_step, sample_state, steer_forward,
    validate_car_problem,
};
use crate::tree::{CostTree, NO_PARENT};
use crate::{
    Budget, SamplingError, SamplingResult, SamplingStats, Termination, record_cost, rrt_star_radius,
    validate_goal_bias, validate_positive, validate_tolerance,
};

/// Parameters of [`car_rrt_star()`].
#[derive(Debug, Clone, PartialEq)]
pub struct CarRrtStarConfig {
    /// Longest curve added in one extension and the largest rewiring radius, in world units.
    /// Default (`None`): 0.2 × the diagonal of the `(x, y)` bounds.
    pub step: Option<f64>,
    /// Probability of sampling the goal while no solution is known, in [0, 1]. Default 0.05.
    pub goal_bias: f64,
    /// A vertex whose curve to the goal is at most this long tries it; `None`: the step.
    /// Default `None`.
    pub goal_tolerance: Option<f64>,
    /// Scales the rewiring radius, > 0 (OMPL's `rewire_factor`). Default 1.1.
    pub rewire_factor: f64,
    /// When to stop. Default: [`Termination::default_anytime`] (10⁶ samples or 1 s).
    pub termination: Termination,
    /// Stop at the first solution. Default false.
    pub stop_at_first_solution: bool,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default false.
    pub record_tree: bool,
}

impl Default for CarRrtStarConfig {
    fn default() -> Self {
        Self {
            step: None,
            goal_bias: 0.05,
            goal_tolerance: None,
            rewire_factor: 1.1,
            termination: Termination::default_anytime(),
            stop_at_first_solution: false,
            record_tree: false,
        }
    }
}

/// Plans a car path from `start` to `goal` with RRT*, improving it until the termination.
///
/// Each iteration steers like [`car_rrt()`](crate::car_rrt()) from the vertex nearest (exact
/// curve metric) to a sample. The new state `x` takes as parent the vertex `v` with the least
/// `cost(v) + d(v → x)` among those with `d(v → x) ≤ r` whose curve to `x` is valid; then every
/// vertex `w` with `d(x → w) ≤ r` and `cost(x) + d(x → w) < cost(w)` whose curve from `x` is valid
/// is rewired under `x` (its subtree's costs follow). Both sets come from one Euclidean ball of
/// radius `r` in `(x, y)` (a superset: curves are never shorter than the straight distance),
/// filtered by the exact lengths, each in its own driving direction (they differ for Dubins).
///
/// ```text
/// r(n) = min(step, γ · (ln n / n)^(1/3)),   γ = rewire_factor · (2 · (4/3) · μ / ζ₃)^(1/3)
/// μ = CurveSpace::free_measure (area × 2π by default), ζ₃ = 4π/3 — OMPL's RRTstar formula with d = 3
/// ```
///
/// Costs are exact curve lengths, so the returned cost equals the sum of the curve lengths of
/// its edges and the best cost never increases ([`SamplingStats::cost_history`]).
///
/// # Complexity
/// O(n log n) for the queries of n iterations plus the curve evaluations and motion checks of the
/// neighbourhoods, O(log n) neighbours on average; O(n) memory.
///
/// # Errors
/// As [`car_rrt()`](crate::car_rrt()), and [`SamplingError::InvalidParameter`] for the rewire factor.
///
/// # Examples
/// ```
/// use pp_geometry::{footprint::Footprint, World2};
/// use pp_sampling::{car_rrt_star, CarRrtStarConfig, CarSpace, CurveKind, Termination};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([9.0, 0.0], [11.0, 12.0]).build().unwrap();
/// let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
/// let space = CarSpace::new(&world, world.bounds(), car, 1.5, CurveKind::ReedsShepp).unwrap();
/// let config = CarRrtStarConfig { termination: Termination::iterations(1500), ..Default::default() };
/// let r = car_rrt_star(&space, [3.0, 3.0, 0.0], [17.0, 3.0, 0.0], &config, 5).unwrap();
/// let path = r.path.expect("over the wall");
/// assert!(path.cost >= 2.0 * 7.0f64.hypot(9.0) - 1e-9); // at least the way over the wall top
/// let h = &r.stats.cost_history;
/// assert!(h.windows(2).all(|w| w[1].cost < w[0].cost));
/// ```
pub fn car_rrt_star<S: CurveSpace + ?Sized>(
    space: &S,
    start: [f64; 3],
    goal: [f64; 3],
    config: &CarRrtStarConfig,
    seed: u64,
) -> Result<SamplingResult<3>, SamplingError> {
    validate_goal_bias(config.goal_bias)?;
    validate_positive("rewire_factor", config.rewire_factor)?;
    config.termination.validate()?;
    let (lo, hi) = validate_car_problem(space, &start, &goal)?;
    let step = resolve_car_step(config.step, &lo, &hi)?;
    let tolerance = config.goal_tolerance.unwrap_or(step);
    validate_tolerance(tolerance)?;
    let tolerance = tolerance.min(step);
    let measure = space.free_measure();
    let budget = Budget::new(&config.termination);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut checks = 0u64;
    let mut stats = SamplingStats::default();

    let mut tree = CostTree::<3>::new();
    tree.push(start, NO_PARENT, 0.0);
    let mut index = CurveIndex::new();
    index.add(&start, 0);
    // Vertices whose curve to the goal is valid, with its length.
    let mut candidates: Vec<(u32, f64)> = Vec::new();
    let mut best: Option<(u32, f64)> = None;
    let mut parents_near: Vec<(u32, f64)> = Vec::new();
    let mut children_near: Vec<(u32, f64)> = Vec::new();
    let symmetric = space.is_symmetric();

    let lower_bound = space.distance(&start, &goal);
    if start == goal {
        candidates.push((0, 0.0));
    } else if lower_bound <= tolerance && {
        checks += 1;
        space.motion_valid(&start, &goal)
    } {
        candidates.push((0, lower_bound));
    }
    let mut changed = !candidates.is_empty();
    let mut it = 0;
    loop {
        if changed {
            let new_best =
                candidates.iter().map(|&(v, d)| (v, tree.cost[v as usize] + d)).min_by(|a, b| a.1.total_cmp(&b.1));
            if new_best.map(|b| b.1) != best.map(|b| b.1) {
                record_cost(&mut stats, &budget, it, new_best.map_or(f64::INFINITY, |b| b.1));
            }
            best = new_best;
        }
        let optimal = best.is_some_and(|b| b.1 <= lower_bound);
        let good_enough = best.is_some_and(|b| budget.cost_reached(b.1));
        if optimal || good_enough || (config.stop_at_first_solution && best.is_some()) || !budget.allows(it) {
            break;
        }
        it += 1;
        changed = false;
        let target = if candidates.is_empty() && rng.random::<f64>() < config.goal_bias {
            goal
        } else {
            sample_state(&mut rng, &lo, &hi)
        };
        let Some((nearest, d_near)) = index.nearest(space, &tree.pos, &target, Toward::Query) else { break };
        if d_near == 0.0 || !d_near.is_finite() {
            continue;
        }
        let from = tree.pos[nearest as usize];
        let Some((new, _)) = steer_forward(space, &from, &target, step) else { continue };
        checks += 1;
        if !space.motion_valid(&from, &new) {
            continue;
        }
        let radius = rrt_star_radius(tree.len() + 1, 3, measure, config.rewire_factor, step);
        index.within(space, &tree.pos, &new, radius, Toward::Query, &mut parents_near);
        if symmetric {
            children_near.clone_from(&parents_near);
        } else {
            index.within(space, &tree.pos, &new, radius, Toward::Vertex, &mut children_near);
        }
        let d_from = space.distance(&from, &new);
        // Choose parent: the cheapest valid connection, trying candidates in order of cost.
        parents_near.sort_unstable_by(|a, b| {
            (tree.cost[a.0 as usize] + a.1).total_cmp(&(tree.cost[b.0 as usize] + b.1)).then(a.0.cmp(&b.0))
        });
        let mut parent = nearest;
        let mut cost = tree.cost[nearest as usize] + d_from;
        for &(v, d) in &parents_near {
            let c = tree.cost[v as usize] + d;
            if v == nearest || c >= cost {
                break;
            }
            checks += 1;
            if space.motion_valid(&tree.pos[v as usize], &new) {
                parent = v;
                cost = c;
                break;
            }
        }
        let id = tree.push(new, parent, cost);
        index.add(&new, id);
        // Rewire: drive from the new state to each neighbour.
        for &(w, d) in &children_near {
            if w == parent || w == id || cost + d >= tree.cost[w as usize] {
                continue;
            }
            // Never make an ancestor of `new` its child (cannot happen with positive lengths:
            // an ancestor's cost is below `cost`).
            checks += 1;
            if space.motion_valid(&new, &tree.pos[w as usize]) {
                tree.reparent(w, id, cost + d);
                changed = true;
            }
        }
        if new == goal {
            candidates.push((id, 0.0));
            changed = true;
        } else {
            let dg = space.distance(&new, &goal);
            if dg <= tolerance && {
                checks += 1;
                space.motion_valid(&new, &goal)
            } {
                candidates.push((id, dg));
                changed = true;
            }
        }
    }

    let path = best.map(|(v, _)| {
        let mut states = tree.path_to(v);
        if states.last() != Some(&goal) {
            states.push(goal);
        }
        car_path(space, states)
    });
    if let Some(p) = &path {
        certify_car("car-rrt-star", space, &mut checks, p, &start, &goal)?;
        if let Some((_, c)) = best
            && (c - p.cost).abs() > 1e-9 * (1.0 + c)
        {
            return Err(SamplingError::UncertifiedPath {
                planner: "car-rrt-star",
                index: 0,
                reason: "the tree's cost differs from the path's curve lengths",
            });
        }
    }
    stats.final_cost = path.as_ref().map(|p| p.cost);
    stats.iterations = it;
    stats.tree_size = tree.len();
    stats.collision_checks = checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { tree.edges() } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}
