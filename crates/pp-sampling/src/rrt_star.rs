//! RRT* (Karaman & Frazzoli 2011, "Sampling-based algorithms for optimal motion planning"), and
//! the loop it shares with Informed RRT*.

use crate::informed::{InformedSampler, unit_ball_volume};
use crate::nn::NearIndex;
use crate::tree::{CostTree, NO_PARENT};
use crate::{
    Budget, Checker, SamplingError, SamplingResult, SamplingStats, StatePath, StateSpace, Termination, certify,
    record_cost, resolve_step, sample_box, steer, validate_goal_bias, validate_positive, validate_problem,
    validate_tolerance,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Which vertices RRT* (and BIT*) consider as parents and rewiring candidates of a new state.
///
/// # Examples
/// ```
/// use pp_sampling::{Neighbourhood, RrtStarConfig};
/// assert_eq!(RrtStarConfig::default().neighbourhood, Neighbourhood::KNearest);
/// let radius_form = RrtStarConfig { neighbourhood: Neighbourhood::Radius, ..Default::default() };
/// assert_ne!(radius_form, RrtStarConfig::default());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Neighbourhood {
    /// The k nearest vertices, `k = ⌈k_RRT · ln(n + 1)⌉` ([`rrt_star_k`]): OMPL's default.
    #[default]
    KNearest,
    /// The vertices within the radius of [`rrt_star_radius`].
    Radius,
}

/// Parameters of [`rrt_star()`] and [`informed_rrt_star()`](crate::informed_rrt_star).
#[derive(Debug, Clone, PartialEq)]
pub struct RrtStarConfig {
    /// Longest edge added in one extension (η in Karaman & Frazzoli, OMPL's range), in state
    /// units (metres, or radians for joint space); > 0 and at least 10⁻⁹ × the diagonal
    /// of the bounds. It also caps the rewiring radius and, in the k-nearest form, the length
    /// of a rewiring edge (as OMPL). Default (`None`): 0.2 × the diagonal of the bounds
    /// ([`default_step`](crate::default_step)).
    pub step: Option<f64>,
    /// Probability in [0, 1] that a sample is the goal itself, while no vertex lies in the goal
    /// region. Default: 0.05 (OMPL's).
    pub goal_bias: f64,
    /// The goal region: a vertex within this distance of the goal whose straight motion to the
    /// goal is valid ends a solution; ≥ 0 and never more than the step (goal edges obey the
    /// step). Default (`None`): the step.
    pub goal_tolerance: Option<f64>,
    /// When to stop. Default: [`Termination::default_anytime`] (10⁶ samples or 1 s): RRT* is
    /// anytime and uses the whole budget unless `stop_at_first_solution` is set.
    pub termination: Termination,
    /// Factor (> 0) on the smallest constants of the k-nearest and radius forms that
    /// guarantee asymptotic optimality, see [`rrt_star_k`] and [`rrt_star_radius`].
    /// Default: 1.1 (OMPL's `rewire_factor`).
    pub rewire_factor: f64,
    /// k-nearest or radius neighbourhoods. Default: [`Neighbourhood::KNearest`] (OMPL's).
    pub neighbourhood: Neighbourhood,
    /// Informed RRT* only: prune the tree when the best cost has fallen by at least this
    /// fraction since the last prune, in [0, 1). Default: 0.05 (OMPL's `prune_threshold`).
    pub prune_threshold: f64,
    /// Return as soon as a first solution exists instead of optimising until the budget is
    /// spent. Default: false.
    pub stop_at_first_solution: bool,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for RrtStarConfig {
    fn default() -> Self {
        Self {
            step: None,
            goal_bias: 0.05,
            goal_tolerance: None,
            termination: Termination::default_anytime(),
            rewire_factor: 1.1,
            neighbourhood: Neighbourhood::KNearest,
            prune_threshold: 0.05,
            stop_at_first_solution: false,
            record_tree: false,
        }
    }
}

/// The RRT* rewiring radius for a tree of `n_vertices` vertices in dimension `dimension`,
/// as OMPL's `RRTstar` computes it:
///
/// ```text
/// r(n) = min(max_radius, γ · (ln n / n)^(1/d)),
/// γ    = rewire_factor · (2 · (1 + 1/d) · μ(X_free) / ζ_d)^(1/d)
/// ```
///
/// where μ(X_free) is `free_measure` (the free-space volume, or the informed set's measure)
/// and ζ_d the volume of the unit d-ball. With `rewire_factor > 1` this γ exceeds
/// γ*_RRT* = (2 (1 + 1/d))^(1/d) (μ(X_free)/ζ_d)^(1/d) of Karaman & Frazzoli (2011), which
/// makes RRT* asymptotically optimal. For n < 2 the result is `max_radius`.
///
/// # Examples
/// ```
/// // 100 vertices in a 10 x 10 square: γ = 1.1 · √(2 · 1.5 · 100/π) ≈ 10.75, r ≈ 10.75 · √(ln 100 / 100) ≈ 2.31
/// let r = pp_sampling::rrt_star_radius(100, 2, 100.0, 1.1, 10.0);
/// assert!((r - 2.3067).abs() < 1e-3);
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
    let gamma = rewire_factor * (2.0 * (1.0 + 1.0 / d) * free_measure / unit_ball_volume(dimension)).powf(1.0 / d);
    let n = n_vertices as f64;
    (gamma * (n.ln() / n).powf(1.0 / d)).min(max_radius)
}

