//! BIT*: Batch Informed Trees (Gammell, Barfoot & Srinivasa 2020, "Batch Informed Trees (BIT*):
//! Informed asymptotically optimal anytime search", IJRR 39(5); first in ICRA 2015), and the
//! batch search that ABIT* ([`abit_star`](crate::abit_star())) runs with inflated keys.

use crate::informed::InformedSampler;
use crate::nn::NearIndex;
use crate::rrt_star::{Neighbourhood, rrt_star_radius};
use crate::tree::{CostTree, NO_PARENT};
use crate::{
    Budget, Checker, Path, SamplingError, SamplingResult, SamplingStats, StateSpace, Termination, certify_ending,
    record_cost, validate_positive, validate_problem,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// Parameters of [`bit_star()`].
#[derive(Debug, Clone, PartialEq)]
pub struct BitStarConfig {
    /// Valid samples added per batch (m in the paper), ≥ 1. Default: 100 (OMPL's).
    pub batch_size: usize,
    /// Most batches; also the memory cap of a run that finds nothing (at most
    /// `batch_size × max_batches` samples are drawn). Default: 10 000.
    pub max_batches: u64,
    /// When to stop; an iteration is an edge taken from the edge queue. Default:
    /// [`Termination::default_anytime`] (10⁶ edges or 1 s): BIT* is anytime.
    pub termination: Termination,
    /// Factor (> 0) on the smallest constants of the k-nearest (`k_RGG = e (1 + 1/d)`) and
    /// radius (see [`rrt_star_radius`](crate::rrt_star_radius)) forms. Default: 1.1 (OMPL's).
    pub rewire_factor: f64,
    /// k-nearest (`k = ⌈rewire_factor · e (1 + 1/d) · ln q⌉`) or radius neighbourhoods of the
    /// random geometric graph over the q vertices and samples. Default:
    /// [`Neighbourhood::KNearest`] (OMPL's).
    pub neighbourhood: Neighbourhood,
    /// Radius (≥ 0) of the goal region, the ball of states within this Euclidean distance of
    /// the goal (OMPL's `GoalRegion` with this threshold): the path ends at the first state
    /// inside it and its cost is the cost to that state. Default: 0 (the goal state itself).
    pub goal_tolerance: f64,
    /// Return as soon as a first solution exists. Default: false.
    pub stop_at_first_solution: bool,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for BitStarConfig {
    fn default() -> Self {
        Self {
            batch_size: 100,
            max_batches: 10_000,
            termination: Termination::default_anytime(),
            rewire_factor: 1.1,
            neighbourhood: Neighbourhood::KNearest,
            goal_tolerance: 0.0,
            stop_at_first_solution: false,
            record_tree: false,
        }
    }
}

/// A total order on f64 queue keys.
#[derive(Clone, Copy, PartialEq, Debug)]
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

pub(crate) const GOAL: u32 = 1;

/// How the batch search orders and truncates its edge queue (ABIT*'s ε; BIT* is ε = 1 always).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Schedule {
    /// ε_infl of the first search of each batch (∞ allowed: a greedy search).
    pub(crate) initial_inflation: f64,
    /// η_infl: the final search of a batch uses ε_infl = 1 + η_infl / q.
    pub(crate) inflation_scaling: f64,
    /// η_trunc: every search of a batch uses ε_trunc = 1 + η_trunc / q.
    pub(crate) truncation_scaling: f64,
    /// ABIT*: after a search with a solution, search the same batch again with the smaller
    /// inflation before adding samples.
    pub(crate) final_search: bool,
}

impl Schedule {
    pub(crate) const BIT_STAR: Self =
        Self { initial_inflation: 1.0, inflation_scaling: 0.0, truncation_scaling: 0.0, final_search: false };
}

/// Events of the batch search, for the tests' brute-force checks.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) enum Event {
    /// A new search begins (after a new batch, or ABIT*'s final search on a batch).
    SearchStart,
    /// Vertex `v` was expanded.
    Expand(u32),
    /// Edge (v, x) was queued with key `k`.
    Push(u32, u32),
    /// Edge (v, x) was taken from the queue (not stale).
    Pop(u32, u32),
    /// The search ended: no queued edge can improve the solution.
    SearchEnd,
}

