//! The timing harness of `cargo xtask bench`: pp's grid planners (and a peer the caller
//! supplies, such as the `pathfinding` crate's A*) run over the rows of Moving AI scenario
//! files, in rounds, the fastest run of each query kept, nodes expanded and mismatches
//! against the published optimal lengths counted. Printing stays in xtask.
//!
//! Rounds run outside planners: every round runs each planner's whole batch of queries in
//! turn, so a drift of the machine's speed falls on all planners alike, while within a batch
//! the queries run back to back, as a user runs them, keeping each planner's caches warm.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use pp_facade::grid::movingai::ScenRow;
use pp_facade::grid::voxel::Scen3Row;
use pp_facade::grid::{Cell2, Cell3, Grid2, Grid3, Movement2, Movement3};
use pp_facade::search::{
    Algorithm, GridAstarMap, GridGraph2, GridHeuristic, GridSearchParams, GridSearchState, JpsBlockMap, JpsPlusMap,
    NoTrace, Octile, SearchError, SearchState, astar, dijkstra, grid_astar, grid_dijkstra, jps, jps_block, jps_plus,
    jps2, jps2_plus, lazy_theta_star, search_grid3, theta_star,
};

/// A planner the bench times: pp's grid planners, plus the peer the caller supplies.
///
/// ```
/// use pp_cli::bench::BenchPlanner;
/// assert_eq!(BenchPlanner::parse("jps2-plus").unwrap(), BenchPlanner::Jps2Plus);
/// assert_eq!(BenchPlanner::Peer.name(), "pathfinding-astar");
/// assert!(BenchPlanner::ThetaStar.any_angle() && !BenchPlanner::Jps.any_angle());
/// // The peer is not a name one can ask for: it runs as the reference.
/// assert!(BenchPlanner::parse("pathfinding-astar").unwrap_err().to_string().contains("expected one of"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum BenchPlanner {
    /// The peer (`pathfinding-astar`), given to [`BenchMap::new`] as a closure.
    Peer,
    /// pp's generic A* on a `GridGraph2` with the octile heuristic.
    Astar,
    /// pp's grid A* on a prepared `GridAstarMap` (what `search_grid2` runs for A*).
    GridAstar,
    /// pp's generic Dijkstra on a `GridGraph2`.
    Dijkstra,
    /// pp's grid Dijkstra on a prepared `GridAstarMap`.
    GridDijkstra,
    /// Jump point search, cell by cell.
    Jps,
    /// Block-based JPS on a `JpsBlockMap`.
    JpsBlock,
    /// JPS+ on a `JpsPlusMap`.
    JpsPlus,
    /// JPS with intermediate-node pruning on a `JpsBlockMap`.
    Jps2,
    /// JPS+ with intermediate-node pruning on a `JpsPlusMap`.
    Jps2Plus,
    /// Theta* (any angle).
    ThetaStar,
    /// Lazy Theta* (any angle).
    LazyThetaStar,
}

impl BenchPlanner {
    /// The planners a user may name (all but the peer), in the order of the docs.
    pub const NAMED: [BenchPlanner; 11] = [
        BenchPlanner::Astar,
        BenchPlanner::GridAstar,
        BenchPlanner::Dijkstra,
        BenchPlanner::GridDijkstra,
        BenchPlanner::Jps,
        BenchPlanner::JpsBlock,
        BenchPlanner::JpsPlus,
        BenchPlanner::Jps2,
        BenchPlanner::Jps2Plus,
        BenchPlanner::ThetaStar,
        BenchPlanner::LazyThetaStar,
    ];

    /// The command-line name (`grid-astar`, `jps2-plus`, ...).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            BenchPlanner::Peer => "pathfinding-astar",
            BenchPlanner::Astar => "astar",
            BenchPlanner::GridAstar => "grid-astar",
            BenchPlanner::Dijkstra => "dijkstra",
            BenchPlanner::GridDijkstra => "grid-dijkstra",
            BenchPlanner::Jps => "jps",
            BenchPlanner::JpsBlock => "jps-block",
            BenchPlanner::JpsPlus => "jps-plus",
            BenchPlanner::Jps2 => "jps2",
            BenchPlanner::Jps2Plus => "jps2-plus",
            BenchPlanner::ThetaStar => "theta-star",
            BenchPlanner::LazyThetaStar => "lazy-theta-star",
        }
    }

    /// The planner of a command-line name (one of [`BenchPlanner::NAMED`]).
    ///
    /// # Errors
    /// An unknown name, the message listing the known ones.
    pub fn parse(name: &str) -> anyhow::Result<BenchPlanner> {
        BenchPlanner::NAMED.into_iter().find(|p| p.name() == name).with_context(|| {
            let names: Vec<_> = BenchPlanner::NAMED.iter().map(|p| p.name()).collect();
            format!("unknown algorithm `{name}`, expected one of: {}", names.join(", "))
        })
    }

    /// Any-angle planners: their lengths must not exceed the grid optimum, not equal it.
    #[must_use]
    pub fn any_angle(self) -> bool {
        matches!(self, BenchPlanner::ThetaStar | BenchPlanner::LazyThetaStar)
    }
}

