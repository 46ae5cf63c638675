//! Catching a moving target: Basic Moving Target D* Lite (Sun, Yeoh and Koenig 2010) and the
//! repeated-A* baseline, with the chase simulation that compares them.

use super::{CellChange, DynamicError, DynamicGraph, DynamicGrid2, IncrementalTotals, LpaStar};
use crate::{GridGraph2, GridHeuristic, NoTrace, NodePath, Octile, SearchError, SearchState, SearchStats, astar};
use pp_grid::{Cell2, Grid2, GridError, Movement2};
use std::time::Instant;

/// Basic Moving Target D* Lite: an incremental planner whose start (the hunter) and goal
/// (the target) both move, while cells may also change.
///
/// It is LPA* searching forward from the hunter, with the two moves handled as in Sun, Yeoh
/// and Koenig's Basic MT-D* Lite:
/// ```text
/// hunter moves s → s':  rhs(s') = 0; rhs(s) = min over predecessors (g + c)
///                       (the root is an edge change of a virtual source)
/// target moves t → t':  km += h(t, t')   (queued keys stay lower bounds, as D* Lite's start)
/// key(s) = [min(g, rhs)(s) + h(s, target) + km,  min(g, rhs)(s)]
/// ```
/// What this does not implement: the full MT-D* Lite's `OptimizedDeletion`, which also
/// drops at once every node outside the subtree of the new root; here those nodes are
/// repaired by the ordinary underconsistent expansions, which is correct (the proptest
/// checks every path against a fresh search) but does more work when the hunter moves far.
///
/// Source: X. Sun, W. Yeoh and S. Koenig, "Moving Target D* Lite", AAMAS 2010.
///
/// # Complexity
/// As LPA*: the first search is A*-like; later ones repair what the moves and changes made
/// inconsistent.
///
/// # Errors
/// Hunter or target cells outside the map or blocked; changes as [`LpaStar::update_cells`].
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{DynamicGrid2, MovingTargetDStarLite};
/// use pp_graph_search::Octile;
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let g = DynamicGrid2::new(Grid2::new(8, 3).unwrap(), Movement2::EIGHT, Octile).unwrap();
/// let mut p = MovingTargetDStarLite::new(g, Cell2::new(0, 1), Cell2::new(7, 1)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 7.0);
/// p.set_hunter(Cell2::new(1, 1)).unwrap();
/// p.set_target(Cell2::new(6, 1)).unwrap();
/// assert_eq!(p.compute_path().0.unwrap().cost, 5.0);
/// ```
#[derive(Debug, Clone)]
pub struct MovingTargetDStarLite<G: DynamicGraph> {
    search: LpaStar<G>,
}

impl<G: DynamicGraph> MovingTargetDStarLite<G> {
    /// A planner from `hunter` to `target`.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] or [`GridError::Blocked`] (wrapped in [`DynamicError::Grid`]).
    pub fn new(graph: G, hunter: G::Cell, target: G::Cell) -> Result<Self, DynamicError> {
        Ok(MovingTargetDStarLite { search: LpaStar::new(graph, hunter, target)? })
    }

    /// The graph as the planner knows it.
    #[must_use]
    pub fn graph(&self) -> &G {
        self.search.graph()
    }

    /// Totals over the planner's lifetime.
    #[must_use]
    pub fn totals(&self) -> IncrementalTotals {
        self.search.totals()
    }

    /// Moves the hunter (the search's root), keeping the search.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] or [`GridError::Blocked`].
    pub fn set_hunter(&mut self, hunter: G::Cell) -> Result<(), DynamicError> {
        let n = self.search.free_node_of("hunter", hunter)?;
        self.search.move_root(n);
        Ok(())
    }

    /// Moves the target (the goal), keeping the search.
    ///
    /// # Errors
    /// [`GridError::OutOfBounds`] or [`GridError::Blocked`].
    pub fn set_target(&mut self, target: G::Cell) -> Result<(), DynamicError> {
        let n = self.search.free_node_of("target", target)?;
        self.search.move_goal(n);
        Ok(())
    }