/// The number of neighbours of the k-nearest RRT*, as OMPL's `RRTstar` computes it for a
/// tree of `n_vertices` vertices (the new state not counted):
///
/// ```text
/// k(n)  = ⌈k_RRT · ln(n + 1)⌉,
/// k_RRT = rewire_factor · 2^(d+1) · e · (1 + 1/d)
/// ```
///
/// (Karaman & Frazzoli 2011's constant for k-nearest RRT*; the k-nearest PRM*'s e (1 + 1/d),
/// which BIT* uses, is smaller.) At least 1.
///
/// # Examples
/// ```
/// // d = 2: k_RRT = 1.1 · 8 · e · 1.5 ≈ 35.9; ln(100) ≈ 4.6, so k = 166
/// assert_eq!(pp_sampling::rrt_star_k(99, 2, 1.1), 166);
/// assert_eq!(pp_sampling::rrt_star_k(0, 3, 1.1), 1);
/// ```
pub fn rrt_star_k(n_vertices: usize, dimension: usize, rewire_factor: f64) -> usize {
    let d = dimension.max(1) as f64;
    let k_rrt = rewire_factor * 2f64.powf(d + 1.0) * std::f64::consts::E * (1.0 + 1.0 / d);
    ((k_rrt * ((n_vertices + 1) as f64).ln()).ceil() as usize).max(1)
}

/// Plans a path from `start` to `goal` with RRT* and keeps improving it until the budget is
/// spent (or until the first solution with `stop_at_first_solution`, or until the solution
/// costs `distance(start, goal)`, a lower bound on every path: it first tries the straight
/// motion from start to goal).
///
/// Each iteration steers at most `step` from the nearest vertex towards a sample (the goal
/// with probability `goal_bias` while no vertex lies in the goal region, else uniform), then,
/// among its neighbours (the [`rrt_star_k`] nearest vertices closer than `step`, or those
/// within the radius of [`rrt_star_radius`] with n = vertices + 1, capped at `step` and μ from
/// [`StateSpace::free_measure`]), picks the parent that gives the cheapest valid connection
/// (choose-parent, neighbours tried in order of cost) and reconnects every neighbour that
/// becomes cheaper through the new vertex (rewire; descendants' costs follow), as OMPL's
/// `RRTstar` with its defaults. Vertices within `goal_tolerance` of the goal whose straight
/// motion to the goal is valid are goal candidates; the best solution is the cheapest
/// candidate plus its final edge, re-evaluated after every rewire, so the recorded costs
/// ([`SamplingStats::cost_history`]) never increase. The returned path is re-checked state by
/// state and edge by edge ([`SamplingError::UncertifiedPath`] if that fails, a bug).
///
/// # Input contract
/// `start` and `goal` must be finite, inside the bounds and valid states.
///
/// # Complexity
/// O(n log n) expected time for n iterations (k-d tree queries with O(log n) neighbours); each
/// iteration does O(log n) motion checks. O(n) memory, n ≤ `termination.max_iterations`.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, empty bounds, a
/// step below 10⁻⁹ × the longest extent, goal bias outside [0, 1], negative tolerance, a
/// non-positive `rewire_factor` or a `prune_threshold` outside [0, 1).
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
/// /// A box in the middle: the straight motion is blocked.
/// struct Boxed;
/// impl StateSpace<2> for Boxed {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, s: &[f64; 2]) -> bool { !(s[0] > 4.0 && s[0] < 6.0 && s[1] > 2.0 && s[1] < 8.0) }
///     fn motion_valid(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
///         (0..=200).all(|k| self.is_valid(&self.interpolate(a, b, k as f64 / 200.0)))
///     }
/// }
/// let config = RrtStarConfig { termination: pp_sampling::Termination::iterations(2000), ..Default::default() };
/// let r = rrt_star(&Boxed, [1.0, 5.0], [9.0, 5.0], &config, 3).unwrap();
/// let cost = r.path.unwrap().cost;
/// let optimum = 2.0 * 3f64.hypot(3.0) + 2.0; // over a corner of the box
/// assert!(cost >= optimum - 1e-6 && cost < 1.05 * optimum);
/// assert!(r.stats.cost_history.windows(2).all(|w| w[1].cost <= w[0].cost && w[1].time_us >= w[0].time_us));
/// ```
pub fn rrt_star<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &RrtStarConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    rrt_star_loop(space, start, goal, config, seed, false, None)
}

