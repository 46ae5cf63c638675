//! Hybrid A* for car-like robots on an occupancy grid (Dolgov, Thrun, Montemerlo and Diebel
//! 2008, "Path planning for autonomous vehicles in unknown semi-structured environments"; the
//! variant of Nav2's Smac Hybrid-A* planner).
//!
//! ```text
//! states     continuous poses (x, y, θ), one kept per cell of a (x, y, θ) grid: the grid's
//!            cells × `theta_bins` headings; a better arrival replaces a cell's pose until
//!            the cell is expanded
//! moves      arcs of the minimum radius R (left, right) and straight lines of one length
//!            L ≥ cell diagonal, chosen so an arc turns a whole number of heading bins;
//!            forward, and in reverse for a Reeds–Shepp car (`reverse = true`)
//! costs      L · (reverse_penalty if reverse) · (turn_penalty if an arc)
//!            + gear_change_penalty at each change of direction (cusp)
//! h          max( Reeds–Shepp (or Dubins) length ignoring obstacles,
//!                 (D − 1) · cell with D the king-move distance to the goal cell over free
//!                 cells ), the distances computed once per goal cell (a BFS) and cached
//! goal       an analytic expansion: the shortest Reeds–Shepp / Dubins curve to the exact
//!            goal pose, tried at the first expansion, then every ⌊h / (ratio · cell)⌋
//!            expansions and at every state in the goal's (x, y) cell; accepted when its swept
//!            footprint is free
//! safety     every move and the final shot are checked by the swept footprint check of
//!            pp-geometry (`SweptFootprint`): poses close enough that the footprint grown by
//!            the margin covers the sweep between them, so a returned path never collides
//! ```
//!
//! Hybrid A* is complete only up to its resolution and not optimal: a cell keeps one pose.
//! The returned path is a [`CurvePath`] of radius R from the start pose to the goal pose.
//!
//! # Heuristics (both admissible, proven below)
//! Both terms are lower bounds on the length still to drive, and the cost is at least the
//! length (penalties are multipliers `≥ 1` and non-negative additions), so `h` never exceeds
//! the cost still to pay. The curve term is the exact shortest length without obstacles. The
//! grid term is `max(0, D − 1) · cell`, where `D` is the number of king moves (to any of the
//! 8 neighbours, no corner rule) from the pose's cell to the goal's cell through free cells.
//!
//! ```text
//! Claim. Let γ be a curve of length ℓ from p to q that touches no blocked cell and stays in
//!        the grid, a the cell of p and b the cell of q (cells are closed squares of side c,
//!        a point's cell is the one its floor coordinates name). Then (D(a, b) − 1) · c ≤ ℓ.
//! Proof. Let a₀ = a, s₀ = 0; γ(s₀) lies in the closed square a₀. While γ leaves the open
//!        3 × 3 block of cells around aₖ after sₖ, let sₖ₊₁ be the first arc length at which
//!        it reaches the block's outer boundary and aₖ₊₁ a ring cell whose closed square holds
//!        γ(sₖ₊₁). That cell is free (γ touches no blocked cell) and a king move from aₖ, and
//!        the closed square aₖ is at distance c from the outer boundary (in L∞, so also
//!        Euclidean): sₖ₊₁ − sₖ ≥ c. With K such exits K · c ≤ ℓ, and after the last one γ
//!        stays inside the open block of a_K, so q's cell b is a_K or one king move from it:
//!        a₀ … a_K (b) is a king path through free cells, D(a, b) ≤ K + 1.  ∎
//! ```
//!
//! The footprint contains the reference point and every checked pose keeps it off blocked
//! cells (a pose touching a blocked cell or leaving the grid collides; the sweep between checked
//! poses is covered by the grown footprints), so the claim applies to every path the search
//! can return, and a goal cell the BFS cannot reach is unreachable (the search returns `None`
//! at once). The bound is tight along the axes and about `1/√2` of the length on diagonals.
//! It replaces an 8-connected Dijkstra without corner cutting scaled by `1/1.0824` minus `√2`
//! cells, which overestimates in a one-cell diagonal staircase corridor (2 moves per diagonal
//! cell the curve crosses in `√2`; the regression test `staircase_corridor_bound` failed
//! with it). `obstacle_heuristic = false` drops the term.
//!
//! Cells are [`Grid2`] cells of side `cell_size`: cell `(x, y)` covers `[x, x+1) · cell_size`
//! by `[y, y+1) · cell_size`, with `y` growing downwards as in the grid's rows (headings are
//! counter-clockwise in these coordinates, so clockwise on screen).
//!
//! # Examples
//! ```
//! use pp_geometry::se2::Pose2;
//! use pp_graph_search::hybrid_astar::{hybrid_astar, HybridAstarConfig};
//! use pp_grid::Grid2;
//! let grid = Grid2::from_ascii(&(".".repeat(40) + "\n").repeat(30)).unwrap();
//! let config = HybridAstarConfig::default();
//! let start = Pose2::new(5.0, 15.0, 0.0);
//! let goal = Pose2::new(30.0, 15.0, std::f64::consts::PI);
//! let (found, stats) = hybrid_astar(&grid, &config, start, goal).unwrap();
//! let found = found.unwrap();
//! assert!(found.path.end().error(goal) < 1e-9);
//! assert!(stats.expansions >= 1);
//! ```