    /// Reports changed cells, as [`LpaStar::update_cells`].
    ///
    /// # Errors
    /// As [`LpaStar::update_cells`].
    pub fn update_cells(&mut self, changes: &[(G::Cell, CellChange)]) -> Result<usize, DynamicError> {
        self.search.update_cells(changes)
    }

    /// Repairs the search and returns a cheapest path from the hunter to the target.
    pub fn compute_path(&mut self) -> (Option<NodePath>, SearchStats) {
        self.search.compute_path()
    }
}

/// The planner a chasing hunter uses.
///
/// ```
/// use pp_graph_search::dynamic::ChasePlanner;
/// assert_eq!(ChasePlanner::from_name("mt-dstar-lite").unwrap(), ChasePlanner::MtDStarLite);
/// assert_eq!(ChasePlanner::AstarReplan.name(), "astar-replan");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChasePlanner {
    /// [`MovingTargetDStarLite`], the search kept across moves.
    MtDStarLite,
    /// A* from the hunter to the target from scratch at every step.
    AstarReplan,
}

impl ChasePlanner {
    /// Both planners.
    pub const ALL: [ChasePlanner; 2] = [ChasePlanner::MtDStarLite, ChasePlanner::AstarReplan];

    /// The command-line name: `mt-dstar-lite` or `astar-replan`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ChasePlanner::MtDStarLite => "mt-dstar-lite",
            ChasePlanner::AstarReplan => "astar-replan",
        }
    }

    /// The planner of a command-line name.
    ///
    /// # Errors
    /// [`SearchError::UnknownName`].
    pub fn from_name(name: &str) -> Result<Self, SearchError> {
        Self::ALL.into_iter().find(|p| p.name() == name).ok_or_else(|| SearchError::UnknownName {
            what: "chase planner",
            name: name.to_string(),
            expected: Self::ALL.map(ChasePlanner::name).join(", "),
        })
    }
}

/// Settings of [`chase`].
///
/// ```
/// let c = pp_graph_search::dynamic::ChaseConfig::default();
/// assert_eq!(c.target_period, 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChaseConfig {
    /// Movement model of both. Default [`Movement2::EIGHT`].
    pub movement: Movement2,
    /// The target advances one trajectory entry every `target_period` hunter steps (1: as
    /// fast as the hunter; 2: half as fast). Default 2. Must be ≥ 1.
    pub target_period: usize,
    /// Step limit; 0 means 4 × the number of cells. Default 0.
    pub max_steps: usize,
}

impl Default for ChaseConfig {
    fn default() -> Self {
        ChaseConfig { movement: Movement2::EIGHT, target_period: 2, max_steps: 0 }
    }
}

/// What one chase did.
#[derive(Debug, Clone, PartialEq)]
pub struct ChaseOutcome {
    /// The planner used.
    pub planner: ChasePlanner,
    /// Whether the hunter reached the target's cell.
    pub caught: bool,
    /// Hunter steps until capture (or until it stopped).
    pub steps: usize,
    /// Searches run (one per step).
    pub searches: usize,
    /// Nodes expanded over all searches.
    pub expanded_total: usize,
    /// Wall time in the planner, microseconds.
    pub planning_us: u64,
    /// The hunter's cells, start first.
    pub hunter_path: Vec<Cell2>,
}