/// The peer of a 2D map: start and goal in, the exact length found (if any) and the nodes
/// it expanded out.
pub type GridPeer = Box<dyn Fn(Cell2, Cell2) -> Option<(f64, usize)>>;

/// The peer of a voxel map, as [`GridPeer`].
pub type VoxelPeer = Box<dyn Fn(Cell3, Cell3) -> Option<(f64, usize)>>;

/// Preprocessing times of a [`BenchMap`], milliseconds (0 for what was not needed).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PrepTimes {
    /// Building the `GridAstarMap` (always built).
    pub grid_astar_ms: f64,
    /// Building the `JpsBlockMap` (for `jps-block` and `jps2`).
    pub block_ms: f64,
    /// Building the `JpsPlusMap` (for `jps-plus` and `jps2-plus`).
    pub plus_ms: f64,
}

/// Everything prepared once per 2D map for the planners to time.
///
/// ```
/// use pp_cli::bench::{BenchMap, BenchPlanner, BenchStates};
/// use pp_facade::grid::{Cell2, Grid2};
/// let grid = Grid2::from_ascii("....\n.##.\n....\n").unwrap();
/// let map = BenchMap::new(grid, &[BenchPlanner::Jps2], None).unwrap();
/// let mut states = BenchStates::default();
/// let (cost, expanded) = map.query(BenchPlanner::Jps2, Cell2::new(0, 0), Cell2::new(3, 2), &mut states).unwrap();
/// // Around the wall: no diagonal may cut its corners.
/// assert_eq!(cost, Some(5.0));
/// assert!(0 < expanded);
/// // JPS+ tables were not asked for, and no peer was given.
/// assert!(map.query(BenchPlanner::JpsPlus, Cell2::new(0, 0), Cell2::new(3, 2), &mut states).is_err());
/// assert!(map.query(BenchPlanner::Peer, Cell2::new(0, 0), Cell2::new(3, 2), &mut states).is_err());
/// ```
pub struct BenchMap {
    /// The map.
    pub grid: Grid2,
    fast: GridAstarMap,
    block: Option<JpsBlockMap>,
    plus: Option<JpsPlusMap>,
    peer: Option<GridPeer>,
    /// How long the preparation took.
    pub prep: PrepTimes,
}

/// The search states reused across queries: the generic one and the grid fast path's.
#[derive(Default)]
pub struct BenchStates {
    generic: SearchState,
    grid: GridSearchState,
}

impl BenchMap {
    /// Prepares `grid` for `planners`: the block map and JPS+ tables only when a planner
    /// needs them, timed; `peer` answers [`BenchPlanner::Peer`].
    ///
    /// # Errors
    /// A grid the prepared maps refuse (too large for their indices).
    pub fn new(grid: Grid2, planners: &[BenchPlanner], peer: Option<GridPeer>) -> Result<BenchMap, SearchError> {
        let needs = |a: BenchPlanner, b: BenchPlanner| planners.contains(&a) || planners.contains(&b);
        let t0 = Instant::now();
        let block = needs(BenchPlanner::JpsBlock, BenchPlanner::Jps2).then(|| JpsBlockMap::new(&grid)).transpose()?;
        let block_ms = t0.elapsed().as_secs_f64() * 1e3;
        let t0 = Instant::now();
        let plus = needs(BenchPlanner::JpsPlus, BenchPlanner::Jps2Plus).then(|| JpsPlusMap::new(&grid)).transpose()?;
        let plus_ms = t0.elapsed().as_secs_f64() * 1e3;
        let t0 = Instant::now();
        let fast = GridAstarMap::new(&grid, Movement2::EIGHT)?;
        let grid_astar_ms = t0.elapsed().as_secs_f64() * 1e3;
        Ok(BenchMap { grid, fast, block, plus, peer, prep: PrepTimes { grid_astar_ms, block_ms, plus_ms } })
    }

