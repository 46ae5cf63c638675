//! Navigation function: a wavefront (Dijkstra) distance-to-goal field over a grid, descended
//! from the start. Its only minimum is the goal, so unlike a potential field it cannot be
//! trapped: the descent reaches the goal whenever a path exists at the grid's resolution.
//!
//! The idea is Barraquand, Langlois & Latombe's numerical navigation function ("Numerical
//! potential field techniques for robot path planning", IEEE SMC 22(2), 1992) with the
//! Euclidean edge lengths of an 8-connected Dijkstra (Rimon & Koditschek's smooth navigation
//! functions need sphere worlds; the discrete one works on any map).
//!
//! ```text
//! N(goal) = 0,   N(c) = min over neighbours n of  w(c, n) + N(n)        (∞ when unreachable)
//! descent:  c → argmin_n w(c, n) + N(n)    (N strictly decreases, so it ends at the goal)
//! ```
//!
//! * On a [`Grid2`]: the cells free for the robot (the grid inflated by the radius with
//!   [`pp_grid::inflate::inflate`]), the config's [`Movement2`], `w = step length × cost of the
//!   entered cell` (the grid's cost multipliers). The trajectory is the optimal path under that
//!   movement.
//! * On a [`World2`]: a rasterisation at [`NavigationConfig::resolution`]: cell `(i, j)` is the
//!   point `(xmin + (i + ½) res, ymin + (j + ½) res)`, usable when the robot fits there
//!   ([`World2::point_valid`]); two 8-neighbours are joined when the straight move between them
//!   is valid ([`World2::segment_valid`], exact), a diagonal also needing one of its two
//!   orthogonal lattice points usable (it may pass the other, blocked one when the swept disc
//!   clears it). The goal connects to the usable points within two cells whose
//!   straight move to it is valid; so does the start. Every move of the trajectory is thus
//!   collision-free, and it reaches the goal whenever such a path exists on the lattice.
//!
//! The distance field is a small private Dijkstra here: planner crates do not depend on
//! `pp-graph-search` (DESIGN.md), and `pp-grid` has no distance-to-goal helper yet; if it gains
//! one, this file should call it.
//!
//! # Complexity
//! O(n log n) for n cells, plus on a World2 one clearance query per cell and a segment check per
//! edge near obstacles (edges inside a cell's clearance ball are clear without one).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::DVec2;
use pp_geometry::World2;
use pp_grid::{Cell2, Grid2, GridLimits, Movement2};

use crate::potential_field::{GridRobot, Scene};
use crate::{Outcome, ReactiveError, ReactiveRun, positive};

/// Parameters of [`navigation_function()`] and [`navigation_function_grid()`].
///
/// # Examples
/// ```
/// use pp_grid::Movement2;
/// let c = pp_reactive::NavigationConfig::default();
/// assert_eq!((c.resolution, c.movement), (0.5, Movement2::EIGHT));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigationConfig {
    /// Lattice spacing of the World2 rasterisation, world units per cell (`> 0`). Finer finds
    /// narrower passages and costs quadratically more. Default: 0.5.
    pub resolution: f64,
    /// Movement on a [`Grid2`] (unused on a World2, whose edges are checked exactly).
    /// Default: [`Movement2::EIGHT`] (no corner cutting).
    pub movement: Movement2,
    /// Largest number of cells the field is computed over: the World2 lattice (its bounds
    /// divided by `resolution`, checked before anything is allocated) or the [`Grid2`]. The
    /// work is about one clearance query and one heap operation per cell, so this bounds the
    /// run's time and memory whatever the world's size. Default: [`MAX_FIELD_CELLS`].
    pub max_cells: u64,
}

/// The default [`NavigationConfig::max_cells`]: 2²² = 4 194 304 cells (a 2048 × 2048 lattice;
/// every Moving AI 2D map fits), about a second of work and 100 MiB.
pub const MAX_FIELD_CELLS: u64 = 1 << 22;

impl Default for NavigationConfig {
    fn default() -> Self {
        NavigationConfig { resolution: 0.5, movement: Movement2::EIGHT, max_cells: MAX_FIELD_CELLS }
    }
}

