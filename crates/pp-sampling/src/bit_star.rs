//! BIT*: Batch Informed Trees (Gammell, Srinivasa & Barfoot 2015, "Batch Informed Trees (BIT*):
//! Sampling-based optimal planning via the heuristically guided search of implicit random
//! geometric graphs").

use crate::informed::InformedSampler;
use crate::nn::NearIndex;
use crate::rrt_star::rrt_star_radius;
use crate::tree::{CostTree, NO_PARENT};
use crate::{
    Budget, Checker, Path, SamplingError, SamplingResult, SamplingStats, StateSpace, record_cost, validate_positive,
    validate_problem,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;
use std::time::Duration;

/// Parameters of [`bit_star()`].
#[derive(Debug, Clone, PartialEq)]
pub struct BitStarConfig {
    /// Valid samples added per batch (m in the paper), ≥ 1. Default: 100.
    pub batch_size: usize,
    /// Most batches. Default: 100.
    pub max_batches: u64,
    /// Most edges taken from the edge queue (the iteration count). Default: 1 000 000.
    pub max_iterations: u64,
    /// Wall-clock budget (`None`: unlimited). Default: `None`.
    pub max_time: Option<Duration>,
    /// Factor (> 0) on the smallest γ of the radius formula (see
    /// [`rrt_star_radius`](crate::rrt_star_radius)). Default: 1.1.
    pub rewire_factor: f64,
    /// Return as soon as a first solution exists. Default: false.
    pub stop_at_first_solution: bool,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for BitStarConfig {
    fn default() -> Self {
        Self {
            batch_size: 100,
            max_batches: 100,
            max_iterations: 1_000_000,
            max_time: None,
            rewire_factor: 1.1,
            stop_at_first_solution: false,
            record_tree: false,
        }
    }
}

/// A total order on f64 queue keys.
#[derive(Clone, Copy, PartialEq)]
struct Key(f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

const GOAL: u32 = 1;

/// Plans a path from `start` to `goal` with BIT* and keeps improving it until the budget is spent
/// (or until the first solution with `stop_at_first_solution`, or until the solution costs
/// `distance(start, goal)`, a lower bound on every path: the straight motion is tried first).
///
/// BIT* searches an implicit random geometric graph (RGG) built from batches of valid samples,
/// in order of estimated solution cost, evaluating the expensive motion checks lazily:
/// - a vertex queue ordered by `g_T(v) + ĥ(v)` and an edge queue ordered by
///   `g_T(v) + ĉ(v, x) + ĥ(x)`, where `g_T` is the cost-to-come in the tree, `ĉ` the straight
///   distance and `ĥ` the distance to the goal;
/// - a vertex is expanded (its RGG edges within radius r queued) while its key is not worse
///   than the best edge's; then the best edge is checked, and added if it can still improve the
///   solution and the tree (a rewire when the target is already in the tree);
/// - when no queued edge can improve the current solution the batch ends: samples and vertices
///   that cannot lie on a better path (`‖x − start‖ + ‖goal − x‖` not below `c_best`) are pruned,
///   `batch_size` new valid samples are drawn from the informed set (see
///   [`informed_rrt_star`](crate::informed_rrt_star())), and r is recomputed as in RRT* with the
///   informed-set measure and q = vertices + samples.
///
/// Simplifications (documented differences from the paper): queue keys are not updated when a
/// queued vertex's cost drops through a rewire (its edges are re-keyed only when popped, so the
/// order is approximate); pruned vertices are dropped from the search but their descendants are
/// not turned back into samples; the goal must be reached exactly (no goal region).
///
/// # Input contract
/// `start` and `goal` must be finite, inside the bounds and valid states; costs are Euclidean.
///
/// # Complexity
/// Per batch O(q log q) for q vertices and samples (k-d tree rebuild and radius queries), O(q log q)
/// queued edges; motion checks only for edges that can improve the solution.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, empty bounds, a zero
/// batch size or a non-positive rewire factor.
///
/// # Examples
/// ```
/// use pp_sampling::{bit_star, BitStarConfig, StateSpace};
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
/// }
/// let config = BitStarConfig { max_batches: 5, ..Default::default() };
/// let r = bit_star(&Open, [1.0, 1.0], [9.0, 9.0], &config, 3).unwrap();
/// // the straight motion is valid and provably optimal, so BIT* returns it at once
/// assert_eq!(r.path.unwrap().states, vec![[1.0, 1.0], [9.0, 9.0]]);
/// assert_eq!(r.stats.iterations, 0);
/// ```
pub fn bit_star<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &BitStarConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    if config.batch_size == 0 {
        return Err(SamplingError::InvalidParameter { name: "batch_size", value: 0.0, expected: ">= 1" });
    }
    validate_positive("rewire_factor", config.rewire_factor)?;
    let (lo, hi) = validate_problem(space, &start, &goal)?;
    let budget = Budget::new(config.max_iterations, config.max_time);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut check = Checker::new(space);
    let mut stats = SamplingStats::default();
    let sampler = InformedSampler::new(start, goal, lo, hi);
    let free_measure = space.free_measure();

    // One arena for vertices and samples: a sample is a point with no parent and infinite cost.
    let mut tree = CostTree::new();
    tree.push(start, NO_PARENT, 0.0);
    tree.push(goal, NO_PARENT, f64::INFINITY);
    let mut h_hat: Vec<f64> = vec![crate::euclidean(&start, &goal), 0.0];
    let mut g_hat: Vec<f64> = vec![0.0, crate::euclidean(&start, &goal)];
    let mut joined_batch: Vec<u64> = vec![0, u64::MAX];
    let mut live: Vec<bool> = vec![true, true];
    let in_tree = |tree: &CostTree<D>, v: u32| v == 0 || tree.parent[v as usize] != NO_PARENT;

    let mut vertex_queue: BinaryHeap<Reverse<(Key, u32)>> = BinaryHeap::new();
    let mut edge_queue: BinaryHeap<Reverse<(Key, u32, u32)>> = BinaryHeap::new();
    let mut index = NearIndex::new();
    let mut near: Vec<(u32, f64)> = Vec::new();
    let mut radius = f64::INFINITY;
    let mut batch: u64 = 0;
    let mut it: u64 = 0;
    let mut recorded_goal_cost = f64::INFINITY;

    // Any path costs at least the straight distance; the straight motion is tried first and,
    // once the solution costs that lower bound, the search stops.
    let lower_bound = space.distance(&start, &goal);
    if start == goal {
        tree.reparent(GOAL, 0, 0.0);
    } else if check.motion(&start, &goal) {
        tree.reparent(GOAL, 0, lower_bound);
    }
    loop {
        let g_goal = tree.cost[GOAL as usize];
        if g_goal != recorded_goal_cost {
            record_cost(&mut stats, &budget, it, g_goal);
            recorded_goal_cost = g_goal;
        }
        let optimal = g_goal <= lower_bound;
        if optimal || (config.stop_at_first_solution && g_goal.is_finite()) || !budget.allows(it) {
            break;
        }
        let best_vertex_key = vertex_queue.peek().map_or(f64::INFINITY, |Reverse((k, _))| k.0);
        let best_edge_key = edge_queue.peek().map_or(f64::INFINITY, |Reverse((k, ..))| k.0);
        let batch_over =
            (vertex_queue.is_empty() && edge_queue.is_empty()) || best_vertex_key.min(best_edge_key) >= g_goal;
        if batch_over {
            if batch >= config.max_batches {
                break;
            }
            batch += 1;
            vertex_queue.clear();
            edge_queue.clear();
            // Prune: samples and vertices that cannot be on a better path leave the search.
            let c_best = g_goal;
            for (alive, p) in live.iter_mut().zip(&tree.pos).skip(2) {
                if *alive && sampler.f_hat(p) >= c_best {
                    *alive = false;
                }
            }
            // New batch of valid samples from the informed set.
            let mut added = 0;
            let mut attempts = 0;
            while added < config.batch_size && attempts < 100 * config.batch_size {
                attempts += 1;
                let x = sampler.sample(&mut rng, c_best);
                if !check.state(&x) {
                    continue;
                }
                tree.push(x, NO_PARENT, f64::INFINITY);
                h_hat.push(crate::euclidean(&x, &goal));
                g_hat.push(crate::euclidean(&start, &x));
                joined_batch.push(u64::MAX);
                live.push(true);
                added += 1;
            }
            index = NearIndex::new();
            let mut q = 0;
            for v in 0..tree.len() as u32 {
                if live[v as usize] {
                    index.add(&tree.pos[v as usize], v);
                    q += 1;
                    if in_tree(&tree, v) {
                        let key = tree.cost[v as usize] + h_hat[v as usize];
                        vertex_queue.push(Reverse((Key(key), v)));
                    }
                }
            }
            let measure = sampler.measure(c_best).min(free_measure);
            radius = rrt_star_radius(q, D, measure, config.rewire_factor, f64::INFINITY);
            continue;
        }
        // Expand vertices while the best vertex is no worse than the best edge.
        while let Some(&Reverse((vk, v))) = vertex_queue.peek() {
            if edge_queue.peek().is_some_and(|Reverse((ek, ..))| ek.0 < vk.0) {
                break;
            }
            vertex_queue.pop();
            let gv = tree.cost[v as usize];
            if gv + h_hat[v as usize] >= tree.cost[GOAL as usize] {
                continue;
            }
            let pv = tree.pos[v as usize];
            near.clear();
            index.within(&pv, radius, |x, d2| {
                if x != v {
                    near.push((x, d2.sqrt()));
                }
            });
            let v_is_new = joined_batch[v as usize] == batch;
            let g_goal = tree.cost[GOAL as usize];
            for &(x, d) in &near {
                let xi = x as usize;
                if !live[xi] || g_hat[v as usize] + d + h_hat[xi] >= g_goal {
                    continue;
                }
                // A vertex-to-vertex edge is a rewiring candidate, only from a vertex new in this batch.
                if in_tree(&tree, x)
                    && (!v_is_new || tree.parent[xi] == v || tree.parent[v as usize] == x || gv + d >= tree.cost[xi])
                {
                    continue;
                }
                edge_queue.push(Reverse((Key(gv + d + h_hat[xi]), v, x)));
            }
        }
        let Some(Reverse((_, v, x))) = edge_queue.pop() else { continue };
        it += 1;
        let (vi, xi) = (v as usize, x as usize);
        let d = crate::euclidean(&tree.pos[vi], &tree.pos[xi]);
        let gv = tree.cost[vi];
        let g_goal = tree.cost[GOAL as usize];
        if gv + d + h_hat[xi] >= g_goal {
            // Nothing left in this batch can improve the solution.
            vertex_queue.clear();
            edge_queue.clear();
            continue;
        }
        if gv + d >= tree.cost[xi] {
            continue;
        }
        if !check.motion(&tree.pos[vi], &tree.pos[xi]) {
            continue;
        }
        let c = gv + space.distance(&tree.pos[vi], &tree.pos[xi]);
        if c + h_hat[xi] < g_goal && c < tree.cost[xi] {
            let was_in_tree = in_tree(&tree, x);
            tree.reparent(x, v, c);
            if !was_in_tree {
                joined_batch[xi] = batch;
                vertex_queue.push(Reverse((Key(c + h_hat[xi]), x)));
            }
        }
    }

    let path = tree.cost[GOAL as usize].is_finite().then(|| {
        let mut states = tree.path_to(GOAL);
        if start == goal {
            states.truncate(1);
        }
        Path::from_states(space, states)
    });
    stats.final_cost = path.as_ref().map(|p| p.cost);
    stats.iterations = it;
    stats.tree_size = (0..tree.len() as u32).filter(|&v| in_tree(&tree, v)).count();
    stats.collision_checks = check.checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { tree.edges() } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}
