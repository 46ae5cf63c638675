//! The sense–walk–replan simulation: a robot with a partly wrong map walks to its goal,
//! discovers the true cells around it and replans with one of the incremental planners or
//! with repeated A* from scratch.

use super::{CellChange, DStar, DStarLite, DynamicError, DynamicGrid2, GridDStarLite, GridLpaStar, LpaStar};
use crate::{
    GridAstarMap, GridGraph2, GridHeuristic, GridSearchState, NoTrace, NodePath, Octile, SearchError, SearchState,
    astar,
};
use pp_grid::{Cell2, Grid2, GridError, Movement2};
use std::time::Instant;

/// The planner a simulated robot replans with.
///
/// ```
/// use pp_graph_search::dynamic::Replanner;
/// assert_eq!(Replanner::from_name("dstar-lite").unwrap(), Replanner::DStarLite);
/// assert_eq!(Replanner::AstarReplan.name(), "astar-replan");
/// assert!(Replanner::from_name("dstar-heavy").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Replanner {
    /// D* (Stentz 1994), the search kept and repaired, the start moved with the robot.
    DStar,
    /// D* Lite (Koenig and Likhachev 2002), the search kept and repaired.
    DStarLite,
    /// LPA*, restarted from the robot's position at every replan (its start is fixed).
    LpaStar,
    /// A* from scratch from the robot's position at every replan (the baseline).
    AstarReplan,
    /// The grid fast path's A* ([`crate::grid_astar()`]) from scratch at every replan: its
    /// prepared map is built once (O(cells); that time counts as planning and is also
    /// reported alone, [`SimulationOutcome::map_build_us`]) and brought up to date with each
    /// step's corrections ([`crate::GridAstarMap::update`], O(changes), planning time as the
    /// incremental planners' updates).
    GridAstarReplan,
    /// [`GridDStarLite`]: D* Lite on the grid's flat per-cell state, the search kept and
    /// repaired.
    GridDStarLite,
    /// [`GridLpaStar`]: LPA* on the grid's flat per-cell state, restarted from the robot's
    /// position at every replan (as [`Replanner::LpaStar`]).
    GridLpaStar,
}

impl Replanner {
    /// Every planner, in command-line order.
    pub const ALL: [Replanner; 7] = [
        Replanner::DStar,
        Replanner::DStarLite,
        Replanner::LpaStar,
        Replanner::AstarReplan,
        Replanner::GridAstarReplan,
        Replanner::GridDStarLite,
        Replanner::GridLpaStar,
    ];

    /// The command-line name: `dstar`, `dstar-lite`, `lpa-star`, `astar-replan`,
    /// `grid-astar-replan`, `grid-dstar-lite`, `grid-lpa-star`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Replanner::DStar => "dstar",
            Replanner::DStarLite => "dstar-lite",
            Replanner::LpaStar => "lpa-star",
            Replanner::AstarReplan => "astar-replan",
            Replanner::GridAstarReplan => "grid-astar-replan",
            Replanner::GridDStarLite => "grid-dstar-lite",
            Replanner::GridLpaStar => "grid-lpa-star",
        }
    }

    /// The planner of a command-line name.
    ///
    /// # Errors
    /// [`SearchError::UnknownName`] listing the accepted names.
    pub fn from_name(name: &str) -> Result<Self, SearchError> {
        Self::ALL.into_iter().find(|p| p.name() == name).ok_or_else(|| SearchError::UnknownName {
            what: "replanner",
            name: name.to_string(),
            expected: Self::ALL.map(Replanner::name).join(", "),
        })
    }
}

/// When the simulated robot replans after its sensor corrected its map.
///
/// ```
/// use pp_graph_search::dynamic::ReplanPolicy;
/// assert_eq!(ReplanPolicy::default(), ReplanPolicy::PathChanged);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ReplanPolicy {
    /// Only when the corrections can change the plan: a freed cell or a new cost anywhere
    /// (a cheaper way may open), or the rest of the plan got dearer or impassable. Otherwise
    /// the plan is provably still optimal. The default.
    #[default]
    PathChanged,
    /// After every step whose sensing corrected any cell (the protocol of Koenig and
    /// Likhachev's experiments, where repeated A* replans whenever the map changed).
    AnyChange,
}

