//! `cargo xtask replan MAP --from X,Y --to X,Y`: a robot with a partly unknown map walks to
//! its goal, senses the true cells around it and replans; D*, D* Lite, LPA* (restarted at
//! the robot), their grid versions (`grid-dstar-lite`, `grid-lpa-star`), repeated A* and
//! repeated grid A* compared on the same map and start/goal.
//!
//! `cargo xtask replan --maps DIR [--maps DIR]... --every K`: the same over every Moving AI
//! `NAME.map` + `NAME.map.scen` pair under the folders (recursive), rows 0, K, 2K, ... of each
//! scenario file, with per-map lines, a subtotal per folder and the grand total that issue 5's
//! "D* Lite expands at least 5 times fewer nodes than repeated A* over the same walks" is
//! judged on.
//!
//! The simulation itself lives in `pp_graph_search::dynamic::simulate`, the pictures (per
//! planner an animated GIF of the walk and an SVG of the final walk under `--out`) and the
//! summary's peer ratios in `pp_cli::replan_report`, the summary table, the per-walk lines
//! and the header lines in `pp_cli::replan_table`, the planners and one map's checked
//! start/goal pairs in `pp_cli::replan_input`, the flag parsers in `pp_cli::flags`; this
//! module parses flags, seeds the ChaCha8 stream that hides obstacles from the believed map
//! (or reads `--believed`) and prints.

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use pp_cli::flags;
use pp_cli::replan_input::{map_problems, planners};
use pp_cli::replan_report::{RunSettings, WalkRow, grid_scene, write_walk_images};
use pp_cli::replan_table::{SummaryTable, map_header, survey_header, walk_header, walk_row};
use pp_facade::grid::{Cell2, Grid2, GridError, movingai};
use pp_facade::search::SearchState;
use pp_facade::search::dynamic::{
    MapSummary, ReplanPolicy, Replanner, SimulationConfig, differences, hide_obstacles, map_scen_pairs, read_believed,
    simulate_problems, sum_maps,
};
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

/// Options of `replan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The true map (Moving AI `.map`). Required unless `--maps` is given.
    #[arg(required_unless_present = "maps")]
    pub map: Option<PathBuf>,
    /// Multi-map mode (repeatable): run every `NAME.map` that has a `NAME.map.scen` next to it
    /// under this folder (recursive), rows 0, K, 2K, ... (`--every K`) of each scenario file;
    /// prints per map, per folder and the grand total. Excludes MAP, `--from`, `--to`, `--scen`,
    /// `--believed` and pictures.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["map", "from", "to", "scen", "believed"])]
    pub maps: Vec<PathBuf>,
    /// Start cell `X,Y` (column, row). Required unless `--scen` is given.
    #[arg(long, value_parser = flags::cell)]
    pub from: Option<Cell2>,
    /// Goal cell `X,Y`. Required unless `--scen` is given.
    #[arg(long, value_parser = flags::cell)]
    pub to: Option<Cell2>,
    /// Run the start/goal pairs of this Moving AI scenario file instead of `--from/--to`.
    #[arg(long)]
    pub scen: Option<PathBuf>,
    /// With `--scen` or `--maps`: run rows 0, K, 2K, ... (K >= 1).
    #[arg(long, default_value_t = 1, value_parser = flags::at_least_one)]
    pub every: usize,
    /// Fraction of the true obstacles missing from the robot's map, 0..=1 (ignored with
    /// `--believed`).
    #[arg(long, default_value_t = 0.3, value_parser = flags::fraction, allow_negative_numbers = true)]
    pub unknown: f64,
    /// The robot's believed map: a second Moving AI `.map` of the same size as MAP, instead
    /// of hiding `--unknown` of the true obstacles.
    #[arg(long, value_name = "MAP")]
    pub believed: Option<PathBuf>,
    /// Sensor radius in cells (Euclidean), finite and >= 0. A radius past the map's larger
    /// side is clamped to it: each sensing scans at most the whole map once.
    #[arg(long, default_value_t = 5.0, value_parser = flags::radius, allow_negative_numbers = true)]
    pub sensor_radius: f64,
    /// Seed of the ChaCha8 stream that picks the missing obstacles.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Planners (repeatable): dstar, dstar-lite, lpa-star, astar-replan, grid-astar-replan,
    /// grid-dstar-lite, grid-lpa-star. Default: all.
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
    /// Run no same-walk A* (the `astar_same` and `same_walk` columns then read 0): to
    /// measure the planners alone, e.g. under callgrind on maps where the shadow's generic
    /// A* would take most of the run.
    #[arg(long)]
    pub no_same_walk: bool,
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

