//! ABIT*: Advanced Batch Informed Trees (Strub & Gammell 2020, "Advanced BIT* (ABIT*):
//! Sampling-based planning with advanced graph-search techniques", ICRA 2020).

use crate::bit_star::{Schedule, batch_search};
use crate::rrt_star::Neighbourhood;
use crate::{BitStarConfig, SamplingError, SamplingResult, StateSpace, Termination};

/// Parameters of [`abit_star()`].
///
/// # Examples
/// ```
/// let c = pp_sampling::AbitStarConfig::default();
/// assert_eq!((c.initial_inflation, c.inflation_scaling, c.truncation_scaling), (1e6, 10.0, 5.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct AbitStarConfig {
    /// Valid samples added per batch, ≥ 1. Default: 100 (OMPL's).
    pub batch_size: usize,
    /// Most batches (memory cap of a run that finds nothing, as BIT*'s). Default: 10 000.
    pub max_batches: u64,
    /// When to stop; an iteration is an edge taken from the edge queue. Default:
    /// [`Termination::default_anytime`] (10⁶ edges or 1 s): ABIT* is anytime.
    pub termination: Termination,
    /// Factor (> 0) on the neighbourhood constants, as [`BitStarConfig::rewire_factor`].
    /// Default: 1.1.
    pub rewire_factor: f64,
    /// k-nearest or radius neighbourhoods. Default: [`Neighbourhood::KNearest`].
    pub neighbourhood: Neighbourhood,
    /// k nearest of samples and vertices pooled, as [`BitStarConfig::k_nearest_pooled`].
    /// Default: true.
    pub k_nearest_pooled: bool,
    /// ε_infl of the first search on every batch, finite and ≥ 1. Default: 10⁶ (OMPL's
    /// `initial_inflation_factor`: a nearly greedy search for a first or better path).
    pub initial_inflation: f64,
    /// η_infl ≥ 0: the second search on a batch uses ε_infl = 1 + η_infl / q (q vertices and
    /// samples). Default: 10 (OMPL's `inflation_scaling_parameter`).
    pub inflation_scaling: f64,
    /// η_trunc ≥ 0: every search on a batch stops once no queued edge can improve the solution
    /// by more than the factor ε_trunc = 1 + η_trunc / q. Default: 5 (OMPL's
    /// `truncation_scaling_parameter`).
    pub truncation_scaling: f64,
    /// Radius (≥ 0) of the goal region, as [`BitStarConfig::goal_tolerance`]. Default: 0.
    pub goal_tolerance: f64,
    /// Return as soon as a first solution exists. Default: false.
    pub stop_at_first_solution: bool,
    /// Copy the tree's edges into [`SamplingResult::tree_edges`]. Default: false.
    pub record_tree: bool,
}

impl Default for AbitStarConfig {
    fn default() -> Self {
        Self {
            batch_size: 100,
            max_batches: 10_000,
            termination: Termination::default_anytime(),
            rewire_factor: 1.1,
            neighbourhood: Neighbourhood::KNearest,
            k_nearest_pooled: true,
            initial_inflation: 1e6,
            inflation_scaling: 10.0,
            truncation_scaling: 5.0,
            goal_tolerance: 0.0,
            stop_at_first_solution: false,
            record_tree: false,
        }
    }
}

impl AbitStarConfig {
    pub(crate) fn schedule(&self) -> Result<Schedule, SamplingError> {
        if !(self.initial_inflation.is_finite() && self.initial_inflation >= 1.0) {
            return Err(SamplingError::InvalidParameter {
                name: "initial_inflation",
                value: self.initial_inflation,
                expected: "finite and >= 1",
            });
        }
        for (name, value) in
            [("inflation_scaling", self.inflation_scaling), ("truncation_scaling", self.truncation_scaling)]
        {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SamplingError::InvalidParameter { name, value, expected: "finite and >= 0" });
            }
        }
        Ok(Schedule {
            initial_inflation: self.initial_inflation,
            inflation_scaling: self.inflation_scaling,
            truncation_scaling: self.truncation_scaling,
            final_search: true,
        })
    }

    pub(crate) fn bit_star_config(&self) -> BitStarConfig {
        BitStarConfig {
            batch_size: self.batch_size,
            max_batches: self.max_batches,
            termination: self.termination.clone(),
            rewire_factor: self.rewire_factor,
            neighbourhood: self.neighbourhood,
            k_nearest_pooled: self.k_nearest_pooled,
            goal_tolerance: self.goal_tolerance,
            stop_at_first_solution: self.stop_at_first_solution,
            record_tree: self.record_tree,
        }
    }
}

