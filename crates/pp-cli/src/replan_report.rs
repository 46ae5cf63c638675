//! The report of `cargo xtask replan`: the pictures of a replanning walk (an animated GIF of
//! what the robot believed and planned at each step, an SVG of the final walk), the ratios
//! its summary rows print against the peers of the same run, and its JSON lines
//! ([`WalkRow`], [`SummaryRow`]). The walks themselves are
//! `pp_graph_search::dynamic::simulate`; `cargo xtask chase` draws with the same helpers
//! ([`grid_scene`], [`cell_centre`], [`frame_picks`]).

use std::path::Path;

use pp_facade::grid::{Cell2, Grid2};
use pp_facade::search::dynamic::{CellChange, ReplanTotals, Replanner, SimulationOutcome, WalkRecord, with_suffix};
use pp_viz::{GifOptions, GridScene, Overlay, Scene, SvgOptions, TrajectoryStep};

/// The picture of a grid: its blocked cells.
///
/// ```
/// use pp_facade::grid::Grid2;
/// let grid = Grid2::from_ascii("..#\n...\n").unwrap();
/// let scene = pp_cli::replan_report::grid_scene(&grid).unwrap();
/// assert_eq!((scene.width, scene.height), (3, 2));
/// assert_eq!(scene.blocked, [false, false, true, false, false, false]);
/// ```
///
/// # Errors
/// A grid pp-viz cannot draw (none that [`Grid2`] can build today).
pub fn grid_scene(grid: &Grid2) -> anyhow::Result<GridScene> {
    let blocked = (0..grid.n_cells()).map(|i| grid.is_blocked_index(i)).collect();
    Ok(GridScene::new(grid.width(), grid.height(), blocked)?)
}

/// The centre of a cell in picture coordinates (one unit per cell).
///
/// ```
/// use pp_facade::grid::Cell2;
/// assert_eq!(pp_cli::replan_report::cell_centre(Cell2::new(2, 0)), (2.5, 0.5));
/// ```
#[must_use]
pub fn cell_centre(c: Cell2) -> (f64, f64) {
    (f64::from(c.x) + 0.5, f64::from(c.y) + 0.5)
}

/// The steps `pp_viz::trajectory_frames` draws out of `n` when it may draw `frames`: evenly
/// spread, first and last included (its documented subsampling). Only those steps need
/// their known cells, which keeps long walks on big maps small in memory.
///
/// ```
/// use pp_cli::replan_report::frame_picks;
/// assert_eq!(frame_picks(5, 3), [0, 2, 4]);
/// assert_eq!(frame_picks(2, 60), [0, 1]);
/// assert_eq!(frame_picks(7, 1), [6]);
/// assert!(frame_picks(0, 60).is_empty());
/// ```
#[must_use]
pub fn frame_picks(n: usize, frames: usize) -> Vec<usize> {
    let k = n.min(frames);
    if k <= 1 { n.checked_sub(1).into_iter().collect() } else { (0..k).map(|i| i * (n - 1) / (k - 1)).collect() }
}

/// The animation frames of a recorded walk: frame 0 after the first sensing and plan, then one
/// per step (subsampled by pp-viz to `opts.frames`), each with the obstacles the robot
/// believes at that moment drawn as walls over the true map whose other walls are hidden.
/// Only the steps of [`frame_picks`] carry their known cells and plan.
///
/// ```
/// use pp_cli::replan_report::walk_steps;
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::{Replanner, SimulationConfig, simulate};
/// // A wall the robot does not know of, with a gap at the bottom.
/// let truth = Grid2::from_ascii("...#...\n...#...\n.......\n").unwrap();
/// let believed = Grid2::new(7, 3).unwrap();
/// let config = SimulationConfig { sensor_radius: 1.5, record: true, ..SimulationConfig::default() };
/// let walk = simulate(&truth, &believed, Cell2::new(0, 0), Cell2::new(6, 0), Replanner::DStarLite, &config).unwrap();
/// let record = walk.record.unwrap();
/// let steps = walk_steps(&believed, &record, &pp_viz::GifOptions::default());
/// assert_eq!(steps.len(), walk.steps + 1);
/// assert_eq!(steps.last().unwrap().robot, (6.5, 0.5));
/// // At the end the robot knows both wall cells (indices 3 and 10).
/// assert_eq!(steps.last().unwrap().known_cells, [3, 10]);
/// ```
#[must_use]
pub fn walk_steps(believed: &Grid2, record: &WalkRecord, opts: &GifOptions) -> Vec<TrajectoryStep> {
    let n = record.steps.len() + 1;
    let picks = frame_picks(n, opts.frames as usize);
    let mut belief = believed.clone();
    // As the simulation: the robot knows its start and goal cells are free.
    belief.set_blocked(record.start, false);
    if let Some(&goal) = record.initial_plan.last() {
        belief.set_blocked(goal, false);
    }
    let apply = |belief: &mut Grid2, changes: &[(Cell2, CellChange)]| {
        for &(c, ch) in changes {
            match ch {
                CellChange::Block => belief.set_blocked(c, true),
                CellChange::Free => belief.set_blocked(c, false),
                CellChange::Cost(_) => {}
            }
        }
    };
    apply(&mut belief, &record.initial_discovered);
    let mut next_pick = picks.iter().peekable();
    let mut steps = Vec::with_capacity(n);
    for i in 0..n {
        let position = if i == 0 {
            record.start
        } else {
            let s = &record.steps[i - 1];
            apply(&mut belief, &s.discovered);
            s.position
        };
        let mut step = TrajectoryStep { robot: cell_centre(position), ..TrajectoryStep::default() };
        if next_pick.peek() == Some(&&i) {
            next_pick.next();
            step.known_cells =
                (0..belief.n_cells()).filter(|&j| belief.is_blocked_index(j)).map(|j| j as u32).collect();
            step.plan = record.plan_at(i).iter().map(|&c| cell_centre(c)).collect();
        }
        steps.push(step);
    }
    steps
}

