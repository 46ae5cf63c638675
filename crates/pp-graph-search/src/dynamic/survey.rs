//! Replanning over Moving AI files: finding `NAME.map` + `NAME.map.scen` pairs under folders
//! (symlink cycles end), loading and checking what a run needs (scenario rows, a believed
//! map of the true map's size), and the walks of every planner on every row with their sums.
//! `cargo xtask replan` is flags, these calls and printing.

use super::{DynamicError, Replanner, SimulationConfig, SimulationOutcome, WalkPlanners, simulate_reusing};
use crate::{GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, astar};
use pp_grid::{Cell2, Grid2, GridError, Movement2, movingai};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// One start/goal problem: `(scenario row, start, goal)`.
pub type Problem = (usize, Cell2, Cell2);

/// Per-planner sums over a set of walks.
///
/// ```
/// use pp_graph_search::dynamic::ReplanTotals;
/// let mut t = ReplanTotals { runs: 1, expanded: 10, baseline: 50, ..ReplanTotals::default() };
/// t.merge(&ReplanTotals { runs: 1, expanded: 10, baseline: 30, ..ReplanTotals::default() });
/// assert_eq!(t.runs, 2);
/// assert_eq!(t.same_walk_ratio(), 4.0);
/// ```
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct ReplanTotals {
    /// Simulated walks.
    pub runs: usize,
    /// Walks that reached the goal.
    pub reached: usize,
    /// Steps walked.
    pub steps: usize,
    /// Searches after the first plan.
    pub replans: usize,
    /// Nodes expanded over every plan and replan.
    pub expanded: usize,
    /// Planning time, microseconds.
    pub planning_us: u64,
    /// The part of `planning_us` spent building prepared maps.
    pub map_build_us: u64,
    /// What a fresh A* expands at the same plan and replan points of the same walks.
    pub baseline: usize,
}

impl ReplanTotals {
    /// Adds another set of sums.
    pub fn merge(&mut self, o: &ReplanTotals) {
        self.runs += o.runs;
        self.reached += o.reached;
        self.steps += o.steps;
        self.replans += o.replans;
        self.expanded += o.expanded;
        self.planning_us += o.planning_us;
        self.map_build_us += o.map_build_us;
        self.baseline += o.baseline;
    }

    /// Adds one walk.
    pub fn add(&mut self, o: &SimulationOutcome) {
        self.runs += 1;
        self.reached += usize::from(o.reached);
        self.steps += o.steps;
        self.replans += o.replans;
        self.expanded += o.expanded_total;
        self.planning_us += o.planning_us;
        self.map_build_us += o.map_build_us;
        self.baseline += o.baseline_expanded.unwrap_or(0);
    }

    /// Planning time without the part spent building prepared maps, microseconds.
    ///
    /// ```
    /// use pp_graph_search::dynamic::ReplanTotals;
    /// let t = ReplanTotals { planning_us: 10, map_build_us: 4, ..ReplanTotals::default() };
    /// assert_eq!(t.search_us(), 6);
    /// ```
    #[must_use]
    pub fn search_us(&self) -> u64 {
        self.planning_us.saturating_sub(self.map_build_us)
    }

    /// Same walks: A* from scratch at this planner's plan points / this planner.
    #[must_use]
    pub fn same_walk_ratio(&self) -> f64 {
        self.baseline as f64 / self.expanded.max(1) as f64
    }
}