/// Settings of [`simulate`].
///
/// ```
/// let c = pp_graph_search::dynamic::SimulationConfig::default();
/// assert_eq!(c.sensor_radius, 5.0);
/// assert!(!c.record);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationConfig {
    /// Sensor range in cells: the robot sees every cell whose centre lies within this
    /// Euclidean distance of its own. Default 5.0. Must be finite and ≥ 0; a radius beyond
    /// the map is clamped to it (each sensing scans at most the map).
    pub sensor_radius: f64,
    /// Movement model. Default [`Movement2::EIGHT`] (8-connected, no corner cutting).
    pub movement: Movement2,
    /// Step limit (a safety net; the walk is finite when the planners are correct). 0 means
    /// 4 × the number of cells. Default 0.
    pub max_steps: usize,
    /// Whether to record every step for animation ([`SimulationOutcome::record`]).
    /// Default `false`.
    pub record: bool,
    /// When to replan. Default [`ReplanPolicy::PathChanged`].
    pub policy: ReplanPolicy,
    /// Also count what a fresh A* would expand at every plan and replan point of this same
    /// walk ([`SimulationOutcome::baseline_expanded`]): the baseline over identical walks,
    /// not timed. Default `false`.
    pub same_walk_baseline: bool,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        SimulationConfig {
            sensor_radius: 5.0,
            movement: Movement2::EIGHT,
            max_steps: 0,
            record: false,
            policy: ReplanPolicy::PathChanged,
            same_walk_baseline: false,
        }
    }
}

/// One step of a recorded walk.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkStep {
    /// The robot's cell after the step.
    pub position: Cell2,
    /// Cells whose believed state the sensor corrected at this step, with the change.
    pub discovered: Vec<(Cell2, CellChange)>,
    /// The new plan (from `position` to the goal) when the robot replanned at this step;
    /// `Some(vec![])` when replanning found no path.
    pub plan: Option<Vec<Cell2>>,
}

/// A walk, recorded for animation: the initial sensing and plan, then one entry per step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WalkRecord {
    /// The start cell.
    pub start: Cell2,
    /// Cells corrected by the first sensing, before the first plan.
    pub initial_discovered: Vec<(Cell2, CellChange)>,
    /// The first plan (empty when there was none).
    pub initial_plan: Vec<Cell2>,
    /// The steps, in order.
    pub steps: Vec<WalkStep>,
}

impl WalkRecord {
    /// The plan the robot was following after step `step` (0 = before the first step):
    /// the latest plan with the cells already walked removed.
    ///
    /// ```
    /// use pp_graph_search::dynamic::{WalkRecord, WalkStep};
    /// use pp_grid::Cell2;
    /// let c = |x| Cell2::new(x, 0);
    /// let r = WalkRecord {
    ///     start: c(0),
    ///     initial_discovered: vec![],
    ///     initial_plan: vec![c(0), c(1), c(2)],
    ///     steps: vec![WalkStep { position: c(1), discovered: vec![], plan: None }],
    /// };
    /// assert_eq!(r.plan_at(0), &[c(0), c(1), c(2)]);
    /// assert_eq!(r.plan_at(1), &[c(1), c(2)]);
    /// ```
    #[must_use]
    pub fn plan_at(&self, step: usize) -> &[Cell2] {
        let mut plan: &[Cell2] = &self.initial_plan;
        for s in self.steps.iter().take(step) {
            if let Some(p) = &s.plan {
                plan = p;
            } else if let Some(i) = plan.iter().position(|&c| c == s.position) {
                plan = &plan[i..];
            }
        }
        plan
    }
}

/// Runs `f`, adding its wall time to `total`.
fn timed<T>(total: &mut std::time::Duration, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let out = f();
    *total += t.elapsed();
    out
}

/// What one simulated walk did.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOutcome {
    /// The planner used.
    pub planner: Replanner,
    /// Whether the robot reached the goal.
    pub reached: bool,
    /// Steps walked.
    pub steps: usize,
    /// Cost walked on the true map (step length × the entered cell's cost).
    pub cost_walked: f64,
    /// Searches after the first plan.
    pub replans: usize,
    /// Nodes expanded over the first plan and every replan.
    pub expanded_total: usize,
    /// Wall time spent inside the planner's calls (its construction, start moves, change
    /// updates and searches), microseconds; the walk's own work (sensing, the replanning
    /// policy's checks, the belief's update, the plan's cells) is not counted.
    pub planning_us: u64,
    /// The part of `planning_us` spent building prepared maps ([`Replanner::GridAstarReplan`]
    /// builds its map once per walk and updates it after); 0 for the others.
    pub map_build_us: u64,
    /// The walk, when [`SimulationConfig::record`] was set.
    pub record: Option<WalkRecord>,
    /// Nodes a fresh A* on the robot's belief expands at the same plan and replan points
    /// of this walk, when [`SimulationConfig::same_walk_baseline`] was set.
    pub baseline_expanded: Option<usize>,
}

