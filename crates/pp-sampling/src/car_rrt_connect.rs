//! RRT-Connect (Kuffner & LaValle 2000) for a car: a start tree driven forward from the start
//! and a goal tree whose edges are driven **toward** the goal (the tree reversed), so the two
//! halves join into a path that a forward-only (Dubins) car can drive.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::car::{
    CurveIndex, CurveSpace, Toward, car_path, certify_car, resolve_car_step, sample_state, steer_backward,
    steer_forward, validate_car_problem,
};
use crate::tree::{NO_PARENT, trace_to_root, tree_edges};
use crate::{Budget, SamplingError, SamplingResult, SamplingStats, Termination, record_cost};

/// Parameters of [`car_rrt_connect()`].
#[derive(Debug, Clone, PartialEq)]
pub struct CarRrtConnectConfig {
    /// Longest curve added in one step, in world units. Default (`None`): 0.2 × the diagonal of
    /// the `(x, y)` bounds.
    pub step: Option<f64>,
    /// When to give up (one iteration = one EXTEND of one tree and one CONNECT of the other;
    /// the trees hold at most `3 × max_iterations + 2` vertices). Default:
    /// [`Termination::default_first_solution`].
    pub termination: Termination,
    /// Copy both trees' edges into [`SamplingResult::tree_edges`] (goal-tree edges as
    /// (parent, child), the child driving to the parent). Default false.
    pub record_tree: bool,
}

impl Default for CarRrtConnectConfig {
    fn default() -> Self {
        Self { step: None, termination: Termination::default_first_solution(), record_tree: false }
    }
}

struct Half {
    pos: Vec<[f64; 3]>,
    parent: Vec<u32>,
    index: CurveIndex,
    /// Start tree: edges driven parent → child. Goal tree: child → parent.
    toward: Toward,
}

impl Half {
    fn new(root: [f64; 3], toward: Toward) -> Self {
        let mut index = CurveIndex::new();
        index.add(&root, 0);
        Self { pos: vec![root], parent: vec![NO_PARENT], index, toward }
    }

    fn push(&mut self, p: [f64; 3], parent: u32) -> u32 {
        let id = self.pos.len() as u32;
        self.pos.push(p);
        self.parent.push(parent);
        self.index.add(&p, id);
        id
    }

    /// One step of this tree from vertex `v` toward `target`: the new state, whether it is the
    /// target, and whether its edge is valid.
    fn step<S: CurveSpace + ?Sized>(
        &self,
        space: &S,
        v: u32,
        target: &[f64; 3],
        step: f64,
        checks: &mut u64,
    ) -> Option<[f64; 3]> {
        let at = self.pos[v as usize];
        let (new, valid) = match self.toward {
            Toward::Query => {
                let (new, _) = steer_forward(space, &at, target, step)?;
                *checks += 1;
                (new, space.motion_valid(&at, &new))
            }
            Toward::Vertex => {
                let (new, _) = steer_backward(space, target, &at, step)?;
                *checks += 1;
                (new, space.motion_valid(&new, &at))
            }
        };
        valid.then_some(new)
    }
}