use std::cmp::Ordering;
use std::collections::hash_map::Entry;
use std::collections::{BinaryHeap, HashMap};
use std::f64::consts::{SQRT_2, TAU};

use pp_geometry::dubins::{dubins_length, dubins_path};
use pp_geometry::footprint::{Footprint, GridSpace, OccupancyGrid, SweptFootprint};
use pp_geometry::reeds_shepp::{reeds_shepp_length, reeds_shepp_path};
use pp_geometry::se2::{CurveError, CurvePath, CurveSegment, Gear, Pose2, Steer, wrap_angle};
use pp_grid::Grid2;

/// A [`Grid2`] with a cell size, as pp-geometry's [`OccupancyGrid`].
///
/// ```
/// use pp_geometry::footprint::OccupancyGrid;
/// use pp_graph_search::hybrid_astar::GridOccupancy;
/// let grid = pp_grid::Grid2::from_ascii("..#\n").unwrap();
/// let occ = GridOccupancy::new(&grid, 0.5);
/// assert!(occ.blocked(2, 0) && !occ.blocked(0, 0));
/// assert_eq!(occ.cell_size(), 0.5);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct GridOccupancy<'a> {
    grid: &'a Grid2,
    cell_size: f64,
}

impl<'a> GridOccupancy<'a> {
    /// Wraps `grid` with cells of side `cell_size`.
    pub fn new(grid: &'a Grid2, cell_size: f64) -> GridOccupancy<'a> {
        GridOccupancy { grid, cell_size }
    }
}

impl OccupancyGrid for GridOccupancy<'_> {
    fn width(&self) -> u32 {
        self.grid.width()
    }
    fn height(&self) -> u32 {
        self.grid.height()
    }
    fn cell_size(&self) -> f64 {
        self.cell_size
    }
    fn blocked(&self, x: i64, y: i64) -> bool {
        !self.grid.is_free_at(x, y)
    }
}

/// Settings of [`hybrid_astar`]; every length is in world units (grid cells times
/// `cell_size`).
#[derive(Debug, Clone, PartialEq)]
pub struct HybridAstarConfig {
    /// The car's rectangle. Default: 4 × 2 with the reference point 1 in front of the rear.
    pub footprint: Footprint,
    /// Minimum turning radius `R` of the reference point, `> 0`. Default 4.
    pub min_turning_radius: f64,
    /// Whether the car may reverse (Reeds–Shepp) or only drive forward (Dubins). Default true.
    pub reverse: bool,
    /// Side of a grid cell in world units, `> 0`. Default 1.
    pub cell_size: f64,
    /// Number of heading bins, `4..=1024`. Default 72 (5°).
    pub theta_bins: u32,
    /// Length of every motion primitive; `0` picks the smallest length `≥` the cell
    /// diagonal on which an arc turns a whole number of heading bins. Default 0.
    pub primitive_length: f64,
    /// Cost multiplier for driving in reverse, `≥ 1`. Default 2.
    pub reverse_penalty: f64,
    /// Cost multiplier for arcs (steering), `≥ 1`. Default 1.05.
    pub turn_penalty: f64,
    /// Cost added at each change between forward and reverse, `≥ 0`. Default 2.
    pub gear_change_penalty: f64,
    /// Clearance the swept footprint check keeps, `> 0` (see pp-geometry's
    /// `SweptFootprint`). Default 0.1.
    pub sweep_margin: f64,
    /// Whether to try analytic expansions (curve shots to the goal) during the search; the
    /// goal's (x, y) cell always tries one. Default true.
    pub analytic_expansion: bool,
    /// Shots are tried every `⌊h / (ratio · cell_size)⌋` expansions (at least every one),
    /// `> 0`. Default 3.5 (Nav2's `analytic_expansion_ratio`).
    pub analytic_ratio: f64,
    /// Whether to use the 2D Dijkstra heuristic with obstacles (else only the curve length).
    /// Default true.
    pub obstacle_heuristic: bool,
    /// Search stops with no path after this many expansions, `≥ 1`. Default 1 000 000 (Nav2 Smac's `max_iterations`).
    pub max_expansions: usize,
}

