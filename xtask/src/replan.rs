//! `cargo xtask replan MAP --from X,Y --to X,Y`: a robot with a partly unknown map walks to
//! its goal, senses the true cells around it and replans; D*, D* Lite, LPA* (restarted at
//! the robot) and repeated A* compared on the same map and start/goal.
//!
//! The simulation itself lives in `pp_graph_search::dynamic::simulate`; this module parses
//! flags, hides obstacles with a seeded ChaCha8 stream and prints.

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use pp_facade::grid::{Cell2, Grid2, Movement2, movingai};
use pp_facade::search::dynamic::{
    ReplanPolicy, Replanner, SimulationConfig, SimulationOutcome, hide_obstacles, simulate,
};
use pp_facade::search::{GridGraph2, GridHeuristic, NoTrace, Octile, SearchState, astar};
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
    /// Fraction of the true obstacles missing from the robot's map, 0..=1.
    #[arg(long, default_value_t = 0.3)]
    pub unknown: f64,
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
}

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

fn parse_cell(text: &str) -> Result<Cell2, String> {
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
}

#[derive(Default, Clone, Copy)]
struct Totals {
    runs: usize,
    reached: usize,
    steps: usize,
    replans: usize,
    expanded: usize,
    planning_us: u64,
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
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let believed = hide_obstacles(&truth, args.unknown, &mut || rng.next_u64())?;
    let map_name = args.map.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let policy = match args.replan_on {
        Policy::Path => ReplanPolicy::PathChanged,
        Policy::Any => ReplanPolicy::AnyChange,
    };
    let config = SimulationConfig { sensor_radius: args.sensor_radius, policy, ..SimulationConfig::default() };

    let mut out = std::io::stdout().lock();
    if args.format == Format::Table {
        writeln!(
            out,
            "map {map_name}: {} of {} obstacles unknown (seed {}), sensor radius {}, replan on {:?}",
            truth.n_blocked() - believed.n_blocked(),
            truth.n_blocked(),
            args.seed,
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
        if let (Some(a), Some(base)) = (find(Replanner::AstarReplan), find(Replanner::DStar)) {
            writeln!(
                out,
                "expanded_total astar-replan / dstar = {:.2}",
                a.expanded as f64 / base.expanded.max(1) as f64
            )?;
        }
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