/// The Moving AI `NAME.map` files under `dir` (recursive) that have a `NAME.map.scen` next to
/// them, sorted by path. Symbolic links are followed, but each directory and each map is
/// taken once by its canonical path, so a folder that links to itself (or to an ancestor)
/// ends the walk instead of repeating it without end.
///
/// # Errors
/// [`GridError::Io`] (wrapped) naming a folder that cannot be read.
///
/// ```
/// let dir = std::env::temp_dir().join("pp_survey_doc");
/// std::fs::create_dir_all(&dir).unwrap();
/// std::fs::write(dir.join("a.map"), "").unwrap();
/// std::fs::write(dir.join("a.map.scen"), "").unwrap();
/// std::fs::write(dir.join("lonely.map"), "").unwrap();
/// let pairs = pp_graph_search::dynamic::map_scen_pairs(&dir).unwrap();
/// assert_eq!(pairs, [(dir.join("a.map"), dir.join("a.map.scen"))]);
/// ```
pub fn map_scen_pairs(dir: &Path) -> Result<Vec<(PathBuf, PathBuf)>, DynamicError> {
    let mut pairs = Vec::new();
    let mut seen_dirs = HashSet::new();
    let mut seen_maps = HashSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let canonical = std::fs::canonicalize(&d).map_err(|e| GridError::io(&d, &e))?;
        if !seen_dirs.insert(canonical) {
            continue;
        }
        for entry in std::fs::read_dir(&d).map_err(|e| GridError::io(&d, &e))? {
            let path = entry.map_err(|e| GridError::io(&d, &e))?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "map") {
                let scen = with_suffix(&path, "scen");
                // A dangling link or a file that vanished is skipped like any non-pair.
                if scen.is_file()
                    && let Ok(real) = std::fs::canonicalize(&path)
                    && seen_maps.insert(real)
                {
                    pairs.push((path, scen));
                }
            }
        }
    }
    pairs.sort();
    Ok(pairs)
}

/// `path` with `.suffix` appended to its file name (`a.map` → `a.map.scen`).
///
/// ```
/// use std::path::Path;
/// assert_eq!(pp_graph_search::dynamic::with_suffix(Path::new("d/a.map"), "scen"), Path::new("d/a.map.scen"));
/// ```
#[must_use]
pub fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().map(std::ffi::OsStr::to_os_string).unwrap_or_default();
    name.push(".");
    name.push(suffix);
    path.with_file_name(name)
}

/// Rows 0, `every`, 2 · `every`, ... of a Moving AI scenario file, as problems.
///
/// # Errors
/// [`GridError::BadParameter`] (wrapped) for `every` = 0; the reader's errors naming the
/// file and line.
pub fn scenario_problems(scen: &Path, every: usize) -> Result<Vec<Problem>, DynamicError> {
    row_problems(&movingai::read_scen(scen)?, every)
}

/// Rows 0, `every`, 2 · `every`, ... of scenario rows already read, as problems.
///
/// ```
/// use pp_graph_search::dynamic::row_problems;
/// use pp_grid::{Cell2, movingai};
/// let text = "version 1\n0\tm.map\t4\t4\t0\t0\t3\t0\t3\n0\tm.map\t4\t4\t1\t1\t2\t2\t1.41421356\n";
/// let rows = movingai::parse_scen(text, "m.map.scen").unwrap();
/// assert_eq!(row_problems(&rows, 1).unwrap()[1], (1, Cell2::new(1, 1), Cell2::new(2, 2)));
/// assert_eq!(row_problems(&rows, 2).unwrap().len(), 1);
/// assert!(row_problems(&rows, 0).is_err());
/// ```
///
/// # Errors
/// [`GridError::BadParameter`] (wrapped) for `every` = 0.
pub fn row_problems(rows: &[movingai::ScenRow], every: usize) -> Result<Vec<Problem>, DynamicError> {
    check_every(every)?;
    Ok(rows.iter().enumerate().step_by(every).map(|(i, r)| (i, r.start, r.goal)).collect())
}

fn check_every(every: usize) -> Result<(), DynamicError> {
    if every == 0 {
        return Err(GridError::BadParameter { name: "every", value: 0.0, expected: "an integer >= 1" }.into());
    }
    Ok(())
}