    /// One query, 8-connected without corner cutting: the cost found (if any) and the nodes
    /// expanded.
    ///
    /// # Errors
    /// A planner whose preparation or peer is missing, or a search error (a cell outside
    /// the map).
    pub fn query(
        &self,
        planner: BenchPlanner,
        s: Cell2,
        t: Cell2,
        states: &mut BenchStates,
    ) -> anyhow::Result<(Option<f64>, usize)> {
        let state = &mut states.generic;
        let grid = &self.grid;
        let graph = GridGraph2::new(grid, Movement2::EIGHT);
        let result = match planner {
            BenchPlanner::Peer => {
                let r = (self.peer.as_ref().context("no peer given")?)(s, t);
                return Ok((r.map(|r| r.0), r.map_or(0, |r| r.1)));
            }
            BenchPlanner::Astar => {
                let h = GridHeuristic::new(&graph, Octile, std::slice::from_ref(&t));
                astar(&graph, grid.index(s), &grid.index(t), &h, state, &mut NoTrace)
            }
            BenchPlanner::GridAstar => grid_astar(&self.fast, s, t, &mut states.grid, &mut NoTrace)?,
            BenchPlanner::Dijkstra => dijkstra(&graph, grid.index(s), &grid.index(t), state, &mut NoTrace),
            BenchPlanner::GridDijkstra => grid_dijkstra(&self.fast, s, t, &mut states.grid, &mut NoTrace)?,
            BenchPlanner::Jps => jps(grid, s, t, state, &mut NoTrace)?,
            BenchPlanner::JpsBlock => jps_block(self.block.as_ref().context("block map")?, s, t, state, &mut NoTrace)?,
            BenchPlanner::JpsPlus => jps_plus(self.plus.as_ref().context("JPS+ map")?, s, t, state, &mut NoTrace)?,
            BenchPlanner::Jps2 => jps2(self.block.as_ref().context("block map")?, s, t, state, &mut NoTrace)?,
            BenchPlanner::Jps2Plus => jps2_plus(self.plus.as_ref().context("JPS+ map")?, s, t, state, &mut NoTrace)?,
            BenchPlanner::ThetaStar => theta_star(grid, s, t, state, &mut NoTrace)?,
            BenchPlanner::LazyThetaStar => lazy_theta_star(grid, s, t, state, &mut NoTrace)?,
        };
        Ok((result.0.map(|p| p.cost), result.1.expanded))
    }
}

/// One voxel query as `search_grid3` runs it (26-connected, no cutting): A* for every
/// planner but [`BenchPlanner::Dijkstra`] and the peer; the cost found and the expansions.
///
/// ```
/// use pp_cli::bench::{BenchPlanner, voxel_query};
/// use pp_facade::grid::{Cell3, Grid3};
/// use pp_facade::grid::voxel::{Scen3Row, VOXEL_TOLERANCE};
/// let grid = Grid3::new(3, 3, 3).unwrap();
/// let (start, goal) = (Cell3 { x: 0, y: 0, z: 0 }, Cell3 { x: 2, y: 2, z: 2 });
/// let row = Scen3Row { start, goal, optimal: 2.0 * 3f64.sqrt(), ratio: 1.0, line: 2, tolerance: VOXEL_TOLERANCE };
/// let peer: pp_cli::bench::VoxelPeer = Box::new(|_, _| Some((3.5, 3)));
/// let mut state = pp_facade::search::SearchState::new();
/// let (cost, _) = voxel_query(BenchPlanner::Astar, &grid, &peer, &row, &mut state).unwrap();
/// assert!(row.matches_optimal(cost.unwrap()));
/// assert_eq!(voxel_query(BenchPlanner::Peer, &grid, &peer, &row, &mut state).unwrap(), (Some(3.5), 3));
/// ```
///
/// # Errors
/// A search error (a voxel outside the map).
pub fn voxel_query(
    planner: BenchPlanner,
    grid: &Grid3,
    peer: &VoxelPeer,
    row: &Scen3Row,
    state: &mut SearchState,
) -> anyhow::Result<(Option<f64>, usize)> {
    let algorithm = match planner {
        BenchPlanner::Peer => return Ok(peer(row.start, row.goal).map_or((None, 0), |(c, e)| (Some(c), e))),
        BenchPlanner::Dijkstra => Algorithm::Dijkstra,
        _ => Algorithm::Astar,
    };
    let params = GridSearchParams::default();
    let (path, stats) =
        search_grid3(grid, Movement3::TWENTY_SIX, row.start, &[row.goal], algorithm, &params, state, &mut NoTrace)?;
    Ok((path.map(|p| p.cost), stats.expanded))
}

