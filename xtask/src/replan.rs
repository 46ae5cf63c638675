//! `cargo xtask replan MAP --from X,Y --to X,Y`: a robot with a partly unknown map walks to
//! its goal, senses the true cells around it and replans; D*, D* Lite, LPA* (restarted at
//! the robot) and repeated A* compared on the same map and start/goal.
//!
//! The simulation itself lives in `pp_graph_search::dynamic::simulate`; this module parses
//! flags, builds the believed map (a seeded ChaCha8 stream hides obstacles, or `--believed`
//! reads a second map), prints, and draws per planner an animated GIF of the walk and an SVG
//! of the final walk under `--out` (pp-viz).

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context as _, bail};
use pp_facade::grid::{Cell2, Grid2, Movement2, movingai};
use pp_facade::search::dynamic::{
    CellChange, ReplanPolicy, Replanner, SimulationConfig, SimulationOutcome, WalkRecord, hide_obstacles, simulate,
};
use pp_facade::search::{GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, astar};
use pp_viz::{GifOptions, GridScene, Overlay, Scene, SvgOptions, TrajectoryStep};
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

/// Options of `replan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The true map (Moving AI `.map`).
    pub map: PathBuf,
    /// Start cell `X,Y` (column, row). Required unless `--scen` is given.
    #[arg(long, value_parser = parse_cell)]
    pub from: Option<Cell2>,
    /// Goal cell `X,Y`. Required unless `--scen` is given.
    #[arg(long, value_parser = parse_cell)]
    pub to: Option<Cell2>,
    /// Run the start/goal pairs of this Moving AI scenario file instead of `--from/--to`.
    #[arg(long)]
    pub scen: Option<PathBuf>,
    /// With `--scen`: run rows 0, K, 2K, ...
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Fraction of the true obstacles missing from the robot's map, 0..=1 (ignored with
    /// `--believed`).
    #[arg(long, default_value_t = 0.3)]
    pub unknown: f64,
    /// The robot's believed map: a second Moving AI `.map` of the same size as MAP, instead
    /// of hiding `--unknown` of the true obstacles.
    #[arg(long, value_name = "MAP")]
    pub believed: Option<PathBuf>,
    /// Sensor radius in cells (Euclidean).
    #[arg(long, default_value_t = 5.0)]
    pub sensor_radius: f64,
    /// Seed of the ChaCha8 stream that picks the missing obstacles.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Planners (repeatable): dstar, dstar-lite, lpa-star, astar-replan. Default: all.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// When to replan: `path` (only when what was sensed can change the plan) or `any`
    /// (after every step that corrected a cell).
    #[arg(long, value_enum, default_value_t = Policy::Path)]
    pub replan_on: Policy,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Folder for the pictures: per problem and planner `<map>_<id>_<planner>.gif` (the walk,
    /// animated) and `.svg` (the final walk). With `--scen` that is two files per row run and
    /// planner: use `--every` or `--no-images` for big runs.
    #[arg(long, value_name = "DIR", default_value = "target/replan")]
    pub out: PathBuf,
    /// Write no pictures.
    #[arg(long)]
    pub no_images: bool,
}

/// The believed map given with `--believed` does not fit the true map.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BelievedMapError {
    /// The two maps differ in size.
    SizeMismatch {
        /// The believed map's file.
        file: PathBuf,
        /// Its `(width, height)`.
        believed: (u32, u32),
        /// The true map's file.
        truth_file: PathBuf,
        /// Its `(width, height)`.
        truth: (u32, u32),
    },
}

impl std::fmt::Display for BelievedMapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BelievedMapError::SizeMismatch { file, believed, truth_file, truth } => write!(
                f,
                "believed map {}: {}x{} cells, but the true map {} has {}x{}",
                file.display(),
                believed.0,
                believed.1,
                truth_file.display(),
                truth.0,
                truth.1
            ),
        }
    }
}

impl std::error::Error for BelievedMapError {}

/// Replanning policies of `replan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Policy {
    /// Replan only when the corrections can change the plan.
    Path,
    /// Replan after every step that corrected any cell.
    Any,
}

/// Output formats of `replan`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A human table, one line per problem and planner, then totals and the expansion ratio.
    Table,
    /// One JSON object per problem and planner.
    Jsonl,
}