/// What a hook sees besides the event: positions, costs-to-come (∞ for samples), and the
/// current solution cost.
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct View<'a, const D: usize> {
    pub(crate) pos: &'a [[f64; D]],
    pub(crate) cost: &'a [f64],
    pub(crate) parent: &'a [u32],
    pub(crate) h_hat: &'a [f64],
    pub(crate) c_best: f64,
    /// The goal-region vertex that ends the best path (meaningless while `c_best` is ∞).
    pub(crate) best: u32,
}

pub(crate) type Hook<'h, const D: usize> = &'h mut dyn FnMut(&Event, &View<'_, D>);

/// Plans a path from `start` to `goal` with BIT* and keeps improving it until the termination
/// condition holds (or until the first solution with `stop_at_first_solution`, or until the
/// solution costs `distance(start, goal)`, a lower bound on every path: the straight motion is
/// tried first).
///
/// BIT* searches an implicit random geometric graph (RGG) built from batches of valid samples,
/// in order of estimated solution cost, evaluating the expensive motion checks lazily:
/// - a vertex queue ordered by `g_T(v) + ĥ(v)` and an edge queue ordered by
///   `g_T(v) + ĉ(v, x) + ĥ(x)`, where `g_T` is the cost-to-come in the tree, `ĉ` the straight
///   distance and `ĥ` the distance to the goal;
/// - a vertex is expanded (its RGG edges queued) while its key is not worse than the best
///   edge's. A vertex expanded in an earlier batch with the cost it has now queues edges to
///   this batch's new samples only; a new vertex, or one whose cost has fallen, queues edges to
///   every neighbouring sample and rewiring edges to its neighbouring vertices;
/// - the best edge is checked, and added if it can still improve the solution and the tree (a
///   rewire when the target is already in the tree). **Queue entries follow costs**: when a
///   vertex's cost falls (a rewire passes the change to its descendants), every vertex of the
///   subtree is queued again with its new key and re-expanded with new edge keys; entries with
///   out-of-date keys are skipped when they come up. So the order is exact and no search ends
///   while an edge that could improve the solution waits;
/// - when no queued edge can improve the current solution the batch ends: samples and vertices
///   whose `f̂(x) = ‖x − start‖ + ‖goal − x‖` is not below `c_best` are freed (their storage and
///   k-d tree entries; the best path's vertices are kept), a vertex with `g_T(v) + ĥ(v) > c_best`
///   is disconnected, and disconnected descendants that could still help are returned to the
///   samples; then `batch_size` new valid samples are drawn from the informed set and the
///   neighbourhood is recomputed for q = vertices + samples (k-nearest, OMPL's default, or
///   the RRT* radius with the informed set's measure).
///
/// **Goal region**: with `goal_tolerance` r > 0 the goal is the ball of radius r about `goal`
/// (OMPL's `GoalRegion` semantics): ĥ(x) = max(0, ‖x − goal‖ − r), every state in the ball
/// (samples that land in it, the goal itself, and the point of the straight line from the
/// start on its boundary) is a goal state, the solution is the cheapest goal-region vertex and
/// the path ends there. Samples come from the ellipsoid of transverse diameter c_best + r (a
/// superset of the informed set), and those with f̂ ≥ c_best are rejected.
///
/// Differences from the paper: the k nearest are
/// taken over vertices and samples together (OMPL takes k of each); no edge blacklist (an edge
/// found in collision can be checked again in a later batch if its vertex's cost falls).
///
/// # Input contract
/// `start` and `goal` must be finite, inside the bounds and valid states; costs are Euclidean.
///
/// # Complexity
/// Per batch O(q log q) for q vertices and samples (k-d tree rebuild and neighbour queries),
/// O(q log q) queued edges; motion checks only for edges that can improve the solution.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, empty bounds, a zero
/// batch size or a non-positive rewire factor; [`SamplingError::UncertifiedPath`] if the path
/// fails its final re-check (a bug).
///
/// # Examples
/// ```
/// use pp_sampling::{bit_star, BitStarConfig, StateSpace, Termination};
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
/// }
/// let config = BitStarConfig { max_batches: 5, termination: Termination::iterations(10_000), ..Default::default() };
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
    batch_search("bit-star", space, start, goal, config, Schedule::BIT_STAR, seed, None)
}