/// A believed map: `truth` with the given obstacle cells removed (made free).
///
/// Picks `round(fraction × blocked cells)` of the true obstacles with a partial
/// Fisher–Yates shuffle driven by `random` (any `u64` source, e.g. a seeded ChaCha8Rng's
/// `next_u64`), so the same source gives the same map.
///
/// # Errors
/// [`GridError::BadParameter`] when `fraction` is not in 0..=1.
///
/// ```
/// use pp_graph_search::dynamic::hide_obstacles;
/// use pp_grid::Grid2;
/// let truth = Grid2::from_ascii("##..\n##..\n").unwrap();
/// let mut x = 7u64;
/// let believed = hide_obstacles(&truth, 0.5, &mut || { x = x.wrapping_mul(6364136223846793005).wrapping_add(1); x }).unwrap();
/// assert_eq!(believed.n_blocked(), 2);
/// assert!(hide_obstacles(&truth, 1.5, &mut || 0).is_err());
/// ```
pub fn hide_obstacles(truth: &Grid2, fraction: f64, random: &mut impl FnMut() -> u64) -> Result<Grid2, GridError> {
    if !(0.0..=1.0).contains(&fraction) {
        return Err(GridError::BadParameter {
            name: "unknown fraction",
            value: fraction,
            expected: "a fraction in 0..=1",
        });
    }
    let mut blocked: Vec<usize> = (0..truth.n_cells()).filter(|&i| truth.is_blocked_index(i)).collect();
    let k = (fraction * blocked.len() as f64).round() as usize;
    let mut believed = truth.clone();
    for i in 0..k {
        let j = i + (random() % (blocked.len() - i) as u64) as usize;
        blocked.swap(i, j);
        believed.set_blocked_index(blocked[i], false);
    }
    Ok(believed)
}

/// The planner being simulated, with its own copy of the believed map.
enum Live {
    DStar(Box<DStar<DynamicGrid2<Octile>>>),
    Lite(Box<DStarLite<DynamicGrid2<Octile>>>),
    Lpa(Box<LpaStar<DynamicGrid2<Octile>>>),
    GridLite(Box<GridDStarLite>),
    GridLpa(Box<GridLpaStar>),
    Astar {
        graph: Box<DynamicGrid2<Octile>>,
        state: SearchState,
        goal: Cell2,
    },
    GridAstar {
        /// The belief (the map's own copy is updated with it).
        grid: Box<Grid2>,
        movement: Movement2,
        state: Box<GridSearchState>,
        goal: Cell2,
        /// The prepared map of the current belief; `None` until the first search.
        map: Option<Box<GridAstarMap>>,
        /// Time spent building maps.
        build: std::time::Duration,
    },
}

impl Live {
    /// The planner's belief.
    fn grid(&self) -> &Grid2 {
        match self {
            Live::DStar(p) => p.graph().grid(),
            Live::Lite(p) => p.graph().grid(),
            Live::Lpa(p) => p.graph().grid(),
            Live::GridLite(p) => p.grid(),
            Live::GridLpa(p) => p.grid(),
            Live::Astar { graph, .. } => graph.grid(),
            Live::GridAstar { grid, .. } => grid,
        }
    }

    fn set_start(&mut self, at: Cell2) -> Result<(), DynamicError> {
        match self {
            Live::DStar(p) => p.set_start(at),
            Live::Lite(p) => p.set_start(at),
            Live::GridLite(p) => p.set_start(at),
            // Grid LPA* is told at once (set_start discards its search), so the corrections
            // of this step edit only its map, not a search the next plan would discard.
            Live::GridLpa(p) => p.set_start(at),
            // LPA* restarts at the replan (set_start discards its search).
            Live::Lpa(_) | Live::Astar { .. } | Live::GridAstar { .. } => Ok(()),
        }
    }

