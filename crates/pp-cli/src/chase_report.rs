//! The report of `cargo xtask chase`: the target's trajectory file (read and checked, with
//! errors naming file and line), where the target stood at each hunter step, and the
//! animated GIF of a chase. The chase itself is `pp_graph_search::dynamic::chase`.

use std::path::{Path, PathBuf};

use pp_facade::grid::{Cell2, Grid2};
use pp_facade::search::dynamic::{ChaseConfig, ChaseOutcome, DynamicError, MAX_TRAJECTORY_STEPS, validate_trajectory};
use pp_viz::{DrawOp, GifOptions, Ink, Scene, TrajectoryStep};

use crate::replan_report::{cell_centre, frame_picks, grid_scene};

/// The longest trajectory file read: [`MAX_TRAJECTORY_STEPS`] lines of two numbers fit in it
/// many times over; a longer file (or a device such as `/dev/zero`) is refused unread.
///
/// ```
/// assert!(pp_cli::chase_report::MAX_TRAJECTORY_FILE_BYTES >= 64 * 1_000_000);
/// ```
pub const MAX_TRAJECTORY_FILE_BYTES: u64 = 64 << 20;

/// What is wrong with a trajectory file.
///
/// ```
/// use pp_cli::chase_report::TrajectoryFileError;
/// let e = TrajectoryFileError::Syntax { file: "run.txt".into(), line: 2, text: "10 five".into() };
/// assert_eq!(e.to_string(), "run.txt:2: expected `x y` (two integers), found `10 five`");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum TrajectoryFileError {
    /// The file could not be read.
    Read {
        /// The file.
        file: PathBuf,
        /// The reason.
        reason: String,
    },
    /// A line is not two integers `x y`.
    Syntax {
        /// The file.
        file: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The line's text.
        text: String,
    },
    /// The file lists more than [`MAX_TRAJECTORY_STEPS`] moves.
    TooLong {
        /// The file.
        file: PathBuf,
        /// 1-based line of the first move past the limit.
        line: usize,
    },
    /// The file lists no cell.
    Empty {
        /// The file.
        file: PathBuf,
    },
    /// A listed cell leaves the map, is blocked, or is not one legal move from the one before.
    Invalid {
        /// The file.
        file: PathBuf,
        /// 1-based line number of the offending cell.
        line: usize,
        /// What is wrong (a trajectory error of the chase).
        source: DynamicError,
    },
}

impl std::fmt::Display for TrajectoryFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrajectoryFileError::Read { file, reason } => write!(f, "{}: {reason}", file.display()),
            TrajectoryFileError::Syntax { file, line, text } => {
                write!(f, "{}:{line}: expected `x y` (two integers), found `{text}`", file.display())
            }
            TrajectoryFileError::TooLong { file, line } => {
                write!(f, "{}:{line}: more than {MAX_TRAJECTORY_STEPS} moves (MAX_TRAJECTORY_STEPS)", file.display())
            }
            TrajectoryFileError::Empty { file } => write!(f, "{}: no cells", file.display()),
            TrajectoryFileError::Invalid { file, line, source } => write!(f, "{}:{line}: {source}", file.display()),
        }
    }
}

/// The `Invalid` message already includes the trajectory error, so no separate source (an
/// error chain would print it twice).
impl std::error::Error for TrajectoryFileError {}

/// Reads a trajectory file and checks it on `grid` from the target's start `target`: the
/// cells as signed `[x, y]`, starting with `target` (prepended unless the first line is it).
///
/// ```
/// use pp_cli::chase_report::{TrajectoryFileError, read_trajectory};
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::ChaseConfig;
/// let grid = Grid2::from_ascii("....\n.#..\n").unwrap();
/// let file = std::env::temp_dir().join(format!("pp-trajectory-doc-{}.txt", std::process::id()));
/// std::fs::write(&file, "# x y\n3 0\n2 0\n2 1\n").unwrap();
/// let config = ChaseConfig::default();
/// // The first line repeats the target's start, which is not listed twice.
/// assert_eq!(read_trajectory(&file, &grid, &config, Cell2::new(3, 0)).unwrap(), [[3, 0], [2, 0], [2, 1]]);
/// // From (0, 0) the first listed cell (3, 0) is a jump: line 2 of the file.
/// let e = read_trajectory(&file, &grid, &config, Cell2::new(0, 0)).unwrap_err();
/// assert!(matches!(e, TrajectoryFileError::Invalid { line: 2, .. }), "{e:?}");
/// ```
///
/// # Errors
/// [`TrajectoryFileError`] naming the file and, for a bad cell, its line.
pub fn read_trajectory(
    file: &Path,
    grid: &Grid2,
    config: &ChaseConfig,
    target: Cell2,
) -> Result<Vec<[i64; 2]>, TrajectoryFileError> {
    let text = read_capped(file, MAX_TRAJECTORY_FILE_BYTES)
        .map_err(|reason| TrajectoryFileError::Read { file: file.to_path_buf(), reason })?;
    parse_trajectory(&text, file, grid, config, target)
}