/// The BIT* / ABIT* search; `schedule` sets the inflation and truncation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn batch_search<const D: usize, S: StateSpace<D> + ?Sized>(
    name: &'static str,
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &BitStarConfig,
    schedule: Schedule,
    seed: u64,
    mut hook: Option<Hook<'_, D>>,
) -> Result<SamplingResult<D>, SamplingError> {
    if config.batch_size == 0 {
        return Err(SamplingError::InvalidParameter { name: "batch_size", value: 0.0, expected: ">= 1" });
    }
    validate_positive("rewire_factor", config.rewire_factor)?;
    config.termination.validate()?;
    crate::validate_tolerance(config.goal_tolerance)?;
    let tol = config.goal_tolerance;
    let (lo, hi) = validate_problem(space, &start, &goal)?;
    let budget = Budget::new(&config.termination);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut check = Checker::new(space);
    let mut stats = SamplingStats::default();
    let sampler = InformedSampler::new(start, goal, lo, hi);
    let free_measure = space.free_measure();
    let dim = D.max(1) as f64;
    let k_rgg = config.rewire_factor * std::f64::consts::E * (1.0 + 1.0 / dim);

    // One arena for vertices and samples: a sample is a point with no parent and infinite cost
    // (the start, id 0, is the root; the goal, id 1, is a sample until it is reached).
    let mut g = Graph::new(start, goal, tol);
    let mut vertex_queue: BinaryHeap<Reverse<(Key, u32)>> = BinaryHeap::new();
    let mut edge_queue: BinaryHeap<Reverse<(Key, u32, u32)>> = BinaryHeap::new();
    let mut index = NearIndex::new();
    let mut near: Vec<(u32, f64)> = Vec::new();
    let mut subtree: Vec<u32> = Vec::new();
    let mut radius = f64::INFINITY;
    let mut k_near = 1usize;
    let mut batch: u64 = 0;
    let mut search_id: u64 = 0;
    let mut it: u64 = 0;
    let mut recorded_goal_cost = f64::INFINITY;
    let mut inflation = schedule.initial_inflation;
    let mut truncation = 1.0;
    // No search has run yet: the first loop step draws the first batch.
    let mut search_done = true;
    let mut final_search_done = true;

    // Any path costs at least the straight distance to the goal region; the straight motion to
    // the region's nearest state is tried first and, once the solution costs that lower bound,
    // the search stops.
    let d_goal = crate::euclidean(&start, &goal);
    let lower_bound = (space.distance(&start, &goal) - tol).max(0.0);
    if d_goal <= tol {
        g.best = 0; // the start lies in the goal region
    } else {
        let entry = if tol == 0.0 {
            GOAL
        } else {
            // The state of the segment on the region's boundary, moved inwards by rounding errors.
            let mut t = tol / d_goal;
            let mut p: [f64; D] = std::array::from_fn(|i| goal[i] + (start[i] - goal[i]) * t);
            while crate::euclidean(&p, &goal) > tol {
                t *= 1.0 - 1e-12;
                p = std::array::from_fn(|i| goal[i] + (start[i] - goal[i]) * t);
            }
            g.push_sample(p, 1)
        };
        if check.motion(&start, &g.tree.pos[entry as usize]) {
            let c = space.distance(&start, &g.tree.pos[entry as usize]);
            g.tree.reparent(entry, 0, c);
            g.best = entry;
        }
    }
    macro_rules! emit {
        ($e:expr) => {
            if let Some(h) = hook.as_mut() {
                let view = View {
                    pos: &g.tree.pos,
                    cost: &g.tree.cost,
                    parent: &g.tree.parent,
                    h_hat: &g.h_hat,
                    c_best: g.tree.cost[g.best as usize],
                    best: g.best,
                };
                h(&$e, &view);
            }
        };
    }
    loop {
        let c_best = g.tree.cost[g.best as usize];
        if c_best != recorded_goal_cost {
            record_cost(&mut stats, &budget, it, c_best);
            recorded_goal_cost = c_best;
        }
        let optimal = c_best <= lower_bound * (1.0 + 1e-12);
        if optimal
            || budget.cost_reached(c_best)
            || (config.stop_at_first_solution && c_best.is_finite())
            || !budget.allows(it)
        {
            break;
        }
        if search_done {
            vertex_queue.clear();
            edge_queue.clear();
            let uninflated = inflation <= 1.0 && truncation <= 1.0;
            if schedule.final_search && !final_search_done && c_best.is_finite() && !uninflated {
                // ABIT*: exhaust this batch's graph with a less inflated, still truncated search.
                final_search_done = true;
                let q = index.len().max(1) as f64;
                inflation = 1.0 + schedule.inflation_scaling / q;
            } else {
                if batch >= config.max_batches {
                    break;
                }
                batch += 1;
                if c_best.is_finite() {
                    stats.pruned_vertices += g.prune(c_best, batch) as u64;
                }
                g.add_samples(&sampler, &mut rng, &mut check, c_best, config.batch_size, batch);
                index = NearIndex::new();
                for (v, p) in g.tree.pos.iter().enumerate() {
                    index.add(p, v as u32);
                }
                let q = index.len();
                let measure = sampler.measure(c_best + tol).min(free_measure);
                radius = rrt_star_radius(q, D, measure, config.rewire_factor, f64::INFINITY);
                k_near = ((k_rgg * (q as f64).ln()).ceil() as usize).max(1);
                inflation = schedule.initial_inflation;
                truncation = 1.0 + schedule.truncation_scaling / q.max(1) as f64;
                final_search_done = false;
            }
            for v in 0..g.tree.len() as u32 {
                if g.in_tree(v) {
                    vertex_queue.push(Reverse((Key(g.tree.cost[v as usize] + g.h_hat[v as usize]), v)));
                }
            }
            search_done = false;
            search_id += 1;
            emit!(Event::SearchStart);
            continue;
        }
        // Expand vertices while the best vertex could lead to an edge no worse than the best
        // queued one (g + ĥ bounds the keys of all of a vertex's edges from below).
        while let Some(&Reverse((vk, v))) = vertex_queue.peek() {
            if edge_queue.peek().is_some_and(|Reverse((ek, ..))| ek.0 < vk.0) {
                break;
            }
            vertex_queue.pop();
            let vi = v as usize;
            let gv = g.tree.cost[vi];
            if gv + g.h_hat[vi] != vk.0 {
                continue; // out of date: the vertex was queued again with its new cost
            }
            let g_goal = g.tree.cost[g.best as usize];
            if truncation * (gv + g.h_hat[vi]) >= g_goal {
                continue;
            }
            if g.expanded_search[vi] == search_id && g.expanded_cost[vi] == gv {
                continue; // already expanded in this search with this cost
            }
            g.expanded_search[vi] = search_id;
            let full = g.expanded_cost[vi] != gv || g.full_batch[vi] == batch;
            if full {
                g.full_batch[vi] = batch;
            }
            g.expanded_cost[vi] = gv;
            emit!(Event::Expand(v));
            let pv = g.tree.pos[vi];
            near.clear();
            match config.neighbourhood {
                Neighbourhood::KNearest => {
                    index.nearest_k(&pv, k_near + 1, &mut near);
                    near.retain(|n| n.0 != v);
                    near.truncate(k_near);
                }
                Neighbourhood::Radius => index.within(&pv, radius, |x, d2| {
                    if x != v {
                        near.push((x, d2));
                    }
                }),
            }
            for &(x, _) in &near {
                let xi = x as usize;
                if !full && g.arrived[xi] != batch {
                    continue; // an old vertex queues edges to new samples only
                }
                // The same expression as when the edge is popped (stale-entry test).
                let d = crate::euclidean(&pv, &g.tree.pos[xi]);
                if gv + d + g.h_hat[xi] >= g_goal || gv + d >= g.tree.cost[xi] {
                    continue;
                }
                if g.in_tree(x) && (g.tree.parent[xi] == v || g.tree.parent[vi] == x) {
                    continue;
                }
                edge_queue.push(Reverse((Key(gv + d + inflation * g.h_hat[xi]), v, x)));
                emit!(Event::Push(v, x));
            }
        }
        let Some(Reverse((ek, v, x))) = edge_queue.pop() else {
            search_done = true;
            emit!(Event::SearchEnd);
            continue;
        };
        let (vi, xi) = (v as usize, x as usize);
        let d = crate::euclidean(&g.tree.pos[vi], &g.tree.pos[xi]);
        let gv = g.tree.cost[vi];
        if gv + d + inflation * g.h_hat[xi] != ek.0 {
            continue; // out of date: v was queued again with its new cost
        }
        it += 1;
        emit!(Event::Pop(v, x));
        let g_goal = g.tree.cost[g.best as usize];
        if truncation * (gv + d + g.h_hat[xi]) >= g_goal {
            // Nothing left in this search can improve the solution (enough of it, for ε_trunc > 1).
            search_done = true;
            emit!(Event::SearchEnd);
            continue;
        }
        if gv + d >= g.tree.cost[xi] {
            continue;
        }
        let c = gv + space.distance(&g.tree.pos[vi], &g.tree.pos[xi]);
        if c + g.h_hat[xi] >= g_goal || c >= g.tree.cost[xi] {
            continue;
        }
        if !check.motion(&g.tree.pos[vi], &g.tree.pos[xi]) {
            continue;
        }
        g.tree.reparent(x, v, c);
        // The new or cheaper subtree goes back to the vertex queue with its new keys.
        g.tree.subtree(x, &mut subtree);
        for &w in &subtree {
            let wi = w as usize;
            vertex_queue.push(Reverse((Key(g.tree.cost[wi] + g.h_hat[wi]), w)));
            // A goal-region state (ĥ = 0) that became cheaper than the best one ends the path.
            if g.h_hat[wi] == 0.0 && g.tree.cost[wi] < g.tree.cost[g.best as usize] {
                g.best = w;
            }
        }
    }

    let path = g.tree.cost[g.best as usize].is_finite().then(|| Path::from_states(space, g.tree.path_to(g.best)));
    if let Some(p) = &path {
        let ends_in_region = |s: &[f64; D]| crate::euclidean(s, &goal) <= tol;
        certify_ending(name, &mut check, p, &start, "the path does not end in the goal region", ends_in_region)?;
        let tree_cost = g.tree.cost[g.best as usize];
        if (tree_cost - p.cost).abs() > 1e-9 * (1.0 + p.cost) {
            return Err(SamplingError::UncertifiedPath {
                planner: name,
                index: 0,
                reason: "the tree's cost differs from the path's edge costs",
            });
        }
    }
    stats.final_cost = path.as_ref().map(|p| p.cost);
    stats.iterations = it;
    stats.tree_size = (0..g.tree.len() as u32).filter(|&v| g.in_tree(v)).count();
    stats.collision_checks = check.checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { g.tree.edges() } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}