fn policy_of(p: Policy) -> ReplanPolicy {
    match p {
        Policy::Path => ReplanPolicy::PathChanged,
        Policy::Any => ReplanPolicy::AnyChange,
    }
}

/// The simulation the flags ask for (sensor, policy, the same-walk A* shadow unless
/// `--no-same-walk`), no recording.
fn config_of(args: &Args) -> SimulationConfig {
    SimulationConfig {
        sensor_radius: args.sensor_radius,
        policy: policy_of(args.replan_on),
        same_walk_baseline: !args.no_same_walk,
        ..SimulationConfig::default()
    }
}

/// The believed map: `truth` without `--unknown` of its obstacles, picked by a ChaCha8 stream
/// seeded with `--seed` (the same picks for the same map and flags).
fn hidden(args: &Args, truth: &Grid2) -> Result<Grid2, GridError> {
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    hide_obstacles(truth, args.unknown, &mut || rng.next_u64())
}

/// Runs `replan`. Exit status 1 when a planner fails to reach a goal that the true map
/// connects to the start.
///
/// # Errors
/// Bad input: unreadable or malformed files, cells outside the map or blocked, unknown
/// planner names, a fraction outside 0..=1, a `--maps` folder without any map/scenario pair.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let planners = planners(&args.algorithms)?;
    if args.every == 0 {
        bail!("--every 0: give an integer >= 1 (rows 0, K, 2K, ...)");
    }
    if !args.maps.is_empty() {
        return run_many(args, &planners);
    }
    let Some(map) = &args.map else { bail!("give MAP, or --maps DIR") };
    let truth = movingai::read_map(map)?;
    let problems = map_problems(&truth, map, args.scen.as_deref(), args.from, args.to, args.every)?;
    let believed = match &args.believed {
        Some(file) => read_believed(file, map, &truth)?,
        None => hidden(args, &truth)?,
    };
    let map_name = map.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let config = SimulationConfig { record: !args.no_images, ..config_of(args) };
    let scene = if args.no_images {
        None
    } else {
        std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
        Some(grid_scene(&truth)?)
    };
    let stem = map.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let mut written = 0usize;

    let mut out = std::io::stdout().lock();
    if args.format == Format::Table {
        let (missing, extra) = differences(&truth, &believed);
        let source = match &args.believed {
            Some(file) => format!("believed map {}", file.display()),
            None => format!("seed {}", args.seed),
        };
        let differences = (missing, truth.n_blocked(), extra);
        let replan_on = format!("{:?}", args.replan_on);
        map_header(&mut out, &map_name, differences, &source, args.sensor_radius, &replan_on)?;
        walk_header(&mut out)?;
    }
    let mut state = SearchState::new();
    let (totals, failures) = simulate_problems(&truth, &believed, &problems, &planners, &config, &mut state, |row| {
        let (id, from, to, planner, o) = row;
        if let (Some(scene), Some(record)) = (&scene, &o.record) {
            let base = args.out.join(format!("{stem}_{id}_{}", planner.name()));
            write_walk_images(&base, scene, &believed, record, to, &format!("{map_name} #{id} {}", planner.name()))?;
            written += 2;
        }
        match args.format {
            Format::Table => walk_row(&mut out, id, planner, o)?,
            Format::Jsonl => {
                let row = WalkRow::new(&map_name, id, from, to, &settings(args), planner, o);
                writeln!(out, "{}", serde_json::to_string(&row)?)?;
            }
        }
        Ok::<(), anyhow::Error>(())
    })?;
    let summary = summary_of(args, &planners);
    if args.format == Format::Table {
        writeln!(out, "totals over {} problem(s) ({}):", problems.len(), SummaryTable::LEGEND)?;
        summary.header(&mut out)?;
    }
    summary.print(&mut out, "total", &map_name, 1, problems.len(), &totals)?;
    summary.targets(&mut out, &totals)?;
    if 0 < written {
        eprintln!("wrote {written} picture(s) under {}", args.out.display());
    }
    exit_status(failures)
}

/// The settings every JSON line repeats.
fn settings(args: &Args) -> RunSettings {
    RunSettings { unknown: args.unknown, sensor_radius: args.sensor_radius, seed: args.seed, every: args.every }
}