impl Default for HybridAstarConfig {
    fn default() -> Self {
        HybridAstarConfig {
            // Cannot fail: positive constants.
            footprint: Footprint::new(4.0, 2.0, 1.0).expect("valid default footprint"),
            min_turning_radius: 4.0,
            reverse: true,
            cell_size: 1.0,
            theta_bins: 72,
            primitive_length: 0.0,
            reverse_penalty: 2.0,
            turn_penalty: 1.05,
            gear_change_penalty: 2.0,
            sweep_margin: 0.1,
            analytic_expansion: true,
            analytic_ratio: 3.5,
            obstacle_heuristic: true,
            max_expansions: 1_000_000,
        }
    }
}

/// Bad input to [`hybrid_astar`]. "No path" is `Ok(None)`, not an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HybridAstarError {
    /// A configuration value is out of its documented range.
    #[error("hybrid A* config `{name}` = {value} is invalid: expected {expected}")]
    BadConfig {
        /// The field's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The documented range.
        expected: &'static str,
    },
    /// A pose has a NaN or infinite number.
    #[error("{what} pose is not finite: {pose:?}")]
    NonFinitePose {
        /// "start" or "goal".
        what: &'static str,
        /// The pose as `[x, y, θ]`.
        pose: [f64; 3],
    },
    /// The footprint at the start or the goal touches a blocked cell or leaves the grid.
    #[error("the footprint at the {what} pose {pose:?} collides or leaves the grid")]
    PoseBlocked {
        /// "start" or "goal".
        what: &'static str,
        /// The pose as `[x, y, θ]`.
        pose: [f64; 3],
    },
    /// A curve could not be built (an internal inconsistency reported rather than hidden).
    #[error(transparent)]
    Curve(#[from] CurveError),
}

/// A path found by [`hybrid_astar`].
#[derive(Debug, Clone, PartialEq)]
pub struct HybridAstarPath {
    /// The path from the start pose to the goal pose: primitives then the analytic shot,
    /// consecutive equal moves merged.
    pub path: CurvePath,
    /// Its cost (penalties included).
    pub cost: f64,
    /// Number of changes between forward and reverse.
    pub cusps: usize,
    /// Length of the final analytic shot (part of `path`).
    pub shot_length: f64,
}

/// Counters of one [`hybrid_astar`] run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HybridAstarStats {
    /// States taken off the open list and expanded.
    pub expansions: usize,
    /// Successor states pushed on the open list.
    pub generated: usize,
    /// Footprint poses checked (primitives and shots).
    pub checked_poses: usize,
    /// Analytic expansions tried.
    pub shots: usize,
    /// Cells the grid-distance heuristic's BFS reached (0 when cached or disabled).
    pub heuristic_cells: usize,
    /// Whether the search stopped at `max_expansions`.
    pub limit_reached: bool,
}

#[derive(Debug, Clone, Copy)]
struct Node {
    pose: Pose2,
    g: f64,
    parent: u32,
    /// Move from the parent: bit 0 reverse, bits 1-2 steer (0 left, 1 straight, 2 right).
    moved: u8,
    closed: bool,
}

const NO_PARENT: u32 = u32::MAX;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    g: f64,
    node: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on f, ties toward larger g.
        other.f.total_cmp(&self.f).then(self.g.total_cmp(&other.g))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

const STEERS: [Steer; 3] = [Steer::Left, Steer::Straight, Steer::Right];

fn steer_code(s: Steer) -> u8 {
    match s {
        Steer::Left => 0,
        Steer::Straight => 1,
        Steer::Right => 2,
    }
}