/// Vertices and samples of the batch search, with their per-point bookkeeping.
struct Graph<const D: usize> {
    tree: CostTree<D>,
    /// ĥ(x) = ‖x − goal‖.
    h_hat: Vec<f64>,
    /// The batch in which the point became a sample (again).
    arrived: Vec<u64>,
    /// Cost-to-come at the vertex's last expansion (∞: never expanded).
    expanded_cost: Vec<f64>,
    /// The batch of the vertex's last full expansion (edges to every neighbour).
    full_batch: Vec<u64>,
    /// The search (counted over batches and ABIT*'s final searches) of the last expansion.
    expanded_search: Vec<u64>,
    /// The goal and the radius of the goal region.
    goal: [f64; D],
    tol: f64,
    /// The cheapest vertex in the goal region (the goal, id 1, with cost ∞ while none is).
    best: u32,
}

impl<const D: usize> Graph<D> {
    fn new(start: [f64; D], goal: [f64; D], tol: f64) -> Self {
        let mut tree = CostTree::new();
        tree.push(start, NO_PARENT, 0.0);
        tree.push(goal, NO_PARENT, f64::INFINITY);
        let h = (crate::euclidean(&start, &goal) - tol).max(0.0);
        Self {
            tree,
            h_hat: vec![h, 0.0],
            arrived: vec![1, 1],
            expanded_cost: vec![f64::INFINITY; 2],
            full_batch: vec![0; 2],
            expanded_search: vec![0; 2],
            goal,
            tol,
            best: GOAL,
        }
    }

