//! Moving AI problem sets (2D `.map.scen`, 3D `.3dscen`) and running one problem with one
//! grid algorithm: shared by `scen` and `movingai`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context as _, bail};
use pp_facade::grid::movingai::{self, ScenRow};
use pp_facade::grid::voxel::{self, Scen3Row};
use pp_facade::grid::{Grid2, Grid3, Movement2, Movement3};
use pp_facade::search::{Algorithm, GridSearchParams, NoTrace, SearchState, search_grid2, search_grid3};

/// A map with its problems.
pub enum ProblemSet {
    /// A 2D octile map and its `.map.scen` rows.
    Grid2 {
        /// The map.
        grid: Grid2,
        /// The rows, in file order.
        rows: Vec<ScenRow>,
    },
    /// A voxel map and its `.3dscen` rows.
    Grid3 {
        /// The map.
        grid: Grid3,
        /// The rows, in file order.
        rows: Vec<Scen3Row>,
    },
}

impl ProblemSet {
    /// Number of problems.
    pub fn len(&self) -> usize {
        match self {
            ProblemSet::Grid2 { rows, .. } => rows.len(),
            ProblemSet::Grid3 { rows, .. } => rows.len(),
        }
    }

    /// Number of cells of the map.
    pub fn n_cells(&self) -> usize {
        match self {
            ProblemSet::Grid2 { grid, .. } => grid.n_cells(),
            ProblemSet::Grid3 { grid, .. } => grid.n_cells(),
        }
    }
}

/// Whether a file is a scenario file this runner reads.
pub fn is_scenario_file(path: &Path) -> bool {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    name.ends_with(".map.scen") || name.ends_with(".3dscen")
}

/// The map file a scenario file belongs to: the scenario path without `.scen` / `.3dscen`'s
/// suffix (`arena.map.scen` → `arena.map`, `Simple.3dmap.3dscen` → `Simple.3dmap`).
pub fn map_for_scenario(scen: &Path) -> Option<PathBuf> {
    let name = scen.file_name()?.to_string_lossy().into_owned();
    let stem = name.strip_suffix(".3dscen").or_else(|| name.strip_suffix(".scen"))?;
    Some(scen.with_file_name(stem))
}

/// Reads a map and a scenario file, checking that the scenario names this map and that its
/// rows fit the map.
pub fn load(map: &Path, scen: &Path) -> anyhow::Result<ProblemSet> {
    let is_3d = map.extension().is_some_and(|e| e == "3dmap");
    if is_3d {
        let grid = voxel::read_3dmap(map)?;
        let scen_file = voxel::read_3dscen(scen)?;
        if !movingai::map_name_matches(&scen_file.map, map) {
            bail!("{}:2: scenario is for map {:?}, not {}", scen.display(), scen_file.map, map.display());
        }
        for r in &scen_file.rows {
            grid.check_free("start", r.start.x.into(), r.start.y.into(), r.start.z.into())
                .and_then(|_| grid.check_free("goal", r.goal.x.into(), r.goal.y.into(), r.goal.z.into()))
                .with_context(|| format!("{}:{}", scen.display(), r.line))?;
        }
        Ok(ProblemSet::Grid3 { grid, rows: scen_file.rows })
    } else {
        let grid = movingai::read_map(map)?;
        let rows = movingai::read_scen(scen)?;
        for r in &rows {
            if !movingai::map_name_matches(&r.map, map) {
                bail!("{}:{}: row is for map {:?}, not {}", scen.display(), r.line, r.map, map.display());
            }
            movingai::check_scen_row(r, scen, &grid)?;
        }
        Ok(ProblemSet::Grid2 { grid, rows })
    }
}

/// The outcome of one problem with one algorithm.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RowResult {
    /// 0-based row of the scenario file.
    pub id: usize,
    /// The algorithm's name.
    pub algorithm: String,
    /// Start cell, `[x, y]` or `[x, y, z]`.
    pub start: Vec<u32>,
    /// Goal cell.
    pub goal: Vec<u32>,
    /// Cost found; `None` when no path was found.
    pub cost: Option<f64>,
    /// The file's optimal length.
    pub optimal: f64,
    /// Whether `cost` agrees with `optimal` within the row's tolerance.
    pub matches: bool,
    /// Nodes expanded.
    pub expanded: usize,
    /// Cells in the path.
    pub path_cells: usize,
    /// Wall time of the search, microseconds.
    pub time_us: f64,
    /// Whether the row was skipped: its start or goal is not passable ground (the
    /// `T`/`W` rows of `dustwallowkeys`, see the Moving AI README).
    pub skipped: bool,
}

/// Runs problem `id` of a set with one algorithm.
pub fn run_row(
    set: &ProblemSet,
    id: usize,
    algorithm: Algorithm,
    state: &mut SearchState,
) -> anyhow::Result<RowResult> {
    let params = GridSearchParams::default();
    match set {
        ProblemSet::Grid2 { grid, rows } => {
            let r = &rows[id];
            let mut result = RowResult {
                id,
                algorithm: algorithm.name().to_owned(),
                start: vec![r.start.x, r.start.y],
                goal: vec![r.goal.x, r.goal.y],
                cost: None,
                optimal: r.optimal,
                matches: false,
                expanded: 0,
                path_cells: 0,
                time_us: 0.0,
                skipped: false,
            };
            if grid.is_blocked(r.start) || grid.is_blocked(r.goal) {
                result.skipped = true;
                return Ok(result);
            }
            let t = Instant::now();
            let (path, stats) =
                search_grid2(grid, Movement2::EIGHT, r.start, &[r.goal], algorithm, &params, state, &mut NoTrace)?;
            result.time_us = t.elapsed().as_secs_f64() * 1e6;
            result.cost = path.as_ref().map(|p| p.cost);
            result.matches = result.cost.is_some_and(|c| r.matches_optimal(c));
            result.expanded = stats.expanded;
            result.path_cells = path.map_or(0, |p| p.nodes.len());
            Ok(result)
        }
        ProblemSet::Grid3 { grid, rows } => {
            let r = &rows[id];
            let t = Instant::now();
            let (path, stats) =
                search_grid3(grid, Movement3::TWENTY_SIX, r.start, &[r.goal], algorithm, &params, state, &mut NoTrace)?;
            let time_us = t.elapsed().as_secs_f64() * 1e6;
            let cost = path.as_ref().map(|p| p.cost);
            Ok(RowResult {
                id,
                algorithm: algorithm.name().to_owned(),
                start: vec![r.start.x, r.start.y, r.start.z],
                goal: vec![r.goal.x, r.goal.y, r.goal.z],
                cost,
                optimal: r.optimal,
                matches: cost.is_some_and(|c| r.matches_optimal(c)),
                expanded: stats.expanded,
                path_cells: path.map_or(0, |p| p.nodes.len()),
                time_us,
                skipped: false,
            })
        }
    }
}

/// Parses algorithm names; `defaults` when none are given.
pub fn parse_algorithms(names: &[String], defaults: &[Algorithm]) -> anyhow::Result<Vec<Algorithm>> {
    if names.is_empty() {
        return Ok(defaults.to_vec());
    }
    names.iter().map(|n| n.parse::<Algorithm>().map_err(anyhow::Error::from)).collect()
}

/// The optimal planners, run by default by `scen` and `movingai`.
pub fn optimal_algorithms() -> Vec<Algorithm> {
    Algorithm::ALL.iter().copied().filter(|a| a.is_optimal()).collect()
}
