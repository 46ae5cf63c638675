//! Informed RRT* (Gammell, Srinivasa & Barfoot 2014, "Informed RRT*: Optimal sampling-based path
//! planning focused via direct sampling of an admissible ellipsoidal heuristic").

use crate::rrt_star::rrt_star_loop;
use crate::{RrtStarConfig, SamplingError, SamplingResult, StateSpace};

/// Parameters of [`informed_rrt_star()`]: the same fields and defaults as RRT*'s.
pub type InformedRrtStarConfig = RrtStarConfig;

/// Plans a path from `start` to `goal` with Informed RRT*: RRT* ([`rrt_star`](crate::rrt_star()))
/// whose samples, once a solution of cost `c_best` exists, are drawn uniformly from the states
/// that could still improve it, `‖x − start‖ + ‖goal − x‖ < c_best` (a prolate hyperspheroid,
/// sampled directly in any dimension, see [`prolate_hyperspheroid_frame`](crate::prolate_hyperspheroid_frame)),
/// intersected with the bounds. Before the first solution it is exactly RRT* (same seed, same
/// tree).
///
/// Differences from the paper: the tree is not pruned when the solution improves (pruning only
/// saves time; samples already ignore the pruned region), and the goal bias stays on after the
/// first solution. The heuristic is Euclidean, so the speed-up assumes `distance` is the
/// Euclidean default.
///
/// # Input contract, complexity, errors
/// As [`rrt_star`](crate::rrt_star()).
///
/// # Examples
/// ```
/// use pp_sampling::{informed_rrt_star, InformedRrtStarConfig, StateSpace};
/// struct Open;
/// impl StateSpace<2> for Open {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, _s: &[f64; 2]) -> bool { true }
///     fn motion_valid(&self, _a: &[f64; 2], _b: &[f64; 2]) -> bool { true }
/// }
/// let config = InformedRrtStarConfig { max_iterations: 2000, ..Default::default() };
/// let r = informed_rrt_star(&Open, [1.0, 5.0], [9.0, 5.0], &config, 3).unwrap();
/// assert!(r.path.unwrap().cost < 8.2);
/// ```
pub fn informed_rrt_star<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &InformedRrtStarConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    rrt_star_loop(space, start, goal, config, seed, true)
}