/// Reads a believed map and checks that it has the true map's size.
///
/// # Errors
/// The reader's errors; [`DynamicError::BelievedSizeMismatch`] naming both files.
pub fn read_believed(file: &Path, truth_file: &Path, truth: &Grid2) -> Result<Grid2, DynamicError> {
    let believed = movingai::read_map(file)?;
    if (believed.width(), believed.height()) != (truth.width(), truth.height()) {
        return Err(DynamicError::BelievedSizeMismatch {
            file: file.to_path_buf(),
            believed: (believed.width(), believed.height()),
            truth_file: truth_file.to_path_buf(),
            truth: (truth.width(), truth.height()),
        });
    }
    Ok(believed)
}

/// True obstacles the belief lacks, and believed obstacles the truth lacks (same-size grids).
///
/// ```
/// use pp_grid::Grid2;
/// let truth = Grid2::from_ascii("#.\n..\n").unwrap();
/// let belief = Grid2::from_ascii("..\n.#\n").unwrap();
/// assert_eq!(pp_graph_search::dynamic::differences(&truth, &belief), (1, 1));
/// ```
#[must_use]
pub fn differences(truth: &Grid2, believed: &Grid2) -> (usize, usize) {
    (0..truth.n_cells().min(believed.n_cells())).fold((0, 0), |(missing, extra), i| {
        match (truth.is_blocked_index(i), believed.is_blocked_index(i)) {
            (true, false) => (missing + 1, extra),
            (false, true) => (missing, extra + 1),
            _ => (missing, extra),
        }
    })
}

/// Whether the true map connects `from` to `to` (8-connected, no corner cutting), so a
/// planner that gives up on it is wrong.
///
/// # Errors
/// [`GridError::OutOfBounds`] / [`GridError::Blocked`] (wrapped) for either cell.
pub fn connected(truth: &Grid2, from: Cell2, to: Cell2, state: &mut SearchState) -> Result<bool, DynamicError> {
    truth.check_free("start", i64::from(from.x), i64::from(from.y))?;
    truth.check_free("goal", i64::from(to.x), i64::from(to.y))?;
    let g = GridGraph2::new(truth, Movement2::EIGHT);
    let targets = [to];
    let h = GridHeuristic::new(&g, Octile, &targets);
    let (path, _) = astar(&g, truth.index(from), &truth.index(to), &h, state, &mut NoTrace);
    Ok(path.is_some())
}

/// One problem's outcome for one planner: `(row, start, goal, planner, outcome)`.
pub type WalkRow<'a> = (usize, Cell2, Cell2, Replanner, &'a SimulationOutcome);