    fn update(&mut self, changes: &[(Cell2, CellChange)]) -> Result<(), DynamicError> {
        match self {
            Live::DStar(p) => p.update_cells(changes).map(drop),
            Live::Lite(p) => p.update_cells(changes).map(drop),
            Live::Lpa(p) => p.update_cells(changes).map(drop),
            Live::GridLite(p) => p.update_cells(changes).map(drop),
            Live::GridLpa(p) => p.update_cells(changes).map(drop),
            Live::Astar { graph, .. } => super::apply_changes(graph.as_mut(), changes).map(drop),
            Live::GridAstar { grid, map, .. } => {
                if let Some(map) = map {
                    map.update(changes)?;
                }
                apply_to(grid, changes);
                Ok(())
            }
        }
    }

    fn plan(&mut self, at: Cell2) -> Result<(Option<NodePath>, usize), DynamicError> {
        Ok(match self {
            Live::DStar(p) => {
                let (path, s) = p.compute_path();
                (path, s.expanded)
            }
            Live::Lite(p) => {
                let (path, s) = p.compute_path();
                (path, s.expanded)
            }
            Live::Lpa(p) => {
                p.set_start(at)?;
                let (path, s) = p.compute_path();
                (path, s.expanded)
            }
            Live::GridLite(p) => {
                let (path, s) = p.compute_path();
                (path, s.expanded)
            }
            Live::GridLpa(p) => {
                p.set_start(at)?;
                let (path, s) = p.compute_path();
                (path, s.expanded)
            }
            Live::Astar { graph, state, goal } => {
                let grid = graph.grid();
                let g = GridGraph2::new(grid, graph.movement());
                let targets = [*goal];
                let h = GridHeuristic::new(&g, Octile, &targets);
                let (path, s) = astar(&g, grid.index(at), &grid.index(*goal), &h, state, &mut NoTrace);
                (path, s.expanded)
            }
            Live::GridAstar { grid, movement, state, goal, map, build } => {
                let map = match map {
                    Some(m) => m,
                    None => {
                        let t = Instant::now();
                        let built = Box::new(GridAstarMap::new(grid, *movement)?);
                        *build += t.elapsed();
                        map.insert(built)
                    }
                };
                let (path, s) = crate::grid_astar(map, at, *goal, state, &mut NoTrace)?;
                (path, s.expanded)
            }
        })
    }
}

/// The cells within `radius` of `at` whose true state differs from the belief, as changes
/// that turn the belief into the truth.
fn sense(truth: &Grid2, belief: &Grid2, at: Cell2, radius: f64, out: &mut Vec<(Cell2, CellChange)>) {
    out.clear();
    // Clamped to the map: a radius of 1e5 scans the map once, not (2e5)² cells.
    let r = radius.floor().min(f64::from(truth.width().max(truth.height()))) as i64;
    let (x0, y0) = (i64::from(at.x), i64::from(at.y));
    let (w, h) = (i64::from(truth.width()), i64::from(truth.height()));
    for dy in (-r).max(-y0)..=r.min(h - 1 - y0) {
        for dx in (-r).max(-x0)..=r.min(w - 1 - x0) {
            if radius * radius < (dx * dx + dy * dy) as f64 {
                continue;
            }
            let Some(c) = truth.cell_at(x0 + dx, y0 + dy) else { continue };
            if truth.cost(c) != belief.cost(c) {
                out.push((c, CellChange::Cost(truth.cost(c))));
            }
            match (truth.is_blocked(c), belief.is_blocked(c)) {
                (true, false) => out.push((c, CellChange::Block)),
                (false, true) => out.push((c, CellChange::Free)),
                _ => {}
            }
        }
    }
}