/// Parses a cell `X,Y` (column, row).
pub(crate) fn parse_cell(text: &str) -> Result<Cell2, String> {
    let (x, y) = text.split_once(',').ok_or_else(|| format!("`{text}`: expected X,Y"))?;
    let p = |v: &str| v.trim().parse::<u32>().map_err(|e| format!("`{text}`: {e}"));
    Ok(Cell2::new(p(x)?, p(y)?))
}

#[derive(serde::Serialize)]
struct JsonRow<'a> {
    map: &'a str,
    id: usize,
    from: [u32; 2],
    to: [u32; 2],
    unknown: f64,
    sensor_radius: f64,
    seed: u64,
    algorithm: &'static str,
    reached: bool,
    steps: usize,
    cost_walked: f64,
    replans: usize,
    expanded_total: usize,
    planning_us: u64,
    /// What a fresh A* expands at the same plan and replan points of this same walk.
    astar_same_walk_expanded: Option<usize>,
}

#[derive(Default, Clone, Copy)]
struct Totals {
    runs: usize,
    reached: usize,
    steps: usize,
    replans: usize,
    expanded: usize,
    planning_us: u64,
    baseline: usize,
}

/// Runs `replan`. Exit status 1 when a planner fails to reach a goal that the true map
/// connects to the start.
///
/// # Errors
/// Bad input: unreadable or malformed files, cells outside the map or blocked, unknown
/// planner names, a fraction outside 0..=1.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let planners = if args.algorithms.is_empty() {
        Replanner::ALL.to_vec()
    } else {
        args.algorithms.iter().map(|n| Replanner::from_name(n)).collect::<Result<Vec<_>, _>>()?
    };
    let truth = movingai::read_map(&args.map)?;
    let problems: Vec<(usize, Cell2, Cell2)> = match (&args.scen, args.from, args.to) {
        (Some(scen), _, _) => movingai::read_scen(scen)?
            .iter()
            .enumerate()
            .step_by(args.every.max(1))
            .map(|(i, r)| (i, r.start, r.goal))
            .collect(),
        (None, Some(from), Some(to)) => vec![(0, from, to)],
        _ => bail!("give --from X,Y and --to X,Y, or --scen FILE"),
    };
    let believed = match &args.believed {
        Some(file) => read_believed(file, &args.map, &truth)?,
        None => {
            let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
            hide_obstacles(&truth, args.unknown, &mut || rng.next_u64())?
        }
    };
    let map_name = args.map.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let policy = match args.replan_on {
        Policy::Path => ReplanPolicy::PathChanged,
        Policy::Any => ReplanPolicy::AnyChange,
    };
    let config = SimulationConfig {
        sensor_radius: args.sensor_radius,
        policy,
        record: !args.no_images,
        same_walk_baseline: true,
        ..SimulationConfig::default()
    };
    let scene = if args.no_images {
        None
    } else {
        std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
        Some(grid_scene(&truth)?)
    };
    let stem = args.map.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut written = 0usize;

    let mut out = std::io::stdout().lock();
    if args.format == Format::Table {
        let (missing, extra) = differences(&truth, &believed);
        let source = match &args.believed {
            Some(file) => format!("believed map {}", file.display()),
            None => format!("seed {}", args.seed),
        };
        writeln!(
            out,
            "map {map_name}: {missing} of {} obstacles unknown, {extra} believed obstacles not there ({source}), \
             sensor radius {}, replan on {:?}",
            truth.n_blocked(),
            args.sensor_radius,
            args.replan_on
        )?;
        writeln!(
            out,
            "{:>5} {:<13} {:>7} {:>6} {:>11} {:>7} {:>14} {:>12}",
            "id", "algorithm", "reached", "steps", "cost_walked", "replans", "expanded_total", "planning_us"
        )?;
    }
    let mut totals = vec![Totals::default(); planners.len()];
    let mut failures = 0usize;
    let mut state = SearchState::new();
    for &(id, from, to) in &problems {
        let reachable =
            connected(&truth, from, to, &mut state).with_context(|| format!("problem {id}: {from} -> {to}"))?;
        for (k, &planner) in planners.iter().enumerate() {
            let o = simulate(&truth, &believed, from, to, planner, &config)
                .with_context(|| format!("problem {id}: {from} -> {to}"))?;
            if reachable && !o.reached {
                failures += 1;
            }
            add(&mut totals[k], &o);
            if let (Some(scene), Some(record)) = (&scene, &o.record) {
                let base = args.out.join(format!("{stem}_{id}_{}", planner.name()));
                write_walk_images(
                    &base,
                    scene,
                    &believed,
                    record,
                    to,
                    &format!("{map_name} #{id} {}", planner.name()),
                )?;
                written += 2;
            }
            match args.format {
                Format::Table => writeln!(
                    out,
                    "{:>5} {:<13} {:>7} {:>6} {:>11.3} {:>7} {:>14} {:>12}",
                    id,
                    planner.name(),
                    o.reached,
                    o.steps,
                    o.cost_walked,
                    o.replans,
                    o.expanded_total,
                    o.planning_us
                )?,
                Format::Jsonl => {
                    let row = JsonRow {
                        map: &map_name,
                        id,
                        from: [from.x, from.y],
                        to: [to.x, to.y],
                        unknown: args.unknown,
                        sensor_radius: args.sensor_radius,
                        seed: args.seed,
                        algorithm: planner.name(),
                        reached: o.reached,
                        steps: o.steps,
                        cost_walked: o.cost_walked,
                        replans: o.replans,
                        expanded_total: o.expanded_total,
                        planning_us: o.planning_us,
                        astar_same_walk_expanded: o.baseline_expanded,
                    };
                    writeln!(out, "{}", serde_json::to_string(&row)?)?;
                }
            }
        }
    }
    if args.format == Format::Table {
        writeln!(out, "totals over {} problem(s):", problems.len())?;
        for (k, &planner) in planners.iter().enumerate() {
            let t = totals[k];
            writeln!(
                out,
                "      {:<13} reached {:>4}/{:<4} steps {:>8} replans {:>7} expanded_total {:>12} planning_us {:>10}",
                planner.name(),
                t.reached,
                t.runs,
                t.steps,
                t.replans,
                t.expanded,
                t.planning_us
            )?;
        }
        let find = |p: Replanner| planners.iter().position(|&q| q == p).map(|k| totals[k]);
        if let (Some(a), Some(base)) = (find(Replanner::AstarReplan), find(Replanner::DStarLite)) {
            writeln!(
                out,
                "expanded_total astar-replan / dstar-lite = {:.2} (issue target: >= 5)",
                a.expanded as f64 / base.expanded.max(1) as f64
            )?;
        }
        for p in [Replanner::DStarLite, Replanner::DStar, Replanner::LpaStar] {
            if let Some(t) = find(p) {
                writeln!(
                    out,
                    "same walks: A* from scratch at {}'s replan points / {} = {:.2}",
                    p.name(),
                    p.name(),
                    t.baseline as f64 / t.expanded.max(1) as f64
                )?;
            }
        }
        if let (Some(a), Some(base)) = (find(Replanner::AstarReplan), find(Replanner::DStar)) {
            writeln!(
                out,
                "expanded_total astar-replan / dstar = {:.2}",
                a.expanded as f64 / base.expanded.max(1) as f64
            )?;
        }
    }
    if 0 < written {
        eprintln!("wrote {written} picture(s) under {}", args.out.display());
    }
    if 0 < failures {
        eprintln!("{failures} run(s) did not reach a goal that the true map connects to the start");
        return Ok(std::process::ExitCode::from(1));
    }
    Ok(std::process::ExitCode::SUCCESS)
}

