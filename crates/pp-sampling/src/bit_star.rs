//! BIT*: Batch Informed Trees (Gammell, Barfoot & Srinivasa 2020, "Batch Informed Trees (BIT*):
//! Informed asymptotically optimal anytime search", IJRR 39(5); first in ICRA 2015), and the
//! batch search that ABIT* ([`abit_star`](crate::abit_star())) runs with inflated keys.

use crate::informed::InformedSampler;
use crate::nn::NearIndex;
use crate::rrt_star::{Neighbourhood, rrt_star_radius};
use crate::tree::{CostTree, NO_PARENT};
use crate::{
    Budget, Checker, SamplingError, SamplingResult, SamplingStats, StatePath, StateSpace, Termination, certify_ending,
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
    /// With [`Neighbourhood::KNearest`]: `false` takes the k nearest samples and, separately,
    /// the k nearest vertices (Gammell et al. 2020, Alg. 2, and OMPL's BITstar up to 1.3:
    /// `nearestSamples` and `nearestVertices`, k each, k computed from q = vertices + samples);
    /// `true` takes the k nearest of both pooled (OMPL's BITstar since 1.4, one
    /// nearest-neighbour structure for samples and vertices, what the Debian peer 1.5.2 runs).
    /// Default: true. The separate form queues about twice the edges per expansion: in the
    /// 100 × 100 maze of `tests/defaults.rs` it found no path in 6000 edges where the pooled
    /// form does.
    pub k_nearest_pooled: bool,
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
            k_nearest_pooled: true,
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
/// Differences from the paper: by default the k nearest are taken over vertices and samples
/// together, as OMPL's BITstar since 1.4 (`k_nearest_pooled = false` takes k of each, as the
/// paper and OMPL up to 1.3); no edge blacklist (an edge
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

/// What the batch search needs of a space: the straight-line spaces ([`StateSpace`], here) and
/// the curve spaces of cars ([`car_bit_star`](crate::car_bit_star())) implement it.
pub(crate) trait BatchSpace<const D: usize> {
    /// A nearest-neighbour index over points of the search's arena (ids into `pos`).
    type Index;
    fn new_index(&self) -> Self::Index;
    fn index_add(&self, index: &mut Self::Index, p: &[f64; D], id: u32);
    fn index_remove(&self, index: &mut Self::Index, p: &[f64; D], id: u32);
    /// The `k` points `x` of `index` with `keep(x)` and the least `ĉ(q, x)`, with that value,
    /// in increasing order; `out` is cleared first.
    #[allow(clippy::too_many_arguments)]
    fn nearest_k(
        &self,
        index: &mut Self::Index,
        pos: &[[f64; D]],
        q: &[f64; D],
        k: usize,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    );
    /// Every point `x` of `index` with `keep(x)` and `ĉ(q, x) ≤ r`, with that value, appended
    /// to `out`.
    #[allow(clippy::too_many_arguments)]
    fn within(
        &self,
        index: &mut Self::Index,
        pos: &[[f64; D]],
        q: &[f64; D],
        r: f64,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    );
    fn is_valid(&self, s: &[f64; D]) -> bool;
    fn motion_valid(&self, a: &[f64; D], b: &[f64; D]) -> bool;
    /// The cost of the motion from `a` to `b`.
    fn cost(&self, a: &[f64; D], b: &[f64; D]) -> f64;
    /// ĉ(a, b), a lower bound of `cost(a, b)` that holds around obstacles too (also ĝ and ĥ).
    fn cost_lower(&self, a: &[f64; D], b: &[f64; D]) -> f64;
    /// A sample of the bounds in a superset of the informed set of cost `c` (the whole bounds
    /// for c = ∞); `None` when rejection sampling gave up.
    fn sample(&self, rng: &mut ChaCha8Rng, c: f64) -> Option<[f64; D]>;
    /// The measure of the set [`sample`](BatchSpace::sample) draws from for cost `c`.
    fn sampled_measure(&self, c: f64) -> f64;
    /// The state of the goal region of radius `tol` that the straight shot from the start
    /// aims at (the goal itself for `tol = 0`), inside the region.
    fn region_entry(&self, start: &[f64; D], goal: &[f64; D], tol: f64) -> [f64; D];
    /// Whether `s` lies in the goal region.
    fn in_region(&self, s: &[f64; D], goal: &[f64; D], tol: f64) -> bool {
        self.cost_lower(s, goal) <= tol
    }
    /// The path through `states`, with its cost, re-checked (every state and motion, the ends).
    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        name: &'static str,
        checks: &mut u64,
        states: Vec<[f64; D]>,
        start: &[f64; D],
        goal: &[f64; D],
        tol: f64,
    ) -> Result<StatePath<D>, SamplingError>;
}