/// Checks a target trajectory (cells as signed `[x, y]`): every entry inside the map and
/// free, every consecutive pair equal (a wait) or one legal move apart under `movement`.
///
/// # Errors
/// [`DynamicError::TrajectoryOutOfBounds`], [`DynamicError::TrajectoryBlocked`],
/// [`DynamicError::TrajectoryJump`], naming the step.
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{validate_trajectory, DynamicError};
/// use pp_grid::{Grid2, Movement2};
/// let g = Grid2::new(3, 3).unwrap();
/// assert!(validate_trajectory(&g, Movement2::EIGHT, &[[0, 0], [1, 1], [1, 1], [2, 1]]).is_ok());
/// assert!(matches!(
///     validate_trajectory(&g, Movement2::EIGHT, &[[1, 0], [0, 0], [-1, 0]]),
///     Err(DynamicError::TrajectoryOutOfBounds { step: 2, .. })
/// ));
/// assert!(matches!(
///     validate_trajectory(&g, Movement2::EIGHT, &[[0, 0], [2, 0]]),
///     Err(DynamicError::TrajectoryJump { step: 1, .. })
/// ));
/// ```
pub fn validate_trajectory(
    grid: &Grid2,
    movement: Movement2,
    trajectory: &[[i64; 2]],
) -> Result<Vec<Cell2>, DynamicError> {
    let mut cells = Vec::with_capacity(trajectory.len());
    for (step, &[x, y]) in trajectory.iter().enumerate() {
        let Some(c) = grid.cell_at(x, y) else {
            return Err(DynamicError::TrajectoryOutOfBounds {
                step,
                cell: vec![x, y],
                dims: vec![u64::from(grid.width()), u64::from(grid.height())],
            });
        };
        if grid.is_blocked(c) {
            return Err(DynamicError::TrajectoryBlocked { step, cell: vec![x, y] });
        }
        if let Some(&p) = cells.last() {
            let p: Cell2 = p;
            let (dx, dy) = (x - i64::from(p.x), y - i64::from(p.y));
            let legal = (dx == 0 && dy == 0)
                || (dx.abs() <= 1 && dy.abs() <= 1 && grid.can_step(p, dx as i32, dy as i32, movement));
            if !legal {
                return Err(DynamicError::TrajectoryJump {
                    step,
                    from: vec![i64::from(p.x), i64::from(p.y)],
                    to: vec![x, y],
                });
            }
        }
        cells.push(c);
    }
    Ok(cells)
}

/// The most entries [`random_trajectory`] makes: 10⁶ (16 MB of cells). A chase whose target
/// walks longer than that is refused before anything is allocated.
pub const MAX_TRAJECTORY_STEPS: usize = 1_000_000;

/// A random walk of `len` entries from `from`: each entry a uniformly chosen legal move
/// (or a wait when there is none), driven by `random`.
///
/// # Errors
/// [`GridError::BadParameter`] (wrapped) when `len` is 0 or above [`MAX_TRAJECTORY_STEPS`];
/// [`GridError::OutOfBounds`] / [`GridError::Blocked`] for `from`.
///
/// ```
/// use pp_graph_search::dynamic::{random_trajectory, validate_trajectory, MAX_TRAJECTORY_STEPS};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let g = Grid2::new(5, 5).unwrap();
/// let mut x = 1u64;
/// let mut next = || { x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407); x >> 33 };
/// let t = random_trajectory(&g, Movement2::EIGHT, Cell2::new(2, 2), 20, &mut next).unwrap();
/// assert_eq!(t.len(), 20);
/// assert!(validate_trajectory(&g, Movement2::EIGHT, &t).is_ok());
/// assert!(random_trajectory(&g, Movement2::EIGHT, Cell2::new(2, 2), 0, &mut next).is_err());
/// assert!(random_trajectory(&g, Movement2::EIGHT, Cell2::new(2, 2), MAX_TRAJECTORY_STEPS + 1, &mut next).is_err());
/// ```
pub fn random_trajectory(
    grid: &Grid2,
    movement: Movement2,
    from: Cell2,
    len: usize,
    random: &mut impl FnMut() -> u64,
) -> Result<Vec<[i64; 2]>, DynamicError> {
    if !(1..=MAX_TRAJECTORY_STEPS).contains(&len) {
        return Err(GridError::BadParameter {
            name: "random trajectory steps",
            value: len as f64,
            expected: "an integer in 1..=1000000 (MAX_TRAJECTORY_STEPS)",
        }
        .into());
    }
    grid.check_free("target", i64::from(from.x), i64::from(from.y))?;
    let mut out = Vec::with_capacity(len);
    let mut at = from;
    for _ in 0..len {
        out.push([i64::from(at.x), i64::from(at.y)]);
        let moves: Vec<(i32, i32)> =
            movement.steps().iter().filter(|s| grid.can_step(at, s.0, s.1, movement)).map(|s| (s.0, s.1)).collect();
        if !moves.is_empty() {
            let (dx, dy) = moves[(random() % moves.len() as u64) as usize];
            at = Cell2::new((i64::from(at.x) + i64::from(dx)) as u32, (i64::from(at.y) + i64::from(dy)) as u32);
        }
    }
    Ok(out)
}

