//! `cargo xtask scen MAP SCEN`: every problem of one Moving AI scenario file.
//!
//! Prints the records of docs/output.md (`pp_cli::record`): one run record per problem and
//! algorithm (`query` is the problem's row, `optimal_cost` the file's optimal length, the
//! path itself is not kept), then a median and a mean per algorithm over the problems.
//! Skipped rows (start or goal not passable ground) print no record; their reason goes to
//! stderr.

use std::io::Write as _;
use std::path::PathBuf;

use pp_facade::search::SearchState;

use crate::problems::{self, RowResult};

/// Options of `scen`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map (`.map` or `.3dmap`).
    pub map: PathBuf,
    /// The scenario file (`.map.scen` or `.3dscen`).
    pub scen: PathBuf,
    /// Algorithms to run (repeatable); default: the optimal ones.
    #[arg(long = "algorithm", value_name = "NAME")]
    pub algorithms: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Run only rows 0, K, 2K, ... (K >= 1).
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Refuse maps with more cells than this, read from the map's header before anything
    /// is loaded: a voxel map lists only its blocked voxels, so an 18-byte file may declare
    /// 131 M voxels, and the searches keep about 40 bytes of state per cell (bidirectional
    /// A* twice). Default 2^25, as `movingai` (the 89 M-voxel `A1` map needs a larger value).
    #[arg(long, default_value_t = 1 << 25)]
    pub max_cells: u64,
}

/// The map's cell count from its header alone.
fn header_cells(map: &std::path::Path) -> anyhow::Result<u64> {
    let is_3d = map.extension().is_some_and(|e| e == "3dmap");
    Ok(if is_3d {
        pp_facade::grid::voxel::read_3dmap_size(map)?.iter().map(|&d| u64::from(d)).product()
    } else {
        let (w, h) = pp_facade::grid::movingai::read_map_size(map)?;
        u64::from(w) * u64::from(h)
    })
}

/// Why a row was skipped: which end is not free (the only reason `run_row` skips).
fn skip_reason(set: &problems::ProblemSet, id: usize) -> String {
    match set {
        problems::ProblemSet::Grid2 { grid, rows } => {
            let r = &rows[id];
            let what = if grid.is_blocked(r.start) { ("start", r.start) } else { ("goal", r.goal) };
            format!("line {}: {} {} is blocked (not passable ground)", r.line, what.0, what.1)
        }
        problems::ProblemSet::Grid3 { rows, .. } => format!("line {}: skipped", rows[id].line),
    }
}

pub use pp_cli::record::Format;
use pp_cli::record::{Kind, Record};

/// The record of one problem run.
fn record(scenario: &str, space: &str, r: &RowResult) -> Record {
    let solved = r.cost.is_some();
    Record {
        kind: Kind::Run,
        scenario: scenario.to_owned(),
        space: space.to_owned(),
        algorithm: r.algorithm.clone(),
        query: Some(r.id),
        run: Some(0),
        seed: Some(0),
        solved: Some(solved),
        solved_fraction: if solved { 1.0 } else { 0.0 },
        time_us: r.time_us,
        nodes_explored: r.expanded as f64,
        nodes_in_path: solved.then_some(r.path_cells as f64),
        iterations: Some(r.expanded as f64),
        cost: r.cost,
        optimal_cost: Some(r.optimal),
        ratio_to_optimal: r.cost.map(|c| if 0.0 < r.optimal { c / r.optimal } else { 1.0 }),
        // Moving AI maps have unit costs: the cost is the length in cells.
        length_cells: r.cost,
        ..Record::default()
    }
}