/// A straight-line space with its informed sampler.
struct Straight<'s, const D: usize, S: ?Sized> {
    space: &'s S,
    sampler: InformedSampler<D>,
    free_measure: f64,
}

/// A k-d tree and a scratch buffer for filtered queries.
pub(crate) struct StraightIndex<const D: usize> {
    index: NearIndex<D>,
    buf: Vec<(u32, f64)>,
}

impl<const D: usize, S: StateSpace<D> + ?Sized> BatchSpace<D> for Straight<'_, D, S> {
    type Index = StraightIndex<D>;
    fn new_index(&self) -> Self::Index {
        StraightIndex { index: NearIndex::new(), buf: Vec::new() }
    }
    fn index_add(&self, index: &mut Self::Index, p: &[f64; D], id: u32) {
        index.index.add(p, id);
    }
    fn index_remove(&self, index: &mut Self::Index, p: &[f64; D], id: u32) {
        index.index.remove(p, id);
    }
    fn nearest_k(
        &self,
        index: &mut Self::Index,
        _pos: &[[f64; D]],
        q: &[f64; D],
        k: usize,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    ) {
        out.clear();
        if k == 0 {
            return;
        }
        let n = index.index.len();
        let mut asked = k + 1;
        loop {
            let asked_now = asked.min(n);
            index.index.nearest_k(q, asked_now, &mut index.buf);
            out.clear();
            out.extend(index.buf.iter().filter(|x| keep(x.0)).map(|&(x, d2)| (x, d2.sqrt())));
            if out.len() >= k || asked_now >= n {
                out.truncate(k);
                return;
            }
            asked = asked.saturating_mul(4);
        }
    }
    fn within(
        &self,
        index: &mut Self::Index,
        _pos: &[[f64; D]],
        q: &[f64; D],
        r: f64,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    ) {
        index.index.within(q, r, |x, d2| {
            if keep(x) {
                out.push((x, d2.sqrt()));
            }
        });
    }
    fn is_valid(&self, s: &[f64; D]) -> bool {
        self.space.is_valid(s)
    }
    fn motion_valid(&self, a: &[f64; D], b: &[f64; D]) -> bool {
        self.space.motion_valid(a, b)
    }
    fn cost(&self, a: &[f64; D], b: &[f64; D]) -> f64 {
        self.space.distance(a, b)
    }
    fn cost_lower(&self, a: &[f64; D], b: &[f64; D]) -> f64 {
        crate::euclidean(a, b)
    }
    fn sample(&self, rng: &mut ChaCha8Rng, c: f64) -> Option<[f64; D]> {
        self.sampler.sample(rng, c)
    }
    fn sampled_measure(&self, c: f64) -> f64 {
        self.sampler.measure(c).min(self.free_measure)
    }
    fn region_entry(&self, start: &[f64; D], goal: &[f64; D], tol: f64) -> [f64; D] {
        let d = crate::euclidean(start, goal);
        if tol == 0.0 || d == 0.0 {
            return *goal;
        }
        // The state of the segment on the region's boundary, moved inwards by rounding errors.
        let mut t = (tol / d).min(1.0);
        let mut p: [f64; D] = std::array::from_fn(|i| goal[i] + (start[i] - goal[i]) * t);
        while crate::euclidean(&p, goal) > tol {
            t *= 1.0 - 1e-12;
            p = std::array::from_fn(|i| goal[i] + (start[i] - goal[i]) * t);
        }
        p
    }
    fn finish(
        &self,
        name: &'static str,
        checks: &mut u64,
        states: Vec<[f64; D]>,
        start: &[f64; D],
        goal: &[f64; D],
        tol: f64,
    ) -> Result<StatePath<D>, SamplingError> {
        let path = StatePath::from_states(self.space, states);
        let mut check = Checker::new(self.space);
        let ends_in_region = |s: &[f64; D]| crate::euclidean(s, goal) <= tol;
        let r =
            certify_ending(name, &mut check, &path, start, "the path does not end in the goal region", ends_in_region);
        *checks += check.checks;
        r.map(|()| path)
    }
}