/// A hunter starting at `hunter` chases a target that follows `trajectory` (checked with
/// [`validate_trajectory`]; it stays at the last entry when the trajectory ends), on a known
/// map. Every step: the hunter replans toward the target's current cell and takes one step;
/// every `target_period` steps the target advances. Caught when both share a cell.
///
/// # Errors
/// The trajectory errors of [`validate_trajectory`]; [`GridError::BadParameter`] for an
/// empty trajectory or a `target_period` of 0; [`GridError::OutOfBounds`] /
/// [`GridError::Blocked`] for the hunter's cell.
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{chase, ChaseConfig, ChasePlanner};
/// use pp_grid::{Cell2, Grid2};
/// let g = Grid2::new(10, 3).unwrap();
/// let run_away: Vec<[i64; 2]> = (5..10).map(|x| [x, 1]).collect();
/// let out = chase(&g, Cell2::new(0, 1), &run_away, ChasePlanner::MtDStarLite, &ChaseConfig::default()).unwrap();
/// assert!(out.caught);
/// // the target is half as fast: met at x = 8 after 8 hunter steps
/// assert_eq!(out.steps, 8);
/// assert_eq!(out.hunter_path.last(), Some(&Cell2::new(8, 1)));
/// ```
pub fn chase(
    grid: &Grid2,
    hunter: Cell2,
    trajectory: &[[i64; 2]],
    planner: ChasePlanner,
    config: &ChaseConfig,
) -> Result<ChaseOutcome, DynamicError> {
    let target_cells = validate_trajectory(grid, config.movement, trajectory)?;
    if target_cells.is_empty() {
        return Err(GridError::BadParameter { name: "trajectory", value: 0.0, expected: "at least one cell" }.into());
    }
    if config.target_period == 0 {
        return Err(GridError::BadParameter { name: "target_period", value: 0.0, expected: "an integer >= 1" }.into());
    }
    grid.check_free("hunter", i64::from(hunter.x), i64::from(hunter.y))?;
    let max_steps = if config.max_steps == 0 { 4 * grid.n_cells() } else { config.max_steps };
    let mut target_index = 0;
    let mut at = hunter;
    let mut out = ChaseOutcome {
        planner,
        caught: false,
        steps: 0,
        searches: 0,
        expanded_total: 0,
        planning_us: 0,
        hunter_path: vec![hunter],
    };
    let clock = Instant::now();
    let mut mt = match planner {
        ChasePlanner::MtDStarLite => Some(MovingTargetDStarLite::new(
            DynamicGrid2::new(grid.clone(), config.movement, Octile)?,
            hunter,
            target_cells[0],
        )?),
        ChasePlanner::AstarReplan => None,
    };
    let g = GridGraph2::new(grid, config.movement);
    let mut state = SearchState::new();
    let mut planning = clock.elapsed();
    loop {
        let target = target_cells[target_index];
        if at == target {
            out.caught = true;
            break;
        }
        if max_steps <= out.steps {
            break;
        }
        let t = Instant::now();
        let (path, stats) = match &mut mt {
            Some(p) => {
                p.set_hunter(at)?;
                p.set_target(target)?;
                p.compute_path()
            }
            None => {
                let targets = [target];
                let h = GridHeuristic::new(&g, Octile, &targets);
                astar(&g, grid.index(at), &grid.index(target), &h, &mut state, &mut NoTrace)
            }
        };
        planning += t.elapsed();
        out.searches += 1;
        out.expanded_total += stats.expanded;
        let Some(path) = path else { break };
        at = grid.cell(path.nodes[1]);
        out.steps += 1;
        out.hunter_path.push(at);
        if at != target && out.steps.is_multiple_of(config.target_period) && target_index + 1 < target_cells.len() {
            target_index += 1;
        }
    }
    out.planning_us = planning.as_micros() as u64;
    Ok(out)
}