/// Plans a path from `start` to `goal` with ABIT* and keeps improving it until the termination
/// condition holds (or the first solution with `stop_at_first_solution`, or a solution of cost
/// `distance(start, goal)`).
///
/// ABIT* is BIT* ([`bit_star`](crate::bit_star())) with two graph-search techniques on each
/// batch's random geometric graph:
/// - **inflation**: edges are ordered by `g_T(v) + ĉ(v, x) + ε_infl · ĥ(x)`; a large ε_infl
///   makes the search greedy, so a first (or better) solution comes with fewer edge checks;
/// - **truncation**: a search on a batch ends once no queued edge can improve the solution by
///   more than a factor ε_trunc, `ε_trunc · (g_T(v) + ĉ(v, x) + ĥ(x)) ≥ c_best`.
///
/// The schedule is OMPL's: on every new batch, ε_infl = `initial_inflation` and
/// ε_trunc = 1 + η_trunc / q; once that search ends with a solution, the same batch is searched
/// again with ε_infl = 1 + η_infl / q (vertices whose cost fell during the inflated search are
/// re-expanded, as the paper's inconsistent set), then a new batch is drawn. As q grows both
/// factors tend to 1 and ABIT* tends to BIT*; with ε_infl = ε_trunc = 1 (initial inflation 1,
/// both scalings 0) it expands exactly what BIT* expands (a unit test runs both). Queue
/// entries follow cost changes and pruning frees storage as in BIT*.
///
/// # Input contract, complexity
/// As [`bit_star`](crate::bit_star()).
///
/// # Errors
/// As BIT*, plus an `initial_inflation` below 1 or not finite, or a negative scaling.
///
/// # Examples
/// ```
/// use pp_sampling::{abit_star, AbitStarConfig, StateSpace, Termination};
/// /// A wall x in [4, 6], y < 7: the path must go over it.
/// struct Wall;
/// impl StateSpace<2> for Wall {
///     fn bounds(&self) -> ([f64; 2], [f64; 2]) { ([0.0, 0.0], [10.0, 10.0]) }
///     fn is_valid(&self, s: &[f64; 2]) -> bool { !(s[0] >= 4.0 && s[0] <= 6.0 && s[1] <= 7.0) }
///     fn motion_valid(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
///         (0..=200).all(|k| self.is_valid(&self.interpolate(a, b, k as f64 / 200.0)))
///     }
/// }
/// let config = AbitStarConfig { termination: Termination::iterations(20_000), max_batches: 20, ..Default::default() };
/// let r = abit_star(&Wall, [1.0, 1.0], [9.0, 1.0], &config, 2).unwrap();
/// let optimum = 2.0 * 3f64.hypot(6.0) + 2.0; // over the corners (4, 7) and (6, 7)
/// let cost = r.path.unwrap().cost;
/// assert!(cost >= optimum - 1e-9 && cost < 1.1 * optimum);
/// ```
pub fn abit_star<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    start: [f64; D],
    goal: [f64; D],
    config: &AbitStarConfig,
    seed: u64,
) -> Result<SamplingResult<D>, SamplingError> {
    let schedule = config.schedule()?;
    batch_search("abit-star", space, start, goal, &config.bit_star_config(), schedule, seed, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bit_star::{Event, View};

    /// Open 10 x 10 square with two walls, dense segment checks (test only).
    struct Walls;
    impl StateSpace<2> for Walls {
        fn bounds(&self) -> ([f64; 2], [f64; 2]) {
            ([0.0, 0.0], [10.0, 10.0])
        }
        fn is_valid(&self, s: &[f64; 2]) -> bool {
            !((s[0] >= 3.0 && s[0] <= 3.5 && s[1] <= 7.0) || (s[0] >= 6.5 && s[0] <= 7.0 && s[1] >= 3.0))
        }
        fn motion_valid(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
            (0..=400).all(|k| self.is_valid(&self.interpolate(a, b, k as f64 / 400.0)))
        }
    }

    fn trace(schedule: Schedule, seed: u64) -> (Vec<[f64; 2]>, SamplingResult<2>) {
        let config = AbitStarConfig {
            batch_size: 40,
            max_batches: 6,
            termination: Termination::iterations(50_000),
            ..Default::default()
        };
        let mut expanded = Vec::new();
        let mut hook = |e: &Event, view: &View<'_, 2>| {
            if let Event::Expand(v) = e {
                expanded.push(view.pos[*v as usize]);
            }
        };
        let r = batch_search(
            "abit-star",
            &Walls,
            [1.0, 1.0],
            [9.0, 9.0],
            &config.bit_star_config(),
            schedule,
            seed,
            Some(&mut hook),
        )
        .unwrap();
        (expanded, r)
    }

    #[test]
    fn abit_star_with_unit_factors_expands_what_bit_star_expands() {
        let unit = AbitStarConfig {
            initial_inflation: 1.0,
            inflation_scaling: 0.0,
            truncation_scaling: 0.0,
            ..Default::default()
        }
        .schedule()
        .unwrap();
        for seed in 0..3 {
            let (abit, ra) = trace(unit, seed);
            let (bit, rb) = trace(Schedule::BIT_STAR, seed);
            assert!(!bit.is_empty());
            assert_eq!(abit, bit, "seed {seed}: expansion order differs");
            assert_eq!(ra.path, rb.path, "seed {seed}");
            assert_eq!(ra.stats.iterations, rb.stats.iterations, "seed {seed}");
        }
    }

    #[test]
    fn inflated_search_finds_a_path_and_converges() {
        let schedule = AbitStarConfig::default().schedule().unwrap();
        for seed in 0..3 {
            let (_, r) = trace(schedule, seed);
            let h = &r.stats.cost_history;
            assert!(!h.is_empty(), "seed {seed}: no solution");
            assert!(h.windows(2).all(|w| w[1].cost <= w[0].cost && w[1].iteration >= w[0].iteration));
            assert!(Walls.motion_valid(&[1.0, 1.0], &[3.0, 7.1]));
        }
        assert!(
            AbitStarConfig { initial_inflation: 0.5, ..Default::default() }.schedule().is_err(),
            "inflation below 1"
        );
    }
}