/// Writes `<base>.gif` (the walk animated: robot, known walls, hidden walls greyed, current
/// plan) and `<base>.svg` (the true map `scene` with the walked trajectory and the last plan).
///
/// ```
/// use pp_cli::replan_report::{grid_scene, write_walk_images};
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::{Replanner, SimulationConfig, simulate};
/// let truth = Grid2::from_ascii("...#...\n...#...\n.......\n").unwrap();
/// let believed = Grid2::new(7, 3).unwrap();
/// let config = SimulationConfig { sensor_radius: 1.5, record: true, ..SimulationConfig::default() };
/// let (start, goal) = (Cell2::new(0, 0), Cell2::new(6, 0));
/// let walk = simulate(&truth, &believed, start, goal, Replanner::DStarLite, &config).unwrap();
/// let dir = std::env::temp_dir().join(format!("pp-walk-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let scene = grid_scene(&truth).unwrap();
/// write_walk_images(&dir.join("room_0_dstar-lite"), &scene, &believed, &walk.record.unwrap(), goal, "room").unwrap();
/// assert!(std::fs::read(dir.join("room_0_dstar-lite.gif")).unwrap().starts_with(b"GIF89a"));
/// assert!(std::fs::read_to_string(dir.join("room_0_dstar-lite.svg")).unwrap().contains("<svg"));
/// ```
///
/// # Errors
/// An unwritable file, or a scene pp-viz refuses.
pub fn write_walk_images(
    base: &Path,
    scene: &GridScene,
    believed: &Grid2,
    record: &WalkRecord,
    goal: Cell2,
    title: &str,
) -> anyhow::Result<()> {
    let opts = GifOptions { hide_walls: true, titles: vec![title.to_string()], ..GifOptions::default() };
    let steps = walk_steps(believed, record, &opts);
    let scene_any = Scene::Grid(scene.clone());
    let frames = pp_viz::trajectory_frames(&scene_any, &steps, Some(cell_centre(goal)), &opts)?;
    let bytes = pp_viz::encode_gif(&scene_any, &frames, &opts)?;
    pp_viz::save_bytes(&with_suffix(base, "gif"), &bytes)?;
    let walked: Vec<(f64, f64)> =
        std::iter::once(record.start).chain(record.steps.iter().map(|s| s.position)).map(cell_centre).collect();
    let overlay = Overlay {
        title: title.to_string(),
        path: record.plan_at(record.steps.len()).iter().map(|&c| cell_centre(c)).collect(),
        start: Some(cell_centre(record.start)),
        goal: Some(cell_centre(goal)),
        trajectory: walked,
        ..Overlay::default()
    };
    pp_viz::write_svg(&with_suffix(base, "svg"), &scene_any, &overlay, &SvgOptions::default())?;
    Ok(())
}

/// `a / b`, a `b` below 1 counted as 1 (so a planner that expanded or spent nothing does not
/// divide by zero).
///
/// ```
/// assert_eq!(pp_cli::replan_report::ratio(10.0, 4.0), 2.5);
/// assert_eq!(pp_cli::replan_report::ratio(10.0, 0.0), 10.0);
/// ```
#[must_use]
pub fn ratio(a: f64, b: f64) -> f64 {
    a / b.max(1.0)
}