fn add(t: &mut Totals, o: &SimulationOutcome) {
    t.runs += 1;
    t.reached += usize::from(o.reached);
    t.steps += o.steps;
    t.replans += o.replans;
    t.expanded += o.expanded_total;
    t.planning_us += o.planning_us;
    t.baseline += o.baseline_expanded.unwrap_or(0);
}

/// Whether the true map connects `from` to `to` (so a planner that gives up is wrong).
fn connected(truth: &Grid2, from: Cell2, to: Cell2, state: &mut SearchState) -> anyhow::Result<bool> {
    truth.check_free("start", i64::from(from.x), i64::from(from.y))?;
    truth.check_free("goal", i64::from(to.x), i64::from(to.y))?;
    let g = GridGraph2::new(truth, Movement2::EIGHT);
    let targets = [to];
    let h = GridHeuristic::new(&g, Octile, &targets);
    let (path, _) = astar(&g, truth.index(from), &truth.index(to), &h, state, &mut NoTrace);
    Ok(path.is_some())
}

/// Reads the `--believed` map and checks that it has the true map's size.
fn read_believed(file: &Path, truth_file: &Path, truth: &Grid2) -> anyhow::Result<Grid2> {
    let believed = movingai::read_map(file)?;
    if (believed.width(), believed.height()) != (truth.width(), truth.height()) {
        return Err(BelievedMapError::SizeMismatch {
            file: file.to_path_buf(),
            believed: (believed.width(), believed.height()),
            truth_file: truth_file.to_path_buf(),
            truth: (truth.width(), truth.height()),
        }
        .into());
    }
    Ok(believed)
}