/// Walks a robot from `start` to `goal` on `truth` while it believes `believed`.
///
/// ```text
/// sense (true cells within the radius); plan
/// repeat until at the goal, no plan, or max_steps:
///     step to the next cell of the plan (if the true map forbids the move, a blocked cell
///         or a cut corner the sensor could not see, the robot stays and learns those cells)
///     sense; report corrected cells to the planner (they always are: the incremental
///         planners must stay in sync)
///     replan (ReplanPolicy::PathChanged) iff a correction freed a cell or changed a cost
///         (either may open a cheaper way) or the rest of the plan got dearer or impassable
///         under the new belief; otherwise the plan is still optimal (costs only rose, and
///         not on it); with ReplanPolicy::AnyChange after every correcting step
/// ```
///
/// Each planner walks its own walk: planners with different tie-breaking may follow
/// different, equally cheap paths and so discover different cells.
///
/// # Errors
/// [`DynamicError::SizeMismatch`] when the maps differ in size; a start or goal outside
/// the map or blocked on the true map ([`DynamicError::Grid`]); a sensor radius that is
/// negative or not finite ([`GridError::BadParameter`]).
///
/// # Examples
/// ```
/// use pp_graph_search::dynamic::{simulate, Replanner, SimulationConfig};
/// use pp_grid::{Cell2, Grid2};
/// let truth = Grid2::from_ascii("\
/// .......
/// ...#...
/// ...#...
/// ...#...
/// .......
/// ").unwrap();
/// let believed = Grid2::new(7, 5).unwrap(); // the robot thinks the room is empty
/// let config = SimulationConfig { sensor_radius: 1.5, ..SimulationConfig::default() };
/// let out = simulate(&truth, &believed, Cell2::new(0, 2), Cell2::new(6, 2), Replanner::DStarLite, &config).unwrap();
/// assert!(out.reached);
/// assert!(1 <= out.replans);
/// assert!(6.0 < out.cost_walked);
/// ```
pub fn simulate(
    truth: &Grid2,
    believed: &Grid2,
    start: Cell2,
    goal: Cell2,
    planner: Replanner,
    config: &SimulationConfig,
) -> Result<SimulationOutcome, DynamicError> {
    simulate_reusing(truth, believed, start, goal, planner, config, &mut WalkPlanners::default())
}

/// Grid planners kept from one walk for the next (see [`simulate_reusing`]): the next walk
/// of the same planner on a map of the same size and movement renews the kept one
/// ([`GridLpaStar::renew`], [`GridDStarLite::renew`]) instead of building a new one.
///
/// ```
/// let kept = pp_graph_search::dynamic::WalkPlanners::default();
/// assert!(kept.is_empty());
/// ```
#[derive(Debug, Default)]
pub struct WalkPlanners {
    lpa: Option<Box<GridLpaStar>>,
    lite: Option<Box<GridDStarLite>>,
}

impl WalkPlanners {
    /// Whether no planner is kept.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.lpa.is_none() && self.lite.is_none()
    }
}