/// Refuses a field of more than `config.max_cells` cells.
fn check_cells(cells: u64, config: &NavigationConfig) -> Result<(), ReactiveError> {
    if config.max_cells < cells {
        return Err(ReactiveError::TooManyCells { cells, limit: config.max_cells });
    }
    Ok(())
}

/// The navigation function on a [`World2`] for a disc robot of radius `radius` (world units,
/// `≥ 0`), rasterised at `config.resolution` (see the [module docs](self)).
///
/// Ends `reached` exactly at `goal` when the lattice connects start and goal, otherwise `stuck`
/// at the start with 0 steps. `min_clearance` is exact along the trajectory (`> 0`).
///
/// # Errors
/// [`ReactiveError::InvalidParameter`] for a non-positive resolution or a negative radius;
/// [`ReactiveError::NonFinite`], [`ReactiveError::InCollision`] as
/// [`potential_field()`](crate::potential_field()); [`ReactiveError::TooManyCells`] when the
/// lattice would exceed [`NavigationConfig::max_cells`] (and [`ReactiveError::Grid`] past
/// [`GridLimits::DEFAULT`]).
///
/// # Examples
/// ```
/// use pp_geometry::World2;
/// use pp_reactive::{navigation_function, NavigationConfig, Outcome};
/// // A wall with the goal behind it: the field leads around the wall's top.
/// let world = World2::builder([0.0, 0.0, 20.0, 20.0]).rect([9.0, 0.0], [11.0, 15.0]).build().unwrap();
/// let run = navigation_function(&world, [5.0, 5.0], [15.0, 5.0], 0.5, &NavigationConfig::default()).unwrap();
/// assert_eq!(run.outcome, Outcome::Reached);
/// assert_eq!(*run.trajectory.last().unwrap(), [15.0, 5.0]);
/// assert!(run.trajectory.iter().any(|p| p[1] > 15.5)); // went over the wall
/// assert!(run.min_clearance > 0.0);
/// // A world of 5700 × 5700 lattice cells is refused before anything is allocated.
/// let huge = World2::builder([0.0, 0.0, 2850.0, 2850.0]).build().unwrap();
/// let e = navigation_function(&huge, [1.0, 1.0], [2800.0, 2800.0], 0.0, &NavigationConfig::default());
/// assert!(matches!(e, Err(pp_reactive::ReactiveError::TooManyCells { cells: 32_490_000, .. })), "{e:?}");
/// ```
pub fn navigation_function(
    world: &World2,
    start: [f64; 2],
    goal: [f64; 2],
    radius: f64,
    config: &NavigationConfig,
) -> Result<ReactiveRun, ReactiveError> {
    positive("resolution", config.resolution)?;
    let scene = Scene { world, moving: &[], radius };
    let (mut trace, goal) = scene.begin(start, goal)?;
    let start = trace.position();
    let lattice = Lattice::new(world, radius, config)?;
    let seeds = lattice.connections(goal);
    let field = wavefront(lattice.raster.n_cells(), &seeds, |i, out| lattice.neighbours(i, out));
    // Enter the field from the start: the connected lattice point (or the goal itself, when it
    // is that close) that minimises |start − c| + N(c).
    let mut entry: Option<(f64, usize)> = None;
    if start.distance(goal) <= 2.0 * std::f64::consts::SQRT_2 * config.resolution
        && world.segment_valid(start.to_array(), goal.to_array(), radius)
    {
        entry = Some((start.distance(goal), TO_GOAL));
    }
    for (i, d) in lattice.connections(start) {
        let cost = d + field.distance[i];
        if cost < entry.map_or(f64::INFINITY, |e| e.0) {
            entry = Some((cost, i));
        }
    }
    let Some((_, mut next)) = entry.filter(|_| start != goal) else {
        let outcome = if start == goal { Outcome::Reached } else { Outcome::Stuck { at: start.to_array(), step: 0 } };
        return Ok(trace.finish(outcome));
    };
    // N strictly decreases along parents, so this visits each cell at most once.
    loop {
        let here = trace.position();
        let point = if next == TO_GOAL { goal } else { lattice.center(next) };
        trace.push(point, scene.move_clearance(here, point, 0.0, 0.0), 0.0);
        if next == TO_GOAL {
            return Ok(trace.finish(Outcome::Reached));
        }
        next = field.parent[next];
    }
}