/// A Hybrid A* planner over one grid and configuration, caching the 2D Dijkstra heuristic of
/// the last goal cell (queries to the same goal reuse it).
#[derive(Debug, Clone)]
pub struct HybridAstar<'a> {
    grid: &'a Grid2,
    config: HybridAstarConfig,
    sweep: SweptFootprint,
    step: f64,
    heuristic_goal: Option<usize>,
    /// Lower bound of the length to the goal per cell (module docs), `f64::INFINITY` where
    /// the goal cell cannot be reached.
    heuristic: Vec<f64>,
}

fn check(name: &'static str, value: f64, ok: bool, expected: &'static str) -> Result<(), HybridAstarError> {
    if ok && value.is_finite() { Ok(()) } else { Err(HybridAstarError::BadConfig { name, value, expected }) }
}

impl<'a> HybridAstar<'a> {
    /// Validates `config` for `grid`.
    ///
    /// # Errors
    /// [`HybridAstarError::BadConfig`] naming the field out of range.
    ///
    /// ```
    /// use pp_graph_search::hybrid_astar::{HybridAstar, HybridAstarConfig};
    /// let grid = pp_grid::Grid2::from_ascii("....\n").unwrap();
    /// let bad = HybridAstarConfig { theta_bins: 2, ..HybridAstarConfig::default() };
    /// assert!(HybridAstar::new(&grid, bad).is_err());
    /// let planner = HybridAstar::new(&grid, HybridAstarConfig::default()).unwrap();
    /// assert!(planner.primitive_length() >= std::f64::consts::SQRT_2);
    /// ```
    pub fn new(grid: &'a Grid2, config: HybridAstarConfig) -> Result<HybridAstar<'a>, HybridAstarError> {
        let c = &config;
        check("min_turning_radius", c.min_turning_radius, c.min_turning_radius > 0.0, "> 0")?;
        check("cell_size", c.cell_size, c.cell_size > 0.0, "> 0")?;
        check("theta_bins", f64::from(c.theta_bins), (4..=1024).contains(&c.theta_bins), "4..=1024")?;
        check("primitive_length", c.primitive_length, c.primitive_length >= 0.0, ">= 0 (0 = automatic)")?;
        check("reverse_penalty", c.reverse_penalty, c.reverse_penalty >= 1.0, ">= 1")?;
        check("turn_penalty", c.turn_penalty, c.turn_penalty >= 1.0, ">= 1")?;
        check("gear_change_penalty", c.gear_change_penalty, c.gear_change_penalty >= 0.0, ">= 0")?;
        check("sweep_margin", c.sweep_margin, c.sweep_margin > 0.0, "> 0")?;
        check("analytic_ratio", c.analytic_ratio, c.analytic_ratio > 0.0, "> 0")?;
        check("max_expansions", c.max_expansions as f64, c.max_expansions >= 1, ">= 1")?;
        let diagonal = SQRT_2 * c.cell_size;
        let bin = TAU / f64::from(c.theta_bins);
        let step = if c.primitive_length > 0.0 {
            c.primitive_length
        } else {
            let per_bin = c.min_turning_radius * bin;
            per_bin * (diagonal / per_bin).ceil().max(1.0)
        };
        // A huge primitive (a radius far larger than the grid) would check very many poses;
        // cap the arc at a quarter turn of length and at the grid's diagonal.
        let span = f64::from(grid.width()).hypot(f64::from(grid.height())) * c.cell_size;
        check("primitive_length", step, step <= span.max(diagonal), "at most the grid's diagonal")?;
        let sweep = SweptFootprint::new(c.footprint, c.sweep_margin)?;
        Ok(HybridAstar { grid, config, sweep, step, heuristic_goal: None, heuristic: Vec::new() })
    }

    /// The length of every motion primitive.
    pub fn primitive_length(&self) -> f64 {
        self.step
    }

    /// The configuration.
    pub fn config(&self) -> &HybridAstarConfig {
        &self.config
    }

    fn occupancy(&self) -> GridOccupancy<'a> {
        GridOccupancy::new(self.grid, self.config.cell_size)
    }

    /// The grid cell of a position, if inside the grid.
    fn cell_of(&self, x: f64, y: f64) -> Option<usize> {
        let cs = self.config.cell_size;
        let (cx, cy) = ((x / cs).floor(), (y / cs).floor());
        if cx < 0.0 || cy < 0.0 || cx >= f64::from(self.grid.width()) || cy >= f64::from(self.grid.height()) {
            return None;
        }
        Some(cy as usize * self.grid.width() as usize + cx as usize)
    }