/// A regular file or pipe of at most `cap` bytes of UTF-8 text; never a device, which may
/// never end.
fn read_capped(file: &Path, cap: u64) -> Result<String, String> {
    use std::io::Read as _;
    let f = std::fs::File::open(file).map_err(|e| e.to_string())?;
    let kind = f.metadata().map_err(|e| e.to_string())?.file_type();
    if kind.is_dir() {
        return Err("is a folder, expected a file".into());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            return Err("is a device or socket, expected a regular file".into());
        }
    }
    let mut bytes = Vec::new();
    // One byte past the cap tells a file that is too long from one that fits.
    f.take(cap.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    if cap < bytes.len() as u64 {
        return Err(format!("longer than {cap} bytes (MAX_TRAJECTORY_FILE_BYTES)"));
    }
    String::from_utf8(bytes).map_err(|_| "expected UTF-8 text".into())
}

/// [`read_trajectory`] on the text of `file`.
fn parse_trajectory(
    text: &str,
    file: &Path,
    grid: &Grid2,
    config: &ChaseConfig,
    target: Cell2,
) -> Result<Vec<[i64; 2]>, TrajectoryFileError> {
    // Line numbers of the entries; 0 stands for `--target`.
    let mut lines = vec![0usize];
    let mut cells = vec![[i64::from(target.x), i64::from(target.y)]];
    for (k, raw) in text.lines().enumerate() {
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let syntax = || TrajectoryFileError::Syntax { file: file.to_path_buf(), line: k + 1, text: t.to_string() };
        let mut words = t.split_whitespace();
        let (Some(x), Some(y), None) = (words.next(), words.next(), words.next()) else { return Err(syntax()) };
        let (Ok(x), Ok(y)) = (x.parse::<i64>(), y.parse::<i64>()) else { return Err(syntax()) };
        if lines.len() == 1 && cells[0] == [x, y] {
            lines[0] = k + 1;
            continue;
        }
        if MAX_TRAJECTORY_STEPS < cells.len() {
            return Err(TrajectoryFileError::TooLong { file: file.to_path_buf(), line: k + 1 });
        }
        lines.push(k + 1);
        cells.push([x, y]);
    }
    if cells.len() == 1 && lines[0] == 0 {
        return Err(TrajectoryFileError::Empty { file: file.to_path_buf() });
    }
    validate_trajectory(grid, config.movement, &cells).map_err(|e| {
        let step = match &e {
            DynamicError::TrajectoryOutOfBounds { step, .. }
            | DynamicError::TrajectoryBlocked { step, .. }
            | DynamicError::TrajectoryJump { step, .. } => *step,
            _ => 0,
        };
        TrajectoryFileError::Invalid { file: file.to_path_buf(), line: lines[step], source: e }
    })?;
    Ok(cells)
}

