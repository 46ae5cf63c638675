//! BIT* (Gammell, Barfoot & Srinivasa 2020) for a car: the batch search of
//! [`bit_star`](crate::bit_star()) with exact Dubins or Reeds–Shepp curve lengths of a
//! [`CurveSpace`] as edge costs and heuristics, and curve-exact nearest neighbours.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::bit_star::{BatchSpace, Schedule, batch_core};
use crate::car::{CurveIndex, CurveSpace, Toward, car_path, certify_car, validate_car_problem};
use crate::informed::InformedSampler;
use crate::{BitStarConfig, SamplingError, SamplingResult, StatePath};

/// A curve space with the informed sampler of its `(x, y)` plane.
struct Curves<'s, S: ?Sized> {
    space: &'s S,
    plane: InformedSampler<2>,
    lo: [f64; 3],
    hi: [f64; 3],
    free_measure: f64,
}

impl<S: CurveSpace + ?Sized> BatchSpace<3> for Curves<'_, S> {
    type Index = CurveIndex;
    fn new_index(&self) -> CurveIndex {
        CurveIndex::new()
    }
    fn index_add(&self, index: &mut CurveIndex, p: &[f64; 3], id: u32) {
        index.add(p, id);
    }
    fn index_remove(&self, index: &mut CurveIndex, p: &[f64; 3], id: u32) {
        index.remove(p, id);
    }
    fn nearest_k(
        &self,
        index: &mut CurveIndex,
        pos: &[[f64; 3]],
        q: &[f64; 3],
        k: usize,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    ) {
        // Edges leave the expanded vertex q: d(q → x).
        index.nearest_k_where(self.space, pos, q, k, Toward::Vertex, keep, out);
    }
    fn within(
        &self,
        index: &mut CurveIndex,
        pos: &[[f64; 3]],
        q: &[f64; 3],
        r: f64,
        keep: &dyn Fn(u32) -> bool,
        out: &mut Vec<(u32, f64)>,
    ) {
        let mut found = Vec::new();
        index.within(self.space, pos, q, r, Toward::Vertex, &mut found);
        out.extend(found.into_iter().filter(|x| keep(x.0)));
    }
    fn is_valid(&self, s: &[f64; 3]) -> bool {
        self.space.is_valid(s)
    }
    fn motion_valid(&self, a: &[f64; 3], b: &[f64; 3]) -> bool {
        self.space.motion_valid(a, b)
    }
    fn cost(&self, a: &[f64; 3], b: &[f64; 3]) -> f64 {
        self.space.distance(a, b)
    }
    /// The exact curve length: the shortest motion without obstacles, a lower bound with them.
    fn cost_lower(&self, a: &[f64; 3], b: &[f64; 3]) -> f64 {
        self.space.distance(a, b)
    }
    /// `(x, y)` from the ellipse of foci start and goal and transverse diameter `c` (it holds
    /// every state whose curve lengths from the start and to the goal sum to less than `c`:
    /// curves are no shorter than straight lines), the heading uniform.
    fn sample(&self, rng: &mut ChaCha8Rng, c: f64) -> Option<[f64; 3]> {
        let xy = self.plane.sample(rng, c)?;
        let theta = self.lo[2] + (self.hi[2] - self.lo[2]) * rng.random::<f64>();
        Some([xy[0], xy[1], theta])
    }
    fn sampled_measure(&self, c: f64) -> f64 {
        (self.plane.measure(c) * (self.hi[2] - self.lo[2])).min(self.free_measure)
    }
    fn region_entry(&self, _start: &[f64; 3], goal: &[f64; 3], _tol: f64) -> [f64; 3] {
        *goal
    }
    fn finish(
        &self,
        name: &'static str,
        checks: &mut u64,
        states: Vec<[f64; 3]>,
        start: &[f64; 3],
        goal: &[f64; 3],
        _tol: f64,
    ) -> Result<StatePath<3>, SamplingError> {
        let path = car_path(self.space, states);
        certify_car(name, self.space, checks, &path, start, goal)?;
        Ok(path)
    }
}

/// Plans a car path from `start` to `goal` with BIT* and improves it until the termination
/// condition holds (or the first solution with `stop_at_first_solution`, or a solution of the
/// obstacle-free curve length).
///
/// The search is [`bit_star`](crate::bit_star())'s, with the same [`BitStarConfig`] and the
/// same queue, pruning and batch rules; only the space's measures change:
/// - an edge `(v, x)` is the curve driven from `v` to `x` and costs its exact length
///   ([`CurveSpace::distance`], asymmetric for Dubins); ĉ is that length, ĝ(x) the length from
///   the start and ĥ(x) the length to the goal (all exact without obstacles, so admissible);
/// - neighbours are the k nearest (or those within the RGG radius, d = 3) under the curve
///   metric from the expanded vertex, exact: a k-d tree on `(x, y)` gives Euclidean lower bounds
///   and the candidates' curve lengths decide;
/// - samples are uniform in the bounds, then, once a solution of cost c exists, `(x, y)` from
///   the ellipse of foci start and goal and transverse diameter c with the heading uniform,
///   keeping those with ĝ + ĥ < c.
///
/// The goal is the goal pose itself: `config.goal_tolerance` must be 0.
///
/// # Errors
/// As [`bit_star`](crate::bit_star()) (start and goal checked as by
/// [`car_rrt`](crate::car_rrt())), and [`SamplingError::InvalidParameter`] for a non-zero goal
/// tolerance.
///
/// # Examples
/// ```
/// use pp_geometry::{footprint::Footprint, World2};
/// use pp_sampling::{car_bit_star, BitStarConfig, CarSpace, CurveKind, Termination};
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([9.0, 0.0], [11.0, 12.0]).build().unwrap();
/// let car = Footprint::new(2.0, 1.0, 0.5).unwrap();
/// let space = CarSpace::new(&world, world.bounds(), car, 1.5, CurveKind::Dubins).unwrap();
/// let config = BitStarConfig { termination: Termination::iterations(3000), ..Default::default() };
/// let r = car_bit_star(&space, [3.0, 3.0, 0.0], [17.0, 3.0, 0.0], &config, 5).unwrap();
/// let path = r.path.expect("over the wall");
/// assert!(path.cost >= 2.0 * 7.0f64.hypot(9.0) - 1e-9); // at least the way over the wall top
/// assert!(r.stats.cost_history.windows(2).all(|w| w[1].cost < w[0].cost));
/// ```
pub fn car_bit_star<S: CurveSpace + ?Sized>(
    space: &S,
    start: [f64; 3],
    goal: [f64; 3],
    config: &BitStarConfig,
    seed: u64,
) -> Result<SamplingResult<3>, SamplingError> {
    if config.goal_tolerance != 0.0 {
        return Err(SamplingError::InvalidParameter {
            name: "goal_tolerance",
            value: config.goal_tolerance,
            expected: "0: car paths end exactly at the goal pose",
        });
    }
    let (lo, hi) = validate_car_problem(space, &start, &goal)?;
    let plane = InformedSampler::new([start[0], start[1]], [goal[0], goal[1]], [lo[0], lo[1]], [hi[0], hi[1]]);
    let curves = Curves { space, plane, lo, hi, free_measure: space.free_measure() };
    batch_core("car-bit-star", &curves, 3, start, goal, config, Schedule::BIT_STAR, seed, None)
}