    /// ĥ(x): the distance from `x` to the goal region (0 inside it), a lower bound on the cost
    /// of reaching the region from `x`.
    fn h(&self, x: &[f64; D]) -> f64 {
        (crate::euclidean(x, &self.goal) - self.tol).max(0.0)
    }

    fn in_tree(&self, v: u32) -> bool {
        v == 0 || self.tree.parent[v as usize] != NO_PARENT
    }

    fn push_sample(&mut self, x: [f64; D], batch: u64) -> u32 {
        let id = self.tree.push(x, NO_PARENT, f64::INFINITY);
        self.h_hat.push(self.h(&x));
        self.arrived.push(batch);
        self.expanded_cost.push(f64::INFINITY);
        self.full_batch.push(0);
        self.expanded_search.push(0);
        id
    }

    /// f̂(x) = ‖x − start‖ + ĥ(x), a lower bound on the cost of a solution through `x`.
    fn f_hat(&self, i: usize) -> f64 {
        crate::euclidean(&self.tree.pos[0], &self.tree.pos[i]) + self.h_hat[i]
    }

    fn add_samples<S: StateSpace<D> + ?Sized>(
        &mut self,
        sampler: &InformedSampler<D>,
        rng: &mut ChaCha8Rng,
        check: &mut Checker<'_, S>,
        c_best: f64,
        batch_size: usize,
        batch: u64,
    ) {
        let mut added = 0;
        let mut attempts = 0;
        while added < batch_size && attempts < 100 * batch_size {
            attempts += 1;
            // The informed set {‖x − s‖ + ĥ(x) < c} lies in the ellipsoid of foci start and goal
            // and transverse diameter c + tolerance: sample that, keep what is informed.
            let Some(x) = sampler.sample(rng, c_best + self.tol) else { continue };
            if c_best.is_finite() && crate::euclidean(&self.tree.pos[0], &x) + self.h(&x) >= c_best {
                continue;
            }
            if !check.state(&x) {
                continue;
            }
            self.push_sample(x, batch);
            added += 1;
        }
    }