/// The ratios of one planner's summary row against the peers that ran in the same run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerRatios {
    /// Expanded by A* from scratch at this planner's plan points of the same walks / expanded
    /// by this planner ([`ReplanTotals::same_walk_ratio`]).
    pub same_walk: f64,
    /// astar-replan's own walks' expansions / this planner's; `None` when astar-replan did
    /// not run or this is it.
    pub independent: Option<f64>,
    /// This planner's planning time / grid-astar-replan's, when that ran.
    pub time_vs_grid_astar: Option<f64>,
    /// The same, both without the time spent building prepared maps.
    pub time_vs_grid_astar_search: Option<f64>,
    /// This planner's planning time / dstar-lite's, when that ran.
    pub time_vs_dstar_lite: Option<f64>,
}

impl PeerRatios {
    /// The ratios of `planners[k]`, whose sums are `totals[k]` (`totals` in the order of
    /// `planners`).
    ///
    /// ```
    /// use pp_cli::replan_report::PeerRatios;
    /// use pp_facade::search::dynamic::{ReplanTotals, Replanner};
    /// let planners = [Replanner::AstarReplan, Replanner::DStarLite];
    /// let astar = ReplanTotals { expanded: 600, planning_us: 900, ..ReplanTotals::default() };
    /// let lite = ReplanTotals { expanded: 100, baseline: 500, planning_us: 300, ..ReplanTotals::default() };
    /// let r = PeerRatios::of(&planners, &[astar, lite], 1);
    /// assert_eq!((r.same_walk, r.independent), (5.0, Some(6.0)));
    /// assert_eq!((r.time_vs_dstar_lite, r.time_vs_grid_astar), (Some(1.0), None));
    /// assert_eq!(PeerRatios::of(&planners, &[astar, lite], 0).independent, None);
    /// ```
    ///
    /// # Panics
    /// When `k` or a peer's position is outside `totals`.
    #[must_use]
    pub fn of(planners: &[Replanner], totals: &[ReplanTotals], k: usize) -> PeerRatios {
        let t = &totals[k];
        let position = |p: Replanner| planners.iter().position(|&q| q == p);
        let time =
            |p: Replanner, f: fn(&ReplanTotals) -> u64| position(p).map(|a| ratio(f(t) as f64, f(&totals[a]) as f64));
        let independent = match position(Replanner::AstarReplan) {
            Some(a) if a != k => Some(ratio(totals[a].expanded as f64, t.expanded as f64)),
            _ => None,
        };
        PeerRatios {
            same_walk: t.same_walk_ratio(),
            independent,
            time_vs_grid_astar: time(Replanner::GridAstarReplan, |t| t.planning_us),
            time_vs_grid_astar_search: time(Replanner::GridAstarReplan, ReplanTotals::search_us),
            time_vs_dstar_lite: time(Replanner::DStarLite, |t| t.planning_us),
        }
    }
}

/// The run's settings that every JSON line of `replan` repeats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Fraction of the true obstacles hidden from the believed map.
    pub unknown: f64,
    /// Sensor radius, cells.
    pub sensor_radius: f64,
    /// Seed of the stream that hid the obstacles.
    pub seed: u64,
    /// Scenario rows 0, K, 2K, ... were run (K = `every`).
    pub every: usize,
}

/// One JSON line of `replan`: one walk of one planner.
///
/// ```
/// use pp_cli::replan_report::{RunSettings, WalkRow};
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::{Replanner, SimulationConfig, simulate};
/// let truth = Grid2::from_ascii("...#...\n...#...\n.......\n").unwrap();
/// let believed = Grid2::new(7, 3).unwrap();
/// let config = SimulationConfig { sensor_radius: 1.5, ..SimulationConfig::default() };
/// let (from, to) = (Cell2::new(0, 0), Cell2::new(6, 0));
/// let walk = simulate(&truth, &believed, from, to, Replanner::DStarLite, &config).unwrap();
/// let settings = RunSettings { unknown: 1.0, sensor_radius: 1.5, seed: 1, every: 1 };
/// let row = WalkRow::new("room.map", 0, from, to, &settings, Replanner::DStarLite, &walk);
/// let json = serde_json::to_string(&row).unwrap();
/// assert!(json.starts_with(r#"{"map":"room.map","id":0,"from":[0,0],"to":[6,0],"unknown":1.0,"#), "{json}");
/// assert!(json.contains(r#""algorithm":"dstar-lite","reached":true"#), "{json}");
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WalkRow<'a> {
    /// The true map's file name.
    pub map: &'a str,
    /// The problem's scenario row (0 for `--from/--to`).
    pub id: usize,
    /// Start cell `[x, y]`.
    pub from: [u32; 2],
    /// Goal cell `[x, y]`.
    pub to: [u32; 2],
    /// [`RunSettings::unknown`].
    pub unknown: f64,
    /// [`RunSettings::sensor_radius`].
    pub sensor_radius: f64,
    /// [`RunSettings::seed`].
    pub seed: u64,
    /// The planner's name.
    pub algorithm: &'static str,
    /// Whether the robot reached the goal.
    pub reached: bool,
    /// Steps walked.
    pub steps: usize,
    /// Cost of the walk, cells.
    pub cost_walked: f64,
    /// Searches after the first plan.
    pub replans: usize,
    /// Nodes expanded over every plan and replan.
    pub expanded_total: usize,
    /// Planning time, microseconds.
    pub planning_us: u64,
    /// What a fresh A* expands at the same plan and replan points of this same walk.
    pub astar_same_walk_expanded: Option<usize>,
}