/// What a prune hook sees: the tree's states after a prune, the best cost that triggered it,
/// and the states of the best path.
pub(crate) type PruneHook<'h, const D: usize> = &'h mut dyn FnMut(&[[f64; D]], f64, &[[f64; D]]);

/// The RRT* loop; `informed` switches sampling to the informed set once a solution exists and
/// prunes the tree when the solution improves.
pub(crate) fn rrt_star_loop<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &RrtStarConfig,
    seed: u64,
    informed: bool,
    mut on_prune: Option<PruneHook<'_, D>>,
) -> Result<SamplingResult<D>, SamplingError> {
    let name = if informed { "informed-rrt-star" } else { "rrt-star" };
    validate_goal_bias(config.goal_bias)?;
    validate_positive("rewire_factor", config.rewire_factor)?;
    if !(0.0..1.0).contains(&config.prune_threshold) {
        return Err(SamplingError::InvalidParameter {
            name: "prune_threshold",
            value: config.prune_threshold,
            expected: "in [0, 1)",
        });
    }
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
    let sampler = InformedSampler::new(start, goal, lo, hi);
    let free_measure = space.free_measure();

    let mut tree = CostTree::new();
    tree.push(start, NO_PARENT, 0.0);
    let mut index = NearIndex::new();
    index.add(&start, 0);
    // Vertices with a valid straight motion to the goal, and the length of that motion.
    let mut candidates: Vec<(u32, f64)> = Vec::new();
    let mut best: Option<(u32, f64)> = None;
    let mut near: Vec<(u32, f64)> = Vec::new();
    // Motion validity from each neighbour to the new state found during choose-parent
    // (0 unknown, 1 valid, -1 invalid), reused by the rewire (symmetric motions).
    let mut valid: Vec<i8> = Vec::new();
    let mut last_prune_cost = f64::INFINITY;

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
            if informed
                && let Some((bv, c_best)) = best
                && c_best < last_prune_cost * (1.0 - config.prune_threshold)
            {
                last_prune_cost = c_best;
                let (pruned, new_bv) = prune(&mut tree, &mut index, &mut candidates, bv, |p| sampler.f_hat(p) < c_best);
                stats.pruned_vertices += pruned as u64;
                best = Some((new_bv, c_best));
                if let Some(hook) = on_prune.as_mut() {
                    hook(&tree.pos, c_best, &tree.path_to(new_bv));
                }
            }
        }
        let optimal = best.is_some_and(|b| b.1 <= lower_bound);
        let good_enough = best.is_some_and(|b| budget.cost_reached(b.1));
        if optimal || good_enough || (config.stop_at_first_solution && best.is_some()) || !budget.allows(it) {
            break;
        }
        it += 1;
        candidates_changed = false;
        let c_best = best.map_or(f64::INFINITY, |b| b.1);
        let target = if candidates.is_empty() && rng.random::<f64>() < config.goal_bias {
            goal
        } else if informed {
            match sampler.sample(&mut rng, c_best) {
                Some(x) => x,
                None => continue,
            }
        } else {
            sample_box(&mut rng, &lo, &hi)
        };
        let Some((nearest, d2)) = index.nearest(&target) else { break };
        if d2 == 0.0 {
            continue;
        }
        let from = tree.pos[nearest as usize];
        let new = steer(&from, &target, d2.sqrt(), step);
        if !check.motion(&from, &new) {
            continue;
        }
        near.clear();
        match config.neighbourhood {
            Neighbourhood::KNearest => {
                let k = rrt_star_k(tree.len(), D, config.rewire_factor);
                index.nearest_k(&new, k, &mut near);
                // As OMPL: a k-nearest neighbour connects only if it is closer than the step.
                near.retain(|&(v, d2)| v == nearest || d2 < step * step);
                for n in &mut near {
                    n.1 = space.distance(&tree.pos[n.0 as usize], &new);
                }
            }
            Neighbourhood::Radius => {
                let measure = if informed { sampler.measure(c_best).min(free_measure) } else { free_measure };
                let radius = rrt_star_radius(tree.len() + 1, D, measure, config.rewire_factor, step);
                index.within(&new, radius, |v, _| near.push((v, space.distance(&tree.pos[v as usize], &new))));
            }
        }
        if !near.iter().any(|n| n.0 == nearest) {
            near.push((nearest, space.distance(&from, &new)));
        }
        // Choose parent: the cheapest valid connection, trying neighbours in order of cost.
        near.sort_unstable_by(|a, b| {
            (tree.cost[a.0 as usize] + a.1).total_cmp(&(tree.cost[b.0 as usize] + b.1)).then(a.0.cmp(&b.0))
        });
        valid.clear();
        valid.resize(near.len(), 0);
        let mut parent = nearest;
        let mut cost = tree.cost[nearest as usize] + space.distance(&from, &new);
        for (k, &(v, d)) in near.iter().enumerate() {
            let c = tree.cost[v as usize] + d;
            if v == nearest {
                valid[k] = 1;
                break;
            }
            if c >= cost {
                break;
            }
            if check.motion(&tree.pos[v as usize], &new) {
                valid[k] = 1;
                parent = v;
                cost = c;
                break;
            }
            valid[k] = -1;
        }
        let id = tree.push(new, parent, cost);
        index.add(&new, id);
        // Rewire.
        for (k, &(v, d)) in near.iter().enumerate() {
            if v != parent
                && cost + d < tree.cost[v as usize]
                && valid[k] != -1
                && (valid[k] == 1 || check.motion(&new, &tree.pos[v as usize]))
            {
                tree.reparent(v, id, cost + d);
                candidates_changed = true;
            }
        }
        if new == goal {
            candidates.push((id, 0.0));
            candidates_changed = true;
        } else {
            let dg = space.distance(&new, &goal);
            if dg <= tolerance && check.motion(&new, &goal) {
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
        StatePath::from_states(space, states)
    });
    if let Some(p) = &path {
        certify(name, &mut check, p, &start, &goal)?;
    }
    stats.final_cost = path.as_ref().map(|p| p.cost);
    stats.iterations = it;
    stats.tree_size = tree.len();
    stats.collision_checks = check.checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree { tree.edges() } else { Vec::new() };
    Ok(SamplingResult { path, stats, tree_edges })
}