    fn state_of(&self, pose: Pose2) -> Option<usize> {
        let cell = self.cell_of(pose.x, pose.y)?;
        let bins = self.config.theta_bins as usize;
        let b = (pose.theta.rem_euclid(TAU) / (TAU / bins as f64)).round() as usize % bins;
        Some(cell * bins + b)
    }

    /// King-move BFS from the goal cell over free cells, `(D − 1) · cell` (module docs).
    fn ensure_heuristic(&mut self, goal_cell: usize, stats: &mut HybridAstarStats) {
        if !self.config.obstacle_heuristic || self.heuristic_goal == Some(goal_cell) {
            return;
        }
        let n = self.grid.n_cells();
        let (w, h) = (i64::from(self.grid.width()), i64::from(self.grid.height()));
        let mut moves = vec![u32::MAX; n];
        let mut queue = std::collections::VecDeque::new();
        if self.grid.is_free_at(goal_cell as i64 % w, goal_cell as i64 / w) {
            moves[goal_cell] = 0;
            queue.push_back(goal_cell);
        }
        while let Some(i) = queue.pop_front() {
            stats.heuristic_cells += 1;
            let (x, y) = (i as i64 % w, i as i64 / w);
            for (dx, dy) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                let (nx, ny) = (x + dx, y + dy);
                if 0 <= nx && nx < w && 0 <= ny && ny < h && self.grid.is_free_at(nx, ny) {
                    let j = (ny * w + nx) as usize;
                    if moves[j] == u32::MAX {
                        moves[j] = moves[i] + 1;
                        queue.push_back(j);
                    }
                }
            }
        }
        let cs = self.config.cell_size;
        self.heuristic = moves
            .iter()
            .map(|&d| if d == u32::MAX { f64::INFINITY } else { f64::from(d.saturating_sub(1)) * cs })
            .collect();
        self.heuristic_goal = Some(goal_cell);
    }

    /// The grid term of the heuristic: a lower bound of the length of every curve from
    /// `from` to `goal` (positions in world units) that touches no blocked cell and stays in
    /// the grid (the module docs prove it); infinity when no such curve exists, 0 when a
    /// position is outside the grid. Computes the BFS of the goal's cell unless cached.
    ///
    /// ```
    /// use pp_graph_search::hybrid_astar::{HybridAstar, HybridAstarConfig};
    /// let grid = pp_grid::Grid2::from_ascii("..........\n..........\n").unwrap();
    /// let mut planner = HybridAstar::new(&grid, HybridAstarConfig::default()).unwrap();
    /// // 8 king moves from cell 0 to cell 8 of the row: at least 7 cells of driving.
    /// assert_eq!(planner.grid_lower_bound([0.5, 0.5], [8.5, 0.5]), 7.0);
    /// assert!(planner.grid_lower_bound([0.5, 0.5], [8.5, 0.5]) <= 8.0);
    /// ```
    pub fn grid_lower_bound(&mut self, from: [f64; 2], goal: [f64; 2]) -> f64 {
        let (Some(f), Some(g)) = (self.cell_of(from[0], from[1]), self.cell_of(goal[0], goal[1])) else {
            return 0.0;
        };
        let obstacle_heuristic = self.config.obstacle_heuristic;
        self.config.obstacle_heuristic = true;
        self.ensure_heuristic(g, &mut HybridAstarStats::default());
        self.config.obstacle_heuristic = obstacle_heuristic;
        self.heuristic[f]
    }

    fn curve_length(&self, from: Pose2, to: Pose2) -> f64 {
        if self.config.reverse {
            reeds_shepp_length(from, to, self.config.min_turning_radius)
        } else {
            dubins_length(from, to, self.config.min_turning_radius)
        }
    }

    fn h(&self, pose: Pose2, goal: Pose2) -> f64 {
        let curve = self.curve_length(pose, goal);
        if !self.config.obstacle_heuristic {
            return curve;
        }
        let grid = self.cell_of(pose.x, pose.y).map_or(f64::INFINITY, |c| self.heuristic[c]);
        curve.max(grid)
    }

    fn segment_cost(&self, seg: &CurveSegment) -> f64 {
        let mut c = seg.length;
        if seg.gear == Gear::Reverse {
            c *= self.config.reverse_penalty;
        }
        if seg.steer != Steer::Straight {
            c *= self.config.turn_penalty;
        }
        c
    }

    /// Plans from `start` to `goal`.
    ///
    /// Returns `Ok((None, stats))` when no path was found within `max_expansions` (see
    /// `stats.limit_reached`) or none exists at this resolution.
    ///
    /// # Errors
    /// [`HybridAstarError::NonFinitePose`], and [`HybridAstarError::PoseBlocked`] when the
    /// footprint at the start or the goal collides (without margin).
    ///
    /// # Complexity
    /// O(E · (log E + P)) for E expansions and P footprint poses per primitive, plus
    /// O(cells · log cells) for the Dijkstra heuristic once per goal cell.
    pub fn plan(
        &mut self,
        start: Pose2,
        goal: Pose2,
    ) -> Result<(Option<HybridAstarPath>, HybridAstarStats), HybridAstarError> {
        let mut stats = HybridAstarStats::default();
        for (what, p) in [("start", start), ("goal", goal)] {
            if !p.is_finite() {
                return Err(HybridAstarError::NonFinitePose { what, pose: p.to_array() });
            }
        }
        let start = Pose2::new(start.x, start.y, wrap_angle(start.theta));
        let goal = Pose2::new(goal.x, goal.y, wrap_angle(goal.theta));
        let occ = self.occupancy();
        let space = GridSpace(&occ);
        let footprint = *self.sweep.footprint();
        for (what, p) in [("start", start), ("goal", goal)] {
            if !footprint.grid_free(&occ, p, 0.0) {
                return Err(HybridAstarError::PoseBlocked { what, pose: p.to_array() });
            }
        }
        // Cannot fail: the footprint is free, so its reference point's cell is in the grid.
        let (Some(start_state), Some(goal_cell)) = (self.state_of(start), self.cell_of(goal.x, goal.y)) else {
            return Err(HybridAstarError::PoseBlocked { what: "start", pose: start.to_array() });
        };
        self.ensure_heuristic(goal_cell, &mut stats);
        let h0 = self.h(start, goal);
        if !h0.is_finite() {
            return Ok((None, stats));
        }

        let radius = self.config.min_turning_radius;
        let mut nodes: Vec<Node> = vec![Node { pose: start, g: 0.0, parent: NO_PARENT, moved: 0, closed: false }];
        let mut index: HashMap<usize, u32> = HashMap::new();
        index.insert(start_state, 0);
        let mut open = BinaryHeap::new();
        open.push(Open { f: h0, g: 0.0, node: 0 });
        let gears: &[Gear] = if self.config.reverse { &[Gear::Forward, Gear::Reverse] } else { &[Gear::Forward] };
        let mut countdown = 0usize;

        while let Some(Open { g, node, .. }) = open.pop() {
            let id = node as usize;
            if nodes[id].closed || g > nodes[id].g {
                continue;
            }
            nodes[id].closed = true;
            if stats.expansions >= self.config.max_expansions {
                stats.limit_reached = true;
                return Ok((None, stats));
            }
            stats.expansions += 1;
            let pose = nodes[id].pose;

            let in_goal_cell = self.cell_of(pose.x, pose.y) == Some(goal_cell);
            let try_shot = in_goal_cell || (self.config.analytic_expansion && countdown == 0);
            if self.config.analytic_expansion && countdown == 0 {
                let h = self.h(pose, goal);
                countdown = ((h / (self.config.analytic_ratio * self.config.cell_size)).floor() as usize).max(1);
            }
            countdown = countdown.saturating_sub(1);
            if try_shot {
                stats.shots += 1;
                let shot = if self.config.reverse {
                    reeds_shepp_path(pose, goal, radius)?
                } else {
                    dubins_path(pose, goal, radius)?
                };
                if self.sweep.path_free_counted(&space, &shot, |_| stats.checked_poses += 1) {
                    return Ok((Some(self.finish(&nodes, id, start, &shot)?), stats));
                }
            }

            let parent_gear = (nodes[id].parent != NO_PARENT).then(|| nodes[id].moved & 1);
            for &gear in gears {
                for steer in STEERS {
                    let distance = gear.sign() * self.step;
                    let kappa = steer.sign() / radius;
                    let next = pose.drive(distance, kappa);
                    let Some(state) = self.state_of(next) else { continue };
                    let existing = index.get(&state).copied();
                    if let Some(e) = existing
                        && nodes[e as usize].closed
                    {
                        continue;
                    }
                    let code = u8::from(gear == Gear::Reverse) | (steer_code(steer) << 1);
                    let seg = CurveSegment { steer, gear, length: self.step };
                    let mut cost = g + self.segment_cost(&seg);
                    if parent_gear.is_some_and(|pg| pg != code & 1) {
                        cost += self.config.gear_change_penalty;
                    }
                    if let Some(e) = existing
                        && nodes[e as usize].g <= cost
                    {
                        continue;
                    }
                    let h = self.h(next, goal);
                    if !h.is_finite() {
                        continue;
                    }
                    if !self.sweep.segment_free(&space, pose, distance, kappa, |_| stats.checked_poses += 1) {
                        continue;
                    }
                    let fresh = Node { pose: next, g: cost, parent: node, moved: code, closed: false };
                    let slot = match index.entry(state) {
                        Entry::Occupied(o) => {
                            let s = *o.get();
                            nodes[s as usize] = fresh;
                            s
                        }
                        Entry::Vacant(v) => {
                            let s = nodes.len() as u32;
                            nodes.push(fresh);
                            v.insert(s);
                            s
                        }
                    };
                    stats.generated += 1;
                    open.push(Open { f: cost + h, g: cost, node: slot });
                }
            }
        }
        Ok((None, stats))
    }

    /// The primitives from the start to node `last`, then the shot, as one path.
    fn finish(
        &self,
        nodes: &[Node],
        last: usize,
        start: Pose2,
        shot: &CurvePath,
    ) -> Result<HybridAstarPath, HybridAstarError> {
        let mut moves = Vec::new();
        let mut at = last;
        while nodes[at].parent != NO_PARENT {
            let code = nodes[at].moved;
            let gear = if code & 1 == 1 { Gear::Reverse } else { Gear::Forward };
            let steer = STEERS[usize::from(code >> 1)];
            moves.push(CurveSegment { steer, gear, length: self.step });
            at = nodes[at].parent as usize;
        }
        moves.reverse();
        let cost_moves: f64 = moves.iter().map(|s| self.segment_cost(s)).sum();
        let cost_shot: f64 = shot.segments().iter().map(|s| self.segment_cost(s)).sum();
        let mut merged: Vec<CurveSegment> = Vec::with_capacity(moves.len() + shot.segments().len());
        for seg in moves.into_iter().chain(shot.segments().iter().copied()) {
            match merged.last_mut() {
                Some(prev) if prev.steer == seg.steer && prev.gear == seg.gear => prev.length += seg.length,
                _ => merged.push(seg),
            }
        }
        let path = CurvePath::new(start, self.config.min_turning_radius, merged)?;
        let cusps = path.cusps().len();
        let cost = cost_moves + cost_shot + cusps as f64 * self.config.gear_change_penalty;
        Ok(HybridAstarPath { path, cost, cusps, shot_length: shot.length() })
    }
}