/// [`simulate`], the grid planners ([`Replanner::GridLpaStar`], [`Replanner::GridDStarLite`])
/// taken from `kept` when it holds one of the same size and movement (renewed for this walk,
/// inside the planning clock as `new` is) and left there after the walk. The walk and its
/// counts are [`simulate`]'s; only the construction is cheaper.
///
/// # Errors
/// As [`simulate`].
///
/// ```
/// use pp_graph_search::dynamic::{simulate, simulate_reusing, Replanner, SimulationConfig, WalkPlanners};
/// use pp_grid::{Cell2, Grid2};
/// let truth = Grid2::from_ascii("......\n..##..\n......\n").unwrap();
/// let believed = Grid2::new(6, 3).unwrap();
/// let config = SimulationConfig { sensor_radius: 1.5, ..SimulationConfig::default() };
/// let mut kept = WalkPlanners::default();
/// for (from, to) in [(Cell2::new(0, 1), Cell2::new(5, 1)), (Cell2::new(5, 0), Cell2::new(0, 2))] {
///     let reused = simulate_reusing(&truth, &believed, from, to, Replanner::GridLpaStar, &config, &mut kept).unwrap();
///     let fresh = simulate(&truth, &believed, from, to, Replanner::GridLpaStar, &config).unwrap();
///     assert_eq!((reused.steps, reused.expanded_total), (fresh.steps, fresh.expanded_total));
/// }
/// assert!(!kept.is_empty());
/// ```
pub fn simulate_reusing(
    truth: &Grid2,
    believed: &Grid2,
    start: Cell2,
    goal: Cell2,
    planner: Replanner,
    config: &SimulationConfig,
    kept: &mut WalkPlanners,
) -> Result<SimulationOutcome, DynamicError> {
    if (truth.width(), truth.height()) != (believed.width(), believed.height()) {
        return Err(DynamicError::SizeMismatch {
            first: vec![u64::from(truth.width()), u64::from(truth.height())],
            second: vec![u64::from(believed.width()), u64::from(believed.height())],
        });
    }
    if !(config.sensor_radius.is_finite() && 0.0 <= config.sensor_radius) {
        return Err(GridError::BadParameter {
            name: "sensor_radius",
            value: config.sensor_radius,
            expected: "a finite radius >= 0 in cells",
        }
        .into());
    }
    truth.check_free("start", i64::from(start.x), i64::from(start.y))?;
    truth.check_free("goal", i64::from(goal.x), i64::from(goal.y))?;
    let max_steps = if config.max_steps == 0 { 4 * truth.n_cells() } else { config.max_steps };

    // The robot knows where it stands and where it goes are free.
    let mut belief = believed.clone();
    belief.set_blocked(start, false);
    belief.set_blocked(goal, false);
    let mut changes = Vec::new();
    sense(truth, &belief, start, config.sensor_radius, &mut changes);
    apply_to(&mut belief, &changes);
    let graph = DynamicGrid2::new(belief.clone(), config.movement, Octile)?;

    let shadow_graph = config.same_walk_baseline.then(|| graph.clone());
    // The grid planners' copy of the belief, made before the clock as the generic ones' is.
    let grid_belief = belief.clone();
    let reusable =
        |g: &Grid2, m: Movement2| (g.width(), g.height(), m) == (belief.width(), belief.height(), config.movement);
    let mut plan_cells = PlanCells::new(truth.n_cells());
    let clock = Instant::now();
    let mut live = match planner {
        Replanner::DStar => Live::DStar(Box::new(DStar::new(graph, start, goal)?)),
        Replanner::DStarLite => Live::Lite(Box::new(DStarLite::new(graph, start, goal)?)),
        Replanner::LpaStar => Live::Lpa(Box::new(LpaStar::new(graph, start, goal)?)),
        Replanner::GridDStarLite => Live::GridLite(match kept.lite.take() {
            Some(mut p) if reusable(p.grid(), p.movement()) => {
                p.renew(&grid_belief, start, goal)?;
                p
            }
            _ => Box::new(GridDStarLite::new(grid_belief, config.movement, start, goal)?),
        }),
        Replanner::GridLpaStar => Live::GridLpa(match kept.lpa.take() {
            Some(mut p) if reusable(p.grid(), p.movement()) => {
                p.renew(&grid_belief, start, goal)?;
                p
            }
            _ => Box::new(GridLpaStar::new(grid_belief, config.movement, start, goal)?),
        }),
        Replanner::AstarReplan => Live::Astar { graph: Box::new(graph), state: SearchState::new(), goal },
        Replanner::GridAstarReplan => Live::GridAstar {
            grid: Box::new(grid_belief),
            movement: config.movement,
            state: Box::default(),
            goal,
            map: None,
            build: std::time::Duration::ZERO,
        },
    };
    let mut shadow = shadow_graph.map(|g| Live::Astar { graph: Box::new(g), state: SearchState::new(), goal });
    let (mut plan, mut expanded_total) = live.plan(start)?;
    let mut planning = clock.elapsed();
    let mut baseline = 0;
    if let Some(sh) = &mut shadow {
        baseline += sh.plan(start)?.1;
    }

    let cells = |p: &Option<NodePath>| -> Vec<Cell2> {
        p.as_ref().map_or_else(Vec::new, |p| p.nodes.iter().map(|&n| truth.cell(n)).collect())
    };
    let mut record = config.record.then(|| WalkRecord {
        start,
        initial_discovered: changes.clone(),
        initial_plan: cells(&plan),
        steps: Vec::new(),
    });

    if let Some(p) = &plan {
        plan_cells.build(truth, p);
    }
    let mut at = start;
    let mut index = 0; // position of `at` in the current plan
    let (mut steps, mut replans, mut cost_walked) = (0, 0, 0.0);
    while at != goal && steps < max_steps {
        let Some(path) = &plan else { break };
        let next = truth.cell(path.nodes[index + 1]);
        let mut discovered;
        let (dx, dy) = (i64::from(next.x) - i64::from(at.x), i64::from(next.y) - i64::from(at.y));
        if !truth.can_step(at, dx as i32, dy as i32, config.movement) {
            // Bumped into obstacles the sensor could not see (the cell, or a corner the
            // diagonal would cut): learn the cells of the move, stay.
            discovered = Vec::new();
            for c in [next, Cell2::new(next.x, at.y), Cell2::new(at.x, next.y)] {
                if truth.is_blocked(c) && !belief.is_blocked(c) && !discovered.contains(&(c, CellChange::Block)) {
                    discovered.push((c, CellChange::Block));
                }
            }
        } else {
            let len = if dx == 0 || dy == 0 { 1.0 } else { std::f64::consts::SQRT_2 };
            cost_walked += len * f64::from(truth.cost(next));
            at = next;
            index += 1;
            steps += 1;
            discovered = Vec::new();
            sense(truth, &belief, at, config.sensor_radius, &mut discovered);
        }
        // The clock runs inside the planner's calls only (`planning_us`): the replanning
        // policy's checks, the belief's update and the plan's cells are the walk's.
        let (mut new_plan, mut replanned) = (None, false);
        timed(&mut planning, || live.set_start(at))?;
        if !discovered.is_empty() {
            // Conservative: any freed cell or new cost may open a cheaper way.
            let cheaper = discovered.iter().any(|&(_, ch)| ch != CellChange::Block);
            // Only blocks: the rest of the plan costs more only if a move of it became
            // illegal, which needs a blocked cell among those of a remaining move (see
            // `PlanCells`); then its cost on the corrected belief decides.
            let decide = config.policy == ReplanPolicy::PathChanged && !cheaper;
            // The plan was legal on the belief before (else it was replanned), so with
            // blocks only its rest either costs what it did or is impassable.
            let touched = decide && plan_cells.touches(truth, &discovered, index);
            apply_to(&mut belief, &discovered);
            timed(&mut planning, || live.update(&discovered))?;
            let dearer = touched && rest_cost(live.grid(), config.movement, path, index).is_infinite();
            if !decide || dearer {
                let (p, e) = timed(&mut planning, || live.plan(at))?;
                expanded_total += e;
                replans += 1;
                index = 0;
                replanned = true;
                if record.is_some() {
                    new_plan = Some(cells(&p));
                }
                if let Some(p) = &p {
                    plan_cells.build(truth, p);
                }
                plan = p;
            }
        }
        if let Some(sh) = &mut shadow {
            // The same walk: the baseline sees the same corrections and replans at the
            // same points, from scratch.
            sh.set_start(at)?;
            if !discovered.is_empty() {
                sh.update(&discovered)?;
            }
            if replanned {
                baseline += sh.plan(at)?.1;
            }
        }
        if let Some(r) = &mut record {
            r.steps.push(WalkStep { position: at, discovered: discovered.clone(), plan: new_plan });
        }
    }
    let map_build_us = match &live {
        Live::GridAstar { build, .. } => build.as_micros() as u64,
        _ => 0,
    };
    match live {
        Live::GridLpa(p) => kept.lpa = Some(p),
        Live::GridLite(p) => kept.lite = Some(p),
        _ => {}
    }
    Ok(SimulationOutcome {
        planner,
        reached: at == goal,
        steps,
        cost_walked,
        replans,
        expanded_total,
        planning_us: planning.as_micros() as u64,
        map_build_us,
        record,
        baseline_expanded: shadow.is_some().then_some(baseline),
    })
}