impl<'a> WalkRow<'a> {
    /// The line of `planner`'s walk `o` from `from` to `to` on `map`.
    #[must_use]
    pub fn new(
        map: &'a str,
        id: usize,
        from: Cell2,
        to: Cell2,
        settings: &RunSettings,
        planner: Replanner,
        o: &SimulationOutcome,
    ) -> WalkRow<'a> {
        WalkRow {
            map,
            id,
            from: [from.x, from.y],
            to: [to.x, to.y],
            unknown: settings.unknown,
            sensor_radius: settings.sensor_radius,
            seed: settings.seed,
            algorithm: planner.name(),
            reached: o.reached,
            steps: o.steps,
            cost_walked: o.cost_walked,
            replans: o.replans,
            expanded_total: o.expanded_total,
            planning_us: o.planning_us,
            astar_same_walk_expanded: o.baseline_expanded,
        }
    }
}

/// One JSON summary line of `replan`: one planner's sums over a map, a folder or all.
///
/// ```
/// use pp_cli::replan_report::{PeerRatios, RunSettings, SummaryRow};
/// use pp_facade::search::dynamic::{ReplanTotals, Replanner};
/// let totals = [ReplanTotals { runs: 2, reached: 2, expanded: 40, baseline: 200, ..ReplanTotals::default() }];
/// let ratios = PeerRatios::of(&[Replanner::DStarLite], &totals, 0);
/// let settings = RunSettings { unknown: 0.3, sensor_radius: 5.0, seed: 1, every: 10 };
/// let row = SummaryRow::new("map", "room.map", 1, 2, &settings, Replanner::DStarLite, &totals[0], &ratios);
/// let json = serde_json::to_string(&row).unwrap();
/// assert!(json.starts_with(r#"{"summary":"map","name":"room.map","maps":1,"problems":2,"#), "{json}");
/// assert!(json.contains(r#""same_walk_ratio":5.0,"independent_ratio":null"#), "{json}");
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SummaryRow<'a> {
    /// `total` (one map), `map`, `folder` or `grand_total`.
    pub summary: &'static str,
    /// The map, the folder or `GRAND TOTAL`.
    pub name: &'a str,
    /// Maps summed.
    pub maps: usize,
    /// Problems summed.
    pub problems: usize,
    /// [`RunSettings::unknown`].
    pub unknown: f64,
    /// [`RunSettings::sensor_radius`].
    pub sensor_radius: f64,
    /// [`RunSettings::seed`].
    pub seed: u64,
    /// [`RunSettings::every`].
    pub every: usize,
    /// The planner's name.
    pub algorithm: &'static str,
    /// Walks that reached the goal.
    pub reached: usize,
    /// Walks.
    pub runs: usize,
    /// Steps walked.
    pub steps: usize,
    /// Searches after the first plans.
    pub replans: usize,
    /// Nodes expanded.
    pub expanded_total: usize,
    /// Planning time, microseconds.
    pub planning_us: u64,
    /// What A* from scratch expands at this planner's plan points of the same walks.
    pub astar_same_walk_expanded: usize,
    /// [`PeerRatios::same_walk`].
    pub same_walk_ratio: f64,
    /// [`PeerRatios::independent`].
    pub independent_ratio: Option<f64>,
    /// [`PeerRatios::time_vs_grid_astar`].
    pub time_vs_grid_astar: Option<f64>,
    /// [`PeerRatios::time_vs_grid_astar_search`].
    pub time_vs_grid_astar_search: Option<f64>,
    /// [`PeerRatios::time_vs_dstar_lite`].
    pub time_vs_dstar_lite: Option<f64>,
    /// The part of `planning_us` spent building prepared maps.
    pub map_build_us: u64,
}