/// Measurements of one planner on one map (or pooled over several).
///
/// ```
/// use std::time::Duration;
/// let mut m = pp_cli::bench::Measured {
///     times: [3, 1, 2].map(Duration::from_micros).to_vec(),
///     per_query: vec![10, 20, 30],
///     mismatches: 0,
/// };
/// assert_eq!((m.expanded(), m.expanded_per_query()), (60, 20.0));
/// assert_eq!(m.total(), Duration::from_micros(6));
/// assert!((m.mean_us() - 2.0).abs() < 1e-9 && (m.median_us() - 2.0).abs() < 1e-9);
/// m.absorb(&m.clone());
/// assert_eq!((m.times.len(), m.expanded()), (6, 120));
/// ```
#[derive(Debug, Clone, Default)]
pub struct Measured {
    /// The fastest time of each query over the rounds.
    pub times: Vec<Duration>,
    /// Nodes expanded by each query (in round 0), in the order of `times`.
    pub per_query: Vec<usize>,
    /// Queries whose cost missed the published optimum (see [`time_rounds`]).
    pub mismatches: usize,
}

impl Measured {
    /// Nodes expanded over all queries.
    #[must_use]
    pub fn expanded(&self) -> usize {
        self.per_query.iter().sum()
    }

    /// Mean nodes expanded per query.
    #[must_use]
    pub fn expanded_per_query(&self) -> f64 {
        self.expanded() as f64 / self.per_query.len().max(1) as f64
    }

    /// Summed time of all queries.
    #[must_use]
    pub fn total(&self) -> Duration {
        self.times.iter().sum()
    }

    /// Mean time per query, microseconds.
    #[must_use]
    pub fn mean_us(&self) -> f64 {
        self.total().as_secs_f64() * 1e6 / self.times.len().max(1) as f64
    }

    /// Median time per query, microseconds (the upper median of an even count).
    #[must_use]
    pub fn median_us(&self) -> f64 {
        let mut t = self.times.clone();
        t.sort_unstable();
        t.get(t.len() / 2).map_or(0.0, |d| d.as_secs_f64() * 1e6)
    }

    /// Appends another set of queries (a map to its family, a family to a pool).
    pub fn absorb(&mut self, other: &Measured) {
        self.times.extend(&other.times);
        self.per_query.extend(&other.per_query);
        self.mismatches += other.mismatches;
    }
}

/// Times every planner on every row, `rounds` times (rounds outside planners, see the module
/// docs), keeping the fastest time of each query. In round 0 each query's expansions are
/// recorded and its cost is judged by `accepts(planner, row, cost, mismatches so far)`; a
/// `false` counts a mismatch.
///
/// ```
/// use pp_cli::bench::{BenchPlanner, time_rounds};
/// let rows = [1.0, 2.0, 3.0];
/// let planners = [BenchPlanner::Astar, BenchPlanner::Jps];
/// let mut calls = 0;
/// let results = time_rounds(
///     &planners,
///     &rows,
///     2,
///     |p, &row| {
///         calls += 1;
///         Ok((Some(if p == BenchPlanner::Jps && row == 3.0 { 4.0 } else { row }), 7))
///     },
///     |_, &row, cost, _| cost == Some(row),
/// )
/// .unwrap();
/// assert_eq!(calls, 2 * 2 * 3);
/// assert_eq!((results[&BenchPlanner::Astar].mismatches, results[&BenchPlanner::Jps].mismatches), (0, 1));
/// assert_eq!(results[&BenchPlanner::Jps].per_query, [7, 7, 7]);
/// ```
///
/// # Errors
/// The first error of `query`.
pub fn time_rounds<R>(
    planners: &[BenchPlanner],
    rows: &[R],
    rounds: usize,
    mut query: impl FnMut(BenchPlanner, &R) -> anyhow::Result<(Option<f64>, usize)>,
    mut accepts: impl FnMut(BenchPlanner, &R, Option<f64>, usize) -> bool,
) -> anyhow::Result<BTreeMap<BenchPlanner, Measured>> {
    let mut results: BTreeMap<BenchPlanner, Measured> = planners
        .iter()
        .map(|&p| (p, Measured { times: vec![Duration::MAX; rows.len()], ..Measured::default() }))
        .collect();
    for round in 0..rounds {
        for (&p, m) in &mut results {
            for (i, row) in rows.iter().enumerate() {
                let t0 = Instant::now();
                let (cost, expanded) = query(p, row)?;
                m.times[i] = m.times[i].min(t0.elapsed());
                if round == 0 {
                    m.per_query.push(expanded);
                    if !accepts(p, row, cost, m.mismatches) {
                        m.mismatches += 1;
                    }
                }
            }
        }
    }
    Ok(results)
}