    /// Frees samples and vertices that cannot lie on a better path than `c_best`, disconnects
    /// vertices with `g + ĥ > c_best` and returns their descendants that could still help to
    /// the samples (as arrivals of `batch`). Returns the number of points freed.
    fn prune(&mut self, c_best: f64, batch: u64) -> usize {
        let n = self.tree.len();
        let mut on_best = vec![false; n];
        let mut v = self.best;
        while v != NO_PARENT {
            on_best[v as usize] = true;
            v = self.tree.parent[v as usize];
        }
        let useful: Vec<bool> = (0..n).map(|i| i < 2 || on_best[i] || self.f_hat(i) < c_best).collect();
        // Disconnect: vertices that cannot be useful, or whose branch is too costly.
        let mut stack = vec![0u32];
        let mut order = Vec::with_capacity(n);
        while let Some(v) = stack.pop() {
            order.push(v);
            stack.extend_from_slice(&self.tree.children[v as usize]);
        }
        let mut sub = Vec::new();
        for &v in &order {
            let vi = v as usize;
            if v == 0 || on_best[vi] || !self.in_tree(v) {
                continue;
            }
            if !useful[vi] || self.tree.cost[vi] + self.h_hat[vi] > c_best {
                self.tree.subtree(v, &mut sub);
                self.tree.detach(v, f64::INFINITY);
                // Every point of the subtree becomes a sample (arrived in this batch): drop its links.
                for &w in &sub {
                    let wi = w as usize;
                    self.tree.children[wi].clear();
                    self.tree.parent[wi] = NO_PARENT;
                    self.tree.cost[wi] = f64::INFINITY;
                    self.arrived[wi] = batch;
                    self.expanded_cost[wi] = f64::INFINITY;
                }
            }
        }
        let map = self.tree.retain(&useful);
        self.best = map[self.best as usize];
        let mut w = 0;
        for (i, &m) in map.iter().enumerate() {
            if m != NO_PARENT {
                self.h_hat[w] = self.h_hat[i];
                self.arrived[w] = self.arrived[i];
                self.expanded_cost[w] = self.expanded_cost[i];
                self.full_batch[w] = self.full_batch[i];
                self.expanded_search[w] = self.expanded_search[i];
                w += 1;
            }
        }
        for v in [&mut self.h_hat, &mut self.expanded_cost] {
            v.truncate(w);
            v.shrink_to_fit();
        }
        for v in [&mut self.arrived, &mut self.full_batch, &mut self.expanded_search] {
            v.truncate(w);
            v.shrink_to_fit();
        }
        n - w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    /// A point robot among boxes: pp-geometry's exact swept check with radius 0.
    fn world() -> crate::DiscSpace<'static> {
        static WORLD: std::sync::OnceLock<pp_geometry::World2> = std::sync::OnceLock::new();
        let world = WORLD.get_or_init(|| {
            pp_geometry::World2::builder([0.0, 0.0, 10.0, 10.0])
                .rect([4.0, 0.0], [5.0, 6.0])
                .rect([6.5, 4.0], [7.5, 10.0])
                .rect([1.5, 6.5], [3.0, 8.0])
                .build()
                .expect("valid boxes")
        });
        crate::DiscSpace::new(world, 0.0).expect("radius 0 is valid")
    }