/// The target's cell after every hunter step of a chase (index 0: before the first step),
/// following the rule of `chase`: the target advances one entry every `target_period` steps
/// unless just caught, and stays at its last entry.
///
/// ```
/// use pp_cli::chase_report::target_cells;
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::{ChaseConfig, ChasePlanner, chase};
/// let grid = Grid2::new(8, 1).unwrap();
/// let trajectory = [[7, 0], [6, 0], [5, 0], [4, 0]];
/// let config = ChaseConfig::default(); // the target moves every second hunter step
/// let outcome = chase(&grid, Cell2::new(0, 0), &trajectory, ChasePlanner::MtDStarLite, &config).unwrap();
/// assert!(outcome.caught);
/// let targets = target_cells(&outcome, &trajectory, config.target_period);
/// assert_eq!(targets.len(), outcome.hunter_path.len());
/// assert_eq!(targets.last(), outcome.hunter_path.last());
/// assert_eq!(targets[..3], [Cell2::new(7, 0), Cell2::new(7, 0), Cell2::new(6, 0)]);
/// ```
///
/// # Panics
/// When `trajectory` is empty, holds a negative cell, or `period` is 0 (a trajectory and
/// period that [`pp_facade::search::dynamic::chase`] accepted have none of these).
#[must_use]
pub fn target_cells(outcome: &ChaseOutcome, trajectory: &[[i64; 2]], period: usize) -> Vec<Cell2> {
    let cell = |k: usize| Cell2::new(trajectory[k][0] as u32, trajectory[k][1] as u32);
    let mut k = 0;
    let mut out = vec![cell(0)];
    for (s, &at) in outcome.hunter_path.iter().enumerate().skip(1) {
        if at != cell(k) && s.is_multiple_of(period) && k + 1 < trajectory.len() {
            k += 1;
        }
        out.push(cell(k));
    }
    out
}

/// The GIF of a chase: per frame the hunter's path so far (brown), the target's path so far
/// (orange), the target (red) and the hunter (magenta); long chases subsampled to
/// `opts.frames` frames. `targets` is [`target_cells`] of the chase.
///
/// ```
/// use pp_cli::chase_report::{chase_gif, target_cells};
/// use pp_facade::grid::{Cell2, Grid2};
/// use pp_facade::search::dynamic::{ChaseConfig, ChasePlanner, chase};
/// let grid = Grid2::from_ascii("......\n..#...\n......\n").unwrap();
/// let trajectory = [[5, 2], [4, 2], [3, 2]];
/// let config = ChaseConfig::default();
/// let outcome = chase(&grid, Cell2::new(0, 0), &trajectory, ChasePlanner::AstarReplan, &config).unwrap();
/// let targets = target_cells(&outcome, &trajectory, config.target_period);
/// let bytes = chase_gif(&grid, &outcome, &targets, &pp_viz::GifOptions::default()).unwrap();
/// assert!(bytes.starts_with(b"GIF89a"));
/// ```
///
/// # Errors
/// A scene pp-viz refuses, or `targets` shorter than the hunter's path.
pub fn chase_gif(
    grid: &Grid2,
    outcome: &ChaseOutcome,
    targets: &[Cell2],
    opts: &GifOptions,
) -> anyhow::Result<Vec<u8>> {
    anyhow::ensure!(
        outcome.hunter_path.len() <= targets.len(),
        "{} target cells for a hunter path of {} cells",
        targets.len(),
        outcome.hunter_path.len()
    );
    let scene = Scene::Grid(grid_scene(grid)?);
    let steps: Vec<TrajectoryStep> = outcome
        .hunter_path
        .iter()
        .enumerate()
        .map(|(i, &h)| TrajectoryStep {
            robot: cell_centre(h),
            plan: targets[..=i].iter().map(|&c| cell_centre(c)).collect(),
            ..TrajectoryStep::default()
        })
        .collect();
    let mut frames = pp_viz::trajectory_frames(&scene, &steps, None, opts)?;
    let picks = frame_picks(steps.len(), opts.frames as usize);
    anyhow::ensure!(picks.len() == frames.len(), "pp-viz drew {} frames, expected {}", frames.len(), picks.len());
    for (frame, &i) in frames.iter_mut().zip(&picks) {
        // The target marker goes under the hunter's, with the same size.
        let radius_px = frame
            .ops
            .iter()
            .find_map(|op| match op {
                DrawOp::Disc { radius_px, ink: Ink::Robot, .. } => Some(*radius_px),
                _ => None,
            })
            .unwrap_or(1);
        let at = frame.ops.len().saturating_sub(1);
        frame.ops.insert(at, DrawOp::Disc { centre: cell_centre(targets[i]), radius_px, ink: Ink::Goal });
    }
    Ok(pp_viz::encode_gif(&scene, &frames, opts)?)
}