/// Plans a car path from `start` to `goal` with RRT-Connect and returns the first one found.
///
/// The start tree grows as in [`car_rrt()`](crate::car_rrt()): from the vertex `v` minimising
/// `d(v → x)`, one step along the curve `v → x`. The goal tree grows the other way: from the
/// vertex `v` minimising `d(x → v)`, it adds the state one step **before** `v` on the curve
/// `x → v`, whose edge is the tail of that curve, driven toward `v` (a tail of a shortest curve is
/// a shortest curve). The trees take turns: one EXTENDs toward a uniform sample, the other
/// CONNECTs toward the new vertex step by step until it reaches it exactly or is blocked. Every
/// edge of the joined path is driven in its path direction, so a Dubins path only goes forward.
///
/// # Complexity
/// O(n log n) nearest queries for n vertices plus the exact curve evaluations; one motion check
/// per step; O(n) memory.
///
/// # Errors
/// As [`car_rrt()`](crate::car_rrt()) (no goal bias or tolerance: the goal tree is rooted at the
/// goal).
///
/// # Examples
/// ```
/// use pp_geometry::{footprint::Footprint, World2};
/// use pp_sampling::{car_rrt_connect, CarRrtConnectConfig, CarSpace, CurveKind, CurveSpace};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([9.0, 6.0], [11.0, 20.0]).build().unwrap();
/// let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
/// let space = CarSpace::new(&world, world.bounds(), car, 1.5, CurveKind::Dubins).unwrap();
/// let (start, goal) = ([3.0, 15.0, 1.57], [17.0, 15.0, 1.57]);
/// let r = car_rrt_connect(&space, start, goal, &CarRrtConnectConfig::default(), 1).unwrap();
/// let path = r.path.expect("under the wall");
/// assert_eq!((path.states[0], *path.states.last().unwrap()), (start, goal));
/// assert!(path.states.windows(2).all(|w| space.motion_valid(&w[0], &w[1])));
/// ```
pub fn car_rrt_connect<S: CurveSpace + ?Sized>(
    space: &S,
    start: [f64; 3],
    goal: [f64; 3],
    config: &CarRrtConnectConfig,
    seed: u64,
) -> Result<SamplingResult<3>, SamplingError> {
    config.termination.validate()?;
    let (lo, hi) = validate_car_problem(space, &start, &goal)?;
    let step = resolve_car_step(config.step, &lo, &hi)?;
    let budget = Budget::new(&config.termination);
    let max_vertices = config.termination.max_iterations.saturating_mul(3).saturating_add(2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut checks = 0u64;
    let mut stats = SamplingStats::default();

    let mut trees = [Half::new(start, Toward::Query), Half::new(goal, Toward::Vertex)];
    let mut meet: Option<(u32, u32)> = if start == goal { Some((0, 0)) } else { None };
    let mut a = 0usize;
    let mut it = 0;
    while meet.is_none() && budget.allows(it) {
        it += 1;
        let target = sample_state(&mut rng, &lo, &hi);
        let (x, y) = trees.split_at_mut(1);
        let (ta, tb) = if a == 0 { (&mut x[0], &mut y[0]) } else { (&mut y[0], &mut x[0]) };
        a = 1 - a;
        // EXTEND tree a toward the sample.
        let toward = ta.toward;
        let Some((near, d)) = ta.index.nearest(space, &ta.pos, &target, toward) else { break };
        if d == 0.0 || !d.is_finite() {
            continue;
        }
        let Some(new) = ta.step(space, near, &target, step, &mut checks) else { continue };
        let new_a = ta.push(new, near);
        // CONNECT tree b toward the new vertex.
        let toward = tb.toward;
        let Some((mut cur, mut d)) = tb.index.nearest(space, &tb.pos, &new, toward) else { continue };
        loop {
            if d == 0.0 {
                meet = Some(if a == 1 { (new_a, cur) } else { (cur, new_a) });
                break;
            }
            let n_vertices = (ta.pos.len() + tb.pos.len()) as u64;
            if !d.is_finite() || n_vertices >= max_vertices || !budget.allows(it - 1) {
                break;
            }
            let Some(next) = tb.step(space, cur, &new, step, &mut checks) else { break };
            cur = tb.push(next, cur);
            d = if next == new {
                0.0
            } else if toward == Toward::Query {
                space.distance(&next, &new)
            } else {
                space.distance(&new, &next)
            };
        }
    }

    let path = meet.map(|(v0, v1)| {
        let mut states = trace_to_root(&trees[0].pos, &trees[0].parent, v0);
        let mut back = trace_to_root(&trees[1].pos, &trees[1].parent, v1);
        back.reverse();
        states.extend(back.into_iter().skip(1));
        car_path(space, states)
    });
    if let Some(p) = &path {
        certify_car("car-rrt-connect", space, &mut checks, p, &start, &goal)?;
        record_cost(&mut stats, &budget, it, p.cost);
        stats.final_cost = Some(p.cost);
    }
    stats.iterations = it;
    stats.tree_size = trees[0].pos.len() + trees[1].pos.len();
    stats.collision_checks = checks;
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
