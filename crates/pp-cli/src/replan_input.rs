//! What `cargo xtask replan` runs on one map: the planners its command line names and the
//! start/goal pairs (`--from`/`--to` or a scenario file's rows), every cell checked on the
//! true map before any walk or output, naming the flag or the file and line.

use std::path::Path;

use anyhow::bail;
use pp_facade::grid::{Cell2, Grid2, movingai};
use pp_facade::search::dynamic::{Replanner, row_problems};

/// The planners named (every one of [`Replanner::ALL`] when none is).
///
/// ```
/// use pp_cli::replan_input::planners;
/// use pp_facade::search::dynamic::Replanner;
/// assert_eq!(planners(&[]).unwrap().len(), Replanner::ALL.len());
/// assert_eq!(planners(&["grid-dstar-lite".to_string()]).unwrap(), [Replanner::GridDStarLite]);
/// assert!(planners(&["d-star".to_string()]).unwrap_err().to_string().contains("dstar-lite"));
/// ```
///
/// # Errors
/// An unknown name (the error lists the accepted ones).
pub fn planners(names: &[String]) -> anyhow::Result<Vec<Replanner>> {
    if names.is_empty() {
        Ok(Replanner::ALL.to_vec())
    } else {
        Ok(names.iter().map(|n| Replanner::from_name(n)).collect::<Result<Vec<_>, _>>()?)
    }
}

/// `cell` free on the true map `truth` (read from `map`), else an error that starts with
/// `what` (a flag or a file and line) and ends with the map's path.
///
/// # Errors
/// `cell` outside the map or blocked.
pub fn check_cell(truth: &Grid2, map: &Path, what: &str, cell: Cell2) -> anyhow::Result<()> {
    truth
        .check_free("cell", i64::from(cell.x), i64::from(cell.y))
        .map(|_| ())
        .map_err(|e| anyhow::anyhow!("{what}: {e} ({})", map.display()))
}

/// The problems `(id, start, goal)` of one map: rows 0, `every`, 2 `every`, ... of `scen`
/// when given (each row run checked with its file and line), else `from` → `to` as problem 0.
///
/// ```
/// use pp_cli::replan_input::map_problems;
/// use pp_facade::grid::{Cell2, Grid2};
/// use std::path::Path;
/// let truth = Grid2::from_ascii("...\n.#.\n...\n").unwrap();
/// let map = Path::new("room.map");
/// let (a, b) = (Cell2::new(0, 0), Cell2::new(2, 2));
/// assert_eq!(map_problems(&truth, map, None, Some(a), Some(b), 1).unwrap(), [(0, a, b)]);
/// let e = map_problems(&truth, map, None, Some(Cell2::new(1, 1)), Some(b), 1).unwrap_err().to_string();
/// assert!(e.starts_with("--from 1,1: cell [1, 1] is blocked (") && e.ends_with("room.map)"), "{e}");
/// assert!(map_problems(&truth, map, None, Some(a), None, 1).is_err());
/// ```
///
/// # Errors
/// An unreadable or malformed scenario file, a start or goal off the map or blocked, neither
/// `scen` nor both of `from` and `to`, `every` = 0.
pub fn map_problems(
    truth: &Grid2,
    map: &Path,
    scen: Option<&Path>,
    from: Option<Cell2>,
    to: Option<Cell2>,
    every: usize,
) -> anyhow::Result<Vec<(usize, Cell2, Cell2)>> {
    match (scen, from, to) {
        (Some(scen), _, _) => {
            let rows = movingai::read_scen(scen)?;
            for r in rows.iter().step_by(every.max(1)) {
                check_cell(truth, map, &format!("{}:{}: start", scen.display(), r.line), r.start)?;
                check_cell(truth, map, &format!("{}:{}: goal", scen.display(), r.line), r.goal)?;
            }
            Ok(row_problems(&rows, every)?)
        }
        (None, Some(from), Some(to)) => {
            check_cell(truth, map, &format!("--from {},{}", from.x, from.y), from)?;
            check_cell(truth, map, &format!("--to {},{}", to.x, to.y), to)?;
            Ok(vec![(0, from, to)])
        }
        _ => bail!("give --from X,Y and --to X,Y, or --scen FILE"),
    }
}