impl<'a> SummaryRow<'a> {
    /// The line of `planner`'s sums `t` (with their ratios `r`) under `name`.
    #[must_use]
    #[allow(clippy::too_many_arguments, reason = "one value per column group of the line")]
    pub fn new(
        summary: &'static str,
        name: &'a str,
        maps: usize,
        problems: usize,
        settings: &RunSettings,
        planner: Replanner,
        t: &ReplanTotals,
        r: &PeerRatios,
    ) -> SummaryRow<'a> {
        SummaryRow {
            summary,
            name,
            maps,
            problems,
            unknown: settings.unknown,
            sensor_radius: settings.sensor_radius,
            seed: settings.seed,
            every: settings.every,
            algorithm: planner.name(),
            reached: t.reached,
            runs: t.runs,
            steps: t.steps,
            replans: t.replans,
            expanded_total: t.expanded,
            planning_us: t.planning_us,
            astar_same_walk_expanded: t.baseline,
            same_walk_ratio: r.same_walk,
            independent_ratio: r.independent,
            time_vs_grid_astar: r.time_vs_grid_astar,
            time_vs_grid_astar_search: r.time_vs_grid_astar_search,
            time_vs_dstar_lite: r.time_vs_dstar_lite,
            map_build_us: t.map_build_us,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pp_facade::search::dynamic::{SimulationConfig, simulate};
    use pp_viz::Ink;

    /// A 20x10 room split by a wall at x = 10 with a gap in the bottom row.
    const ROOM: &str = "\
..........#.........
..........#.........
..........#.........
..........#.........
..........#.........
..........#.........
..........#.........
..........#.........
..........#.........
....................
";

    #[test]
    fn known_cells_of_the_last_frame_are_the_walls_within_the_sensor_radius_of_the_walk() {
        let truth = Grid2::from_ascii(ROOM).unwrap();
        let empty = Grid2::new(20, 10).unwrap();
        let config = SimulationConfig { sensor_radius: 2.0, record: true, ..SimulationConfig::default() };
        let o = simulate(&truth, &empty, Cell2::new(2, 5), Cell2::new(17, 5), Replanner::AstarReplan, &config).unwrap();
        let record = o.record.unwrap();
        let opts = GifOptions::default();
        let steps = walk_steps(&empty, &record, &opts);
        assert_eq!(steps.len(), o.steps + 1);
        // Oracle: every true wall within 2 cells of a visited cell, found by brute force.
        let visited: Vec<Cell2> =
            std::iter::once(record.start).chain(record.steps.iter().map(|s| s.position)).collect();
        let mut seen: Vec<u32> = (0..truth.n_cells())
            .filter(|&i| {
                let c = truth.cell(i);
                truth.is_blocked_index(i)
                    && visited.iter().any(|v| {
                        let (dx, dy) = (f64::from(v.x) - f64::from(c.x), f64::from(v.y) - f64::from(c.y));
                        dx * dx + dy * dy <= 4.0
                    })
            })
            .map(|i| i as u32)
            .collect();
        seen.sort_unstable();
        let last = steps.last().unwrap();
        assert!(!seen.is_empty());
        assert_eq!(last.known_cells, seen);
        assert!(steps[0].known_cells.is_empty());
        assert_eq!(last.robot, (17.5, 5.5));
    }

    #[test]
    fn frame_picks_are_the_steps_pp_viz_draws() {
        let scene = Scene::Grid(GridScene::new(200, 1, vec![false; 200]).unwrap());
        for (n, frames) in [(150usize, 60u32), (10, 60), (60, 60), (61, 60), (1, 60), (7, 1)] {
            let steps: Vec<TrajectoryStep> =
                (0..n).map(|x| TrajectoryStep { robot: (x as f64 + 0.5, 0.5), ..TrajectoryStep::default() }).collect();
            let opts = GifOptions { frames, ..GifOptions::default() };
            let drawn = pp_viz::trajectory_frames(&scene, &steps, None, &opts).unwrap();
            let picks = frame_picks(n, frames as usize);
            assert_eq!(drawn.len(), picks.len(), "n {n}");
            for (frame, &i) in drawn.iter().zip(&picks) {
                let robot = frame.ops.iter().find_map(|op| match op {
                    pp_viz::DrawOp::Disc { centre, ink: Ink::Robot, .. } => Some(*centre),
                    _ => None,
                });
                assert_eq!(robot, Some(steps[i].robot), "n {n} frame of step {i}");
            }
        }
    }
}