/// The summary table of this run's planners in its format.
fn summary_of<'a>(args: &Args, planners: &'a [Replanner]) -> SummaryTable<'a> {
    SummaryTable { planners, table: args.format == Format::Table, settings: settings(args) }
}

/// Exit status 1 (with a message) when some walk did not reach a reachable goal.
fn exit_status(failures: usize) -> anyhow::Result<std::process::ExitCode> {
    if 0 < failures {
        eprintln!("{failures} run(s) did not reach a goal that the true map connects to the start");
        return Ok(std::process::ExitCode::from(1));
    }
    Ok(std::process::ExitCode::SUCCESS)
}

/// [`pp_facade::search::dynamic::survey`] with the flags: rows every `--every`, the belief
/// hiding `--unknown` of the obstacles by a ChaCha8 stream seeded with `--seed` per map.
pub(crate) fn survey(
    dirs: &[PathBuf],
    args: &Args,
    planners: &[Replanner],
    progress: impl FnMut(usize, usize, &MapSummary, std::time::Duration) -> anyhow::Result<()>,
) -> anyhow::Result<Vec<MapSummary>> {
    let believe = |truth: &Grid2| Ok(hidden(args, truth)?);
    pp_facade::search::dynamic::survey(dirs, args.every, planners, &config_of(args), believe, progress)
}