/// One Hybrid A* query: [`HybridAstar::new`] then [`HybridAstar::plan`] (use the planner
/// directly to reuse the heuristic for several starts to one goal).
///
/// # Errors
/// As [`HybridAstar::new`] and [`HybridAstar::plan`].
///
/// ```
/// use pp_geometry::se2::Pose2;
/// use pp_graph_search::hybrid_astar::{hybrid_astar, HybridAstarConfig};
/// use pp_grid::Grid2;
/// // A wall across the map with one gap, wide enough for the 2-wide car.
/// let mut rows = vec![".".repeat(30); 30];
/// rows[15] = format!("{}.....{}", "#".repeat(12), "#".repeat(13));
/// let grid = Grid2::from_ascii(&rows.join("\n")).unwrap();
/// let (found, _) = hybrid_astar(&grid, &HybridAstarConfig::default(),
///     Pose2::new(14.5, 5.0, std::f64::consts::FRAC_PI_2), Pose2::new(14.5, 25.0, std::f64::consts::FRAC_PI_2)).unwrap();
/// let found = found.unwrap();
/// assert!(found.path.length() >= 20.0);
/// ```
pub fn hybrid_astar(
    grid: &Grid2,
    config: &HybridAstarConfig,
    start: Pose2,
    goal: Pose2,
) -> Result<(Option<HybridAstarPath>, HybridAstarStats), HybridAstarError> {
    HybridAstar::new(grid, config.clone())?.plan(start, goal)
}
