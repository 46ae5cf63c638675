//! RRT-Connect (Kuffner & LaValle 2000, "RRT-Connect: An efficient approach to single-query path
//! planning").

use crate::nn::NearIndex;
use crate::tree::{NO_PARENT, trace_to_root, tree_edges};
use crate::{
    Budget, Checker, SamplingError, SamplingResult, SamplingStats, StatePath, StateSpace, Termination, certify,
    record_cost, resolve_step, sample_box, steer, validate_problem,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Parameters of [`rrt_connect()`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtConnectConfig {
    /// Longest edge added in one extension (OMPL's range), in state units (metres, or radians
    /// for joint space; the seed arm case uses π/25); > 0 and at least 10⁻⁹ × the diagonal
    /// of the bounds. Default (`None`): 0.2 × the diagonal of the bounds, OMPL's
    /// default ([`default_step`](crate::default_step)).
    pub step: Option<f64>,
    /// When to give up. An iteration is one sample (one EXTEND of one tree and one CONNECT of
    /// the other); the trees together hold at most `3 × max_iterations + 2` vertices (CONNECT
    /// stops at `2 × max_iterations + 2`, and each EXTEND adds one). Default: [`Termination::default_first_solution`] (10⁶ samples or 10 s);
    /// the search also ends when the trees meet.
    pub termination: Termination,
    /// Copy both trees' edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for RrtConnectConfig {
    fn default() -> Self {
        Self { step: None, termination: Termination::default_first_solution(), record_tree: false }
    }
}

struct Half<const D: usize> {
    pos: Vec<[f64; D]>,
    parent: Vec<u32>,
    index: NearIndex<D>,
}

impl<const D: usize> Half<D> {
    fn new(root: [f64; D]) -> Self {
        let mut index = NearIndex::new();
        index.add(&root, 0);
        Self { pos: vec![root], parent: vec![NO_PARENT], index }
    }

    fn push(&mut self, p: [f64; D], parent: u32) -> u32 {
        let id = self.push_unindexed(p, parent);
        self.index.add(&p, id);
        id
    }

    /// Adds a vertex without indexing it (see [`index_from`](Half::index_from)).
    fn push_unindexed(&mut self, p: [f64; D], parent: u32) -> u32 {
        let id = self.pos.len() as u32;
        self.pos.push(p);
        self.parent.push(parent);
        id
    }

    /// Indexes the vertices from `first` on in [`balanced_order`]. A CONNECT chain is a line of
    /// up to extent / step vertices; added in their order, a k-d tree splits ever deeper at one
    /// end and kiddo rebuilds it whole again and again (issue 17: quadratic; with bounds ±10⁴
    /// and a step of 1, 100 000 iterations took 20× longer than with the default step).
    fn index_from(&mut self, first: usize) {
        for j in balanced_order(self.pos.len() - first) {
            let id = first + j;
            self.index.add(&self.pos[id], id as u32);
        }
    }
}

/// The indices `0..n` in bit-reversed order (0, n/2, n/4, 3n/4, … for a power of two): every
/// prefix is spread evenly over the range, so points of a line inserted in this order split a
/// k-d tree evenly.
pub(crate) fn balanced_order(n: usize) -> impl Iterator<Item = usize> {
    let m = n.next_power_of_two();
    let bits = m.trailing_zeros();
    (0..m).map(move |i| if bits == 0 { 0 } else { i.reverse_bits() >> (usize::BITS - bits) }).filter(move |&j| j < n)
}

/// Plans a path from `start` to `goal` with RRT-Connect: two trees, rooted at start and goal,
/// take turns; one EXTENDs one step towards a uniform sample, then the other CONNECTs (extends
/// repeatedly, `step` at a time) towards the new vertex until it reaches it or is blocked. The
/// trees meeting ends the search. The path is the first one found, not optimised.
///
/// There is no goal bias or tolerance: the goal tree is rooted exactly at `goal`.
/// During CONNECT the newest vertex is always the nearest one to the target (it is closer
/// than the previous nearest), so only the first step queries the k-d tree.
///
/// # Input contract
/// `start` and `goal` must be finite, inside the bounds and valid states.
///
/// # Complexity
/// O(n log n) for n vertices (one nearest query per EXTEND and per CONNECT), one motion check
/// per step; O(n) memory.
///
/// # Errors
/// [`SamplingError`] for non-finite, out-of-bounds or colliding start/goal, empty bounds or a
/// non-positive step.
///
/// # Examples
/// ```
/// use pp_sampling::{rrt_connect, RrtConnectConfig, StateSpace};
/// struct Open;
/// impl StateSpace<3> for Open {
///     fn bounds(&self) -> ([f64; 3], [f64; 3]) { ([0.0; 3], [10.0; 3]) }
///     fn is_valid(&self, _s: &[f64; 3]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 3], _b: &[f64; 3]) -> bool { true }
/// }
/// let config = RrtConnectConfig { step: Some(1.0), ..Default::default() };
/// let r = rrt_connect(&Open, [1.0; 3], [9.0; 3], &config, 5).unwrap();
/// let path = r.path.unwrap();
/// assert_eq!((path.states[0], *path.states.last().unwrap()), ([1.0; 3], [9.0; 3]));
/// // every edge is at most one step long
/// assert!(path.states.windows(2).all(|w| pp_sampling::euclidean(&w[0], &w[1]) <= 1.0 + 1e-12));
/// // the default step is 0.2 x the diagonal of the bounds, 0.2 x 10√3 here
/// let r = rrt_connect(&Open, [1.0; 3], [9.0; 3], &RrtConnectConfig::default(), 5).unwrap();
/// assert!(r.path.unwrap().states.windows(2).all(|w| pp_sampling::euclidean(&w[0], &w[1]) <= 0.2 * 300f64.sqrt() + 1e-12));
/// ```
pub fn rrt_connect<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &RrtConnectConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    config.termination.validate()?;
    let (lo, hi) = validate_problem(space, &start, &goal)?;
    let step = resolve_step(config.step, &lo, &hi)?;
    let budget = Budget::new(&config.termination);
    let max_vertices = config.termination.max_iterations.saturating_mul(2).saturating_add(2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut check = Checker::new(space);
    let mut stats = SamplingStats::default();

    let mut trees = [Half::new(start), Half::new(goal)];
    // (vertex in tree 0, vertex in tree 1) where the trees meet.
    let mut meet: Option<(u32, u32)> = if start == goal { Some((0, 0)) } else { None };
    let mut a = 0usize; // the tree that EXTENDs this iteration
    let mut it = 0;
    while meet.is_none() && budget.allows(it) {
        it += 1;
        let target = sample_box(&mut rng, &lo, &hi);
        let (ta, tb) = if a == 0 {
            let (x, y) = trees.split_at_mut(1);
            (&mut x[0], &mut y[0])
        } else {
            let (x, y) = trees.split_at_mut(1);
            (&mut y[0], &mut x[0])
        };
        // EXTEND tree a towards the sample.
        let Some((near, d2)) = ta.index.nearest(&target) else { break };
        if d2 > 0.0 {
            let from = ta.pos[near as usize];
            let new = steer(&from, &target, d2.sqrt(), step);
            if check.motion(&from, &new) {
                let new_a = ta.push(new, near);
                // CONNECT tree b towards the new vertex.
                if let Some((mut cur, e2)) = tb.index.nearest(&new) {
                    // The chain is indexed once it ends (the loop makes no queries).
                    let chain_start = tb.pos.len();
                    let mut dist = e2.sqrt();
                    loop {
                        let from = tb.pos[cur as usize];
                        if dist == 0.0 {
                            meet = Some(if a == 0 { (new_a, cur) } else { (cur, new_a) });
                            break;
                        }
                        let next = steer(&from, &new, dist, step);
                        let n_vertices = (ta.pos.len() + tb.pos.len()) as u64;
                        if n_vertices >= max_vertices || !budget.allows(it - 1) || !check.motion(&from, &next) {
                            break;
                        }
                        cur = tb.push_unindexed(next, cur);
                        dist = if next == new { 0.0 } else { crate::euclidean(&next, &new) };
                    }
                    tb.index_from(chain_start);
                }
            }
        }
        a = 1 - a;
    }

    let path = meet.map(|(v0, v1)| {
        let mut states = trace_to_root(&trees[0].pos, &trees[0].parent, v0);
        let mut back = trace_to_root(&trees[1].pos, &trees[1].parent, v1);
        back.reverse();
        // Both halves contain the meeting state; keep it once.
        states.extend(back.into_iter().skip(1));
        StatePath::from_states(space, states)
    });
    if let Some(p) = &path {
        certify("rrt-connect", &mut check, p, &start, &goal)?;
        record_cost(&mut stats, &budget, it, p.cost);
        stats.final_cost = Some(p.cost);
    }
    stats.iterations = it;
    stats.tree_size = trees[0].pos.len() + trees[1].pos.len();
    stats.collision_checks = check.checks;
    stats.time_us = budget.elapsed_us();
    let tree_edges = if config.record_tree {
        let mut e = tree_edges(&trees[0].pos, &trees[0].parent);
        e.extend(tree_edges(&trees[1].pos, &trees[1].parent));
        e
    } else {
        Vec::new()
    };
    Ok(SamplingResult { path, stats, tree_edges })
}

#[cfg(test)]
mod tests {
    use super::balanced_order;

    #[test]
    fn balanced_order_is_a_permutation_whose_prefixes_spread_evenly() {
        for n in [0, 1, 2, 3, 7, 8, 100, 1000, 4096] {
            let order: Vec<usize> = balanced_order(n).collect();
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "n = {n}");
            // For a power of two, the first 2^k indices fall one in each of the 2^k equal
            // parts of the range.
            if !n.is_power_of_two() {
                continue;
            }
            let m = n;
            for k in 0..m.trailing_zeros() {
                let parts = 1usize << k;
                let mut hit = vec![false; parts];
                for &j in order.iter().take(parts) {
                    let part = j * parts / m;
                    assert!(!hit[part], "n = {n}: two of the first {parts} in part {part}");
                    hit[part] = true;
                }
            }
        }
    }
}
