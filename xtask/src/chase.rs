//! `cargo xtask chase MAP --from X,Y --target X,Y`: a hunter catches a target that moves along
//! a given trajectory (a text file) or a random walk, replanning every step with Basic Moving
//! Target D* Lite or with A* from scratch; prints the effort per planner and draws an animated
//! GIF of each chase under `--out`.
//!
//! The chase itself is `pp_graph_search::dynamic::chase`, the trajectory file and the
//! animation `pp_cli::chase_report`; this module parses flags and prints.

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use pp_cli::chase_report::{chase_gif, read_trajectory, target_cells};
use pp_facade::grid::{Cell2, movingai};
use pp_facade::search::dynamic::{ChaseConfig, ChasePlanner, chase, random_trajectory, with_suffix};
use pp_viz::GifOptions;
use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;

use pp_cli::flags;

/// Options of `chase`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map (Moving AI `.map`), known to the hunter.
    pub map: PathBuf,
    /// The hunter's start cell `X,Y` (column, row).
    #[arg(long, value_parser = flags::cell)]
    pub from: Cell2,
    /// The target's start cell `X,Y`.
    #[arg(long, value_parser = flags::cell)]
    pub target: Cell2,
    /// The target's moves: a text file of `x y` lines, one cell per target step, each one
    /// legal move (or a wait) from the previous; the first line may repeat `--target`. Blank
    /// lines and lines starting with `#` are skipped.
    #[arg(long, value_name = "FILE", conflicts_with = "random_steps")]
    pub trajectory: Option<PathBuf>,
    /// Without `--trajectory`: the target walks this many random steps (seeded by `--seed`),
    /// 1 to 1,000,000 (`MAX_TRAJECTORY_STEPS`); 0, or more than that, is refused.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub random_steps: usize,
    /// The target advances one cell every K hunter steps (1: as fast as the hunter; 0 is
    /// refused).
    #[arg(long, value_name = "K", default_value_t = 2, value_parser = flags::at_least_one)]
    pub target_period: usize,
    /// Seed of the ChaCha8 stream of the random trajectory.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Planners (repeatable): mt-dstar-lite, astar-replan. Default: both.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Folder for the animations, `<map>_chase_<planner>.gif`.
    #[arg(long, value_name = "DIR", default_value = "target/chase")]
    pub out: PathBuf,
    /// Write no pictures.
    #[arg(long)]
    pub no_images: bool,
}

/// Output formats of `chase`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A human table, one line per planner, then the expansion ratio.
    Table,
    /// One JSON object per planner.
    Jsonl,
}

#[derive(serde::Serialize)]
struct JsonRow<'a> {
    map: &'a str,
    from: [u32; 2],
    target: [u32; 2],
    target_period: usize,
    trajectory_len: usize,
    algorithm: &'static str,
    caught: bool,
    steps: usize,
    searches: usize,
    expanded_total: usize,
    planning_us: u64,
}

