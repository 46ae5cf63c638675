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
/// When the best cost has fallen by `prune_threshold` (5% by default, OMPL's) since the last
/// prune, every vertex whose heuristic `f̂(x) = ‖x − start‖ + ‖goal − x‖` is not below `c_best`
/// is freed with its descendants (the best path's vertices are kept), its k-d tree entry too
/// (the tree is rebuilt), and the radius form uses the informed set's measure. When the
/// informed set barely meets the bounds and 1000 rejection attempts fail, the iteration draws
/// nothing (no fall-back to the whole box). The heuristic is Euclidean, so the speed-up assumes
/// `distance` is the Euclidean default.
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
/// let config = InformedRrtStarConfig { termination: pp_sampling::Termination::iterations(2000), ..Default::default() };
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
    rrt_star_loop(space, start, goal, config, seed, true, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Termination;

    /// 10 x 10 square with a box [4, 6] x [2, 8]; dense segment checks (test only).
    struct Boxed;
    impl StateSpace<2> for Boxed {
        fn bounds(&self) -> ([f64; 2], [f64; 2]) {
            ([0.0, 0.0], [10.0, 10.0])
        }
        fn is_valid(&self, s: &[f64; 2]) -> bool {
            !(s[0] >= 4.0 && s[0] <= 6.0 && s[1] >= 2.0 && s[1] <= 8.0)
        }
        fn motion_valid(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
            (0..=300).all(|k| self.is_valid(&self.interpolate(a, b, k as f64 / 300.0)))
        }
    }

    #[test]
    fn after_each_prune_the_tree_holds_only_vertices_that_can_improve_the_solution() {
        let (start, goal) = ([1.0, 5.0], [9.0, 5.0]);
        for neighbourhood in [crate::Neighbourhood::KNearest, crate::Neighbourhood::Radius] {
            for seed in 0..3 {
                let mut prunes = 0;
                let mut sizes = Vec::new();
                let mut hook = |pos: &[[f64; 2]], c_best: f64, best: &[[f64; 2]]| {
                    prunes += 1;
                    sizes.push(pos.len());
                    for p in pos {
                        let f = crate::euclidean(&start, p) + crate::euclidean(p, &goal);
                        assert!(f < c_best || best.contains(p), "seed {seed}: {p:?} has f = {f} >= c_best {c_best}");
                    }
                    assert_eq!(best.first(), Some(&start));
                };
                let config = InformedRrtStarConfig {
                    termination: Termination::iterations(3000),
                    step: Some(1.5),
                    neighbourhood,
                    ..Default::default()
                };
                let r = rrt_star_loop(&Boxed, start, goal, &config, seed, true, Some(&mut hook)).unwrap();
                assert!(prunes >= 2, "seed {seed}: only {prunes} prunes");
                assert!(r.stats.pruned_vertices > 0);
                assert!(r.path.is_some());
            }
        }
    }
}