/// Applies sensed corrections to a plain grid.
fn apply_to(grid: &mut Grid2, changes: &[(Cell2, CellChange)]) {
    for &(c, ch) in changes {
        match ch {
            CellChange::Block => grid.set_blocked(c, true),
            CellChange::Free => grid.set_blocked(c, false),
            // Sensed from the true grid: 1..=255.
            CellChange::Cost(v) => {
                let _ = grid.set_cost(c, v);
            }
        }
    }
}

/// The cells whose state a move of the plan depends on, each with the last move that does:
/// move `k` (from node `k` to node `k + 1`) is legal on a grid while the cell it enters is
/// free and, for a diagonal, its two corner cells allow it ([`Grid2::can_step`]), and its cost
/// is the entered cell's. So when sensing only blocks cells, the rest of the plan from node
/// `index` costs what it did unless a blocked cell is one of these with its last move at
/// `index` or later: a look-up per sensed cell instead of the plan's cost summed.
#[derive(Debug)]
struct PlanCells {
    /// Per grid cell: the plan's number (from 1) in the high 32 bits and its last move in the
    /// low ones, or an older plan's number (0 for none): no clearing between plans.
    last: Vec<u64>,
    plan: u64,
}

impl PlanCells {
    /// For a grid of `n` cells (zeroed memory: pages are touched only along plans).
    fn new(n: usize) -> Self {
        PlanCells { last: vec![0; n], plan: 0 }
    }

    /// The cells of `path` (a plan on a grid of `grid`'s size), forgetting the last plan's.
    fn build(&mut self, grid: &Grid2, path: &NodePath) {
        self.plan += 1;
        let tag = self.plan << 32;
        // Moves in order: a cell's entry ends at its last move.
        for (k, w) in path.nodes.windows(2).enumerate() {
            let at = tag | k as u64;
            self.last[w[1]] = at;
            let (a, b) = (grid.cell(w[0]), grid.cell(w[1]));
            if a.x != b.x && a.y != b.y {
                self.last[grid.index(Cell2::new(b.x, a.y))] = at;
                self.last[grid.index(Cell2::new(a.x, b.y))] = at;
            }
        }
    }