/// Frees every vertex `v` with `!keep(pos[v])` together with its descendants (the start and
/// the best path's vertices are always kept), renumbers the rest, rebuilds the k-d tree and
/// drops freed goal candidates. Returns the number of freed vertices and the new id of
/// `best_vertex`.
fn prune<const D: usize>(
    tree: &mut CostTree<D>,
    index: &mut NearIndex<D>,
    candidates: &mut Vec<(u32, f64)>,
    best_vertex: u32,
    keep: impl Fn(&[f64; D]) -> bool,
) -> (usize, u32) {
    let n = tree.len();
    let mut on_best = vec![false; n];
    let mut v = best_vertex;
    while v != NO_PARENT {
        on_best[v as usize] = true;
        v = tree.parent[v as usize];
    }
    let mut kept = vec![false; n];
    kept[0] = true;
    let mut stack = vec![0u32];
    while let Some(v) = stack.pop() {
        for &c in &tree.children[v as usize] {
            if on_best[c as usize] || keep(&tree.pos[c as usize]) {
                kept[c as usize] = true;
                stack.push(c);
            }
        }
    }
    let map = tree.retain(&kept);
    candidates.retain_mut(|c| {
        c.0 = map[c.0 as usize];
        c.0 != NO_PARENT
    });
    *index = NearIndex::new();
    for (v, p) in tree.pos.iter().enumerate() {
        index.add(p, v as u32);
    }
    (n - tree.len(), map[best_vertex as usize])
}