/// The navigation function on a [`Grid2`] from cell `start` to cell `goal` for a robot of
/// radius `radius` cells (`≥ 0`): Dijkstra from the goal over the cells free after inflation,
/// then steepest descent. The trajectory (cell coordinates `[x, y]`) is an optimal path under
/// `config.movement` and the grid's costs; `stuck` at the start with 0 steps when the goal is
/// unreachable.
///
/// # Errors
/// [`ReactiveError::InvalidParameter`] for a negative radius; [`ReactiveError::Grid`] for a cell
/// outside the grid; [`ReactiveError::InCollision`] for a start or goal cell blocked after
/// inflation.
///
/// # Examples
/// ```
/// use pp_grid::{Cell2, Grid2};
/// use pp_reactive::{navigation_function_grid, NavigationConfig, Outcome};
/// // A U-shaped trap that catches the potential field; the navigation function walks out.
/// let grid = Grid2::from_ascii("\
/// ...........
/// ..######...
/// .......#...
/// .......#...
/// ..######...
/// ...........
/// ").unwrap();
/// let run = navigation_function_grid(&grid, Cell2::new(5, 3), Cell2::new(10, 3), 0.0, &NavigationConfig::default()).unwrap();
/// assert_eq!(run.outcome, Outcome::Reached);
/// assert_eq!(*run.trajectory.last().unwrap(), [10.0, 3.0]);
/// ```
pub fn navigation_function_grid(
    grid: &Grid2,
    start: Cell2,
    goal: Cell2,
    radius: f64,
    config: &NavigationConfig,
) -> Result<ReactiveRun, ReactiveError> {
    check_cells(grid.n_cells() as u64, config)?;
    let robot = GridRobot::new(grid, radius)?;
    let g = robot.endpoint("goal", goal)?;
    let (mut trace, s) = robot.begin(start)?;
    let free = &robot.free;
    let field = wavefront(free.n_cells(), &[(g, 0.0)], |i, out| {
        let (ci, cost) = (free.cell(i), f64::from(free.cost_index(i)));
        free.for_each_neighbor(i, config.movement, |j, _| {
            let cj = free.cell(j);
            let diagonal = ci.x != cj.x && ci.y != cj.y;
            // Moving j → i enters i: its length times i's cost multiplier.
            out.push((j, if diagonal { std::f64::consts::SQRT_2 } else { 1.0 } * cost));
        });
    });
    if field.distance[s] == f64::INFINITY {
        return Ok(trace.finish(Outcome::Stuck { at: robot.center(s).to_array(), step: 0 }));
    }
    let mut at = s;
    while at != g {
        at = field.parent[at];
        trace.push(robot.center(at), robot.clearance(at), 0.0);
    }
    Ok(trace.finish(Outcome::Reached))
}

/// Parent of a seed: the next stop is the goal itself.
const TO_GOAL: usize = usize::MAX;

/// Dijkstra distances to the nearest seed and the next node towards it.
struct Wavefront {
    distance: Vec<f64>,
    /// Next node on a shortest way to a seed ([`TO_GOAL`] for a seed reached directly).
    parent: Vec<usize>,
}