/// Runs `scen`. Exit status 1 when an optimal planner misses an optimal length or when
/// every row run was skipped (each skip is reported on stderr with its reason).
///
/// # Errors
/// Bad input: unreadable or malformed files, unknown algorithm names, `--every 0`, a map
/// past `--max-cells`.
pub fn run(args: &Args) -> anyhow::Result<std::process::ExitCode> {
    if args.every == 0 {
        anyhow::bail!("--every 0: expected a row step of at least 1");
    }
    let algorithms = problems::parse_algorithms(&args.algorithms, &problems::optimal_algorithms())?;
    let cells = header_cells(&args.map)?;
    if args.max_cells < cells {
        anyhow::bail!(
            "{}: the map has {cells} cells, more than --max-cells {} (raise it to run this map)",
            args.map.display(),
            args.max_cells
        );
    }
    let set = problems::load(&args.map, &args.scen)?;
    let scenario = args.scen.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let space = if args.map.extension().is_some_and(|e| e == "3dmap") { "voxel" } else { "grid" };
    let mut state = SearchState::new();
    let mut out = std::io::stdout().lock();
    let mut mismatches = 0usize;
    if args.format == Format::Csv {
        write!(out, "{}", pp_cli::record::csv_header())?;
    }
    let mut records = Vec::new();
    let (mut run, mut skipped) = (0usize, 0usize);
    for id in (0..set.len()).step_by(args.every) {
        for (k, &a) in algorithms.iter().enumerate() {
            let r = problems::run_row(&set, id, a, &mut state)?;
            if a.is_optimal() && !r.skipped && !r.matches {
                mismatches += 1;
                eprintln!(
                    "{}: row {id}: {} found {:?}, the file's optimum is {}",
                    args.scen.display(),
                    r.algorithm,
                    r.cost,
                    r.optimal
                );
            }
            if k == 0 {
                if r.skipped {
                    skipped += 1;
                    eprintln!("{}: row {id} skipped: {}", args.scen.display(), skip_reason(&set, id));
                } else {
                    run += 1;
                }
            }
            if r.skipped {
                continue;
            }
            let rec = record(&scenario, space, &r);
            // Runs stream as they finish; the table waits for every row.
            match args.format {
                Format::Jsonl => writeln!(out, "{}", serde_json::to_string(&rec)?)?,
                Format::Csv => write!(out, "{}", pp_cli::record::csv_line(&rec)?)?,
                Format::Table | Format::OmplLog => {}
            }
            records.push(rec);
        }
    }
    let mut summaries = Vec::new();
    if 1 < run {
        for a in &algorithms {
            let group: Vec<Record> = records.iter().filter(|r| r.algorithm == a.name()).cloned().collect();
            summaries.extend(pp_cli::record::summaries(&group, None));
        }
    }
    match args.format {
        Format::Jsonl => write!(out, "{}", pp_cli::record::to_jsonl(&summaries)?)?,
        Format::Csv => {
            for s in &summaries {
                write!(out, "{}", pp_cli::record::csv_line(s)?)?;
            }
        }
        Format::Table => {
            records.extend(summaries);
            write!(out, "{}", pp_cli::record::to_table(&records)?)?;
        }
        // One OMPL run per problem row, written when all are in (the log counts its runs first).
        Format::OmplLog => write!(out, "{}", pp_cli::record::to_ompl_log(&records))?,
    }
    if run == 0 {
        eprintln!("{}: no problem was run ({skipped} rows skipped)", args.scen.display());
        return Ok(std::process::ExitCode::from(1));
    }
    if mismatches == 0 {
        Ok(std::process::ExitCode::SUCCESS)
    } else {
        eprintln!("{mismatches} mismatches against the optimal lengths");
        Ok(std::process::ExitCode::from(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::ExitCode;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("pp_xtask_scen_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn args(map: PathBuf, scen: PathBuf) -> Args {
        Args { map, scen, algorithms: vec!["astar".into()], format: Format::Jsonl, every: 1, max_cells: 1 << 25 }
    }

    #[test]
    fn zero_step_and_oversized_voxel_header_are_errors() {
        let dir = scratch("voxel");
        // 512 × 512 × 500 voxels declared in an 18-byte file: refused from the header,
        // before the grid or any search state is allocated.
        std::fs::write(dir.join("v.3dmap"), "voxel 512 512 500\n").unwrap();
        std::fs::write(dir.join("v.3dmap.3dscen"), "version 1\nv.3dmap\n0 0 0 1 1 1 1.73205081 1.0\n").unwrap();
        let a = args(dir.join("v.3dmap"), dir.join("v.3dmap.3dscen"));
        let e = run(&a).unwrap_err().to_string();
        assert!(
            e.ends_with(
                "v.3dmap: the map has 131072000 cells, more than --max-cells 33554432 (raise it to run this map)"
            ),
            "{e}"
        );
        let e = run(&Args { every: 0, ..a }).unwrap_err().to_string();
        assert_eq!(e, "--every 0: expected a row step of at least 1");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_of_skipped_rows_does_not_pass() {
        let dir = scratch("skips");
        std::fs::write(dir.join("t.map"), "type octile\nheight 1\nwidth 3\nmap\nT..\n").unwrap();
        let only_skips = "version 1\n0\tt.map\t3\t1\t0\t0\t2\t0\t2.00000000\n";
        std::fs::write(dir.join("t.map.scen"), only_skips).unwrap();
        assert_eq!(run(&args(dir.join("t.map"), dir.join("t.map.scen"))).unwrap(), ExitCode::from(1));
        let one_real = format!("{only_skips}0\tt.map\t3\t1\t1\t0\t2\t0\t1.00000000\n");
        std::fs::write(dir.join("t.map.scen"), one_real).unwrap();
        assert_eq!(run(&args(dir.join("t.map"), dir.join("t.map.scen"))).unwrap(), ExitCode::SUCCESS);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