/// Multi-map mode (`--maps`).
fn run_many(args: &Args, planners: &[Replanner]) -> anyhow::Result<std::process::ExitCode> {
    // Bad folders fail before anything is printed (survey checks again as it runs).
    for dir in &args.maps {
        if map_scen_pairs(dir)?.is_empty() {
            bail!("--maps {}: no NAME.map with a NAME.map.scen under it", dir.display());
        }
    }
    let mut out = std::io::stdout().lock();
    let summary = summary_of(args, planners);
    if args.format == Format::Table {
        let replan_on = format!("{:?}", args.replan_on);
        survey_header(&mut out, args.unknown, args.seed, args.sensor_radius, &replan_on, args.every)?;
        writeln!(out, "{}", SummaryTable::LEGEND)?;
        summary.header(&mut out)?;
    }
    let summaries = survey(&args.maps, args, planners, |i, n, m, time| {
        eprintln!("[{}/{n}] {}: {} problem(s) in {:.1} s", i + 1, m.name, m.problems, time.as_secs_f64());
        summary.print(&mut std::io::stdout().lock(), "map", &m.name, 1, m.problems, &m.totals)
    })?;
    if 1 < args.maps.len() {
        for (g, dir) in args.maps.iter().enumerate() {
            let (n, problems, totals) = sum_maps(summaries.iter().filter(|m| m.group == g), planners.len());
            let name = dir.display().to_string();
            if args.format == Format::Table {
                writeln!(out, "-- {name}: {n} map(s)")?;
            }
            summary.print(&mut out, "folder", &name, n, problems, &totals)?;
        }
    }
    let (n, problems, totals) = sum_maps(summaries.iter(), planners.len());
    if args.format == Format::Table {
        writeln!(out, "== GRAND TOTAL over {n} map(s), {problems} problem(s)")?;
    }
    summary.print(&mut out, "grand_total", "GRAND TOTAL", n, problems, &totals)?;
    summary.targets(&mut out, &totals)?;
    exit_status(summaries.iter().map(|m| m.failures).sum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pp_facade::search::dynamic::{DynamicError, ReplanTotals as Totals, simulate};
    use pp_viz::{GifOptions, Ink};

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
            map: Some(map),
            maps: vec![],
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
            no_same_walk: false,
        }
    }

    /// `--no-same-walk` turns the shadow off; it is on by default.
    #[test]
    fn no_same_walk_turns_the_shadow_off() {
        let a = args(PathBuf::from("m.map"), PathBuf::from("out"));
        assert!(config_of(&a).same_walk_baseline);
        assert!(!config_of(&Args { no_same_walk: true, ..a }).same_walk_baseline);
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
    fn believed_map_of_another_size_is_a_typed_error() {
        let dir = temp_dir("mismatch");
        movingai::write_map_file(&Grid2::from_ascii(ROOM).unwrap(), &dir.join("room.map")).unwrap();
        movingai::write_map_file(&Grid2::new(20, 11).unwrap(), &dir.join("tall.map")).unwrap();
        let mut a = args(dir.join("room.map"), dir.join("out"));
        a.believed = Some(dir.join("tall.map"));
        a.no_images = true;
        let err = run(&a).unwrap_err();
        let typed = err.downcast_ref::<DynamicError>().expect("a DynamicError");
        assert_eq!(
            typed,
            &DynamicError::BelievedSizeMismatch {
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
    fn multi_map_mode_sums_the_walks_of_every_map_scenario_pair_under_the_folders() {
        let dir = temp_dir("many");
        std::fs::create_dir_all(dir.join("a/deeper")).unwrap();
        std::fs::create_dir_all(dir.join("b")).unwrap();
        let room = Grid2::from_ascii(ROOM).unwrap();
        let open = Grid2::new(12, 8).unwrap();
        movingai::write_map_file(&room, &dir.join("a/deeper/room.map")).unwrap();
        movingai::write_map_file(&open, &dir.join("b/open.map")).unwrap();
        // A map without a scenario is not a pair.
        movingai::write_map_file(&open, &dir.join("b/lonely.map")).unwrap();
        let scen = |name: &str, w: u32, h: u32, rows: &[(u32, u32, u32, u32)]| {
            let mut text = String::from("version 1\n");
            for &(sx, sy, gx, gy) in rows {
                text.push_str(&format!("0\t{name}\t{w}\t{h}\t{sx}\t{sy}\t{gx}\t{gy}\t1\n"));
            }
            text
        };
        let room_rows = [(2, 5, 17, 5), (0, 0, 19, 0), (1, 8, 18, 1)];
        let open_rows = [(0, 0, 11, 7), (3, 3, 4, 4)];
        std::fs::write(dir.join("a/deeper/room.map.scen"), scen("room.map", 20, 10, &room_rows)).unwrap();
        std::fs::write(dir.join("b/open.map.scen"), scen("open.map", 12, 8, &open_rows)).unwrap();
        let pairs = map_scen_pairs(&dir).unwrap();
        assert_eq!(
            pairs.iter().map(|p| p.0.clone()).collect::<Vec<_>>(),
            [dir.join("a/deeper/room.map"), dir.join("b/open.map")]
        );

        let mut a = args(dir.join("unused.map"), dir.join("out"));
        a.map = None;
        a.maps = vec![dir.join("a"), dir.join("b")];
        a.every = 2;
        a.unknown = 0.5;
        a.algorithms = vec!["dstar-lite".into(), "astar-replan".into()];
        let planners = planners(&a.algorithms).unwrap();
        let mut seen = Vec::new();
        let summaries = survey(&a.maps, &a, &planners, |i, n, m, _| {
            seen.push((i, n, m.name.clone()));
            Ok(())
        })
        .unwrap();
        assert_eq!(seen, [(0, 2, "deeper/room.map".to_string()), (1, 2, "open.map".to_string())]);

        // Oracle: the walks run one by one, rows 0, 2, ... of each file, the believed map built
        // from the same seed.
        let config =
            SimulationConfig { sensor_radius: a.sensor_radius, same_walk_baseline: true, ..Default::default() };
        for (summary, (grid, rows)) in summaries.iter().zip([(&room, &room_rows[..]), (&open, &open_rows[..])]) {
            let mut rng = ChaCha8Rng::seed_from_u64(a.seed);
            let believed = hide_obstacles(grid, a.unknown, &mut || rng.next_u64()).unwrap();
            let picked: Vec<_> = rows.iter().step_by(2).collect();
            assert_eq!(summary.problems, picked.len());
            assert_eq!(summary.failures, 0);
            for (k, &planner) in planners.iter().enumerate() {
                let mut want = Totals::default();
                for &&(sx, sy, gx, gy) in &picked {
                    let o =
                        simulate(grid, &believed, Cell2::new(sx, sy), Cell2::new(gx, gy), planner, &config).unwrap();
                    want.add(&o);
                }
                let got = summary.totals[k];
                assert_eq!(
                    (got.runs, got.reached, got.steps, got.replans),
                    (want.runs, want.reached, want.steps, want.replans)
                );
                assert_eq!(
                    (got.expanded, got.baseline),
                    (want.expanded, want.baseline),
                    "{} {}",
                    summary.name,
                    planner.name()
                );
            }
        }
        let (n, problems, total) = sum_maps(summaries.iter(), planners.len());
        assert_eq!((n, problems), (2, 3));
        assert_eq!(total[0].expanded, summaries[0].totals[0].expanded + summaries[1].totals[0].expanded);
        assert_eq!(total[1].baseline, summaries[0].totals[1].baseline + summaries[1].totals[1].baseline);

        // The command runs and a folder without pairs is a typed error naming it.
        a.format = Format::Table;
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);
        a.maps = vec![dir.join("out-of-pairs")];
        std::fs::create_dir_all(&a.maps[0]).unwrap();
        let err = run(&a).unwrap_err();
        assert!(err.to_string().contains("out-of-pairs"), "{err}");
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

    /// Issue 17: cells off the map or blocked are refused before any walk or output, naming
    /// the flag or the scenario file's line; a sensor radius far past the map is clamped (the
    /// walk is that of a radius of the map's larger side). Bad radii are refused by clap
    /// (`main_tests`, and `pp_cli::flags::radius`'s examples).
    #[test]
    fn bad_cells_name_their_flag_or_line_and_a_huge_sensor_radius_is_clamped() {
        let dir = temp_dir("hostile");
        movingai::write_map_file(&Grid2::from_ascii(ROOM).unwrap(), &dir.join("room.map")).unwrap();
        let mut a = args(dir.join("room.map"), dir.join("out"));
        a.no_images = true;
        a.from = Some(Cell2::new(10, 0));
        let e = run(&a).unwrap_err().to_string();
        assert!(e.starts_with("--from 10,0: cell [10, 0] is blocked ("), "{e}");
        a.from = Some(Cell2::new(2, 5));
        a.to = Some(Cell2::new(20, 5));
        let e = run(&a).unwrap_err().to_string();
        assert!(e.starts_with("--to 20,5: cell [20, 5] is outside the grid of size [20, 10] ("), "{e}");
        let scen = dir.join("room.map.scen");
        std::fs::write(&scen, "version 1\n0\troom.map\t20\t10\t0\t0\t19\t0\t1\n0\troom.map\t20\t10\t0\t0\t10\t3\t1\n")
            .unwrap();
        a.scen = Some(scen.clone());
        let e = run(&a).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}:3: goal: cell [10, 3] is blocked", scen.display())), "{e}");
        // Rows not run (--every 2 skips the second) are not checked.
        a.every = 2;
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);

        // The robot believes the room empty: what it senses decides its walk.
        let (truth, empty) = (Grid2::from_ascii(ROOM).unwrap(), Grid2::new(20, 10).unwrap());
        let walk = |r: f64| {
            let config = SimulationConfig { sensor_radius: r, ..SimulationConfig::default() };
            let o =
                simulate(&truth, &empty, Cell2::new(2, 5), Cell2::new(17, 5), Replanner::DStarLite, &config).unwrap();
            (o.reached, o.steps, o.expanded_total)
        };
        assert_eq!(walk(1e5), walk(20.0));
        assert_eq!(walk(1e300), walk(20.0));
    }

    /// Issue 17: a folder that links to itself (and to its parent) is walked once, each map
    /// counted once; `--every 0` is an error naming the flag.
    #[cfg(unix)]
    #[test]
    fn symlink_cycles_end_and_every_zero_is_refused() {
        let dir = temp_dir("cycle");
        std::fs::create_dir_all(dir.join("maps/sub")).unwrap();
        movingai::write_map_file(&Grid2::from_ascii(ROOM).unwrap(), &dir.join("maps/sub/room.map")).unwrap();
        std::fs::write(dir.join("maps/sub/room.map.scen"), "version 1\n0\troom.map\t20\t10\t0\t0\t19\t0\t1\n").unwrap();
        std::os::unix::fs::symlink(dir.join("maps"), dir.join("maps/sub/loop")).unwrap();
        std::os::unix::fs::symlink(".", dir.join("maps/self")).unwrap();
        std::os::unix::fs::symlink(dir.join("maps/sub/room.map"), dir.join("maps/alias.map")).unwrap();
        let pairs = map_scen_pairs(&dir.join("maps")).unwrap();
        assert_eq!(pairs.len(), 1, "{pairs:?}");
        let mut a = args(dir.join("unused.map"), dir.join("out"));
        a.map = None;
        a.maps = vec![dir.join("maps")];
        a.algorithms = vec!["dstar-lite".into()];
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);
        a.every = 0;
        let err = run(&a).unwrap_err();
        assert!(err.to_string().contains("--every 0"), "{err}");
    }
}