/// The BIT* / ABIT* search in a straight-line space; `schedule` sets the inflation and
/// truncation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn batch_search<const D: usize, S: StateSpace<D> + ?Sized>(
    name: &'static str,
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &BitStarConfig,
    schedule: Schedule,
    seed: u64,
    hook: Option<Hook<'_, D>>,
) -> Result<SamplingResult<D>, SamplingError> {
    let (lo, hi) = validate_problem(space, &start, &goal)?;
    let sp = Straight { space, sampler: InformedSampler::new(start, goal, lo, hi), free_measure: space.free_measure() };
    batch_core(name, &sp, D, start, goal, config, schedule, seed, hook)
}

/// The BIT* / ABIT* search of a [`BatchSpace`] of dimension `dim` (for the RGG constants);
/// start and goal are validated by the caller.
#[allow(clippy::too_many_arguments)]
pub(crate) fn batch_core<const D: usize, P: BatchSpace<D>>(
    name: &'static str,
    sp: &P,
    dim: usize,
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
    let budget = Budget::new(&config.termination);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut checks = 0u64;
    let mut stats = SamplingStats::default();
    let k_rgg = config.rewire_factor * std::f64::consts::E * (1.0 + 1.0 / dim.max(1) as f64);

    // One arena for vertices and samples: a sample is a point with no parent and infinite cost
    // (the start, id 0, is the root; the goal, id 1, is a sample until it is reached).
    let mut g = Graph::new(start, goal, tol, (sp.cost_lower(&start, &goal) - tol).max(0.0));
    let mut vertex_queue: BinaryHeap<Reverse<(Key, u32)>> = BinaryHeap::new();
    // (key, v, x, ĉ(v, x)): ĉ is kept for the stale-entry test.
    let mut edge_queue: BinaryHeap<Reverse<(Key, u32, u32, Key)>> = BinaryHeap::new();
    // The k nearest of samples and vertices pooled (the default) and the radius form query
    // one index of every point, `index`, rebuilt at every batch (a sample that joins the tree
    // keeps its id and its entry). The separate k-nearest form keeps samples in `index` and
    // vertices in `vertex_index`: a sample that joins the tree moves from one to the other.
    // One index is what the search did before the separate form existed: two queries and a
    // merge per expansion cost it 1.8x the instructions on the maze.
    let separate = config.neighbourhood == Neighbourhood::KNearest && !config.k_nearest_pooled;
    let mut index = sp.new_index();
    let mut vertex_index = sp.new_index();
    let mut near: Vec<(u32, f64)> = Vec::new();
    let mut near_vertices: Vec<(u32, f64)> = Vec::new();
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
    let lower_bound = g.h_hat[0];
    if start == goal || sp.in_region(&start, &goal, tol) {
        g.best = 0; // the start lies in the goal region
    } else {
        let entry = if tol == 0.0 {
            GOAL
        } else {
            let p = sp.region_entry(&start, &goal, tol);
            let h = (sp.cost_lower(&p, &goal) - tol).max(0.0);
            g.push_sample(p, h, 1)
        };
        let p = g.tree.pos[entry as usize];
        checks += 1;
        if sp.motion_valid(&start, &p) {
            g.tree.reparent(entry, 0, sp.cost(&start, &p));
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
                let q = g.tree.len().max(1) as f64;
                inflation = 1.0 + schedule.inflation_scaling / q;
            } else {
                if batch >= config.max_batches {
                    break;
                }
                batch += 1;
                if c_best.is_finite() {
                    stats.pruned_vertices += g.prune(sp, c_best, batch) as u64;
                }
                g.add_samples(sp, &mut rng, &mut checks, c_best, config.batch_size, batch);
                index = sp.new_index();
                vertex_index = sp.new_index();
                for (v, p) in g.tree.pos.iter().enumerate() {
                    let ix = if separate && g.in_tree(v as u32) { &mut vertex_index } else { &mut index };
                    sp.index_add(ix, p, v as u32);
                }
                let q = g.tree.len();
                let measure = sp.sampled_measure(c_best + tol);
                radius = rrt_star_radius(q, dim, measure, config.rewire_factor, f64::INFINITY);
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
            {
                let other = |x: u32| x != v;
                let pos = &g.tree.pos;
                match config.neighbourhood {
                    Neighbourhood::KNearest if separate => {
                        let is_sample = |x: u32| x != v && !g.in_tree(x);
                        sp.nearest_k(&mut index, pos, &pv, k_near, &is_sample, &mut near);
                        sp.nearest_k(&mut vertex_index, pos, &pv, k_near, &other, &mut near_vertices);
                        near.append(&mut near_vertices);
                    }
                    Neighbourhood::KNearest => sp.nearest_k(&mut index, pos, &pv, k_near, &other, &mut near),
                    Neighbourhood::Radius => sp.within(&mut index, pos, &pv, radius, &other, &mut near),
                }
            }
            for &(x, d) in &near {
                let xi = x as usize;
                if !full && g.arrived[xi] != batch {
                    continue; // an old vertex queues edges to new samples only
                }
                // `d` = ĉ(v, x) is queued with the edge for the stale-entry test.
                if gv + d + g.h_hat[xi] >= g_goal || gv + d >= g.tree.cost[xi] {
                    continue;
                }
                if g.in_tree(x) && (g.tree.parent[xi] == v || g.tree.parent[vi] == x) {
                    continue;
                }
                edge_queue.push(Reverse((Key(gv + d + inflation * g.h_hat[xi]), v, x, Key(d))));
                emit!(Event::Push(v, x));
            }
        }
        let Some(Reverse((ek, v, x, Key(d)))) = edge_queue.pop() else {
            search_done = true;
            emit!(Event::SearchEnd);
            continue;
        };
        let (vi, xi) = (v as usize, x as usize);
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
        let c = gv + sp.cost(&g.tree.pos[vi], &g.tree.pos[xi]);
        if c + g.h_hat[xi] >= g_goal || c >= g.tree.cost[xi] {
            continue;
        }
        checks += 1;
        if !sp.motion_valid(&g.tree.pos[vi], &g.tree.pos[xi]) {
            continue;
        }
        if separate && !g.in_tree(x) {
            // The sample becomes a vertex: it moves from one index to the other (left in the
            // sample index, it would make every later query there ask for more points).
            sp.index_remove(&mut index, &g.tree.pos[xi], x);
            sp.index_add(&mut vertex_index, &g.tree.pos[xi], x);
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

    let path = match g.tree.cost[g.best as usize].is_finite() {
        true => Some(sp.finish(name, &mut checks, g.tree.path_to(g.best), &start, &goal, tol)?),
        false => None,
    };
    if let Some(p) = &path {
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
    stats.collision_checks = checks;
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
    /// The arena of the start (ĥ = `h_start`) and the goal.
    fn new(start: [f64; D], goal: [f64; D], tol: f64, h_start: f64) -> Self {
        let mut tree = CostTree::new();
        tree.push(start, NO_PARENT, 0.0);
        tree.push(goal, NO_PARENT, f64::INFINITY);
        let h = h_start;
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

    /// ĥ(x): the lower bound of the cost from `x` to the goal less the region's radius (0
    /// inside it), a lower bound on the cost of reaching the region from `x`.
    fn h<P: BatchSpace<D>>(&self, sp: &P, x: &[f64; D]) -> f64 {
        (sp.cost_lower(x, &self.goal) - self.tol).max(0.0)
    }

    fn in_tree(&self, v: u32) -> bool {
        v == 0 || self.tree.parent[v as usize] != NO_PARENT
    }

    fn push_sample(&mut self, x: [f64; D], h: f64, batch: u64) -> u32 {
        let id = self.tree.push(x, NO_PARENT, f64::INFINITY);
        self.h_hat.push(h);
        self.arrived.push(batch);
        self.expanded_cost.push(f64::INFINITY);
        self.full_batch.push(0);
        self.expanded_search.push(0);
        id
    }

    /// f̂(x) = ĝ(x) + ĥ(x), a lower bound on the cost of a solution through `x`.
    fn f_hat<P: BatchSpace<D>>(&self, sp: &P, i: usize) -> f64 {
        sp.cost_lower(&self.tree.pos[0], &self.tree.pos[i]) + self.h_hat[i]
    }

    fn add_samples<P: BatchSpace<D>>(
        &mut self,
        sp: &P,
        rng: &mut ChaCha8Rng,
        checks: &mut u64,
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
            let Some(x) = sp.sample(rng, c_best + self.tol) else { continue };
            let h = self.h(sp, &x);
            if c_best.is_finite() && sp.cost_lower(&self.tree.pos[0], &x) + h >= c_best {
                continue;
            }
            *checks += 1;
            if !sp.is_valid(&x) {
                continue;
            }
            self.push_sample(x, h, batch);
            added += 1;
        }
    }

    /// Frees samples and vertices that cannot lie on a better path than `c_best`, disconnects
    /// vertices with `g + ĥ > c_best` and returns their descendants that could still help to
    /// the samples (as arrivals of `batch`). Returns the number of points freed.
    fn prune<P: BatchSpace<D>>(&mut self, sp: &P, c_best: f64, batch: u64) -> usize {
        let n = self.tree.len();
        let mut on_best = vec![false; n];
        let mut v = self.best;
        while v != NO_PARENT {
            on_best[v as usize] = true;
            v = self.tree.parent[v as usize];
        }
        let useful: Vec<bool> = (0..n).map(|i| i < 2 || on_best[i] || self.f_hat(sp, i) < c_best).collect();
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
        for (neighbourhood, tol, k_nearest_pooled) in [
            (Neighbourhood::KNearest, 0.0, true),
            (Neighbourhood::KNearest, 0.0, false),
            (Neighbourhood::Radius, 0.0, true),
            (Neighbourhood::KNearest, 0.6, true),
        ] {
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
                    k_nearest_pooled,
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
    fn filtered_k_nearest_matches_brute_force() {
        // The queries behind "k nearest samples and k nearest vertices": k nearest of the
        // points a filter keeps, with growing requests when the filter drops many.
        let space = world();
        let sp = Straight {
            space: &space,
            sampler: InformedSampler::new([1.0, 1.0], [9.0, 2.0], [0.0; 2], [10.0; 2]),
            free_measure: 100.0,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let pos: Vec<[f64; 2]> = (0..500).map(|_| sp.sample(&mut rng, f64::INFINITY).unwrap()).collect();
        let mut index = sp.new_index();
        for (i, p) in pos.iter().enumerate() {
            sp.index_add(&mut index, p, i as u32);
        }
        let mut out = Vec::new();
        for (qi, q) in pos.iter().take(20).enumerate() {
            for (k, m) in [(1, 2), (7, 3), (12, 50), (600, 1)] {
                let keep = |x: u32| x.is_multiple_of(m) && x != qi as u32;
                sp.nearest_k(&mut index, &pos, q, k, &keep, &mut out);
                let mut all: Vec<(u32, f64)> = (0..pos.len() as u32)
                    .filter(|&x| keep(x))
                    .map(|x| (x, crate::euclidean(q, &pos[x as usize])))
                    .collect();
                all.sort_unstable_by(|a, b| a.1.total_cmp(&b.1));
                all.truncate(k);
                let got: Vec<f64> = out.iter().map(|o| o.1).collect();
                let want: Vec<f64> = all.iter().map(|o| o.1).collect();
                assert_eq!(got.len(), want.len(), "query {qi}, k {k}, every {m}th");
                assert!(got.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-12), "query {qi}, k {k}, every {m}th");
                assert!(out.iter().all(|o| keep(o.0)));
            }
        }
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