/// Runs `chase`.
///
/// # Errors
/// Bad input: unreadable or malformed map or trajectory files (naming file and line), cells
/// outside the map or blocked, a period of 0, unknown planner names; unwritable pictures.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    let planners = if args.algorithms.is_empty() {
        ChasePlanner::ALL.to_vec()
    } else {
        args.algorithms.iter().map(|n| ChasePlanner::from_name(n)).collect::<Result<Vec<_>, _>>()?
    };
    let grid = movingai::read_map(&args.map)?;
    let config = ChaseConfig { target_period: args.target_period, ..ChaseConfig::default() };
    // Both cells checked before anything runs or prints, naming their flags.
    for (flag, c) in [("--from", args.from), ("--target", args.target)] {
        grid.check_free("cell", i64::from(c.x), i64::from(c.y))
            .map_err(|e| anyhow::anyhow!("{flag} {},{}: {e} ({})", c.x, c.y, args.map.display()))?;
    }
    let trajectory = match &args.trajectory {
        Some(file) => read_trajectory(file, &grid, &config, args.target)?,
        None => {
            let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
            random_trajectory(&grid, config.movement, args.target, args.random_steps, &mut || rng.next_u64())
                .context("--random-steps")?
        }
    };
    let map_name = args.map.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = args.map.file_stem().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    if !args.no_images {
        std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    }
    let mut out = std::io::stdout().lock();
    if args.format == Format::Table {
        let source = match &args.trajectory {
            Some(file) => format!("trajectory {}", file.display()),
            None => format!("random walk (seed {})", args.seed),
        };
        writeln!(
            out,
            "map {map_name}: hunter {} chases target {} along a {source} of {} cells, target period {}",
            args.from,
            args.target,
            trajectory.len(),
            args.target_period
        )?;
        writeln!(
            out,
            "{:<14} {:>6} {:>6} {:>8} {:>14} {:>12}",
            "algorithm", "caught", "steps", "searches", "expanded_total", "planning_us"
        )?;
    }
    let mut outcomes = Vec::with_capacity(planners.len());
    let mut written = 0usize;
    for &planner in &planners {
        let o = chase(&grid, args.from, &trajectory, planner, &config)?;
        match args.format {
            Format::Table => writeln!(
                out,
                "{:<14} {:>6} {:>6} {:>8} {:>14} {:>12}",
                planner.name(),
                o.caught,
                o.steps,
                o.searches,
                o.expanded_total,
                o.planning_us
            )?,
            Format::Jsonl => {
                let row = JsonRow {
                    map: &map_name,
                    from: [args.from.x, args.from.y],
                    target: [args.target.x, args.target.y],
                    target_period: args.target_period,
                    trajectory_len: trajectory.len(),
                    algorithm: planner.name(),
                    caught: o.caught,
                    steps: o.steps,
                    searches: o.searches,
                    expanded_total: o.expanded_total,
                    planning_us: o.planning_us,
                };
                writeln!(out, "{}", serde_json::to_string(&row)?)?;
            }
        }
        if !args.no_images {
            let targets = target_cells(&o, &trajectory, args.target_period);
            let title = format!("{map_name} chase {}", planner.name());
            let opts = GifOptions { titles: vec![title], ..GifOptions::default() };
            let bytes = chase_gif(&grid, &o, &targets, &opts)?;
            pp_viz::save_bytes(
                &with_suffix(&args.out.join(format!("{stem}_chase_{}", planner.name())), "gif"),
                &bytes,
            )?;
            written += 1;
        }
        outcomes.push(o);
    }
    if args.format == Format::Table {
        let find = |p: ChasePlanner| outcomes.iter().find(|o| o.planner == p);
        if let (Some(a), Some(mt)) = (find(ChasePlanner::AstarReplan), find(ChasePlanner::MtDStarLite)) {
            writeln!(
                out,
                "expanded_total astar-replan / mt-dstar-lite = {:.2}",
                a.expanded_total as f64 / mt.expanded_total.max(1) as f64
            )?;
        }
    }
    if 0 < written {
        eprintln!("wrote {written} animation(s) under {}", args.out.display());
    }
    Ok(std::process::ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use pp_cli::chase_report::TrajectoryFileError;
    use pp_facade::grid::{Grid2, Movement2};
    use pp_facade::search::dynamic::{ChaseOutcome, DynamicError, MAX_TRAJECTORY_STEPS};
    use std::path::Path;

    /// A 12x6 room with a pillar the target walks around.
    const ROOM: &str = "\
............
............
.....##.....
.....##.....
............
............
";

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pp-chase-test-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn args(dir: &Path) -> Args {
        movingai::write_map_file(&Grid2::from_ascii(ROOM).unwrap(), &dir.join("room.map")).unwrap();
        Args {
            map: dir.join("room.map"),
            from: Cell2::new(0, 0),
            target: Cell2::new(11, 5),
            trajectory: None,
            random_steps: 200,
            target_period: 2,
            seed: 1,
            algorithms: Vec::new(),
            format: Format::Jsonl,
            out: dir.join("out"),
            no_images: false,
        }
    }

    #[test]
    fn chase_along_a_file_is_caught_and_its_gif_decodes() {
        let dir = temp_dir("caught");
        let mut a = args(&dir);
        // The target runs west along the bottom row, then north up the left side.
        let mut text = String::from("# x y\n11 5\n");
        for x in (0..11).rev() {
            text.push_str(&format!("{x} 5\n"));
        }
        for y in (0..5).rev() {
            text.push_str(&format!("0 {y}\n"));
        }
        std::fs::write(dir.join("run.txt"), &text).unwrap();
        a.trajectory = Some(dir.join("run.txt"));
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);

        let grid = Grid2::from_ascii(ROOM).unwrap();
        let config = ChaseConfig::default();
        let trajectory = read_trajectory(&dir.join("run.txt"), &grid, &config, a.target).unwrap();
        assert_eq!(trajectory.len(), 17);
        for planner in ChasePlanner::ALL {
            let o = chase(&grid, a.from, &trajectory, planner, &config).unwrap();
            assert!(o.caught, "{planner:?}");
            // The reconstructed target ends where the hunter caught it, moving at most one
            // cell per step and never before a hunter step it should not.
            let targets = target_cells(&o, &trajectory, config.target_period);
            assert_eq!(targets.len(), o.hunter_path.len());
            assert_eq!(targets.last(), o.hunter_path.last());
            for (i, w) in targets.windows(2).enumerate() {
                let d = w[0].x.abs_diff(w[1].x).max(w[0].y.abs_diff(w[1].y));
                assert!(d <= 1 && (d == 0 || (i + 1) % config.target_period == 0), "step {i}: {w:?}");
            }
            // Before capture the two never share a cell.
            assert!(targets.iter().zip(&o.hunter_path).rev().skip(1).all(|(t, h)| t != h));

            let file = dir.join(format!("out/room_chase_{}.gif", planner.name()));
            let bytes = std::fs::read(&file).unwrap();
            let mut decoder = gif::DecodeOptions::new().read_info(&bytes[..]).unwrap();
            let (w, h) = (usize::from(decoder.width()), usize::from(decoder.height()));
            let cell_px = w / 12;
            let title_px = GifOptions::default().title_px as usize;
            assert!(1 <= cell_px && w == 12 * cell_px && h == title_px + 6 * cell_px, "{w}x{h}");
            let mut n = 0;
            while decoder.read_next_frame().unwrap().is_some() {
                n += 1;
            }
            assert_eq!(n, o.hunter_path.len().min(GifOptions::default().frames as usize));
        }
    }

    #[test]
    fn random_chase_is_caught_by_both_planners() {
        let dir = temp_dir("random");
        let mut a = args(&dir);
        a.no_images = true;
        assert_eq!(run(&a).unwrap(), std::process::ExitCode::SUCCESS);
        let grid = Grid2::from_ascii(ROOM).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let t = random_trajectory(&grid, Movement2::EIGHT, a.target, 200, &mut || rng.next_u64()).unwrap();
        let outs: Vec<ChaseOutcome> =
            ChasePlanner::ALL.iter().map(|&p| chase(&grid, a.from, &t, p, &ChaseConfig::default()).unwrap()).collect();
        for o in &outs {
            assert!(o.caught, "{:?}", o.planner);
            assert_eq!(o.hunter_path.len(), o.steps + 1);
            for w in o.hunter_path.windows(2) {
                let (dx, dy) = (i64::from(w[1].x) - i64::from(w[0].x), i64::from(w[1].y) - i64::from(w[0].y));
                assert!(grid.can_step(w[0], dx as i32, dy as i32, Movement2::EIGHT), "{w:?}");
            }
        }
        assert!(!dir.join("out").exists());
    }

    fn file_error(text: &str, name: &str) -> TrajectoryFileError {
        let dir = temp_dir(name);
        let mut a = args(&dir);
        a.no_images = true;
        std::fs::write(dir.join("bad.txt"), text).unwrap();
        a.trajectory = Some(dir.join("bad.txt"));
        let err = run(&a).unwrap_err();
        let typed = err.downcast_ref::<TrajectoryFileError>().expect("a TrajectoryFileError").clone();
        assert!(err.to_string().contains("bad.txt"), "{err}");
        typed
    }

    #[test]
    fn trajectory_with_a_jump_names_the_line() {
        let e = file_error("11 5\n10 5\n\n# skip\n8 5\n", "jump");
        assert!(
            matches!(&e, TrajectoryFileError::Invalid { line: 5, source: DynamicError::TrajectoryJump { .. }, .. }),
            "{e:?}"
        );
        assert!(e.to_string().contains("bad.txt:5"), "{e}");
        // Without the first line the target starts at --target (11, 5): still a jump.
        let e = file_error("9 5\n", "jump0");
        assert!(matches!(&e, TrajectoryFileError::Invalid { line: 1, .. }), "{e:?}");
    }

    #[test]
    fn trajectory_through_a_blocked_cell_names_the_line() {
        let e = file_error("11 5\n10 4\n9 3\n8 3\n7 3\n6 3\n", "blocked");
        assert!(
            matches!(&e, TrajectoryFileError::Invalid { line: 6, source: DynamicError::TrajectoryBlocked { .. }, .. }),
            "{e:?}"
        );
    }

    #[test]
    fn malformed_and_empty_trajectory_files_are_typed_errors() {
        let e = file_error("11 5\n10 five\n", "syntax");
        assert!(matches!(&e, TrajectoryFileError::Syntax { line: 2, text, .. } if text == "10 five"), "{e:?}");
        let e = file_error("11 5 0\n", "three");
        assert!(matches!(&e, TrajectoryFileError::Syntax { line: 1, .. }), "{e:?}");
        let e = file_error("# nothing\n", "empty");
        assert!(matches!(&e, TrajectoryFileError::Empty { .. }), "{e:?}");
        let e = file_error("11 5\n12 5\n", "outside");
        assert!(
            matches!(
                &e,
                TrajectoryFileError::Invalid { line: 2, source: DynamicError::TrajectoryOutOfBounds { .. }, .. }
            ),
            "{e:?}"
        );
    }

    /// Issue 17: a device or folder as the trajectory is refused unread, a file of more moves
    /// than MAX_TRAJECTORY_STEPS at the first line past it; start cells off the map or blocked
    /// name their flag before anything prints.
    #[test]
    fn devices_long_trajectories_and_bad_start_cells_are_refused() {
        let dir = temp_dir("hostile");
        let mut a = args(&dir);
        a.no_images = true;
        #[cfg(unix)]
        {
            a.trajectory = Some(PathBuf::from("/dev/zero"));
            let e = run(&a).unwrap_err().to_string();
            assert_eq!(e, "/dev/zero: is a device or socket, expected a regular file");
        }
        a.trajectory = Some(dir.clone());
        assert!(run(&a).unwrap_err().to_string().ends_with("is a folder, expected a file"));
        a.trajectory = None;
        // The target steps back and forth: legal moves, one too many.
        let text = "11 5\n10 5\n".repeat(MAX_TRAJECTORY_STEPS / 2 + 1);
        let e = file_error(&text, "long");
        assert!(matches!(e, TrajectoryFileError::TooLong { line, .. } if line == MAX_TRAJECTORY_STEPS + 2), "{e:?}");
        a.from = Cell2::new(5, 2);
        let e = run(&a).unwrap_err().to_string();
        assert!(e.starts_with("--from 5,2: cell [5, 2] is blocked ("), "{e}");
        a.from = Cell2::new(0, 0);
        a.target = Cell2::new(12, 0);
        let e = run(&a).unwrap_err().to_string();
        assert!(e.starts_with("--target 12,0: cell [12, 0] is outside the grid of size [12, 6] ("), "{e}");
    }

    /// Issue 17: `--random-steps 0` and a huge count are errors naming the flag, not a silent
    /// 1 or a capacity overflow.
    #[test]
    fn zero_and_huge_random_steps_are_refused() {
        let dir = temp_dir("steps");
        let mut a = args(&dir);
        a.no_images = true;
        for steps in [0, usize::MAX, 1 << 40] {
            a.random_steps = steps;
            let e = run(&a).unwrap_err();
            let text = format!("{e:#}");
            assert!(text.contains("--random-steps") && text.contains("random trajectory steps"), "{text}");
        }
    }
}