#[derive(Debug, PartialEq)]
struct Entry {
    cost: f64,
    node: usize,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Reversed: BinaryHeap is a max-heap, the wavefront pops the smallest cost.
        other.cost.total_cmp(&self.cost).then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Multi-source Dijkstra over `n` nodes: `seeds` are `(node, initial cost)`, `neighbours(i, out)`
/// pushes `(j, w)` for each edge `j → i` of cost `w ≥ 0` (the way towards the seeds).
fn wavefront(n: usize, seeds: &[(usize, f64)], mut neighbours: impl FnMut(usize, &mut Vec<(usize, f64)>)) -> Wavefront {
    let mut distance = vec![f64::INFINITY; n];
    let mut parent = vec![TO_GOAL; n];
    let mut heap = BinaryHeap::new();
    for &(node, cost) in seeds {
        if cost < distance[node] {
            distance[node] = cost;
            heap.push(Entry { cost, node });
        }
    }
    let mut out = Vec::with_capacity(8);
    while let Some(Entry { cost, node }) = heap.pop() {
        if distance[node] < cost {
            continue;
        }
        out.clear();
        neighbours(node, &mut out);
        for &(next, w) in &out {
            let c = cost + w;
            if c < distance[next] {
                distance[next] = c;
                parent[next] = node;
                heap.push(Entry { cost: c, node: next });
            }
        }
    }
    Wavefront { distance, parent }
}

/// The World2 rasterisation: lattice points, which are usable, and their clearance.
struct Lattice<'a> {
    world: &'a World2,
    radius: f64,
    resolution: f64,
    origin: DVec2,
    /// Blocked = the robot does not fit at the lattice point.
    raster: Grid2,
    /// Distance from each lattice point to the nearest obstacle minus the radius.
    clearance: Vec<f64>,
}

impl<'a> Lattice<'a> {
    fn new(world: &'a World2, radius: f64, config: &NavigationConfig) -> Result<Self, ReactiveError> {
        let resolution = config.resolution;
        let b = world.bounds();
        // `as u64` saturates; the limit checks refuse absurd sizes before anything is allocated.
        let nx = ((b[2] - b[0]) / resolution).ceil().max(1.0) as u64;
        let ny = ((b[3] - b[1]) / resolution).ceil().max(1.0) as u64;
        check_cells(nx.saturating_mul(ny), config)?;
        GridLimits::DEFAULT.check(&[nx, ny])?;
        let raster = Grid2::new(nx as u32, ny as u32)?;
        let origin = DVec2::new(b[0], b[1]);
        let mut lattice = Lattice { world, radius, resolution, origin, raster, clearance: Vec::new() };
        let clearance: Vec<f64> = (0..lattice.raster.n_cells())
            .map(|i| {
                let c = lattice.center(i).to_array();
                if world.in_bounds(c) { world.clearance(c).distance - radius } else { f64::NAN }
            })
            .collect();
        for (i, &c) in clearance.iter().enumerate() {
            // NaN: outside the bounds.
            if c.is_nan() || c <= 0.0 {
                lattice.raster.set_blocked_index(i, true);
            }
        }
        lattice.clearance = clearance;
        Ok(lattice)
    }

    fn center(&self, index: usize) -> DVec2 {
        let c = self.raster.cell(index);
        self.origin + (DVec2::new(f64::from(c.x), f64::from(c.y)) + 0.5) * self.resolution
    }

    /// Whether the straight move from lattice point `i` to `point` (at distance `length`) is
    /// valid: inside `i`'s clearance ball without a query, else by [`World2::segment_valid`].
    fn move_valid(&self, i: usize, point: DVec2, length: f64) -> bool {
        length < self.clearance[i] || self.world.segment_valid(self.center(i).to_array(), point.to_array(), self.radius)
    }

    fn neighbours(&self, i: usize, out: &mut Vec<(usize, f64)>) {
        self.raster.for_each_neighbor(i, Movement2::EIGHT_CUTTING, |j, length| {
            let length = length * self.resolution;
            if self.move_valid(i, self.center(j), length) {
                out.push((j, length));
            }
        });
    }

    /// Usable lattice points within two cells of `point` with a valid straight move to it, and
    /// their distance to it.
    fn connections(&self, point: DVec2) -> Vec<(usize, f64)> {
        let cell = ((point - self.origin) / self.resolution).floor();
        let mut found = Vec::new();
        for dy in -2..=2 {
            for dx in -2..=2 {
                let Some(c) = self.raster.cell_at(cell.x as i64 + dx, cell.y as i64 + dy) else { continue };
                let i = self.raster.index(c);
                let d = self.center(i).distance(point);
                if !self.raster.is_blocked(c) && self.move_valid(i, point, d) {
                    found.push((i, d));
                }
            }
        }
        found
    }
}