/// True obstacles the belief lacks, and believed obstacles the truth lacks.
fn differences(truth: &Grid2, believed: &Grid2) -> (usize, usize) {
    (0..truth.n_cells()).fold((0, 0), |(missing, extra), i| {
        match (truth.is_blocked_index(i), believed.is_blocked_index(i)) {
            (true, false) => (missing + 1, extra),
            (false, true) => (missing, extra + 1),
            _ => (missing, extra),
        }
    })
}

/// The picture of a grid: its blocked cells.
pub(crate) fn grid_scene(grid: &Grid2) -> anyhow::Result<GridScene> {
    let blocked = (0..grid.n_cells()).map(|i| grid.is_blocked_index(i)).collect();
    Ok(GridScene::new(grid.width(), grid.height(), blocked)?)
}

/// The centre of a cell in picture coordinates.
pub(crate) fn centre(c: Cell2) -> (f64, f64) {
    (f64::from(c.x) + 0.5, f64::from(c.y) + 0.5)
}

/// The steps `pp_viz::trajectory_frames` draws out of `n` when it may draw `frames`: evenly
/// spread, first and last included (its documented subsampling). Only those steps need
/// their known cells, which keeps long walks on big maps small in memory.
pub(crate) fn frame_picks(n: usize, frames: usize) -> Vec<usize> {
    let k = n.min(frames);
    if k <= 1 { n.checked_sub(1).into_iter().collect() } else { (0..k).map(|i| i * (n - 1) / (k - 1)).collect() }
}

/// The animation frames of a recorded walk: frame 0 after the first sensing and plan, then one
/// per step (subsampled by pp-viz to `opts.frames`), each with the obstacles the robot
/// believes at that moment drawn as walls over the true map whose other walls are hidden.
pub(crate) fn walk_steps(believed: &Grid2, record: &WalkRecord, opts: &GifOptions) -> Vec<TrajectoryStep> {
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
        let mut step = TrajectoryStep { robot: centre(position), ..TrajectoryStep::default() };
        if next_pick.peek() == Some(&&i) {
            next_pick.next();
            step.known_cells =
                (0..belief.n_cells()).filter(|&j| belief.is_blocked_index(j)).map(|j| j as u32).collect();
            step.plan = record.plan_at(i).iter().map(|&c| centre(c)).collect();
        }
        steps.push(step);
    }
    steps
}

/// Writes `<base>.gif` (the walk animated: robot, known walls, hidden walls greyed, current
/// plan) and `<base>.svg` (the true map with the walked trajectory and the last plan).
fn write_walk_images(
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
    let frames = pp_viz::trajectory_frames(&scene_any, &steps, Some(centre(goal)), &opts)?;
    let bytes = pp_viz::encode_gif(&scene_any, &frames, &opts)?;
    pp_viz::save_bytes(&with_suffix(base, "gif"), &bytes)?;
    let walked: Vec<(f64, f64)> =
        std::iter::once(record.start).chain(record.steps.iter().map(|s| s.position)).map(centre).collect();
    let overlay = Overlay {
        title: title.to_string(),
        path: record.plan_at(record.steps.len()).iter().map(|&c| centre(c)).collect(),
        start: Some(centre(record.start)),
        goal: Some(centre(goal)),
        trajectory: walked,
        ..Overlay::default()
    };
    pp_viz::write_svg(&with_suffix(base, "svg"), &scene_any, &overlay, &SvgOptions::default())?;
    Ok(())
}

/// `base` with `.ext` appended (map stems may contain dots, so not `with_extension`).
pub(crate) fn with_suffix(base: &Path, ext: &str) -> PathBuf {
    let mut name = base.as_os_str().to_os_string();
    name.push(".");
    name.push(ext);
    PathBuf::from(name)
}