/// Whether a 2D cost passes: equal to the published optimum within its tolerance, or for an
/// any-angle planner not longer than it.
///
/// ```
/// use pp_cli::bench::{BenchPlanner, accepts_2d};
/// use pp_facade::grid::movingai::parse_scen;
/// let rows = parse_scen("version 1\n0\tm.map\t4\t4\t0\t0\t3\t3\t4.24264069\n", "m.scen").unwrap();
/// assert!(accepts_2d(BenchPlanner::Jps, &rows[0], Some(3.0 * 2f64.sqrt())));
/// assert!(!accepts_2d(BenchPlanner::Jps, &rows[0], Some(4.0)) && !accepts_2d(BenchPlanner::Jps, &rows[0], None));
/// assert!(accepts_2d(BenchPlanner::ThetaStar, &rows[0], Some(4.0)));
/// ```
#[must_use]
pub fn accepts_2d(planner: BenchPlanner, row: &ScenRow, cost: Option<f64>) -> bool {
    match cost {
        Some(c) if planner.any_angle() => c <= row.optimal + row.tolerance,
        Some(c) => row.matches_optimal(c),
        None => false,
    }
}

/// Rows 0, K, 2K, ... (`every` = K) of a scenario whose start and goal are free cells of
/// `grid` (problems that start or end in trees or water are for moving inside that terrain).
///
/// ```
/// use pp_cli::bench::runnable_rows;
/// use pp_facade::grid::Grid2;
/// use pp_facade::grid::movingai::parse_scen;
/// let grid = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
/// let text = "version 1\n0\tm\t3\t3\t0\t0\t2\t2\t2.8\n0\tm\t3\t3\t1\t1\t2\t2\t1.4\n0\tm\t3\t3\t0\t2\t2\t0\t2.8\n";
/// let rows = parse_scen(text, "m.scen").unwrap();
/// assert_eq!(runnable_rows(&grid, &rows, 1).len(), 2); // the second starts in the wall
/// assert_eq!(runnable_rows(&grid, &rows, 2).len(), 2);
/// assert_eq!(runnable_rows(&grid, &rows, 3).len(), 1);
/// ```
#[must_use]
pub fn runnable_rows<'a>(grid: &Grid2, scen: &'a [ScenRow], every: usize) -> Vec<&'a ScenRow> {
    let free = |c: Cell2| c.x < grid.width() && c.y < grid.height() && !grid.is_blocked(c);
    scen.iter().step_by(every).filter(|r| free(r.start) && free(r.goal)).collect()
}

/// Every `*.map` under `dir` (recursive) with a `*.map.scen` next to it, sorted.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("pp-bench-find-{}", std::process::id()));
/// std::fs::create_dir_all(dir.join("dao")).unwrap();
/// for file in ["dao/a.map", "dao/a.map.scen", "dao/lonely.map"] {
///     std::fs::write(dir.join(file), "").unwrap();
/// }
/// assert_eq!(pp_cli::bench::find_maps(&dir).unwrap(), [dir.join("dao/a.map")]);
/// ```
///
/// # Errors
/// A folder that cannot be read, named.
pub fn find_maps(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).with_context(|| format!("reading {}", d.display()))? {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "map") && path.with_extension("map.scen").is_file() {
                out.push(path);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// Every `*.3dmap` directly in `dir` with a `*.3dmap.3dscen` next to it, sorted.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("pp-bench-find3-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// for file in ["A.3dmap", "A.3dmap.3dscen", "B.3dmap"] {
///     std::fs::write(dir.join(file), "").unwrap();
/// }
/// assert_eq!(pp_cli::bench::find_voxel_maps(&dir).unwrap(), [dir.join("A.3dmap")]);
/// ```
///
/// # Errors
/// A folder that cannot be read, named.
pub fn find_voxel_maps(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "3dmap") && path.with_extension("3dmap.3dscen").is_file() {
            out.push(path);
        }
    }
    out.sort();
    Ok(out)
}