    #[test]
    fn no_search_ends_while_a_queued_edge_could_improve_the_solution() {
        // The test keeps its own set of queued edges (brute force: every push adds, every pop
        // removes) and, at each search end, recomputes every key from the current costs.
        for (neighbourhood, tol) in
            [(Neighbourhood::KNearest, 0.0), (Neighbourhood::Radius, 0.0), (Neighbourhood::KNearest, 0.6)]
        {
            for seed in 0..3 {
                let mut queued: HashSet<(u32, u32)> = HashSet::new();
                // The cost each vertex had when it was last expanded in this search.
                let mut expanded: std::collections::HashMap<u32, f64> = Default::default();
                let mut ends = 0;
                let mut ends_with_solution = 0;
                let mut hook = |e: &Event, view: &View<'_, 2>| match e {
                    Event::SearchStart => {
                        queued.clear();
                        expanded.clear();
                    }
                    Event::Expand(v) => {
                        expanded.insert(*v, view.cost[*v as usize]);
                    }
                    Event::Push(v, x) => {
                        queued.insert((*v, *x));
                    }
                    Event::Pop(v, x) => {
                        queued.remove(&(*v, *x));
                    }
                    Event::SearchEnd => {
                        ends += 1;
                        if view.c_best.is_finite() {
                            ends_with_solution += 1;
                        }
                        // The solution is the cheapest vertex in the goal region (brute force).
                        let goal = [9.0, 2.0];
                        let cheapest = (0..view.pos.len())
                            .filter(|&i| crate::euclidean(&view.pos[i], &goal) <= tol)
                            .map(|i| view.cost[i])
                            .fold(f64::INFINITY, f64::min);
                        assert_eq!(cheapest, view.c_best, "seed {seed} tolerance {tol}");
                        assert_eq!(view.cost[view.best as usize], view.c_best);
                        for &(v, x) in &queued {
                            let (vi, xi) = (v as usize, x as usize);
                            let g = view.cost[vi] + crate::euclidean(&view.pos[vi], &view.pos[xi]);
                            let useful = g < view.cost[xi];
                            assert!(
                                !useful || g + view.h_hat[xi] >= view.c_best,
                                "{neighbourhood:?} seed {seed}: the search ended with edge {v}->{x} of key {} < c_best {}",
                                g + view.h_hat[xi],
                                view.c_best
                            );
                        }
                        // Every vertex whose edges could improve the solution was expanded with
                        // the cost it has now (its edges are queued with up-to-date keys).
                        for (v, &c) in view.cost.iter().enumerate() {
                            if c + view.h_hat[v] < view.c_best {
                                assert_eq!(
                                    expanded.get(&(v as u32)),
                                    Some(&c),
                                    "{neighbourhood:?} seed {seed}: vertex {v} (g = {c}) not expanded with its cost"
                                );
                            }
                        }
                    }
                };
                let config = BitStarConfig {
                    batch_size: 100,
                    max_batches: 15,
                    termination: Termination::iterations(100_000),
                    neighbourhood,
                    goal_tolerance: tol,
                    ..Default::default()
                };
                let r = batch_search(
                    "bit-star",
                    &world(),
                    [1.0, 1.0],
                    [9.0, 2.0],
                    &config,
                    Schedule::BIT_STAR,
                    seed,
                    Some(&mut hook),
                )
                .unwrap();
                assert!(r.path.is_some(), "{neighbourhood:?} seed {seed}");
                assert!(
                    ends >= 15 && ends_with_solution >= 10,
                    "{ends} searches, {ends_with_solution} with a solution"
                );
            }
        }
    }

    #[test]
    fn a_goal_region_ends_the_path_inside_it_at_a_consistent_cost() {
        let (start, goal) = ([1.0, 1.0], [9.0, 2.0]);
        for (tol, seed) in [(0.5, 0), (1.5, 1), (0.05, 2)] {
            for abit in [false, true] {
                let config = BitStarConfig {
                    max_batches: 8,
                    termination: Termination::iterations(50_000),
                    goal_tolerance: tol,
                    ..Default::default()
                };
                let schedule =
                    if abit { crate::AbitStarConfig::default().schedule().unwrap() } else { Schedule::BIT_STAR };
                let r = batch_search("bit-star", &world(), start, goal, &config, schedule, seed, None).unwrap();
                let p = r.path.expect("solvable");
                let end = *p.states.last().unwrap();
                assert!(crate::euclidean(&end, &goal) <= tol, "tolerance {tol}: ends at {end:?}");
                // Only the last state lies in the region (a path through it would stop there).
                assert!(p.states[..p.states.len() - 1].iter().all(|s| crate::euclidean(s, &goal) > tol));
                let summed: f64 = p.states.windows(2).map(|w| crate::euclidean(&w[0], &w[1])).sum();
                assert!((summed - p.cost).abs() < 1e-9, "{summed} vs {}", p.cost);
                assert_eq!(r.stats.final_cost, Some(p.cost));
                // The tree's cost-to-come of the end (the history) is the path's summed cost.
                let last = r.stats.cost_history.last().unwrap().cost;
                assert!((last - p.cost).abs() < 1e-9, "{last} vs {}", p.cost);
                assert!(p.states.windows(2).all(|w| world().motion_valid(&w[0], &w[1])));
                // Not below the distance to the region.
                assert!(p.cost >= crate::euclidean(&start, &goal) - tol - 1e-9);
            }
        }
        // In free space the straight motion to the region's nearest state is optimal.
        let r =
            bit_star(&world(), [1.0, 9.0], [1.0, 5.0], &BitStarConfig { goal_tolerance: 1.0, ..Default::default() }, 0)
                .unwrap();
        let p = r.path.unwrap();
        assert_eq!(p.states.len(), 2);
        assert!((p.cost - 3.0).abs() < 1e-12 && (p.states[1][1] - 6.0).abs() < 1e-12, "{p:?}");
        // A start inside the region is a solution of cost 0.
        let r =
            bit_star(&world(), [1.0, 5.5], [1.0, 5.0], &BitStarConfig { goal_tolerance: 1.0, ..Default::default() }, 0)
                .unwrap();
        assert_eq!(r.path.map(|p| (p.states, p.cost)), Some((vec![[1.0, 5.5]], 0.0)));
        assert!(
            bit_star(
                &world(),
                [1.0, 9.0],
                [1.0, 5.0],
                &BitStarConfig { goal_tolerance: -1.0, ..Default::default() },
                0
            )
            .is_err()
        );
    }

    #[test]
    fn pruning_frees_points_and_keeps_the_solution() {
        let config = BitStarConfig {
            batch_size: 60,
            max_batches: 12,
            termination: Termination::iterations(100_000),
            ..Default::default()
        };
        let mut after_prune: Vec<(usize, f64, bool)> = Vec::new();
        let mut hook = |e: &Event, view: &View<'_, 2>| {
            if *e == Event::SearchStart && view.c_best.is_finite() {
                // Every point left could still help: f̂ < c_best, or on the best path.
                let s = view.pos[0];
                let gl = view.pos[GOAL as usize];
                let mut on_best = vec![false; view.pos.len()];
                let mut v = view.best;
                while v != NO_PARENT {
                    on_best[v as usize] = true;
                    v = view.parent[v as usize];
                }
                let ok = view.pos.iter().enumerate().all(|(i, p)| {
                    let f = crate::euclidean(&s, p) + crate::euclidean(p, &gl);
                    on_best[i] || f < view.c_best
                });
                after_prune.push((view.pos.len(), view.c_best, ok));
            }
        };
        let r =
            batch_search("bit-star", &world(), [1.0, 1.0], [9.0, 2.0], &config, Schedule::BIT_STAR, 4, Some(&mut hook))
                .unwrap();
        assert!(r.stats.pruned_vertices > 0, "nothing was pruned");
        assert!(!after_prune.is_empty() && after_prune.iter().all(|a| a.2), "{after_prune:?}");
        // Live storage stays below what was drawn.
        let drawn = 60 * 12 + 2;
        assert!(after_prune.last().unwrap().0 < drawn);
        assert!(r.stats.tree_size <= after_prune.last().unwrap().0 + 60);
    }
}