/// Simulates every problem with every planner and calls `on_row` after each walk. Returns the
/// per-planner sums (in `planners` order) and the number of walks that did not reach a goal
/// the true map connects to the start.
///
/// # Errors
/// [`DynamicError::Problem`] naming the row, around [`super::simulate`]'s and [`connected`]'s
/// errors; whatever `on_row` returns.
pub fn simulate_problems<E: From<DynamicError>>(
    truth: &Grid2,
    believed: &Grid2,
    problems: &[Problem],
    planners: &[Replanner],
    config: &SimulationConfig,
    state: &mut SearchState,
    mut on_row: impl FnMut(WalkRow<'_>) -> Result<(), E>,
) -> Result<(Vec<ReplanTotals>, usize), E> {
    let mut totals = vec![ReplanTotals::default(); planners.len()];
    let mut failures = 0usize;
    // The grid planners of one walk are renewed for the next (same map and movement).
    let mut kept = WalkPlanners::default();
    for &(id, from, to) in problems {
        let in_problem = |e: DynamicError| DynamicError::Problem { row: id, from, to, source: Box::new(e) };
        let reachable = connected(truth, from, to, state).map_err(in_problem)?;
        for (k, &planner) in planners.iter().enumerate() {
            let o = simulate_reusing(truth, believed, from, to, planner, config, &mut kept).map_err(in_problem)?;
            if reachable && !o.reached {
                failures += 1;
            }
            totals[k].add(&o);
            on_row((id, from, to, planner, &o))?;
        }
    }
    Ok((totals, failures))
}

/// One map's sums in a [`survey`].
#[derive(Debug, Clone, PartialEq)]
pub struct MapSummary {
    /// The map's path relative to its folder.
    pub name: String,
    /// Index of the folder it was found under.
    pub group: usize,
    /// Scenario rows run.
    pub problems: usize,
    /// Per planner, in the order given.
    pub totals: Vec<ReplanTotals>,
    /// Walks that did not reach a reachable goal.
    pub failures: usize,
}

/// Sums of several maps: `(maps, problems, per-planner totals)`.
///
/// ```
/// use pp_graph_search::dynamic::{sum_maps, MapSummary, ReplanTotals};
/// let m = |e| MapSummary { name: "m".into(), group: 0, problems: 2, totals: vec![ReplanTotals { expanded: e, ..Default::default() }], failures: 0 };
/// let (n, problems, totals) = sum_maps([m(3), m(4)].iter(), 1);
/// assert_eq!((n, problems, totals[0].expanded), (2, 4, 7));
/// ```
pub fn sum_maps<'a>(
    maps: impl Iterator<Item = &'a MapSummary>,
    n_planners: usize,
) -> (usize, usize, Vec<ReplanTotals>) {
    let mut totals = vec![ReplanTotals::default(); n_planners];
    let (mut n, mut problems) = (0, 0);
    for m in maps {
        n += 1;
        problems += m.problems;
        for (t, mt) in totals.iter_mut().zip(&m.totals) {
            t.merge(mt);
        }
    }
    (n, problems, totals)
}

/// Runs every map/scenario pair under `dirs` (see [`map_scen_pairs`]): rows 0, `every`, ...
/// of each scenario file, the robot believing `believe(truth)`, every planner. `progress` is
/// called after each map with its index, the number of maps, the summary and the time taken.
///
/// # Errors
/// [`DynamicError::NoMapPairs`] naming a folder without pairs (before anything runs);
/// `every` = 0; [`DynamicError::InMap`] naming the map around any error of loading or
/// walking it; whatever `believe` or `progress` return.
pub fn survey<E: From<DynamicError>>(
    dirs: &[PathBuf],
    every: usize,
    planners: &[Replanner],
    config: &SimulationConfig,
    mut believe: impl FnMut(&Grid2) -> Result<Grid2, DynamicError>,
    mut progress: impl FnMut(usize, usize, &MapSummary, std::time::Duration) -> Result<(), E>,
) -> Result<Vec<MapSummary>, E> {
    check_every(every)?;
    let mut jobs = Vec::new();
    for (group, dir) in dirs.iter().enumerate() {
        let pairs = map_scen_pairs(dir)?;
        if pairs.is_empty() {
            return Err(DynamicError::NoMapPairs { dir: dir.clone() }.into());
        }
        jobs.extend(pairs.into_iter().map(|(m, s)| (group, dir, m, s)));
    }
    let mut state = SearchState::new();
    let mut out = Vec::with_capacity(jobs.len());
    for (i, (group, dir, map, scen)) in jobs.iter().enumerate() {
        let clock = std::time::Instant::now();
        let in_map = |e: DynamicError| DynamicError::InMap { map: map.clone(), source: Box::new(e) };
        let truth = movingai::read_map(map).map_err(|e| in_map(e.into()))?;
        let problems = scenario_problems(scen, every).map_err(in_map)?;
        let believed = believe(&truth).map_err(in_map)?;
        let name = map.strip_prefix(dir).unwrap_or(map).to_string_lossy().into_owned();
        let (totals, failures) = simulate_problems(&truth, &believed, &problems, planners, config, &mut state, |_| {
            Ok::<(), DynamicError>(())
        })
        .map_err(in_map)?;
        let summary = MapSummary { name, group: *group, problems: problems.len(), totals, failures };
        progress(i, jobs.len(), &summary, clock.elapsed())?;
        out.push(summary);
    }
    Ok(out)
}