#[cfg(test)]
mod tests {
    use super::*;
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

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pp-replan-test-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn args(map: PathBuf, out: PathBuf) -> Args {
        Args {
            map,
            from: Some(Cell2::new(2, 5)),
            to: Some(Cell2::new(17, 5)),
            scen: None,
            every: 1,
            unknown: 0.3,
            believed: None,
            sensor_radius: 2.0,
            seed: 1,
            algorithms: vec!["dstar-lite".into()],
            replan_on: Policy::Path,
            format: Format::Jsonl,
            out,
            no_images: false,
        }
    }

    #[test]
    fn believed_map_walk_writes_a_gif_and_an_svg_that_decode() {
        let dir = temp_dir("images");
        let truth = Grid2::from_ascii(ROOM).unwrap();
        let empty = Grid2::new(20, 10).unwrap();
        movingai::write_map_file(&truth, &dir.join("room.map")).unwrap();
        movingai::write_map_file(&empty, &dir.join("empty.map")).unwrap();
        let mut a = args(dir.join("room.map"), dir.join("out"));
        a.believed = Some(dir.join("empty.map"));
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);

        // The same walk, run directly: the animation has one frame per state (start + steps),
        // at most GifOptions::default().frames.
        let config = SimulationConfig { sensor_radius: 2.0, record: true, ..SimulationConfig::default() };
        let o = simulate(&truth, &empty, Cell2::new(2, 5), Cell2::new(17, 5), Replanner::DStarLite, &config).unwrap();
        assert!(o.reached && 1 <= o.replans);
        let expected_frames = (o.steps + 1).min(GifOptions::default().frames as usize);

        let bytes = std::fs::read(dir.join("out/room_0_dstar-lite.gif")).unwrap();
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options.read_info(&bytes[..]).unwrap();
        let (w, h) = (usize::from(decoder.width()), usize::from(decoder.height()));
        let title_px = GifOptions::default().title_px as usize;
        let cell_px = w / 20;
        assert!(1 <= cell_px && w == 20 * cell_px && h == title_px + 10 * cell_px, "{w}x{h}");
        assert!(w <= GifOptions::default().max_side_px as usize);
        let first = decoder.read_next_frame().unwrap().unwrap();
        assert_eq!((usize::from(first.width), usize::from(first.height)), (w, h));
        // At the start the robot knows nothing of the wall: (10, 0) is drawn as a hidden wall,
        // a free cell as free.
        let px = |buffer: &[u8], x: usize, y: usize| {
            buffer[(title_px + y * cell_px + cell_px / 2) * w + x * cell_px + cell_px / 2]
        };
        assert_eq!(px(&first.buffer, 10, 0), Ink::HiddenWall as u8);
        assert_eq!(px(&first.buffer, 15, 0), Ink::Free as u8);
        let mut n = 1;
        while decoder.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        assert_eq!(n, expected_frames);

        let svg = std::fs::read_to_string(dir.join("out/room_0_dstar-lite.svg")).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert_eq!(doc.root_element().tag_name().name(), "svg");
    }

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

    #[test]
    fn believed_map_of_another_size_is_a_typed_error() {
        let dir = temp_dir("mismatch");
        movingai::write_map_file(&Grid2::from_ascii(ROOM).unwrap(), &dir.join("room.map")).unwrap();
        movingai::write_map_file(&Grid2::new(20, 11).unwrap(), &dir.join("tall.map")).unwrap();
        let mut a = args(dir.join("room.map"), dir.join("out"));
        a.believed = Some(dir.join("tall.map"));
        a.no_images = true;
        let err = run(&a).unwrap_err();
        let typed = err.downcast_ref::<BelievedMapError>().expect("a BelievedMapError");
        assert_eq!(
            typed,
            &BelievedMapError::SizeMismatch {
                file: dir.join("tall.map"),
                believed: (20, 11),
                truth_file: dir.join("room.map"),
                truth: (20, 10),
            }
        );
        assert!(err.to_string().contains("tall.map"));
        assert!(!dir.join("out").exists());
    }

    #[test]
    fn no_images_writes_nothing() {
        let dir = temp_dir("noimages");
        movingai::write_map_file(&Grid2::from_ascii(ROOM).unwrap(), &dir.join("room.map")).unwrap();
        let mut a = args(dir.join("room.map"), dir.join("out"));
        a.no_images = true;
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);
        assert!(!dir.join("out").exists());
    }
}