    /// The last move of the current plan that depends on cell `i`, if any.
    fn last_move(&self, i: usize) -> Option<usize> {
        let e = self.last[i];
        (e >> 32 == self.plan && self.plan != 0).then_some((e & u64::from(u32::MAX)) as usize)
    }

    /// Whether a cell of `changes` is one that a move from node `index` on depends on.
    fn touches(&self, grid: &Grid2, changes: &[(Cell2, CellChange)], index: usize) -> bool {
        changes.iter().any(|&(c, _)| self.last_move(grid.index(c)).is_some_and(|k| index <= k))
    }
}

/// The cost of the plan from position `index` to its end on the belief `grid` (∞ when a
/// step is no longer legal): what [`DynamicGrid2`]'s edge costs sum to.
fn rest_cost(grid: &Grid2, movement: Movement2, path: &NodePath, index: usize) -> f64 {
    path.nodes[index..]
        .windows(2)
        .map(|w| {
            let (a, b) = (grid.cell(w[0]), grid.cell(w[1]));
            let (dx, dy) = (i64::from(b.x) - i64::from(a.x), i64::from(b.y) - i64::from(a.y));
            if grid.is_blocked(a) || !grid.can_step(a, dx as i32, dy as i32, movement) {
                return f64::INFINITY;
            }
            let len = if dx == 0 || dy == 0 { 1.0 } else { std::f64::consts::SQRT_2 };
            len * f64::from(grid.cost(b))
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid_astar::{grid_case, random_cell};
    use proptest::prelude::*;

    proptest! {
        /// The plan-cell filter against summing the plan's cost: on random grids under every
        /// movement, an optimal plan, a robot position along it and a few random cells other
        /// than the robot's blocked: each cell's entry is the last move that depends on it,
        /// the rest of the plan costs exactly what it did whenever no blocked cell is one the
        /// filter names for a remaining move, and a blocked cell of the rest of the plan is
        /// named (and makes the rest impassable).
        #[test]
        fn plan_cells_name_every_block_that_can_change_the_rest_of_the_plan(
            case in grid_case(2..16),
            blocks in 1usize..6,
        ) {
            let movement = case.movement;
            let (grid, a, b, mut next) = case.problem();
            let map = GridAstarMap::new(&grid, movement).unwrap();
            let (path, _) = crate::grid_astar(&map, a, b, &mut GridSearchState::default(), &mut NoTrace).unwrap();
            let Some(path) = path else { return Ok(()) };
            let mut cells = PlanCells::new(grid.n_cells());
            // A plan before, forgotten by the build.
            cells.build(&grid, &NodePath { nodes: (0..grid.n_cells()).collect(), cost: 0.0 });
            cells.build(&grid, &path);
            // Each cell's entry is the last move that enters it or cuts its corner.
            for i in 0..grid.n_cells() {
                let last = path.nodes.windows(2).enumerate().filter(|(_, w)| {
                    let (p, q) = (grid.cell(w[0]), grid.cell(w[1]));
                    let corners = p.x != q.x && p.y != q.y;
                    w[1] == i || (corners && [grid.index(Cell2::new(q.x, p.y)), grid.index(Cell2::new(p.x, q.y))].contains(&i))
                }).map(|(k, _)| k).max();
                prop_assert_eq!(cells.last_move(i), last, "cell {}", i);
            }
            let index = (next() % path.nodes.len() as u64) as usize;
            let changes: Vec<_> = (0..blocks)
                .map(|_| random_cell(&grid, &mut next))
                // The robot's cell is free (it stands there).
                .filter(|&c| grid.index(c) != path.nodes[index] && !grid.is_blocked(c))
                .map(|c| (c, CellChange::Block))
                .collect();
            let old = rest_cost(&grid, movement, &path, index);
            prop_assert!(old.is_finite());
            let mut after = grid.clone();
            apply_to(&mut after, &changes);
            let new = rest_cost(&after, movement, &path, index);
            if !cells.touches(&grid, &changes, index) {
                prop_assert_eq!(old.to_bits(), new.to_bits());
            }
            for &(c, _) in &changes {
                if path.nodes[index + 1..].contains(&grid.index(c)) {
                    prop_assert!(cells.touches(&grid, &changes, index));
                    prop_assert!(new.is_infinite());
                }
            }
        }
    }
}
